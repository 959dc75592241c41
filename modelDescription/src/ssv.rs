//! SSP parameter sets (`.ssv`, SSP 1.0 `SystemStructureParameterValues`) rendered from a
//! model's variable table, and read back onto a model through the same table.
//!
//! A set holds the parameters whose value differs from the FMU's start value, under the
//! FMU variable names, so it binds to a component as it is (`ssd:ParameterBinding` on the
//! component: libcosim's SSP loader) or, with the component's name and a dot in front,
//! at the system level (SSP's hierarchical names; fmpy's `simulate_ssp` parameter sets).
//! Reals carry their unit (declared in the set's `<ssv:Units>`), choices their integer
//! code; each parameter's description names the code's meaning.

use crate::variable::{Unit, real, unit_of, units_of};
use crate::xml::Xml;
use fmi_export::Model;
/// A parameter's value, as the FMI calls carry it.
pub use fmi_export::table::Value;
use fmi_export::table::{Causality, ParameterSet, Type, Variable};
use quick_xml::Reader;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";

/// Whether a set may carry `v`: a parameter a master can set before initialisation.
fn settable<M>(v: &Variable<M>) -> bool {
    v.causality == Causality::Parameter && v.has_start() && v.set.is_some()
}

/// What the description of `v = value` says: the variable's description, and for a
/// choice the name and meaning of the code.
pub fn describe<M>(v: &Variable<M>, value: Value) -> String {
    match (v.ty, value) {
        (Type::Choice { items, .. }, Value::Integer(code)) => {
            let (name, meaning) = usize::try_from(code - 1)
                .ok()
                .and_then(|i| items.get(i))
                .copied()
                .unwrap_or(("?", "?"));
            format!("{}: {code} = {name} ({meaning})", v.description)
        }
        _ => v.description.to_string(),
    }
}

/// Every settable parameter whose value in `values` differs from its start value, with
/// that value, in table order.
pub fn changed<M: Model>(values: &M) -> Vec<(&'static Variable<M>, Value)> {
    let defaults = M::default();
    M::variables()
        .iter()
        .filter(|v| settable(v))
        .map(|v| (v, (v.get)(values)))
        .filter(|(v, value)| *value != (v.get)(&defaults))
        .collect()
}

/// The parameter set `name` that turns a fresh instance of `M` into `values`: every
/// settable parameter whose value in `values` differs from its start value.
pub fn render<M: Model>(name: &str, description: &str, values: &M) -> Result<String, String> {
    let changed = changed(values);
    for (v, value) in &changed {
        v.check(*value).map_err(|e| format!("{}: {e}", v.name))?;
    }
    let units = units_of(changed.iter().map(|(v, _)| *v))?;
    write(name, description, &changed, &units).map_err(|e| format!("cannot write XML: {e}"))
}

fn write<M>(
    name: &str,
    description: &str,
    changed: &[(&Variable<M>, Value)],
    units: &[&Unit],
) -> std::io::Result<String> {
    let mut x = Xml {
        w: Writer::new_with_indent(Vec::new(), b' ', 2),
    };
    x.w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    x.open(
        "ssv:ParameterSet",
        &[
            ("xmlns:ssc", SSC),
            ("xmlns:ssv", SSV),
            ("version", "1.0"),
            ("name", name),
            ("description", description),
            ("generationTool", "crane-fmu"),
        ],
    )?;
    x.open("ssv:Parameters", &[])?;
    for &(v, value) in changed {
        let text = describe(v, value);
        x.open(
            "ssv:Parameter",
            &[("name", v.name), ("description", text.as_str())],
        )?;
        match value {
            Value::Real(r) => {
                let r = real(r);
                let mut attributes = vec![("value", r.as_str())];
                if let Some(unit) = unit_of(v) {
                    attributes.push(("unit", unit));
                }
                x.empty("ssv:Real", &attributes)?;
            }
            Value::Integer(i) => x.empty("ssv:Integer", &[("value", &i.to_string())])?,
            Value::Boolean(b) => x.empty("ssv:Boolean", &[("value", &b.to_string())])?,
        }
        x.close("ssv:Parameter")?;
    }
    x.close("ssv:Parameters")?;
    if !units.is_empty() {
        x.open("ssv:Units", &[])?;
        for unit in units {
            x.open("ssc:Unit", &[("name", unit.name)])?;
            let exponents: Vec<(&str, String)> =
                unit.base.iter().map(|&(b, e)| (b, e.to_string())).collect();
            let attributes: Vec<(&str, &str)> =
                exponents.iter().map(|(b, e)| (*b, e.as_str())).collect();
            x.empty("ssc:BaseUnit", &attributes)?;
            x.close("ssc:Unit")?;
        }
        x.close("ssv:Units")?;
    }
    x.close("ssv:ParameterSet")?;
    let mut text = String::from_utf8(x.w.into_inner()).map_err(std::io::Error::other)?;
    text.push('\n');
    Ok(text)
}

