//! The closed-loop figures of the autopilot manoeuvres: a depth change's depth and a course
//! change's heading against time, each with its order drawn as the settling band the metrics
//! use (order +-1 m, +-1 deg; [`crate::metrics::closed_loop`]), the overshoot beyond the order
//! marked at its peak and the settling time at the last entry into the band, with the values
//! the case recorded (red when their requirement fails). The rudder of a course change has a
//! figure of its own: drawn with the heading it took the dash pattern two coinciding headings
//! need to stay apart, and the two could no longer be told from each other.

use crate::campaign::requirement::Status;
use crate::metrics::closed_loop::{DEPTH_BAND_M, HEADING_BAND_RAD};
use crate::physics::sample::Sample;
use crate::plot::{Annotation, Band, LineChart, Series};
use crate::report::figure::{Figure, Shown, TIME_H, pts, render};
use crate::report::record::num;

/// What one closed-loop figure compares: the quantity, its order per case, and the metrics
/// that describe how the order was met.
struct Loop {
    /// E.g. `depth`.
    what: &'static str,
    /// The unit of the quantity and of its overshoot.
    unit: &'static str,
    /// Half width of the settling band [unit].
    band: f64,
    /// The overshoot metric, in `unit`.
    overshoot: &'static str,
}

const DEPTH: Loop = Loop {
    what: "depth",
    unit: "m",
    band: DEPTH_BAND_M,
    overshoot: "depth_overshoot_m",
};

const HEADING: Loop = Loop {
    what: "heading",
    unit: "deg",
    band: HEADING_BAND_RAD * 180.0 / std::f64::consts::PI,
    overshoot: "heading_overshoot_deg",
};

/// The ordered depth [m] of a depth change: the autopilot's order, else the `to_depth_m` key.
fn ordered_depth(s: &Shown<'_>) -> Option<f64> {
    s.case
        .autopilot
        .as_ref()
        .and_then(|a| a["ordered_depth_m"].as_f64())
        .or_else(|| s.case.param("to_depth_m"))
}

/// The ordered heading [deg] of a course change (the frame of psi): the autopilot's order,
/// else the start heading plus the `change_deg` key.
fn ordered_heading(s: &Shown<'_>) -> Option<f64> {
    s.case
        .autopilot
        .as_ref()
        .and_then(|a| a["ordered_heading_deg"].as_f64())
        .or_else(|| Some(s.samples.first()?.psi.to_degrees() + s.case.param("change_deg")?))
}

/// The requirement on `metric` that the case failed, if any.
fn failed(s: &Shown<'_>, metric: &str) -> Option<String> {
    s.case
        .verdicts
        .iter()
        .find(|v| v.metric == metric && v.status == Status::Fail)
        .map(|v| v.id.clone())
}

/// The recorded value of `metric` as the tables write it: `≥ 2.1` for a bound of a run that
/// ended early; `None` when not reached or absent.
fn recorded(s: &Shown<'_>, metric: &str) -> Option<(f64, String)> {
    let x = s.case.metric(metric)?;
    match s.case.metric_bound(metric) {
        None => Some((x, num(x))),
        Some(b) if b.symbol().is_empty() => None,
        Some(b) => Some((x, format!("{} {}", b.symbol(), num(x)))),
    }
}

/// The overshoot of `f` beyond `order` (going from the start value towards it): the sample
/// where it is largest, and the recorded metric as text; none when the case did not overshoot.
fn overshoot_at(
    s: &Shown<'_>,
    f: &impl Fn(&Sample) -> f64,
    order: f64,
    l: &Loop,
) -> Option<((f64, f64), String)> {
    let (value, text) = recorded(s, l.overshoot)?;
    let dir = (order - f(s.samples.first()?)).signum();
    let peak = s
        .samples
        .iter()
        .filter(|x| f(x).is_finite())
        .max_by(|a, b| ((f(a) - order) * dir).total_cmp(&((f(b) - order) * dir)))?;
    if value <= 0.0 || (f(peak) - order) * dir <= 0.0 {
        return None;
    }
    Some(((peak.t, f(peak)), format!("overshoot {text} {}", l.unit)))
}

