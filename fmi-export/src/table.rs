//! The variable table: one source of truth per FMU.
//!
//! Each row names a variable with its explicit, stable value reference, causality,
//! variability, initial, type (unit, min, max) and accessors into the model. The same
//! table drives `fmi2Get*`/`fmi2Set*`, the start values (read from the model's
//! default), the range checks, the rendered `modelDescription.xml` and the GUID, so
//! the binary and its XML cannot drift apart.

use std::fmt::Write;

/// Identity of a model: what `<fmiModelDescription>` and `<CoSimulation>` say.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the shared library's name and the C symbol prefix.
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `version`.
    pub version: &'static str,
}

/// `causality` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local`.
    Local,
}

/// `variability` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// `constant`.
    Constant,
    /// `fixed`: set before initialisation only.
    Fixed,
    /// `tunable`: may change between steps.
    Tunable,
    /// `discrete`.
    Discrete,
    /// `continuous`.
    Continuous,
}

/// `initial` of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// `exact`.
    Exact,
    /// `approx`.
    Approx,
    /// `calculated`.
    Calculated,
}

/// The type of a variable, with the attributes the XML declares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Type {
    /// `<Real>` with an SI unit (declared in `<UnitDefinitions>`) and a range.
    Real {
        /// Unit name, e.g. `"m"`, `"rad"`.
        unit: Option<&'static str>,
        /// Smallest allowed value.
        min: Option<f64>,
        /// Largest allowed value.
        max: Option<f64>,
    },
    /// One of a list of named choices, coded 1 … n (`fmi2Integer`). The XML declares it
    /// as an `<Integer>` with `min="1"`, `max="n"` and a `declaredType` whose description
    /// lists the codes, not as an `<Enumeration>`, which the OSP masters (libcosim, Ecos)
    /// skip (`docs/architecture.md`, "Choices are coded integers").
    Choice {
        /// Type name (`<SimpleType name>`).
        name: &'static str,
        /// `(item name, description)`; the first item has code 1.
        items: &'static [(&'static str, &'static str)],
    },
    /// `<Integer>` with a range (a count or a seed, not a choice).
    Integer {
        /// Smallest allowed value.
        min: i32,
        /// Largest allowed value.
        max: i32,
    },
    /// `<Boolean>`.
    Boolean,
}

/// A value as the FMI calls carry it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// `fmi2Real`.
    Real(f64),
    /// `fmi2Integer` (the code of a [`Type::Choice`]).
    Integer(i32),
    /// `fmi2Boolean`.
    Boolean(bool),
}

impl Value {
    /// The real it carries (NaN for another kind: never asked of the table's rows,
    /// whose kind the dispatch checks first).
    pub fn real(self) -> f64 {
        match self {
            Value::Real(x) => x,
            _ => f64::NAN,
        }
    }

    /// The integer it carries (0 for another kind, as [`Value::real`]).
    pub fn integer(self) -> i32 {
        match self {
            Value::Integer(i) => i,
            _ => 0,
        }
    }

    /// The boolean it carries (false for another kind, as [`Value::real`]).
    pub fn boolean(self) -> bool {
        matches!(self, Value::Boolean(true))
    }
}

/// A named set of parameter values a model's crate ships (rendered as an SSP `.ssv`
/// parameter set by the host-side tooling).
#[derive(Debug)]
pub struct ParameterSet<M> {
    /// Name (the file is `modelDescription/<name>.ssv`).
    pub name: &'static str,
    /// What the set is for.
    pub description: &'static str,
    /// The model the set makes of a fresh instance.
    pub values: fn() -> M,
}

/// One continuous state of a Model Exchange model: the table's variable that holds it,
/// the table's variable of its derivative (`der(…)`), and its nominal value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousState {
    /// The state's variable name.
    pub state: &'static str,
    /// The derivative's variable name.
    pub derivative: &'static str,
    /// The state's nominal value (`fmi…GetNominalsOfContinuousStates`).
    pub nominal: f64,
}

