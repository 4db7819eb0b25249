//! The per-requirement roll-up that opens the requirements section: for each requirement id,
//! the cases that did not meet it out of those that judged it, the worst margin and its case,
//! the metric, limit, severity and source; requirements with failures first (required before
//! advisory, then by the number of failures), the rest in campaign order. Gathered in the
//! report's first pass over the records, a few numbers per requirement.

use serde::Serialize;

use super::record::{CaseRecord, anchor};
use crate::campaign::limit::{Unit, format_number};
use crate::campaign::requirement::{Severity, Status};
use crate::metrics::EarlyValue;

/// One requirement's totals over the cases.
#[derive(Debug, Clone, Default)]
struct Tally {
    id: String,
    metric: String,
    limit: String,
    unit: Option<Unit>,
    source: String,
    advisory: bool,
    total: usize,
    failed: usize,
    /// The smallest margin of any case, and of a case that did not meet the requirement, with
    /// the case (id, index).
    tightest: Option<Tight>,
    worst_failing: Option<Tight>,
    /// The first case that did not meet it without a margin: its id, index and why (`not
    /// reached` or `no value`).
    unvalued_failure: Option<(String, usize, &'static str)>,
    order: usize,
    /// The anchor of the requirement's manoeuvre section (an id belongs to one manoeuvre).
    section: String,
}

/// A margin and its case (id, index), with what the margin is when the case's run ended
/// early (a bound, and the early end), [`crate::campaign::requirement::Verdict::margin_bound`].
#[derive(Debug, Clone)]
struct Tight {
    margin: f64,
    case: String,
    index: usize,
    bound: Option<(EarlyValue, String)>,
}

/// The roll-up as it is gathered.
#[derive(Debug, Clone, Default)]
pub struct Rollup {
    tallies: Vec<Tally>,
}

/// One row of the roll-up table.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RollupRow {
    pub id: String,
    pub metric: String,
    pub limit: String,
    pub source: String,
    pub severity: String,
    /// `3 / 40`.
    pub failed: String,
    pub failed_count: usize,
    pub total: usize,
    /// The worst margin with its unit, `-` when no case had one; a bound of a run that ended
    /// early reads `≤ -10 m, depth limit at 30.04 s`.
    pub worst_margin: String,
    /// `lower` or `upper` when the worst margin is a bound (the CSS class `bound-...`), else
    /// empty.
    pub worst_bound: String,
    pub worst_margin_sort: String,
    /// The case of the worst margin (or the first failing case without one).
    pub worst_case: String,
    /// The anchor of the requirement's manoeuvre section.
    pub section: String,
    /// `fail`, `advisory` or `pass`: the row's class.
    pub class: String,
}

impl Rollup {
    /// Adds the verdicts of one case.
    pub fn add(&mut self, c: &CaseRecord) {
        for v in &c.verdicts {
            let at = match self.tallies.iter().position(|t| t.id == v.id) {
                Some(i) => i,
                None => {
                    self.tallies.push(Tally {
                        id: v.id.clone(),
                        metric: v.metric.clone(),
                        limit: v.limit_text.clone(),
                        unit: Some(v.unit),
                        source: v.source.clone().unwrap_or_default(),
                        advisory: v.severity == Severity::Advisory,
                        order: self.tallies.len(),
                        section: anchor(&c.manoeuvre),
                        ..Tally::default()
                    });
                    self.tallies.len() - 1
                }
            };
            let t = &mut self.tallies[at];
            t.total += 1;

            let failed = v.status != Status::Pass;
            let margin = v.margin.filter(|m| m.is_finite());
            // an undecided bound (not reached) has a margin that is not the case's
            let unvalued = margin.is_none() || v.status == Status::NotReached;
            if failed {
                t.failed += 1;
                if unvalued && t.unvalued_failure.is_none() {
                    let why = if v.status == Status::NotReached {
                        "not reached"
                    } else {
                        "no value"
                    };
                    t.unvalued_failure = Some((c.id.clone(), c.index, why));
                }
            }
            if let Some(m) = margin {
                let case = Tight {
                    margin: m,
                    case: c.id.clone(),
                    index: c.index,
                    bound: v.margin_bound().zip(v.ended_text()),
                };
                lower(&mut t.tightest, &case);
                if failed {
                    lower(&mut t.worst_failing, &case);
                }
            }
        }
    }

    /// The rows, failures first (required, then advisory, each by failures, most first), then
    /// the requirements every case met, in the order they first appeared.
    pub fn rows(&self) -> Vec<RollupRow> {
        self.sorted().into_iter().map(row).collect()
    }

    /// Each requirement's worst margin as a number, in the order of [`Rollup::rows`] (for the
    /// trend across runs, [`super::history`]).
    pub fn worst(&self) -> Vec<Worst> {
        self.sorted()
            .into_iter()
            .map(|t| Worst {
                id: t.id.clone(),
                metric: t.metric.clone(),
                unit: t.unit.unwrap_or(Unit::Dimensionless),
                advisory: t.advisory,
                failed: t.failed,
                total: t.total,
                margin: worst_of(t),
            })
            .collect()
    }

