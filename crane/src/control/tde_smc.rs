//! The proposed controller: time-delay estimation + sliding mode (paper §2.2, §3).
//!
//! With a constant `Λ > 0` and `M_act = M + m sin²θ`, the cart dynamics read
//!
//! ```text
//! Λ ẍ + N = F                                                        (7)
//! Ñ(t_k) = F(t_k − h) − Λ ẍ(t_k − h)                                  (8)
//! e = x − x_r,   s = ė + k_x e                                       (10–11)
//! F = Ñ + Λ ( ẍ_r − k_x ė − η sgn(s) − k s )                          (18)
//! ```
//!
//! Sampled at `t_k` with the actual interval `h_k = t_k − t_{k−1}`:
//! `ẍ(t_k − h)` is the mean acceleration over that interval,
//! `(ẋ_k − ẋ_{k−1}) / h_k`, and `F(t_k − h)` is the force paired with it. The
//! default [`ForceSource::Applied`] takes the force the plant reports it applied over
//! that same interval (`F_applied`), which is right under Gauss–Seidel and Jacobi
//! coupling alike; [`ForceSource::OwnOutput`] takes the controller's previous output,
//! which is the same force only when the coupling has no delay — with one step of
//! delay (Jacobi) the pair no longer matches and the loop diverges (the
//! tests show it; `docs/reproduction.md`, section I). At the first sample there is no past: `Ñ = 0` (start at rest).
//!
//! Behind a drive that lags (`F_a` follows the command with a time constant `τ`), the
//! applied force in (8) closes a loop of unit gain: `F_k = F_applied,k + Λ (u_k − ẍ_k)`
//! makes the force the integral of `Λ/τ (u − ẍ)`, and through the cart
//! (`ẍ ≈ F_a / M_act`) its only restoring term: a pole at `−Λ / (M_act τ)`. The paper's
//! `Λ = 35` and no drive put it at the sampling rate; the deployable `Λ = 5` with
//! `M_act ≈ 25 kg` and `τ = 20 ms` put it at 10 rad/s, among the sliding loop's `k`,
//! `k_x` and a short rope's swing, and the loop diverges (`docs/deployment.md`, "A drive
//! that lags"). [`ForceSource::None`] drops the force from (8): `F = Λ(u − ẍ)` has no
//! such loop (it is what an unwired `F_applied = 0` computes).
//!
//! The reference is eq. (23) ([`crate::trajectory`]), with `∫θ` integrated by the
//! trapezoidal rule over the samples.
//!
//! For a rig (all off by default, then the law is exactly the paper's):
//!
//! ```text
//! sw(s) = sgn(s)  |  sat(s/φ) = clamp(s/φ, −1, 1)  |  tanh(s/φ)      in place of sgn(s) in (18)
//! Ñ_f,k = Ñ_f,k−1 + h_k/(τ_N + h_k) (Ñ_k − Ñ_f,k−1)                 in place of Ñ (τ_N > 0)
//! ```
//!
//! The boundary layer `φ` ends the force's sign alternation at rest (the switching term
//! fed back through the estimate); the first-order filter on `Ñ`, the standard remedy
//! of time-delay control, keeps measurement noise out of the estimate.
//!
//! Lemma 1 (printed `1 Λ M a c t < 1`) reads `|1 − Λ/M_act| < 1`, i.e.
//! `0 < Λ < 2 M_act`: the sampled estimation error obeys
//! `ε_(k+1) ≈ (1 − Λ/M_act) ε_k`. (The paper's Lemma 1 reads as the inverse, `Λ > M_act/2`; the scan in
//! `docs/reproduction.md`, section H, measures the boundary just below `2M`.) The
//! controller does not know `M_act`, so it cannot refuse a `Λ` that violates it; the
//! tests show that such a `Λ` makes the loop diverge.

use super::sampling::{Clock, ControlOutput, Controller, Integral, Measurement, finite_force, sgn};
use crate::error::{Error, finite_input, non_negative, positive};
use crate::persist::{Persist, take};
use crate::trajectory::{Trajectory, TrajectoryParams};

