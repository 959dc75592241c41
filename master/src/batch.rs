//! Batch mode of the native master: a table of points, each a set of parameter values of
//! the two FMUs named `<fmu>.<variable>` (`plant.m`, `controller.law`), run as closed
//! loops on FMUs imported once per process; one row of metrics per point. Each point
//! instantiates both FMUs, sets its values, initialises them at t = 0 with the stop time,
//! couples them by Gauss–Seidel (controller first; the controller reads the plant's
//! sensors `x_meas`, `v_meas`, `theta_meas`, `omega_meas`, as in every master of the
//! project) and frees them.
//!
//! ```text
//! t_s, M_p, θ_max, E_ss  crane::metrics::evaluate over the plant's true x, θ at t_0 … t_N,
//!                        the target the controller's P_d, the settling band `band`
//! F_rest_rms, F_rest_pp  RMS and peak-to-peak of the controller's F at t_k ≥ t_N − 5 s
//! diverged               the loop failed, or |F| > 20 kN or |θ| > 90° at a sample
//!                        (the run stops there; the deployment study's rule)
//! error                  why the point did not run to its end: the FMU's log line
//!                        (a refused value names the variable and its range) or the
//!                        importer's error
//! ```
//!
//! Values: a number for Real and Integer variables, `true`/`false` (or 1/0) for Boolean
//! ones, and for a choice parameter (an Integer whose description lists
//! `1 = name: …; 2 = name: …`) its code or its item name; an empty field leaves the
//! variable at the FMU's start value. One key belongs to the master: `master.F_applied`
//! (`true` by default) wires the plant's `F_applied` to the controller; `false` leaves
//! that input unwired, at 0 (a drive that reports no force).

use crate::{Fmus, check, vr};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;
use std::collections::HashMap;
use std::sync::Mutex;

/// How every point runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Simulated time [s].
    pub stop_time: f64,
    /// Communication step [s].
    pub step: f64,
    /// Settling band of `t_s`, a fraction of `P_d` (0.02: 2 %).
    pub band: f64,
}

impl Settings {
    /// 20 s at 1 ms, the 5 % band of the deployment study and the paper's Table 2.
    pub const DEFAULT: Self = Self {
        stop_time: 20.0,
        step: 1e-3,
        band: 0.05,
    };
}

/// A value of a point, as the FMU takes it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// An `fmi2Real`.
    Real(f64),
    /// An `fmi2Integer` (also a choice parameter's code).
    Integer(i32),
    /// An `fmi2Boolean`.
    Boolean(bool),
}

/// One column of the table: which FMU (or the master), which value reference, which
/// type.
#[derive(Clone, Debug, PartialEq)]
struct Column {
    target: Target,
    vr: u32,
    kind: Kind,
}

/// Where a column's value goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    Plant,
    Controller,
    /// `master.F_applied`: whether the plant's `F_applied` reaches the controller (a
    /// drive that reports its force; `false` leaves the input unwired, at 0).
    ForceWire,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Real,
    Integer { items: Vec<(i32, String)> },
    Boolean,
}

/// The metrics of one point (module header); `error` says why it stopped early.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row {
    /// Settling time [s]; `None` when the cart never settles (or the run stopped).
    pub t_s: Option<f64>,
    /// Overshoot [%].
    pub m_p: f64,
    /// Largest |θ| [°].
    pub theta_max_deg: f64,
    /// `|x(t_end) − P_d|` [m].
    pub e_ss: f64,
    /// RMS of F over the last 5 s [N].
    pub f_rest_rms: f64,
    /// Peak-to-peak of F over the last 5 s [N].
    pub f_rest_pp: f64,
    /// The run failed or left the plausible.
    pub diverged: bool,
    /// The FMU's or the importer's message where the run failed.
    pub error: Option<String>,
}

/// The names of the metric columns, in the order of [`Row::fields`].
pub const METRICS: [&str; 8] = [
    "t_s",
    "M_p",
    "theta_max_deg",
    "E_ss",
    "F_rest_rms",
    "F_rest_pp",
    "diverged",
    "error",
];

