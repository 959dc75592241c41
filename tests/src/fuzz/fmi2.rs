//! FMI 2.0's side of the fuzzer ([`super`]; the engine: [`super::engine`]):
//! Co-Simulation (both FMUs) and Model Exchange (the plant), every instance function of
//! the standard with arguments from the fuzzer's valid and hostile sets, FMU states live,
//! freed or another instance's, serialized bytes whole, cut or with a bit flipped. The tables: Co-Simulation's from
//! [`crate::standard`] (FMI 2.0.5 §4.2.4), Model Exchange's below (§3.2.3).

use super::engine::{Api, Called, Fuzzer, Inst, Kind, Shadow, St};
use crate::host::{ERROR, Host, OK, forget_logs, logged};
use crate::standard::{self, TABLE};
use fmi::fmi2::binding::{self, fmi2Status};
use fmi::traits::FmiImport;
use std::ffi::{CString, c_void};
use std::ptr::{null, null_mut};

/// The functions the fuzzer calls: every function of FMI 2.0's table.
pub(crate) const FUNCTIONS: [&str; TABLE.len()] = {
    let mut out = [""; TABLE.len()];
    let mut k = 0;
    while k < TABLE.len() {
        out[k] = TABLE[k].0;
        k += 1;
    }
    out
};

/// FMI 2.0.5 §3.2.3, the Model Exchange table, for the functions of [`FUNCTIONS`]
/// (the numbered conditions count as allowed; the Co-Simulation functions are not).
fn me_allowed(function: &str, state: St) -> bool {
    use St::*;
    match function {
        "fmi2GetTypesPlatform"
        | "fmi2GetVersion"
        | "fmi2SetDebugLogging"
        | "fmi2FreeInstance"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate"
        | "fmi2GetNominalsOfContinuousStates" => true,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => state == Instantiated,
        "fmi2ExitInitializationMode" => state == Init,
        "fmi2Terminate" => matches!(state, Event | Continuous),
        "fmi2GetReal"
        | "fmi2GetInteger"
        | "fmi2GetBoolean"
        | "fmi2GetString"
        | "fmi2GetDerivatives"
        | "fmi2GetEventIndicators"
        | "fmi2GetContinuousStates"
        | "fmi2GetDirectionalDerivative" => state != Instantiated,
        "fmi2SetReal" => matches!(state, Instantiated | Init | Event | Continuous),
        "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => {
            matches!(state, Instantiated | Init | Event)
        }
        "fmi2EnterEventMode" => matches!(state, Event | Continuous),
        "fmi2NewDiscreteStates" | "fmi2EnterContinuousTimeMode" => state == Event,
        "fmi2CompletedIntegratorStep" | "fmi2SetTime" | "fmi2SetContinuousStates" => {
            state == Continuous
        }
        _ => false,
    }
}

/// One FMU's library under FMI 2.0, with the value references the calls use.
pub(crate) struct Fmi2 {
    kind: Kind,
    host: Host,
    reals: Vec<u32>,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
    /// The description declares `providesDirectionalDerivative`.
    derivatives: bool,
}

impl Fmi2 {
    pub(crate) fn new(id: &str, kind: Kind) -> Self {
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
        let derivatives = md
            .co_simulation
            .as_ref()
            .and_then(|cs| cs.provides_directional_derivative)
            .unwrap_or(false);
        Self {
            kind,
            host,
            reals,
            inputs,
            outputs,
            integers,
            booleans,
            derivatives,
        }
    }

    /// The state Initialization Mode leads to.
    fn running(&self) -> St {
        match self.kind {
            Kind::Fmi2Me => St::Event,
            _ => St::Step,
        }
    }

