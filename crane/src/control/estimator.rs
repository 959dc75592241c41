//! Position-only sensing: estimates of `ẋ` and `θ̇` (and smoothed `x`, `θ`) from the
//! sampled, quantised, noisy positions alone, for a rig without velocity sensors. The
//! controller then ignores its `v` and `omega` inputs; the TDE takes the cart's
//! acceleration from successive velocity estimates, as it does from measured ones.
//!
//! **Kalman** (per axis, a constant-acceleration model driven by white jerk of spectral
//! density `q`; the measurement `z = p + n`, `Var n = r`):
//!
//! ```text
//! state s = (p, ṗ, p̈),  Φ(h) = [[1, h, h²/2], [0, 1, h], [0, 0, 1]]
//! Q(h) = q [[h⁵/20, h⁴/8, h³/6], [h⁴/8, h³/3, h²/2], [h³/6, h²/2, h]]
//! predict  s⁻ = Φ s,  P⁻ = Φ P Φᵀ + Q
//! update   K = P⁻ Hᵀ / (H P⁻ Hᵀ + r),  s = s⁻ + K (z − H s⁻),  P = (I − K H) P⁻,  H = (1, 0, 0)
//! ```
//!
//! started at the first sample at rest (`s = (z, 0, 0)`, `P = diag(r, 0, 0)`).
//!
//! **Levant's robust exact differentiator** (second order, for `|p⃛| ≤ L`), by explicit
//! Euler over each sample interval:
//!
//! ```text
//! ż₀ = v₀ = −3 L^(1/3) |z₀ − z|^(2/3) sgn(z₀ − z) + z₁
//! ż₁ = v₁ = −1.5 L^(1/2) |z₁ − v₀|^(1/2) sgn(z₁ − v₀) + z₂
//! ż₂ = −1.1 L sgn(z₂ − v₁)
//! ```
//!
//! Both are deterministic, allocate nothing, and are part of the controller's saved
//! state. Which one and why: `docs/deployment.md` measures both on the rig.

use super::sampling::{Clock, Measurement, sgn};
use crate::error::{Error, finite_input, positive};
use crate::persist::{Persist, take};
use std::array::from_fn;

/// How the controller gets `ẋ` and `θ̇`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EstimatorChoice {
    /// From its `v`, `omega` inputs (a rig with velocity sensors; the paper's setting).
    #[default]
    Measured,
    /// Kalman filter on the positions (module docs).
    Kalman,
    /// Levant's robust exact differentiator on the positions (module docs).
    Levant,
}

/// Tuning of the estimators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorParams {
    /// Which estimator.
    pub choice: EstimatorChoice,
    /// Kalman: jerk spectral density of the cart `q_x` [m²/s⁵].
    pub q_x: f64,
    /// Kalman: angular jerk spectral density `q_θ` [rad²/s⁵].
    pub q_theta: f64,
    /// Kalman: standard deviation of the position measurement `√r_x` [m].
    pub sigma_x: f64,
    /// Kalman: standard deviation of the angle measurement `√r_θ` [rad].
    pub sigma_theta: f64,
    /// Levant: bound of the cart's third derivative `L_x` [m/s³].
    pub l_x: f64,
    /// Levant: bound of the angle's third derivative `L_θ` [rad/s³].
    pub l_theta: f64,
}

impl EstimatorParams {
    /// Velocities measured (no estimator), with tunings for a rig with 0.1 mm / 0.05°
    /// sensors and 0.2 mm / 0.1° noise ready for when one is chosen.
    pub const MEASURED: Self = Self {
        choice: EstimatorChoice::Measured,
        q_x: 20.0,
        q_theta: 50.0,
        sigma_x: 2e-4,
        sigma_theta: 1.75e-3,
        l_x: 20.0,
        l_theta: 100.0,
    };

    /// Checks the tunings `> 0`.
    pub fn validate(&self) -> Result<(), Error> {
        positive("kf_q_x", self.q_x)?;
        positive("kf_q_theta", self.q_theta)?;
        positive("kf_sigma_x", self.sigma_x)?;
        positive("kf_sigma_theta", self.sigma_theta)?;
        positive("levant_L_x", self.l_x)?;
        positive("levant_L_theta", self.l_theta)?;
        Ok(())
    }
}

/// One axis of a Kalman filter: state and covariance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct KalmanAxis {
    s: [f64; 3],
    p: [[f64; 3]; 3],
}

impl KalmanAxis {
    fn start(z: f64, r: f64) -> Self {
        Self {
            s: [z, 0.0, 0.0],
            p: [[r, 0.0, 0.0], [0.0; 3], [0.0; 3]],
        }
    }