impl Row {
    /// The row's fields as CSV text: numbers in Rust's shortest round-trip form (`NaN`
    /// where there is none), `diverged` as true/false, `error` quoted.
    pub fn fields(&self) -> [String; 8] {
        let num = |v: f64| format!("{v:?}");
        [
            self.t_s.map_or("NaN".into(), num),
            num(self.m_p),
            num(self.theta_max_deg),
            num(self.e_ss),
            num(self.f_rest_rms),
            num(self.f_rest_pp),
            self.diverged.to_string(),
            self.error.as_deref().map_or(String::new(), csv_quoted),
        ]
    }
}

/// `text` as one CSV field: in quotes, inner quotes doubled, line breaks as spaces.
pub fn csv_quoted(text: &str) -> String {
    format!(
        "\"{}\"",
        text.replace('"', "\"\"").replace(['\n', '\r'], " ")
    )
}

/// The last error line each instance logged (the importer forwards the FMUs' log lines
/// to the `log` crate with the instance name as target).
static ERRORS: Mutex<Option<HashMap<String, String>>> = Mutex::new(None);

struct LastError;

impl log::Log for LastError {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= log::Level::Warn
    }
    fn log(&self, r: &log::Record) {
        if r.level() == log::Level::Error
            && let Ok(mut errors) = ERRORS.lock()
        {
            errors
                .get_or_insert_with(HashMap::new)
                .insert(r.target().to_string(), r.args().to_string());
        }
    }
    fn flush(&self) {}
}

/// Installs the logger that keeps each instance's last error line (once per process; a
/// process that has its own logger keeps it, and errors then carry the status only).
fn keep_errors() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if log::set_logger(&LastError).is_ok() {
            log::set_max_level(log::LevelFilter::Warn);
        }
    });
}

/// The last error line of instance `name`, taken out.
fn take_error(name: &str) -> Option<String> {
    ERRORS.lock().ok()?.as_mut()?.remove(name)
}

/// The codes and item names of a choice parameter, from its description
/// (`… 1 = none: …; 2 = paper: …`).
fn items(description: &str) -> Vec<(i32, String)> {
    description
        .split("; ")
        .filter_map(|part| {
            let (head, rest) = part.split_once(" = ")?;
            let code = head.rsplit(' ').next()?.parse().ok()?;
            let name = rest.split(':').next()?.trim();
            Some((code, name.to_string()))
        })
        .collect()
}

/// A table of points over the two FMUs.
#[derive(Debug)]
pub struct Batch<'a> {
    fmus: &'a Fmus,
    keys: Vec<String>,
    columns: Vec<Column>,
}

impl<'a> Batch<'a> {
    /// The columns `keys` (`plant.<name>` or `controller.<name>`, each a parameter of
    /// that FMU); every unknown key is named in the one error.
    pub fn new(fmus: &'a Fmus, keys: &[String]) -> Result<Self, String> {
        keep_errors();
        let mut problems = Vec::new();
        let mut columns = Vec::new();
        for key in keys {
            match column(fmus, key) {
                Ok(c) => columns.push(c),
                Err(e) => problems.push(e),
            }
        }
        if !problems.is_empty() {
            return Err(problems.join("\n"));
        }
        Ok(Self {
            fmus,
            keys: keys.to_vec(),
            columns,
        })
    }

    /// The values of one row of text fields, one per key (`None`: empty, not set).
    pub fn parse(&self, fields: &[&str]) -> Result<Vec<Option<Value>>, String> {
        if fields.len() != self.columns.len() {
            return Err(format!(
                "{} values for {} columns ({})",
                fields.len(),
                self.columns.len(),
                self.keys.join(", ")
            ));
        }
        let mut problems = Vec::new();
        let values: Vec<Option<Value>> = self
            .columns
            .iter()
            .zip(&self.keys)
            .zip(fields)
            .filter_map(|((c, key), text)| match text.trim() {
                "" => Some(None),
                text => match parse(&c.kind, text) {
                    Ok(v) => Some(Some(v)),
                    Err(allowed) => {
                        problems.push(format!("{key} = {text:?}: {allowed}"));
                        None
                    }
                },
            })
            .collect();
        if problems.is_empty() {
            Ok(values)
        } else {
            Err(problems.join("; "))
        }
    }

