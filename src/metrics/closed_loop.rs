//! Closed-loop metrics of a run steered by the autopilot, all over the whole run from t = 0.
//!
//! | metric | definition |
//! |---|---|
//! | `max_depth_error_m`, `rms_depth_error_m` | largest and RMS \|z0 - ordered depth\| (a held depth; not for a depth change) |
//! | `max_abs_stern_deg`, `max_abs_bow_deg` | largest \|delta_s\| (mixed stern-plane angle) and \|delta_b\| |
//! | `plane_saturation_pct` | share of the run during which a mode the autopilot drives is commanded at its travel limit (the autopilot's own commands, channel `ap_saturated`) |
//! | `depth_overshoot_m` | depth change: largest excursion beyond the ordered depth, 0 if none |
//! | `heading_overshoot_deg` | course change: largest heading excursion beyond the ordered heading, 0 if none |
//! | `time_to_90pct_s` | first time 90 % of the ordered change is reached |
//! | `settling_time_s` | time of the last entry into +-1 m (+-1 deg) of the order after which the value stays inside to the end of the run; not reached if that entry lies in the last 60 s |
//!
//! Crossing times are interpolated linearly between samples; the time shares weight each sample
//! interval by the mean of its end values (trapezoid rule).

use super::value::Metrics;
use crate::physics::sample::Sample;

/// What the closed-loop metrics compare with.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClosedLoopParams {
    /// The held depth [m] (a depth autopilot holding a depth, not changing it).
    pub held_depth_m: Option<f64>,
    /// The ordered depth of a depth change [m].
    pub depth_target_m: Option<f64>,
    /// The ordered heading of a course change [rad] (same frame as psi).
    pub heading_target_rad: Option<f64>,
    /// Index in [`Sample::extra`] of the autopilot's saturation flag (0/1), when traced.
    pub saturated_channel: Option<usize>,
}

/// Band of the settling times: 1 m in depth, 1 deg in heading.
pub const DEPTH_BAND_M: f64 = 1.0;
pub const HEADING_BAND_RAD: f64 = std::f64::consts::PI / 180.0;
/// A settling entry in the last this-many seconds is not taken as settled.
const SETTLE_MARGIN_S: f64 = 60.0;

/// The closed-loop metrics of `samples` (see the module docs).
pub fn closed_loop(samples: &[Sample], p: &ClosedLoopParams) -> Metrics {
    let mut m = Metrics::new();
    if let Some(zc) = p.held_depth_m {
        let err = |s: &Sample| (s.z0 - zc).abs();
        m.insert(
            "max_depth_error_m",
            samples.iter().map(err).reduce(f64::max),
        );
        m.insert(
            "rms_depth_error_m",
            time_mean(samples, |s| err(s).powi(2)).map(f64::sqrt),
        );
    }
    m.insert(
        "max_abs_stern_deg",
        samples
            .iter()
            .map(|s| s.ds.abs().to_degrees())
            .reduce(f64::max),
    );
    m.insert(
        "max_abs_bow_deg",
        samples
            .iter()
            .map(|s| s.delta_b.abs().to_degrees())
            .reduce(f64::max),
    );
    m.insert(
        "plane_saturation_pct",
        p.saturated_channel
            .and_then(|k| time_mean(samples, |s| s.extra[k]))
            .map(|x| 100.0 * x),
    );
    if let Some(target) = p.depth_target_m {
        change_metrics(
            &mut m,
            samples,
            |s| s.z0,
            target,
            DEPTH_BAND_M,
            "depth_overshoot_m",
            1.0,
        );
    }
    if let Some(target) = p.heading_target_rad {
        change_metrics(
            &mut m,
            samples,
            |s| s.psi,
            target,
            HEADING_BAND_RAD,
            "heading_overshoot_deg",
            180.0 / std::f64::consts::PI,
        );
    }
    m
}

