//! The ABI of FMI 2.0: the types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`
//! (hand-written; a test in `tests/` checks them against the official headers'
//! bindings), `fmi2Instantiate`, the calls only FMI 2.0 has, and [`export_fmi2!`],
//! which exports every FMI 2.0 function under its plain `fmi2…` name. The work of
//! every call is in [`crate::ffi`], shared with FMI 3.0.

use crate::Model;
use crate::ffi::{self, DISCARD, Experiment, Logger, OK, Request};
use crate::instance::{Call, Interface, Standard};
use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`.
pub type Fmi2Boolean = c_int;
/// `fmi2String`.
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;
/// `fmi2Status` (a C enum).
pub type Fmi2Status = c_int;
/// `fmi2Type` (a C enum).
pub type Fmi2Type = c_int;
/// `fmi2StatusKind` (a C enum).
pub type Fmi2StatusKind = c_int;

/// `fmi2OK`.
pub const FMI2_OK: Fmi2Status = ffi::OK;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = ffi::WARNING;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = ffi::DISCARD;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = ffi::ERROR;
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = ffi::FATAL;
/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: printf-style, hence always called with `"%s"`.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug)]
pub struct Fmi2CallbackFunctions {
    /// `logger`.
    pub logger: Option<Fmi2CallbackLogger>,
    /// `allocateMemory` (unused: the FMU allocates with Rust's allocator).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// `freeMemory` (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// `stepFinished` (unused: no asynchronous steps).
    pub step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    /// `componentEnvironment`, handed back to the logger.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2EventInfo`.
#[repr(C)]
#[derive(Debug)]
pub struct Fmi2EventInfo {
    /// `newDiscreteStatesNeeded`.
    pub new_discrete_states_needed: Fmi2Boolean,
    /// `terminateSimulation`.
    pub terminate_simulation: Fmi2Boolean,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// `valuesOfContinuousStatesChanged`.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `nextEventTimeDefined`.
    pub next_event_time_defined: Fmi2Boolean,
    /// `nextEventTime`.
    pub next_event_time: Fmi2Real,
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: checks the callbacks, then [`ffi::instantiate`] (instance name,
/// FMU type, GUID); on any mismatch logs (when a logger is there) and returns NULL.
///
/// # Safety
/// Pointer arguments are null or valid as FMI 2.0 defines them.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, and the host passes a valid `fmi2CallbackFunctions`.
    let functions = unsafe { &*functions };
    let Some(logger) = functions.logger else {
        return std::ptr::null_mut();
    };
    let interface = match fmu_type {
        FMI2_MODEL_EXCHANGE => Ok(Interface::ModelExchange),
        FMI2_CO_SIMULATION => Ok(Interface::CoSimulation),
        other => Err(format!(
            "fmuType = {other}: neither Model Exchange (0) nor Co-Simulation (1)"
        )),
    };
    // SAFETY: forwarded contract.
    unsafe {
        ffi::instantiate::<M>(Request {
            function: "fmi2Instantiate",
            standard: Standard::Fmi2,
            interface,
            name: instance_name,
            token: fmu_guid,
            token_name: "fmuGUID",
            logger: logger_of(logger, functions.component_environment),
            logging_on: logging_on != 0,
            refusal: None,
        })
    }
}

/// The host's `fmi2CallbackLogger` with its `componentEnvironment`, as the shared layer
/// calls it.
#[cfg(not(target_family = "wasm"))]
fn logger_of(logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment) -> Logger {
    Logger::new(move |name, status, category, message| {
        // SAFETY: the logger was checked non-null at instantiation and the host keeps it
        // valid for the instance's life (FMI 2.0 §2.1.5); every pointer passed is a
        // NUL-terminated string alive for the call, and "%s" consumes exactly one.
        unsafe {
            logger(
                environment,
                name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    })
}

/// In the source-code FMU's module the pointer is the shim's placeholder, and the
/// module logs through the shim.
#[cfg(target_family = "wasm")]
fn logger_of(_: Fmi2CallbackLogger, _: Fmi2ComponentEnvironment) -> Logger {
    crate::wasm::logger()
}

/// `fmi2SetupExperiment`'s arguments as an [`Experiment`].
pub fn experiment(start: Fmi2Real, stop_defined: Fmi2Boolean, stop: Fmi2Real) -> Experiment {
    Experiment {
        start,
        stop: (stop_defined != 0).then_some(stop),
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the last communication point.
///
/// # Safety
/// `c` is null or a live component of model `M`; `value` is writable.
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        ffi::guard::<M>(c, Call::GetStatus, "fmi2GetRealStatus", |comp| {
            let out = ffi::slice_mut(value, 1, "value")?;
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                return Ok(DISCARD);
            }
            out[0] = comp.instance.sim.time;
            Ok(OK)
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never asks to stop).
///
/// # Safety
/// `c` is null or a live component of model `M`; `value` is writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        ffi::guard::<M>(c, Call::GetStatus, "fmi2GetBooleanStatus", |_| {
            let out = ffi::slice_mut(value, 1, "value")?;
            if kind != FMI2_TERMINATED {
                return Ok(DISCARD);
            }
            out[0] = 0;
            Ok(OK)
        })
    }
}

/// `fmi2NewDiscreteStates`: no discrete states and no time events, so the event
/// iteration ends at once.
///
/// # Safety
/// `c` is null or a live component of model `M`; `info` is null or writable.
pub unsafe fn new_discrete_states<M: Model>(
    c: Fmi2Component,
    info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        ffi::guard::<M>(c, Call::NewDiscreteStates, "fmi2NewDiscreteStates", |_| {
            let none = Fmi2EventInfo {
                new_discrete_states_needed: 0,
                terminate_simulation: 0,
                nominals_of_continuous_states_changed: 0,
                values_of_continuous_states_changed: 0,
                next_event_time_defined: 0,
                next_event_time: 0.0,
            };
            ffi::write(info, none, "eventInfo").map(|()| OK)
        })
    }
}

