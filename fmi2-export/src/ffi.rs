//! The C side of FMI 2.0: the types of `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` (hand-written; a test in `tests/` checks them against the
//! official headers' bindings), and one generic function per FMI call, which
//! [`export_fmi2!`](crate::export_fmi2) exports under the plain `fmi2…` names.
//!
//! Every call on an instance goes through [`guard`]: null and identity check of the
//! component, the state-machine check ("illegal call sequence" logged, `fmi2Error`),
//! `catch_unwind` so that a panic becomes a status and a log line and never unwinds
//! into the host, and `Result` → status. A call that returns `fmi2Error` leaves the
//! instance in the `error` state, where only what the standard allows still works.
//! Messages go only to the host's logger, always with the format `"%s"`.
//!
//! Pointers the host hands back are checked before they are read where a host bug is
//! common: `fmi2FreeInstance` looks the component up in the registry of live ones
//! ([`LIVE`]), so a second free is ignored as the standard ignores a NULL one; every
//! `fmi2FMUstate` is looked up in the list its instance keeps, so a freed state or one
//! of another instance is refused, and `fmi2FreeInstance` frees the states the host
//! did not ("frees all the allocated memory", FMI 2.0.5 §2.1.5). Other calls on a freed
//! component are undefined by the standard; the identity check catches the common case.

use crate::Model;
use crate::instance::{Call, Instance, Snapshot, State};
use crate::table::Value;
use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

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
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = 4;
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

/// Marks a live component of this layer; cleared on free.
const MAGIC: u64 = 0x6372_616e_652d_666d; // "crane-fm"

/// The addresses of the live components of this library: the only global, touched by
/// `fmi2Instantiate` and `fmi2FreeInstance` only (never on the stepping path).
static LIVE: std::sync::Mutex<Vec<usize>> = std::sync::Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<usize>> {
    // The list stays consistent even if a holder panicked: each push/remove is atomic.
    LIVE.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// What an `fmi2Component` points to.
struct Component<M> {
    magic: u64,
    guid: String,
    instance: Instance<M>,
    name: CString,
    logger: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    logging_on: bool,
    categories: [bool; crate::LOG_CATEGORIES.len()],
    /// The FMU states made by this instance and not yet freed (what `fmi2FMUstate`
    /// points to: a boxed [`Snapshot`]).
    states: Vec<*mut Snapshot<M>>,
}

impl<M> Component<M> {
    /// The snapshot behind `state`, if it is a live state of this instance.
    fn state(&mut self, state: Fmi2FmuState) -> Result<&mut Snapshot<M>, String> {
        if state.is_null() {
            return Err("FMUstate is NULL".into());
        }
        let state = state.cast::<Snapshot<M>>();
        if !self.states.contains(&state) {
            return Err(
                "FMUstate is not a live state of this instance (freed, or made by another)".into(),
            );
        }
        // SAFETY: every pointer in `states` came from `Box::into_raw` in `store` and is
        // removed from the list before it is freed.
        Ok(unsafe { &mut *state })
    }

    /// Stores `snapshot` in `*slot`: a new state when it is NULL, else the live state
    /// it holds (reused, as `fmi2GetFMUstate` allows).
    fn store(&mut self, slot: &mut Fmi2FmuState, snapshot: Snapshot<M>) -> Result<(), String> {
        if slot.is_null() {
            let state = Box::into_raw(Box::new(snapshot));
            self.states.push(state);
            *slot = state.cast();
        } else {
            *self.state(*slot)? = snapshot;
        }
        Ok(())
    }
}

impl<M> Drop for Component<M> {
    fn drop(&mut self) {
        for state in self.states.drain(..) {
            // SAFETY: as in `state`: a live box of this instance, freed exactly once here.
            drop(unsafe { Box::from_raw(state) });
        }
    }
}

const ERROR_CATEGORY: usize = 0;
const CALL_CATEGORY: usize = 2;

impl<M> Component<M> {
    /// Logs `message` if its category is enabled (the check inlined: `logCalls` is
    /// asked on every call).
    #[inline]
    fn log(&self, status: Fmi2Status, category: usize, message: &str) {
        let enabled = category == ERROR_CATEGORY || (self.logging_on && self.categories[category]);
        if enabled {
            self.emit(status, category, message);
        }
    }

    #[cold]
    fn emit(&self, status: Fmi2Status, category: usize, message: &str) {
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let category = CString::new(crate::LOG_CATEGORIES[category].0).unwrap_or_default();
        // SAFETY: the logger was checked non-null at instantiation and the host keeps it
        // valid for the instance's life (FMI 2.0 §2.1.5); every pointer passed is a
        // NUL-terminated string alive for the call, and "%s" consumes exactly one.
        unsafe {
            (self.logger)(
                self.environment,
                self.name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Silences this library's panic hook (its own copy of std in the `cdylib`): a panic
/// is reported through the host's logger by [`guard`], never printed to stderr. (A Rust
/// test that links a model crate's `rlib` shares the hook and may restore it.)
fn silence_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| std::panic::set_hook(Box::new(|_| {})));
}

/// The one guard around every call on an instance.
///
/// # Safety
/// `c` is null or a component returned by [`instantiate`] for the same `M` and not
/// freed.
unsafe fn guard<M: Model>(
    c: Fmi2Component,
    call: Call,
    name: &str,
    op: impl FnOnce(&mut Component<M>) -> Result<Fmi2Status, String>,
) -> Fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    // SAFETY: by the caller's contract `c` came from `instantiate::<M>`, which boxed a
    // `Component<M>`; the magic rejects a freed or foreign component in the common cases.
    let comp = unsafe { &mut *c.cast::<Component<M>>() };
    if comp.magic != MAGIC {
        return FMI2_ERROR;
    }
    comp.log(FMI2_OK, CALL_CATEGORY, name);
    let state = comp.instance.sim.state;
    if !call.allowed_in(state) {
        comp.log(
            FMI2_ERROR,
            ERROR_CATEGORY,
            &format!("illegal call sequence: {name} is not allowed in state {state:?}"),
        );
        comp.instance.sim.state = State::Error;
        return FMI2_ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| op(comp))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            comp.log(FMI2_ERROR, ERROR_CATEGORY, &format!("{name}: {message}"));
            comp.instance.sim.state = State::Error;
            FMI2_ERROR
        }
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            comp.log(
                FMI2_ERROR,
                ERROR_CATEGORY,
                &format!("{name}: internal error (panic): {message}"),
            );
            comp.instance.sim.state = State::Error;
            FMI2_ERROR
        }
    }
}

