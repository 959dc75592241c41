//! The C side common to FMI 2.0 and FMI 3.0: one guard around every call, the logging
//! policy, the registry of live instances and FMU states, and one generic body per call
//! that both standards have. The ABI of each standard (its C types, its instantiate
//! functions, the exported symbols) is in [`crate::fmi2`] and [`crate::fmi3`]; both
//! call these bodies.
//!
//! Every call on an instance goes through [`guard`]: null and identity check of the
//! instance, the state-machine check ("illegal call sequence" logged, `…Error`),
//! `catch_unwind` so that a panic becomes a status and a log line and never unwinds
//! into the host, and `Result` → status. A call that returns `…Error` leaves the
//! instance in FMI 2.0's `error` state or FMI 3.0's Terminated, where only what the
//! standard allows still works. Messages go only to the host's logger (FMI 2.0: always
//! with the format `"%s"`).
//!
//! Pointers the host hands back are checked before they are read where a host bug is
//! common: `…FreeInstance` looks the instance up in the registry of live ones
//! ([`LIVE`]), so a second free is ignored as the standard ignores a NULL one; every
//! FMU state is looked up in the list its instance keeps, so a freed state or one of
//! another instance is refused, and `…FreeInstance` frees the states the host did not
//! ("frees all the allocated memory", FMI 2.0.5 §2.1.5, FMI 3.0.2 §2.3.1). Other calls
//! on a freed instance are undefined by the standards; the identity check catches the
//! common case.

use crate::Model;
use crate::instance::{Call, Instance, Interface, Snapshot, Standard};
use crate::table::Value;
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// `fmi2Status` and `fmi3Status`: C enums with the same values in both standards.
pub type Status = c_int;
/// `…OK`.
pub const OK: Status = 0;
/// `…Warning`.
pub const WARNING: Status = 1;
/// `…Discard`.
pub const DISCARD: Status = 2;
/// `…Error`.
pub const ERROR: Status = 3;
/// `…Fatal`.
pub const FATAL: Status = 4;

/// The host's logger, wrapped by the module of the standard that handed it over
/// ([`crate::fmi2`], [`crate::fmi3`]): called with the instance name, the status, the
/// category and the message. This layer knows no standard's callback type.
pub struct Logger(Box<Emit>);

/// What a [`Logger`] calls: `(instance name, status, category, message)`.
pub type Emit = dyn Fn(&CStr, Status, &CStr, &CStr);

impl Logger {
    /// A logger that hands each message to `emit`.
    pub fn new(emit: impl Fn(&CStr, Status, &CStr, &CStr) + 'static) -> Self {
        Self(Box::new(emit))
    }
}

impl std::fmt::Debug for Logger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Logger")
    }
}

/// Marks a live instance of this layer; cleared on free.
const MAGIC: u64 = 0x6372_616e_652d_666d; // "crane-fm"

/// The addresses of the live instances of this library: the only global, touched by
/// instantiation and `…FreeInstance` only (never on the stepping path).
static LIVE: std::sync::Mutex<Vec<usize>> = std::sync::Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<usize>> {
    // The list stays consistent even if a holder panicked: each push/remove is atomic.
    LIVE.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// What an `fmi2Component` / `fmi3Instance` points to.
pub struct Component<M> {
    magic: u64,
    guid: String,
    /// The state machine and the model.
    pub instance: Instance<M>,
    name: CString,
    logger: Logger,
    logging_on: bool,
    categories: [bool; crate::LOG_CATEGORIES.len()],
    /// The FMU states made by this instance and not yet freed (what an FMU state
    /// points to: a boxed [`Snapshot`]).
    states: Vec<*mut Snapshot<M>>,
}

impl<M> std::fmt::Debug for Component<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Component")
            .field("name", &self.name)
            .finish()
    }
}

