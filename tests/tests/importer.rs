//! The packaged FMUs, loaded with the `fmi` importer, reproduce the crane core's
//! reference runner sample by sample (SPEC §5: same code, same coupling).

use crane::paper::{self, Case, H, Method};
use crane::runner::Coupling;
use crane_fmu_tests::closed_loop;

/// Largest difference between the FMU loop and the core runner over `steps` steps.
fn max_difference(case: Case, method: Method, coupling: Coupling, steps: usize) -> f64 {
    let fmu = closed_loop(case, method, coupling, H, steps).unwrap();
    let mut plant = crane::plant::Plant::new(case.plant()).unwrap();
    let mut controller = method.controller();
    let core = crane::runner::run(&mut plant, &mut controller, coupling, H, steps).unwrap();
    let end = &core.plant[steps];
    let end_diff = fmu
        .end
        .iter()
        .zip([
            end.state.x,
            end.state.v,
            end.state.theta,
            end.state.omega,
            end.f_applied,
        ])
        .fold(0.0_f64, |d, (a, b)| d.max((a - b).abs()));
    fmu.samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let y = &core.plant[k];
            let expected = [
                y.state.x,
                y.state.v,
                y.state.theta,
                y.state.omega,
                y.f_applied,
            ];
            let plant_diff = s
                .plant
                .iter()
                .zip(expected)
                .fold(0.0_f64, |d, (a, b)| d.max((a - b).abs()));
            plant_diff.max((s.force - core.control[k].force).abs())
        })
        .fold(end_diff, f64::max)
}

#[test]
fn fmu_closed_loops_equal_the_core_runner() {
    for case in [Case::Nominal, Case::LightShort, Case::HeavyLong] {
        for coupling in Coupling::ALL {
            let d = max_difference(case, Method::ProposedReproduced, coupling, paper::STEPS);
            println!(
                "{} {}: max |FMU - core| = {d:e}",
                case.name(),
                coupling.name()
            );
            assert!(d <= 1e-12, "{} {}: {d:e}", case.name(), coupling.name());
        }
    }
}

#[test]
fn every_law_through_the_fmus_equals_the_core_runner() {
    for method in Method::ALL {
        for coupling in Coupling::ALL {
            let d = max_difference(Case::Disturbed, method, coupling, 3000);
            assert!(d <= 1e-12, "{} {}: {d:e}", method.name(), coupling.name());
        }
    }
}
