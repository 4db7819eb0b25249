//! Case records of `results.json` as the report reads them: tolerant of missing fields (an
//! older or hand-edited file still renders; what is missing shows as "-"), and the helpers that
//! turn them into text for people.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde_json::{Map, Value};

use crate::campaign::limit::Bound;
use crate::campaign::results::case_status;
use crate::output::read_trace_csv;
use crate::physics::sample::Sample;

/// How a case ended (`outcome` of a case record).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct OutcomeRecord {
    /// `completed`, `surfaced`, `depth_limit`, `diverged` or `error`.
    pub kind: String,
    /// When the run ended early [s].
    pub t: Option<f64>,
    /// Why the integration failed (`diverged`).
    pub reason: Option<String>,
    /// Why the case could not run (`error`).
    pub message: Option<String>,
}

impl OutcomeRecord {
    /// One line for people, e.g. `surfaced at t = 272.9 s`.
    pub fn describe(&self) -> String {
        let at = |t: Option<f64>| t.map_or(String::new(), |t| format!(" at t = {} s", num(t)));
        match self.kind.as_str() {
            "diverged" => format!(
                "diverged{}: {}",
                at(self.t),
                self.reason.as_deref().unwrap_or("")
            ),
            "error" => format!("error: {}", self.message.as_deref().unwrap_or("")),
            "" => "unknown".to_string(),
            k => format!("{}{}", k.replace('_', " "), at(self.t)),
        }
    }
}

/// One requirement judged on one case (a `verdicts` entry).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct VerdictRecord {
    pub id: String,
    pub metric: String,
    pub unit: String,
    pub value: Option<f64>,
    pub limit: Option<Bound>,
    pub limit_text: String,
    pub margin: Option<f64>,
    /// `pass`, `fail`, `not_reached` or `invalid_limit`.
    pub status: String,
    /// `required` or `advisory`.
    pub severity: String,
    pub source: Option<String>,
    pub note: Option<String>,
}

impl VerdictRecord {
    /// Whether the requirement is advisory (its failure does not fail the campaign).
    pub fn advisory(&self) -> bool {
        self.severity == "advisory"
    }

    /// The CSS class of its verdict cell: `pass`, `fail`, `not-reached` or `advisory`.
    pub fn class(&self) -> &'static str {
        match self.status.as_str() {
            "pass" => "pass",
            _ if self.advisory() => "advisory",
            "not_reached" => "not-reached",
            _ => "fail",
        }
    }

    /// The limit values (one, or two for `between`), in the metric's unit.
    pub fn limit_values(&self) -> Vec<f64> {
        match self.limit {
            Some(
                Bound::AtMost { value }
                | Bound::Below { value }
                | Bound::AtLeast { value }
                | Bound::Above { value },
            ) => vec![value],
            Some(Bound::Between { low, high }) => vec![low, high],
            None => Vec::new(),
        }
    }

    /// `value` with its unit, or `-`.
    pub fn with_unit(&self, x: Option<f64>) -> String {
        match x {
            Some(x) if self.unit.is_empty() || self.unit == "-" => num(x),
            Some(x) => format!("{} {}", num(x), self.unit),
            None => "-".to_string(),
        }
    }
}

/// One case of `results.json`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct CaseRecord {
    pub index: usize,
    pub id: String,
    pub manoeuvre: String,
    pub kind: String,
    pub params: Map<String, Value>,
    pub outcome: OutcomeRecord,
    pub metrics: Map<String, Value>,
    pub verdicts: Vec<VerdictRecord>,
    pub counters: Map<String, Value>,
    pub trim: Option<Map<String, Value>>,
    /// pass / fail / error, as the campaign summary counts it.
    #[serde(skip)]
    pub status: &'static str,
}

impl CaseRecord {
    /// Reads a case record; `None` (with the reason) when it is not one.
    pub fn from_value(v: &Value) -> Result<CaseRecord, String> {
        let mut c: CaseRecord = serde_json::from_value(v.clone()).map_err(|e| e.to_string())?;
        c.status = case_status(v);
        Ok(c)
    }

    /// A numeric parameter.
    pub fn param(&self, key: &str) -> Option<f64> {
        self.params.get(key).and_then(Value::as_f64)
    }

    /// A numeric metric (`None`: not reached, absent or not a number).
    pub fn metric(&self, key: &str) -> Option<f64> {
        self.metrics.get(key).and_then(Value::as_f64)
    }

    /// A list metric as numbers (non-numbers dropped).
    pub fn metric_list(&self, key: &str) -> Vec<f64> {
        self.metrics
            .get(key)
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .unwrap_or_default()
    }

