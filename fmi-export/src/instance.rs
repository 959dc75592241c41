//! One FMU instance: the state machine shared by FMI 2.0 and FMI 3.0, Co-Simulation
//! and Model Exchange, around a [`Model`], with the value dispatch from its variable
//! table. Pure Rust; the C entry points (`ffi.rs`, `fmi2.rs`, `fmi3.rs`) call it.
//!
//! States (FMI 2.0.5 §3.2.3 and §4.2.4; FMI 3.0.2 §2.3, §3.2, §4.2):
//!
//! ```text
//! instantiated → (enter) initializationMode → (exit) ─┬→ stepComplete        (CS)
//!                                                     └→ eventMode ⇄ continuousTimeMode (ME)
//!   → (terminate) terminated;   any fmi…Error → error (FMI 2.0) / terminated (FMI 3.0)
//! ```
//!
//! `fmi…Reset` goes back to `instantiated` with the start values from any state. FMI
//! 3.0's Step Mode is `stepComplete`. The Co-Simulation FMUs never return `Discard` or
//! `Pending` from a step, have no event mode in Co-Simulation (`eventModeUsed` is
//! refused) and the Model Exchange plant has no events, so `stepFailed`,
//! `stepCanceled`, `stepInProgress`, Configuration Mode and Clock modes are never
//! entered. Which call is allowed in which state is [`Call::allowed_in`], one rule per
//! standard and interface; which variable may be set in which state is
//! [`Instance::set`]'s check, the same for both standards.

use crate::Model;
use crate::table::{Causality, ContinuousState, Initial, Value, Variability, Variable};

/// The standard an instance was made through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standard {
    /// FMI 2.0 (`fmi2…`).
    Fmi2,
    /// FMI 3.0 (`fmi3…`).
    Fmi3,
}

/// The interface type of an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU integrates itself in `…DoStep`.
    CoSimulation,
    /// Model Exchange: the importer integrates the continuous states.
    ModelExchange,
}

/// The state of the state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// After instantiation or reset.
    Instantiated,
    /// Between entering and exiting initialisation mode.
    InitializationMode,
    /// Co-Simulation: ready for a step (FMI 2.0 `stepComplete`, FMI 3.0 Step Mode).
    StepComplete,
    /// Model Exchange: Event Mode.
    EventMode,
    /// Model Exchange: Continuous-Time Mode.
    ContinuousTimeMode,
    /// After terminate (and, in FMI 3.0, after a call returned `fmi3Error`).
    Terminated,
    /// FMI 2.0: after a call returned `fmi2Error`.
    Error,
}

/// The FMI calls whose allowed states differ, named by their FMI 2.0 function where
/// both standards have one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `…SetDebugLogging`.
    SetDebugLogging,
    /// `…FreeInstance`.
    FreeInstance,
    /// `fmi2SetupExperiment` (FMI 3.0: part of `fmi3EnterInitializationMode`).
    SetupExperiment,
    /// `…EnterInitializationMode`.
    EnterInitializationMode,
    /// `…ExitInitializationMode`.
    ExitInitializationMode,
    /// `…Terminate`.
    Terminate,
    /// `…Reset`.
    Reset,
    /// `…Get{type}`.
    Get,
    /// `…Set{type}` (the per-variable rules are checked on top).
    Set,
    /// `fmi2SetInteger`, `fmi2SetBoolean`, `fmi2SetString`: as [`Call::Set`], but FMI
    /// 2.0's Model Exchange table (§3.2.3) has no Continuous-Time Mode for them, not even
    /// for no value reference (FMI 3.0's one row for every type keeps [`Call::Set`]).
    SetDiscrete,
    /// `…GetFMUstate`, `…SetFMUstate`, `…FreeFMUstate`, and the serialisation calls:
    /// allowed in every state.
    FmuState,
    /// `…GetDirectionalDerivative` (and FMI 3.0's `fmi3GetAdjointDerivative`).
    GetDirectionalDerivative,
    /// `fmi2SetRealInputDerivatives`.
    SetRealInputDerivatives,
    /// `fmi2GetRealOutputDerivatives`, `fmi3GetOutputDerivatives`.
    GetRealOutputDerivatives,
    /// `…DoStep`.
    DoStep,
    /// `fmi2CancelStep`.
    CancelStep,
    /// `fmi2Get*Status`.
    GetStatus,
    /// `…EnterEventMode`.
    EnterEventMode,
    /// `fmi2NewDiscreteStates`, `fmi3UpdateDiscreteStates`, `fmi3EvaluateDiscreteStates`.
    NewDiscreteStates,
    /// `…EnterContinuousTimeMode`.
    EnterContinuousTimeMode,
    /// `…CompletedIntegratorStep`.
    CompletedIntegratorStep,
    /// `…SetTime`.
    SetTime,
    /// `…SetContinuousStates`.
    SetContinuousStates,
    /// `…GetEventIndicators`.
    GetEventIndicators,
    /// `…GetContinuousStates`.
    GetContinuousStates,
    /// `fmi2GetDerivatives`, `fmi3GetContinuousStateDerivatives`.
    GetDerivatives,
    /// `…GetNominalsOfContinuousStates`.
    GetNominals,
    /// `fmi3GetNumberOfContinuousStates`, `fmi3GetNumberOfEventIndicators`.
    GetNumberOf,
    /// `fmi3EnterStepMode` (Co-Simulation with event mode only).
    EnterStepMode,
    /// A call of a capability no FMU here has (`fmi3EnterConfigurationMode`, Clocks,
    /// Scheduled Execution, `fmi3GetVariableDependencies`…): allowed where a get is, and
    /// always refused as unsupported.
    Unsupported,
}

