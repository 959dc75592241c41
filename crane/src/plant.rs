//! The overhead crane: a cart with a suspended payload (paper §2.2).
//!
//! State `x` (cart position), `v = ẋ`, `θ` (swing, 0 = hanging down), `ω = θ̇`;
//! input `F` on the cart; parameters `M`, `m`, `L`, `g`.
//!
//! ```text
//! (M + m) ẍ + m L cosθ θ̈ − m L θ̇² sinθ = F + d1          (1)
//! m L cosθ ẍ + m L² θ̈ + m g L sinθ      = d2               (2)
//! ```
//!
//! solved exactly for the accelerations:
//!
//! ```text
//! ẍ = [F + d1 + m L ω² sinθ + m g sinθ cosθ − cosθ·d2/L] / (M + m sin²θ)
//! θ̈ = [d2/(m L) − cosθ·ẍ − g sinθ] / L
//! ```
//!
//! Disturbance model of paper §6.4 (signs reconstructed so that both dissipate; the power-balance test checks them):
//!
//! ```text
//! d1 = −( 5.5 ẋ + 5 tanh(50 ẋ) + 2 ẋ|ẋ| + 0.5 L θ̇ cosθ )
//! d2 = −0.5 L ( ẋ cosθ + L θ̇ )
//! ```
//!
//! plus the external `d1_ext`, `d2_ext`, held constant over a step. With
//! `F = d1 = d2 = 0` the energy
//! `E = ½(M+m)v² + m L v ω cosθ + ½ m L² ω² + m g L (1 − cosθ)` is conserved.
//!
//! The integrator is classical RK4 with `n = ceil(h / h_max)` equal sub-steps, so
//! every step lands exactly on `t + h` whatever `h` is; `F` is held over the step
//! (zero-order hold).

use crate::error::{Error, finite_input, finite_parameter, positive};
use crate::persist::{Persist, take};
use crate::rig::{DeadTime, Drive, DriveParams, Reading, SensorParams, Sensors};

/// Physical parameters of the crane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CraneParams {
    /// Cart mass `M` [kg].
    pub cart_mass: f64,
    /// Payload mass `m` [kg].
    pub payload_mass: f64,
    /// Cable length `L` [m].
    pub cable_length: f64,
    /// Gravitational acceleration `g` [m/s²].
    pub gravity: f64,
}

impl CraneParams {
    /// The paper's nominal crane (§6): `M = 24 kg, m = 8 kg, L = 1.2 m, g = 9.8 m/s²`.
    pub const NOMINAL: Self = Self {
        cart_mass: 24.0,
        payload_mass: 8.0,
        cable_length: 1.2,
        gravity: 9.8,
    };

    /// Checks `M, m, L, g > 0` (all finite).
    pub fn validate(&self) -> Result<(), Error> {
        self.validate_named(["M", "m", "L", "g"])
    }

    /// As [`CraneParams::validate`], for a controller's nominal model: the error names
    /// `M_nom`, `m_nom`, `L_nom`, `g_nom`.
    pub fn validate_as_nominal(&self) -> Result<(), Error> {
        self.validate_named(["M_nom", "m_nom", "L_nom", "g_nom"])
    }

    fn validate_named(&self, names: [&'static str; 4]) -> Result<(), Error> {
        positive(names[0], self.cart_mass)?;
        positive(names[1], self.payload_mass)?;
        positive(names[2], self.cable_length)?;
        positive(names[3], self.gravity)?;
        Ok(())
    }

    /// The force that makes `ẍ = u` when `d1 = d2 = 0`, from eq. (4):
    /// `F = (M + m sin²θ) u − m sinθ (g cosθ + L θ̇²)`.
    #[inline]
    pub fn feedback_linearising_force(&self, theta: f64, omega: f64, u: f64) -> f64 {
        let (sin, cos) = libm::sincos(theta);
        let m = self.payload_mass;
        (self.cart_mass + m * sin * sin) * u
            - m * sin * (self.gravity * cos + self.cable_length * omega * omega)
    }

    /// `(ẍ, θ̈)` from equations (1)–(2) solved for the accelerations.
    #[inline]
    pub fn accelerations(&self, s: &State, force: f64, d1: f64, d2: f64) -> (f64, f64) {
        let trig = libm::sincos(s.theta);
        self.accelerations_with(self.reciprocals(), trig, s, force, d1, d2)
    }

    /// `(1/L, 1/(m L))`: they do not depend on the state, so a step forms them once.
    #[inline]
    fn reciprocals(&self) -> (f64, f64) {
        let (m, l) = (self.payload_mass, self.cable_length);
        (1.0 / l, 1.0 / (m * l))
    }

    /// [`CraneParams::accelerations`] with the [`CraneParams::reciprocals`] and
    /// `(sin θ, cos θ)` given.
    #[inline(always)]
    fn accelerations_with(
        &self,
        (inv_l, inv_ml): (f64, f64),
        (sin, cos): (f64, f64),
        s: &State,
        force: f64,
        d1: f64,
        d2: f64,
    ) -> (f64, f64) {
        let Self {
            cart_mass: big_m,
            payload_mass: m,
            cable_length: l,
            gravity: g,
        } = *self;
        let x_dd = (force + d1 + m * sin * (l * s.omega * s.omega + g * cos) - cos * d2 * inv_l)
            / (big_m + m * sin * sin);
        let theta_dd = (d2 * inv_ml - cos * x_dd - g * sin) * inv_l;
        (x_dd, theta_dd)
    }

    /// Total mechanical energy `E` [J] (conserved when `F = d1 = d2 = 0`).
    pub fn energy(&self, s: &State) -> f64 {
        let Self {
            cart_mass: big_m,
            payload_mass: m,
            cable_length: l,
            gravity: g,
        } = *self;
        0.5 * (big_m + m) * s.v * s.v
            + m * l * s.v * s.omega * libm::cos(s.theta)
            + 0.5 * m * l * l * s.omega * s.omega
            + m * g * l * (1.0 - libm::cos(s.theta))
    }
}

/// The crane's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State {
    /// Cart position `x` [m].
    pub x: f64,
    /// Cart velocity `v = ẋ` [m/s].
    pub v: f64,
    /// Swing angle `θ` [rad], 0 = hanging straight down.
    pub theta: f64,
    /// Swing rate `ω = θ̇` [rad/s].
    pub omega: f64,
}