fn null_array(what: &str, n: usize) -> String {
    match n {
        1 => format!("{what} is NULL"),
        _ => format!("{what} is NULL with {n} elements"),
    }
}

/// A slice from a C array, refusing a null pointer with `n > 0`.
///
/// # Safety
/// A non-null `ptr` points to `n` valid elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(null_array(what, n))
    } else {
        // SAFETY: non-null and, by the caller's contract, `n` valid elements.
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// A mutable slice from a C array, refusing a null pointer with `n > 0`.
///
/// # Safety
/// A non-null `ptr` points to `n` valid, writable elements.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(null_array(what, n))
    } else {
        // SAFETY: non-null and, by the caller's contract, `n` valid writable elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// A string argument, refusing null and invalid UTF-8.
///
/// # Safety
/// A non-null `s` is a NUL-terminated string.
unsafe fn string<'a>(s: Fmi2String, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: checks the callbacks, the instance name, the FMU type and the
/// GUID; on any mismatch logs (when a logger is there) and returns NULL.
///
/// # Safety
/// Pointer arguments are null or valid as FMI 2.0 defines them.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    _resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    silence_panics();
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null, and the host passes a valid `fmi2CallbackFunctions`.
    let functions = unsafe { &*functions };
    let Some(logger) = functions.logger else {
        return std::ptr::null_mut();
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        let mut comp = Box::new(Component::<M> {
            magic: MAGIC,
            guid: crate::guid::<M>(),
            instance: Instance::new(),
            name: CString::new("?").unwrap_or_default(),
            logger,
            environment: functions.component_environment,
            logging_on: logging_on != 0,
            // `logCalls` floods a host's log: only `fmi2SetDebugLogging` turns it on.
            categories: [true, true, false],
            states: Vec::new(),
        });
        // SAFETY: the host passes NUL-terminated strings or NULL (refused).
        let checked = unsafe { string(instance_name, "instanceName") }.and_then(|name| {
            comp.name = CString::new(name).map_err(|_| "instanceName contains NUL".to_string())?;
            if name.is_empty() {
                return Err("instanceName is empty".into());
            }
            if fmu_type != FMI2_CO_SIMULATION {
                return Err(format!(
                    "fmuType = {fmu_type}: this FMU supports Co-Simulation (1) only"
                ));
            }
            // SAFETY: as above.
            let guid = unsafe { string(fmu_guid, "fmuGUID") }?;
            if guid != comp.guid {
                return Err(format!(
                    "fmuGUID {guid} does not match this binary's {}",
                    comp.guid
                ));
            }
            Ok(())
        });
        match checked {
            Ok(()) => {
                let c = Box::into_raw(comp);
                live().push(c as usize);
                c.cast::<c_void>()
            }
            Err(message) => {
                comp.log(
                    FMI2_ERROR,
                    ERROR_CATEGORY,
                    &format!("fmi2Instantiate: {message}"),
                );
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: frees the component and the FMU states it still holds. NULL,
/// an already freed component or a foreign pointer is ignored (not dereferenced).
///
/// # Safety
/// `c` is null or a pointer the host got from `fmi2Instantiate` of this library.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    {
        let mut live = live();
        let Some(i) = live.iter().position(|&p| p == c as usize) else {
            return;
        };
        live.swap_remove(i);
        if live.is_empty() {
            // Give the buffer back: a host may unload the library next, and a static's
            // heap buffer would then be lost (valgrind's "definitely lost").
            *live = Vec::new();
        }
    }
    // SAFETY: `c` was live, so it is a `Component<M>` made by `Box::into_raw` in
    // `instantiate`; it left the registry above, so it is dropped exactly once.
    unsafe {
        guard::<M>(c, Call::FreeInstance, "fmi2FreeInstance", |_| Ok(FMI2_OK));
        (*c.cast::<Component<M>>()).magic = 0;
        drop(Box::from_raw(c.cast::<Component<M>>()));
    }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `c` is null or a live component of model `M`; `categories` holds `n` strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::SetDebugLogging, "fmi2SetDebugLogging", |comp| {
            let names = slice(categories, n, "categories")?;
            let on = logging_on != 0;
            let mut enabled = comp.categories;
            if names.is_empty() {
                enabled = [on; crate::LOG_CATEGORIES.len()];
            }
            for &name in names {
                let name = string(name, "category")?;
                let i = crate::LOG_CATEGORIES
                    .iter()
                    .position(|(c, _)| *c == name)
                    .ok_or_else(|| format!("unknown log category {name:?}"))?;
                enabled[i] = on;
            }
            comp.categories = enabled;
            comp.logging_on = on || enabled.iter().any(|&e| e);
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2SetupExperiment` (the tolerance is ignored: the plant's step is fixed by `h_max`).
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::SetupExperiment, "fmi2SetupExperiment", |comp| {
            let stop = (stop_time_defined != 0).then_some(stop_time);
            comp.instance
                .setup_experiment(start_time, stop)
                .map(|()| FMI2_OK)
        })
    }
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(
            c,
            Call::EnterInitializationMode,
            "fmi2EnterInitializationMode",
            |comp| {
                comp.instance.enter_initialization_mode();
                Ok(FMI2_OK)
            },
        )
    }
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(
            c,
            Call::ExitInitializationMode,
            "fmi2ExitInitializationMode",
            |comp| comp.instance.exit_initialization_mode().map(|()| FMI2_OK),
        )
    }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::Terminate, "fmi2Terminate", |comp| {
            comp.instance.terminate();
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::Reset, "fmi2Reset", |comp| {
            comp.instance.reset();
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2Get{Real,Integer,Boolean}`: `read` turns each value into the C type.
///
/// # Safety
/// `c` is null or a live component of model `M`; the arrays hold `nvr` elements.
pub unsafe fn get<M: Model, T>(
    c: Fmi2Component,
    name: &str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    values: *mut T,
    kind: Value,
    read: impl Fn(Value) -> T,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::Get, name, |comp| {
            let vr = slice(vr, nvr, "vr")?;
            let values = slice_mut(values, nvr, "value")?;
            for (v, out) in vr.iter().zip(values.iter_mut()) {
                *out = read(comp.instance.get(*v, kind)?);
            }
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2Set{Real,Integer,Boolean}` (all values are checked before any is written).
///
/// # Safety
/// `c` is null or a live component of model `M`; the arrays hold `nvr` elements.
pub unsafe fn set<M: Model, T: Copy>(
    c: Fmi2Component,
    name: &str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    values: *const T,
    wrap: impl Fn(T) -> Value,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::Set, name, |comp| {
            let vr = slice(vr, nvr, "vr")?;
            let values = slice(values, nvr, "value")?;
            comp.instance.set(vr, |i| wrap(values[i])).map(|()| FMI2_OK)
        })
    }
}

/// `fmi2GetString`: this project's FMUs have no String variables.
///
/// # Safety
/// `c` is null or a live component of model `M`; the arrays hold `nvr` elements.
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { no_strings::<M>(c, Call::Get, "fmi2GetString", vr, nvr) }
}

/// `fmi2SetString`: this project's FMUs have no String variables.
///
/// # Safety
/// `c` is null or a live component of model `M`; the arrays hold `nvr` elements.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { no_strings::<M>(c, Call::Set, "fmi2SetString", vr, nvr) }
}

unsafe fn no_strings<M: Model>(
    c: Fmi2Component,
    call: Call,
    name: &str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |_| match slice(vr, nvr, "vr")?.first() {
            None => Ok(FMI2_OK),
            Some(v) => Err(format!("unknown value reference {v} for this type")),
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn do_step<M: Model>(c: Fmi2Component, t: Fmi2Real, h: Fmi2Real) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::DoStep, "fmi2DoStep", |comp| {
            comp.instance.do_step(t, h).map(|()| FMI2_OK)
        })
    }
}

/// `fmi2GetFMUstate`: a copy of the whole simulation state (reusing `*state` if set).
///
/// # Safety
/// `c` is null or a live component of model `M`; `state` is null or writable.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, "fmi2GetFMUstate", |comp| {
            let slot = slice_mut(state, 1, "FMUstate")?;
            let snapshot = comp.instance.sim.clone();
            comp.store(&mut slot[0], snapshot).map(|()| FMI2_OK)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, "fmi2SetFMUstate", |comp| {
            let snapshot = comp.state(state)?.clone();
            comp.instance.sim = snapshot;
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2FreeFMUstate` (`*state` = NULL afterwards; freeing NULL is a no-op).
///
/// # Safety
/// `c` is null or a live component of model `M`; `state` is null or writable.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, "fmi2FreeFMUstate", |comp| {
            let Some(slot) = state.as_mut().filter(|s| !s.is_null()) else {
                return Ok(FMI2_OK);
            };
            comp.state(*slot)?;
            let freed = slot.cast::<Snapshot<M>>();
            comp.states.retain(|&s| s != freed);
            drop(Box::from_raw(freed));
            *slot = std::ptr::null_mut();
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `c` is null or a live component of model `M`; `state` is null or a live state of
/// this model; `size` is null or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, "fmi2SerializedFMUstateSize", |comp| {
            let out = slice_mut(size, 1, "size")?;
            out[0] = crate::state::serialize(comp.state(state)?).len();
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be what `fmi2SerializedFMUstateSize` said.
///
/// # Safety
/// `c` is null or a live component of model `M`; `state` is null or a live state of
/// this model; `bytes` is null or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, "fmi2SerializeFMUstate", |comp| {
            let data = crate::state::serialize(comp.state(state)?);
            if size != data.len() {
                return Err(format!(
                    "size = {size}, the serialized state has {} bytes",
                    data.len()
                ));
            }
            let out = slice_mut(bytes.cast::<u8>(), size, "serializedState")?;
            out.copy_from_slice(&data);
            Ok(FMI2_OK)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: checks the format (see [`crate::state`]) before it makes
/// a state (reusing `*state` if set).
///
/// # Safety
/// `c` is null or a live component of model `M`; `bytes` is null or holds `size`
/// bytes; `state` is null or writable and holds null or a live state of this model.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, "fmi2DeSerializeFMUstate", |comp| {
            let slot = slice_mut(state, 1, "FMUstate")?;
            let data = slice(bytes.cast::<u8>(), size, "serializedState")?;
            let snapshot = crate::state::deserialize::<M>(data)?;
            comp.store(&mut slot[0], snapshot).map(|()| FMI2_OK)
        })
    }
}

/// A call this FMU does not support (its capability flag is false, or it is Model
/// Exchange): the state check as for any call, then `fmi2Error` with a log line.
///
/// # Safety
/// `c` is null or a live component of model `M`.
pub unsafe fn unsupported<M: Model>(c: Fmi2Component, call: Call, name: &str) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |_| {
            Err("not supported by this Co-Simulation FMU (see modelDescription.xml)".into())
        })
    }
}

