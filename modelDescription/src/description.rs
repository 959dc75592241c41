//! `modelDescription.xml`, FMI 2.0 and FMI 3.0, rendered from a model's variable table
//! (crate docs), and its check against the standards' XSDs.

use crate::variable::{Unit, real, start, units_of};
use crate::xml::Xml;
use fmi_export::Model;
use fmi_export::instance::Standard;
use fmi_export::table::{Causality, Initial, Type, Variability, Variable, codes};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};
use std::io::Write;
use std::path::Path;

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

/// `modelDescription.xml` of model `M` for FMI 2.0.
pub fn render<M: Model>() -> Result<String, String> {
    render_for::<M>(Standard::Fmi2)
}

/// `modelDescription.xml` of model `M` for `standard`.
pub fn render_for<M: Model>(standard: Standard) -> Result<String, String> {
    render_with_sources::<M>(standard, &[])
}

/// [`render_for`] of a source-code FMU: FMI 2.0 lists `source_files` (in `sources/`) in
/// `<SourceFiles>` of each interface; FMI 3.0 has them in `sources/buildDescription.xml`
/// instead ([`crate::source_fmu`]), and its XML is unchanged.
pub fn render_with_sources<M: Model>(
    standard: Standard,
    source_files: &[String],
) -> Result<String, String> {
    let variables = M::variables();
    fmi_export::table::validate_table(variables)?;
    let units = units_of(variables)?;
    let states = continuous_states::<M>()?;
    write_xml::<M>(standard, &units, &states, source_files)
        .map_err(|e| format!("cannot write XML: {e}"))
}

/// `<ModelExchange>` / `<CoSimulation>`, with FMI 2.0's `<SourceFiles>` of a source-code
/// FMU.
fn interface(
    x: &mut Xml,
    name: &str,
    attributes: &[(&str, &str)],
    v3: bool,
    source_files: &[String],
) -> std::io::Result<()> {
    if v3 || source_files.is_empty() {
        return x.empty(name, attributes);
    }
    x.open(name, attributes)?;
    x.open("SourceFiles", &[])?;
    for file in source_files {
        x.empty("File", &[("name", file)])?;
    }
    x.close("SourceFiles")?;
    x.close(name)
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
    source_files: &[String],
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
    if M::DIRECTIONAL_DERIVATIVES {
        if v3 {
            common.push(("providesDirectionalDerivatives", "true"));
            common.push(("providesAdjointDerivatives", "true"));
        } else {
            common.push(("providesDirectionalDerivative", "true"));
        }
    }
    if model_exchange {
        let mut me = common.clone();
        me.push(if v3 {
            ("needsCompletedIntegratorStep", "false")
        } else {
            ("completedIntegratorStepNotNeeded", "true")
        });
        interface(&mut x, "ModelExchange", &me, v3, source_files)?;
    }
    let mut cs = common;
    cs.insert(1, ("canHandleVariableCommunicationStepSize", "true"));
    interface(&mut x, "CoSimulation", &cs, v3, source_files)?;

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
    // With Model Exchange, what the model declares (`Model::dependencies`), else an
    // output that is a continuous state depends on itself and any other on every known
    // (F_applied = F there). Parameters are knowns there in FMI 3.0 only: FMI 2.0.5
    // §2.2.8, "dependencies of variables that are fixed in Event and Continuous-Time
    // Mode and at Communication Points are not shown"; FMI 3.0.2 §2.4.8 lists
    // "parameters (variables with causality = parameter)" among the knowns.
    let declared = |row: usize, initial: bool| {
        let names = if initial {
            M::initial_dependencies(variables[row].name)
        } else {
            M::dependencies(variables[row].name)
        };
        names.map(|names| {
            // In ascending order of index (FMI 2.0) or value reference (FMI 3.0).
            let mut known: Vec<usize> = names
                .iter()
                .map(|n| {
                    let known = variables.iter().position(|v| v.name == *n);
                    known.unwrap_or_else(|| panic!("{}: no known {n}", variables[row].name))
                })
                .filter(|&k| initial || v3 || variables[k].causality != Causality::Parameter)
                .collect();
            known.sort_unstable_by_key(|&k| if v3 { variables[k].vr as usize } else { k });
            known.iter().map(|&k| id(k)).collect::<Vec<_>>().join(" ")
        })
    };
    let dependencies = |row: usize, initial: bool| -> Option<String> {
        if initial {
            declared(row, true)
        } else if !model_exchange {
            Some(String::new())
        } else {
            declared(row, false).or_else(|| states.iter().find(|(s, _)| *s == row).map(|_| id(row)))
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
                   initial: bool|
     -> std::io::Result<()> {
        if rows.is_empty() {
            return Ok(());
        }
        if let Some(name) = name {
            x.open(name, &[])?;
        }
        for &row in rows {
            let index = id(row);
            let depends = dependencies(row, initial);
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
    section(&mut x, grouped("Outputs"), output, &outputs, false)?;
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
        true,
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
    let (schema, what) = match standard {
        Standard::Fmi2 => ("fmi2/fmi2ModelDescription.xsd", "FMI 2.0 XML"),
        Standard::Fmi3 => ("fmi3/fmi3ModelDescription.xsd", "FMI 3.0 XML"),
    };
    validate_against(xml, schema, what)
}

/// Validates `xml` (`what`, for the message) against the standards' schema `schema`
/// (relative to `modelDescription/schema/`) with xmllint.
pub fn validate_against(xml: &str, schema: &str, what: &str) -> Result<(), String> {
    let schema = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("schema")
        .join(schema);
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
            "{what} is not valid against {}: {}",
            schema.display(),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}
