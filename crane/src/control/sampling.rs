//! What every sampled law shares: the measurement in, the output out, the
//! [`Controller`] trait, and the sample clock and trapezoidal integral each law keeps
//! (`h_k = t_k − t_{k−1}`, `I_k = I_{k−1} + h_k (u_k + u_{k−1}) / 2`).

use crate::error::{Error, finite_input};
use crate::persist::{Persist, take};
use crate::plant::PlantOutputs;

/// What a controller samples at a communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// Cart position `x` [m].
    pub x: f64,
    /// Cart velocity `ẋ` [m/s].
    pub v: f64,
    /// Swing angle `θ` [rad].
    pub theta: f64,
    /// Swing rate `θ̇` [rad/s].
    pub omega: f64,
    /// Force the plant applied over the last interval, `F_applied` [N].
    pub f_applied: f64,
}

impl Measurement {
    /// Refuses a NaN or infinite signal, naming it.
    pub fn validate(&self) -> Result<(), Error> {
        finite_input("x", self.x)?;
        finite_input("v", self.v)?;
        finite_input("theta", self.theta)?;
        finite_input("omega", self.omega)?;
        finite_input("F_applied", self.f_applied)?;
        Ok(())
    }
}

/// What the controller receives from the plant: the sensors' readings (the true state
/// with ideal sensors) and `F_applied`.
impl From<&PlantOutputs> for Measurement {
    fn from(y: &PlantOutputs) -> Self {
        Self {
            x: y.x_meas,
            v: y.v_meas,
            theta: y.theta_meas,
            omega: y.omega_meas,
            f_applied: y.f_applied,
        }
    }
}

/// The force and the diagnostics a controller reports for one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// Force on the cart `F` [N], held until the next sample.
    pub force: f64,
    /// Reference position `x_r` [m] (`P_d` for the regulating baselines).
    pub x_ref: f64,
    /// Tracking error `e = x − x_r` [m].
    pub e: f64,
    /// Sliding variable `s` (TDE-SMC: eq. 11 [m/s]; Wu: `ξ` [m]; Lei: its `s`).
    pub s: f64,
    /// Lumped-disturbance estimate `Ñ` [N] (Wu: 0, Lei: its integral term).
    pub n_hat: f64,
}

/// A sampled controller.
pub trait Controller {
    /// Samples the measurements `y` at time `t` [s] and returns the force to hold
    /// until the next sample. On error nothing of the controller's memory changes.
    fn sample(&mut self, t: f64, y: &Measurement) -> Result<ControlOutput, Error>;
}

/// `sgn` with `sgn(0) = 0` (paper eq. 14).
#[inline]
pub(crate) fn sgn(s: f64) -> f64 {
    if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The time of the previous sample, and the check that time moves forward.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Clock {
    last: Option<f64>,
}

impl Clock {
    /// The interval since the previous sample (`None` at the first), refusing a
    /// non-finite `t` or one that does not move forward.
    pub(crate) fn elapsed(&self, t: f64) -> Result<Option<f64>, Error> {
        finite_input("t", t)?;
        match self.last {
            None => Ok(None),
            Some(last) if t > last => Ok(Some(t - last)),
            Some(_) => Err(Error::Parameter {
                name: "t",
                value: t,
                allowed: "> the previous sample time",
            }),
        }
    }

    pub(crate) fn tick(&mut self, t: f64) {
        self.last = Some(t);
    }
}

impl Persist for Clock {
    fn save(&self, out: &mut Vec<f64>) {
        out.extend([
            f64::from(u8::from(self.last.is_some())),
            self.last.unwrap_or(0.0),
        ]);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let [sampled, last] = take(words, "clock")?;
        self.last = match sampled {
            0.0 => None,
            1.0 => Some(finite_input("last sample time", last)?),
            _ => {
                return Err(Error::NonFinite {
                    name: "clock flag",
                    value: sampled,
                });
            }
        };
        Ok(())
    }
}

/// Trapezoidal integral `∫₀ᵗ y dτ` of a sampled signal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Integral {
    value: f64,
    last: f64,
}

