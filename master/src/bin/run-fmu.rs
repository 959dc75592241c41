//! One FMU of an FMI cross-check tree alone, as an importer runs it: reads
//! `<dir>/<model>.fmu`, the options `<model>_ref.opt`, the inputs `<model>_in.csv` (if
//! any) and the names and sample times of `<model>_ref.csv`, runs it through the `fmi`
//! importer (`master::standalone`) and writes the same variables at the same
//! times to `<out.csv>`. `scripts/cross-check.sh` runs it for the Rust importer's results.
//!
//! `cargo run --release -p master --bin run-fmu -- <model dir> <out.csv>`

use master::standalone::{Options, Table, run_alone};
use std::path::{Path, PathBuf};

fn run(dir: &Path, out: &Path) -> Result<(), String> {
    let model = dir
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or(format!("{} names no model", dir.display()))?;
    let file = |suffix: &str| dir.join(format!("{model}{suffix}"));
    let fmu = fmi::import::from_path(file(".fmu"))
        .map_err(|e| format!("cannot import {}: {e}", file(".fmu").display()))?;
    let options = Options::read(&file("_ref.opt"))?;
    let reference = Table::read(&file("_ref.csv"))?;
    let inputs = file("_in.csv")
        .exists()
        .then(|| Table::read(&file("_in.csv")))
        .transpose()?;
    let times: Vec<f64> = reference.rows.iter().map(|r| r[0]).collect();
    let result = run_alone(
        &fmu,
        options,
        inputs.as_ref(),
        &reference.names[1..],
        &times,
    )?;
    result.write(out)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [dir, out] => run(&PathBuf::from(dir), &PathBuf::from(out)),
        _ => Err("usage: run-fmu <model dir> <out.csv>".into()),
    };
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
