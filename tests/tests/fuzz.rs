//! The seeded fuzzer of `crane_fmu_tests::fuzz` (random FMI call sequences and
//! arguments against a shadow of each standard's state machine, the communication point
//! and the stop time, with twin checks of serialized states) for a bounded budget, seed
//! `CRANE_FUZZ_SEED`:
//! - FMI 2.0 Co-Simulation, both FMUs together: `CRANE_FUZZ_CALLS` calls (default
//!   100,000, what CI runs);
//! - FMI 3.0 Co-Simulation (each FMU), FMI 3.0 and FMI 2.0 Model Exchange (the plant):
//!   `CRANE_FUZZ3_CALLS` calls each (default 60,000), and every (function, state) pair
//!   of each table visited: the run is also the black-box conformance check of those
//!   tables.

use crane_fmu_tests::fuzz::{Kind, functions, run};

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

const SEED: u64 = 0x6372_616e_6566_6d75;

#[test]
fn random_call_sequences_never_crash_and_follow_the_state_machine() {
    let budget = env("CRANE_FUZZ_CALLS", 100_000);
    let seed = env("CRANE_FUZZ_SEED", SEED);
    let t = run(
        &[
            ("fmu_plant", Kind::Fmi2Cs),
            ("fmu_controller", Kind::Fmi2Cs),
        ],
        seed,
        budget,
    );
    println!("fuzz Fmi2Cs: seed {seed:#x}, {t}");
    // Each oracle verdict happened, often: the shadow's predicted refusals (a step from
    // a wrong time or past the stop time), and the twin checks (serialize, deserialize
    // into a fresh instance, step both alike).
    assert!(t.twins > budget / 500, "twin checks: {t}");
    assert!(
        t.past_stop > budget / 10_000,
        "steps past the stop time: {t}"
    );
    assert!(
        t.predicted_refusals > t.past_stop,
        "steps from a wrong time: {t}"
    );
    assert!(
        t.steps_ok > budget / 100,
        "the fuzzer must reach stepping: {t}"
    );
    assert!(
        Kind::Fmi2Cs
            .states()
            .iter()
            .all(|s| t.visits.get(s).copied().unwrap_or(0) > budget / 1000),
        "every state visited: {t}"
    );
    assert!(t.error > 0 && t.ok > 0 && t.discard > 0, "{t}");
}

#[test]
fn random_calls_on_fmi3_and_model_exchange_never_crash_and_follow_the_tables() {
    let budget = env("CRANE_FUZZ3_CALLS", 60_000);
    let seed = env("CRANE_FUZZ_SEED", SEED);
    for (id, kind) in [
        ("fmu_plant", Kind::Fmi3Cs),
        ("fmu_controller", Kind::Fmi3Cs),
        ("fmu_plant", Kind::Fmi3Me),
        ("fmu_plant", Kind::Fmi2Me),
    ] {
        let t = run(&[(id, kind)], seed, budget);
        let table = functions(kind).len() * kind.states().len();
        let missing: Vec<_> = functions(kind)
            .iter()
            .flat_map(|f| kind.states().iter().map(move |s| (*f, *s)))
            .filter(|p| !t.pairs.contains(p))
            .collect();
        println!("fuzz {id} {kind:?}: seed {seed:#x}, {t}; of {table} pairs in the table");
        assert!(
            missing.is_empty(),
            "{id} {kind:?}: pairs never visited: {missing:?}"
        );
        assert!(
            t.ok > budget / 10 && t.refused_by_table > budget / 100,
            "{id} {kind:?}: {t}"
        );
        if kind == Kind::Fmi3Cs {
            assert!(
                t.twins > budget / 500 && t.steps_ok > budget / 100,
                "{id} {kind:?}: {t}"
            );
        }
    }
}
