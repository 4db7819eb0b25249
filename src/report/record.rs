//! Case records of `results.json` ([`CaseRecord`], the campaign's own type) as the report shows
//! them: the views of a verdict and of a case ([`VerdictView`], [`CaseView`]), and the helpers
//! that turn numbers and keys into text for people.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::campaign::limit::{Bound, Unit};
pub use crate::campaign::record::CaseRecord;
use crate::campaign::record::CaseStatus;
use crate::campaign::requirement::{Severity, Status, Verdict};
use crate::metrics::EarlyValue;
use crate::output::read_trace_csv;
use crate::physics::sample::Sample;

/// How the report shows a verdict ([`Verdict`] of a case record).
pub trait VerdictView {
    /// Whether the requirement is advisory (its failure does not fail the campaign).
    fn advisory(&self) -> bool;
    /// The CSS class of its verdict cell: `pass`, `fail`, `not-reached` or `advisory`.
    fn class(&self) -> &'static str;
    /// The limit values (one, or two for `between`), in the metric's unit.
    fn limit_values(&self) -> Vec<f64>;
    /// `x` with the metric's unit, or `-`.
    fn with_unit(&self, x: Option<f64>) -> String;
    /// `pass`, `fail`, `not reached` or `invalid limit`.
    fn status_text(&self) -> String;
    /// `required` or `advisory`.
    fn severity_text(&self) -> String;
    /// The value as the tables show it: `≥ 140 m` for a bound of a run that ended early,
    /// `not reached` for a value it withdrew, else [`VerdictView::with_unit`].
    fn value_text(&self) -> String;
    /// The margin likewise: `≤ 160 m` when the value is a bound.
    fn margin_text(&self) -> String;
    /// `lower` or `upper` for a bound (the CSS class `bound-...` of its cell), `not_reached`
    /// for a value a run that ended early withdrew, empty for an exact value.
    fn bound_class(&self) -> &'static str;
}

impl VerdictView for Verdict {
    fn advisory(&self) -> bool {
        self.severity == Severity::Advisory
    }

    fn class(&self) -> &'static str {
        match self.status {
            Status::Pass => "pass",
            _ if self.advisory() => "advisory",
            Status::NotReached => "not-reached",
            _ => "fail",
        }
    }

    fn limit_values(&self) -> Vec<f64> {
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

    fn with_unit(&self, x: Option<f64>) -> String {
        match x {
            Some(x) if self.unit == Unit::Dimensionless => num(x),
            Some(x) => format!("{} {}", num(x), self.unit),
            None => "-".to_string(),
        }
    }

    fn status_text(&self) -> String {
        json_text(&self.status).replace('_', " ")
    }

    fn severity_text(&self) -> String {
        json_text(&self.severity)
    }

    fn value_text(&self) -> String {
        match (self.bound, self.value) {
            (Some(b), Some(x)) => format!("{} {}", b.symbol(), self.with_unit(Some(x))),
            (_, None) if self.ended.is_some() => "not reached".to_string(),
            (_, x) => self.with_unit(x),
        }
    }

    fn margin_text(&self) -> String {
        match (self.margin_bound(), self.margin) {
            (Some(b), Some(m)) => format!("{} {}", b.symbol(), self.with_unit(Some(m))),
            (_, m) => self.with_unit(m),
        }
    }

    fn bound_class(&self) -> &'static str {
        match (self.bound, &self.ended) {
            (Some(b), _) => b.as_str(),
            (None, Some(_)) => EarlyValue::NotReached.as_str(),
            (None, None) => "",
        }
    }
}

/// The JSON name of a unit-variant enum value (`not_reached`).
fn json_text(v: &impl serde::Serialize) -> String {
    match serde_json::to_value(v) {
        Ok(Value::String(s)) => s,
        _ => String::new(),
    }
}

/// What the report reads of a case besides its record: the trace, the CSS class.
pub trait CaseView {
    /// The path of its trace in the output folder `dir`.
    fn trace_path(&self, dir: &Path) -> PathBuf;
    /// Its trace, or a note saying why there is none.
    fn trace(&self, dir: &Path) -> Result<Vec<Sample>, String>;
    /// The names of its trace's extra channels (none when it has no readable trace).
    fn trace_channels(&self, dir: &Path) -> Vec<String>;
    /// The CSS class of its status.
    fn class(&self) -> &'static str;
}

