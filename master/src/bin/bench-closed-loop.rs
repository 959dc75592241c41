//! Times one 20 s closed loop — nominal crane, TDE-SMC (ϵ = 4), Gauss–Seidel, 20,000
//! steps of 1 ms, every sample recorded — and prints the median seconds over N
//! repetitions (after one untimed warm-up run). `tests/python/bench_closed_loop.py`
//! calls it next to the fmpy masters.
//!
//! `cargo run --release -p master --bin bench-closed-loop -- <mode> [--reps N]`
//!
//! - `core`: `crane::runner::run` on a fresh plant and controller (no FMI);
//! - `native`: `master::closed_loop_with` through the two `.fmu` files,
//!   imported once before timing (each run instantiates, initialises, steps and frees
//!   both);
//! - `native-import`: `master::closed_loop`, which also imports (unpacks and
//!   reads) both `.fmu` files in each run;
//! - `batch`: one point of `master::batch` (the same case and law by its
//!   parameter values, instantiated, set, run, freed, its metrics computed), FMUs
//!   imported once.

use crane::plant::Plant;
use crane::runner::{Coupling, run};
use master::batch::{Batch, Settings};
use master::{Fmus, closed_loop, closed_loop_with};
use std::hint::black_box;
use std::time::Instant;
use studies::paper::{Case, H, Method, STEPS};

const CASE: Case = Case::Nominal;
const METHOD: Method = Method::ProposedReproduced;
const COUPLING: Coupling = Coupling::GaussSeidel;

fn core() {
    let mut plant = Plant::new(CASE.plant()).expect("nominal plant");
    let mut controller = METHOD.controller();
    black_box(run(&mut plant, &mut controller, COUPLING, H, STEPS).expect("core run"));
}

fn parse(args: &[String]) -> Result<(String, usize), String> {
    let usage = "usage: bench-closed-loop <core|native|native-import|batch> [--reps N]";
    match args {
        [mode] => Ok((mode.clone(), 10)),
        [mode, flag, n] if flag == "--reps" => {
            let n = n.parse().map_err(|_| format!("--reps {n}: not a number"))?;
            if n == 0 {
                return Err("--reps must be at least 1".into());
            }
            Ok((mode.clone(), n))
        }
        _ => Err(usage.into()),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mode, reps) = parse(&args).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let fmus = (mode == "native" || mode == "batch").then(Fmus::import);
    let keys = ["plant.m", "plant.L", "controller.law", "controller.epsilon"].map(String::from);
    let batch = fmus
        .as_ref()
        .map(|f| Batch::new(f, &keys).expect("batch columns"));
    let point = batch
        .as_ref()
        .map(|b| b.parse(&["8", "1.2", "1", "4"]).expect("nominal point"));
    let once: Box<dyn Fn()> = match mode.as_str() {
        "core" => Box::new(core),
        "native" => Box::new(|| {
            let fmus = fmus.as_ref().expect("imported");
            black_box(closed_loop_with(fmus, CASE, METHOD, COUPLING, H, STEPS).expect("native"));
        }),
        "native-import" => Box::new(|| {
            black_box(closed_loop(CASE, METHOD, COUPLING, H, STEPS).expect("native"));
        }),
        "batch" => Box::new(|| {
            let (batch, point) = (
                batch.as_ref().expect("batch"),
                point.as_ref().expect("point"),
            );
            let row = batch.run("bench", point, &Settings::DEFAULT);
            assert!(row.error.is_none(), "{row:?}");
            black_box(row);
        }),
        other => {
            eprintln!("unknown mode {other:?}: core, native, native-import, batch");
            std::process::exit(2)
        }
    };
    once();
    let mut times: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            once();
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    println!("{:.6}", times[times.len() / 2]);
}