impl State {
    fn is_finite(&self) -> bool {
        self.x.is_finite() && self.v.is_finite() && self.theta.is_finite() && self.omega.is_finite()
    }

    /// `self + k·d`, with `d` a time derivative `(ẋ, v̇, θ̇, ω̇)`.
    #[inline]
    fn advanced(&self, k: f64, d: &State) -> State {
        State {
            x: self.x + k * d.x,
            v: self.v + k * d.v,
            theta: self.theta + k * d.theta,
            omega: self.omega + k * d.omega,
        }
    }
}

/// Which state-dependent disturbance acts on the plant, besides the external one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DisturbanceModel {
    /// `d1 = d2 = 0`.
    #[default]
    None,
    /// Friction and drag of paper §6.4 (see the module docs).
    Paper,
}

impl DisturbanceModel {
    /// `(d1 [N], d2 [N·m])` acting in state `s`.
    #[inline]
    pub fn evaluate(self, p: &CraneParams, s: &State) -> (f64, f64) {
        self.evaluate_with(p, s, libm::cos(s.theta))
    }

    /// [`DisturbanceModel::evaluate`] with `cos θ` given.
    #[inline(always)]
    fn evaluate_with(self, p: &CraneParams, s: &State, cos: f64) -> (f64, f64) {
        match self {
            DisturbanceModel::None => (0.0, 0.0),
            DisturbanceModel::Paper => {
                let l = p.cable_length;
                let d1 = -(5.5 * s.v
                    + 5.0 * libm::tanh(50.0 * s.v)
                    + 2.0 * s.v * s.v.abs()
                    + 0.5 * l * s.omega * cos);
                let d2 = -0.5 * l * (s.v * cos + l * s.omega);
                (d1, d2)
            }
        }
    }
}

/// Everything that configures a plant; [`Plant::new`] checks it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantConfig {
    /// The crane's physical parameters.
    pub params: CraneParams,
    /// The state-dependent disturbance.
    pub disturbance: DisturbanceModel,
    /// Largest RK4 sub-step `h_max` [s].
    pub h_max: f64,
    /// State at `t = 0`.
    pub initial: State,
    /// The rig's position sensors ([`SensorParams::IDEAL`]: exact).
    pub sensors: SensorParams,
    /// The rig's drive ([`DriveParams::IDEAL`]: none).
    pub drive: DriveParams,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            params: CraneParams::NOMINAL,
            disturbance: DisturbanceModel::None,
            h_max: PlantConfig::DEFAULT_H_MAX,
            initial: State::default(),
            sensors: SensorParams::IDEAL,
            drive: DriveParams::IDEAL,
        }
    }
}

impl PlantConfig {
    /// Default RK4 sub-step: 10 sub-steps per 1 ms communication step.
    pub const DEFAULT_H_MAX: f64 = 1e-4;
    /// Upper bound on `h_max` [s]: RK4 on this crane stays accurate far below it.
    pub const MAX_H_MAX: f64 = 0.01;
    /// Most sub-steps one call may take: bounds the time a step can cost.
    pub const MAX_SUBSTEPS: f64 = 1e6;

    /// The right-hand side `(ẋ, v̇, θ̇, ω̇)` of (1), (2) in state `s` with the force
    /// `force` and the external disturbances `d1_ext`, `d2_ext` (what RK4 integrates,
    /// and what a Model Exchange importer's integrator asks for).
    #[inline]
    pub fn derivative(&self, s: &State, force: f64, d1_ext: f64, d2_ext: f64) -> State {
        self.rhs(d1_ext, d2_ext).derivative(s, force)
    }

    /// The right-hand side with the external disturbances `d1_ext`, `d2_ext` held.
    #[inline]
    fn rhs(&self, d1_ext: f64, d2_ext: f64) -> Rhs {
        Rhs {
            params: self.params,
            reciprocals: self.params.reciprocals(),
            disturbance: self.disturbance,
            d1_ext,
            d2_ext,
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        self.params.validate()?;
        if !(self.h_max.is_finite() && self.h_max > 0.0 && self.h_max <= Self::MAX_H_MAX) {
            return Err(Error::Parameter {
                name: "h_max",
                value: self.h_max,
                allowed: "0 < h_max <= 0.01 s",
            });
        }
        finite_parameter("x0", self.initial.x)?;
        finite_parameter("v0", self.initial.v)?;
        finite_parameter("theta0", self.initial.theta)?;
        finite_parameter("omega0", self.initial.omega)?;
        self.sensors.validate()?;
        self.drive.validate()
    }
}

/// The right-hand side of (1), (2) over one step, with what does not depend on the
/// state formed once: the reciprocals `1/L`, `1/(m L)` and the external disturbances
/// held over the step. (Formed in every stage, as the optimiser left them once the step
/// had two loops, they cost 3.5 instructions a stage.)
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rhs {
    params: CraneParams,
    reciprocals: (f64, f64),
    disturbance: DisturbanceModel,
    d1_ext: f64,
    d2_ext: f64,
}

impl Rhs {
    /// `(ẋ, v̇, θ̇, ω̇)` in state `s` with the force `force`.
    #[inline(always)]
    fn derivative(&self, s: &State, force: f64) -> State {
        let p = &self.params;
        // One call for both (pure Rust; the cosine has the bits of `libm::cos`, which
        // the disturbance used alone): `f64::sin_cos` calls the C library's `sin` and
        // `cos` one after the other, a third of the plant step's instructions.
        let trig = libm::sincos(s.theta);
        let (d1, d2) = self.disturbance.evaluate_with(p, s, trig.1);
        let (d1, d2) = (d1 + self.d1_ext, d2 + self.d2_ext);
        let (x_dd, theta_dd) = p.accelerations_with(self.reciprocals, trig, s, force, d1, d2);
        State {
            x: s.v,
            v: x_dd,
            theta: s.omega,
            omega: theta_dd,
        }
    }

    /// `n` RK4 sub-steps of length `dt` from `s` with `force` held (no drive): the
    /// paper's path, kept apart from the drive's so that nothing of the drive is in
    /// its loop.
    #[inline(always)]
    fn integrate(&self, mut s: State, n: u32, dt: f64, force: f64) -> State {
        for _ in 0..n {
            s = self.rk4(&s, force, dt);
        }
        s
    }

