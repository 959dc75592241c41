//! Host-side tooling, never linked into an FMU: renders `modelDescription.xml` from a
//! model's variable table (quick-xml), the documentation page and icon ([`page`]), and
//! packs the `.fmu` (zip).
//!
//! - One XML per standard ([`render_for`]): FMI 2.0 (`target/fmu/`) and FMI 3.0
//!   (`target/fmu/fmi3/`), from the same table; both validate against the standards'
//!   XSDs ([`validate_schema`]).
//! - GUID / FMI 3.0 `instantiationToken`: [`fmi_export::guid`], the same function the
//!   library calls at instantiation, so XML and binary always agree.
//! - `<ModelExchange>` (for a model with continuous states) and `<CoSimulation>` list only
//!   the capabilities that are true.
//! - A choice (`Type::Choice`) is an `<Integer>` / `<Int32>` with `min="1"`, `max="n"` and
//!   a `declaredType`; the descriptions of both give every code and its meaning (fmpy
//!   shows the variable's). Not `<Enumeration>`: libcosim and Ecos skip those.
//! - Units: SI base units; angles display in degrees (FMI 3.0: through one
//!   `<Float64Type>` per unit).
//! - `<ModelStructure>`: a Co-Simulation-only model's outputs are states of the FMU (no
//!   direct feedthrough), so they give `dependencies=""`; with Model Exchange a state
//!   output depends on its state and the others on every known (the plant's
//!   `F_applied = F` there); `<Derivatives>` / `<ContinuousStateDerivative>` list the
//!   `der(…)` variables; the initial unknowns are the outputs and the derivatives.
//! - Packing is byte-reproducible: fixed entry order and timestamps, no wall clock.
//! - Only portable libraries are packed: [`elf`] reads what a library needs and the
//!   packer refuses one above the glibc 2.17 floor or linked beyond the C runtime.

pub mod binary;
pub mod elf;
pub mod page;
pub mod picture;
pub mod plot;
pub mod sources;
pub mod ssv;

use binary::Platform;
use fmi_export::Model;
use fmi_export::instance::Standard;
use fmi_export::table::{Causality, Initial, Type, Value, Variability, Variable, codes};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::io::Write;
use std::path::Path;

/// An SI unit this project uses: name, base-unit exponents, display unit.
struct Unit {
    name: &'static str,
    base: &'static [(&'static str, i32)],
    display: Option<(&'static str, f64)>,
}

const DEG_PER_RAD: f64 = 57.295_779_513_082_32;

const UNITS: &[Unit] = &[
    Unit {
        name: "kg",
        base: &[("kg", 1)],
        display: None,
    },
    Unit {
        name: "m",
        base: &[("m", 1)],
        display: None,
    },
    Unit {
        name: "s",
        base: &[("s", 1)],
        display: None,
    },
    Unit {
        name: "m/s",
        base: &[("m", 1), ("s", -1)],
        display: None,
    },
    Unit {
        name: "m/s2",
        base: &[("m", 1), ("s", -2)],
        display: None,
    },
    Unit {
        name: "1/s",
        base: &[("s", -1)],
        display: None,
    },
    Unit {
        name: "1/s2",
        base: &[("s", -2)],
        display: None,
    },
    Unit {
        name: "N",
        base: &[("kg", 1), ("m", 1), ("s", -2)],
        display: None,
    },
    Unit {
        name: "m/s3",
        base: &[("m", 1), ("s", -3)],
        display: None,
    },
    Unit {
        name: "rad/s3",
        base: &[("rad", 1), ("s", -3)],
        display: None,
    },
    Unit {
        name: "m2/s5",
        base: &[("m", 2), ("s", -5)],
        display: None,
    },
    Unit {
        name: "rad2/s5",
        base: &[("rad", 2), ("s", -5)],
        display: None,
    },
    Unit {
        name: "N/s",
        base: &[("kg", 1), ("m", 1), ("s", -3)],
        display: None,
    },
    Unit {
        name: "N.m",
        base: &[("kg", 1), ("m", 2), ("s", -2)],
        display: None,
    },
    Unit {
        name: "rad",
        base: &[("rad", 1)],
        display: Some(("deg", DEG_PER_RAD)),
    },
    Unit {
        name: "rad/s",
        base: &[("rad", 1), ("s", -1)],
        display: Some(("deg/s", DEG_PER_RAD)),
    },
    Unit {
        name: "rad/s2",
        base: &[("rad", 1), ("s", -2)],
        display: Some(("deg/s2", DEG_PER_RAD)),
    },
    Unit {
        name: "m/(rad.s)",
        base: &[("m", 1), ("rad", -1), ("s", -1)],
        display: None,
    },
];

