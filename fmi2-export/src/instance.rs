//! One FMU instance: the Co-Simulation state machine of FMI 2.0 (section 4.2.4, the
//! table of allowed calls per state) around a [`Model`], with the value dispatch
//! from its variable table. Pure Rust; the C entry points in `ffi.rs` call it.
//!
//! States: `instantiated → (enter) initializationMode → (exit) stepComplete →
//! (terminate) terminated`, and `error` after any call that returned `fmi2Error`;
//! `fmi2Reset` goes back to `instantiated` with the start values from any state but
//! the start. This FMU never returns `fmi2Discard` or `fmi2Pending` from `fmi2DoStep`,
//! so `stepFailed`, `stepCanceled` and `stepInProgress` are never entered.

use crate::Model;
use crate::table::{Causality, Initial, Value, Variability, Variable};

/// The state of the Co-Simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep`.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`.
    Error,
}

/// The FMI calls whose allowed states differ (the standard's table, Co-Simulation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `fmi2SetDebugLogging`.
    SetDebugLogging,
    /// `fmi2FreeInstance`.
    FreeInstance,
    /// `fmi2SetupExperiment`.
    SetupExperiment,
    /// `fmi2EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi2Terminate`.
    Terminate,
    /// `fmi2Reset`.
    Reset,
    /// `fmi2Get{Real,Integer,Boolean,String}`.
    Get,
    /// `fmi2Set{Real,Integer,Boolean,String}` (the per-variable rules are checked on top).
    Set,
    /// `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`, and the serialisation
    /// calls: allowed in every state this FMU enters.
    FmuState,
    /// `fmi2GetDirectionalDerivative`.
    GetDirectionalDerivative,
    /// `fmi2SetRealInputDerivatives`.
    SetRealInputDerivatives,
    /// `fmi2GetRealOutputDerivatives`.
    GetRealOutputDerivatives,
    /// `fmi2DoStep`.
    DoStep,
    /// `fmi2CancelStep`.
    CancelStep,
    /// `fmi2Get*Status`.
    GetStatus,
    /// A Model Exchange call: never allowed in a Co-Simulation FMU.
    ModelExchange,
}

impl Call {
    /// Whether the standard allows this call in `state`.
    pub fn allowed_in(self, state: State) -> bool {
        use State::*;
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => true,
            Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
            Call::ExitInitializationMode => state == InitializationMode,
            Call::Terminate | Call::DoStep => state == StepComplete,
            Call::Get | Call::GetDirectionalDerivative => state != Instantiated,
            Call::Set | Call::SetRealInputDerivatives => {
                matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Call::GetRealOutputDerivatives => matches!(state, StepComplete | Terminated | Error),
            Call::GetStatus => matches!(state, StepComplete | Terminated),
            Call::CancelStep | Call::ModelExchange => false,
        }
    }
}

/// An instance's simulation state: what `fmi2GetFMUstate` captures.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot<M> {
    /// The model with its parameters, inputs and simulation objects.
    pub model: M,
    /// The state machine's state.
    pub state: State,
    /// The next expected communication point [s].
    pub time: f64,
    /// Stop time from `fmi2SetupExperiment`, if defined [s].
    pub stop_time: Option<f64>,
}

/// An FMU instance without its C callbacks.
#[derive(Debug)]
pub struct Instance<M> {
    /// Everything `fmi2GetFMUstate` captures.
    pub sim: Snapshot<M>,
    /// `rows[vr]`: the table row of value reference `vr` (`NO_ROW` if none), so that
    /// every `fmi2Get*`/`fmi2Set*` finds its variable in one step.
    rows: Box<[u16]>,
}

const NO_ROW: u16 = u16::MAX;

/// Relative tolerance on `currentCommunicationPoint` and on the stop time.
const TIME_TOLERANCE: f64 = 1e-9;

impl<M: Model> Instance<M> {
    /// A fresh instance with the start values.
    pub fn new() -> Self {
        let variables = M::variables();
        let len = variables
            .iter()
            .map(|v| v.vr as usize + 1)
            .max()
            .unwrap_or(0);
        let mut rows = vec![NO_ROW; len].into_boxed_slice();
        for (row, v) in variables.iter().enumerate() {
            rows[v.vr as usize] = row as u16;
        }
        Self {
            sim: Self::start(),
            rows,
        }
    }

    fn start() -> Snapshot<M> {
        Snapshot {
            model: M::default(),
            state: State::Instantiated,
            time: 0.0,
            stop_time: None,
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        if !start.is_finite() {
            return Err(format!("startTime = {start} is not finite"));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return Err(format!(
                "stopTime = {stop} must be finite and >= startTime = {start}"
            ));
        }
        self.sim.time = start;
        self.sim.stop_time = stop;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) {
        self.sim.state = State::InitializationMode;
    }

    /// `fmi2ExitInitializationMode`: the model checks its parameters and builds its
    /// simulation objects.
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        self.sim.model.initialize(self.sim.time)?;
        self.sim.state = State::StepComplete;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) {
        self.sim.state = State::Terminated;
    }