    /// Whether the FMUs take `values`: both instantiated, the values set, freed. The
    /// error is every refusal, each as the FMU logged it (name and allowed range).
    pub fn check(&self, tag: &str, values: &[Option<Value>]) -> Result<(), String> {
        drop(self.configured(tag, values)?);
        Ok(())
    }

    /// Runs one point (its values as [`Batch::parse`] gave them) under `settings`;
    /// `tag` names its instances (unique among concurrent points of one process).
    pub fn run(&self, tag: &str, values: &[Option<Value>], settings: &Settings) -> Row {
        let mut row = Row::default();
        let outcome = self
            .configured(tag, values)
            .and_then(|(plant, controller, wired)| {
                self.closed_loop(tag, plant, controller, wired, settings)
            });
        match outcome {
            Ok((samples, p_d, failed)) => {
                row = metrics(&samples, p_d, settings.band);
                if let Some(e) = failed {
                    row.diverged = true;
                    row.t_s = None;
                    row.error = Some(e);
                }
            }
            Err(e) => {
                row.diverged = true;
                row.error = Some(e);
                row.m_p = f64::NAN;
                row.theta_max_deg = f64::NAN;
                row.e_ss = f64::NAN;
                row.f_rest_rms = f64::NAN;
                row.f_rest_pp = f64::NAN;
            }
        }
        row
    }

    /// Both FMUs instantiated as `plant-<tag>`, `controller-<tag>` with `values` set,
    /// and whether `F_applied` is wired.
    fn configured(
        &self,
        tag: &str,
        values: &[Option<Value>],
    ) -> Result<(InstanceCS, InstanceCS, bool), String> {
        let names = [format!("plant-{tag}"), format!("controller-{tag}")];
        let mut wired = true;
        let instance = |fmu: &Fmi2Import, name: &str| {
            check(
                &format!("instantiate {name}"),
                fmu.instantiate_cs(name, false, true),
            )
        };
        let mut plant = instance(&self.fmus.plant, &names[0])?;
        let mut controller = instance(&self.fmus.controller, &names[1])?;
        let mut problems = Vec::new();
        for ((c, key), value) in self.columns.iter().zip(&self.keys).zip(values) {
            let Some(value) = value else { continue };
            let (target, name) = match c.target {
                Target::Plant => (&mut plant, &names[0]),
                Target::Controller => (&mut controller, &names[1]),
                Target::ForceWire => {
                    wired = *value == Value::Boolean(true);
                    continue;
                }
            };
            let status = match *value {
                Value::Real(x) => target.set_real(&[c.vr], &[x]),
                Value::Integer(i) => target.set_integer(&[c.vr], &[i]),
                Value::Boolean(b) => target.set_boolean(&[c.vr], &[i32::from(b)]),
            };
            if let Err(e) = status {
                problems.push(take_error(name).unwrap_or_else(|| format!("{key}: {e:?}")));
                // The refusal left the instance in `error`; back to `instantiated`, so that
                // the next values are judged on their own.
                let _ = Common::reset(target);
            }
        }
        if problems.is_empty() {
            Ok((plant, controller, wired))
        } else {
            Err(problems.join("; "))
        }
    }