impl Call {
    /// Whether `standard` allows this call in `state` for an instance of `interface`.
    #[inline]
    pub fn allowed_in(self, state: State, standard: Standard, interface: Interface) -> bool {
        use Interface::*;
        use Standard::*;
        use State::*;
        // The states in which a value of the model may be read.
        let readable = match standard {
            Fmi2 => state != Instantiated,
            Fmi3 => true,
        };
        let running = match interface {
            CoSimulation => state == StepComplete,
            ModelExchange => matches!(state, EventMode | ContinuousTimeMode),
        };
        let me = interface == ModelExchange;
        let cs = interface == CoSimulation;
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => true,
            Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
            Call::ExitInitializationMode => state == InitializationMode,
            Call::Terminate => running,
            Call::Get | Call::Unsupported => readable,
            Call::Set => !matches!(state, Terminated | Error),
            Call::SetDiscrete => !matches!(state, Terminated | Error | ContinuousTimeMode),
            Call::GetDirectionalDerivative => state != Instantiated,
            Call::SetRealInputDerivatives => {
                cs && standard == Fmi2
                    && matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Call::GetRealOutputDerivatives => {
                cs && matches!(state, StepComplete | Terminated | Error)
            }
            Call::DoStep => cs && state == StepComplete,
            Call::CancelStep => false,
            Call::GetStatus => cs && standard == Fmi2 && matches!(state, StepComplete | Terminated),
            Call::EnterEventMode => match (standard, interface) {
                (Fmi2, ModelExchange) => running,
                (Fmi3, ModelExchange) => state == ContinuousTimeMode,
                // Co-Simulation's event mode needs `eventModeUsed`, which is refused.
                (_, CoSimulation) => false,
            },
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => me && state == EventMode,
            Call::CompletedIntegratorStep | Call::SetTime | Call::SetContinuousStates => {
                me && state == ContinuousTimeMode
            }
            Call::GetEventIndicators => {
                me && match standard {
                    Fmi2 => !matches!(state, Instantiated),
                    Fmi3 => matches!(state, InitializationMode | EventMode | ContinuousTimeMode),
                }
            }
            Call::GetContinuousStates | Call::GetDerivatives => me && state != Instantiated,
            Call::GetNominals => {
                me && match standard {
                    Fmi2 => true,
                    Fmi3 => state != Instantiated,
                }
            }
            Call::GetNumberOf => me && standard == Fmi3,
            Call::EnterStepMode => false,
        }
    }
}

/// An instance's simulation state: what `…GetFMUstate` captures.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot<M> {
    /// The model with its parameters, inputs and simulation objects.
    pub model: M,
    /// The state machine's state.
    pub state: State,
    /// The next expected communication point (Co-Simulation) or the time set by
    /// `…SetTime` (Model Exchange) [s].
    pub time: f64,
    /// Stop time from the experiment's setup, if defined [s].
    pub stop_time: Option<f64>,
}

/// An FMU instance without its C callbacks.
#[derive(Debug)]
pub struct Instance<M> {
    /// Everything `…GetFMUstate` captures.
    pub sim: Snapshot<M>,
    /// The standard it was made through.
    pub standard: Standard,
    /// Its interface type.
    pub interface: Interface,
    /// `rows[kind][vr]`: the table row of value reference `vr` if its variable has the
    /// type of `kind` (`NO_ROW` if none; [`kind`]), so that every get and set finds its
    /// variable, and knows its type, in one step.
    rows: [Box<[u16]>; 3],
}

const NO_ROW: u16 = u16::MAX;

/// Relative tolerance on `currentCommunicationPoint` and on the stop time.
const TIME_TOLERANCE: f64 = 1e-9;

impl<M: Model> Instance<M> {
    /// A fresh instance with the start values, made through `standard` for `interface`.
    pub fn new(standard: Standard, interface: Interface) -> Self {
        let variables = M::variables();
        let len = variables
            .iter()
            .map(|v| v.vr as usize + 1)
            .max()
            .unwrap_or(0);
        let mut rows: [Box<[u16]>; 3] =
            std::array::from_fn(|_| vec![NO_ROW; len].into_boxed_slice());
        for (row, v) in variables.iter().enumerate() {
            rows[type_kind(&v.ty)][v.vr as usize] = row as u16;
        }
        Self {
            sim: Self::start(),
            standard,
            interface,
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

    /// Whether `call` is allowed now.
    #[inline]
    pub fn allows(&self, call: Call) -> bool {
        call.allowed_in(self.sim.state, self.standard, self.interface)
    }

    /// After a call returned an error: FMI 2.0's `error`, FMI 3.0's Terminated.
    pub fn fail(&mut self) {
        self.sim.state = match self.standard {
            Standard::Fmi2 => State::Error,
            Standard::Fmi3 => State::Terminated,
        };
    }

    /// `fmi2SetupExperiment`, and the experiment's part of `fmi3EnterInitializationMode`.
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

    /// `…EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) {
        self.sim.state = State::InitializationMode;
    }

    /// `…ExitInitializationMode`: the model checks its parameters and builds its
    /// simulation objects, for stepping (Co-Simulation, to `stepComplete`) or for an
    /// importer's integrator (Model Exchange, to Event Mode).
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        let t = self.sim.time;
        self.sim.state = match self.interface {
            Interface::CoSimulation => {
                self.sim.model.initialize(t)?;
                State::StepComplete
            }
            Interface::ModelExchange => {
                self.sim.model.initialize_model_exchange(t)?;
                State::EventMode
            }
        };
        Ok(())
    }