    /// `fmi2Reset`: back to `instantiated` with the start values.
    pub fn reset(&mut self) {
        self.sim = Self::start();
    }

    /// The variable of `vr` if it has the type of `kind`.
    #[inline]
    fn variable(&self, vr: u32, kind: Value) -> Result<&'static Variable<M>, String> {
        self.rows
            .get(vr as usize)
            .and_then(|&row| M::variables().get(usize::from(row)))
            .filter(|v| same_type(v, kind))
            .ok_or_else(|| unknown(vr))
    }

    /// `fmi2Get*` of one value of the kind of `kind`.
    pub fn get(&self, vr: u32, kind: Value) -> Result<Value, String> {
        let v = self.variable(vr, kind)?;
        Ok((v.get)(&self.sim.model))
    }

    /// Whether `value` may be written to `vr` now: the standard's per-variable rules
    /// for the current state, then the range check.
    fn check_set(&self, vr: u32, value: Value) -> Result<(), String> {
        let v = self.variable(vr, value)?;
        let non_constant = v.variability != Variability::Constant;
        let allowed = v.set.is_some()
            && match self.sim.state {
                State::Instantiated => {
                    non_constant && matches!(v.initial, Some(Initial::Exact | Initial::Approx))
                }
                State::InitializationMode => {
                    (non_constant && v.initial == Some(Initial::Exact))
                        || v.causality == Causality::Input
                }
                State::StepComplete => {
                    v.causality == Causality::Input
                        || (v.causality == Causality::Parameter
                            && v.variability == Variability::Tunable)
                }
                State::Terminated | State::Error => false,
            };
        if !allowed {
            return Err(self.not_settable(v));
        }
        v.check(value)
    }

    #[cold]
    fn not_settable(&self, v: &Variable<M>) -> String {
        format!(
            "{} ({:?}, {:?}) cannot be set in state {:?}",
            v.name, v.causality, v.variability, self.sim.state
        )
    }

    /// `fmi2Set*` of `value(i)` to `vrs[i]`: every value is checked before any is
    /// written, so a refused call changes nothing.
    pub fn set(&mut self, vrs: &[u32], value: impl Fn(usize) -> Value) -> Result<(), String> {
        for (i, &vr) in vrs.iter().enumerate() {
            self.check_set(vr, value(i))?;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            if let Some(set) = self.variable(vr, value(i))?.set {
                set(&mut self.sim.model, value(i));
            }
        }
        Ok(())
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let expected = self.sim.time;
        let tolerance = TIME_TOLERANCE * expected.abs().max(1.0);
        if !(t.is_finite() && (t - expected).abs() <= tolerance) {
            return Err(format!(
                "currentCommunicationPoint = {t} s, expected {expected} s (steps must follow each other)"
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communicationStepSize = {h} s must be finite and > 0"
            ));
        }
        if let Some(stop) = self.sim.stop_time
            && t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0)
        {
            return Err(format!(
                "a step to {} s passes the stop time {stop} s",
                t + h
            ));
        }
        self.sim.model.do_step(t, h)?;
        self.sim.time = t + h;
        Ok(())
    }
}

impl<M: Model> Default for Instance<M> {
    fn default() -> Self {
        Self::new()
    }
}

#[cold]
fn unknown(vr: u32) -> String {
    format!("unknown value reference {vr} for this type")
}

