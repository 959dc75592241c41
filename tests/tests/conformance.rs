//! Conformance of both FMUs to the Co-Simulation state machine of FMI 2.0.5 (§4.2.4, the
//! table of allowed calls per state), through the built libraries exactly as a host
//! calls them: every FMI 2.0 function in every state the FMUs can be in.
//!
//! For each (function, state) pair a fresh instance is driven into the state and the
//! function called with valid arguments. Allowed and supported: the standard's status
//! (`fmi2OK`; `fmi2Discard` for a status kind the FMU has nothing to report on), no
//! error logged, no NaN read. Disallowed, or a capability the model description does
//! not declare: `fmi2Error`, a log line naming the function, and the instance is in
//! `error` afterwards. The table (`crane_fmu_tests::standard`) is transcribed from the standard, independently
//! of the implementation's own (`fmi_export::instance::Call::allowed_in`).
//!
//! The states `stepInProgress`, `stepFailed`, `stepCanceled` and `fatal` are not
//! reachable: `fmi2DoStep` never returns `fmi2Pending` or `fmi2Discard` and no call
//! returns `fmi2Fatal` (`canRunAsynchronuously = false`; the fuzzer in `fuzz.rs` checks
//! that no call sequence ever produces those statuses).

use crane_fmu_tests::host::{DISCARD, ERROR, HOSTILE, Host, OK, logged};
use crane_fmu_tests::standard::{STATES, St, TABLE};
use fmi::fmi2::binding::{self, fmi2Component, fmi2Status};
use fmi::traits::FmiImport;
use std::collections::HashMap;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

