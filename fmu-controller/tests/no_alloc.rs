//! No heap allocation on the controller FMU's step path: 10,000 cycles of
//! `fmi2SetReal(x, v, theta, omega, F_applied)`, `fmi2DoStep`, `fmi2GetReal(F, x_ref, e,
//! s, N_hat)` under a counting allocator (see `fmi-export/tests/support/step_path.rs`),
//! with the paper's parameters and with the deployable set (`modelDescription/deployable.ssv`:
//! the Kalman filter, sat switching, the filtered estimate, the wash-out).

#[path = "../../fmi-export/tests/support/step_path.rs"]
mod step_path;

use fmi_export::table::Value;
use fmu_controller::ControllerFmu;

fn deployable() -> Vec<(String, Value)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/deployable.ssv"
    );
    model_description::ssv::parameters(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn set_do_step_get_cycles_do_not_allocate() {
    for parameters in [Vec::new(), deployable()] {
        cycles(&parameters);
    }
}

fn cycles(parameters: &[(String, Value)]) {
    let inputs = ["x", "v", "theta", "omega", "F_applied"];
    let outputs = ["F", "x_ref", "e", "s", "N_hat"];
    // A crane that swings and drifts toward the target, the force of the last step applied.
    let (allocations, y) = step_path::allocations::<ControllerFmu, 5, 5>(
        parameters,
        inputs,
        outputs,
        10_000,
        |k, y| {
            let t = k as f64 * 1e-3;
            [
                0.3 * t,
                0.3,
                0.05 * (3.0 * t).sin(),
                0.15 * (3.0 * t).cos(),
                y[0],
            ]
        },
    );
    assert!(
        y.iter().all(|v| v.is_finite()) && y[0] != 0.0,
        "outputs {y:?}"
    );
    assert_eq!(
        allocations, 0,
        "allocations in 10,000 set + doStep + get cycles with {parameters:?}"
    );
}

#[test]
fn freeing_an_instance_frees_the_fmu_states_it_holds() {
    assert_eq!(
        step_path::bytes_left_by_free::<ControllerFmu>(3),
        0,
        "bytes left on the heap"
    );
}
