//! One generic FMI 2.0 Co-Simulation layer, linked into every FMU of this project.
//!
//! A model crate implements [`Model`] (a variable table and a few lines of glue over
//! the physics) and calls [`export_fmi2!`]; this crate supplies the rest:
//!
//! - [`table`]: the variable table, its range checks and the GUID;
//! - [`instance`]: the state machine of the standard and the value dispatch;
//! - [`state`]: the versioned byte format of a serialized FMU state;
//! - `ffi`: the C types and every FMI 2.0 entry point behind one guard (null checks,
//!   state check, `catch_unwind`, `Result` → status, logging through the host's
//!   callback with the format `"%s"`). It is the only module with `unsafe`.
//!
//! Unsupported calls (Model Exchange, directional derivatives, input derivatives,
//! asynchronous steps) are exported too: they log and return `fmi2Error`.

pub mod ffi;
pub mod instance;
pub mod state;
pub mod table;
#[cfg(test)]
mod test_model;

use table::{ModelInfo, ParameterSet, Variable};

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
}

/// Log categories of every FMU (`<LogCategories>`), with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Errors: refused calls and values, failed steps (always logged)",
    ),
    ("logStatusWarning", "Warnings"),
    (
        "logCalls",
        "Every FMI call by name (debug; on only when fmi2SetDebugLogging enables it)",
    ),
];

/// The GUID of model `M`, as compiled into its library and written into its XML.
pub fn guid<M: Model>() -> String {
    table::guid(&M::INFO, M::variables())
}
