//! Long fuzzing runs: `fuzz-calls [calls] [seed]` (defaults 1,000,000 and the CI seed)
//! runs `crane_fmu_tests::fuzz` over FMI 2.0 Co-Simulation (both FMUs together), then
//! `CRANE_FUZZ3_CALLS` calls (default: `calls`) each over FMI 3.0 Co-Simulation (each
//! FMU), FMI 3.0 and FMI 2.0 Model Exchange (the plant), and prints each tally.

use crane_fmu_tests::fuzz::{Kind, run};

fn main() {
    let mut args = std::env::args().skip(1);
    let budget = args
        .next()
        .map_or(1_000_000, |a| a.parse().expect("calls: a number"));
    let seed = args.next().map_or(0x6372_616e_6566_6d75, |a| {
        a.parse().expect("seed: a number")
    });
    let runs: [&[(&str, Kind)]; 5] = [
        &[
            ("fmu_plant", Kind::Fmi2Cs),
            ("fmu_controller", Kind::Fmi2Cs),
        ],
        &[("fmu_plant", Kind::Fmi3Cs)],
        &[("fmu_controller", Kind::Fmi3Cs)],
        &[("fmu_plant", Kind::Fmi3Me)],
        &[("fmu_plant", Kind::Fmi2Me)],
    ];
    let others = std::env::var("CRANE_FUZZ3_CALLS")
        .map_or(budget, |a| a.parse().expect("CRANE_FUZZ3_CALLS: a number"));
    for (k, targets) in runs.into_iter().enumerate() {
        let t = run(targets, seed, if k == 0 { budget } else { others });
        println!("fuzz {targets:?}: seed {seed:#x}, {t}");
    }
}