    /// As [`Rhs::integrate`] with the command `force` through `drive`: the end state,
    /// the drive after it, and the mean applied force.
    #[inline(never)]
    fn integrate_through(
        &self,
        mut s: State,
        n: u32,
        dt: f64,
        force: f64,
        mut drive: Drive,
    ) -> (State, Drive, f64) {
        let mut sum = 0.0;
        for _ in 0..n {
            let f = drive.advance(force, dt);
            s = self.rk4(&s, f, dt);
            sum += f;
        }
        (s, drive, sum / f64::from(n))
    }

    /// As [`Rhs::integrate_through`] with the command arriving through the dead time
    /// `delay` (the step's command already pushed): each sub-step integrates with the
    /// mean applied force over the pieces of delayed command it spans.
    #[inline(never)]
    fn integrate_delayed(
        &self,
        mut s: State,
        n: u32,
        dt: f64,
        mut drive: Drive,
        delay: &mut DeadTime,
    ) -> (State, Drive, f64) {
        let mut sum = 0.0;
        for _ in 0..n {
            let (mut impulse, mut mean, mut pieces) = (0.0, 0.0, 0);
            delay.deliver(dt, |force, length| {
                mean = drive.advance(force, length);
                impulse += mean * length;
                pieces += 1;
            });
            let f = if pieces == 1 { mean } else { impulse / dt };
            s = self.rk4(&s, f, dt);
            sum += f;
        }
        (s, drive, sum / f64::from(n))
    }

    /// One classical RK4 step of length `dt`. Inlined: as a call it costs a quarter
    /// more instructions per sub-step.
    #[inline(always)]
    fn rk4(&self, s: &State, force: f64, dt: f64) -> State {
        let k1 = self.derivative(s, force);
        let k2 = self.derivative(&s.advanced(0.5 * dt, &k1), force);
        let k3 = self.derivative(&s.advanced(0.5 * dt, &k2), force);
        let k4 = self.derivative(&s.advanced(dt, &k3), force);
        State {
            x: s.x + dt / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
            v: s.v + dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
            theta: s.theta + dt / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
            omega: s.omega + dt / 6.0 * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega),
        }
    }
}

/// What the plant reports at a communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantOutputs {
    /// The state at the end of the last step.
    pub state: State,
    /// The force integrated over the last step, `F_applied` [N] (0 before the first).
    pub f_applied: f64,
    /// Total matched disturbance at the end of the last step, `d1` [N].
    pub d1: f64,
    /// Total mismatched disturbance at the end of the last step, `d2` [N·m].
    pub d2: f64,
    /// The cart position as the rig's encoder reads it, `x_meas` [m].
    pub x_meas: f64,
    /// The swing angle as the rig's angle sensor reads it, `θ_meas` [rad].
    pub theta_meas: f64,
    /// The cart velocity as the rig's tachometer reads it, `v_meas` [m/s].
    pub v_meas: f64,
    /// The swing rate as the rig's gyro reads it, `omega_meas` [rad/s].
    pub omega_meas: f64,
}

/// The crane with its integrator, sensors and drive.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    config: PlantConfig,
    state: State,
    /// The right-hand side, with the external disturbances held (`d1_ext`, `d2_ext`).
    rhs: Rhs,
    sensors: Sensors,
    drive: Drive,
    /// The drive's dead time (`None` when it is 0).
    delay: Option<DeadTime>,
    outputs: PlantOutputs,
}

impl Plant {
    /// A plant at its initial state; refuses a bad configuration.
    pub fn new(config: PlantConfig) -> Result<Self, Error> {
        config.validate()?;
        let mut plant = Self {
            config,
            state: config.initial,
            rhs: config.rhs(0.0, 0.0),
            sensors: Sensors::new(config.sensors)?,
            drive: Drive::new(config.drive)?,
            delay: (config.drive.dead_time > 0.0).then(|| DeadTime::new(config.drive.dead_time)),
            outputs: PlantOutputs::default(),
        };
        let measured = plant.measure();
        plant.outputs = plant.outputs_at(0.0, measured);
        Ok(plant)
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The outputs at the current communication point.
    pub fn outputs(&self) -> &PlantOutputs {
        &self.outputs
    }

    /// Sets the external disturbances `d1_ext` [N] and `d2_ext` [N·m], held over the
    /// following steps.
    pub fn set_external_disturbance(&mut self, d1_ext: f64, d2_ext: f64) -> Result<(), Error> {
        self.rhs.d1_ext = finite_input("d1_ext", d1_ext)?;
        self.rhs.d2_ext = finite_input("d2_ext", d2_ext)?;
        self.outputs = self.outputs_at(self.outputs.f_applied, self.reading());
        Ok(())
    }

    /// The sensors' last reading, as the outputs hold it.
    fn reading(&self) -> Reading {
        let y = &self.outputs;
        Reading {
            x: y.x_meas,
            theta: y.theta_meas,
            v: y.v_meas,
            omega: y.omega_meas,
        }
    }

    /// Number of RK4 sub-steps for a step of length `h`: `ceil(h / h_max)`.
    pub fn substeps(&self, h: f64) -> Result<u32, Error> {
        let n = (h / self.config.h_max).ceil();
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::Parameter {
                name: "h",
                value: h,
                allowed: "finite and > 0",
            });
        }
        if n > PlantConfig::MAX_SUBSTEPS {
            return Err(Error::Parameter {
                name: "h",
                value: h,
                allowed: "<= 1e6 * h_max",
            });
        }
        Ok(n as u32)
    }

    /// Integrates over `[t, t + h]` with the command `force` held constant (through
    /// the drive, if it is not ideal), then samples the sensors. On error the plant is
    /// left exactly as it was.
    pub fn step(&mut self, force: f64, h: f64) -> Result<(), Error> {
        finite_input("F", force)?;
        let n = self.substeps(h)?;
        let dt = h / f64::from(n);
        let (s, applied) = if self.drive.is_ideal() {
            let rhs = self.rhs;
            (rhs.integrate(self.state, n, dt, force), force)
        } else {
            self.through_drive(force, h, n, dt)?
        };
        if !s.is_finite() {
            return Err(Error::Diverged {
                what: "plant state",
            });
        }
        self.state = s;
        let measured = self.measure();
        self.outputs = self.outputs_at(applied, measured);
        Ok(())
    }

    /// The sub-steps of [`Plant::step`] through a drive that is not ideal: the end state
    /// and the mean applied force. The drive (and a dead time's line, which takes the
    /// command) moves on only if the state comes out finite.
    #[inline(never)]
    fn through_drive(
        &mut self,
        force: f64,
        h: f64,
        n: u32,
        dt: f64,
    ) -> Result<(State, f64), Error> {
        let (s, drive, applied) = match &mut self.delay {
            None => self
                .rhs
                .integrate_through(self.state, n, dt, force, self.drive),
            Some(delay) => {
                let mark = delay.mark();
                delay.push(force, h)?;
                let end = self
                    .rhs
                    .integrate_delayed(self.state, n, dt, self.drive, delay);
                if !end.0.is_finite() {
                    delay.reset(mark);
                }
                end
            }
        };
        if s.is_finite() {
            self.drive = drive;
        }
        Ok((s, applied))
    }

    /// One reading of the sensors in the current state.
    fn measure(&mut self) -> Reading {
        let s = self.state;
        self.sensors.measure(s.x, s.theta, s.v, s.omega)
    }

    /// Puts the plant in state `s` (a Model Exchange importer's integrator owns the
    /// states); the outputs follow, the sensors are not read.
    pub fn set_state(&mut self, s: State) -> Result<(), Error> {
        if !s.is_finite() {
            return Err(Error::Diverged {
                what: "plant state",
            });
        }
        self.state = s;
        let exact = Reading {
            x: s.x,
            theta: s.theta,
            v: s.v,
            omega: s.omega,
        };
        self.outputs = self.outputs_at(self.outputs.f_applied, exact);
        Ok(())
    }

    fn outputs_at(&self, f_applied: f64, measured: Reading) -> PlantOutputs {
        let (d1, d2) = self
            .config
            .disturbance
            .evaluate(&self.config.params, &self.state);
        PlantOutputs {
            state: self.state,
            f_applied,
            d1: d1 + self.rhs.d1_ext,
            d2: d2 + self.rhs.d2_ext,
            x_meas: measured.x,
            theta_meas: measured.theta,
            v_meas: measured.v,
            omega_meas: measured.omega,
        }
    }
}

