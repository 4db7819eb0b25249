//! The record of one case, as `results.json` holds it: [`CaseRecord`] is built by the runner,
//! written by [`super::results`], read back by `subsim merge` and the report, and mapped to JUnit
//! by [`super::junit`]. The rules every reader shares live here, once: a case's
//! [`CaseStatus`] ([`CaseRecord::status`]), the [`Totals`] over cases ([`totals`]), the text of
//! an outcome ([`CaseOutcome::describe`], in [`super::outcome`]) and the campaign's exit code
//! ([`Totals::exit_code`]).
//!
//! JSON form: results.json has always written a case with the keys of every object sorted (it
//! went through `serde_json::Value`); [`super::results::Results`] keeps that canonical form, so
//! a record read and written again gives the same bytes.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

pub use super::outcome::{CaseOutcome, people};
use super::requirement::{Status, Verdict};
use crate::metrics::{EarlyValue, Metrics};
use crate::physics::integrator::Counters;

/// What a case produced (wall times go to `timings.json`, not here).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// Position in the campaign's case list (0-based).
    pub index: usize,
    pub id: String,
    pub manoeuvre: String,
    /// The manoeuvre kind (`turning_circle`, `zigzag`, ...).
    #[serde(default)]
    pub kind: String,
    /// The case's parameters as the campaign wrote them (keys depend on the kind).
    #[serde(default)]
    pub params: Map<String, Value>,
    /// The run settings of the case (duration, sampling, solver, model switches).
    #[serde(default)]
    pub settings: Map<String, Value>,
    /// `completed`, `surfaced`, `depth_limit`, `diverged`, or `error` (could not run).
    pub outcome: CaseOutcome,
    #[serde(default)]
    pub metrics: Metrics,
    /// For a run that ended early (surfaced, depth limit, diverged), the reached numeric metrics
    /// that are not exact: `lower` (the full run's value is at least it), `upper` (at most) or
    /// `not_reached` (the value so far says nothing of it); [`crate::metrics::bound`]. Absent
    /// for a completed run and for a casualty that surfaced (its metrics are final).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub bounds: BTreeMap<String, EarlyValue>,
    #[serde(default)]
    pub verdicts: Vec<Verdict>,
    #[serde(default)]
    pub counters: Counters,
    /// Neutral trim the case started from, when it did.
    #[serde(default)]
    pub trim: Option<Map<String, Value>>,
    /// Comparison with the manoeuvre's legacy reference, when it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub comparison: Option<Value>,
    /// Discrepancy localisation, when requested.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub localisation: Option<Value>,
    /// The autopilot the case steered with (orders and the gains used), when `control` is on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub autopilot: Option<Value>,
    /// The samples of an uncertainty campaign (issue 12): P(pass) per requirement, quantiles,
    /// failed samples, sensitivities; absent without an `uncertainty` block.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<Box<super::uncertainty::record::UncertaintyRecord>>,
}

/// Whether a case passed, failed a required criterion, or errored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    Pass,
    Fail,
    Error,
}

impl CaseStatus {
    /// `pass`, `fail` or `error`.
    pub fn as_str(self) -> &'static str {
        match self {
            CaseStatus::Pass => "pass",
            CaseStatus::Fail => "fail",
            CaseStatus::Error => "error",
        }
    }
}

impl std::fmt::Display for CaseStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl CaseRecord {
    /// Whether a required verdict failed (or was not reached), an invalid limit was met
    /// (whatever the severity), or the comparison with the legacy reference did not pass.
    pub fn fails_required(&self) -> bool {
        self.verdicts.iter().any(Verdict::fails_campaign)
            || self
                .comparison
                .as_ref()
                .is_some_and(|c| c["pass"] != Value::Bool(true))
    }

    /// The one pass / fail / error rule: an errored case (diverged, could not run) is `error`,
    /// else a failed required criterion makes it `fail`.
    pub fn status(&self) -> CaseStatus {
        if self.outcome.is_error() {
            CaseStatus::Error
        } else if self.fails_required() {
            CaseStatus::Fail
        } else {
            CaseStatus::Pass
        }
    }

    /// A numeric parameter.
    pub fn param(&self, key: &str) -> Option<f64> {
        self.params.get(key).and_then(Value::as_f64)
    }

    /// A numeric metric (`None`: not reached, absent or not a number).
    pub fn metric(&self, key: &str) -> Option<f64> {
        self.metrics.number(key)
    }

    /// What the numeric metric `key` is when the run ended early: a bound, or not reached
    /// (its number is then not the metric's value); `None`: exact.
    pub fn metric_bound(&self, key: &str) -> Option<EarlyValue> {
        self.bounds.get(key).copied()
    }

    /// The early end that made the case's metrics bounds, as a note says it: `depth limit
    /// at 30.04 s`; `None` for a run whose metrics are exact.
    pub fn ended_early(&self) -> Option<String> {
        if self.bounds.is_empty() {
            return None;
        }
        self.outcome.early_end()
    }

