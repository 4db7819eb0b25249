//! The numeric metric deltas of the design iteration, and the near-zero rule every relative
//! change of the section follows.
//!
//! - **Scale of a metric**: the largest |value| the metric has in any case of either run that
//!   both runs have, or the largest |limit| of a requirement on it, and never less than the
//!   floor of its unit ([`unit_floor`]: 1 m, 1 deg, 1 s, 0.1 m/s, ...; none when
//!   dimensionless), the smallest size a manoeuvring review reads in that unit. Without the
//!   floor a metric that is tiny in every case (a final depth change of 0.04 mm after a turn)
//!   would be its own scale, and its noise would lead the list.
//! - **Unchanged**: a change of at most [`NOISE`] of the scale (rounding, not the design).
//! - **Ranking**: by |change| / scale, largest first (a value that appeared or vanished,
//!   reached / not reached, first). A 16 m growth of a 300 m tactical diameter outranks a
//!   0.4 m change of a final depth change whose cases range to 50 m, whatever their ratios to
//!   the baseline values.
//! - **Near zero** ([`relative`]): the relative change (new - old) / |old| is shown only when
//!   |old| is at least [`NEAR_ZERO`] of the scale (and not 0). Otherwise the baseline value is
//!   near zero for that metric, the ratio says nothing (a final depth change of 0.05 m that
//!   becomes -0.36 m is "-815 %"), and only the absolute change, with its unit, is shown.
//! - **Bounds**: a value of a run that ended early that is a bound ([`CaseRecord::metric_bound`])
//!   reads with the requirement table's marker (`≥ 50 m`) and CSS class; one the early end made
//!   meaningless reads `not reached`. A change to, from or between bounds is not ranked as if
//!   exact: it reads `bound` (no signed change, no relative change, no fraction of the scale)
//!   and is listed after every exact change, so a difference the early end made neither leads
//!   the list nor hides among the unchanged.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::campaign::limit::Unit;
use crate::campaign::record::CaseRecord;
use crate::metrics::{EarlyValue, MetricValue};
use crate::report::record::{VerdictView, num};

/// Most metric deltas listed (the count of all is shown).
pub const MAX_DELTAS: usize = 60;

/// A baseline value smaller than this fraction of its metric's scale is near zero: its
/// relative change is not shown.
pub const NEAR_ZERO: f64 = 0.1;

/// A change of at most this fraction of the scale is rounding: the value is unchanged.
pub const NOISE: f64 = 1e-9;

/// The smallest size a manoeuvring review reads in `unit`: a metric's scale is never below it
/// (0 when dimensionless: no floor).
pub fn unit_floor(unit: Unit) -> f64 {
    match unit {
        Unit::Metre | Unit::Degree | Unit::Second | Unit::Rpm | Unit::KiloNewtonMetre => 1.0,
        Unit::Kilogram => 1.0,
        Unit::Knot | Unit::MetrePerSecond | Unit::Percent => 0.1,
        Unit::CubicMetre => 0.01,
        Unit::Dimensionless => 0.0,
    }
}

/// The relative change (new - old) / |old|, or `None` when `old` is near zero against `scale`
/// (|old| < [`NEAR_ZERO`] x scale, or old = 0) or a value is not finite.
pub fn relative(old: f64, new: f64, scale: f64) -> Option<f64> {
    let r = (new - old) / old.abs();
    (old != 0.0 && old.abs() >= NEAR_ZERO * scale && r.is_finite()).then_some(r)
}

/// A fraction as a signed percentage: `+16.61 %`, `-20 %`, `0 %`.
pub fn percent(f: f64) -> String {
    signed(100.0 * f, "%")
}

/// `x` with its sign and unit (`+16.1 m`, `-0.41 m`, `+0.2` when dimensionless).
pub fn signed(x: f64, unit: &str) -> String {
    let sign = if x > 0.0 { "+" } else { "" };
    match unit {
        "" | "-" => format!("{sign}{}", num(x)),
        u => format!("{sign}{} {u}", num(x)),
    }
}

/// `x` with its unit (`109 m`; no unit when dimensionless).
pub fn quantity(x: f64, unit: Unit) -> String {
    match unit {
        Unit::Dimensionless => num(x),
        u => format!("{} {u}", num(x)),
    }
}

