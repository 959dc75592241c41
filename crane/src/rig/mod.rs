//! What a real rig puts between the crane and its controller: position sensors with
//! a resolution and noise, and a drive that lags, saturates and slews. Everything here
//! is off by default ([`SensorParams::IDEAL`], [`DriveParams::IDEAL`]), and then the
//! plant computes exactly what it did without it.
//!
//! Sensors, sampled at each communication point `t_k` (one draw per point, however often
//! a master reads the outputs): the positions (encoder, inclinometer) and the velocities
//! (tachometer, gyro),
//!
//! ```text
//! y_meas = q_y(y + σ_y n_y)   for y ∈ {x, θ, ẋ, θ̇},   q_r(y) = r · round(y / r)  (r > 0)
//! ```
//!
//! with `n_y` independent standard normal numbers from seeded generators (SplitMix64,
//! Box–Muller with `libm`), drawn only for a channel whose σ > 0: one generator for the
//! positions (x, then θ) and one for the velocities (ẋ, then θ̇), started from the seed
//! and from the seed plus [`Sensors::VELOCITY_STREAM`], so that adding a tachometer
//! leaves the position noise as it was. The same seed gives the same noise on every
//! host; the generators' states are part of the plant's saved state.
//!
//! Drive, between the commanded force `F` (held over the step) and the force applied to
//! the cart `F_a`, over each RK4 sub-step `dt`:
//!
//! ```text
//! F_d(t) = F(t − T_d)                                     (dead time; F = 0 before t = 0)
//! F_s = clamp(F_d, ±F_max)                                (saturation; F_max = 0: none)
//! F_a ← F_s + (F_a − F_s) e^(−dt/τ)                       (first-order lag; τ = 0: none)
//! |ΔF_a| ≤ Ḟ_max dt                                       (rate limit; Ḟ_max = 0: none)
//! ```
//!
//! The sub-step integrates with the mean of `F_a` over it (exact for the lag alone and
//! for an instant drive; the mean of its two ends, exact for a ramp, when a rate limit
//! acts); `F_applied` is the mean of those over the step: the force the drive actually
//! applied. The dead time is exact: the delayed command is piecewise constant, and a
//! sub-step that a switch of it crosses advances the drive piece by piece
//! ([`DeadTime`]; the commands in flight are part of the plant's saved state).

pub mod presets;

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
    /// Tachometer resolution of `ẋ` [m/s] (0: exact).
    pub v_resolution: f64,
    /// Standard deviation of the noise on `ẋ` [m/s].
    pub v_noise: f64,
    /// Gyro resolution of `θ̇` [rad/s] (0: exact).
    pub omega_resolution: f64,
    /// Standard deviation of the noise on `θ̇` [rad/s].
    pub omega_noise: f64,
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
        v_resolution: 0.0,
        v_noise: 0.0,
        omega_resolution: 0.0,
        omega_noise: 0.0,
        seed: 1,
    };

    /// Checks every field `≥ 0` and finite.
    pub fn validate(&self) -> Result<(), Error> {
        for (name, value) in self.channels() {
            non_negative(name, value)?;
        }
        Ok(())
    }

    /// Every resolution and noise, under its FMU name (all 0: exact sensors).
    pub fn channels(&self) -> [(&'static str, f64); 8] {
        [
            ("x_resolution", self.x_resolution),
            ("theta_resolution", self.theta_resolution),
            ("x_noise", self.x_noise),
            ("theta_noise", self.theta_noise),
            ("v_resolution", self.v_resolution),
            ("v_noise", self.v_noise),
            ("omega_resolution", self.omega_resolution),
            ("omega_noise", self.omega_noise),
        ]
    }
}

/// One reading of the sensors: `x_meas, θ_meas, ẋ_meas, θ̇_meas`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reading {
    /// `x_meas` [m].
    pub x: f64,
    /// `θ_meas` [rad].
    pub theta: f64,
    /// `v_meas` [m/s].
    pub v: f64,
    /// `omega_meas` [rad/s].
    pub omega: f64,
}

