//! The fixed-length number arrays of the TOML files (`position`, `rotation_rpy_deg`, per-joint `bounds`,
//! ...), read so that a wrong length is an error: the TOML reader fills a `[f64; N]` from the first N
//! elements and drops any more without a word.

use std::collections::BTreeMap;

use serde::de::Error;
use serde::{Deserialize, Deserializer};

/// `v` as `N` numbers, or the reader's "invalid length" error (with the line of the value).
fn array<const N: usize, E: Error>(v: Vec<f64>) -> Result<[f64; N], E> {
    let len = v.len();
    v.try_into().map_err(|_| {
        let expected = format!("{N} numbers");
        E::invalid_length(len, &expected.as_str())
    })
}

/// Exactly 3 numbers.
pub(crate) fn three<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    array(Vec::<f64>::deserialize(d)?)
}

/// Exactly 3 numbers, when given.
pub(crate) fn three_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 3]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?.map(array).transpose()
}

/// Exactly 4 numbers, when given.
pub(crate) fn four_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 4]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?.map(array).transpose()
}

/// A table of names to exactly 2 numbers each.
pub(crate) fn two_by_name<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<BTreeMap<String, [f64; 2]>, D::Error> {
    BTreeMap::<String, Vec<f64>>::deserialize(d)?
        .into_iter()
        .map(|(name, v)| {
            let pair = array(v).map_err(|e: D::Error| D::Error::custom(format!("{name}: {e}")))?;
            Ok((name, pair))
        })
        .collect()
}
