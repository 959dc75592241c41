//! What a real rig puts between the crane and its controller: position sensors with
//! a resolution and noise, and a drive that lags, saturates and slews. Everything here
//! is off by default ([`SensorParams::IDEAL`], [`DriveParams::IDEAL`]), and then the
//! plant computes exactly what it did without it.
//!
//! Sensors, sampled at each communication point `t_k` (one draw per point, however often
//! a master reads the outputs):
//!
//! ```text
//! x_meas = q_x(x + σ_x n_x),   θ_meas = q_θ(θ + σ_θ n_θ),   q_r(y) = r · round(y / r)  (r > 0)
//! ```
//!
//! with `n_x, n_θ` independent standard normal numbers from a seeded generator
//! (SplitMix64, Box–Muller with `libm`), so the same seed gives the same noise on every
//! host; its state is part of the plant's saved state.
//!
//! Drive, between the commanded force `F` (held over the step) and the force applied to
//! the cart `F_a`, over each RK4 sub-step `dt`:
//!
//! ```text
//! F_s = clamp(F, ±F_max)                                  (saturation; F_max = 0: none)
//! F_a ← F_s + (F_a − F_s) e^(−dt/τ)                       (first-order lag; τ = 0: none)
//! |ΔF_a| ≤ Ḟ_max dt                                       (rate limit; Ḟ_max = 0: none)
//! ```
//!
//! The sub-step integrates with the mean of `F_a` over it (exact for the lag alone and
//! for an instant drive; the mean of its two ends, exact for a ramp, when a rate limit
//! acts); `F_applied` is the mean of those over the step: the force the drive actually
//! applied.

use crate::error::{Error, finite_input, non_negative};
use crate::persist::{Persist, take};

/// SplitMix64: small, fast, and the same sequence for the same seed everywhere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Noise {
    state: u64,
}

impl Noise {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `(0, 1]`: 53 random bits, never 0 (its logarithm is taken).
    fn unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal number (Box–Muller, the cosine branch).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.unit(), self.unit());
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(std::f64::consts::TAU * u2)
    }
}

impl Persist for Noise {
    /// Two words, the high and low 32 bits of the state (each exact in an `f64`).
    fn save(&self, out: &mut Vec<f64>) {
        out.extend([(self.state >> 32) as f64, (self.state & 0xffff_ffff) as f64]);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let [hi, lo] = take(words, "noise state")?;
        let half = |w: f64| {
            if w.fract() == 0.0 && (0.0..4_294_967_296.0).contains(&w) {
                Ok(w as u64)
            } else {
                Err(Error::Parameter {
                    name: "noise state",
                    value: w,
                    allowed: "integers in [0, 2^32)",
                })
            }
        };
        self.state = (half(hi)? << 32) | half(lo)?;
        Ok(())
    }
}

/// The position sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorParams {
    /// Encoder resolution of `x` [m] (0: exact).
    pub x_resolution: f64,
    /// Resolution of `θ` [rad] (0: exact).
    pub theta_resolution: f64,
    /// Standard deviation of the noise on `x` [m].
    pub x_noise: f64,
    /// Standard deviation of the noise on `θ` [rad].
    pub theta_noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl SensorParams {
    /// Exact sensors: `x_meas = x`, `θ_meas = θ`.
    pub const IDEAL: Self = Self {
        x_resolution: 0.0,
        theta_resolution: 0.0,
        x_noise: 0.0,
        theta_noise: 0.0,
        seed: 1,
    };

    /// Checks every field `≥ 0` and finite.
    pub fn validate(&self) -> Result<(), Error> {
        non_negative("x_resolution", self.x_resolution)?;
        non_negative("theta_resolution", self.theta_resolution)?;
        non_negative("x_noise", self.x_noise)?;
        non_negative("theta_noise", self.theta_noise)?;
        Ok(())
    }
}

/// The sensors with their noise generator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensors {
    params: SensorParams,
    noise: Noise,
    /// No noise and no quantisation: a reading is the true value (decided once, so
    /// that exact sensors cost nothing per step).
    exact: bool,
}