fn unit_of<M>(v: &Variable<M>) -> Option<&'static str> {
    match v.ty {
        Type::Real { unit, .. } => unit,
        _ => None,
    }
}

/// A real in the shortest form that reads back to the same `f64`.
fn real(x: f64) -> String {
    format!("{x:?}")
}

/// The `start` attribute of `v`, read from the model's defaults (`None`: it has none).
fn start<M>(v: &Variable<M>, defaults: &M) -> Option<String> {
    v.has_start().then(|| match (v.get)(defaults) {
        Value::Real(r) => real(r),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    })
}

struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn tag<'a>(name: &'a str, attributes: &[(&str, &str)]) -> BytesStart<'a> {
        let mut start = BytesStart::new(name);
        for &a in attributes {
            start.push_attribute(a);
        }
        start
    }

    fn open(&mut self, name: &str, attributes: &[(&str, &str)]) -> std::io::Result<()> {
        self.w
            .write_event(Event::Start(Self::tag(name, attributes)))
    }

    fn empty(&mut self, name: &str, attributes: &[(&str, &str)]) -> std::io::Result<()> {
        self.w
            .write_event(Event::Empty(Self::tag(name, attributes)))
    }

    fn close(&mut self, name: &str) -> std::io::Result<()> {
        self.w.write_event(Event::End(BytesEnd::new(name)))
    }
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The definitions of the units `variables` use, each once, in order of first use.
fn units_of<'a, M: 'a>(
    variables: impl IntoIterator<Item = &'a Variable<M>>,
) -> Result<Vec<&'static Unit>, String> {
    let mut units: Vec<&Unit> = Vec::new();
    for v in variables {
        if let Some(name) = unit_of(v) {
            let unit = UNITS
                .iter()
                .find(|u| u.name == name)
                .ok_or_else(|| format!("{}: unit {name:?} has no definition", v.name))?;
            if !units.iter().any(|u| u.name == name) {
                units.push(unit);
            }
        }
    }
    Ok(units)
}

/// `modelDescription.xml` of model `M` for FMI 2.0.
pub fn render<M: Model>() -> Result<String, String> {
    render_for::<M>(Standard::Fmi2)
}

/// `modelDescription.xml` of model `M` for `standard`.
pub fn render_for<M: Model>(standard: Standard) -> Result<String, String> {
    let variables = M::variables();
    fmi_export::table::validate_table(variables)?;
    let units = units_of(variables)?;
    let states = continuous_states::<M>()?;
    write_xml::<M>(standard, &units, &states).map_err(|e| format!("cannot write XML: {e}"))
}

/// FMI 3.0's independent variable, which the tables have not (FMI 2.0 declares none).
const TIME: (&str, &str) = ("time", "Simulation time");

/// The rows of each continuous state and its derivative (Model Exchange), checked:
/// both in the table, continuous `Real`s, the state an output, the derivative local.
fn continuous_states<M: Model>() -> Result<Vec<(usize, usize)>, String> {
    let variables = M::variables();
    let row = |name: &str| {
        variables
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| format!("continuous state: no variable {name:?}"))
    };
    M::CONTINUOUS_STATES
        .iter()
        .map(|s| {
            let (state, derivative) = (row(s.state)?, row(s.derivative)?);
            let (x, dx) = (&variables[state], &variables[derivative]);
            let real = |v: &Variable<M>| {
                matches!(v.ty, Type::Real { .. }) && v.variability == Variability::Continuous
            };
            if !(real(x) && real(dx) && x.causality == Causality::Output && dx.causality == Causality::Local) {
                return Err(format!(
                    "{} / {}: a state is a continuous Real output, its derivative a continuous Real local",
                    x.name, dx.name
                ));
            }
            Ok((state, derivative))
        })
        .collect()
}