/// Variables of one FMU that the calls use: a parameter settable before the end of
/// initialisation, an input, an output, an enumeration and a Boolean parameter.
struct Subject {
    id: &'static str,
    parameter: (&'static str, f64),
    input: (&'static str, f64),
    output: &'static str,
    enumeration: (&'static str, i32),
    boolean: Option<(&'static str, i32)>,
}

const SUBJECTS: [Subject; 2] = [
    Subject {
        id: "fmu_plant",
        parameter: ("M", 2.0),
        input: ("F", 1.0),
        output: "x",
        enumeration: ("disturbance", 1),
        boolean: None,
    },
    Subject {
        id: "fmu_controller",
        parameter: ("epsilon", 4.0),
        input: ("x", 0.1),
        output: "F",
        enumeration: ("law", 1),
        boolean: Some(("limit_force", 0)),
    },
];

const H: f64 = 1e-3;

/// A fresh instance driven into `state`; returns it and its next communication point.
fn enter(host: &Host, name: &str, state: St) -> (fmi2Component, f64) {
    let c = host.instantiate(name);
    assert!(!c.is_null(), "{name}: instantiate");
    let lib = &host.lib;
    // SAFETY: `c` is a live instance; all arguments are valid.
    unsafe {
        if state == St::Instantiated {
            return (c, 0.0);
        }
        assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
        if state == St::InitializationMode {
            return (c, 0.0);
        }
        assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
        assert_eq!(lib.fmi2DoStep(c, 0.0, H, 1), OK);
        match state {
            St::Terminated => assert_eq!(lib.fmi2Terminate(c), OK),
            St::Error => assert_eq!(lib.fmi2DoStep(c, 5.0, H, 1), ERROR),
            _ => {}
        }
    }
    (c, H)
}

/// Calls `function` on `c` (in `state`, next communication point `t`) with valid
/// arguments; returns its status (`fmi2OK` for the `void` and string functions whose
/// result was as specified) and whether the instance was freed.
///
/// # Safety
/// `c` is a live instance of `host`.
unsafe fn call(
    host: &Host,
    s: &Subject,
    c: fmi2Component,
    state: St,
    t: f64,
    function: &str,
) -> (fmi2Status, bool) {
    let lib = &host.lib;
    let before_init = matches!(state, St::Instantiated | St::InitializationMode);
    let (out, input) = ([host.vr(s.output)], [host.vr(s.input.0)]);
    let mut real = [f64::NAN; 4];
    let mut int = [0; 4];
    // SAFETY: `c` is live and every pointer below is valid for the lengths given.
    let status = unsafe {
        match function {
            "fmi2GetTypesPlatform" => {
                let p = CStr::from_ptr(lib.fmi2GetTypesPlatform());
                if p == c"default" { OK } else { ERROR }
            }
            "fmi2GetVersion" => {
                let v = CStr::from_ptr(lib.fmi2GetVersion());
                if v == c"2.0" { OK } else { ERROR }
            }
            "fmi2SetDebugLogging" => lib.fmi2SetDebugLogging(c, 1, 0, null()),
            "fmi2FreeInstance" => {
                lib.fmi2FreeInstance(c);
                return (OK, true);
            }
            "fmi2SetupExperiment" => lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0),
            "fmi2EnterInitializationMode" => lib.fmi2EnterInitializationMode(c),
            "fmi2ExitInitializationMode" => lib.fmi2ExitInitializationMode(c),
            "fmi2Terminate" => lib.fmi2Terminate(c),
            "fmi2Reset" => lib.fmi2Reset(c),
            "fmi2GetReal" => {
                let status = lib.fmi2GetReal(c, out.as_ptr(), 1, real.as_mut_ptr());
                if status == OK {
                    assert!(real[0].is_finite(), "{} read {}", s.output, real[0]);
                }
                status
            }
            "fmi2GetInteger" => {
                let vr = [host.vr(s.enumeration.0)];
                lib.fmi2GetInteger(c, vr.as_ptr(), 1, int.as_mut_ptr())
            }
            "fmi2GetBoolean" => match s.boolean {
                Some((name, _)) => {
                    let vr = [host.vr(name)];
                    lib.fmi2GetBoolean(c, vr.as_ptr(), 1, int.as_mut_ptr())
                }
                None => lib.fmi2GetBoolean(c, null(), 0, null_mut()),
            },
            "fmi2GetString" => lib.fmi2GetString(c, null(), 0, null_mut()),
            "fmi2SetReal" => {
                let (name, value) = if before_init { s.parameter } else { s.input };
                lib.fmi2SetReal(c, &host.vr(name), 1, &value)
            }
            "fmi2SetInteger" if before_init => {
                lib.fmi2SetInteger(c, &host.vr(s.enumeration.0), 1, &s.enumeration.1)
            }
            "fmi2SetInteger" => lib.fmi2SetInteger(c, null(), 0, null()),
            "fmi2SetBoolean" => match s.boolean {
                Some((name, value)) if before_init => {
                    lib.fmi2SetBoolean(c, &host.vr(name), 1, &value)
                }
                _ => lib.fmi2SetBoolean(c, null(), 0, null()),
            },
            "fmi2SetString" => lib.fmi2SetString(c, null(), 0, null()),
            "fmi2GetFMUstate" | "fmi2SetFMUstate" | "fmi2FreeFMUstate" => {
                let mut fmu_state = null_mut();
                let got = lib.fmi2GetFMUstate(c, &mut fmu_state);
                let status = match function {
                    "fmi2GetFMUstate" => got,
                    "fmi2SetFMUstate" => lib.fmi2SetFMUstate(c, fmu_state),
                    _ => {
                        let status = lib.fmi2FreeFMUstate(c, &mut fmu_state);
                        assert!(fmu_state.is_null(), "freed state set to NULL");
                        status
                    }
                };
                assert_eq!(lib.fmi2FreeFMUstate(c, &mut fmu_state), OK);
                status
            }
            "fmi2SerializedFMUstateSize" | "fmi2SerializeFMUstate" | "fmi2DeSerializeFMUstate" => {
                let mut fmu_state = null_mut();
                assert_eq!(lib.fmi2GetFMUstate(c, &mut fmu_state), OK);
                let mut size = 0;
                let sized = lib.fmi2SerializedFMUstateSize(c, fmu_state, &mut size);
                let mut bytes = vec![0; size];
                let status = match function {
                    "fmi2SerializedFMUstateSize" => sized,
                    "fmi2SerializeFMUstate" => {
                        lib.fmi2SerializeFMUstate(c, fmu_state, bytes.as_mut_ptr(), size)
                    }
                    _ => {
                        assert_eq!(
                            lib.fmi2SerializeFMUstate(c, fmu_state, bytes.as_mut_ptr(), size),
                            OK
                        );
                        let mut copy = null_mut();
                        let status =
                            lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut copy);
                        assert_eq!(lib.fmi2FreeFMUstate(c, &mut copy), OK);
                        status
                    }
                };
                assert_eq!(lib.fmi2FreeFMUstate(c, &mut fmu_state), OK);
                status
            }
            "fmi2GetDirectionalDerivative" => lib.fmi2GetDirectionalDerivative(
                c,
                out.as_ptr(),
                1,
                input.as_ptr(),
                1,
                &1.0,
                real.as_mut_ptr(),
            ),
            "fmi2SetRealInputDerivatives" => {
                lib.fmi2SetRealInputDerivatives(c, input.as_ptr(), 1, &1, &0.0)
            }
            "fmi2GetRealOutputDerivatives" => {
                lib.fmi2GetRealOutputDerivatives(c, out.as_ptr(), 1, &1, real.as_mut_ptr())
            }
            "fmi2DoStep" => lib.fmi2DoStep(c, t, H, 1),
            "fmi2CancelStep" => lib.fmi2CancelStep(c),
            "fmi2GetStatus" => {
                lib.fmi2GetStatus(c, binding::fmi2StatusKind_fmi2DoStepStatus, &mut 0)
            }
            "fmi2GetRealStatus" => {
                let kind = binding::fmi2StatusKind_fmi2LastSuccessfulTime;
                let status = lib.fmi2GetRealStatus(c, kind, real.as_mut_ptr());
                if status == OK {
                    assert_eq!(real[0], t, "last successful time");
                }
                status
            }
            "fmi2GetIntegerStatus" => {
                let kind = binding::fmi2StatusKind_fmi2DoStepStatus;
                lib.fmi2GetIntegerStatus(c, kind, int.as_mut_ptr())
            }
            "fmi2GetBooleanStatus" => {
                let kind = binding::fmi2StatusKind_fmi2Terminated;
                int[0] = 7;
                let status = lib.fmi2GetBooleanStatus(c, kind, int.as_mut_ptr());
                if status == OK {
                    assert_eq!(int[0], 0, "the FMU never asks to terminate");
                }
                status
            }
            "fmi2GetStringStatus" => {
                let kind = binding::fmi2StatusKind_fmi2PendingStatus;
                lib.fmi2GetStringStatus(c, kind, &mut null())
            }
            "fmi2EnterEventMode" => lib.fmi2EnterEventMode(c),
            "fmi2NewDiscreteStates" => {
                lib.fmi2NewDiscreteStates(c, &mut binding::fmi2EventInfo::default())
            }
            "fmi2EnterContinuousTimeMode" => lib.fmi2EnterContinuousTimeMode(c),
            "fmi2CompletedIntegratorStep" => {
                let (mut event, mut stop) = (0, 0);
                lib.fmi2CompletedIntegratorStep(c, 1, &mut event, &mut stop)
            }
            "fmi2SetTime" => lib.fmi2SetTime(c, t),
            "fmi2SetContinuousStates" => lib.fmi2SetContinuousStates(c, real.as_ptr(), 4),
            "fmi2GetDerivatives" => lib.fmi2GetDerivatives(c, real.as_mut_ptr(), 4),
            "fmi2GetEventIndicators" => lib.fmi2GetEventIndicators(c, real.as_mut_ptr(), 0),
            "fmi2GetContinuousStates" => lib.fmi2GetContinuousStates(c, real.as_mut_ptr(), 4),
            "fmi2GetNominalsOfContinuousStates" => {
                lib.fmi2GetNominalsOfContinuousStates(c, real.as_mut_ptr(), 4)
            }
            other => panic!("no call for {other}"),
        }
    };
    (status, false)
}

/// Whether the instance is in `error` now: from instantiated, initialisation mode and
/// step complete an empty `fmi2SetReal` is `fmi2OK`, in `error` it is refused.
fn probe_error(host: &Host, c: fmi2Component) -> bool {
    // SAFETY: live instance; NULL arrays with 0 elements are valid.
    unsafe { host.lib.fmi2SetReal(c, null(), 0, null()) == ERROR }
}

/// Whether the FMU's description declares `providesDirectionalDerivative` (for
/// Co-Simulation, which these calls are made through).
fn provides_directional_derivative(host: &Host) -> bool {
    use fmi::traits::FmiImport;
    host.fmu
        .model_description()
        .co_simulation
        .as_ref()
        .and_then(|cs| cs.provides_directional_derivative)
        .unwrap_or(false)
}

#[test]
fn every_function_in_every_state_gives_the_standards_status() {
    let mut pairs = 0;
    let mut failures = Vec::new();
    for s in &SUBJECTS {
        let host = Host::new(s.id);
        let derivatives = provides_directional_derivative(&host);
        for (function, allowed, supported) in TABLE {
            // A capability the FMU declares in its own description.
            let supported = supported || function == "fmi2GetDirectionalDerivative" && derivatives;
            for (k, state) in STATES.into_iter().enumerate() {
                let name = format!("cf-{}-{function}-{state:?}", s.id);
                let (c, t) = enter(&host, &name, state);
                let lines_before = logged(&name).len();
                // SAFETY: `c` is a live instance of `host`.
                let (status, freed) = unsafe { call(&host, s, c, state, t, function) };
                let new_lines = logged(&name)[lines_before..].to_vec();
                let ok_status = match function {
                    "fmi2GetStatus" | "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => DISCARD,
                    _ => OK,
                };
                let expected = if allowed[k] == 1 && supported {
                    ok_status
                } else {
                    ERROR
                };
                let errors: Vec<&String> = new_lines
                    .iter()
                    .filter(|m| m.contains("illegal call") || m.contains("not supported"))
                    .collect();
                let problem = if status != expected {
                    Some(format!("status {status}, expected {expected}"))
                } else if expected == ERROR && !new_lines.iter().any(|m| m.contains(function)) {
                    Some(format!(
                        "refused without a log line naming it: {new_lines:?}"
                    ))
                } else if expected != ERROR && !errors.is_empty() {
                    Some(format!("allowed but logged {errors:?}"))
                } else if expected == ERROR
                    && matches!(
                        state,
                        St::Instantiated | St::InitializationMode | St::StepComplete
                    )
                    && !probe_error(&host, c)
                {
                    Some("refused but the instance did not enter the error state".into())
                } else {
                    None
                };
                if let Some(p) = problem {
                    failures.push(format!("{} {function} in {state:?}: {p}", s.id));
                }
                if !freed {
                    // SAFETY: live instance, freed once.
                    unsafe { host.lib.fmi2FreeInstance(c) };
                }
                pairs += 1;
            }
        }
        // fmi2Instantiate is allowed in the start state only: every pair above began
        // with it; the wrong-GUID and NULL-argument refusals are in abi.rs.
    }
    println!(
        "conformance: {} (function, state) pairs per FMU, {pairs} calls over both FMUs \
         (+ fmi2Instantiate in `start`); unreachable: stepInProgress, stepFailed, \
         stepCanceled, fatal",
        TABLE.len() * STATES.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(pairs, 2 * 43 * 5);
}

#[test]
fn after_an_error_the_instance_recovers_only_by_reset_or_a_saved_state() {
    for s in &SUBJECTS {
        let host = Host::new(s.id);
        let lib = &host.lib;
        let (c, _) = enter(&host, "cf-recover", St::StepComplete);
        // SAFETY: `c` is live; all pointers valid.
        unsafe {
            let mut saved = null_mut();
            assert_eq!(lib.fmi2GetFMUstate(c, &mut saved), OK);
            assert_eq!(lib.fmi2DoStep(c, 7.0, H, 1), ERROR, "wrong time");
            assert_eq!(
                lib.fmi2DoStep(c, H, H, 1),
                ERROR,
                "right time, but in error"
            );
            assert_eq!(lib.fmi2Terminate(c), ERROR);
            // A state saved before the error continues the simulation.
            assert_eq!(lib.fmi2SetFMUstate(c, saved), OK);
            assert_eq!(lib.fmi2DoStep(c, H, H, 1), OK);
            assert_eq!(lib.fmi2FreeFMUstate(c, &mut saved), OK);
            // Reset starts over.
            assert_eq!(lib.fmi2DoStep(c, 0.0, H, 1), ERROR);
            assert_eq!(lib.fmi2Reset(c), OK);
            assert_eq!(lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(lib.fmi2EnterInitializationMode(c), OK);
            assert_eq!(lib.fmi2ExitInitializationMode(c), OK);
            assert_eq!(lib.fmi2DoStep(c, 0.0, H, 1), OK);
            lib.fmi2FreeInstance(c);
        }
    }
}

/// An instance driven to step complete at t = 0 (no stop time), after `configure` ran
/// in the instantiated state.
fn initialised(host: &Host, name: &str, configure: impl FnOnce(fmi2Component)) -> fmi2Component {
    let c = host.instantiate(name);
    assert!(!c.is_null());
    configure(c);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(host.lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(host.lib.fmi2EnterInitializationMode(c), OK);
        assert_eq!(host.lib.fmi2ExitInitializationMode(c), OK);
    }
    c
}

fn set_real(host: &Host, c: fmi2Component, name: &str, value: f64) -> fmi2Status {
    // SAFETY: live instance, one value.
    unsafe { host.lib.fmi2SetReal(c, &host.vr(name), 1, &value) }
}

fn get_real(host: &Host, c: fmi2Component, name: &str) -> (fmi2Status, f64) {
    let mut value = f64::NAN;
    // SAFETY: live instance, one value.
    let status = unsafe { host.lib.fmi2GetReal(c, &host.vr(name), 1, &mut value) };
    (status, value)
}

/// The type element of every variable of the FMU's own `modelDescription.xml` (its
/// tag and attributes, under the variable's name), and the description of every
/// `<SimpleType>` by name.
struct Declarations {
    variables: Vec<(String, String, HashMap<String, String>)>,
    types: HashMap<String, String>,
}

fn declarations(host: &Host) -> Declarations {
    use quick_xml::events::Event;
    let xml = std::fs::read_to_string(host.fmu.archive_path().join("modelDescription.xml"))
        .expect("modelDescription.xml");
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut d = Declarations {
        variables: Vec::new(),
        types: HashMap::new(),
    };
    let mut name = String::new();
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attributes: HashMap<String, String> = e
                    .attributes()
                    .map(|a| {
                        let a = a.expect("attribute");
                        let value = a
                            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                            .expect("attribute value")
                            .into_owned();
                        (a.key.as_ref().to_string(), value)
                    })
                    .collect();
                let tag = e.name().as_ref().to_string();
                match tag.as_str() {
                    "ScalarVariable" => name = attributes["name"].clone(),
                    "SimpleType" => {
                        let description = attributes.get("description").cloned();
                        d.types
                            .insert(attributes["name"].clone(), description.unwrap_or_default());
                    }
                    "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
                        if !name.is_empty() =>
                    {
                        d.variables.push((name.clone(), tag, attributes));
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    d
}

/// Real variables with their declared `min` and `max`.
fn declared_ranges(host: &Host) -> Vec<(String, Option<f64>, Option<f64>)> {
    declarations(host)
        .variables
        .into_iter()
        .filter(|(_, tag, _)| tag == "Real")
        .map(|(name, _, a)| {
            let num = |k: &str| a.get(k).map(|v| v.parse::<f64>().unwrap());
            (name, num("min"), num("max"))
        })
        .collect()
}

#[test]
fn lambdas_max_is_lemma_1s_bound_for_the_plants_largest_cart_mass() {
    // Lemma 1: the estimate converges for 0 < Lambda < 2 M_act, M_act = M + m sin^2 theta >= M.
    let max_of = |id: &str, name: &str| {
        declared_ranges(&Host::new(id))
            .into_iter()
            .find(|(n, _, _)| n == name)
            .and_then(|(_, _, max)| max)
            .unwrap_or_else(|| panic!("{id}.{name} declares a max"))
    };
    let (lambda, cart) = (max_of("fmu_controller", "Lambda"), max_of("fmu_plant", "M"));
    assert_eq!(
        lambda,
        2.0 * cart,
        "Lambda's max {lambda} against the plant's M up to {cart}"
    );
}

#[test]
fn every_declared_range_is_enforced_with_name_and_range_and_bounds_are_accepted() {
    let mut checked = 0;
    for s in &SUBJECTS {
        let host = Host::new(s.id);
        for (name, min, max) in declared_ranges(&host) {
            let bad = [
                min.map(|m| m - m.abs().max(1e-12)),
                max.map(|m| m + m.abs().max(1e-12)),
            ];
            let has_range = min.is_some() || max.is_some();
            let values = bad
                .into_iter()
                .flatten()
                .chain(has_range.then_some(f64::NAN));
            for value in values {
                let tag = format!("range-{}-{name}-{value}", s.id);
                let c = host.instantiate(&tag);
                assert_eq!(set_real(&host, c, &name, value), ERROR, "{tag}");
                let lines = logged(&tag);
                assert!(
                    lines
                        .iter()
                        .any(|m| m.contains(&format!("{name} = {value}")) && m.contains("allowed")),
                    "{tag}: {lines:?}"
                );
                // SAFETY: live instance, freed once.
                unsafe { host.lib.fmi2FreeInstance(c) };
                checked += 1;
            }
            for bound in [min, max].into_iter().flatten() {
                let tag = format!("bound-{}-{name}", s.id);
                let c = host.instantiate(&tag);
                assert_eq!(set_real(&host, c, &name, bound), OK, "{name} = {bound}");
                // SAFETY: live instance, freed once.
                unsafe { host.lib.fmi2FreeInstance(c) };
            }
        }
    }
    println!("ranges: {checked} out-of-range values refused by name and range");
    assert!(checked >= 20, "only {checked} out-of-range cases");
}

/// Every choice parameter (an `<Integer>` with a `declaredType`, `min` and `max`; the
/// representation every master can set, `docs/architecture.md`): an undefined code is
/// refused with `fmi2Error` and a log line naming the variable, the value and every
/// allowed code with its meaning (the declared type's description), and nothing is
/// written, also when it comes with a valid code in the same call.
#[test]
fn undefined_codes_are_refused_with_every_code_and_its_meaning() {
    let mut checked = 0;
    let mut names = Vec::new();
    for s in &SUBJECTS {
        let host = Host::new(s.id);
        let d = declarations(&host);
        let coded: Vec<_> = d
            .variables
            .iter()
            .filter(|(_, tag, a)| tag == "Integer" && a.contains_key("declaredType"))
            .collect();
        assert!(!coded.is_empty(), "{}: no choice parameter", s.id);
        for (name, _, a) in coded {
            names.push(name.clone());
            assert!(
                !d.variables.iter().any(|(_, tag, _)| tag == "Enumeration"),
                "{}: an <Enumeration> that OSP masters skip",
                s.id
            );
            let int = |k: &str| a[k].parse::<i32>().unwrap();
            let (min, max, start) = (int("min"), int("max"), int("start"));
            assert_eq!(min, 1, "{name}");
            let meanings = &d.types[&a["declaredType"]];
            for code in 1..=max {
                assert!(
                    meanings.contains(&format!("{code} = ")),
                    "{name}: {meanings}"
                );
            }
            let vr = host.vr(name);
            for bad in [0, -1, max + 1, i32::MAX, i32::MIN] {
                let other = if start == max { 1 } else { max };
                for (vrs, values) in [(vec![vr], vec![bad]), (vec![vr, vr], vec![other, bad])] {
                    let tag = format!("code-{}-{name}-{bad}-{}", s.id, vrs.len());
                    let c = host.instantiate(&tag);
                    // SAFETY: live instance; both arrays hold `vrs.len()` elements.
                    let status = unsafe {
                        host.lib
                            .fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), values.as_ptr())
                    };
                    assert_eq!(status, ERROR, "{tag}");
                    let lines = logged(&tag);
                    assert!(
                        lines.iter().any(|m| m.contains(&format!("{name} = {bad}"))
                            && m.contains("allowed")
                            && m.contains(meanings.as_str())),
                        "{tag}: {lines:?} should name {name}, {bad} and {meanings}"
                    );
                    let mut now = 0;
                    // SAFETY: live instance (in `error`, where get is allowed), one value.
                    assert_eq!(unsafe { host.lib.fmi2GetInteger(c, &vr, 1, &mut now) }, OK);
                    assert_eq!(now, start, "{tag}: a refused set wrote {now}");
                    // SAFETY: live instance, freed once.
                    unsafe { host.lib.fmi2FreeInstance(c) };
                    checked += 1;
                }
            }
        }
    }
    println!("codes: {checked} undefined codes refused with every code and its meaning");
    names.sort_unstable();
    let every = [
        "disturbance",
        "estimator",
        "force_source",
        "law",
        "lei_reading",
        "switching",
        "wu_reading",
    ];
    assert_eq!(names, every, "the choice parameters of both FMUs");
    assert_eq!(
        checked,
        every.len() * 5 * 2,
        "five bad codes, two calls each"
    );
}

#[test]
fn wrong_targets_are_refused_and_change_nothing() {
    type Misuse = fn(&Host, fmi2Component) -> fmi2Status;
    // SAFETY (every entry): a live instance; every array holds one element.
    let cases: [(&str, Misuse, &str); 7] = [
        (
            "unknown vr",
            |h, c| unsafe { h.lib.fmi2SetReal(c, &9999, 1, &1.0) },
            "unknown value reference 9999",
        ),
        (
            "unknown vr (get)",
            |h, c| unsafe { h.lib.fmi2GetReal(c, &9999, 1, &mut 0.0) },
            "unknown value reference 9999",
        ),
        (
            "an output",
            |h, c| unsafe { h.lib.fmi2SetReal(c, &h.vr("x"), 1, &1.0) },
            "x (Output, Continuous) cannot be set",
        ),
        (
            "a fixed parameter after initialisation",
            |h, c| unsafe { h.lib.fmi2SetReal(c, &h.vr("M"), 1, &30.0) },
            "M (Parameter, Fixed) cannot be set",
        ),
        (
            "SetInteger on a Real",
            |h, c| unsafe { h.lib.fmi2SetInteger(c, &h.vr("F"), 1, &1) },
            "unknown value reference 10",
        ),
        (
            "SetBoolean on a Real",
            |h, c| unsafe { h.lib.fmi2SetBoolean(c, &h.vr("F"), 1, &1) },
            "unknown value reference 10",
        ),
        (
            "SetReal on an enumeration",
            |h, c| unsafe { h.lib.fmi2SetReal(c, &h.vr("disturbance"), 1, &1.0) },
            "unknown value reference 4",
        ),
    ];
    let host = Host::new("fmu_plant");
    for (what, misuse, reason) in cases {
        let tag = format!("target-{what}");
        let c = initialised(&host, &tag, |_| {});
        assert_eq!(set_real(&host, c, "F", 3.0), OK);
        assert_eq!(misuse(&host, c), ERROR, "{what}");
        let lines = logged(&tag);
        assert!(
            lines.iter().any(|m| m.contains(reason)),
            "{what}: {lines:?}"
        );
        // In `error` the values stay readable and unchanged ("loses nothing").
        assert_eq!(get_real(&host, c, "x"), (OK, 0.0), "{what}");
        assert_eq!(get_real(&host, c, "M"), (OK, 24.0), "{what}");
        assert_eq!(get_real(&host, c, "F"), (OK, 3.0), "{what}");
        // SAFETY: live instance, freed once.
        unsafe { host.lib.fmi2FreeInstance(c) };
    }
    // A constant and a calculated parameter, in every state that allows fmi2SetReal (the
    // shipped FMUs have neither; the test-only FMU runs on the same layer).
    let test_fmu = Host::panic_fmu();
    for name in ["k", "twice_trigger"] {
        for state in [St::Instantiated, St::InitializationMode, St::StepComplete] {
            let tag = format!("target-{name}-{state:?}");
            let (c, _) = enter(&test_fmu, &tag, state);
            assert_eq!(set_real(&test_fmu, c, name, 2.0), ERROR, "{tag}");
            assert!(
                logged(&tag)
                    .iter()
                    .any(|m| m.contains(&format!("{name} (")) && m.contains("cannot be set")),
                "{tag}: {:?}",
                logged(&tag)
            );
            // SAFETY: live instance, freed once.
            unsafe { test_fmu.lib.fmi2FreeInstance(c) };
        }
    }
    // A multi-value set with one bad entry writes none of them.
    let c = host.instantiate("target-partial");
    let (vrs, values) = ([host.vr("M"), host.vr("L")], [30.0, -1.0]);
    // SAFETY: live instance; both arrays hold two elements.
    unsafe {
        assert_eq!(
            host.lib.fmi2SetReal(c, vrs.as_ptr(), 2, values.as_ptr()),
            ERROR
        );
    }
    assert_eq!(
        get_real(&host, c, "M"),
        (OK, 24.0),
        "M not written when L was refused"
    );
    // SAFETY: live instance, freed once.
    unsafe { host.lib.fmi2FreeInstance(c) };
}

/// Steps `c` `n` times from 0 by `H`; every `fmi2OK` must leave every output finite,
/// every refusal must be logged. Returns the statuses.
fn step_and_check(
    host: &Host,
    c: fmi2Component,
    tag: &str,
    outputs: &[&str],
    n: usize,
) -> Vec<fmi2Status> {
    let mut statuses = Vec::new();
    for k in 0..n {
        // SAFETY: live instance.
        let status = unsafe { host.lib.fmi2DoStep(c, k as f64 * H, H, 1) };
        statuses.push(status);
        if status != OK {
            assert_eq!(status, ERROR, "{tag}: only OK or Error");
            assert!(!logged(tag).is_empty(), "{tag}: refused without a log line");
            break;
        }
        for name in outputs {
            let (s, y) = get_real(host, c, name);
            assert!(s == OK && y.is_finite(), "{tag}: {name} = {y} with fmi2OK");
        }
    }
    statuses
}

#[test]
fn hostile_values_give_an_error_or_finite_outputs_never_nan_with_ok() {
    let mut tally = [0usize; 2];
    let plant = Host::new("fmu_plant");
    let plant_outputs = ["x", "v", "theta", "omega", "F_applied", "d1", "d2"];
    for input in ["F", "d1_ext", "d2_ext"] {
        for value in HOSTILE {
            let tag = format!("hostile-plant-{input}-{value}");
            let c = initialised(&plant, &tag, |_| {});
            assert_eq!(
                set_real(&plant, c, input, value),
                OK,
                "inputs are checked at the step"
            );
            let statuses = step_and_check(&plant, c, &tag, &plant_outputs, 200);
            if value.is_nan() || value.is_infinite() {
                assert_eq!(statuses, [ERROR], "{tag}");
            } else if value.abs() <= 10.0 {
                assert!(
                    !statuses.contains(&ERROR),
                    "{tag}: a moderate input refused"
                );
            }
            tally[usize::from(statuses.contains(&ERROR))] += 1;
            // SAFETY: live instance, freed once.
            unsafe { plant.lib.fmi2FreeInstance(c) };
        }
    }
    // Initial states, with the paper's friction and drag: refused at the set outside
    // their declared ranges (|theta0| <= pi/2 …), else stepped.
    let ranges = declared_ranges(&plant);
    for parameter in ["theta0", "omega0", "x0", "v0"] {
        let (_, min, max) = ranges
            .iter()
            .find(|(name, _, _)| name == parameter)
            .unwrap_or_else(|| panic!("{parameter} is declared"));
        let (min, max) = (min.expect("a min"), max.expect("a max"));
        for value in HOSTILE.into_iter().filter(|v| v.is_finite()) {
            let tag = format!("hostile-plant-{parameter}-{value}");
            if !(min..=max).contains(&value) {
                let c = plant.instantiate(&tag);
                assert_eq!(set_real(&plant, c, parameter, value), ERROR, "{tag}");
                // SAFETY: live instance, freed once.
                unsafe { plant.lib.fmi2FreeInstance(c) };
                tally[1] += 1;
                continue;
            }
            let c = initialised(&plant, &tag, |c| {
                assert_eq!(set_real(&plant, c, parameter, value), OK);
                // SAFETY: live instance; `disturbance` = paper (2).
                unsafe { plant.lib.fmi2SetInteger(c, &plant.vr("disturbance"), 1, &2) };
            });
            assert_eq!(set_real(&plant, c, "F", 10.0), OK);
            let statuses = step_and_check(&plant, c, &tag, &plant_outputs, 200);
            tally[usize::from(statuses.contains(&ERROR))] += 1;
            // SAFETY: live instance, freed once.
            unsafe { plant.lib.fmi2FreeInstance(c) };
        }
    }
    let controller = Host::new("fmu_controller");
    let controller_outputs = ["F", "x_ref", "e", "s", "N_hat"];
    for law in [1, 2, 3] {
        for input in ["x", "v", "theta", "omega", "F_applied"] {
            for value in HOSTILE {
                let tag = format!("hostile-controller-{law}-{input}-{value}");
                let c = initialised(&controller, &tag, |c| {
                    // SAFETY: live instance.
                    unsafe {
                        controller
                            .lib
                            .fmi2SetInteger(c, &controller.vr("law"), 1, &law)
                    };
                });
                assert_eq!(set_real(&controller, c, input, value), OK);
                let statuses = step_and_check(&controller, c, &tag, &controller_outputs, 50);
                if value.is_nan() || value.is_infinite() {
                    assert_eq!(statuses, [ERROR], "{tag}");
                } else if value.abs() <= 10.0 {
                    assert!(
                        !statuses.contains(&ERROR),
                        "{tag}: a moderate input refused"
                    );
                }
                tally[usize::from(statuses.contains(&ERROR))] += 1;
                // SAFETY: live instance, freed once.
                unsafe { controller.lib.fmi2FreeInstance(c) };
            }
        }
    }
    println!(
        "hostile values: {} runs, {} with finite outputs throughout, {} refused with fmi2Error",
        tally[0] + tally[1],
        tally[0],
        tally[1]
    );
    // Every run ended one of the two ways: 3 plant inputs and 3 laws × 5 controller inputs
    // with each of the 14 hostile values, 4 initial conditions with the 11 finite ones.
    let non_finite = HOSTILE.iter().filter(|v| !v.is_finite()).count();
    assert_eq!(
        tally[0] + tally[1],
        (3 + 15) * HOSTILE.len() + 4 * (14 - non_finite)
    );
    // Each non-finite input was refused, each moderate one ran through (asserted per run
    // above): at least that many of each.
    let moderate = HOSTILE.iter().filter(|v| v.abs() <= 10.0).count();
    assert!(tally[1] >= 18 * non_finite, "{tally:?}");
    assert!(tally[0] >= 18 * moderate, "{tally:?}");
}

#[test]
fn variable_steps_from_1e_6_to_0_1_s_land_exactly_on_t_plus_h() {
    use crane::plant::{Plant, PlantConfig};
    let host = Host::new("fmu_plant");
    let c = initialised(&host, "variable-steps", |_| {});
    let mut reference = Plant::new(PlantConfig::default()).unwrap();
    // Log-uniform step sizes over five decades, from a fixed linear congruential sequence.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let (mut t, mut steps) = (0.0f64, 0);
    while t < 3.0 {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
        let h = 10f64.powf(-6.0 + 5.0 * u);
        let force = 40.0 * (3.0 * t).sin();
        assert_eq!(set_real(&host, c, "F", force), OK);
        // SAFETY: live instance.
        assert_eq!(unsafe { host.lib.fmi2DoStep(c, t, h, 1) }, OK, "h = {h}");
        reference.step(force, h).unwrap();
        t += h;
        let mut last = 0.0;
        // SAFETY: live instance.
        let status = unsafe {
            host.lib
                .fmi2GetRealStatus(c, binding::fmi2StatusKind_fmi2LastSuccessfulTime, &mut last)
        };
        assert_eq!((status, last), (OK, t), "lands exactly on t + h");
        steps += 1;
    }
    let s = reference.outputs().state;
    for (name, want) in [
        ("x", s.x),
        ("v", s.v),
        ("theta", s.theta),
        ("omega", s.omega),
    ] {
        assert_eq!(
            get_real(&host, c, name),
            (OK, want),
            "{name} equals the core plant"
        );
    }
    println!("variable steps: {steps} steps of 1e-6 … 0.1 s to t = {t} s, bit-identical");
    // SAFETY: live instance, freed once.
    unsafe { host.lib.fmi2FreeInstance(c) };
}

/// Regression (found by the fuzzer under valgrind): a freed FMU state, one of another
/// instance, and a second `fmi2FreeInstance` were read from freed memory. Now each
/// state belongs to its instance and is looked up before it is read, and freed
/// components are ignored. (valgrind in `scripts/valgrind.sh` is the proof that nothing
/// is read; this test pins the statuses and messages.)
#[test]
fn freed_and_foreign_fmu_states_are_refused_and_a_second_free_is_ignored() {
    let host = Host::new("fmu_controller");
    let lib = &host.lib;
    let (a, _) = enter(&host, "owner-a", St::StepComplete);
    let (b, _) = enter(&host, "owner-b", St::StepComplete);
    // SAFETY: `a` and `b` are live until freed below; the stale and foreign state
    // pointers are checked by the FMU before any read.
    unsafe {
        let (mut sa, mut sb) = (null_mut(), null_mut());
        assert_eq!(lib.fmi2GetFMUstate(a, &mut sa), OK);
        assert_eq!(lib.fmi2GetFMUstate(b, &mut sb), OK);
        assert_eq!(lib.fmi2SetFMUstate(a, sb), ERROR, "b's state in a");
        assert!(
            logged("owner-a")
                .iter()
                .any(|m| m.contains("not a live state of this instance"))
        );
        assert_eq!(lib.fmi2Reset(a), OK);
        let stale = sa;
        assert_eq!(lib.fmi2FreeFMUstate(a, &mut sa), OK);
        assert_eq!(lib.fmi2SetFMUstate(a, stale), ERROR, "a freed state");
        assert_eq!(lib.fmi2Reset(a), OK);
        let mut again = stale;
        assert_eq!(lib.fmi2FreeFMUstate(a, &mut again), ERROR, "freed twice");
        // b still holds sb: freeing b frees it (valgrind: nothing lost).
        lib.fmi2FreeInstance(b);
        lib.fmi2FreeInstance(b);
        lib.fmi2FreeInstance(a);
        lib.fmi2FreeInstance(a);
    }
}

#[test]
fn null_everywhere_is_an_error_never_a_crash() {
    // The plant declares directional derivatives: a NULL array is then refused as such.
    let directional = if provides_directional_derivative(&Host::new("fmu_plant")) {
        "is NULL"
    } else {
        "not supported"
    };
    use fmi::fmi2::binding::Fmi2Binding;
    type Call = fn(&Fmi2Binding, fmi2Component) -> fmi2Status;
    // Every instance function with a NULL component (valid other arguments).
    // SAFETY (every entry): the FMU must refuse the NULL component before any read.
    let on_null: [(&str, Call); 40] = unsafe {
        [
            ("fmi2SetDebugLogging", |l, c| {
                l.fmi2SetDebugLogging(c, 1, 0, null())
            }),
            ("fmi2SetupExperiment", |l, c| {
                l.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
            }),
            ("fmi2EnterInitializationMode", |l, c| {
                l.fmi2EnterInitializationMode(c)
            }),
            ("fmi2ExitInitializationMode", |l, c| {
                l.fmi2ExitInitializationMode(c)
            }),
            ("fmi2Terminate", |l, c| l.fmi2Terminate(c)),
            ("fmi2Reset", |l, c| l.fmi2Reset(c)),
            ("fmi2GetReal", |l, c| l.fmi2GetReal(c, &0, 1, &mut 0.0)),
            ("fmi2GetInteger", |l, c| l.fmi2GetInteger(c, &0, 1, &mut 0)),
            ("fmi2GetBoolean", |l, c| l.fmi2GetBoolean(c, &0, 1, &mut 0)),
            ("fmi2GetString", |l, c| {
                l.fmi2GetString(c, &0, 1, &mut null())
            }),
            ("fmi2SetReal", |l, c| l.fmi2SetReal(c, &0, 1, &1.0)),
            ("fmi2SetInteger", |l, c| l.fmi2SetInteger(c, &0, 1, &1)),
            ("fmi2SetBoolean", |l, c| l.fmi2SetBoolean(c, &0, 1, &1)),
            ("fmi2SetString", |l, c| {
                l.fmi2SetString(c, &0, 1, &c"x".as_ptr())
            }),
            ("fmi2GetFMUstate", |l, c| {
                l.fmi2GetFMUstate(c, &mut null_mut())
            }),
            ("fmi2SetFMUstate", |l, c| l.fmi2SetFMUstate(c, null_mut())),
            ("fmi2FreeFMUstate", |l, c| {
                l.fmi2FreeFMUstate(c, &mut null_mut())
            }),
            ("fmi2SerializedFMUstateSize", |l, c| {
                l.fmi2SerializedFMUstateSize(c, null_mut(), &mut 0)
            }),
            ("fmi2SerializeFMUstate", |l, c| {
                l.fmi2SerializeFMUstate(c, null_mut(), [0; 8].as_mut_ptr(), 8)
            }),
            ("fmi2DeSerializeFMUstate", |l, c| {
                l.fmi2DeSerializeFMUstate(c, [0; 8].as_ptr(), 8, &mut null_mut())
            }),
            ("fmi2GetDirectionalDerivative", |l, c| {
                l.fmi2GetDirectionalDerivative(c, &0, 1, &0, 1, &1.0, &mut 0.0)
            }),
            ("fmi2SetRealInputDerivatives", |l, c| {
                l.fmi2SetRealInputDerivatives(c, &0, 1, &1, &0.0)
            }),
            ("fmi2GetRealOutputDerivatives", |l, c| {
                l.fmi2GetRealOutputDerivatives(c, &0, 1, &1, &mut 0.0)
            }),
            ("fmi2DoStep", |l, c| l.fmi2DoStep(c, 0.0, H, 1)),
            ("fmi2CancelStep", |l, c| l.fmi2CancelStep(c)),
            ("fmi2GetStatus", |l, c| l.fmi2GetStatus(c, 0, &mut 0)),
            ("fmi2GetRealStatus", |l, c| {
                l.fmi2GetRealStatus(c, 2, &mut 0.0)
            }),
            ("fmi2GetIntegerStatus", |l, c| {
                l.fmi2GetIntegerStatus(c, 0, &mut 0)
            }),
            ("fmi2GetBooleanStatus", |l, c| {
                l.fmi2GetBooleanStatus(c, 3, &mut 0)
            }),
            ("fmi2GetStringStatus", |l, c| {
                l.fmi2GetStringStatus(c, 1, &mut null())
            }),
            ("fmi2EnterEventMode", |l, c| l.fmi2EnterEventMode(c)),
            ("fmi2NewDiscreteStates", |l, c| {
                l.fmi2NewDiscreteStates(c, &mut binding::fmi2EventInfo::default())
            }),
            ("fmi2EnterContinuousTimeMode", |l, c| {
                l.fmi2EnterContinuousTimeMode(c)
            }),
            ("fmi2CompletedIntegratorStep", |l, c| {
                l.fmi2CompletedIntegratorStep(c, 1, &mut 0, &mut 0)
            }),
            ("fmi2SetTime", |l, c| l.fmi2SetTime(c, 0.0)),
            ("fmi2SetContinuousStates", |l, c| {
                l.fmi2SetContinuousStates(c, [0.0; 4].as_ptr(), 4)
            }),
            ("fmi2GetDerivatives", |l, c| {
                l.fmi2GetDerivatives(c, [0.0; 4].as_mut_ptr(), 4)
            }),
            ("fmi2GetEventIndicators", |l, c| {
                l.fmi2GetEventIndicators(c, [0.0; 4].as_mut_ptr(), 0)
            }),
            ("fmi2GetContinuousStates", |l, c| {
                l.fmi2GetContinuousStates(c, [0.0; 4].as_mut_ptr(), 4)
            }),
            ("fmi2GetNominalsOfContinuousStates", |l, c| {
                l.fmi2GetNominalsOfContinuousStates(c, [0.0; 4].as_mut_ptr(), 4)
            }),
        ]
    };
    // Every array or pointer argument NULL (with n > 0), on a live instance in step
    // complete, with the fragment its log line must hold: "is NULL" where the FMU checks
    // the pointer; the reason it refuses first where it never reads the argument (no
    // String variables; a capability it lacks).
    // SAFETY (every entry): the FMU must refuse the NULL pointer before any read.
    let null_args: [(&str, Call, &str); 48] = unsafe {
        [
            (
                "SetDebugLogging categories",
                |l, c| l.fmi2SetDebugLogging(c, 1, 2, null()),
                "is NULL",
            ),
            (
                "GetReal vr",
                |l, c| l.fmi2GetReal(c, null(), 2, [0.0; 2].as_mut_ptr()),
                "is NULL",
            ),
            (
                "GetReal value",
                |l, c| l.fmi2GetReal(c, [20, 21].as_ptr(), 2, null_mut()),
                "is NULL",
            ),
            (
                "GetInteger vr",
                |l, c| l.fmi2GetInteger(c, null(), 1, &mut 0),
                "is NULL",
            ),
            (
                "GetInteger value",
                |l, c| l.fmi2GetInteger(c, &4, 1, null_mut()),
                "is NULL",
            ),
            (
                "GetBoolean vr",
                |l, c| l.fmi2GetBoolean(c, null(), 1, &mut 0),
                "is NULL",
            ),
            (
                "GetBoolean value",
                |l, c| l.fmi2GetBoolean(c, &4, 1, null_mut()),
                "is NULL",
            ),
            (
                "GetString vr",
                |l, c| l.fmi2GetString(c, null(), 1, &mut null()),
                "is NULL",
            ),
            (
                "GetString value",
                |l, c| l.fmi2GetString(c, &4, 1, null_mut()),
                "unknown value reference 4",
            ),
            (
                "SetReal vr",
                |l, c| l.fmi2SetReal(c, null(), 1, &1.0),
                "is NULL",
            ),
            (
                "SetReal value",
                |l, c| l.fmi2SetReal(c, &10, 1, null()),
                "is NULL",
            ),
            (
                "SetInteger vr",
                |l, c| l.fmi2SetInteger(c, null(), 1, &1),
                "is NULL",
            ),
            (
                "SetInteger value",
                |l, c| l.fmi2SetInteger(c, &4, 1, null()),
                "is NULL",
            ),
            (
                "SetBoolean vr",
                |l, c| l.fmi2SetBoolean(c, null(), 1, &1),
                "is NULL",
            ),
            (
                "SetBoolean value",
                |l, c| l.fmi2SetBoolean(c, &4, 1, null()),
                "is NULL",
            ),
            (
                "SetString vr",
                |l, c| l.fmi2SetString(c, null(), 1, &c"x".as_ptr()),
                "is NULL",
            ),
            (
                "SetString value",
                |l, c| l.fmi2SetString(c, &4, 1, null()),
                "unknown value reference 4",
            ),
            (
                "GetFMUstate FMUstate",
                |l, c| l.fmi2GetFMUstate(c, null_mut()),
                "is NULL",
            ),
            (
                "SetFMUstate FMUstate",
                |l, c| l.fmi2SetFMUstate(c, null_mut()),
                "is NULL",
            ),
            (
                "SerializedFMUstateSize FMUstate",
                |l, c| l.fmi2SerializedFMUstateSize(c, null_mut(), &mut 0),
                "is NULL",
            ),
            (
                "SerializedFMUstateSize size",
                |l, c| {
                    let mut s = null_mut();
                    assert_eq!(l.fmi2GetFMUstate(c, &mut s), OK);
                    l.fmi2SerializedFMUstateSize(c, s, null_mut())
                },
                "is NULL",
            ),
            (
                "SerializeFMUstate FMUstate",
                |l, c| l.fmi2SerializeFMUstate(c, null_mut(), [0; 8].as_mut_ptr(), 8),
                "is NULL",
            ),
            (
                "SerializeFMUstate serializedState",
                |l, c| {
                    let mut s = null_mut();
                    assert_eq!(l.fmi2GetFMUstate(c, &mut s), OK);
                    let mut size = 0;
                    assert_eq!(l.fmi2SerializedFMUstateSize(c, s, &mut size), OK);
                    l.fmi2SerializeFMUstate(c, s, null_mut(), size)
                },
                "is NULL",
            ),
            (
                "DeSerializeFMUstate serializedState",
                |l, c| l.fmi2DeSerializeFMUstate(c, null(), 64, &mut null_mut()),
                "is NULL",
            ),
            (
                "DeSerializeFMUstate FMUstate",
                |l, c| {
                    let mut s = null_mut();
                    assert_eq!(l.fmi2GetFMUstate(c, &mut s), OK);
                    let mut size = 0;
                    assert_eq!(l.fmi2SerializedFMUstateSize(c, s, &mut size), OK);
                    let mut bytes = vec![0; size];
                    assert_eq!(l.fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), size), OK);
                    l.fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, null_mut())
                },
                "is NULL",
            ),
            (
                "GetStatus value",
                |l, c| l.fmi2GetStatus(c, 0, null_mut()),
                "is NULL",
            ),
            (
                "GetRealStatus value",
                |l, c| l.fmi2GetRealStatus(c, 2, null_mut()),
                "is NULL",
            ),
            (
                "GetIntegerStatus value",
                |l, c| l.fmi2GetIntegerStatus(c, 0, null_mut()),
                "is NULL",
            ),
            (
                "GetBooleanStatus value",
                |l, c| l.fmi2GetBooleanStatus(c, 3, null_mut()),
                "is NULL",
            ),
            (
                "GetStringStatus value",
                |l, c| l.fmi2GetStringStatus(c, 1, null_mut()),
                "is NULL",
            ),
            (
                "GetDirectionalDerivative vUnknown_ref",
                |l, c| l.fmi2GetDirectionalDerivative(c, null(), 1, &0, 1, &1.0, &mut 0.0),
                directional,
            ),
            (
                "GetDirectionalDerivative vKnown_ref",
                |l, c| l.fmi2GetDirectionalDerivative(c, &0, 1, null(), 1, &1.0, &mut 0.0),
                directional,
            ),
            (
                "GetDirectionalDerivative dvKnown",
                |l, c| l.fmi2GetDirectionalDerivative(c, &0, 1, &0, 1, null(), &mut 0.0),
                directional,
            ),
            (
                "GetDirectionalDerivative dvUnknown",
                |l, c| l.fmi2GetDirectionalDerivative(c, &0, 1, &0, 1, &1.0, null_mut()),
                directional,
            ),
            (
                "SetRealInputDerivatives vr",
                |l, c| l.fmi2SetRealInputDerivatives(c, null(), 1, &1, &0.0),
                "not supported",
            ),
            (
                "SetRealInputDerivatives order",
                |l, c| l.fmi2SetRealInputDerivatives(c, &10, 1, null(), &0.0),
                "not supported",
            ),
            (
                "SetRealInputDerivatives value",
                |l, c| l.fmi2SetRealInputDerivatives(c, &10, 1, &1, null()),
                "not supported",
            ),
            (
                "GetRealOutputDerivatives vr",
                |l, c| l.fmi2GetRealOutputDerivatives(c, null(), 1, &1, &mut 0.0),
                "not supported",
            ),
            (
                "GetRealOutputDerivatives order",
                |l, c| l.fmi2GetRealOutputDerivatives(c, &20, 1, null(), &mut 0.0),
                "not supported",
            ),
            (
                "GetRealOutputDerivatives value",
                |l, c| l.fmi2GetRealOutputDerivatives(c, &20, 1, &1, null_mut()),
                "not supported",
            ),
            (
                "NewDiscreteStates eventInfo",
                |l, c| l.fmi2NewDiscreteStates(c, null_mut()),
                "fmi2NewDiscreteStates",
            ),
            (
                "CompletedIntegratorStep enterEventMode",
                |l, c| l.fmi2CompletedIntegratorStep(c, 1, null_mut(), &mut 0),
                "fmi2CompletedIntegratorStep",
            ),
            (
                "CompletedIntegratorStep terminateSimulation",
                |l, c| l.fmi2CompletedIntegratorStep(c, 1, &mut 0, null_mut()),
                "fmi2CompletedIntegratorStep",
            ),
            (
                "SetContinuousStates x",
                |l, c| l.fmi2SetContinuousStates(c, null(), 4),
                "fmi2SetContinuousStates",
            ),
            (
                "GetDerivatives derivatives",
                |l, c| l.fmi2GetDerivatives(c, null_mut(), 4),
                "fmi2GetDerivatives",
            ),
            (
                "GetEventIndicators eventIndicators",
                |l, c| l.fmi2GetEventIndicators(c, null_mut(), 1),
                "fmi2GetEventIndicators",
            ),
            (
                "GetContinuousStates x",
                |l, c| l.fmi2GetContinuousStates(c, null_mut(), 4),
                "fmi2GetContinuousStates",
            ),
            (
                "GetNominalsOfContinuousStates x_nominal",
                |l, c| l.fmi2GetNominalsOfContinuousStates(c, null_mut(), 4),
                "fmi2GetNominalsOfContinuousStates",
            ),
        ]
    };
    let host = Host::new("fmu_plant");
    for (function, call) in on_null {
        assert_eq!(
            call(&host.lib, null_mut()),
            ERROR,
            "{function} with a NULL component"
        );
    }
    // SAFETY: NULL is ignored by fmi2FreeInstance (§2.1.5).
    unsafe { host.lib.fmi2FreeInstance(null_mut()) };
    for (what, call, reason) in null_args {
        let tag = format!("null-{what}");
        let (c, _) = enter(&host, &tag, St::StepComplete);
        assert_eq!(call(&host.lib, c), ERROR, "{what}");
        assert!(
            logged(&tag).iter().any(|m| m.contains(reason)),
            "{what}: {:?} should say {reason:?}",
            logged(&tag)
        );
        // SAFETY: live instance, freed once (with any FMU state it still holds).
        unsafe { host.lib.fmi2FreeInstance(c) };
    }
    // fmi2FreeFMUstate with a NULL pointer, or a pointer to NULL: "If a null pointer is
    // provided, the call is ignored" (§2.1.8). NULL arrays with n = 0 are fine.
    let (c, _) = enter(&host, "null-FreeFMUstate", St::StepComplete);
    // SAFETY: a live instance; the FMU must not dereference the NULL pointers.
    unsafe {
        assert_eq!(host.lib.fmi2FreeFMUstate(c, null_mut()), OK);
        assert_eq!(host.lib.fmi2FreeFMUstate(c, &mut null_mut()), OK);
        assert_eq!(host.lib.fmi2SetReal(c, null(), 0, null()), OK);
        assert_eq!(host.lib.fmi2GetReal(c, null(), 0, null_mut()), OK);
        host.lib.fmi2FreeInstance(c);
    }
    // fmi2Instantiate: a NULL instance name, GUID, callbacks or logger gives NULL; a
    // NULL resource location is accepted (the FMUs have no resources).
    let guid = host.guid.clone();
    let callbacks = &*host.callbacks as *const _ as *const binding::fmi2CallbackFunctions;
    let no_logger = fmi::fmi2::CallbackFunctions {
        logger: None,
        ..fmi::fmi2::CallbackFunctions::default()
    };
    let no_logger = &no_logger as *const _ as *const binding::fmi2CallbackFunctions;
    let instantiate = |name: *const i8, guid: *const i8, resources: *const i8, functions| {
        // SAFETY: every pointer is NULL or valid for the call.
        unsafe {
            host.lib.fmi2Instantiate(
                name,
                binding::fmi2Type_fmi2CoSimulation,
                guid,
                resources,
                functions,
                0,
                0,
            )
        }
    };
    let name = c"null-instantiate".as_ptr();
    for (what, c) in [
        (
            "instanceName",
            instantiate(null(), guid.as_ptr(), c"".as_ptr(), callbacks),
        ),
        (
            "fmuGUID",
            instantiate(name, null(), c"".as_ptr(), callbacks),
        ),
        (
            "functions",
            instantiate(name, guid.as_ptr(), c"".as_ptr(), null()),
        ),
        (
            "functions->logger",
            instantiate(name, guid.as_ptr(), c"".as_ptr(), no_logger),
        ),
    ] {
        assert!(c.is_null(), "fmi2Instantiate with a NULL {what}");
    }
    let c = instantiate(name, guid.as_ptr(), null(), callbacks);
    assert!(
        !c.is_null(),
        "fmi2Instantiate with a NULL fmuResourceLocation"
    );
    // SAFETY: a live instance, freed once.
    unsafe { host.lib.fmi2FreeInstance(c) };
    // fmi2Instantiate's pointer arguments: instanceName, fmuGUID, functions (and its
    // logger, a field), fmuResourceLocation.
    let pointers = null_args.len() + 1 + 4;
    println!(
        "null: {} functions refuse a NULL component; all {pointers} pointer arguments of \
         the FMI 2.0 functions NULL: {} refused with fmi2Error, fmi2FreeFMUstate's ignored, \
         fmi2Instantiate's give NULL (also with a NULL logger) but for the resource \
         location, which may be NULL",
        on_null.len() + 1,
        null_args.len()
    );
    assert_eq!(
        pointers, 53,
        "every pointer argument of every FMI 2.0 function"
    );
}
