//! The result type of every metric family: an insertion-ordered map from a metric name (which
//! carries its unit) to a [`MetricValue`], serialised as one JSON object in that order.

use std::fmt;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeMap, Serializer};

/// One metric's value. "Not reached" is a value of its own, so a report can tell "the boat never
/// turned through 180 deg" from "0".
///
/// JSON form: `null`, a number, an array of numbers, a string or a boolean.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricValue {
    /// The event that defines the metric did not happen in the run (or the run was too short).
    NotReached,
    /// A number in the unit the metric name carries (always finite).
    Number(f64),
    /// A sequence of numbers in order of occurrence (peaks, overshoots per execute, per-step
    /// values); empty when none occurred.
    List(Vec<f64>),
    /// A label (`turn_direction`).
    Text(String),
    /// A yes/no finding (`pitch_oscillation_decays`).
    Flag(bool),
}

impl MetricValue {
    /// The number, if this is a reached scalar.
    pub fn number(&self) -> Option<f64> {
        match self {
            MetricValue::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// The list, if this is one.
    pub fn list(&self) -> Option<&[f64]> {
        match self {
            MetricValue::List(v) => Some(v),
            _ => None,
        }
    }

    /// `true` for [`MetricValue::NotReached`].
    pub fn is_not_reached(&self) -> bool {
        matches!(self, MetricValue::NotReached)
    }
}

impl From<f64> for MetricValue {
    /// A non-finite number cannot be written to JSON and means the metric is undefined: it
    /// becomes [`MetricValue::NotReached`].
    fn from(x: f64) -> Self {
        if x.is_finite() {
            MetricValue::Number(x)
        } else {
            MetricValue::NotReached
        }
    }
}

impl From<Option<f64>> for MetricValue {
    fn from(x: Option<f64>) -> Self {
        x.map_or(MetricValue::NotReached, MetricValue::from)
    }
}

impl From<Vec<f64>> for MetricValue {
    /// Non-finite entries are dropped (they cannot be written to JSON).
    fn from(mut v: Vec<f64>) -> Self {
        v.retain(|x| x.is_finite());
        MetricValue::List(v)
    }
}

impl From<bool> for MetricValue {
    fn from(b: bool) -> Self {
        MetricValue::Flag(b)
    }
}

impl From<&str> for MetricValue {
    fn from(s: &str) -> Self {
        MetricValue::Text(s.to_string())
    }
}

impl Serialize for MetricValue {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            MetricValue::NotReached => s.serialize_none(),
            MetricValue::Number(x) => s.serialize_f64(*x),
            MetricValue::List(v) => v.serialize(s),
            MetricValue::Text(t) => s.serialize_str(t),
            MetricValue::Flag(b) => s.serialize_bool(*b),
        }
    }
}

struct ValueVisitor;

impl<'de> Visitor<'de> for ValueVisitor {
    type Value = MetricValue;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("null, a number, a list of numbers, a string or a boolean")
    }
    fn visit_unit<E: de::Error>(self) -> Result<MetricValue, E> {
        Ok(MetricValue::NotReached)
    }
    fn visit_none<E: de::Error>(self) -> Result<MetricValue, E> {
        Ok(MetricValue::NotReached)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<MetricValue, D::Error> {
        d.deserialize_any(ValueVisitor)
    }
    fn visit_f64<E: de::Error>(self, x: f64) -> Result<MetricValue, E> {
        Ok(MetricValue::Number(x))
    }
    fn visit_i64<E: de::Error>(self, x: i64) -> Result<MetricValue, E> {
        Ok(MetricValue::Number(x as f64))
    }
    fn visit_u64<E: de::Error>(self, x: u64) -> Result<MetricValue, E> {
        Ok(MetricValue::Number(x as f64))
    }
    fn visit_bool<E: de::Error>(self, b: bool) -> Result<MetricValue, E> {
        Ok(MetricValue::Flag(b))
    }
    fn visit_str<E: de::Error>(self, t: &str) -> Result<MetricValue, E> {
        Ok(MetricValue::Text(t.to_string()))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<MetricValue, A::Error> {
        let mut v = Vec::new();
        while let Some(x) = seq.next_element::<f64>()? {
            v.push(x);
        }
        Ok(MetricValue::List(v))
    }
}

impl<'de> Deserialize<'de> for MetricValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ValueVisitor)
    }
}

