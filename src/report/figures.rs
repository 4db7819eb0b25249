//! The time-series figures of a manoeuvre section, chosen by manoeuvre family, from the traces
//! of its representative cases (at most a few, overlaid).
//!
//! | family (kinds) | figures |
//! |---|---|
//! | turning (`turning_circle`) | track with hull outlines and limits, depth, heel |
//! | horizontal zig-zag (`zigzag`, plane horizontal) | heading change and rudder per case with the overshoots marked, track |
//! | vertical zig-zag (`zigzag`, plane vertical) | pitch and stern planes per case with the overshoots marked, depth |
//! | horizontal (`pull_out`, `step_response` on the rudder) | track, heading change and rudder, yaw rate |
//! | failure (`control_system_failure`, `hydroplane_failure`) | depth, pitch, planes (and the four stern planes and heel for a jammed plane) |
//! | acceleration (`acceleration`) | speed, shaft speed, torque |
//! | vertical (`straight_line`, `stern_plane_deflection`, `meander`, `neutral_level_flight`, `step_response` on the stern or bow planes) | depth, pitch, planes |
//! | closed loop (`depth_change` of the vertical family, `course_change` of the horizontal one) | the ordered and actual depth or heading with the settling band, overshoot and settling time marked ([`closed_loop`]); a course change's rudder in a figure of its own |
//!
//! Each kind declares its family ([`crate::manoeuvre::Kind::figure_family`]); a case whose kind
//! is not registered gets a note instead of figures.
//!
//! Depth plots show the case's surface and depth limits; a requirement on a depth change from
//! the start is one band per start depth, one on another plotted quantity (depth, pitch, heel,
//! overshoot) a limit line. Depth after a failure also marks the failure, the counter action and
//! the later scripted actions in time, and labels each case's deepest point. Angles are shown in
//! degrees (the traces are read in SI units). With a baseline trace ([`Shown::baseline`]) every
//! trace figure draws the baseline case's curve faintly behind (the ballast totals excepted:
//! their channels are named per trace).

use super::record::{CaseRecord, VerdictView, num};
use super::track::{Hull, track_figure};
use super::zigzag::zigzag_figure;
use crate::manoeuvre::Manoeuvre;
use crate::manoeuvre::start::KNOT;
use crate::physics::sample::Sample;
use crate::plot::{LimitLine, LineChart, LineStyle, Series};

pub use super::figure::{
    Figure, MAX_POINTS, SWEEP_H, Shown, TIME_H, TRACK_H, WIDTH, diamonds, pts, render, span,
};
use closed_loop::{course_change_figure, depth_change_figure, rudder_figure};
use marks::{deepest_points, depth_bands, event_lines};

mod closed_loop;
mod marks;

/// Most limit lines drawn on one figure.
const MAX_LIMIT_LINES: usize = 4;

/// The manoeuvre family that decides the figures: the figure family each kind declares.
pub use crate::manoeuvre::FigureFamily as Family;

/// The family of a case: its recorded kind and keys read back into the manoeuvre, whose kind
/// declares the family (for zig-zags and steps from their plane). A kind that is not registered,
/// or keys that no longer read, are an error naming the case, never another kind's figures.
pub fn family_of(case: &CaseRecord) -> Result<Family, String> {
    Manoeuvre::from_kind_value(&case.kind, &serde_json::Value::Object(case.params.clone()))
        .map(|m| m.figure_family())
        .map_err(|e| format!("case `{}`: no figures: {e}", case.id))
}

