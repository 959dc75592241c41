//! Batch mode of the native master (`master::batch`, `crane-batch`): the paper's
//! 16 case × law runs give the reference runner's metrics exactly, bad tables are refused
//! before anything runs with every problem named, and a failing point keeps its row.

use crane::plant::DisturbanceModel;
use crane::runner::Coupling;
use master::batch::{Batch, Settings};
use master::{Fmus, law_and_epsilon};
use studies::paper::{Case, Method};

const KEYS: [&str; 5] = [
    "plant.m",
    "plant.L",
    "plant.disturbance",
    "controller.law",
    "controller.epsilon",
];

fn keys() -> Vec<String> {
    KEYS.map(String::from).to_vec()
}

#[test]
fn the_paper_cases_give_the_reference_runners_metrics_exactly() {
    let fmus = Fmus::import();
    let batch = Batch::new(&fmus, &keys()).unwrap();
    let mut compared = 0;
    for case in Case::ALL {
        for method in Method::ALL {
            let p = case.plant();
            let (law, epsilon) = law_and_epsilon(method);
            let disturbance = match p.disturbance {
                DisturbanceModel::None => "none",
                DisturbanceModel::Paper => "paper",
            };
            let fields = [
                p.params.payload_mass.to_string(),
                p.params.cable_length.to_string(),
                disturbance.to_string(),
                law.to_string(),
                epsilon.to_string(),
            ];
            let fields: Vec<&str> = fields.iter().map(String::as_str).collect();
            let values = batch.parse(&fields).unwrap();
            let settings = Settings {
                band: case.band(),
                ..Settings::DEFAULT
            };
            let row = batch.run(
                &format!("{}-{}", case.name(), method.name()),
                &values,
                &settings,
            );
            let reference = studies::paper::simulate(case, method, Coupling::GaussSeidel)
                .unwrap()
                .metrics;
            let what = format!("{} / {}", case.name(), method.name());
            assert_eq!(row.error, None, "{what}");
            assert!(!row.diverged, "{what}");
            assert_eq!(row.t_s, reference.settling_time, "{what}: t_s");
            assert_eq!(
                row.m_p.to_bits(),
                reference.overshoot.to_bits(),
                "{what}: M_p"
            );
            assert_eq!(
                row.theta_max_deg.to_bits(),
                reference.theta_max_deg.to_bits(),
                "{what}: theta_max"
            );
            assert_eq!(
                row.e_ss.to_bits(),
                reference.steady_state_error.to_bits(),
                "{what}: E_ss"
            );
            assert!(
                row.f_rest_rms.is_finite() && row.f_rest_pp >= 0.0,
                "{what}: {row:?}"
            );
            compared += 1;
        }
    }
    println!("batch: {compared} case × law runs equal the reference runner's metrics bit for bit");
    assert_eq!(compared, 16);
}

#[test]
fn an_unwired_f_applied_is_the_estimate_without_the_force() {
    // A lagging drive that reports its force: leaving F_applied unwired (master.F_applied
    // = false) is force_source = none wired, to the bit; wired, the force changes it.
    let fmus = Fmus::import();
    let keys = [
        "plant.tau_drive",
        "plant.dead_time",
        "plant.disturbance",
        "controller.force_source",
        "master.F_applied",
    ]
    .map(String::from);
    let batch = Batch::new(&fmus, &keys).unwrap();
    let settings = Settings {
        stop_time: 3.0,
        ..Settings::DEFAULT
    };
    let row = |fields: [&str; 5]| {
        let values = batch.parse(&fields).unwrap();
        batch.run(&fields.join("-"), &values, &settings)
    };
    let unwired = row(["0.02", "0.002", "paper", "applied", "false"]);
    let none = row(["0.02", "0.002", "paper", "none", "true"]);
    let wired = row(["0.02", "0.002", "paper", "applied", "true"]);
    assert_eq!(unwired.error, None);
    assert_eq!(format!("{unwired:?}"), format!("{none:?}"));
    assert_ne!(
        wired.theta_max_deg.to_bits(),
        none.theta_max_deg.to_bits(),
        "{wired:?}"
    );
}