    /// `…Terminate`.
    pub fn terminate(&mut self) {
        self.sim.state = State::Terminated;
    }

    /// `…Reset`: back to `instantiated` with the start values.
    pub fn reset(&mut self) {
        self.sim = Self::start();
    }

    /// `…SetFMUstate`: takes `snapshot` back, if its state belongs to this interface.
    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<(), String> {
        let foreign = match self.interface {
            Interface::CoSimulation => {
                matches!(snapshot.state, State::EventMode | State::ContinuousTimeMode)
            }
            Interface::ModelExchange => snapshot.state == State::StepComplete,
        };
        if foreign {
            return Err(format!(
                "FMUstate is in state {:?}, which a {:?} instance has not",
                snapshot.state, self.interface
            ));
        }
        self.sim.clone_from(snapshot);
        Ok(())
    }

    /// The continuous states of the model (Model Exchange).
    pub fn continuous_states(&self) -> &'static [ContinuousState] {
        M::CONTINUOUS_STATES
    }

    /// Refuses a vector of `n` elements where the model has one per continuous state
    /// (or, for the event indicators, none).
    #[inline]
    fn check_len(&self, n: usize, what: &str, expected: usize) -> Result<(), String> {
        if n == expected {
            Ok(())
        } else {
            Err(wrong_length(n, what, expected))
        }
    }

    /// Whether the model provides directional derivatives (else the error the calls
    /// return, before any argument is looked at).
    pub fn directional_derivatives_provided(&self) -> Result<(), String> {
        if M::DIRECTIONAL_DERIVATIVES {
            Ok(())
        } else {
            Err("not supported by this FMU (see modelDescription.xml)".into())
        }
    }

    /// `…GetDirectionalDerivative` (`adjoint`: FMI 3.0's `fmi3GetAdjointDerivative`,
    /// `sensitivity[j] = Σ_i seed[i] · ∂unknowns[i]/∂knowns[j]`, from the model's
    /// directional derivatives along each known's unit vector: the same partial
    /// derivatives, so the adjoint is exactly the transpose). The seed must be finite,
    /// and no non-finite sensitivity leaves with OK.
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
        adjoint: bool,
    ) -> Result<(), String> {
        self.directional_derivatives_provided()?;
        let (n_seed, n_sensitivity) = if adjoint {
            (unknowns.len(), knowns.len())
        } else {
            (knowns.len(), unknowns.len())
        };
        self.check_len(seed.len(), "the seed", n_seed)?;
        self.check_len(sensitivity.len(), "the sensitivity", n_sensitivity)?;
        if let Some(k) = seed.iter().position(|v| !v.is_finite()) {
            return Err(format!("seed[{k}] = {} is not a finite number", seed[k]));
        }
        let model = &self.sim.model;
        let mut out = vec![0.0; n_sensitivity];
        if adjoint {
            let mut column = vec![0.0; unknowns.len()];
            for (j, &known) in knowns.iter().enumerate() {
                model.directional_derivative(unknowns, &[known], &[1.0], &mut column)?;
                out[j] = seed.iter().zip(&column).map(|(s, c)| s * c).sum();
            }
        } else {
            model.directional_derivative(unknowns, knowns, seed, &mut out)?;
        }
        if let Some(k) = out.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "sensitivity[{k}] = {} is not a finite number at this point",
                out[k]
            ));
        }
        sensitivity.copy_from_slice(&out);
        Ok(())
    }

    /// `…EnterEventMode` (Model Exchange).
    pub fn enter_event_mode(&mut self) {
        self.sim.state = State::EventMode;
    }

    /// `…EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) {
        self.sim.state = State::ContinuousTimeMode;
    }

    /// `…SetTime`: the time of the next evaluation (any finite value: an importer may
    /// go back to inquire earlier points).
    pub fn set_time(&mut self, t: f64) -> Result<(), String> {
        if !t.is_finite() {
            return Err(format!("time = {t} is not finite"));
        }
        self.sim.time = t;
        Ok(())
    }

    /// `…SetContinuousStates`: every value is checked (finite, named by its state)
    /// before any is written.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        let states = self.continuous_states();
        self.check_len(x.len(), "the state vector", states.len())?;
        for (s, &value) in states.iter().zip(x) {
            if !value.is_finite() {
                return Err(format!(
                    "continuous state {} = {value} is not finite",
                    s.state
                ));
            }
        }
        self.sim.model.set_continuous_states(x);
        Ok(())
    }

    /// `…GetContinuousStates`.
    pub fn get_continuous_states(&self, x: &mut [f64]) -> Result<(), String> {
        self.check_len(x.len(), "the state vector", self.continuous_states().len())?;
        self.sim.model.continuous_states(x);
        Ok(())
    }

    /// `…GetDerivatives` / `fmi3GetContinuousStateDerivatives` at the current time,
    /// states and inputs.
    #[inline]
    pub fn get_derivatives(&self, dx: &mut [f64]) -> Result<(), String> {
        let states = self.continuous_states();
        self.check_len(dx.len(), "the derivative vector", states.len())?;
        self.sim.model.derivatives(self.sim.time, dx)?;
        // NaN never leaves with OK: a state far out (finite, but 1e300) can overflow.
        if dx.iter().all(|d| d.is_finite()) {
            Ok(())
        } else {
            Err(self.not_finite_derivative(dx))
        }
    }

    #[cold]
    fn not_finite_derivative(&self, dx: &[f64]) -> String {
        let states = self.continuous_states();
        let (s, d) = states
            .iter()
            .zip(dx)
            .find(|(_, d)| !d.is_finite())
            .map_or(("?", f64::NAN), |(s, d)| (s.derivative, *d));
        format!(
            "{s} = {d} is not finite at time {} (the states are too large)",
            self.sim.time
        )
    }

    /// `…GetNominalsOfContinuousStates`.
    pub fn get_nominals(&self, out: &mut [f64]) -> Result<(), String> {
        let states = self.continuous_states();
        self.check_len(out.len(), "the nominal vector", states.len())?;
        for (o, s) in out.iter_mut().zip(states) {
            *o = s.nominal;
        }
        Ok(())
    }

    /// `…GetEventIndicators`: the models have none.
    pub fn get_event_indicators(&self, n: usize) -> Result<(), String> {
        self.check_len(n, "the event indicator vector", 0)
    }

    /// The variable of `vr` if it has the type of `kind`.
    #[inline]
    fn variable(&self, vr: u32, kind: Value) -> Result<&'static Variable<M>, String> {
        self.lookup(vr, kind).ok_or_else(|| unknown(vr))
    }

    /// [`Instance::variable`], `None` for no such variable.
    #[inline]
    fn lookup(&self, vr: u32, kind: Value) -> Option<&'static Variable<M>> {
        self.rows[kind_of(kind)]
            .get(vr as usize)
            .and_then(|&row| M::variables().get(usize::from(row)))
    }

    /// `…Get*` of one value of the kind of `kind` (FMI 3.0: also the independent
    /// variable `time`).
    #[inline]
    pub fn get(&self, vr: u32, kind: Value) -> Result<Value, String> {
        // `time` is in no table (its value reference is above every table's): looked
        // for only when the table has no such variable, off the path of every output.
        let v = match self.lookup(vr, kind) {
            Some(v) => v,
            None if self.is_time(vr, kind) => return Ok(Value::Real(self.sim.time)),
            None => return Err(unknown(vr)),
        };
        let value = (v.get)(&self.sim.model);
        // NaN never leaves with OK: a value the model computes (not one the host set)
        // that is not finite is refused, named (a Model Exchange importer may set
        // states so far out that the disturbances overflow).
        if let Value::Real(x) = value
            && !x.is_finite()
            && matches!(
                v.causality,
                Causality::Output | Causality::Local | Causality::CalculatedParameter
            )
        {
            return Err(not_finite(v.name, x));
        }
        Ok(value)
    }

    /// Whether `vr` of `kind` is FMI 3.0's independent variable `time`.
    #[cold]
    fn is_time(&self, vr: u32, kind: Value) -> bool {
        vr == crate::TIME_VALUE_REFERENCE
            && self.standard == Standard::Fmi3
            && matches!(kind, Value::Real(_))
    }

    /// The variable `value` may be written to at `vr` now: the standard's per-variable
    /// rules for the current state ([`settable_in`]), then the range check.
    #[inline]
    fn check_set(&self, vr: u32, value: Value) -> Result<&'static Variable<M>, String> {
        let v = self.variable(vr, value)?;
        let allowed =
            v.set.is_some() && settable_in(self.sim.state, v.causality, v.variability, v.initial);
        if !allowed {
            return Err(self.not_settable(v));
        }
        v.check(value).map(|()| v)
    }

    #[cold]
    fn not_settable(&self, v: &Variable<M>) -> String {
        format!(
            "{} ({:?}, {:?}) cannot be set in state {:?}",
            v.name, v.causality, v.variability, self.sim.state
        )
    }

    /// `…Set*` of `value(i)` to `vrs[i]`: every value is checked before any is
    /// written, so a refused call changes nothing.
    pub fn set(&mut self, vrs: &[u32], value: impl Fn(usize) -> Value) -> Result<(), String> {
        for (i, &vr) in vrs.iter().enumerate() {
            self.check_set(vr, value(i))?;
        }
        for (i, &vr) in vrs.iter().enumerate() {
            // Checked above: the variable is there, of this type, and has a setter.
            if let Some(set) = self.lookup(vr, value(i)).and_then(|v| v.set) {
                set(&mut self.sim.model, value(i));
            }
        }
        Ok(())
    }

    /// `…DoStep`.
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

