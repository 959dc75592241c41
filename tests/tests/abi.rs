//! The C ABI as an importer sees it: the exported symbols, the C types against the
//! official headers' bindings, the state machine, the GUID check, value references,
//! bad values and FMU-state round trips — through the packaged `.fmu` files only.

use crane_fmu_tests::host::{capture_logs, logged};
use fmi::fmi2::binding;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiStatus};
use fmi_export::fmi2 as ours;
use master::{import, vr};
use std::mem::{align_of, offset_of, size_of};

fn instance(fmu: &Fmi2Import, name: &str) -> InstanceCS {
    capture_logs();
    fmu.instantiate_cs(name, false, true).expect("instantiate")
}

#[test]
fn c_types_match_the_official_headers_bindings() {
    assert_eq!(
        size_of::<ours::Fmi2CallbackFunctions>(),
        size_of::<binding::fmi2CallbackFunctions>()
    );
    assert_eq!(
        align_of::<ours::Fmi2CallbackFunctions>(),
        align_of::<binding::fmi2CallbackFunctions>()
    );
    use binding::fmi2CallbackFunctions as Theirs;
    use ours::Fmi2CallbackFunctions as Ours;
    assert_eq!(offset_of!(Ours, logger), offset_of!(Theirs, logger));
    assert_eq!(
        offset_of!(Ours, allocate_memory),
        offset_of!(Theirs, allocateMemory)
    );
    assert_eq!(
        offset_of!(Ours, free_memory),
        offset_of!(Theirs, freeMemory)
    );
    assert_eq!(
        offset_of!(Ours, step_finished),
        offset_of!(Theirs, stepFinished)
    );
    assert_eq!(
        offset_of!(Ours, component_environment),
        offset_of!(Theirs, componentEnvironment)
    );
    assert_eq!(
        size_of::<ours::Fmi2Status>(),
        size_of::<binding::fmi2Status>()
    );
    assert_eq!(
        size_of::<ours::Fmi2Boolean>(),
        size_of::<binding::fmi2Boolean>()
    );
    assert_eq!(
        size_of::<ours::Fmi2Integer>(),
        size_of::<binding::fmi2Integer>()
    );
    assert_eq!(
        size_of::<ours::Fmi2ValueReference>(),
        size_of::<binding::fmi2ValueReference>()
    );
    assert_eq!(size_of::<ours::Fmi2Byte>(), size_of::<binding::fmi2Byte>());
    assert_eq!(ours::FMI2_OK as u32, binding::fmi2Status_fmi2OK);
    assert_eq!(ours::FMI2_WARNING as u32, binding::fmi2Status_fmi2Warning);
    assert_eq!(ours::FMI2_DISCARD as u32, binding::fmi2Status_fmi2Discard);
    assert_eq!(ours::FMI2_ERROR as u32, binding::fmi2Status_fmi2Error);
    assert_eq!(ours::FMI2_FATAL as u32, binding::fmi2Status_fmi2Fatal);
    assert_eq!(
        ours::FMI2_CO_SIMULATION as u32,
        binding::fmi2Type_fmi2CoSimulation
    );
    assert_eq!(
        ours::FMI2_LAST_SUCCESSFUL_TIME as u32,
        binding::fmi2StatusKind_fmi2LastSuccessfulTime
    );
    assert_eq!(
        ours::FMI2_TERMINATED as u32,
        binding::fmi2StatusKind_fmi2Terminated
    );
}

/// Every function `fmi2Functions.h` of FMI 2.0.5 declares, in its order.
const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[test]
fn every_fmi2_function_is_exported() {
    for id in ["fmu_plant", "fmu_controller"] {
        let fmu = import(id);
        let so = fmu.archive_path().join(format!("binaries/linux64/{id}.so"));
        // SAFETY: loading our own FMU library, which has no initialisers with side effects.
        let lib = unsafe { libloading::Library::new(&so) }.unwrap();
        for name in FMI2_FUNCTIONS {
            // SAFETY: only the symbol's presence is checked; it is not called.
            let symbol = unsafe { lib.get::<*const ()>(name.as_bytes()) };
            assert!(symbol.is_ok(), "{id} does not export {name}");
        }
    }
}

