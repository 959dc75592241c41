//! Shared by the model crates' `tests/fmu_state.rs` (included with `#[path]`): FMU
//! states mean what they say. Through the generic entry points of `fmi_export::ffi`
//! (which a model crate's exported functions forward to unchanged), in-process, so that
//! a mutant of the FMI layer or of a model is what runs:
//!
//! an instance runs `n` steps of 1 ms up to its stop time `n` ms, uninterrupted (the
//! reference); a twin takes its FMU state at step `n/3`, runs on to `2n/3`, sets the
//! state back and runs again to the end; a third instance, fresh and never
//! initialised, takes the twin's state serialized at `n/3`, deserialized, and runs from
//! there. After every step every variable of the table (parameters, inputs, outputs)
//! and `fmi2LastSuccessfulTime` must equal the reference's at that step bit for bit,
//! and at the end a step past the stop time must be refused by all three.

// Shared by two test crates, each of which uses part of it.
#![allow(dead_code)]

use fmi_export::Model;
use fmi_export::ffi;
use fmi_export::fmi2::{
    self, FMI2_CO_SIMULATION, FMI2_ERROR, FMI2_LAST_SUCCESSFUL_TIME, FMI2_OK,
    Fmi2CallbackFunctions, Fmi2Component, Fmi2FmuState,
};
use fmi_export::instance::Call;
use fmi_export::table::{Type, Value};
use std::ffi::CString;
use std::marker::PhantomData;

const H: f64 = 1e-3;

/// A live instance of `M`, freed on drop.
struct Instance<M: Model> {
    c: Fmi2Component,
    _callbacks: Box<fmi::fmi2::CallbackFunctions>,
    _model: PhantomData<M>,
}

