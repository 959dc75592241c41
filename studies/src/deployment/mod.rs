//! The deployment study: the controllers on a rig rather than in an ideal model. Four
//! scenarios (`R0` ideal as the paper, `R1` position-only sensing with quantised noisy
//! sensors, `R2` as R1 behind a lagging, saturating drive, `R3` as R2 sampled at 10 ms)
//! over the load map `m ∈ {1 … 40} kg × L ∈ {0.5 … 3} m` with the paper's friction and
//! drag, for three controllers: the paper's law (ϵ = 4), the deployable set
//! ([`crane::control::presets::deployable`], shipped as `modelDescription/deployable.ssv`) and Wu et al.
//!
//! A rig without velocity sensors gives a law that needs `ẋ`, `θ̇` the backward
//! differences of the measured positions; a law with an estimator ignores them. The
//! drive reports the force it applied (`F_applied`).
//!
//! Four harsher rigs ([`RIGS`], `R4` … `R7`, the specs `studies/rigs/*.toml` of the
//! tuner) add drives that lag 20–100 ms with dead time, that saturate at 100–150 N and
//! report no force, cheap sensors, velocity sensors and steps of 2–5 ms; on them the
//! tuner's set for each rig ([`crane::control::presets::TUNED`], `docs/deployment/tuned/<rig>.ssv`) runs beside
//! the three controllers.

use crane::Error;
use crane::control::presets::{TUNED, deployable};
use crane::control::{
    ControlOutput, Controller, Estimator, EstimatorParams, Law, Limited, Measurement, Observed,
    TdeSmc, TdeSmcParams, Wu, WuParams,
};
use crane::plant::{DisturbanceModel, Plant, PlantConfig, State};
use crane::rig::presets::{DRIVE, SENSORS};
use crane::rig::{DriveParams, SensorParams};
use crane::trajectory::TrajectoryParams;

pub mod report;

/// One rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// `R0` … `R3`.
    pub name: &'static str,
    /// What the sensors read.
    pub sensors: SensorParams,
    /// Only the positions are measured.
    pub position_only: bool,
    /// The drive.
    pub drive: DriveParams,
    /// The drive reports the force it applied: `F_applied` reaches the controller (else
    /// the controller reads 0 there, an input left unwired).
    pub reports_force: bool,
    /// Communication step [s].
    pub h: f64,
}

/// The four scenarios of the issue.
pub const SCENARIOS: [Scenario; 4] = [
    Scenario {
        name: "R0",
        sensors: SensorParams::IDEAL,
        position_only: false,
        drive: DriveParams::IDEAL,
        reports_force: true,
        h: 1e-3,
    },
    Scenario {
        name: "R1",
        sensors: SENSORS,
        position_only: true,
        drive: DriveParams::IDEAL,
        reports_force: true,
        h: 1e-3,
    },
    Scenario {
        name: "R2",
        sensors: SENSORS,
        position_only: true,
        drive: DRIVE,
        reports_force: true,
        h: 1e-3,
    },
    Scenario {
        name: "R3",
        sensors: SENSORS,
        position_only: true,
        drive: DRIVE,
        reports_force: true,
        h: 1e-2,
    },
];

/// The harsher rigs: the specs `studies/rigs/{slow-drive, cheap-sensors, tachometer,
/// harsh}.toml` (a test keeps them equal).
pub const RIGS: [Scenario; 4] = [
    Scenario {
        name: "R4",
        sensors: RIG_SENSORS_TUNER,
        position_only: true,
        drive: DriveParams {
            tau: 0.02,
            dead_time: 0.002,
            force_max: 150.0,
            rate_max: 0.0,
        },
        reports_force: true,
        h: 1e-3,
    },
    Scenario {
        name: "R5",
        sensors: CHEAP_SENSORS,
        position_only: true,
        drive: DRIVE,
        reports_force: true,
        h: 1e-3,
    },
    Scenario {
        name: "R6",
        sensors: SensorParams {
            v_noise: 2e-3,
            omega_noise: 5e-3,
            ..RIG_SENSORS_TUNER
        },
        position_only: false,
        drive: DriveParams {
            tau: 0.08,
            dead_time: 0.005,
            force_max: 100.0,
            rate_max: 2000.0,
        },
        reports_force: false,
        h: 2e-3,
    },
    Scenario {
        name: "R7",
        sensors: CHEAP_SENSORS,
        position_only: true,
        drive: DriveParams {
            tau: 0.1,
            dead_time: 0.005,
            force_max: 100.0,
            rate_max: 2000.0,
        },
        reports_force: false,
        h: 5e-3,
    },
];