/// One row of the table.
#[derive(Debug)]
pub struct Variable<M> {
    /// Value reference, stable across versions.
    pub vr: u32,
    /// Name, as users' scripts and connections use it.
    pub name: &'static str,
    /// Description, with the unit and the paper's symbol.
    pub description: &'static str,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Initial (`None`: the attribute is omitted).
    pub initial: Option<Initial>,
    /// Type and range.
    pub ty: Type,
    /// Reads the value.
    pub get: fn(&M) -> Value,
    /// Writes the value (`None`: cannot be set). Called only after the range check.
    pub set: Option<fn(&mut M, Value)>,
}

impl<M> Variable<M> {
    /// Whether the XML carries a `start` attribute: inputs, and variables whose
    /// initial value is `exact` or `approx`.
    pub fn has_start(&self) -> bool {
        self.causality == Causality::Input
            || matches!(self.initial, Some(Initial::Exact | Initial::Approx))
    }

    /// Checks `value` against the variable's type and declared range; the message names
    /// the variable, the value and the allowed range.
    #[inline]
    pub fn check(&self, value: Value) -> Result<(), String> {
        let ok = match (&self.ty, value) {
            // An input is only sampled in doStep, which refuses a non-finite one.
            (Type::Real { min, max, .. }, Value::Real(v)) => {
                (v.is_finite() && min.is_none_or(|m| v >= m) && max.is_none_or(|m| v <= m))
                    || (self.causality == Causality::Input && !v.is_finite())
            }
            (Type::Choice { items, .. }, Value::Integer(v)) => {
                (1..=items.len() as i32).contains(&v)
            }
            (&Type::Integer { min, max }, Value::Integer(v)) => (min..=max).contains(&v),
            (Type::Boolean, Value::Boolean(_)) => true,
            _ => false,
        };
        if ok { Ok(()) } else { Err(self.refusal(value)) }
    }

    #[cold]
    fn refusal(&self, value: Value) -> String {
        let shown = match value {
            Value::Real(v) => v.to_string(),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
        };
        match (self.ty, value) {
            (Type::Real { .. }, Value::Real(_))
            | (Type::Choice { .. } | Type::Integer { .. }, Value::Integer(_))
            | (Type::Boolean, Value::Boolean(_)) => format!(
                "{} = {shown} is out of range: allowed {}",
                self.name,
                self.range()
            ),
            _ => format!("{} is not of the type of this call", self.name),
        }
    }

    /// The allowed range, in words.
    pub fn range(&self) -> String {
        let mut s = String::new();
        match self.ty {
            Type::Real { min, max, unit } => {
                let unit = unit.map_or(String::new(), |u| format!(" {u}"));
                let _ = match (min, max) {
                    (Some(lo), Some(hi)) => write!(s, "[{lo}, {hi}]{unit}"),
                    (Some(lo), None) => write!(s, ">= {lo}{unit}"),
                    (None, Some(hi)) => write!(s, "<= {hi}{unit}"),
                    (None, None) => write!(s, "any finite value"),
                };
            }
            Type::Choice { items, .. } => s = codes(items, true),
            Type::Integer { min, max } => {
                let _ = write!(s, "integers in [{min}, {max}]");
            }
            Type::Boolean => s.push_str("true or false"),
        }
        s
    }
}

/// The codes of a choice in words: `1 = none, 2 = paper`, or with `meanings`
/// `1 = none: No state-dependent …; 2 = paper: Friction …`.
pub fn codes(items: &[(&str, &str)], meanings: bool) -> String {
    let mut s = String::new();
    for (i, (name, meaning)) in items.iter().enumerate() {
        let _ = match (i, meanings) {
            (0, false) => write!(s, "1 = {name}"),
            (_, false) => write!(s, ", {} = {name}", i + 1),
            (0, true) => write!(s, "1 = {name}: {meaning}"),
            (_, true) => write!(s, "; {} = {name}: {meaning}", i + 1),
        };
    }
    s
}

