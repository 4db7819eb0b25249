//! Requirement margins, baseline against this run: what a design review ranks changes by.
//!
//! For each verdict of a case both runs have (matched by case id and requirement id) the
//! margin in the baseline and now, its change (now - baseline, in the metric's unit: negative
//! is worse) and that change as a fraction of the limit:
//!
//! - **The limit's size**: |value| of a one-sided limit, half the width of a range (the largest
//!   margin a range allows), of this run's evaluated limit (the baseline's when this run has
//!   none). When that is 0, the size is the largest |value| of the requirement's metric in the
//!   cases compared, and the fraction says so (`of the largest value`).
//! - **Unchanged**: a change of at most [`NOISE`] of the size (rounding, not the design).
//! - **Ranking**: a margin that appeared or vanished (the value became reached or not, the
//!   limit valid or not) first, then by |change| / size, largest first, better and worse alike
//!   (each row says which); ties in case order.
//! - **Bounds**: a margin of a run that ended early is a bound (`≤ 10 m`: the full run's margin
//!   is at most that), shown with the requirement table's marker and CSS class
//!   (`bound bound-upper`). A change to or from a bound is not a number a review can rank: its
//!   change reads `bound`, it has no fraction of the limit and no trend, and it is listed after
//!   every exact change (in case order), so that it neither leads the list on a difference the
//!   early end made nor hides among the unchanged. The outcome changes list says why the run
//!   ended early. A worst margin that is a bound likewise has the change `bound`.
//! - **Per requirement id**: the worst (smallest) margin of the cases compared in the baseline
//!   and now, with their cases, the change of the worst margin as a fraction of the limit, the
//!   largest change of any case and how many cases got worse or better (and how many changed
//!   to or from a bound); requirements ranked by their largest exact case change, then in
//!   campaign order.

use std::collections::HashMap;

use serde::Serialize;

use super::metrics::{NOISE, percent, quantity, signed};
use crate::campaign::limit::Bound;
use crate::campaign::record::CaseRecord;
use crate::campaign::requirement::Verdict;
use crate::metrics::EarlyValue;
use crate::report::record::VerdictView;

/// Most per-case margin changes listed (the count of all is shown).
pub const MAX_MARGINS: usize = 60;

/// The size of a limit the margin changes are measured against ([module doc](self)); `None`
/// when it is 0 or not finite.
pub fn limit_size(b: &Bound) -> Option<f64> {
    let size = match *b {
        Bound::AtMost { value }
        | Bound::Below { value }
        | Bound::AtLeast { value }
        | Bound::Above { value } => value.abs(),
        Bound::Between { low, high } => (high - low).abs() / 2.0,
    };
    (size > 0.0 && size.is_finite()).then_some(size)
}

/// The change of one requirement's margin in one case.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MarginChange {
    pub case: String,
    pub requirement: String,
    pub metric: String,
    pub severity: String,
    /// The margins with their unit; the status (`not reached`) when there is none; `≤ 10 m`
    /// when it is a bound.
    pub old_margin: String,
    pub new_margin: String,
    /// `lower` or `upper` when the margin is a bound (the CSS class `bound-...` of its cell),
    /// else empty.
    pub old_bound: String,
    pub new_bound: String,
    /// now - baseline with its unit, `-` when a margin is missing, `bound` when one is a bound.
    pub change: String,
    /// The change as a fraction of the limit (`-8.39 %`), `margin appeared` / `margin lost`,
    /// `bound`.
    pub of_limit: String,
    /// The signed fraction as a sort key (`Infinity` for an appeared or lost margin).
    pub of_limit_key: String,
    pub old_status: String,
    pub new_status: String,
    /// The CSS class of this run's verdict (`pass`, `fail`, ...).
    pub class: String,
    /// `worse`, `better` or empty.
    pub trend: String,
    #[serde(skip)]
    pub rank: f64,
    /// A margin changed to, from or between bounds: listed after the exact changes.
    #[serde(skip)]
    pub bounded: bool,
    #[serde(skip)]
    fraction: Option<f64>,
}

