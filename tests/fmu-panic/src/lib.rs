//! A test-only FMU on the same generic layer as the shipped ones (`fmi-export`), whose
//! model panics where the input `trigger` says, so that a test can prove through the
//! built library that a panic inside a model becomes `fmi2Error` and a log line, and
//! that the host process survives. Never packed with the shipped FMUs
//! (`scripts/package.sh` writes it to `target/fmu-test/`).
//!
//! `trigger` (an input, so it can be set in initialisation mode and at every
//! communication point) selects the panic:
//!
//! | trigger | panics in |
//! |---|---|
//! | [`PANIC_IN_DO_STEP`] | `fmi2DoStep` (the model's step) |
//! | [`PANIC_IN_GET`] | `fmi2GetReal` of `y` |
//! | [`PANIC_IN_INITIALIZE`] | `fmi2ExitInitializationMode` |
//! | [`PANIC_IN_SET`] | `fmi2SetReal` of this value itself |
//! | [`PANIC_IN_SERIALIZE`] | `fmi2SerializedFMUstateSize` / `fmi2SerializeFMUstate` |
//!
//! Any other value: `y` counts the steps. The FMU also has a constant `k` and a
//! calculated parameter `twice_trigger`, which the shipped FMUs lack, for the tests that
//! setting either is refused.

use fmi_export::table::{Causality, Initial, ModelInfo, Type, Value, Variability, Variable};
use fmi_export::{Model, real_output};

/// `trigger` value that makes `fmi2DoStep` panic.
pub const PANIC_IN_DO_STEP: f64 = 1.0;
/// `trigger` value that makes reading `y` panic.
pub const PANIC_IN_GET: f64 = 2.0;
/// `trigger` value that makes `fmi2ExitInitializationMode` panic.
pub const PANIC_IN_INITIALIZE: f64 = 3.0;
/// `trigger` value whose own setting panics.
pub const PANIC_IN_SET: f64 = 4.0;
/// `trigger` value that makes serialising an FMU state panic.
pub const PANIC_IN_SERIALIZE: f64 = 5.0;

/// The model: the trigger and a step counter.
#[derive(Clone, Debug, Default)]
pub struct PanicFmu {
    trigger: f64,
    steps: f64,
}

static VARIABLES: [Variable<PanicFmu>; 4] = [
    Variable {
        vr: 0,
        name: "trigger",
        description: "Where the model panics (see the crate documentation)",
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        ty: Type::Real {
            unit: None,
            min: None,
            max: None,
        },
        get: |m| Value::Real(m.trigger),
        set: Some(|m, v| {
            if let Value::Real(x) = v {
                assert!(x != PANIC_IN_SET, "test panic in fmi2SetReal");
                m.trigger = x;
            }
        }),
    },
    real_output!(1, "y", "Steps taken", None, |m: &PanicFmu| {
        assert!(m.trigger != PANIC_IN_GET, "test panic in fmi2GetReal");
        m.steps
    }),
    // A constant and a calculated parameter, which the shipped FMUs do not have, so that
    // the conformance suite can show both are refused by fmi2SetReal.
    Variable {
        vr: 2,
        name: "k",
        description: "A constant",
        causality: Causality::Local,
        variability: Variability::Constant,
        initial: Some(Initial::Exact),
        ty: Type::Real {
            unit: None,
            min: None,
            max: None,
        },
        get: |_| Value::Real(1.0),
        set: None,
    },
    Variable {
        vr: 3,
        name: "twice_trigger",
        description: "A calculated parameter: 2 trigger",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Calculated),
        ty: Type::Real {
            unit: None,
            min: None,
            max: None,
        },
        get: |m| Value::Real(2.0 * m.trigger),
        set: None,
    },
];

impl Model for PanicFmu {
    const INFO: ModelInfo = ModelInfo {
        model_name: "PanicTest",
        model_identifier: "fmu_panic",
        description: "Test-only: panics on demand",
        version: env!("CARGO_PKG_VERSION"),
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        assert!(
            self.trigger != PANIC_IN_INITIALIZE,
            "test panic in fmi2ExitInitializationMode"
        );
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64) -> Result<(), String> {
        assert!(self.trigger != PANIC_IN_DO_STEP, "test panic in fmi2DoStep");
        self.steps += 1.0;
        Ok(())
    }

    fn save_dynamic(&self, out: &mut Vec<f64>) {
        assert!(
            self.trigger != PANIC_IN_SERIALIZE,
            "test panic in serialisation"
        );
        out.push(self.steps);
    }

    fn restore_dynamic(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), String> {
        self.steps = *words.next().ok_or("missing step count")?;
        Ok(())
    }
}

fmi_export::export_fmi2!(PanicFmu);
fmi_export::export_fmi3!(PanicFmu);