impl<M> Component<M> {
    /// The snapshot behind `state`, if it is a live state of this instance.
    fn state(&mut self, state: *mut c_void) -> Result<&mut Snapshot<M>, String> {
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
    /// it holds (reused, as `…GetFMUstate` allows).
    fn store(&mut self, slot: &mut *mut c_void, snapshot: Snapshot<M>) -> Result<(), String> {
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
const WARNING_CATEGORY: usize = 1;
const CALL_CATEGORY: usize = 2;

impl<M> Component<M> {
    /// Logs `message` if its category is enabled (the check inlined: `logCalls` is
    /// asked on every call).
    #[inline]
    fn log(&self, status: Status, category: usize, message: &str) {
        let enabled = category == ERROR_CATEGORY || (self.logging_on && self.categories[category]);
        if enabled {
            self.emit(status, category, message);
        }
    }

    #[cold]
    fn emit(&self, status: Status, category: usize, message: &str) {
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let category = CString::new(crate::LOG_CATEGORIES[category].0).unwrap_or_default();
        (self.logger.0)(&self.name, status, &category, &message);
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
/// In the source-code FMU's module a panic traps instead (`panic = "abort"`), and its
/// hook, which logs the message first, is the module's logger's (`wasm.rs`).
fn silence_panics() {
    #[cfg(not(target_family = "wasm"))]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| std::panic::set_hook(Box::new(|_| {})));
    }
}

/// The one guard around every call on an instance.
///
/// # Safety
/// `c` is null or an instance returned by [`instantiate`] for the same `M` and not
/// freed.
#[inline(always)]
pub unsafe fn guard<M: Model>(
    c: *mut c_void,
    call: Call,
    name: &str,
    op: impl FnOnce(&mut Component<M>) -> Result<Status, String>,
) -> Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: by the caller's contract `c` came from `instantiate::<M>`, which boxed a
    // `Component<M>`; the magic rejects a freed or foreign instance in the common cases.
    let comp = unsafe { &mut *c.cast::<Component<M>>() };
    if comp.magic != MAGIC {
        return ERROR;
    }
    comp.log(OK, CALL_CATEGORY, name);
    if !comp.instance.allows(call) {
        let state = comp.instance.sim.state;
        comp.log(
            ERROR,
            ERROR_CATEGORY,
            &format!("illegal call sequence: {name} is not allowed in state {state:?}"),
        );
        comp.instance.fail();
        return ERROR;
    }
    match catch_unwind(AssertUnwindSafe(|| op(comp))) {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            comp.log(ERROR, ERROR_CATEGORY, &format!("{name}: {message}"));
            comp.instance.fail();
            ERROR
        }
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            comp.log(
                ERROR,
                ERROR_CATEGORY,
                &format!("{name}: internal error (panic): {message}"),
            );
            comp.instance.fail();
            ERROR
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
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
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
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(null_array(what, n))
    } else {
        // SAFETY: non-null and, by the caller's contract, `n` valid writable elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// Writes `value` to the host's output argument `out` (refused if NULL).
///
/// # Safety
/// A non-null `out` is writable.
pub unsafe fn write<T>(out: *mut T, value: T, what: &str) -> Result<(), String> {
    // SAFETY: forwarded contract.
    unsafe { slice_mut(out, 1, what) }.map(|o| o[0] = value)
}

/// A string argument, refusing null and invalid UTF-8.
///
/// # Safety
/// A non-null `s` is a NUL-terminated string.
pub unsafe fn string<'a>(s: *const c_char, what: &str) -> Result<&'a str, String> {
    if s.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-null and NUL-terminated by the caller's contract.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// What an instantiate function of either standard was asked for.
#[derive(Debug)]
pub struct Request {
    /// The C function's name, for the log.
    pub function: &'static str,
    /// The standard.
    pub standard: Standard,
    /// The interface asked for, or why the request names none this layer knows.
    pub interface: Result<Interface, String>,
    /// `instanceName`.
    pub name: *const c_char,
    /// `fmuGUID` / `instantiationToken`.
    pub token: *const c_char,
    /// The argument name of `token`.
    pub token_name: &'static str,
    /// The host's logger.
    pub logger: Logger,
    /// `loggingOn`.
    pub logging_on: bool,
    /// A refusal of the standard's own arguments (FMI 3.0's `eventModeUsed`…).
    pub refusal: Option<String>,
}

/// Instantiates `M`: checks the instance name, the interface, the GUID / token and the
/// standard's own arguments; on any mismatch logs (when a logger is there) and
/// returns NULL.
///
/// # Safety
/// `name` and `token` are null or NUL-terminated strings; the logger is valid for the
/// instance's life.
pub unsafe fn instantiate<M: Model>(request: Request) -> *mut c_void {
    silence_panics();
    let result = catch_unwind(AssertUnwindSafe(|| {
        let interface = request.interface.clone();
        let mut comp = Box::new(Component::<M> {
            magic: MAGIC,
            guid: crate::guid::<M>(),
            instance: Instance::new(
                request.standard,
                *interface.as_ref().unwrap_or(&Interface::CoSimulation),
            ),
            name: CString::new("?").unwrap_or_default(),
            logger: request.logger,
            logging_on: request.logging_on,
            // `logCalls` floods a host's log: only `…SetDebugLogging` turns it on.
            categories: [true, true, false],
            states: Vec::new(),
        });
        // SAFETY: the host passes NUL-terminated strings or NULL (refused).
        let checked = unsafe { string(request.name, "instanceName") }.and_then(|name| {
            comp.name = CString::new(name).map_err(|_| "instanceName contains NUL".to_string())?;
            if name.trim().is_empty() {
                return Err("instanceName is empty".into());
            }
            match interface? {
                Interface::ModelExchange if M::CONTINUOUS_STATES.is_empty() => {
                    return Err(
                        "this FMU has no Model Exchange interface (see modelDescription.xml)"
                            .into(),
                    );
                }
                _ => {}
            }
            // SAFETY: as above.
            let token = unsafe { string(request.token, request.token_name) }?;
            if token != comp.guid {
                return Err(format!(
                    "{} {token} does not match this binary's {}",
                    request.token_name, comp.guid
                ));
            }
            request.refusal.clone().map_or(Ok(()), Err)
        });
        match checked {
            Ok(()) => {
                let c = Box::into_raw(comp);
                live().push(c as usize);
                c.cast::<c_void>()
            }
            Err(message) => {
                comp.log(
                    ERROR,
                    ERROR_CATEGORY,
                    &format!("{}: {message}", request.function),
                );
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// `…FreeInstance`: frees the instance and the FMU states it still holds. NULL, an
/// already freed instance or a foreign pointer is ignored (not dereferenced).
///
/// # Safety
/// `c` is null or a pointer the host got from an instantiate function of this library.
pub unsafe fn free_instance<M: Model>(c: *mut c_void, name: &str) {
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
        guard::<M>(c, Call::FreeInstance, name, |_| Ok(OK));
        (*c.cast::<Component<M>>()).magic = 0;
        drop(Box::from_raw(c.cast::<Component<M>>()));
    }
}

/// `…SetDebugLogging`.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `categories` holds `n` strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: *mut c_void,
    name: &str,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::SetDebugLogging, name, |comp| {
            let names = slice(categories, n, "categories")?;
            let mut enabled = comp.categories;
            if names.is_empty() {
                enabled = [logging_on; crate::LOG_CATEGORIES.len()];
            }
            for &name in names {
                let name = string(name, "category")?;
                let i = crate::LOG_CATEGORIES
                    .iter()
                    .position(|(c, _)| *c == name)
                    .ok_or_else(|| format!("unknown log category {name:?}"))?;
                enabled[i] = logging_on;
            }
            comp.categories = enabled;
            comp.logging_on = logging_on || enabled.iter().any(|&e| e);
            Ok(OK)
        })
    }
}

/// The experiment of `fmi2SetupExperiment` / `fmi3EnterInitializationMode` (the
/// tolerance is ignored: the plant's step is fixed by `h_max`, and under Model
/// Exchange the importer's integrator has it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// `startTime` [s].
    pub start: f64,
    /// `stopTime` if `stopTimeDefined` [s].
    pub stop: Option<f64>,
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn setup_experiment<M: Model>(c: *mut c_void, name: &str, e: Experiment) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::SetupExperiment, name, |comp| {
            comp.instance.setup_experiment(e.start, e.stop).map(|()| OK)
        })
    }
}

/// `…EnterInitializationMode`, with the experiment where the standard passes it here
/// (FMI 3.0).
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: *mut c_void,
    name: &str,
    experiment: Option<Experiment>,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::EnterInitializationMode, name, |comp| {
            if let Some(e) = experiment {
                comp.instance.setup_experiment(e.start, e.stop)?;
            }
            comp.instance.enter_initialization_mode();
            Ok(OK)
        })
    }
}

/// A call whose whole work is one transition of the state machine.
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn transition<M: Model>(c: *mut c_void, call: Call, name: &str) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |comp| {
            let i = &mut comp.instance;
            match call {
                Call::ExitInitializationMode => i.exit_initialization_mode()?,
                Call::Terminate => i.terminate(),
                Call::Reset => i.reset(),
                Call::EnterEventMode => i.enter_event_mode(),
                Call::EnterContinuousTimeMode => i.enter_continuous_time_mode(),
                // No discrete states: an event iteration has nothing to update.
                Call::NewDiscreteStates => {}
                _ => return Err(format!("{call:?} is not a transition")),
            }
            Ok(OK)
        })
    }
}

