//! Baseline of Lei et al. [29]: a disturbance-observer-based nonlinear controller,
//! reconstructed as a partial feedback linearisation with a super-twisting term,
//! with the *nominal* model (SPEC §4; reasoning in `docs/baselines.md`).
//!
//! With `q1 = x − P_d`, `q2 = θ`, `p1 = ẋ`, `p2 = θ̇`, an outer law `u = −(P + D)` and
//!
//! ```text
//! reading G (default): P = k_p α1 q1 − α2 L sin q2,      D = k_d α1 p1 − α2 L p2 cos q2,
//!                      s = P / k_p + D / k_d
//! reading R (SPEC §4): P = k_p (α1 q1 − α2 L sin q2),    D = k_d (α1 p1 − α2 L p2 cos q2),
//!                      s = P + D
//! F = (M + m sin²q2) u − m sin q2 (g cos q2 + L p2²) − k1 |s|^½ sgn(s) − k2 ∫₀ᵗ sgn(s) dτ
//! ```
//!
//! The paper never defines `s`; both choices are assumptions. Neither reading
//! reproduces the paper's Lei numbers; G, with the gains on the cart terms only, comes
//! closest over the four cases (`docs/reproduction.md`, section F; `docs/baselines.md`).
//! `∫ sgn(s)` is integrated by the trapezoidal rule over the samples.

use super::{Clock, ControlOutput, Controller, Integral, Measurement, finite_force, sgn};
use crate::error::{Error, finite_parameter, non_negative, positive};
use crate::persist::Persist;
use crate::plant::CraneParams;

/// Which reading of the printed law (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LeiReading {
    /// Reading G: `k_p`, `k_d` multiply the cart terms only (default).
    #[default]
    GainsOnCart,
    /// Reading R of SPEC §4: `k_p`, `k_d` multiply `χ`, `χ̇`.
    GainsOnChi,
}

/// Gains and nominal model of the Lei law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeiParams {
    /// The controller's nominal crane model.
    pub model: CraneParams,
    /// Target `P_d` [m].
    pub p_d: f64,
    /// Super-twisting proportional gain `k1` [N/(m/s)^½].
    pub k1: f64,
    /// Super-twisting integral gain `k2` [N/s].
    pub k2: f64,
    /// `k_p` [1/s²].
    pub k_p: f64,
    /// `k_d` [1/s].
    pub k_d: f64,
    /// `α1` [-].
    pub alpha1: f64,
    /// `α2` [-].
    pub alpha2: f64,
    /// Reading of the printed law.
    pub reading: LeiReading,
}

impl LeiParams {
    /// The paper's gains (§6): `k1 = 1.35, k2 = 1.3, k_p = 1.4, k_d = 2.65, α1 = 1,
    /// α2 = 3.2`, nominal model.
    pub const PAPER: Self = Self {
        model: CraneParams::NOMINAL,
        p_d: 3.0,
        k1: 1.35,
        k2: 1.3,
        k_p: 1.4,
        k_d: 2.65,
        alpha1: 1.0,
        alpha2: 3.2,
        reading: LeiReading::GainsOnCart,
    };

    /// Checks the model, `k_p, k_d, α1 > 0`, `k1, k2 ≥ 0`, `P_d, α2` finite (a negative
    /// `α2` is the `+α2` reading).
    pub fn validate(&self) -> Result<(), Error> {
        self.model.validate_as_nominal()?;
        finite_parameter("P_d", self.p_d)?;
        non_negative("k1", self.k1)?;
        non_negative("k2", self.k2)?;
        positive("k_p", self.k_p)?;
        positive("k_d", self.k_d)?;
        positive("alpha1", self.alpha1)?;
        finite_parameter("alpha2", self.alpha2)?;
        Ok(())
    }
}

/// The Lei controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Lei {
    params: LeiParams,
    clock: Clock,
    sgn_integral: Integral,
}

impl Lei {
    /// The gains and model.
    pub fn params(&self) -> &LeiParams {
        &self.params
    }

    /// Refuses invalid gains.
    pub fn new(params: LeiParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            clock: Clock::default(),
            sgn_integral: Integral::default(),
        })
    }

    /// The outer law `u` [m/s²] and the surface `s` (module docs), memoryless.
    pub fn outer(&self, y: &Measurement) -> (f64, f64) {
        let LeiParams {
            model,
            p_d,
            k_p,
            k_d,
            alpha1,
            alpha2,
            reading,
            ..
        } = self.params;
        let l = model.cable_length;
        let (sin, cos) = libm::sincos(y.theta);
        let (swing, swing_rate) = (alpha2 * l * sin, alpha2 * l * y.omega * cos);
        let (p, d, s) = match reading {
            LeiReading::GainsOnCart => {
                let p = k_p * alpha1 * (y.x - p_d) - swing;
                let d = k_d * alpha1 * y.v - swing_rate;
                (p, d, p / k_p + d / k_d)
            }
            LeiReading::GainsOnChi => {
                let p = k_p * (alpha1 * (y.x - p_d) - swing);
                let d = k_d * (alpha1 * y.v - swing_rate);
                (p, d, p + d)
            }
        };
        (-(p + d), s)
    }
}

impl Controller for Lei {
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        y.validate()?;
        let dt = self.clock.elapsed(t)?;
        let LeiParams { model, k1, k2, .. } = self.params;
        let (u, s) = self.outer(y);
        let sgn_integral = self.sgn_integral.peek(dt, sgn(s));
        let observer = -k2 * sgn_integral;
        let force = finite_force(
            model.feedback_linearising_force(y.theta, y.omega, u) - k1 * s.abs().sqrt() * sgn(s)
                + observer,
        )?;

        self.clock.tick(t);
        self.sgn_integral.commit(sgn_integral, sgn(s));
        let p_d = self.params.p_d;
        Ok(ControlOutput {
            force,
            x_ref: p_d,
            e: y.x - p_d,
            s,
            n_hat: observer,
        })
    }
}

impl Persist for Lei {
    fn save(&self, out: &mut Vec<f64>) {
        self.clock.save(out);
        self.sgn_integral.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let (mut clock, mut integral) = (self.clock, self.sgn_integral);
        clock.restore(words)?;
        integral.restore(words)?;
        (self.clock, self.sgn_integral) = (clock, integral);
        Ok(())
    }
}
