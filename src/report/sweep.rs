//! Swept manoeuvres: which parameters were swept, and the sweep figures: each required metric
//! against the primary swept value (speed when it is swept, else a deflection, else the
//! first), one series per combination of the other swept values (at most [`MAX_SERIES`]), with the requirement limit and the failing
//! points marked.

use std::cmp::Ordering;

use serde_json::Value;

use super::digest::{CaseDigest, ManoeuvreDigest, PlottedRequirement};
use super::figures::{Figure, SWEEP_H, diamonds, render, span};
use super::record::{CaseRecord, axis_label, param_label, param_text, split_unit};
use crate::campaign::limit::Unit;
use crate::campaign::requirement::Status;
use crate::metrics::EarlyValue;
use crate::plot::{LimitLine, LineChart, LineStyle, PALETTE, Series};

/// The legend text of a case in a sweep: its swept values, or its id when nothing is swept.
pub fn case_label(case: &CaseRecord, swept: &[String]) -> String {
    let parts: Vec<String> = swept
        .iter()
        .filter_map(|k| case.params.get(k).map(|v| param_label(k, v)))
        .collect();
    if parts.is_empty() {
        case.id.clone()
    } else {
        parts.join(", ")
    }
}

fn cmp_values(a: &Value, b: &Value) -> Ordering {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        _ => a.to_string().cmp(&b.to_string()),
    }
}

/// Most series on one sweep plot (one per combination of the other swept values); more are
/// thinned out evenly.
pub const MAX_SERIES: usize = 8;

/// One case on a sweep plot.
#[derive(Debug, Clone, Copy)]
struct Point {
    /// The primary swept value.
    x: f64,
    /// The metric (NaN: not reached).
    value: f64,
    /// Failed or not reached.
    failed: bool,
    /// The limit of the case, when it evaluated.
    limit: Option<f64>,
    /// `value` is a bound (the run ended early): drawn as an open triangle pointing the way
    /// the full run's value may lie, and never joined by the sweep line.
    bound: Option<EarlyValue>,
}

/// The sweep figures of a manoeuvre's cases: one per requirement.
pub fn sweep_figures(m: &ManoeuvreDigest, swept: &[String]) -> Vec<Result<Figure, String>> {
    let Some(x_key) = swept.first() else {
        return Vec::new();
    };
    let others = &swept[1..];
    let cases = &m.cases;
    let group_of = |c: &CaseDigest| -> Vec<Value> {
        others
            .iter()
            .map(|k| m.param(c, k).cloned().unwrap_or(Value::Null))
            .collect()
    };
    let mut groups: Vec<Vec<Value>> = Vec::new();
    for c in cases {
        let g = group_of(c);
        if !groups.contains(&g) {
            groups.push(g);
        }
    }
    groups.sort_by(|a, b| {
        a.iter()
            .zip(b)
            .map(|(x, y)| cmp_values(x, y))
            .find(|o| o.is_ne())
            .unwrap_or(Ordering::Equal)
    });
    let total_groups = groups.len();
    if total_groups > MAX_SERIES {
        // Evenly spaced over the sorted groups, first and last included.
        groups = (0..MAX_SERIES)
            .map(|i| {
                groups[(i * (total_groups - 1) + (MAX_SERIES - 1) / 2) / (MAX_SERIES - 1)].clone()
            })
            .collect();
    }
    // The requirements in order of first appearance.
    m.plotted
        .iter()
        .enumerate()
        .map(|(at, req)| {
            // The points of each group, sorted by x.
            let rows: Vec<Vec<Point>> = groups
                .iter()
                .map(|g| {
                    let mut r: Vec<Point> = cases
                        .iter()
                        .filter(|c| &group_of(c) == g)
                        .filter_map(|c| {
                            let v = c.verdicts.iter().find(|v| v.req == at)?;
                            Some(Point {
                                x: m.param(c, x_key)
                                    .and_then(Value::as_f64)
                                    .unwrap_or(f64::NAN),
                                value: v.value.unwrap_or(f64::NAN),
                                failed: v.status != Status::Pass,
                                limit: v.limit,
                                bound: v.bound,
                            })
                        })
                        .collect();
                    r.sort_by(|a, b| a.x.total_cmp(&b.x));
                    r
                })
                .collect();
            let names: Vec<String> = groups
                .iter()
                .map(|g| {
                    if others.is_empty() {
                        req.metric.clone()
                    } else {
                        let parts: Vec<String> = others
                            .iter()
                            .zip(g)
                            .map(|(k, v)| param_label(k, v))
                            .collect();
                        parts.join(", ")
                    }
                })
                .collect();
            let mut fig = sweep_figure(&m.name, req, x_key, others, &names, &rows);
            if let Ok(f) = &mut fig
                && total_groups > groups.len()
            {
                f.caption.push_str(&format!(
                    " {} of the {total_groups} combinations are drawn, evenly spaced.",
                    groups.len()
                ));
            }
            fig
        })
        .collect()
}