fn quantise(y: f64, resolution: f64) -> f64 {
    if resolution > 0.0 {
        resolution * libm::round(y / resolution)
    } else {
        y
    }
}

impl Sensors {
    /// Refuses a negative or non-finite resolution or noise.
    pub fn new(params: SensorParams) -> Result<Self, Error> {
        params.validate()?;
        let exact = [
            params.x_resolution,
            params.theta_resolution,
            params.x_noise,
            params.theta_noise,
        ] == [0.0; 4];
        Ok(Self {
            params,
            noise: Noise::new(params.seed),
            exact,
        })
    }

    /// `(x_meas, θ_meas)` of the true `x`, `θ`: one draw of each noise (none when its
    /// standard deviation is 0).
    #[inline]
    pub fn measure(&mut self, x: f64, theta: f64) -> (f64, f64) {
        if self.exact {
            return (x, theta);
        }
        self.measure_rig(x, theta)
    }

    /// [`Sensors::measure`] of sensors that are not exact.
    fn measure_rig(&mut self, x: f64, theta: f64) -> (f64, f64) {
        let p = self.params;
        let mut noisy = |y: f64, sigma: f64| {
            if sigma > 0.0 {
                y + sigma * self.noise.normal()
            } else {
                y
            }
        };
        let (x, theta) = (noisy(x, p.x_noise), noisy(theta, p.theta_noise));
        (
            quantise(x, p.x_resolution),
            quantise(theta, p.theta_resolution),
        )
    }
}

impl Persist for Sensors {
    fn save(&self, out: &mut Vec<f64>) {
        self.noise.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        self.noise.restore(words)
    }
}

/// The drive between the commanded and the applied force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveParams {
    /// Time constant of the first-order lag `τ` [s] (0: none).
    pub tau: f64,
    /// Saturation `F_max` [N] (0: none).
    pub force_max: f64,
    /// Rate limit `Ḟ_max` [N/s] (0: none).
    pub rate_max: f64,
}

impl DriveParams {
    /// No drive: the applied force is the commanded one.
    pub const IDEAL: Self = Self {
        tau: 0.0,
        force_max: 0.0,
        rate_max: 0.0,
    };

    /// Checks every field `≥ 0` and finite.
    pub fn validate(&self) -> Result<(), Error> {
        non_negative("tau_drive", self.tau)?;
        non_negative("F_drive_max", self.force_max)?;
        non_negative("dF_drive_max", self.rate_max)?;
        Ok(())
    }

    /// Whether the drive does nothing.
    pub fn is_ideal(&self) -> bool {
        *self == Self::IDEAL
    }
}

/// The drive and the force it applies now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    params: DriveParams,
    applied: f64,
}

