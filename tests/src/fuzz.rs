//! A seeded fuzzer over random FMI call sequences and arguments, through the built
//! libraries of both FMUs: up to four live instances per FMU, every instance function
//! of FMI 2.0, arguments drawn from valid and hostile sets (unknown value references,
//! NaN, ±∞, denormals, huge values, wrong times, `h ≤ 0`, NULL arrays with `n > 0`,
//! freed or foreign FMU states, corrupted serialized bytes, double frees).
//!
//! An oracle shadows each instance's state machine, its next communication point and
//! its stop time, and checks after every call: the status is `fmi2OK`, `fmi2Discard`
//! or `fmi2Error` (never `fmi2Warning`, `fmi2Pending` or `fmi2Fatal`; `fmi2DoStep`
//! never `fmi2Discard`); a call the standard's table (`crane_fmu_tests::standard`)
//! does not allow in the shadowed state returns `fmi2Error`; a step from another time
//! than the shadowed one, with `h ≤ 0`, or past the shadowed stop time returns
//! `fmi2Error`; after an `fmi2OK` step every output is finite and
//! `fmi2LastSuccessfulTime` is `t + h`; and the process survives. Now and then (a
//! *twin check*) the instance's state is serialized and deserialized into a fresh twin,
//! both take the same step (half the time, where a stop time is set, one that passes
//! it), and their statuses, every output and `fmi2LastSuccessfulTime` must be equal bit
//! for bit. Every crash the fuzzer found became a regression test (see the closing
//! note of the hostile-hosts issue and `conformance.rs`).
//!
//! The seed fixes the calls and arguments; which outcomes follow can also depend on
//! where the allocator puts instances and states (a freed address the allocator hands
//! out again is a live pointer), so a run under valgrind, whose allocator does not reuse
//! addresses at once, tallies differently from a native run of the same seed.
//!
//! `tests/tests/fuzz.rs` runs a bounded budget in CI; `scripts/valgrind.sh` runs one
//! under memcheck; a long run: `cargo run --release -p crane-fmu-tests --bin fuzz-calls
//! -- 2000000 [seed]`.

use crate::host::{DISCARD, ERROR, HOSTILE, Host, OK, forget_logs};
use crate::standard::{St, TABLE, allowed};
use fmi::fmi2::binding::{self, fmi2Component, fmi2FMUstate, fmi2Status};
use fmi::traits::FmiImport;
use std::ptr::{null, null_mut};

/// SplitMix64: small, fast, and the same sequence for the same seed everywhere.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub(crate) fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
    pub(crate) fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// What the oracle knows of one FMU state: the shadowed (state, time, stop) it holds.
type Shadow = Option<(St, f64, Option<f64>)>;

/// One live instance and its shadow.
struct Inst {
    c: fmi2Component,
    name: String,
    shadow: Shadow,
    states: Vec<(fmi2FMUstate, Shadow)>,
    stale_states: Vec<fmi2FMUstate>,
    bytes: Vec<(Vec<u8>, Shadow)>,
}

/// One FMU under fuzzing: its library, its value references and its live instances.
struct Subject {
    id: &'static str,
    host: Host,
    reals: Vec<u32>,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
    live: Vec<Inst>,
    freed: Vec<fmi2Component>,
    made: usize,
}

impl Subject {
    fn new(id: &'static str) -> Self {
        use fmi::schema::fmi2::{Causality, ScalarVariableElement as E};
        let host = Host::new(id);
        let md = host.fmu.model_description();
        let of = |keep: &dyn Fn(&fmi::schema::fmi2::ScalarVariable) -> bool| {
            md.get_model_variables()
                .filter(|v| keep(v))
                .map(|v| v.value_reference)
                .collect::<Vec<_>>()
        };
        let reals = of(&|v| matches!(v.elem, E::Real(_)));
        let inputs = of(&|v| matches!(v.elem, E::Real(_)) && v.causality == Causality::Input);
        let outputs = of(&|v| matches!(v.elem, E::Real(_)) && v.causality == Causality::Output);
        let integers = of(&|v| matches!(v.elem, E::Enumeration | E::Integer(_)));
        let booleans = of(&|v| matches!(v.elem, E::Boolean(_)));
        Self {
            id,
            host,
            reals,
            inputs,
            outputs,
            integers,
            booleans,
            live: Vec::new(),
            freed: Vec::new(),
            made: 0,
        }
    }
}