/// Which force the time-delay estimate (8) pairs with the measured acceleration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ForceSource {
    /// `F_applied`, the force the plant integrated over the last interval (default).
    #[default]
    Applied,
    /// The controller's own previous output (right only without coupling delay).
    OwnOutput,
    /// No force: `Ñ = −Λ ẍ`, the acceleration feedback alone (module docs: for a drive
    /// whose lag slows the estimate's force loop into the swing's band).
    None,
}

/// The switching function of (18).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Switching {
    /// `sgn(s)`, the paper's (default).
    #[default]
    Sign,
    /// `sat(s/φ)`.
    Saturation,
    /// `tanh(s/φ)`.
    Tanh,
}

impl Switching {
    /// `sw(s)` with boundary layer `phi` (unused by [`Switching::Sign`]).
    pub fn of(self, s: f64, phi: f64) -> f64 {
        match self {
            Switching::Sign => sgn(s),
            Switching::Saturation => (s / phi).clamp(-1.0, 1.0),
            Switching::Tanh => libm::tanh(s / phi),
        }
    }
}

/// Gains of eq. (18) and the trajectory of eq. (23).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TdeSmcParams {
    /// `Λ` [kg].
    pub lambda: f64,
    /// Sliding-surface gain `k_x` [1/s].
    pub k_x: f64,
    /// Switching gain `η` [m/s²].
    pub eta: f64,
    /// Reaching-law gain `k` [1/s].
    pub k: f64,
    /// The reference trajectory.
    pub trajectory: TrajectoryParams,
    /// The force paired with the measured acceleration in (8).
    pub force_source: ForceSource,
    /// The switching function.
    pub switching: Switching,
    /// Boundary-layer width `φ` of sat and tanh [m/s].
    pub phi: f64,
    /// Time constant `τ_N` of the filter on the estimate [s] (0: none).
    pub tau_n: f64,
}

impl TdeSmcParams {
    /// The paper's gains (§6): `Λ = 35, k_x = 10, η = 2, k = 40`, trajectory as printed.
    pub const PAPER: Self = Self {
        lambda: 35.0,
        k_x: 10.0,
        eta: 2.0,
        k: 40.0,
        trajectory: TrajectoryParams::PAPER,
        force_source: ForceSource::Applied,
        switching: Switching::Sign,
        phi: 0.05,
        tau_n: 0.0,
    };

    /// Checks `Λ, k_x, k, φ > 0`, `η, τ_N ≥ 0` and the trajectory.
    pub fn validate(&self) -> Result<(), Error> {
        positive("Lambda", self.lambda)?;
        positive("k_x", self.k_x)?;
        non_negative("eta", self.eta)?;
        positive("k", self.k)?;
        positive("phi", self.phi)?;
        non_negative("tau_N", self.tau_n)?;
        self.trajectory.validate()
    }
}

/// What the estimator remembers of the previous sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Memory {
    clock: Clock,
    v: f64,
    force: f64,
    theta_integral: Integral,
    /// The filtered estimate `Ñ_f` (with `τ_N > 0`).
    n_filtered: f64,
}

/// The TDE-SMC controller.
#[derive(Clone, Debug, PartialEq)]
pub struct TdeSmc {
    params: TdeSmcParams,
    trajectory: Trajectory,
    memory: Memory,
}

impl TdeSmc {
    /// Refuses invalid gains.
    pub fn new(params: TdeSmcParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            trajectory: Trajectory::new(params.trajectory)?,
            memory: Memory::default(),
        })
    }

    /// The gains.
    pub fn params(&self) -> &TdeSmcParams {
        &self.params
    }

    /// Records that the force actually sent after the last sample was `force` (an
    /// actuator limit changed it): the own-output estimate pairs with that.
    pub(crate) fn hold(&mut self, force: f64) {
        self.memory.force = force;
    }
}

