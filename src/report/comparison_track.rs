//! The horizontal track of a compared case drawn over the reference's track: for a turning
//! circle the figure a naval architect compares first, where channel overlays of x0 and y0
//! against time hide the shape of the turn.
//!
//! Drawn where the manoeuvre's section draws a track (turning circles, horizontal zig-zags and
//! steps) and the reference file has both horizontal positions (`x0_m`, `y0_m`); a reference
//! without them is a note, not a silent omission. The chart is the section's track chart
//! ([`super::track::track_chart`]: north up, east across, equal scales, the turning-circle
//! marks and dimension lines of subsim's run) without hull outlines, and the caption names the
//! largest horizontal distance between the two tracks at the reference's times.

use super::comparison_error::errors;
use super::figure::{Figure, Shown, TRACK_H, render};
use super::figures::{Family, family_of};
use super::record::{CaseRecord, num};
use super::track::track_chart;
use crate::compare::ReferenceSeries;
use crate::metrics::Metrics;
use crate::physics::channels::Channel;
use crate::physics::sample::Sample;

/// The reference channels the overlay needs.
const POSITION: [&str; 2] = ["x0_m", "y0_m"];

/// Whether a case of this family gets a track overlay, and whether as a turning circle.
fn track_family(case: &CaseRecord) -> Option<bool> {
    match family_of(case).ok()? {
        Family::Turning => Some(true),
        Family::Horizontal | Family::ZigzagHorizontal => Some(false),
        _ => None,
    }
}

/// The largest horizontal distance [m] between subsim's track and the reference's, at the
/// reference times both cover (subsim's position interpolated as the comparison does).
pub fn largest_distance(ours: &[Sample], reference: &[Sample]) -> Option<f64> {
    let [x, y] = POSITION.map(|n| Channel::by_name(n).expect("a trace channel"));
    let (dx, dy) = (errors(x, ours, reference), errors(y, ours, reference));
    dx.iter()
        .zip(&dy)
        .map(|(a, b)| a.1.hypot(b.1))
        .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))))
}

