//! The byte format of a serialized FMU state (`fmi2SerializeFMUstate`,
//! `fmi3SerializeFMUState`: one format for both standards, as the GUID is the
//! instantiation token), versioned and checked on load:
//!
//! ```text
//! "crane-fmu-state\0"          16 bytes, magic
//! version                      u32 LE (= FORMAT_VERSION)
//! GUID length, GUID            u32 LE, UTF-8: the model and interface it belongs to
//! word count, words            u32 LE, f64 LE each:
//!   state machine state, next communication point, stop time defined (0/1), stop time,
//!   every parameter and input of the table in table order,
//!   the model's dynamic words (Model::save_dynamic)
//! ```
//!
//! A truncated, corrupted, other-version or other-model byte string is refused with a
//! message saying which; nothing is restored from it.

use crate::Model;
use crate::instance::{Snapshot, State};
use crate::table::{Type, Value};

/// Version of the byte format this library writes and reads.
pub const FORMAT_VERSION: u32 = 1;
const MAGIC: &[u8; 16] = b"crane-fmu-state\0";
/// The states by their index in the format (the Model Exchange modes came after the
/// first version and took the next indices, so older bytes read the same).
const STATES: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::Terminated,
    State::Error,
    State::EventMode,
    State::ContinuousTimeMode,
];

/// The bytes of `snapshot`.
pub fn serialize<M: Model>(snapshot: &Snapshot<M>) -> Vec<u8> {
    let mut words = vec![
        STATES
            .iter()
            .position(|s| *s == snapshot.state)
            .unwrap_or(4) as f64,
        snapshot.time,
        f64::from(u8::from(snapshot.stop_time.is_some())),
        snapshot.stop_time.unwrap_or(0.0),
    ];
    for v in M::variables().iter().filter(|v| v.set.is_some()) {
        words.push(match (v.get)(&snapshot.model) {
            Value::Real(x) => x,
            Value::Integer(i) => f64::from(i),
            Value::Boolean(b) => f64::from(u8::from(b)),
        });
    }
    snapshot.model.save_dynamic(&mut words);
    let guid = crate::guid::<M>();
    let mut bytes = Vec::with_capacity(32 + guid.len() + 8 * words.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    bytes.extend_from_slice(guid.as_bytes());
    bytes.extend_from_slice(&(words.len() as u32).to_le_bytes());
    for w in words {
        bytes.extend_from_slice(&w.to_le_bytes());
    }
    bytes
}

/// Reads a byte string front to back.
struct Cursor<'a> {
    rest: &'a [u8],
    total: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.rest.len() < n {
            return Err(format!(
                "serialized state is truncated ({} bytes)",
                self.total
            ));
        }
        let (head, tail) = self.rest.split_at(n);
        self.rest = tail;
        Ok(head)
    }

    fn u32(&mut self) -> Result<u32, String> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
}