/// `…Get{Real,Float64,Integer,Int32,Boolean}`: `read` turns each value into the C
/// type; `n_values` (FMI 3.0's `nValues`) must equal `nvr`, as every variable here is
/// a scalar.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `vr` holds `nvr` elements, `values`
/// `n_values`.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get<M: Model, T>(
    c: *mut c_void,
    name: &str,
    vr: *const u32,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    kind: Value,
    read: impl Fn(Value) -> T,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::Get, name, |comp| {
            scalars(nvr, n_values)?;
            let vr = slice(vr, nvr, "vr")?;
            let values = slice_mut(values, nvr, "value")?;
            for (v, out) in vr.iter().zip(values.iter_mut()) {
                *out = read(comp.instance.get(*v, kind)?);
            }
            Ok(OK)
        })
    }
}

/// `…Set{Real,Float64,Integer,Int32,Boolean}` (all values are checked before any is
/// written).
///
/// # Safety
/// `c` is null or a live instance of model `M`; `vr` holds `nvr` elements, `values`
/// `n_values`.
pub unsafe fn set<M: Model, T: Copy>(
    c: *mut c_void,
    (call, name): (Call, &str),
    vr: *const u32,
    nvr: usize,
    values: *const T,
    n_values: usize,
    wrap: impl Fn(T) -> Value,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |comp| {
            scalars(nvr, n_values)?;
            let vr = slice(vr, nvr, "vr")?;
            let values = slice(values, nvr, "value")?;
            comp.instance.set(vr, |i| wrap(values[i])).map(|()| OK)
        })
    }
}

