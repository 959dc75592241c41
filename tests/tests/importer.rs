//! The packaged FMUs, loaded with the `fmi` importer, reproduce the crane core's
//! reference runner bit for bit (SPEC §5: same code, same coupling): all 16 case ×
//! law runs, 20 s each, under both couplings, every sample of every signal the master
//! records (the plant's `x, v, theta, omega, F_applied` at `t_0 … t_N`, the controller's
//! `F` at `t_0 … t_{N−1}`) equal with `==`.

use crane::runner::Coupling;
use master::{Fmus, closed_loop_with};
use studies::paper::{Case, H, Method, STEPS};

/// The first sample where the FMU loop and the core runner differ, if any.
fn first_difference(fmus: &Fmus, case: Case, method: Method, coupling: Coupling) -> Option<String> {
    let fmu = closed_loop_with(fmus, case, method, coupling, H, STEPS).unwrap();
    let mut plant = crane::plant::Plant::new(case.plant()).unwrap();
    let mut controller = method.controller();
    let core = crane::runner::run(&mut plant, &mut controller, coupling, H, STEPS).unwrap();
    assert_eq!(fmu.samples.len(), STEPS);
    let plant_at = |k: usize| {
        let y = &core.plant[k];
        [
            y.state.x,
            y.state.v,
            y.state.theta,
            y.state.omega,
            y.f_applied,
        ]
    };
    for (k, s) in fmu.samples.iter().enumerate() {
        if s.plant != plant_at(k) || s.force != core.control[k].force || s.t != core.t[k] {
            return Some(format!(
                "t_{k}: FMUs {:?} F = {}, core {:?} F = {}",
                s.plant,
                s.force,
                plant_at(k),
                core.control[k].force
            ));
        }
    }
    (fmu.end != plant_at(STEPS))
        .then(|| format!("t_N: FMUs {:?}, core {:?}", fmu.end, plant_at(STEPS)))
}

#[test]
fn every_case_and_law_through_the_fmus_equals_the_core_runner_bit_for_bit() {
    let fmus = Fmus::import();
    let mut runs = 0;
    for case in Case::ALL {
        for method in Method::ALL {
            for coupling in Coupling::ALL {
                if let Some(d) = first_difference(&fmus, case, method, coupling) {
                    panic!("{} {} {}: {d}", case.name(), method.name(), coupling.name());
                }
                runs += 1;
            }
        }
    }
    println!("importer: {runs} runs of {STEPS} steps equal the core runner bit for bit");
    assert_eq!(runs, 32);
}
