//! The error of one compared channel against time, with its tolerance band: where the overlay
//! of two curves that agree to 1e-3 shows nothing, this shows how close they are and where the
//! difference is largest.
//!
//! The error is subsim - reference at the reference's times (subsim's trace interpolated
//! linearly, as the comparison stage resamples it), within the span both cover, in the
//! channel's file unit; an angle's error is wrapped into (-180, 180] deg. The band is the
//! channel's tolerance: ±abs of a band, ±dy of a tube (whose time shift ±dt the plot does not
//! show: the caption says so), ±t of a plain number.

use serde_json::Value;

use super::figure::{Figure, TIME_H, render};
use crate::compare::interpolate;
use crate::physics::channels::Channel;
use crate::physics::sample::Sample;
use crate::plot::{Area, LegendPosition, LimitLine, LineChart, Series, decimate};

/// Points of an error curve drawn at most.
const MAX_POINTS: usize = super::figure::MAX_POINTS;

/// (t, subsim - reference) of channel `ch` at the reference times both traces cover.
pub fn errors(ch: &Channel, ours: &[Sample], reference: &[Sample]) -> Vec<(f64, f64)> {
    let (Some(first), Some(last)) = (ours.first(), ours.last()) else {
        return Vec::new();
    };
    let times: Vec<f64> = ours.iter().map(|s| s.t).collect();
    let values: Vec<f64> = ours.iter().map(|s| ch.value(s)).collect();
    let angle = ch.name.ends_with("_deg");
    reference
        .iter()
        .filter(|r| r.t >= first.t && r.t <= last.t)
        .map(|r| {
            let mut e = interpolate(&times, &values, r.t) - ch.value(r);
            if angle {
                e = wrap_deg(e);
            }
            (r.t, e)
        })
        .collect()
}

/// An angle difference in (-180, 180] deg.
fn wrap_deg(e: f64) -> f64 {
    let w = e.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

/// The half-width of the tolerance band, and what the caption adds about it.
fn band(tolerance: Option<&Value>) -> Option<(f64, &'static str)> {
    let t = tolerance?;
    if let Some(x) = t.as_f64() {
        return Some((x, ""));
    }
    match t["kind"].as_str() {
        Some("band") => t["abs"].as_f64().map(|x| (x, "")),
        Some("tube") => t["dy"].as_f64().map(|x| {
            (
                x,
                " The tube also allows a time shift, which this plot does not show.",
            )
        }),
        _ => None,
    }
}

/// The error figure of channel `ch` of case `case` against `reference_file`.
pub fn error_figure(
    case: &str,
    ch: &Channel,
    ours: &[Sample],
    reference: &[Sample],
    tolerance: Option<&Value>,
    reference_file: &str,
) -> Result<Figure, String> {
    let e = errors(ch, ours, reference);
    let unit = ch.name.rsplit_once('_').map_or("-", |(_, u)| u);
    let mut chart = LineChart::new(
        format!("{case}: {} error against the reference", ch.name),
        "t [s]",
        format!("error [{unit}]"),
    )
    .with_series(Series::new("subsim - reference", decimate(&e, MAX_POINTS)));
    // One curve, named by the axis and the caption: no legend box over the band's labels.
    chart.legend = LegendPosition::Hidden;
    let mut note = "";
    if let Some((tol, extra)) = band(tolerance).filter(|(t, _)| t.is_finite() && *t > 0.0) {
        note = extra;
        let (t0, t1) = (
            e.first().map_or(0.0, |p| p.0),
            e.last().map_or(1.0, |p| p.0),
        );
        chart.areas.push(Area {
            points: vec![(t0, -tol), (t1, -tol), (t1, tol), (t0, tol)],
            colour: 2,
        });
        chart
            .y_limits
            .push(LimitLine::new(tol, format!("+{tol} {unit}")));
        chart
            .y_limits
            .push(LimitLine::new(-tol, format!("-{tol} {unit}")));
    }
    let largest = e.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    render(
        &chart,
        TIME_H,
        format!(
            "{} of {case} minus {reference_file}, at the reference's times (largest |error| {} {unit}), with the tolerance band.{note}",
            ch.name,
            super::record::num(largest)
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trace(psi: &[(f64, f64)]) -> Vec<Sample> {
        psi.iter()
            .map(|&(t, deg)| {
                let mut s = Sample {
                    t,
                    ..Sample::default()
                };
                s.psi = deg.to_radians();
                s
            })
            .collect()
    }

    #[test]
    fn the_error_is_subsim_minus_reference_at_the_reference_times_wrapped_for_angles() {
        let ch = Channel::by_name("psi_deg").unwrap();
        let ours = trace(&[(0.0, 0.0), (2.0, 20.0), (4.0, 179.0)]);
        // 1 s: ours 10 deg; 3 s: ours 99.5 deg; 4 s: 179 - (-179) = 358 -> -2 deg; 5 s: not
        // covered by subsim.
        let reference = trace(&[(1.0, 9.0), (3.0, 100.0), (4.0, -179.0), (5.0, 0.0)]);
        let e = errors(ch, &ours, &reference);
        assert_eq!(e.len(), 3);
        for ((t, x), (te, xe)) in e.iter().zip([(1.0, 1.0), (3.0, -0.5), (4.0, -2.0)]) {
            assert_eq!(*t, te);
            assert!((x - xe).abs() < 1e-9, "{t}: {x} vs {xe}");
        }
    }

    #[test]
    fn the_band_is_the_tolerance_of_each_kind() {
        assert_eq!(band(Some(&serde_json::json!(0.5))), Some((0.5, "")));
        assert_eq!(
            band(Some(&serde_json::json!({"kind": "band", "abs": 0.25}))).map(|b| b.0),
            Some(0.25)
        );
        let tube = band(Some(
            &serde_json::json!({"kind": "tube", "dy": 1.0, "dt": 2.0}),
        ))
        .unwrap();
        assert_eq!(tube.0, 1.0);
        assert!(tube.1.contains("time shift"));
        assert_eq!(band(None), None);
    }

    #[test]
    fn the_figure_draws_the_band_and_names_the_largest_error() {
        let ch = Channel::by_name("psi_deg").unwrap();
        let ours = trace(&[(0.0, 0.0), (10.0, 10.0)]);
        let reference = trace(&[(0.0, 0.0), (5.0, 5.1), (10.0, 10.0)]);
        let tol = serde_json::json!({"kind": "band", "abs": 0.25});
        let f = error_figure("c", ch, &ours, &reference, Some(&tol), "r.csv").unwrap();
        assert!(
            f.caption.contains("largest |error| 0.1 deg"),
            "{}",
            f.caption
        );
        assert!(f.svg.contains("+0.25 deg") && f.svg.contains("-0.25 deg"));
    }
}
