//! FMU states mean what they say for every law and its memory (the TDE's previous
//! sample with both force sources, the trajectory's anti-sway integral, Wu's ∫ sinθ,
//! Lei's ∫ sgn s, the force limit, the estimators, the filtered estimate): get/set and serialize/deserialize continue exactly
//! as the uninterrupted instance, up to and past the stop time
//! (`fmi-export/tests/support/fmu_state.rs`).

#[path = "../../fmi-export/tests/support/fmu_state.rs"]
mod fmu_state;

use fmu_controller::ControllerFmu;
use fmu_state::{Setting, continues_exactly, restores_before_initialisation};

/// Plant outputs of a moving, swinging crane at step `k` (1 ms).
fn moving(k: usize) -> Vec<(&'static str, f64)> {
    let t = k as f64 * 1e-3;
    vec![
        ("x", 1.5 * (1.0 - (0.8 * t).cos())),
        ("v", 1.2 * (0.8 * t).sin()),
        ("theta", 0.05 * (2.5 * t).sin()),
        ("omega", 0.125 * (2.5 * t).cos()),
        ("F_applied", 30.0 * (1.3 * t).sin() + 5.0),
    ]
}

#[test]
fn every_law_continues_exactly_after_get_set_and_serialize() {
    use Setting::{Boolean, Integer, Real};
    let cases: [&[Setting]; 11] = [
        &[Integer("law", 1), Real("epsilon", 4.0)],
        &[Integer("law", 1), Integer("force_source", 2)],
        &[
            Integer("law", 1),
            Boolean("limit_force", true),
            Real("F_max", 40.0),
        ],
        &[Integer("law", 2)],
        &[Integer("law", 2), Integer("wu_reading", 2)],
        &[Integer("law", 3)],
        &[Integer("law", 3), Integer("lei_reading", 2)],
        // Deployment options: the estimators' states, the filtered estimate, the
        // washed-out integral.
        &[
            Integer("law", 1),
            Integer("estimator", 2),
            Integer("switching", 2),
            Real("tau_N", 0.02),
        ],
        &[
            Integer("law", 1),
            Integer("estimator", 3),
            Integer("switching", 3),
            Real("theta_washout", 3.0),
        ],
        &[Integer("law", 2), Integer("estimator", 2)],
        &[Integer("law", 3), Integer("estimator", 3)],
    ];
    for settings in cases {
        continues_exactly::<ControllerFmu>(settings, 300, moving);
    }
}

#[test]
fn a_state_taken_before_initialisation_restores_the_configuration() {
    use Setting::{Integer, Real};
    restores_before_initialisation::<ControllerFmu>(
        &[
            Integer("estimator", 2),
            Integer("switching", 2),
            Real("Lambda", 5.0),
        ],
        Real("Lambda", 20.0),
        30,
        moving,
    );
}
