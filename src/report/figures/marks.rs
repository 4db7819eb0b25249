//! What a depth figure marks besides the curves: the allowed depth change as one band per start
//! depth, the failure and the actions after it as event lines, each case's deepest point.

use serde_json::Value;

use super::Shown;
use crate::campaign::requirement::Status;
use crate::plot::{Annotation, Band, LimitLine};
use crate::report::record::{VerdictView, num};

/// Most bands on one depth figure.
const MAX_BANDS: usize = 4;
/// Most event lines on one figure.
const MAX_EVENTS: usize = 5;

/// Depth requirements measured from the start depth: the metric and whether it goes both ways.
const FROM_START: [(&str, bool); 2] = [
    ("max_depth_change_m", true),
    ("max_depth_excursion_m", false),
];

/// The bands of the requirements on a depth change from the start: per shown case and
/// requirement, from start - limit (or the start, for a one-sided excursion) to start + limit,
/// labelled once; cases that share a start depth share the band. In the case's colour when
/// several cases are shown, else in the limit red.
pub fn depth_bands(shown: &[Shown<'_>]) -> Vec<Band> {
    let several = shown.len() > 1;
    let mut bands: Vec<Band> = Vec::new();
    for s in shown {
        let Some(z) = s.samples.first().map(|x| x.z0) else {
            continue;
        };
        for (metric, both) in FROM_START {
            for v in s.case.verdicts.iter().filter(|v| v.metric == metric) {
                let Some(&lim) = v.limit_values().last() else {
                    continue;
                };
                let (from, to) = (if both { z - lim } else { z }, z + lim);
                let same = |b: &Band| (b.from - from).abs() < 1e-6 && (b.to - to).abs() < 1e-6;
                if !(from.is_finite() && to.is_finite()) || bands.iter().any(same) {
                    continue;
                }
                if bands.len() < MAX_BANDS {
                    bands.push(Band {
                        from,
                        to,
                        label: format!("{} {} from {} m", v.id, v.limit_text, num(z)),
                        colour: several.then_some(s.colour),
                    });
                }
            }
        }
    }
    bands
}

/// The scripted actions of a casualty whose times are known from its parameters: `at_s`, or
/// `after` an event of known time plus `delay_s` (events on a condition are known only when
/// they fired as the failure or the counter action).
fn scripted(params: &serde_json::Map<String, Value>) -> Vec<(String, f64)> {
    let Some(Value::Array(events)) = params.get("events") else {
        return Vec::new();
    };
    let mut known: Vec<(String, f64)> = Vec::new();
    // Chains of `after` resolve in as many passes as there are events.
    for _ in 0..events.len() {
        for (i, e) in events.iter().enumerate() {
            let name = e
                .get("name")
                .and_then(Value::as_str)
                .map_or(format!("event {}", i + 1), str::to_string);
            if known.iter().any(|(n, _)| *n == name) {
                continue;
            }
            let at = e.get("at_s").and_then(Value::as_f64).or_else(|| {
                let after = e.get("after")?.as_str()?;
                let base = known.iter().find(|(n, _)| n == after)?.1;
                Some(base + e.get("delay_s").and_then(Value::as_f64).unwrap_or(0.0))
            });
            if let Some(t) = at
                && e.get("when").is_none()
            {
                known.push((name, t));
            }
        }
    }
    known
}

/// The events of one case's failure, in time: (time [s], what).
fn case_events(s: &Shown<'_>) -> Vec<(f64, String)> {
    let c = s.case;
    let mut out: Vec<(f64, String)> = Vec::new();
    match c.kind.as_str() {
        "control_system_failure" | "hydroplane_failure" => {
            out.push((0.0, "planes jam".into()));
            if let Some(t) = c.param("counter_after_s") {
                out.push((t, "counter".into()));
            }
            if let Some(t) = c.param("neutral_after_s") {
                out.push((t, "neutral".into()));
            }
        }
        _ => {
            if let Some(t) = c.metric("failure_at_s") {
                out.push((t, "failure".into()));
            }
            if let Some(t) = c.metric("counter_manoeuvre_at_s") {
                out.push((t, "counter".into()));
            }
            for (name, t) in scripted(&c.params) {
                if let Some(e) = out.iter_mut().find(|e| (e.0 - t).abs() < 1e-6) {
                    // The failure or the counter action: named as the script names it.
                    e.1 = format!("{} ({name})", e.1);
                } else {
                    out.push((t, name));
                }
            }
        }
    }
    out.retain(|e| e.0.is_finite());
    out
}

/// Event lines of the shown cases' failures, labelled with what happened and when; an event
/// at the same time in several cases is drawn once; at most [`MAX_EVENTS`].
pub fn event_lines(shown: &[Shown<'_>]) -> Vec<LimitLine> {
    let mut events: Vec<(f64, String)> = Vec::new();
    for s in shown {
        let end = s.samples.last().map_or(f64::INFINITY, |x| x.t);
        for (t, what) in case_events(s) {
            if t <= end && !events.iter().any(|e| (e.0 - t).abs() < 1e-6) {
                events.push((t, what));
            }
        }
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    events
        .into_iter()
        .take(MAX_EVENTS)
        .map(|(t, what)| LimitLine::event(t, format!("{what} {} s", num(t))))
        .collect()
}

/// Each shown case's deepest point, labelled with its depth and time; red when a depth
/// requirement of the case failed.
pub fn deepest_points(shown: &[Shown<'_>]) -> Vec<Annotation> {
    shown
        .iter()
        .filter_map(|s| {
            let deepest = s
                .samples
                .iter()
                .filter(|x| x.z0.is_finite())
                .max_by(|a, b| a.z0.total_cmp(&b.z0))?;
            let failing =
                s.case.verdicts.iter().any(|v| {
                    v.status == Status::Fail && v.metric.contains("depth") && !v.advisory()
                });
            // The marker sits on its case's curve, which names the case.
            Some(Annotation {
                at: (deepest.t, deepest.z0),
                text: format!("deepest {} m at {} s", num(deepest.z0), num(deepest.t)),
                failing,
            })
        })
        .collect()
}
