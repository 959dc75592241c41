//! `documentation/index.html` and `model.png` of an FMU (FMI 2.0.5 §2.3), generated at
//! packing time from the same variable table as the XML, the model crate's `doc/`
//! (`model.html`: what the model is and its equations in MathML; `icon.png`: the icon,
//! [`icon`]), the closed loop's system structure
//! (`SystemStructure.ssd`, `Deployable.ssd`: the block diagrams) and the reference
//! runner of `crane` (the reproduction table and figure, computed here, not typed in).
//!
//! The page is one file that renders offline: inline CSS, inline SVG, MathML, the icon
//! as a `data:` URI; no script, no external reference. Packing it is byte-reproducible:
//! nothing in it depends on the clock or the host.

pub mod html;
pub mod icon;
pub mod plot;

use crate::ssv::{changed, describe};
use crate::variable::{start, unit_of};
use charts::{Panel, Series};
use crane::runner::Coupling;
use fmi_export::Model;
use fmi_export::table::{Causality, Type, Value, Variable};
use html::{base64, escape};
use std::fmt::Write;
use std::path::Path;
use studies::paper::{Case, Method};
use studies::reproduction::is_gap;

/// The generated documentation of an FMU: its page and its icon.
#[derive(Debug)]
pub struct Documentation {
    /// `documentation/index.html`.
    pub html: String,
    /// `model.png`.
    pub icon: Vec<u8>,
}

/// How to cite the paper the FMUs reproduce.
const CITATION: &str = "Lin and Wu, “Robust Trajectory Tracking Control of Underactuated \
     Overhead Cranes via Time Delay Estimation and the Sliding Mode Technique”, \
     Electronics 15(7), 1407 (2026), https://doi.org/10.3390/electronics15071407";

