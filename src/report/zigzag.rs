//! The zig-zag figure of one case: the zig-zag angle (heading change, or pitch for the
//! vertical zig-zag) and the order (rudder or stern planes) against time, the check angles,
//! the peaks after every execute marked with their overshoot, and the overshoot requirements
//! drawn at check angle + limit on the side of their peak. The run is shown up to a little after the last peak: after
//! its last execute the order stands and the boat keeps turning.

use super::figure::{Figure, Shown, TIME_H, faint_series, pts, render, span};
use super::record::{VerdictView, num};
use crate::campaign::requirement::Status;
use crate::physics::sample::Sample;
use crate::plot::{Annotation, LimitLine, LineChart, LineStyle, Series};

/// The peaks of a zig-zag angle: after execute k (at `executes[k]`) the extreme of
/// d * angle until the next execute (or the end), d the sign of the angle at the execute
/// (as in `metrics::zigzag`). Returns (t, angle).
pub fn zigzag_peaks(t: &[f64], angle: &[f64], executes: &[f64]) -> Vec<(f64, f64)> {
    let mut peaks = Vec::new();
    for (k, &tk) in executes.iter().enumerate() {
        let end = executes.get(k + 1).copied().unwrap_or(f64::INFINITY);
        let window: Vec<usize> = (0..t.len())
            .filter(|&i| t[i] >= tk && t[i] <= end)
            .collect();
        let Some(&i0) = window.first() else {
            continue;
        };
        let d = if angle[i0] < 0.0 { -1.0 } else { 1.0 };
        if let Some(&i) = window
            .iter()
            .max_by(|&&a, &&b| (d * angle[a]).total_cmp(&(d * angle[b])))
            && i + 1 < t.len()
        {
            // A peak at the last sample of the run is not reached.
            peaks.push((t[i], angle[i]));
        }
    }
    peaks
}

/// Zig-zag angle and order of one case, the check angles drawn under them (dotted, so that an
/// order plateau at the check angle stays visible), each peak marked with its overshoot beyond
/// the check angle (red when its requirement fails), overshoot limits drawn on the side of
/// their peak, and the baseline run's angle and order faintly behind.
pub fn zigzag_figure(s: &Shown<'_>, vertical: bool) -> Result<Figure, String> {
    let c = s.case;
    let psi0 = s.samples[0].psi;
    let angle_of = move |psi0: f64| {
        move |x: &Sample| if vertical { x.theta } else { x.psi - psi0 }.to_degrees()
    };
    let angle = angle_of(psi0);
    let order = |x: &Sample| if vertical { x.ds } else { x.dr }.to_degrees();
    let (a_name, o_name, what, y_label) = if vertical {
        (
            "theta",
            "delta_s",
            "pitch and stern planes",
            "pitch theta / stern planes delta_s [deg]",
        )
    } else {
        (
            "psi - psi0",
            "delta_r",
            "heading change and rudder",
            "heading change / rudder delta_r [deg]",
        )
    };
    let check = c
        .param("switch_deg")
        .or(c.param("deflection_deg"))
        .unwrap_or(0.0);
    let executes = c.metric_list("execute_times_s");
    let all_t: Vec<f64> = s.samples.iter().map(|x| x.t).collect();
    let all_a: Vec<f64> = s.samples.iter().map(angle).collect();
    let peaks = zigzag_peaks(&all_t, &all_a, &executes);
    // After its last execute the order stands and the boat keeps turning: show the zig-zag
    // up to a little after the last peak.
    let cut = match (executes.last(), peaks.last()) {
        (Some(&te), Some(&(tp, _))) if tp >= te => (tp + 2.0 * (tp - te)).max(tp + 10.0),
        _ => f64::INFINITY,
    };
    let t1_all = all_t.last().copied().unwrap_or(0.0);
    let samples: Vec<Sample> = s.samples.iter().filter(|x| x.t <= cut).copied().collect();
    let (t0, t1) = span(samples.iter().map(|x| x.t));
    let mut chart = LineChart::new(format!("{}: zig-zag {what}", c.id), "t [s]", y_label)
        .with_series(
            Series::new(
                format!("check +-{} deg", num(check)),
                vec![
                    (t0, check),
                    (t1, check),
                    (f64::NAN, f64::NAN),
                    (t0, -check),
                    (t1, -check),
                ],
            )
            .with_colour(6)
            .with_style(LineStyle::Dotted),
        );
    if let Some(b) = &s.baseline {
        let b: Vec<Sample> = b.iter().filter(|x| x.t <= cut).copied().collect();
        if let Some(first) = b.first() {
            chart
                .series
                .push(faint_series(pts(&b, angle_of(first.psi)), 0));
            chart.series.push(faint_series(pts(&b, order), 1));
        }
    }
    chart = chart
        .with_series(Series::new(a_name, pts(&samples, angle)))
        .with_series(Series::new(o_name, pts(&samples, order)).with_colour(1));
    let overshoots = c.metric_list("overshoots_deg");
    let mut lines = Vec::new();
    let mut failing: Vec<Option<String>> = vec![None; peaks.len()];
    for v in &c.verdicts {
        let k = match v.metric.as_str() {
            "first_overshoot_deg" => 0,
            "second_overshoot_deg" => 1,
            _ => continue,
        };
        let (Some(&(_, peak)), Some(&lim)) = (peaks.get(k), v.limit_values().last()) else {
            continue;
        };
        if v.status == Status::Fail {
            failing[k] = Some(v.id.clone());
        }
        let value = peak.signum() * (check + lim);
        lines.push(LimitLine::new(value, format!("{} {}", v.id, v.limit_text)));
    }
    chart.y_limits = lines;
    for (k, &(t, peak)) in peaks.iter().enumerate() {
        let over = overshoots.get(k).copied().unwrap_or(peak.abs() - check);
        let text = match &failing[k] {
            Some(id) => format!("{} deg, {id} fails", num(over)),
            None => format!("{} deg", num(over)),
        };
        chart.annotations.push(Annotation {
            at: (t, peak),
            text,
            failing: failing[k].is_some(),
        });
    }
    let listed: Vec<String> = overshoots.into_iter().map(num).collect();
    render(
        &chart,
        TIME_H,
        format!(
            "{}: {a_name} (blue) and {o_name} (vermillion) against time{}, the check angles dotted; each peak marked with its overshoot beyond the check angle (red: its requirement fails); overshoots: {} deg. Overshoot limits are drawn at check angle + limit on the side of their peak.{}",
            s.label,
            if cut.is_finite() && cut < t1_all {
                format!(
                    " up to t = {} s (after the last execute the order stands)",
                    num(cut)
                )
            } else {
                String::new()
            },
            if listed.is_empty() {
                "-".to_string()
            } else {
                listed.join(", ")
            },
            if s.baseline.is_some() {
                " Faint: the baseline run."
            } else {
                ""
            }
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peaks_follow_the_executes() {
        // A zig-zag sampled at 1 s: executes at 2 (going negative) and 6 (going positive).
        let t: Vec<f64> = (0..12).map(f64::from).collect();
        let a = [
            0.0, -5.0, -10.0, -14.0, -12.0, -6.0, 10.0, 16.0, 17.0, 15.0, 11.0, 9.0,
        ];
        let p = zigzag_peaks(&t, &a, &[2.0, 6.0]);
        assert_eq!(p, vec![(3.0, -14.0), (8.0, 17.0)]);
        assert!(zigzag_peaks(&t, &a, &[]).is_empty());
    }
}
