//! Baseline of Lei et al. [29]: a disturbance-observer-based nonlinear controller,
//! reconstructed as a partial feedback linearisation with a super-twisting term,
//! with the *nominal* model (SPEC §4; reasoning in `docs/baselines.md`).
//!
//! With `q1 = x − P_d`, `q2 = θ`, `p1 = ẋ`, `p2 = θ̇`:
//!
//! ```text
//! χ  = α1 q1 − α2 L sin q2
//! χ̇  = α1 p1 − α2 L p2 cos q2
//! s  = k_p χ + k_d χ̇                                   (assumed: the paper never defines s)
//! F  = (M + m sin²q2)(−k_p χ − k_d χ̇) − m sin q2 (g cos q2 + L p2²)
//!      − k1 |s|^½ sgn(s) − k2 ∫₀ᵗ sgn(s) dτ
//! ```
//!
//! `∫ sgn(s)` is integrated by the trapezoidal rule over the samples.

use super::{Clock, ControlOutput, Controller, Integral, Measurement, finite_force, sgn};
use crate::error::{Error, finite_parameter, non_negative, positive};
use crate::plant::CraneParams;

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
    };

    /// Checks the model, `k_p, k_d, α1 > 0`, `k1, k2, α2 ≥ 0`, `P_d` finite.
    pub fn validate(&self) -> Result<(), Error> {
        self.model.validate_as_nominal()?;
        finite_parameter("P_d", self.p_d)?;
        non_negative("k1", self.k1)?;
        non_negative("k2", self.k2)?;
        positive("k_p", self.k_p)?;
        positive("k_d", self.k_d)?;
        positive("alpha1", self.alpha1)?;
        non_negative("alpha2", self.alpha2)?;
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
    /// Refuses invalid gains.
    pub fn new(params: LeiParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            clock: Clock::default(),
            sgn_integral: Integral::default(),
        })
    }
}

impl Controller for Lei {
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        y.validate()?;
        let LeiParams {
            model,
            p_d,
            k1,
            k2,
            k_p,
            k_d,
            alpha1,
            alpha2,
        } = self.params;
        let dt = self.clock.elapsed(t)?;
        let l = model.cable_length;
        let (sin, cos) = y.theta.sin_cos();
        let chi = alpha1 * (y.x - p_d) - alpha2 * l * sin;
        let chi_dot = alpha1 * y.v - alpha2 * l * y.omega * cos;
        let s = k_p * chi + k_d * chi_dot;
        let sgn_integral = self.sgn_integral.peek(dt, sgn(s));
        let observer = -k2 * sgn_integral;
        let u = -k_p * chi - k_d * chi_dot;
        let force = finite_force(
            model.feedback_linearising_force(y.theta, y.omega, u) - k1 * s.abs().sqrt() * sgn(s)
                + observer,
        )?;

        self.clock.tick(t);
        self.sgn_integral.commit(sgn_integral, sgn(s));
        Ok(ControlOutput {
            force,
            x_ref: p_d,
            e: y.x - p_d,
            s,
            n_hat: observer,
        })
    }
}
