//! A serde deserializer over the command line's `--set key=value` pairs, so that
//! `Manoeuvre::from_pairs` builds exactly the serde struct a campaign file gives.
//!
//! The text of a value is parsed as the struct field asks for it: a number for `f64` fields, a
//! whole number for integer fields, the variant name for enums, and for lists of pairs (`steps`)
//! `t_s:deg,t_s:deg,...` (commas between items, colons inside one). Every error names the key.

use std::fmt;

use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, SeqAccess, Visitor};

/// What went wrong; converted to a [`ManoeuvreError`](super::ManoeuvreError) by the caller, who
/// knows the kind.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum PairsError {
    UnknownKey {
        key: String,
        valid: &'static [&'static str],
    },
    MissingKey(&'static str),
    Value {
        key: String,
        message: String,
    },
    Message(String),
}

impl fmt::Display for PairsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PairsError::UnknownKey { key, .. } => write!(f, "{key}: unknown key"),
            PairsError::MissingKey(key) => write!(f, "{key}: required key missing"),
            PairsError::Value { key, message } => write!(f, "{key}: {message}"),
            PairsError::Message(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for PairsError {}

impl de::Error for PairsError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        PairsError::Message(msg.to_string())
    }

    fn missing_field(field: &'static str) -> Self {
        PairsError::MissingKey(field)
    }
}

impl PairsError {
    /// Attaches `key` to a message raised while its value was deserialized.
    fn at(self, key: &str) -> Self {
        match self {
            PairsError::Message(message) => PairsError::Value {
                key: key.to_string(),
                message,
            },
            other => other,
        }
    }
}

/// The pairs as a map; `deserialize_struct` rejects keys that are not fields of the struct.
pub(crate) struct Pairs<'a>(pub &'a [(String, String)]);

impl<'de> de::Deserializer<'de> for Pairs<'_> {
    type Error = PairsError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        visitor.visit_map(PairsMap {
            iter: self.0.iter(),
            key: "",
            value: None,
        })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, PairsError> {
        if let Some((key, _)) = self.0.iter().find(|(k, _)| !fields.contains(&k.as_str())) {
            return Err(PairsError::UnknownKey {
                key: key.clone(),
                valid: fields,
            });
        }
        self.deserialize_any(visitor)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

struct PairsMap<'a> {
    iter: std::slice::Iter<'a, (String, String)>,
    key: &'a str,
    value: Option<&'a str>,
}

impl<'de> MapAccess<'de> for PairsMap<'_> {
    type Error = PairsError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, PairsError> {
        let Some((key, value)) = self.iter.next() else {
            return Ok(None);
        };
        self.key = key;
        self.value = Some(value);
        seed.deserialize(key.as_str().into_deserializer()).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, PairsError> {
        let text = self.value.take().unwrap_or_default();
        seed.deserialize(Text {
            key: self.key,
            text,
            depth: 0,
        })
        .map_err(|e| e.at(self.key))
    }
}

/// One value's text. `depth` 0 is the whole value, 1 an item of a comma list, 2 a part of a
/// colon pair.
struct Text<'a> {
    key: &'a str,
    text: &'a str,
    depth: u8,
}

impl Text<'_> {
    fn bad(&self, expected: &str) -> PairsError {
        PairsError::Value {
            key: self.key.to_string(),
            message: format!("expected {expected}, found `{}`", self.text),
        }
    }

    fn number(&self) -> Result<f64, PairsError> {
        self.text
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.bad("a finite number"))
    }

    fn separator(&self) -> Option<char> {
        match self.depth {
            0 => Some(','),
            1 => Some(':'),
            _ => None,
        }
    }
}

macro_rules! integers {
    ($($method:ident => $visit:ident: $t:ty,)*) => {
        $(
            fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
                match self.text.trim().parse::<$t>() {
                    Ok(v) => visitor.$visit(v),
                    Err(_) => Err(self.bad("a whole number")),
                }
            }
        )*
    };
}