/// Every check a table must pass: unique names, value references unique across types
/// and below 65,535 (the instance indexes its rows by value reference), valid
/// causality/variability/initial combinations (FMI 2.0 tables 2 and 3), setters
/// exactly where a value may be set.
pub fn validate_table<M>(variables: &[Variable<M>]) -> Result<(), String> {
    for (i, v) in variables.iter().enumerate() {
        if v.vr >= u32::from(u16::MAX) {
            return Err(format!("{}: value reference {} above 65,534", v.name, v.vr));
        }
        for w in &variables[..i] {
            if w.vr == v.vr {
                return Err(format!(
                    "{} and {} share value reference {}",
                    w.name, v.name, v.vr
                ));
            }
            if w.name == v.name {
                return Err(format!("{} is declared twice", v.name));
            }
        }
        use Causality as C;
        use Variability as V;
        let combination_ok = match (v.causality, v.variability) {
            (C::Parameter, V::Fixed | V::Tunable) => v.initial == Some(Initial::Exact),
            (C::CalculatedParameter, V::Fixed | V::Tunable) => {
                matches!(v.initial, Some(Initial::Calculated | Initial::Approx))
            }
            (C::Input, V::Discrete | V::Continuous) => v.initial.is_none(),
            (C::Output, V::Discrete | V::Continuous) => v.initial.is_some(),
            (C::Local, _) => true,
            _ => false,
        };
        if !combination_ok {
            return Err(format!(
                "{}: invalid causality/variability/initial combination",
                v.name
            ));
        }
        let settable = matches!(v.causality, C::Parameter | C::Input);
        if settable != v.set.is_some() {
            return Err(format!(
                "{}: a setter exactly for parameters and inputs",
                v.name
            ));
        }
    }
    Ok(())
}

/// What a model says each of its `Real` parameters' declared range must exclude, by
/// name: `positive` ones have `min > 0` (masses, lengths, most gains: 0 or less is
/// meaningless or unstable), `non_negative` ones `min = 0` (a gain, a time constant or
/// a noise that 0 turns off), `signed` ones `min < 0 < max` (positions, initial states).
#[derive(Clone, Copy, Debug)]
pub struct RangeClasses<'a> {
    /// `min > 0`.
    pub positive: &'a [&'a str],
    /// `min = 0`.
    pub non_negative: &'a [&'a str],
    /// `min < 0 < max`.
    pub signed: &'a [&'a str],
}

/// Every way the `Real` parameters of `variables` break `classes`: a parameter without a
/// declared `min` and `max` (finite, `min < max`), in no class or in more than one, or
/// whose `min` is not its class's. Empty: every range is declared and means something.
pub fn range_problems<M>(variables: &[Variable<M>], classes: RangeClasses<'_>) -> Vec<String> {
    let mut problems = Vec::new();
    for v in variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let Type::Real { min, max, .. } = v.ty else {
            continue;
        };
        let (Some(min), Some(max)) = (min, max) else {
            problems.push(format!("{}: no declared min and max", v.name));
            continue;
        };
        if !(min.is_finite() && max.is_finite() && min < max) {
            problems.push(format!("{}: [{min}, {max}] is not a range", v.name));
        }
        let class = [
            (classes.positive, min > 0.0, "min > 0"),
            (classes.non_negative, min == 0.0, "min = 0"),
            (classes.signed, min < 0.0 && max > 0.0, "min < 0 < max"),
        ];
        let named: Vec<_> = class
            .iter()
            .filter(|(names, _, _)| names.contains(&v.name))
            .collect();
        match named.as_slice() {
            [(_, true, _)] => {}
            [(_, false, rule)] => {
                problems.push(format!("{}: declared [{min}, {max}], not {rule}", v.name));
            }
            [] => problems.push(format!("{}: in no range class", v.name)),
            _ => problems.push(format!("{}: in more than one range class", v.name)),
        }
    }
    for name in [classes.positive, classes.non_negative, classes.signed].concat() {
        if !variables.iter().any(|v| v.name == name) {
            problems.push(format!("{name}: classed, but not a variable"));
        }
    }
    problems
}

