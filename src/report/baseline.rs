//! Design iteration: this run against a previous run's `results.json` (`--baseline OLD_DIR`),
//! from the two results files alone.
//!
//! Cases are matched by id, verdicts by (case id, requirement id), metrics by (case id, metric
//! name). The view, in the order the section shows it:
//!
//! 1. The inputs: campaign and vessel names and hashes, subsim version, and what changed in
//!    them value by value ([`inputs`]: vessel data set values and coefficients, requirement
//!    definitions, manoeuvres, case parameters and settings).
//! 2. The requirements that newly fail (passed before, do not now) or newly pass, the cases
//!    that were added or removed, and the cases whose outcome changed ([`outcomes`]:
//!    completed -> surfaced, depth limit -> completed, ...).
//! 3. The requirement margins, baseline against now, ranked by their change as a fraction of
//!    the limit, per requirement id and per case ([`margins`]); a margin that is a bound (of a
//!    run that ended early) reads with its marker (`≤ 10 m`) and is listed after the exact
//!    changes, its change `bound`.
//! 4. The numeric metric deltas, ranked by their change as a fraction of the metric's scale,
//!    with a relative change only where the baseline value is not near zero ([`metrics`]).
//!
//! The terminal gets [`status_changes`]: the newly failing and newly passing requirements and
//! the outcome changes.

pub mod inputs;
pub mod margins;
pub mod metrics;
pub mod outcomes;

use std::collections::BTreeMap;

use serde::Serialize;

use super::record::{CaseRecord, VerdictView};
use crate::campaign::requirement::Status;
use crate::campaign::results::Results;
use inputs::{InputDiff, input_diff};
use margins::{Margins, margins};
use metrics::{MetricDelta, metric_deltas};
use outcomes::{OutcomeChange, outcome_changes};

pub use metrics::MAX_DELTAS;

/// One input of the two runs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct InputChange {
    pub what: String,
    pub old: String,
    pub new: String,
    pub changed: bool,
}

/// A requirement whose verdict changed; the values as the requirement table reads them
/// (`≥ 50 m` for a bound, `not reached`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct VerdictChange {
    pub case: String,
    pub requirement: String,
    pub metric: String,
    pub severity: String,
    pub old_status: String,
    pub new_status: String,
    pub old_value: String,
    pub new_value: String,
    pub class: String,
}

/// The design-iteration section.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BaselineView {
    pub dir: String,
    pub inputs: Vec<InputChange>,
    pub inputs_changed: bool,
    /// What changed in the inputs, value by value.
    pub diff: InputDiff,
    pub newly_failing: Vec<VerdictChange>,
    pub newly_passing: Vec<VerdictChange>,
    pub added_cases: Vec<String>,
    pub removed_cases: Vec<String>,
    pub outcomes: Vec<OutcomeChange>,
    pub margins: Margins,
    pub deltas: Vec<MetricDelta>,
    /// Metric values compared, and how many of them changed.
    pub metrics_compared: usize,
    pub metrics_changed: usize,
}

/// The changes against the baseline for the terminal: the newly failing verdicts first, then
/// the newly passing, each `newly failing: REQ-ID on CASE: pass -> fail (value OLD -> NEW)` in
/// the order of the view (case order), then the cases whose outcome kind changed, `outcome
/// changed: CASE: completed -> surfaced at t = 485.7 s`.
pub fn status_changes(view: &BaselineView) -> Vec<String> {
    let line = |what: &str, v: &VerdictChange| {
        format!(
            "{what}: {} on {}: {} -> {} (value {} -> {})",
            v.requirement, v.case, v.old_status, v.new_status, v.old_value, v.new_value
        )
    };
    let failing = view.newly_failing.iter().map(|v| line("newly failing", v));
    let passing = view.newly_passing.iter().map(|v| line("newly passing", v));
    let outcomes = view
        .outcomes
        .iter()
        .filter(|o| o.kind_changed)
        .map(|o| format!("outcome changed: {}: {} -> {}", o.case, o.old, o.new));
    failing.chain(passing).chain(outcomes).collect()
}

fn records(r: &Results) -> BTreeMap<String, CaseRecord> {
    r.cases.iter().map(|c| (c.id.clone(), c.clone())).collect()
}

fn short(hash: &str) -> String {
    hash.chars().take(12).collect()
}