/// The settling time: the point of the curve at that time, and the recorded metric as text;
/// none when the case did not settle.
fn settled_at(s: &Shown<'_>, f: &impl Fn(&Sample) -> f64) -> Option<((f64, f64), String)> {
    let (t, text) = recorded(s, "settling_time_s")?;
    let k = s.samples.iter().position(|x| x.t >= t)?;
    let b = &s.samples[k];
    let y = match k.checked_sub(1).map(|j| &s.samples[j]) {
        Some(a) if b.t > t => f(a) + (t - a.t) / (b.t - a.t) * (f(b) - f(a)),
        _ => f(b),
    };
    Some(((t, y), format!("settled {text} s")))
}

/// One mark per case, on its own curve: at the overshoot's peak, else at the settling point,
/// with both values and the requirements on them the case failed (`overshoot 2.5 m, settled
/// 211 s, REQ-DC-01 fails`, in red); none when the case neither overshot nor settled. With
/// several cases in the figure (`named`) the text starts with the case's label, so that it
/// still says whose values they are when the label finds no room beside its point and goes to
/// the key row above the plot.
fn case_mark(
    s: &Shown<'_>,
    f: &impl Fn(&Sample) -> f64,
    (order, named): (f64, bool),
    l: &Loop,
) -> Option<Annotation> {
    let over = overshoot_at(s, f, order, l);
    let settled = settled_at(s, f);
    let at = over.as_ref().or(settled.as_ref())?.0;
    let mut parts: Vec<String> = over.into_iter().chain(settled).map(|(_, t)| t).collect();
    if named {
        parts[0] = format!("{}: {}", s.label, parts[0]);
    }
    let fails: Vec<String> = [l.overshoot, "settling_time_s"]
        .iter()
        .filter_map(|m| failed(s, m))
        .collect();
    parts.extend(fails.iter().map(|id| format!("{id} fails")));
    Some(Annotation {
        at,
        text: parts.join(", "),
        failing: !fails.is_empty(),
    })
}

