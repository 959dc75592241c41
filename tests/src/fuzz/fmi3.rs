//! FMI 3.0's side of the fuzzer ([`super`]; the engine: [`super::engine`]):
//! Co-Simulation (both FMUs) and Model Exchange (the plant), the functions of
//! [`FUNCTIONS`] with arguments from valid and hostile sets (NaN, ±∞, huge states and
//! times, wrong vector lengths, unknown value references, NULL outputs, corrupted
//! serialized states), the table transcribed below.

use super::engine::{Api, Called, ERROR, Fuzzer, Inst, Kind, OK, St};
use crate::host::HOSTILE;
use fmi::fmi3::binding::{self as b3, Fmi3Binding};
use fmi::fmi3::import::Fmi3Import;
use fmi::traits::FmiImport;
use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};

/// The stop time `fmi3EnterInitializationMode` sets when it sets one.
const STOP: f64 = 1e6;

/// The functions the fuzzer calls, by their FMI 3.0 name (two names: the pair in one
/// call).
pub(crate) const FUNCTIONS: [&str; 24] = [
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

/// Whether FMI 3.0's table allows `function` in `state` for `kind` (transcribed from the
/// standard's text, FMI 3.0.2 §2.3, §3.2, §4.2; the per-variable rules are left to the
/// FMU).
fn allowed(kind: Kind, function: &str, state: St) -> bool {
    use St::*;
    let any = true;
    let running = match kind {
        Kind::Fmi3Cs => state == Step,
        _ => matches!(state, Event | Continuous),
    };
    let me = kind != Kind::Fmi3Cs;
    match function {
        "SetDebugLogging"
        | "Reset"
        | "GetFMUState+SetFMUState"
        | "SerializeFMUState+Deserialize" => any,
        "EnterInitializationMode" => state == Instantiated,
        "ExitInitializationMode" => state == Init,
        "Terminate" => running,
        "GetFloat64" | "GetInt32" => true,
        "SetFloat64" => matches!(state, Instantiated | Init | Step | Event | Continuous),
        "SetInt32" => matches!(state, Instantiated | Init | Step | Event),
        "DoStep" => kind == Kind::Fmi3Cs && state == Step,
        "EnterEventMode" => me && state == Continuous,
        "UpdateDiscreteStates" | "EnterContinuousTimeMode" => me && state == Event,
        "CompletedIntegratorStep" | "SetTime" | "SetContinuousStates" => me && state == Continuous,
        "GetContinuousStateDerivatives" | "GetContinuousStates" => me && state != Instantiated,
        "GetNominalsOfContinuousStates" => me && state != Instantiated,
        "GetEventIndicators" => me && matches!(state, Init | Event | Continuous),
        "EnterStepMode" => false,
        "GetDirectionalDerivative" => state != Instantiated,
        _ => false,
    }
}

thread_local! {
    /// What the FMUs logged on this thread (the callback runs inside the call).
    static LINES: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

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
    LINES.with(|l| l.borrow_mut().push(m));
}

/// A real: tame (−10 … 10 in steps of 0.01), and when not careful sometimes hostile.
fn real(fz: &mut Fuzzer) -> f64 {
    let rng = &mut fz.rng;
    if !fz.careful && rng.chance(15) {
        HOSTILE[rng.below(HOSTILE.len())]
    } else {
        (rng.below(2001) as f64 - 1000.0) / 100.0
    }
}

/// One FMU's library under FMI 3.0, with the value references the calls use.
pub(crate) struct Fmi3 {
    kind: Kind,
    _fmu: Fmi3Import,
    lib: Fmi3Binding,
    token: CString,
    /// A Float64 input (`F`; the controller's `x`), a Float64 output, an Int32
    /// parameter (`disturbance`; the controller's `law`), every Float64 output.
    real_in: u32,
    real_out: u32,
    int_param: u32,
    outputs: Vec<u32>,
    /// The number of continuous states.
    states: usize,
}

/// What a call produced beside its status.
#[derive(Default)]
struct Outcome {
    /// The values an OK read returned (must be finite).
    values: Option<Vec<f64>>,
    /// The time after an OK step.
    time: Option<f64>,
    /// The stop time an OK `fmi3EnterInitializationMode` set.
    stop: Option<f64>,
    /// A step's communication point and size.
    step: Option<(f64, f64)>,
}

impl Fmi3 {
    pub(crate) fn new(id: &str, kind: Kind) -> Self {
        let fmu = master::fmi3::import3(id);
        let lib = fmu.binding(id).expect("load");
        let plant = id == "fmu_plant";
        let vr = |n| master::fmi3::vr3(&fmu, n);
        // The outputs by the FMI 2.0 description's names (the two share one table).
        let fmi2 = master::import(id);
        let outputs = fmi2
            .model_description()
            .get_model_variables()
            .filter(|v| v.causality == fmi::schema::fmi2::Causality::Output)
            .map(|v| vr(&v.name))
            .collect();
        Self {
            kind,
            token: CString::new(fmu.model_description().instantiation_token.clone()).unwrap(),
            real_in: vr(if plant { "F" } else { "x" }),
            real_out: vr(if plant { "d1" } else { "F" }),
            int_param: vr(if plant { "disturbance" } else { "law" }),
            outputs,
            states: if plant { 4 } else { 0 },
            lib,
            _fmu: fmu,
        }
    }

    /// `function` on `c` at shadowed time `time`.
    fn call(&self, fz: &mut Fuzzer, c: *mut c_void, function: &str, time: f64) -> (i32, Outcome) {
        let mut out = Outcome::default();
        let n = self.states;
        // A vector length: mostly right, sometimes wrong.
        let len = if fz.careful || fz.rng.chance(90) {
            n
        } else {
            fz.rng.below(6)
        };
        let mut buffer = vec![0.0_f64; 8];
        let vr_real = if fz.careful || fz.rng.chance(95) {
            self.real_in
        } else {
            9999
        };
        let value = real(fz);
        let int_value = if fz.careful || fz.rng.chance(90) {
            1 + fz.rng.below(2) as i32
        } else {
            [0, -1, 99, i32::MAX][fz.rng.below(4)]
        };
        let null_out = !fz.careful && fz.rng.chance(3);
        let l = &self.lib;
        // SAFETY (every arm): `c` is a live instance of this library; each array holds
        // what its length says (or is the NULL under test with a length the FMU must
        // refuse).
        let status = unsafe {
            (match function {
                "SetDebugLogging" => {
                    let cats = [c"logCalls".as_ptr()];
                    l.fmi3SetDebugLogging(c, fz.rng.chance(50), 1, cats.as_ptr())
                }
                "EnterInitializationMode" => {
                    let defined = fz.rng.chance(50);
                    out.stop = defined.then_some(STOP);
                    l.fmi3EnterInitializationMode(c, false, 0.0, 0.0, defined, STOP)
                }
                "ExitInitializationMode" => l.fmi3ExitInitializationMode(c),
                "Terminate" => l.fmi3Terminate(c),
                "Reset" => l.fmi3Reset(c),
                "GetFloat64" => {
                    let s = l.fmi3GetFloat64(c, &self.real_out, 1, buffer.as_mut_ptr(), 1);
                    out.values = Some(buffer[..1].to_vec());
                    s
                }
                "SetFloat64" => l.fmi3SetFloat64(c, &vr_real, 1, &value, 1),
                "GetInt32" => {
                    let mut i = 0;
                    l.fmi3GetInt32(c, &self.int_param, 1, &mut i, 1)
                }
                "SetInt32" => l.fmi3SetInt32(c, &self.int_param, 1, &int_value, 1),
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
                        return (ERROR, out);
                    }
                    let mut size = 0;
                    l.fmi3SerializedFMUStateSize(c, s, &mut size);
                    let mut bytes = vec![0u8; size];
                    l.fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size);
                    if !fz.careful && fz.rng.chance(30) && size > 0 {
                        let i = fz.rng.below(size);
                        bytes[i] ^= 0x5a;
                    }
                    let mut back = null_mut();
                    let r = l.fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut back);
                    l.fmi3FreeFMUState(c, &mut s);
                    l.fmi3FreeFMUState(c, &mut back);
                    r
                }
                "DoStep" => {
                    let h = if fz.careful || fz.rng.chance(90) {
                        1e-3
                    } else {
                        real(fz)
                    };
                    let at = if fz.careful || fz.rng.chance(90) {
                        time
                    } else {
                        time + real(fz)
                    };
                    out.step = Some((at, h));
                    let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
                    let last_ptr: *mut f64 = if null_out { null_mut() } else { &mut last };
                    let s = l.fmi3DoStep(c, at, h, true, &mut e, &mut term, &mut early, last_ptr);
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
                    let tt = if fz.careful || fz.rng.chance(90) {
                        time + 1e-3
                    } else {
                        value
                    };
                    l.fmi3SetTime(c, tt)
                }
                "SetContinuousStates" => {
                    for b in buffer.iter_mut() {
                        *b = real(fz) / 10.0;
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
                    l.fmi3GetEventIndicators(c, buffer.as_mut_ptr(), fz.rng.below(2))
                }
                "EnterStepMode" => l.fmi3EnterStepMode(c),
                "GetDirectionalDerivative" => l.fmi3GetDirectionalDerivative(
                    c,
                    &self.real_out,
                    1,
                    &self.real_in,
                    1,
                    &1.0,
                    1,
                    buffer.as_mut_ptr(),
                    1,
                ),
                _ => unreachable!("{function}"),
            }) as i32
        };
        (status, out)
    }
}

