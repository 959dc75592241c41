//! Long fuzzing runs: `fuzz-calls [calls] [seed]` (defaults 1,000,000 and the CI seed)
//! runs `crane_fmu_tests::fuzz` over both packaged FMUs and prints the tally.

fn main() {
    let mut args = std::env::args().skip(1);
    let budget = args
        .next()
        .map_or(1_000_000, |a| a.parse().expect("calls: a number"));
    let seed = args.next().map_or(0x6372_616e_6566_6d75, |a| {
        a.parse().expect("seed: a number")
    });
    let t = crane_fmu_tests::fuzz::run(seed, budget);
    println!("fuzz: seed {seed:#x}, {t}");
}
