//! FMU states mean what they say for the plant: its state, `F_applied`, the external
//! disturbances, the paper's friction and drag, the sensors' noise generator and the
//! drive continue exactly as the uninterrupted
//! instance after get/set and serialize/deserialize, up to and past the stop time
//! (`fmi-export/tests/support/fmu_state.rs`).

#[path = "../../fmi-export/tests/support/fmu_state.rs"]
mod fmu_state;

use fmu_plant::PlantFmu;
use fmu_state::{Setting, continues_exactly, restores_before_initialisation};

#[test]
fn the_plant_continues_exactly_after_get_set_and_serialize() {
    use Setting::{Integer, Real};
    let drive = |k: usize| {
        let t = k as f64 * 1e-3;
        vec![
            ("F", 40.0 * (3.0 * t).sin() + 10.0),
            ("d1_ext", 2.0 * t.cos()),
            ("d2_ext", 0.3 * (2.0 * t).sin()),
        ]
    };
    for settings in [
        &[
            Integer("disturbance", 2),
            Real("theta0", 0.1),
            Real("v0", -0.2),
        ][..],
        &[Real("m", 2.0), Real("L", 0.8), Real("h_max", 3e-4)][..],
        // The rig: quantised, noisy sensors (their generator continues exactly) and a
        // drive with lag, saturation and rate limit.
        &[
            Real("x_resolution", 1e-4),
            Real("theta_resolution", 8.7e-4),
            Real("x_noise", 2e-4),
            Real("theta_noise", 1.7e-3),
            Integer("noise_seed", 12345),
            Real("tau_drive", 5e-3),
            Real("F_drive_max", 30.0),
            Real("dF_drive_max", 4000.0),
        ][..],
    ] {
        continues_exactly::<PlantFmu>(settings, 300, drive);
    }
}

#[test]
fn a_state_taken_before_initialisation_restores_the_configuration() {
    use Setting::{Integer, Real};
    restores_before_initialisation::<PlantFmu>(
        &[
            Integer("disturbance", 2),
            Real("x_noise", 2e-4),
            Real("m", 3.0),
        ],
        Real("m", 30.0),
        30,
        |k| vec![("F", 10.0 + k as f64)],
    );
}
