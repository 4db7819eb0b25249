//! The horizontal track: x0 (north) up, y0 (east) across, equal axes, a few hull outlines at the
//! vessel's position and heading (every [`HULL_EVERY_S`], or for turning circles at the order
//! and at 90 deg and 180 deg of heading change), and for turning circles the 90 deg and 180 deg
//! points marked, dimension lines for advance, transfer and tactical diameter with their values,
//! and the limits of the requirements on them drawn in: an advance limit across the original
//! course, a transfer or tactical-diameter limit along it on the side of the turn. A baseline
//! trace is drawn faintly behind.

use super::figure::{Figure, MAX_POINTS, Shown, TRACK_H, diamonds, faint_series, render, span};
use super::record::{VerdictView, num};
use crate::metrics::MetricValue;
use crate::physics::sample::Sample;
use crate::plot::{Dimension, LimitLine, LineChart, LineStyle, Series, decimate};

/// Time between two hull outlines on a track other than a turning circle [s].
pub const HULL_EVERY_S: f64 = 60.0;

/// The plan-view hull drawn on tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hull {
    /// Overall length [m].
    pub length: f64,
    /// Largest beam [m].
    pub beam: f64,
}

impl Default for Hull {
    /// Flipper Topolino: 62 m long, 7.3 m wide.
    fn default() -> Self {
        Hull {
            length: 62.0,
            beam: 7.3,
        }
    }
}

/// Half-breadth profile of a generic submarine planform, from the stern (x/L = -0.5) to the bow
/// (x/L = 0.5), as fractions of half the beam: a tapered stern, a parallel middle body and a
/// rounded bow.
const PROFILE: [(f64, f64); 10] = [
    (-0.5, 0.05),
    (-0.46, 0.3),
    (-0.38, 0.65),
    (-0.28, 0.92),
    (-0.18, 1.0),
    (0.3, 1.0),
    (0.4, 0.93),
    (0.45, 0.8),
    (0.48, 0.55),
    (0.5, 0.0),
];

impl Hull {
    /// The closed outline in body axes (x forward, y to starboard) [m], centred on the origin.
    pub fn outline(&self) -> Vec<(f64, f64)> {
        let half = 0.5 * self.beam;
        let side = PROFILE.iter().map(|&(x, b)| (x * self.length, b * half));
        let other = PROFILE
            .iter()
            .rev()
            .map(|&(x, b)| (x * self.length, -b * half));
        let mut pts: Vec<(f64, f64)> = side.chain(other).collect();
        pts.push(pts[0]);
        pts
    }

    /// The outline placed at (x0, y0) with heading psi, as chart points (east, north).
    pub fn placed(&self, x0: f64, y0: f64, psi: f64) -> Vec<(f64, f64)> {
        let (s, c) = psi.sin_cos();
        self.outline()
            .into_iter()
            .map(|(xb, yb)| (y0 + s * xb + c * yb, x0 + c * xb - s * yb))
            .collect()
    }
}

/// Hull outlines every `every` seconds along a trace, separated by gaps, until the heading has
/// changed by a full turn (later laps would only repeat the first).
pub fn hulls(shown: &Shown<'_>, hull: Hull, every: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let Some(first) = shown.samples.first() else {
        return out;
    };
    let mut next = first.t;
    for s in &shown.samples {
        if (s.psi - first.psi).abs() > std::f64::consts::TAU {
            break;
        }
        if s.t + 1e-9 >= next {
            out.extend(hull.placed(s.x0, s.y0, s.psi));
            out.push((f64::NAN, f64::NAN));
            next += every;
        }
    }
    out
}

/// The first sample whose heading change from the start reaches `deg` (either side).
fn sample_at_heading_change<'s>(shown: &'s Shown<'_>, deg: f64) -> Option<&'s Sample> {
    let psi0 = shown.samples.first()?.psi;
    shown
        .samples
        .iter()
        .find(|s| (s.psi - psi0).abs() >= deg.to_radians())
}

