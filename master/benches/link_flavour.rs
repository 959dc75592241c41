//! The shipped, portable libraries (linked by cargo-zigbuild against glibc 2.17,
//! `target/fmu`) against a baseline build of the same FMUs, side by side in one run: the
//! cost of one `fmi2DoStep` of the controller (TDE-SMC, ϵ = 4, inputs of a moving crane)
//! and of the plant (1 ms, 10 RK4 sub-steps), each through the C ABI as in
//! `fmi_overhead`. The baseline is `target/fmu-native` (this machine's own linker,
//! `scripts/package.sh --native`), or the directory in `CRANE_BASELINE_FMUS` (e.g. the
//! FMUs of an earlier commit).
//!
//! Interleaved rounds, not criterion's one-benchmark-after-the-other: this virtual
//! machine's speed drifts by 10–40 % over minutes (docs/performance.md), so each round
//! times `CALLS` consecutive steps of every build in turn, and the table gives the
//! median over the rounds of each build's time per step and of the per-round ratio.
//!
//! `scripts/package.sh && scripts/package.sh --native && cargo bench -p master --bench link_flavour`

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use master::{fmu_dir, import_from, vr};
use std::path::{Path, PathBuf};
use std::time::Instant;

const H: f64 = 1e-3;
const ROUNDS: usize = 41;
const CALLS: usize = 20_000;

/// An initialised instance of `<dir>/<id>.fmu` with `before` set before initialisation
/// and `inputs` after.
fn initialised(dir: &Path, id: &str, before: &[(&str, f64)], inputs: &[(&str, f64)]) -> InstanceCS {
    let fmu = import_from(dir, id);
    let mut c = fmu.instantiate_cs("bench", false, false).unwrap();
    let set = |c: &mut InstanceCS, values: &[(&str, f64)]| {
        for &(name, value) in values {
            c.set_real(&[vr(&fmu, name)], &[value]).unwrap();
        }
    };
    set(&mut c, before);
    c.setup_experiment(None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut c).unwrap();
    Common::exit_initialization_mode(&mut c).unwrap();
    set(&mut c, inputs);
    c
}

/// Seconds per step of `CALLS` consecutive steps from step `k`.
fn time_steps(c: &mut InstanceCS, k: &mut u64) -> f64 {
    let start = Instant::now();
    for _ in 0..CALLS {
        c.do_step(*k as f64 * H, H, true).unwrap();
        *k += 1;
    }
    start.elapsed().as_secs_f64() / CALLS as f64
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // `cargo bench` passes `--bench`; this harness takes no other argument.
    let baseline = std::env::var_os("CRANE_BASELINE_FMUS")
        .map_or_else(|| fmu_dir().join("../fmu-native"), PathBuf::from);
    println!("portable: {}", fmu_dir().display());
    println!("baseline: {}", baseline.display());
    println!("{ROUNDS} interleaved rounds of {CALLS} consecutive fmi2DoStep calls per build\n");
    let moving = [
        ("x", 0.5),
        ("v", 0.3),
        ("theta", 0.02),
        ("omega", -0.05),
        ("F_applied", 12.0),
    ];
    println!("| fmi2DoStep | portable | baseline | portable / baseline (median of rounds) |");
    println!("|---|---|---|---|");
    type Setup<'a> = (&'a str, &'a [(&'a str, f64)], &'a [(&'a str, f64)]);
    let subjects: [(&str, Setup); 2] = [
        (
            "controller (TDE-SMC, ϵ = 4)",
            ("fmu_controller", &[("epsilon", 4.0)], &moving),
        ),
        (
            "plant (1 ms, 10 RK4 sub-steps)",
            ("fmu_plant", &[], &[("F", 5.0)]),
        ),
    ];
    for (label, (id, before, inputs)) in subjects {
        let mut instances = [
            initialised(&fmu_dir(), id, before, inputs),
            initialised(&baseline, id, before, inputs),
        ];
        let mut k = [0u64; 2];
        let (mut times, mut ratios) = ([Vec::new(), Vec::new()], Vec::new());
        for round in 0..=ROUNDS {
            let t: Vec<f64> = (0..2)
                .map(|b| time_steps(&mut instances[b], &mut k[b]))
                .collect();
            // Round 0 warms both up.
            if round > 0 {
                times[0].push(t[0]);
                times[1].push(t[1]);
                ratios.push(t[0] / t[1]);
            }
        }
        let [portable, base] = times.map(median);
        println!(
            "| {label} | {:.1} ns | {:.1} ns | {:.3} |",
            portable * 1e9,
            base * 1e9,
            median(ratios)
        );
    }
}