/// Tallies of one run.
#[derive(Clone, Copy, Default, Debug)]
pub struct Tally {
    /// FMI calls made.
    pub calls: u64,
    /// Calls that returned `fmi2OK`.
    pub ok: u64,
    /// Calls that returned `fmi2Discard`.
    pub discard: u64,
    /// Calls that returned `fmi2Error`.
    pub error: u64,
    /// `fmi2DoStep` calls that returned `fmi2OK`.
    pub steps_ok: u64,
    /// Instances made.
    pub instances: u64,
    /// Calls made in each shadowed state (instantiated … error).
    pub visits: [u64; 5],
    /// Steps the shadow said must be refused (wrong time, `h ≤ 0`, past the stop time),
    /// and were.
    pub predicted_refusals: u64,
    /// Of those, steps refused for passing the shadowed stop time.
    pub past_stop: u64,
    /// Twin checks: a deserialized twin and the original took the same step alike.
    pub twins: u64,
}

impl std::fmt::Display for Tally {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} calls ({} OK, {} Discard, {} Error), {} OK steps, {} instances; calls per \
             state (instantiated, initialization mode, step complete, terminated, error): {:?}; \
             {} refusals predicted by the shadow ({} past the stop time), {} twin checks",
            self.calls,
            self.ok,
            self.discard,
            self.error,
            self.steps_ok,
            self.instances,
            self.visits,
            self.predicted_refusals,
            self.past_stop,
            self.twins
        )
    }
}

struct Fuzzer {
    rng: Rng,
    tally: Tally,
    /// Valid arguments only (for the calls that move the state machine on).
    careful: bool,
}

impl Fuzzer {
    fn value(&mut self) -> f64 {
        if self.careful {
            return (self.rng.unit() - 0.5) * 10.0;
        }
        match self.rng.below(20) {
            0..=1 => self.rng.pick(&HOSTILE),
            2..=16 => (self.rng.unit() - 0.5) * 10f64.powi(self.rng.below(7) as i32 - 3),
            _ => self.rng.below(5) as f64,
        }
    }

    fn vr(&mut self, known: &[u32]) -> u32 {
        match self.rng.below(20) {
            _ if self.careful && !known.is_empty() => self.rng.pick(known),
            0 => self.rng.next() as u32,
            1 => 9999,
            _ if known.is_empty() => 0,
            _ => self.rng.pick(known),
        }
    }

    /// A communication point: usually the expected one.
    fn time(&mut self, expected: f64) -> f64 {
        match self.rng.below(50) {
            _ if self.careful => expected,
            0 => self.value(),
            1 => expected + 1e-3,
            _ => expected,
        }
    }

    /// A step size: log-uniform 1e-7 … 0.2 s, sometimes hostile.
    fn step(&mut self) -> f64 {
        if !self.careful && self.rng.chance(3) {
            self.value()
        } else {
            10f64.powf(-7.0 + 6.3 * self.rng.unit())
        }
    }

    fn record(&mut self, status: fmi2Status, what: &str) {
        self.tally.calls += 1;
        match status {
            OK => self.tally.ok += 1,
            DISCARD => self.tally.discard += 1,
            ERROR => self.tally.error += 1,
            other => panic!("{what} returned status {other}: only OK, Discard or Error"),
        }
    }

