//! The shipped parameter sets, as data: the deployable set of the controller FMU's
//! deployable instance (`modelDescription/deployable.ssv`) and the tuner's set for each
//! of four rigs (`docs/deployment/tuned/<rig>.ssv`). The paper's own gains are each
//! law's `PAPER` constant.

use super::{
    Estimator, EstimatorChoice, EstimatorParams, ForceSource, Law, Limited, Observed, Switching,
    TdeSmc, TdeSmcParams,
};
use crate::error::Error;
use crate::trajectory::TrajectoryParams;

/// The deployable set: the TDE-SMC gains and trajectory with the rig options, and its
/// estimator. `modelDescription/deployable.ssv` holds the same values (a test keeps
/// them equal); `docs/deployment.md` measures it.
pub fn deployable() -> (TdeSmcParams, EstimatorParams) {
    let tde = TdeSmcParams {
        lambda: 5.0,
        k: 10.0,
        switching: Switching::Saturation,
        phi: 0.05,
        tau_n: 0.03,
        trajectory: TrajectoryParams {
            epsilon: TrajectoryParams::EPSILON_REPRODUCED,
            theta_washout: 2.0,
            ..TrajectoryParams::PAPER
        },
        ..TdeSmcParams::PAPER
    };
    let estimator = EstimatorParams {
        choice: EstimatorChoice::Kalman,
        q_x: 100.0,
        q_theta: 1000.0,
        ..EstimatorParams::MEASURED
    };
    (tde, estimator)
}

/// A set the tuner wrote (`scripts/tune.sh`): the TDE-SMC, its estimator and the
/// controller's own force limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tuned {
    /// The gains, the trajectory and the rig options.
    pub tde: TdeSmcParams,
    /// Where `ẋ`, `θ̇` come from.
    pub estimator: EstimatorParams,
    /// `limit_force` with `F_max` (`None`: off).
    pub f_max: Option<f64>,
}

impl Tuned {
    /// A fresh controller of the set.
    pub fn controller(&self) -> Result<Observed, Error> {
        Ok(Observed {
            estimator: Estimator::new(self.estimator)?,
            controller: Limited::new(Law::TdeSmc(TdeSmc::new(self.tde)?), self.f_max)?,
        })
    }
}

/// The tuner's set for each rig of [`TUNED_SPECS`]: `scripts/tune.sh
/// studies/rigs/<spec>.toml` wrote `docs/deployment/tuned/<spec>.ssv` (with its report,
/// `<spec>.md`), and these are its values (a test in `fmu-controller` keeps them equal).
pub const TUNED: [Tuned; 4] = [
    // slow-drive
    Tuned {
        tde: TdeSmcParams {
            lambda: 5.0,
            k_x: 5.0,
            k: 5.0,
            tau_n: 0.1,
            switching: Switching::Saturation,
            trajectory: TrajectoryParams {
                epsilon: 4.0,
                theta_washout: 2.0,
                ..TrajectoryParams::PAPER
            },
            ..TdeSmcParams::PAPER
        },
        estimator: EstimatorParams {
            choice: EstimatorChoice::Kalman,
            q_x: 1.0,
            q_theta: 10.0,
            sigma_x: 0.00020207259421636903,
            sigma_theta: 0.0017679295800455401,
            ..EstimatorParams::MEASURED
        },
        f_max: Some(150.0),
    },
    // cheap-sensors
    Tuned {
        tde: TdeSmcParams {
            lambda: 3.0,
            k_x: 5.0,
            k: 5.0,
            tau_n: 0.1,
            switching: Switching::Saturation,
            trajectory: TrajectoryParams {
                epsilon: 4.0,
                theta_washout: 2.0,
                ..TrajectoryParams::PAPER
            },
            ..TdeSmcParams::PAPER
        },
        estimator: EstimatorParams {
            choice: EstimatorChoice::Kalman,
            q_x: 1.0,
            q_theta: 10.0,
            sigma_x: 0.001010362971081845,
            sigma_theta: 0.008787941074753138,
            ..EstimatorParams::MEASURED
        },
        f_max: Some(200.0),
    },
    // tachometer
    Tuned {
        tde: TdeSmcParams {
            lambda: 5.0,
            k: 10.0,
            tau_n: 0.1,
            switching: Switching::Saturation,
            force_source: ForceSource::None,
            trajectory: TrajectoryParams {
                epsilon: 4.0,
                theta_washout: 2.0,
                ..TrajectoryParams::PAPER
            },
            ..TdeSmcParams::PAPER
        },
        estimator: EstimatorParams {
            choice: EstimatorChoice::Kalman,
            q_x: 1.0,
            q_theta: 10.0,
            sigma_x: 0.00020207259421636903,
            sigma_theta: 0.0017679295800455401,
            ..EstimatorParams::MEASURED
        },
        f_max: Some(100.0),
    },
    // harsh
    Tuned {
        tde: TdeSmcParams {
            lambda: 5.0,
            k_x: 7.0,
            k: 7.0,
            tau_n: 0.1,
            switching: Switching::Saturation,
            force_source: ForceSource::None,
            trajectory: TrajectoryParams {
                epsilon: 4.0,
                theta_washout: 2.0,
                ..TrajectoryParams::PAPER
            },
            ..TdeSmcParams::PAPER
        },
        estimator: EstimatorParams {
            choice: EstimatorChoice::Kalman,
            q_x: 10.0,
            q_theta: 100.0,
            sigma_x: 0.001010362971081845,
            sigma_theta: 0.008787941074753138,
            ..EstimatorParams::MEASURED
        },
        f_max: Some(100.0),
    },
];

/// The rig specs under `studies/rigs/` that [`TUNED`]'s sets were tuned for, in order.
pub const TUNED_SPECS: [&str; 4] = ["slow-drive", "cheap-sensors", "tachometer", "harsh"];
