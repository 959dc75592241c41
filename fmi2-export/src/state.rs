//! The byte format of a serialized FMU state (`fmi2SerializeFMUstate`), versioned and
//! checked on load:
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
const STATES: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::Terminated,
    State::Error,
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
            Type::Choice { .. } if word.fract() == 0.0 && word.abs() < 1e9 => {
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
