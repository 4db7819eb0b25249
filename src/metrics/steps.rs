//! Metrics of the step responses (thesis Sec. 6.2 bow-plane steps, 7.5.1 rudder steps, 7.5.2
//! stern-plane steps), of the straight-line run (Sec. 6.1, one step from t = 0) and of the
//! meander (Sec. 7.1).
//!
//! Steps ([`steps`]): the run is cut at the first sample and at every scheduled switch
//! (`event = false`) inside it; step i runs from its start to the next one (the last to the end of
//! the run). Its steady window is the last [`StepParams::steady_fraction`] (20 %) of it, and
//! "mean" is the time average of the linear interpolant over that window.
//!
//! | metric | definition |
//! |---|---|
//! | `step_starts_s` | the step start times |
//! | `steady_yaw_rate_degps` | per step, mean r |
//! | `steady_theta_deg` | per step, mean theta |
//! | `steady_depth_rate_mps` | per step, mean dz0/dt = (z0(end) - z0(start of window)) / window length |
//! | `depth_change_m` | z0(t_end) - z0(t0): the depth drift (`thesis_reported.yaml`) |
//! | `heading_change_deg` | psi(t_end) - psi(t0), psi unwrapped: the heading drift |
//! | `J_steady`, `Q_steady_kNm` | mean J and Q over the steady window of the last step |
//!
//! Meander ([`meander`]): after the planes are reset (the first located event, or
//! [`MeanderParams::t_reset`]) the pitch oscillates about an equilibrium theta_e that is not
//! known beforehand. With the peaks p_0, p_1, ... after the reset ([`Series::peaks`]) the
//! peak-to-peak heights h_k = abs(p_k+1 - p_k) do not depend on theta_e; for a linear damped
//! oscillation h_k+1 / h_k = exp(-delta/2) with delta the logarithmic decrement per period, so
//! from N >= 2 heights (3 peaks)
//!
//! ```text
//! delta = 2 / (N - 1) * ln(h_0 / h_(N-1))        (the mean over successive half periods)
//! ```
//!
//! | metric | definition |
//! |---|---|
//! | `planes_reset_at_s` | the reset time |
//! | `pitch_peaks_after_reset_deg`, `pitch_peak_times_after_reset_s` | the peaks after it, signed |
//! | `pitch_log_decrement` | delta [-], not reached with fewer than 3 peaks |
//! | `pitch_oscillation_decays` | delta > 0 |

use super::series::{Interpolation, Series, heading};
use super::value::Metrics;
use crate::physics::sample::Sample;
use crate::physics::simulate::SwitchRecord;

/// Inputs of [`steps`] besides the samples and switches.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepParams {
    /// Share of each step, at its end, over which steady values are averaged.
    pub steady_fraction: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            steady_fraction: 0.2,
        }
    }
}

/// The step metrics of the module table, in that order.
pub fn steps(samples: &[Sample], switches: &[SwitchRecord], p: &StepParams) -> Metrics {
    let lin = Interpolation::Linear;
    let mut starts: Vec<f64> = Vec::new();
    let mut windows: Vec<(f64, f64)> = Vec::new();
    if let (Some(first), Some(last)) = (samples.first(), samples.last())
        && samples.len() >= 2
    {
        let (t0, t_end) = (first.t, last.t);
        starts.push(t0);
        let mut inner: Vec<f64> = switches
            .iter()
            .filter(|s| !s.event && s.t > t0 && s.t < t_end)
            .map(|s| s.t)
            .collect();
        inner.sort_by(f64::total_cmp);
        inner.dedup();
        starts.extend(inner);
        let f = p.steady_fraction.clamp(0.0, 1.0);
        windows = starts
            .iter()
            .enumerate()
            .map(|(i, &a)| {
                let b = starts.get(i + 1).copied().unwrap_or(t_end);
                (b - f * (b - a), b)
            })
            .collect();
    }
    let per_step = |f: fn(&Sample) -> f64, scale: f64| -> Vec<f64> {
        let s = Series::of(samples, f);
        windows
            .iter()
            .filter_map(|&(a, b)| s.mean(a, b).map(|v| v * scale))
            .collect()
    };
    let z = Series::of(samples, |s| s.z0);
    let depth_rate: Vec<f64> = windows
        .iter()
        .filter_map(|&(a, b)| Some((z.at(b, lin)? - z.at(a, lin)?) / (b - a)))
        .collect();
    let psi = heading(samples);
    let change = |s: &Series| Some(s.y.last()? - s.y.first()?).filter(|_| s.len() >= 2);
    let last_mean = |f: fn(&Sample) -> f64| {
        let &(a, b) = windows.last()?;
        Series::of(samples, f).mean(a, b)
    };

    let mut m = Metrics::new();
    m.insert("step_starts_s", starts.clone());
    m.insert(
        "steady_yaw_rate_degps",
        per_step(|s| s.r, 1f64.to_degrees()),
    );
    m.insert("steady_theta_deg", per_step(|s| s.theta, 1f64.to_degrees()));
    m.insert("steady_depth_rate_mps", depth_rate);
    m.insert("depth_change_m", change(&z));
    m.insert("heading_change_deg", change(&psi).map(f64::to_degrees));
    m.insert("J_steady", last_mean(|s| s.j));
    m.insert("Q_steady_kNm", last_mean(|s| s.torque).map(|q| q / 1000.0));
    m
}

