//! Reading documents back from the JSON that [`crate::to_json`] writes (for example to pickle a result).
//!
//! JSON has no infinity: a rigid joint's stiffness `+inf` is written as `null`, and read back here as `+inf`.
//! Numbers round-trip exactly (serde_json's `float_roundtrip` parser with the shortest representation it
//! writes).

use serde::Deserialize;
use serde::de::{DeserializeOwned, Deserializer};
use serde::ser::{Error as _, SerializeSeq, Serializer};

use crate::error::{IoError, Result};

/// Reads a document of type `T` (`StiffnessDocument`, `OptimizeDocument`, ...) from `text`, the JSON that
/// [`crate::to_json`] or [`crate::to_json_line`] wrote. Errors name the document, the line and the column.
pub fn from_json<T: DeserializeOwned>(text: &str) -> Result<T> {
    serde_json::from_str(text).map_err(|e| IoError::ReadJson {
        document: short_type_name::<T>(),
        message: e.to_string(),
    })
}

fn short_type_name<T>() -> &'static str {
    let full = std::any::type_name::<T>();
    full.rsplit("::").next().unwrap_or(full)
}

/// A vector of numbers in which `null` stands for `+inf` (the stiffness of a rigid joint).
pub(crate) fn infinite_for_null<'de, D: Deserializer<'de>>(
    d: D,
) -> std::result::Result<Vec<f64>, D::Error> {
    let values: Vec<Option<f64>> = Vec::deserialize(d)?;
    Ok(values
        .into_iter()
        .map(|v| v.unwrap_or(f64::INFINITY))
        .collect())
}

/// Writes joint stiffnesses with `+inf` (a rigid joint) as `null`; NaN or `-inf` is an error rather than a
/// `null` that would read back as `+inf`.
pub(crate) fn null_for_infinite<S: Serializer>(
    k: &[f64],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(k.len()))?;
    for (i, &x) in k.iter().enumerate() {
        if x.is_finite() {
            seq.serialize_element(&x)?;
        } else if x == f64::INFINITY {
            seq.serialize_element(&Option::<f64>::None)?;
        } else {
            return Err(S::Error::custom(format!(
                "k[{i}] is {x}: a joint stiffness is a finite number or +inf (rigid)"
            )));
        }
    }
    seq.end()
}
