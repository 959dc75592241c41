//! The FMI 3.0 FMUs through the `fmi` crate's FMI 3 importer: the closed loop bit for
//! bit against the FMI 2.0 one for every case × method; and the plant's Model Exchange
//! interface, FMI 3.0 and FMI 2.0, under an importer's own integrator.

use crane::runner::Coupling;
use master::fmi3::{closed_loop3, plant_me3};
use master::model_exchange::{Scheme, integrate, plant_me2};
use master::{Run, closed_loop};
use studies::paper::{Case, Method};

const H: f64 = 1e-3;
const STEPS: usize = 20_000;

fn bits(run: &Run) -> Vec<u64> {
    run.samples
        .iter()
        .flat_map(|s| [s.t, s.force].into_iter().chain(s.plant))
        .chain(run.end)
        .map(f64::to_bits)
        .collect()
}

#[test]
fn the_fmi3_closed_loop_is_the_fmi2_one_bit_for_bit_in_all_16_runs() {
    let mut runs = 0;
    for case in Case::ALL {
        for method in Method::ALL {
            let fmi2 = closed_loop(case, method, Coupling::GaussSeidel, H, STEPS).unwrap();
            let fmi3 = closed_loop3(case, method, H, STEPS).unwrap();
            assert_eq!(fmi2.samples.len(), STEPS);
            assert!(
                bits(&fmi2) == bits(&fmi3),
                "{case:?} {method:?}: FMI 3.0 differs"
            );
            runs += 1;
        }
    }
    println!("{runs} closed loops of {STEPS} steps: FMI 3.0 = FMI 2.0 bit for bit");
    assert_eq!(runs, 16);
}

/// The nominal case under the paper's law through the FMI 2.0 FMUs: the forces and the
/// plant's `(x, theta)` at every communication point.
fn recorded(case: Case) -> (Vec<f64>, Vec<(f64, f64)>) {
    let run = closed_loop(
        case,
        Method::ProposedPrinted,
        Coupling::GaussSeidel,
        H,
        STEPS,
    )
    .unwrap();
    let forces = run.samples.iter().map(|s| s.force).collect();
    let states = run
        .samples
        .iter()
        .map(|s| (s.plant[0], s.plant[2]))
        .chain([(run.end[0], run.end[2])])
        .collect();
    (forces, states)
}

/// The plant under Model Exchange of FMI `standard`, integrated by `scheme`.
fn run_me(
    standard: u8,
    case: Case,
    forces: &[f64],
    substeps: usize,
    scheme: Scheme,
) -> Vec<(f64, f64)> {
    match standard {
        3 => {
            let (mut me, f) = plant_me3(case).unwrap();
            integrate(&mut me, f, forces, H, substeps, scheme).unwrap()
        }
        _ => {
            let (mut me, f) = plant_me2(case).unwrap();
            integrate(&mut me, f, forces, H, substeps, scheme).unwrap()
        }
    }
}

#[test]
fn model_exchange_under_the_plants_own_rk4_is_the_co_simulation_plant_bit_for_bit() {
    for case in [Case::Nominal, Case::Disturbed] {
        let (forces, co_simulation) = recorded(case);
        // The Co-Simulation plant takes ceil(h / h_max) = 10 RK4 sub-steps of 0.1 ms.
        for standard in [3, 2] {
            let me = run_me(standard, case, &forces, 10, Scheme::Rk4);
            let same = me
                .iter()
                .zip(&co_simulation)
                .filter(|(a, b)| a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits())
                .count();
            let all = STEPS + 1;
            assert_eq!(
                same, all,
                "FMI {standard}.0 {case:?}: {same} of {all} points equal"
            );
        }
    }
}

#[test]
fn model_exchange_under_forward_euler_converges_at_first_order() {
    // 2 s of the nominal case's recorded force; the reference is RK4 at 0.1 ms.
    let (forces, _) = recorded(Case::Disturbed);
    let forces = &forces[..2000];
    for standard in [3, 2] {
        let end = |substeps, scheme| {
            *run_me(standard, Case::Disturbed, forces, substeps, scheme)
                .last()
                .unwrap()
        };
        let exact = end(10, Scheme::Rk4);
        let error = |substeps: usize| {
            let e = end(substeps, Scheme::Euler);
            (e.0 - exact.0).hypot(e.1 - exact.1)
        };
        let errors: Vec<f64> = [1, 2, 4].into_iter().map(error).collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!(
            "forward Euler through the FMI {standard}.0 importer: errors {errors:?}, orders {orders:?}"
        );
        for p in &orders {
            assert!((0.9..=1.1).contains(p), "FMI {standard}.0: {orders:?}");
        }
    }
}
