//! The `repr(C)` mirrors of the stages' options, converted through the stages' own JSON
//! vocabulary.
//!
//! cbindgen reads a mirror's struct as written (it cannot see macro output), so that struct is
//! the one list of its fields on this side. The conversions are generic: a mirror serialises
//! with the field names of its stage's options, its enum fields as the values' numbers in their
//! [`Vocabulary`] (`#[serde(with = "...")]` helpers below), and [`Mirror::checked`] and
//! [`Mirror::of`] go through serde, so a new option is one field in the stage's struct and one
//! in its mirror (tests/options.rs fails when the two lists differ).

use super::error::{Failure, FfiResult};
use super::status::appg_status;
use crate::options::{self, Vocabulary};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;

/// A `repr(C)` struct standing for the options struct `Options` of a stage.
pub(crate) trait Mirror: Serialize + DeserializeOwned {
    type Options: Serialize + DeserializeOwned + Default;
    /// The C name, for messages.
    const NAME: &'static str;

    /// The stage's options these fields give; an out-of-range number is INVALID_ARGUMENT naming
    /// it. (The stage validates the values themselves.)
    fn checked(&self) -> FfiResult<Self::Options> {
        let value = serde_json::to_value(self).map_err(|e| invalid(Self::NAME, e))?;
        let shape = serde_json::to_value(Self::Options::default()).map_err(|e| invalid(Self::NAME, e))?;
        non_finite(&shape, &value, "")?;
        Ok(options::from_value(Self::NAME, value)?)
    }

    /// The mirror of `options` (for `_default()`).
    fn of(options: &Self::Options) -> FfiResult<Self> {
        let value = serde_json::to_value(options).map_err(|e| invalid(Self::NAME, e))?;
        serde_json::from_value(value).map_err(|e| invalid(Self::NAME, e))
    }

    /// The stage's default options as the mirror; all zeros (which the stages refuse) if that
    /// ever failed.
    fn defaults() -> Self
    where
        Self: Default,
    {
        Self::of(&Self::Options::default()).unwrap_or_default()
    }
}

/// What a NaN in a [`zero_is_none`] field serialises to.
const NAN_MARK: &str = "NaN";

/// JSON has no NaN or infinity: serde turns them into `null` (and [`zero_is_none`] into
/// [`NAN_MARK`]). Where the options have a number, that value is named here, before serde would
/// refuse it without saying where (or take the `null` for none).
fn non_finite(shape: &Value, value: &Value, place: &str) -> FfiResult {
    let marked = matches!(value, Value::String(s) if s == NAN_MARK) && !shape.is_string();
    match (shape, value) {
        (Value::Number(_), Value::Null) => Err(Failure::new(
            appg_status::InvalidArgument,
            format!("{place} must be a finite number, got NaN or an infinity"),
        )),
        _ if marked => Err(Failure::new(
            appg_status::InvalidArgument,
            format!("{place} must be a number (or 0 for none), got NaN"),
        )),
        (Value::Object(fields), Value::Object(given)) => {
            for (key, v) in given {
                if let Some(s) = fields.get(key) {
                    let place = if place.is_empty() {
                        key.clone()
                    } else {
                        format!("{place}.{key}")
                    };
                    non_finite(s, v, &place)?;
                }
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

fn invalid(what: &str, e: impl std::fmt::Display) -> Failure {
    Failure::new(appg_status::InvalidArgument, format!("{what}: {e}"))
}

/// `#[serde(with = "code::<T>")]`-style helpers for a `u32` field holding a value of the
/// vocabulary `T` by number: serialised as the value's name, read back from it.
pub(crate) mod code {
    use super::*;

    pub fn serialize<T: Vocabulary, S: Serializer>(code: &u32, s: S) -> Result<S::Ok, S::Error> {
        match T::from_code(*code) {
            Some(v) => v.serialize(s),
            None => Err(serde::ser::Error::custom(format!(
                "{code} is not a known {}: give one of {}",
                T::WHAT,
                T::listing()
            ))),
        }
    }

    pub fn deserialize<'de, T: Vocabulary, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
        Ok(T::deserialize(d)?.code())
    }
}

/// A `u32` flag field (0 or 1) standing for a `bool`.
pub(crate) mod flag {
    use super::*;

    pub fn serialize<S: Serializer>(flag: &u32, s: S) -> Result<S::Ok, S::Error> {
        match flag {
            0 => s.serialize_bool(false),
            1 => s.serialize_bool(true),
            x => Err(serde::ser::Error::custom(format!("{x} is neither 0 nor 1"))),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
        Ok(u32::from(bool::deserialize(d)?))
    }
}

/// A `double` field where 0 (or less) stands for "none" (`Option::None`), e.g. "half the layer
/// interval" or "the printing speed". NaN is passed on for the stage to refuse.
pub(crate) mod zero_is_none {
    use super::*;

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        match *x {
            // NaN would read as `null`, i.e. none: mark it, for `non_finite` to name the field.
            x if x.is_nan() => s.serialize_str(NAN_MARK),
            x if x <= 0.0 => s.serialize_none(),
            x => s.serialize_some(&x),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(0.0))
    }
}

/// A stage's enum of one-number variants (`{"interval": 22}`, `{"count": 30}`) as C holds it: the
/// variant's number `kind` and its `value`.
pub(crate) trait Tagged {
    /// Each variant's number (its `APPG_*` constant) and JSON name.
    const KINDS: &'static [(u32, &'static str)];
    const WHAT: &'static str;
    fn parts(&self) -> (u32, f64);
    fn from_parts(kind: u32, value: f64) -> Self;
}

/// `#[serde(with = "tagged")]`-style helpers for a [`Tagged`] struct field.
pub(crate) mod tagged {
    use super::*;

    pub fn serialize<T: Tagged, S: Serializer>(t: &T, s: S) -> Result<S::Ok, S::Error> {
        let (kind, value) = t.parts();
        let Some((_, name)) = T::KINDS.iter().find(|(k, _)| *k == kind) else {
            let listing: Vec<String> = T::KINDS.iter().map(|(k, name)| format!("{k} ({name})")).collect();
            return Err(serde::ser::Error::custom(format!(
                "{kind} is not a known {} kind: give one of {}",
                T::WHAT,
                listing.join(", ")
            )));
        };
        if !value.is_finite() {
            return Err(serde::ser::Error::custom(format!(
                "{} value {value} is not a finite number",
                T::WHAT
            )));
        }
        // Whole values go as integers, so that an integer variant (a count) takes them.
        let number = if value.fract() == 0.0 && value.abs() < 2f64.powi(53) {
            Value::from(value as i64)
        } else {
            Value::from(value)
        };
        let mut map = serde_json::Map::new();
        map.insert(name.to_string(), number);
        Value::Object(map).serialize(s)
    }

    pub fn deserialize<'de, T: Tagged, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        let value = Value::deserialize(d)?;
        let entry = value.as_object().filter(|m| m.len() == 1).and_then(|m| m.iter().next());
        let (name, number) = entry.ok_or_else(|| serde::de::Error::custom(format!("{value} is not a {}", T::WHAT)))?;
        let (kind, _) = T::KINDS
            .iter()
            .find(|(_, k)| k == name)
            .ok_or_else(|| serde::de::Error::custom(format!("{name} is not a {} kind", T::WHAT)))?;
        let number = number
            .as_f64()
            .ok_or_else(|| serde::de::Error::custom(format!("{} {name} is not a number", T::WHAT)))?;
        Ok(T::from_parts(*kind, number))
    }
}

