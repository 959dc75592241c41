//! Batch mode of the native master (`master::batch`): reads a CSV table of
//! points (a header of `<fmu>.<variable>` keys, one row of values per point), imports
//! the two FMUs once, checks every point first (each refusal, as the FMU words it, is
//! reported before anything runs), then runs the points in order and writes one CSV row
//! per point: the point's values, then `t_s, M_p, theta_max_deg, E_ss, F_rest_rms,
//! F_rest_pp, diverged, error`. A point that fails or diverges gets its row with the
//! error; none is dropped. Rows are flushed as they are done.
//!
//! `crane-batch POINTS.csv OUT.csv [--fmus DIR] [--stop-time S] [--step H] [--band B]
//! [--check]` (defaults: `target/fmu`, checked current; 20 s, 1 ms, 0.05; `--check`:
//! check the points and stop).

use master::Fmus;
use master::batch::{Batch, METRICS, Settings};
use std::io::Write;
use std::path::PathBuf;

struct Args {
    points: PathBuf,
    out: Option<PathBuf>,
    fmus: Option<PathBuf>,
    settings: Settings,
    check_only: bool,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let usage = "usage: crane-batch POINTS.csv OUT.csv [--fmus DIR] [--stop-time S] \
                 [--step H] [--band B] [--check]";
    let mut positional = Vec::new();
    let mut a = Args {
        points: PathBuf::new(),
        out: None,
        fmus: None,
        settings: Settings::DEFAULT,
        check_only: false,
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut number = |name: &str, low: f64, high: f64| -> Result<f64, String> {
            let text = it.next().ok_or(format!("{name} needs a value; {usage}"))?;
            match text.parse::<f64>() {
                Ok(v) if v > low && v <= high => Ok(v),
                _ => Err(format!("{name} {text}: allowed ({low}, {high}]")),
            }
        };
        match arg.as_str() {
            "--fmus" => a.fmus = Some(it.next().ok_or(usage)?.into()),
            "--stop-time" => a.settings.stop_time = number("--stop-time", 0.0, 1e6)?,
            "--step" => a.settings.step = number("--step", 0.0, 1.0)?,
            "--band" => a.settings.band = number("--band", 0.0, 1.0)?,
            "--check" => a.check_only = true,
            flag if flag.starts_with("--") => {
                return Err(format!("unknown option {flag}; {usage}"));
            }
            _ => positional.push(PathBuf::from(arg)),
        }
    }
    match (positional.as_slice(), a.check_only) {
        ([points], true) => a.points = points.clone(),
        ([points, out], _) => {
            a.points = points.clone();
            a.out = Some(out.clone());
        }
        _ => return Err(usage.into()),
    }
    Ok(a)
}

fn run(a: &Args) -> Result<(), String> {
    let text = std::fs::read_to_string(&a.points)
        .map_err(|e| format!("cannot read {}: {e}", a.points.display()))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .ok_or(format!("{}: empty", a.points.display()))?;
    let keys: Vec<String> = header.split(',').map(|k| k.trim().to_string()).collect();
    let fmus = match &a.fmus {
        Some(dir) => Fmus::import_from(dir),
        None => Fmus::import(),
    };
    let batch = Batch::new(&fmus, &keys)?;
    let rows: Vec<&str> = lines.collect();
    let mut points = Vec::with_capacity(rows.len());
    let mut problems = Vec::new();
    for (i, line) in rows.iter().enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        match batch.parse(&fields).and_then(|v| {
            batch.check(&format!("check-{i}"), &v)?;
            Ok(v)
        }) {
            Ok(v) => points.push(v),
            Err(e) => problems.push(format!("point {} ({line}): {e}", i + 1)),
        }
    }
    if !problems.is_empty() {
        return Err(format!(
            "{} of {} points refused, nothing ran:\n{}",
            problems.len(),
            rows.len(),
            problems.join("\n")
        ));
    }
    eprintln!("{} points checked", points.len());
    let Some(out) = &a.out else { return Ok(()) };
    let file =
        std::fs::File::create(out).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let mut w = std::io::LineWriter::new(file);
    let write = |w: &mut std::io::LineWriter<_>, line: String| {
        writeln!(w, "{line}").map_err(|e| format!("cannot write {}: {e}", out.display()))
    };
    write(&mut w, format!("{},{}", keys.join(","), METRICS.join(",")))?;
    for (i, (values, line)) in points.iter().zip(&rows).enumerate() {
        let row = batch.run(&i.to_string(), values, &a.settings);
        write(
            &mut w,
            format!("{},{}", line.trim(), row.fields().join(",")),
        )?;
    }
    eprintln!("wrote {} rows to {}", points.len(), out.display());
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Err(e) = parse(&args).and_then(|a| run(&a)) {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
