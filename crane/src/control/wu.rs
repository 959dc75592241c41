//! Baseline of Wu et al. [42]: an energy-shaping regulator on a partial feedback
//! linearisation, with the *nominal* model (SPEC §4; reasoning in
//! `docs/baselines.md`).
//!
//! ```text
//! ξ  = x − P_d − λ ∫₀ᵗ sinθ dτ − k_E sinθ
//! ξ̇  = ẋ − λ sinθ − k_E θ̇ cosθ
//! u  = −k_d [k_p (ẋ − λ sinθ) − k_E θ̇ cosθ]
//!      − [k_p (x − P_d − λ ∫₀ᵗ sinθ dτ) − k_E sinθ] + λ θ̇ cosθ            (reading L, default)
//! u  = −k_d k_p ξ̇ − k_p ξ + λ θ̇ cosθ                                 (reading R, SPEC §4)
//! u  = −k_d [k_p (ẋ − λ sinθ) − k_E θ̇ cosθ] − k_p ξ + λ θ̇ cosθ         (reading B, SPEC §4)
//! F  = (M + m sin²θ) u − m sinθ (g cosθ + L θ̇²)
//! ```
//!
//! Reading L is the printed text with every lost sign read as a minus and both brackets
//! placed as printed; it matches the paper's Table 1 and 2 in every case (measured in
//! `docs/reproduction.md`, section E).
//!
//! `M, m, L, g` are the controller's nominal model, fixed while the plant changes:
//! that is why the law degrades off-nominal. It regulates to `P_d` (no trajectory)
//! and, having no integral action on `x`, stops short of the target under Coulomb
//! friction. `∫ sinθ` is integrated by the trapezoidal rule over the samples.

use super::{Clock, ControlOutput, Controller, Integral, Measurement, finite_force};
use crate::error::{Error, finite_parameter, positive};
use crate::persist::Persist;
use crate::plant::CraneParams;

/// Where the printed law's lost signs and brackets go (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WuReading {
    /// Reading L: every lost sign a minus, brackets as printed (default).
    #[default]
    Literal,
    /// Reading R of SPEC §4: `−k_d k_p ξ̇ − k_p ξ`.
    Product,
    /// Reading B of SPEC §4: `−k_d [k_p (ẋ − λ sinθ) − k_E θ̇ cosθ] − k_p ξ`.
    Split,
}

/// Gains and nominal model of the Wu law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WuParams {
    /// The controller's nominal crane model.
    pub model: CraneParams,
    /// Target `P_d` [m].
    pub p_d: f64,
    /// `k_d` [s].
    pub k_d: f64,
    /// `k_E` [m].
    pub k_e: f64,
    /// `k_p` [1/s²].
    pub k_p: f64,
    /// `λ` [m/s].
    pub lambda: f64,
    /// Bracket reading.
    pub reading: WuReading,
}

impl WuParams {
    /// The paper's gains (§6): `k_d = 3.2, k_E = 1.4, k_p = 0.3, λ = 1.8`, nominal model.
    pub const PAPER: Self = Self {
        model: CraneParams::NOMINAL,
        p_d: 3.0,
        k_d: 3.2,
        k_e: 1.4,
        k_p: 0.3,
        lambda: 1.8,
        reading: WuReading::Literal,
    };

    /// Checks the model and `k_d, k_E, k_p, λ > 0`, `P_d` finite.
    pub fn validate(&self) -> Result<(), Error> {
        self.model.validate_as_nominal()?;
        finite_parameter("P_d", self.p_d)?;
        positive("k_d", self.k_d)?;
        positive("k_E", self.k_e)?;
        positive("k_p", self.k_p)?;
        positive("lambda", self.lambda)?;
        Ok(())
    }
}

/// The Wu controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Wu {
    params: WuParams,
    clock: Clock,
    sin_integral: Integral,
}

impl Wu {
    /// Refuses invalid gains.
    pub fn new(params: WuParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            clock: Clock::default(),
            sin_integral: Integral::default(),
        })
    }
}

impl Wu {
    /// The law itself, memoryless given `∫₀ᵗ sinθ dτ`: `(F, ξ)`.
    pub fn law(&self, y: &Measurement, sin_integral: f64) -> (f64, f64) {
        let WuParams {
            model,
            p_d,
            k_d,
            k_e,
            k_p,
            lambda,
            reading,
        } = self.params;
        let (sin, cos) = libm::sincos(y.theta);
        let xi = y.x - p_d - lambda * sin_integral - k_e * sin;
        let xi_dot = y.v - lambda * sin - k_e * y.omega * cos;
        let split_damping = k_d * (k_p * (y.v - lambda * sin) - k_e * y.omega * cos);
        let u = lambda * y.omega * cos
            - match reading {
                WuReading::Literal => {
                    split_damping + k_p * (y.x - p_d - lambda * sin_integral) - k_e * sin
                }
                WuReading::Product => k_d * k_p * xi_dot + k_p * xi,
                WuReading::Split => split_damping + k_p * xi,
            };
        (model.feedback_linearising_force(y.theta, y.omega, u), xi)
    }
}

impl Controller for Wu {
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        y.validate()?;
        let dt = self.clock.elapsed(t)?;
        let sin = libm::sin(y.theta);
        let sin_integral = self.sin_integral.peek(dt, sin);
        let (force, xi) = self.law(y, sin_integral);
        let force = finite_force(force)?;

        self.clock.tick(t);
        self.sin_integral.commit(sin_integral, sin);
        let p_d = self.params.p_d;
        Ok(ControlOutput {
            force,
            x_ref: p_d,
            e: y.x - p_d,
            s: xi,
            n_hat: 0.0,
        })
    }
}

impl Persist for Wu {
    fn save(&self, out: &mut Vec<f64>) {
        self.clock.save(out);
        self.sin_integral.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let (mut clock, mut integral) = (self.clock, self.sin_integral);
        clock.restore(words)?;
        integral.restore(words)?;
        (self.clock, self.sin_integral) = (clock, integral);
        Ok(())
    }
}