#[test]
fn a_wrong_guid_is_refused_with_null_and_a_log_line() {
    capture_logs();
    let fmu = import("fmu_plant");
    let lib = fmu.binding("fmu_plant").unwrap();
    let callbacks = fmi::fmi2::CallbackFunctions::default();
    let component = unsafe {
        lib.fmi2Instantiate(
            c"wrong-guid".as_ptr(),
            binding::fmi2Type_fmi2CoSimulation,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            c"".as_ptr(),
            &callbacks as *const _ as _,
            0,
            1,
        )
    };
    assert!(component.is_null());
    assert!(
        logged("wrong-guid")
            .iter()
            .any(|m| m.contains("does not match")),
        "{:?}",
        logged("wrong-guid")
    );
    // Model Exchange: the plant has it, the controller has not (NULL and a log line).
    let guid = std::ffi::CString::new(fmu.model_description().guid.clone()).unwrap();
    let me = unsafe {
        lib.fmi2Instantiate(
            c"me".as_ptr(),
            binding::fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            c"".as_ptr(),
            &callbacks as *const _ as _,
            0,
            1,
        )
    };
    assert!(!me.is_null());
    unsafe { lib.fmi2FreeInstance(me) };
    let controller = import("fmu_controller");
    let lib = controller.binding("fmu_controller").unwrap();
    let guid = std::ffi::CString::new(controller.model_description().guid.clone()).unwrap();
    let me = unsafe {
        lib.fmi2Instantiate(
            c"controller-me".as_ptr(),
            binding::fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            c"".as_ptr(),
            &callbacks as *const _ as _,
            0,
            1,
        )
    };
    assert!(me.is_null());
    assert!(
        logged("controller-me")
            .iter()
            .any(|m| m.contains("no Model Exchange interface")),
        "{:?}",
        logged("controller-me")
    );
}

#[test]
fn calls_outside_their_states_return_error_and_log() {
    let fmu = import("fmu_plant");
    // Instantiated: no step, no exit, no terminate.
    let mut plant = instance(&fmu, "sm-instantiated");
    assert!(plant.do_step(0.0, 1e-3, true).is_err());
    assert!(
        logged("sm-instantiated")
            .iter()
            .any(|m| m.contains("illegal call sequence"))
    );
    // After an error only what the standard allows: reset works and starts over.
    assert!(Common::reset(&mut plant).is_ok());
    assert!(Common::exit_initialization_mode(&mut plant).is_err());
    assert!(Common::reset(&mut plant).is_ok());
    assert!(Common::terminate(&mut plant).is_err());

    // Initialisation mode: no step, no second setup.
    let mut plant = instance(&fmu, "sm-init");
    plant.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut plant).unwrap();
    assert!(plant.do_step(0.0, 1e-3, true).is_err());
    assert!(Common::reset(&mut plant).is_ok());

    // Step complete: no going back to initialisation, no fixed parameter.
    let mut plant = instance(&fmu, "sm-step");
    plant.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut plant).unwrap();
    Common::exit_initialization_mode(&mut plant).unwrap();
    assert!(Common::enter_initialization_mode(&mut plant).is_err());
    assert!(
        logged("sm-step")
            .iter()
            .any(|m| m.contains("illegal call sequence"))
    );

    let mut plant = instance(&fmu, "sm-fixed");
    plant.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut plant).unwrap();
    Common::exit_initialization_mode(&mut plant).unwrap();
    assert!(plant.set_real(&[vr(&fmu, "L")], &[2.0]).is_err());
    assert!(
        logged("sm-fixed")
            .iter()
            .any(|m| m.contains("L") && m.contains("cannot be set"))
    );

    // Terminated: outputs can be read, no more steps.
    let mut plant = instance(&fmu, "sm-terminated");
    plant.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut plant).unwrap();
    Common::exit_initialization_mode(&mut plant).unwrap();
    plant.do_step(0.0, 1e-3, true).unwrap();
    Common::terminate(&mut plant).unwrap();
    let mut x = [f64::NAN];
    assert!(plant.get_real(&[vr(&fmu, "x")], &mut x).is_ok() && x[0].is_finite());
    assert!(plant.do_step(1e-3, 1e-3, true).is_err());
}

