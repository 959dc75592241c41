//! Reference trajectory with the anti-sway term (paper §5, eq. 23).
//!
//! ```text
//! a = 2 k_a t / k_v − ϵ,   b = 2 P_d k_a / k_v²
//! x_r  = P_d/2 + (k_v² / (4 k_a)) · ln( cosh(a) / cosh(a − b) ) + k_θ ∫₀ᵗ θ dτ     (23)
//! ẋ_r  = (k_v/2) · (tanh(a) − tanh(a − b)) + k_θ θ
//! ẍ_r  = k_a · (sech²(a) − sech²(a − b)) + k_θ θ̇
//! ```
//!
//! Optionally (off by default) the anti-sway integral is washed out with a time
//! constant `T_w` once the transfer is over, so that `x_r` ends at `P_d` (the pure
//! integral keeps what it gathered: under friction the cart then stops short of the
//! target). During the transfer `I = ∫θ` exactly as printed, so the swing and the
//! settling are the paper's; "over" means past the profile's midpoint (`a > b`) with the
//! smooth speed below 1 % of `k_v` ([`Trajectory::washout_at`]):
//!
//! ```text
//! İ = θ − I/T_w,   x_r = x_s + k_θ I,   ẋ_r = ẋ_s + k_θ (θ − I/T_w),
//! ẍ_r = ẍ_s + k_θ (θ̇ − (θ − I/T_w)/T_w)                 (T_w = 0, or during the transfer: I = ∫θ)
//! ```
//!
//! `ln cosh z = |z| + ln(1 + e^(−2|z|)) − ln 2` (with `|a| − |a − b| = ±b` taken
//! exactly), and `tanh`, `sech²` from the same `e^(−2|z|)`, keep every term finite for
//! any `t ≥ 0` (t = 1e6 s included). As `t → ∞`,
//! `x_r → P_d` (plus the anti-sway term). The smooth part moves at most at `k_v` m/s
//! with at most about `k_a` m/s².

use crate::error::{Error, finite_parameter, non_negative, positive};

/// Parameters of eq. (23).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryParams {
    /// Target position `P_d` [m].
    pub p_d: f64,
    /// Velocity coefficient `k_v` [m/s].
    pub k_v: f64,
    /// Acceleration coefficient `k_a` [m/s²].
    pub k_a: f64,
    /// Initial-state shift `ϵ` [-].
    pub epsilon: f64,
    /// Gain of the swing-angle integral `k_θ` [m/(rad·s)].
    pub k_theta: f64,
    /// Wash-out time constant of that integral `T_w` [s] (0: the pure integral).
    pub theta_washout: f64,
}

impl TrajectoryParams {
    /// `ϵ` as printed in the paper (§6).
    pub const EPSILON_PRINTED: f64 = 0.1;
    /// `ϵ` that reproduces the paper's settling times (the ϵ scan in
    /// `docs/reproduction.md` measures it).
    pub const EPSILON_REPRODUCED: f64 = 4.0;

    /// The paper's trajectory (§6) with `ϵ` as printed: `P_d = 3, k_v = 1.2, k_a = 0.8,
    /// ϵ = 0.1, k_θ = 3.5`.
    pub const PAPER: Self = Self {
        p_d: 3.0,
        k_v: 1.2,
        k_a: 0.8,
        epsilon: Self::EPSILON_PRINTED,
        k_theta: 3.5,
        theta_washout: 0.0,
    };

    /// Checks `P_d` finite, `k_v, k_a, ϵ > 0` (`ϵ ≤ 0` starts the transfer at or past its
    /// midpoint), `k_θ, T_w ≥ 0`.
    pub fn validate(&self) -> Result<(), Error> {
        finite_parameter("P_d", self.p_d)?;
        positive("k_v", self.k_v)?;
        positive("k_a", self.k_a)?;
        positive("epsilon", self.epsilon)?;
        non_negative("k_theta", self.k_theta)?;
        non_negative("theta_washout", self.theta_washout)?;
        Ok(())
    }
}

/// Position, velocity and acceleration of the reference at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    /// `x_r` [m].
    pub x: f64,
    /// `ẋ_r` [m/s].
    pub v: f64,
    /// `ẍ_r` [m/s²].
    pub a: f64,
}