impl Api for Fmi3 {
    fn kind(&self) -> Kind {
        self.kind
    }

    fn functions(&self) -> &'static [&'static str] {
        &FUNCTIONS
    }

    fn allowed(&self, function: &str, state: St) -> bool {
        allowed(self.kind, function, state)
    }

    /// The allowed calls, with the one that moves on (or steps) several times over.
    fn progress(&self, state: St) -> Vec<&'static str> {
        let mut out: Vec<&'static str> = FUNCTIONS
            .iter()
            .copied()
            .filter(|f| allowed(self.kind, f, state))
            .collect();
        let (next, times) = match state {
            St::Instantiated => ("EnterInitializationMode", 4),
            St::Init => ("ExitInitializationMode", 4),
            St::Step => ("DoStep", 8),
            St::Event => ("EnterContinuousTimeMode", 3),
            St::Continuous => ("SetTime", 1),
            St::Terminated | St::Error => ("Reset", 6),
        };
        out.extend(std::iter::repeat_n(next, times));
        out
    }

    fn careful_percent(&self) -> usize {
        75
    }

    fn recovers(&self, function: &str) -> bool {
        function == "Reset"
    }

    fn instantiate(&self, name: &str) -> *mut c_void {
        let name = CString::new(name).unwrap();
        // SAFETY: valid strings; the callback is a plain function.
        unsafe {
            match self.kind {
                Kind::Fmi3Cs => self.lib.fmi3InstantiateCoSimulation(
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
                _ => self.lib.fmi3InstantiateModelExchange(
                    name.as_ptr(),
                    self.token.as_ptr(),
                    c"".as_ptr(),
                    false,
                    true,
                    null_mut(),
                    Some(log3),
                ),
            }
        }
    }

    fn free(&self, c: *mut c_void) {
        // SAFETY: a pointer this library returned; the FMU ignores freed ones.
        unsafe { self.lib.fmi3FreeInstance(c) }
    }

    fn take_log(&self, _: &str) -> Vec<String> {
        LINES.with(|l| std::mem::take(&mut *l.borrow_mut()))
    }

    fn invoke(
        &self,
        fz: &mut Fuzzer,
        live: &mut [Inst],
        i: usize,
        function: &str,
    ) -> (i32, Called) {
        let Some((state, time, stop)) = live[i].shadow else {
            let (status, out) = self.call(fz, live[i].c, function, 0.0);
            return (
                status,
                Called {
                    update: None,
                    values: out.values,
                },
            );
        };
        let (status, out) = self.call(fz, live[i].c, function, time);
        if let Some((t, h)) = out.step
            && state == St::Step
        {
            fz.check_step(status, t, h, time, stop);
        }
        if out.step.is_some() && status == OK {
            fz.tally.steps_ok += 1;
        }
        let next = match function {
            "EnterInitializationMode" => Some((St::Init, time, out.stop)),
            "ExitInitializationMode" if self.kind == Kind::Fmi3Cs => Some((St::Step, time, stop)),
            "ExitInitializationMode" => Some((St::Event, time, stop)),
            "Terminate" => Some((St::Terminated, time, stop)),
            "Reset" => Some((St::Instantiated, 0.0, None)),
            "EnterEventMode" => Some((St::Event, time, stop)),
            "EnterContinuousTimeMode" => Some((St::Continuous, time, stop)),
            "DoStep" => out.time.map(|t| (St::Step, t, stop)),
            _ => None,
        };
        (
            status,
            Called {
                update: next.map(Some),
                values: out.values,
            },
        )
    }

    fn serialize(&self, c: *mut c_void) -> Vec<u8> {
        let l = &self.lib;
        // SAFETY: `c` is live; every array holds what is passed with it.
        unsafe {
            let mut state = null_mut();
            assert_eq!(l.fmi3GetFMUState(c, &mut state), OK as _);
            let mut size = 0usize;
            assert_eq!(l.fmi3SerializedFMUStateSize(c, state, &mut size), OK as _);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                l.fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size),
                OK as _
            );
            assert_eq!(l.fmi3FreeFMUState(c, &mut state), OK as _);
            bytes
        }
    }

    fn restore(&self, c: *mut c_void, bytes: &[u8]) {
        let l = &self.lib;
        // SAFETY: `c` is live; the deserialized state is its own, freed after the set.
        unsafe {
            let mut state = null_mut();
            assert_eq!(
                l.fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut state),
                OK as _
            );
            assert_eq!(l.fmi3SetFMUState(c, state), OK as _);
            assert_eq!(l.fmi3FreeFMUState(c, &mut state), OK as _);
        }
    }

    fn step(&self, c: *mut c_void, t: f64, h: f64) -> i32 {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: `c` is live; every output points to a local.
        let status = unsafe {
            self.lib.fmi3DoStep(
                c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        } as i32;
        if status == OK {
            assert!(
                !event && !terminate && !early && last == t + h,
                "step outputs {event} {terminate} {early} {last}"
            );
        }
        status
    }

    fn outputs(&self, c: *mut c_void, _: bool) -> Vec<u64> {
        let mut y = vec![0.0; self.outputs.len()];
        // SAFETY: `c` is live; `y` holds one value per reference.
        let status = unsafe {
            self.lib
                .fmi3GetFloat64(c, self.outputs.as_ptr(), y.len(), y.as_mut_ptr(), y.len())
        };
        assert_eq!(status, OK as _, "fmi3GetFloat64 of the outputs");
        y.iter().map(|v| v.to_bits()).collect()
    }
}