    /// A list metric (empty when absent or not a list).
    pub fn metric_list(&self, key: &str) -> Vec<f64> {
        self.metrics
            .list(key)
            .map(<[f64]>::to_vec)
            .unwrap_or_default()
    }
}

/// Counts of a set of case records. Fields in alphabetical order: the JSON form of results.json.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(default)]
pub struct Totals {
    pub cases: usize,
    pub errors: usize,
    pub fail: usize,
    pub pass: usize,
    pub verdicts_failed: usize,
    pub verdicts_not_reached: usize,
}

impl Totals {
    /// The campaign's exit code: 3 if a case errored, else 1 if a required criterion failed,
    /// else 0. The two codes that outrank these are decided by the command: 2, bad input,
    /// before any case runs, and 4, an output that could not be written (precedence
    /// 2 > 4 > 3 > 1 > 0).
    pub fn exit_code(&self) -> u8 {
        if self.errors > 0 {
            3
        } else if self.fail > 0 {
            1
        } else {
            0
        }
    }
}

/// The totals over `cases`: the one counting rule of runs, merges and reports.
pub fn totals<'a>(cases: impl IntoIterator<Item = &'a CaseRecord>) -> Totals {
    let mut t = Totals::default();
    for c in cases {
        t.add(c);
    }
    t
}

impl Totals {
    /// Counts one more case.
    pub fn add(&mut self, c: &CaseRecord) {
        self.cases += 1;
        match c.status() {
            CaseStatus::Error => self.errors += 1,
            CaseStatus::Fail => self.fail += 1,
            CaseStatus::Pass => self.pass += 1,
        }
        for v in &c.verdicts {
            match v.status {
                Status::Fail => self.verdicts_failed += 1,
                Status::NotReached => self.verdicts_not_reached += 1,
                Status::Pass | Status::InvalidLimit => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn record(outcome: Value, verdicts: Value) -> CaseRecord {
        serde_json::from_value(json!({"index": 0, "id": "c", "manoeuvre": "m",
            "outcome": outcome, "verdicts": verdicts}))
        .expect("a case record")
    }

    fn verdict(status: &str, severity: &str) -> Value {
        json!({"id": "R1", "metric": "advance_m", "unit": "m", "value": 1.0,
            "limit": {"op": "<=", "value": 2.0}, "limit_text": "<= 2 m", "margin": 1.0,
            "status": status, "severity": severity})
    }

    #[test]
    fn one_status_rule() {
        let done = json!({"kind": "completed"});
        assert_eq!(
            record(done.clone(), json!([verdict("pass", "required")])).status(),
            CaseStatus::Pass
        );
        assert_eq!(
            record(done.clone(), json!([verdict("fail", "advisory")])).status(),
            CaseStatus::Pass
        );
        assert_eq!(
            record(done.clone(), json!([verdict("not_reached", "required")])).status(),
            CaseStatus::Fail
        );
        assert_eq!(
            record(done.clone(), json!([verdict("invalid_limit", "advisory")])).status(),
            CaseStatus::Fail
        );
        let mut compared = record(done, json!([]));
        compared.comparison = Some(json!({"reference_file": "r.csv", "pass": false}));
        assert_eq!(compared.status(), CaseStatus::Fail);
        let diverged = json!({"kind": "diverged", "t": 12.5, "reason": "non-finite state"});
        assert_eq!(record(diverged, json!([])).status(), CaseStatus::Error);
    }

    #[test]
    fn totals_and_exit_code() {
        let done = json!({"kind": "completed"});
        let cases = [
            record(done.clone(), json!([verdict("pass", "required")])),
            record(done.clone(), json!([verdict("fail", "required")])),
            record(done, json!([verdict("not_reached", "advisory")])),
        ];
        let t = totals(&cases);
        assert_eq!((t.cases, t.pass, t.fail, t.errors), (3, 2, 1, 0));
        assert_eq!((t.verdicts_failed, t.verdicts_not_reached), (1, 1));
        assert_eq!(t.exit_code(), 1);
        assert_eq!(Totals::default().exit_code(), 0);
        let errored = Totals {
            errors: 1,
            fail: 1,
            ..Totals::default()
        };
        assert_eq!(errored.exit_code(), 3);
        assert_eq!(
            serde_json::to_string(&t).unwrap(),
            r#"{"cases":3,"errors":0,"fail":1,"pass":2,"verdicts_failed":1,"verdicts_not_reached":1}"#
        );
    }

    #[test]
    fn a_record_round_trips() {
        let mut c = record(
            json!({"kind": "surfaced", "t": 3.5}),
            json!([verdict("fail", "required")]),
        );
        c.params.insert("speed_kn".into(), json!(4.0));
        c.metrics.insert("advance_m", 12.5);
        c.metrics.insert("tactical_diameter_m", None);
        let back: CaseRecord = serde_json::from_value(serde_json::to_value(&c).unwrap()).unwrap();
        assert_eq!(back, c);
    }
}