fn initialised(fmu: &Fmi2Import, name: &str, stop: f64) -> InstanceCS {
    let mut i = instance(fmu, name);
    i.setup_experiment(None, 0.0, Some(stop)).unwrap();
    Common::enter_initialization_mode(&mut i).unwrap();
    Common::exit_initialization_mode(&mut i).unwrap();
    i
}

#[test]
fn unknown_value_references_and_wrong_types_are_errors() {
    let fmu = import("fmu_controller");
    let mut c = initialised(&fmu, "vr-unknown", 1.0);
    let mut v = [0.0];
    assert!(c.get_real(&[9999], &mut v).is_err());
    assert!(
        logged("vr-unknown")
            .iter()
            .any(|m| m.contains("unknown value reference 9999"))
    );
    // `law` is an enumeration (Integer): not readable as a Real.
    let mut c = initialised(&fmu, "vr-type", 1.0);
    assert!(c.get_real(&[vr(&fmu, "law")], &mut v).is_err());
}

#[test]
fn out_of_range_parameters_are_refused_by_name_and_range() {
    let fmu = import("fmu_plant");
    for (name, bad) in [("L", -1.0), ("m", 0.0), ("M", f64::NAN), ("h_max", 1.0)] {
        let tag = format!("range-{name}");
        let mut plant = instance(&fmu, &tag);
        assert!(
            plant.set_real(&[vr(&fmu, name)], &[bad]).is_err(),
            "{name} = {bad}"
        );
        let lines = logged(&tag);
        assert!(
            lines
                .iter()
                .any(|m| m.contains(&format!("{name} = {bad}")) && m.contains("allowed")),
            "{lines:?}"
        );
    }
    let controller = import("fmu_controller");
    let mut c = instance(&controller, "range-Lambda");
    assert!(c.set_real(&[vr(&controller, "Lambda")], &[0.0]).is_err());
    assert!(
        logged("range-Lambda")
            .iter()
            .any(|m| m.contains("Lambda = 0"))
    );
}

#[test]
fn a_non_finite_input_fails_the_step_and_never_yields_nan_with_ok() {
    let fmu = import("fmu_controller");
    let mut c = initialised(&fmu, "nan-input", 1.0);
    c.set_real(&[vr(&fmu, "theta")], &[f64::NAN]).unwrap();
    assert!(c.do_step(0.0, 1e-3, true).is_err());
    assert!(
        logged("nan-input")
            .iter()
            .any(|m| m.contains("theta") && m.contains("not a finite number"))
    );
    let plant = import("fmu_plant");
    let mut p = initialised(&plant, "inf-force", 1.0);
    p.set_real(&[vr(&plant, "F")], &[f64::INFINITY]).unwrap();
    assert!(p.do_step(0.0, 1e-3, true).is_err());
}

#[test]
fn steps_are_checked_against_time_and_stop_time() {
    let fmu = import("fmu_plant");
    let p = initialised(&fmu, "steps", 0.01);
    assert!(
        p.do_step(0.5, 1e-3, true).is_err(),
        "wrong communication point"
    );
    let p = initialised(&fmu, "steps-h", 0.01);
    assert!(p.do_step(0.0, 0.0, true).is_err(), "h = 0");
    let p = initialised(&fmu, "steps-stop", 0.01);
    assert!(p.do_step(0.0, 0.02, true).is_err(), "past the stop time");
    // Variable step sizes land exactly: 1 ms + 2.5 ms + 6.5 ms = 10 ms.
    let p = initialised(&fmu, "steps-variable", 0.01);
    for (t, h) in [(0.0, 1e-3), (1e-3, 2.5e-3), (3.5e-3, 6.5e-3)] {
        p.do_step(t, h, true).unwrap();
    }
}