impl Integral {
    /// The integral up to the current sample `y`, `dt` after the previous one
    /// (`None` at the first sample); commit it with [`Integral::commit`].
    pub(crate) fn peek(&self, dt: Option<f64>, y: f64) -> f64 {
        dt.map_or(0.0, |dt| self.value + 0.5 * dt * (self.last + y))
    }

    /// As [`Integral::peek`] for the washed-out integral `İ = y − I/T` (`t_w = T`;
    /// 0: the pure integral): the trapezoid on `e^(−s/T) y`, exact for the decay.
    pub(crate) fn peek_washed_out(&self, dt: Option<f64>, y: f64, t_w: f64) -> f64 {
        match dt {
            Some(dt) if t_w > 0.0 => {
                let d = libm::exp(-dt / t_w);
                d * self.value + 0.5 * dt * (d * self.last + y)
            }
            _ => self.peek(dt, y),
        }
    }

    pub(crate) fn commit(&mut self, value: f64, y: f64) {
        self.value = value;
        self.last = y;
    }
}

impl Persist for Integral {
    fn save(&self, out: &mut Vec<f64>) {
        out.extend([self.value, self.last]);
    }

    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error> {
        let [value, last] = take(words, "integral")?;
        self.value = finite_input("integral", value)?;
        self.last = finite_input("integrand", last)?;
        Ok(())
    }
}

/// Refuses a force that is not finite: the controller diverged.
pub(crate) fn finite_force(force: f64) -> Result<f64, Error> {
    if force.is_finite() {
        Ok(force)
    } else {
        Err(Error::Diverged { what: "F" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sgn_of_zero_is_zero() {
        assert_eq!(
            (sgn(2.0), sgn(-1e-300), sgn(0.0), sgn(-0.0)),
            (1.0, -1.0, 0.0, 0.0)
        );
    }

    #[test]
    fn clocks_and_integrals_restore_what_they_saved_fresh_or_not() {
        let round_trip = |clock: Clock| {
            let mut words = Vec::new();
            clock.save(&mut words);
            let mut back = Clock { last: Some(99.0) };
            back.restore(&mut words.iter()).unwrap();
            back
        };
        assert_eq!(round_trip(Clock::default()), Clock::default());
        let mut ticked = Clock::default();
        ticked.tick(0.25);
        assert_eq!(round_trip(ticked), ticked);
        for bad in [[2.0, 0.0], [1.0, f64::NAN], [0.5, 1.0]] {
            assert!(
                Clock::default().restore(&mut bad.iter()).is_err(),
                "{bad:?}"
            );
        }
        let mut i = Integral::default();
        i.commit(1.5, -0.25);
        let mut words = Vec::new();
        i.save(&mut words);
        let mut back = Integral::default();
        back.restore(&mut words.iter()).unwrap();
        assert_eq!(back, i);
    }

    #[test]
    fn the_washed_out_integral_decays_and_is_the_pure_one_without_washout() {
        let mut i = Integral::default();
        i.commit(2.0, 0.0);
        assert_eq!(
            i.peek_washed_out(Some(0.1), 1.0, 0.0),
            i.peek(Some(0.1), 1.0)
        );
        // With y = 0 it decays as e^(−t/T) exactly.
        let decayed = i.peek_washed_out(Some(0.5), 0.0, 2.0);
        assert!(
            (decayed - 2.0 * libm::exp(-0.25)).abs() < 1e-15,
            "{decayed}"
        );
        assert_eq!(i.peek_washed_out(None, 3.0, 2.0), 0.0);
    }

    #[test]
    fn trapezoid_integrates_a_line_exactly_on_uneven_steps() {
        let mut clock = Clock::default();
        let mut i = Integral::default();
        let mut value = 0.0;
        for t in [0.0, 0.1, 0.15, 0.4, 1.0] {
            let dt = clock.elapsed(t).unwrap();
            value = i.peek(dt, 2.0 * t);
            i.commit(value, 2.0 * t);
            clock.tick(t);
        }
        assert!((value - 1.0).abs() < 1e-15);
        assert!(clock.elapsed(1.0).is_err() && clock.elapsed(f64::NAN).is_err());
    }
}
