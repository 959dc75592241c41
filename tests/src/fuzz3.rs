//! A seeded fuzzer over the interfaces the first fuzzer ([`crate::fuzz`], FMI 2.0
//! Co-Simulation) does not drive: FMI 3.0 Co-Simulation (both FMUs), FMI 3.0 Model
//! Exchange and FMI 2.0 Model Exchange (the plant), through the libraries' raw C
//! functions as `fmi-sys` binds them. Random calls with valid and hostile arguments
//! (NaN, ±∞, huge states and times, wrong vector lengths, unknown value references,
//! NULL outputs, freed FMU states), one instance at a time.
//!
//! The oracle shadows the state machine with the standards' tables, transcribed here
//! from FMI 2.0.5 §3.2.3 and FMI 3.0.2 §2.3, §3.2, §4.2 independently of
//! `fmi_export::instance`: a call the table does not allow in the shadowed state must
//! return `…Error`; an allowed call must not be refused as an illegal call sequence;
//! no call returns `Warning`, `Pending` or `Fatal`; an `OK` derivative, state or
//! output vector is finite; and the process survives. It counts the (function, state)
//! pairs it visited: every pair of the tables is reached in a long enough run.

use crate::fuzz::Rng;
use crate::host::HOSTILE;
use fmi::fmi2::binding::{self as b2, Fmi2Binding};
use fmi::fmi3::binding::{self as b3, Fmi3Binding};
use fmi::traits::FmiImport;
use std::collections::BTreeSet;
use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

/// The shadowed states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum St {
    /// Instantiated.
    Instantiated,
    /// Initialization Mode.
    Init,
    /// Step Mode / stepComplete.
    Step,
    /// Event Mode.
    Event,
    /// Continuous-Time Mode.
    Continuous,
    /// Terminated.
    Terminated,
    /// FMI 2.0's error.
    Error,
}

/// The interface under test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// FMI 3.0 Co-Simulation.
    Fmi3Cs,
    /// FMI 3.0 Model Exchange.
    Fmi3Me,
    /// FMI 2.0 Model Exchange.
    Fmi2Me,
}

/// The functions the fuzzer calls, by their FMI 3.0 name (FMI 2.0 Model Exchange: the
/// function of the same meaning).
pub const FUNCTIONS: [&str; 24] = [
    "SetDebugLogging",
    "EnterInitializationMode",
    "ExitInitializationMode",
    "Terminate",
    "Reset",
    "GetFloat64",
    "SetFloat64",
    "GetInt32",
    "SetInt32",
    "GetFMUState+SetFMUState",
    "SerializeFMUState+Deserialize",
    "DoStep",
    "EnterEventMode",
    "UpdateDiscreteStates",
    "EnterContinuousTimeMode",
    "CompletedIntegratorStep",
    "SetTime",
    "SetContinuousStates",
    "GetContinuousStateDerivatives",
    "GetContinuousStates",
    "GetNominalsOfContinuousStates",
    "GetEventIndicators",
    "EnterStepMode",
    "GetDirectionalDerivative",
];

/// Whether the standard's table allows `function` in `state` for `kind` (transcribed
/// from the standards' text; the numbered conditions of FMI 2.0 count as allowed, the
/// per-variable rules are left to the FMU).
pub fn allowed(kind: Kind, function: &str, state: St) -> bool {
    use St::*;
    let any = true;
    let running = match kind {
        Kind::Fmi3Cs => state == Step,
        _ => matches!(state, Event | Continuous),
    };
    let me = kind != Kind::Fmi3Cs;
    let fmi2 = kind == Kind::Fmi2Me;
    match function {
        "SetDebugLogging"
        | "Reset"
        | "GetFMUState+SetFMUState"
        | "SerializeFMUState+Deserialize" => any,
        "EnterInitializationMode" => state == Instantiated,
        "ExitInitializationMode" => state == Init,
        "Terminate" => running,
        "GetFloat64" | "GetInt32" => !(fmi2 && state == Instantiated),
        "SetFloat64" => matches!(state, Instantiated | Init | Step | Event | Continuous),
        "SetInt32" => matches!(state, Instantiated | Init | Step | Event),
        "DoStep" => kind == Kind::Fmi3Cs && state == Step,
        "EnterEventMode" => me && (state == Continuous || (fmi2 && state == Event)),
        "UpdateDiscreteStates" | "EnterContinuousTimeMode" => me && state == Event,
        "CompletedIntegratorStep" | "SetTime" | "SetContinuousStates" => me && state == Continuous,
        "GetContinuousStateDerivatives" | "GetContinuousStates" => me && state != Instantiated,
        "GetNominalsOfContinuousStates" => me && (fmi2 || state != Instantiated),
        "GetEventIndicators" => {
            me && if fmi2 {
                state != Instantiated
            } else {
                matches!(state, Init | Event | Continuous)
            }
        }
        "EnterStepMode" => false,
        "GetDirectionalDerivative" => state != Instantiated,
        _ => false,
    }
}

