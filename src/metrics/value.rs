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
///
/// Besides the values, the start time of each duration metric whose start event happened
/// ([`Metrics::insert_duration`]): what bounds a duration a run that ended early did not
/// finish (crate::metrics::bound). The starts are not metric values: they are not written to
/// JSON and not compared by `==`.
#[derive(Debug, Clone, Default)]
pub struct Metrics {
    entries: Vec<(String, MetricValue)>,
    starts: Vec<(String, f64)>,
}

impl PartialEq for Metrics {
    /// The same values in the same order (the recorded starts are not values).
    fn eq(&self, other: &Self) -> bool {
        self.entries == other.entries
    }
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

    /// Sets duration `name` to `end - start` [s], a time from a start event to a later one
    /// (`time_to_90_s`: from the rudder order to 90 deg of heading change), and records
    /// `start` when the start event happened, even if the end did not: a run that ended early
    /// after `start` then bounds the duration by its end ([`Metrics::start_of`]).
    pub fn insert_duration(&mut self, name: &str, start: Option<f64>, end: Option<f64>) {
        self.insert(name, start.zip(end).map(|(a, b)| b - a));
        self.record_start(name, start);
    }

    /// Records when the start event of duration `name` happened [s] (`None`: it did not), for
    /// a duration computed otherwise than by [`Metrics::insert_duration`].
    pub fn record_start(&mut self, name: &str, start: Option<f64>) {
        self.starts.retain(|(n, _)| n != name);
        if let Some(t0) = start.filter(|t| t.is_finite()) {
            self.starts.push((name.to_string(), t0));
        }
    }

    /// When the start event of duration `name` happened [s], if it did
    /// ([`Metrics::insert_duration`]).
    pub fn start_of(&self, name: &str) -> Option<f64> {
        self.starts.iter().find(|(n, _)| n == name).map(|(_, t)| *t)
    }

    /// Appends every metric of `other` (names already present are overwritten in place), with
    /// the starts it recorded.
    pub fn extend(&mut self, other: Metrics) {
        for (n, v) in other.entries {
            self.insert(n, v);
        }
        for (n, t) in other.starts {
            self.starts.retain(|(m, _)| *m != n);
            self.starts.push((n, t));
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
    fn a_duration_records_its_start_also_when_its_end_did_not_happen() {
        let mut m = Metrics::new();
        m.insert_duration("time_to_90_s", Some(10.0), Some(52.5));
        m.insert_duration("time_to_180_s", Some(10.0), None);
        m.insert_duration("time_to_check_yaw_s", None, None);
        assert_eq!(m.number("time_to_90_s"), Some(42.5));
        assert!(m.get("time_to_180_s").unwrap().is_not_reached());
        assert_eq!(m.start_of("time_to_180_s"), Some(10.0));
        assert_eq!(m.start_of("time_to_check_yaw_s"), None);
        assert!(m.get("time_to_check_yaw_s").unwrap().is_not_reached());
        // carried by extend, not written to JSON nor compared
        let mut all = Metrics::new();
        all.extend(m.clone());
        assert_eq!(all.start_of("time_to_180_s"), Some(10.0));
        let json = serde_json::to_string(&all).unwrap();
        assert_eq!(
            json,
            r#"{"time_to_90_s":42.5,"time_to_180_s":null,"time_to_check_yaw_s":null}"#
        );
        let back: Metrics = serde_json::from_str(&json).unwrap();
        assert_eq!(back, all);
        assert_eq!(back.start_of("time_to_180_s"), None);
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