#[cold]
fn wrong_length(n: usize, what: &str, expected: usize) -> String {
    format!("{what} has {n} elements; this FMU has {expected}")
}

#[cold]
fn not_finite(name: &str, x: f64) -> String {
    format!("{name} = {x} is not finite: the model's state is out of its range")
}

/// Whether `…Set*` may write a variable of this causality, variability and `initial` in
/// `state`: FMI 2.0.5, "Definition of Model Variables (ModelVariables)", the rules after
/// the table of `causality` and `variability` (this layer applies them to both standards):
///
/// - before initialization (`Instantiated`): `variability ≠ constant` and `initial =
///   exact` or `approx` ("in order to set the corresponding start value");
/// - during initialization: `variability ≠ constant` and `initial = exact`, or
///   `causality = input`;
/// - at a communication point or event instant: a tunable parameter, or an input;
/// - in Continuous-Time Mode: a continuous input;
/// - after termination or an error: nothing.
pub(crate) fn settable_in(
    state: State,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
) -> bool {
    let non_constant = variability != Variability::Constant;
    match state {
        State::Instantiated => {
            non_constant && matches!(initial, Some(Initial::Exact | Initial::Approx))
        }
        State::InitializationMode => {
            (non_constant && initial == Some(Initial::Exact)) || causality == Causality::Input
        }
        State::StepComplete | State::EventMode => {
            causality == Causality::Input
                || (causality == Causality::Parameter && variability == Variability::Tunable)
        }
        // Continuous-time inputs only (the states go through `…SetContinuousStates`).
        State::ContinuousTimeMode => {
            causality == Causality::Input && variability == Variability::Continuous
        }
        State::Terminated | State::Error => false,
    }
}