/// The states of `kind`'s table.
pub fn states(kind: Kind) -> &'static [St] {
    use St::*;
    match kind {
        Kind::Fmi3Cs => &[Instantiated, Init, Step, Terminated],
        Kind::Fmi3Me => &[Instantiated, Init, Event, Continuous, Terminated],
        Kind::Fmi2Me => &[Instantiated, Init, Event, Continuous, Terminated, Error],
    }
}

static LINES: Mutex<Vec<String>> = Mutex::new(Vec::new());

unsafe extern "C" fn log3(
    _: *mut c_void,
    _: b3::fmi3Status,
    _: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes a NUL-terminated message.
    let m = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    LINES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .push(m);
}

fn take_lines() -> Vec<String> {
    std::mem::take(
        &mut *LINES
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner),
    )
}

/// Draws for this fuzzer beside those of [`crate::fuzz`]'s generator.
trait Draw {
    /// A real: mostly tame, sometimes hostile.
    fn real(&mut self) -> f64;
}

impl Draw for Rng {
    fn real(&mut self) -> f64 {
        if self.chance(15) {
            HOSTILE[self.below(HOSTILE.len())]
        } else {
            (self.below(2001) as f64 - 1000.0) / 100.0
        }
    }
}

/// What a run saw.
#[derive(Debug, Default)]
pub struct Tally {
    /// Calls made.
    pub calls: u64,
    /// Calls that returned OK.
    pub ok: u64,
    /// Calls that returned Error.
    pub error: u64,
    /// Calls refused because the table forbids them in the shadowed state.
    pub refused_by_table: u64,
    /// (function, state) pairs visited.
    pub pairs: BTreeSet<(&'static str, St)>,
}

enum Api {
    Fmi2(Box<Fmi2Binding>, Box<fmi::fmi2::CallbackFunctions>),
    Fmi3(Box<Fmi3Binding>),
}

/// One library under one interface, with the value references the calls use.
struct Target {
    kind: Kind,
    api: Api,
    token: CString,
    /// A Real input (`F`), a Real output, an Integer parameter (`disturbance`/`law`).
    real_in: u32,
    real_out: u32,
    int_param: u32,
    states: usize,
}

const S_OK: i32 = 0;
const S_DISCARD: i32 = 2;
const S_ERROR: i32 = 3;

impl Target {
    fn instantiate(&self) -> *mut c_void {
        let name = c"fuzz3";
        // SAFETY: valid strings; the callbacks outlive the instance.
        unsafe {
            match (&self.api, self.kind) {
                (Api::Fmi3(l), Kind::Fmi3Cs) => l.fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    self.token.as_ptr(),
                    c"".as_ptr(),
                    false,
                    true,
                    false,
                    false,
                    null(),
                    0,
                    null_mut(),
                    Some(log3),
                    None,
                ),
                (Api::Fmi3(l), _) => l.fmi3InstantiateModelExchange(
                    name.as_ptr(),
                    self.token.as_ptr(),
                    c"".as_ptr(),
                    false,
                    true,
                    null_mut(),
                    Some(log3),
                ),
                (Api::Fmi2(l, cb), _) => l.fmi2Instantiate(
                    name.as_ptr(),
                    b2::fmi2Type_fmi2ModelExchange,
                    self.token.as_ptr(),
                    c"".as_ptr(),
                    &**cb as *const _ as _,
                    0,
                    1,
                ),
            }
        }
    }

