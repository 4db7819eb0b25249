//! The registry's completeness tests: every kind in [`Manoeuvre::KINDS`] has a key table that
//! agrees with its serde struct (names, order, which keys are required, the stated defaults),
//! and a row in README.md's manoeuvre table and in this module's kind table. A step forgotten
//! when adding a kind fails here. The stages above check their own part with [`filled`]: the
//! schema entry (`campaign::schema`) and the figure family (`report::figures`).

use serde::de::value::Error as DeError;
use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use serde_json::Value;

use super::registry::{KeyDefault, START_KEYS};
use super::{KindSeed, Manoeuvre};

/// Records the field names of the struct serde deserializes, then stops.
struct FieldNames<'a>(&'a mut Vec<&'static str>);

impl<'de> de::Deserializer<'de> for FieldNames<'_> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, DeError> {
        Err(de::Error::custom("not a struct"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, DeError> {
        self.0.extend_from_slice(fields);
        Err(de::Error::custom("field names recorded"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

fn serde_fields(kind: &str) -> Vec<&'static str> {
    let mut fields = Vec::new();
    let _ = KindSeed(kind).deserialize(FieldNames(&mut fields));
    fields
}

/// A kind's struct with every field given a value of its type (1 for numbers, the first variant
/// for enums, empty lists) except `omit`, which is left out.
pub(crate) struct Filled<'a> {
    pub(crate) omit: &'a str,
}

impl<'de> de::Deserializer<'de> for Filled<'_> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, DeError> {
        Err(de::Error::custom("not a struct"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let omit = self.omit;
        // `control` is a map or `off`, not a number: the filler leaves it out (its default,
        // `off`, is what serde gives; the autopilot spec has its own tests)
        visitor.visit_map(FilledMap {
            fields: fields
                .iter()
                .filter(move |f| **f != omit && **f != "control")
                .copied()
                .collect(),
        })
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

struct FilledMap {
    fields: std::collections::VecDeque<&'static str>,
}

impl<'de> MapAccess<'de> for FilledMap {
    type Error = DeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, DeError> {
        match self.fields.front() {
            Some(f) => seed.deserialize((*f).into_deserializer()).map(Some),
            None => Ok(None),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        self.fields.pop_front();
        seed.deserialize(Filler)
    }
}

/// One value of whatever type is asked for.
struct Filler;

impl<'de> de::Deserializer<'de> for Filler {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_f64(1.0)
    }

    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_u64(1)
    }

    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_u64(1)
    }

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_bool(false)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_some(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_seq(de::value::SeqDeserializer::new(std::iter::empty::<f64>()))
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let first = variants.first().copied().unwrap_or_default();
        visitor.visit_enum(first.into_deserializer())
    }

    serde::forward_to_deserialize_any! {
        i8 i16 i32 i64 i128 u16 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct newtype_struct tuple tuple_struct map struct identifier ignored_any
    }
}

/// The kind's keys as serde writes them back, with `omit` left out when read.
pub(crate) fn filled(kind: &str, omit: &str) -> Result<serde_json::Map<String, Value>, String> {
    let m = Manoeuvre::deserialize_kind(kind, Filled { omit }).map_err(|e| e.to_string())?;
    let mut tagged = serde_json::to_value(&m).map_err(|e| e.to_string())?;
    let Some(body) = tagged.get_mut(kind).and_then(Value::as_object_mut) else {
        return Err(format!("serialized as {tagged}, not tagged `{kind}`"));
    };
    Ok(std::mem::take(body))
}

#[test]
fn every_kind_is_registered_once_under_its_serde_name() {
    assert_eq!(Manoeuvre::REGISTRY.len(), Manoeuvre::KINDS.len());
    for (i, kind) in Manoeuvre::KINDS.iter().enumerate() {
        let info = Manoeuvre::kind_info(kind).expect("registered");
        assert_eq!(info.kind, *kind);
        assert_eq!(Manoeuvre::REGISTRY[i].kind, *kind);
        assert_eq!(Manoeuvre::KINDS.iter().filter(|k| *k == kind).count(), 1);
        // The enum's serde tag is the kind name, so the serde form and the registry agree.
        let m = Manoeuvre::deserialize_kind(kind, Filled { omit: "" }).unwrap();
        assert_eq!(m.kind(), *kind);
        filled(kind, "").unwrap();
    }
    assert!(Manoeuvre::kind_info("depth_chnage").is_none());
}

#[test]
fn every_key_table_lists_the_serde_fields_in_order_and_ends_with_the_start_keys() {
    for info in Manoeuvre::REGISTRY {
        let names: Vec<&str> = info.keys.iter().map(|k| k.name).collect();
        assert_eq!(names, serde_fields(info.kind), "{}", info.kind);
        assert_eq!(info.keys[0].name, "speed_kn", "{}", info.kind);
        assert_eq!(info.keys[0].unit, "kn", "{}", info.kind);
        assert!(info.keys.ends_with(&START_KEYS), "{}", info.kind);
        for key in info.keys {
            // A key named with a unit suffix states that unit.
            let suffix = ["_kn", "_deg", "_s", "_m", "_rpm", "_knm"]
                .into_iter()
                .find(|s| key.name.ends_with(s));
            if let Some(s) = suffix {
                let unit = match s {
                    "_knm" => "kN m",
                    other => &other[1..],
                };
                assert_eq!(key.unit, unit, "{}: {}", info.kind, key.name);
            }
        }
    }
}

#[test]
fn every_key_table_default_is_what_serde_does_with_the_key_left_out() {
    for info in Manoeuvre::REGISTRY {
        for key in info.keys {
            let at = format!("{}: {}", info.kind, key.name);
            match key.default {
                KeyDefault::Required => {
                    let e = filled(info.kind, key.name).unwrap_err();
                    assert_eq!(e, format!("missing field `{}`", key.name), "{at}");
                }
                KeyDefault::Value(text) => {
                    let body = filled(info.kind, key.name).unwrap_or_else(|e| panic!("{at}: {e}"));
                    let want: f64 = text.parse().unwrap_or_else(|e| panic!("{at}: {e}"));
                    assert_eq!(
                        body.get(key.name).and_then(Value::as_f64),
                        Some(want),
                        "{at}"
                    );
                }
                KeyDefault::Unset(_) => {
                    let body = filled(info.kind, key.name).unwrap_or_else(|e| panic!("{at}: {e}"));
                    assert!(body.get(key.name).is_none_or(Value::is_null), "{at}");
                }
            }
        }
    }
}

/// The rows of the first Markdown table after `heading` in `text`: (first cell, whole row).
fn table_rows<'t>(text: &'t str, heading: &str) -> Vec<(&'t str, &'t str)> {
    let after = text.split_once(heading).map_or("", |(_, rest)| rest);
    after
        .lines()
        .map(|l| l.trim_start_matches("//!").trim())
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter_map(|row| {
            let first = row.split('|').nth(1)?.trim();
            Some((first.strip_prefix('`')?.strip_suffix('`')?, row))
        })
        .collect()
}

#[test]
fn readme_has_a_row_for_every_kind_naming_its_own_keys() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let rows = table_rows(&readme, "## Manoeuvres");
    let listed: Vec<&str> = rows.iter().map(|(k, _)| *k).collect();
    assert_eq!(listed, Manoeuvre::KINDS, "README.md's manoeuvre table");
    for (info, (_, row)) in Manoeuvre::REGISTRY.iter().zip(&rows) {
        for key in info.keys.iter().filter(|k| !START_KEYS.contains(k)) {
            assert!(
                row.contains(&format!("`{}", key.name)),
                "README.md: the `{}` row does not name `{}`",
                info.kind,
                key.name
            );
        }
    }
}

#[test]
fn the_module_doc_has_a_row_for_every_kind() {
    let rows = table_rows(include_str!("mod.rs"), "//! | kind | file |");
    let listed: Vec<&str> = rows.iter().map(|(k, _)| *k).collect();
    assert_eq!(listed, Manoeuvre::KINDS, "src/manoeuvre/mod.rs kind table");
}