/// The type attributes of `v` (unit, range, start, the choice's declared type) and its
/// element's name in `standard`.
fn typed<M>(
    v: &Variable<M>,
    standard: Standard,
    units: &[&Unit],
    defaults: &M,
) -> (&'static str, Vec<(&'static str, String)>) {
    let v3 = standard == Standard::Fmi3;
    let mut typed: Vec<(&str, String)> = Vec::new();
    let element = match v.ty {
        // FMI 3.0: the unit through a declared type per unit (`<Float64Type>`, which
        // carries unit and display unit), the form every FMI 3.0 importer reads; the
        // `fmi` crate's (0.8) refuses `unit` on a `<Float64>` variable.
        Type::Real {
            unit: Some(unit),
            min,
            max,
        } if v3 => {
            typed.push(("declaredType", unit.into()));
            typed.extend(min.map(|m| ("min", real(m))));
            typed.extend(max.map(|m| ("max", real(m))));
            "Float64"
        }
        Type::Real { unit, min, max } => {
            if let Some(unit) = unit {
                typed.push(("unit", unit.into()));
                if let Some(display) = units
                    .iter()
                    .find(|u| u.name == unit)
                    .and_then(|u| u.display)
                {
                    typed.push(("displayUnit", display.0.into()));
                }
            }
            typed.extend(min.map(|m| ("min", real(m))));
            typed.extend(max.map(|m| ("max", real(m))));
            if v3 { "Float64" } else { "Real" }
        }
        Type::Choice { name, items } => {
            typed.push(("declaredType", name.into()));
            typed.push(("min", "1".into()));
            typed.push(("max", items.len().to_string()));
            if v3 { "Int32" } else { "Integer" }
        }
        Type::Integer { min, max } => {
            typed.push(("min", min.to_string()));
            typed.push(("max", max.to_string()));
            if v3 { "Int32" } else { "Integer" }
        }
        Type::Boolean => "Boolean",
    };
    typed.extend(start(v, defaults).map(|s| ("start", s)));
    (element, typed)
}

