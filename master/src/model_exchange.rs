//! The plant's Model Exchange interface under an importer's own explicit integrator, the
//! same for FMI 2.0 and FMI 3.0 (an [`Integrand`] per standard's instance): classical
//! RK4 written as the Co-Simulation plant's integrator is, or forward Euler, with the
//! force held over each communication step.

use crate::check;
use fmi::fmi2::instance::{Common, InstanceME, ModelExchange};
use studies::paper::Case;

/// What the integrator asks of a Model Exchange instance of the plant.
pub trait Integrand {
    /// The continuous states `x, v, θ, ω`.
    fn states(&mut self, x: &mut [f64; 4]) -> Result<(), String>;
    /// Sets the input `F` (value reference `vr`).
    fn force(&mut self, vr: u32, f: f64) -> Result<(), String>;
    /// The derivatives at time `t` in state `x`.
    fn derivative(&mut self, t: f64, x: &[f64; 4]) -> Result<[f64; 4], String>;
    /// `…CompletedIntegratorStep`: whether the FMU asks for an event or to stop.
    fn completed(&mut self) -> Result<bool, String>;
}

/// An explicit scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scheme {
    /// Classical RK4, written as the Co-Simulation plant's integrator is.
    Rk4,
    /// Forward Euler.
    Euler,
}

/// Integrates `me` (its `F` at `force_vr`) with `scheme`, `substeps` equal sub-steps per
/// communication step `h`, the force `forces[k]` held over `[t_k, t_k + h)`; returns
/// `(x, theta)` at every `t_k`, `k = 0 … len`.
pub fn integrate(
    me: &mut impl Integrand,
    force_vr: u32,
    forces: &[f64],
    h: f64,
    substeps: usize,
    scheme: Scheme,
) -> Result<Vec<(f64, f64)>, String> {
    let mut x = [0.0; 4];
    me.states(&mut x)?;
    let dt = h / substeps as f64;
    let advanced = |s: &[f64; 4], c: f64, d: &[f64; 4]| [0, 1, 2, 3].map(|i| s[i] + c * d[i]);
    let mut out = vec![(x[0], x[2])];
    for (k, &force) in forces.iter().enumerate() {
        me.force(force_vr, force)?;
        for j in 0..substeps {
            let t = k as f64 * h + j as f64 * dt;
            x = match scheme {
                Scheme::Euler => advanced(&x, dt, &me.derivative(t, &x)?),
                Scheme::Rk4 => {
                    let k1 = me.derivative(t, &x)?;
                    let k2 = me.derivative(t + 0.5 * dt, &advanced(&x, 0.5 * dt, &k1))?;
                    let k3 = me.derivative(t + 0.5 * dt, &advanced(&x, 0.5 * dt, &k2))?;
                    let k4 = me.derivative(t + dt, &advanced(&x, dt, &k3))?;
                    [0, 1, 2, 3]
                        .map(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
                }
            };
            if me.completed()? {
                return Err(format!("an event at t = {t}: the plant has none"));
            }
        }
        out.push((x[0], x[2]));
    }
    Ok(out)
}

/// The FMI 2.0 plant for Model Exchange, load case `case` set, initialised and in
/// Continuous-Time Mode, with the value reference of `F`.
pub fn plant_me2(case: Case) -> Result<(InstanceME, u32), String> {
    let fmu = crate::import("fmu_plant");
    let vr = |n| crate::vr(&fmu, n);
    let mut me = check(
        "instantiate ME",
        fmu.instantiate_me("plant-me2", false, true),
    )?;
    let c = case.plant();
    let disturbance = crate::disturbance_code(case);
    check(
        "plant parameters",
        me.set_real(
            &[vr("m"), vr("L")],
            &[c.params.payload_mass, c.params.cable_length],
        ),
    )?;
    check(
        "disturbance",
        me.set_integer(&[vr("disturbance")], &[disturbance]),
    )?;
    check("setup", me.setup_experiment(None, 0.0, None))?;
    check("enter init", Common::enter_initialization_mode(&mut me))?;
    check("exit init", Common::exit_initialization_mode(&mut me))?;
    check("enter continuous time", me.enter_continuous_time_mode())?;
    Ok((me, vr("F")))
}

impl Integrand for InstanceME {
    fn states(&mut self, x: &mut [f64; 4]) -> Result<(), String> {
        check("states", self.get_continuous_states(x)).map(drop)
    }
    fn force(&mut self, vr: u32, f: f64) -> Result<(), String> {
        check("F", self.set_real(&[vr], &[f])).map(drop)
    }
    fn derivative(&mut self, t: f64, x: &[f64; 4]) -> Result<[f64; 4], String> {
        check("time", self.set_time(t))?;
        check("states", self.set_continuous_states(x))?;
        let mut d = [0.0; 4];
        check("derivatives", self.get_derivatives(&mut d))?;
        Ok(d)
    }
    fn completed(&mut self) -> Result<bool, String> {
        let (mut event, mut terminate) = (false, false);
        check(
            "completed integrator step",
            self.completed_integrator_step(true, &mut event, &mut terminate),
        )?;
        Ok(event || terminate)
    }
}