/// The trace figures of a section's shown cases; figures that cannot be drawn become notes.
pub fn trace_figures(shown: &[Shown<'_>], hull: Hull) -> (Vec<Figure>, Vec<String>) {
    let mut figures = Vec::new();
    let mut notes = Vec::new();
    let Some(first) = shown.first() else {
        return (figures, notes);
    };
    let mut add = |f: Result<Figure, String>| match f {
        Ok(f) => figures.push(f),
        Err(e) => notes.push(e),
    };
    let kind = first.case.kind.as_str();
    let family = match family_of(first.case) {
        Ok(f) => f,
        Err(e) => {
            notes.push(e);
            return (figures, notes);
        }
    };
    match family {
        Family::Turning => {
            add(track_figure(shown, hull, true));
            add(depth_figure(shown, false));
            add(roll_figure(shown));
        }
        Family::ZigzagHorizontal => {
            for s in shown {
                add(zigzag_figure(s, false));
            }
            add(track_figure(shown, hull, false));
        }
        Family::ZigzagVertical => {
            for s in shown {
                add(zigzag_figure(s, true));
            }
            add(depth_figure(shown, false));
        }
        Family::Horizontal => {
            add(track_figure(shown, hull, false));
            if kind == "course_change" {
                add(course_change_figure(shown));
                add(rudder_figure(shown));
            } else {
                add(heading_figure(shown));
            }
            add(time_figure(
                shown,
                "yaw rate",
                "r [deg/s]",
                |s| s.r.to_degrees(),
                &[],
            ));
        }
        Family::Acceleration => {
            add(time_figure(
                shown,
                "speed",
                "V [kn]",
                |s| s.speed / KNOT,
                &[],
            ));
            add(time_figure(shown, "shaft speed", "n [rpm]", |s| s.n, &[]));
            add(time_figure(
                shown,
                "propeller torque",
                "Q [kN m]",
                |s| s.torque / 1000.0,
                &torque_limits(shown),
            ));
        }
        Family::Failure | Family::Vertical => {
            if kind == "depth_change" {
                add(depth_change_figure(shown));
            } else {
                add(depth_figure(shown, family == Family::Failure));
            }
            add(time_figure(
                shown,
                "pitch",
                "theta [deg]",
                |s| s.theta.to_degrees(),
                &symmetric_limits(shown, &["max_abs_theta_deg", "max_theta_deg"]),
            ));
            add(planes_figure(shown));
            if kind == "hydroplane_failure" {
                add(stern_planes_figure(first));
                add(roll_figure(shown));
            }
            if shown.iter().any(|s| !s.channels.is_empty()) {
                for (what, prefix, suffix, label) in BALLAST_FIGURES {
                    if let Some(f) = channel_total_figure(shown, what, prefix, suffix, label) {
                        add(f);
                    }
                }
            }
        }
    }
    (figures, notes)
}

/// The ballast figures of a casualty (docs/model.md Sec. 16.7): per shown case the total over
/// the tank groups or compartments of the channels `<prefix>*<suffix>`.
const BALLAST_FIGURES: [(&str, &str, &str, &str); 3] = [
    ("blown volume", "blown_", "_m3", "blown [m3]"),
    ("flooded volume", "flooded_", "_m3", "flooded [m3]"),
    ("air in the banks", "air_", "_kg", "air [kg]"),
];

/// One series per shown case of the sum of its channels `<prefix>*<suffix>` against time, or
/// `None` when no shown case has such a channel (a run that left the ballast out).
fn channel_total_figure(
    shown: &[Shown<'_>],
    what: &str,
    prefix: &str,
    suffix: &str,
    y_label: &str,
) -> Option<Result<Figure, String>> {
    let mut chart = LineChart::new(title(shown, what), "t [s]", y_label);
    for s in shown {
        let cols: Vec<usize> = s
            .channels
            .iter()
            .enumerate()
            .filter(|(_, c)| c.starts_with(prefix) && c.ends_with(suffix))
            .map(|(i, _)| i)
            .collect();
        if cols.is_empty() {
            continue;
        }
        let total = |x: &Sample| cols.iter().map(|&i| x.extra[i]).sum::<f64>();
        chart = chart.with_series(
            Series::new(s.label.clone(), pts(&s.samples, total)).with_colour(s.colour),
        );
    }
    if chart.series.is_empty() {
        return None;
    }
    Some(render(&chart, TIME_H, caption(shown, what)))
}

/// Limit lines of requirements on `metrics` over the shown cases: `at(case, start, limit)`
/// gives the chart values of one limit; labels name the requirement. Deduplicated, at most
/// [`MAX_LIMIT_LINES`].
fn limit_lines(
    shown: &[Shown<'_>],
    metrics: &[&str],
    at: impl Fn(&Shown<'_>, f64) -> Vec<(f64, String)>,
) -> Vec<LimitLine> {
    let mut lines: Vec<LimitLine> = Vec::new();
    for s in shown {
        for v in s
            .case
            .verdicts
            .iter()
            .filter(|v| metrics.contains(&v.metric.as_str()))
        {
            for lim in v.limit_values() {
                for (value, extra) in at(s, lim) {
                    let label = format!("{} {}{extra}", v.id, v.limit_text);
                    let dup = lines
                        .iter()
                        .any(|l| (l.value - value).abs() <= 1e-9 * value.abs().max(1.0));
                    if value.is_finite() && !dup && lines.len() < MAX_LIMIT_LINES {
                        lines.push(LimitLine::new(value, label));
                    }
                }
            }
        }
    }
    lines
}

/// +-limit lines of requirements on absolute-value metrics (the `max_` ones are drawn at +limit
/// only, the `max_abs_` ones at both signs).
fn symmetric_limits(shown: &[Shown<'_>], metrics: &[&str]) -> Vec<LimitLine> {
    let mut out = Vec::new();
    for m in metrics {
        let both = m.starts_with("max_abs_") || *m == "max_heel_deg";
        out.extend(limit_lines(shown, &[m], |_, lim| {
            if both {
                vec![(lim, String::new()), (-lim, String::new())]
            } else {
                vec![(lim, String::new())]
            }
        }));
    }
    out
}

fn torque_limits(shown: &[Shown<'_>]) -> Vec<LimitLine> {
    let mut out = limit_lines(shown, &["max_torque_kNm"], |_, lim| {
        vec![(lim, String::new())]
    });
    if let Some(q) = shown.iter().find_map(|s| s.case.param("max_torque_knm")) {
        out.push(LimitLine::new(q, format!("torque limit {} kN m", num(q))));
    }
    out
}

/// One series per shown case of `f` against time.
fn time_figure(
    shown: &[Shown<'_>],
    what: &str,
    y_label: &str,
    f: impl Fn(&Sample) -> f64,
    limits: &[LimitLine],
) -> Result<Figure, String> {
    let mut chart = LineChart::new(title(shown, what), "t [s]", y_label);
    for s in shown {
        chart.series.extend(s.faint(&f));
        chart = chart
            .with_series(Series::new(s.label.clone(), pts(&s.samples, &f)).with_colour(s.colour));
    }
    chart.y_limits = limits.to_vec();
    render(&chart, TIME_H, caption(shown, what))
}

fn title(shown: &[Shown<'_>], what: &str) -> String {
    match shown {
        [one] => format!("{}: {what}", one.case.id),
        _ => format!("{}: {what}", shown[0].case.manoeuvre),
    }
}

fn caption(shown: &[Shown<'_>], what: &str) -> String {
    let cases: Vec<&str> = shown.iter().map(|s| s.case.id.as_str()).collect();
    format!("{} against time of {}.", capital(what), cases.join(", "))
}

fn capital(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

/// Depth z0 (down) with the surface and depth limits of the cases and the depth requirements:
/// a depth change from the start as one band per start depth, an absolute depth as a line.
/// `failure`: the events of the casualty marked in time and each case's deepest point labelled.
fn depth_figure(shown: &[Shown<'_>], failure: bool) -> Result<Figure, String> {
    let mut chart = LineChart::new(title(shown, "depth"), "t [s]", "z0 [m]");
    chart.invert_y = true;
    for s in shown {
        chart.series.extend(s.faint(|x| x.z0));
        chart = chart.with_series(
            Series::new(s.label.clone(), pts(&s.samples, |x| x.z0)).with_colour(s.colour),
        );
    }
    chart.y_bands = depth_bands(shown);
    let mut lines = limit_lines(shown, &["max_depth_m", "min_depth_m"], |_, lim| {
        vec![(lim, String::new())]
    });
    for (key, what) in [
        ("surface_limit_m", "surface limit"),
        ("depth_limit_m", "depth limit"),
    ] {
        if let Some(z) = shown.iter().find_map(|s| s.case.param(key))
            && lines.len() < MAX_LIMIT_LINES
        {
            lines.push(LimitLine::new(z, format!("{what} {} m", num(z))));
        }
    }
    let mut text = format!("{} Depth grows downwards.", caption(shown, "depth"));
    if !chart.y_bands.is_empty() {
        text.push_str(" Shaded: the allowed depth change from each start depth.");
    }
    if !lines.is_empty() {
        text.push_str(
            " Red dashed: the run's surface and depth limits and the depth requirements.",
        );
    }
    if failure {
        chart.x_limits = event_lines(shown);
        chart.annotations = deepest_points(shown);
        if !chart.x_limits.is_empty() {
            text.push_str(" Grey dotted: the failure and the actions after it.");
        }
        if !chart.annotations.is_empty() {
            text.push_str(
                " Circles: each case's deepest point (red when a depth requirement failed).",
            );
        }
    }
    if shown.iter().any(|s| s.baseline.is_some()) {
        text.push_str(" Faint: the baseline run.");
    }
    chart.y_limits = lines;
    render(&chart, TIME_H, text)
}

fn roll_figure(shown: &[Shown<'_>]) -> Result<Figure, String> {
    time_figure(
        shown,
        "heel",
        "phi [deg]",
        |s| s.phi.to_degrees(),
        &symmetric_limits(shown, &["max_heel_deg", "max_abs_phi_deg"]),
    )
}

/// Mixed stern plane delta_s (solid) and bow plane delta_b (dashed, when used).
fn planes_figure(shown: &[Shown<'_>]) -> Result<Figure, String> {
    let mut chart = LineChart::new(title(shown, "planes"), "t [s]", "deflection [deg]");
    let bow = shown
        .iter()
        .any(|s| s.samples.iter().any(|x| x.delta_b.abs() > 1e-9));
    let single = shown.len() == 1;
    for s in shown {
        let name = |p: &str| {
            if single {
                p.to_string()
            } else {
                format!("{p} {}", s.label)
            }
        };
        chart.series.extend(s.faint(|x| x.ds.to_degrees()));
        chart = chart.with_series(
            Series::new(name("delta_s"), pts(&s.samples, |x| x.ds.to_degrees()))
                .with_colour(s.colour),
        );
        if bow {
            let colour = if single { 1 } else { s.colour };
            if let Some(f) = s.faint(|x| x.delta_b.to_degrees()) {
                chart.series.push(f.with_colour(colour));
            }
            chart = chart.with_series(
                Series::new(name("delta_b"), pts(&s.samples, |x| x.delta_b.to_degrees()))
                    .with_colour(colour)
                    .with_style(LineStyle::Dashed),
            );
        }
    }
    render(
        &chart,
        TIME_H,
        format!(
            "Plane angles against time: mixed stern planes delta_s (solid){}.",
            if bow {
                " and bow planes delta_b (dashed)"
            } else {
                ""
            }
        ),
    )
}

/// The four stern planes of one case (a jammed plane stands out).
fn stern_planes_figure(s: &Shown<'_>) -> Result<Figure, String> {
    let mut chart = LineChart::new(
        format!("{}: stern planes delta1..delta4", s.case.id),
        "t [s]",
        "deflection [deg]",
    );
    for k in 0..4 {
        if let Some(f) = s.faint(|x| x.delta[k].to_degrees()) {
            chart.series.push(f.with_colour(k));
        }
        chart = chart.with_series(
            Series::new(
                format!("delta{}", k + 1),
                pts(&s.samples, |x| x.delta[k].to_degrees()),
            )
            .with_colour(k),
        );
    }
    render(
        &chart,
        TIME_H,
        format!("The four stern planes of {}.", s.case.id),
    )
}

/// Heading change (solid) and rudder (dashed) for horizontal manoeuvres.
fn heading_figure(shown: &[Shown<'_>]) -> Result<Figure, String> {
    let mut chart = LineChart::new(
        title(shown, "heading and rudder"),
        "t [s]",
        "heading change / rudder [deg]",
    );
    let single = shown.len() == 1;
    for s in shown {
        let psi0 = s.samples[0].psi;
        let name = |p: &str| {
            if single {
                p.to_string()
            } else {
                format!("{p} {}", s.label)
            }
        };
        chart
            .series
            .extend(s.faint(|x| (x.psi - psi0).to_degrees()));
        if let Some(f) = s.faint(|x| x.dr.to_degrees()) {
            chart
                .series
                .push(f.with_colour(if single { 1 } else { s.colour }));
        }
        chart = chart.with_series(
            Series::new(
                name("psi - psi0"),
                pts(&s.samples, |x| (x.psi - psi0).to_degrees()),
            )
            .with_colour(s.colour),
        );
        chart = chart.with_series(
            Series::new(name("delta_r"), pts(&s.samples, |x| x.dr.to_degrees()))
                .with_colour(if single { 1 } else { s.colour })
                .with_style(LineStyle::Dashed),
        );
    }
    render(
        &chart,
        TIME_H,
        "Heading change psi - psi(0) (solid) and mixed rudder delta_r (dashed) against time."
            .into(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diamonds_are_closed_and_separated() {
        let d = diamonds(&[(1.0, 2.0), (3.0, 4.0)], (0.5, 1.0));
        assert_eq!(d.len(), 12);
        assert_eq!(d[0], d[4]);
        assert!(d[5].0.is_nan());
    }

    #[test]
    fn families_follow_kind_and_plane() {
        let case = |kind: &str, params: serde_json::Value| {
            let c = CaseRecord {
                kind: kind.into(),
                params: params.as_object().cloned().unwrap_or_default(),
                ..CaseRecord::default()
            };
            family_of(&c)
        };
        let zigzag = |plane: &str| {
            case(
                "zigzag",
                serde_json::json!({"speed_kn": 5, "plane": plane, "deflection_deg": 5, "switch_deg": 5}),
            )
        };
        let step = |plane: &str| {
            case(
                "step_response",
                serde_json::json!({"speed_kn": 5, "plane": plane, "steps": [[0, 10]]}),
            )
        };
        assert_eq!(zigzag("vertical"), Ok(Family::ZigzagVertical));
        assert_eq!(zigzag("horizontal"), Ok(Family::ZigzagHorizontal));
        assert_eq!(step("rudder"), Ok(Family::Horizontal));
        assert_eq!(step("bow"), Ok(Family::Vertical));
        let meander =
            serde_json::json!({"speed_kn": 5, "stern_deg": 5, "bow_deg": -10, "trim_deg": 5});
        assert_eq!(case("meander", meander), Ok(Family::Vertical));
        let turn = serde_json::json!({"speed_kn": 5, "rudder_deg": -20});
        assert_eq!(case("turning_circle", turn), Ok(Family::Turning));
    }

    #[test]
    fn an_unregistered_kind_has_no_family_instead_of_falling_back() {
        let c = CaseRecord {
            id: "dive-1".into(),
            kind: "depth_chnage".into(),
            ..CaseRecord::default()
        };
        let e = family_of(&c).unwrap_err();
        assert!(
            e.starts_with("case `dive-1`: no figures: unknown manoeuvre kind `depth_chnage`"),
            "{e}"
        );
        let shown = Shown {
            case: &c,
            samples: Vec::new(),
            channels: Vec::new(),
            label: String::new(),
            colour: 0,
            baseline: None,
        };
        let (figures, notes) = trace_figures(&[shown], Hull::default());
        assert!(figures.is_empty());
        assert_eq!(notes, vec![e]);
    }

    #[test]
    fn every_kind_has_a_figure_family_found_from_its_recorded_case() {
        use crate::manoeuvre::Manoeuvre;
        use crate::manoeuvre::registry_tests::{Filled, filled};
        use crate::report::record::CaseRecord;
        for kind in Manoeuvre::KINDS {
            let m = Manoeuvre::deserialize_kind(kind, Filled { omit: "" }).unwrap();
            let case = CaseRecord {
                id: format!("{kind}-1"),
                kind: kind.to_string(),
                params: filled(kind, "").unwrap(),
                ..CaseRecord::default()
            };
            assert_eq!(family_of(&case), Ok(m.figure_family()), "{kind}");
        }
    }

    /// A starboard turn of radius `radius` [m] from the origin heading north, at 0.5 s steps
    /// for `secs`, diving slowly and pitching a little; `scale` varies every channel.
    fn turn(radius: f64, secs: f64, scale: f64) -> Vec<Sample> {
        let w = 0.02 * scale;
        (0..=(2.0 * secs) as usize)
            .map(|i| {
                let t = 0.5 * i as f64;
                let a = w * t;
                Sample {
                    t,
                    x0: radius * a.sin(),
                    y0: radius * (1.0 - a.cos()),
                    z0: 150.0 + 0.1 * scale * t,
                    psi: a,
                    theta: 0.01 * scale * (0.05 * t).sin(),
                    phi: 0.02 * scale,
                    r: w,
                    dr: 0.3 * scale,
                    ds: 0.1 * scale * (0.1 * t).sin(),
                    delta_b: 0.05 * scale,
                    delta: [0.1 * scale; 4],
                    speed: 4.0 * scale,
                    n: 100.0 * scale,
                    torque: 1e4 * scale,
                    ..Sample::default()
                }
            })
            .collect()
    }

    fn case_of(kind: &str, params: serde_json::Value) -> CaseRecord {
        CaseRecord {
            id: format!("{kind}-1"),
            manoeuvre: kind.into(),
            kind: kind.into(),
            params: params.as_object().cloned().unwrap_or_default(),
            ..CaseRecord::default()
        }
    }

    #[test]
    fn every_trace_figure_draws_the_baseline_faintly_behind() {
        let cases = [
            case_of(
                "turning_circle",
                serde_json::json!({"speed_kn": 8, "rudder_deg": 20}),
            ),
            case_of(
                "zigzag",
                serde_json::json!({"speed_kn": 8, "plane": "horizontal", "deflection_deg": 20, "switch_deg": 20}),
            ),
            case_of(
                "step_response",
                serde_json::json!({"speed_kn": 5, "plane": "rudder", "steps": [[0, 10]]}),
            ),
            case_of(
                "hydroplane_failure",
                serde_json::json!({"speed_kn": 5, "jammed_plane": 3, "jam_deg": 35, "counter_after_s": 11, "neutral_after_s": 40}),
            ),
            case_of(
                "acceleration",
                serde_json::json!({"speed_kn": 5, "rpm": 120}),
            ),
        ];
        for case in &cases {
            let with = Shown {
                case,
                samples: turn(100.0, 200.0, 1.0),
                channels: Vec::new(),
                label: "now".into(),
                colour: 0,
                baseline: Some(turn(100.0, 200.0, 1.2)),
            };
            let (figures, notes) = trace_figures(std::slice::from_ref(&with), Hull::default());
            assert!(notes.is_empty(), "{}: {notes:?}", case.kind);
            assert!(figures.len() >= 2, "{}", case.kind);
            for f in &figures {
                let faint = f.svg.find("class=\"faint\"");
                let series = f.svg.find("class=\"series\"");
                assert!(
                    faint.is_some(),
                    "{}: no baseline in `{}`",
                    case.kind,
                    f.title
                );
                assert!(faint < series, "{}: baseline over `{}`", case.kind, f.title);
                assert!(f.svg.contains(">baseline</text>"), "{}", f.title);
            }
            let without = Shown {
                baseline: None,
                ..with
            };
            let (figures, _) = trace_figures(&[without], Hull::default());
            assert!(figures.iter().all(|f| !f.svg.contains("class=\"faint\"")));
        }
    }

    #[test]
    fn a_turning_circle_track_has_dimension_lines_with_the_case_metrics() {
        let mut case = case_of(
            "turning_circle",
            serde_json::json!({"speed_kn": 8, "rudder_deg": 20}),
        );
        for (k, v) in [
            ("advance_m", 100.0),
            ("transfer_m", 100.0),
            ("tactical_diameter_m", 200.0),
            ("time_to_90_s", 78.5),
            ("tactical_diameter_L", 3.226),
        ] {
            case.metrics.insert(k, v);
        }
        let shown = Shown {
            case: &case,
            samples: turn(100.0, 400.0, 1.0),
            channels: Vec::new(),
            label: "now".into(),
            colour: 0,
            baseline: None,
        };
        let f = track_figure(&[shown], Hull::default(), true).expect("a track");
        let dims = f
            .svg
            .lines()
            .filter(|l| l.contains("class=\"dim\""))
            .count();
        assert_eq!(dims, 3 * 3, "three lines with two end ticks each");
        for label in [
            "advance 100 m",
            "transfer 100 m",
            "tactical diameter 200 m (3.226 L)",
        ] {
            assert!(f.svg.contains(&format!(">{label}</text>")), "{label}");
        }
        // Sparse hulls: at the order, 90 deg and 180 deg only.
        let hull = f
            .svg
            .lines()
            .filter(|l| l.contains("stroke-dasharray=\"2 3\"") && l.contains("class=\"series\""))
            .count();
        assert_eq!(hull, 3, "three hull outlines");
    }
}
