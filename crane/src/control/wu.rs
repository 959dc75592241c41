//! Baseline of Wu et al. [42]: an energy-shaping regulator on a partial feedback
//! linearisation, with the *nominal* model (reasoning in
//! `docs/baselines.md`).
//!
//! ```text
//! ξ  = x − P_d − λ ∫₀ᵗ sinθ dτ − k_E sinθ
//! ξ̇  = ẋ − λ sinθ − k_E θ̇ cosθ
//! u  = −k_d [k_p (ẋ − λ sinθ) − k_E θ̇ cosθ]
//!      − [k_p (x − P_d − λ ∫₀ᵗ sinθ dτ) − k_E sinθ] + λ θ̇ cosθ            (reading L, default)
//! u  = −k_d k_p ξ̇ − k_p ξ + λ θ̇ cosθ                                 (reading R)
//! u  = −k_d [k_p (ẋ − λ sinθ) − k_E θ̇ cosθ] − k_p ξ + λ θ̇ cosθ         (reading B)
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

use super::sampling::{Clock, ControlOutput, Controller, Integral, Measurement, finite_force};
use crate::error::{Error, finite_parameter, positive};
use crate::persist::Persist;
use crate::plant::CraneParams;

/// Where the printed law's lost signs and brackets go (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WuReading {
    /// Reading L: every lost sign a minus, brackets as printed (default).
    #[default]
    Literal,
    /// Reading R (`docs/baselines.md`): `−k_d k_p ξ̇ − k_p ξ`.
    Product,
    /// Reading B (`docs/baselines.md`): `−k_d [k_p (ẋ − λ sinθ) − k_E θ̇ cosθ] − k_p ξ`.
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

#[cfg(test)]
mod tests {
    //! Values worked out by hand from the module's equations with the paper's gains
    //! (`k_d = 3.2, k_E = 1.4, k_p = 0.3, λ = 1.8, P_d = 3`, nominal model `M = 24,
    //! m = 8, L = 1.2, g = 9.8`), at a state with θ = 0 and one with θ = π/6
    //! (`sin = 1/2`, `cos = √3/2`), never by calling the law's own arithmetic.
    use super::*;
    use crate::control::hand_worked::{A, B, close};

    fn wu(reading: WuReading) -> Wu {
        Wu::new(WuParams {
            reading,
            ..WuParams::PAPER
        })
        .unwrap()
    }

    #[test]
    fn every_reading_gives_the_hand_worked_force() {
        let c = 3f64.sqrt() / 2.0;
        // At A with ∫ sinθ = 0.1 (θ = 0: F = M u):
        //   L: u = λθ̇ − k_d(k_p ẋ − k_E θ̇) − k_p(x − P_d − λ∫) = 0.36 + 0.416 + 0.654 = 1.43
        //   R: ξ = −2.18, ξ̇ = 0.22, u = −0.96·0.22 + 0.654 + 0.36 = 0.8028
        //   B: as L at θ = 0.
        // At B with ∫ sinθ = −0.05 (F = 26 u − 39.2 cosθ − 0.432):
        //   L: u = 1.056 − 1.344 c + 0.823 − 0.54 c = 1.879 − 1.884 c
        //   R: ξ = −1.11, ξ̇ = −1.1 + 0.42 c, u = 1.389 − 0.9432 c
        //   B: u = 1.056 − 1.344 c + 0.333 − 0.54 c = 1.389 − 1.884 c
        let at_b = |u: f64| 26.0 * u - 39.2 * c - 0.432;
        let cases = [
            (WuReading::Literal, 24.0 * 1.43, at_b(1.879 - 1.884 * c)),
            (WuReading::Product, 24.0 * 0.8028, at_b(1.389 - 0.9432 * c)),
            (WuReading::Split, 24.0 * 1.43, at_b(1.389 - 1.884 * c)),
        ];
        for (reading, f_a, f_b) in cases {
            let law = wu(reading);
            let (fa, xi_a) = law.law(&A, 0.1);
            let (fb, xi_b) = law.law(&B, -0.05);
            assert!(close(fa, f_a), "{reading:?} at A: {fa}, by hand {f_a}");
            assert!(close(fb, f_b), "{reading:?} at B: {fb}, by hand {f_b}");
            assert!(close(xi_a, -2.18) && close(xi_b, -1.11), "ξ {xi_a} {xi_b}");
        }
    }

    #[test]
    fn bad_gains_are_refused_by_name() {
        let name = |p: WuParams| match Wu::new(p) {
            Err(Error::Parameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let p = WuParams::PAPER;
        assert_eq!(name(WuParams { k_d: 0.0, ..p }), "k_d");
        assert_eq!(name(WuParams { k_e: -1.0, ..p }), "k_E");
        assert_eq!(name(WuParams { k_p: f64::NAN, ..p }), "k_p");
        assert_eq!(name(WuParams { lambda: 0.0, ..p }), "lambda");
        assert_eq!(
            name(WuParams {
                p_d: f64::INFINITY,
                ..p
            }),
            "P_d"
        );
        let mut q = p;
        q.model.cable_length = 0.0;
        assert_eq!(name(q), "L_nom");
    }

    #[test]
    fn samples_integrate_sin_theta_by_the_trapezoid() {
        // First sample at A (t = 0): ∫ = 0, u = 0.36 + 0.416 + 0.6 = 1.376, F = 33.024.
        // Second at B, 0.1 s later: ∫ = 0.1 (0 + 1/2) / 2 = 0.025,
        // u = 1.056 − 1.344 c + (0.1635 + 0.7) − 0.54 c = 1.9195 − 1.884 c.
        let c = 3f64.sqrt() / 2.0;
        let mut law = wu(WuReading::Literal);
        let first = law.sample(0.0, &A).unwrap();
        assert!(close(first.force, 33.024), "{first:?}");
        assert_eq!((first.x_ref, first.e, first.n_hat), (3.0, -2.0, 0.0));
        let second = law.sample(0.1, &B).unwrap();
        let by_hand = 26.0 * (1.9195 - 1.884 * c) - 39.2 * c - 0.432;
        assert!(
            close(second.force, by_hand),
            "{second:?}, by hand {by_hand}"
        );
        assert!(close(second.s, 2.5 - 3.0 - 1.8 * 0.025 - 0.7), "{second:?}");
    }
}