    /// One random call on subject `s`.
    fn call(&mut self, s: &mut Subject) {
        if s.live.is_empty() || (s.live.len() < 4 && self.rng.chance(2)) {
            let name = format!("fuzz-{}-{}", s.id, s.made);
            s.made += 1;
            let c = s.host.instantiate(&name);
            assert!(!c.is_null(), "instantiate");
            self.tally.calls += 1;
            self.tally.instances += 1;
            s.live.push(Inst {
                c,
                name,
                shadow: Some((St::Instantiated, 0.0, None)),
                states: Vec::new(),
                stale_states: Vec::new(),
                bytes: Vec::new(),
            });
            return;
        }
        if self.rng.chance(1) {
            self.free(s);
            return;
        }
        let i = self.rng.below(s.live.len());
        let before = s.live[i].shadow;
        if let Some(shadow @ (St::StepComplete, ..)) = before
            && self.rng.chance(2)
        {
            self.twin_check(s, i, shadow);
            return;
        }
        // Most calls (85 %) move the state machine on with valid arguments, so that every
        // state is visited often; the rest are any function with any arguments.
        self.careful = before.is_some() && self.rng.chance(85);
        let function = match before {
            Some((state, ..)) if self.careful => self.rng.pick(match state {
                St::Instantiated => &["fmi2SetupExperiment", "fmi2EnterInitializationMode"][..],
                St::InitializationMode => &["fmi2ExitInitializationMode"],
                St::StepComplete => &[
                    "fmi2DoStep",
                    "fmi2DoStep",
                    "fmi2DoStep",
                    "fmi2DoStep",
                    "fmi2SetReal",
                    "fmi2SetReal",
                    "fmi2GetReal",
                    "fmi2Terminate",
                ],
                St::Terminated | St::Error => &["fmi2Reset"],
            }),
            _ => TABLE[self.rng.below(TABLE.len())].0,
        };
        if function == "fmi2FreeInstance" {
            return self.free(s);
        }
        if let Some((state, ..)) = before {
            self.tally.visits[state.column()] += 1;
        }
        let (status, update) = self.invoke(s, i, function, before);
        self.record(status, function);
        if let Some((state, ..)) = before
            && !allowed(function, state)
            && !matches!(function, "fmi2GetTypesPlatform" | "fmi2GetVersion")
        {
            assert_eq!(status, ERROR, "{function} in {state:?} must be refused");
        }
        let inst = &mut s.live[i];
        if status == ERROR {
            if let Some(shadow) = &mut inst.shadow {
                shadow.0 = St::Error;
            }
        } else if status == OK
            && let Some(update) = update
            && (before.is_some() || matches!(function, "fmi2Reset" | "fmi2SetFMUstate"))
        {
            inst.shadow = update;
        }
    }

    /// `fmi2FreeInstance` of a live instance, or again of a freed one (ignored).
    fn free(&mut self, s: &mut Subject) {
        self.tally.calls += 1;
        if !s.freed.is_empty() && self.rng.chance(30) {
            let stale = self.rng.pick(&s.freed);
            // The address may have been reused by a live instance: then it is freed.
            if let Some(i) = s.live.iter().position(|inst| inst.c == stale) {
                let inst = s.live.swap_remove(i);
                forget_logs(&inst.name);
            }
            // SAFETY: a pointer this library returned; the FMU ignores freed ones.
            unsafe { s.host.lib.fmi2FreeInstance(stale) };
            return;
        }
        if s.live.is_empty() {
            return;
        }
        let inst = s.live.swap_remove(self.rng.below(s.live.len()));
        // SAFETY: live instance; its FMU states are freed with it.
        unsafe { s.host.lib.fmi2FreeInstance(inst.c) };
        forget_logs(&inst.name);
        s.freed.push(inst.c);
    }