/// Compares `new` against `old` (read from `dir`).
pub fn compare(dir: &str, old: &Results, new: &Results) -> BaselineView {
    let input = |what: &str, o: &str, n: &str, show: fn(&str) -> String| InputChange {
        what: what.to_string(),
        old: show(o),
        new: show(n),
        changed: o != n,
    };
    let inputs = vec![
        input("campaign", &old.campaign, &new.campaign, str::to_string),
        input(
            "campaign file (sha256)",
            &old.campaign_sha256,
            &new.campaign_sha256,
            short,
        ),
        input("vessel", &old.vessel, &new.vessel, str::to_string),
        input(
            "vessel file (sha256)",
            &old.vessel_sha256,
            &new.vessel_sha256,
            short,
        ),
        input(
            "subsim version",
            &old.subsim_version,
            &new.subsim_version,
            str::to_string,
        ),
    ];
    let (old_cases, new_cases) = (records(old), records(new));
    // In the new run's case order.
    let mut order: Vec<&CaseRecord> = new_cases.values().collect();
    order.sort_by_key(|c| c.index);
    let pairs: Vec<(&CaseRecord, &CaseRecord)> = order
        .iter()
        .filter_map(|c| Some((old_cases.get(&c.id)?, *c)))
        .collect();
    let deltas = metric_deltas(&pairs);
    let mut view = BaselineView {
        dir: dir.to_string(),
        inputs_changed: inputs.iter().any(|i| i.changed),
        inputs,
        diff: input_diff(old, new, &pairs),
        newly_failing: Vec::new(),
        newly_passing: Vec::new(),
        added_cases: order
            .iter()
            .filter(|c| !old_cases.contains_key(&c.id))
            .map(|c| c.id.clone())
            .collect(),
        removed_cases: old_cases
            .keys()
            .filter(|k| !new_cases.contains_key(*k))
            .cloned()
            .collect(),
        outcomes: outcome_changes(&pairs),
        margins: margins(&pairs),
        deltas: deltas.deltas,
        metrics_compared: deltas.compared,
        metrics_changed: deltas.changed,
    };
    for (o, c) in &pairs {
        for v in &c.verdicts {
            let Some(ov) = o.verdicts.iter().find(|x| x.id == v.id) else {
                continue;
            };
            let (was, is) = (ov.status == Status::Pass, v.status == Status::Pass);
            if was == is {
                continue;
            }
            let change = VerdictChange {
                case: c.id.clone(),
                requirement: v.id.clone(),
                metric: v.metric.clone(),
                severity: v.severity_text(),
                old_status: ov.status_text(),
                new_status: v.status_text(),
                // `≥ 50 m` for a bound, as the requirement table reads it
                old_value: ov.value_text(),
                new_value: v.value_text(),
                class: v.class().to_string(),
            };
            if is {
                view.newly_passing.push(change);
            } else {
                view.newly_failing.push(change);
            }
        }
    }
    view
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn results(sha: &str, cases: Vec<serde_json::Value>) -> Results {
        serde_json::from_value(json!({"subsim_version": "0.1.0", "campaign": "c",
            "campaign_file": "c.yaml", "campaign_sha256": sha, "vessel": "v", "vessel_file": "v.yaml",
            "vessel_sha256": "aa", "total_cases": cases.len(), "shard": null, "totals": {},
            "manoeuvres": ["m"], "cases": cases}))
        .unwrap()
    }

    fn case(id: &str, i: usize, value: f64, status: &str) -> serde_json::Value {
        json!({"id": id, "index": i, "manoeuvre": "m", "kind": "turning_circle",
            "outcome": {"kind": "completed"}, "metrics": {"advance_m": value, "turn_direction": "port",
            "tactical_diameter_m": null},
            "verdicts": [{"id": "R1", "metric": "advance_m", "unit": "m", "value": value,
                "status": status, "severity": "required", "limit_text": "<= 100 m",
                "limit": {"op": "<=", "value": 100.0}, "margin": 100.0 - value}]})
    }

    #[test]
    fn changes_are_found_and_ranked() {
        let old = results(
            "11",
            vec![
                case("a", 0, 90.0, "pass"),
                case("b", 1, 110.0, "fail"),
                case("gone", 2, 1.0, "pass"),
            ],
        );
        let new = results(
            "22",
            vec![
                case("a", 0, 120.0, "fail"),
                case("b", 1, 99.0, "pass"),
                case("new", 2, 1.0, "pass"),
            ],
        );
        let v = compare("old", &old, &new);
        assert!(v.inputs_changed);
        assert!(v.inputs[1].changed && !v.inputs[3].changed);
        assert_eq!(v.newly_failing.len(), 1);
        assert_eq!(v.newly_failing[0].case, "a");
        assert_eq!(v.newly_passing[0].case, "b");
        assert_eq!(v.added_cases, ["new"]);
        assert_eq!(v.removed_cases, ["gone"]);
        // advance of a: +33 %, of b: -10 %; the null tactical diameters compare equal.
        assert_eq!(v.metrics_compared, 4);
        assert_eq!(v.metrics_changed, 2);
        assert_eq!(v.deltas[0].case, "a");
        assert_eq!(v.deltas[0].relative, "+33.33 %");
        assert_eq!(v.deltas[1].relative, "-10 %");
    }

    #[test]
    fn identical_runs_have_no_changes() {
        let r = results("11", vec![case("a", 0, 90.0, "pass")]);
        let v = compare("old", &r, &r);
        assert!(!v.inputs_changed);
        assert!(v.newly_failing.is_empty() && v.newly_passing.is_empty() && v.deltas.is_empty());
        assert!(v.outcomes.is_empty() && v.margins.changes.is_empty() && !v.diff.any);
        assert!(status_changes(&v).is_empty());
    }

    #[test]
    fn the_terminal_lines_name_verdict_and_outcome_changes() {
        let old = results(
            "11",
            vec![case("a", 0, 90.0, "pass"), case("b", 1, 90.0, "pass")],
        );
        let mut new = results(
            "11",
            vec![case("a", 0, 120.0, "fail"), case("b", 1, 90.0, "pass")],
        );
        new.cases[0].outcome =
            serde_json::from_value(json!({"kind": "surfaced", "t": 485.7})).unwrap();
        new.cases[1].outcome = serde_json::from_value(json!({"kind": "completed"})).unwrap();
        let v = compare("old", &old, &new);
        assert_eq!(
            status_changes(&v),
            [
                "newly failing: R1 on a: pass -> fail (value 90 m -> 120 m)",
                "outcome changed: a: completed -> surfaced at t = 485.7 s",
            ]
        );
        // The margin of a: 10 m -> -20 m against 100 m.
        assert_eq!(v.margins.changes[0].of_limit, "-30 %");
    }
}