#[test]
fn unknown_keys_and_bad_values_are_refused_with_every_problem_named() {
    let fmus = Fmus::import();
    let e = Batch::new(
        &fmus,
        &["plant.mass", "crane.m", "controller.F", "L", "master.F"].map(String::from),
    )
    .unwrap_err();
    for expected in [
        "plant.mass: plant has no variable \"mass\"; its parameters: M, m, L",
        "crane.m: no FMU \"crane\" (plant, controller, master)",
        "controller.F: F is not a parameter",
        "L: not <fmu>.<variable>",
        "master.F: the master's only setting is F_applied",
    ] {
        assert!(e.contains(expected), "{e}\nshould say {expected}");
    }
    let batch = Batch::new(&fmus, &keys()).unwrap();
    let e = batch.parse(&["8", "x", "drag", "wu", "0.1"]).unwrap_err();
    assert!(e.contains("plant.L = \"x\": not a number"), "{e}");
    assert!(
        e.contains("plant.disturbance = \"drag\": not an integer or an item: 1 = none, 2 = paper"),
        "{e}"
    );
    assert!(
        batch
            .parse(&["8", "1.2"])
            .unwrap_err()
            .contains("2 values for 5 columns")
    );
    // Out of range: refused by the FMU itself, its line naming the variable and range.
    let values = batch.parse(&["-1", "1.2", "none", "wu", "0.1"]).unwrap();
    let e = batch.check("range", &values).unwrap_err();
    assert!(e.contains("m = -1") && e.contains("allowed"), "{e}");
    // Two refusals in one FMU: each named in its own words.
    let values = batch.parse(&["-1", "-2", "none", "wu", "0.1"]).unwrap();
    let e = batch.check("ranges", &values).unwrap_err();
    assert!(e.contains("m = -1") && e.contains("L = -2"), "{e}");
}

#[test]
fn a_point_that_fails_keeps_its_row_with_the_reason() {
    let fmus = Fmus::import();
    // Lambda past Lemma 1's bound 2 M_act (M = 24 kg): the estimate's error grows by
    // |1 - Lambda/M_act| > 1 a sample, and the force passes 20 kN within a few samples.
    let batch = Batch::new(&fmus, &["controller.Lambda".to_string()]).unwrap();
    let values = batch.parse(&["100"]).unwrap();
    let row = batch.run("fails", &values, &Settings::DEFAULT);
    assert!(row.diverged, "{row:?}");
    assert_eq!(row.t_s, None);
    let e = row.error.unwrap();
    let t: f64 = e
        .strip_prefix("diverged at t = ")
        .and_then(|rest| rest.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("{e}"));
    assert!(t < 0.1, "{e}");
    // A negative epsilon, which once asked for 41.9 kN at t = 0, is refused before any run.
    let batch = Batch::new(&fmus, &keys()).unwrap();
    let values = batch.parse(&["8", "1.2", "none", "tde_smc", "-5"]).unwrap();
    let e = batch.check("epsilon", &values).unwrap_err();
    assert!(e.contains("epsilon = -5"), "{e}");
}

#[test]
fn the_binary_checks_every_point_before_it_runs_any() {
    let dir = std::env::temp_dir().join(format!("crane-batch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (points, out) = (dir.join("points.csv"), dir.join("out.csv"));
    let bin = env!("CARGO_BIN_EXE_crane-batch");
    std::fs::write(&points, "plant.m,controller.law\n8,wu\n-1,lei\n2,7\n").unwrap();
    let run = std::process::Command::new(bin)
        .arg(&points)
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(
        stderr.contains("2 of 3 points refused, nothing ran"),
        "{stderr}"
    );
    assert!(
        stderr.contains("point 2 (-1,lei)") && stderr.contains("point 3 (2,7)"),
        "{stderr}"
    );
    assert!(!out.exists(), "no output for a refused table");
    std::fs::write(&points, "plant.m,controller.law\n8,wu\n2,lei\n").unwrap();
    let run = std::process::Command::new(bin)
        .arg(&points)
        .arg(&out)
        .args(["--stop-time", "2"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "plant.m,controller.law,t_s,M_p,theta_max_deg,E_ss,F_rest_rms,F_rest_pp,diverged,error"
    );
    assert_eq!(lines.len(), 3, "{text}");
    assert!(
        lines[1].starts_with("8,wu,") && lines[2].starts_with("2,lei,"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
