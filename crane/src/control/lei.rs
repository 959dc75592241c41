//! Baseline of Lei et al. [29]: a disturbance-observer-based nonlinear controller,
//! reconstructed as a partial feedback linearisation with a super-twisting term,
//! with the *nominal* model (reasoning in `docs/baselines.md`).
//!
//! With `q1 = x − P_d`, `q2 = θ`, `p1 = ẋ`, `p2 = θ̇`, an outer law `u = −(P + D)` and
//!
//! ```text
//! reading G (default): P = k_p α1 q1 − α2 L sin q2,      D = k_d α1 p1 − α2 L p2 cos q2,
//!                      s = P / k_p + D / k_d
//! reading R (`docs/baselines.md`): P = k_p (α1 q1 − α2 L sin q2),    D = k_d (α1 p1 − α2 L p2 cos q2),
//!                      s = P + D
//! F = (M + m sin²q2) u − m sin q2 (g cos q2 + L p2²) − k1 |s|^½ sgn(s) − k2 ∫₀ᵗ sgn(s) dτ
//! ```
//!
//! The paper never defines `s`; both choices are assumptions. Neither reading
//! reproduces the paper's Lei numbers; G, with the gains on the cart terms only, comes
//! closest over the four cases (`docs/reproduction.md`, section F; `docs/baselines.md`).
//! `∫ sgn(s)` is integrated by the trapezoidal rule over the samples.

use super::sampling::{Clock, ControlOutput, Controller, Integral, Measurement, finite_force, sgn};
use crate::error::{Error, finite_parameter, non_negative, positive};
use crate::persist::Persist;
use crate::plant::CraneParams;

/// Which reading of the printed law (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LeiReading {
    /// Reading G: `k_p`, `k_d` multiply the cart terms only (default).
    #[default]
    GainsOnCart,
    /// Reading R (`docs/baselines.md`): `k_p`, `k_d` multiply `χ`, `χ̇`.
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

#[cfg(test)]
mod tests {
    //! Values worked out by hand from the module's equations with the paper's gains
    //! (`k1 = 1.35, k2 = 1.3, k_p = 1.4, k_d = 2.65, α1 = 1, α2 = 3.2, P_d = 3`,
    //! nominal model `M = 24, m = 8, L = 1.2, g = 9.8`), never by calling the law's own
    //! arithmetic: a first sample at A (θ = 0), a second 0.1 s later at B (θ = π/6).
    use super::*;
    use crate::control::hand_worked::{A, B, close};

    /// `(F, s)` of the two samples of `reading`: A at t = 0, B at t = 0.1 s.
    fn run(reading: LeiReading) -> [(f64, f64); 2] {
        run_with(reading, LeiParams::PAPER.alpha1)
    }

    fn run_with(reading: LeiReading, alpha1: f64) -> [(f64, f64); 2] {
        let mut law = Lei::new(LeiParams {
            reading,
            alpha1,
            ..LeiParams::PAPER
        })
        .unwrap();
        let a = law.sample(0.0, &A).unwrap();
        let b = law.sample(0.1, &B).unwrap();
        assert_eq!((b.x_ref, b.e), (3.0, -0.5));
        [(a.force, a.s), (b.force, b.s)]
    }

    /// `F = (M + m sin²θ) u − m sinθ (g cosθ + L θ̇²) − k1 |s|^½ sgn(s) − k2 ∫ sgn(s)`
    /// with `u = −(P + D)`, at A (`∫ = 0`) and at B (`∫ = 0.1 (sgn s_A + sgn s_B) / 2`).
    fn by_hand(p_a: f64, d_a: f64, s_a: f64, p_b: f64, d_b: f64, s_b: f64) -> [(f64, f64); 2] {
        let c = 3f64.sqrt() / 2.0;
        let f_a = 24.0 * -(p_a + d_a) - 1.35 * s_a.abs().sqrt() * s_a.signum();
        let integral = 0.1 * (s_a.signum() + s_b.signum()) / 2.0;
        let f_b = 26.0 * -(p_b + d_b)
            - 39.2 * c
            - 0.432
            - 1.35 * s_b.abs().sqrt() * s_b.signum()
            - 1.3 * integral;
        [(f_a, s_a), (f_b, s_b)]
    }