/// The study's sensors as the tuner's specs write them (θ's resolution 8.7e-4 rad).
const RIG_SENSORS_TUNER: SensorParams = SensorParams {
    theta_resolution: 8.7e-4,
    theta_noise: 1.75e-3,
    ..SENSORS
};

/// Sensors 5× the study's: x in 0.5 mm steps with σ 1 mm, θ in 0.2° steps with σ 0.5°.
const CHEAP_SENSORS: SensorParams = SensorParams {
    x_resolution: 5e-4,
    x_noise: 1e-3,
    theta_resolution: 3.49e-3,
    theta_noise: 8.73e-3,
    ..SENSORS
};

/// Scenario `index` of the study: [`SCENARIOS`], then [`RIGS`].
pub fn scenario(index: usize) -> &'static Scenario {
    SCENARIOS
        .get(index)
        .unwrap_or_else(|| &RIGS[index - SCENARIOS.len()])
}

/// How many scenarios the study has.
pub const SCENARIO_COUNT: usize = SCENARIOS.len() + RIGS.len();

/// Payload masses of the load map [kg].
pub const MASSES: [f64; 8] = [1.0, 2.0, 5.0, 8.0, 14.0, 20.0, 30.0, 40.0];
/// Cable lengths of the load map [m].
pub const LENGTHS: [f64; 6] = [0.5, 0.8, 1.2, 1.8, 2.5, 3.0];
/// Length of a run [s].
pub const SECONDS: f64 = 20.0;
/// Target [m].
const P_D: f64 = 3.0;

/// The controllers of the study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Candidate {
    /// The paper's TDE-SMC with ϵ = 4.
    Paper,
    /// The deployable set ([`deployable`]).
    Deployable,
    /// Wu et al. (nominal model).
    Wu,
    /// The tuner's set for the rig ([`TUNED`]; on [`RIGS`] only).
    Tuned,
}

impl Candidate {
    /// The three of every scenario.
    pub const ALL: [Candidate; 3] = [Candidate::Paper, Candidate::Deployable, Candidate::Wu];

    /// Those of [`RIGS`]: the three and the tuner's set.
    pub const ON_RIGS: [Candidate; 4] = [
        Candidate::Paper,
        Candidate::Deployable,
        Candidate::Wu,
        Candidate::Tuned,
    ];

    /// The controllers of scenario `index`.
    pub fn of(index: usize) -> &'static [Candidate] {
        if index < SCENARIOS.len() {
            &Self::ALL
        } else {
            &Self::ON_RIGS
        }
    }

    /// Name in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Candidate::Paper => "paper (ϵ = 4)",
            Candidate::Deployable => "deployable",
            Candidate::Wu => "Wu et al.",
            Candidate::Tuned => "tuned",
        }
    }

    /// A fresh controller for scenario `index`.
    pub fn controller(self, index: usize) -> Result<Observed, Error> {
        let (law, estimator) = match self {
            Candidate::Paper => (
                Law::TdeSmc(TdeSmc::new(TdeSmcParams {
                    trajectory: TrajectoryParams {
                        epsilon: TrajectoryParams::EPSILON_REPRODUCED,
                        ..TrajectoryParams::PAPER
                    },
                    ..TdeSmcParams::PAPER
                })?),
                EstimatorParams::MEASURED,
            ),
            Candidate::Deployable => {
                let (tde, estimator) = deployable();
                (Law::TdeSmc(TdeSmc::new(tde)?), estimator)
            }
            Candidate::Wu => (
                Law::Wu(Wu::new(WuParams::PAPER)?),
                EstimatorParams::MEASURED,
            ),
            Candidate::Tuned => {
                let set = index
                    .checked_sub(SCENARIOS.len())
                    .and_then(|i| TUNED.get(i))
                    .ok_or(Error::Parameter {
                        name: "scenario",
                        value: index as f64,
                        allowed: "a rig of RIGS (the tuner's sets)",
                    })?;
                return set.controller();
            }
        };
        Ok(Observed {
            estimator: Estimator::new(estimator)?,
            controller: Limited::new(law, None)?,
        })
    }
}

