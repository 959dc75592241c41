//! How the plant FMU's cost grows, through its C ABI (the `fmi` importer's calls):
//!
//! 1. one `fmi2DoStep` of 1 ms with `n` = 1 … 100 RK4 sub-steps (parameter
//!    `h_max = h / n`), nominal crane, constant force;
//! 2. the cost per instance-step when `k` = 1 … 64 plant instances in one process
//!    are stepped round-robin (10 sub-steps each).
//!
//! Each figure is the median over 31 batches of the time per call (a batch lasts about
//! 2 ms); prints both tables in markdown.
//!
//! `cargo run --release -p master --bin fmi-scaling` (FMUs from
//! `scripts/package.sh`).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use master::{import, vr};
use std::time::Instant;

const H: f64 = 1e-3;
const BATCHES: usize = 31;

/// A plant instance with `h_max`, initialised, force 5 N.
fn plant(fmu: &Fmi2Import, name: &str, h_max: f64) -> InstanceCS {
    let mut p = fmu.instantiate_cs(name, false, false).expect("instantiate");
    p.set_real(&[vr(fmu, "h_max")], &[h_max]).expect("h_max");
    p.setup_experiment(None, 0.0, None).expect("setup");
    Common::enter_initialization_mode(&mut p).expect("enter");
    Common::exit_initialization_mode(&mut p).expect("exit");
    p.set_real(&[vr(fmu, "F")], &[5.0]).expect("F");
    p
}

/// Median [ns] over the batches of the time per instance-step, stepping `plants`
/// round-robin `rounds` times per batch; `k` counts the steps taken so far.
fn median_ns(plants: &mut [InstanceCS], k: &mut u64, rounds: usize) -> f64 {
    let mut per_step: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..rounds {
                let t = *k as f64 * H;
                for p in plants.iter_mut() {
                    p.do_step(t, H, true).expect("doStep");
                }
                *k += 1;
            }
            start.elapsed().as_nanos() as f64 / (rounds * plants.len()) as f64
        })
        .collect();
    per_step.sort_by(f64::total_cmp);
    per_step[BATCHES / 2]
}

/// Rounds per batch so that a batch lasts about 2 ms, from a first estimate.
fn rounds_for(plants: &mut [InstanceCS], k: &mut u64) -> usize {
    let start = Instant::now();
    for _ in 0..20 {
        let t = *k as f64 * H;
        for p in plants.iter_mut() {
            p.do_step(t, H, true).expect("doStep");
        }
        *k += 1;
    }
    let per_round = start.elapsed().as_secs_f64() / 20.0;
    ((2e-3 / per_round) as usize).max(1)
}

fn main() {
    let fmu = import("fmu_plant");

    println!("Plant fmi2DoStep of 1 ms against the number of RK4 sub-steps (median ns):\n");
    println!("| sub-steps n | per doStep | per sub-step |");
    println!("|---|---|---|");
    for n in [1u32, 2, 5, 10, 20, 50, 100] {
        // Slightly above h / n so that ceil(h / h_max) is n despite round-off.
        let h_max = H / f64::from(n) * (1.0 + 1e-12);
        assert_eq!((H / h_max).ceil(), f64::from(n));
        let mut plants = [plant(&fmu, "scaling-substeps", h_max)];
        let mut k = 0;
        let rounds = rounds_for(&mut plants, &mut k);
        let ns = median_ns(&mut plants, &mut k, rounds);
        println!("| {n} | {ns:.0} ns | {:.1} ns |", ns / f64::from(n));
    }

    println!(
        "\nPlant instances stepped round-robin in one process, 10 sub-steps each (median ns):\n"
    );
    println!("| instances k | per instance-step | × one instance |");
    println!("|---|---|---|");
    let mut one = None;
    for count in [1usize, 2, 4, 8, 16, 32, 64] {
        let mut plants: Vec<InstanceCS> = (0..count)
            .map(|i| plant(&fmu, &format!("scaling-{i}"), 1e-4))
            .collect();
        let mut k = 0;
        let rounds = rounds_for(&mut plants, &mut k);
        let ns = median_ns(&mut plants, &mut k, rounds);
        let base = *one.get_or_insert(ns);
        println!("| {count} | {ns:.0} ns | {:.2} × |", ns / base);
    }
}