impl MarginChange {
    /// Whether the margin changed: an exact change above the noise, one that appeared or was
    /// lost, or a change to, from or between bounds.
    pub fn changed(&self) -> bool {
        self.rank > 0.0 || self.bounded
    }
}

/// One requirement id's margins over the cases both runs have.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RequirementMargins {
    pub id: String,
    pub metric: String,
    pub limit: String,
    pub severity: String,
    /// Cases judged by it in both runs.
    pub cases: usize,
    pub worse: usize,
    pub better: usize,
    /// Cases whose margin changed to, from or between bounds.
    pub bounded: usize,
    /// Cases whose margin appeared or was lost.
    pub appeared: usize,
    pub lost: usize,
    /// The worst margin with its unit and case, baseline and now (`-` without one; `≤ 10 m`
    /// when it is a bound).
    pub old_worst: String,
    pub old_worst_case: String,
    pub new_worst: String,
    pub new_worst_case: String,
    /// `lower` or `upper` when that worst margin is a bound, else empty.
    pub old_worst_bound: String,
    pub new_worst_bound: String,
    /// Change of the worst margin with its unit, and as a fraction of the limit.
    pub worst_change: String,
    pub worst_of_limit: String,
    /// The largest change of one case as a fraction of the limit, and its case.
    pub largest: String,
    pub largest_key: String,
    pub largest_case: String,
    /// `worse` or `better` by the worst margin, else empty.
    pub trend: String,
    #[serde(skip)]
    pub rank: f64,
}

/// The margins of the cases both runs have.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct Margins {
    /// Per requirement id, ranked.
    pub requirements: Vec<RequirementMargins>,
    /// The [`MAX_MARGINS`] largest changes of one case, ranked.
    pub changes: Vec<MarginChange>,
    /// Verdicts compared, and how many margins changed.
    pub compared: usize,
    pub changed: usize,
}

/// A verdict in the baseline and now, with the case id.
type VerdictPair<'a> = (&'a Verdict, &'a Verdict, &'a str);

/// The margin of a verdict with its unit (`≤ 10 m` when it is a bound, the requirement
/// table's marker), or its status when it has none.
fn margin_text(v: &Verdict) -> String {
    v.margin.map_or_else(
        || v.status_text(),
        |m| match v.margin_bound() {
            Some(b) => format!("{} {}", b.symbol(), quantity(m, v.unit)),
            None => quantity(m, v.unit),
        },
    )
}

/// `lower` / `upper` when the margin of `v` is a bound, else empty (the CSS class suffix).
fn bound_class(v: &Verdict) -> String {
    match (v.margin, v.margin_bound()) {
        (Some(_), Some(b)) => b.as_str().to_string(),
        _ => String::new(),
    }
}

/// Whether the margin of `v` is a bound (the value of a run that ended early).
fn is_bound(v: &Verdict) -> bool {
    v.margin.is_some()
        && matches!(
            v.margin_bound(),
            Some(EarlyValue::Lower | EarlyValue::Upper)
        )
}