/// A value to set before initialisation, by variable name.
#[derive(Clone, Copy, Debug)]
pub enum Setting {
    /// `fmi2SetReal`.
    Real(&'static str, f64),
    /// `fmi2SetInteger` (a choice's code).
    Integer(&'static str, i32),
    /// `fmi2SetBoolean`.
    Boolean(&'static str, bool),
}

fn vr<M: Model>(name: &str) -> u32 {
    M::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

impl<M: Model> Instance<M> {
    fn new(name: &str) -> Self {
        let guid = CString::new(fmi_export::guid::<M>()).unwrap();
        let name = CString::new(name).unwrap();
        // The `fmi` importer's callbacks (its C logger): the same `#[repr(C)]` struct as
        // ours, checked field by field in tests/tests/abi.rs.
        let callbacks = Box::new(fmi::fmi2::CallbackFunctions::default());
        // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2::instantiate::<M>(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                (&raw const *callbacks).cast::<Fmi2CallbackFunctions>(),
                0,
            )
        };
        assert!(!c.is_null(), "instantiate");
        // `instantiate` silenced panics (right for the cdylib); this test wants its
        // assertion messages back.
        drop(std::panic::take_hook());
        Self {
            c,
            _callbacks: callbacks,
            _model: PhantomData,
        }
    }

    fn set(&self, setting: Setting) {
        // SAFETY (each arm): a live instance, one value.
        let status = unsafe {
            match setting {
                Setting::Real(n, x) => ffi::set::<M, f64>(
                    self.c,
                    (Call::Set, "fmi2SetReal"),
                    &vr::<M>(n),
                    1,
                    &x,
                    1,
                    Value::Real,
                ),
                Setting::Integer(n, i) => ffi::set::<M, i32>(
                    self.c,
                    (Call::SetDiscrete, "fmi2SetInteger"),
                    &vr::<M>(n),
                    1,
                    &i,
                    1,
                    Value::Integer,
                ),
                Setting::Boolean(n, b) => ffi::set::<M, i32>(
                    self.c,
                    (Call::SetDiscrete, "fmi2SetBoolean"),
                    &vr::<M>(n),
                    1,
                    &i32::from(b),
                    1,
                    |b| Value::Boolean(b != 0),
                ),
            }
        };
        assert_eq!(status, FMI2_OK, "{setting:?}");
    }

    fn initialise(&self, stop: f64) {
        self.enter_initialisation(stop);
        self.exit_initialisation();
    }

    fn enter_initialisation(&self, stop: f64) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                ffi::setup_experiment::<M>(
                    self.c,
                    "fmi2SetupExperiment",
                    fmi2::experiment(0.0, 1, stop)
                ),
                FMI2_OK
            );
            assert_eq!(
                ffi::enter_initialization_mode::<M>(self.c, "fmi2EnterInitializationMode", None),
                FMI2_OK
            );
        }
    }

    fn exit_initialisation(&self) {
        // SAFETY: a live instance.
        assert_eq!(
            unsafe {
                ffi::transition::<M>(
                    self.c,
                    Call::ExitInitializationMode,
                    "fmi2ExitInitializationMode",
                )
            },
            FMI2_OK
        );
    }

    /// Sets the inputs, then steps from `t_k = k·h`.
    fn step(&self, k: usize, inputs: &[(&'static str, f64)]) {
        for &(name, value) in inputs {
            self.set(Setting::Real(name, value));
        }
        // SAFETY: a live instance.
        let status =
            unsafe { ffi::do_step::<M>(self.c, "fmi2DoStep", k as f64 * H, H, Ok(()), |_| ()) };
        assert_eq!(status, FMI2_OK, "step {k}");
    }

    /// Every variable of the table, as bits, and `fmi2LastSuccessfulTime`.
    fn everything(&self) -> Vec<u64> {
        let mut out = self.values();
        let mut t = f64::NAN;
        // SAFETY: a live instance, one value.
        let s = unsafe { fmi2::get_real_status::<M>(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        assert_eq!(s, FMI2_OK);
        out.push(t.to_bits());
        out
    }

    /// Every variable of the table, as bits.
    fn values(&self) -> Vec<u64> {
        let mut out = Vec::new();
        for v in M::variables() {
            // SAFETY (each arm): a live instance, one value.
            let bits =
                unsafe {
                    match v.ty {
                        Type::Real { .. } => {
                            let mut x = f64::NAN;
                            let s = ffi::get::<M, f64>(
                                self.c,
                                "fmi2GetReal",
                                &v.vr,
                                1,
                                &mut x,
                                1,
                                Value::Real(0.0),
                                Value::real,
                            );
                            assert_eq!(s, FMI2_OK, "{}", v.name);
                            x.to_bits()
                        }
                        Type::Choice { .. } | Type::Integer { .. } | Type::Boolean => {
                            let (kind, call) = match v.ty {
                                Type::Boolean => (Value::Boolean(false), "fmi2GetBoolean"),
                                _ => (Value::Integer(0), "fmi2GetInteger"),
                            };
                            let mut i = -1;
                            let s =
                                ffi::get::<M, i32>(self.c, call, &v.vr, 1, &mut i, 1, kind, |v| {
                                    match v {
                                        Value::Integer(i) => i,
                                        Value::Boolean(b) => i32::from(b),
                                        Value::Real(_) => -1,
                                    }
                                });
                            assert_eq!(s, FMI2_OK, "{}", v.name);
                            i as u64
                        }
                    }
                };
            out.push(bits);
        }
        out
    }

    fn get_state(&self) -> Fmi2FmuState {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: a live instance, a writable slot.
        assert_eq!(
            unsafe { ffi::get_fmu_state::<M>(self.c, "fmi2GetFMUstate", &mut s) },
            FMI2_OK
        );
        s
    }

    fn set_state(&self, s: Fmi2FmuState) {
        // SAFETY: a live instance and one of its states.
        assert_eq!(
            unsafe { ffi::set_fmu_state::<M>(self.c, "fmi2SetFMUstate", s) },
            FMI2_OK
        );
    }

    fn serialize(&self, s: Fmi2FmuState) -> Vec<u8> {
        let mut size = 0;
        // SAFETY: a live instance, one of its states, writable outputs of the stated size.
        unsafe {
            assert_eq!(
                ffi::serialized_fmu_state_size::<M>(
                    self.c,
                    "fmi2SerializedFMUstateSize",
                    s,
                    &mut size
                ),
                FMI2_OK
            );
            let mut bytes = vec![0u8; size];
            assert_eq!(
                ffi::serialize_fmu_state::<M>(
                    self.c,
                    "fmi2SerializeFMUstate",
                    s,
                    bytes.as_mut_ptr().cast(),
                    size
                ),
                FMI2_OK
            );
            bytes
        }
    }

    fn deserialize(&self, bytes: &[u8]) -> Fmi2FmuState {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: a live instance, `bytes.len()` readable bytes, a writable slot.
        let status = unsafe {
            ffi::deserialize_fmu_state::<M>(
                self.c,
                "fmi2DeSerializeFMUstate",
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut s,
            )
        };
        assert_eq!(status, FMI2_OK);
        s
    }

    /// `fmi2DoStep` from `t_k` must be refused.
    fn refuses_step(&self, k: usize, what: &str) {
        // SAFETY: a live instance.
        let status =
            unsafe { ffi::do_step::<M>(self.c, "fmi2DoStep", k as f64 * H, H, Ok(()), |_| ()) };
        assert_eq!(status, FMI2_ERROR, "{what}: a step from {} s", k as f64 * H);
    }
}

impl<M: Model> Drop for Instance<M> {
    fn drop(&mut self) {
        // SAFETY: the live instance, freed once (with the states it still holds).
        unsafe { ffi::free_instance::<M>(self.c, "fmi2FreeInstance") };
    }
}

/// Runs the check of the module docs for model `M` configured by `settings`, stepping
/// `n` times (a multiple of 3) with the inputs `drive(k)` before step `k`.
pub fn continues_exactly<M: Model>(
    settings: &[Setting],
    n: usize,
    drive: impl Fn(usize) -> Vec<(&'static str, f64)>,
) {
    assert_eq!(n % 3, 0);
    let stop = n as f64 * H;
    let reference = Instance::<M>::new("reference");
    let twin = Instance::<M>::new("twin");
    for i in [&reference, &twin] {
        for &s in settings {
            i.set(s);
        }
        i.initialise(stop);
    }
    let mut expected = vec![reference.everything()];
    for k in 0..n {
        reference.step(k, &drive(k));
        expected.push(reference.everything());
    }
    reference.refuses_step(n, "the uninterrupted instance");

    let (third, two_thirds) = (n / 3, 2 * n / 3);
    for k in 0..third {
        twin.step(k, &drive(k));
    }
    let state = twin.get_state();
    let bytes = twin.serialize(state);
    for k in third..two_thirds {
        twin.step(k, &drive(k));
    }
    assert_eq!(twin.everything(), expected[two_thirds], "before rewinding");
    twin.set_state(state);
    continues(&twin, third, &expected, &drive, "fmi2SetFMUstate");

    let other = Instance::<M>::new("other");
    let restored = other.deserialize(&bytes);
    other.set_state(restored);
    continues(
        &other,
        third,
        &expected,
        &drive,
        "fmi2DeSerializeFMUstate into another instance",
    );
}

/// A state taken before initialisation means what it says too: an instance configured
/// by `settings` takes its state, is set to `other` (a different parameter value), and
/// gets the state back (directly, and through serialization into a fresh instance);
/// then in initialisation mode (where the values can be read) it must show what an
/// instance only configured shows, and after it run `n` steps exactly as that one. A
/// control instance configured and set to `other` must differ.
pub fn restores_before_initialisation<M: Model>(
    settings: &[Setting],
    other: Setting,
    n: usize,
    drive: impl Fn(usize) -> Vec<(&'static str, f64)>,
) {
    let stop = n as f64 * H;
    let [reference, twin, control] = ["reference", "twin", "control"].map(Instance::<M>::new);
    for i in [&reference, &twin, &control] {
        for &s in settings {
            i.set(s);
        }
    }
    control.set(other);
    let state = twin.get_state();
    let bytes = twin.serialize(state);
    twin.set(other);
    twin.set_state(state);
    let fresh = Instance::<M>::new("fresh");
    let restored = fresh.deserialize(&bytes);
    fresh.set_state(restored);
    let all = [&reference, &twin, &fresh, &control];
    for i in all {
        i.enter_initialisation(stop);
    }
    let configured = reference.values();
    assert_ne!(control.values(), configured, "{other:?} changes nothing");
    assert_eq!(twin.values(), configured, "after fmi2SetFMUstate");
    assert_eq!(fresh.values(), configured, "after fmi2DeSerializeFMUstate");
    for i in all {
        i.exit_initialisation();
    }
    for k in 0..n {
        for i in [&reference, &twin, &fresh] {
            i.step(k, &drive(k));
        }
        let expected = reference.everything();
        assert!(twin.everything() == expected, "twin, step {k}");
        assert!(fresh.everything() == expected, "fresh, step {k}");
    }
}

/// From step `from` on, `instance` must show what the reference showed at every step,
/// and refuse the step past the stop time at the end.
fn continues<M: Model>(
    instance: &Instance<M>,
    from: usize,
    expected: &[Vec<u64>],
    drive: &impl Fn(usize) -> Vec<(&'static str, f64)>,
    after: &str,
) {
    let n = expected.len() - 1;
    assert_eq!(instance.everything(), expected[from], "right after {after}");
    for k in from..n {
        instance.step(k, &drive(k));
        assert!(
            instance.everything() == expected[k + 1],
            "after {after}, step {k}"
        );
    }
    instance.refuses_step(n, &format!("after {after}"));
}
