//! One FMU alone, driven by recorded inputs: the importer side of the FMI cross-check
//! (`scripts/cross-check.sh`). The files follow the cross-check rules: CSV with the
//! time first and the variable names in double quotes on the first line; inputs are
//! linearly interpolated between rows, and where a time repeats the later row holds
//! from that time on; `<model>_ref.opt` holds `StartTime`, `StopTime`, `StepSize` and
//! `RelTol` lines.
//!
//! [`run_alone`] steps the FMU from `StartTime` to `StopTime` at `StepSize` (the points
//! `t_k = StartTime + k·StepSize`, by multiplication), sets every input at `t_k` before
//! the step from it, and records the requested outputs at the reference's sample times.

use crate::check;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;
use std::fmt::Write;
use std::path::Path;

/// Signals over time: `rows[i][0]` is the time, `rows[i][j]` the value of `names[j]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, the time's first.
    pub names: Vec<String>,
    /// One row per sample, time ascending.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads a cross-check CSV file.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let mut lines = text.lines();
        let header = lines.next().ok_or(format!("{} is empty", path.display()))?;
        let names: Vec<String> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, line) in lines.enumerate() {
            let row = line
                .split(',')
                .map(|c| c.trim().parse::<f64>())
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|e| format!("{} line {}: {e}", path.display(), i + 2))?;
            if row.len() != names.len() {
                return Err(format!(
                    "{} line {}: {} values for {} columns",
                    path.display(),
                    i + 2,
                    row.len(),
                    names.len()
                ));
            }
            if rows.last().is_some_and(|last: &Vec<f64>| last[0] > row[0]) {
                return Err(format!("{} line {}: time goes back", path.display(), i + 2));
            }
            rows.push(row);
        }
        if rows.is_empty() {
            return Err(format!("{} has no data", path.display()));
        }
        Ok(Self { names, rows })
    }

    /// Writes the table as a cross-check CSV file.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let mut text: String = self
            .names
            .iter()
            .map(|n| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(",");
        text.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            let _ = writeln!(text, "{}", cells.join(","));
        }
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }

    /// The values of every column but the time at time `t`: linear interpolation between
    /// the rows around `t`; at a repeated time the last row of that time; held constant
    /// before the first row and after the last.
    pub fn at(&self, t: f64) -> Vec<f64> {
        // The first row later than t (rows at exactly t are "before" it).
        let after = self.rows.partition_point(|r| r[0] <= t);
        let values = |r: &Vec<f64>| r[1..].to_vec();
        match after {
            0 => values(&self.rows[0]),
            n if n == self.rows.len() => values(&self.rows[n - 1]),
            n => {
                let (a, b) = (&self.rows[n - 1], &self.rows[n]);
                if a[0] == t {
                    return values(a);
                }
                let w = (t - a[0]) / (b[0] - a[0]);
                a[1..]
                    .iter()
                    .zip(&b[1..])
                    .map(|(x, y)| x + w * (y - x))
                    .collect()
            }
        }
    }
}

/// `StartTime`, `StopTime`, `StepSize` of a `<model>_ref.opt` file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Start time [s].
    pub start: f64,
    /// Stop time [s].
    pub stop: f64,
    /// Communication step [s].
    pub step: f64,
}

impl Options {
    /// Reads a `<model>_ref.opt` file (`Key,value` lines).
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let value = |key: &str| -> Result<f64, String> {
            text.lines()
                .filter_map(|l| l.split_once(','))
                .find(|(k, _)| k.trim() == key)
                .ok_or(format!("{}: no {key}", path.display()))?
                .1
                .trim()
                .parse()
                .map_err(|e| format!("{}: {key}: {e}", path.display()))
        };
        let options = Self {
            start: value("StartTime")?,
            stop: value("StopTime")?,
            step: value("StepSize")?,
        };
        if !(options.step > 0.0 && options.stop > options.start) {
            return Err(format!("{}: {options:?} is not a run", path.display()));
        }
        Ok(options)
    }
}

/// Runs `fmu` alone from `options.start` to `options.stop` with its inputs from
/// `inputs` (columns named as the FMU's variables) and returns the `outputs` at every
/// time of `sample_times` (each a communication point).
pub fn run_alone(
    fmu: &Fmi2Import,
    options: Options,
    inputs: Option<&Table>,
    outputs: &[String],
    sample_times: &[f64],
) -> Result<Table, String> {
    let vr = |name: &str| {
        fmu.model_description()
            .model_variable_by_name(name)
            .map(|v| v.value_reference)
            .map_err(|_| format!("the FMU has no variable {name}"))
    };
    let input_vrs = match inputs {
        Some(t) => t.names[1..]
            .iter()
            .map(|n| vr(n))
            .collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    let output_vrs: Vec<u32> = outputs.iter().map(|n| vr(n)).collect::<Result<_, _>>()?;
    let mut instance = check("instantiate", fmu.instantiate_cs("alone", false, true))?;
    check(
        "setup",
        instance.setup_experiment(None, options.start, Some(options.stop)),
    )?;
    check(
        "enter init",
        Common::enter_initialization_mode(&mut instance),
    )?;
    check("exit init", Common::exit_initialization_mode(&mut instance))?;

    let steps = ((options.stop - options.start) / options.step).round() as usize;
    let mut names = vec!["time".to_string()];
    names.extend(outputs.iter().cloned());
    let mut rows = Vec::with_capacity(sample_times.len());
    let mut y = vec![0.0; output_vrs.len()];
    let mut next_sample = sample_times.iter().peekable();
    for k in 0..=steps {
        let t = options.start + k as f64 * options.step;
        while next_sample
            .next_if(|&&s| s <= t + 1e-9 * options.step)
            .is_some()
        {
            check("outputs", instance.get_real(&output_vrs, &mut y))?;
            let mut row = vec![t];
            row.extend_from_slice(&y);
            rows.push(row);
        }
        if k == steps {
            break;
        }
        if let Some(table) = inputs {
            check("inputs", instance.set_real(&input_vrs, &table.at(t)))?;
        }
        check("step", instance.do_step(t, options.step, true))?;
    }
    Ok(Table { names, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[[f64; 2]]) -> Table {
        Table {
            names: vec!["time".into(), "u".into()],
            rows: rows.iter().map(|r| r.to_vec()).collect(),
        }
    }

    #[test]
    fn inputs_interpolate_linearly_and_hold_the_later_row_at_a_repeated_time() {
        let t = table(&[[0.0, 1.0], [1.0, 3.0], [1.0, 10.0], [2.0, 20.0]]);
        assert_eq!(t.at(-1.0), vec![1.0]);
        assert_eq!(t.at(0.0), vec![1.0]);
        assert_eq!(t.at(0.5), vec![2.0]);
        assert_eq!(t.at(1.0), vec![10.0]);
        assert_eq!(t.at(1.5), vec![15.0]);
        assert_eq!(t.at(2.0), vec![20.0]);
        assert_eq!(t.at(9.0), vec![20.0]);
    }

    #[test]
    fn tables_round_trip_through_their_csv() {
        let t = table(&[[0.0, 1.5e-7], [0.001, -2.25], [0.002, 1e300]]);
        let path = std::env::temp_dir().join(format!("table-{}.csv", std::process::id()));
        t.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("\"time\",\"u\"\n"), "{text}");
        assert_eq!(Table::read(&path).unwrap(), t);
        std::fs::write(&path, "\"time\",\"u\"\n1,2\n0,3\n").unwrap();
        assert!(Table::read(&path).unwrap_err().contains("time goes back"));
        std::fs::remove_file(&path).unwrap();
    }
}
