//! Shared by the model crates' `tests/no_alloc.rs` (included with `#[path]`): a counting
//! global allocator, and [`allocations`], which counts the heap allocations of repeated
//! `fmi2SetReal(inputs)` → `fmi2DoStep` → `fmi2GetReal(outputs)` cycles on an
//! initialised instance. The calls go through the generic entry points of
//! `fmi_export::ffi`, which a model crate's exported `fmi2SetReal`, `fmi2DoStep` and
//! `fmi2GetReal` forward to unchanged, with the same arguments. [`bytes_left_by_free`]
//! counts what freeing an instance that still holds FMU states leaves on the heap.

use fmi_export::Model;
use fmi_export::ffi;
use fmi_export::fmi2::{self, FMI2_CO_SIMULATION, FMI2_OK, Fmi2CallbackFunctions};
use fmi_export::instance::Call;
use fmi_export::table::Value;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;

struct Counting;

thread_local! {
    /// Allocations made by this thread (the test harness's own threads do not count).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    /// Bytes this thread holds: allocated minus freed by it.
    static LIVE: Cell<i64> = const { Cell::new(0) };
}

fn allocated() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

fn live_bytes() -> i64 {
    LIVE.with(Cell::get)
}

fn count() {
    ALLOCATIONS.with(|n| n.set(n.get() + 1));
}

fn hold(bytes: usize, sign: i64) {
    LIVE.with(|n| n.set(n.get() + sign * bytes as i64));
}

// SAFETY: forwards every call unchanged to the system allocator, which upholds the
// `GlobalAlloc` contract; the counter (a const-initialised thread-local without
// destructor, so touching it never allocates) has no effect on the memory handed out.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        hold(layout.size(), 1);
        // SAFETY: same layout contract as our caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        hold(layout.size(), 1);
        // SAFETY: same layout contract as our caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        hold(layout.size(), -1);
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        hold(new_size, 1);
        hold(layout.size(), -1);
        // SAFETY: `ptr` came from `System` with this layout.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn vr<M: Model>(name: &str) -> u32 {
    M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// A new instance of model `M` for `fmu_type` (`fmi2CoSimulation`, `fmi2ModelExchange`),
/// `parameters` (Real or Integer, by name) set, initialised at t = 0 (which may
/// allocate); `callbacks` must outlive it.
///
/// # Safety
///
/// Free the result once with `ffi::free_instance::<M>`.
unsafe fn initialised<M: Model>(
    fmu_type: fmi2::Fmi2Type,
    parameters: &[(String, Value)],
    callbacks: &fmi::fmi2::CallbackFunctions,
) -> fmi2::Fmi2Component {
    let guid = CString::new(fmi_export::guid::<M>()).unwrap();
    // SAFETY: every pointer passed is valid for its call (NUL-terminated strings, the
    // callbacks struct, the caller keeps alive, with the layout of ours: the `fmi`
    // importer's, checked field by field in tests/tests/abi.rs); `c` is the live
    // component `instantiate` returned.
    unsafe {
        let c = fmi2::instantiate::<M>(
            c"step-path".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            (&raw const *callbacks).cast::<Fmi2CallbackFunctions>(),
            0,
        );
        assert!(!c.is_null());
        // `instantiate` silenced panics (right for the cdylib, with its own std); this
        // test binary wants its assertion messages back.
        drop(std::panic::take_hook());
        for (name, value) in parameters {
            let vr = [vr::<M>(name)];
            let status = match *value {
                Value::Real(x) => ffi::set::<M, f64>(
                    c,
                    (Call::Set, "fmi2SetReal"),
                    vr.as_ptr(),
                    1,
                    &x,
                    1,
                    Value::Real,
                ),
                Value::Integer(i) => ffi::set::<M, i32>(
                    c,
                    (Call::SetDiscrete, "fmi2SetInteger"),
                    vr.as_ptr(),
                    1,
                    &i,
                    1,
                    Value::Integer,
                ),
                Value::Boolean(_) => panic!("{name}: a Boolean parameter is not supported here"),
            };
            assert_eq!(status, FMI2_OK, "{name} = {value:?}");
        }
        assert_eq!(
            ffi::setup_experiment::<M>(c, "fmi2SetupExperiment", fmi2::experiment(0.0, 0, 0.0)),
            FMI2_OK
        );
        assert_eq!(
            ffi::enter_initialization_mode::<M>(c, "fmi2EnterInitializationMode", None),
            FMI2_OK
        );
        assert_eq!(
            ffi::transition::<M>(
                c,
                Call::ExitInitializationMode,
                "fmi2ExitInitializationMode"
            ),
            FMI2_OK
        );
        c
    }
}