impl CaseView for CaseRecord {
    fn trace_path(&self, dir: &Path) -> PathBuf {
        dir.join("cases").join(&self.id).join("trace.csv")
    }

    fn trace(&self, dir: &Path) -> Result<Vec<Sample>, String> {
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

    fn trace_channels(&self, dir: &Path) -> Vec<String> {
        crate::output::read_trace_channels(self.trace_path(dir)).unwrap_or_default()
    }

    fn class(&self) -> &'static str {
        match self.status() {
            CaseStatus::Pass => "pass",
            CaseStatus::Error => "error",
            CaseStatus::Fail => "fail",
        }
    }
}

/// A number for people: 4 significant digits, trailing zeros dropped, exponent form outside
/// 1e-3 .. 1e7; `-` when not finite.
pub fn num(x: f64) -> String {
    crate::campaign::record::people(x)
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

/// An HTML id for a manoeuvre name.
pub fn anchor(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    format!("m-{s}")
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
    fn a_bound_reads_with_its_symbol_and_a_withdrawn_value_as_not_reached() {
        use crate::campaign::record::CaseOutcome;
        use crate::campaign::requirement::judge_early_end;
        let v = serde_json::json!({"index": 0, "id": "c1", "manoeuvre": "m",
            "outcome": {"kind": "surfaced", "t": 485.7},
            "verdicts": [
                {"id": "R1", "metric": "max_depth_m", "unit": "m", "value": 140.0,
                    "limit": {"op": "<=", "value": 300.0}, "limit_text": "<= 300 m",
                    "margin": 160.0, "status": "pass", "severity": "required"},
                {"id": "R2", "metric": "final_depth_m", "unit": "m", "value": 12.0,
                    "limit": {"op": "<=", "value": 300.0}, "limit_text": "<= 300 m",
                    "margin": 288.0, "status": "pass", "severity": "required"},
                {"id": "R3", "metric": "advance_m", "unit": "m", "value": 12.0,
                    "limit": {"op": "<=", "value": 300.0}, "limit_text": "<= 300 m",
                    "margin": 288.0, "status": "pass", "severity": "required"}]});
        let mut c: CaseRecord = serde_json::from_value(v).unwrap();
        judge_early_end(&mut c.verdicts, &CaseOutcome::Surfaced { t: 485.7 }, false);
        let [deep, last, event] = &c.verdicts[..] else {
            panic!()
        };
        assert_eq!(
            (deep.value_text(), deep.margin_text(), deep.bound_class()),
            ("≥ 140 m".to_string(), "≤ 160 m".to_string(), "lower")
        );
        assert_eq!(deep.class(), "not-reached");
        assert_eq!(
            (last.value_text(), last.margin_text(), last.bound_class()),
            ("not reached".to_string(), "-".to_string(), "not_reached")
        );
        assert_eq!(
            (event.value_text(), event.bound_class()),
            ("12 m".to_string(), "")
        );
    }

    #[test]
    fn a_sparse_case_record_still_reads() {
        let v = serde_json::json!({"index": 0, "id": "c1", "manoeuvre": "m",
            "outcome": {"kind": "error", "message": "boom"},
            "verdicts": [{"id": "R1", "metric": "advance_m", "unit": "m", "limit_text": "<= 1 m",
                "status": "not_reached", "severity": "required"}]});
        let c: CaseRecord = serde_json::from_value(v).unwrap();
        assert_eq!(c.status(), CaseStatus::Error);
        assert_eq!(c.class(), "error");
        assert_eq!(c.outcome.describe(), "error: boom");
        assert_eq!(c.verdicts[0].class(), "not-reached");
        assert_eq!(c.verdicts[0].status_text(), "not reached");
        assert_eq!(c.verdicts[0].severity_text(), "required");
        assert_eq!(c.verdicts[0].with_unit(None), "-");
        assert_eq!(c.verdicts[0].with_unit(Some(2.5)), "2.5 m");
        assert!(serde_json::from_value::<CaseRecord>(serde_json::json!([1, 2])).is_err());
    }
}