/// That sample's position as a chart point (east, north).
fn at_heading_change(shown: &Shown<'_>, deg: f64) -> Option<(f64, f64)> {
    sample_at_heading_change(shown, deg).map(|s| (s.y0, s.x0))
}

/// Hull outlines of a turning circle: at the start and at 90 deg and 180 deg of heading
/// change, separated by gaps.
fn turning_hulls(shown: &Shown<'_>, hull: Hull) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let at = shown.samples.first().into_iter().chain(
        [90.0, 180.0]
            .into_iter()
            .filter_map(|d| sample_at_heading_change(shown, d)),
    );
    for s in at {
        out.extend(hull.placed(s.x0, s.y0, s.psi));
        out.push((f64::NAN, f64::NAN));
    }
    out
}

/// The dimension lines of a turning circle, in the original-course frame of the rudder order
/// (the first sample at or after the order time, which is the time of the 90 deg point less
/// `time_to_90_s`): advance along the course up to the 90 deg point, transfer across to it,
/// tactical diameter across to the 180 deg point, each labelled with its metric (and in ship
/// lengths when recorded). `who` prefixes the labels when several cases are shown.
fn turning_dimensions(s: &Shown<'_>, who: &str) -> Vec<Dimension> {
    let c = s.case;
    let (Some(p90), Some(adv), Some(tr)) = (
        sample_at_heading_change(s, 90.0),
        c.metric("advance_m"),
        c.metric("transfer_m"),
    ) else {
        return Vec::new();
    };
    let t_order = c
        .metric("time_to_90_s")
        .map_or(s.samples[0].t, |t| p90.t - t);
    let Some(o) = s.samples.iter().find(|x| x.t >= t_order - 1e-9) else {
        return Vec::new();
    };
    let side = turn_side(s);
    let (sn, cs) = o.psi.sin_cos();
    // Course c and side n in (north, east); a point `a` along and `b` across, as (east, north).
    let at = |a: f64, b: f64| (o.y0 + a * sn + b * side * cs, o.x0 + a * cs - b * side * sn);
    let with_l = |m: f64, key: &str| match c.metric(key) {
        Some(l) => format!("{} m ({} L)", num(m), num(l)),
        None => format!("{} m", num(m)),
    };
    let mut out = vec![
        Dimension {
            from: at(0.0, tr),
            to: at(adv, tr),
            label: format!("{who}advance {}", with_l(adv, "advance_L")),
        },
        Dimension {
            from: at(adv, 0.0),
            to: at(adv, tr),
            label: format!("{who}transfer {} m", num(tr)),
        },
    ];
    if let (Some(p180), Some(td)) = (
        sample_at_heading_change(s, 180.0),
        c.metric("tactical_diameter_m"),
    ) {
        // How far along the original course the 180 deg point lies.
        let along = (p180.x0 - o.x0) * cs + (p180.y0 - o.y0) * sn;
        out.push(Dimension {
            from: at(along, 0.0),
            to: at(along, td),
            label: format!(
                "{who}tactical diameter {}",
                with_l(td, "tactical_diameter_L")
            ),
        });
    }
    out
}

/// +1 for a turn to starboard, -1 to port (from the metric, else from the trace).
fn turn_side(shown: &Shown<'_>) -> f64 {
    match shown
        .case
        .metrics
        .get("turn_direction")
        .and_then(|v| match v {
            MetricValue::Text(s) => Some(s.as_str()),
            _ => None,
        }) {
        Some("port") => -1.0,
        Some("starboard") => 1.0,
        _ => match (shown.samples.first(), shown.samples.last()) {
            (Some(a), Some(b)) if b.psi < a.psi => -1.0,
            _ => 1.0,
        },
    }
}