/// Inputs of [`meander`] besides the samples and switches.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct MeanderParams {
    /// Time the planes return to 0 [s]; `None`: the first located event (`event = true`).
    pub t_reset: Option<f64>,
    /// Hysteresis of the peak detection [rad] (0: every strict reversal).
    pub peak_hysteresis: f64,
}

/// The meander metrics of the module table, in that order.
pub fn meander(samples: &[Sample], switches: &[SwitchRecord], p: &MeanderParams) -> Metrics {
    let t_reset = p
        .t_reset
        .or_else(|| switches.iter().find(|s| s.event).map(|s| s.t));
    let theta = Series::of(samples, |s| s.theta);
    let peaks: Vec<_> = match t_reset {
        Some(tr) => theta
            .peaks(p.peak_hysteresis)
            .into_iter()
            .filter(|pk| pk.t > tr)
            .collect(),
        None => Vec::new(),
    };
    let heights: Vec<f64> = peaks
        .windows(2)
        .map(|w| (w[1].value - w[0].value).abs())
        .collect();
    let decrement = match heights.as_slice() {
        [first, .., last] if *first > 0.0 && *last > 0.0 => {
            Some(2.0 / (heights.len() - 1) as f64 * (first / last).ln())
        }
        _ => None,
    };

    let mut m = Metrics::new();
    m.insert("planes_reset_at_s", t_reset);
    m.insert(
        "pitch_peaks_after_reset_deg",
        peaks
            .iter()
            .map(|pk| pk.value.to_degrees())
            .collect::<Vec<_>>(),
    );
    m.insert(
        "pitch_peak_times_after_reset_s",
        peaks.iter().map(|pk| pk.t).collect::<Vec<_>>(),
    );
    m.insert("pitch_log_decrement", decrement);
    match decrement {
        Some(d) => m.insert("pitch_oscillation_decays", d > 0.0),
        None => m.insert("pitch_oscillation_decays", None),
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::testing::{grid, read_reference};
    use approx::assert_abs_diff_eq;

    const TAU: f64 = 10.0;

    /// The first-order response to the levels `levels` (one per 100 s step) from 0, and its
    /// exact mean over [a, b] within step k.
    fn response(levels: &[f64], t: f64) -> f64 {
        let mut y = 0.0;
        for (k, &target) in levels.iter().enumerate() {
            let s = 100.0 * k as f64;
            let dt = (t - s).min(100.0);
            if dt < 0.0 {
                break;
            }
            y = target + (y - target) * (-dt / TAU).exp();
        }
        y
    }

    fn exact_mean(levels: &[f64], k: usize, a: f64, b: f64) -> f64 {
        let s = 100.0 * k as f64;
        let y0 = response(levels, s);
        let target = levels[k];
        let decay = TAU * ((-(a - s) / TAU).exp() - (-(b - s) / TAU).exp()) / (b - a);
        target + (y0 - target) * decay
    }

    const R: [f64; 4] = [-0.01, -0.005, 0.006, 0.011];
    const TH: [f64; 4] = [0.1, 0.05, -0.05, -0.1];

    fn step_run() -> Vec<Sample> {
        grid(0.5, 400.0)
            .map(|t| Sample {
                t,
                r: response(&R, t),
                theta: response(&TH, t),
                z0: 200.0 + 0.1 * t,
                psi: 0.01 * t,
                j: 0.6,
                torque: 9000.0,
                ..Sample::default()
            })
            .collect()
    }

    fn step_switches() -> Vec<SwitchRecord> {
        let mut s: Vec<SwitchRecord> = [0.0, 100.0, 200.0, 300.0]
            .into_iter()
            .map(|t| SwitchRecord { t, event: false })
            .collect();
        s.push(SwitchRecord {
            t: 150.0,
            event: true,
        });
        s
    }

    #[test]
    fn per_step_steady_values_are_means_over_the_last_fifth() {
        let m = steps(&step_run(), &step_switches(), &StepParams::default());
        assert_eq!(m.list("step_starts_s").unwrap(), [0.0, 100.0, 200.0, 300.0]);
        let yaw = m.list("steady_yaw_rate_degps").unwrap();
        let pitch = m.list("steady_theta_deg").unwrap();
        for k in 0..4 {
            let (a, b) = (100.0 * k as f64 + 80.0, 100.0 * (k + 1) as f64);
            let r = exact_mean(&R, k, a, b).to_degrees();
            assert_abs_diff_eq!(yaw[k], r, epsilon = 1e-6);
            assert_abs_diff_eq!(
                pitch[k],
                exact_mean(&TH, k, a, b).to_degrees(),
                epsilon = 1e-6
            );
        }
        for rate in m.list("steady_depth_rate_mps").unwrap() {
            assert_abs_diff_eq!(*rate, 0.1, epsilon = 1e-12);
        }
        assert_abs_diff_eq!(m.number("depth_change_m").unwrap(), 40.0, epsilon = 1e-9);
        assert_abs_diff_eq!(
            m.number("heading_change_deg").unwrap(),
            4f64.to_degrees(),
            epsilon = 1e-9
        );
        assert_abs_diff_eq!(m.number("J_steady").unwrap(), 0.6, epsilon = 1e-12);
        assert_abs_diff_eq!(m.number("Q_steady_kNm").unwrap(), 9.0, epsilon = 1e-12);
    }

    #[test]
    fn steps_on_short_runs() {
        let m = steps(&[], &step_switches(), &StepParams::default());
        assert_eq!(m.list("step_starts_s"), Some(&[][..]));
        assert!(m.get("J_steady").unwrap().is_not_reached());
        let m = steps(&step_run()[..1], &step_switches(), &StepParams::default());
        assert!(m.get("depth_change_m").unwrap().is_not_reached());
    }

    #[test]
    fn reference_straight_line_reproduces_thesis_reported() {
        let m = steps(
            &read_reference("straight_line"),
            &[],
            &StepParams::default(),
        );
        assert_abs_diff_eq!(m.number("depth_change_m").unwrap(), -2.759, epsilon = 0.005);
        assert_abs_diff_eq!(m.number("J_steady").unwrap(), 0.6356, epsilon = 0.0005);
        assert_abs_diff_eq!(m.number("Q_steady_kNm").unwrap(), 9.229, epsilon = 0.01);
    }

    /// theta falls linearly to -5 deg at t_r, then theta_e + C e^(-sigma t') cos(omega t' + phi0)
    /// with value and slope continuous at the reset.
    fn meander_run(sigma: f64) -> (Vec<Sample>, f64) {
        let (t_r, rate) = (20.3, (-5f64).to_radians() / 20.3);
        let (theta_e, omega) = ((-0.4f64).to_radians(), 2.0 * std::f64::consts::PI / 40.0);
        let a = (-5f64).to_radians() - theta_e;
        let b = -(rate + sigma * a) / omega;
        let (c, phi0) = (a.hypot(b), b.atan2(a));
        let samples = grid(0.5, 200.0)
            .map(|t| {
                let theta = if t <= t_r {
                    rate * t
                } else {
                    let tp = t - t_r;
                    theta_e + c * (-sigma * tp).exp() * (omega * tp + phi0).cos()
                };
                Sample {
                    t,
                    theta,
                    ..Sample::default()
                }
            })
            .collect();
        // Peaks of e^(-sigma t) cos(omega t + phi0) are pi/omega apart, heights in ratio
        // e^(-sigma pi / omega): delta = 2 pi sigma / omega.
        (samples, 2.0 * std::f64::consts::PI * sigma / omega)
    }

    #[test]
    fn meander_log_decrement_of_a_damped_oscillation() {
        let reset = [SwitchRecord {
            t: 20.3,
            event: true,
        }];
        let (samples, delta) = meander_run(0.02);
        let m = meander(&samples, &reset, &MeanderParams::default());
        assert_eq!(m.number("planes_reset_at_s"), Some(20.3));
        let peaks = m.list("pitch_peaks_after_reset_deg").unwrap();
        assert!(peaks.len() >= 8, "{peaks:?}");
        assert!(
            peaks[0] < -5.0,
            "the first peak is the overshoot: {peaks:?}"
        );
        assert_abs_diff_eq!(
            m.number("pitch_log_decrement").unwrap(),
            delta,
            epsilon = 2e-3 * delta
        );
        assert_eq!(m.get("pitch_oscillation_decays"), Some(&true.into()));

        let (samples, delta) = meander_run(-0.005);
        let m = meander(&samples, &reset, &MeanderParams::default());
        let d = m.number("pitch_log_decrement").unwrap();
        assert_abs_diff_eq!(d, delta, epsilon = 2e-3 * delta.abs());
        assert_eq!(m.get("pitch_oscillation_decays"), Some(&false.into()));

        let m = meander(&samples, &[], &MeanderParams::default());
        assert!(m.get("planes_reset_at_s").unwrap().is_not_reached());
        assert!(m.get("pitch_oscillation_decays").unwrap().is_not_reached());
    }
}