/// Exports every FMI 2.0 function for model `$model` under its plain `fmi2…` name.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod fmi2_exports {
            use super::*;
            use std::ffi::c_char;
            use $crate::ffi;
            use $crate::fmi2::*;
            use $crate::instance::Call;
            use $crate::table::Value;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                categories: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe {
                    ffi::set_debug_logging::<M>(c, "fmi2SetDebugLogging", on != 0, n, categories)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                fmu_type: Fmi2Type,
                guid: Fmi2String,
                _resources: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                _visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe { instantiate::<M>(name, fmu_type, guid, functions, logging_on) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { ffi::free_instance::<M>(c, "fmi2FreeInstance") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                _tolerance_defined: Fmi2Boolean,
                _tolerance: Fmi2Real,
                start: Fmi2Real,
                stop_defined: Fmi2Boolean,
                stop: Fmi2Real,
            ) -> Fmi2Status {
                let e = experiment(start, stop_defined, stop);
                unsafe { ffi::setup_experiment::<M>(c, "fmi2SetupExperiment", e) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    ffi::enter_initialization_mode::<M>(c, "fmi2EnterInitializationMode", None)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    ffi::transition::<M>(
                        c,
                        Call::ExitInitializationMode,
                        "fmi2ExitInitializationMode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { ffi::transition::<M>(c, Call::Terminate, "fmi2Terminate") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { ffi::transition::<M>(c, Call::Reset, "fmi2Reset") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    ffi::get::<M, _>(
                        c,
                        "fmi2GetReal",
                        vr,
                        n,
                        value,
                        n,
                        Value::Real(0.0),
                        Value::real,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    ffi::get::<M, _>(
                        c,
                        "fmi2GetInteger",
                        vr,
                        n,
                        value,
                        n,
                        Value::Integer(0),
                        Value::integer,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                let read = |v: Value| Fmi2Boolean::from(v.boolean());
                unsafe {
                    ffi::get::<M, _>(
                        c,
                        "fmi2GetBoolean",
                        vr,
                        n,
                        value,
                        n,
                        Value::Boolean(false),
                        read,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _value: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { ffi::no_values::<M>(c, Call::Get, "fmi2GetString", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    ffi::set::<M, _>(c, (Call::Set, "fmi2SetReal"), vr, n, value, n, Value::Real)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    ffi::set::<M, _>(
                        c,
                        (Call::SetDiscrete, "fmi2SetInteger"),
                        vr,
                        n,
                        value,
                        n,
                        Value::Integer,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status {
                let wrap = |b: Fmi2Boolean| Value::Boolean(b != 0);
                unsafe {
                    ffi::set::<M, _>(
                        c,
                        (Call::SetDiscrete, "fmi2SetBoolean"),
                        vr,
                        n,
                        value,
                        n,
                        wrap,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _value: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { ffi::no_values::<M>(c, Call::SetDiscrete, "fmi2SetString", vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { ffi::get_fmu_state::<M>(c, "fmi2GetFMUstate", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { ffi::set_fmu_state::<M>(c, "fmi2SetFMUstate", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { ffi::free_fmu_state::<M>(c, "fmi2FreeFMUstate", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe {
                    ffi::serialized_fmu_state_size::<M>(c, "fmi2SerializedFMUstateSize", s, size)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe {
                    ffi::serialize_fmu_state::<M>(c, "fmi2SerializeFMUstate", s, bytes.cast(), size)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe {
                    ffi::deserialize_fmu_state::<M>(
                        c,
                        "fmi2DeSerializeFMUstate",
                        bytes.cast(),
                        size,
                        s,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                unknown: *const Fmi2ValueReference,
                n_unknown: usize,
                known: *const Fmi2ValueReference,
                n_known: usize,
                dv_known: *const Fmi2Real,
                dv_unknown: *mut Fmi2Real,
            ) -> Fmi2Status {
                // FMI 2.0: the seed has one value per known, the result one per unknown.
                let d = ffi::Derivative {
                    unknowns: (unknown, n_unknown),
                    knowns: (known, n_known),
                    seed: (dv_known, n_known),
                    sensitivity: (dv_unknown, n_unknown),
                };
                unsafe {
                    ffi::directional_derivative::<M>(c, "fmi2GetDirectionalDerivative", d, false)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _value: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    ffi::unsupported::<M>(
                        c,
                        Call::SetRealInputDerivatives,
                        "fmi2SetRealInputDerivatives",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _n: usize,
                _order: *const Fmi2Integer,
                _value: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    ffi::unsupported::<M>(
                        c,
                        Call::GetRealOutputDerivatives,
                        "fmi2GetRealOutputDerivatives",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: Fmi2Real,
                h: Fmi2Real,
                _no_set_fmu_state_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { ffi::do_step::<M>(c, "fmi2DoStep", t, h, Ok(()), |_| ()) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { ffi::unsupported::<M>(c, Call::CancelStep, "fmi2CancelStep") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                _kind: Fmi2StatusKind,
                value: *mut Fmi2Status,
            ) -> Fmi2Status {
                unsafe {
                    ffi::discard::<M, _>(c, Call::GetStatus, "fmi2GetStatus", value, NO_ASYNC)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe { get_real_status::<M>(c, kind, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                _kind: Fmi2StatusKind,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe {
                    ffi::discard::<M, _>(
                        c,
                        Call::GetStatus,
                        "fmi2GetIntegerStatus",
                        value,
                        NO_ASYNC,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKind,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { get_boolean_status::<M>(c, kind, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                _kind: Fmi2StatusKind,
                value: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe {
                    ffi::discard::<M, _>(c, Call::GetStatus, "fmi2GetStringStatus", value, NO_ASYNC)
                }
            }
            // Model Exchange: refused by the state machine for a Co-Simulation instance.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { ffi::transition::<M>(c, Call::EnterEventMode, "fmi2EnterEventMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: Fmi2Component,
                info: *mut Fmi2EventInfo,
            ) -> Fmi2Status {
                unsafe { new_discrete_states::<M>(c, info) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    ffi::transition::<M>(
                        c,
                        Call::EnterContinuousTimeMode,
                        "fmi2EnterContinuousTimeMode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                _no_set_prior: Fmi2Boolean,
                enter_event_mode: *mut Fmi2Boolean,
                terminate: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                let name = "fmi2CompletedIntegratorStep";
                unsafe {
                    ffi::completed_integrator_step::<M, _>(c, name, enter_event_mode, terminate, 0)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, t: Fmi2Real) -> Fmi2Status {
                unsafe { ffi::set_time::<M>(c, "fmi2SetTime", t) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                x: *const Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                unsafe { ffi::set_continuous_states::<M>(c, "fmi2SetContinuousStates", x, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: Fmi2Component,
                dx: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                unsafe {
                    ffi::get_vector::<M>(c, Call::GetDerivatives, "fmi2GetDerivatives", dx, n)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                z: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                unsafe {
                    ffi::get_vector::<M>(
                        c,
                        Call::GetEventIndicators,
                        "fmi2GetEventIndicators",
                        z,
                        n,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                unsafe {
                    ffi::get_vector::<M>(
                        c,
                        Call::GetContinuousStates,
                        "fmi2GetContinuousStates",
                        x,
                        n,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                n: usize,
            ) -> Fmi2Status {
                let name = "fmi2GetNominalsOfContinuousStates";
                unsafe { ffi::get_vector::<M>(c, Call::GetNominals, name, x, n) }
            }
        }
    };
}

/// Why FMI 2.0's `fmi2Get{,Integer,String}Status` have nothing to report.
pub const NO_ASYNC: &str = "no asynchronous step, no status to report";

#[cfg(test)]
mod tests {
    //! What reaches the host's logger, in-process: the `fmi` importer's callbacks forward
    //! every line to the `log` crate, which [`Lines`] records per instance name.
    use super::*;
    use crate::table::Value;
    use crate::test_model::TestModel;
    use std::ffi::{CStr, CString};
    use std::sync::Mutex;

    static LINES: Mutex<Vec<(String, log::Level, String)>> = Mutex::new(Vec::new());

    struct Lines;

    impl log::Log for Lines {
        fn enabled(&self, _: &log::Metadata) -> bool {
            true
        }
        fn log(&self, record: &log::Record) {
            let line = (
                record.target().to_string(),
                record.level(),
                record.args().to_string(),
            );
            LINES.lock().unwrap().push(line);
        }
        fn flush(&self) {}
    }

    /// The lines logged so far by instance `name`.
    fn lines(name: &str) -> Vec<(log::Level, String)> {
        LINES
            .lock()
            .unwrap()
            .iter()
            .filter(|(n, ..)| n == name)
            .map(|(_, level, message)| (*level, message.clone()))
            .collect()
    }

    /// A new instance of the test model named `name`, with `loggingOn` = `logging_on`.
    fn instance(
        name: &std::ffi::CStr,
        logging_on: Fmi2Boolean,
    ) -> (Fmi2Component, Box<fmi::fmi2::CallbackFunctions>) {
        static LOGGER: std::sync::Once = std::sync::Once::new();
        LOGGER.call_once(|| {
            log::set_logger(&Lines).unwrap();
            log::set_max_level(log::LevelFilter::Trace);
        });
        let guid = CString::new(crate::guid::<TestModel>()).unwrap();
        let callbacks = Box::new(fmi::fmi2::CallbackFunctions::default());
        // SAFETY: NUL-terminated strings and a callbacks struct with the layout of ours
        // (checked field by field in tests/tests/abi.rs), alive for the instance.
        let c = unsafe {
            instantiate::<TestModel>(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                (&raw const *callbacks).cast::<Fmi2CallbackFunctions>(),
                logging_on,
            )
        };
        assert!(!c.is_null());
        // `instantiate` silenced panics (right for the cdylib); the test's assertion
        // messages are wanted back.
        drop(std::panic::take_hook());
        (c, callbacks)
    }

    #[test]
    fn errors_are_logged_always_calls_only_when_asked() {
        let (c, _callbacks) = instance(c"log-a", 0);
        // SAFETY: `c` is live until the free at the end; arrays hold what `n` says.
        unsafe {
            assert_eq!(
                ffi::do_step::<TestModel>(c, "fmi2DoStep", 0.0, 1e-3, Ok(()), |_| ()),
                FMI2_ERROR
            );
            let logged = lines("log-a");
            assert_eq!(logged.len(), 1, "{logged:?}");
            assert_eq!(logged[0].0, log::Level::Error);
            assert!(logged[0].1.contains("fmi2DoStep"), "{logged:?}");
            ffi::free_instance::<TestModel>(c, "fmi2FreeInstance");
        }
        let (c, _callbacks) = instance(c"log-b", 0);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                ffi::setup_experiment::<TestModel>(
                    c,
                    "fmi2SetupExperiment",
                    experiment(0.0, 0, 0.0)
                ),
                FMI2_OK
            );
            assert!(lines("log-b").is_empty(), "logging off: no call is logged");
            let calls = [c"logCalls".as_ptr()];
            assert_eq!(
                ffi::set_debug_logging::<TestModel>(
                    c,
                    "fmi2SetDebugLogging",
                    true,
                    1,
                    calls.as_ptr()
                ),
                FMI2_OK
            );
            assert_eq!(
                ffi::enter_initialization_mode::<TestModel>(c, "fmi2EnterInitializationMode", None),
                FMI2_OK
            );
            let logged = lines("log-b");
            assert!(
                logged
                    .iter()
                    .any(|(_, m)| m.contains("fmi2EnterInitializationMode")),
                "{logged:?}"
            );
            assert_eq!(
                ffi::set_debug_logging::<TestModel>(
                    c,
                    "fmi2SetDebugLogging",
                    false,
                    0,
                    std::ptr::null()
                ),
                FMI2_OK
            );
            let before = lines("log-b").len();
            assert_eq!(
                ffi::transition::<TestModel>(
                    c,
                    Call::ExitInitializationMode,
                    "fmi2ExitInitializationMode"
                ),
                FMI2_OK
            );
            assert_eq!(lines("log-b").len(), before, "logging off again");
            ffi::free_instance::<TestModel>(c, "fmi2FreeInstance");
        }
        // `loggingOn` at instantiation enables the default categories (errors and
        // warnings), not the calls.
        let (c, _callbacks) = instance(c"log-e", 1);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                ffi::setup_experiment::<TestModel>(
                    c,
                    "fmi2SetupExperiment",
                    experiment(0.0, 0, 0.0)
                ),
                FMI2_OK
            );
            assert!(lines("log-e").is_empty(), "{:?}", lines("log-e"));
            ffi::free_instance::<TestModel>(c, "fmi2FreeInstance");
        }
    }

    #[test]
    fn directional_derivatives_through_the_entry_point_check_state_pointers_and_lengths() {
        let (c, _callbacks) = instance(c"log-dd", 0);
        let (y, u) = ([3u32], [2u32]);
        let mut out = [7.0];
        let call = |seed: *const f64, out: *mut f64, n_seed: usize, adjoint: bool| {
            let d = ffi::Derivative {
                unknowns: (y.as_ptr(), 1),
                knowns: (u.as_ptr(), 1),
                seed: (seed, n_seed),
                sensitivity: (out, 1),
            };
            // SAFETY: `c` is live until the free; every array holds what its length says
            // or is the NULL under test.
            unsafe {
                ffi::directional_derivative::<TestModel>(
                    c,
                    "fmi2GetDirectionalDerivative",
                    d,
                    adjoint,
                )
            }
        };
        // Instantiated: not allowed (FMI 2.0.5 §4.2.4), and the instance is in error after.
        assert_eq!(call(&1.0, out.as_mut_ptr(), 1, false), FMI2_ERROR);
        let last = lines("log-dd").pop().unwrap().1;
        assert!(last.contains("illegal call sequence"), "{last}");
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                ffi::transition::<TestModel>(c, Call::Reset, "fmi2Reset"),
                FMI2_OK
            );
            assert_eq!(
                ffi::enter_initialization_mode::<TestModel>(c, "fmi2EnterInitializationMode", None),
                FMI2_OK
            );
        }
        // Initialization Mode: the default model has q = 0.5, p = 1, so ∂r/∂u = 0.5.
        assert_eq!(call(&2.0, out.as_mut_ptr(), 1, false), FMI2_OK);
        assert_eq!(out, [1.0]);
        assert_eq!(call(&2.0, out.as_mut_ptr(), 1, true), FMI2_OK);
        assert_eq!(out, [1.0]);
        for (seed, n_seed, expected) in [
            (std::ptr::null(), 1, "the seed is NULL"),
            (&1.0 as *const f64, 2, "the seed"),
        ] {
            // SAFETY: live instance.
            unsafe {
                assert_eq!(
                    ffi::transition::<TestModel>(c, Call::Reset, "fmi2Reset"),
                    FMI2_OK
                )
            };
            unsafe {
                ffi::enter_initialization_mode::<TestModel>(c, "fmi2EnterInitializationMode", None);
            }
            assert_eq!(call(seed, out.as_mut_ptr(), n_seed, false), FMI2_ERROR);
            let last = lines("log-dd").pop().unwrap().1;
            assert!(last.contains(expected), "{expected}: {last}");
        }
        assert_eq!(out, [1.0], "nothing written on an error");
        // SAFETY: live instance, freed once.
        unsafe { ffi::free_instance::<TestModel>(c, "fmi2FreeInstance") };
    }

    #[test]
    fn null_arrays_and_panics_are_refused_with_what_happened() {
        for (n, name, expected) in [
            (1, c"log-c1", "value is NULL"),
            (2, c"log-c2", "value is NULL with 2 elements"),
        ] {
            let (c, _callbacks) = instance(name, 0);
            let vr = [0u32, 1];
            // SAFETY: `c` is live until the free; the NULL array is what is under test.
            unsafe {
                let status = ffi::set::<TestModel, f64>(
                    c,
                    (Call::Set, "fmi2SetReal"),
                    vr.as_ptr(),
                    n,
                    std::ptr::null(),
                    n,
                    Value::Real,
                );
                assert_eq!(status, FMI2_ERROR);
                ffi::free_instance::<TestModel>(c, "fmi2FreeInstance");
            }
            let last = lines(name.to_str().unwrap()).pop().unwrap().1;
            assert!(last.ends_with(expected), "{last}");
        }
        let (c, _callbacks) = instance(c"log-d", 0);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                ffi::setup_experiment::<TestModel>(
                    c,
                    "fmi2SetupExperiment",
                    experiment(0.0, 0, 0.0)
                ),
                FMI2_OK
            );
            assert_eq!(
                ffi::enter_initialization_mode::<TestModel>(c, "fmi2EnterInitializationMode", None),
                FMI2_OK
            );
            assert_eq!(
                ffi::transition::<TestModel>(
                    c,
                    Call::ExitInitializationMode,
                    "fmi2ExitInitializationMode"
                ),
                FMI2_OK
            );
            let u = [2u32];
            let status = ffi::set::<TestModel, f64>(
                c,
                (Call::Set, "fmi2SetReal"),
                u.as_ptr(),
                1,
                &42.0,
                1,
                Value::Real,
            );
            assert_eq!(status, FMI2_OK);
            assert_eq!(
                ffi::do_step::<TestModel>(c, "fmi2DoStep", 0.0, 1e-3, Ok(()), |_| ()),
                FMI2_ERROR
            );
            let last = lines("log-d").pop().unwrap().1;
            assert!(last.contains("the test model panics at u = 42"), "{last}");
            ffi::free_instance::<TestModel>(c, "fmi2FreeInstance");
        }
    }

    #[test]
    fn version_and_types_platform_are_the_standard_strings() {
        // SAFETY: both return static NUL-terminated strings.
        unsafe {
            assert_eq!(CStr::from_ptr(get_version()).to_str(), Ok("2.0"));
            assert_eq!(CStr::from_ptr(get_types_platform()).to_str(), Ok("default"));
        }
    }
}