    fn update(&mut self, z: f64, h: f64, q: f64, r: f64) {
        let phi = [[1.0, h, 0.5 * h * h], [0.0, 1.0, h], [0.0, 0.0, 1.0]];
        let (h2, h3) = (h * h, h * h * h);
        let qm = [
            [h3 * h2 / 20.0, h2 * h2 / 8.0, h3 / 6.0],
            [h2 * h2 / 8.0, h3 / 3.0, h2 / 2.0],
            [h3 / 6.0, h2 / 2.0, h],
        ];
        let s = self.s;
        let pred: [f64; 3] = from_fn(|i| (0..3).map(|k| phi[i][k] * s[k]).sum());
        // P⁻ = Φ P Φᵀ + Q.
        let fp: [[f64; 3]; 3] =
            from_fn(|i| from_fn(|j| (0..3).map(|k| phi[i][k] * self.p[k][j]).sum()));
        let pm: [[f64; 3]; 3] = from_fn(|i| {
            from_fn(|j| (0..3).map(|k| fp[i][k] * phi[j][k]).sum::<f64>() + q * qm[i][j])
        });
        let innovation = z - pred[0];
        let sigma = pm[0][0] + r;
        let gain: [f64; 3] = from_fn(|i| pm[i][0] / sigma);
        self.s = from_fn(|i| pred[i] + gain[i] * innovation);
        self.p = from_fn(|i| from_fn(|j| pm[i][j] - gain[i] * pm[0][j]));
    }
}

/// One axis of Levant's differentiator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct LevantAxis {
    z: [f64; 3],
}

impl LevantAxis {
    fn start(z: f64) -> Self {
        Self { z: [z, 0.0, 0.0] }
    }

    fn update(&mut self, f: f64, h: f64, l: f64) {
        let [z0, z1, z2] = self.z;
        let e0 = z0 - f;
        let v0 = -3.0 * libm::cbrt(l) * libm::pow(e0.abs(), 2.0 / 3.0) * sgn(e0) + z1;
        let e1 = z1 - v0;
        let v1 = -1.5 * libm::sqrt(l) * libm::sqrt(e1.abs()) * sgn(e1) + z2;
        let v2 = -1.1 * l * sgn(z2 - v1);
        self.z = [z0 + h * v0, z1 + h * v1, z2 + h * v2];
    }
}

/// The two axes of the chosen estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Axes {
    Measured,
    Kalman([KalmanAxis; 2]),
    Levant([LevantAxis; 2]),
}

/// An estimator of the controller's measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimator {
    params: EstimatorParams,
    clock: Clock,
    axes: Axes,
}

impl Estimator {
    /// Refuses a tuning that is not finite and `> 0`.
    pub fn new(params: EstimatorParams) -> Result<Self, Error> {
        params.validate()?;
        let axes = match params.choice {
            EstimatorChoice::Measured => Axes::Measured,
            EstimatorChoice::Kalman => Axes::Kalman([KalmanAxis::default(); 2]),
            EstimatorChoice::Levant => Axes::Levant([LevantAxis::default(); 2]),
        };
        Ok(Self {
            params,
            clock: Clock::default(),
            axes,
        })
    }

    /// Whether the velocities are measured ([`EstimatorChoice::Measured`]): the
    /// estimate is then the measurement itself.
    #[inline]
    pub fn is_measured(&self) -> bool {
        matches!(self.axes, Axes::Measured)
    }

    /// The measurement the law sees at `t`: `y` itself with measured velocities, else
    /// the estimated `x, ẋ, θ, θ̇` (the `v`, `omega` of `y` ignored). On error nothing
    /// changes.
    pub fn estimate(&mut self, t: f64, y: &Measurement) -> Result<Measurement, Error> {
        if let Axes::Measured = self.axes {
            return Ok(*y);
        }
        finite_input("x", y.x)?;
        finite_input("theta", y.theta)?;
        let dt = self.clock.elapsed(t)?;
        let p = self.params;
        let (r_x, r_theta) = (p.sigma_x * p.sigma_x, p.sigma_theta * p.sigma_theta);
        let (x, v, theta, omega) = match (&mut self.axes, dt) {
            (Axes::Kalman([a, b]), None) => {
                (*a, *b) = (
                    KalmanAxis::start(y.x, r_x),
                    KalmanAxis::start(y.theta, r_theta),
                );
                (y.x, 0.0, y.theta, 0.0)
            }
            (Axes::Kalman([a, b]), Some(h)) => {
                a.update(y.x, h, p.q_x, r_x);
                b.update(y.theta, h, p.q_theta, r_theta);
                (a.s[0], a.s[1], b.s[0], b.s[1])
            }
            (Axes::Levant([a, b]), None) => {
                (*a, *b) = (LevantAxis::start(y.x), LevantAxis::start(y.theta));
                (y.x, 0.0, y.theta, 0.0)
            }
            (Axes::Levant([a, b]), Some(h)) => {
                a.update(y.x, h, p.l_x);
                b.update(y.theta, h, p.l_theta);
                (a.z[0], a.z[1], b.z[0], b.z[1])
            }
            (Axes::Measured, _) => unreachable!("returned above"),
        };
        self.clock.tick(t);
        Ok(Measurement {
            x,
            v,
            theta,
            omega,
            f_applied: y.f_applied,
        })
    }
}

