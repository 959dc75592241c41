//! The seeded fuzzer of `crane_fmu_tests::fuzz` (random FMI call sequences and
//! arguments against a shadow of the standard's state machine, the communication point
//! and the stop time, with twin checks of serialized states) for a bounded budget:
//! `CRANE_FUZZ_CALLS` (default 100,000, what CI runs), seed `CRANE_FUZZ_SEED`.

#[test]
fn random_call_sequences_never_crash_and_follow_the_state_machine() {
    let budget: u64 = std::env::var("CRANE_FUZZ_CALLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    let seed: u64 = std::env::var("CRANE_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x6372_616e_6566_6d75);
    let t = crane_fmu_tests::fuzz::run(seed, budget);
    println!("fuzz: seed {seed:#x}, {t}");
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
        t.visits.iter().all(|&v| v > budget / 1000),
        "every state visited: {t}"
    );
    assert!(t.error > 0 && t.ok > 0 && t.discard > 0, "{t}");
}