impl<'de> de::Deserializer<'de> for Text<'_> {
    type Error = PairsError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        match self.text.trim().parse::<f64>() {
            Ok(v) => visitor.visit_f64(v),
            Err(_) => visitor.visit_str(self.text.trim()),
        }
    }

    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        visitor.visit_f64(self.number()?)
    }

    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        self.deserialize_f64(visitor)
    }

    integers! {
        deserialize_u8 => visit_u8: u8,
        deserialize_u16 => visit_u16: u16,
        deserialize_u32 => visit_u32: u32,
        deserialize_u64 => visit_u64: u64,
        deserialize_i8 => visit_i8: i8,
        deserialize_i16 => visit_i16: i16,
        deserialize_i32 => visit_i32: i32,
        deserialize_i64 => visit_i64: i64,
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        match self.text.trim() {
            "true" => visitor.visit_bool(true),
            "false" => visitor.visit_bool(false),
            _ => Err(self.bad("`true` or `false`")),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        visitor.visit_some(self)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, PairsError> {
        visitor.visit_enum(self.text.trim().into_deserializer())
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, PairsError> {
        let Some(sep) = self.separator() else {
            return Err(self.bad("a single value"));
        };
        let items: Vec<&str> = if self.text.trim().is_empty() {
            Vec::new()
        } else {
            self.text.split(sep).collect()
        };
        let total = items.len();
        let mut seq = Items {
            key: self.key,
            items: items.into_iter(),
            depth: self.depth + 1,
        };
        let value = visitor.visit_seq(&mut seq)?;
        // A fixed-size target (a [t_s, deg] pair) stops reading early: more is an error.
        let used = total - seq.items.len();
        if used < total {
            return Err(self.bad(&format!("{used} values separated by `{sep}`")));
        }
        Ok(value)
    }

    fn deserialize_tuple<V: Visitor<'de>>(
        self,
        _len: usize,
        visitor: V,
    ) -> Result<V::Value, PairsError> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, PairsError> {
        visitor.visit_newtype_struct(self)
    }

    serde::forward_to_deserialize_any! {
        i128 u128 char str string bytes byte_buf unit unit_struct
        tuple_struct map struct identifier ignored_any
    }
}

struct Items<'a> {
    key: &'a str,
    items: std::vec::IntoIter<&'a str>,
    depth: u8,
}

impl<'de> SeqAccess<'de> for Items<'_> {
    type Error = PairsError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, PairsError> {
        match self.items.next() {
            None => Ok(None),
            Some(text) => seed
                .deserialize(Text {
                    key: self.key,
                    text,
                    depth: self.depth,
                })
                .map(Some),
        }
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Probe {
        a: f64,
        #[serde(default)]
        n: Option<u32>,
        #[serde(default)]
        steps: Vec<[f64; 2]>,
        #[serde(default)]
        side: Option<Side>,
    }

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(rename_all = "snake_case")]
    enum Side {
        Port,
        Starboard,
    }

    fn parse(pairs: &[(&str, &str)]) -> Result<Probe, PairsError> {
        let owned: Vec<(String, String)> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        Probe::deserialize(Pairs(&owned))
    }

    #[test]
    fn values_are_parsed_as_their_fields_ask() {
        let p = parse(&[
            ("a", "-2.5"),
            ("n", "3"),
            ("steps", "0:10, 100:-5"),
            ("side", "starboard"),
        ])
        .unwrap();
        assert_eq!(
            p,
            Probe {
                a: -2.5,
                n: Some(3),
                steps: vec![[0.0, 10.0], [100.0, -5.0]],
                side: Some(Side::Starboard),
            }
        );
    }

    #[test]
    fn every_error_names_its_key() {
        let e = |pairs: &[(&str, &str)]| parse(pairs).unwrap_err().to_string();
        assert_eq!(
            e(&[("a", "fast")]),
            "a: expected a finite number, found `fast`"
        );
        assert_eq!(
            e(&[("a", "1"), ("n", "2.5")]),
            "n: expected a whole number, found `2.5`"
        );
        assert_eq!(e(&[("n", "2")]), "a: required key missing");
        assert_eq!(e(&[("a", "1"), ("b", "2")]), "b: unknown key");
        assert_eq!(
            e(&[("a", "1"), ("steps", "0:1:2")]),
            "steps: expected 2 values separated by `:`, found `0:1:2`"
        );
        assert!(e(&[("a", "1"), ("steps", "0:1,2")]).starts_with("steps: invalid length 1"));
        assert!(e(&[("a", "1"), ("side", "up")]).starts_with("side: unknown variant `up`"));
        assert_eq!(
            e(&[("a", "1"), ("steps", "0:x")]),
            "steps: expected a finite number, found `x`"
        );
    }
}