/// The GUID: a deterministic hash (two FNV-1a 64-bit passes) of the model info and
/// every row of the table, start values included, formatted as a UUID. Any change to
/// the interface changes it; rebuilding the same interface does not.
pub fn guid<M: Default>(info: &ModelInfo, variables: &[Variable<M>]) -> String {
    let defaults = M::default();
    let mut text = format!("{info:?}");
    for v in variables {
        let _ = write!(
            text,
            "|{}:{}:{:?}:{:?}:{:?}:{:?}:{}",
            v.vr,
            v.name,
            v.causality,
            v.variability,
            v.initial,
            v.ty,
            if v.has_start() {
                format!("{:?}", (v.get)(&defaults))
            } else {
                String::new()
            },
        );
    }
    let fnv = |basis: u64| {
        text.bytes().fold(basis, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        })
    };
    let (a, b) = (fnv(0xcbf2_9ce4_8422_2325), fnv(0x8422_2325_cbf2_9ce4));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// A `Real` variable stored in the field path `$field` of the model (read and written
/// there): the common body of [`real_parameter!`] and [`real_input!`].
#[doc(hidden)]
#[macro_export]
macro_rules! real_field {
    ($vr:expr, $name:expr, $description:expr, $causality:ident, $variability:ident, $initial:expr, $unit:expr, $min:expr, $max:expr, $($field:ident).+) => {
        $crate::table::Variable {
            vr: $vr,
            name: $name,
            description: $description,
            causality: $crate::table::Causality::$causality,
            variability: $crate::table::Variability::$variability,
            initial: $initial,
            ty: $crate::table::Type::Real { unit: $unit, min: $min, max: $max },
            get: |m| $crate::table::Value::Real(m.$($field).+),
            set: Some(|m, v| {
                if let $crate::table::Value::Real(x) = v {
                    m.$($field).+ = x;
                }
            }),
        }
    };
}

/// A `Real` parameter with `variability="fixed"` and `initial="exact"`, read from and
/// written to the field path `$field` of the model.
#[macro_export]
macro_rules! real_parameter {
    ($vr:expr, $name:expr, $description:expr, $unit:expr, $min:expr, $max:expr, $($field:ident).+) => {
        $crate::real_field!(
            $vr, $name, $description, Parameter, Fixed,
            Some($crate::table::Initial::Exact), $unit, $min, $max, $($field).+
        )
    };
}

/// A continuous `Real` input, stored in the field path `$field` of the model.
#[macro_export]
macro_rules! real_input {
    ($vr:expr, $name:expr, $description:expr, $unit:expr, $($field:ident).+) => {
        $crate::real_field!(
            $vr, $name, $description, Input, Continuous, None, $unit, None, None, $($field).+
        )
    };
}

/// A calculated continuous `Real` of causality `$causality` read by `$get` (no
/// setter): the common body of [`real_output!`] and [`real_local!`].
#[doc(hidden)]
#[macro_export]
macro_rules! real_calculated {
    ($causality:ident, $vr:expr, $name:expr, $description:expr, $unit:expr, $get:expr) => {
        $crate::table::Variable {
            vr: $vr,
            name: $name,
            description: $description,
            causality: $crate::table::Causality::$causality,
            variability: $crate::table::Variability::Continuous,
            initial: Some($crate::table::Initial::Calculated),
            ty: $crate::table::Type::Real {
                unit: $unit,
                min: None,
                max: None,
            },
            get: |m| $crate::table::Value::Real($get(m)),
            set: None,
        }
    };
}

/// A continuous `Real` output computed by `$get` (initial = calculated, no setter).
#[macro_export]
macro_rules! real_output {
    ($vr:expr, $name:expr, $description:expr, $unit:expr, $get:expr) => {
        $crate::real_calculated!(Output, $vr, $name, $description, $unit, $get)
    };
}

/// A continuous `Real` local variable computed by `$get` (a Model Exchange
/// derivative `der(…)`; initial = calculated, no setter).
#[macro_export]
macro_rules! real_local {
    ($vr:expr, $name:expr, $description:expr, $unit:expr, $get:expr) => {
        $crate::real_calculated!(Local, $vr, $name, $description, $unit, $get)
    };
}