/// The track overlay of `case` against its reference, `None` when the section draws no track
/// for it; `Err` is a note (a reference without the horizontal position, a chart that failed).
/// `reference_metrics` are the reference's values of the metrics the comparison checked: the
/// caption lists each track's advance, transfer and tactical diameter from them.
pub fn track_overlay(
    case: &CaseRecord,
    reference_metrics: Metrics,
    ours: &[Sample],
    series: &ReferenceSeries,
    reference: &[Sample],
    reference_file: &str,
) -> Option<Result<Figure, String>> {
    let turning = track_family(case)?;
    let missing: Vec<&str> = POSITION
        .into_iter()
        .filter(|n| !series.channels.contains_key(*n))
        .collect();
    if !missing.is_empty() {
        return Some(Err(format!(
            "{}: no track overlay: the reference {reference_file} has no {} channel",
            case.id,
            missing.join(" or ")
        )));
    }
    // Requirement limits belong to the section's track; the overlay shows agreement only.
    let mut now = case.clone();
    now.verdicts.clear();
    let mut then = now.clone();
    then.id = "reference".into();
    then.metrics = reference_metrics;
    let shown = [
        Shown {
            case: &now,
            samples: ours.to_vec(),
            channels: Vec::new(),
            label: "subsim".into(),
            colour: 0,
            baseline: None,
        },
        Shown {
            case: &then,
            samples: reference.to_vec(),
            channels: Vec::new(),
            label: "reference".into(),
            colour: 1,
            baseline: None,
        },
    ];
    let (mut chart, caption) = track_chart(&shown, None, turning);
    chart.title = format!("{}: track against the reference", case.id);
    let distance = largest_distance(ours, reference)
        .map_or("the tracks share no time".to_string(), |d| {
            format!("largest distance between the tracks {} m", num(d))
        });
    let caption = format!(
        "{caption} subsim's run of {} and {reference_file} overlaid; {distance} (at the reference's times).",
        case.id
    );
    Some(render(&chart, TRACK_H, caption))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::ReferenceSeries;

    /// A starboard turn of radius `radius` [m] from the origin heading north, at 1 s steps.
    fn turn(radius: f64, secs: usize) -> Vec<Sample> {
        (0..=secs)
            .map(|i| {
                let t = i as f64;
                let a = 0.02 * t;
                Sample {
                    t,
                    x0: radius * a.sin(),
                    y0: radius * (1.0 - a.cos()),
                    psi: a,
                    ..Sample::default()
                }
            })
            .collect()
    }

    fn turning_case() -> CaseRecord {
        let mut c = CaseRecord {
            id: "turn-5kn".into(),
            manoeuvre: "turn".into(),
            kind: "turning_circle".into(),
            params: serde_json::json!({"speed_kn": 5, "rudder_deg": 20})
                .as_object()
                .cloned()
                .unwrap(),
            ..CaseRecord::default()
        };
        for (k, v) in [
            ("advance_m", 100.0),
            ("transfer_m", 100.0),
            ("tactical_diameter_m", 200.0),
            ("time_to_90_s", 78.5),
        ] {
            c.metrics.insert(k, v);
        }
        c
    }

    fn reference_metrics() -> Metrics {
        let mut m = Metrics::default();
        m.insert("advance_m", 103.0);
        m
    }

    #[test]
    fn the_largest_distance_is_the_horizontal_one_at_the_reference_times() {
        let ours = turn(100.0, 300);
        let mut reference = turn(100.0, 300);
        // 3 m north and 4 m east at one reference time: 5 m.
        reference[120].x0 += 3.0;
        reference[120].y0 -= 4.0;
        let d = largest_distance(&ours, &reference).unwrap();
        assert!((d - 5.0).abs() < 1e-9, "{d}");
        assert_eq!(largest_distance(&ours, &[]), None);
    }

    #[test]
    fn a_turning_circle_gets_both_tracks_with_the_distance_in_the_caption() {
        let ours = turn(100.0, 300);
        let mut reference = turn(101.0, 300);
        reference.truncate(250);
        let series = ReferenceSeries::from_samples(&reference);
        let f = track_overlay(
            &turning_case(),
            reference_metrics(),
            &ours,
            &series,
            &reference,
            "r.txt",
        )
        .expect("a turning circle has a track")
        .expect("a figure");
        assert!(
            f.title.contains("track against the reference"),
            "{}",
            f.title
        );
        let named: Vec<&str> = f
            .svg
            .lines()
            .filter(|l| l.contains("class=\"series\""))
            .collect();
        assert!(named.len() >= 2, "two tracks: {}", f.svg);
        assert!(f.svg.contains(">subsim</text>") && f.svg.contains(">reference</text>"));
        let expected = largest_distance(&ours, &reference).unwrap();
        assert!(expected > 1.0);
        assert!(
            f.caption.contains(&format!(
                "largest distance between the tracks {} m",
                num(expected)
            )),
            "{}",
            f.caption
        );
        // The reference's own advance from the metric comparison, not subsim's.
        assert!(
            f.caption.contains("reference: advance 103 m"),
            "{}",
            f.caption
        );
        // No hull outlines (dotted) on the overlay.
        assert!(!f.svg.contains("stroke-dasharray=\"2 3\""), "{}", f.svg);
    }

    #[test]
    fn a_reference_without_positions_is_a_note_and_a_vertical_manoeuvre_has_no_track() {
        let ours = turn(100.0, 100);
        let mut series = ReferenceSeries::from_samples(&ours);
        series.channels.remove("y0_m");
        let e = track_overlay(
            &turning_case(),
            reference_metrics(),
            &ours,
            &series,
            &ours,
            "r.txt",
        )
        .unwrap()
        .unwrap_err();
        assert_eq!(
            e,
            "turn-5kn: no track overlay: the reference r.txt has no y0_m channel"
        );
        let dive = CaseRecord {
            kind: "stern_plane_deflection".into(),
            params: serde_json::json!({"speed_kn": 5, "stern_deg": 10})
                .as_object()
                .cloned()
                .unwrap(),
            ..turning_case()
        };
        let full = ReferenceSeries::from_samples(&ours);
        assert!(track_overlay(&dive, reference_metrics(), &ours, &full, &ours, "r.txt").is_none());
    }
}