fn scalars(nvr: usize, n_values: usize) -> Result<(), String> {
    if nvr == n_values {
        Ok(())
    } else {
        Err(format!(
            "nValues = {n_values} for {nvr} value references: every variable is a scalar"
        ))
    }
}

/// A get or set of a type no variable here has (String, FMI 3.0's Float32, Int8 …
/// UInt64, Binary, Clock): nothing to do for no value references, else the first one
/// is unknown for this type.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `vr` holds `nvr` elements.
pub unsafe fn no_values<M: Model>(
    c: *mut c_void,
    call: Call,
    name: &str,
    vr: *const u32,
    nvr: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |_| match slice(vr, nvr, "vr")?.first() {
            None => Ok(OK),
            Some(v) => Err(format!("unknown value reference {v} for this type")),
        })
    }
}

/// `…DoStep`: refused with `outputs`' error before any work (FMI 3.0's NULL output
/// arguments), then `done` reports the new time through the standard's outputs.
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn do_step<M: Model>(
    c: *mut c_void,
    name: &str,
    t: f64,
    h: f64,
    outputs: Result<(), String>,
    done: impl FnOnce(f64),
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::DoStep, name, |comp| {
            outputs?;
            comp.instance.do_step(t, h)?;
            done(comp.instance.sim.time);
            Ok(OK)
        })
    }
}

/// `Err` naming the first NULL of the host's output arguments `outputs`.
pub fn writable(outputs: &[(*const c_void, &str)]) -> Result<(), String> {
    match outputs.iter().find(|(p, _)| p.is_null()) {
        Some((_, what)) => Err(format!("{what} is NULL")),
        None => Ok(()),
    }
}