#[cold]
fn unknown(vr: u32) -> String {
    format!("unknown value reference {vr} for this type")
}

/// The row table a variable of type `ty` is in: one per kind of value the calls carry
/// (a choice is an integer).
fn type_kind(ty: &crate::table::Type) -> usize {
    use crate::table::Type;
    match ty {
        Type::Real { .. } => 0,
        Type::Choice { .. } | Type::Integer { .. } => 1,
        Type::Boolean => 2,
    }
}

/// The row table a call carrying `value` looks in ([`type_kind`]).
#[inline]
fn kind_of(value: Value) -> usize {
    match value {
        Value::Real(_) => 0,
        Value::Integer(_) => 1,
        Value::Boolean(_) => 2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard's table (FMI 2.0.5, section 4.2.4) restricted to the states this FMU
    /// enters, in the order instantiated, initialization mode, step complete,
    /// terminated, error ("x" and the numbered conditions count as allowed).
    const TABLE: [(Call, [bool; 5]); 18] = [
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
        (Call::SetDiscrete, [true, true, true, false, false]),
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
        (Call::GetDerivatives, [false, false, false, false, false]),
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
                assert_eq!(
                    call.allowed_in(state, Standard::Fmi2, Interface::CoSimulation),
                    allowed,
                    "{call:?} in {state:?}"
                );
            }
        }
    }

    use crate::test_model::{Mode, TestModel};
    /// The states of the FMI 2.0.5 Model Exchange table (§3.2.3) this FMU enters, in
    /// its column order: instantiated, Initialization Mode, Event Mode, Continuous-Time
    /// Mode, terminated, error ("x" and the numbered conditions count as allowed; 8,
    /// pure discrete-time FMUs only, does not apply).
    const ME_STATES: [State; 6] = [
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
        State::Error,
    ];

    /// FMI 2.0.5 §3.2.3, transcribed from the table.
    const FMI2_ME: [(Call, [bool; 6]); 23] = [
        (Call::SetDebugLogging, [true, true, true, true, true, true]),
        (Call::FreeInstance, [true, true, true, true, true, true]),
        (
            Call::SetupExperiment,
            [true, false, false, false, false, false],
        ),
        (
            Call::EnterInitializationMode,
            [true, false, false, false, false, false],
        ),
        (
            Call::ExitInitializationMode,
            [false, true, false, false, false, false],
        ),
        (Call::Terminate, [false, false, true, true, false, false]),
        (Call::Reset, [true, true, true, true, true, true]),
        (Call::Get, [false, true, true, true, true, true]),
        (Call::Set, [true, true, true, true, false, false]),
        (Call::SetDiscrete, [true, true, true, false, false, false]),
        (Call::FmuState, [true, true, true, true, true, true]),
        (
            Call::GetDirectionalDerivative,
            [false, true, true, true, true, true],
        ),
        (
            Call::EnterEventMode,
            [false, false, true, true, false, false],
        ),
        (
            Call::NewDiscreteStates,
            [false, false, true, false, false, false],
        ),
        (
            Call::EnterContinuousTimeMode,
            [false, false, true, false, false, false],
        ),
        (
            Call::CompletedIntegratorStep,
            [false, false, false, true, false, false],
        ),
        (Call::SetTime, [false, false, false, true, false, false]),
        (
            Call::SetContinuousStates,
            [false, false, false, true, false, false],
        ),
        (
            Call::GetEventIndicators,
            [false, true, true, true, true, true],
        ),
        (
            Call::GetContinuousStates,
            [false, true, true, true, true, true],
        ),
        (Call::GetDerivatives, [false, true, true, true, true, true]),
        (Call::GetNominals, [true, true, true, true, true, true]),
        (Call::DoStep, [false; 6]),
    ];

    /// FMI 3.0.2 Model Exchange (§2.3's common states, §3.2's Continuous-Time Mode),
    /// from each state's "Allowed Function Calls", in the order instantiated,
    /// Initialization Mode, Event Mode, Continuous-Time Mode, Terminated (FMI 3.0 has no
    /// error state: an error leads to Terminated).
    const FMI3_ME: [(Call, [bool; 5]); 20] = [
        (Call::SetDebugLogging, [true; 5]),
        (Call::FreeInstance, [true; 5]),
        (Call::Reset, [true; 5]),
        (Call::FmuState, [true; 5]),
        (
            Call::EnterInitializationMode,
            [true, false, false, false, false],
        ),
        (
            Call::ExitInitializationMode,
            [false, true, false, false, false],
        ),
        (Call::Terminate, [false, false, true, true, false]),
        (Call::Get, [true; 5]),
        (Call::Set, [true, true, true, true, false]),
        (Call::EnterEventMode, [false, false, false, true, false]),
        (Call::NewDiscreteStates, [false, false, true, false, false]),
        (
            Call::EnterContinuousTimeMode,
            [false, false, true, false, false],
        ),
        (
            Call::CompletedIntegratorStep,
            [false, false, false, true, false],
        ),
        (Call::SetTime, [false, false, false, true, false]),
        (
            Call::SetContinuousStates,
            [false, false, false, true, false],
        ),
        (Call::GetEventIndicators, [false, true, true, true, false]),
        (Call::GetContinuousStates, [false, true, true, true, true]),
        (Call::GetDerivatives, [false, true, true, true, true]),
        (Call::GetNominals, [false, true, true, true, true]),
        (Call::DoStep, [false; 5]),
    ];

    /// FMI 3.0.2 Co-Simulation without event mode (§2.3, §4.2's Step Mode), in the
    /// order instantiated, Initialization Mode, Step Mode, Terminated.
    const FMI3_CS: [(Call, [bool; 4]); 14] = [
        (Call::SetDebugLogging, [true; 4]),
        (Call::FreeInstance, [true; 4]),
        (Call::Reset, [true; 4]),
        (Call::FmuState, [true; 4]),
        (Call::EnterInitializationMode, [true, false, false, false]),
        (Call::ExitInitializationMode, [false, true, false, false]),
        (Call::Terminate, [false, false, true, false]),
        (Call::Get, [true; 4]),
        (Call::Set, [true, true, true, false]),
        (Call::DoStep, [false, false, true, false]),
        (Call::GetRealOutputDerivatives, [false, false, true, true]),
        // Event mode needs eventModeUsed, which instantiation refuses.
        (Call::EnterEventMode, [false; 4]),
        (Call::SetContinuousStates, [false; 4]),
        (Call::GetDerivatives, [false; 4]),
    ];

    #[test]
    fn fmi3_and_model_exchange_calls_follow_the_standards_tables() {
        let mut pairs = 0;
        let mut check = |standard, interface, call: Call, states: &[State], row: &[bool]| {
            for (&state, &allowed) in states.iter().zip(row) {
                assert_eq!(
                    call.allowed_in(state, standard, interface),
                    allowed,
                    "{standard:?} {interface:?}: {call:?} in {state:?}"
                );
                pairs += 1;
            }
        };
        use Interface::*;
        use Standard::*;
        for (call, row) in FMI2_ME {
            check(Fmi2, ModelExchange, call, &ME_STATES, &row);
        }
        for (call, row) in FMI3_ME {
            check(Fmi3, ModelExchange, call, &ME_STATES[..5], &row);
        }
        let cs = [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::Terminated,
        ];
        for (call, row) in FMI3_CS {
            check(Fmi3, CoSimulation, call, &cs, &row);
        }
        println!(
            "{pairs} (function, state) pairs of FMI 2.0 ME, FMI 3.0 ME and FMI 3.0 CS checked"
        );
        assert_eq!(pairs, 23 * 6 + 20 * 5 + 14 * 4);
        // FMI 3.0: an error leads to Terminated, FMI 2.0 to error.
        let mut i = Instance::<TestModel>::new(Fmi3, CoSimulation);
        i.fail();
        assert_eq!(i.sim.state, State::Terminated);
        let mut i = Instance::<TestModel>::new(Fmi2, ModelExchange);
        i.fail();
        assert_eq!(i.sim.state, State::Error);
    }

    #[test]
    fn model_exchange_enters_event_mode_and_a_foreign_state_is_refused() {
        let mut me = Instance::<TestModel>::new(Standard::Fmi2, Interface::ModelExchange);
        me.enter_initialization_mode();
        // The test model has no Model Exchange: its initialisation refuses.
        assert!(
            me.exit_initialization_mode()
                .unwrap_err()
                .contains("no Model Exchange")
        );
        let mut cs = Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation);
        let mut snapshot = cs.sim.clone();
        snapshot.state = State::ContinuousTimeMode;
        assert!(
            cs.restore(&snapshot)
                .unwrap_err()
                .contains("ContinuousTimeMode")
        );
        snapshot.state = State::StepComplete;
        cs.restore(&snapshot).unwrap();
        assert!(me.restore(&snapshot).is_err());
        // Vectors of the wrong length are refused; the test model has no states.
        assert!(
            me.set_continuous_states(&[1.0])
                .unwrap_err()
                .contains("has 0")
        );
        assert!(me.get_event_indicators(0).is_ok());
        assert!(me.get_event_indicators(2).is_err());
        assert!(me.set_time(f64::NAN).is_err());
    }

    fn vr(name: &str) -> u32 {
        TestModel::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .vr
    }

    /// Whether `value` may be set to `name` in `state` (nothing else changed).
    fn settable(state: State, name: &str, value: Value) -> bool {
        let mut i = Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation);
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
        let mut i = Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation);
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

    /// FMI 3.0.2 §2.4.7, causality `independent`: "The independent variable must be
    /// defined as a floating point type … The actual value may be inquired with
    /// `fmi3Get{VariableType}`." FMI 2.0 declares no such variable, so its value
    /// reference is unknown there, as it is for any other type in FMI 3.0.
    /// `fmi3GetNumberOfContinuousStates` and `…EventIndicators`: FMI 3.0 Model Exchange
    /// alone, in every state (FMI 2.0 has no such call; Co-Simulation has no states).
    #[test]
    fn the_number_of_states_is_asked_in_fmi3_model_exchange_alone() {
        use State::*;
        for state in [
            Instantiated,
            InitializationMode,
            StepComplete,
            EventMode,
            ContinuousTimeMode,
            Terminated,
            Error,
        ] {
            let allowed =
                |standard, interface| Call::GetNumberOf.allowed_in(state, standard, interface);
            assert!(
                allowed(Standard::Fmi3, Interface::ModelExchange),
                "{state:?}"
            );
            assert!(
                !allowed(Standard::Fmi2, Interface::ModelExchange),
                "{state:?}"
            );
            assert!(
                !allowed(Standard::Fmi3, Interface::CoSimulation),
                "{state:?}"
            );
        }
    }

    /// FMI 2.0.5's rules for `fmi2SetXXX` ("Definition of Model Variables") for each state, on the combinations the standard names, including
    /// those no table of ours has (a settable `approx` local, a constant): "during
    /// initialization … if initial = exact, or if causality = input"; "before
    /// initialization … if initial = exact or approx".
    #[test]
    fn set_follows_the_standards_rules_for_each_state_and_initial() {
        use Causality::{Input, Local, Parameter};
        use Variability::{Constant, Continuous, Fixed, Tunable};
        let exact = Some(Initial::Exact);
        let approx = Some(Initial::Approx);
        let calculated = Some(Initial::Calculated);
        let rows = [
            // (causality, variability, initial), then settable in: instantiated,
            // initialization, step complete / event, continuous time, terminated.
            ((Parameter, Fixed, exact), [true, true, false, false, false]),
            (
                (Parameter, Tunable, exact),
                [true, true, true, false, false],
            ),
            (
                (Parameter, Constant, exact),
                [false, false, false, false, false],
            ),
            ((Input, Continuous, None), [false, true, true, true, false]),
            (
                (Local, Continuous, approx),
                [true, false, false, false, false],
            ),
            (
                (Local, Continuous, exact),
                [true, true, false, false, false],
            ),
            (
                (Local, Continuous, calculated),
                [false, false, false, false, false],
            ),
        ];
        let states = [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::ContinuousTimeMode,
            State::Terminated,
        ];
        for ((causality, variability, initial), expected) in rows {
            for (state, expected) in states.into_iter().zip(expected) {
                assert_eq!(
                    settable_in(state, causality, variability, initial),
                    expected,
                    "{causality:?} {variability:?} {initial:?} in {state:?}"
                );
            }
            assert_eq!(
                settable_in(State::EventMode, causality, variability, initial),
                settable_in(State::StepComplete, causality, variability, initial)
            );
            assert!(!settable_in(State::Error, causality, variability, initial));
        }
    }

    /// FMI 3.0.2, "Variable Attributes" (`causality = independent`): "Exactly one variable of an FMU must be defined as
    /// independent … The actual value may be inquired with fmi3Get{VariableType}" (`time`,
    /// a Float64 at [`crate::TIME_VALUE_REFERENCE`], in no table). FMI 2.0 declares no
    /// such variable: the same value reference is unknown there.
    #[test]
    fn time_is_a_float64_of_fmi3_alone() {
        let time = crate::TIME_VALUE_REFERENCE;
        let mut fmi3 = Instance::<TestModel>::new(Standard::Fmi3, Interface::CoSimulation);
        fmi3.sim.time = 0.25;
        assert_eq!(fmi3.get(time, Value::Real(0.0)), Ok(Value::Real(0.25)));
        assert!(fmi3.get(time, Value::Integer(0)).is_err());
        assert!(fmi3.get(time, Value::Boolean(false)).is_err());
        assert!(fmi3.get(time + 1, Value::Real(0.0)).is_err());
        let mut fmi2 = Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation);
        fmi2.sim.time = 0.25;
        let refused = fmi2.get(time, Value::Real(0.0)).unwrap_err();
        assert!(
            refused.contains("unknown value reference 65535"),
            "{refused}"
        );
        // A variable of the table is read as before, in both standards.
        assert!(fmi3.get(vr("u"), Value::Real(0.0)).is_ok());
    }

    fn stepping(stop: Option<f64>) -> Instance<TestModel> {
        let mut i = Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation);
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
        let mut i = Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation);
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
        assert_eq!(
            i.sim,
            Instance::<TestModel>::new(Standard::Fmi2, Interface::CoSimulation).sim
        );
    }

    #[test]
    fn directional_and_adjoint_derivatives_are_the_models_checked_and_transposed() {
        let mut i = Instance::<TestModel>::new(Standard::Fmi3, Interface::CoSimulation);
        (i.sim.model.p, i.sim.model.q, i.sim.model.u) = (2.0, 0.5, 3.0);
        let (y, u, q) = (3, 2, 1);
        let mut out = [0.0];
        i.directional_derivative(&[y], &[u, q], &[1.5, -2.0], &mut out, false)
            .unwrap();
        assert_eq!(out, [1.5 * (0.5 * 2.0) - 2.0 * (3.0 * 2.0)]);
        // The adjoint is the transpose of the matrix the directional derivatives give,
        // bit for bit.
        let mut column = [0.0];
        let mut matrix = [0.0; 2];
        for (j, known) in [u, q].into_iter().enumerate() {
            i.directional_derivative(&[y], &[known], &[1.0], &mut column, false)
                .unwrap();
            matrix[j] = column[0];
        }
        let mut adjoint = [0.0; 2];
        i.directional_derivative(&[y], &[u, q], &[1.0], &mut adjoint, true)
            .unwrap();
        assert_eq!(adjoint, matrix);
        i.directional_derivative(&[y], &[u, q], &[-0.25], &mut adjoint, true)
            .unwrap();
        assert_eq!(adjoint, [-0.25 * matrix[0], -0.25 * matrix[1]]);
        // Lengths, a non-finite seed or result, and what the model refuses.
        let err = |r: Result<(), String>| r.unwrap_err();
        let mut two = [0.0; 2];
        assert!(
            err(i.directional_derivative(&[y], &[u], &[1.0, 2.0], &mut out, false))
                .contains("the seed")
        );
        assert!(
            err(i.directional_derivative(&[y], &[u], &[1.0], &mut two, false))
                .contains("the sensitivity")
        );
        assert!(
            err(i.directional_derivative(&[y], &[u, q], &[1.0, 2.0], &mut two, true))
                .contains("the seed")
        );
        assert!(
            err(i.directional_derivative(&[y], &[u], &[f64::NAN], &mut out, false))
                .contains("seed[0] = NaN")
        );
        assert!(
            err(i.directional_derivative(&[u], &[u], &[1.0], &mut out, false))
                .contains("no derivative of value reference 2")
        );
        assert!(
            err(i.directional_derivative(&[y], &[0], &[1.0], &mut out, false))
                .contains("respect to value reference 0")
        );
        i.sim.model.q = f64::INFINITY;
        assert!(
            err(i.directional_derivative(&[y], &[u], &[1.0], &mut out, false))
                .contains("sensitivity[0] = inf")
        );
        assert_eq!(
            out,
            [1.5 * (0.5 * 2.0) - 2.0 * (3.0 * 2.0)],
            "nothing written on an error"
        );
        // No unknowns, no knowns: nothing to compute, nothing refused.
        i.directional_derivative(&[], &[], &[], &mut [], false)
            .unwrap();
    }

    #[test]
    fn a_model_without_directional_derivatives_refuses_them_as_unsupported() {
        /// A model with the trait's defaults.
        #[derive(Clone, Default)]
        struct Bare;
        impl Model for Bare {
            const INFO: crate::table::ModelInfo = TestModel::INFO;
            fn variables() -> &'static [crate::table::Variable<Self>] {
                &[]
            }
            fn initialize(&mut self, _: f64) -> Result<(), String> {
                Ok(())
            }
            fn do_step(&mut self, _: f64, _: f64) -> Result<(), String> {
                Ok(())
            }
            fn save_dynamic(&self, _: &mut Vec<f64>) {}
            fn restore_dynamic(&mut self, _: &mut std::slice::Iter<'_, f64>) -> Result<(), String> {
                Ok(())
            }
        }
        let i = Instance::<Bare>::new(Standard::Fmi2, Interface::CoSimulation);
        let unsupported = Err("not supported by this FMU (see modelDescription.xml)".into());
        for adjoint in [false, true] {
            assert_eq!(
                i.directional_derivative(&[], &[], &[], &mut [], adjoint),
                unsupported
            );
        }
        assert_eq!(
            Bare.directional_derivative(&[], &[], &[], &mut []),
            Err("this model has no directional derivatives".into())
        );
        // Nor any declared structure: the XML keeps its defaults.
        assert_eq!(Bare::dependencies("der(x)"), None);
    }
}
