//! No heap allocation on the plant FMU's step path: 10,000 cycles of `fmi2SetReal(F)`,
//! `fmi2DoStep`, `fmi2GetReal(outputs)` under a counting allocator (see
//! `fmi-export/tests/support/step_path.rs`), ideal and as the deployment study's rig
//! (`modelDescription/rig.ssv`: noisy, quantised sensors and the drive); and 10,000
//! Model Exchange evaluations (`fmi2SetContinuousStates`, `fmi2GetDerivatives`).

#[path = "../../fmi-export/tests/support/step_path.rs"]
mod step_path;

use fmu_plant::PlantFmu;

#[test]
fn set_do_step_get_cycles_do_not_allocate() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/rig.ssv");
    let rig = model_description::ssv::parameters(&std::fs::read_to_string(path).unwrap()).unwrap();
    for parameters in [Vec::new(), rig] {
        let outputs = [
            "x",
            "v",
            "theta",
            "omega",
            "F_applied",
            "x_meas",
            "theta_meas",
        ];
        let (allocations, y) = step_path::allocations::<PlantFmu, 1, 7>(
            &parameters,
            ["F"],
            outputs,
            10_000,
            |k, _| [10.0 * (k as f64 * 1e-3).sin()],
        );
        assert!(y[0] != 0.0, "the cart moved: {y:?}");
        assert_eq!(
            allocations, 0,
            "allocations in 10,000 set + doStep + get cycles with {parameters:?}"
        );
    }
}

#[test]
fn model_exchange_set_states_get_derivatives_cycles_do_not_allocate() {
    let (allocations, dx) = step_path::model_exchange_allocations::<PlantFmu>(10_000);
    assert!(dx[3] < 0.0, "the swing falls back: {dx:?}");
    assert_eq!(
        allocations, 0,
        "allocations in 10,000 set states + get derivatives"
    );
}

#[test]
fn freeing_an_instance_frees_the_fmu_states_it_holds() {
    assert_eq!(
        step_path::bytes_left_by_free::<PlantFmu>(3),
        0,
        "bytes left on the heap"
    );
}