impl Controller for TdeSmc {
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error> {
        y.validate()?;
        let TdeSmcParams {
            lambda,
            k_x,
            eta,
            k,
            force_source,
            switching,
            phi,
            tau_n,
            ..
        } = self.params;
        let mem = &self.memory;
        let dt = mem.clock.elapsed(t)?;
        // Eq. (8): the lumped term one interval ago.
        let n_hat = dt.map_or(0.0, |dt| {
            let x_dd = (y.v - mem.v) / dt;
            let force = match force_source {
                ForceSource::Applied => y.f_applied,
                ForceSource::OwnOutput => mem.force,
                ForceSource::None => 0.0,
            };
            force - lambda * x_dd
        });
        let n_hat = match dt {
            Some(dt) if tau_n > 0.0 => {
                mem.n_filtered + dt / (tau_n + dt) * (n_hat - mem.n_filtered)
            }
            _ => n_hat,
        };
        let sample = self.trajectory.at(t);
        let theta_integral = mem
            .theta_integral
            .peek_washed_out(dt, y.theta, sample.washout);
        let r = sample.reference(theta_integral, y.theta, y.omega);
        // Eqs. (10), (11), (18).
        let e = y.x - r.x;
        let e_dot = y.v - r.v;
        let s = e_dot + k_x * e;
        let sw = switching.of(s, phi);
        let force = finite_force(n_hat + lambda * (r.a - k_x * e_dot - eta * sw - k * s))?;

        let mem = &mut self.memory;
        mem.clock.tick(t);
        mem.v = y.v;
        mem.force = force;
        mem.theta_integral.commit(theta_integral, y.theta);
        mem.n_filtered = n_hat;
        Ok(ControlOutput {
            force,
            x_ref: r.x,
            e,
            s,
            n_hat,
        })
    }
}