/// The time mean of `f` over the run (trapezoid rule); `None` for fewer than two samples.
fn time_mean(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Option<f64> {
    let (first, last) = (samples.first()?, samples.last()?);
    let span = last.t - first.t;
    if span <= 0.0 {
        return None;
    }
    let sum: f64 = samples
        .windows(2)
        .map(|w| 0.5 * (f(&w[0]) + f(&w[1])) * (w[1].t - w[0].t))
        .sum();
    Some(sum / span)
}

/// Overshoot, time to 90 % and settling time of a change of `value` to `target`, the overshoot
/// reported in the unit `scale` gives.
fn change_metrics(
    m: &mut Metrics,
    samples: &[Sample],
    value: impl Fn(&Sample) -> f64,
    target: f64,
    band: f64,
    overshoot_name: &str,
    scale: f64,
) {
    let Some(first) = samples.first() else {
        m.insert(overshoot_name, None::<f64>);
        m.insert("time_to_90pct_s", None::<f64>);
        m.insert("settling_time_s", None::<f64>);
        return;
    };
    let start = value(first);
    let dir = (target - start).signum();
    let beyond = samples
        .iter()
        .map(|s| ((value(s) - target) * dir).max(0.0))
        .fold(0.0, f64::max);
    m.insert(overshoot_name, beyond * scale);
    let goal = 0.9 * (target - start).abs();
    let progress = |s: &Sample| (value(s) - start) * dir;
    let t90 = samples.windows(2).find_map(|w| {
        let (a, b) = (progress(&w[0]), progress(&w[1]));
        (a < goal && b >= goal).then(|| w[0].t + (goal - a) / (b - a) * (w[1].t - w[0].t))
    });
    m.insert("time_to_90pct_s", t90);
    let outside = |s: &Sample| (value(s) - target).abs() > band;
    let last = samples.last().map_or(0.0, |s| s.t);
    let settle = match samples.iter().rposition(outside) {
        None => Some(first.t),
        Some(k) if k + 1 == samples.len() => None,
        Some(k) => {
            let (a, b) = (&samples[k], &samples[k + 1]);
            let (ea, eb) = ((value(a) - target).abs(), (value(b) - target).abs());
            let f = if ea > eb {
                (ea - band) / (ea - eb)
            } else {
                1.0
            };
            Some(a.t + f.clamp(0.0, 1.0) * (b.t - a.t))
        }
    };
    m.insert(
        "settling_time_s",
        settle.filter(|t| last - t >= SETTLE_MARGIN_S),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(f: impl Fn(f64) -> (f64, f64)) -> Vec<Sample> {
        (0..=800)
            .map(|k| {
                let t = k as f64 * 0.5;
                let (z, sat) = f(t);
                let mut s = Sample {
                    t,
                    z0: z,
                    psi: z.to_radians(),
                    ds: 0.1,
                    delta_b: -0.2,
                    ..Sample::default()
                };
                s.extra[0] = sat;
                s
            })
            .collect()
    }

    /// A first-order approach from 150 m to 100 m with time constant 40 s and a 5 m half-sine
    /// bump upwards between 100 and 140 s that takes it beyond the order: every figure by hand.
    #[test]
    fn depth_change_figures_by_hand() {
        let samples = run(|t| {
            let z = 100.0 + 50.0 * (-t / 40.0).exp();
            let bump = if (100.0..=140.0).contains(&t) {
                -5.0 * ((t - 100.0) / 40.0 * std::f64::consts::PI).sin()
            } else {
                0.0
            };
            (z + bump, if t < 40.0 { 1.0 } else { 0.0 })
        });
        let m = closed_loop(
            &samples,
            &ClosedLoopParams {
                depth_target_m: Some(100.0),
                saturated_channel: Some(0),
                ..Default::default()
            },
        );
        // 90 % of 50 m: exp(-t/40) = 0.1, t = 40 ln 10 = 92.1 s
        let t90 = m.number("time_to_90pct_s").unwrap();
        assert!((t90 - 40.0 * 10f64.ln()).abs() < 0.05, "{t90}");
        // overshoot: about the bump's 5 m at t = 120 s less the remaining 50 exp(-3) = 2.49 m
        // (the peak sits slightly later, where the decay is slower: a little more)
        let o = m.number("depth_overshoot_m").unwrap();
        assert!(o >= 5.0 - 50.0 * (-3.0f64).exp() - 1e-9 && o < 2.6, "{o}");
        // saturated for 40 s of 400 s
        let sat = m.number("plane_saturation_pct").unwrap();
        assert!((sat - 10.0).abs() < 0.2, "{sat}");
        assert!((m.number("max_abs_stern_deg").unwrap() - 0.1f64.to_degrees()).abs() < 1e-12);
        assert!((m.number("max_abs_bow_deg").unwrap() - 0.2f64.to_degrees()).abs() < 1e-12);
        // the bump leaves the 1 m band; it re-enters for good at its end (t ~ 140 s) or when
        // the approach enters the band (50 exp(-t/40) = 1 at 156.5 s), whichever is later
        let ts = m.number("settling_time_s").unwrap();
        assert!((ts - 40.0 * 50f64.ln()).abs() < 0.3, "{ts}");
    }

    #[test]
    fn held_depth_errors_and_unsettled_runs() {
        let samples = run(|t| (150.0 + (t / 10.0).sin(), 0.0));
        let m = closed_loop(
            &samples,
            &ClosedLoopParams {
                held_depth_m: Some(150.0),
                depth_target_m: Some(151.5),
                ..Default::default()
            },
        );
        assert!((m.number("max_depth_error_m").unwrap() - 1.0).abs() < 1e-3);
        // RMS of a sine over many periods: 1/sqrt 2
        let rms = m.number("rms_depth_error_m").unwrap();
        assert!((rms - 0.5f64.sqrt()).abs() < 0.02, "{rms}");
        // never within 1 m of 151.5 m for good: not reached
        assert!(m.get("settling_time_s").unwrap().is_not_reached());
        assert!(m.get("plane_saturation_pct").unwrap().is_not_reached());
    }

    #[test]
    fn course_change_in_degrees() {
        let samples = run(|t| (90.0 * (1.0 - (-t / 30.0).exp()), 0.0));
        let m = closed_loop(
            &samples,
            &ClosedLoopParams {
                heading_target_rad: Some(90f64.to_radians()),
                ..Default::default()
            },
        );
        assert_eq!(m.number("heading_overshoot_deg"), Some(0.0));
        let ts = m.number("settling_time_s").unwrap();
        assert!((ts - 30.0 * 90f64.ln()).abs() < 0.3, "{ts}");
    }
}