impl Drive {
    /// Refuses a negative or non-finite parameter; starts at 0 N.
    pub fn new(params: DriveParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            applied: 0.0,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &DriveParams {
        &self.params
    }

    /// Advances the drive by `dt` [s] under the command `force` [N]; returns the mean
    /// applied force over the interval (module docs).
    pub fn advance(&mut self, force: f64, dt: f64) -> f64 {
        let DriveParams {
            tau,
            force_max,
            rate_max,
        } = self.params;
        let target = if force_max > 0.0 {
            force.clamp(-force_max, force_max)
        } else {
            force
        };
        let start = self.applied;
        let decay = if tau > 0.0 { libm::exp(-dt / tau) } else { 0.0 };
        let lagged = target + (start - target) * decay;
        if rate_max > 0.0 {
            let step = rate_max * dt;
            self.applied = lagged.clamp(start - step, start + step);
            return 0.5 * (start + self.applied);
        }
        self.applied = lagged;
        if tau > 0.0 {
            // ∫ of target + (start − target) e^(−s/τ) over [0, dt], divided by dt.
            target + (start - target) * tau / dt * (1.0 - decay)
        } else {
            target
        }
    }
}

impl Persist for Drive {
    fn save(&self, out: &mut Vec<f64>) {
        out.push(self.applied);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let [applied] = take(words, "drive force")?;
        self.applied = finite_input("drive force", applied)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noise_has_the_declared_mean_and_standard_deviation() {
        let mut n = Noise::new(42);
        let samples: Vec<f64> = (0..100_000).map(|_| n.normal()).collect();
        let mean = samples.iter().sum::<f64>() / samples.len() as f64;
        let var = samples.iter().map(|s| (s - mean) * (s - mean)).sum::<f64>()
            / (samples.len() - 1) as f64;
        // Standard errors over 10⁵ samples: 0.0032 for the mean, 0.0022 for σ.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!(
            (libm::sqrt(var) - 1.0).abs() < 0.01,
            "σ {}",
            libm::sqrt(var)
        );
        let beyond_two = samples.iter().filter(|s| s.abs() > 2.0).count();
        assert!(
            (4300..4800).contains(&beyond_two),
            "{beyond_two} beyond 2σ (4.55 % expected)"
        );
        // Sensors scale it: σ 0.2 mm about the true value.
        let mut s = Sensors::new(SensorParams {
            x_noise: 2e-4,
            ..SensorParams::IDEAL
        })
        .unwrap();
        let xs: Vec<f64> = (0..100_000).map(|_| s.measure(1.0, 0.0).0 - 1.0).collect();
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = libm::sqrt(xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / xs.len() as f64);
        assert!(
            m.abs() < 4e-6 && (sd - 2e-4).abs() < 3e-6,
            "mean {m}, σ {sd}"
        );
    }

    #[test]
    fn the_generator_is_splitmix64_and_unit_never_gives_0() {
        // SplitMix64's published first outputs from state 0 (Vigna's splitmix64.c, as in
        // Java's SplittableRandom): the same numbers on every host.
        let mut n = Noise::new(0);
        let first = [
            0xe220_a839_7b1d_cdaf_u64,
            0x6e78_9e6a_a1b9_65f4,
            0x06c4_5d18_8009_454f,
        ];
        assert_eq!([n.next_u64(), n.next_u64(), n.next_u64()], first);
        // unit: the top 53 bits, plus one, over 2^53.
        let mut n = Noise::new(0);
        let want = ((first[0] >> 11) + 1) as f64 / 9_007_199_254_740_992.0;
        assert_eq!(n.unit(), want);
        // The state's two halves restore exactly (high bits set in both).
        let mut words = Vec::new();
        Noise::new(0xffff_0000_ffff_0001).save(&mut words);
        let mut restored = Noise::new(0);
        restored.restore(&mut words.iter()).unwrap();
        assert_eq!(restored, Noise::new(0xffff_0000_ffff_0001));
    }