/// One case's margin change, with `fallback` the size when the limit has none.
fn change(case: &str, o: &Verdict, n: &Verdict, fallback: f64) -> MarginChange {
    let unit = n.unit.symbol();
    let mut c = MarginChange {
        case: case.to_string(),
        requirement: n.id.clone(),
        metric: n.metric.clone(),
        severity: n.severity_text(),
        old_margin: margin_text(o),
        new_margin: margin_text(n),
        old_bound: bound_class(o),
        new_bound: bound_class(n),
        change: "-".into(),
        of_limit: "-".into(),
        of_limit_key: String::new(),
        old_status: o.status_text(),
        new_status: n.status_text(),
        class: n.class().to_string(),
        trend: String::new(),
        rank: 0.0,
        bounded: false,
        fraction: None,
    };
    let size = n.limit.or(o.limit).as_ref().and_then(limit_size);
    let noise = NOISE * size.unwrap_or(fallback);
    match (o.margin, n.margin) {
        // A bound's change is not ranked as if exact (module doc); an unchanged bound falls
        // through to no change.
        (Some(a), Some(b))
            if (is_bound(o) || is_bound(n))
                && ((b - a).abs() > noise || c.old_bound != c.new_bound) =>
        {
            c.bounded = true;
            c.change = "bound".into();
            c.of_limit = "bound".into();
        }
        (Some(_), Some(_)) if is_bound(o) || is_bound(n) => {}
        (Some(a), Some(b)) if (b - a).abs() > noise => {
            let d = b - a;
            c.change = signed(d, unit);
            c.trend = if d < 0.0 { "worse" } else { "better" }.into();
            let f = d / size.unwrap_or(fallback);
            if f.is_finite() {
                c.rank = f.abs();
                c.fraction = Some(f);
                c.of_limit = match size {
                    Some(_) => percent(f),
                    None => format!("{} of the largest value", percent(f)),
                };
                c.of_limit_key = format!("{f:e}");
            }
        }
        (Some(_), None) | (None, Some(_)) => {
            c.rank = f64::INFINITY;
            c.of_limit = if n.margin.is_some() {
                "margin appeared"
            } else {
                "margin lost"
            }
            .into();
            c.of_limit_key = "Infinity".into();
            c.trend = if n.margin.is_some() {
                "better"
            } else {
                "worse"
            }
            .into();
        }
        _ => {}
    }
    c
}

/// The largest |value| of requirement `id`'s metric in the pairs.
fn value_scale(pairs: &[(&CaseRecord, &CaseRecord)], id: &str) -> f64 {
    pairs
        .iter()
        .flat_map(|(o, n)| o.verdicts.iter().chain(&n.verdicts))
        .filter(|v| v.id == id)
        .filter_map(|v| v.value)
        .fold(0.0, |s, x| s.max(x.abs()))
}

/// The margins of the pairs (old, new) of records of one case, in the new run's case order.
pub fn margins(pairs: &[(&CaseRecord, &CaseRecord)]) -> Margins {
    let mut out = Margins::default();
    // Per requirement id in order of first appearance: the verdict pairs and changes.
    let mut by_id: Vec<(String, Vec<VerdictPair>, Vec<MarginChange>)> = Vec::new();
    for (o, n) in pairs {
        for v in &n.verdicts {
            let Some(ov) = o.verdicts.iter().find(|x| x.id == v.id) else {
                continue;
            };
            let at = match by_id.iter().position(|(id, ..)| *id == v.id) {
                Some(i) => i,
                None => {
                    by_id.push((v.id.clone(), Vec::new(), Vec::new()));
                    by_id.len() - 1
                }
            };
            by_id[at].1.push((ov, v, n.id.as_str()));
        }
    }
    for (id, verdicts, changes) in &mut by_id {
        let fallback = value_scale(pairs, id);
        for (o, n, case) in verdicts.iter() {
            out.compared += 1;
            let c = change(case, o, n, fallback);
            if c.changed() {
                out.changed += 1;
            }
            changes.push(c);
        }
        out.requirements
            .push(requirement(verdicts, changes, fallback));
    }
    out.requirements.sort_by(|a, b| b.rank.total_cmp(&a.rank));
    out.changes = by_id
        .into_iter()
        .flat_map(|(_, _, changes)| changes)
        .filter(MarginChange::changed)
        .collect();
    // Stable: equal ranks stay in case order.
    let position: HashMap<&str, usize> = pairs
        .iter()
        .enumerate()
        .map(|(i, (_, n))| (n.id.as_str(), i))
        .collect();
    let index = |case: &str| position.get(case).copied();
    out.changes.sort_by(|a, b| {
        a.bounded
            .cmp(&b.bounded)
            .then_with(|| b.rank.total_cmp(&a.rank))
            .then_with(|| index(&a.case).cmp(&index(&b.case)))
    });
    out.changes.truncate(MAX_MARGINS);
    out
}

