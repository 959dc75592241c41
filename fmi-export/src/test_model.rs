//! A small model for this crate's own tests: one variable of every kind the table
//! knows, so the state machine's per-variable rules and the FMU-state format can be
//! checked in-process, without a real FMU.
//!
//! `y` accumulates `u · q · p · h` over the steps; `initialize` refuses `p > 9`; a step
//! with `u = 42` panics. Its directional derivatives are those of the rate `r = u · q ·
//! p` (unknown `y`, knowns `u` and `q`): `∂r/∂u = q p`, `∂r/∂q = u p`.

use crate::Model;
use crate::table::{Causality, Initial, ModelInfo, Type, Value, Variability, Variable};
use crate::{enum_parameter, real_input, real_output, real_parameter};

/// The test model's data.
#[derive(Clone, Debug, PartialEq)]
pub struct TestModel {
    pub p: f64,
    pub q: f64,
    pub u: f64,
    pub mode: Mode,
    pub flag: bool,
    pub y: f64,
    pub steps: f64,
    pub initialised: bool,
}

/// The choice `mode`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    #[default]
    A,
    B,
    C,
}

impl Default for TestModel {
    fn default() -> Self {
        Self {
            p: 1.0,
            q: 0.5,
            u: 0.0,
            mode: Mode::A,
            flag: false,
            y: 0.0,
            steps: 0.0,
            initialised: false,
        }
    }
}

const MODES: &[(&str, &str)] = &[("a", "first"), ("b", "second"), ("c", "third")];

static VARIABLES: [Variable<TestModel>; 8] = [
    real_parameter!(0, "p", "fixed", None, Some(0.0), Some(10.0), p),
    Variable {
        vr: 1,
        name: "q",
        description: "tunable",
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        initial: Some(Initial::Exact),
        ty: Type::Real {
            unit: None,
            min: Some(-1.0),
            max: Some(1.0),
        },
        get: |m| Value::Real(m.q),
        set: Some(|m, v| {
            if let Value::Real(x) = v {
                m.q = x;
            }
        }),
    },
    real_input!(2, "u", "input", None, u),
    real_output!(3, "y", "output", None, |m: &TestModel| m.y),
    enum_parameter!(
        4,
        "mode",
        "choice",
        "Mode",
        MODES,
        [Mode::A, Mode::B, Mode::C],
        mode
    ),
    Variable {
        vr: 5,
        name: "flag",
        description: "boolean",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        ty: Type::Boolean,
        get: |m| Value::Boolean(m.flag),
        set: Some(|m, v| {
            if let Value::Boolean(b) = v {
                m.flag = b;
            }
        }),
    },
    Variable {
        vr: 6,
        name: "k",
        description: "constant",
        causality: Causality::Local,
        variability: Variability::Constant,
        initial: Some(Initial::Exact),
        ty: Type::Real {
            unit: None,
            min: None,
            max: None,
        },
        get: |_| Value::Real(2.0),
        set: None,
    },
    Variable {
        vr: 8,
        name: "twice_p",
        description: "calculated parameter",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Calculated),
        ty: Type::Real {
            unit: None,
            min: None,
            max: None,
        },
        get: |m| Value::Real(2.0 * m.p),
        set: None,
    },
];

impl Model for TestModel {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Test",
        model_identifier: "test_model",
        description: "this crate's test model",
        version: "0",
    };

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        if self.p > 9.0 {
            return Err(format!("p = {} is too large to initialise", self.p));
        }
        self.initialised = true;
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        if !self.u.is_finite() {
            return Err("u is not finite".into());
        }
        assert!(self.u != 42.0, "the test model panics at u = 42");
        self.y += self.u * self.q * self.p * h;
        self.steps += 1.0;
        Ok(())
    }

    fn save_dynamic(&self, out: &mut Vec<f64>) {
        out.extend([self.y, self.steps, f64::from(u8::from(self.initialised))]);
    }

    const DIRECTIONAL_DERIVATIVES: bool = true;

    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), String> {
        let rate = |known: u32| match known {
            2 => Ok(self.q * self.p),
            1 => Ok(self.u * self.p),
            vr => Err(format!(
                "no derivative with respect to value reference {vr}"
            )),
        };
        for (out, &unknown) in sensitivity.iter_mut().zip(unknowns) {
            if unknown != 3 {
                return Err(format!("no derivative of value reference {unknown}"));
            }
            *out = 0.0;
            for (&known, &s) in knowns.iter().zip(seed) {
                *out += rate(known)? * s;
            }
        }
        Ok(())
    }

    fn restore_dynamic(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), String> {
        let mut next = || words.next().copied().ok_or("missing dynamic words");
        self.y = next()?;
        self.steps = next()?;
        self.initialised = match next()? {
            0.0 => false,
            1.0 => true,
            other => return Err(format!("invalid initialised flag {other}")),
        };
        Ok(())
    }
}

/// A model without Model Exchange refuses its calls (the trait's defaults).
#[test]
fn a_model_without_model_exchange_refuses_its_calls() {
    let mut m = TestModel::default();
    let refused = Err("this model has no Model Exchange interface".to_string());
    assert_eq!(m.derivatives(0.0, &mut []), refused);
    assert_eq!(m.initialize_model_exchange(0.0), refused);
}
