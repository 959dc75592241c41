//! The workload `scripts/valgrind.sh` runs under valgrind's memcheck: through the
//! packaged FMUs' C functions (as any host calls them), for each FMU
//!
//! 1. `cycles` × instantiate → (every other instance: the shipped parameter set,
//!    `modelDescription/rig.ssv` or `deployable.ssv`: sensor noise, drive, Kalman
//!    filter) → set up → initialise → 20 steps with inputs and outputs
//!    → an FMU state taken, serialized, deserialized, set and freed → terminate → free;
//!    every tenth instance is freed with a state still held (the FMU frees it) and then
//!    freed a second time (ignored);
//! 2. `cycles` × get → serialize → free of FMU states on one instance mid-run.
//!
//! Usage: `leak-cycles [cycles]` (default 1000). Exits non-zero on any unexpected status.

use crane_fmu_tests::host::{Host, OK};
use fmi::fmi2::binding::{Fmi2Binding, fmi2Component, fmi2FMUstate};
use model_description::ssv::Value;
use std::ptr::null_mut;

fn check(what: &str, status: u32) {
    if status != OK {
        eprintln!("{what}: status {status}");
        std::process::exit(1);
    }
}

/// Serializes FMU state `state` of instance `c`.
///
/// # Safety
/// `c` is a live instance of `lib` and `state` a live state of it.
unsafe fn serialize(lib: &Fmi2Binding, c: fmi2Component, state: fmi2FMUstate) -> Vec<i8> {
    let mut size = 0;
    // SAFETY: by the caller's contract; `size` and `bytes` are valid for the calls.
    unsafe {
        check("size", lib.fmi2SerializedFMUstateSize(c, state, &mut size));
        let mut bytes = vec![0; size];
        check(
            "serialize",
            lib.fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
        );
        bytes
    }
}

/// The shipped parameter set `name` (`modelDescription/<name>.ssv`).
fn shipped(name: &str) -> Vec<(String, Value)> {
    let path = format!(
        "{}/../modelDescription/{name}.ssv",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    model_description::ssv::parameters(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn main() {
    let cycles: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("cycles: a number"))
        .unwrap_or(1000);
    let h = 1e-3;
    for (id, input, output, set) in [
        ("fmu_plant", "F", "x", "rig"),
        ("fmu_controller", "x", "F", "deployable"),
    ] {
        let host = Host::new(id);
        let set: Vec<(u32, Value)> = shipped(set)
            .into_iter()
            .map(|(name, value)| (host.vr(&name), value))
            .collect();
        let lib = &host.lib;
        let (u, y) = (host.vr(input), host.vr(output));
        // SAFETY: every instance is live between its instantiate and free; every array
        // passed holds the number of elements given.
        unsafe {
            for k in 0..cycles {
                let c = host.instantiate(&format!("cycle-{k}"));
                assert!(!c.is_null(), "instantiate");
                for (vr, value) in set.iter().filter(|_| k % 2 == 1) {
                    let status = match *value {
                        Value::Real(x) => lib.fmi2SetReal(c, vr, 1, &x),
                        Value::Integer(i) => lib.fmi2SetInteger(c, vr, 1, &i),
                        Value::Boolean(b) => lib.fmi2SetBoolean(c, vr, 1, &i32::from(b)),
                    };
                    check("set parameter", status);
                }
                check("setup", lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0));
                check("enter", lib.fmi2EnterInitializationMode(c));
                check("exit", lib.fmi2ExitInitializationMode(c));
                let mut out = 0.0;
                for j in 0..20 {
                    check("set", lib.fmi2SetReal(c, &u, 1, &(0.1 * j as f64)));
                    check("step", lib.fmi2DoStep(c, j as f64 * h, h, 1));
                    check("get", lib.fmi2GetReal(c, &y, 1, &mut out));
                }
                let mut state = null_mut();
                check("get state", lib.fmi2GetFMUstate(c, &mut state));
                let bytes = serialize(lib, c, state);
                let size = bytes.len();
                let mut copy = null_mut();
                check(
                    "deserialize",
                    lib.fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut copy),
                );
                check("set state", lib.fmi2SetFMUstate(c, copy));
                check("free copy", lib.fmi2FreeFMUstate(c, &mut copy));
                check("terminate", lib.fmi2Terminate(c));
                if k % 10 == 0 {
                    // The host forgets a state: fmi2FreeInstance frees it. A second
                    // fmi2FreeInstance on the same pointer is ignored.
                    lib.fmi2FreeInstance(c);
                    lib.fmi2FreeInstance(c);
                } else {
                    check("free state", lib.fmi2FreeFMUstate(c, &mut state));
                    lib.fmi2FreeInstance(c);
                }
            }
            let c = host.instantiate("state-cycles");
            check("setup", lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0));
            check("enter", lib.fmi2EnterInitializationMode(c));
            check("exit", lib.fmi2ExitInitializationMode(c));
            check("step", lib.fmi2DoStep(c, 0.0, h, 1));
            for _ in 0..cycles {
                let mut state = null_mut();
                check("get state", lib.fmi2GetFMUstate(c, &mut state));
                check("reuse state", lib.fmi2GetFMUstate(c, &mut state));
                serialize(lib, c, state);
                check("free state", lib.fmi2FreeFMUstate(c, &mut state));
            }
            lib.fmi2FreeInstance(c);
        }
        println!("{id}: {cycles} instance cycles and {cycles} FMU-state cycles");
    }
}