/// The roll-up of one requirement id from its verdict pairs (old, new, case) and the changes
/// made of them, in the same order.
fn requirement(
    verdicts: &[VerdictPair],
    changes: &[MarginChange],
    fallback: f64,
) -> RequirementMargins {
    let (_, first, _) = verdicts[0];
    let unit = first.unit;
    let worst = |now: bool| {
        verdicts
            .iter()
            .map(|&(o, n, case)| (if now { n } else { o }, case))
            .filter_map(|(v, case)| Some((v.margin?, v, case)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    };
    let (old_worst, new_worst) = (worst(false), worst(true));
    let text = |w: Option<(f64, &Verdict, &str)>| {
        w.map_or(("-".to_string(), String::new()), |(_, v, case)| {
            (margin_text(v), case.to_string())
        })
    };
    let bound_of =
        |w: Option<(f64, &Verdict, &str)>| w.map_or(String::new(), |(_, v, _)| bound_class(v));
    let mut r = RequirementMargins {
        id: first.id.clone(),
        metric: first.metric.clone(),
        limit: first.limit_text.clone(),
        severity: first.severity_text(),
        cases: verdicts.len(),
        worse: changes.iter().filter(|c| c.trend == "worse").count(),
        better: changes.iter().filter(|c| c.trend == "better").count(),
        bounded: changes.iter().filter(|c| c.bounded).count(),
        appeared: changes
            .iter()
            .filter(|c| c.of_limit == "margin appeared")
            .count(),
        lost: changes
            .iter()
            .filter(|c| c.of_limit == "margin lost")
            .count(),
        old_worst: text(old_worst).0,
        old_worst_case: text(old_worst).1,
        new_worst: text(new_worst).0,
        new_worst_case: text(new_worst).1,
        old_worst_bound: bound_of(old_worst),
        new_worst_bound: bound_of(new_worst),
        worst_change: "-".into(),
        worst_of_limit: "-".into(),
        largest: "-".into(),
        largest_key: String::new(),
        largest_case: String::new(),
        trend: String::new(),
        rank: 0.0,
    };
    let size = |v: &Verdict| v.limit.as_ref().and_then(limit_size);
    if let (Some((a, ov, _)), Some((b, v, _))) = (old_worst, new_worst)
        && (is_bound(ov) || is_bound(v))
    {
        // a worst margin that is a bound has no exact change (module doc)
        if (b - a).abs() > NOISE * size(v).unwrap_or(fallback)
            || r.old_worst_bound != r.new_worst_bound
        {
            r.worst_change = "bound".into();
        }
    } else if let (Some((a, _, _)), Some((b, v, _))) = (old_worst, new_worst)
        && (b - a).abs() > NOISE * size(v).unwrap_or(fallback)
    {
        let d = b - a;
        r.worst_change = signed(d, unit.symbol());
        r.trend = if d < 0.0 { "worse" } else { "better" }.into();
        let size = size(v);
        let f = d / size.unwrap_or(fallback);
        if f.is_finite() {
            r.worst_of_limit = match size {
                Some(_) => percent(f),
                None => format!("{} of the largest value", percent(f)),
            };
        }
    }
    // The first of the largest: changes are in case order.
    if let Some(c) = changes
        .iter()
        .filter(|c| c.rank > 0.0)
        .reduce(|a, b| if b.rank > a.rank { b } else { a })
    {
        r.rank = c.rank;
        r.largest = c.of_limit.clone();
        r.largest_key = c.of_limit_key.clone();
        r.largest_case = c.case.clone();
        if c.fraction.is_none() {
            r.largest_key = "Infinity".into();
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// A case with one verdict per (requirement, metric, value, limit <= x).
    fn case(id: &str, verdicts: &[(&str, &str, Option<f64>, f64)]) -> CaseRecord {
        let verdicts: Vec<_> = verdicts
            .iter()
            .map(|&(req, metric, value, limit)| {
                let pass = value.is_some_and(|x| x <= limit);
                json!({"id": req, "metric": metric, "unit": "m", "value": value,
                    "limit": {"op": "<=", "value": limit}, "limit_text": format!("<= {limit} m"),
                    "margin": value.map(|x| limit - x),
                    "status": if pass { "pass" } else if value.is_none() { "not_reached" } else { "fail" },
                    "severity": "required"})
            })
            .collect();
        serde_json::from_value(json!({"id": id, "index": 0, "manoeuvre": "m",
            "outcome": {"kind": "completed"}, "verdicts": verdicts}))
        .unwrap()
    }

    #[test]
    fn limits_have_a_size() {
        assert_eq!(limit_size(&Bound::AtMost { value: 310.0 }), Some(310.0));
        assert_eq!(limit_size(&Bound::AtLeast { value: -4.0 }), Some(4.0));
        assert_eq!(
            limit_size(&Bound::Between {
                low: 10.0,
                high: 20.0
            }),
            Some(5.0)
        );
        assert_eq!(limit_size(&Bound::AtMost { value: 0.0 }), None);
    }

    #[test]
    fn margins_rank_by_their_change_as_a_fraction_of_the_limit() {
        // Tactical diameter 109 -> 125 m against 310 m (-5.2 % of the limit); depth error
        // 0.1 -> 0.2 m against 3 m (-3.3 %): a far larger relative change of the value
        // (+100 %) but a smaller one of the limit. The advance is unchanged.
        let old = [
            case(
                "a",
                &[
                    ("TD", "tactical_diameter_m", Some(109.0), 310.0),
                    ("DE", "max_depth_error_m", Some(0.1), 3.0),
                    ("AD", "advance_m", Some(80.0), 279.0),
                ],
            ),
            case(
                "b",
                &[
                    ("TD", "tactical_diameter_m", Some(200.0), 310.0),
                    ("DE", "max_depth_error_m", Some(2.0), 3.0),
                ],
            ),
        ];
        let new = [
            case(
                "a",
                &[
                    ("TD", "tactical_diameter_m", Some(125.0), 310.0),
                    ("DE", "max_depth_error_m", Some(0.2), 3.0),
                    ("AD", "advance_m", Some(80.0), 279.0),
                ],
            ),
            case(
                "b",
                &[
                    ("TD", "tactical_diameter_m", Some(220.0), 310.0),
                    ("DE", "max_depth_error_m", None, 3.0),
                ],
            ),
        ];
        let pairs: Vec<_> = old.iter().zip(&new).collect();
        let m = margins(&pairs);
        assert_eq!((m.compared, m.changed), (5, 4));
        // The lost margin first, then by fraction of the limit.
        let order: Vec<(&str, &str)> = m
            .changes
            .iter()
            .map(|c| (c.requirement.as_str(), c.case.as_str()))
            .collect();
        assert_eq!(order, [("DE", "b"), ("TD", "b"), ("TD", "a"), ("DE", "a")]);
        assert_eq!(m.changes[0].of_limit, "margin lost");
        assert_eq!(m.changes[0].new_margin, "not reached");
        let td = &m.changes[2];
        assert_eq!(
            (td.old_margin.as_str(), td.new_margin.as_str()),
            ("201 m", "185 m")
        );
        assert_eq!(td.change, "-16 m");
        assert_eq!(td.of_limit, "-5.161 %");
        assert_eq!(td.trend, "worse");
        // Per requirement: DE (a lost margin) before TD; AD unchanged last.
        let ids: Vec<&str> = m.requirements.iter().map(|r| r.id.as_str()).collect();
        assert_eq!(ids, ["DE", "TD", "AD"]);
        let td = &m.requirements[1];
        assert_eq!(
            (td.old_worst.as_str(), td.old_worst_case.as_str()),
            ("110 m", "b")
        );
        assert_eq!(
            (td.new_worst.as_str(), td.new_worst_case.as_str()),
            ("90 m", "b")
        );
        assert_eq!(td.worst_change, "-20 m");
        assert_eq!(td.worst_of_limit, "-6.452 %");
        assert_eq!(
            (td.largest.as_str(), td.largest_case.as_str()),
            ("-6.452 %", "b")
        );
        assert_eq!((td.worse, td.better, td.cases), (2, 0, 2));
        assert_eq!(m.requirements[0].lost, 1);
        assert_eq!(m.requirements[2].largest, "-");
    }

    /// `c` with its first verdict made a lower bound of a run that hit the depth limit at 30 s.
    fn bounded(mut c: CaseRecord) -> CaseRecord {
        let v = &mut c.verdicts[0];
        v.bound = Some(EarlyValue::Lower);
        v.ended = Some(crate::campaign::outcome::CaseOutcome::DepthLimit { t: 30.0 });
        v.status = crate::campaign::requirement::Status::NotReached;
        c
    }

    #[test]
    fn a_bound_margin_is_marked_and_ranked_after_every_exact_change() {
        // Depth change <= 60 m. Case a: 76 m exact, then at least 50 m (the run reached the
        // depth limit): its margin is at most 10 m, a change the review cannot rank. Case b:
        // 20 -> 30 m exact, a smaller change that still leads. Case c: a bound both times,
        // unchanged.
        let old = [
            case("a", &[("DC", "max_depth_change_m", Some(76.0), 60.0)]),
            case("b", &[("DC", "max_depth_change_m", Some(20.0), 60.0)]),
            bounded(case("c", &[("DC", "max_depth_change_m", Some(40.0), 60.0)])),
        ];
        let new = [
            bounded(case("a", &[("DC", "max_depth_change_m", Some(50.0), 60.0)])),
            case("b", &[("DC", "max_depth_change_m", Some(30.0), 60.0)]),
            bounded(case("c", &[("DC", "max_depth_change_m", Some(40.0), 60.0)])),
        ];
        let pairs: Vec<_> = old.iter().zip(&new).collect();
        let m = margins(&pairs);
        assert_eq!((m.compared, m.changed), (3, 2));
        let order: Vec<&str> = m.changes.iter().map(|c| c.case.as_str()).collect();
        assert_eq!(order, ["b", "a"], "the bound after the exact change");
        let a = &m.changes[1];
        assert_eq!(
            (a.old_margin.as_str(), a.new_margin.as_str()),
            ("-16 m", "≤ 10 m")
        );
        assert_eq!((a.old_bound.as_str(), a.new_bound.as_str()), ("", "upper"));
        assert_eq!((a.change.as_str(), a.of_limit.as_str()), ("bound", "bound"));
        assert_eq!(a.trend, "", "no trend on a bound");
        assert_eq!(m.changes[0].change, "-10 m");
        // Per requirement: the worst is a's both times, now a bound: no exact change.
        let r = &m.requirements[0];
        assert_eq!(
            (r.old_worst.as_str(), r.new_worst.as_str()),
            ("-16 m", "≤ 10 m")
        );
        assert_eq!(r.new_worst_bound, "upper");
        assert_eq!(r.old_worst_bound, "");
        assert_eq!(
            (r.worst_change.as_str(), r.worst_of_limit.as_str()),
            ("bound", "-")
        );
        assert_eq!((r.worse, r.better, r.bounded), (1, 0, 1));
        assert_eq!(r.largest_case, "b", "the largest exact change");
    }

    #[test]
    fn a_zero_limit_is_measured_against_the_largest_value() {
        let old = case("a", &[("Z", "x_m", Some(-4.0), 0.0)]);
        let new = case("a", &[("Z", "x_m", Some(-3.0), 0.0)]);
        let m = margins(&[(&old, &new)]);
        assert_eq!(m.changes[0].change, "-1 m");
        assert_eq!(m.changes[0].of_limit, "-25 % of the largest value");
    }
}
