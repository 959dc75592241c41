//! How a table's variable reads in every file rendered from it (the XML, the SSV, the
//! page): its unit and the unit's definition in SI base units, and its start value as
//! text.

use fmi_export::table::{Type, Value, Variable};

/// An SI unit this project uses.
pub(crate) struct Unit {
    /// Its name.
    pub(crate) name: &'static str,
    /// Its base-unit exponents.
    pub(crate) base: &'static [(&'static str, i32)],
    /// Its display unit and factor.
    pub(crate) display: Option<(&'static str, f64)>,
}

pub(crate) const DEG_PER_RAD: f64 = 57.295_779_513_082_32;

pub(crate) const UNITS: &[Unit] = &[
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

/// The unit of `v` (`None`: none, or not a real).
pub(crate) fn unit_of<M>(v: &Variable<M>) -> Option<&'static str> {
    match v.ty {
        Type::Real { unit, .. } => unit,
        _ => None,
    }
}

/// A real in the shortest form that reads back to the same `f64`.
pub(crate) fn real(x: f64) -> String {
    format!("{x:?}")
}

/// The `start` attribute of `v`, read from the model's defaults (`None`: it has none).
pub(crate) fn start<M>(v: &Variable<M>, defaults: &M) -> Option<String> {
    v.has_start().then(|| match (v.get)(defaults) {
        Value::Real(r) => real(r),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    })
}

/// The definitions of the units `variables` use, each once, in order of first use.
pub(crate) fn units_of<'a, M: 'a>(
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