#[test]
fn reset_returns_to_the_start_values() {
    let fmu = import("fmu_plant");
    let mut p = instance(&fmu, "reset");
    p.set_real(&[vr(&fmu, "x0")], &[1.5]).unwrap();
    p.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut p).unwrap();
    Common::exit_initialization_mode(&mut p).unwrap();
    let mut x = [0.0];
    p.get_real(&[vr(&fmu, "x")], &mut x).unwrap();
    assert_eq!(x[0], 1.5);
    Common::reset(&mut p).unwrap();
    p.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    Common::enter_initialization_mode(&mut p).unwrap();
    Common::exit_initialization_mode(&mut p).unwrap();
    p.get_real(&[vr(&fmu, "x")], &mut x).unwrap();
    assert_eq!(x[0], 0.0);
}

#[test]
fn fmu_state_round_trip_continues_bit_identically() {
    let fmu = import("fmu_plant");
    let h = 1e-3;
    let mut p = initialised(&fmu, "state", 1.0);
    let (force, outputs) = (
        vr(&fmu, "F"),
        [vr(&fmu, "x"), vr(&fmu, "theta"), vr(&fmu, "omega")],
    );
    p.set_real(&[force], &[50.0]).unwrap();
    for k in 0..100 {
        p.do_step(k as f64 * h, h, true).unwrap();
    }
    let saved = p.get_fmu_state().unwrap();
    let run = |p: &mut InstanceCS| {
        for k in 100..300 {
            p.do_step(k as f64 * h, h, true).unwrap();
        }
        let mut y = [0.0; 3];
        p.get_real(&outputs, &mut y).unwrap();
        y
    };
    let first = run(&mut p);
    p.set_fmu_state(&saved).ok().unwrap();
    let again = run(&mut p);
    assert_eq!(first.map(f64::to_bits), again.map(f64::to_bits));
}

/// Steps the controller from `from` to `to` on synthetic measurements; returns the forces.
fn drive_controller(fmu: &Fmi2Import, c: &mut InstanceCS, from: usize, to: usize) -> Vec<u64> {
    let h = 1e-3;
    let inputs = ["x", "v", "theta", "omega", "F_applied"].map(|n| vr(fmu, n));
    let mut forces = Vec::new();
    for k in from..to {
        let t = k as f64 * h;
        let y = [
            0.4 * t * t,
            0.8 * t,
            0.05 * (3.0 * t).sin(),
            0.15 * (3.0 * t).cos(),
            20.0 * (t * 7.0).sin(),
        ];
        c.set_real(&inputs, &y).unwrap();
        c.do_step(t, h, true).unwrap();
        let mut f = [0.0];
        c.get_real(&[vr(fmu, "F")], &mut f).unwrap();
        forces.push(f[0].to_bits());
    }
    forces
}

