//! The hardware-in-the-loop view: the closed loop (nominal crane, TDE-SMC with ϵ = 4,
//! Gauss–Seidel, 1 ms) through the two packaged `.fmu` files for N consecutive
//! communication steps, each FMU's `fmi2DoStep` timed alone through the C ABI (the
//! `fmi` importer's call), and the whole communication step (get, set, both steps).
//! Prints p50, p99, p99.9 and the maximum of each as a markdown table, with the cost of
//! the clock read itself (two back-to-back `Instant::now()`), which every figure
//! includes once.
//!
//! `cargo run --release -p master --bin hil-latency -- [--steps N]`
//! (N = 1,000,000 by default, 1,000 s simulated; the FMUs from `scripts/package.sh`).

use fmi::fmi2::instance::{CoSimulation, Common};
use master::{Coupled, Fmus};
use std::time::Instant;
use studies::paper::{Case, H, Method};

fn parse(args: &[String]) -> Result<usize, String> {
    match args {
        [] => Ok(1_000_000),
        [flag, n] if flag == "--steps" => match n.parse() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(format!("--steps {n}: a positive number")),
        },
        _ => Err("usage: hil-latency [--steps N]".into()),
    }
}

/// p50, p99, p99.9 and max [ns] of `samples` (sorted in place).
fn percentiles(samples: &mut [u64]) -> [u64; 4] {
    samples.sort_unstable();
    let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize];
    [at(0.5), at(0.99), at(0.999), samples[samples.len() - 1]]
}

fn ns(start: Instant) -> u64 {
    start.elapsed().as_nanos() as u64
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps = parse(&args).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let fmus = Fmus::import();
    let mut c = Coupled::new(&fmus, Case::Nominal, Method::ProposedReproduced, None)
        .unwrap_or_else(|e| panic!("cannot set up the loop: {e}"));
    // Every buffer is allocated before the loop starts.
    let (mut controller_ns, mut plant_ns, mut step_ns, mut clock_ns) = (
        vec![0u64; steps],
        vec![0u64; steps],
        vec![0u64; steps],
        vec![0u64; steps],
    );
    let (mut y, mut force) = ([0.0; 5], [0.0]);
    let ok = |what: &str, r: Result<_, _>| {
        if let Err(e) = r {
            panic!("{what}: {e:?}");
        }
    };
    for k in 0..steps {
        let t = k as f64 * H;
        let whole = Instant::now();
        ok("get", c.plant.get_real(&c.y_out, &mut y));
        ok("set", c.controller.set_real(&c.u_in, &y));
        let start = Instant::now();
        let r = c.controller.do_step(t, H, true);
        controller_ns[k] = ns(start);
        ok("controller step", r);
        ok("get", c.controller.get_real(&c.force_out, &mut force));
        ok("set", c.plant.set_real(&c.force_in, &force));
        let start = Instant::now();
        let r = c.plant.do_step(t, H, true);
        plant_ns[k] = ns(start);
        ok("plant step", r);
        step_ns[k] = ns(whole);
        clock_ns[k] = ns(Instant::now());
    }
    ok("get", c.plant.get_real(&c.y_out, &mut y));
    assert!(
        (y[0] - 3.0).abs() < 0.05,
        "the loop did not settle at P_d = 3 m: x = {}",
        y[0]
    );
    println!(
        "{steps} consecutive 1 ms steps ({} s simulated), nanoseconds:\n",
        steps as f64 * H
    );
    println!("| call | p50 | p99 | p99.9 | max |");
    println!("|---|---|---|---|---|");
    for (name, samples) in [
        ("controller fmi2DoStep", &mut controller_ns),
        ("plant fmi2DoStep (10 RK4 sub-steps)", &mut plant_ns),
        ("whole step (2 get, 2 set, 2 doStep)", &mut step_ns),
        ("clock read alone", &mut clock_ns),
    ] {
        let [p50, p99, p999, max] = percentiles(samples);
        println!("| {name} | {p50} | {p99} | {p999} | {max} |");
    }
    Common::terminate(&mut c.plant).ok();
    Common::terminate(&mut c.controller).ok();
}
