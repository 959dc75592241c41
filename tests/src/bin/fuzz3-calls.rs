//! Long fuzzing runs of FMI 3.0 and Model Exchange: `fuzz3-calls [calls] [seed]`
//! (defaults 1,000,000 per interface and the CI seed) runs `crane_fmu_tests::fuzz3`
//! over FMI 3.0 Co-Simulation (both FMUs), FMI 3.0 and FMI 2.0 Model Exchange (the
//! plant) and prints each tally.

use crane_fmu_tests::fuzz3::{Kind, run};

fn main() {
    let mut args = std::env::args().skip(1);
    let budget = args
        .next()
        .map_or(1_000_000, |a| a.parse().expect("calls: a number"));
    let seed = args.next().map_or(0x6372_616e_6566_6d75, |a| {
        a.parse().expect("seed: a number")
    });
    for (id, kind) in [
        ("fmu_plant", Kind::Fmi3Cs),
        ("fmu_controller", Kind::Fmi3Cs),
        ("fmu_plant", Kind::Fmi3Me),
        ("fmu_plant", Kind::Fmi2Me),
    ] {
        let t = run(id, kind, seed, budget);
        println!(
            "fuzz3 {id} {kind:?}: seed {seed:#x}, {} calls, {} OK, {} errors, {} pairs",
            t.calls,
            t.ok,
            t.error,
            t.pairs.len()
        );
    }
}