/// What one run of the study reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunMetrics {
    /// The loop failed or left the plausible (|F| > 20 kN, |θ| > 90°).
    pub diverged: bool,
    /// Settling time on a 5 % band [s].
    pub settling_time: Option<f64>,
    /// Largest swing [°].
    pub theta_max_deg: f64,
    /// Largest swing from 1 s after `t_s` on [°].
    pub sway_after_deg: Option<f64>,
    /// `|x(t_end) − P_d|` [m].
    pub final_error: f64,
    /// RMS of the force over the last 5 s [N].
    pub rest_rms: f64,
    /// Peak-to-peak of the force over the last 5 s [N].
    pub rest_pp: f64,
}

/// One sample of a run: `(t, x, θ, F)` (the plant's true state; `F` NaN at the end).
pub type Sample = (f64, f64, f64, f64);

/// One 20 s run of `controller` on `scenario` with payload `m` and cable `l`.
pub fn run(scenario: &Scenario, m: f64, l: f64, controller: Observed) -> RunMetrics {
    let (samples, diverged) = simulate(scenario, m, l, controller);
    metrics(&samples, diverged)
}

/// The samples of one run, and whether it diverged (then they stop there).
pub fn simulate(
    scenario: &Scenario,
    m: f64,
    l: f64,
    mut controller: Observed,
) -> (Vec<Sample>, bool) {
    let mut config = PlantConfig {
        disturbance: DisturbanceModel::Paper,
        sensors: scenario.sensors,
        drive: scenario.drive,
        initial: State::default(),
        ..PlantConfig::default()
    };
    config.params.payload_mass = m;
    config.params.cable_length = l;
    let h = scenario.h;
    let steps = (SECONDS / h).round() as usize;
    let mut samples: Vec<Sample> = Vec::with_capacity(steps + 1);
    let outcome = (|| -> Result<(), Error> {
        let mut plant = Plant::new(config)?;
        let mut previous: Option<(f64, f64)> = None;
        for k in 0..steps {
            let t = k as f64 * h;
            let y = *plant.outputs();
            let mut seen = Measurement::from(&y);
            if !scenario.reports_force {
                seen.f_applied = 0.0;
            }
            if scenario.position_only {
                // Backward differences of the readings, for a law that needs velocities.
                let (x0, th0) = previous.unwrap_or((y.x_meas, y.theta_meas));
                seen.v = (y.x_meas - x0) / h;
                seen.omega = (y.theta_meas - th0) / h;
                previous = Some((y.x_meas, y.theta_meas));
            }
            let ControlOutput { force, .. } = controller.sample(t, &seen)?;
            samples.push((t, y.state.x, y.state.theta, force));
            if force.abs() > 2e4 || y.state.theta.abs() > std::f64::consts::FRAC_PI_2 {
                return Err(Error::Diverged {
                    what: "closed loop",
                });
            }
            plant.step(force, h)?;
        }
        let y = plant.outputs();
        samples.push((steps as f64 * h, y.state.x, y.state.theta, f64::NAN));
        Ok(())
    })();
    (samples, outcome.is_err())
}

fn metrics(samples: &[Sample], diverged: bool) -> RunMetrics {
    let band = 0.05 * P_D;
    let last_outside = samples.iter().rposition(|s| (s.1 - P_D).abs() > band);
    let settling_time = match last_outside {
        None => samples.first().map(|s| s.0),
        Some(i) => samples.get(i + 1).map(|s| s.0),
    };
    let theta_max_deg = samples
        .iter()
        .fold(0.0_f64, |a, s| a.max(s.2.abs()))
        .to_degrees();
    let sway_after_deg = settling_time.map(|t_s| {
        samples
            .iter()
            .filter(|s| s.0 >= t_s + 1.0)
            .fold(0.0_f64, |a, s| a.max(s.2.abs()))
            .to_degrees()
    });
    let end = samples.last().map_or(f64::NAN, |s| s.0);
    let rest: Vec<f64> = samples
        .iter()
        .filter(|s| s.0 >= end - 5.0 && s.3.is_finite())
        .map(|s| s.3)
        .collect();
    let n = rest.len().max(1) as f64;
    let rest_rms = libm::sqrt(rest.iter().map(|f| f * f).sum::<f64>() / n);
    let (lo, hi) = rest
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
            (lo.min(f), hi.max(f))
        });
    RunMetrics {
        diverged,
        settling_time: if diverged { None } else { settling_time },
        theta_max_deg,
        sway_after_deg,
        final_error: samples.last().map_or(f64::NAN, |s| (s.1 - P_D).abs()),
        rest_rms,
        rest_pp: if rest.is_empty() { f64::NAN } else { hi - lo },
    }
}