/// `…GetFMUstate`: a copy of the whole simulation state (reusing `*state` if set).
///
/// # Safety
/// `c` is null or a live instance of model `M`; `state` is null or writable.
pub unsafe fn get_fmu_state<M: Model>(
    c: *mut c_void,
    name: &str,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, name, |comp| {
            let slot = slice_mut(state, 1, "FMUstate")?;
            let snapshot = comp.instance.sim.clone();
            comp.store(&mut slot[0], snapshot).map(|()| OK)
        })
    }
}

/// `…SetFMUstate`.
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn set_fmu_state<M: Model>(c: *mut c_void, name: &str, state: *mut c_void) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, name, |comp| {
            let snapshot = comp.state(state)?.clone();
            comp.instance.restore(&snapshot).map(|()| OK)
        })
    }
}

/// `…FreeFMUstate` (`*state` = NULL afterwards; freeing NULL is a no-op).
///
/// # Safety
/// `c` is null or a live instance of model `M`; `state` is null or writable.
pub unsafe fn free_fmu_state<M: Model>(
    c: *mut c_void,
    name: &str,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, name, |comp| {
            let Some(slot) = state.as_mut().filter(|s| !s.is_null()) else {
                return Ok(OK);
            };
            comp.state(*slot)?;
            let freed = slot.cast::<Snapshot<M>>();
            comp.states.retain(|&s| s != freed);
            drop(Box::from_raw(freed));
            *slot = std::ptr::null_mut();
            Ok(OK)
        })
    }
}

/// `…SerializedFMUstateSize`.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `state` is null or a live state of
/// this model; `size` is null or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: *mut c_void,
    name: &str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, name, |comp| {
            let out = slice_mut(size, 1, "size")?;
            out[0] = crate::state::serialize(comp.state(state)?).len();
            Ok(OK)
        })
    }
}

/// `…SerializeFMUstate`: `size` must be what `…SerializedFMUstateSize` said.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `state` is null or a live state of
/// this model; `bytes` is null or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: *mut c_void,
    name: &str,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, name, |comp| {
            let data = crate::state::serialize(comp.state(state)?);
            if size != data.len() {
                return Err(format!(
                    "size = {size}, the serialized state has {} bytes",
                    data.len()
                ));
            }
            let out = slice_mut(bytes, size, "serializedState")?;
            out.copy_from_slice(&data);
            Ok(OK)
        })
    }
}

/// `…DeSerializeFMUstate`: checks the format (see [`crate::state`]) before it makes
/// a state (reusing `*state` if set).
///
/// # Safety
/// `c` is null or a live instance of model `M`; `bytes` is null or holds `size`
/// bytes; `state` is null or writable and holds null or a live state of this model.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: *mut c_void,
    name: &str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::FmuState, name, |comp| {
            let slot = slice_mut(state, 1, "FMUstate")?;
            let data = slice(bytes, size, "serializedState")?;
            let snapshot = crate::state::deserialize::<M>(data)?;
            comp.store(&mut slot[0], snapshot).map(|()| OK)
        })
    }
}

/// A call this FMU does not support (its capability flag is false, or its interface
/// is not the instance's): the state check as for any call, then `…Error` with a log
/// line.
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn unsupported<M: Model>(c: *mut c_void, call: Call, name: &str) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |_| {
            Err("not supported by this FMU (see modelDescription.xml)".into())
        })
    }
}

/// A call that answers "nothing to report" with `…Discard` and a warning (FMI 2.0's
/// status calls: no asynchronous step); `value` must still be a writable pointer.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `value` is null or writable.
pub unsafe fn discard<M: Model, T>(
    c: *mut c_void,
    call: Call,
    name: &str,
    value: *mut T,
    why: &str,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |comp| {
            slice_mut(value, 1, "value")?;
            comp.log(DISCARD, WARNING_CATEGORY, &format!("{name}: {why}"));
            Ok(DISCARD)
        })
    }
}

/// `…CompletedIntegratorStep`: no events, no request to stop; `no` is the standard's
/// false.
///
/// # Safety
/// `c` is null or a live instance of model `M`; the outputs are null or writable.
pub unsafe fn completed_integrator_step<M: Model, B: Copy>(
    c: *mut c_void,
    name: &str,
    enter_event_mode: *mut B,
    terminate: *mut B,
    no: B,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::CompletedIntegratorStep, name, |_| {
            write(enter_event_mode, no, "enterEventMode")?;
            write(terminate, no, "terminateSimulation")?;
            Ok(OK)
        })
    }
}