impl Persist for Plant {
    fn save(&self, out: &mut Vec<f64>) {
        let s = &self.state;
        let y = &self.outputs;
        out.extend([
            s.x,
            s.v,
            s.theta,
            s.omega,
            self.rhs.d1_ext,
            self.rhs.d2_ext,
            y.f_applied,
            y.x_meas,
            y.theta_meas,
            y.v_meas,
            y.omega_meas,
        ]);
        self.sensors.save(out);
        self.drive.save(out);
        if let Some(delay) = &self.delay {
            delay.save(out);
        }
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let values: [f64; 11] = take(words, "plant state")?;
        let names = [
            "x",
            "v",
            "theta",
            "omega",
            "d1_ext",
            "d2_ext",
            "F_applied",
            "x_meas",
            "theta_meas",
            "v_meas",
            "omega_meas",
        ];
        for (name, value) in names.into_iter().zip(values) {
            finite_input(name, value)?;
        }
        let (mut sensors, mut drive) = (self.sensors, self.drive);
        sensors.restore(words)?;
        drive.restore(words)?;
        let delay = match &self.delay {
            Some(line) => {
                let mut line = line.clone();
                line.restore(words)?;
                Some(line)
            }
            None => None,
        };
        let [
            x,
            v,
            theta,
            omega,
            d1_ext,
            d2_ext,
            f_applied,
            x_meas,
            theta_meas,
            v_meas,
            omega_meas,
        ] = values;
        self.state = State { x, v, theta, omega };
        (self.rhs.d1_ext, self.rhs.d2_ext) = (d1_ext, d2_ext);
        (self.sensors, self.drive, self.delay) = (sensors, drive, delay);
        let measured = Reading {
            x: x_meas,
            theta: theta_meas,
            v: v_meas,
            omega: omega_meas,
        };
        self.outputs = self.outputs_at(f_applied, measured);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accelerations_are_equations_1_2_and_what_the_integrator_uses() {
        let p = CraneParams::NOMINAL;
        // Hanging at rest: ẍ = (F + d1 − d2/L)/M, θ̈ = (d2/(mL) − ẍ)/L.
        let rest = State::default();
        let (x_dd, theta_dd) = p.accelerations(&rest, 20.0, 2.0, 0.5);
        let want = (22.0 - 0.5 / p.cable_length) / p.cart_mass;
        assert!((x_dd - want).abs() < 1e-12, "{x_dd}");
        let want = (0.5 / (p.payload_mass * p.cable_length) - want) / p.cable_length;
        assert!((theta_dd - want).abs() < 1e-12, "{theta_dd}");
        // The right-hand side RK4 integrates gives the same bits.
        let config = PlantConfig::default();
        for s in [
            State {
                x: 0.3,
                v: -0.4,
                theta: 0.2,
                omega: 0.7,
            },
            State {
                x: 0.0,
                v: 1.1,
                theta: -2.5,
                omega: -3.0,
            },
        ] {
            let (x_dd, theta_dd) = p.accelerations(&s, 15.0, -1.0, 0.25);
            let d = config.derivative(&s, 15.0, -1.0, 0.25);
            assert_eq!(
                (x_dd.to_bits(), theta_dd.to_bits()),
                (d.v.to_bits(), d.omega.to_bits())
            );
        }
    }

    #[test]
    fn the_disturbance_is_section_6_4s_friction_and_drag() {
        let p = CraneParams::NOMINAL;
        let l = p.cable_length;
        for s in [
            State {
                x: 0.0,
                v: 0.3,
                theta: 0.1,
                omega: -0.4,
            },
            State {
                x: 1.0,
                v: -0.02,
                theta: -0.6,
                omega: 1.5,
            },
        ] {
            let (d1, d2) = DisturbanceModel::Paper.evaluate(&p, &s);
            let c = libm::cos(s.theta);
            let want1 = -(5.5 * s.v
                + 5.0 * libm::tanh(50.0 * s.v)
                + 2.0 * s.v * s.v.abs()
                + 0.5 * l * s.omega * c);
            let want2 = -0.5 * l * (s.v * c + l * s.omega);
            assert!(
                (d1 - want1).abs() < 1e-12 && (d2 - want2).abs() < 1e-12,
                "{d1} {d2}"
            );
            assert_eq!(DisturbanceModel::None.evaluate(&p, &s), (0.0, 0.0));
        }
    }

    #[test]
    fn the_cosine_of_sincos_has_the_bits_of_cos() {
        // The right-hand side shares one `sincos` between the accelerations and the
        // disturbance, which used `cos` alone: the same bits keep every result.
        let mut theta = -1e4_f64;
        while theta < 1e4 {
            assert_eq!(
                libm::sincos(theta).1.to_bits(),
                libm::cos(theta).to_bits(),
                "{theta}"
            );
            theta += 0.0137;
        }
        for theta in [
            0.0, -0.0, 1e-300, 1e-9, 0.785, 0.786, 2.356, 3.93, 5.5, 1e17,
        ] {
            assert_eq!(
                libm::sincos(theta).1.to_bits(),
                libm::cos(theta).to_bits(),
                "{theta}"
            );
        }
    }

    fn free_plant(theta0: f64, h_max: f64) -> Plant {
        Plant::new(PlantConfig {
            h_max,
            initial: State {
                theta: theta0,
                ..State::default()
            },
            ..PlantConfig::default()
        })
        .unwrap()
    }

    #[test]
    fn energy_and_the_nominal_model_check_are_what_the_docs_say() {
        // E = ½(M+m)v² + m L v ω cosθ + ½ m L² ω² + m g L (1 − cosθ) at θ = π/3 (cos = ½):
        // 16 + 8·1.2·2·0.5·0.5 + 0.5·8·1.44·0.25 + 8·9.8·1.2·0.5 = 16 + 2.4 + 1.44 + 47.04.
        let s = State {
            x: 5.0,
            v: 1.0,
            theta: std::f64::consts::FRAC_PI_3,
            omega: 0.5,
        };
        let e = CraneParams::NOMINAL.energy(&s);
        assert!((e - (16.0 + 2.4 + 1.44 + 47.04)).abs() < 1e-12, "{e}");
        let named = |p: CraneParams| match p.validate_as_nominal() {
            Err(Error::Parameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let n = CraneParams::NOMINAL;
        assert_eq!(
            named(CraneParams {
                cart_mass: 0.0,
                ..n
            }),
            "M_nom"
        );
        assert_eq!(
            named(CraneParams {
                payload_mass: -1.0,
                ..n
            }),
            "m_nom"
        );
        assert_eq!(
            named(CraneParams {
                cable_length: f64::NAN,
                ..n
            }),
            "L_nom"
        );
        assert_eq!(named(CraneParams { gravity: 0.0, ..n }), "g_nom");
        n.validate_as_nominal().unwrap();
    }

    #[test]
    fn energy_is_conserved_without_force_or_disturbance() {
        let mut plant = free_plant(0.3, PlantConfig::DEFAULT_H_MAX);
        let p = CraneParams::NOMINAL;
        let e0 = p.energy(plant.state());
        let mut worst: f64 = 0.0;
        for _ in 0..20_000 {
            plant.step(0.0, 1e-3).unwrap();
            worst = worst.max((p.energy(plant.state()) - e0).abs() / e0);
        }
        assert!(worst < 1e-9, "relative energy drift {worst:e}");
    }

    /// Error at `t = 2 s` against a run with a 64× finer step.
    fn error_at_2s(h_max: f64) -> f64 {
        let run = |h_max: f64| {
            let mut plant = free_plant(0.3, h_max);
            plant.set_external_disturbance(0.0, 0.0).unwrap();
            for _ in 0..20 {
                plant.step(3.0, 0.1).unwrap();
            }
            *plant.state()
        };
        let (a, b) = (run(h_max), run(h_max / 64.0));
        ((a.x - b.x).powi(2) + (a.theta - b.theta).powi(2)).sqrt()
    }

    #[test]
    fn rk4_converges_with_order_four() {
        let (coarse, fine) = (error_at_2s(0.01), error_at_2s(0.005));
        let order = libm::log2(coarse / fine);
        assert!((3.7..4.3).contains(&order), "measured order {order}");
    }

    #[test]
    fn small_oscillation_period_matches_the_linearised_crane() {
        let p = CraneParams::NOMINAL;
        let expected = 2.0
            * std::f64::consts::PI
            * (p.cart_mass * p.cable_length / (p.gravity * (p.cart_mass + p.payload_mass))).sqrt();
        let mut plant = free_plant(1e-3, PlantConfig::DEFAULT_H_MAX);
        // Upward zero crossings of θ, located by linear interpolation.
        let h = 1e-4;
        let mut crossings = Vec::new();
        let mut prev = plant.state().theta;
        for k in 1..=200_000 {
            plant.step(0.0, h).unwrap();
            let now = plant.state().theta;
            if prev < 0.0 && now >= 0.0 {
                let t = (k as f64 - 1.0 + prev / (prev - now)) * h;
                crossings.push(t);
            }
            prev = now;
        }
        assert!(crossings.len() >= 5, "{crossings:?}");
        let measured =
            (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        assert!(
            (measured - expected).abs() / expected < 1e-5,
            "period {measured} s, expected {expected} s"
        );
    }

    #[test]
    fn steps_land_exactly_on_any_length() {
        let plant = free_plant(0.0, 1e-4);
        assert_eq!(plant.substeps(1e-3).unwrap(), 10);
        assert_eq!(plant.substeps(1.05e-3).unwrap(), 11);
        assert_eq!(plant.substeps(1e-6).unwrap(), 1);
        // At most 10⁶ sub-steps per step, the bound included (h_max = 2⁻⁷ s, exact).
        let coarse = free_plant(0.0, 0.0078125);
        assert_eq!(coarse.substeps(7812.5).unwrap(), 1_000_000);
        assert!(coarse.substeps(7812.5 + 0.0078125).is_err());
        // One 3 ms step equals three 1 ms steps when the sub-step is the same length.
        let (mut a, mut b) = (free_plant(0.2, 1e-4), free_plant(0.2, 1e-4));
        a.step(10.0, 3e-3).unwrap();
        for _ in 0..3 {
            b.step(10.0, 1e-3).unwrap();
        }
        let (sa, sb) = (a.state(), b.state());
        assert!((sa.x - sb.x).abs() < 1e-15 && (sa.theta - sb.theta).abs() < 1e-14);
    }

    #[test]
    fn paper_disturbance_dissipates_energy() {
        let mut plant = Plant::new(PlantConfig {
            disturbance: DisturbanceModel::Paper,
            initial: State {
                v: 1.0,
                theta: 0.2,
                ..State::default()
            },
            ..PlantConfig::default()
        })
        .unwrap();
        let p = CraneParams::NOMINAL;
        let mut e = p.energy(plant.state());
        for _ in 0..2000 {
            plant.step(0.0, 1e-3).unwrap();
            let now = p.energy(plant.state());
            assert!(now <= e + 1e-12, "energy rose from {e} to {now}");
            e = now;
        }
        let out = plant.outputs();
        assert!(out.d1 != 0.0 && out.d2 != 0.0);
    }

    /// The power balance `dE/dt = (F + d1 + d1_ext) ẋ + (d2 + d2_ext) θ̇` along a driven,
    /// disturbed run, with `E` and `d1, d2` written out here from the module's equations,
    /// not taken from the code under test: the work of the force and the disturbances
    /// over each step (Simpson's rule over the step's two halves) equals the change of
    /// energy. A sign or a coefficient wrong in any term of `d1` or `d2`, or in how the
    /// external disturbances enter, breaks it.
    #[test]
    fn the_power_balance_holds_with_the_documented_disturbance() {
        let p = CraneParams::NOMINAL;
        let (big_m, m, l, g) = (p.cart_mass, p.payload_mass, p.cable_length, p.gravity);
        let energy = |s: &State| {
            let (v, w, c) = (s.v, s.omega, libm::cos(s.theta));
            0.5 * (big_m + m) * v * v
                + m * l * v * w * c
                + 0.5 * m * l * l * w * w
                + m * g * l * (1.0 - c)
        };
        // d1 = −(5.5 ẋ + 5 tanh(50 ẋ) + 2 ẋ|ẋ| + 0.5 L θ̇ cosθ), d2 = −0.5 L (ẋ cosθ + L θ̇).
        let (d1_ext, d2_ext) = (3.0, -0.7);
        let power = |s: &State, force: f64| {
            let (v, w, c) = (s.v, s.omega, libm::cos(s.theta));
            let d1 = -(5.5 * v + 5.0 * libm::tanh(50.0 * v) + 2.0 * v * v.abs() + 0.5 * l * w * c);
            let d2 = -0.5 * l * (v * c + l * w);
            (force + d1 + d1_ext) * v + (d2 + d2_ext) * w
        };
        let mut plant = Plant::new(PlantConfig {
            disturbance: DisturbanceModel::Paper,
            h_max: 1e-5,
            initial: State {
                x: 0.0,
                v: -0.3,
                theta: 0.25,
                omega: -0.4,
            },
            ..PlantConfig::default()
        })
        .unwrap();
        plant.set_external_disturbance(d1_ext, d2_ext).unwrap();
        let h = 2e-4;
        let (mut energy_change, mut work, mut worst) = (0.0, 0.0, 0.0_f64);
        for k in 0..10_000 {
            // A force that reverses the cart (ẋ crosses 0, where tanh is steep) and swings it.
            let force = 60.0 * libm::sin(k as f64 * h * 3.0) + 15.0;
            let s0 = *plant.state();
            plant.step(force, h / 2.0).unwrap();
            let s1 = *plant.state();
            plant.step(force, h / 2.0).unwrap();
            let s2 = *plant.state();
            let de = energy(&s2) - energy(&s0);
            let dw = h / 6.0 * (power(&s0, force) + 4.0 * power(&s1, force) + power(&s2, force));
            energy_change += de;
            work += dw;
            worst = worst.max((de - dw).abs());
        }
        let moved = plant.state().x;
        assert!(moved.abs() > 0.1, "the cart must move: x = {moved}");
        assert!(
            (energy_change - work).abs() < 1e-6 * work.abs().max(1.0) && worst < 1e-7,
            "energy changed by {energy_change} J, work {work} J, worst step {worst:e} J"
        );
    }

    #[test]
    fn a_state_is_finite_only_if_every_component_is() {
        let s = State {
            x: 1.0,
            v: -2.0,
            theta: 0.1,
            omega: 0.0,
        };
        assert!(s.is_finite());
        for bad in [
            State { x: f64::NAN, ..s },
            State {
                v: f64::INFINITY,
                ..s
            },
            State {
                theta: f64::NEG_INFINITY,
                ..s
            },
            State {
                omega: f64::NAN,
                ..s
            },
        ] {
            assert!(!bad.is_finite(), "{bad:?}");
        }
    }

    #[test]
    fn the_rig_sensors_are_seeded_and_read_once_per_step() {
        use crate::rig::SensorParams;
        let run = |seed: u64| {
            let mut plant = Plant::new(PlantConfig {
                sensors: SensorParams {
                    x_resolution: 1e-4,
                    x_noise: 2e-4,
                    theta_noise: 1e-3,
                    seed,
                    ..SensorParams::IDEAL
                },
                ..PlantConfig::default()
            })
            .unwrap();
            let mut readings = vec![(plant.outputs().x_meas, plant.outputs().theta_meas)];
            for k in 0..200 {
                plant.step(20.0 * libm::sin(k as f64 * 0.01), 1e-3).unwrap();
                // Changing the external disturbance recomputes the outputs, not the noise.
                let before = *plant.outputs();
                plant.set_external_disturbance(0.0, 0.0).unwrap();
                assert_eq!(plant.outputs().x_meas, before.x_meas);
                readings.push((plant.outputs().x_meas, plant.outputs().theta_meas));
            }
            (readings, *plant.state())
        };
        let (a, state_a) = run(3);
        let (b, state_b) = run(3);
        let (c, state_c) = run(4);
        assert_eq!(a, b);
        assert_ne!(a, c);
        // The noise is in the readings only, never in the crane.
        assert_eq!(state_a, state_b);
        assert_eq!(state_a, state_c);
        assert!(
            a.iter()
                .all(|(x, _)| (x / 1e-4 - libm::round(x / 1e-4)).abs() < 1e-6)
        );
    }

    #[test]
    fn the_drive_lag_is_what_the_cart_feels_and_f_applied_reports() {
        use crate::rig::DriveParams;
        let tau = 5e-3;
        let mut plant = Plant::new(PlantConfig {
            drive: DriveParams {
                tau,
                ..DriveParams::IDEAL
            },
            ..PlantConfig::default()
        })
        .unwrap();
        let mut ideal = Plant::new(PlantConfig::default()).unwrap();
        for k in 0..20 {
            plant.step(10.0, 1e-3).unwrap();
            ideal.step(10.0, 1e-3).unwrap();
            // The mean of 10 (1 − e^(−t/τ)) over [t_k, t_k + h].
            let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
            let mean = 10.0 - 10.0 * tau / 1e-3 * (libm::exp(-t0 / tau) - libm::exp(-t1 / tau));
            let got = plant.outputs().f_applied;
            assert!((got - mean).abs() < 1e-12, "step {k}: {got} against {mean}");
        }
        assert_eq!(ideal.outputs().f_applied, 10.0);
        // The lagged cart is behind the ideal one by about τ of its velocity's worth.
        let (lag, free) = (plant.state().x, ideal.state().x);
        assert!(
            lag < free && free - lag < 1.01 * tau * ideal.state().v,
            "{lag} {free}"
        );
    }

    #[test]
    fn the_dead_time_delays_the_command_exactly_and_its_line_is_state() {
        use crate::rig::DriveParams;
        let delayed = |dead_time: f64| {
            Plant::new(PlantConfig {
                drive: DriveParams {
                    dead_time,
                    ..DriveParams::IDEAL
                },
                ..PlantConfig::default()
            })
            .unwrap()
        };
        let command = |k: usize| 40.0 * libm::sin(k as f64 * 0.05) + 10.0;
        // Two whole steps: the plant under c_(k−2) (0 N before), to rounding.
        let (mut plant, mut ideal) = (delayed(2e-3), Plant::new(PlantConfig::default()).unwrap());
        for k in 0..300 {
            plant.step(command(k), 1e-3).unwrap();
            ideal
                .step(if k >= 2 { command(k - 2) } else { 0.0 }, 1e-3)
                .unwrap();
            let (a, b) = (plant.outputs(), ideal.outputs());
            assert!((a.f_applied - b.f_applied).abs() < 1e-12, "step {k}");
            assert!((a.state.x - b.state.x).abs() < 1e-12, "step {k}");
        }
        // One sub-step per step and a dead time of whole steps: every sub-step takes one
        // piece of one command, and the plant is the delayed one to the bit.
        let whole = |dead_time: f64| {
            Plant::new(PlantConfig {
                drive: DriveParams {
                    dead_time,
                    ..DriveParams::IDEAL
                },
                h_max: 1e-3,
                ..PlantConfig::default()
            })
            .unwrap()
        };
        let (mut plant, mut ideal) = (whole(2e-3), whole(0.0));
        for k in 0..300 {
            plant.step(command(k), 1e-3).unwrap();
            ideal
                .step(if k >= 2 { command(k - 2) } else { 0.0 }, 1e-3)
                .unwrap();
            assert_eq!(plant.outputs(), ideal.outputs(), "step {k}");
        }
        // A quarter step: F_applied is a quarter of the last command and three of this.
        let mut plant = delayed(0.25e-3);
        for k in 0..50 {
            plant.step(command(k), 1e-3).unwrap();
            let last = if k > 0 { command(k - 1) } else { 0.0 };
            let want = 0.25 * last + 0.75 * command(k);
            let got = plant.outputs().f_applied;
            assert!((got - want).abs() < 1e-12, "step {k}: {got} against {want}");
        }
        // Saved mid-flight, restored into a fresh plant: the same bits on.
        let mut words = Vec::new();
        plant.save(&mut words);
        let mut back = delayed(0.25e-3);
        back.restore(&mut words.iter()).unwrap();
        for k in 50..80 {
            plant.step(command(k), 1e-3).unwrap();
            back.step(command(k), 1e-3).unwrap();
            assert_eq!(plant.outputs(), back.outputs());
        }
        // A line that cannot be is refused, and the plant keeps what it had.
        let before = back.clone();
        let line = 11 + 4 + 1; // plant words, the two noise states, drive force
        for (at, bad) in [
            (line, 4097.0),
            (line, 1.5),
            (line + 1, -1.0),
            (line + 2, f64::NAN),
        ] {
            let mut w = words.clone();
            w[at] = bad;
            assert!(back.restore(&mut w.iter()).is_err(), "word {at} = {bad}");
            assert_eq!(back, before);
        }
        // A step whose delayed command blows the state up: refused, the line as it was.
        let mut blow = Plant::new(PlantConfig {
            drive: DriveParams {
                dead_time: 1e-3,
                ..DriveParams::IDEAL
            },
            disturbance: DisturbanceModel::Paper,
            h_max: 1e-3,
            ..PlantConfig::default()
        })
        .unwrap();
        blow.step(1e200, 1e-3).unwrap();
        let before = blow.clone();
        assert!(matches!(blow.step(0.0, 1e-3), Err(Error::Diverged { .. })));
        assert_eq!(blow, before);
        // More steps in flight than the line holds: refused by name, nothing changed.
        let mut long = delayed(1.0);
        for _ in 0..DeadTime::CAPACITY - 1 {
            long.step(1.0, 1e-4).unwrap();
        }
        let before = long.clone();
        assert!(matches!(
            long.step(1.0, 1e-4),
            Err(Error::Parameter { name: "h", .. })
        ));
        assert_eq!(long, before);
        assert!(matches!(
            Plant::new(PlantConfig {
                drive: DriveParams {
                    dead_time: 1.5,
                    ..DriveParams::IDEAL
                },
                ..PlantConfig::default()
            }),
            Err(Error::Parameter {
                name: "dead_time",
                ..
            })
        ));
    }

    #[test]
    fn velocity_sensors_read_v_and_omega_and_leave_the_position_noise_as_it_was() {
        use crate::rig::SensorParams;
        let positions = SensorParams {
            x_noise: 2e-4,
            theta_noise: 1e-3,
            seed: 9,
            ..SensorParams::IDEAL
        };
        let run = |sensors: SensorParams| {
            let mut plant = Plant::new(PlantConfig {
                sensors,
                ..PlantConfig::default()
            })
            .unwrap();
            (0..100)
                .map(|k| {
                    plant.step(30.0 * libm::sin(k as f64 * 0.02), 1e-3).unwrap();
                    *plant.outputs()
                })
                .collect::<Vec<_>>()
        };
        let without = run(positions);
        let with = run(SensorParams {
            v_resolution: 1e-3,
            v_noise: 5e-3,
            omega_noise: 2e-3,
            ..positions
        });
        for (a, b) in without.iter().zip(&with) {
            // The velocities draw from their own stream: the same position readings.
            assert_eq!((a.x_meas, a.theta_meas), (b.x_meas, b.theta_meas));
            assert_eq!((a.v_meas, a.omega_meas), (a.state.v, a.state.omega));
            assert_eq!(a.state, b.state);
            assert!((b.v_meas / 1e-3 - libm::round(b.v_meas / 1e-3)).abs() < 1e-6);
            assert!((b.v_meas - b.state.v).abs() < 5e-3 * 5.0 + 5e-4);
            assert!((b.omega_meas - b.state.omega).abs() < 2e-3 * 5.0);
        }
        let spread = with
            .iter()
            .map(|y| (y.omega_meas - y.state.omega).powi(2))
            .sum::<f64>()
            / with.len() as f64;
        assert!((1e-3..4e-3).contains(&spread.sqrt()), "σ {}", spread.sqrt());
    }

    /// Saved and restored with every sensor noisy (both noise streams, quantised
    /// velocities) and a lagging drive behind a dead time: the restored plant reads the
    /// same outputs at once (`omega_meas` is not `omega` here) and steps on as the
    /// original, every output bit for bit; one field forgotten in the saved words fails.
    #[test]
    fn a_plant_with_every_sensor_noisy_restores_to_the_bit() {
        use crate::rig::{DriveParams, SensorParams};
        let config = PlantConfig {
            sensors: SensorParams {
                x_resolution: 1e-4,
                x_noise: 2e-4,
                theta_noise: 1e-3,
                v_resolution: 1e-3,
                v_noise: 5e-3,
                omega_noise: 2e-3,
                seed: 11,
                ..SensorParams::IDEAL
            },
            drive: DriveParams {
                tau: 5e-3,
                dead_time: 1.5e-3,
                ..DriveParams::IDEAL
            },
            ..PlantConfig::default()
        };
        let force = |k: usize| 30.0 * libm::sin(k as f64 * 0.02);
        let mut plant = Plant::new(config).unwrap();
        for k in 0..50 {
            plant.step(force(k), 1e-3).unwrap();
        }
        let mut words = Vec::new();
        plant.save(&mut words);
        let mut copy = Plant::new(config).unwrap();
        copy.restore(&mut words.iter()).unwrap();
        let y = plant.outputs();
        assert_ne!(y.omega_meas, y.state.omega);
        assert_eq!(copy.outputs(), y);
        assert_eq!(copy, plant);
        for k in 50..150 {
            plant.step(force(k), 1e-3).unwrap();
            copy.step(force(k), 1e-3).unwrap();
            assert_eq!(copy.outputs(), plant.outputs(), "step {k}");
        }
    }

    /// A step refused behind a dead time rolls the line back. The command that makes the
    /// state not finite was accepted a step earlier (it waited in the line); the refused
    /// step is shorter than the commands in flight and ends inside one, which the step
    /// before had partly used: the plant is the one before the step, and steps on and
    /// refuses where its untouched twin does.
    #[test]
    fn a_step_refused_behind_a_dead_time_loses_nothing() {
        use crate::rig::DriveParams;
        let mut plant = Plant::new(PlantConfig {
            drive: DriveParams {
                dead_time: 1.5e-3,
                ..DriveParams::IDEAL
            },
            ..PlantConfig::default()
        })
        .unwrap();
        plant.step(20.0, 1e-3).unwrap();
        plant.step(1e300, 1e-3).unwrap();
        let twin = plant.clone();
        // 0.5 ms of the 20 N, then the 1e300 N: refused.
        assert!(matches!(
            plant.step(5.0, 0.7e-3),
            Err(Error::Diverged { .. })
        ));
        assert_eq!(plant, twin);
        let mut twin = twin;
        // 0.45 ms more of the 20 N, then the 1e300 N arrives for both.
        for (k, h) in [0.3e-3, 0.15e-3, 0.3e-3].into_iter().enumerate() {
            let (a, b) = (plant.step(5.0, h), twin.step(5.0, h));
            assert_eq!(a.is_ok(), b.is_ok(), "step {k}: {a:?} {b:?}");
            assert_eq!(a.is_ok(), k < 2, "step {k}: {a:?}");
            assert_eq!(plant, twin, "step {k}");
        }
    }

    #[test]
    fn bad_configuration_and_inputs_are_refused_and_lose_nothing() {
        let bad = |f: fn(&mut PlantConfig)| {
            let mut c = PlantConfig::default();
            f(&mut c);
            Plant::new(c).unwrap_err()
        };
        assert!(matches!(
            bad(|c| c.params.cable_length = 0.0),
            Error::Parameter { name: "L", .. }
        ));
        assert!(matches!(
            bad(|c| c.params.payload_mass = -1.0),
            Error::Parameter { name: "m", .. }
        ));
        assert!(matches!(
            bad(|c| c.params.cart_mass = f64::NAN),
            Error::Parameter { name: "M", .. }
        ));
        assert!(matches!(
            bad(|c| c.params.gravity = 0.0),
            Error::Parameter { name: "g", .. }
        ));
        assert!(matches!(
            bad(|c| c.h_max = 0.0),
            Error::Parameter { name: "h_max", .. }
        ));
        assert!(matches!(
            bad(|c| c.initial.theta = f64::INFINITY),
            Error::Parameter { name: "theta0", .. }
        ));

        let mut plant = free_plant(0.1, 1e-4);
        plant.step(1.0, 1e-3).unwrap();
        let before = plant.clone();
        assert!(matches!(
            plant.step(f64::NAN, 1e-3),
            Err(Error::NonFinite { name: "F", .. })
        ));
        assert!(matches!(
            plant.step(1.0, 0.0),
            Err(Error::Parameter { name: "h", .. })
        ));
        assert!(matches!(
            plant.step(1.0, -1e-3),
            Err(Error::Parameter { name: "h", .. })
        ));
        assert!(matches!(
            plant.step(1.0, 1e3),
            Err(Error::Parameter { name: "h", .. })
        ));
        assert!(plant.set_external_disturbance(f64::NAN, 0.0).is_err());
        assert!(matches!(
            plant.step(1e300, 1e-3),
            Err(Error::Diverged { .. })
        ));
        assert_eq!(plant, before);
    }
}