    /// The samples `(t, x, θ, F)` of one closed loop (F NaN at the end), the
    /// controller's target `P_d`, and the error that stopped it early, if any.
    fn closed_loop(
        &self,
        tag: &str,
        mut plant: InstanceCS,
        mut controller: InstanceCS,
        wired: bool,
        settings: &Settings,
    ) -> Result<Loop, String> {
        let (p, c) = (&self.fmus.plant, &self.fmus.controller);
        let steps = (settings.stop_time / settings.step).round() as usize;
        let t_end = steps as f64 * settings.step;
        let fmu_error = |name: &str, what: &str, e| {
            take_error(&format!("{name}-{tag}")).unwrap_or_else(|| format!("{what}: {e:?}"))
        };
        for (name, i) in [("plant", &mut plant), ("controller", &mut controller)] {
            i.setup_experiment(None, 0.0, Some(t_end))
                .and_then(|_| Common::enter_initialization_mode(i))
                .and_then(|_| Common::exit_initialization_mode(i))
                .map_err(|e| fmu_error(name, "initialisation", e))?;
        }
        let mut p_d = [0.0];
        check("P_d", controller.get_real(&[vr(c, "P_d")], &mut p_d))?;
        let y_out = crate::COUPLING.map(|(out, _)| vr(p, out));
        let u_in = crate::COUPLING.map(|(_, input)| vr(c, input));
        let truth = [vr(p, "x"), vr(p, "theta")];
        let (force_out, force_in) = ([vr(c, "F")], [vr(p, "F")]);
        let mut samples = Vec::with_capacity(steps + 1);
        let (mut y, mut state, mut force) = ([0.0; 5], [0.0; 2], [0.0]);
        for k in 0..steps {
            let t = k as f64 * settings.step;
            let step = (|| {
                plant
                    .get_real(&y_out, &mut y)
                    .map_err(|e| ("plant", "outputs", e))?;
                plant
                    .get_real(&truth, &mut state)
                    .map_err(|e| ("plant", "outputs", e))?;
                if !wired {
                    y[4] = 0.0;
                }
                controller
                    .set_real(&u_in, &y)
                    .map_err(|e| ("controller", "inputs", e))?;
                controller
                    .do_step(t, settings.step, true)
                    .map_err(|e| ("controller", "step", e))?;
                controller
                    .get_real(&force_out, &mut force)
                    .map_err(|e| ("controller", "output", e))?;
                Ok(())
            })();
            if let Err((name, what, e)) = step {
                return Ok((samples, p_d[0], Some(fmu_error(name, what, e))));
            }
            samples.push((t, state[0], state[1], force[0]));
            if force[0].abs() > 2e4 || state[1].abs() > std::f64::consts::FRAC_PI_2 {
                return Ok((
                    samples,
                    p_d[0],
                    Some(format!(
                        "diverged at t = {t} s: F = {} N, θ = {} rad",
                        force[0], state[1]
                    )),
                ));
            }
            let step = plant
                .set_real(&force_in, &force)
                .and_then(|_| plant.do_step(t, settings.step, true));
            if let Err(e) = step {
                return Ok((samples, p_d[0], Some(fmu_error("plant", "step", e))));
            }
        }
        check("plant outputs", plant.get_real(&truth, &mut state))?;
        samples.push((t_end, state[0], state[1], f64::NAN));
        Ok((samples, p_d[0], None))
    }
}

/// What [`Batch::closed_loop`] returns: samples `(t, x, θ, F)`, `P_d`, the early stop.
type Loop = (Vec<(f64, f64, f64, f64)>, f64, Option<String>);