/// `…SetTime`.
///
/// # Safety
/// `c` is null or a live instance of model `M`.
pub unsafe fn set_time<M: Model>(c: *mut c_void, name: &str, t: f64) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::SetTime, name, |comp| {
            comp.instance.set_time(t).map(|()| OK)
        })
    }
}

/// `…SetContinuousStates`.
///
/// # Safety
/// `c` is null or a live instance of model `M`; `x` holds `n` elements.
pub unsafe fn set_continuous_states<M: Model>(
    c: *mut c_void,
    name: &str,
    x: *const f64,
    n: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::SetContinuousStates, name, |comp| {
            let x = slice(x, n, "x")?;
            comp.instance.set_continuous_states(x).map(|()| OK)
        })
    }
}

/// The arrays of a directional or adjoint derivative call, as the host passed them:
/// each pointer with its length.
#[derive(Debug)]
pub struct Derivative {
    /// The unknowns' value references.
    pub unknowns: (*const u32, usize),
    /// The knowns' value references.
    pub knowns: (*const u32, usize),
    /// The seed.
    pub seed: (*const f64, usize),
    /// Where the sensitivity goes.
    pub sensitivity: (*mut f64, usize),
}

/// `…GetDirectionalDerivative`, and with `adjoint` FMI 3.0's `fmi3GetAdjointDerivative`
/// ([`crate::instance::Instance::directional_derivative`]).
///
/// # Safety
/// `c` is null or a live instance of model `M`; each pointer of `d` holds its length's
/// elements (the sensitivity writable).
pub unsafe fn directional_derivative<M: Model>(
    c: *mut c_void,
    name: &str,
    d: Derivative,
    adjoint: bool,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, Call::GetDirectionalDerivative, name, |comp| {
            comp.instance.directional_derivatives_provided()?;
            // Copied before the result is written: a host may pass one array for both.
            let unknowns = slice(d.unknowns.0, d.unknowns.1, "the unknowns")?.to_vec();
            let knowns = slice(d.knowns.0, d.knowns.1, "the knowns")?.to_vec();
            let seed = slice(d.seed.0, d.seed.1, "the seed")?.to_vec();
            let sensitivity = slice_mut(d.sensitivity.0, d.sensitivity.1, "the sensitivity")?;
            comp.instance
                .directional_derivative(&unknowns, &knowns, &seed, sensitivity, adjoint)
                .map(|()| OK)
        })
    }
}

/// The vectors of Model Exchange an importer reads: states, derivatives, nominals,
/// event indicators (`call` says which).
///
/// # Safety
/// `c` is null or a live instance of model `M`; `out` holds `n` writable elements.
pub unsafe fn get_vector<M: Model>(
    c: *mut c_void,
    call: Call,
    name: &str,
    out: *mut f64,
    n: usize,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        guard::<M>(c, call, name, |comp| {
            let i = &comp.instance;
            if call == Call::GetEventIndicators {
                return i.get_event_indicators(n).map(|()| OK);
            }
            let out = slice_mut(out, n, "the vector")?;
            match call {
                Call::GetContinuousStates => i.get_continuous_states(out),
                Call::GetDerivatives => i.get_derivatives(out),
                Call::GetNominals => i.get_nominals(out),
                _ => Err(format!("{call:?} is not a vector")),
            }
            .map(|()| OK)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_logger_shows_as_logger_in_a_requests_debug() {
        let logger = Logger::new(|_, _, _, _| {});
        assert_eq!(format!("{logger:?}"), "Logger");
    }

    #[test]
    fn a_component_shows_its_instance_name() {
        use crate::instance::{Interface, Standard};
        let c = Component::<crate::test_model::TestModel> {
            magic: MAGIC,
            guid: String::new(),
            instance: Instance::new(Standard::Fmi2, Interface::CoSimulation),
            name: CString::new("crane").unwrap(),
            logger: Logger::new(|_, _, _, _| {}),
            logging_on: false,
            categories: [true; crate::LOG_CATEGORIES.len()],
            states: Vec::new(),
        };
        assert_eq!(format!("{c:?}"), r#"Component { name: "crane" }"#);
    }
}