impl Persist for Estimator {
    fn save(&self, out: &mut Vec<f64>) {
        self.clock.save(out);
        match &self.axes {
            Axes::Measured => {}
            Axes::Kalman(axes) => {
                for a in axes {
                    out.extend(a.s);
                    out.extend(a.p.iter().flatten());
                }
            }
            Axes::Levant(axes) => {
                for a in axes {
                    out.extend(a.z);
                }
            }
        }
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let mut clock = self.clock;
        clock.restore(words)?;
        let mut axes = self.axes;
        let finite = |w: &[f64]| match w.iter().find(|x| !x.is_finite()) {
            Some(&bad) => Err(Error::NonFinite {
                name: "estimator state",
                value: bad,
            }),
            None => Ok(()),
        };
        match &mut axes {
            Axes::Measured => {}
            Axes::Kalman(a) => {
                for axis in a {
                    let w: [f64; 12] = take(words, "Kalman state")?;
                    finite(&w)?;
                    axis.s = [w[0], w[1], w[2]];
                    for (i, row) in axis.p.iter_mut().enumerate() {
                        row.copy_from_slice(&w[3 + 3 * i..6 + 3 * i]);
                    }
                }
            }
            Axes::Levant(a) => {
                for axis in a {
                    let w: [f64; 3] = take(words, "Levant state")?;
                    finite(&w)?;
                    axis.z = w;
                }
            }
        }
        (self.clock, self.axes) = (clock, axes);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn estimator(choice: EstimatorChoice) -> Estimator {
        Estimator::new(EstimatorParams {
            choice,
            ..EstimatorParams::MEASURED
        })
        .unwrap()
    }

    /// Largest velocity error over the last second of 4 s of a noise-free smooth
    /// motion `x = 0.3 sin(1.5 t)`, `θ = 0.05 sin(2.5 t)` sampled every `h`.
    fn settled_error(choice: EstimatorChoice, h: f64) -> (f64, f64) {
        let mut e = estimator(choice);
        let (mut ex, mut eo) = (0.0_f64, 0.0_f64);
        let n = (4.0 / h) as usize;
        for k in 0..=n {
            let t = k as f64 * h;
            let y = Measurement {
                x: 0.3 * libm::sin(1.5 * t),
                theta: 0.05 * libm::sin(2.5 * t),
                ..Measurement::default()
            };
            let out = e.estimate(t, &y).unwrap();
            if t >= 3.0 {
                ex = ex.max((out.v - 0.45 * libm::cos(1.5 * t)).abs());
                eo = eo.max((out.omega - 0.125 * libm::cos(2.5 * t)).abs());
            }
        }
        (ex, eo)
    }

    #[test]
    fn on_noise_free_data_the_estimates_converge() {
        for choice in [EstimatorChoice::Kalman, EstimatorChoice::Levant] {
            let (coarse, fine) = (settled_error(choice, 2e-3), settled_error(choice, 5e-4));
            // Errors of 1e-3 of the velocity amplitude or less, and smaller with h.
            assert!(coarse.0 < 5e-3 && coarse.1 < 5e-3, "{choice:?}: {coarse:?}");
            assert!(
                fine.0 < coarse.0 && fine.1 < coarse.1,
                "{choice:?}: {fine:?} {coarse:?}"
            );
        }
    }

    /// The filter is the module's equations: the same samples through those equations
    /// written with nalgebra's matrices, from the documented start `s = (z, 0, 0)`,
    /// `P = diag(r, 0, 0)`. A step `h ≠ 1` (so `h²/2` is not `h/2`) and three updates,
    /// so that `Φ`'s and `Q`'s every entry reaches the state.
    #[test]
    fn the_kalman_axis_is_the_documented_filter() {
        use nalgebra::{Matrix3, RowVector3, Vector3};
        let (h, q, r): (f64, f64, f64) = (0.5, 2.0, 0.25);
        let zs = [0.1, 0.4, 0.35, 0.9];
        let phi = Matrix3::new(1.0, h, h * h / 2.0, 0.0, 1.0, h, 0.0, 0.0, 1.0);
        let (h2, h3, h4, h5) = (h.powi(2), h.powi(3), h.powi(4), h.powi(5));
        #[rustfmt::skip]
        let qm = q * Matrix3::new(
            h5 / 20.0, h4 / 8.0, h3 / 6.0,
            h4 / 8.0, h3 / 3.0, h2 / 2.0,
            h3 / 6.0, h2 / 2.0, h,
        );
        let hm = RowVector3::new(1.0, 0.0, 0.0);
        let (mut s, mut pm) = (
            Vector3::new(zs[0], 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(r, 0.0, 0.0)),
        );
        let mut axis = KalmanAxis::start(zs[0], r);
        for &z in &zs[1..] {
            let (s_pred, p_pred) = (phi * s, phi * pm * phi.transpose() + qm);
            let k = p_pred * hm.transpose() / ((hm * p_pred * hm.transpose())[0] + r);
            s = s_pred + k * (z - (hm * s_pred)[0]);
            pm = (Matrix3::identity() - k * hm) * p_pred;
            axis.update(z, h, q, r);
            for i in 0..3 {
                assert!((axis.s[i] - s[i]).abs() < 1e-12, "s: {:?} {s}", axis.s);
                for j in 0..3 {
                    assert!(
                        (axis.p[i][j] - pm[(i, j)]).abs() < 1e-12,
                        "P: {:?} {pm}",
                        axis.p
                    );
                }
            }
        }
    }

    /// Levant's differentiator starts at its first sample at rest, `z = (f₀, 0, 0)`: a
    /// resting input then leaves it there exactly (every error is 0, so is every
    /// correction), where a start at 0 would move it.
    #[test]
    fn levant_starts_at_rest_on_its_first_sample() {
        let mut axis = LevantAxis::start(0.7);
        for _ in 0..5 {
            axis.update(0.7, 1e-3, 20.0);
        }
        assert_eq!(axis.z, [0.7, 0.0, 0.0]);
    }

    #[test]
    fn measured_velocities_pass_through_and_estimators_ignore_them() {
        let y = Measurement {
            x: 0.2,
            v: 9.0,
            theta: 0.1,
            omega: -9.0,
            f_applied: 3.0,
        };
        assert_eq!(
            estimator(EstimatorChoice::Measured)
                .estimate(0.0, &y)
                .unwrap(),
            y
        );
        for choice in [EstimatorChoice::Kalman, EstimatorChoice::Levant] {
            let mut e = estimator(choice);
            let first = e.estimate(0.0, &y).unwrap();
            assert_eq!(
                (first.x, first.v, first.theta, first.omega),
                (0.2, 0.0, 0.1, 0.0)
            );
            assert_eq!(first.f_applied, 3.0);
            let before = e;
            assert!(e.estimate(1e-3, &Measurement { x: f64::NAN, ..y }).is_err());
            assert!(e.estimate(0.0, &y).is_err(), "time must move forward");
            assert_eq!(e, before);
            // The state round-trips and continues alike.
            e.estimate(1e-3, &Measurement { x: 0.21, ..y }).unwrap();
            let mut words = Vec::new();
            e.save(&mut words);
            let mut back = estimator(choice);
            back.restore(&mut words.iter()).unwrap();
            let next = Measurement { x: 0.215, ..y };
            assert_eq!(back.estimate(2e-3, &next), e.estimate(2e-3, &next));
            let mut bad = words.clone();
            *bad.last_mut().unwrap() = f64::NAN;
            assert!(estimator(choice).restore(&mut bad.iter()).is_err());
        }
    }

    #[test]
    fn bad_tunings_are_refused_by_name() {
        let name = |p: EstimatorParams| match Estimator::new(p) {
            Err(Error::Parameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let p = EstimatorParams::MEASURED;
        assert_eq!(name(EstimatorParams { q_x: 0.0, ..p }), "kf_q_x");
        assert_eq!(
            name(EstimatorParams {
                sigma_theta: -1.0,
                ..p
            }),
            "kf_sigma_theta"
        );
        assert_eq!(name(EstimatorParams { l_x: f64::NAN, ..p }), "levant_L_x");
    }
}
