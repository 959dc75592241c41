//! The shipped rig: the sensors and the drive of the plant FMU's rig instance
//! (`modelDescription/rig.ssv`), as data. Off by default: a plant reads these only when
//! a user sets them.

use super::{DriveParams, SensorParams};

/// A rig's position sensors: an encoder of 0.1 mm with σ 0.2 mm, an inclinometer of
/// 0.05° with σ 0.1°, seeded; what the plant FMU's rig instance reads
/// (`modelDescription/rig.ssv`).
pub const SENSORS: SensorParams = SensorParams {
    x_resolution: 1e-4,
    theta_resolution: 0.05 * std::f64::consts::PI / 180.0,
    x_noise: 2e-4,
    theta_noise: 0.1 * std::f64::consts::PI / 180.0,
    seed: 2026,
    ..SensorParams::IDEAL
};

/// A rig's drive: a 5 ms lag, saturating at 200 N; what the plant FMU's rig instance
/// drives with (`modelDescription/rig.ssv`).
pub const DRIVE: DriveParams = DriveParams {
    tau: 5e-3,
    force_max: 200.0,
    ..DriveParams::IDEAL
};