    #[test]
    fn reading_g_gives_the_hand_worked_force() {
        let c = 3f64.sqrt() / 2.0;
        // A: swing 0, swing rate α2 L θ̇ = 0.768; P = 1.4 (−2) = −2.8, D = 1.325 − 0.768.
        // B: swing 1.92, swing rate −1.152 c; P = −0.7 − 1.92, D = −0.53 + 1.152 c.
        let (p_a, d_a) = (-2.8, 1.325 - 0.768);
        let (p_b, d_b) = (-0.7 - 1.92, -0.53 + 1.152 * c);
        let expected = by_hand(
            p_a,
            d_a,
            p_a / 1.4 + d_a / 2.65,
            p_b,
            d_b,
            p_b / 1.4 + d_b / 2.65,
        );
        for (got, want) in run(LeiReading::GainsOnCart).into_iter().zip(expected) {
            assert!(
                close(got.0, want.0) && close(got.1, want.1),
                "{got:?}, by hand {want:?}"
            );
        }
    }

    #[test]
    fn reading_r_gives_the_hand_worked_force() {
        let c = 3f64.sqrt() / 2.0;
        // A: P = 1.4 (−2 − 0) = −2.8, D = 2.65 (0.5 − 0.768); B: P = 1.4 (−0.5 − 1.92),
        // D = 2.65 (−0.2 + 1.152 c); s = P + D.
        let (p_a, d_a) = (-2.8, 2.65 * (0.5 - 0.768));
        let (p_b, d_b) = (1.4 * (-0.5 - 1.92), 2.65 * (-0.2 + 1.152 * c));
        let expected = by_hand(p_a, d_a, p_a + d_a, p_b, d_b, p_b + d_b);
        for (got, want) in run(LeiReading::GainsOnChi).into_iter().zip(expected) {
            assert!(
                close(got.0, want.0) && close(got.1, want.1),
                "{got:?}, by hand {want:?}"
            );
        }
    }

    /// At rest on the target `s = 0` exactly: the super-twisting term `k1 |s|^½ sgn(s)`
    /// is 0 (not 0/0), and so is the force.
    #[test]
    fn at_rest_on_the_target_the_force_is_zero() {
        for reading in [LeiReading::GainsOnCart, LeiReading::GainsOnChi] {
            let mut law = Lei::new(LeiParams {
                reading,
                ..LeiParams::PAPER
            })
            .unwrap();
            let y = Measurement {
                x: 3.0,
                ..Measurement::default()
            };
            let out = law.sample(0.0, &y).unwrap();
            assert_eq!((out.force, out.s), (0.0, 0.0), "{reading:?}");
        }
    }

    #[test]
    fn bad_gains_are_refused_by_name() {
        let name = |p: LeiParams| match Lei::new(p) {
            Err(Error::Parameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let p = LeiParams::PAPER;
        assert_eq!(name(LeiParams { k1: -1.0, ..p }), "k1");
        assert_eq!(name(LeiParams { k_p: 0.0, ..p }), "k_p");
        assert_eq!(
            name(LeiParams {
                alpha2: f64::NAN,
                ..p
            }),
            "alpha2"
        );
    }

    #[test]
    fn alpha1_weighs_the_cart_terms_in_both_readings() {
        // At A with α1 = 2: x − P_d = −2, ẋ = 0.5, swing 0, swing rate 0.768.
        let (p_g, d_g) = (1.4 * 2.0 * -2.0, 2.65 * 2.0 * 0.5 - 0.768);
        let (p_r, d_r) = (1.4 * (2.0 * -2.0), 2.65 * (2.0 * 0.5 - 0.768));
        for (reading, p, d, s) in [
            (LeiReading::GainsOnCart, p_g, d_g, p_g / 1.4 + d_g / 2.65),
            (LeiReading::GainsOnChi, p_r, d_r, p_r + d_r),
        ] {
            let got = run_with(reading, 2.0)[0];
            let want = by_hand(p, d, s, 0.0, 0.0, 0.0)[0];
            assert!(
                close(got.0, want.0) && close(got.1, want.1),
                "{reading:?}: {got:?}, by hand {want:?}"
            );
        }
    }
}
