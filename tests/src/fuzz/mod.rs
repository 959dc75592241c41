//! One seeded fuzzer over random FMI call sequences and arguments, generic over the two
//! standards: FMI 2.0 Co-Simulation (both FMUs) and Model Exchange (the plant) in
//! [`fmi2`], FMI 3.0 Co-Simulation (both FMUs) and Model Exchange (the plant) in
//! [`fmi3`], through the libraries' raw C functions as `fmi-sys` binds them.
//!
//! The engine ([`engine`]) is the same for every interface: up to four live instances per FMU,
//! made and freed (and freed again) among the calls; most calls (the interface's share)
//! move the state machine on with valid arguments, so that every state is visited often,
//! the rest are any function of the interface with arguments drawn from valid and
//! hostile sets (unknown value references, NaN, ±∞, denormals, huge values, wrong times,
//! `h ≤ 0`, NULL arrays with `n > 0`, wrong vector lengths, freed or foreign FMU states,
//! corrupted serialized bytes).
//!
//! An oracle shadows each instance's state, its time and its stop time, and checks after
//! every call: the status is OK, Discard or Error (never Warning, Pending or Fatal); a
//! call the standard's table does not allow in the shadowed state returns Error (the
//! tables are transcribed from the standards' text independently of `fmi_export`: FMI
//! 2.0.5 §4.2.4 in [`crate::standard`], §3.2.3 in [`fmi2`], FMI 3.0.2 §2.3, §3.2, §4.2 in
//! [`fmi3`]); under FMI 3.0 an allowed call is never refused as an illegal call sequence
//! (FMI 2.0's numbered conditions are per variable, which its table does not hold); an OK
//! read of outputs, states or derivatives is finite; a Co-Simulation step from another
//! time than the shadowed one, with `h ≤ 0`, or past the shadowed stop time returns
//! Error; and the process survives. Now and then in Co-Simulation (a *twin check*) an
//! instance's state is serialized and deserialized into a fresh twin, both take the same
//! step (half the time, where a stop time is set, one that passes it), and their
//! statuses and every output must be equal bit for bit. The run counts the (function,
//! state) pairs it visited: every pair of each table is reached in a long enough run.
//!
//! The seed fixes the calls and arguments; which outcomes follow can also depend on
//! where the allocator puts instances and states (a freed address the allocator hands
//! out again is a live pointer), so a run under valgrind, whose allocator does not reuse
//! addresses at once, tallies differently from a native run of the same seed.
//!
//! `tests/tests/fuzz.rs` runs a bounded budget in CI; `scripts/valgrind.sh` runs one
//! under memcheck; a long run: `cargo run --release -p crane-fmu-tests --bin fuzz-calls
//! -- 2000000 [seed]`.

mod engine;
mod fmi2;
mod fmi3;

pub use engine::{Kind, St, Tally};

/// The functions of `kind`'s table, as the fuzzer names them (FMI 3.0: a pair of calls
/// made as one is named `A+B`).
pub fn functions(kind: Kind) -> &'static [&'static str] {
    match kind {
        Kind::Fmi2Cs | Kind::Fmi2Me => &fmi2::FUNCTIONS,
        Kind::Fmi3Cs | Kind::Fmi3Me => &fmi3::FUNCTIONS,
    }
}

/// Runs `budget` random calls from `seed` over `targets` (each an FMU and one of its
/// interfaces, every call on one of them drawn at random); panics at the first broken
/// property.
pub fn run(targets: &[(&'static str, Kind)], seed: u64, budget: u64) -> Tally {
    let apis = targets
        .iter()
        .map(|&(id, kind)| {
            let api: Box<dyn engine::Api> = match kind {
                Kind::Fmi2Cs | Kind::Fmi2Me => Box::new(fmi2::Fmi2::new(id, kind)),
                Kind::Fmi3Cs | Kind::Fmi3Me => Box::new(fmi3::Fmi3::new(id, kind)),
            };
            (id, api)
        })
        .collect();
    engine::run(apis, seed, budget)
}
