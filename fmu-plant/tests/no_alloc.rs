//! No heap allocation on the plant FMU's step path: 10,000 cycles of `fmi2SetReal(F)`,
//! `fmi2DoStep`, `fmi2GetReal(outputs)` under a counting allocator (see
//! `fmi2-export/tests/support/step_path.rs`).

#[path = "../../fmi2-export/tests/support/step_path.rs"]
mod step_path;

use fmu_plant::PlantFmu;

#[test]
fn set_do_step_get_cycles_do_not_allocate() {
    let outputs = ["x", "v", "theta", "omega", "F_applied"];
    let (allocations, y) =
        step_path::allocations::<PlantFmu, 1, 5>(["F"], outputs, 10_000, |k, _| {
            [10.0 * (k as f64 * 1e-3).sin()]
        });
    assert!(y[0] != 0.0, "the cart moved: {y:?}");
    assert_eq!(
        allocations, 0,
        "allocations in 10,000 set + doStep + get cycles"
    );
}
