//! The crate's one error type, and the range checks every constructor uses.
//!
//! A bad parameter names itself, its value and the allowed range; a non-finite
//! measurement or input names the signal. Nothing in this crate returns a NaN
//! force or state with `Ok`.

use std::fmt;

/// Everything that can go wrong in the crane core.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A parameter is outside its allowed range.
    Parameter {
        /// Parameter name, as in the paper (`L`, `Lambda`, `k_x`, …).
        name: &'static str,
        /// The refused value.
        value: f64,
        /// The allowed range, e.g. `"> 0"`.
        allowed: &'static str,
    },
    /// An input or measurement is NaN or infinite.
    NonFinite {
        /// Signal name (`x`, `theta`, `F`, …).
        name: &'static str,
        /// The refused value.
        value: f64,
    },
    /// The computation left the finite numbers: the closed loop diverged.
    Diverged {
        /// What became non-finite (`plant state`, `F`).
        what: &'static str,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parameter {
                name,
                value,
                allowed,
            } => write!(
                f,
                "parameter {name} = {value} is out of range (allowed: {allowed})"
            ),
            Error::NonFinite { name, value } => {
                write!(f, "{name} = {value} is not a finite number")
            }
            Error::Diverged { what } => write!(f, "{what} became non-finite (diverged)"),
        }
    }
}

impl std::error::Error for Error {}

/// Refuses `value` unless it is finite and `> 0`.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name,
            value,
            allowed: "finite and > 0",
        })
    }
}

/// Refuses `value` unless it is finite and `>= 0`.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name,
            value,
            allowed: "finite and >= 0",
        })
    }
}

/// Refuses a non-finite parameter.
pub(crate) fn finite_parameter(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name,
            value,
            allowed: "finite",
        })
    }
}

/// Refuses a non-finite input signal.
pub(crate) fn finite_input(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NonFinite { name, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_error_names_value_and_range() {
        let e = positive("L", -1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter L = -1 is out of range (allowed: finite and > 0)"
        );
        assert!(positive("L", f64::NAN).is_err());
        assert!(positive("L", f64::INFINITY).is_err());
        assert!(positive("L", 0.0).is_err());
        assert_eq!(non_negative("eta", 0.0), Ok(0.0));
        assert!(non_negative("eta", -1e-300).is_err());
        assert!(finite_input("x", f64::NEG_INFINITY).is_err());
    }
}