/// The trajectory of eq. (23).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    params: TrajectoryParams,
    /// The terms of eq. (23) that do not depend on `t`, formed once with the same
    /// operations in the same order (so every sample has the same bits as when each
    /// was formed in it): `2 k_a`, `b`, `k_v² / (4 k_a)`, `P_d / 2`, `k_v / 2`. Two
    /// divisions fewer per sample.
    two_k_a: f64,
    b: f64,
    x_scale: f64,
    half_p_d: f64,
    half_k_v: f64,
}

/// `ln cosh z`, `tanh z` and `sech² z` from one exponential, `q = e^(−2|z|) ∈ (0, 1]`:
/// `ln cosh z = |z| − ln 2 + ln(1 + q)` (returned without `|z| − ln 2`, which the caller
/// takes exactly), `tanh z = ±(1 − q)/(1 + q)`, `sech² z = 4q / (1 + q)²`. Nothing
/// overflows for any `z`.
#[derive(Clone, Copy)]
struct Hyperbolic {
    ln_cosh_tail: f64,
    tanh: f64,
    sech2: f64,
}

impl Hyperbolic {
    fn of(z: f64) -> Self {
        let q = libm::exp(-2.0 * z.abs());
        let inv = 1.0 / (1.0 + q);
        Self {
            ln_cosh_tail: libm::log1p(q),
            tanh: (1.0 - q) * inv * z.signum(),
            sech2: 4.0 * q * inv * inv,
        }
    }
}

