//! Design iteration: this run against a previous run's `results.json` (`--baseline OLD_DIR`).
//!
//! Cases are matched by id, verdicts by (case id, requirement id), metrics by (case id, metric
//! name). The view lists the changed inputs (campaign and vessel hashes, subsim version), the
//! requirements that newly fail (passed before, do not now) or newly pass, the cases that were
//! added or removed, and the numeric metric deltas, largest relative change first. A metric
//! that became reached or not reached counts as an infinite relative change.

use std::collections::BTreeMap;

use serde::Serialize;

use super::record::{CaseRecord, VerdictView, num};
use crate::campaign::requirement::Status;
use crate::campaign::results::Results;
use crate::metrics::MetricValue;

/// Most metric deltas listed (the count of all is shown).
pub const MAX_DELTAS: usize = 60;

/// One input of the two runs.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct InputChange {
    pub what: String,
    pub old: String,
    pub new: String,
    pub changed: bool,
}

/// A requirement whose verdict changed.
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

/// The change of one metric of one case.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MetricDelta {
    pub case: String,
    pub metric: String,
    pub old: String,
    pub new: String,
    pub delta: String,
    pub relative: String,
    /// |delta| / |old| for sorting (infinite when a value appeared or vanished).
    pub relative_sort: f64,
    /// delta / |old| as the table's sort key.
    pub relative_key: String,
}

/// The design-iteration section.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct BaselineView {
    pub dir: String,
    pub inputs: Vec<InputChange>,
    pub inputs_changed: bool,
    pub newly_failing: Vec<VerdictChange>,
    pub newly_passing: Vec<VerdictChange>,
    pub added_cases: Vec<String>,
    pub removed_cases: Vec<String>,
    pub deltas: Vec<MetricDelta>,
    /// Metric values compared, and how many of them changed.
    pub metrics_compared: usize,
    pub metrics_changed: usize,
}

/// The verdicts whose status changed against the baseline, for the terminal: the newly failing
/// first, then the newly passing, each `newly failing: REQ-ID on CASE: pass -> fail (value OLD
/// -> NEW)` in the order of the view (case order).
pub fn status_changes(view: &BaselineView) -> Vec<String> {
    let line = |what: &str, v: &VerdictChange| {
        format!(
            "{what}: {} on {}: {} -> {} (value {} -> {})",
            v.requirement, v.case, v.old_status, v.new_status, v.old_value, v.new_value
        )
    };
    let failing = view.newly_failing.iter().map(|v| line("newly failing", v));
    let passing = view.newly_passing.iter().map(|v| line("newly passing", v));
    failing.chain(passing).collect()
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
    let mut view = BaselineView {
        dir: dir.to_string(),
        inputs_changed: inputs.iter().any(|i| i.changed),
        inputs,
        newly_failing: Vec::new(),
        newly_passing: Vec::new(),
        added_cases: Vec::new(),
        removed_cases: old_cases
            .keys()
            .filter(|k| !new_cases.contains_key(*k))
            .cloned()
            .collect(),
        deltas: Vec::new(),
        metrics_compared: 0,
        metrics_changed: 0,
    };
    // In the new run's case order.
    let mut order: Vec<&CaseRecord> = new_cases.values().collect();
    order.sort_by_key(|c| c.index);
    for c in order {
        let Some(o) = old_cases.get(&c.id) else {
            view.added_cases.push(c.id.clone());
            continue;
        };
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
                old_value: ov.with_unit(ov.value),
                new_value: v.with_unit(v.value),
                class: v.class().to_string(),
            };
            if is {
                view.newly_passing.push(change);
            } else {
                view.newly_failing.push(change);
            }
        }
        for (name, nv) in c.metrics.iter() {
            let Some(ov) = o.metrics.get(name) else {
                continue;
            };
            if let Some(d) = delta(&c.id, name, ov, nv) {
                view.metrics_compared += 1;
                if d.relative_sort > 0.0 {
                    view.metrics_changed += 1;
                    view.deltas.push(d);
                }
            }
        }
    }
    view.deltas.sort_by(|a, b| {
        b.relative_sort
            .total_cmp(&a.relative_sort)
            .then_with(|| a.case.cmp(&b.case))
            .then_with(|| a.metric.cmp(&b.metric))
    });
    view.deltas.truncate(MAX_DELTAS);
    view
}

/// The delta of a numeric (or null: not reached) metric; `None` for other kinds.
fn delta(case: &str, metric: &str, old: &MetricValue, new: &MetricValue) -> Option<MetricDelta> {
    let text = |v: Option<f64>| v.map_or("not reached".to_string(), num);
    let scalar = |v: &MetricValue| match v {
        MetricValue::NotReached => Some(None),
        MetricValue::Number(x) => Some(Some(*x)),
        _ => None,
    };
    let (o, n) = (scalar(old)?, scalar(new)?);
    let (relative_sort, delta, relative, relative_key) = match (o, n) {
        (Some(o), Some(n)) => {
            let d = n - o;
            let rel = if d == 0.0 {
                0.0
            } else if o == 0.0 {
                f64::INFINITY
            } else {
                (d / o).abs()
            };
            let rel_text = if rel.is_finite() {
                format!("{} %", num(100.0 * d / o.abs()))
            } else {
                "new".to_string()
            };
            let key = if rel.is_finite() {
                format!("{:e}", d / o.abs())
            } else {
                "Infinity".to_string()
            };
            (rel, num(d), rel_text, key)
        }
        (None, None) => (0.0, "-".into(), "-".into(), String::new()),
        _ => (
            f64::INFINITY,
            "-".into(),
            "reached / not reached".into(),
            "Infinity".into(),
        ),
    };
    Some(MetricDelta {
        case: case.to_string(),
        metric: metric.to_string(),
        old: text(o),
        new: text(n),
        delta,
        relative,
        relative_sort,
        relative_key,
    })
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
                "status": status, "severity": "required", "limit_text": "<= 100 m"}]})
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
        assert_eq!(v.deltas[0].relative, "33.33 %");
        assert_eq!(v.deltas[1].relative, "-10 %");
    }

    #[test]
    fn identical_runs_have_no_changes() {
        let r = results("11", vec![case("a", 0, 90.0, "pass")]);
        let v = compare("old", &r, &r);
        assert!(!v.inputs_changed);
        assert!(v.newly_failing.is_empty() && v.newly_passing.is_empty() && v.deltas.is_empty());
    }
}