    /// The state `fmi2LastSuccessfulTime` reads.
    fn last_successful_time(&self, c: *mut c_void) -> f64 {
        let mut last = f64::NAN;
        // SAFETY: `c` is live; `last` is written.
        let status = unsafe {
            self.host
                .lib
                .fmi2GetRealStatus(c, LAST_SUCCESSFUL_TIME, &mut last)
        };
        assert_eq!(status, OK, "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
        last
    }
}

/// `fmi2LastSuccessfulTime`.
const LAST_SUCCESSFUL_TIME: binding::fmi2StatusKind =
    binding::fmi2StatusKind_fmi2LastSuccessfulTime;

/// An FMU-state pointer for instance `i`: live, freed, another instance's, or NULL.
fn fmu_state(fz: &mut Fuzzer, live: &[Inst], i: usize) -> (*mut c_void, Shadow) {
    let inst = &live[i];
    match fz.rng.below(10) {
        0 => (null_mut(), None),
        1 if !inst.stale_states.is_empty() => {
            let stale = fz.rng.pick(&inst.stale_states);
            let shadow = inst.states.iter().find(|(p, _)| *p == stale).map(|x| x.1);
            (stale, shadow.flatten())
        }
        2 => {
            let other = &live[fz.rng.below(live.len())];
            match other.states.first() {
                Some(&(p, shadow)) if other.c == inst.c => (p, shadow),
                Some(&(p, _)) => (p, None),
                None => (null_mut(), None),
            }
        }
        _ if !inst.states.is_empty() => inst.states[fz.rng.below(inst.states.len())],
        _ => (null_mut(), None),
    }
}

impl Api for Fmi2 {
    fn kind(&self) -> Kind {
        self.kind
    }

    fn functions(&self) -> &'static [&'static str] {
        &FUNCTIONS
    }

    fn allowed(&self, function: &str, state: St) -> bool {
        if self.kind == Kind::Fmi2Me {
            return me_allowed(function, state);
        }
        let state = match state {
            St::Instantiated => standard::St::Instantiated,
            St::Init => standard::St::InitializationMode,
            St::Step => standard::St::StepComplete,
            St::Terminated => standard::St::Terminated,
            St::Error | St::Event | St::Continuous => standard::St::Error,
        };
        // fmi2GetTypesPlatform and fmi2GetVersion take no instance: they answer anywhere.
        // Directional derivatives: where the table allows them, if the FMU declares them.
        let declared = function == "fmi2GetDirectionalDerivative"
            && self.derivatives
            && TABLE
                .iter()
                .any(|(f, row, _)| *f == function && row[state.column()] == 1);
        standard::allowed(function, state)
            || declared
            || matches!(function, "fmi2GetTypesPlatform" | "fmi2GetVersion")
    }