fn sweep_figure(
    manoeuvre: &str,
    req: &PlottedRequirement,
    x_key: &str,
    others: &[String],
    names: &[String],
    rows: &[Vec<Point>],
) -> Result<Figure, String> {
    let PlottedRequirement {
        id,
        metric,
        unit,
        limit_text,
    } = req;
    let unit = *unit;
    let y_label = if unit == Unit::Dimensionless {
        metric.replace('_', " ")
    } else {
        format!("{} [{unit}]", split_unit(metric).0.replace('_', " "))
    };
    let mut chart = LineChart::new(
        format!("{manoeuvre}: {id} {metric} against {}", axis_label(x_key)),
        axis_label(x_key),
        y_label,
    );
    let all = || rows.iter().flatten();
    let (x0, x1) = span(all().map(|p| p.x));
    let (y0, y1) = span(all().flat_map(|p| [p.value, p.limit.unwrap_or(f64::NAN)]));
    let half = (0.01 * (x1 - x0).max(1e-9), 0.02 * (y1 - y0).max(1e-9));
    for (k, (name, r)) in names.iter().zip(rows).enumerate() {
        // A bound is not a value of the curve: the line breaks there (as at a gap).
        let line: Vec<(f64, f64)> = r
            .iter()
            .map(|p| (p.x, if p.bound.is_some() { f64::NAN } else { p.value }))
            .collect();
        let marks: Vec<(f64, f64)> = line.iter().copied().filter(|p| p.1.is_finite()).collect();
        // Past the palette (black is kept for the failures), series are dashed.
        let style = if k >= PALETTE.len() - 1 {
            LineStyle::Dashed
        } else {
            LineStyle::Solid
        };
        let colour = k % (PALETTE.len() - 1);
        chart = chart
            .with_series(
                Series::new(name.clone(), line)
                    .with_colour(colour)
                    .with_style(style),
            )
            .with_series(Series::new("", diamonds(&marks, half)).with_colour(colour));
    }
    let failed: Vec<(f64, f64)> = all()
        .filter(|p| p.failed && p.value.is_finite())
        .map(|p| (p.x, p.value))
        .collect();
    if !failed.is_empty() {
        let big = (2.0 * half.0, 2.0 * half.1);
        chart = chart.with_series(Series::new("failed", diamonds(&failed, big)).with_colour(6));
    }
    let mut bounds = 0;
    for (b, name) in [
        (EarlyValue::Lower, "at least (the run ended early)"),
        (EarlyValue::Upper, "at most (the run ended early)"),
    ] {
        let at: Vec<(f64, f64)> = all()
            .filter(|p| p.bound == Some(b) && p.value.is_finite())
            .map(|p| (p.x, p.value))
            .collect();
        if !at.is_empty() {
            bounds += at.len();
            let size = (2.5 * half.0, 2.5 * half.1);
            chart = chart.with_series(Series::new(name, triangles(&at, size, b)).with_colour(6));
        }
    }
    let limits: Vec<(f64, f64)> = all().filter_map(|p| p.limit.map(|l| (p.x, l))).collect();
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    if let Some(&(_, l0)) = limits.first() {
        if limits.iter().all(|l| same(l.1, l0)) {
            chart
                .y_limits
                .push(LimitLine::new(l0, format!("{id} {limit_text}")));
        } else {
            // The limit depends on the case (e.g. on L/V): one dashed curve over x.
            let mut lim = limits;
            lim.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
            lim.dedup_by(|a, b| a.0 == b.0 && same(a.1, b.1));
            chart = chart.with_series(
                Series::new(format!("limit {limit_text}"), lim)
                    .with_colour(6)
                    .with_style(LineStyle::Dashed),
            );
        }
    }
    let mut caption = format!(
        "{id} ({metric}, limit {limit_text}) against {} for every case of the sweep",
        axis_label(x_key)
    );
    if !others.is_empty() {
        let keys: Vec<String> = others.iter().map(|k| axis_label(k)).collect();
        caption.push_str(&format!(", one series per {}", keys.join(" and ")));
    }
    if all().any(|p| p.failed) {
        caption.push_str("; black diamonds: failed or not reached");
    }
    if bounds > 0 {
        caption.push_str(&format!(
            "; {bounds} open triangle(s): the value of a run that ended early (surfaced, depth \
             limit), a bound pointing the way the full run's value lies, not joined by the line"
        ));
    }
    let missing = all().filter(|p| !p.value.is_finite()).count();
    if missing > 0 {
        caption.push_str(&format!(
            "; {missing} case(s) without a value (not reached) leave a gap"
        ));
    }
    caption.push('.');
    render(&chart, SWEEP_H, caption)
}

