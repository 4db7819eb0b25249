//! The discrepancy localisation of a compared case (`localise:` in the campaign's reference
//! block), as a ranked table: which single change to the model removes most of the mismatch
//! with the reference, so that the reader sees where to look before reading any curve.
//!
//! A case's `localisation` field of results.json is
//! `{channels, candidates: [{variant, best_factor, at_bound, residual, baseline, explained,
//! runs, error}]}` ([`crate::campaign::reference::LocalisationReport`]). The rows are sorted by
//! `explained` (the share of the baseline mismatch the change removes), largest first; a
//! candidate without a finite share (every run failed) goes last; ties keep the recorded order
//! (a stable sort), so the table is the same on every machine. The residual is the normalised
//! RMS mismatch of [`crate::compare::localise`] (each channel's RMS error divided by the
//! reference channel's range), a pure number.

use serde::{Deserialize, Serialize};

use super::record::{CaseRecord, num};
use crate::compare::{FACTOR_RANGE, Variant};

/// A case's `localisation` field.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default)]
pub struct LocalisationRecord {
    pub channels: Vec<String>,
    pub candidates: Vec<CandidateRecord>,
}

/// One candidate as recorded (an infinite residual is written as `null`).
#[derive(Debug, Clone, Deserialize)]
pub struct CandidateRecord {
    pub variant: Variant,
    #[serde(default)]
    pub best_factor: Option<f64>,
    #[serde(default)]
    pub at_bound: bool,
    #[serde(default)]
    pub residual: Option<f64>,
    #[serde(default)]
    pub baseline: Option<f64>,
    #[serde(default)]
    pub explained: Option<f64>,
    #[serde(default)]
    pub runs: usize,
    #[serde(default)]
    pub error: Option<String>,
}

/// The ranking as the template shows it.
#[derive(Debug, Clone, Serialize)]
pub struct LocalisationView {
    /// The channels the mismatch is measured on, comma-separated.
    pub channels: String,
    /// The baseline mismatch of the unmodified run (normalised RMS, -).
    pub baseline: String,
    /// The search range of a coefficient's factor, `0.1 to 10`.
    pub range: String,
    pub rows: Vec<CandidateRow>,
}

/// One row of the ranking.
#[derive(Debug, Clone, Serialize)]
pub struct CandidateRow {
    pub rank: usize,
    /// `N_dr (scaled)`, `cross-flow off`, `vortex off`.
    pub candidate: String,
    /// `0.8012`, or `-` for a switch.
    pub best_factor: String,
    /// The factor is an end of the search range: the best may lie beyond it.
    pub at_bound: bool,
    /// `97.3 %`, or `none (residual 2.5 x the baseline)` for a change that makes it worse.
    pub explained: String,
    /// `0.0012 (baseline 0.054)`, or `no successful run`.
    pub residual: String,
    pub runs: usize,
    /// The last failure of one of its runs, or empty.
    pub error: String,
}

/// The candidate's name in the table.
fn candidate_name(v: &Variant) -> String {
    match v {
        Variant::ScaleCoefficient { key, .. } => format!("{key} (scaled)"),
        other => other.to_string(),
    }
}

/// The share of the mismatch explained, for people.
fn explained_text(explained: Option<f64>) -> String {
    match explained.filter(|e| e.is_finite()) {
        None => "-".into(),
        Some(e) if e >= 0.0 => format!("{} %", num(100.0 * e)),
        Some(e) => format!("none (residual {} x the baseline)", num(1.0 - e)),
    }
}

/// The rows sorted by the share explained, largest first, a missing or non-finite share last,
/// ties in the recorded order.
fn ranked(mut candidates: Vec<CandidateRecord>) -> Vec<CandidateRecord> {
    let key = |c: &CandidateRecord| c.explained.filter(|e| e.is_finite());
    candidates.sort_by(|a, b| match (key(a), key(b)) {
        (Some(x), Some(y)) => y.total_cmp(&x),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => std::cmp::Ordering::Equal,
    });
    candidates
}