/// The change of one metric of one case.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MetricDelta {
    pub case: String,
    pub metric: String,
    /// The values with their unit, `not reached` when they were not, `≥ 50 m` for a bound.
    pub old: String,
    pub new: String,
    /// `lower` or `upper` when the value is a bound (the CSS class `bound-...` of its cell),
    /// else empty.
    pub old_bound: String,
    pub new_bound: String,
    /// The change with its unit, `-` when a value is missing.
    pub delta: String,
    /// The relative change (`+16.61 %`), `near 0` under the near-zero rule, `-` when a value
    /// is missing.
    pub relative: String,
    /// The signed relative change as a sort key (empty when not shown).
    pub relative_key: String,
    /// The change as a fraction of the metric's scale (`+5.2 %`), `reached / not reached`.
    pub of_scale: String,
    /// The signed change / scale as the table's sort key (`Infinity` when a value appeared or
    /// vanished).
    pub of_scale_key: String,
    /// |change| / scale: the rank (infinite when a value appeared or vanished).
    #[serde(skip)]
    pub rank: f64,
    /// A value changed to, from or between bounds: listed after the exact changes.
    #[serde(skip)]
    pub bounded: bool,
}

impl MetricDelta {
    /// Whether the value changed: exactly, reached / not reached, or to or from a bound.
    pub fn changed(&self) -> bool {
        self.rank > 0.0 || self.bounded
    }
}

/// The metric deltas of the cases both runs have.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct MetricDeltas {
    /// The [`MAX_DELTAS`] largest changes, ranked.
    pub deltas: Vec<MetricDelta>,
    /// Numeric (or not reached) metric values compared, and how many of them changed.
    pub compared: usize,
    pub changed: usize,
}

/// A numeric metric value: `Some(None)` not reached, `Some(Some(x))` a number, `None` another
/// kind (text, list, flag), which is not compared.
fn scalar(v: &MetricValue) -> Option<Option<f64>> {
    match v {
        MetricValue::NotReached => Some(None),
        MetricValue::Number(x) if x.is_finite() => Some(Some(*x)),
        _ => None,
    }
}

/// The scale of each metric over the pairs (old, new) of records ([module doc](self)).
pub fn scales(pairs: &[(&CaseRecord, &CaseRecord)]) -> BTreeMap<String, f64> {
    let mut scales: BTreeMap<String, f64> = BTreeMap::new();
    let mut widen = |name: &str, x: f64| {
        if x.is_finite() {
            let s = scales
                .entry(name.to_string())
                .or_insert_with(|| unit_floor(Unit::of_metric(name)));
            *s = s.max(x.abs());
        }
    };
    for (o, n) in pairs {
        for c in [o, n] {
            for (name, v) in c.metrics.iter() {
                if let Some(Some(x)) = scalar(v) {
                    widen(name, x);
                }
            }
            for v in &c.verdicts {
                for x in v.limit_values() {
                    widen(&v.metric, x);
                }
            }
        }
    }
    scales
}

/// The metric deltas of the pairs (old, new) of records of one case, in the new run's case
/// order.
pub fn metric_deltas(pairs: &[(&CaseRecord, &CaseRecord)]) -> MetricDeltas {
    let scales = scales(pairs);
    let mut out = MetricDeltas::default();
    for (o, n) in pairs {
        for (name, nv) in n.metrics.iter() {
            let Some(ov) = o.metrics.get(name) else {
                continue;
            };
            let scale = scales.get(name).copied().unwrap_or(0.0);
            let old = (ov, o.metric_bound(name));
            let new = (nv, n.metric_bound(name));
            if let Some(d) = delta(&n.id, name, old, new, scale) {
                out.compared += 1;
                if d.changed() {
                    out.changed += 1;
                    out.deltas.push(d);
                }
            }
        }
    }
    out.deltas.sort_by(|a, b| {
        a.bounded
            .cmp(&b.bounded)
            .then_with(|| b.rank.total_cmp(&a.rank))
            .then_with(|| a.case.cmp(&b.case))
            .then_with(|| a.metric.cmp(&b.metric))
    });
    out.deltas.truncate(MAX_DELTAS);
    out
}

/// A metric value and what it is when its run ended early ([`CaseRecord::metric_bound`]).
type Early<'a> = (&'a MetricValue, Option<EarlyValue>);

/// The number of a numeric metric as the deltas read it: `Some(None)` when not reached (also a
/// number a run that ended early made meaningless), with its bound (`Lower`, `Upper`) if it is
/// one; `None` for another kind.
fn early_scalar((v, b): Early) -> Option<(Option<f64>, Option<EarlyValue>)> {
    Some(match (scalar(v)?, b) {
        (Some(_), Some(EarlyValue::NotReached)) | (None, _) => (None, None),
        (x, b) => (x, b),
    })
}