/// Open triangles at `at`, `half` wide and tall (x, y), pointing up for a lower bound (the
/// value lies at or above the point) and down for an upper one; each closed, with its
/// centroid on the point, and separated by a NaN (as [`diamonds`] are).
pub(super) fn triangles(at: &[(f64, f64)], half: (f64, f64), bound: EarlyValue) -> Vec<(f64, f64)> {
    let up = if bound == EarlyValue::Upper {
        -1.0
    } else {
        1.0
    };
    let mut out = Vec::with_capacity(at.len() * 5);
    for &(x, y) in at {
        let base = y - up * 0.5 * half.1;
        out.extend([
            (x - half.0, base),
            (x, y + up * half.1),
            (x + half.0, base),
            (x - half.0, base),
            (f64::NAN, f64::NAN),
        ]);
    }
    out
}

/// The fixed (not swept) parameters of a manoeuvre, as `key = value` text.
pub fn fixed_params(m: &ManoeuvreDigest, swept: &[String]) -> Vec<String> {
    m.first
        .iter()
        .filter(|(k, _)| !swept.contains(k))
        .map(|(k, v)| format!("{k} = {}", param_text(v)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn digest(cases: &[CaseRecord]) -> ManoeuvreDigest {
        let mut m = ManoeuvreDigest::new("turn");
        cases.iter().for_each(|c| m.add(c));
        m
    }

    fn case(i: usize, speed: f64, rudder: f64, margin: f64) -> CaseRecord {
        let v = json!({"index": i, "id": format!("c{i}"), "manoeuvre": "turn", "kind": "turning_circle",
            "params": {"speed_kn": speed, "rudder_deg": rudder, "depth_m": 100},
            "outcome": {"kind": "completed"},
            "verdicts": [{"id": "R1", "metric": "advance_m", "unit": "m", "value": 100.0 - margin,
                "limit": {"op": "<=", "value": 100.0}, "limit_text": "<= 100 m", "margin": margin,
                "status": if margin >= 0.0 { "pass" } else { "fail" }, "severity": "required"}]});
        serde_json::from_value(v).unwrap()
    }

    #[test]
    fn speed_is_the_primary_sweep_key() {
        let cs = [case(0, 4.0, -10.0, 5.0), case(1, 8.0, 10.0, 5.0)];
        let m = digest(&cs);
        assert_eq!(m.swept_keys(), ["speed_kn", "rudder_deg"]);
        assert_eq!(
            case_label(&cs[0], &m.swept_keys()),
            "speed 4 kn, rudder -10 deg"
        );
        assert_eq!(fixed_params(&m, &m.swept_keys()), ["depth_m = 100"]);
    }

    #[test]
    fn triangles_point_the_bound_s_way_with_their_centroid_on_the_point() {
        for (b, up) in [(EarlyValue::Lower, true), (EarlyValue::Upper, false)] {
            let t = triangles(&[(2.0, 5.0)], (1.0, 2.0), b);
            assert_eq!((t.len(), t[0]), (5, t[3]));
            assert!(t[4].0.is_nan());
            let (cx, cy) = (
                (t[0].0 + t[1].0 + t[2].0) / 3.0,
                (t[0].1 + t[1].1 + t[2].1) / 3.0,
            );
            assert!((cx - 2.0).abs() < 1e-12 && (cy - 5.0).abs() < 1e-12);
            assert_eq!(t[1].1 > 5.0, up, "{b:?}: the apex points the bound's way");
        }
    }

    #[test]
    fn a_bound_gets_a_triangle_and_no_line_through_it() {
        let mut cs = vec![
            case(0, 4.0, 0.0, 5.0),
            case(1, 8.0, 0.0, 4.0),
            case(2, 12.0, 0.0, 3.0),
        ];
        cs[1].verdicts[0].bound = Some(EarlyValue::Lower);
        let m = digest(&cs);
        let f = sweep_figures(&m, &m.swept_keys()).remove(0).unwrap();
        assert!(
            f.svg.contains("at least (the run ended early)"),
            "{}",
            f.svg
        );
        assert!(f.caption.contains("1 open triangle(s)"), "{}", f.caption);
        // without the bound the three points are one line; with it, none joins them
        let joined = |svg: &str| {
            svg.split("<polyline")
                .filter(|p| p.contains("stroke=\"#0072B2\""))
                .any(|p| {
                    p.split("points=\"").nth(1).is_some_and(|q| {
                        q.split('"').next().unwrap().split_whitespace().count() == 3
                    })
                })
        };
        assert!(!joined(&f.svg));
        cs[1].verdicts[0].bound = None;
        let m = digest(&cs);
        let f = sweep_figures(&m, &m.swept_keys()).remove(0).unwrap();
        assert!(joined(&f.svg), "the test sees the line when there is one");
    }

    #[test]
    fn a_sweep_plot_per_requirement() {
        let cs = [
            case(0, 4.0, -10.0, 5.0),
            case(1, 8.0, -10.0, -5.0),
            case(2, 4.0, 10.0, 5.0),
            case(3, 8.0, 10.0, 5.0),
        ];
        let m = digest(&cs);
        let figs = sweep_figures(&m, &m.swept_keys());
        assert_eq!(figs.len(), 1);
        let f = figs[0].as_ref().unwrap();
        assert!(
            f.svg.contains("rudder -10 deg") && f.svg.contains("failed"),
            "{}",
            f.title
        );
    }
}