#[test]
fn serialized_states_continue_bit_identically_and_bad_bytes_are_refused() {
    // Controller, mid-manoeuvre.
    let fmu = import("fmu_controller");
    let mut c = initialised(&fmu, "serialize-controller", 1.0);
    drive_controller(&fmu, &mut c, 0, 300);
    let saved = c.get_fmu_state().unwrap();
    let bytes = c.serialize_fmu_state(&saved).unwrap();
    let first = drive_controller(&fmu, &mut c, 300, 600);
    let restored = c.deserialize_fmu_state(&bytes).unwrap();
    c.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(first, drive_controller(&fmu, &mut c, 300, 600));

    // Plant, mid-manoeuvre.
    let plant = import("fmu_plant");
    let mut p = initialised(&plant, "serialize-plant", 1.0);
    let h = 1e-3;
    p.set_real(&[vr(&plant, "F")], &[40.0]).unwrap();
    for k in 0..150 {
        p.do_step(k as f64 * h, h, true).unwrap();
    }
    let plant_saved = p.get_fmu_state().unwrap();
    let plant_bytes = p.serialize_fmu_state(&plant_saved).unwrap();
    let run = |p: &mut InstanceCS| {
        for k in 150..400 {
            p.do_step(k as f64 * h, h, true).unwrap();
        }
        let mut y = [0.0; 4];
        p.get_real(&["x", "v", "theta", "omega"].map(|n| vr(&plant, n)), &mut y)
            .unwrap();
        y.map(f64::to_bits)
    };
    let first = run(&mut p);
    let restored = p.deserialize_fmu_state(&plant_bytes).unwrap();
    p.set_fmu_state(&restored).ok().unwrap();
    assert_eq!(first, run(&mut p));

    // Bad bytes: each refused with its own reason, in a fresh instance each time.
    let mut wrong_version = bytes.clone();
    wrong_version[16] ^= 0xff;
    let mut corrupted = bytes.clone();
    corrupted[0] = b'X';
    let mut longer = bytes.clone();
    longer.push(0);
    let cases: [(&str, &[u8], &str); 5] = [
        ("truncated", &bytes[..bytes.len() - 3], "truncated"),
        ("corrupted", &corrupted, "not a serialized state"),
        ("version", &wrong_version, "format version"),
        ("other-model", &plant_bytes, "another model"),
        ("longer", &longer, "more than it describes"),
    ];
    for (tag, data, reason) in cases {
        let name = format!("deserialize-{tag}");
        let mut c = initialised(&fmu, &name, 1.0);
        assert!(c.deserialize_fmu_state(data).is_err(), "{tag}");
        assert!(
            logged(&name).iter().any(|m| m.contains(reason)),
            "{tag}: {:?}",
            logged(&name)
        );
    }
}

#[test]
fn the_optional_force_limit_clamps_every_law() {
    let fmu = import("fmu_controller");
    for law in [1, 2, 3] {
        let name = format!("limit-{law}");
        let mut c = instance(&fmu, &name);
        c.set_integer(&[vr(&fmu, "law")], &[law]).unwrap();
        c.set_boolean(&[vr(&fmu, "limit_force")], &[1]).unwrap();
        c.set_real(&[vr(&fmu, "F_max"), vr(&fmu, "P_d")], &[2.0, 30.0])
            .unwrap();
        c.setup_experiment(None, 0.0, Some(1.0)).unwrap();
        Common::enter_initialization_mode(&mut c).unwrap();
        Common::exit_initialization_mode(&mut c).unwrap();
        c.do_step(0.0, 1e-3, true).unwrap();
        let mut f = [0.0];
        c.get_real(&[vr(&fmu, "F")], &mut f).unwrap();
        assert_eq!(f[0], 2.0, "law {law}: a 30 m target asks for more than 2 N");
    }
}

#[test]
fn debug_logging_honours_the_categories_and_errors_always_log() {
    let fmu = import("fmu_plant");
    let calls = |name: &str| {
        logged(name)
            .iter()
            .filter(|m| m.starts_with("fmi2DoStep"))
            .count()
    };
    let mut quiet = initialised(&fmu, "log-quiet", 1.0);
    Common::set_debug_logging(&mut quiet, false, &[]).unwrap();
    quiet.do_step(0.0, 1e-3, true).unwrap();
    assert_eq!(calls("log-quiet"), 0);
    assert!(quiet.do_step(5.0, 1e-3, true).is_err());
    assert!(
        logged("log-quiet")
            .iter()
            .any(|m| m.contains("currentCommunicationPoint")),
        "errors always log"
    );

    let mut traced = initialised(&fmu, "log-calls", 1.0);
    Common::set_debug_logging(&mut traced, false, &[]).unwrap();
    Common::set_debug_logging(&mut traced, true, &["logCalls"]).unwrap();
    traced.do_step(0.0, 1e-3, true).unwrap();
    assert_eq!(calls("log-calls"), 1);
    assert!(Common::set_debug_logging(&mut traced, true, &["noSuchCategory"]).is_err());
}
