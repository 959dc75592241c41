//! Sampled controllers: a sample of the measurements in, a force out.
//!
//! A controller is sampled at communication points `t_k`: it reads the plant's
//! outputs at `t_k` and returns `F_k`, which the master holds on the cart until the
//! next sample (at once under Gauss–Seidel coupling, one step later under Jacobi;
//! the README's "How to couple them"). Every law here integrates with the trapezoidal rule over the actual
//! interval between samples, so variable step sizes work.
//!
//! - [`TdeSmc`]: the proposed time-delay-estimation sliding-mode controller;
//! - [`Wu`], [`Lei`]: the two model-based baselines, as reconstructed
//!   (`docs/baselines.md`);
//! - [`Limited`]: any of them behind an actuator limit;
//! - [`Observed`]: that behind an [`Estimator`] of the velocities from the positions.

mod estimator;
mod lei;
pub mod presets;
mod sampling;
mod tde_smc;
mod wu;

pub use estimator::{Estimator, EstimatorChoice, EstimatorParams};
pub use lei::{Lei, LeiParams, LeiReading};
pub use sampling::{ControlOutput, Controller, Measurement};
pub use tde_smc::{ForceSource, Switching, TdeSmc, TdeSmcParams};
pub use wu::{Wu, WuParams, WuReading};

use crate::error::Error;
use crate::persist::Persist;

/// One of the three laws, chosen at run time.
#[derive(Clone, Debug, PartialEq)]
pub enum Law {
    /// The proposed TDE-SMC.
    TdeSmc(TdeSmc),
    /// Wu et al.
    Wu(Wu),
    /// Lei et al.
    Lei(Lei),
}

impl Controller for Law {
    #[inline]
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        match self {
            Law::TdeSmc(c) => c.sample(t, y),
            Law::Wu(c) => c.sample(t, y),
            Law::Lei(c) => c.sample(t, y),
        }
    }
}

/// Any law behind an actuator limit `|F| ≤ F_max` (`None`: no limit). The TDE's
/// own-output memory keeps the force actually sent, so both force sources stay right.
#[derive(Clone, Debug, PartialEq)]
pub struct Limited {
    /// The law.
    pub law: Law,
    /// The limit `F_max` [N].
    pub f_max: Option<f64>,
}

impl Limited {
    /// Refuses a limit that is not finite and `> 0`.
    pub fn new(law: Law, f_max: Option<f64>) -> Result<Self, Error> {
        if let Some(f_max) = f_max {
            crate::error::positive("F_max", f_max)?;
        }
        Ok(Self { law, f_max })
    }
}

impl Controller for Limited {
    #[inline]
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        let mut out = self.law.sample(t, y)?;
        if let Some(f_max) = self.f_max {
            out.force = out.force.clamp(-f_max, f_max);
            if let Law::TdeSmc(c) = &mut self.law {
                c.hold(out.force);
            }
        }
        Ok(out)
    }
}

impl Persist for Limited {
    fn save(&self, out: &mut Vec<f64>) {
        self.law.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        self.law.restore(words)
    }
}

/// A law (with its limit) behind an estimator: the law samples what the estimator makes
/// of the measurement ([`EstimatorChoice::Measured`]: the measurement itself).
#[derive(Clone, Debug, PartialEq)]
pub struct Observed {
    /// The estimator.
    pub estimator: Estimator,
    /// The law and its limit.
    pub controller: Limited,
}

impl Controller for Observed {
    #[inline]
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        if self.estimator.is_measured() {
            // Nothing to estimate and nothing to roll back (no copy on the paper's path).
            return self.controller.sample(t, y);
        }
        let before = self.estimator;
        let seen = self.estimator.estimate(t, y)?;
        self.controller
            .sample(t, &seen)
            .inspect_err(|_| self.estimator = before)
    }
}

impl Persist for Observed {
    fn save(&self, out: &mut Vec<f64>) {
        self.estimator.save(out);
        self.controller.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let mut estimator = self.estimator;
        estimator.restore(words)?;
        self.controller.restore(words)?;
        self.estimator = estimator;
        Ok(())
    }
}

impl Persist for Law {
    fn save(&self, out: &mut Vec<f64>) {
        match self {
            Law::TdeSmc(c) => c.save(out),
            Law::Wu(c) => c.save(out),
            Law::Lei(c) => c.save(out),
        }
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        match self {
            Law::TdeSmc(c) => c.restore(words),
            Law::Wu(c) => c.restore(words),
            Law::Lei(c) => c.restore(words),
        }
    }
}

/// The two states at which the baselines' tests work their laws out by hand.
#[cfg(test)]
pub(crate) mod hand_worked {
    use super::Measurement;

    /// `x = 1, ẋ = 0.5, θ = 0, θ̇ = 0.2`.
    pub const A: Measurement = Measurement {
        x: 1.0,
        v: 0.5,
        theta: 0.0,
        omega: 0.2,
        f_applied: 0.0,
    };
    /// `x = 2.5, ẋ = −0.2, θ = π/6 (sin = 1/2, cos = √3/2), θ̇ = −0.3`.
    pub const B: Measurement = Measurement {
        x: 2.5,
        v: -0.2,
        theta: std::f64::consts::FRAC_PI_6,
        omega: -0.3,
        f_applied: 0.0,
    };

    /// Equal to 12 significant digits (the hand-worked numbers are exact decimals).
    pub fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }
}