impl Trajectory {
    /// Refuses invalid parameters.
    pub fn new(params: TrajectoryParams) -> Result<Self, Error> {
        params.validate()?;
        let TrajectoryParams { p_d, k_v, k_a, .. } = params;
        Ok(Self {
            params,
            two_k_a: 2.0 * k_a,
            b: 2.0 * p_d * k_a / (k_v * k_v),
            x_scale: k_v * k_v / (4.0 * k_a),
            half_p_d: 0.5 * p_d,
            half_k_v: 0.5 * k_v,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &TrajectoryParams {
        &self.params
    }

    /// The smooth part of eq. (23), without the anti-sway term (`k_θ = 0`).
    #[inline]
    pub fn smooth(&self, t: f64) -> Reference {
        let TrajectoryParams {
            k_v, k_a, epsilon, ..
        } = self.params;
        let b = self.b;
        let a = self.two_k_a * t / k_v - epsilon;
        let c = a - b;
        let (ha, hc) = (Hyperbolic::of(a), Hyperbolic::of(c));
        // |a| − |a − b| is ±b exactly when a and a − b have the same sign: no cancellation.
        let lead = if a.signum() == c.signum() {
            a.signum() * b
        } else {
            a.abs() - c.abs()
        };
        let ln_cosh_ratio = lead + ha.ln_cosh_tail - hc.ln_cosh_tail;
        Reference {
            x: self.half_p_d + self.x_scale * ln_cosh_ratio,
            v: self.half_k_v * (ha.tanh - hc.tanh),
            a: k_a * (ha.sech2 - hc.sech2),
        }
    }

    /// The wash-out time constant in force at `t`: `T_w` once the transfer is over
    /// (module docs), else 0 (the pure integral).
    pub fn washout_at(&self, t: f64) -> f64 {
        self.at(t).washout
    }

    /// The smooth part at `t` and the wash-out in force then, from one evaluation of
    /// the smooth part (the controller's step needs both).
    #[inline]
    pub fn at(&self, t: f64) -> Sample {
        let p = &self.params;
        let smooth = self.smooth(t);
        // Past the midpoint (a > b) and at rest; not even asked without a wash-out.
        let over =
            || self.two_k_a * t / p.k_v - p.epsilon > self.b && smooth.v.abs() <= 0.01 * p.k_v;
        Sample {
            smooth,
            k_theta: p.k_theta,
            washout: if p.theta_washout != 0.0 && over() {
                p.theta_washout
            } else {
                0.0
            },
        }
    }

    /// Eq. (23) in full: the smooth part plus `k_θ (∫θ, θ, θ̇)`, or with a wash-out in
    /// force `k_θ (I, İ, Ï)` (module docs); `theta_integral` is `∫θ` or `I`.
    pub fn reference(&self, t: f64, theta_integral: f64, theta: f64, omega: f64) -> Reference {
        self.at(t).reference(theta_integral, theta, omega)
    }
}

/// The trajectory at one time: its smooth part and the wash-out in force then
/// ([`Trajectory::at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The smooth part (`k_θ = 0`).
    pub smooth: Reference,
    /// The anti-sway gain `k_θ`.
    pub k_theta: f64,
    /// The wash-out time constant in force, `T_w` or 0 ([`Trajectory::washout_at`]).
    pub washout: f64,
}

impl Sample {
    /// Eq. (23) in full ([`Trajectory::reference`]).
    #[inline]
    pub fn reference(&self, theta_integral: f64, theta: f64, omega: f64) -> Reference {
        let (s, k, t_w) = (self.smooth, self.k_theta, self.washout);
        let (rate, accel) = if t_w > 0.0 {
            let rate = theta - theta_integral / t_w;
            (rate, omega - rate / t_w)
        } else {
            (theta, omega)
        };
        Reference {
            x: s.x + k * theta_integral,
            v: s.v + k * rate,
            a: s.a + k * accel,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(epsilon: f64) -> Trajectory {
        Trajectory::new(TrajectoryParams {
            epsilon,
            ..TrajectoryParams::PAPER
        })
        .unwrap()
    }

    #[test]
    fn converges_to_the_target_and_stays_finite() {
        for epsilon in [0.1, 4.0] {
            let tr = paper(epsilon);
            for t in [30.0, 1e3, 1e6, 1e12] {
                let r = tr.smooth(t);
                assert!((r.x - 3.0).abs() < 1e-9, "x_r({t}) = {}", r.x);
                assert!(r.v.abs() < 1e-9 && r.a.abs() < 1e-9, "{r:?}");
            }
        }
    }

    #[test]
    fn starts_where_the_discrepancy_says() {
        // docs/reproduction.md, section A: ϵ = 0.1 puts x_r(0) ≈ 0.27 m; ϵ = 4 starts at rest at 0.
        assert!((paper(0.1).smooth(0.0).x - 0.2695).abs() < 1e-3);
        assert!(paper(4.0).smooth(0.0).x.abs() < 1e-3);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let tr = paper(0.1);
        let dt = 1e-5;
        for k in 0..200 {
            let t = 0.05 * k as f64;
            let (lo, mid, hi) = (tr.smooth(t - dt), tr.smooth(t), tr.smooth(t + dt));
            let v_fd = (hi.x - lo.x) / (2.0 * dt);
            let a_fd = (hi.v - lo.v) / (2.0 * dt);
            assert!((v_fd - mid.v).abs() < 1e-7, "t = {t}: {v_fd} vs {}", mid.v);
            assert!((a_fd - mid.a).abs() < 1e-7, "t = {t}: {a_fd} vs {}", mid.a);
        }
    }

    #[test]
    fn bounded_by_k_v_and_about_k_a() {
        let tr = paper(4.0);
        let (mut v_max, mut a_max): (f64, f64) = (0.0, 0.0);
        for k in 0..20_000 {
            let r = tr.smooth(k as f64 * 1e-3);
            v_max = v_max.max(r.v.abs());
            a_max = a_max.max(r.a.abs());
        }
        assert!(v_max <= 1.2 && v_max > 1.1, "{v_max}");
        assert!(a_max <= 0.81 && a_max > 0.7, "{a_max}");
    }

    #[test]
    fn anti_sway_term_adds_k_theta() {
        let tr = paper(0.1);
        let (s, r) = (tr.smooth(1.0), tr.reference(1.0, 0.5, 0.1, -0.2));
        assert!((r.x - s.x - 3.5 * 0.5).abs() < 1e-15);
        assert!((r.v - s.v - 3.5 * 0.1).abs() < 1e-15);
        assert!((r.a - s.a + 3.5 * 0.2).abs() < 1e-15);
    }

    #[test]
    fn the_wash_out_starts_once_the_transfer_is_over() {
        let tr = Trajectory::new(TrajectoryParams {
            epsilon: 4.0,
            theta_washout: 2.0,
            ..TrajectoryParams::PAPER
        })
        .unwrap();
        // Off at the start, at full speed and while braking; on from near rest, for good.
        let mut first = None;
        for k in 0..20_000 {
            let t = k as f64 * 1e-3;
            match (tr.washout_at(t), first) {
                (0.0, None) => {}
                (0.0, Some(on)) => panic!("off again at {t} after {on}"),
                (t_w, _) => {
                    assert_eq!(t_w, 2.0);
                    first.get_or_insert(t);
                }
            }
        }
        let on = first.expect("the wash-out never starts");
        // At t = 0 the reference is at rest too, but before the midpoint: still off.
        assert!(tr.smooth(0.0).v.abs() <= 0.012 && tr.washout_at(0.0) == 0.0);
        assert!(
            tr.smooth(on).v.abs() <= 0.012 && (3.0 - tr.smooth(on).x) < 0.05,
            "{on}"
        );
        assert_eq!(
            paper(4.0).washout_at(on),
            0.0,
            "T_w = 0 is the pure integral"
        );
        // With the wash-out in force, the reference's rate is θ − I/T_w and its
        // acceleration θ̇ − (θ − I/T_w)/T_w (T_w = 2 s, k_θ = 3.5, I = 0.5, θ = 0.1,
        // θ̇ = −0.2: 3.5·(−0.2 + 0.15/2) = −0.4375 m/s²).
        let r = tr.reference(on, 0.5, 0.1, -0.2);
        assert!((r.v - tr.smooth(on).v - 3.5 * (0.1 - 0.5 / 2.0)).abs() < 1e-15);
        assert!((r.a - tr.smooth(on).a - -0.4375).abs() < 1e-15, "{r:?}");
        assert!((r.x - tr.smooth(on).x - 3.5 * 0.5).abs() < 1e-15, "{r:?}");
    }

    /// The module's definition of "over", written out here: past the midpoint,
    /// `a = 2 k_a t / k_v − ϵ > b = 2 P_d k_a / k_v²`, and the smooth speed at most 1 % of
    /// `k_v`. The wash-out starts at the first sample where both hold, on trajectories
    /// whose rest comes at different times after their midpoints.
    #[test]
    fn the_wash_out_starts_at_the_first_rest_past_the_midpoint() {
        for (p_d, k_v, epsilon) in [
            (3.0, 1.2, 4.0),
            (6.0, 1.2, 4.0),
            (3.0, 0.5, 4.0),
            (2.0, 2.0, 8.0),
        ] {
            let p = TrajectoryParams {
                p_d,
                k_v,
                epsilon,
                theta_washout: 2.0,
                ..TrajectoryParams::PAPER
            };
            let tr = Trajectory::new(p).unwrap();
            let k_a = p.k_a;
            let times = (0..40_000).map(|k| k as f64 * 1e-3);
            let expected = times.clone().find(|&t| {
                2.0 * k_a * t / k_v - epsilon > 2.0 * p_d * k_a / (k_v * k_v)
                    && tr.smooth(t).v.abs() <= 0.01 * k_v
            });
            let first = times.clone().find(|&t| tr.washout_at(t) > 0.0);
            assert!(expected.is_some(), "{p:?}");
            assert_eq!(first, expected, "{p:?}");
        }
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let bad = |p: TrajectoryParams| match Trajectory::new(p) {
            Err(Error::Parameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let p = TrajectoryParams::PAPER;
        assert_eq!(bad(TrajectoryParams { k_v: 0.0, ..p }), "k_v");
        assert_eq!(bad(TrajectoryParams { k_a: -1.0, ..p }), "k_a");
        assert_eq!(bad(TrajectoryParams { p_d: f64::NAN, ..p }), "P_d");
        assert_eq!(
            bad(TrajectoryParams {
                epsilon: f64::INFINITY,
                ..p
            }),
            "epsilon"
        );
        // ϵ ≤ 0 starts the transfer at or past its midpoint (ϵ = −5: 41.9 kN at t = 0).
        assert_eq!(bad(TrajectoryParams { epsilon: 0.0, ..p }), "epsilon");
        assert_eq!(bad(TrajectoryParams { epsilon: -5.0, ..p }), "epsilon");
        assert!(Trajectory::new(TrajectoryParams { epsilon: 1e-6, ..p }).is_ok());
        assert_eq!(bad(TrajectoryParams { k_theta: -0.1, ..p }), "k_theta");
        assert_eq!(
            bad(TrajectoryParams {
                theta_washout: -1.0,
                ..p
            }),
            "theta_washout"
        );
    }
}