/// The sensors with their noise generator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensors {
    params: SensorParams,
    noise: Noise,
    velocity_noise: Noise,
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
    /// How far the velocity generator's seed is from the position generator's (an odd
    /// constant of SplitMix64's kind: the two streams never meet in 2^64 draws).
    pub const VELOCITY_STREAM: u64 = 0x5851_f42d_4c95_7f2d;

    /// Refuses a negative or non-finite resolution or noise.
    pub fn new(params: SensorParams) -> Result<Self, Error> {
        params.validate()?;
        let exact = params.channels().iter().all(|&(_, value)| value == 0.0);
        Ok(Self {
            params,
            noise: Noise::new(params.seed),
            velocity_noise: Noise::new(params.seed.wrapping_add(Self::VELOCITY_STREAM)),
            exact,
        })
    }

    /// The reading of the true `x`, `θ`, `ẋ`, `θ̇`: one draw of each noise (none when its
    /// standard deviation is 0).
    #[inline]
    pub fn measure(&mut self, x: f64, theta: f64, v: f64, omega: f64) -> Reading {
        let truth = Reading { x, theta, v, omega };
        if self.exact {
            return truth;
        }
        self.measure_rig(truth)
    }

    /// [`Sensors::measure`] of sensors that are not exact.
    fn measure_rig(&mut self, y: Reading) -> Reading {
        let p = self.params;
        let read = |noise: &mut Noise, y: f64, sigma: f64, resolution: f64| {
            let noisy = if sigma > 0.0 {
                y + sigma * noise.normal()
            } else {
                y
            };
            quantise(noisy, resolution)
        };
        let (positions, velocities) = (&mut self.noise, &mut self.velocity_noise);
        Reading {
            x: read(positions, y.x, p.x_noise, p.x_resolution),
            theta: read(positions, y.theta, p.theta_noise, p.theta_resolution),
            v: read(velocities, y.v, p.v_noise, p.v_resolution),
            omega: read(velocities, y.omega, p.omega_noise, p.omega_resolution),
        }
    }
}

impl Persist for Sensors {
    fn save(&self, out: &mut Vec<f64>) {
        self.noise.save(out);
        self.velocity_noise.save(out);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let (mut noise, mut velocity_noise) = (self.noise, self.velocity_noise);
        noise.restore(words)?;
        velocity_noise.restore(words)?;
        (self.noise, self.velocity_noise) = (noise, velocity_noise);
        Ok(())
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
    /// Dead time `T_d` between the command and the drive [s] (0: none).
    pub dead_time: f64,
}

impl DriveParams {
    /// No drive: the applied force is the commanded one.
    pub const IDEAL: Self = Self {
        tau: 0.0,
        force_max: 0.0,
        rate_max: 0.0,
        dead_time: 0.0,
    };

    /// The longest dead time [s].
    pub const MAX_DEAD_TIME: f64 = 1.0;
    /// [`DriveParams::MAX_DEAD_TIME`]'s range as a refusal states it (a test keeps the two
    /// equal).
    const DEAD_TIME_RANGE: &'static str = "in [0, 1] s";