fn pairs<'a>(owned: &'a [(&'a str, String)]) -> Vec<(&'a str, &'a str)> {
    owned.iter().map(|(k, s)| (*k, s.as_str())).collect()
}

fn write_xml<M: Model>(
    standard: Standard,
    units: &[&Unit],
    states: &[(usize, usize)],
) -> std::io::Result<String> {
    let info = M::INFO;
    let variables = M::variables();
    let defaults = M::default();
    let guid = fmi_export::guid::<M>();
    let v3 = standard == Standard::Fmi3;
    let model_exchange = !states.is_empty();
    let mut x = Xml {
        w: Writer::new_with_indent(Vec::new(), b' ', 2),
    };
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let mut root = vec![
        ("fmiVersion", if v3 { "3.0" } else { "2.0" }),
        ("modelName", info.model_name),
        (if v3 { "instantiationToken" } else { "guid" }, &guid),
        ("description", info.description),
        ("version", info.version),
        ("generationTool", "crane-fmu"),
        ("variableNamingConvention", "flat"),
    ];
    if !v3 {
        root.push(("numberOfEventIndicators", "0"));
    }
    x.open("fmiModelDescription", &root)?;
    // FMI 2.0 spells the FMU state `FMUstate`, FMI 3.0 `FMUState`.
    let (get_set, serialize) = if v3 {
        ("canGetAndSetFMUState", "canSerializeFMUState")
    } else {
        ("canGetAndSetFMUstate", "canSerializeFMUstate")
    };
    let mut common = vec![
        ("modelIdentifier", info.model_identifier),
        (get_set, "true"),
        (serialize, "true"),
    ];
    if !v3 {
        common.push(("canNotUseMemoryManagementFunctions", "true"));
    }
    if model_exchange {
        let mut me = common.clone();
        me.push(if v3 {
            ("needsCompletedIntegratorStep", "false")
        } else {
            ("completedIntegratorStepNotNeeded", "true")
        });
        x.empty("ModelExchange", &me)?;
    }
    let mut cs = common;
    cs.insert(1, ("canHandleVariableCommunicationStepSize", "true"));
    x.empty("CoSimulation", &cs)?;

    x.open("UnitDefinitions", &[])?;
    for unit in units {
        x.open("Unit", &[("name", unit.name)])?;
        let exponents: Vec<(&str, String)> =
            unit.base.iter().map(|&(b, e)| (b, e.to_string())).collect();
        x.empty("BaseUnit", &pairs(&exponents))?;
        if let Some((name, factor)) = unit.display {
            x.empty("DisplayUnit", &[("name", name), ("factor", &real(factor))])?;
        }
        x.close("Unit")?;
    }
    x.close("UnitDefinitions")?;

    let choices: Vec<_> = variables
        .iter()
        .filter_map(|v| match v.ty {
            Type::Choice { name, items } => Some((name, items)),
            _ => None,
        })
        .collect();
    let real_types = if v3 { units } else { &[] };
    if !choices.is_empty() || !real_types.is_empty() {
        x.open("TypeDefinitions", &[])?;
        for unit in real_types {
            let mut attributes = vec![("name", unit.name), ("unit", unit.name)];
            if let Some((display, _)) = unit.display {
                attributes.push(("displayUnit", display));
            }
            x.empty("Float64Type", &attributes)?;
        }
        for (i, (name, items)) in choices.iter().enumerate() {
            if choices[..i].iter().any(|(n, _)| n == name) {
                continue;
            }
            let description = codes(items, true);
            let n = items.len().to_string();
            let range = [("min", "1"), ("max", n.as_str())];
            if v3 {
                let mut attributes = vec![("name", *name), ("description", description.as_str())];
                attributes.extend(range);
                x.empty("Int32Type", &attributes)?;
            } else {
                x.open(
                    "SimpleType",
                    &[("name", name), ("description", &description)],
                )?;
                x.empty("Integer", &range)?;
                x.close("SimpleType")?;
            }
        }
        x.close("TypeDefinitions")?;
    }

    x.open("LogCategories", &[])?;
    for (name, description) in fmi_export::LOG_CATEGORIES {
        x.empty("Category", &[("name", name), ("description", description)])?;
    }
    x.close("LogCategories")?;
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", "0"),
            ("stopTime", "20"),
            ("stepSize", "0.001"),
        ],
    )?;

    x.open("ModelVariables", &[])?;
    let time_vr = fmi_export::TIME_VALUE_REFERENCE.to_string();
    if v3 {
        x.empty(
            "Float64",
            &[
                ("name", TIME.0),
                ("valueReference", &time_vr),
                ("description", TIME.1),
                ("causality", "independent"),
                ("variability", "continuous"),
            ],
        )?;
    }
    for (row, v) in variables.iter().enumerate() {
        let vr = v.vr.to_string();
        let description = match v.ty {
            Type::Choice { items, .. } => format!("{}: {}", v.description, codes(items, true)),
            _ => v.description.to_string(),
        };
        let mut attributes = vec![
            ("name", v.name),
            ("valueReference", vr.as_str()),
            ("description", description.as_str()),
            ("causality", causality(v.causality)),
            ("variability", variability(v.variability)),
        ];
        if let Some(i) = v.initial {
            attributes.push(("initial", initial(i)));
        }
        let (element, mut typed) = typed(v, standard, units, &defaults);
        // A derivative names its state: FMI 2.0 by index (1-based), FMI 3.0 by value
        // reference.
        if let Some(&(state, _)) = states.iter().find(|(_, d)| *d == row) {
            let of = if v3 {
                variables[state].vr as usize
            } else {
                state + 1
            };
            typed.push(("derivative", of.to_string()));
        }
        if v3 {
            attributes.extend(pairs(&typed));
            x.empty(element, &attributes)?;
        } else {
            x.open("ScalarVariable", &attributes)?;
            x.empty(element, &pairs(&typed))?;
            x.close("ScalarVariable")?;
        }
    }
    x.close("ModelVariables")?;

    // FMI 2.0 names a variable by its index (1-based), FMI 3.0 by its value reference.
    let id = |row: usize| {
        if v3 {
            variables[row].vr.to_string()
        } else {
            (row + 1).to_string()
        }
    };
    let outputs: Vec<usize> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i)
        .collect();
    // Co-Simulation alone: every output is a state of the FMU (no direct feedthrough).
    // With Model Exchange, an output that is a continuous state depends on itself and
    // any other on every known (F_applied = F there).
    let dependencies = |row: usize| -> Option<String> {
        if !model_exchange {
            Some(String::new())
        } else {
            states.iter().find(|(s, _)| *s == row).map(|_| id(row))
        }
    };
    let derivatives: Vec<usize> = states.iter().map(|&(_, d)| d).collect();
    let mut initial_unknowns: Vec<usize> = outputs.iter().chain(&derivatives).copied().collect();
    initial_unknowns.sort_unstable();
    x.open("ModelStructure", &[])?;
    let (output, derivative, initial_unknown) = if v3 {
        ("Output", "ContinuousStateDerivative", "InitialUnknown")
    } else {
        ("Unknown", "Unknown", "Unknown")
    };
    let key = if v3 { "valueReference" } else { "index" };
    let section = |x: &mut Xml,
                   name: Option<&str>,
                   element: &str,
                   rows: &[usize],
                   with_dependencies: bool|
     -> std::io::Result<()> {
        if rows.is_empty() {
            return Ok(());
        }
        if let Some(name) = name {
            x.open(name, &[])?;
        }
        for &row in rows {
            let index = id(row);
            let depends = if with_dependencies {
                dependencies(row)
            } else {
                None
            };
            let mut attributes = vec![(key, index.as_str())];
            if let Some(d) = &depends {
                attributes.push(("dependencies", d.as_str()));
            }
            x.empty(element, &attributes)?;
        }
        if let Some(name) = name {
            x.close(name)?;
        }
        Ok(())
    };
    let grouped = |name: &'static str| (!v3).then_some(name);
    section(&mut x, grouped("Outputs"), output, &outputs, true)?;
    section(
        &mut x,
        grouped("Derivatives"),
        derivative,
        &derivatives,
        false,
    )?;
    section(
        &mut x,
        grouped("InitialUnknowns"),
        initial_unknown,
        &initial_unknowns,
        false,
    )?;
    x.close("ModelStructure")?;
    x.close("fmiModelDescription")?;
    let mut bytes = x.w.into_inner();
    bytes.push(b'\n');
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Validates `xml` against the XML schema of `standard` (the standards' own XSD files,
/// committed under `modelDescription/schema/`) with `xmllint` (Debian's libxml2-utils,
/// which `scripts/test.sh` installs).
pub fn validate_schema(xml: &str, standard: Standard) -> Result<(), String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("schema");
    let schema = match standard {
        Standard::Fmi2 => dir.join("fmi2/fmi2ModelDescription.xsd"),
        Standard::Fmi3 => dir.join("fmi3/fmi3ModelDescription.xsd"),
    };
    let mut child = std::process::Command::new("xmllint")
        .args(["--noout", "--schema"])
        .arg(&schema)
        .arg("-")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run xmllint ({e}): install libxml2-utils"))?;
    child
        .stdin
        .take()
        .ok_or("xmllint has no stdin")?
        .write_all(xml.as_bytes())
        .map_err(|e| format!("cannot write to xmllint: {e}"))?;
    let out = child
        .wait_with_output()
        .map_err(|e| format!("xmllint: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{} is not valid against {}: {}",
            if standard == Standard::Fmi3 {
                "FMI 3.0 XML"
            } else {
                "FMI 2.0 XML"
            },
            schema.display(),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The command line of the packing binaries (`src/bin/pack_*.rs` of each model crate,
/// which pass their crate's directory): `<library.so> <out.fmu>`
/// packs a library that meets the portable floor ([`elf`]) as an FMI 2.0 FMU, with `--fmi3`
/// first as an FMI 3.0 one (`--xml` too); `--any-glibc <library.so>
/// <out.fmu>` packs one linked against this host's glibc (the benchmarks' comparison
/// build only); `--xml <out.xml>` writes the XML alone; `--ssv <name> <out.ssv>` the
/// parameter set `name` of [`Model::PARAMETER_SETS`] ([`ssv`]); `--ssv-with <name>
/// <description> <out.ssv> NAME=VALUE...` a set of the values given ([`ssv::assigned`]:
/// each checked against the table, as a master would set it); `--check <file.fmu>` fails unless the `.fmu` was packed from
/// the sources now in the workspace ([`sources`]); `--docs <dir>` writes the FMU's
/// `documentation/index.html` and `model.png` into `dir` ([`page`]).
pub fn cli<M: Model>(model_dir: &str) {
    let sets = M::PARAMETER_SETS;
    let model_dir = Path::new(model_dir);
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let standard = if args.first().is_some_and(|a| a == "--fmi3") {
        args.remove(0);
        Standard::Fmi3
    } else {
        Standard::Fmi2
    };
    let result = match args.as_slice() {
        [flag, xml] if flag == "--xml" => render_for::<M>(standard).and_then(|text| {
            std::fs::write(xml, text).map_err(|e| format!("cannot write {xml}: {e}"))
        }),
        [flag, name, out] if flag == "--ssv" => sets
            .iter()
            .find(|set| set.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = sets.iter().map(|set| set.name).collect();
                format!("no parameter set {name:?}: the sets are {known:?}")
            })
            .and_then(|set| ssv::render(set.name, set.description, &(set.values)()))
            .and_then(|text| {
                std::fs::write(out, text).map_err(|e| format!("cannot write {out}: {e}"))
            }),
        [flag, name, description, out, assignments @ ..] if flag == "--ssv-with" => {
            ssv::assigned::<M>(assignments)
                .and_then(|model| ssv::render(name, description, &model))
                .and_then(|text| {
                    std::fs::write(out, text).map_err(|e| format!("cannot write {out}: {e}"))
                })
        }
        [flag, fmu] if flag == "--check" => sources::check_current(Path::new(fmu), model_dir),
        [flag, dir] if flag == "--docs" => page::documentation::<M>(model_dir).and_then(|docs| {
            let dir = Path::new(dir);
            write_file(&dir.join("documentation/index.html"), docs.html.as_bytes())?;
            write_file(&dir.join("model.png"), &docs.icon)
        }),
        [.., library, out] if !library.starts_with("--") => {
            let flags = &args[..args.len() - 2];
            pack_command::<M>(standard, flags, library, out, model_dir)
        }
        _ => Err(
            "usage: [--fmi3] [--any-glibc] [--binary <platform>=<library>]... <library.so> \
                  <out.fmu> | [--fmi3] --xml <out.xml> | --ssv <name> <out.ssv> | \
                  --ssv-with <name> <description> <out.ssv> NAME=VALUE... | \
                  --check <file.fmu> | --docs <dir>"
                .into(),
        ),
    };
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

/// `[--any-glibc] [--binary <platform>=<library>]... <library.so> <out.fmu>`.
fn pack_command<M: Model>(
    standard: Standard,
    flags: &[String],
    library: &str,
    out: &str,
    model_dir: &Path,
) -> Result<(), String> {
    let mut any_glibc = false;
    let mut others: Vec<(Platform, &Path)> = Vec::new();
    let mut flags = flags.iter();
    while let Some(flag) = flags.next() {
        match flag.as_str() {
            "--any-glibc" => any_glibc = true,
            "--binary" => {
                let spec = flags.next().ok_or("--binary needs <platform>=<library>")?;
                let (platform, path) = spec
                    .split_once('=')
                    .ok_or_else(|| format!("--binary {spec}: expected <platform>=<library>"))?;
                others.push((Platform::named(platform)?, Path::new(path)));
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    pack::<M>(
        standard,
        Path::new(library),
        &others,
        Path::new(out),
        model_dir,
        any_glibc,
    )
}

/// Writes `bytes` to `out`, making its directory.
fn write_file(out: &Path, bytes: &[u8]) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(out, bytes).map_err(|e| format!("cannot write {}: {e}", out.display()))
}

/// The zip of `entries` (name, bytes) in the given order, with the zip epoch
/// (1980-01-01) as every timestamp: the same entries give the same bytes.
fn zip_bytes(entries: &[(&str, &[u8])]) -> Result<Vec<u8>, String> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(*name, options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    Ok(zip.finish().map_err(|e| e.to_string())?.into_inner())
}

/// Packs the SSP `out` from `files`: the system structures (`*.ssd`: the default
/// `SystemStructure.ssd`, and variants of it) at the root, everything else (the FMUs,
/// the parameter sets `*.ssv`) under `resources/`, each in the order given.
pub fn pack_ssp(out: &Path, files: &[&Path]) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>)> = Vec::new();
    for p in files {
        let name = p
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("bad file name {}", p.display()))?;
        let bytes = std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
        let entry = if name.ends_with(".ssd") {
            name.to_string()
        } else {
            format!("resources/{name}")
        };
        entries.push((entry, bytes));
    }
    if !entries.iter().any(|(n, _)| n == "SystemStructure.ssd") {
        return Err("an SSP needs SystemStructure.ssd".into());
    }
    let entries: Vec<(&str, &[u8])> = entries
        .iter()
        .map(|(n, b)| (n.as_str(), b.as_slice()))
        .collect();
    write_file(out, &zip_bytes(&entries)?)
}

/// Packs `library` (the built shared library of `M` for this machine, x86-64 Linux,
/// whose crate is at `model_dir`) and the libraries `others` built for other platforms
/// into the `.fmu` at `out` ([`fmu_bytes_for`]).
pub fn pack<M: Model>(
    standard: Standard,
    library: &Path,
    others: &[(Platform, &Path)],
    out: &Path,
    model_dir: &Path,
    any_glibc: bool,
) -> Result<(), String> {
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()));
    let mut binaries = vec![(Platform::LinuxX64, read(library)?)];
    for (platform, path) in others {
        if binaries.iter().any(|(p, _)| p == platform) {
            return Err(format!("two binaries for {platform:?}"));
        }
        let bytes = read(path)?;
        // Refused by its own path (fmu_bytes_for checks every binary again).
        binary::check(*platform, &bytes, any_glibc)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        binaries.push((*platform, bytes));
    }
    let binaries: Vec<(Platform, &[u8])> =
        binaries.iter().map(|(p, b)| (*p, b.as_slice())).collect();
    let bytes = fmu_bytes_for::<M>(standard, &binaries, model_dir, any_glibc)
        .map_err(|e| format!("{}: {e}", library.display()))?;
    write_file(out, &bytes)
}

/// The `.fmu` of model `M` (crate at `model_dir`) around the x86-64 Linux library `so`,
/// after checking that the library needs nothing beyond the C runtime and, unless
/// `any_glibc`, no glibc newer than [`elf::GLIBC_FLOOR`]; with the digest of the sources
/// it was built from ([`sources::ENTRY`]). Entries are stored in a fixed order with the
/// zip epoch (1980-01-01) as timestamp, so the same library gives the same bytes.
pub fn fmu_bytes<M: Model>(
    so: &[u8],
    model_dir: &Path,
    any_glibc: bool,
) -> Result<Vec<u8>, String> {
    fmu_bytes_for::<M>(
        Standard::Fmi2,
        &[(Platform::LinuxX64, so)],
        model_dir,
        any_glibc,
    )
}

/// [`fmu_bytes`] for `standard` with a binary per platform, each checked by
/// [`binary::check`] and stored under the standard's platform folder (`linux64`,
/// `x86_64-linux`, `win64`, …; one library exports both standards' functions), in the
/// order of [`binary::PLATFORMS`], with the standard's XML.
pub fn fmu_bytes_for<M: Model>(
    standard: Standard,
    binaries: &[(Platform, &[u8])],
    model_dir: &Path,
    any_glibc: bool,
) -> Result<Vec<u8>, String> {
    for (platform, bytes) in binaries {
        binary::check(*platform, bytes, any_glibc)?;
    }
    let xml = render_for::<M>(standard)?;
    let docs = page::documentation::<M>(model_dir)?;
    let license = page::license_text();
    let built_from = sources::digest(model_dir)?;
    let id = M::INFO.model_identifier;
    let mut binaries = binaries.to_vec();
    binaries.sort_by_key(|(platform, _)| *platform);
    let names: Vec<String> = binaries
        .iter()
        .map(|(p, _)| format!("binaries/{}/{id}{}", p.folder(standard), p.suffix()))
        .collect();
    let mut entries: Vec<(&str, &[u8])> = vec![
        ("modelDescription.xml", xml.as_bytes()),
        ("model.png", &docs.icon),
    ];
    entries.extend(
        names
            .iter()
            .map(String::as_str)
            .zip(binaries.iter().map(|(_, b)| *b)),
    );
    entries.extend([
        ("documentation/index.html", docs.html.as_bytes()),
        ("documentation/licenses/license.txt", license.as_bytes()),
        (sources::ENTRY, built_from.as_bytes()),
    ]);
    zip_bytes(&entries)
}

/// The bytes of entry `name` of the zip archive (`.fmu`, `.ssp`) at `archive`.
pub fn read_entry(archive: &Path, name: &str) -> Result<Vec<u8>, String> {
    let open =
        |e: &dyn std::fmt::Display| format!("cannot read {name} of {}: {e}", archive.display());
    let file = std::fs::File::open(archive).map_err(|e| open(&e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| open(&e))?;
    let mut entry = zip.by_name(name).map_err(|e| open(&e))?;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut entry, &mut bytes).map_err(|e| open(&e))?;
    Ok(bytes)
}
