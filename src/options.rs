//! The one vocabulary of every options struct: JSON in and out, and the closed lists of values.
//!
//! Each stage declares its options once (a serde struct with `#[serde(default,
//! deny_unknown_fields)]`, enums `snake_case`); everything that reads options from outside (the
//! pipeline's JSON, the CLI's flags, the ABI's `repr(C)` mirrors, the export settings) goes
//! through [`from_json`] / [`from_value`], so the spelling, the defaults for missing fields and
//! the refusal of unknown fields are the same everywhere. An enum a host picks by number lists
//! its values once in [`Vocabulary::ALL`]: the number is the position there, the name its serde
//! spelling.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;

/// A closed list of values a host may name or number.
pub trait Vocabulary: Copy + PartialEq + Serialize + DeserializeOwned + 'static {
    /// Every value, in the order of their numbers.
    const ALL: &'static [Self];
    /// What a value is, for messages ("field kind").
    const WHAT: &'static str;

    /// The value's number: its position in [`Vocabulary::ALL`].
    fn code(self) -> u32 {
        Self::ALL.iter().position(|&v| v == self).unwrap_or(0) as u32
    }

    /// The value of number `code`.
    fn from_code(code: u32) -> Option<Self> {
        Self::ALL.get(code as usize).copied()
    }

    /// The value's JSON spelling.
    fn name(self) -> String {
        match serde_json::to_value(self) {
            Ok(Value::String(s)) => s,
            other => format!("{other:?}"),
        }
    }

    /// "0 (geodesic), 1 (equalised)": the list for a message.
    fn listing() -> String {
        Self::ALL
            .iter()
            .map(|v| format!("{} ({})", v.code(), v.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Parses options of type `T` from a JSON document: fields missing take their defaults, unknown
/// fields are refused, and every place where `T` has a struct must hold a JSON object (serde
/// alone would also take an array there). `what` names the document in messages.
pub fn from_json<T: Serialize + DeserializeOwned + Default>(what: &str, text: &str) -> Result<T> {
    let value: Value = serde_json::from_str(text).map_err(|e| syntax_error(what, text, &e))?;
    from_value(what, value)
}

/// A JSON syntax error, with a hint where a host wrote a NaN or an infinity (which JSON lacks).
fn syntax_error(what: &str, text: &str, e: &serde_json::Error) -> Error {
    let line = text.lines().nth(e.line().saturating_sub(1)).unwrap_or("");
    let at = line
        .get(e.column().saturating_sub(1)..)
        .unwrap_or("")
        .trim_start_matches(['-', '+']);
    let not_finite = ["nan", "inf"]
        .iter()
        .any(|w| at.get(..3).is_some_and(|h| h.eq_ignore_ascii_case(w)));
    let hint = if not_finite {
        " (a NaN or an infinity: JSON has only finite numbers, give one)"
    } else {
        ""
    };
    Error::InvalidArgument(format!("{what}: {e}{hint}"))
}

/// [`from_json`] for a parsed document.
pub fn from_value<T: Serialize + DeserializeOwned + Default>(what: &str, value: Value) -> Result<T> {
    let shape = serde_json::to_value(T::default())
        .map_err(|e| Error::InvalidArgument(format!("{what}: cannot describe the defaults: {e}")))?;
    check_shape(&shape, &value, what)?;
    serde_json::from_value(value).map_err(|e| Error::InvalidArgument(format!("{what}: {e}")))
}

/// Refuses a non-object where the defaults have an object, naming its place.
fn check_shape(shape: &Value, value: &Value, place: &str) -> Result<()> {
    let Value::Object(fields) = shape else {
        return Ok(());
    };
    let Value::Object(given) = value else {
        return Err(Error::InvalidArgument(format!(
            "{place} must be a JSON object {{...}}, got {}",
            kind_of(value)
        )));
    };
    for (key, v) in given {
        if let Some(s) = fields.get(key) {
            check_shape(s, v, &format!("{place}.{key}"))?;
        }
    }
    Ok(())
}

fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Every field of `value` as a dotted path (`lattice.node_interval`), objects descended into:
/// what the options documentation must list.
pub fn field_paths(value: &Value) -> Vec<String> {
    let mut out = Vec::new();
    collect_paths(value, "", &mut out);
    out
}

fn collect_paths(value: &Value, prefix: &str, out: &mut Vec<String>) {
    if let Value::Object(fields) = value {
        for (key, v) in fields {
            let path = if prefix.is_empty() {
                key.clone()
            } else {
                format!("{prefix}.{key}")
            };
            if v.is_object() {
                collect_paths(v, &path, out);
            } else {
                out.push(path);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
    #[serde(default, deny_unknown_fields)]
    struct Inner {
        a: f64,
    }

    #[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
    #[serde(default, deny_unknown_fields)]
    struct Outer {
        inner: Inner,
        b: u32,
    }

    #[test]
    fn missing_fields_default_unknown_ones_and_non_objects_are_refused() {
        let o: Outer = from_json("options", r#"{"inner": {"a": 2}}"#).unwrap();
        assert_eq!(
            o,
            Outer {
                inner: Inner { a: 2.0 },
                b: 0
            }
        );
        let e = from_json::<Outer>("options", r#"{"c": 1}"#).unwrap_err().to_string();
        assert!(e.contains("unknown field `c`"), "{e}");
        for (text, place) in [
            ("[]", "options must"),
            ("3", "options must"),
            (r#"{"inner": [1]}"#, "options.inner must"),
        ] {
            let e = from_json::<Outer>("options", text).unwrap_err().to_string();
            assert!(e.contains(place) && e.contains("JSON object"), "{text}: {e}");
        }
        assert!(from_json::<Outer>("options", "{")
            .unwrap_err()
            .to_string()
            .starts_with("invalid argument: options:"));
    }

    #[test]
    fn a_nan_or_an_infinity_is_named_as_such() {
        for text in [
            r#"{"inner": {"a": NaN}}"#,
            "{\"inner\":\n {\"a\": -inf}}",
            r#"{"b": Infinity}"#,
        ] {
            let e = from_json::<Outer>("options", text).unwrap_err().to_string();
            assert!(e.contains("JSON has only finite numbers"), "{text}: {e}");
        }
        let e = from_json::<Outer>("options", r#"{"b": x}"#).unwrap_err().to_string();
        assert!(!e.contains("finite"), "{e}");
    }

    #[test]
    fn field_paths_descend_into_objects() {
        let v = serde_json::to_value(Outer::default()).unwrap();
        assert_eq!(field_paths(&v), vec!["b".to_string(), "inner.a".to_string()]);
    }
}