    /// Every field under its FMU name (all 0: no drive).
    pub fn fields(&self) -> [(&'static str, f64); 4] {
        [
            ("tau_drive", self.tau),
            ("F_drive_max", self.force_max),
            ("dF_drive_max", self.rate_max),
            ("dead_time", self.dead_time),
        ]
    }

    /// Checks every field `≥ 0` and finite, and `T_d ≤` [`DriveParams::MAX_DEAD_TIME`].
    pub fn validate(&self) -> Result<(), Error> {
        for (name, value) in self.fields() {
            non_negative(name, value)?;
        }
        if self.dead_time > Self::MAX_DEAD_TIME {
            return Err(Error::Parameter {
                name: "dead_time",
                value: self.dead_time,
                allowed: Self::DEAD_TIME_RANGE,
            });
        }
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
    /// The parameters are [`DriveParams::IDEAL`] (decided once: an ideal drive costs
    /// nothing per step).
    ideal: bool,
}

impl Drive {
    /// Refuses a negative or non-finite parameter; starts at 0 N.
    pub fn new(params: DriveParams) -> Result<Self, Error> {
        params.validate()?;
        Ok(Self {
            params,
            applied: 0.0,
            ideal: params.is_ideal(),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &DriveParams {
        &self.params
    }

    /// Whether the drive does nothing: the applied force is the command.
    #[inline]
    pub fn is_ideal(&self) -> bool {
        self.ideal
    }

    /// Advances the drive by `dt` [s] under the command `force` [N]; returns the mean
    /// applied force over the interval (module docs).
    pub fn advance(&mut self, force: f64, dt: f64) -> f64 {
        let DriveParams {
            tau,
            force_max,
            rate_max,
            ..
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

/// The commands in flight through the dead time `T_d`: each held command with how long
/// it was held, oldest first, the front one partly delivered. It starts holding 0 N for
/// `T_d` (the crane at rest before `t = 0`); every step appends its command, and the
/// drive takes from the front what the step's length delivers, so the commands in flight
/// always span `T_d`. A fixed ring of [`DeadTime::CAPACITY`] commands, allocated once:
/// a step shorter than `T_d / (CAPACITY − 1)` is refused.
#[derive(Clone, Debug)]
pub struct DeadTime {
    /// `(command [N], held for [s])`, a ring from `head`, `len` of them live.
    ring: Box<[(f64, f64)]>,
    head: usize,
    len: usize,
    /// How much of the front command has been delivered [s].
    used: f64,
}

/// Where a [`DeadTime`] stood before a step: restoring it undoes the step.
#[derive(Clone, Copy, Debug)]
pub struct DeadTimeMark {
    head: usize,
    len: usize,
    used: f64,
}

impl DeadTime {
    /// How many commands can be in flight.
    pub const CAPACITY: usize = 4096;

    /// The line of a dead time `T_d > 0`, holding 0 N for `T_d`.
    pub fn new(dead_time: f64) -> Self {
        let mut ring = vec![(0.0, 0.0); Self::CAPACITY].into_boxed_slice();
        ring[0] = (0.0, dead_time);
        Self {
            ring,
            head: 0,
            len: 1,
            used: 0.0,
        }
    }

    /// Appends the command held over the next `h` seconds; refuses (changing nothing)
    /// when the ring is full.
    pub fn push(&mut self, force: f64, h: f64) -> Result<(), Error> {
        if self.len == Self::CAPACITY {
            return Err(Error::Parameter {
                name: "h",
                value: h,
                allowed: ">= dead_time / 4095 (the dead time holds at most 4096 steps)",
            });
        }
        let back = (self.head + self.len) % Self::CAPACITY;
        self.ring[back] = (force, h);
        self.len += 1;
        Ok(())
    }

    /// Delivers the next `dt` seconds of delayed command as pieces `(command, length)`,
    /// in order, to `piece`. The last command pushed covers any rounding left over.
    #[inline]
    pub fn deliver(&mut self, dt: f64, mut piece: impl FnMut(f64, f64)) {
        let mut left = dt;
        let mut last = self.ring[self.head].0;
        while left > 0.0 && self.len > 0 {
            let (force, held) = self.ring[self.head];
            last = force;
            let available = held - self.used;
            if available > left {
                self.used += left;
                piece(force, left);
                return;
            }
            if available > 0.0 {
                piece(force, available);
            }
            left -= available.max(0.0);
            self.head = (self.head + 1) % Self::CAPACITY;
            self.len -= 1;
            self.used = 0.0;
        }
        if left > 0.0 {
            piece(last, left);
        }
    }

    /// Where the line stands now.
    pub fn mark(&self) -> DeadTimeMark {
        DeadTimeMark {
            head: self.head,
            len: self.len,
            used: self.used,
        }
    }

    /// Back to `mark`, taken before the pushes and deliveries since (a push writes
    /// only a free slot, so nothing delivered since has been overwritten).
    pub fn reset(&mut self, mark: DeadTimeMark) {
        (self.head, self.len, self.used) = (mark.head, mark.len, mark.used);
    }

    /// The live commands, oldest first.
    fn live(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        (0..self.len).map(|i| self.ring[(self.head + i) % Self::CAPACITY])
    }
}

/// Two lines are equal when they hold the same commands in flight (what a free slot of
/// the ring still holds does not count).
impl PartialEq for DeadTime {
    fn eq(&self, other: &Self) -> bool {
        self.len == other.len && self.used == other.used && self.live().eq(other.live())
    }
}

impl Persist for DeadTime {
    /// `len`, `used`, then each live command and how long it is held.
    fn save(&self, out: &mut Vec<f64>) {
        out.extend([self.len as f64, self.used]);
        for (force, held) in self.live() {
            out.extend([force, held]);
        }
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let [len, used] = take(words, "dead-time line")?;
        if !(len.fract() == 0.0 && (0.0..=Self::CAPACITY as f64).contains(&len)) {
            return Err(Error::Parameter {
                name: "dead-time line",
                value: len,
                allowed: "an integer in [0, 4096]",
            });
        }
        let used = non_negative("dead-time line", used)?;
        let len = len as usize;
        let mut ring = vec![(0.0, 0.0); Self::CAPACITY].into_boxed_slice();
        for slot in ring.iter_mut().take(len) {
            let [force, held] = take(words, "dead-time line")?;
            *slot = (
                finite_input("dead-time command", force)?,
                non_negative("dead-time line", held)?,
            );
        }
        *self = Self {
            ring,
            head: 0,
            len,
            used,
        };
        Ok(())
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
        let xs: Vec<f64> = (0..100_000)
            .map(|_| s.measure(1.0, 0.0, 0.0, 0.0).x - 1.0)
            .collect();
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
            let r = sensors.measure(0.25, 0.0, 0.5, 0.0);
            assert_eq!((r.x, r.v, r.omega), (0.25, 0.5, 0.0));
            assert_eq!(r.theta, 1e-3 * noise.normal());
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
            ideal.measure(0.123_456_789, -0.987, 0.5, -0.25),
            Reading {
                x: 0.123_456_789,
                theta: -0.987,
                v: 0.5,
                omega: -0.25
            }
        );
        let mut q = Sensors::new(SensorParams {
            x_resolution: 1e-4,
            theta_resolution: 0.05_f64.to_radians(),
            ..SensorParams::IDEAL
        })
        .unwrap();
        let Reading { x, theta, .. } =
            q.measure(0.123_456_7, 0.3_f64.to_radians() + 1e-5, 0.0, 0.0);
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
    fn a_dead_time_line_delivers_in_order_and_its_last_command_covers_a_shortfall() {
        let mut line = DeadTime::new(1e-3);
        line.push(5.0, 1e-3).unwrap();
        let mut pieces = Vec::new();
        // Half of the 0 N held before t = 0, then the rest of it and a quarter of 5 N.
        line.deliver(0.5e-3, |f, d| pieces.push((f, d)));
        line.deliver(0.75e-3, |f, d| pieces.push((f, d)));
        // More than is in flight (a rounding shortfall): the last command covers it.
        line.deliver(1.25e-3, |f, d| pieces.push((f, d)));
        let want = [
            (0.0, 0.5e-3),
            (0.0, 0.5e-3),
            (5.0, 0.25e-3),
            (5.0, 0.75e-3),
            (5.0, 0.5e-3),
        ];
        assert_eq!(pieces.len(), want.len(), "{pieces:?}");
        for ((f, d), (wf, wd)) in pieces.iter().zip(want) {
            assert!(*f == wf && (d - wd).abs() < 1e-18, "{pieces:?}");
        }
        assert_eq!(line.len, 0);
        // Saved and restored: the same commands in flight.
        let mut line = DeadTime::new(2e-3);
        line.push(3.0, 1e-3).unwrap();
        line.deliver(0.5e-3, |_, _| ());
        let mut words = Vec::new();
        line.save(&mut words);
        assert_eq!(words, [2.0, 0.5e-3, 0.0, 2e-3, 3.0, 1e-3]);
        let mut back = DeadTime::new(1.0);
        back.restore(&mut words.iter()).unwrap();
        assert_eq!(back, line);
        // A command delivered to its end leaves the line at once (binary-exact times).
        let mut line = DeadTime::new(0.25);
        line.push(3.0, 0.125).unwrap();
        line.deliver(0.0625, |_, _| ());
        line.deliver(0.1875, |_, _| ());
        let mut words = Vec::new();
        line.save(&mut words);
        assert_eq!(words, [1.0, 0.0, 3.0, 0.125]);
        // A command held for no time (a restored line may have one) gives no piece.
        let mut line = DeadTime::new(1.0);
        line.restore(&mut [2.0, 0.0, 7.0, 0.0, 5.0, 1.0].iter())
            .unwrap();
        let mut pieces = Vec::new();
        line.deliver(0.5, |f, d| pieces.push((f, d)));
        assert_eq!(pieces, [(5.0, 0.5)]);
    }

    /// A step rolled back (`mark`, push and deliver, `reset`) while the front command is
    /// partly used, with a step of another length than the commands in flight: the line
    /// is the one at the mark in every field, `used` included, and delivers as it would.
    #[test]
    fn a_line_reset_to_its_mark_is_the_line_at_the_mark() {
        let mut line = DeadTime::new(1.5e-3);
        line.push(1.0, 1e-3).unwrap();
        line.deliver(1e-3, |_, _| ());
        assert_eq!((line.len, line.used), (2, 1e-3));
        let at_mark = line.clone();
        let mark = line.mark();
        line.push(2.0, 2.5e-3).unwrap();
        line.deliver(2.5e-3, |_, _| ());
        assert_ne!(line, at_mark);
        line.reset(mark);
        assert_eq!(
            (line.head, line.len, line.used),
            (at_mark.head, at_mark.len, at_mark.used)
        );
        assert_eq!(line, at_mark);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let mut twin = at_mark;
        line.deliver(0.75e-3, |f, d| a.push((f, d)));
        twin.deliver(0.75e-3, |f, d| b.push((f, d)));
        assert_eq!(a, b);
        assert_eq!(a, [(0.0, 0.5e-3), (1.0, 0.25e-3)]);
    }

    #[test]
    fn dead_time_lines_are_equal_when_their_commands_in_flight_are() {
        // The same command, one of them half delivered: the same len and live
        // commands, another `used`, so not the same line.
        let fresh = DeadTime::new(1.0);
        let mut half = DeadTime::new(1.0);
        half.deliver(0.5, |_, _| ());
        assert_eq!(
            (half.len, half.live().collect::<Vec<_>>()),
            (1, vec![(0.0, 1.0)])
        );
        assert_ne!(fresh, half);
        // Another command in flight, or one more of them.
        let mut other = DeadTime::new(1.0);
        other.restore(&mut [1.0, 0.0, 2.0, 1.0].iter()).unwrap();
        assert_ne!(fresh, other);
        let mut longer = DeadTime::new(1.0);
        longer.push(0.0, 1.0).unwrap();
        assert_ne!(fresh, longer);
        // What a free slot still holds does not count: a line that has moved on (its
        // old front left behind in the ring) equals its restored copy.
        let mut moved = DeadTime::new(1.0);
        moved.push(2.0, 1.0).unwrap();
        moved.deliver(1.0, |_, _| ());
        let mut words = Vec::new();
        moved.save(&mut words);
        let mut copy = DeadTime::new(3.0);
        copy.restore(&mut words.iter()).unwrap();
        assert_ne!((moved.head, moved.ring[0]), (copy.head, copy.ring[0]));
        assert_eq!(moved, copy);
    }

    #[test]
    fn a_dead_time_past_its_maximum_is_refused_with_the_range_of_the_constant() {
        let max = DriveParams::MAX_DEAD_TIME;
        assert_eq!(DriveParams::DEAD_TIME_RANGE, format!("in [0, {max}] s"));
        let drive = |dead_time| DriveParams {
            dead_time,
            ..DriveParams::IDEAL
        };
        assert!(drive(max).validate().is_ok());
        assert!(matches!(
            drive(max * (1.0 + f64::EPSILON)).validate(),
            Err(Error::Parameter {
                name: "dead_time",
                allowed: DriveParams::DEAD_TIME_RANGE,
                ..
            })
        ));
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