/// One point of the study: scenario, controller, load, metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Index of [`scenario`].
    pub scenario: usize,
    /// The controller.
    pub candidate: Candidate,
    /// Payload [kg].
    pub m: f64,
    /// Cable length [m].
    pub l: f64,
    /// What the run measured.
    pub metrics: RunMetrics,
}

/// One point of the map.
fn point(scenario: usize, candidate: Candidate, m: f64, l: f64) -> Point {
    let controller = candidate
        .controller(scenario)
        .expect("the study's gains are valid");
    Point {
        scenario,
        candidate,
        m,
        l,
        metrics: run(self::scenario(scenario), m, l, controller),
    }
}

/// Every point of the study: the 4 scenarios × 3 controllers and the 4 rigs × 4
/// controllers, × 48 loads, one thread per scenario.
pub fn map() -> Vec<Point> {
    let per_scenario: Vec<Vec<Point>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..SCENARIO_COUNT)
            .map(|scenario| {
                scope.spawn(move || {
                    let mut points = Vec::new();
                    for &candidate in Candidate::of(scenario) {
                        for &m in &MASSES {
                            for &l in &LENGTHS {
                                points.push(point(scenario, candidate, m, l));
                            }
                        }
                    }
                    points
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a study thread"))
            .collect()
    });
    per_scenario.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crane::control::EstimatorChoice;
    use crane::control::presets::TUNED_SPECS;

    #[test]
    fn the_rigs_are_the_tuners_specs() {
        // The specs' `key = value` lines, read plainly (they are flat TOML).
        for (rig, spec) in RIGS.iter().zip(TUNED_SPECS) {
            let path = format!("{}/rigs/{spec}.toml", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(&path).expect("a rig's spec");
            let mut section = "";
            let mut values = std::collections::HashMap::new();
            for line in text
                .lines()
                .map(|l| l.split('#').next().unwrap_or("").trim())
            {
                if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
                    section = name;
                } else if let Some((key, value)) = line.split_once('=') {
                    values.insert(
                        format!("{section}.{}", key.trim()),
                        value.trim().to_string(),
                    );
                }
            }
            let number = |key: &str| -> f64 {
                values[key]
                    .parse()
                    .unwrap_or_else(|_| panic!("{spec}: {key}"))
            };
            let (s, d) = (&rig.sensors, &rig.drive);
            for (key, want) in [
                ("sensors.x_resolution", s.x_resolution),
                ("sensors.x_noise", s.x_noise),
                ("sensors.theta_resolution", s.theta_resolution),
                ("sensors.theta_noise", s.theta_noise),
                ("drive.tau", d.tau),
                ("drive.dead_time", d.dead_time),
                ("drive.F_max", d.force_max),
                ("drive.dF_max", d.rate_max),
                ("loop.step", rig.h),
                ("target.P_d", P_D),
            ] {
                assert_eq!(number(key), want, "{spec}: {key}");
            }
            assert_eq!(
                values["sensors.velocity"] == "true",
                !rig.position_only,
                "{spec}"
            );
            assert_eq!(
                values["drive.reports_force"] == "true",
                rig.reports_force,
                "{spec}"
            );
            if !rig.position_only {
                assert_eq!(number("sensors.v_noise"), s.v_noise, "{spec}");
                assert_eq!(number("sensors.omega_noise"), s.omega_noise, "{spec}");
            }
            assert_eq!(
                values["loads.m"], "[1.0, 40.0]",
                "{spec}: the study's masses"
            );
            assert_eq!(
                values["loads.L"], "[0.5, 3.0]",
                "{spec}: the study's lengths"
            );
        }
    }

    #[test]
    fn the_deployable_set_is_valid_and_off_the_paper_defaults() {
        let (tde, estimator) = deployable();
        assert!(TdeSmc::new(tde).is_ok() && Estimator::new(estimator).is_ok());
        assert_ne!(tde, TdeSmcParams::PAPER);
        assert_eq!(estimator.choice, EstimatorChoice::Kalman);
    }
}