/// Metric name -> value, in the order the family inserted them (each family documents its
/// order), so the JSON output is deterministic and reads in a sensible order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Metrics {
    entries: Vec<(String, MetricValue)>,
}

impl Metrics {
    /// No metrics.
    pub fn new() -> Self {
        Metrics::default()
    }

    /// Sets `name` to `value`; a name already present keeps its position and gets the new value.
    pub fn insert(&mut self, name: impl Into<String>, value: impl Into<MetricValue>) {
        let name = name.into();
        let value = value.into();
        match self.entries.iter_mut().find(|(n, _)| *n == name) {
            Some(slot) => slot.1 = value,
            None => self.entries.push((name, value)),
        }
    }

    /// Appends every metric of `other` (names already present are overwritten in place).
    pub fn extend(&mut self, other: Metrics) {
        for (n, v) in other.entries {
            self.insert(n, v);
        }
    }

    /// The value of `name`, if the metric exists.
    pub fn get(&self, name: &str) -> Option<&MetricValue> {
        self.entries.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// The number of `name`, if it exists and was reached.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.get(name).and_then(MetricValue::number)
    }

    /// The list of `name`, if it exists and is a list.
    pub fn list(&self, name: &str) -> Option<&[f64]> {
        self.get(name).and_then(MetricValue::list)
    }

    /// The metrics in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &MetricValue)> {
        self.entries.iter().map(|(n, v)| (n.as_str(), v))
    }

    /// The names in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|(n, _)| n.as_str())
    }

    /// How many metrics there are.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// `true` when there are none.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

impl Serialize for Metrics {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.entries.len()))?;
        for (n, v) in &self.entries {
            map.serialize_entry(n, v)?;
        }
        map.end()
    }
}

struct MetricsVisitor;

impl<'de> Visitor<'de> for MetricsVisitor {
    type Value = Metrics;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a map from metric name to value")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Metrics, A::Error> {
        let mut m = Metrics::new();
        while let Some((name, value)) = map.next_entry::<String, MetricValue>()? {
            if m.get(&name).is_some() {
                return Err(de::Error::custom(format_args!("duplicate metric `{name}`")));
            }
            m.entries.push((name, value));
        }
        Ok(m)
    }
}

impl<'de> Deserialize<'de> for Metrics {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(MetricsVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> Metrics {
        let mut m = Metrics::new();
        m.insert("tactical_diameter_m", 152.5);
        m.insert("advance_m", None);
        m.insert("overshoots_deg", vec![8.25, 12.5]);
        m.insert("turn_direction", "starboard");
        m.insert("pitch_oscillation_decays", true);
        m
    }

    #[test]
    fn json_keeps_insertion_order_and_writes_not_reached_as_null() {
        let json = serde_json::to_string(&example()).unwrap();
        assert_eq!(
            json,
            r#"{"tactical_diameter_m":152.5,"advance_m":null,"overshoots_deg":[8.25,12.5],"turn_direction":"starboard","pitch_oscillation_decays":true}"#
        );
    }

    #[test]
    fn json_round_trips() {
        let m = example();
        let back: Metrics = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back, m);
        let ints: Metrics = serde_json::from_str(r#"{"a_s": 3, "b_s": -2}"#).unwrap();
        assert_eq!(ints.number("a_s"), Some(3.0));
        assert_eq!(ints.number("b_s"), Some(-2.0));
    }

    #[test]
    fn duplicate_names_are_rejected_on_reading() {
        let err = serde_json::from_str::<Metrics>(r#"{"a_s": 1, "a_s": 2}"#).unwrap_err();
        assert!(err.to_string().contains("duplicate metric `a_s`"), "{err}");
    }

    #[test]
    fn insert_overwrites_in_place_and_non_finite_is_not_reached() {
        let mut m = example();
        m.insert("tactical_diameter_m", f64::NAN);
        m.insert("speed_kn", f64::INFINITY);
        m.insert("peaks_deg", vec![1.0, f64::NAN, 2.0]);
        assert_eq!(m.names().next(), Some("tactical_diameter_m"));
        assert!(m.get("tactical_diameter_m").unwrap().is_not_reached());
        assert!(m.get("speed_kn").unwrap().is_not_reached());
        assert_eq!(m.list("peaks_deg"), Some(&[1.0, 2.0][..]));
        assert_eq!(m.len(), 7);
    }
}