/// Asserts at compile time that the `APPG_*` constants of a vocabulary are its values' numbers,
/// every value has one, and nothing else.
macro_rules! codes {
    ($ty:ty { $($constant:ident => $variant:path),+ $(,)? }) => {
        const _: () = {
            let mut n = 0;
            $(
                assert!(matches!(<$ty as $crate::options::Vocabulary>::ALL[$constant as usize], $variant));
                n += 1;
            )+
            assert!(n == <$ty as $crate::options::Vocabulary>::ALL.len());
        };
    };
}
pub(crate) use codes;

#[cfg(test)]
mod tests {
    use super::super::heat::{appg_field_options, appg_heat_options, APPG_SPACING_COUNT};
    use super::super::lattice::appg_lattice_options;
    use super::super::layers::appg_slice_options;
    use super::super::path::appg_path_options;
    use super::super::prototype::appg_prototype_options;
    use super::*;
    use crate::heat_method::{FieldOptions, LayerSpacing};
    use std::fmt::Debug;

    fn keys(v: &Value) -> Vec<String> {
        options::field_paths(v)
            .into_iter()
            .map(|p| p.split('.').next().unwrap_or_default().to_string())
            .collect()
    }

    /// The mirror has exactly the stage's fields and gives back its defaults.
    fn agrees<M: Mirror + Default>()
    where
        M::Options: PartialEq + Debug,
    {
        let mirror = serde_json::to_value(M::defaults()).unwrap();
        let core = serde_json::to_value(M::Options::default()).unwrap();
        assert_eq!(
            keys(&mirror),
            keys(&core),
            "{} lists other fields than its options",
            M::NAME
        );
        assert_eq!(M::defaults().checked().unwrap(), M::Options::default(), "{}", M::NAME);
    }

    #[test]
    fn every_mirror_has_its_stages_fields_and_defaults() {
        agrees::<appg_heat_options>();
        agrees::<appg_field_options>();
        agrees::<appg_slice_options>();
        agrees::<appg_lattice_options>();
        agrees::<appg_path_options>();
        agrees::<appg_prototype_options>();
    }

    #[test]
    fn numbers_out_of_their_list_are_named() {
        let lattice = appg_lattice_options {
            offset_mode: 7,
            ..appg_lattice_options::defaults()
        };
        let e = lattice.checked().unwrap_err().message;
        assert!(e.contains("7 is not a known offset mode"), "{e}");
        assert!(
            e.contains("0 (centre_vector), 1 (surface_normal), 2 (curve_normal)"),
            "{e}"
        );
        let heat = appg_heat_options {
            intrinsic_delaunay: 2,
            ..appg_heat_options::defaults()
        };
        assert!(heat.checked().unwrap_err().message.contains("2 is neither 0 nor 1"));
        let mut field = appg_field_options::defaults();
        field.spacing.kind = 9;
        assert!(field
            .checked()
            .unwrap_err()
            .message
            .contains("9 is not a known layer spacing kind"));
    }

    #[test]
    fn a_count_crosses_as_a_count() {
        let counted = FieldOptions {
            spacing: LayerSpacing::Count(30),
            ..FieldOptions::default()
        };
        let mirror = appg_field_options::of(&counted).unwrap();
        assert_eq!((mirror.spacing.kind, mirror.spacing.value), (APPG_SPACING_COUNT, 30.0));
        assert_eq!(mirror.checked().unwrap(), counted);
        let mut half = mirror;
        half.spacing.value = 30.5;
        assert!(half.checked().is_err(), "a count is a whole number");
    }
}