    /// The calls that move on (Co-Simulation: the first fuzzer's lists), and in Model
    /// Exchange the calls of each mode.
    fn progress(&self, state: St) -> Vec<&'static str> {
        match state {
            St::Instantiated => vec!["fmi2SetupExperiment", "fmi2EnterInitializationMode"],
            St::Init => vec!["fmi2ExitInitializationMode"],
            St::Step => vec![
                "fmi2DoStep",
                "fmi2DoStep",
                "fmi2DoStep",
                "fmi2DoStep",
                "fmi2SetReal",
                "fmi2SetReal",
                "fmi2GetReal",
                "fmi2Terminate",
            ],
            St::Event => vec![
                "fmi2NewDiscreteStates",
                "fmi2EnterContinuousTimeMode",
                "fmi2EnterContinuousTimeMode",
                "fmi2GetReal",
                "fmi2Terminate",
            ],
            St::Continuous => vec![
                "fmi2SetTime",
                "fmi2SetContinuousStates",
                "fmi2GetDerivatives",
                "fmi2GetEventIndicators",
                "fmi2CompletedIntegratorStep",
                "fmi2GetReal",
                "fmi2SetReal",
                "fmi2EnterEventMode",
                "fmi2Terminate",
            ],
            St::Terminated | St::Error => vec!["fmi2Reset"],
        }
    }

    /// Co-Simulation's share as the first fuzzer had it; Model Exchange's lower, so that
    /// the any-function calls visit each of its 258 (function, state) pairs.
    fn careful_percent(&self) -> usize {
        match self.kind {
            Kind::Fmi2Me => 60,
            _ => 85,
        }
    }

    fn recovers(&self, function: &str) -> bool {
        matches!(function, "fmi2Reset" | "fmi2SetFMUstate")
    }

    fn instantiate(&self, name: &str) -> *mut c_void {
        let kind = match self.kind {
            Kind::Fmi2Me => binding::fmi2Type_fmi2ModelExchange,
            _ => binding::fmi2Type_fmi2CoSimulation,
        };
        let name = CString::new(name).unwrap();
        // SAFETY: every pointer is valid for the call; the callbacks outlive the instance.
        unsafe {
            self.host.lib.fmi2Instantiate(
                name.as_ptr(),
                kind,
                self.host.guid.as_ptr(),
                c"".as_ptr(),
                &*self.host.callbacks as *const _ as _,
                0,
                1,
            )
        }
    }

    fn free(&self, c: *mut c_void) {
        // SAFETY: a pointer this library returned; the FMU ignores freed ones, and a live
        // one's FMU states are freed with it.
        unsafe { self.host.lib.fmi2FreeInstance(c) };
    }

    fn take_log(&self, name: &str) -> Vec<String> {
        let lines = logged(name);
        forget_logs(name);
        lines
    }

    fn serialize(&self, c: *mut c_void) -> Vec<u8> {
        let lib = &self.host.lib;
        // SAFETY: `c` is live; every array holds what is passed with it.
        unsafe {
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
            bytes
        }
    }

    fn restore(&self, c: *mut c_void, bytes: &[u8]) {
        let lib = &self.host.lib;
        // SAFETY: `c` is live; the state is its own (freed with it).
        unsafe {
            let mut restored = null_mut();
            assert_eq!(
                lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut restored),
                OK
            );
            assert_eq!(lib.fmi2SetFMUstate(c, restored), OK);
        }
    }

    fn step(&self, c: *mut c_void, t: f64, h: f64) -> i32 {
        // SAFETY: `c` is live.
        unsafe { self.host.lib.fmi2DoStep(c, t, h, 1) as i32 }
    }

    fn outputs(&self, c: *mut c_void, after_ok_step: bool) -> Vec<u64> {
        let mut y = vec![0.0; self.outputs.len()];
        // SAFETY: `c` is live; `y` holds one value per reference.
        let status = unsafe {
            self.host
                .lib
                .fmi2GetReal(c, self.outputs.as_ptr(), y.len(), y.as_mut_ptr())
        };
        assert_eq!(status, OK, "fmi2GetReal of the outputs");
        // fmi2LastSuccessfulTime is not allowed in the error state a refused step leaves.
        if after_ok_step {
            y.push(self.last_successful_time(c));
        }
        y.iter().map(|v| v.to_bits()).collect()
    }

    fn invoke(
        &self,
        fz: &mut Fuzzer,
        live: &mut [Inst],
        i: usize,
        function: &str,
    ) -> (i32, Called) {
        let c = live[i].c;
        let shadow = live[i].shadow;
        let (state, time, stop) = shadow.unwrap_or((St::Error, 0.0, None));
        let mut values = None;
        let n = fz.rng.below(4);
        let mut reals = [0.0; 3].map(|_| fz.value());
        let mut ints = [0; 3].map(|_| fz.rng.below(5) as i32 - 1);
        let null_array = !fz.careful && fz.rng.chance(5);
        let known: Vec<u32> = match function {
            "fmi2GetInteger" | "fmi2SetInteger" => self.integers.clone(),
            "fmi2GetBoolean" | "fmi2SetBoolean" => self.booleans.clone(),
            "fmi2SetReal" if fz.careful => self.inputs.clone(),
            _ => self.reals.clone(),
        };
        let vrs = [0; 3].map(|_| fz.vr(&known));
        let vr_ptr = if null_array { null() } else { vrs.as_ptr() };
        let lib = &self.host.lib;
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
                    let k = 1 + fz.rng.below(2);
                    let (on, n) = if fz.rng.chance(20) {
                        (0, 0)
                    } else {
                        (i32::from(fz.rng.chance(50)), 3 - k)
                    };
                    let ptr = if null_array {
                        null()
                    } else {
                        categories[k..].as_ptr()
                    };
                    (lib.fmi2SetDebugLogging(c, on, n, ptr), None)
                }
                "fmi2SetupExperiment" => {
                    let start = if fz.careful || fz.rng.chance(80) {
                        0.0
                    } else {
                        fz.value()
                    };
                    let defined = fz.rng.chance(30);
                    let stop = start + 10.0 * fz.value().abs();
                    let status =
                        lib.fmi2SetupExperiment(c, 0, 0.0, start, i32::from(defined), stop);
                    (status, Some(next(state, start, defined.then_some(stop))))
                }
                "fmi2EnterInitializationMode" => (
                    lib.fmi2EnterInitializationMode(c),
                    Some(next(St::Init, time, stop)),
                ),
                "fmi2ExitInitializationMode" => (
                    lib.fmi2ExitInitializationMode(c),
                    Some(next(self.running(), time, stop)),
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
                            if self.outputs.contains(vr) && state != St::Error {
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
                    let values = if fz.rng.chance(5) {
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
                    let reuse = fz.rng.chance(30);
                    let (mut slot, _) = if reuse {
                        fmu_state(fz, live, i)
                    } else {
                        (null_mut(), None)
                    };
                    let before = slot;
                    let (status, saved) = if function == "fmi2GetFMUstate" {
                        let status = if fz.rng.chance(3) {
                            lib.fmi2GetFMUstate(c, null_mut())
                        } else {
                            lib.fmi2GetFMUstate(c, &mut slot)
                        };
                        (status, shadow)
                    } else {
                        let inst = &live[i];
                        let (mut bytes, saved) = match inst.bytes.len() {
                            0 => (
                                (0..fz.rng.below(200))
                                    .map(|_| fz.rng.next() as u8)
                                    .collect(),
                                None,
                            ),
                            k => inst.bytes[fz.rng.below(k)].clone(),
                        };
                        let mut saved = saved;
                        if !bytes.is_empty() && fz.rng.chance(20) {
                            let k = fz.rng.below(bytes.len());
                            bytes[k] ^= 1 << fz.rng.below(8);
                            saved = None;
                        }
                        let cut = if fz.rng.chance(10) {
                            fz.rng.below(bytes.len() + 1)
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
                    let inst = &mut live[i];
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
                    let (state_ptr, saved) = fmu_state(fz, live, i);
                    let live = live[i].states.iter().any(|(p, _)| *p == state_ptr);
                    let status = lib.fmi2SetFMUstate(c, state_ptr);
                    if live {
                        assert_eq!(status, OK, "setting a live state of the instance");
                    }
                    (status, if status == OK { Some(saved) } else { None })
                }
                "fmi2FreeFMUstate" => {
                    let (mut state_ptr, _) = fmu_state(fz, live, i);
                    let before = state_ptr;
                    let status = lib.fmi2FreeFMUstate(c, &mut state_ptr);
                    let inst = &mut live[i];
                    if status == OK && !before.is_null() {
                        assert!(state_ptr.is_null(), "freed state set to NULL");
                        inst.states.retain(|(p, _)| *p != before);
                        inst.stale_states.push(before);
                    }
                    (status, None)
                }
                "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" => {
                    let (state_ptr, saved) = fmu_state(fz, live, i);
                    let mut size = 0usize;
                    let status = lib.fmi2SerializedFMUstateSize(c, state_ptr, &mut size);
                    if function == "fmi2SerializedFMUstateSize" || status != OK {
                        (status, None)
                    } else {
                        let wrong = fz.rng.chance(10);
                        let mut bytes = vec![0u8; size + usize::from(wrong)];
                        let status = lib.fmi2SerializeFMUstate(
                            c,
                            state_ptr,
                            bytes.as_mut_ptr().cast(),
                            bytes.len(),
                        );
                        if status == OK {
                            live[i].bytes.push((bytes, saved));
                            live[i].bytes.truncate(8);
                        }
                        (status, None)
                    }
                }
                "fmi2GetDirectionalDerivative" => {
                    // The seed and the result in one array, as a careless host may pass.
                    let status = lib.fmi2GetDirectionalDerivative(
                        c,
                        vr_ptr,
                        n,
                        vr_ptr,
                        n,
                        reals.as_ptr(),
                        reals.as_mut_ptr(),
                    );
                    values = Some(reals[..n.min(3)].to_vec());
                    (status, None)
                }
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
                    let (t, h) = (fz.time(time), fz.step());
                    let status = lib.fmi2DoStep(c, t, h, 1);
                    assert!(
                        status == OK || status == ERROR,
                        "fmi2DoStep returned {status}"
                    );
                    if shadow.is_some() && state == St::Step {
                        fz.check_step(status as i32, t, h, time, stop);
                    }
                    if status == OK {
                        let mut last = f64::NAN;
                        assert_eq!(
                            lib.fmi2GetRealStatus(c, LAST_SUCCESSFUL_TIME, &mut last),
                            OK
                        );
                        assert_eq!(last, t + h, "fmi2LastSuccessfulTime after a step");
                        fz.tally.steps_ok += 1;
                        let mut y = [0.0; 16];
                        let k = self.outputs.len().min(16);
                        assert_eq!(
                            lib.fmi2GetReal(c, self.outputs.as_ptr(), k, y.as_mut_ptr()),
                            OK
                        );
                        assert!(
                            y[..k].iter().all(|v| v.is_finite()),
                            "non-finite output after an OK step: {y:?}"
                        );
                    }
                    (status, Some(next(St::Step, t + h, stop)))
                }
                "fmi2CancelStep" => (lib.fmi2CancelStep(c), None),
                "fmi2GetStatus" => (lib.fmi2GetStatus(c, fz.rng.below(5) as u32, &mut 0), None),
                "fmi2GetRealStatus" => (
                    lib.fmi2GetRealStatus(c, fz.rng.below(5) as u32, reals.as_mut_ptr()),
                    None,
                ),
                "fmi2GetIntegerStatus" => (
                    lib.fmi2GetIntegerStatus(c, fz.rng.below(5) as u32, ints.as_mut_ptr()),
                    None,
                ),
                "fmi2GetBooleanStatus" => (
                    lib.fmi2GetBooleanStatus(c, fz.rng.below(5) as u32, ints.as_mut_ptr()),
                    None,
                ),
                "fmi2GetStringStatus" => (
                    lib.fmi2GetStringStatus(c, fz.rng.below(5) as u32, &mut null()),
                    None,
                ),
                "fmi2EnterEventMode" => {
                    (lib.fmi2EnterEventMode(c), Some(next(St::Event, time, stop)))
                }
                "fmi2NewDiscreteStates" => (
                    lib.fmi2NewDiscreteStates(c, &mut binding::fmi2EventInfo::default()),
                    None,
                ),
                "fmi2EnterContinuousTimeMode" => (
                    lib.fmi2EnterContinuousTimeMode(c),
                    Some(next(St::Continuous, time, stop)),
                ),
                "fmi2CompletedIntegratorStep" => {
                    (lib.fmi2CompletedIntegratorStep(c, 1, &mut 0, &mut 0), None)
                }
                "fmi2SetTime" => (lib.fmi2SetTime(c, fz.value()), None),
                "fmi2SetContinuousStates" => {
                    (lib.fmi2SetContinuousStates(c, reals.as_ptr(), n), None)
                }
                "fmi2GetDerivatives" => {
                    let status = lib.fmi2GetDerivatives(c, reals.as_mut_ptr(), n);
                    values = Some(reals[..n.min(3)].to_vec());
                    (status, None)
                }
                "fmi2GetEventIndicators" => {
                    (lib.fmi2GetEventIndicators(c, reals.as_mut_ptr(), n), None)
                }
                "fmi2GetContinuousStates" => {
                    let status = lib.fmi2GetContinuousStates(c, reals.as_mut_ptr(), n);
                    values = Some(reals[..n.min(3)].to_vec());
                    (status, None)
                }
                "fmi2GetNominalsOfContinuousStates" => (
                    lib.fmi2GetNominalsOfContinuousStates(c, reals.as_mut_ptr(), n),
                    None,
                ),
                other => panic!("no call for {other}"),
            };
            (status as i32, Called { update, values })
        }
    }
}