    fn free(&self, c: *mut c_void) {
        // SAFETY: `c` is live.
        unsafe {
            match &self.api {
                Api::Fmi3(l) => l.fmi3FreeInstance(c),
                Api::Fmi2(l, _) => l.fmi2FreeInstance(c),
            }
        }
    }
}

/// Runs `budget` calls of seed `seed` on `kind` of model `id`.
pub fn run(id: &str, kind: Kind, seed: u64, budget: u64) -> Tally {
    let target = match kind {
        Kind::Fmi2Me => {
            let fmu = master::import(id);
            let lib = fmu.binding(id).expect("load");
            crate::host::capture_logs();
            Target {
                kind,
                token: CString::new(fmu.model_description().guid.clone()).unwrap(),
                real_in: master::vr(&fmu, "F"),
                real_out: master::vr(&fmu, "d1"),
                int_param: master::vr(&fmu, "disturbance"),
                states: 4,
                api: Api::Fmi2(Box::new(lib), Box::default()),
            }
        }
        _ => {
            let fmu = master::fmi3::import3(id);
            let lib = fmu.binding(id).expect("load");
            let plant = id == "fmu_plant";
            let vr = |n| master::fmi3::vr3(&fmu, n);
            Target {
                kind,
                token: CString::new(fmu.model_description().instantiation_token.clone()).unwrap(),
                real_in: vr(if plant { "F" } else { "x" }),
                real_out: vr(if plant { "d1" } else { "F" }),
                int_param: vr(if plant { "disturbance" } else { "law" }),
                states: if plant { 4 } else { 0 },
                api: Api::Fmi3(Box::new(lib)),
            }
        }
    };
    let mut rng = Rng(seed);
    let mut tally = Tally::default();
    let mut c = target.instantiate();
    assert!(
        !c.is_null(),
        "{kind:?}: instantiation failed: {:?}",
        take_lines()
    );
    let mut state = St::Instantiated;
    let mut time = 0.0_f64;
    for _ in 0..budget {
        // Now and then a fresh instance, so that the early states keep being visited.
        if rng.chance(2) || matches!(state, St::Terminated | St::Error) && rng.chance(20) {
            target.free(c);
            c = target.instantiate();
            assert!(!c.is_null());
            state = St::Instantiated;
            time = 0.0;
        }
        // A quarter of the calls in the early states move on; of the rest, half are
        // allowed ones, so that the deeper states are reached and stayed in, and half
        // any function.
        let progress = match state {
            St::Instantiated => Some("EnterInitializationMode"),
            St::Init => Some("ExitInitializationMode"),
            St::Event => Some("EnterContinuousTimeMode"),
            _ => None,
        };
        let function = if let Some(next) = progress.filter(|_| rng.chance(25)) {
            next
        } else if rng.chance(50) {
            let fine: Vec<&str> = FUNCTIONS
                .iter()
                .copied()
                .filter(|f| allowed(kind, f, state))
                .collect();
            fine[rng.below(fine.len())]
        } else {
            FUNCTIONS[rng.below(FUNCTIONS.len())]
        };
        take_lines();
        let (status, outcome) = call(&target, c, function, &mut rng, time);
        let lines = take_lines();
        tally.calls += 1;
        tally.pairs.insert((function, state));
        let allowed = allowed(kind, function, state);
        assert!(
            matches!(status, S_OK | S_ERROR | S_DISCARD),
            "{kind:?} {function} in {state:?}: status {status}"
        );
        if !allowed {
            assert_eq!(
                status, S_ERROR,
                "{kind:?}: {function} in {state:?} is not allowed, returned {status}"
            );
            tally.refused_by_table += 1;
        } else if status == S_ERROR && matches!(kind, Kind::Fmi3Cs | Kind::Fmi3Me) {
            // FMI 3.0 logs through our callback: an allowed call is never an illegal sequence.
            assert!(
                !lines.iter().any(|l| l.contains("illegal call sequence")),
                "{kind:?}: {function} in {state:?} is allowed: {lines:?}"
            );
        }
        match status {
            S_OK => {
                tally.ok += 1;
                if let Some(values) = outcome.values {
                    assert!(
                        values.iter().all(|v| v.is_finite()),
                        "{kind:?} {function}: {values:?} with OK"
                    );
                }
                state = match function {
                    "EnterInitializationMode" => St::Init,
                    "ExitInitializationMode" if kind == Kind::Fmi3Cs => St::Step,
                    "ExitInitializationMode" => St::Event,
                    "Terminate" => St::Terminated,
                    "Reset" => {
                        time = 0.0;
                        St::Instantiated
                    }
                    "EnterEventMode" => St::Event,
                    "EnterContinuousTimeMode" => St::Continuous,
                    _ => state,
                };
                if let Some(t) = outcome.time {
                    time = t;
                }
            }
            S_ERROR => {
                tally.error += 1;
                state = if kind == Kind::Fmi2Me {
                    St::Error
                } else {
                    St::Terminated
                };
            }
            _ => {}
        }
    }
    target.free(c);
    tally
}

