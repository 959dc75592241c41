//! The ABI of FMI 3.0: the types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`
//! (hand-written from the headers), the instantiate functions, the calls only FMI 3.0
//! has, and [`export_fmi3!`], which exports all 75 `fmi3…` functions of the header. The work of
//! every call is in [`crate::ffi`], shared with FMI 2.0.
//!
//! What FMI 3.0 adds and these FMUs do not have is exported and refused: the integer
//! and float types other than `Float64`/`Int32`, `String`, `Binary` and Clocks (no
//! variable has them: an empty call succeeds, any value reference is unknown),
//! Co-Simulation's event mode (`eventModeUsed = true` is refused at instantiation),
//! intermediate update, Configuration Mode, Scheduled Execution, directional and
//! adjoint derivatives, output derivatives and variable dependencies (`…Error` with a
//! log line; Scheduled Execution: NULL).

use crate::Model;
use crate::ffi::{self, Experiment, Logger, OK, Request};
use crate::instance::{Call, Interface, Standard};
use std::ffi::{c_char, c_int, c_void};

/// `fmi3Instance`.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3Float64`.
pub type Fmi3Float64 = f64;
/// `fmi3Int32`.
pub type Fmi3Int32 = i32;
/// `fmi3Boolean` (C `bool`). Arrays the host passes in are read as bytes, so that a
/// byte other than 0 or 1 is not undefined behaviour here.
pub type Fmi3Boolean = bool;
/// `fmi3String`.
pub type Fmi3String = *const c_char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Status` (a C enum).
pub type Fmi3Status = c_int;

/// `fmi3LogMessageCallback`.
pub type Fmi3LogMessageCallback =
    unsafe extern "C" fn(Fmi3InstanceEnvironment, Fmi3Status, Fmi3String, Fmi3String);

/// `fmi3GetVersion`.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// The arguments every FMI 3.0 instantiate function has.
#[derive(Debug)]
pub struct Common {
    /// `instanceName`.
    pub name: Fmi3String,
    /// `instantiationToken`.
    pub token: Fmi3String,
    /// `loggingOn`.
    pub logging_on: bool,
    /// `instanceEnvironment`.
    pub environment: Fmi3InstanceEnvironment,
    /// `logMessage` (NULL: no logging).
    pub log: Option<Fmi3LogMessageCallback>,
}

/// `fmi3Instantiate{ModelExchange,CoSimulation,ScheduledExecution}`: [`ffi::instantiate`]
/// with `refusal` for arguments of the interface this FMU cannot honour; NULL and a
/// log line on any mismatch.
///
/// # Safety
/// Pointer arguments are null or valid as FMI 3.0 defines them.
pub unsafe fn instantiate<M: Model>(
    function: &'static str,
    interface: Result<Interface, String>,
    args: Common,
    refusal: Option<String>,
) -> Fmi3Instance {
    // SAFETY: forwarded contract.
    unsafe {
        ffi::instantiate::<M>(Request {
            function,
            standard: Standard::Fmi3,
            interface,
            name: args.name,
            token: args.token,
            token_name: "instantiationToken",
            logger: logger_of(args.log, args.environment),
            logging_on: args.logging_on,
            refusal,
        })
    }
}

/// The host's `fmi3LogMessageCallback` (NULL: no logging) with its
/// `instanceEnvironment`, as the shared layer calls it.
#[cfg(not(target_family = "wasm"))]
fn logger_of(log: Option<Fmi3LogMessageCallback>, environment: Fmi3InstanceEnvironment) -> Logger {
    Logger::new(move |_name, status, category, message| {
        if let Some(log) = log {
            // SAFETY: the host keeps the callback valid as long as the instance (FMI 3.0
            // §2.3.1); every pointer passed is a NUL-terminated string alive for the
            // call, and the message is not a format.
            unsafe { log(environment, status, category.as_ptr(), message.as_ptr()) };
        }
    })
}

/// In the source-code FMU's module a non-NULL pointer is the shim's placeholder, and the
/// module logs through the shim.
#[cfg(target_family = "wasm")]
fn logger_of(log: Option<Fmi3LogMessageCallback>, _: Fmi3InstanceEnvironment) -> Logger {
    log.map_or_else(|| Logger::new(|_, _, _, _| {}), |_| crate::wasm::logger())
}

/// What `fmi3InstantiateCoSimulation`'s own arguments ask that this FMU cannot do.
pub fn co_simulation_refusal(
    event_mode_used: bool,
    n_required_intermediate: usize,
) -> Option<String> {
    if event_mode_used {
        Some("eventModeUsed = true: this FMU has no event mode in Co-Simulation (hasEventMode = false)".into())
    } else if n_required_intermediate > 0 {
        Some(format!(
            "{n_required_intermediate} requiredIntermediateVariables: this FMU provides no intermediate update"
        ))
    } else {
        None
    }
}

/// `fmi3EnterInitializationMode`'s experiment.
pub fn experiment(start: Fmi3Float64, stop_defined: bool, stop: Fmi3Float64) -> Experiment {
    Experiment {
        start,
        stop: stop_defined.then_some(stop),
    }
}

/// `fmi3DoStep`'s output arguments, checked before the step and written after it:
/// no event handling, no request to stop, no early return, the new time.
#[derive(Debug)]
pub struct StepOutputs {
    /// `eventHandlingNeeded`.
    pub event_handling_needed: *mut Fmi3Boolean,
    /// `terminateSimulation`.
    pub terminate_simulation: *mut Fmi3Boolean,
    /// `earlyReturn`.
    pub early_return: *mut Fmi3Boolean,
    /// `lastSuccessfulTime`.
    pub last_successful_time: *mut Fmi3Float64,
}

/// `fmi3DoStep`.
///
/// # Safety
/// `c` is null or a live instance of model `M`; the outputs are null or writable.
pub unsafe fn do_step<M: Model>(c: Fmi3Instance, t: f64, h: f64, out: StepOutputs) -> Fmi3Status {
    // Four comparisons on the stepping path; the list that names the NULL one only when
    // there is one.
    let any_null = out.event_handling_needed.is_null()
        || out.terminate_simulation.is_null()
        || out.early_return.is_null()
        || out.last_successful_time.is_null();
    let check = if !any_null {
        Ok(())
    } else {
        null_step_output(&out)
    };
    // SAFETY: forwarded contract; `done` runs only after `check` found no NULL.
    unsafe {
        ffi::do_step::<M>(c, "fmi3DoStep", t, h, check, |time| {
            *out.event_handling_needed = false;
            *out.terminate_simulation = false;
            *out.early_return = false;
            *out.last_successful_time = time;
        })
    }
}

/// The error naming the first NULL of `fmi3DoStep`'s output arguments.
#[cold]
fn null_step_output(out: &StepOutputs) -> Result<(), String> {
    ffi::writable(&[
        (
            out.event_handling_needed.cast_const().cast(),
            "eventHandlingNeeded",
        ),
        (
            out.terminate_simulation.cast_const().cast(),
            "terminateSimulation",
        ),
        (out.early_return.cast_const().cast(), "earlyReturn"),
        (
            out.last_successful_time.cast_const().cast(),
            "lastSuccessfulTime",
        ),
    ])
}

/// `fmi3UpdateDiscreteStates`' output arguments.
#[derive(Debug)]
pub struct DiscreteOutputs {
    /// `discreteStatesNeedUpdate`, `terminateSimulation`,
    /// `nominalsOfContinuousStatesChanged`, `valuesOfContinuousStatesChanged`,
    /// `nextEventTimeDefined`.
    pub flags: [*mut Fmi3Boolean; 5],
    /// `nextEventTime`.
    pub next_event_time: *mut Fmi3Float64,
}

/// `fmi3UpdateDiscreteStates`: no discrete states and no time events, so the event
/// iteration ends at once.
///
/// # Safety
/// `c` is null or a live instance of model `M`; the outputs are null or writable.
pub unsafe fn update_discrete_states<M: Model>(
    c: Fmi3Instance,
    out: DiscreteOutputs,
) -> Fmi3Status {
    const NAMES: [&str; 5] = [
        "discreteStatesNeedUpdate",
        "terminateSimulation",
        "nominalsOfContinuousStatesChanged",
        "valuesOfContinuousStatesChanged",
        "nextEventTimeDefined",
    ];
    // SAFETY: forwarded contract.
    unsafe {
        ffi::guard::<M>(
            c,
            Call::NewDiscreteStates,
            "fmi3UpdateDiscreteStates",
            |_| {
                for (flag, what) in out.flags.into_iter().zip(NAMES) {
                    ffi::write(flag, false, what)?;
                }
                ffi::write(out.next_event_time, 0.0, "nextEventTime").map(|()| OK)
            },
        )
    }
}

/// `fmi3GetNumberOf{ContinuousStates,EventIndicators}`.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `n` is null or writable.
pub unsafe fn get_number_of<M: Model>(
    c: Fmi3Instance,
    name: &str,
    states: bool,
    n: *mut usize,
) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        ffi::guard::<M>(c, Call::GetNumberOf, name, |comp| {
            let count = if states {
                comp.instance.continuous_states().len()
            } else {
                0
            };
            ffi::write(n, count, name).map(|()| OK)
        })
    }
}

/// Exports `fmi3…` functions that take `(instance, vr, nvr, …)` for a type no variable
/// has, each answered by [`ffi::no_values`].
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_without_values {
    ($call:ident: $($f:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $f(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            n: usize,
            $($arg: $ty),*
        ) -> Fmi3Status {
            $(let _ = $arg;)*
            unsafe { $crate::ffi::no_values::<M>(c, Call::$call, stringify!($f), vr, n) }
        }
    )*};
}

/// Exports `fmi3…` functions this FMU does not support, each answered by
/// [`ffi::unsupported`].
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_unsupported {
    ($call:ident: $($f:ident($($arg:ident: $ty:ty),*);)*) => {$(
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $f(c: Fmi3Instance, $($arg: $ty),*) -> Fmi3Status {
            $(let _ = $arg;)*
            unsafe { $crate::ffi::unsupported::<M>(c, Call::$call, stringify!($f)) }
        }
    )*};
}

/// Exports every FMI 3.0 function for model `$model` under its plain `fmi3…` name.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        mod fmi3_exports {
            use super::*;
            use std::ffi::{c_char, c_int, c_void};
            use $crate::ffi;
            use $crate::fmi3::*;
            use $crate::instance::{Call, Interface};
            use $crate::table::Value;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: Fmi3Instance,
                on: Fmi3Boolean,
                n: usize,
                categories: *const Fmi3String,
            ) -> Fmi3Status {
                unsafe { ffi::set_debug_logging::<M>(c, "fmi3SetDebugLogging", on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
            ) -> Fmi3Instance {
                let args = Common {
                    name,
                    token,
                    logging_on,
                    environment,
                    log,
                };
                let me = Ok(Interface::ModelExchange);
                unsafe { instantiate::<M>("fmi3InstantiateModelExchange", me, args, None) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                _early_return_allowed: Fmi3Boolean,
                _required: *const Fmi3ValueReference,
                n_required: usize,
                environment: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
                _intermediate_update: *const c_void,
            ) -> Fmi3Instance {
                let args = Common {
                    name,
                    token,
                    logging_on,
                    environment,
                    log,
                };
                let refusal = co_simulation_refusal(event_mode_used, n_required);
                let cs = Ok(Interface::CoSimulation);
                unsafe { instantiate::<M>("fmi3InstantiateCoSimulation", cs, args, refusal) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                token: Fmi3String,
                _resources: Fmi3String,
                _visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log: Option<Fmi3LogMessageCallback>,
                _clock_update: *const c_void,
                _lock_preemption: *const c_void,
                _unlock_preemption: *const c_void,
            ) -> Fmi3Instance {
                let args = Common {
                    name,
                    token,
                    logging_on,
                    environment,
                    log,
                };
                let none = Err(
                    "this FMU has no Scheduled Execution interface (see modelDescription.xml)"
                        .into(),
                );
                unsafe { instantiate::<M>("fmi3InstantiateScheduledExecution", none, args, None) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                unsafe { ffi::free_instance::<M>(c, "fmi3FreeInstance") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: Fmi3Instance,
                _tolerance_defined: Fmi3Boolean,
                _tolerance: Fmi3Float64,
                start: Fmi3Float64,
                stop_defined: Fmi3Boolean,
                stop: Fmi3Float64,
            ) -> Fmi3Status {
                let e = Some(experiment(start, stop_defined, stop));
                unsafe { ffi::enter_initialization_mode::<M>(c, "fmi3EnterInitializationMode", e) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe {
                    ffi::transition::<M>(
                        c,
                        Call::ExitInitializationMode,
                        "fmi3ExitInitializationMode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { ffi::transition::<M>(c, Call::EnterEventMode, "fmi3EnterEventMode") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: Fmi3Instance) -> Fmi3Status {
                unsafe { ffi::transition::<M>(c, Call::Terminate, "fmi3Terminate") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: Fmi3Instance) -> Fmi3Status {
                unsafe { ffi::transition::<M>(c, Call::Reset, "fmi3Reset") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::get::<M, _>(
                        c,
                        "fmi3GetFloat64",
                        vr,
                        nvr,
                        values,
                        n,
                        Value::Real(0.0),
                        Value::real,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Int32,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::get::<M, _>(
                        c,
                        "fmi3GetInt32",
                        vr,
                        nvr,
                        values,
                        n,
                        Value::Integer(0),
                        Value::integer,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Boolean,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::get::<M, _>(
                        c,
                        "fmi3GetBoolean",
                        vr,
                        nvr,
                        values,
                        n,
                        Value::Boolean(false),
                        Value::boolean,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::set::<M, _>(
                        c,
                        (Call::Set, "fmi3SetFloat64"),
                        vr,
                        nvr,
                        values,
                        n,
                        Value::Real,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Int32,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::set::<M, _>(
                        c,
                        (Call::Set, "fmi3SetInt32"),
                        vr,
                        nvr,
                        values,
                        n,
                        Value::Integer,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const u8,
                n: usize,
            ) -> Fmi3Status {
                let wrap = |b: u8| Value::Boolean(b != 0);
                unsafe {
                    ffi::set::<M, _>(c, (Call::Set, "fmi3SetBoolean"), vr, nvr, values, n, wrap)
                }
            }
            $crate::fmi3_without_values! { Get:
                fmi3GetFloat32(v: *mut f32, nv: usize);
                fmi3GetInt8(v: *mut i8, nv: usize);
                fmi3GetUInt8(v: *mut u8, nv: usize);
                fmi3GetInt16(v: *mut i16, nv: usize);
                fmi3GetUInt16(v: *mut u16, nv: usize);
                fmi3GetUInt32(v: *mut u32, nv: usize);
                fmi3GetInt64(v: *mut i64, nv: usize);
                fmi3GetUInt64(v: *mut u64, nv: usize);
                fmi3GetString(v: *mut Fmi3String, nv: usize);
                fmi3GetBinary(sizes: *mut usize, v: *mut *const u8, nv: usize);
                fmi3GetClock(v: *mut Fmi3Boolean);
                fmi3GetIntervalDecimal(v: *mut f64, q: *mut c_int);
                fmi3GetIntervalFraction(counters: *mut u64, resolutions: *mut u64, q: *mut c_int);
                fmi3GetShiftDecimal(v: *mut f64);
                fmi3GetShiftFraction(counters: *mut u64, resolutions: *mut u64);
            }
            $crate::fmi3_without_values! { Set:
                fmi3SetFloat32(v: *const f32, nv: usize);
                fmi3SetInt8(v: *const i8, nv: usize);
                fmi3SetUInt8(v: *const u8, nv: usize);
                fmi3SetInt16(v: *const i16, nv: usize);
                fmi3SetUInt16(v: *const u16, nv: usize);
                fmi3SetUInt32(v: *const u32, nv: usize);
                fmi3SetInt64(v: *const i64, nv: usize);
                fmi3SetUInt64(v: *const u64, nv: usize);
                fmi3SetString(v: *const Fmi3String, nv: usize);
                fmi3SetBinary(sizes: *const usize, v: *const *const u8, nv: usize);
                fmi3SetClock(v: *const u8);
                fmi3SetIntervalDecimal(v: *const f64);
                fmi3SetIntervalFraction(counters: *const u64, resolutions: *const u64);
                fmi3SetShiftDecimal(v: *const f64);
                fmi3SetShiftFraction(counters: *const u64, resolutions: *const u64);
            }
            $crate::fmi3_unsupported! { Unsupported:
                fmi3GetNumberOfVariableDependencies(vr: Fmi3ValueReference, n: *mut usize);
                fmi3GetVariableDependencies(
                    dependent: Fmi3ValueReference,
                    element_of_dependent: *mut usize,
                    independents: *mut Fmi3ValueReference,
                    element_of_independents: *mut usize,
                    kinds: *mut c_int,
                    n: usize
                );
                fmi3EnterConfigurationMode();
                fmi3ExitConfigurationMode();
                fmi3ActivateModelPartition(clock: Fmi3ValueReference, time: Fmi3Float64);
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const f64,
                n_seed: usize,
                sensitivity: *mut f64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                let d = ffi::Derivative {
                    unknowns: (unknowns, n_unknowns),
                    knowns: (knowns, n_knowns),
                    seed: (seed, n_seed),
                    sensitivity: (sensitivity, n_sensitivity),
                };
                unsafe {
                    ffi::directional_derivative::<M>(c, "fmi3GetDirectionalDerivative", d, false)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: Fmi3Instance,
                unknowns: *const Fmi3ValueReference,
                n_unknowns: usize,
                knowns: *const Fmi3ValueReference,
                n_knowns: usize,
                seed: *const f64,
                n_seed: usize,
                sensitivity: *mut f64,
                n_sensitivity: usize,
            ) -> Fmi3Status {
                let d = ffi::Derivative {
                    unknowns: (unknowns, n_unknowns),
                    knowns: (knowns, n_knowns),
                    seed: (seed, n_seed),
                    sensitivity: (sensitivity, n_sensitivity),
                };
                unsafe { ffi::directional_derivative::<M>(c, "fmi3GetAdjointDerivative", d, true) }
            }
            $crate::fmi3_unsupported! { GetRealOutputDerivatives:
                fmi3GetOutputDerivatives(
                    vr: *const Fmi3ValueReference,
                    nvr: usize,
                    orders: *const Fmi3Int32,
                    values: *mut f64,
                    n: usize
                );
            }
            $crate::fmi3_unsupported! { EnterStepMode:
                fmi3EnterStepMode();
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: Fmi3Instance,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                unsafe { ffi::get_fmu_state::<M>(c, "fmi3GetFMUState", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(
                c: Fmi3Instance,
                s: Fmi3FmuState,
            ) -> Fmi3Status {
                unsafe { ffi::set_fmu_state::<M>(c, "fmi3SetFMUState", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: Fmi3Instance,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                unsafe { ffi::free_fmu_state::<M>(c, "fmi3FreeFMUState", s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: Fmi3Instance,
                s: Fmi3FmuState,
                size: *mut usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::serialized_fmu_state_size::<M>(c, "fmi3SerializedFMUStateSize", s, size)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: Fmi3Instance,
                s: Fmi3FmuState,
                bytes: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3Status {
                unsafe { ffi::serialize_fmu_state::<M>(c, "fmi3SerializeFMUState", s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: Fmi3Instance,
                bytes: *const Fmi3Byte,
                size: usize,
                s: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                unsafe {
                    ffi::deserialize_fmu_state::<M>(c, "fmi3DeserializeFMUState", bytes, size, s)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Fmi3Instance,
                t: Fmi3Float64,
                h: Fmi3Float64,
                _no_set_fmu_state_prior: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                let out = StepOutputs {
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                };
                unsafe { do_step::<M>(c, t, h, out) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3Status {
                unsafe {
                    ffi::transition::<M>(c, Call::NewDiscreteStates, "fmi3EvaluateDiscreteStates")
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: Fmi3Instance,
                discrete_states_need_update: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                nominals_changed: *mut Fmi3Boolean,
                values_changed: *mut Fmi3Boolean,
                next_event_time_defined: *mut Fmi3Boolean,
                next_event_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                let flags = [
                    discrete_states_need_update,
                    terminate_simulation,
                    nominals_changed,
                    values_changed,
                    next_event_time_defined,
                ];
                unsafe {
                    update_discrete_states::<M>(
                        c,
                        DiscreteOutputs {
                            flags,
                            next_event_time,
                        },
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe {
                    ffi::transition::<M>(
                        c,
                        Call::EnterContinuousTimeMode,
                        "fmi3EnterContinuousTimeMode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: Fmi3Instance,
                _no_set_prior: Fmi3Boolean,
                enter_event_mode: *mut Fmi3Boolean,
                terminate: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                let name = "fmi3CompletedIntegratorStep";
                unsafe {
                    ffi::completed_integrator_step::<M, _>(
                        c,
                        name,
                        enter_event_mode,
                        terminate,
                        false,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, t: Fmi3Float64) -> Fmi3Status {
                unsafe { ffi::set_time::<M>(c, "fmi3SetTime", t) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: Fmi3Instance,
                x: *const Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                unsafe { ffi::set_continuous_states::<M>(c, "fmi3SetContinuousStates", x, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: Fmi3Instance,
                dx: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                let name = "fmi3GetContinuousStateDerivatives";
                unsafe { ffi::get_vector::<M>(c, Call::GetDerivatives, name, dx, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: Fmi3Instance,
                z: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::get_vector::<M>(
                        c,
                        Call::GetEventIndicators,
                        "fmi3GetEventIndicators",
                        z,
                        n,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: Fmi3Instance,
                x: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                unsafe {
                    ffi::get_vector::<M>(
                        c,
                        Call::GetContinuousStates,
                        "fmi3GetContinuousStates",
                        x,
                        n,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: Fmi3Instance,
                x: *mut Fmi3Float64,
                n: usize,
            ) -> Fmi3Status {
                let name = "fmi3GetNominalsOfContinuousStates";
                unsafe { ffi::get_vector::<M>(c, Call::GetNominals, name, x, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3Status {
                unsafe { get_number_of::<M>(c, "fmi3GetNumberOfEventIndicators", false, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: Fmi3Instance,
                n: *mut usize,
            ) -> Fmi3Status {
                unsafe { get_number_of::<M>(c, "fmi3GetNumberOfContinuousStates", true, n) }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    //! The FMI 3.0-only parts, in-process (the black-box suites in `tests/` drive the
    //! exported functions of the packed libraries).
    use super::*;
    use crate::test_model::TestModel;

    #[test]
    fn version_and_the_refusals_of_co_simulation_arguments() {
        // SAFETY: a static NUL-terminated string.
        let version = unsafe { std::ffi::CStr::from_ptr(get_version()) };
        assert_eq!(version.to_str(), Ok("3.0"));
        assert_eq!(co_simulation_refusal(false, 0), None);
        assert!(
            co_simulation_refusal(true, 0)
                .unwrap()
                .contains("eventModeUsed = true")
        );
        let e = co_simulation_refusal(false, 1).unwrap();
        assert!(e.starts_with("1 requiredIntermediateVariables"), "{e}");
        assert_eq!(
            experiment(1.0, false, 9.0),
            Experiment {
                start: 1.0,
                stop: None
            }
        );
        assert_eq!(experiment(1.0, true, 9.0).stop, Some(9.0));
    }

    fn instance() -> Fmi3Instance {
        let token = std::ffi::CString::new(crate::guid::<TestModel>()).unwrap();
        let args = Common {
            name: c"fmi3-test".as_ptr(),
            token: token.as_ptr(),
            logging_on: false,
            environment: std::ptr::null_mut(),
            log: None,
        };
        // SAFETY: valid strings; no logger (NULL is allowed in FMI 3.0).
        let c = unsafe {
            instantiate::<TestModel>(
                "fmi3InstantiateCoSimulation",
                Ok(Interface::CoSimulation),
                args,
                None,
            )
        };
        assert!(!c.is_null());
        drop(std::panic::take_hook());
        c
    }

    #[test]
    fn n_values_must_match_and_step_outputs_must_not_be_null() {
        use crate::table::Value;
        let vr = [0u32];
        let mut x = [0.0];
        let xp = x.as_mut_ptr();
        let (mut a, mut b, mut r, mut t) = (true, true, true, f64::NAN);
        let (pa, pb, pr) = (&raw mut a, &raw mut b, &raw mut r);
        let outputs = |last: *mut f64| StepOutputs {
            event_handling_needed: pa,
            terminate_simulation: pb,
            early_return: pr,
            last_successful_time: last,
        };
        let start = Some(experiment(0.0, false, 0.0));
        // SAFETY: each `c` is live until its free; the arrays hold what the counts say.
        unsafe {
            let get = |c, n_values| {
                ffi::get::<TestModel, f64>(
                    c,
                    "fmi3GetFloat64",
                    vr.as_ptr(),
                    1,
                    xp,
                    n_values,
                    Value::Real(0.0),
                    Value::real,
                )
            };
            let c = instance();
            assert_eq!(get(c, 2), ffi::ERROR, "nValues 2 for one scalar");
            ffi::free_instance::<TestModel>(c, "fmi3FreeInstance");
            let c = instance();
            assert_eq!(get(c, 1), ffi::OK);
            assert_eq!(*xp, 1.0, "p's start value");
            let e = ffi::enter_initialization_mode::<TestModel>(
                c,
                "fmi3EnterInitializationMode",
                start,
            );
            assert_eq!(e, ffi::OK);
            let exit = ffi::transition::<TestModel>(
                c,
                Call::ExitInitializationMode,
                "fmi3ExitInitializationMode",
            );
            assert_eq!(exit, ffi::OK);
            assert_eq!(
                do_step::<TestModel>(c, 0.0, 0.5, outputs(std::ptr::null_mut())),
                ffi::ERROR
            );
            ffi::free_instance::<TestModel>(c, "fmi3FreeInstance");
            let c = instance();
            ffi::enter_initialization_mode::<TestModel>(c, "fmi3EnterInitializationMode", start);
            ffi::transition::<TestModel>(
                c,
                Call::ExitInitializationMode,
                "fmi3ExitInitializationMode",
            );
            assert_eq!(
                do_step::<TestModel>(c, 0.0, 0.5, outputs(&raw mut t)),
                ffi::OK
            );
            assert_eq!((*pa, *pb, *pr, t), (false, false, false, 0.5));
            ffi::free_instance::<TestModel>(c, "fmi3FreeInstance");
        }
        assert_eq!(
            ffi::writable(&[(std::ptr::null(), "earlyReturn")]),
            Err("earlyReturn is NULL".into())
        );
    }
}