/// The heap allocations of `cycles` set → step (1 ms) → get cycles of model `M` after
/// setting `parameters` and initialisation, with the inputs `drive(k, outputs of step
/// k − 1)`; and the last outputs.
pub fn allocations<M: Model, const I: usize, const O: usize>(
    parameters: &[(String, Value)],
    inputs: [&str; I],
    outputs: [&str; O],
    cycles: usize,
    drive: impl Fn(usize, &[f64; O]) -> [f64; I],
) -> (u64, [f64; O]) {
    let callbacks = fmi::fmi2::CallbackFunctions::default();
    let (inputs, outputs) = (inputs.map(vr::<M>), outputs.map(vr::<M>));
    let h = 1e-3;
    // SAFETY: `c` is live until the free at the end; the arrays hold `I` and `O` values.
    unsafe {
        let c = initialised::<M>(FMI2_CO_SIMULATION, parameters, &callbacks);
        let mut y = [0.0; O];
        let before = allocated();
        for k in 0..cycles {
            let u = drive(k, &y);
            let status = ffi::set::<M, f64>(
                c,
                (Call::Set, "fmi2SetReal"),
                inputs.as_ptr(),
                I,
                u.as_ptr(),
                I,
                Value::Real,
            );
            assert_eq!(status, FMI2_OK);
            assert_eq!(
                ffi::do_step::<M>(c, "fmi2DoStep", k as f64 * h, h, Ok(()), |_| ()),
                FMI2_OK
            );
            let status = ffi::get::<M, f64>(
                c,
                "fmi2GetReal",
                outputs.as_ptr(),
                O,
                y.as_mut_ptr(),
                O,
                Value::Real(0.0),
                Value::real,
            );
            assert_eq!(status, FMI2_OK);
        }
        let n = allocated() - before;
        ffi::free_instance::<M>(c, "fmi2FreeInstance");
        (n, y)
    }
}

/// The heap bytes left behind by instantiating model `M`, initialising it, taking
/// `states` FMU states and freeing the instance without freeing them (the standard lets
/// `fmi2FreeInstance` take the states with it): 0 when the instance frees what it holds.
/// A first instance, freed before counting, sets up the library's registry of instances.
pub fn bytes_left_by_free<M: Model>(states: usize) -> i64 {
    let callbacks = fmi::fmi2::CallbackFunctions::default();
    let cycle = |states: usize| {
        // SAFETY: `c` is live until the free; `state` receives each new FMU state, which
        // the instance owns until it is freed.
        unsafe {
            let c = initialised::<M>(FMI2_CO_SIMULATION, &[], &callbacks);
            for _ in 0..states {
                let mut state = std::ptr::null_mut();
                assert_eq!(
                    ffi::get_fmu_state::<M>(c, "fmi2GetFMUstate", &mut state),
                    FMI2_OK
                );
                assert!(!state.is_null());
            }
            ffi::free_instance::<M>(c, "fmi2FreeInstance");
        }
    };
    cycle(0);
    let before = live_bytes();
    cycle(states);
    live_bytes() - before
}

/// The heap allocations of `cycles` Model Exchange evaluations of model `M` (FMI 2.0
/// entry points, as the exported ones forward them): set the states, get the
/// derivatives, as an integrator does; and the last derivatives.
#[allow(dead_code)] // the plant's test only: the controller has no Model Exchange
pub fn model_exchange_allocations<M: Model>(cycles: usize) -> (u64, Vec<f64>) {
    let callbacks = fmi::fmi2::CallbackFunctions::default();
    let n = M::CONTINUOUS_STATES.len();
    // SAFETY: as in `initialised`; `c` is live until the free; the vectors hold `n`.
    unsafe {
        let c = initialised::<M>(fmi2::FMI2_MODEL_EXCHANGE, &[], &callbacks);
        assert_eq!(
            ffi::transition::<M>(
                c,
                Call::EnterContinuousTimeMode,
                "fmi2EnterContinuousTimeMode"
            ),
            FMI2_OK
        );
        let (mut x, mut dx) = (vec![0.0; n], vec![0.0; n]);
        let before = allocated();
        for k in 0..cycles {
            x[0] = k as f64 * 1e-4;
            x[n - 2] = 0.1;
            assert_eq!(
                ffi::set_continuous_states::<M>(c, "fmi2SetContinuousStates", x.as_ptr(), n),
                FMI2_OK
            );
            let status = ffi::get_vector::<M>(
                c,
                Call::GetDerivatives,
                "fmi2GetDerivatives",
                dx.as_mut_ptr(),
                n,
            );
            assert_eq!(status, FMI2_OK);
        }
        let allocations = allocated() - before;
        ffi::free_instance::<M>(c, "fmi2FreeInstance");
        (allocations, dx)
    }
}