    /// The path of its trace in the output folder `dir`.
    pub fn trace_path(&self, dir: &Path) -> PathBuf {
        dir.join("cases").join(&self.id).join("trace.csv")
    }

    /// Its trace, or a note saying why there is none.
    pub fn trace(&self, dir: &Path) -> Result<Vec<Sample>, String> {
        let path = self.trace_path(dir);
        match read_trace_csv(&path) {
            Ok(s) if s.is_empty() => Err(format!("{}: no trace samples", self.id)),
            Ok(s) => Ok(s),
            Err(e) if !path.exists() => Err(format!(
                "{}: no trace ({}): {}",
                self.id,
                self.outcome.describe(),
                e
            )),
            Err(e) => Err(format!("{}: trace unreadable: {e}", self.id)),
        }
    }

    /// The CSS class of its status.
    pub fn class(&self) -> &'static str {
        match self.status {
            "pass" => "pass",
            "error" => "error",
            _ => "fail",
        }
    }
}

/// A number for people: 4 significant digits, trailing zeros dropped, exponent form outside
/// 1e-3 .. 1e7; `-` when not finite.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return "-".to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let a = x.abs();
    if !(1e-3..1e7).contains(&a) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

/// A parameter value for people: numbers through [`num`], lists and strings as written.
pub fn param_text(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or(n.to_string(), num),
        Value::String(s) => s.clone(),
        Value::Null => "-".to_string(),
        other => other.to_string(),
    }
}

/// `speed_kn = 4` as `speed 4 kn`: the unit suffix of a key moves behind the value.
pub fn param_label(key: &str, v: &Value) -> String {
    let (name, unit) = split_unit(key);
    let value = param_text(v);
    match unit {
        Some(u) => format!("{} {value} {u}", name.replace('_', " ")),
        None => format!("{} {value}", name.replace('_', " ")),
    }
}

/// A key's name and unit: `speed_kn` -> (`speed`, `kn`), `tactical_diameter_m` ->
/// (`tactical_diameter`, `m`); keys without a known unit suffix have none.
pub fn split_unit(key: &str) -> (&str, Option<&'static str>) {
    const UNITS: [(&str, &str); 11] = [
        ("_kn", "kn"),
        ("_deg", "deg"),
        ("_degps", "deg/s"),
        ("_mps", "m/s"),
        ("_m", "m"),
        ("_s", "s"),
        ("_rpm", "rpm"),
        ("_knm", "kN m"),
        ("_kNm", "kN m"),
        ("_pct", "%"),
        ("_L", "L"),
    ];
    for (suffix, unit) in UNITS {
        if let Some(name) = key.strip_suffix(suffix) {
            return (name, Some(unit));
        }
    }
    (key, None)
}

/// An axis label from a metric or parameter key: `tactical_diameter_m` -> `tactical diameter [m]`.
pub fn axis_label(key: &str) -> String {
    match split_unit(key) {
        (name, Some(u)) => format!("{} [{u}]", name.replace('_', " ")),
        (name, None) => name.replace('_', " "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_for_people() {
        assert_eq!(num(109.048_703), "109");
        assert_eq!(num(95.846_52), "95.85");
        assert_eq!(num(0.985_253), "0.9853");
        assert_eq!(num(-0.000_01), "-1.000e-5");
        assert_eq!(num(310.0), "310");
        assert_eq!(num(-0.000_4), "-4.000e-4");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(f64::NAN), "-");
        assert_eq!(num(-0.0), "0");
    }

    #[test]
    fn keys_become_labels() {
        assert_eq!(axis_label("tactical_diameter_m"), "tactical diameter [m]");
        assert_eq!(axis_label("max_yaw_rate_degps"), "max yaw rate [deg/s]");
        assert_eq!(axis_label("pitch_log_decrement"), "pitch log decrement");
        assert_eq!(param_label("speed_kn", &serde_json::json!(4)), "speed 4 kn");
        assert_eq!(
            param_label("plane", &serde_json::json!("vertical")),
            "plane vertical"
        );
    }

    #[test]
    fn a_sparse_case_record_still_reads() {
        let v = serde_json::json!({"id": "c1", "outcome": {"kind": "error", "message": "boom"},
            "verdicts": [{"id": "R1", "status": "not_reached", "severity": "required"}]});
        let c = CaseRecord::from_value(&v).unwrap();
        assert_eq!(c.status, "error");
        assert_eq!(c.outcome.describe(), "error: boom");
        assert_eq!(c.verdicts[0].class(), "not-reached");
        assert_eq!(c.verdicts[0].with_unit(None), "-");
        assert!(CaseRecord::from_value(&serde_json::json!([1, 2])).is_err());
    }
}