    /// An FMU-state pointer for instance `i`: live, freed, another instance's, or NULL.
    fn fmu_state(&mut self, s: &Subject, i: usize) -> (fmi2FMUstate, Shadow) {
        let inst = &s.live[i];
        match self.rng.below(10) {
            0 => (null_mut(), None),
            1 if !inst.stale_states.is_empty() => {
                let stale = self.rng.pick(&inst.stale_states);
                let shadow = inst.states.iter().find(|(p, _)| *p == stale).map(|x| x.1);
                (stale, shadow.flatten())
            }
            2 => {
                let other = &s.live[self.rng.below(s.live.len())];
                match other.states.first() {
                    Some(&(p, shadow)) if other.c == inst.c => (p, shadow),
                    Some(&(p, _)) => (p, None),
                    None => (null_mut(), None),
                }
            }
            _ if !inst.states.is_empty() => inst.states[self.rng.below(inst.states.len())],
            _ => (null_mut(), None),
        }
    }

    /// Calls `function` on instance `i` (shadowed as `shadow`) with random arguments;
    /// returns the status and, for calls that change the state machine, the shadow the
    /// instance has if the status is `fmi2OK`.
    fn invoke(
        &mut self,
        s: &mut Subject,
        i: usize,
        function: &str,
        shadow: Shadow,
    ) -> (fmi2Status, Option<Shadow>) {
        let c = s.live[i].c;
        let (state, time, stop) = shadow.unwrap_or((St::Error, 0.0, None));
        let n = self.rng.below(4);
        let mut reals = [0.0; 3].map(|_| self.value());
        let mut ints = [0; 3].map(|_| self.rng.below(5) as i32 - 1);
        let null_array = !self.careful && self.rng.chance(5);
        let known: Vec<u32> = match function {
            "fmi2GetInteger" | "fmi2SetInteger" => s.integers.clone(),
            "fmi2GetBoolean" | "fmi2SetBoolean" => s.booleans.clone(),
            "fmi2SetReal" if self.careful => s.inputs.clone(),
            _ => s.reals.clone(),
        };
        let vrs = [0; 3].map(|_| self.vr(&known));
        let vr_ptr = if null_array { null() } else { vrs.as_ptr() };
        let lib = &s.host.lib;
        let next = |st: St, t: f64, stop: Option<f64>| Some((st, t, stop));
        // SAFETY: `c` is live; every non-null array holds at least `n` (≤ 3) elements or
        // the length passed; FMU-state pointers are live, freed or foreign ones of this
        // library, which the FMU checks before it reads them.
        unsafe {
            let (status, update): (fmi2Status, Option<Shadow>) = match function {
                "fmi2GetTypesPlatform" => (
                    if lib.fmi2GetTypesPlatform().is_null() {
                        ERROR
                    } else {
                        OK
                    },
                    None,
                ),
                "fmi2GetVersion" => (
                    if lib.fmi2GetVersion().is_null() {
                        ERROR
                    } else {
                        OK
                    },
                    None,
                ),
                "fmi2SetDebugLogging" => {
                    // Never `logCalls` (first): it would log every call into the capture.
                    let categories = [
                        c"logCalls".as_ptr(),
                        c"nope".as_ptr(),
                        c"logStatusError".as_ptr(),
                    ];
                    let k = 1 + self.rng.below(2);
                    let (on, n) = if self.rng.chance(20) {
                        (0, 0)
                    } else {
                        (i32::from(self.rng.chance(50)), 3 - k)
                    };
                    let ptr = if null_array {
                        null()
                    } else {
                        categories[k..].as_ptr()
                    };
                    (lib.fmi2SetDebugLogging(c, on, n, ptr), None)
                }
                "fmi2SetupExperiment" => {
                    let start = if self.careful || self.rng.chance(80) {
                        0.0
                    } else {
                        self.value()
                    };
                    let defined = self.rng.chance(30);
                    let stop = start + 10.0 * self.value().abs();
                    let status =
                        lib.fmi2SetupExperiment(c, 0, 0.0, start, i32::from(defined), stop);
                    (status, Some(next(state, start, defined.then_some(stop))))
                }
                "fmi2EnterInitializationMode" => (
                    lib.fmi2EnterInitializationMode(c),
                    Some(next(St::InitializationMode, time, stop)),
                ),
                "fmi2ExitInitializationMode" => (
                    lib.fmi2ExitInitializationMode(c),
                    Some(next(St::StepComplete, time, stop)),
                ),
                "fmi2Terminate" => (lib.fmi2Terminate(c), Some(next(St::Terminated, time, stop))),
                "fmi2Reset" => {
                    let status = lib.fmi2Reset(c);
                    assert_eq!(status, OK, "fmi2Reset is allowed everywhere");
                    (status, Some(next(St::Instantiated, 0.0, None)))
                }
                "fmi2GetReal" => {
                    let out = if null_array {
                        null_mut()
                    } else {
                        reals.as_mut_ptr()
                    };
                    let status = lib.fmi2GetReal(c, vr_ptr, n, out);
                    if status == OK && !null_array {
                        for (vr, y) in vrs.iter().zip(reals).take(n) {
                            if s.outputs.contains(vr) && state != St::Error {
                                assert!(y.is_finite(), "output {vr} = {y} with fmi2OK");
                            }
                        }
                    }
                    (status, None)
                }
                "fmi2GetInteger" => (lib.fmi2GetInteger(c, vr_ptr, n, ints.as_mut_ptr()), None),
                "fmi2GetBoolean" => (lib.fmi2GetBoolean(c, vr_ptr, n, ints.as_mut_ptr()), None),
                "fmi2GetString" => (
                    lib.fmi2GetString(c, vr_ptr, n, [null(); 3].as_mut_ptr()),
                    None,
                ),
                "fmi2SetReal" => {
                    let values = if self.rng.chance(5) {
                        null()
                    } else {
                        reals.as_ptr()
                    };
                    (lib.fmi2SetReal(c, vr_ptr, n, values), None)
                }
                "fmi2SetInteger" => (lib.fmi2SetInteger(c, vr_ptr, n, ints.as_ptr()), None),
                "fmi2SetBoolean" => (lib.fmi2SetBoolean(c, vr_ptr, n, ints.as_ptr()), None),
                "fmi2SetString" => (
                    lib.fmi2SetString(c, vr_ptr, n, [c"x".as_ptr(); 3].as_ptr()),
                    None,
                ),
                "fmi2GetFMUstate" | "fmi2DeSerializeFMUstate" => {
                    let reuse = self.rng.chance(30);
                    let (mut slot, _) = if reuse {
                        self.fmu_state(s, i)
                    } else {
                        (null_mut(), None)
                    };
                    let before = slot;
                    let (status, saved) = if function == "fmi2GetFMUstate" {
                        let status = if self.rng.chance(3) {
                            lib.fmi2GetFMUstate(c, null_mut())
                        } else {
                            lib.fmi2GetFMUstate(c, &mut slot)
                        };
                        (status, shadow)
                    } else {
                        let inst = &s.live[i];
                        let (mut bytes, saved) = match inst.bytes.len() {
                            0 => (
                                (0..self.rng.below(200))
                                    .map(|_| self.rng.next() as u8)
                                    .collect(),
                                None,
                            ),
                            k => inst.bytes[self.rng.below(k)].clone(),
                        };
                        let mut saved = saved;
                        if !bytes.is_empty() && self.rng.chance(20) {
                            let k = self.rng.below(bytes.len());
                            bytes[k] ^= 1 << self.rng.below(8);
                            saved = None;
                        }
                        let cut = if self.rng.chance(10) {
                            self.rng.below(bytes.len() + 1)
                        } else {
                            bytes.len()
                        };
                        let ptr = if null_array {
                            null()
                        } else {
                            bytes.as_ptr().cast()
                        };
                        (
                            lib.fmi2DeSerializeFMUstate(c, ptr, cut, &mut slot),
                            if cut == bytes.len() { saved } else { None },
                        )
                    };
                    let inst = &mut s.live[i];
                    if status == OK {
                        if before.is_null() {
                            inst.states.push((slot, saved));
                            inst.stale_states.retain(|&p| p != slot);
                        } else if let Some(entry) = inst.states.iter_mut().find(|(p, _)| *p == slot)
                        {
                            entry.1 = saved;
                        }
                    }
                    (status, None)
                }
                "fmi2SetFMUstate" => {
                    let (state_ptr, saved) = self.fmu_state(s, i);
                    let live = s.live[i].states.iter().any(|(p, _)| *p == state_ptr);
                    let status = lib.fmi2SetFMUstate(c, state_ptr);
                    if live {
                        assert_eq!(status, OK, "setting a live state of the instance");
                    }
                    (status, if status == OK { Some(saved) } else { None })
                }
                "fmi2FreeFMUstate" => {
                    let (mut state_ptr, _) = self.fmu_state(s, i);
                    let before = state_ptr;
                    let status = lib.fmi2FreeFMUstate(c, &mut state_ptr);
                    let inst = &mut s.live[i];
                    if status == OK && !before.is_null() {
                        assert!(state_ptr.is_null(), "freed state set to NULL");
                        inst.states.retain(|(p, _)| *p != before);
                        inst.stale_states.push(before);
                    }
                    (status, None)
                }
                "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" => {
                    let (state_ptr, saved) = self.fmu_state(s, i);
                    let mut size = 0usize;
                    let status = lib.fmi2SerializedFMUstateSize(c, state_ptr, &mut size);
                    if function == "fmi2SerializedFMUstateSize" || status != OK {
                        (status, None)
                    } else {
                        let wrong = self.rng.chance(10);
                        let mut bytes = vec![0u8; size + usize::from(wrong)];
                        let status = lib.fmi2SerializeFMUstate(
                            c,
                            state_ptr,
                            bytes.as_mut_ptr().cast(),
                            bytes.len(),
                        );
                        if status == OK {
                            s.live[i].bytes.push((bytes, saved));
                            s.live[i].bytes.truncate(8);
                        }
                        (status, None)
                    }
                }
                "fmi2GetDirectionalDerivative" => (
                    lib.fmi2GetDirectionalDerivative(
                        c,
                        vr_ptr,
                        n,
                        vr_ptr,
                        n,
                        reals.as_ptr(),
                        reals.as_mut_ptr(),
                    ),
                    None,
                ),
                "fmi2SetRealInputDerivatives" => (
                    lib.fmi2SetRealInputDerivatives(c, vr_ptr, n, ints.as_ptr(), reals.as_ptr()),
                    None,
                ),
                "fmi2GetRealOutputDerivatives" => (
                    lib.fmi2GetRealOutputDerivatives(
                        c,
                        vr_ptr,
                        n,
                        ints.as_ptr(),
                        reals.as_mut_ptr(),
                    ),
                    None,
                ),
                "fmi2DoStep" => {
                    let (t, h) = (self.time(time), self.step());
                    let status = lib.fmi2DoStep(c, t, h, 1);
                    assert!(
                        status == OK || status == ERROR,
                        "fmi2DoStep returned {status}"
                    );
                    if shadow.is_some() && state == St::StepComplete {
                        let off_time = !(t.is_finite() && (t - time).abs() <= tolerance(time));
                        let bad_h = !(h.is_finite() && h > 0.0);
                        let past_stop = stop.is_some_and(|stop| t + h > stop + tolerance(stop));
                        if off_time || bad_h || past_stop {
                            assert_eq!(
                                status, ERROR,
                                "a step from {t} s by {h} s (expected {time} s, stop {stop:?})"
                            );
                            self.tally.predicted_refusals += 1;
                            self.tally.past_stop += u64::from(past_stop && !off_time && !bad_h);
                        }
                    }
                    if status == OK {
                        let mut last = f64::NAN;
                        assert_eq!(
                            lib.fmi2GetRealStatus(c, LAST_SUCCESSFUL_TIME, &mut last),
                            OK
                        );
                        assert_eq!(last, t + h, "fmi2LastSuccessfulTime after a step");
                        self.tally.steps_ok += 1;
                        let mut y = [0.0; 16];
                        let k = s.outputs.len().min(16);
                        assert_eq!(
                            lib.fmi2GetReal(c, s.outputs.as_ptr(), k, y.as_mut_ptr()),
                            OK
                        );
                        assert!(
                            y[..k].iter().all(|v| v.is_finite()),
                            "non-finite output after an OK step: {y:?}"
                        );
                    }
                    (status, Some(next(St::StepComplete, t + h, stop)))
                }
                "fmi2CancelStep" => (lib.fmi2CancelStep(c), None),
                "fmi2GetStatus" => (lib.fmi2GetStatus(c, self.rng.below(5) as u32, &mut 0), None),
                "fmi2GetRealStatus" => (
                    lib.fmi2GetRealStatus(c, self.rng.below(5) as u32, reals.as_mut_ptr()),
                    None,
                ),
                "fmi2GetIntegerStatus" => (
                    lib.fmi2GetIntegerStatus(c, self.rng.below(5) as u32, ints.as_mut_ptr()),
                    None,
                ),
                "fmi2GetBooleanStatus" => (
                    lib.fmi2GetBooleanStatus(c, self.rng.below(5) as u32, ints.as_mut_ptr()),
                    None,
                ),
                "fmi2GetStringStatus" => (
                    lib.fmi2GetStringStatus(c, self.rng.below(5) as u32, &mut null()),
                    None,
                ),
                "fmi2EnterEventMode" => (lib.fmi2EnterEventMode(c), None),
                "fmi2NewDiscreteStates" => (
                    lib.fmi2NewDiscreteStates(c, &mut binding::fmi2EventInfo::default()),
                    None,
                ),
                "fmi2EnterContinuousTimeMode" => (lib.fmi2EnterContinuousTimeMode(c), None),
                "fmi2CompletedIntegratorStep" => {
                    (lib.fmi2CompletedIntegratorStep(c, 1, &mut 0, &mut 0), None)
                }
                "fmi2SetTime" => (lib.fmi2SetTime(c, self.value()), None),
                "fmi2SetContinuousStates" => {
                    (lib.fmi2SetContinuousStates(c, reals.as_ptr(), n), None)
                }
                "fmi2GetDerivatives" => (lib.fmi2GetDerivatives(c, reals.as_mut_ptr(), n), None),
                "fmi2GetEventIndicators" => {
                    (lib.fmi2GetEventIndicators(c, reals.as_mut_ptr(), n), None)
                }
                "fmi2GetContinuousStates" => {
                    (lib.fmi2GetContinuousStates(c, reals.as_mut_ptr(), n), None)
                }
                "fmi2GetNominalsOfContinuousStates" => (
                    lib.fmi2GetNominalsOfContinuousStates(c, reals.as_mut_ptr(), n),
                    None,
                ),
                other => panic!("no call for {other}"),
            };
            (status, update)
        }
    }
}