/// A [`Type::Choice`] parameter (`fixed`, `exact`) over `items`, mapped by position to
/// and from the Rust enum values `[$variant, …]` in the field path `$field` (code 1 is
/// the first variant).
#[macro_export]
macro_rules! enum_parameter {
    ($vr:expr, $name:expr, $description:expr, $type_name:expr, $items:expr, [$($variant:expr),+], $($field:ident).+) => {
        $crate::table::Variable {
            vr: $vr,
            name: $name,
            description: $description,
            causality: $crate::table::Causality::Parameter,
            variability: $crate::table::Variability::Fixed,
            initial: Some($crate::table::Initial::Exact),
            ty: $crate::table::Type::Choice { name: $type_name, items: $items },
            get: |m| {
                let variants = [$($variant),+];
                $crate::table::Value::Integer(variants.iter().position(|v| *v == m.$($field).+).map_or(1, |i| i as i32 + 1))
            },
            set: Some(|m, v| {
                let variants = [$($variant),+];
                if let $crate::table::Value::Integer(i) = v {
                    if let Some(variant) = usize::try_from(i - 1).ok().and_then(|i| variants.get(i)) {
                        m.$($field).+ = *variant;
                    }
                }
            }),
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Model;
    use crate::test_model::TestModel;

    /// What `fmi2GetInteger` / `fmi3GetInt32` and their kin write: the value of its own
    /// kind, and 0, NaN, false for another (never asked: the dispatch checks the kind).
    #[test]
    fn a_value_gives_what_it_carries_and_a_neutral_value_for_another_kind() {
        assert_eq!(Value::Integer(7).integer(), 7);
        assert_eq!(Value::Integer(-3).integer(), -3);
        assert_eq!(Value::Real(7.0).integer(), 0);
        assert_eq!(Value::Real(2.5).real(), 2.5);
        assert!(Value::Boolean(true).real().is_nan());
        assert!(Value::Boolean(true).boolean());
        assert!(!Value::Boolean(false).boolean() && !Value::Integer(1).boolean());
    }

    #[test]
    fn range_problems_name_each_parameter_whose_range_means_nothing() {
        let vars = TestModel::variables();
        let classes = |positive, non_negative, signed| RangeClasses {
            positive,
            non_negative,
            signed,
        };
        assert_eq!(
            range_problems(vars, classes(&[], &["p"], &["q"])),
            Vec::<String>::new()
        );
        assert_eq!(
            range_problems(vars, classes(&["p"], &[], &["q"])),
            ["p: declared [0, 10], not min > 0"]
        );
        assert_eq!(
            range_problems(vars, classes(&[], &["p"], &["p", "q"])),
            ["p: in more than one range class"]
        );
        assert_eq!(
            range_problems(vars, classes(&[], &["q", "x"], &[])),
            [
                "p: in no range class",
                "q: declared [-1, 1], not min = 0",
                "x: classed, but not a variable"
            ]
        );
        assert_eq!(
            range_problems(vars, classes(&[], &["p"], &[])),
            ["q: in no range class"]
        );
        // A parameter without a max, and one whose range is empty.
        let open = Variable {
            ty: Type::Real {
                unit: None,
                min: Some(0.0),
                max: None,
            },
            ..*row("p")
        };
        let empty = Variable {
            ty: Type::Real {
                unit: None,
                min: Some(1.0),
                max: Some(1.0),
            },
            ..*row("q")
        };
        assert_eq!(
            range_problems(&[open, empty], classes(&[], &[], &["p", "q"])),
            [
                "p: no declared min and max",
                "q: [1, 1] is not a range",
                "q: declared [1, 1], not min < 0 < max"
            ]
        );
        // Signed means either way of 0: a range that ends at 0 is not.
        let ending = |min, max| Variable {
            ty: Type::Real {
                unit: None,
                min: Some(min),
                max: Some(max),
            },
            ..*row("q")
        };
        assert_eq!(
            range_problems(&[ending(0.0, 1.0)], classes(&[], &[], &["q"])),
            ["q: declared [0, 1], not min < 0 < max"]
        );
        assert_eq!(
            range_problems(&[ending(-1.0, 0.0)], classes(&[], &[], &["q"])),
            ["q: declared [-1, 0], not min < 0 < max"]
        );
    }

    fn row(name: &str) -> &'static Variable<TestModel> {
        TestModel::variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap()
    }

    #[test]
    fn values_are_checked_against_type_and_declared_range() {
        let (p, u, mode, flag) = (row("p"), row("u"), row("mode"), row("flag"));
        // p in [0, 10]: both bounds in, just outside and non-finite out.
        for ok in [0.0, 10.0, 5.5] {
            p.check(Value::Real(ok)).unwrap();
        }
        for bad in [
            -1e-12,
            10.000001,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let e = p.check(Value::Real(bad)).unwrap_err();
            assert_eq!(e, format!("p = {bad} is out of range: allowed [0, 10]"));
        }
        // An input takes any value at set time (doStep refuses a non-finite one).
        for any in [f64::NAN, f64::INFINITY, -1e300] {
            u.check(Value::Real(any)).unwrap();
        }
        for code in 1..=3 {
            mode.check(Value::Integer(code)).unwrap();
        }
        for bad in [0, 4, -1] {
            assert!(
                mode.check(Value::Integer(bad))
                    .unwrap_err()
                    .starts_with(&format!("mode = {bad} is out"))
            );
        }
        flag.check(Value::Boolean(true)).unwrap();
        flag.check(Value::Boolean(false)).unwrap();
        for (v, wrong) in [
            (p, Value::Integer(1)),
            (mode, Value::Real(1.0)),
            (flag, Value::Integer(1)),
        ] {
            assert_eq!(
                v.check(wrong).unwrap_err(),
                format!("{} is not of the type of this call", v.name)
            );
        }
    }

    #[test]
    fn ranges_read_as_words() {
        let real = |min, max, unit| Variable::<TestModel> {
            ty: Type::Real { unit, min, max },
            ..*row("y")
        };
        assert_eq!(real(Some(1.0), Some(2.5), Some("m")).range(), "[1, 2.5] m");
        assert_eq!(real(Some(1.0), None, None).range(), ">= 1");
        assert_eq!(real(None, Some(-2.0), Some("s")).range(), "<= -2 s");
        assert_eq!(real(None, None, None).range(), "any finite value");
        assert_eq!(row("flag").range(), "true or false");
        assert_eq!(
            row("mode").range(),
            "1 = a: first; 2 = b: second; 3 = c: third"
        );
        assert_eq!(codes(&[("a", "x"), ("b", "y")], false), "1 = a, 2 = b");
    }

    #[test]
    fn a_table_breaking_a_rule_is_refused_by_name() {
        validate_table(TestModel::variables()).unwrap();
        let with = |edit: fn(&mut Vec<Variable<TestModel>>)| {
            let mut t: Vec<Variable<TestModel>> = TestModel::variables()
                .iter()
                .map(|v| Variable { ..*v })
                .collect();
            edit(&mut t);
            validate_table(&t).unwrap_err()
        };
        assert!(with(|t| t[1].vr = 0).contains("p and q share value reference 0"));
        assert!(with(|t| t[1].name = "p").contains("p is declared twice"));
        assert!(with(|t| t[0].vr = 65_535).contains("above 65,534"));
        assert!(with(|t| t[0].initial = Some(Initial::Approx)).contains("p: invalid causality"));
        assert!(with(|t| t[2].initial = Some(Initial::Exact)).contains("u: invalid causality"));
        assert!(with(|t| t[3].initial = None).contains("y: invalid causality"));
        assert!(
            with(|t| t[7].initial = Some(Initial::Exact)).contains("twice_p: invalid causality")
        );
        assert!(
            with(|t| t[0].variability = Variability::Continuous).contains("p: invalid causality")
        );
        assert!(with(|t| t[3].set = t[0].set).contains("y: a setter exactly"));
        assert!(with(|t| t[0].set = None).contains("p: a setter exactly"));
        // A local of any variability is fine, a calculated parameter may be approx.
        validate_table(&[Variable {
            variability: Variability::Discrete,
            initial: None,
            ..*row("k")
        }])
        .unwrap();
        validate_table(&[Variable {
            initial: Some(Initial::Approx),
            ..*row("twice_p")
        }])
        .unwrap();
    }
}