impl Persist for TdeSmc {
    fn save(&self, out: &mut Vec<f64>) {
        let m = &self.memory;
        m.clock.save(out);
        out.extend([m.v, m.force, m.n_filtered]);
        m.theta_integral.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let mut m = self.memory;
        m.clock.restore(words)?;
        let [v, force, n_filtered] = take(words, "TDE memory")?;
        m.v = finite_input("v", v)?;
        m.force = finite_input("F", force)?;
        m.n_filtered = finite_input("N_hat", n_filtered)?;
        m.theta_integral.restore(words)?;
        self.memory = m;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_gains_are_refused_by_name() {
        let name = |p: TdeSmcParams| match TdeSmc::new(p) {
            Err(Error::Parameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let p = TdeSmcParams::PAPER;
        assert_eq!(name(TdeSmcParams { lambda: 0.0, ..p }), "Lambda");
        assert_eq!(name(TdeSmcParams { k_x: -1.0, ..p }), "k_x");
        assert_eq!(name(TdeSmcParams { eta: -0.5, ..p }), "eta");
        assert_eq!(name(TdeSmcParams { k: f64::NAN, ..p }), "k");
        assert_eq!(name(TdeSmcParams { phi: 0.0, ..p }), "phi");
        assert_eq!(name(TdeSmcParams { tau_n: -1e-3, ..p }), "tau_N");
        let mut q = p;
        q.trajectory.k_v = 0.0;
        assert_eq!(name(q), "k_v");
    }

    #[test]
    fn non_finite_measurement_is_an_error_and_changes_nothing() {
        let mut c = TdeSmc::new(TdeSmcParams::PAPER).unwrap();
        c.sample(0.0, &Measurement::default()).unwrap();
        let before = c.clone();
        for bad in [
            Measurement {
                x: f64::NAN,
                ..Default::default()
            },
            Measurement {
                omega: f64::INFINITY,
                ..Default::default()
            },
            Measurement {
                f_applied: f64::NAN,
                ..Default::default()
            },
        ] {
            assert!(matches!(c.sample(1e-3, &bad), Err(Error::NonFinite { .. })));
        }
        assert!(matches!(
            c.sample(0.0, &Measurement::default()),
            Err(Error::Parameter { name: "t", .. })
        ));
        assert_eq!(c, before);
    }

    #[test]
    fn a_force_limit_clamps_and_the_own_output_memory_keeps_the_sent_force() {
        use crate::control::{Law, Limited};
        let p = TdeSmcParams {
            force_source: ForceSource::OwnOutput,
            ..TdeSmcParams::PAPER
        };
        let mut c = Limited::new(Law::TdeSmc(TdeSmc::new(p).unwrap()), Some(100.0)).unwrap();
        // ϵ = 0.1 asks for several kN at t = 0.
        assert_eq!(c.sample(0.0, &Measurement::default()).unwrap().force, 100.0);
        let n_hat = c.sample(1e-3, &Measurement::default()).unwrap().n_hat;
        assert_eq!(n_hat, 100.0, "Ñ = F_sent − Λ·0");
        assert!(Limited::new(c.law.clone(), Some(0.0)).is_err());
        assert!(Limited::new(c.law.clone(), Some(f64::NAN)).is_err());
    }

    #[test]
    fn the_law_is_eq_18_worked_out_at_a_state() {
        // No anti-sway term, so the reference is the trajectory's smooth part (tested in
        // its own module); eq. (18) by hand on top of it, with each switching function
        // (φ = 10 m/s puts s inside the boundary layer, where sat and tanh are not ±1).
        let phi = 10.0;
        type ByHand = fn(f64) -> f64;
        let by_hand: [(Switching, ByHand); 3] = [
            (Switching::Sign, f64::signum),
            (Switching::Saturation, |s| s / 10.0),
            (Switching::Tanh, |s| libm::tanh(s / 10.0)),
        ];
        for (switching, sw) in by_hand {
            let p = TdeSmcParams {
                switching,
                phi,
                trajectory: TrajectoryParams {
                    k_theta: 0.0,
                    epsilon: 4.0,
                    ..TrajectoryParams::PAPER
                },
                ..TdeSmcParams::PAPER
            };
            let mut c = TdeSmc::new(p).unwrap();
            c.sample(0.0, &Measurement::default()).unwrap();
            let y = Measurement {
                x: 0.1,
                v: 0.4,
                theta: 0.05,
                omega: -0.1,
                f_applied: 60.0,
            };
            let out = c.sample(0.01, &y).unwrap();
            let r = Trajectory::new(p.trajectory).unwrap().smooth(0.01);
            // Ñ = 60 − 35 (0.4 − 0)/0.01 = −1340; e = 0.1 − x_r, ė = 0.4 − ẋ_r,
            // s = ė + 10 e; F = Ñ + 35 (ẍ_r − 10 ė − 2 sw(s) − 40 s).
            let (e, e_dot) = (0.1 - r.x, 0.4 - r.v);
            let s = e_dot + 10.0 * e;
            assert!(s.abs() < phi, "s = {s} must be inside the layer");
            let f = -1340.0 + 35.0 * (r.a - 10.0 * e_dot - 2.0 * sw(s) - 40.0 * s);
            assert!((out.n_hat + 1340.0).abs() < 1e-9, "{out:?}");
            assert!(
                (out.e - e).abs() < 1e-15 && (out.s - s).abs() < 1e-12,
                "{out:?}"
            );
            assert!(
                (out.force - f).abs() < 1e-9 * f.abs(),
                "{switching:?}: {out:?}, by hand {f}"
            );
            assert_eq!(out.x_ref, r.x);
        }
    }

    #[test]
    fn a_force_limit_clamps_both_ways_for_every_law() {
        use crate::control::{Law, Lei, LeiParams, Limited, Wu, WuParams};
        let y = |x: f64| Measurement {
            x,
            ..Measurement::default()
        };
        let laws = [
            Law::TdeSmc(TdeSmc::new(TdeSmcParams::PAPER).unwrap()),
            Law::Wu(Wu::new(WuParams::PAPER).unwrap()),
            Law::Lei(Lei::new(LeiParams::PAPER).unwrap()),
        ];
        for law in laws {
            // Far behind the target the laws push forward; far beyond it, back.
            for (x, limit) in [(-30.0, 2.0), (40.0, -2.0)] {
                let mut c = Limited::new(law.clone(), Some(2.0)).unwrap();
                assert_eq!(c.sample(0.0, &y(x)).unwrap().force, limit, "{law:?} at {x}");
                let mut free = Limited::new(law.clone(), None).unwrap();
                let f = free.sample(0.0, &y(x)).unwrap().force;
                assert!(f.abs() > 2.0 && f.signum() == limit.signum(), "{f}");
            }
        }
    }

    #[test]
    fn sat_and_tanh_tend_to_sgn_as_the_boundary_layer_shrinks() {
        for s in [0.3, -0.02, 1e-4, -2.0] {
            let err = |sw: Switching, phi: f64| (sw.of(s, phi) - sgn(s)).abs();
            for sw in [Switching::Saturation, Switching::Tanh] {
                let errors: Vec<f64> = [1.0, 0.1, 1e-2, 1e-3, 1e-8]
                    .map(|phi| err(sw, phi))
                    .to_vec();
                assert!(
                    errors.windows(2).all(|w| w[1] <= w[0]),
                    "{sw:?} {s}: {errors:?}"
                );
                assert!(errors[4] < 1e-12, "{sw:?} {s}: {errors:?}");
            }
        }
        // Inside the layer sat is linear and tanh smooth; sgn(0) = 0 for all three.
        assert_eq!(Switching::Saturation.of(0.01, 0.04), 0.25);
        assert!((Switching::Tanh.of(0.01, 0.04) - libm::tanh(0.25)).abs() < 1e-16);
        for sw in [Switching::Sign, Switching::Saturation, Switching::Tanh] {
            assert_eq!(sw.of(0.0, 0.05), 0.0);
        }
    }

    /// The forces of 400 samples of the closed loop on the nominal crane.
    fn forces(params: TdeSmcParams) -> Vec<f64> {
        use crate::plant::{Plant, PlantConfig};
        let mut plant = Plant::new(PlantConfig::default()).unwrap();
        let mut c = TdeSmc::new(params).unwrap();
        (0..400)
            .map(|k| {
                let f = c
                    .sample(k as f64 * 1e-3, &(plant.outputs()).into())
                    .unwrap()
                    .force;
                plant.step(f, 1e-3).unwrap();
                f
            })
            .collect()
    }

    #[test]
    fn the_filtered_estimate_tends_to_the_unfiltered_as_its_time_constant_shrinks() {
        let p = TdeSmcParams {
            trajectory: TrajectoryParams {
                epsilon: 4.0,
                ..TrajectoryParams::PAPER
            },
            ..TdeSmcParams::PAPER
        };
        let raw = forces(p);
        let gap = |tau_n| {
            let f = forces(TdeSmcParams { tau_n, ..p });
            f.iter()
                .zip(&raw)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        };
        let gaps = [1e-2, 1e-3, 1e-4, 1e-6].map(gap);
        assert!(gaps.windows(2).all(|w| w[1] < w[0]), "{gaps:?}");
        assert!(gaps[3] < 1e-2 * gaps[0], "{gaps:?}");
        assert_eq!(forces(TdeSmcParams { tau_n: 0.0, ..p }), raw);
    }

    /// With `τ_N = 0` (the paper's law) eq. (8) keeps one interval of memory and no filter
    /// state: after an estimate of 1e17 N the next one is the next sample's own
    /// `F_applied − Λ ẍ`, exactly. (A filter step at τ_N = 0, `n + dt/dt · (n̂ − n)`, would
    /// give 1e17 + (1 − 1e17) = 0.)
    #[test]
    fn without_its_filter_the_estimate_keeps_one_interval_only() {
        let mut law = TdeSmc::new(TdeSmcParams::PAPER).unwrap();
        let y = |f_applied| Measurement {
            f_applied,
            ..Measurement::default()
        };
        law.sample(0.0, &y(0.0)).unwrap();
        assert_eq!(law.sample(1e-3, &y(1e17)).unwrap().n_hat, 1e17);
        assert_eq!(law.sample(2e-3, &y(1.0)).unwrap().n_hat, 1.0);
    }

    #[test]
    fn estimate_pairs_the_acceleration_with_the_chosen_force() {
        let p = TdeSmcParams::PAPER;
        let mut applied = TdeSmc::new(p).unwrap();
        let mut own = TdeSmc::new(TdeSmcParams {
            force_source: ForceSource::OwnOutput,
            ..p
        })
        .unwrap();
        let y0 = Measurement::default();
        let f0 = applied.sample(0.0, &y0).unwrap().force;
        own.sample(0.0, &y0).unwrap();
        // 1 ms later the cart moves at 2 mm/s: ẍ = 2 m/s²; the plant applied 100 N.
        let y1 = Measurement {
            v: 2e-3,
            f_applied: 100.0,
            ..y0
        };
        let n_applied = applied.sample(1e-3, &y1).unwrap().n_hat;
        let n_own = own.sample(1e-3, &y1).unwrap().n_hat;
        assert!(
            (n_applied - (100.0 - 35.0 * 2.0)).abs() < 1e-9,
            "{n_applied}"
        );
        assert!((n_own - (f0 - 35.0 * 2.0)).abs() < 1e-9, "{n_own}");
    }
}
