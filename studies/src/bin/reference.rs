//! Writes the reference runner's results for every case × method × coupling, for the
//! Python suite and the main job to compare against (never typed-in numbers):
//!
//! - `<dir>/<case>_<method>_<coupling>.csv`: `t, x, v, theta, omega, F_applied, F, x_ref`
//!   at `t_0 … t_N` (the controller's columns are those it computed at `t_k`, empty at
//!   `t_N`);
//! - `<dir>/rig_deployable_<coupling>.csv`: the same columns for the deployable
//!   controller on the deployment study's rig R2 (the disturbed case);
//! - `<dir>/metrics.csv`: the metrics of every run of the paper;
//! - `<dir>/paper.csv`: the paper's published values (Tables 1 and 2).
//!
//! `cargo run --release -p studies --bin reference -- <dir>`

use crane::plant::Plant;
use crane::runner::{self, Coupling, Trace};
use std::fmt::Write;
use studies::deployment;
use studies::paper::{self, Case, Method, Published};

/// File-name form of a method.
fn method_id(m: Method) -> &'static str {
    match m {
        Method::ProposedPrinted => "proposed_eps0.1",
        Method::ProposedReproduced => "proposed_eps4",
        Method::Wu => "wu",
        Method::Lei => "lei",
    }
}

fn coupling_id(c: Coupling) -> &'static str {
    match c {
        Coupling::GaussSeidel => "gs",
        Coupling::Jacobi => "jacobi",
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:?}"))
}

/// A trace as CSV: `t, x, v, theta, omega, F_applied, F, x_ref` at `t_0 … t_N`, the
/// controller's columns empty at `t_N`.
fn trace_csv(trace: &Trace) -> String {
    let mut csv = String::from("t,x,v,theta,omega,F_applied,F,x_ref\n");
    for (k, (t, y)) in trace.t.iter().zip(&trace.plant).enumerate() {
        let s = y.state;
        let _ = write!(
            csv,
            "{t:?},{:?},{:?},{:?},{:?},{:?},",
            s.x, s.v, s.theta, s.omega, y.f_applied
        );
        let _ = match trace.control.get(k) {
            Some(c) => writeln!(csv, "{:?},{:?}", c.force, c.x_ref),
            None => writeln!(csv, ","),
        };
    }
    csv
}

/// The deployable controller on the deployment study's rig R2 (its sensors and drive, the
/// paper's friction and drag, the nominal load), 20 s at 1 ms: what the SSP's variant
/// `Deployable.ssd` runs with the disturbed case's parameters.
fn rig_deployable(coupling: Coupling) -> Trace {
    let rig = deployment::SCENARIOS[2];
    let mut config = Case::Disturbed.plant();
    config.sensors = rig.sensors;
    config.drive = rig.drive;
    let mut plant = Plant::new(config).expect("the rig's plant is valid");
    let mut controller = deployment::Candidate::Deployable
        .controller(2)
        .expect("the deployable set is valid");
    runner::run(
        &mut plant,
        &mut controller,
        coupling,
        paper::H,
        paper::STEPS,
    )
    .expect("the deployable set runs on the rig")
}

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| {
        eprintln!("usage: reference <output dir>");
        std::process::exit(2)
    });
    std::fs::create_dir_all(&dir).expect("cannot create the output directory");
    let mut metrics = String::from("case,method,coupling,t_s,M_p,theta_max,E_ss\n");
    let mut published = String::from("case,method,t_s,M_p,theta_max,E_ss\n");
    for case in Case::ALL {
        for method in Method::ALL {
            let p: Published = method.published(case);
            let _ = writeln!(
                published,
                "{},{},{},{},{:?},{}",
                case.name(),
                method_id(method),
                opt(p.settling_time),
                opt(p.overshoot),
                p.theta_max_deg,
                opt(p.steady_state_error)
            );
            for coupling in Coupling::ALL {
                let o = paper::simulate(case, method, coupling).expect("the paper's runs complete");
                let csv = trace_csv(&o.trace);
                let name = format!(
                    "{dir}/{}_{}_{}.csv",
                    case.name(),
                    method_id(method),
                    coupling_id(coupling)
                );
                std::fs::write(&name, csv).expect("cannot write a trace");
                let m = o.metrics;
                let _ = writeln!(
                    metrics,
                    "{},{},{},{},{:?},{:?},{:?}",
                    case.name(),
                    method_id(method),
                    coupling_id(coupling),
                    opt(m.settling_time),
                    m.overshoot,
                    m.theta_max_deg,
                    m.steady_state_error
                );
            }
        }
    }
    for coupling in Coupling::ALL {
        let name = format!("{dir}/rig_deployable_{}.csv", coupling_id(coupling));
        std::fs::write(&name, trace_csv(&rig_deployable(coupling))).expect("cannot write a trace");
    }
    std::fs::write(format!("{dir}/metrics.csv"), metrics).expect("cannot write metrics.csv");
    std::fs::write(format!("{dir}/paper.csv"), published).expect("cannot write paper.csv");
    eprintln!("wrote {dir}");
}