/// `fmi2Get{,Integer,String}Status`: no asynchronous steps, so nothing to report
/// (`value` must still be a writable pointer; it is left as it is).
///
/// # Safety
/// `c` is null or a live component of model `M`; `value` is null or writable.
pub unsafe fn get_status_discard<M: Model, T>(
    c: Fmi2Component,
    name: &str,
    value: *mut T,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::GetStatus, name, |comp| {
            slice_mut(value, 1, "value")?;
            comp.log(
                FMI2_DISCARD,
                1,
                &format!("{name}: no asynchronous step, no status to report"),
            );
            Ok(FMI2_DISCARD)
        })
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
        guard::<M>(c, Call::GetStatus, "fmi2GetRealStatus", |comp| {
            let out = slice_mut(value, 1, "value")?;
            if kind != FMI2_LAST_SUCCESSFUL_TIME {
                return Ok(FMI2_DISCARD);
            }
            out[0] = comp.instance.sim.time;
            Ok(FMI2_OK)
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
        guard::<M>(c, Call::GetStatus, "fmi2GetBooleanStatus", |_| {
            let out = slice_mut(value, 1, "value")?;
            if kind != FMI2_TERMINATED {
                return Ok(FMI2_DISCARD);
            }
            out[0] = 0;
            Ok(FMI2_OK)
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
            use $crate::ffi::*;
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
                unsafe { set_debug_logging::<M>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                fmu_type: Fmi2Type,
                guid: Fmi2String,
                resources: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe {
                    instantiate::<M>(
                        name, fmu_type, guid, resources, functions, visible, logging_on,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: Fmi2Real,
                start: Fmi2Real,
                stop_defined: Fmi2Boolean,
                stop: Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    setup_experiment::<M>(
                        c,
                        tolerance_defined,
                        tolerance,
                        start,
                        stop_defined,
                        stop,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    get::<M, Fmi2Real>(
                        c,
                        "fmi2GetReal",
                        vr,
                        n,
                        value,
                        Value::Real(0.0),
                        |v| match v {
                            Value::Real(x) => x,
                            _ => f64::NAN,
                        },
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
                    get::<M, Fmi2Integer>(
                        c,
                        "fmi2GetInteger",
                        vr,
                        n,
                        value,
                        Value::Integer(0),
                        |v| match v {
                            Value::Integer(i) => i,
                            _ => 0,
                        },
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
                unsafe {
                    get::<M, Fmi2Boolean>(
                        c,
                        "fmi2GetBoolean",
                        vr,
                        n,
                        value,
                        Value::Boolean(false),
                        |v| Fmi2Boolean::from(matches!(v, Value::Boolean(true))),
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
                unsafe { get_string::<M>(c, vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *const Fmi2Real,
            ) -> Fmi2Status {
                unsafe { set::<M, Fmi2Real>(c, "fmi2SetReal", vr, n, value, Value::Real) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { set::<M, Fmi2Integer>(c, "fmi2SetInteger", vr, n, value, Value::Integer) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    set::<M, Fmi2Boolean>(c, "fmi2SetBoolean", vr, n, value, |b| {
                        Value::Boolean(b != 0)
                    })
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                _value: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { set_string::<M>(c, vr, n) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe { serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                _unknown: *const Fmi2ValueReference,
                _n_unknown: usize,
                _known: *const Fmi2ValueReference,
                _n_known: usize,
                _dv_known: *const Fmi2Real,
                _dv_unknown: *mut Fmi2Real,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::GetDirectionalDerivative,
                        "fmi2GetDirectionalDerivative",
                    )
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
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::SetRealInputDerivatives,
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
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::GetRealOutputDerivatives,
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
                unsafe { do_step::<M>(c, t, h) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { unsupported::<M>(c, $crate::instance::Call::CancelStep, "fmi2CancelStep") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                _kind: Fmi2StatusKind,
                value: *mut Fmi2Status,
            ) -> Fmi2Status {
                unsafe { get_status_discard::<M, _>(c, "fmi2GetStatus", value) }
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
                unsafe { get_status_discard::<M, _>(c, "fmi2GetIntegerStatus", value) }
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
                unsafe { get_status_discard::<M, _>(c, "fmi2GetStringStatus", value) }
            }
            // Model Exchange: exported for hosts that bind every symbol; never allowed here.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2EnterEventMode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: Fmi2Component,
                _info: *mut std::ffi::c_void,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2NewDiscreteStates",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2EnterContinuousTimeMode",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                _no_set_prior: Fmi2Boolean,
                _enter_event_mode: *mut Fmi2Boolean,
                _terminate: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2CompletedIntegratorStep",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, _t: Fmi2Real) -> Fmi2Status {
                unsafe { unsupported::<M>(c, $crate::instance::Call::ModelExchange, "fmi2SetTime") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                _x: *const Fmi2Real,
                _n: usize,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2SetContinuousStates",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: Fmi2Component,
                _dx: *mut Fmi2Real,
                _n: usize,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2GetDerivatives",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                _z: *mut Fmi2Real,
                _n: usize,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2GetEventIndicators",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                _x: *mut Fmi2Real,
                _n: usize,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2GetContinuousStates",
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                _x: *mut Fmi2Real,
                _n: usize,
            ) -> Fmi2Status {
                unsafe {
                    unsupported::<M>(
                        c,
                        $crate::instance::Call::ModelExchange,
                        "fmi2GetNominalsOfContinuousStates",
                    )
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    //! What reaches the host's logger, in-process: the `fmi` importer's callbacks forward
    //! every line to the `log` crate, which [`Lines`] records per instance name.
    use super::*;
    use crate::test_model::TestModel;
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
                c"".as_ptr(),
                (&raw const *callbacks).cast::<Fmi2CallbackFunctions>(),
                0,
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
            assert_eq!(do_step::<TestModel>(c, 0.0, 1e-3), FMI2_ERROR);
            let logged = lines("log-a");
            assert_eq!(logged.len(), 1, "{logged:?}");
            assert_eq!(logged[0].0, log::Level::Error);
            assert!(logged[0].1.contains("fmi2DoStep"), "{logged:?}");
            free_instance::<TestModel>(c);
        }
        let (c, _callbacks) = instance(c"log-b", 0);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                setup_experiment::<TestModel>(c, 0, 0.0, 0.0, 0, 0.0),
                FMI2_OK
            );
            assert!(lines("log-b").is_empty(), "logging off: no call is logged");
            let calls = [c"logCalls".as_ptr()];
            assert_eq!(
                set_debug_logging::<TestModel>(c, 1, 1, calls.as_ptr()),
                FMI2_OK
            );
            assert_eq!(enter_initialization_mode::<TestModel>(c), FMI2_OK);
            let logged = lines("log-b");
            assert!(
                logged
                    .iter()
                    .any(|(_, m)| m.contains("fmi2EnterInitializationMode")),
                "{logged:?}"
            );
            assert_eq!(
                set_debug_logging::<TestModel>(c, 0, 0, std::ptr::null()),
                FMI2_OK
            );
            let before = lines("log-b").len();
            assert_eq!(exit_initialization_mode::<TestModel>(c), FMI2_OK);
            assert_eq!(lines("log-b").len(), before, "logging off again");
            free_instance::<TestModel>(c);
        }
        // `loggingOn` at instantiation enables the default categories (errors and
        // warnings), not the calls.
        let (c, _callbacks) = instance(c"log-e", 1);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                setup_experiment::<TestModel>(c, 0, 0.0, 0.0, 0, 0.0),
                FMI2_OK
            );
            assert!(lines("log-e").is_empty(), "{:?}", lines("log-e"));
            free_instance::<TestModel>(c);
        }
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
                let status = set::<TestModel, f64>(
                    c,
                    "fmi2SetReal",
                    vr.as_ptr(),
                    n,
                    std::ptr::null(),
                    Value::Real,
                );
                assert_eq!(status, FMI2_ERROR);
                free_instance::<TestModel>(c);
            }
            let last = lines(name.to_str().unwrap()).pop().unwrap().1;
            assert!(last.ends_with(expected), "{last}");
        }
        let (c, _callbacks) = instance(c"log-d", 0);
        // SAFETY: as above.
        unsafe {
            assert_eq!(
                setup_experiment::<TestModel>(c, 0, 0.0, 0.0, 0, 0.0),
                FMI2_OK
            );
            assert_eq!(enter_initialization_mode::<TestModel>(c), FMI2_OK);
            assert_eq!(exit_initialization_mode::<TestModel>(c), FMI2_OK);
            let u = [2u32];
            let status = set::<TestModel, f64>(c, "fmi2SetReal", u.as_ptr(), 1, &42.0, Value::Real);
            assert_eq!(status, FMI2_OK);
            assert_eq!(do_step::<TestModel>(c, 0.0, 1e-3), FMI2_ERROR);
            let last = lines("log-d").pop().unwrap().1;
            assert!(last.contains("the test model panics at u = 42"), "{last}");
            free_instance::<TestModel>(c);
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