impl Fuzzer {
    /// The twin check of the module docs on instance `i`, shadowed as `shadow` (step
    /// complete): the original takes the step as a call of the run, the twin as the
    /// oracle's.
    fn twin_check(&mut self, s: &mut Subject, i: usize, shadow: (St, f64, Option<f64>)) {
        let (_, time, stop) = shadow;
        let c = s.live[i].c;
        let lib = &s.host.lib;
        let name = format!("twin-{}-{}", s.id, s.made);
        s.made += 1;
        // Half the time, where a stop time is set, a step that passes it.
        let h = match stop {
            Some(stop) if self.rng.chance(50) => stop - time + 1e-3 * (1.0 + self.rng.unit()),
            _ => 10f64.powf(-6.0 + 4.0 * self.rng.unit()),
        };
        // SAFETY: `c` is live, `twin` is live from its instantiation to its free; every
        // array holds what is passed with it; the FMU states are this library's own.
        let (status, twin_status) = unsafe {
            let mut state = null_mut();
            assert_eq!(lib.fmi2GetFMUstate(c, &mut state), OK);
            let mut size = 0usize;
            assert_eq!(lib.fmi2SerializedFMUstateSize(c, state, &mut size), OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size),
                OK
            );
            assert_eq!(lib.fmi2FreeFMUstate(c, &mut state), OK);
            let twin = s.host.instantiate(&name);
            assert!(!twin.is_null(), "twin instantiate");
            let mut restored = null_mut();
            assert_eq!(
                lib.fmi2DeSerializeFMUstate(twin, bytes.as_ptr().cast(), size, &mut restored),
                OK
            );
            assert_eq!(lib.fmi2SetFMUstate(twin, restored), OK);
            let status = lib.fmi2DoStep(c, time, h, 1);
            let twin_status = lib.fmi2DoStep(twin, time, h, 1);
            // Every output; after an OK step also fmi2LastSuccessfulTime (not allowed in
            // the error state a refused step leaves).
            let read = |c| {
                let mut y = vec![0.0; s.outputs.len()];
                assert_eq!(
                    lib.fmi2GetReal(c, s.outputs.as_ptr(), y.len(), y.as_mut_ptr()),
                    OK
                );
                if status == OK {
                    let mut last = f64::NAN;
                    assert_eq!(
                        lib.fmi2GetRealStatus(c, LAST_SUCCESSFUL_TIME, &mut last),
                        OK
                    );
                    y.push(last);
                }
                y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            };
            assert!(
                status == twin_status && read(c) == read(twin),
                "{}: the deserialized twin and the original differ after a step from {time} s \
                 by {h} s (stop {stop:?}): statuses {status}, {twin_status}",
                s.id
            );
            lib.fmi2FreeInstance(twin);
            (status, twin_status)
        };
        forget_logs(&name);
        assert_eq!(status, twin_status);
        if stop.is_some_and(|stop| time + h > stop + tolerance(stop)) {
            assert_eq!(status, ERROR, "a step past the stop time {stop:?}");
            self.tally.predicted_refusals += 1;
            self.tally.past_stop += 1;
        }
        self.record(status, "fmi2DoStep");
        self.tally.visits[St::StepComplete.column()] += 1;
        self.tally.twins += 1;
        s.live[i].shadow = Some(if status == OK {
            self.tally.steps_ok += 1;
            (St::StepComplete, time + h, stop)
        } else {
            (St::Error, time, stop)
        });
    }
}

/// The FMU's tolerance on communication points and the stop time (relative 1e-9).
fn tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// `fmi2LastSuccessfulTime`.
const LAST_SUCCESSFUL_TIME: binding::fmi2StatusKind =
    binding::fmi2StatusKind_fmi2LastSuccessfulTime;

/// Runs `budget` random calls from `seed` over both packaged FMUs; panics at the first
/// broken property.
pub fn run(seed: u64, budget: u64) -> Tally {
    let mut subjects = [Subject::new("fmu_plant"), Subject::new("fmu_controller")];
    let mut fuzzer = Fuzzer {
        rng: Rng(seed),
        tally: Tally::default(),
        careful: false,
    };
    while fuzzer.tally.calls < budget {
        let k = fuzzer.rng.below(subjects.len());
        fuzzer.call(&mut subjects[k]);
    }
    for s in &mut subjects {
        for inst in s.live.drain(..) {
            // SAFETY: live instance, freed once.
            unsafe { s.host.lib.fmi2FreeInstance(inst.c) };
            forget_logs(&inst.name);
        }
    }
    fuzzer.tally
}
