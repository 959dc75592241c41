//! Saving and restoring the dynamic state of the plant and the controllers as plain
//! numbers (an FMU's serialized state is built from them). Parameters are not part of
//! it: restore into an object built from the same parameters.

use crate::error::Error;

/// Dynamic state as a sequence of `f64` words.
pub trait Persist {
    /// Appends the state.
    fn save(&self, out: &mut Vec<f64>);

    /// Takes back what [`Persist::save`] wrote, from the front of `words`. Refuses a
    /// sequence that is too short or holds impossible values, and then changes nothing.
    fn restore(&mut self, words: &mut std::slice::Iter<'_, f64>) -> Result<(), Error>;
}

/// The next `N` words, or an error naming what was being read.
pub(crate) fn take<const N: usize>(
    words: &mut std::slice::Iter<'_, f64>,
    what: &'static str,
) -> Result<[f64; N], Error> {
    let mut out = [0.0; N];
    for slot in &mut out {
        *slot = *words.next().ok_or(Error::Parameter {
            name: what,
            value: N as f64,
            allowed: "as many words as saved",
        })?;
    }
    Ok(out)
}