/// The ranking of `case`, if its record has a localisation; `Err` is a note (a field that does
/// not parse).
pub fn view(case: &CaseRecord) -> Option<Result<LocalisationView, String>> {
    let field = case.localisation.as_ref().filter(|v| !v.is_null())?;
    let record: LocalisationRecord = match serde_json::from_value(field.clone()) {
        Ok(r) => r,
        Err(e) => {
            return Some(Err(format!(
                "{}: localisation record unreadable: {e}",
                case.id
            )));
        }
    };
    let baseline = record
        .candidates
        .iter()
        .find_map(|c| c.baseline)
        .map_or("-".into(), num);
    let rows = ranked(record.candidates)
        .into_iter()
        .enumerate()
        .map(|(i, c)| CandidateRow {
            rank: i + 1,
            candidate: candidate_name(&c.variant),
            best_factor: c.best_factor.map_or("-".into(), num),
            at_bound: c.at_bound,
            explained: explained_text(c.explained),
            residual: match (c.residual.filter(|r| r.is_finite()), c.baseline) {
                (None, _) => "no successful run".into(),
                (Some(r), Some(b)) => format!("{} (baseline {})", num(r), num(b)),
                (Some(r), None) => num(r),
            },
            runs: c.runs,
            error: c.error.unwrap_or_default(),
        })
        .collect();
    Some(Ok(LocalisationView {
        channels: record.channels.join(", "),
        baseline,
        range: format!("{} to {}", num(FACTOR_RANGE.0), num(FACTOR_RANGE.1)),
        rows,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(localisation: serde_json::Value) -> CaseRecord {
        CaseRecord {
            id: "turn".into(),
            localisation: Some(localisation),
            ..CaseRecord::default()
        }
    }

    fn scaled(key: &str, factor: f64, explained: Option<f64>) -> serde_json::Value {
        serde_json::json!({"variant": {"kind": "scale_coefficient", "key": key, "factor": factor},
            "best_factor": factor, "at_bound": factor >= 10.0, "residual": 0.01,
            "baseline": 0.05, "explained": explained, "runs": 28, "error": null})
    }

    #[test]
    fn candidates_are_ranked_by_the_share_explained_with_failed_ones_last() {
        let raw = serde_json::json!({"channels": ["x0_m", "psi_deg"], "candidates": [
            {"variant": {"kind": "vortex_off"}, "best_factor": null, "at_bound": false,
             "residual": 0.125, "baseline": 0.05, "explained": -1.5, "runs": 1, "error": null},
            scaled("Y_dr", 10.0, Some(0.25)),
            {"variant": {"kind": "cross_flow_off"}, "best_factor": null, "at_bound": false,
             "residual": null, "baseline": 0.05, "explained": null, "runs": 1,
             "error": "diverged at 12 s"},
            scaled("N_dr", 0.8012, Some(0.973)),
            scaled("X_uu", 1.0, Some(0.25)),
        ]});
        let v = view(&case(raw)).unwrap().unwrap();
        assert_eq!(v.channels, "x0_m, psi_deg");
        assert_eq!(v.baseline, "0.05");
        assert_eq!(v.range, "0.1 to 10");
        let rows: Vec<(usize, &str, &str, &str, bool)> = v
            .rows
            .iter()
            .map(|r| {
                (
                    r.rank,
                    r.candidate.as_str(),
                    r.best_factor.as_str(),
                    r.explained.as_str(),
                    r.at_bound,
                )
            })
            .collect();
        assert_eq!(
            rows,
            [
                (1, "N_dr (scaled)", "0.8012", "97.3 %", false),
                // A tie keeps the recorded order: Y_dr before X_uu.
                (2, "Y_dr (scaled)", "10", "25 %", true),
                (3, "X_uu (scaled)", "1", "25 %", false),
                (
                    4,
                    "vortex off",
                    "-",
                    "none (residual 2.5 x the baseline)",
                    false
                ),
                (5, "cross-flow off", "-", "-", false),
            ]
        );
        assert_eq!(v.rows[0].residual, "0.01 (baseline 0.05)");
        assert_eq!(v.rows[4].residual, "no successful run");
        assert_eq!(v.rows[4].error, "diverged at 12 s");
        assert_eq!(v.rows[0].runs, 28);
    }

    #[test]
    fn no_field_is_no_table_and_a_broken_field_is_a_note() {
        let plain = CaseRecord::default();
        assert!(view(&plain).is_none());
        let e = view(&case(
            serde_json::json!({"candidates": [{"variant": {"kind": "warp"}}]}),
        ))
        .unwrap()
        .unwrap_err();
        assert!(e.starts_with("turn: localisation record unreadable"), "{e}");
    }
}