/// The delta of a numeric (or not reached) metric whose scale is `scale`; `None` for other
/// kinds.
fn delta(case: &str, metric: &str, old: Early, new: Early, scale: f64) -> Option<MetricDelta> {
    let unit = Unit::of_metric(metric);
    let text = |v: Option<f64>, b: Option<EarlyValue>| match (v, b) {
        (None, _) => "not reached".to_string(),
        (Some(x), Some(b)) => format!("{} {}", b.symbol(), quantity(x, unit)),
        (Some(x), None) => quantity(x, unit),
    };
    let ((o, ob), (n, nb)) = (early_scalar(old)?, early_scalar(new)?);
    let class = |b: Option<EarlyValue>| b.map_or(String::new(), |b| b.as_str().to_string());
    let mut d = MetricDelta {
        case: case.to_string(),
        metric: metric.to_string(),
        old: text(o, ob),
        new: text(n, nb),
        old_bound: class(ob),
        new_bound: class(nb),
        delta: "-".into(),
        relative: "-".into(),
        relative_key: String::new(),
        of_scale: "-".into(),
        of_scale_key: String::new(),
        rank: 0.0,
        bounded: false,
    };
    match (o, n) {
        // A bound's change is not ranked as if exact (module doc).
        (Some(o), Some(n))
            if (ob.is_some() || nb.is_some()) && ((n - o).abs() > NOISE * scale || ob != nb) =>
        {
            d.bounded = true;
            d.delta = "bound".into();
            d.of_scale = "bound".into();
        }
        (Some(o), Some(n)) if (n - o).abs() > NOISE * scale => {
            let change = n - o;
            d.delta = signed(change, unit.symbol());
            // A change is not 0 only when a value is not, so the scale is positive.
            let of_scale = change / scale;
            d.rank = of_scale.abs();
            d.of_scale = percent(of_scale);
            d.of_scale_key = format!("{of_scale:e}");
            match relative(o, n, scale) {
                Some(r) => {
                    d.relative = percent(r);
                    d.relative_key = format!("{r:e}");
                }
                None => d.relative = "near 0".into(),
            }
        }
        (Some(_), None) | (None, Some(_)) => {
            d.rank = f64::INFINITY;
            d.of_scale = "reached / not reached".into();
            d.of_scale_key = "Infinity".into();
        }
        _ => {}
    }
    Some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn case(id: &str, metrics: serde_json::Value) -> CaseRecord {
        serde_json::from_value(json!({"id": id, "index": 0, "manoeuvre": "m",
            "outcome": {"kind": "completed"}, "metrics": metrics}))
        .unwrap()
    }

    #[test]
    fn near_zero_baselines_get_no_relative_change() {
        // Scale 50 m: 0.05 m is near zero, 10 m is not.
        assert_eq!(relative(0.05, -0.36, 50.0), None);
        assert_eq!(relative(0.0, 1.0, 0.0), None);
        assert_eq!(relative(10.0, 12.0, 50.0), Some(0.2));
        // Negative baselines: the change relative to the size of the old value.
        assert_eq!(relative(-10.0, -12.0, 50.0), Some(-0.2));
        // At the threshold itself the relative change is shown.
        assert_eq!(relative(5.0, 6.0, 50.0), Some(0.2));
        assert_eq!(relative(4.999, 6.0, 50.0), None);
        assert_eq!(relative(1.0, 2.0, f64::NAN), None);
    }

    #[test]
    fn deltas_rank_by_the_change_against_the_metric_scale() {
        // The final depth change swings from 0.05 m to -0.36 m (-815 % of its baseline) in a
        // metric whose cases range to 50 m; the tactical diameter grows 109 -> 125 m (+14.7 %)
        // and leads.
        let old = [
            case(
                "a",
                json!({"final_depth_change_m": 0.05, "tactical_diameter_m": 109.0}),
            ),
            case(
                "b",
                json!({"final_depth_change_m": 50.0, "tactical_diameter_m": 300.0,
                    "advance_m": null}),
            ),
        ];
        let new = [
            case(
                "a",
                json!({"final_depth_change_m": -0.36, "tactical_diameter_m": 125.0}),
            ),
            case(
                "b",
                json!({"final_depth_change_m": 50.0, "tactical_diameter_m": 300.0,
                    "advance_m": 90.0}),
            ),
        ];
        let pairs: Vec<_> = old.iter().zip(&new).collect();
        let d = metric_deltas(&pairs);
        assert_eq!((d.compared, d.changed), (5, 3));
        // A value that appeared first, then the tactical diameter, then the depth change.
        assert_eq!(d.deltas[0].metric, "advance_m");
        assert_eq!(d.deltas[0].of_scale, "reached / not reached");
        assert_eq!(d.deltas[1].metric, "tactical_diameter_m");
        assert_eq!(d.deltas[1].delta, "+16 m");
        assert_eq!(d.deltas[1].relative, "+14.68 %");
        assert_eq!(d.deltas[1].of_scale, "+5.333 %");
        let depth = &d.deltas[2];
        assert_eq!(depth.metric, "final_depth_change_m");
        assert_eq!(depth.delta, "-0.41 m");
        assert_eq!(depth.relative, "near 0");
        assert_eq!(depth.relative_key, "");
        assert_eq!(
            (depth.old.as_str(), depth.new.as_str()),
            ("0.05 m", "-0.36 m")
        );
    }

    #[test]
    fn a_metric_tiny_in_every_case_is_near_zero_and_ranks_last() {
        // 0.04 mm depth changes after turns: the 1 m floor is the scale, not 0.05 mm; a heading
        // error that changed by rounding only is unchanged.
        let old = case(
            "a",
            json!({"final_depth_change_m": -3.605e-5, "advance_m": 100.0, "heading_deg": 90.0}),
        );
        let new = case(
            "a",
            json!({"final_depth_change_m": -4.764e-5, "advance_m": 101.0,
                "heading_deg": 90.0 + 1e-12}),
        );
        let d = metric_deltas(&[(&old, &new)]);
        assert_eq!((d.compared, d.changed), (3, 2));
        assert_eq!(d.deltas[0].metric, "advance_m");
        assert_eq!(d.deltas[1].metric, "final_depth_change_m");
        assert_eq!(d.deltas[1].relative, "near 0");
        assert_eq!(d.deltas[1].delta, "-1.159e-5 m");
        assert_eq!(unit_floor(Unit::Dimensionless), 0.0);
    }

    #[test]
    fn a_bound_reads_with_its_marker_and_ranks_after_every_exact_change() {
        // a: 76 m, then at least 50 m (the depth limit stopped it); its final depth is a number
        // the early end made meaningless: not reached. b: 20 -> 21 m exact, a smaller change.
        let old = [
            case(
                "a",
                json!({"max_depth_change_m": 76.0, "final_depth_m": 230.0}),
            ),
            case("b", json!({"max_depth_change_m": 20.0})),
        ];
        let mut new = [
            case(
                "a",
                json!({"max_depth_change_m": 50.0, "final_depth_m": 300.0}),
            ),
            case("b", json!({"max_depth_change_m": 21.0})),
        ];
        new[0].bounds = [
            ("max_depth_change_m".to_string(), EarlyValue::Lower),
            ("final_depth_m".to_string(), EarlyValue::NotReached),
        ]
        .into_iter()
        .collect();
        let pairs: Vec<_> = old.iter().zip(&new).collect();
        let d = metric_deltas(&pairs);
        assert_eq!((d.compared, d.changed), (3, 3));
        let order: Vec<(&str, &str)> = d
            .deltas
            .iter()
            .map(|x| (x.case.as_str(), x.metric.as_str()))
            .collect();
        assert_eq!(
            order,
            [
                ("a", "final_depth_m"),
                ("b", "max_depth_change_m"),
                ("a", "max_depth_change_m"),
            ]
        );
        assert_eq!(d.deltas[0].new, "not reached");
        assert_eq!(d.deltas[0].of_scale, "reached / not reached");
        let a = &d.deltas[2];
        assert_eq!((a.old.as_str(), a.new.as_str()), ("76 m", "≥ 50 m"));
        assert_eq!((a.old_bound.as_str(), a.new_bound.as_str()), ("", "lower"));
        assert_eq!(
            (a.delta.as_str(), a.relative.as_str(), a.of_scale.as_str()),
            ("bound", "-", "bound")
        );
        assert_eq!(d.deltas[1].delta, "+1 m");
    }

    #[test]
    fn a_limit_widens_the_scale() {
        // Every heel is small, but the limit is 15 deg: 0.5 -> 1 deg is near zero.
        let mut old = case("a", json!({"max_heel_deg": 0.5}));
        let new = case("a", json!({"max_heel_deg": 1.0}));
        old.verdicts = vec![
            serde_json::from_value(json!({"id": "R", "metric": "max_heel_deg", "unit": "deg",
                "value": 0.5, "limit": {"op": "<=", "value": 15.0}, "limit_text": "<= 15 deg",
                "margin": 14.5, "status": "pass", "severity": "advisory"}))
            .unwrap(),
        ];
        let d = metric_deltas(&[(&old, &new)]);
        assert_eq!(d.deltas[0].relative, "near 0");
        assert_eq!(d.deltas[0].of_scale, "+3.333 %");
    }
}