/// The column of `key`: `plant.<name>` or `controller.<name>`, a parameter.
fn column(fmus: &Fmus, key: &str) -> Result<Column, String> {
    let (fmu, name) = key.split_once('.').ok_or(format!(
        "{key}: not <fmu>.<variable> (plant.m, controller.law)"
    ))?;
    let (target, import) = match fmu {
        "plant" => (Target::Plant, &fmus.plant),
        "controller" => (Target::Controller, &fmus.controller),
        "master" if name == "F_applied" => {
            return Ok(Column {
                target: Target::ForceWire,
                vr: 0,
                kind: Kind::Boolean,
            });
        }
        "master" => return Err(format!("{key}: the master's only setting is F_applied")),
        other => {
            return Err(format!(
                "{key}: no FMU {other:?} (plant, controller, master)"
            ));
        }
    };
    let md = import.model_description();
    let v = md.model_variable_by_name(name).map_err(|_| {
        let parameters: Vec<&str> = md
            .get_model_variables()
            .filter(|v| v.causality == fmi::fmi2::schema::Causality::Parameter)
            .map(|v| v.name.as_str())
            .collect();
        format!(
            "{key}: {fmu} has no variable {name:?}; its parameters: {}",
            parameters.join(", ")
        )
    })?;
    if v.causality != fmi::fmi2::schema::Causality::Parameter {
        return Err(format!(
            "{key}: {name} is not a parameter ({:?})",
            v.causality
        ));
    }
    let kind = match &v.elem {
        ScalarVariableElement::Real(_) => Kind::Real,
        ScalarVariableElement::Integer(_) => Kind::Integer {
            items: items(v.description.as_deref().unwrap_or("")),
        },
        ScalarVariableElement::Boolean(_) => Kind::Boolean,
        other => return Err(format!("{key}: a {other:?} parameter cannot be set here")),
    };
    Ok(Column {
        target,
        vr: v.value_reference,
        kind,
    })
}

/// The value of `text` for a column of `kind`, or what is allowed.
fn parse(kind: &Kind, text: &str) -> Result<Value, String> {
    match kind {
        Kind::Real => text
            .parse()
            .map(Value::Real)
            .map_err(|_| "not a number".to_string()),
        Kind::Boolean => match text {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err("not a Boolean (true, false, 1, 0)".into()),
        },
        Kind::Integer { items } => text
            .parse()
            .ok()
            .or_else(|| items.iter().find(|(_, n)| n == text).map(|(c, _)| *c))
            .map(Value::Integer)
            .ok_or_else(|| {
                let names: Vec<String> = items.iter().map(|(c, n)| format!("{c} = {n}")).collect();
                if names.is_empty() {
                    "not an integer".into()
                } else {
                    format!("not an integer or an item: {}", names.join(", "))
                }
            }),
    }
}

/// The row of the samples `(t, x, θ, F)` for target `p_d` and settling `band`.
fn metrics(samples: &[(f64, f64, f64, f64)], p_d: f64, band: f64) -> Row {
    let column = |pick: fn(&(f64, f64, f64, f64)) -> f64| samples.iter().map(pick).collect();
    let (t, x, theta): (Vec<f64>, Vec<f64>, Vec<f64>) =
        (column(|s| s.0), column(|s| s.1), column(|s| s.2));
    let end = t.last().copied().unwrap_or(f64::NAN);
    let rest: Vec<f64> = samples
        .iter()
        .filter(|s| s.0 >= end - 5.0 && s.3.is_finite())
        .map(|s| s.3)
        .collect();
    let rms = (rest.iter().map(|f| f * f).sum::<f64>() / rest.len().max(1) as f64).sqrt();
    let (lo, hi) = rest
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
            (lo.min(f), hi.max(f))
        });
    let (f_rest_rms, f_rest_pp) = if rest.is_empty() {
        (f64::NAN, f64::NAN)
    } else {
        (rms, hi - lo)
    };
    match crane::metrics::evaluate(&t, &x, &theta, p_d, band) {
        Ok(m) => Row {
            t_s: m.settling_time,
            m_p: m.overshoot,
            theta_max_deg: m.theta_max_deg,
            e_ss: m.steady_state_error,
            f_rest_rms,
            f_rest_pp,
            diverged: false,
            error: None,
        },
        Err(e) => Row {
            t_s: None,
            m_p: f64::NAN,
            theta_max_deg: f64::NAN,
            e_ss: f64::NAN,
            f_rest_rms,
            f_rest_pp,
            diverged: true,
            error: Some(e.to_string()),
        },
    }
}
