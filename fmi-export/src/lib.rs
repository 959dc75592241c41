//! One generic FMI export layer, FMI 2.0 and FMI 3.0, Co-Simulation and Model
//! Exchange, linked into every FMU of this project.
//!
//! A model crate implements [`Model`] (a variable table and a few lines of glue over
//! the physics) and calls [`export_fmi2!`] and [`export_fmi3!`]; one library then
//! serves both standards (the packer writes one `.fmu` per standard). This crate
//! supplies the rest. Shared by both standards:
//!
//! - [`table`]: the variable table, its range checks and the GUID (FMI 3.0's
//!   `instantiationToken`);
//! - [`instance`]: the state machine (both standards' rules, both interfaces) and the
//!   value dispatch;
//! - [`state`]: the versioned byte format of a serialized FMU state;
//! - [`ffi`]: the C side common to both: one guard around every call (null and
//!   identity check, state check, `catch_unwind`, `Result` → status), the logging
//!   policy, the registry of live instances and FMU states, and one generic body per
//!   call that both standards have.
//!
//! The ABI of each standard, and nothing else: [`fmi2`] (types of `fmi2TypesPlatform.h`
//! and `fmi2FunctionTypes.h`, `fmi2Instantiate`, [`export_fmi2!`]) and [`fmi3`] (the
//! same for FMI 3.0). These three are the only modules with `unsafe`, with `wasm`
//! (compiled for the source-code FMUs' wasm32 module only: its logger and panic hook as
//! the module's imports, the scratch buffer of the C shim).
//!
//! Unsupported calls (Model Exchange of a Co-Simulation-only model, directional
//! derivatives, input derivatives, asynchronous steps, FMI 3.0's clocks, event mode of
//! Co-Simulation, configuration mode, Scheduled Execution) are exported too: they log
//! and return `…Error` (instantiation: `NULL`).

pub mod ffi;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod state;
pub mod table;
#[cfg(test)]
mod test_model;
#[cfg(target_family = "wasm")]
pub mod wasm;

use table::{ContinuousState, ModelInfo, ParameterSet, Variable};

/// What a model crate provides.
pub trait Model: Clone + Default + Send + 'static {
    /// Names of the model.
    const INFO: ModelInfo;

    /// The variable table, in the order of `modelDescription.xml`.
    fn variables() -> &'static [Variable<Self>];

    /// The parameter sets the model's crate ships beside the FMU (SSP `.ssv` files).
    const PARAMETER_SETS: &'static [ParameterSet<Self>] = &[];

    /// Leaves initialisation mode at `start_time` [s]: checks the parameters together
    /// and builds the simulation objects. The error names the parameter, its value and
    /// the allowed range.
    fn initialize(&mut self, start_time: f64) -> Result<(), String>;

    /// Advances from communication point `t` by `h` [s].
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;

    /// Appends what the model holds beyond the table's parameters and inputs (which
    /// [`state`] saves itself): its simulation objects' dynamic state and its outputs.
    fn save_dynamic(&self, out: &mut Vec<f64>);

    /// Takes back what [`Model::save_dynamic`] wrote, into a model whose parameters and
    /// inputs are already restored.
    fn restore_dynamic(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), String>;

    /// Model Exchange: the continuous states in the order of the state vector, each
    /// with its variable and its derivative's variable in the table. Empty (the
    /// default): the model is Co-Simulation only, and instantiating it for Model
    /// Exchange is refused.
    const CONTINUOUS_STATES: &'static [ContinuousState] = &[];

    /// Leaves initialisation mode for Model Exchange: as [`Model::initialize`], for an
    /// importer that integrates the states.
    fn initialize_model_exchange(&mut self, _start_time: f64) -> Result<(), String> {
        Err("this model has no Model Exchange interface".into())
    }

    /// Writes the continuous states (`x.len()` is the number of states).
    fn continuous_states(&self, _x: &mut [f64]) {}

    /// Takes the continuous states (finite, one per state: checked by the caller).
    fn set_continuous_states(&mut self, _x: &[f64]) {}

    /// Writes the states' time derivatives at time `t` for the current states and
    /// inputs.
    fn derivatives(&self, _t: f64, _dx: &mut [f64]) -> Result<(), String> {
        Err("this model has no Model Exchange interface".into())
    }

    /// Whether the model provides [`Model::directional_derivative`]; without (the
    /// default), the calls are refused as unsupported.
    const DIRECTIONAL_DERIVATIVES: bool = false;

    /// The knowns, by variable name, that unknown `unknown` (a state derivative, or an
    /// output under Model Exchange) depends on, for `<ModelStructure>`'s `dependencies`:
    /// the structure of [`Model::directional_derivative`] for every parameter value after
    /// initialisation. Parameters among them are written in FMI 3.0 only (FMI 2.0.5
    /// §2.2.8 shows no fixed parameter). `None` (the default): none declared (the XML's
    /// defaults then).
    fn dependencies(_unknown: &str) -> Option<&'static [&'static str]> {
        None
    }

    /// The knowns, by variable name, that initial unknown `unknown` depends on in
    /// Initialization Mode, for `<InitialUnknowns>`' `dependencies`: inputs and variables
    /// with `initial = "exact"` (FMI 2.0.5 §2.2.8, FMI 3.0.2 §2.4.8), parameters included in
    /// both standards. `None` (the default): none declared (every known, the XML's default).
    fn initial_dependencies(_unknown: &str) -> Option<&'static [&'static str]> {
        None
    }

    /// Exact directional derivatives at the current point (FMI 2.0.5 §2.1.9, FMI 3.0.2
    /// §2.2.11): `sensitivity[i] = Σ_j ∂unknowns[i]/∂knowns[j] · seed[j]` (the lengths
    /// checked by the caller), each value reference checked by the model.
    fn directional_derivative(
        &self,
        _unknowns: &[u32],
        _knowns: &[u32],
        _seed: &[f64],
        _sensitivity: &mut [f64],
    ) -> Result<(), String> {
        Err("this model has no directional derivatives".into())
    }
}

/// The value reference of FMI 3.0's independent variable `time`, which the FMI 3.0
/// XML declares and the tables do not (FMI 2.0 has none): one above the largest a
/// table may use, so no table can take it.
pub const TIME_VALUE_REFERENCE: u32 = u16::MAX as u32;

/// Log categories of every FMU (`<LogCategories>`), with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Errors: refused calls and values, failed steps (always logged)",
    ),
    ("logStatusWarning", "Warnings"),
    (
        "logCalls",
        "Every FMI call by name (debug; on only when fmi2SetDebugLogging or fmi3SetDebugLogging enables it)",
    ),
];

/// The GUID of model `M` (FMI 3.0: its `instantiationToken`), as compiled into its
/// library and written into its XML.
pub fn guid<M: Model>() -> String {
    table::guid(&M::INFO, M::variables())
}
