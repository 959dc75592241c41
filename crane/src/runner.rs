//! The closed-loop reference runner: a plant and a controller coupled at
//! communication points `t_k = k·h`, as an FMI master couples the two FMUs
//! (the README's "How to couple them").
//!
//! ```text
//! Gauss–Seidel (controller first):  F_k = C(y(t_k));  plant over [t_k, t_k+h] with F_k
//! Jacobi (step all, then exchange): F_k = C(y(t_k));  plant over [t_k, t_k+h] with F_{k−1}
//!                                   (F_{−1} = 0: coupled inputs start at 0)
//! ```
//!
//! `y(t_k)` are the plant's outputs at `t_k`, including `F_applied`, the force it
//! integrated over `[t_{k−1}, t_k]`.

use crate::control::{ControlOutput, Controller, Measurement};
use crate::error::{Error, positive};
use crate::plant::{Plant, PlantOutputs};

/// How the master exchanges values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coupling {
    /// Controller stepped first, its force handed to the plant for the same step.
    GaussSeidel,
    /// Both stepped on the previous exchange, then values exchanged (one step delay).
    Jacobi,
}

impl Coupling {
    /// Both couplings.
    pub const ALL: [Coupling; 2] = [Coupling::GaussSeidel, Coupling::Jacobi];

    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Coupling::GaussSeidel => "Gauss-Seidel",
            Coupling::Jacobi => "Jacobi",
        }
    }
}

/// Everything sampled during a run.
///
/// The plant columns hold `N + 1` samples, at `t_0 … t_N`; the controller columns
/// hold `N`, the outputs it computed at `t_0 … t_{N−1}`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Communication points `t_k = k·h` [s].
    pub t: Vec<f64>,
    /// The plant's outputs at `t_k`.
    pub plant: Vec<PlantOutputs>,
    /// The controller's outputs at `t_k`, `k < N`.
    pub control: Vec<ControlOutput>,
}

impl Trace {
    fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n + 1),
            plant: Vec::with_capacity(n + 1),
            control: Vec::with_capacity(n),
        }
    }

    /// Cart positions `x(t_k)` [m].
    pub fn x(&self) -> Vec<f64> {
        self.plant.iter().map(|y| y.state.x).collect()
    }

    /// Swing angles `θ(t_k)` [rad].
    pub fn theta(&self) -> Vec<f64> {
        self.plant.iter().map(|y| y.state.theta).collect()
    }
}

/// A run that stopped on an error, with what was sampled until then.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFailure {
    /// Communication point at which it failed [s].
    pub t: f64,
    /// Why.
    pub error: Error,
    /// The samples before the failure.
    pub trace: Trace,
}

/// Couples `plant` and `controller` for `steps` steps of length `h` [s].
pub fn run(
    plant: &mut Plant,
    controller: &mut impl Controller,
    coupling: Coupling,
    h: f64,
    steps: usize,
) -> Result<Trace, Box<RunFailure>> {
    let mut trace = Trace::with_capacity(steps);
    let fail = |t, error, trace| Box::new(RunFailure { t, error, trace });
    if let Err(error) = positive("h", h) {
        return Err(fail(0.0, error, trace));
    }
    let mut held = 0.0;
    for k in 0..steps {
        let t = k as f64 * h;
        let y = *plant.outputs();
        trace.t.push(t);
        trace.plant.push(y);
        let out = match controller.sample(t, &Measurement::from(&y)) {
            Ok(out) => out,
            Err(error) => return Err(fail(t, error, trace)),
        };
        trace.control.push(out);
        let force = match coupling {
            Coupling::GaussSeidel => out.force,
            Coupling::Jacobi => std::mem::replace(&mut held, out.force),
        };
        if let Err(error) = plant.step(force, h) {
            return Err(fail(t, error, trace));
        }
    }
    trace.t.push(steps as f64 * h);
    trace.plant.push(*plant.outputs());
    Ok(trace)
}
