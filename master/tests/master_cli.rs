//! The native master binary prints the metrics of the core runner for the same run, and
//! refuses unknown arguments with a usage message.

use crane::runner::Coupling;
use std::process::Command;
use studies::paper::{Case, Method, simulate};

#[test]
fn native_master_prints_the_runner_metrics() {
    let out = std::env::temp_dir().join("crane-master-test.csv");
    let run = Command::new(env!("CARGO_BIN_EXE_crane-master"))
        .args(["disturbed", "wu", "jacobi"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let line = String::from_utf8(run.stdout).unwrap();
    let m = simulate(Case::Disturbed, Method::Wu, Coupling::Jacobi)
        .unwrap()
        .metrics;
    assert_eq!(m.settling_time, None);
    assert!(line.contains("t_s = N/A"), "{line}");
    assert!(
        line.contains(&format!("E_ss = {:.4} m", m.steady_state_error)),
        "{line}"
    );
    assert!(
        line.contains(&format!("theta_max = {:.3} deg", m.theta_max_deg)),
        "{line}"
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 1 + 20_000);
}

#[test]
fn native_master_refuses_unknown_arguments() {
    let run = Command::new(env!("CARGO_BIN_EXE_crane-master"))
        .args(["windy", "wu", "gs"])
        .output()
        .unwrap();
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("unknown case \"windy\""));
}
