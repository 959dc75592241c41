//! Writes the reference runner's results for every case × method × coupling, for the
//! Python suite and the main job to compare against (never typed-in numbers):
//!
//! - `<dir>/<case>_<method>_<coupling>.csv`: `t, x, v, theta, omega, F_applied, F, x_ref`
//!   at `t_0 … t_N` (the controller's columns are those it computed at `t_k`, empty at
//!   `t_N`);
//! - `<dir>/metrics.csv`: the metrics of every run;
//! - `<dir>/paper.csv`: the paper's published values (Tables 1 and 2).
//!
//! `cargo run --release -p crane --bin reference -- <dir>`

use crane::paper::{self, Case, Method, Published};
use crane::runner::Coupling;
use std::fmt::Write;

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
                let mut csv = String::from("t,x,v,theta,omega,F_applied,F,x_ref\n");
                for ((t, y), c) in o.trace.t.iter().zip(&o.trace.plant).zip(&o.trace.control) {
                    let s = y.state;
                    let _ = writeln!(
                        csv,
                        "{t:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
                        s.x, s.v, s.theta, s.omega, y.f_applied, c.force, c.x_ref
                    );
                }
                let (t, y) = (o.trace.t[paper::STEPS], o.trace.plant[paper::STEPS]);
                let s = y.state;
                let _ = writeln!(
                    csv,
                    "{t:?},{:?},{:?},{:?},{:?},{:?},,",
                    s.x, s.v, s.theta, s.omega, y.f_applied
                );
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
    std::fs::write(format!("{dir}/metrics.csv"), metrics).expect("cannot write metrics.csv");
    std::fs::write(format!("{dir}/paper.csv"), published).expect("cannot write paper.csv");
    eprintln!("wrote {dir}");
}