/// Reads bytes written by [`serialize`] for the same model and interface.
pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let mut c = Cursor {
        rest: bytes,
        total: bytes.len(),
    };
    if c.take(16)? != MAGIC {
        return Err("not a serialized state of a crane-fmu FMU".into());
    }
    let version = c.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized state has format version {version}; this FMU reads {FORMAT_VERSION}"
        ));
    }
    let guid_len = c.u32()? as usize;
    let guid = c.take(guid_len)?;
    if guid != crate::guid::<M>().as_bytes() {
        return Err(format!(
            "serialized state belongs to another model or interface (GUID {})",
            String::from_utf8_lossy(guid)
        ));
    }
    let count = c.u32()? as usize;
    let words: Vec<f64> = c
        .take(count.checked_mul(8).ok_or("word count overflows")?)?
        .chunks_exact(8)
        .map(|w| f64::from_le_bytes([w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]]))
        .collect();
    if !c.rest.is_empty() {
        return Err(format!(
            "serialized state has {} bytes, more than it describes",
            bytes.len()
        ));
    }
    let mut w = words.iter();
    let mut next = |what: &str| {
        w.next()
            .copied()
            .ok_or(format!("serialized state ends before {what}"))
    };
    let state_index = next("the state")?;
    let state = STATES
        .get(state_index as usize)
        .filter(|_| state_index.fract() == 0.0 && state_index >= 0.0)
        .copied()
        .ok_or(format!(
            "serialized state has an invalid state index {state_index}"
        ))?;
    let time = next("the time")?;
    let stop_defined = next("the stop time")?;
    let stop = next("the stop time")?;
    if !time.is_finite() || !stop.is_finite() || !(stop_defined == 0.0 || stop_defined == 1.0) {
        return Err("serialized state has an invalid time".into());
    }
    let mut model = M::default();
    for v in M::variables().iter() {
        let Some(set) = v.set else { continue };
        let word = next(v.name)?;
        let value = match v.ty {
            Type::Real { .. } => Value::Real(word),
            Type::Choice { .. } | Type::Integer { .. }
                if word.fract() == 0.0
                    && (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(&word) =>
            {
                Value::Integer(word as i32)
            }
            Type::Boolean if word == 0.0 || word == 1.0 => Value::Boolean(word == 1.0),
            _ => {
                return Err(format!(
                    "serialized state has an invalid value {word} for {}",
                    v.name
                ));
            }
        };
        v.check(value)
            .map_err(|e| format!("serialized state: {e}"))?;
        set(&mut model, value);
    }
    let mut dynamic = w.as_slice().iter();
    model
        .restore_dynamic(&mut dynamic)
        .map_err(|e| format!("serialized state: {e}"))?;
    if dynamic.next().is_some() {
        return Err("serialized state has more words than this model reads".into());
    }
    Ok(Snapshot {
        model,
        state,
        time,
        stop_time: (stop_defined == 1.0).then_some(stop),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::test_model::{Mode, TestModel};

    /// An instance in step complete after two steps, with every kind of value set.
    fn stepped(stop: Option<f64>) -> Snapshot<TestModel> {
        let mut i = Instance::<TestModel>::new(
            crate::instance::Standard::Fmi2,
            crate::instance::Interface::CoSimulation,
        );
        i.set(&[0, 1, 4, 5], |k| {
            [
                Value::Real(3.0),
                Value::Real(-0.25),
                Value::Integer(2),
                Value::Boolean(true),
            ][k]
        })
        .unwrap();
        i.setup_experiment(0.5, stop).unwrap();
        i.enter_initialization_mode();
        i.exit_initialization_mode().unwrap();
        i.set(&[2], |_| Value::Real(1.5)).unwrap();
        i.do_step(0.5, 0.25).unwrap();
        i.do_step(0.75, 0.25).unwrap();
        i.sim
    }

    #[test]
    fn a_serialized_state_restores_every_part_of_it() {
        for stop in [None, Some(2.0)] {
            let snapshot = stepped(stop);
            let restored = deserialize::<TestModel>(&serialize(&snapshot)).unwrap();
            assert_eq!(restored, snapshot);
            assert_eq!(restored.time, 1.0);
            assert_eq!(restored.stop_time, stop);
            assert_eq!(restored.state, State::StepComplete);
            let m = &restored.model;
            assert_eq!(
                (m.p, m.q, m.u, m.mode, m.flag),
                (3.0, -0.25, 1.5, Mode::B, true)
            );
            assert_eq!(
                (m.y, m.steps, m.initialised),
                (2.0 * 1.5 * -0.25 * 3.0 * 0.25, 2.0, true)
            );
        }
        for state in STATES {
            let snapshot = Snapshot {
                state,
                ..stepped(None)
            };
            assert_eq!(
                deserialize::<TestModel>(&serialize(&snapshot))
                    .unwrap()
                    .state,
                state
            );
        }
    }

    /// The words of a serialized state (after the header), and the header's length.
    fn words(bytes: &[u8]) -> (Vec<f64>, usize) {
        let header = 16 + 4 + 4 + crate::guid::<TestModel>().len() + 4;
        let words = bytes[header..]
            .chunks_exact(8)
            .map(|w| f64::from_le_bytes(w.try_into().unwrap()))
            .collect();
        (words, header)
    }

    fn with_words(bytes: &[u8], edit: impl FnOnce(&mut Vec<f64>)) -> Vec<u8> {
        let (mut w, header) = words(bytes);
        edit(&mut w);
        let mut out = bytes[..header - 4].to_vec();
        out.extend_from_slice(&(w.len() as u32).to_le_bytes());
        for x in w {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out
    }

    #[test]
    fn a_corrupted_state_is_refused_with_its_reason() {
        let good = serialize(&stepped(Some(2.0)));
        let refused = |bytes: &[u8]| deserialize::<TestModel>(bytes).unwrap_err();
        assert!(refused(&good[..10]).contains("truncated"));
        assert!(refused(&good[..good.len() - 1]).contains("truncated"));
        let mut extra = good.clone();
        extra.push(0);
        assert!(refused(&extra).contains("more than it describes"));
        let mut magic = good.clone();
        magic[0] ^= 1;
        assert!(refused(&magic).contains("not a serialized state"));
        let mut version = good.clone();
        version[16] = 2;
        assert!(refused(&version).contains("format version 2"));
        let mut guid = good.clone();
        guid[25] ^= 1;
        assert!(refused(&guid).contains("another model"));
        // Word 0 the state index, 1 the time, 2 and 3 the stop time, then the settable
        // variables in table order (p, q, u, mode, flag), then y, steps, initialised.
        type Edit = fn(&mut Vec<f64>);
        let cases: [(Edit, &str); 13] = [
            (|w| w[0] = 7.0, "invalid state index 7"),
            (|w| w[0] = 1.5, "invalid state index 1.5"),
            (|w| w[0] = -1.0, "invalid state index -1"),
            (|w| w[1] = f64::NAN, "invalid time"),
            (|w| w[2] = 0.5, "invalid time"),
            (|w| w[3] = f64::INFINITY, "invalid time"),
            (|w| w[4] = 11.0, "p = 11 is out of range"),
            (|w| w[7] = 2.5, "invalid value 2.5 for mode"),
            (|w| w[7] = 4.0, "mode = 4 is out of range"),
            (|w| w[7] = 3e9, "invalid value 3000000000 for mode"),
            (|w| w[8] = 0.5, "invalid value 0.5 for flag"),
            (|w| w.truncate(11), "missing dynamic words"),
            (|w| w.push(0.0), "more words than this model reads"),
        ];
        for (edit, reason) in cases {
            let e = refused(&with_words(&good, edit));
            assert!(e.contains(reason), "{e:?} should say {reason:?}");
        }
        assert!(
            refused(&with_words(&good, |w| w.truncate(3))).contains("ends before the stop time")
        );
        assert!(refused(&with_words(&good, |w| w.truncate(6))).contains("ends before u"));
        // The unedited words read back: the helpers change only what they are told.
        assert_eq!(
            deserialize::<TestModel>(&with_words(&good, |_| {})).unwrap(),
            stepped(Some(2.0))
        );
    }
}
