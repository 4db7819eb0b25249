//! How the cases ended, baseline against this run: a case that completed and now surfaces (or
//! the reverse) changes what every metric of it means, so such changes are listed as such.
//!
//! A case is listed when the text of its outcome changed ([`CaseOutcome::describe`]): first
//! those whose kind changed (completed -> surfaced, depth limit -> completed, ...), then those
//! that ended the same way at another time (surfaced at 272.9 s -> at 124.8 s) or with another
//! message, each group in the new run's case order.

use serde::Serialize;

use crate::campaign::record::{CaseOutcome, CaseRecord};

/// One case whose outcome changed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct OutcomeChange {
    pub case: String,
    /// The outcomes for people (`surfaced at t = 485.7 s`).
    pub old: String,
    pub new: String,
    /// The outcome kinds (`completed`, `surfaced`, `depth_limit`, ...).
    pub old_kind: String,
    pub new_kind: String,
    /// Whether the kind changed (else only its time or message did).
    pub kind_changed: bool,
}

/// The kind of an outcome as results.json writes it.
pub fn kind(o: &CaseOutcome) -> String {
    serde_json::to_value(o)
        .ok()
        .and_then(|v| v["kind"].as_str().map(str::to_string))
        .unwrap_or_default()
}

/// The outcome changes of the pairs (old, new) of records of one case, in the new run's case
/// order: kind changes first.
pub fn outcome_changes(pairs: &[(&CaseRecord, &CaseRecord)]) -> Vec<OutcomeChange> {
    let mut out: Vec<OutcomeChange> = pairs
        .iter()
        .filter(|(o, n)| o.outcome.describe() != n.outcome.describe())
        .map(|(o, n)| OutcomeChange {
            case: n.id.clone(),
            old: o.outcome.describe(),
            new: n.outcome.describe(),
            old_kind: kind(&o.outcome),
            new_kind: kind(&n.outcome),
            kind_changed: std::mem::discriminant(&o.outcome) != std::mem::discriminant(&n.outcome),
        })
        .collect();
    // Stable: each group keeps case order.
    out.sort_by_key(|c| !c.kind_changed);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn case(id: &str, outcome: serde_json::Value) -> CaseRecord {
        serde_json::from_value(json!({"id": id, "index": 0, "manoeuvre": "m", "outcome": outcome}))
            .unwrap()
    }

    #[test]
    fn outcome_changes_are_listed_kind_changes_first() {
        let old = [
            case("same", json!({"kind": "completed"})),
            case("later", json!({"kind": "surfaced", "t": 272.9})),
            case("surfaces", json!({"kind": "completed"})),
            case("recovers", json!({"kind": "depth_limit", "t": 30.04})),
        ];
        let new = [
            case("same", json!({"kind": "completed"})),
            case("later", json!({"kind": "surfaced", "t": 124.8})),
            case("surfaces", json!({"kind": "surfaced", "t": 485.7})),
            case("recovers", json!({"kind": "completed"})),
        ];
        let pairs: Vec<_> = old.iter().zip(&new).collect();
        let c = outcome_changes(&pairs);
        let cases: Vec<&str> = c.iter().map(|c| c.case.as_str()).collect();
        assert_eq!(cases, ["surfaces", "recovers", "later"]);
        assert_eq!(
            (c[0].old.as_str(), c[0].new.as_str()),
            ("completed", "surfaced at t = 485.7 s")
        );
        assert_eq!(
            (c[1].old_kind.as_str(), c[1].new_kind.as_str()),
            ("depth_limit", "completed")
        );
        assert!(c[0].kind_changed && c[1].kind_changed && !c[2].kind_changed);
    }
}
