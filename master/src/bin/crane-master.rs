//! A native co-simulation master for users without Python: loads the two packaged
//! `.fmu` files, applies a load case (plant parameters only), couples them by
//! Gauss–Seidel or Jacobi for 20 s at 1 ms, writes a CSV and prints the metrics.
//!
//! `cargo run --release -p master --bin crane-master -- <case> <method> <gs|jacobi> [out.csv]`
//! with case ∈ nominal, light-short, heavy-long, disturbed and method ∈ proposed_eps0.1,
//! proposed_eps4, wu, lei. The FMUs come from `target/fmu` (`scripts/package.sh`).

use crane::runner::Coupling;
use std::fmt::Write;
use studies::paper::{Case, H, Method, STEPS};

fn parse(args: &[String]) -> Result<(Case, Method, Coupling, Option<String>), String> {
    let [case, method, coupling, rest @ ..] = args else {
        return Err("usage: crane-master <case> <method> <gs|jacobi> [out.csv]".into());
    };
    let case = Case::ALL
        .into_iter()
        .find(|c| c.name() == case)
        .ok_or(format!(
            "unknown case {case:?}: nominal, light-short, heavy-long, disturbed"
        ))?;
    let method = match method.as_str() {
        "proposed_eps0.1" => Method::ProposedPrinted,
        "proposed_eps4" => Method::ProposedReproduced,
        "wu" => Method::Wu,
        "lei" => Method::Lei,
        other => {
            return Err(format!(
                "unknown method {other:?}: proposed_eps0.1, proposed_eps4, wu, lei"
            ));
        }
    };
    let coupling = match coupling.as_str() {
        "gs" => Coupling::GaussSeidel,
        "jacobi" => Coupling::Jacobi,
        other => return Err(format!("unknown coupling {other:?}: gs, jacobi")),
    };
    Ok((case, method, coupling, rest.first().cloned()))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = parse(&args).and_then(|(case, method, coupling, out)| {
        let run = master::closed_loop(case, method, coupling, H, STEPS)?;
        let mut csv = String::from("t,x,v,theta,omega,F_applied,F\n");
        for s in &run.samples {
            let [x, v, theta, omega, f_applied] = s.plant;
            let _ = writeln!(
                csv,
                "{:?},{x:?},{v:?},{theta:?},{omega:?},{f_applied:?},{:?}",
                s.t, s.force
            );
        }
        let (t, x, theta): (Vec<f64>, Vec<f64>, Vec<f64>) = run
            .samples
            .iter()
            .map(|s| (s.t, s.plant[0], s.plant[2]))
            .chain(std::iter::once((STEPS as f64 * H, run.end[0], run.end[2])))
            .fold(
                (vec![], vec![], vec![]),
                |(mut a, mut b, mut c), (t, x, th)| {
                    a.push(t);
                    b.push(x);
                    c.push(th);
                    (a, b, c)
                },
            );
        let m = crane::metrics::evaluate(&t, &x, &theta, 3.0, case.band())
            .map_err(|e| e.to_string())?;
        if let Some(out) = out {
            std::fs::write(&out, csv).map_err(|e| format!("cannot write {out}: {e}"))?;
            eprintln!("wrote {out}");
        }
        let t_s = m.settling_time.map_or("N/A".into(), |t| format!("{t:.3}"));
        println!(
            "{} {} {}: t_s = {t_s} s, M_p = {:.3} %, theta_max = {:.3} deg, E_ss = {:.4} m",
            case.name(),
            method.name(),
            coupling.name(),
            m.overshoot,
            m.theta_max_deg,
            m.steady_state_error
        );
        Ok(())
    });
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