/// The parameters of the set `text`: name and value, in file order.
pub fn parameters(text: &str) -> Result<Vec<(String, Value)>, String> {
    let mut reader = Reader::from_str(text);
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("parameter set: {e}"))?;
        let element = match &event {
            Event::Start(e) | Event::Empty(e) => e,
            Event::Eof => break,
            _ => continue,
        };
        let attribute = |key: &str| -> Result<Option<String>, String> {
            for a in element.attributes() {
                let a = a.map_err(|e| format!("parameter set: {e}"))?;
                if a.key.as_ref() == key {
                    let value = a
                        .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                        .map_err(|e| format!("parameter set: {e}"))?;
                    return Ok(Some(value.into_owned()));
                }
            }
            Ok(None)
        };
        let tag = element.name().as_ref().to_string();
        let value = match tag.as_str() {
            "ssv:Parameter" => {
                current = Some(attribute("name")?.ok_or("a parameter without a name")?);
                continue;
            }
            "ssv:Real" | "ssv:Integer" | "ssv:Boolean" => {
                attribute("value")?.ok_or("a parameter value without `value`")?
            }
            _ => continue,
        };
        let name = current.take().ok_or("a value outside a parameter")?;
        let bad = |e: &dyn std::fmt::Display| format!("{name}: {value:?}: {e}");
        let value = match tag.as_str() {
            "ssv:Real" => Value::Real(value.parse().map_err(|e| bad(&e))?),
            "ssv:Integer" => Value::Integer(value.parse().map_err(|e| bad(&e))?),
            _ => Value::Boolean(value.parse().map_err(|e| bad(&e))?),
        };
        out.push((name, value));
    }
    Ok(out)
}

/// Sets the parameters of the set `text` on `model` through its table, as a master
/// would: a name may carry `prefix` (e.g. `"controller."`); each must be a settable
/// parameter of the declared type, in its range, or the whole set is refused with the
/// parameter's name.
pub fn apply<M: Model>(text: &str, prefix: &str, model: &mut M) -> Result<(), String> {
    for (name, value) in parameters(text)? {
        let bare = name.strip_prefix(prefix).unwrap_or(&name);
        let v = M::variables()
            .iter()
            .find(|v| v.name == bare)
            .ok_or_else(|| format!("{name}: no such variable"))?;
        let set = v
            .set
            .filter(|_| settable(v))
            .ok_or_else(|| format!("{name}: not a settable parameter"))?;
        let typed = match (v.ty, value) {
            (Type::Real { .. }, Value::Real(_))
            | (Type::Choice { .. } | Type::Integer { .. }, Value::Integer(_))
            | (Type::Boolean, Value::Boolean(_)) => value,
            _ => return Err(format!("{name}: {value:?} is not of the declared type")),
        };
        v.check(typed).map_err(|e| format!("{name}: {e}"))?;
        set(model, typed);
    }
    Ok(())
}

/// A fresh instance of `M` with `assignments` (`name=value`) set through its table as a
/// master would: a Real takes a number, a choice its code or its item's name, an Integer
/// a number, a Boolean `true`/`false`; each a settable parameter, in its declared range.
/// Every problem is named in the one error.
pub fn assigned<M: Model>(assignments: &[String]) -> Result<M, String> {
    let mut model = M::default();
    let mut problems = Vec::new();
    for assignment in assignments {
        let Some((name, text)) = assignment.split_once('=') else {
            problems.push(format!("{assignment:?}: not name=value"));
            continue;
        };
        let Some(v) = M::variables().iter().find(|v| v.name == name) else {
            problems.push(format!("{name}: no such variable"));
            continue;
        };
        let Some(set) = v.set.filter(|_| settable(v)) else {
            problems.push(format!("{name}: not a settable parameter"));
            continue;
        };
        let value = match v.ty {
            Type::Real { .. } => text.parse().ok().map(Value::Real),
            Type::Integer { .. } => text.parse().ok().map(Value::Integer),
            Type::Choice { items, .. } => text
                .parse()
                .ok()
                .or_else(|| {
                    let at = items.iter().position(|(item, _)| *item == text)?;
                    i32::try_from(at + 1).ok()
                })
                .map(Value::Integer),
            Type::Boolean => text.parse().ok().map(Value::Boolean),
        };
        match value.map(|value| v.check(value).map(|()| value)) {
            Some(Ok(value)) => set(&mut model, value),
            Some(Err(e)) => problems.push(format!("{name}: {e}")),
            None => problems.push(format!("{name} = {text:?}: not a value of its type")),
        }
    }
    if problems.is_empty() {
        Ok(model)
    } else {
        Err(problems.join("; "))
    }
}

/// Checks a shipped parameter set: the committed file `committed` is what [`render`]
/// gives now, and setting it on a fresh instance through the table (names bare, and
/// with `prefix`) gives a model whose every variable reads as the set's model does.
pub fn verify<M: Model>(
    committed: &str,
    set: &ParameterSet<M>,
    prefix: &str,
) -> Result<(), String> {
    let (name, description) = (set.name, set.description);
    let target = (set.values)();
    if render(name, description, &target)? != committed {
        return Err(format!("{name}.ssv is not what the table renders now"));
    }
    let prefixed: String = committed.replace(
        "<ssv:Parameter name=\"",
        &format!("<ssv:Parameter name=\"{prefix}"),
    );
    for text in [committed, prefixed.as_str()] {
        let mut applied = M::default();
        apply(text, prefix, &mut applied)?;
        for v in M::variables() {
            let (got, want) = ((v.get)(&applied), (v.get)(&target));
            if got != want {
                return Err(format!(
                    "{name}.ssv sets {} to {got:?}, the set has {want:?}",
                    v.name
                ));
            }
        }
    }
    Ok(())
}