/// What a call produced beside its status.
#[derive(Default)]
struct Outcome {
    /// The values an `OK` read returned (must be finite).
    values: Option<Vec<f64>>,
    /// The new time after an `OK` step or `SetTime`.
    time: Option<f64>,
}

fn call(t: &Target, c: *mut c_void, function: &str, rng: &mut Rng, time: f64) -> (i32, Outcome) {
    let mut out = Outcome::default();
    let n = t.states;
    // A vector length: mostly right, sometimes wrong.
    let len = if rng.chance(90) { n } else { rng.below(6) };
    let mut buffer = vec![0.0_f64; 8];
    let vr_real = if rng.chance(95) { t.real_in } else { 9999 };
    let value = rng.real();
    let int_value = if rng.chance(90) {
        1 + rng.below(2) as i32
    } else {
        [0, -1, 99, i32::MAX][rng.below(4)]
    };
    let null_out = rng.chance(3);
    // SAFETY (every arm): `c` is a live instance of `t`; each array holds what its
    // length says (or is the NULL under test with a length the FMU must refuse).
    let status = unsafe {
        match &t.api {
            Api::Fmi3(l) => {
                (match function {
                    "SetDebugLogging" => {
                        let cats = [c"logCalls".as_ptr()];
                        l.fmi3SetDebugLogging(c, rng.chance(50), 1, cats.as_ptr())
                    }
                    "EnterInitializationMode" => {
                        l.fmi3EnterInitializationMode(c, false, 0.0, 0.0, rng.chance(50), 1e6)
                    }
                    "ExitInitializationMode" => l.fmi3ExitInitializationMode(c),
                    "Terminate" => l.fmi3Terminate(c),
                    "Reset" => l.fmi3Reset(c),
                    "GetFloat64" => {
                        let s = l.fmi3GetFloat64(c, &t.real_out, 1, buffer.as_mut_ptr(), 1);
                        out.values = Some(buffer[..1].to_vec());
                        s
                    }
                    "SetFloat64" => l.fmi3SetFloat64(c, &vr_real, 1, &value, 1),
                    "GetInt32" => {
                        let mut i = 0;
                        l.fmi3GetInt32(c, &t.int_param, 1, &mut i, 1)
                    }
                    "SetInt32" => l.fmi3SetInt32(c, &t.int_param, 1, &int_value, 1),
                    "GetFMUState+SetFMUState" => {
                        let mut s = null_mut();
                        let a = l.fmi3GetFMUState(c, &mut s);
                        if a != 0 {
                            return (a as i32, out);
                        }
                        let b = l.fmi3SetFMUState(c, s);
                        l.fmi3FreeFMUState(c, &mut s);
                        b
                    }
                    "SerializeFMUState+Deserialize" => {
                        let mut s = null_mut();
                        if l.fmi3GetFMUState(c, &mut s) != 0 {
                            return (S_ERROR, out);
                        }
                        let mut size = 0;
                        l.fmi3SerializedFMUStateSize(c, s, &mut size);
                        let mut bytes = vec![0u8; size];
                        l.fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size);
                        if rng.chance(30) && size > 0 {
                            let i = rng.below(size);
                            bytes[i] ^= 0x5a;
                        }
                        let mut back = null_mut();
                        let r = l.fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut back);
                        l.fmi3FreeFMUState(c, &mut s);
                        l.fmi3FreeFMUState(c, &mut back);
                        r
                    }
                    "DoStep" => {
                        let h = if rng.chance(90) { 1e-3 } else { rng.real() };
                        let at = if rng.chance(90) {
                            time
                        } else {
                            time + rng.real()
                        };
                        let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
                        let last_ptr: *mut f64 = if null_out { null_mut() } else { &mut last };
                        let s =
                            l.fmi3DoStep(c, at, h, true, &mut e, &mut term, &mut early, last_ptr);
                        if s == 0 {
                            out.time = Some(last);
                            assert!(
                                !e && !term && !early && last == at + h,
                                "step outputs {e} {term} {early} {last}"
                            );
                        }
                        s
                    }
                    "EnterEventMode" => l.fmi3EnterEventMode(c),
                    "UpdateDiscreteStates" => {
                        let mut f = [true; 5];
                        let mut next = f64::NAN;
                        let p: *mut bool = if null_out { null_mut() } else { &mut f[0] };
                        l.fmi3UpdateDiscreteStates(
                            c, p, &mut f[1], &mut f[2], &mut f[3], &mut f[4], &mut next,
                        )
                    }
                    "EnterContinuousTimeMode" => l.fmi3EnterContinuousTimeMode(c),
                    "CompletedIntegratorStep" => {
                        let (mut e, mut term) = (true, true);
                        let s = l.fmi3CompletedIntegratorStep(c, true, &mut e, &mut term);
                        assert!(s != 0 || (!e && !term));
                        s
                    }
                    "SetTime" => {
                        let tt = if rng.chance(90) { time + 1e-3 } else { value };
                        l.fmi3SetTime(c, tt)
                    }
                    "SetContinuousStates" => {
                        for b in buffer.iter_mut() {
                            *b = rng.real() / 10.0;
                        }
                        l.fmi3SetContinuousStates(c, buffer.as_ptr(), len)
                    }
                    "GetContinuousStateDerivatives" => {
                        let s = l.fmi3GetContinuousStateDerivatives(c, buffer.as_mut_ptr(), len);
                        out.values = Some(buffer[..len].to_vec());
                        s
                    }
                    "GetContinuousStates" => {
                        let s = l.fmi3GetContinuousStates(c, buffer.as_mut_ptr(), len);
                        out.values = Some(buffer[..len].to_vec());
                        s
                    }
                    "GetNominalsOfContinuousStates" => {
                        l.fmi3GetNominalsOfContinuousStates(c, buffer.as_mut_ptr(), len)
                    }
                    "GetEventIndicators" => {
                        l.fmi3GetEventIndicators(c, buffer.as_mut_ptr(), rng.below(2))
                    }
                    "EnterStepMode" => l.fmi3EnterStepMode(c),
                    "GetDirectionalDerivative" => l.fmi3GetDirectionalDerivative(
                        c,
                        &t.real_out,
                        1,
                        &t.real_in,
                        1,
                        &1.0,
                        1,
                        buffer.as_mut_ptr(),
                        1,
                    ),
                    _ => unreachable!("{function}"),
                }) as i32
            }
            Api::Fmi2(l, _) => {
                (match function {
                    "SetDebugLogging" => {
                        let cats = [c"logCalls".as_ptr()];
                        l.fmi2SetDebugLogging(c, i32::from(rng.chance(50)), 1, cats.as_ptr())
                    }
                    "EnterInitializationMode" => {
                        let s = l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
                        if s != 0 {
                            return (s as i32, out);
                        }
                        l.fmi2EnterInitializationMode(c)
                    }
                    "ExitInitializationMode" => l.fmi2ExitInitializationMode(c),
                    "Terminate" => l.fmi2Terminate(c),
                    "Reset" => l.fmi2Reset(c),
                    "GetFloat64" => {
                        let s = l.fmi2GetReal(c, &t.real_out, 1, buffer.as_mut_ptr());
                        out.values = Some(buffer[..1].to_vec());
                        s
                    }
                    "SetFloat64" => l.fmi2SetReal(c, &vr_real, 1, &value),
                    "GetInt32" => {
                        let mut i = 0;
                        l.fmi2GetInteger(c, &t.int_param, 1, &mut i)
                    }
                    "SetInt32" => l.fmi2SetInteger(c, &t.int_param, 1, &int_value),
                    "GetFMUState+SetFMUState" => {
                        let mut s = null_mut();
                        let a = l.fmi2GetFMUstate(c, &mut s);
                        if a != 0 {
                            return (a as i32, out);
                        }
                        let b = l.fmi2SetFMUstate(c, s);
                        l.fmi2FreeFMUstate(c, &mut s);
                        b
                    }
                    "SerializeFMUState+Deserialize" => {
                        let mut s = null_mut();
                        if l.fmi2GetFMUstate(c, &mut s) != 0 {
                            return (S_ERROR, out);
                        }
                        let mut size = 0;
                        l.fmi2SerializedFMUstateSize(c, s, &mut size);
                        let mut bytes = vec![0 as c_char; size];
                        l.fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), size);
                        let mut back = null_mut();
                        let r = l.fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut back);
                        l.fmi2FreeFMUstate(c, &mut s);
                        l.fmi2FreeFMUstate(c, &mut back);
                        r
                    }
                    "DoStep" => l.fmi2DoStep(c, time, 1e-3, 1),
                    "EnterEventMode" => l.fmi2EnterEventMode(c),
                    "UpdateDiscreteStates" => {
                        let mut info = std::mem::zeroed::<b2::fmi2EventInfo>();
                        let p: *mut b2::fmi2EventInfo =
                            if null_out { null_mut() } else { &mut info };
                        l.fmi2NewDiscreteStates(c, p)
                    }
                    "EnterContinuousTimeMode" => l.fmi2EnterContinuousTimeMode(c),
                    "CompletedIntegratorStep" => {
                        let (mut e, mut term) = (1, 1);
                        let s = l.fmi2CompletedIntegratorStep(c, 1, &mut e, &mut term);
                        assert!(s != 0 || (e == 0 && term == 0));
                        s
                    }
                    "SetTime" => l.fmi2SetTime(c, if rng.chance(90) { time + 1e-3 } else { value }),
                    "SetContinuousStates" => {
                        for b in buffer.iter_mut() {
                            *b = rng.real() / 10.0;
                        }
                        l.fmi2SetContinuousStates(c, buffer.as_ptr(), len)
                    }
                    "GetContinuousStateDerivatives" => {
                        let s = l.fmi2GetDerivatives(c, buffer.as_mut_ptr(), len);
                        out.values = Some(buffer[..len].to_vec());
                        s
                    }
                    "GetContinuousStates" => {
                        let s = l.fmi2GetContinuousStates(c, buffer.as_mut_ptr(), len);
                        out.values = Some(buffer[..len].to_vec());
                        s
                    }
                    "GetNominalsOfContinuousStates" => {
                        l.fmi2GetNominalsOfContinuousStates(c, buffer.as_mut_ptr(), len)
                    }
                    "GetEventIndicators" => {
                        l.fmi2GetEventIndicators(c, buffer.as_mut_ptr(), rng.below(2))
                    }
                    // FMI 2.0 has no Step Mode: the closest unsupported call.
                    "EnterStepMode" => l.fmi2CancelStep(c),
                    "GetDirectionalDerivative" => l.fmi2GetDirectionalDerivative(
                        c,
                        &t.real_out,
                        1,
                        &t.real_in,
                        1,
                        &1.0,
                        buffer.as_mut_ptr(),
                    ),
                    _ => unreachable!("{function}"),
                }) as i32
            }
        }
    };
    (status, out)
}