    #[test]
    fn a_noiseless_channel_draws_nothing() {
        // x without noise, θ with: θ's noise is the generator's sequence itself.
        let params = SensorParams {
            theta_noise: 1e-3,
            seed: 5,
            ..SensorParams::IDEAL
        };
        let mut sensors = Sensors::new(params).unwrap();
        let mut noise = Noise::new(5);
        for _ in 0..10 {
            let (x, theta) = sensors.measure(0.25, 0.0);
            assert_eq!(x, 0.25);
            assert_eq!(theta, 1e-3 * noise.normal());
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_noise_and_the_state_restores() {
        let (mut a, mut b, mut c) = (Noise::new(7), Noise::new(7), Noise::new(8));
        let first: Vec<f64> = (0..5).map(|_| a.normal()).collect();
        assert_eq!(first, (0..5).map(|_| b.normal()).collect::<Vec<_>>());
        assert_ne!(first, (0..5).map(|_| c.normal()).collect::<Vec<_>>());
        let mut words = Vec::new();
        a.save(&mut words);
        let mut restored = Noise::new(0);
        restored.restore(&mut words.iter()).unwrap();
        assert_eq!(restored, a);
        assert_eq!(restored.normal(), a.normal());
        for bad in [
            [1.5, 0.0],
            [0.0, -1.0],
            [4_294_967_296.0, 0.0],
            [f64::NAN, 0.0],
        ] {
            assert!(Noise::new(0).restore(&mut bad.iter()).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn sensors_quantise_and_ideal_sensors_are_exact() {
        let mut ideal = Sensors::new(SensorParams::IDEAL).unwrap();
        assert_eq!(
            ideal.measure(0.123_456_789, -0.987),
            (0.123_456_789, -0.987)
        );
        let mut q = Sensors::new(SensorParams {
            x_resolution: 1e-4,
            theta_resolution: 0.05_f64.to_radians(),
            ..SensorParams::IDEAL
        })
        .unwrap();
        let (x, theta) = q.measure(0.123_456_7, 0.3_f64.to_radians() + 1e-5);
        assert!((x - 0.1235).abs() < 1e-15, "{x}");
        assert!((theta - 0.3_f64.to_radians()).abs() < 1e-15, "{theta}");
        for bad in [
            SensorParams {
                x_resolution: -1e-4,
                ..SensorParams::IDEAL
            },
            SensorParams {
                theta_noise: f64::NAN,
                ..SensorParams::IDEAL
            },
        ] {
            assert!(Sensors::new(bad).is_err());
        }
    }

    #[test]
    fn the_drive_lags_saturates_and_slews() {
        // Lag: after one time constant 1 − 1/e of a step, its mean over that time 1/e.
        let mut d = Drive::new(DriveParams {
            tau: 0.005,
            ..DriveParams::IDEAL
        })
        .unwrap();
        let mean = d.advance(100.0, 0.005);
        let end = 100.0 * (1.0 - libm::exp(-1.0));
        assert!((d.applied - end).abs() < 1e-12, "{}", d.applied);
        assert!((mean - 100.0 * libm::exp(-1.0)).abs() < 1e-12, "{mean}");
        // Saturation, both signs.
        let mut s = Drive::new(DriveParams {
            force_max: 200.0,
            ..DriveParams::IDEAL
        })
        .unwrap();
        assert_eq!(s.advance(500.0, 1e-3), 200.0);
        assert_eq!(s.applied, 200.0);
        s.advance(-900.0, 1e-3);
        assert_eq!(s.applied, -200.0);
        // Rate limit: 1000 N/s for 10 ms is 10 N, down as up.
        let mut r = Drive::new(DriveParams {
            rate_max: 1000.0,
            ..DriveParams::IDEAL
        })
        .unwrap();
        assert_eq!(r.advance(50.0, 0.01), 5.0);
        assert_eq!(r.applied, 10.0);
        r.advance(-50.0, 0.01);
        assert_eq!(r.applied, 0.0);
        // Ideal: the command, at once.
        let mut i = Drive::new(DriveParams::IDEAL).unwrap();
        assert!(i.params().is_ideal());
        assert_eq!(i.advance(42.0, 1e-3), 42.0);
        assert_eq!(i.applied, 42.0);
        let mut words = Vec::new();
        r.save(&mut words);
        let mut back = Drive::new(DriveParams::IDEAL).unwrap();
        back.restore(&mut words.iter()).unwrap();
        assert_eq!(back.applied, r.applied);
        assert!(back.restore(&mut [f64::INFINITY].iter()).is_err());
        for (bad, name) in [
            (
                DriveParams {
                    tau: -1.0,
                    ..DriveParams::IDEAL
                },
                "tau_drive",
            ),
            (
                DriveParams {
                    force_max: -1.0,
                    ..DriveParams::IDEAL
                },
                "F_drive_max",
            ),
            (
                DriveParams {
                    rate_max: f64::NAN,
                    ..DriveParams::IDEAL
                },
                "dF_drive_max",
            ),
        ] {
            assert!(matches!(Drive::new(bad), Err(Error::Parameter { name: n, .. }) if n == name));
        }
    }
}