const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:62rem;\
margin:0 auto;padding:1rem 1.5rem 3rem;color:#1d2733;line-height:1.45}\
header{display:flex;gap:1.2rem;align-items:center;border-bottom:2px solid #2b4a6f;padding-bottom:.6rem}\
header img{width:96px;height:96px}h1{margin:.2rem 0}h2{border-bottom:1px solid #c9d3de;margin-top:2.2rem}\
code{background:#eef2f6;padding:0 .25em;border-radius:3px}\
table{border-collapse:collapse;margin:.6rem 0;font-size:.92rem}\
th,td{border:1px solid #c9d3de;padding:.25rem .45rem;text-align:left;vertical-align:top}\
th{background:#eef2f6}td.num{text-align:right;font-variant-numeric:tabular-nums}\
.eq{display:grid;grid-template-columns:1fr auto 1fr;align-items:center;margin:.5rem 0}\
.eq math{grid-column:2;font-size:1.12rem}.eqno{grid-column:3;justify-self:end;color:#5b6773}\
nav{font-size:.92rem}nav a{margin-right:.8rem}.facts td:first-child{font-weight:600}\
svg.chart,svg.diagram{max-width:100%;height:auto}.gap{background:#fff4e0}\
footer{margin-top:3rem;font-size:.85rem;color:#5b6773}";

/// The page and icon of `M`, whose crate is at `model_dir`, after [`audit`].
pub fn documentation<M: Model>(model_dir: &Path) -> Result<Documentation, String> {
    let read = |name: &str| {
        let path = model_dir.join("doc").join(name);
        std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let model = read("model.html")?;
    let icon = icon::read(&model_dir.join("doc"))?;
    let info = M::INFO;
    let guid = fmi_export::guid::<M>();
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{name} ({id}) — documentation</title><style>{STYLE}</style></head><body>\n\
         <header><img src=\"data:image/png;base64,{png}\" alt=\"icon of {id}\">\
         <div><h1>{name} <small>(<code>{id}</code>)</small></h1><p>{description}</p></div></header>\n\
         <nav><a href=\"#model\">Model</a><a href=\"#equations\">Equations</a><a href=\"#loop\">Closed loop</a>\
         <a href=\"#variables\">Variables</a>{derivatives}<a href=\"#sets\">Parameter sets</a>\
         <a href=\"#reproduction\">Reproduction</a><a href=\"#about\">Version, licence, citation</a></nav>\n",
        name = escape(info.model_name),
        id = info.model_identifier,
        description = escape(info.description),
        png = base64(&icon),
        derivatives = if M::DIRECTIONAL_DERIVATIVES {
            "<a href=\"#jacobian\">Directional derivatives</a>"
        } else {
            ""
        },
    );
    h.push_str(&model.replacen(
        "<h2>Equations</h2>",
        "<h2 id=\"equations\">Equations</h2>",
        1,
    ));
    h.push_str(&closed_loop(info.model_identifier)?);
    h.push_str(&variables::<M>());
    h.push_str(&jacobian::<M>());
    h.push_str(&parameter_sets::<M>());
    h.push_str(&reproduction()?);
    let _ = write!(
        h,
        "<section id=\"about\"><h2>Version, licence, citation</h2><table class=\"facts\">\
         <tr><td>FMI</td><td>2.0 and 3.0 (<code>target/fmu/{id}.fmu</code>, <code>target/fmu/fmi3/{id}.fmu</code>: one library, this page in both), {interfaces}, x86-64 Linux, glibc ≥ 2.17</td></tr>\
         <tr><td>model identifier</td><td><code>{id}</code></td></tr>\
         <tr><td>version</td><td>{version}</td></tr>\
         <tr><td>GUID</td><td><code>{guid}</code> (FMI 3.0's <code>instantiationToken</code>; a hash of the variable table and the model's names: it changes whenever they do)</td></tr>\
         <tr><td>licence</td><td>{license} (<code>documentation/licenses/license.txt</code>)</td></tr>\
         <tr><td>generated by</td><td>crane-fmu's packer, from the variable table the library itself uses</td></tr>\
         </table><p>If you use this FMU in published work, please cite the paper it implements:</p>\
         <blockquote>{cite}</blockquote></section>\n\
         <footer>{name} {version} · GUID {guid}</footer>\n</body></html>\n",
        id = info.model_identifier,
        interfaces = if M::CONTINUOUS_STATES.is_empty() {
            "Co-Simulation"
        } else {
            "Co-Simulation and Model Exchange"
        },
        name = escape(info.model_name),
        version = escape(info.version),
        license = env!("CARGO_PKG_LICENSE"),
        cite = escape(CITATION),
    );
    let docs = Documentation { html: h, icon };
    audit::<M>(&docs)?;
    Ok(docs)
}

/// The directional derivatives' section (a model that provides them): each unknown and
/// the knowns it depends on, as `<ModelStructure>` lists them (`Model::dependencies`).
fn jacobian<M: Model>() -> String {
    if !M::DIRECTIONAL_DERIVATIVES {
        return String::new();
    }
    let mut s = String::from(
        "<section id=\"jacobian\"><h2>Directional derivatives</h2>\n<p>This FMU answers \
         <code>fmi2GetDirectionalDerivative</code>, <code>fmi3GetDirectionalDerivative</code> and \
         <code>fmi3GetAdjointDerivative</code> in Model Exchange and Co-Simulation with exact \
         partial derivatives at the current point: the analytic Jacobian of the equations above, \
         not difference quotients (the adjoint from the same partials: exactly the transpose). \
         Each unknown depends on the knowns below and on no other (its entries for the others \
         are 0); in Co-Simulation an output is held over the step, so after a step it does not \
         depend on the inputs set since. The parameters below are knowns in every mode: FMI \
         3.0's <code>dependencies</code> list them, FMI 2.0's show no fixed parameter (FMI 2.0.5 \
         §2.2.8); in Initialization Mode the knowns are the inputs and the parameters \
         (<code>initial=\"exact\"</code>), those that the states start from standing for the \
         states. A variable whose description says it has no derivative under some \
         setting (a quantised or noisy reading) is refused then, with its name.</p>\n\
         <table><tr><th>unknown</th><th>depends on</th><th>in Initialization Mode</th></tr>\n",
    );
    let list = |knowns: Option<&[&str]>| match knowns {
        None => "every known".to_string(),
        Some([]) => "none".to_string(),
        Some(knowns) => knowns
            .iter()
            .map(|k| format!("<code>{}</code>", escape(k)))
            .collect::<Vec<_>>()
            .join(", "),
    };
    for v in M::variables() {
        if let Some(knowns) = M::dependencies(v.name) {
            let _ = writeln!(
                s,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td></tr>",
                escape(v.name),
                list(Some(knowns)),
                list(M::initial_dependencies(v.name)),
            );
        }
    }
    s.push_str("</table></section>\n");
    s
}

/// What the packer checks of a page before it packs it: a row for every variable and
/// the meaning of every code, the GUID, the icon, the equations and every section, and
/// no reference outside the page (it must render offline). The error names each problem.
pub fn audit<M: Model>(docs: &Documentation) -> Result<(), String> {
    let html = &docs.html;
    let mut problems = Vec::new();
    for v in M::variables() {
        if !html.contains(&format!("<tr id=\"var-{}\">", escape(v.name))) {
            problems.push(format!("no row for the variable {}", v.name));
        }
        if let Type::Choice { items, .. } = v.ty {
            for (i, (name, _)) in items.iter().enumerate() {
                if !html.contains(&format!("<li><b>{} = {}</b>", i + 1, escape(name))) {
                    problems.push(format!("{}: no meaning of code {} ({name})", v.name, i + 1));
                }
            }
        }
    }
    if !html.contains(&fmi_export::guid::<M>()) {
        problems.push("no GUID".into());
    }
    if !html.contains(&format!(
        "src=\"data:image/png;base64,{}\"",
        base64(&docs.icon)
    )) {
        problems.push("the icon is not model.png".into());
    }
    if !html.contains("<math display=\"block\">") {
        problems.push("no equation".into());
    }
    for id in [
        "model",
        "equations",
        "loop",
        "variables",
        "sets",
        "reproduction",
        "about",
    ] {
        if !html.contains(&format!("id=\"{id}\"")) {
            problems.push(format!("no section #{id}"));
        }
    }
    if M::DIRECTIONAL_DERIVATIVES && !html.contains("id=\"jacobian\"") {
        problems.push("no section #jacobian for a model with directional derivatives".into());
    }
    for external in [
        "src=\"http",
        "href=\"http",
        "url(http",
        "@import",
        "<script",
        "<link",
    ] {
        if html.contains(external) {
            problems.push(format!("an external reference or script: {external}…"));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "documentation/index.html of {}: {}",
            M::INFO.model_identifier,
            problems.join("; ")
        ))
    }
}

/// `documentation/licenses/license.txt`.
pub fn license_text() -> String {
    format!(
        "crane-fmu is licensed under {} (SPDX), at your option:\n\
         - the MIT licence, https://opensource.org/license/mit\n\
         - the Apache License 2.0, https://www.apache.org/licenses/LICENSE-2.0\n\n\
         The model reproduces {}.\n",
        env!("CARGO_PKG_LICENSE"),
        CITATION
    )
}

/// The block diagrams of the paper's loop and of the deployable variant, and what
/// `F_applied` is for.
fn closed_loop(id: &str) -> Result<String, String> {
    let this = if id == "fmu_plant" {
        "plant"
    } else {
        "controller"
    };
    let mut s = String::from(
        "<section id=\"loop\"><h2>The closed loop</h2>\n<p>The two FMUs of crane-fmu close the loop \
         as below (the SSP <code>crane.ssp</code> ships both wirings; this FMU is drawn bold). Every \
         arrow is one variable, copied from an output to an input at each communication point.</p>\n",
    );
    let paper = plot::connections(include_str!("../../SystemStructure.ssd"))
        .map_err(|e| format!("SystemStructure.ssd: {e}"))?;
    let deployable = plot::connections(include_str!("../../Deployable.ssd"))
        .map_err(|e| format!("Deployable.ssd: {e}"))?;
    let roles = ("TDE-SMC | Wu | Lei", "cart + payload, RK4");
    s.push_str(&plot::block_diagram(
        "the paper's loop (SystemStructure.ssd)",
        &paper,
        ("controller", "plant"),
        roles,
        this,
        &["d1_ext", "d2_ext"],
    ));
    if deployable == paper {
        s.push_str(
            "<p>The variant <code>Deployable.ssd</code> wires the loop the same way and binds the \
             parameter sets below (the deployable controller on the rig's sensors and drive).</p>\n",
        );
    } else {
        s.push_str(&plot::block_diagram(
            "the deployable loop (Deployable.ssd)",
            &deployable,
            ("controller", "plant"),
            roles,
            this,
            &[],
        ));
    }
    s.push_str(
        "<h3>When <code>F_applied</code> matters</h3>\n<p><code>F_applied</code> is the force the plant \
         actually integrated over its last step (through the drive, if one is set). The TDE-SMC's \
         estimate (8) pairs the acceleration measured over the last interval with the force that \
         caused it. Under a Gauss–Seidel master (plant stepped after the controller, with its new \
         force) that force equals the controller's previous output, and either <code>force_source</code> \
         works. Under a Jacobi master (both FMUs stepped in parallel, as libcosim and SSP runners do) the \
         plant integrates the force of one step earlier, and with the plant's drive (lag, saturation, \
         rate limit) the cart feels another force than was commanded: then only <code>F_applied</code> (<code>force_source</code> = 1, \
         the default) is the right force, and the controller's own output diverges. Wire \
         <code>plant.F_applied → controller.F_applied</code> in every master; the baselines do not \
         read it. The controller reads <code>x_meas</code> and <code>theta_meas</code>, which equal \
         <code>x</code> and <code>theta</code> unless the plant's sensor parameters are set.</p>\n</section>\n",
    );
    Ok(s)
}

/// The start value of `v` in words (a choice with its item's name).
fn start_in_words<M>(v: &Variable<M>, defaults: &M) -> String {
    match (v.ty, (v.get)(defaults)) {
        (Type::Choice { items, .. }, Value::Integer(code)) if v.has_start() => {
            let name = usize::try_from(code - 1)
                .ok()
                .and_then(|i| items.get(i))
                .map_or("?", |i| i.0);
            format!("{code} ({name})")
        }
        _ => start(v, defaults).unwrap_or_else(|| "–".into()),
    }
}

/// The variables grouped by causality, with units, start values, allowed ranges and
/// every code's meaning.
fn variables<M: Model>() -> String {
    let defaults = M::default();
    let mut s = String::from(
        "<section id=\"variables\"><h2>Variables</h2>\n<p>From the variable table that the \
         library's <code>fmi2Get*</code>/<code>fmi2Set*</code> and <code>fmi3Get*</code>/<code>fmi3Set*</code> use; a value outside its allowed range \
         is refused with a log line naming the variable and the range. Angles are in radians \
         (displayed in degrees by tools that honour <code>displayUnit</code>).</p>\n",
    );
    for (causality, heading, note) in [
        (Causality::Input, "Inputs", "set before each step"),
        (Causality::Output, "Outputs", "read after each step"),
        (
            Causality::Parameter,
            "Parameters",
            "set before initialisation",
        ),
        (
            Causality::CalculatedParameter,
            "Calculated parameters",
            "computed at initialisation",
        ),
        (Causality::Local, "Locals", "for inspection"),
    ] {
        let rows: Vec<&Variable<M>> = M::variables()
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if rows.is_empty() {
            continue;
        }
        let _ = write!(
            s,
            "<h3>{heading} ({n}; {note})</h3>\n<table><tr><th>name</th><th>vr</th><th>unit</th>\
             <th>start</th><th>allowed</th><th>meaning</th></tr>\n",
            n = rows.len()
        );
        for v in rows {
            let meaning = match v.ty {
                Type::Choice { items, .. } => {
                    let mut m = format!("{}<ul>", escape(v.description));
                    for (i, (name, what)) in items.iter().enumerate() {
                        let _ = write!(
                            m,
                            "<li><b>{} = {}</b>: {}</li>",
                            i + 1,
                            escape(name),
                            escape(what)
                        );
                    }
                    m + "</ul>"
                }
                _ => escape(v.description),
            };
            let allowed = match v.ty {
                Type::Choice { items, .. } => format!("codes 1 … {}", items.len()),
                _ => escape(&v.range()),
            };
            let _ = writeln!(
                s,
                "<tr id=\"var-{name}\"><td><code>{name}</code></td><td class=\"num\">{vr}</td><td>{unit}</td>\
                 <td class=\"num\">{start}</td><td>{allowed}</td><td>{meaning}</td></tr>",
                name = escape(v.name),
                vr = v.vr,
                unit = escape(unit_of(v).unwrap_or("")),
                start = escape(&start_in_words(v, &defaults)),
            );
        }
        s.push_str("</table>\n");
    }
    s.push_str("</section>\n");
    s
}

/// The parameter sets the model's crate ships (`.ssv` in the SSP), and the paper's cases.
fn parameter_sets<M: Model>() -> String {
    let mut s = String::from(
        "<section id=\"sets\"><h2>Parameter sets</h2>\n<p>The start values are the paper's (its \
         nominal case). The SSP <code>crane.ssp</code> ships these sets as <code>.ssv</code> files; each \
         lists what it changes from the start values.</p>\n",
    );
    for set in M::PARAMETER_SETS {
        let _ = writeln!(
            s,
            "<h3><code>{}.ssv</code></h3><p>{}</p><table><tr><th>parameter</th><th>value</th><th>meaning</th></tr>",
            escape(set.name),
            escape(set.description)
        );
        for (v, value) in changed(&(set.values)()) {
            let shown = match value {
                Value::Real(r) => format!("{r:?} {}", unit_of(v).unwrap_or("")),
                Value::Integer(i) => i.to_string(),
                Value::Boolean(b) => b.to_string(),
            };
            let _ = writeln!(
                s,
                "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td></tr>",
                escape(v.name),
                escape(shown.trim()),
                escape(&describe(v, value))
            );
        }
        s.push_str("</table>\n");
    }
    s.push_str(
        "<h3>The paper's load cases</h3><table><tr><th>case</th><th>plant <code>m</code> (kg)</th>\
         <th>plant <code>L</code> (m)</th><th>plant <code>disturbance</code></th><th>settling band</th></tr>\n",
    );
    for case in Case::ALL {
        let config = case.plant();
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{} %</td></tr>",
            case.name(),
            config.params.payload_mass,
            config.params.cable_length,
            if case == Case::Disturbed {
                "2 (paper)"
            } else {
                "1 (none)"
            },
            case.band() * 100.0
        );
    }
    s.push_str(
        "</table><p>The other plant parameters stay at their start values (<code>M</code> = 24 kg, \
         <code>g</code> = 9.8 m/s², at rest at 0). The methods: the controller's start values are \
         the paper's TDE-SMC with <code>epsilon</code> = 0.1 as printed; <code>epsilon</code> = 4 \
         reproduces its settling times; <code>law</code> = 2, 3 the baselines.</p>\n</section>\n",
    );
    s
}

fn cell(value: Option<f64>, digits: usize) -> String {
    value.map_or("N/A".into(), |v| format!("{v:.digits$}"))
}

/// The paper's Tables 1 and 2 next to the reference runner's, and one figure.
fn reproduction() -> Result<String, String> {
    let mut s = String::from(
        "<section id=\"reproduction\"><h2>Reproduction of the paper</h2>\n<p>Each load case × method \
         for 20 s at a 1 ms step, Gauss–Seidel coupling, computed by crane-fmu's reference runner \
         when this FMU was packed (the FMUs through fmpy give the same results; the project's tests \
         check it). Ours next to the paper's Tables 1 and 2; t<sub>s</sub> on a 2 % band (5 % with \
         friction), M<sub>p</sub> the overshoot, θ<sub>max</sub> the largest swing, E<sub>ss</sub> \
         the final error. Shaded: more than 10 % from the paper (0.3° for θ<sub>max</sub>, at least 0.1 points \
         for M<sub>p</sub>: the gap rule of <code>docs/reproduction.md</code>); the project's \
         <code>docs/reproduction.md</code> measures the cause of every gap.</p>\n\
         <table><tr><th>case</th><th>method</th><th>t<sub>s</sub> (s)</th><th>paper</th>\
         <th>M<sub>p</sub> (%)</th><th>paper</th><th>θ<sub>max</sub> (°)</th><th>paper</th>\
         <th>E<sub>ss</sub> (m)</th><th>paper</th></tr>\n",
    );
    let mut nominal = Vec::new();
    for case in Case::ALL {
        for method in Method::ALL {
            let outcome =
                studies::paper::simulate(case, method, Coupling::GaussSeidel).map_err(|f| {
                    format!(
                        "{} {}: {} at t = {} s",
                        case.name(),
                        method.name(),
                        f.error,
                        f.t
                    )
                })?;
            let m = outcome.metrics;
            let p = method.published(case);
            // A missing published value is N/A for a settling time of Table 2 (never
            // settles), and "not published" (–) otherwise.
            let t_s_absent = if case == Case::Disturbed {
                "N/A"
            } else {
                "–"
            };
            let pair = |ours: Option<f64>,
                        paper: Option<f64>,
                        digits: usize,
                        metric: &str,
                        absent: &str| {
                let gap = matches!((ours, paper), (Some(o), Some(p)) if is_gap(metric, o, p));
                let class = if gap { " gap" } else { "" };
                format!(
                    "<td class=\"num{class}\">{}</td><td class=\"num\">{}</td>",
                    cell(ours, digits),
                    paper.map_or(absent.into(), |v| format!("{v:.digits$}"))
                )
            };
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td>{}{}{}{}</tr>",
                case.name(),
                escape(method.name()),
                pair(m.settling_time, p.settling_time, 2, "t_s", t_s_absent),
                pair(Some(m.overshoot), p.overshoot, 2, "M_p", "–"),
                pair(
                    Some(m.theta_max_deg),
                    Some(p.theta_max_deg),
                    2,
                    "θ_max",
                    "–"
                ),
                pair(
                    Some(m.steady_state_error),
                    p.steady_state_error,
                    3,
                    "E_ss",
                    "–"
                ),
            );
            if case == Case::Nominal {
                nominal.push((method, outcome.trace));
            }
        }
    }
    let rest = nominal
        .iter()
        .find(|(m, _)| *m == Method::ProposedReproduced)
        .map(|(_, trace)| {
            let last = &trace.control[trace.control.len() - 5000..];
            let (lo, hi) = last
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                    (a.min(c.force), b.max(c.force))
                });
            hi - lo
        })
        .ok_or("no nominal run of the reproducing preset")?;
    let _ = write!(
        s,
        "</table>\n<h3>Figure: the nominal case</h3>\n<p>Cart position with its reference \
         (dashed), swing angle, and force. At rest the TDE-SMC's force alternates in sign from one \
         1 ms step to the next (a property of the paper's law: {rest:.0} N peak to peak over the \
         last 5 s with ϵ = 4). A plot of the raw samples shows that as a solid band and hides the \
         transient, so the force is drawn in two panels on linear axes: the 50 ms mean of its \
         samples (the transient) and their range (max − min) in each 50 ms (the behaviour at rest). \
         Both axes are fitted to what follows the first 0.1 s, since the printed preset (ϵ = 0.1) \
         starts with a kick of several kN; every method's peak is in the legend.</p>\n"
    );
    s.push_str(&figure(&nominal));
    s.push_str("</section>\n");
    Ok(s)
}

/// The nominal case's figure: x with x_r, θ in degrees, and the force in two panels: its
/// 50 ms means and its range in each 50 ms.
fn figure(runs: &[(Method, crane::runner::Trace)]) -> String {
    // As in the main job's figures (matplotlib's first four).
    const COLORS: [&str; 4] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"];
    const BIN: usize = 50;
    let mut panels = [
        Panel {
            label: "cart position x (m)".into(),
            ..Panel::default()
        },
        Panel {
            label: "swing angle θ (°)".into(),
            ..Panel::default()
        },
        Panel {
            label: "F (N), 50 ms mean".into(),
            ..Panel::default()
        },
        Panel {
            label: "F (N), range in 50 ms".into(),
            ..Panel::default()
        },
    ];
    let mut t_end = 0.0f64;
    for ((method, trace), color) in runs.iter().zip(COLORS) {
        let n = trace.control.len();
        t_end = t_end.max(trace.t[n]);
        let peak = trace
            .control
            .iter()
            .map(|c| c.force.abs())
            .fold(0.0, f64::max);
        let every = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            (0..=n).step_by(BIN).map(|k| (trace.t[k], f(k))).collect()
        };
        panels[0].series.push(Series {
            label: format!("{} (peak |F| = {peak:.0} N)", method.name()),
            color,
            line: every(&|k| trace.plant[k].state.x),
            ..Series::default()
        });
        panels[0].series.push(Series {
            color,
            dashed: true,
            line: every(&|k| trace.control[k.min(n - 1)].x_ref),
            ..Series::default()
        });
        panels[1].series.push(Series {
            color,
            line: every(&|k| trace.plant[k].state.theta.to_degrees()),
            ..Series::default()
        });
        let (mut mean, mut range) = (Vec::new(), Vec::new());
        for (i, bin) in trace.control.chunks(BIN).enumerate() {
            let t = trace.t[i * BIN] + (bin.len() as f64 - 1.0) / 2.0 * (trace.t[1] - trace.t[0]);
            let forces = bin.iter().map(|c| c.force);
            mean.push((t, forces.clone().sum::<f64>() / bin.len() as f64));
            let lo = forces.clone().fold(f64::INFINITY, f64::min);
            range.push((t, forces.fold(f64::NEG_INFINITY, f64::max) - lo));
        }
        panels[2].series.push(Series {
            color,
            line: mean,
            ..Series::default()
        });
        panels[3].series.push(Series {
            color,
            line: range,
            ..Series::default()
        });
    }
    // The force axes fit what follows the first 0.1 s: the printed preset's kick at
    // t = 0 would squash everything else (its peak is in the legend).
    for panel in &mut panels[2..] {
        let (lo, hi) = panel
            .series
            .iter()
            .flat_map(|s| s.line.iter().filter(|p| p.0 >= 0.1).map(|p| p.1))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                (a.min(y), b.max(y))
            });
        let pad = 0.1 * (hi - lo);
        panel.range = Some((lo - pad, hi + pad));
    }
    charts::chart(
        "nominal",
        "nominal case: m = 8 kg, L = 1.2 m, no friction",
        &panels,
        (0.0, t_end),
        900.0,
    )
}