fn same_type<M>(v: &Variable<M>, kind: Value) -> bool {
    use crate::table::Type;
    matches!(
        (v.ty, kind),
        (Type::Real { .. }, Value::Real(_))
            | (
                Type::Choice { .. } | Type::Integer { .. },
                Value::Integer(_)
            )
            | (Type::Boolean, Value::Boolean(_))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard's table (FMI 2.0.5, section 4.2.4) restricted to the states this FMU
    /// enters, in the order instantiated, initialization mode, step complete,
    /// terminated, error ("x" and the numbered conditions count as allowed).
    const TABLE: [(Call, [bool; 5]); 17] = [
        (Call::SetDebugLogging, [true, true, true, true, true]),
        (Call::FreeInstance, [true, true, true, true, true]),
        (Call::SetupExperiment, [true, false, false, false, false]),
        (
            Call::EnterInitializationMode,
            [true, false, false, false, false],
        ),
        (
            Call::ExitInitializationMode,
            [false, true, false, false, false],
        ),
        (Call::Terminate, [false, false, true, false, false]),
        (Call::Reset, [true, true, true, true, true]),
        (Call::Get, [false, true, true, true, true]),
        (Call::Set, [true, true, true, false, false]),
        (Call::FmuState, [true, true, true, true, true]),
        (
            Call::GetDirectionalDerivative,
            [false, true, true, true, true],
        ),
        (
            Call::SetRealInputDerivatives,
            [true, true, true, false, false],
        ),
        (
            Call::GetRealOutputDerivatives,
            [false, false, true, true, true],
        ),
        (Call::DoStep, [false, false, true, false, false]),
        (Call::CancelStep, [false, false, false, false, false]),
        (Call::GetStatus, [false, false, true, true, false]),
        (Call::ModelExchange, [false, false, false, false, false]),
    ];

    #[test]
    fn allowed_calls_follow_the_standard_table() {
        let states = [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::Terminated,
            State::Error,
        ];
        for (call, row) in TABLE {
            for (state, allowed) in states.into_iter().zip(row) {
                assert_eq!(call.allowed_in(state), allowed, "{call:?} in {state:?}");
            }
        }
    }

    use crate::test_model::{Mode, TestModel};

    fn vr(name: &str) -> u32 {
        TestModel::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .vr
    }

    /// Whether `value` may be set to `name` in `state` (nothing else changed).
    fn settable(state: State, name: &str, value: Value) -> bool {
        let mut i = Instance::<TestModel>::new();
        i.sim.state = state;
        let before = i.sim.clone();
        let ok = i.set(&[vr(name)], |_| value).is_ok();
        if !ok {
            assert_eq!(i.sim, before, "a refused set of {name} changed nothing");
        }
        ok
    }

    #[test]
    fn which_variable_may_be_set_in_which_state() {
        use State::*;
        // (variable, value, instantiated, initialisation, step complete, terminated, error)
        let rows: [(&str, Value, [bool; 5]); 7] = [
            ("p", Value::Real(2.0), [true, true, false, false, false]),
            ("q", Value::Real(0.1), [true, true, true, false, false]),
            ("u", Value::Real(3.0), [false, true, true, false, false]),
            ("mode", Value::Integer(2), [true, true, false, false, false]),
            (
                "flag",
                Value::Boolean(true),
                [true, true, false, false, false],
            ),
            ("y", Value::Real(1.0), [false; 5]),
            ("twice_p", Value::Real(1.0), [false; 5]),
        ];
        for (name, value, allowed) in rows {
            for (state, want) in [
                Instantiated,
                InitializationMode,
                StepComplete,
                Terminated,
                Error,
            ]
            .into_iter()
            .zip(allowed)
            {
                assert_eq!(settable(state, name, value), want, "{name} in {state:?}");
            }
        }
        // The constant `k` has no setter; its value reference refuses a Real.
        assert!(!settable(Instantiated, "k", Value::Real(1.0)));
        // The refusal says what the variable is and in which state.
        let mut i = stepping(None);
        assert_eq!(
            i.set(&[vr("p")], |_| Value::Real(2.0)).unwrap_err(),
            "p (Parameter, Fixed) cannot be set in state StepComplete"
        );
    }

    #[test]
    fn a_set_checks_every_value_before_it_writes_any() {
        let mut i = Instance::<TestModel>::new();
        let e = i
            .set(&[vr("p"), vr("q")], |k| Value::Real([5.0, 7.0][k]))
            .unwrap_err();
        assert_eq!(e, "q = 7 is out of range: allowed [-1, 1]");
        assert_eq!(i.sim.model, TestModel::default());
        i.set(&[vr("p"), vr("q"), vr("mode")], |k| {
            [Value::Real(5.0), Value::Real(-1.0), Value::Integer(3)][k]
        })
        .unwrap();
        assert_eq!(
            (i.sim.model.p, i.sim.model.q, i.sim.model.mode),
            (5.0, -1.0, Mode::C)
        );
        let e = i.set(&[vr("mode")], |_| Value::Integer(4)).unwrap_err();
        assert_eq!(
            e,
            "mode = 4 is out of range: allowed 1 = a: first; 2 = b: second; 3 = c: third"
        );
        // A value of the wrong type for the reference, and an unknown reference.
        assert!(i.set(&[vr("mode")], |_| Value::Real(1.0)).is_err());
        assert_eq!(
            i.get(999, Value::Real(0.0)).unwrap_err(),
            "unknown value reference 999 for this type"
        );
        assert!(i.get(vr("p"), Value::Integer(0)).is_err());
        assert!(i.get(vr("flag"), Value::Real(0.0)).is_err());
        assert_eq!(
            i.get(vr("flag"), Value::Boolean(true)).unwrap(),
            Value::Boolean(false)
        );
        assert_eq!(
            i.get(vr("twice_p"), Value::Real(0.0)).unwrap(),
            Value::Real(10.0)
        );
    }

    fn stepping(stop: Option<f64>) -> Instance<TestModel> {
        let mut i = Instance::<TestModel>::new();
        i.setup_experiment(0.0, stop).unwrap();
        i.enter_initialization_mode();
        assert_eq!(i.sim.state, State::InitializationMode);
        i.exit_initialization_mode().unwrap();
        assert_eq!(i.sim.state, State::StepComplete);
        i.set(&[vr("u")], |_| Value::Real(2.0)).unwrap();
        i
    }

    #[test]
    fn steps_follow_each_other_and_stop_at_the_stop_time() {
        let mut i = stepping(Some(0.3));
        i.do_step(0.0, 0.1).unwrap();
        assert_eq!(i.sim.time, 0.1);
        // Within the relative tolerance 1e-9 of the expected point, not beyond it.
        i.do_step(0.1 + 5e-10, 0.1).unwrap();
        assert_eq!(i.sim.time, 0.1 + 5e-10 + 0.1);
        let t = i.sim.time;
        assert!(i.do_step(t + 2e-9, 0.1).unwrap_err().contains("expected"));
        assert!(i.do_step(t - 2e-9, 0.1).is_err());
        assert!(i.do_step(f64::NAN, 0.1).is_err());
        for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            assert!(
                i.do_step(t, h)
                    .unwrap_err()
                    .contains("communicationStepSize"),
                "{h}"
            );
        }
        // Up to the stop time (within its tolerance), and no further.
        let to_stop = 0.3 - t;
        let e = i.do_step(t, to_stop + 1e-6).unwrap_err();
        assert!(e.contains("passes the stop time 0.3"), "{e}");
        assert_eq!(i.sim.time, t, "a refused step leaves the time");
        i.do_step(t, to_stop + 1e-10).unwrap();
        assert_eq!(i.sim.model.steps, 3.0);
        assert!(i.do_step(i.sim.time, 1e-3).is_err());
        // A model's own refusal leaves the time too.
        let mut j = stepping(None);
        j.set(&[vr("u")], |_| Value::Real(f64::NAN)).unwrap();
        assert!(j.do_step(0.0, 0.1).is_err());
        assert_eq!(j.sim.time, 0.0);
        // Without a stop time any length goes.
        let mut k = stepping(None);
        k.do_step(0.0, 1e6).unwrap();
        assert_eq!(k.sim.time, 1e6);
        assert!((k.sim.model.y - 2.0 * 0.5 * 1.0 * 1e6).abs() < 1e-6);
        // Beyond t = 1 s the tolerances are relative: 1e-9 · 1e6 s = 1 ms here.
        k.do_step(1e6 + 5e-4, 1.0).unwrap();
        assert!(k.do_step(k.sim.time + 2e-3, 1.0).is_err());
        let mut far = stepping(Some(100.0));
        far.do_step(0.0, 100.0 + 5e-8).unwrap();
        // The stop time's tolerance includes its bound exactly.
        let mut edge = stepping(Some(1.0));
        edge.do_step(0.0, 1.0 + TIME_TOLERANCE).unwrap();
    }

    #[test]
    fn experiments_initialise_terminate_and_reset_as_the_standard_says() {
        let mut i = Instance::<TestModel>::new();
        assert!(i.setup_experiment(f64::NAN, None).is_err());
        assert!(i.setup_experiment(f64::INFINITY, None).is_err());
        assert!(
            i.setup_experiment(1.0, Some(0.5))
                .unwrap_err()
                .contains("stopTime")
        );
        assert!(i.setup_experiment(1.0, Some(f64::NAN)).is_err());
        i.setup_experiment(1.0, Some(1.0)).unwrap();
        assert_eq!((i.sim.time, i.sim.stop_time), (1.0, Some(1.0)));
        i.setup_experiment(2.0, None).unwrap();
        assert_eq!((i.sim.time, i.sim.stop_time), (2.0, None));
        // The model refuses to initialise: the instance stays in initialisation mode.
        i.set(&[vr("p")], |_| Value::Real(9.5)).unwrap();
        i.enter_initialization_mode();
        assert!(
            i.exit_initialization_mode()
                .unwrap_err()
                .contains("too large")
        );
        assert_eq!(i.sim.state, State::InitializationMode);
        i.set(&[vr("p")], |_| Value::Real(3.0)).unwrap();
        i.exit_initialization_mode().unwrap();
        assert!(i.sim.model.initialised);
        i.do_step(2.0, 0.5).unwrap();
        i.terminate();
        assert_eq!(i.sim.state, State::Terminated);
        i.reset();
        assert_eq!(i.sim, Instance::<TestModel>::new().sim);
    }
}