/// One series per shown case of `f` against time, each case's order as its settling band
/// (cases with the same order share it), its overshoot and settling marked; the caption says
/// which cases never settled.
fn loop_figure(
    shown: &[Shown<'_>],
    l: &Loop,
    y_label: &str,
    f: impl Fn(&Sample) -> f64,
    order_of: impl Fn(&Shown<'_>) -> Option<f64>,
) -> Result<Figure, String> {
    let what = format!("ordered and actual {}", l.what);
    let mut chart = LineChart::new(title(shown, &what), "t [s]", y_label);
    chart.invert_y = l.what == "depth";
    let mut unsettled = Vec::new();
    for s in shown {
        chart.series.extend(s.faint(&f));
        chart = chart
            .with_series(Series::new(s.label.clone(), pts(&s.samples, &f)).with_colour(s.colour));
        let Some(order) = order_of(s).filter(|o| o.is_finite()) else {
            continue;
        };
        let (from, to) = (order - l.band, order + l.band);
        let same = |b: &Band| (b.from - from).abs() < 1e-9 && (b.to - to).abs() < 1e-9;
        if !chart.y_bands.iter().any(same) {
            chart.y_bands.push(Band {
                from,
                to,
                label: format!(
                    "ordered {} {u} ±{} {u}",
                    num(order),
                    num(l.band),
                    u = l.unit
                ),
                colour: Some(s.colour),
            });
        }
        chart
            .annotations
            .extend(case_mark(s, &f, (order, shown.len() > 1), l));
        if s.case.metric("settling_time_s").is_none() {
            unsettled.push(s.case.id.as_str());
        }
    }
    let mut text = format!(
        "{} Shaded: the order ±{} {} in which the run counts as settled; a circle on each case's curve at its largest overshoot beyond the order (else where it settled), with the overshoot and the settling time (red when a requirement on them fails).",
        caption(shown, &what),
        num(l.band),
        l.unit
    );
    if l.what == "depth" {
        text.push_str(" Depth grows downwards.");
    }
    if !unsettled.is_empty() {
        text.push_str(&format!(" Not settled: {}.", unsettled.join(", ")));
    }
    if shown.iter().any(|s| s.baseline.is_some()) {
        text.push_str(" Faint: the baseline run.");
    }
    render(&chart, TIME_H, text)
}

/// The depth of a depth change against its order.
pub fn depth_change_figure(shown: &[Shown<'_>]) -> Result<Figure, String> {
    loop_figure(shown, &DEPTH, "depth z0 [m]", |x| x.z0, ordered_depth)
}

/// The heading of a course change against its order.
pub fn course_change_figure(shown: &[Shown<'_>]) -> Result<Figure, String> {
    loop_figure(
        shown,
        &HEADING,
        "heading psi [deg]",
        |x| x.psi.to_degrees(),
        ordered_heading,
    )
}

/// The rudder the heading autopilot ordered, one series per shown case.
pub fn rudder_figure(shown: &[Shown<'_>]) -> Result<Figure, String> {
    let f = |x: &Sample| x.dr.to_degrees();
    let mut chart = LineChart::new(title(shown, "rudder"), "t [s]", "rudder delta_r [deg]");
    for s in shown {
        chart.series.extend(s.faint(f));
        chart = chart
            .with_series(Series::new(s.label.clone(), pts(&s.samples, f)).with_colour(s.colour));
    }
    render(&chart, TIME_H, caption(shown, "rudder"))
}

/// `CASE: what` for one case, `MANOEUVRE: what` for several (the family figures' titles; kept
/// here so that this file and figures.rs do not import each other).
fn title(shown: &[Shown<'_>], what: &str) -> String {
    match shown {
        [one] => format!("{}: {what}", one.case.id),
        _ => format!(
            "{}: {what}",
            shown.first().map_or("", |s| s.case.manoeuvre.as_str())
        ),
    }
}

/// `What against time of CASES.`
fn caption(shown: &[Shown<'_>], what: &str) -> String {
    let cases: Vec<&str> = shown.iter().map(|s| s.case.id.as_str()).collect();
    let mut c = what.chars();
    let what: String = c
        .next()
        .map_or(String::new(), |f| f.to_uppercase().chain(c).collect());
    format!("{what} against time of {}.", cases.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::record::CaseRecord;

    /// A depth change from 150 m to `to` m over 400 s at 0.5 s steps, a first-order approach
    /// that overshoots by `over` m at about 100 s.
    fn dive(to: f64, over: f64) -> Vec<Sample> {
        (0..=800)
            .map(|i| {
                let t = 0.5 * i as f64;
                let approach = 1.0 - (-t / 40.0).exp();
                let bump = over * (t / 100.0) * (1.0 - t / 100.0).exp();
                Sample {
                    t,
                    z0: 150.0 + (to - 150.0) * approach + (to - 150.0).signum() * bump,
                    ..Sample::default()
                }
            })
            .collect()
    }

    fn case(to: f64, over: f64, settled: f64, overshoot_fails: bool) -> CaseRecord {
        let mut c = CaseRecord {
            id: format!("dc-{to}"),
            manoeuvre: "dc".into(),
            kind: "depth_change".into(),
            params: serde_json::json!({"speed_kn": 8, "to_depth_m": to})
                .as_object()
                .cloned()
                .unwrap(),
            autopilot: Some(serde_json::json!({"ordered_depth_m": to})),
            ..CaseRecord::default()
        };
        c.metrics.insert("depth_overshoot_m", over);
        c.metrics.insert("settling_time_s", settled);
        let verdict = serde_json::json!({
            "id": "REQ-DC-01", "metric": "depth_overshoot_m", "unit": "m", "value": over,
            "limit": null, "limit_text": "<= 2 m", "margin": null,
            "status": if overshoot_fails { "fail" } else { "pass" }, "severity": "required"
        });
        c.verdicts.push(serde_json::from_value(verdict).unwrap());
        c
    }

    fn shown(c: &CaseRecord, samples: Vec<Sample>, colour: usize) -> Shown<'_> {
        Shown {
            case: c,
            samples,
            channels: Vec::new(),
            label: c.id.clone(),
            colour,
            baseline: None,
        }
    }

    #[test]
    fn a_depth_change_shows_its_order_overshoot_and_settling_time() {
        let (up, down) = (
            case(100.0, 2.5, 211.0, true),
            case(200.0, 0.4, 180.0, false),
        );
        let s = [
            shown(&up, dive(100.0, 2.5), 0),
            shown(&down, dive(200.0, 0.4), 1),
        ];
        let f = depth_change_figure(&s).unwrap();
        assert_eq!(f.title, "dc: ordered and actual depth");
        assert!(
            f.svg.contains("depth z0 [m]"),
            "the axis names the quantity"
        );
        for label in ["ordered 100 m ±1 m", "ordered 200 m ±1 m"] {
            assert!(f.svg.contains(&format!(">{label}</text>")), "{label}");
        }
        assert!(
            f.svg
                .contains(">dc-100: overshoot 2.5 m, settled 211 s, REQ-DC-01 fails</text>")
        );
        assert!(
            f.svg
                .contains(">dc-200: overshoot 0.4 m, settled 180 s</text>")
        );
        assert_eq!(
            f.svg.matches("class=\"marker\"").count(),
            2,
            "a mark per case"
        );
        assert_eq!(f.svg.matches("class=\"band\"").count(), 2 * 2, "two bands");
        assert!(!f.caption.contains("Not settled"));
    }

    #[test]
    fn the_overshoot_is_marked_where_the_run_went_furthest_beyond_the_order() {
        let c = case(100.0, 2.5, 211.0, false);
        let samples = dive(100.0, 2.5);
        let s = shown(&c, samples.clone(), 0);
        let a = case_mark(&s, &|x: &Sample| x.z0, (100.0, false), &DEPTH).unwrap();
        let shallowest = samples.iter().map(|x| x.z0).fold(f64::INFINITY, f64::min);
        assert_eq!(a.at.1, shallowest, "rising to 100 m, beyond is shallower");
        assert!(!a.failing);
        // no overshoot recorded: the mark sits on the curve at the settling time
        let mut flat = c.clone();
        flat.metrics.insert("depth_overshoot_m", 0.0);
        let s = shown(&flat, samples.clone(), 0);
        let m = case_mark(&s, &|x: &Sample| x.z0, (100.0, false), &DEPTH).unwrap();
        let at = samples.iter().find(|x| x.t == 211.0).unwrap();
        assert_eq!(m.at, (211.0, at.z0));
        assert_eq!(m.text, "settled 211 s");
        // neither: no mark
        flat.metrics.insert("settling_time_s", None::<f64>);
        let s = shown(&flat, samples, 0);
        assert!(case_mark(&s, &|x: &Sample| x.z0, (100.0, false), &DEPTH).is_none());
    }

    #[test]
    fn an_unsettled_course_change_is_named_and_its_rudder_drawn_apart() {
        let mut c = case(0.0, 0.0, 0.0, false);
        c.kind = "course_change".into();
        c.autopilot = Some(serde_json::json!({"ordered_heading_deg": 90.0}));
        c.metrics.insert("settling_time_s", None::<f64>);
        c.metrics.insert("heading_overshoot_deg", 1.5);
        let samples: Vec<Sample> = (0..=400)
            .map(|i| {
                let t = i as f64;
                Sample {
                    t,
                    psi: (92.0 * (1.0 - (-t / 30.0).exp())).to_radians(),
                    dr: (-10.0 * (-t / 30.0).exp()).to_radians(),
                    ..Sample::default()
                }
            })
            .collect();
        let s = [shown(&c, samples, 0)];
        let f = course_change_figure(&s).unwrap();
        assert!(f.svg.contains(">ordered 90 deg ±1 deg</text>"));
        assert!(
            f.svg.contains(">overshoot 1.5 deg</text>"),
            "no settling time"
        );
        assert!(f.caption.contains("Not settled: dc-0."), "{}", f.caption);
        assert!(
            !f.svg.contains("delta_r"),
            "the rudder is not on the heading"
        );
        let r = rudder_figure(&s).unwrap();
        assert!(r.svg.contains("rudder delta_r [deg]"));
    }
}