/// The track figure of the shown cases; `turning` adds the turning-circle annotations.
pub fn track_figure(shown: &[Shown<'_>], hull: Hull, turning: bool) -> Result<Figure, String> {
    let (chart, caption) = track_chart(shown, Some(hull), turning);
    render(&chart, TRACK_H, caption)
}

/// The chart and caption of [`track_figure`], for figures that show tracks of another kind (a
/// reference overlay). Without a hull, neither outlines nor requirement limits are drawn (the
/// limits in ship lengths need it): an overlay shows how two tracks agree, and two sets of
/// outlines on top of each other would hide that.
pub fn track_chart(shown: &[Shown<'_>], hull: Option<Hull>, turning: bool) -> (LineChart, String) {
    let what = "horizontal track";
    let title = match shown {
        [one] => format!("{}: {what}", one.case.id),
        _ => format!(
            "{}: {what}",
            shown.first().map_or("", |s| s.case.manoeuvre.as_str())
        ),
    };
    let mut chart = LineChart::new(title, "y0 (east) [m]", "x0 (north) [m]");
    chart.equal_axes = true;
    let mut notes = Vec::new();
    let mut limits = false;
    let extent = shown
        .iter()
        .flat_map(|s| {
            let (n0, e0) = (s.samples[0].x0, s.samples[0].y0);
            s.samples.iter().map(move |p| (p.x0 - n0).hypot(p.y0 - e0))
        })
        .fold(0.0, f64::max)
        .max(hull.map_or(0.0, |h| h.length));
    // One case: black hulls stand out from its track; several: each in its case's colour.
    let single = shown.len() == 1;
    for s in shown {
        let hull_colour = if single { 6 } else { s.colour };
        let track: Vec<(f64, f64)> = s.samples.iter().map(|p| (p.y0, p.x0)).collect();
        if let Some(b) = s.baseline.as_ref().filter(|b| !b.is_empty()) {
            let old: Vec<(f64, f64)> = b.iter().map(|p| (p.y0, p.x0)).collect();
            chart
                .series
                .push(faint_series(decimate(&old, MAX_POINTS), s.colour));
        }
        chart = chart.with_series(
            Series::new(s.label.clone(), decimate(&track, MAX_POINTS)).with_colour(s.colour),
        );
        if let Some(hull) = hull {
            let outlines = if turning {
                turning_hulls(s, hull)
            } else {
                hulls(s, hull, HULL_EVERY_S)
            };
            chart = chart.with_series(
                Series::new("", outlines)
                    .with_colour(hull_colour)
                    .with_style(LineStyle::Dotted),
            );
        }
        if !turning {
            continue;
        }
        // Dimension lines for the first case only: four overlaid turns with three dimensions
        // each put twelve labels over the tracks; the caption gives every case's values.
        if std::ptr::eq(s, &shown[0]) {
            let who = if single {
                String::new()
            } else {
                format!("{}: ", s.label)
            };
            chart.dimensions.extend(turning_dimensions(s, &who));
        }
        let marks: Vec<(f64, f64)> = [90.0, 180.0]
            .into_iter()
            .filter_map(|d| at_heading_change(s, d))
            .collect();
        let half = 0.012 * extent;
        chart = chart.with_series(Series::new("", diamonds(&marks, (half, half))).with_colour(6));
        let m = |k: &str| {
            s.case
                .metric(k)
                .map_or("-".to_string(), |x| format!("{} m", num(x)))
        };
        notes.push(format!(
            "{}: advance {}, transfer {}, tactical diameter {}",
            s.label,
            m("advance_m"),
            m("transfer_m"),
            m("tactical_diameter_m")
        ));
        if let Some(hull) = hull {
            limits |= add_turning_limits(&mut chart, s, hull, extent);
        }
    }
    make_room_for_labels(&mut chart);
    let mut caption = if hull.is_none() {
        "Track of the body origin (north up, east across, equal scales).".to_string()
    } else if turning {
        "Track of the body origin (north up, east across, equal scales) with the hull outline (dotted) at the rudder order and at 90 deg and 180 deg of heading change.".to_string()
    } else {
        format!(
            "Track of the body origin (north up, east across, equal scales) with the hull outline (dotted) every {} s (during the first full turn).",
            num(HULL_EVERY_S)
        )
    };
    if shown.iter().any(|s| s.baseline.is_some()) {
        caption.push_str(" Faint: the baseline run.");
    }
    if turning {
        caption.push_str(
            " Black diamonds: 90 deg (advance, transfer) and 180 deg (tactical diameter) heading change; grey dimension lines: advance along the approach course, transfer and tactical diameter across it.",
        );
        if !single {
            caption.push_str(&format!(
                " Dimension lines of {} only (every case's values are at the end of this caption).",
                shown[0].label
            ));
        }
        if limits {
            caption.push_str(" Red dashed: requirement limits (advance across the approach course, transfer and tactical diameter along it).");
        }
        caption.push(' ');
        caption.push_str(&notes.join("; "));
        caption.push('.');
    }
    (chart, caption)
}

/// Widens the east range beyond a vertical limit line at the edge of the data, so that its
/// label (drawn beside the line) stays inside the frame.
fn make_room_for_labels(chart: &mut LineChart) {
    if chart.x_limits.is_empty() {
        return;
    }
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0));
    let (lo, hi) = span(xs.chain(chart.x_limits.iter().map(|l| l.value)));
    let pad = 0.25 * (hi - lo).max(1.0);
    let left = chart.x_limits.iter().any(|l| l.value <= lo);
    let right = chart.x_limits.iter().any(|l| l.value >= hi);
    chart.x_range = Some((
        lo - if left { pad } else { 0.03 * (hi - lo) },
        hi + if right { pad } else { 0.03 * (hi - lo) },
    ));
}