    fn sorted(&self) -> Vec<&Tally> {
        let mut tallies: Vec<&Tally> = self.tallies.iter().collect();
        tallies.sort_by_key(|t| {
            let group = match (t.failed > 0, t.advisory) {
                (true, false) => 0,
                (true, true) => 1,
                (false, _) => 2,
            };
            let failures = if t.failed > 0 {
                usize::MAX - t.failed
            } else {
                0
            };
            (group, failures, t.order)
        });
        tallies
    }
}

/// One requirement's worst margin over the cases, as [`RollupRow::worst_margin`] shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    pub id: String,
    pub metric: String,
    pub unit: Unit,
    pub advisory: bool,
    pub failed: usize,
    pub total: usize,
    pub margin: WorstMargin,
}

/// The worst margin of a requirement: a failure without a value first (the event was not even
/// reached), then the failure with the smallest margin; when every case met it, the tightest.
#[derive(Debug, Clone, PartialEq)]
pub enum WorstMargin {
    /// A case did not meet it and has no margin: `not reached` or `no value`, with the case.
    Unvalued { why: &'static str, case: String },
    /// The margin [the requirement's unit] and its case; `bound`: what the margin is when the
    /// case's run ended early, with the early end.
    Margin {
        margin: f64,
        case: String,
        bound: Option<(EarlyValue, String)>,
    },
    /// No case had a margin.
    None,
}

fn worst_of(t: &Tally) -> WorstMargin {
    match (&t.unvalued_failure, &t.worst_failing, &t.tightest) {
        (Some((id, _, why)), _, _) => WorstMargin::Unvalued {
            why,
            case: id.clone(),
        },
        (None, Some(w), _) | (None, None, Some(w)) => WorstMargin::Margin {
            margin: w.margin,
            case: w.case.clone(),
            bound: w.bound.clone(),
        },
        (None, None, None) => WorstMargin::None,
    }
}

fn row(t: &Tally) -> RollupRow {
    let unit = t.unit.unwrap_or(Unit::Dimensionless);
    let with_unit = |x: f64| match unit {
        Unit::Dimensionless => format_number(x),
        u => format!("{} {u}", format_number(x)),
    };
    // The worst case ([`worst_of`]).
    let margin = |m: f64| (with_unit(m), format!("{m:e}"));
    let (worst_margin, worst_margin_sort, worst_case, worst_bound) = match worst_of(t) {
        WorstMargin::Unvalued { why, case } => (
            why.to_string(),
            format!("{:e}", f64::MIN),
            case,
            String::new(),
        ),
        WorstMargin::Margin {
            margin: m,
            case,
            bound: None,
        } => {
            let (text, sort) = margin(m);
            (text, sort, case, String::new())
        }
        WorstMargin::Margin {
            margin: m,
            case,
            bound: Some((b, ended)),
        } => {
            let (text, sort) = margin(m);
            let text = format!("{} {text}, {ended}", b.symbol());
            (text, sort, case, b.as_str().to_string())
        }
        WorstMargin::None => ("-".to_string(), String::new(), String::new(), String::new()),
    };
    RollupRow {
        id: t.id.clone(),
        metric: t.metric.clone(),
        limit: t.limit.clone(),
        source: t.source.clone(),
        severity: if t.advisory { "advisory" } else { "required" }.to_string(),
        failed: format!("{} / {}", t.failed, t.total),
        failed_count: t.failed,
        total: t.total,
        worst_margin,
        worst_bound,
        worst_margin_sort,
        worst_case,
        section: t.section.clone(),
        class: match (t.failed > 0, t.advisory) {
            (false, _) => "pass",
            (true, false) => "fail",
            (true, true) => "advisory",
        }
        .to_string(),
    }
}

/// Keeps in `slot` the case with the smaller margin (the earlier case on a tie).
fn lower(slot: &mut Option<Tight>, case: &Tight) {
    let replace = match slot {
        None => true,
        Some(t) => case.margin < t.margin || (case.margin == t.margin && case.index < t.index),
    };
    if replace {
        *slot = Some(case.clone());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Value, json};

    /// A case of manoeuvre `m` with verdicts (id, margin or `None` for not reached, severity).
    fn case(i: usize, m: &str, verdicts: &[(&str, Option<f64>, &str)]) -> CaseRecord {
        let verdicts: Vec<Value> = verdicts
            .iter()
            .map(|(id, margin, severity)| {
                let status = match margin {
                    Some(x) if *x >= 0.0 => "pass",
                    Some(_) => "fail",
                    None => "not_reached",
                };
                json!({"id": id, "metric": "advance_m", "unit": "m",
                    "value": margin.map(|x| 100.0 - x), "limit": {"op": "<=", "value": 100.0},
                    "limit_text": "<= 100 m", "margin": margin, "status": status,
                    "severity": severity, "source": format!("spec {id}")})
            })
            .collect();
        serde_json::from_value(json!({"index": i, "id": format!("c{i}"), "manoeuvre": m,
            "kind": "turning_circle", "params": {}, "outcome": {"kind": "completed"},
            "verdicts": verdicts}))
        .unwrap()
    }

    #[test]
    fn a_bound_margin_is_marked_and_an_undecided_bound_is_not_a_margin() {
        use crate::campaign::record::CaseOutcome;
        use crate::campaign::requirement::judge_early_end;
        let ended = |i: usize, value: f64, limit: f64| {
            let mut c = case(i, "jam", &[("R-DEEP", Some(limit - value), "required")]);
            c.verdicts[0].metric = "max_depth_m".into();
            c.verdicts[0].value = Some(value);
            c.verdicts[0].limit = Some(crate::campaign::limit::Bound::AtMost { value: limit });
            c.outcome = CaseOutcome::DepthLimit { t: 30.04 };
            judge_early_end(&mut c.verdicts, &c.outcome, false);
            c
        };
        let mut r = Rollup::default();
        // one past the limit for sure, one that completed with a larger shortfall
        r.add(&ended(0, 110.0, 100.0));
        r.add(&case(1, "jam", &[("R-DEEP", Some(-5.0), "required")]));
        let row = &r.rows()[0];
        assert_eq!(row.worst_margin, "≤ -10 m, depth limit at 30.04 s");
        assert_eq!(row.worst_bound, "upper");
        assert_eq!(row.worst_case, "c0");
        // an undecided bound (at least 90 m on `<= 100 m`) is not reached, not a margin of 10 m
        let mut r = Rollup::default();
        r.add(&ended(0, 90.0, 100.0));
        let row = &r.rows()[0];
        assert_eq!(
            (row.worst_margin.as_str(), row.failed.as_str()),
            ("not reached", "1 / 1")
        );
        assert_eq!(row.worst_bound, "");
    }

    #[test]
    fn failures_first_with_their_worst_case_then_the_rest_in_campaign_order() {
        let mut r = Rollup::default();
        let cases = [
            case(
                0,
                "turn",
                &[
                    ("R-OK", Some(5.0), "required"),
                    ("R-ONE", Some(1.0), "required"),
                ],
            ),
            case(
                1,
                "turn",
                &[
                    ("R-OK", Some(2.0), "required"),
                    ("R-ONE", Some(-3.0), "required"),
                ],
            ),
            case(
                2,
                "turn",
                &[
                    ("R-OK", Some(2.0), "required"),
                    ("R-ONE", Some(-1.0), "required"),
                ],
            ),
            case(
                3,
                "zig zag",
                &[
                    ("R-ADV", Some(-9.0), "advisory"),
                    ("R-NR", Some(-2.0), "required"),
                ],
            ),
            case(
                4,
                "zig zag",
                &[("R-ADV", Some(1.0), "advisory"), ("R-NR", None, "required")],
            ),
            case(
                5,
                "zig zag",
                &[
                    ("R-ADV", Some(1.0), "advisory"),
                    ("R-NR", Some(-50.0), "required"),
                ],
            ),
        ];
        cases.iter().for_each(|c| r.add(c));
        let rows = r.rows();
        let ids: Vec<&str> = rows.iter().map(|r| r.id.as_str()).collect();
        // required with failures (most first: R-NR 3, R-ONE 2), advisory, then the met one
        assert_eq!(ids, ["R-NR", "R-ONE", "R-ADV", "R-OK"]);
        let by = |id: &str| rows.iter().find(|r| r.id == id).unwrap();
        assert_eq!(by("R-NR").failed, "3 / 3");
        // a failure without a value outranks the larger shortfall
        assert_eq!(by("R-NR").worst_margin, "not reached");
        assert_eq!(by("R-NR").worst_case, "c4");
        assert_eq!(by("R-NR").section, "m-zig-zag");
        assert_eq!(by("R-ONE").failed, "2 / 3");
        assert_eq!(by("R-ONE").worst_margin, "-3 m");
        assert_eq!(by("R-ONE").worst_case, "c1");
        assert_eq!(by("R-ONE").class, "fail");
        assert_eq!(by("R-ADV").class, "advisory");
        assert_eq!(by("R-ADV").severity, "advisory");
        // every case met it: the tightest margin, the earlier case on a tie
        assert_eq!(by("R-OK").failed, "0 / 3");
        assert_eq!(by("R-OK").worst_margin, "2 m");
        assert_eq!(by("R-OK").worst_case, "c1");
        assert_eq!(by("R-OK").class, "pass");
        assert_eq!(by("R-OK").source, "spec R-OK");
    }
}
