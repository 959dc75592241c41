//! The seeded fuzzer of `crane_fmu_tests::fuzz3` over FMI 3.0 Co-Simulation (both
//! FMUs), FMI 3.0 Model Exchange and FMI 2.0 Model Exchange (the plant), for a bounded
//! budget per interface: `CRANE_FUZZ3_CALLS` (default 20,000), seed `CRANE_FUZZ_SEED`.
//! Every (function, state) pair of each interface's table must be visited: the run is
//! also the black-box conformance check of those tables.

use crane_fmu_tests::fuzz3::{FUNCTIONS, Kind, run, states};

#[test]
fn random_calls_on_fmi3_and_model_exchange_never_crash_and_follow_the_tables() {
    let budget: u64 = std::env::var("CRANE_FUZZ3_CALLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let seed: u64 = std::env::var("CRANE_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x6372_616e_6566_6d75);
    for (id, kind) in [
        ("fmu_plant", Kind::Fmi3Cs),
        ("fmu_controller", Kind::Fmi3Cs),
        ("fmu_plant", Kind::Fmi3Me),
        ("fmu_plant", Kind::Fmi2Me),
    ] {
        let t = run(id, kind, seed, budget);
        let table = FUNCTIONS.len() * states(kind).len();
        let missing: Vec<_> = FUNCTIONS
            .iter()
            .flat_map(|f| states(kind).iter().map(move |s| (*f, *s)))
            .filter(|p| !t.pairs.contains(p))
            .collect();
        println!(
            "fuzz3 {id} {kind:?}: {} calls, {} OK, {} errors ({} refused by the table), \
             {} of {table} (function, state) pairs visited",
            t.calls,
            t.ok,
            t.error,
            t.refused_by_table,
            t.pairs.len(),
        );
        assert!(
            missing.is_empty(),
            "{id} {kind:?}: pairs never visited: {missing:?}"
        );
        assert!(
            t.ok > budget / 10 && t.refused_by_table > budget / 100,
            "{t:?}"
        );
    }
}