/// The limits of the advance, transfer and tactical-diameter requirements of one case: axis
/// lines when the approach is due north, dashed segments otherwise. Whether there was one.
fn add_turning_limits(chart: &mut LineChart, s: &Shown<'_>, hull: Hull, extent: f64) -> bool {
    let mut any = false;
    let start = &s.samples[0];
    let (sn, cs) = start.psi.sin_cos();
    let side = turn_side(s);
    let north = sn.abs() < 1e-3 && cs > 0.0;
    for v in &s.case.verdicts {
        let (along, scale) = match v.metric.as_str() {
            "advance_m" => (true, 1.0),
            "advance_L" => (true, hull.length),
            "transfer_m" | "tactical_diameter_m" => (false, 1.0),
            "tactical_diameter_L" => (false, hull.length),
            _ => continue,
        };
        for lim in v.limit_values() {
            any = true;
            let d = lim * scale;
            let label = format!("{} {}", v.id, v.limit_text);
            if north {
                let line = if along {
                    LimitLine::new(start.x0 + d, label)
                } else {
                    LimitLine::new(start.y0 + side * d, label)
                };
                let lines = if along {
                    &mut chart.y_limits
                } else {
                    &mut chart.x_limits
                };
                if !lines.iter().any(|l| (l.value - line.value).abs() < 1e-6) {
                    lines.push(line);
                }
                continue;
            }
            // Course direction c and side direction n in (north, east).
            let c = (cs, sn);
            let n = (-side * sn, side * cs);
            let (base, dir) = if along { (c, n) } else { (n, c) };
            let w = 1.1 * extent;
            let p = |t: f64| {
                (
                    start.y0 + d * base.1 + t * dir.1,
                    start.x0 + d * base.0 + t * dir.0,
                )
            };
            chart.series.push(
                Series::new(label, vec![p(-w), p(w)])
                    .with_colour(1)
                    .with_style(LineStyle::Dashed),
            );
        }
    }
    any
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hull_points_along_its_heading() {
        let hull = Hull::default();
        let o = hull.outline();
        assert_eq!(o.first(), o.last());
        let (xmin, xmax) = o
            .iter()
            .fold((0.0f64, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        assert!((xmax - xmin - 62.0).abs() < 1e-9);
        let ymax = o.iter().map(|p| p.1).fold(0.0, f64::max);
        assert!((ymax - 3.65).abs() < 1e-9);
        // Heading east (psi = 90 deg): the bow is 31 m east of the centre, at the same north.
        let placed = hull.placed(100.0, 50.0, std::f64::consts::FRAC_PI_2);
        let bow = placed
            .iter()
            .copied()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        assert!(
            (bow.0 - 81.0).abs() < 1e-9 && (bow.1 - 100.0).abs() < 1e-9,
            "{bow:?}"
        );
    }
}
