//! Zig-zag metrics (IMO MSC.137(76) Sec. 4.2.2 and ITTC 7.5-04-02-01; thesis Sec. 7.4), in the
//! horizontal plane on the heading with rudder executes, or in the vertical plane on the pitch
//! with stern-plane executes.
//!
//! The zig-zag angle is the heading change psi - psi(t_start) (horizontal; psi unwrapped) or the
//! pitch theta itself (vertical: the check angle is a pitch attitude). The executes are the
//! located state events of the run: the [`SwitchRecord`]s with `event = true` at or after
//! `t_start`, at which the angle has just reached the check angle psi_c on one side. After
//! execute k at t_k the angle keeps going on that side (sign d = sign of the angle at t_k) to its
//! peak, the extreme of d * angle over [t_k, t_k+1] (or to the end of the run, where a peak at the
//! last sample is not reached), refined with the parabola of [`Series::refine`].
//!
//! | metric | definition |
//! |---|---|
//! | `execute_times_s` | t_k |
//! | `time_to_first_execute_s` | t_1 - t_start (IMO "initial turning time") |
//! | `track_at_first_execute_m` | distance travelled from t_start to t_1, the integral of V dt |
//! | `overshoots_deg` | per execute, abs(peak) - psi_c: measured against the check angle, not the rudder angle |
//! | `first_overshoot_deg`, `second_overshoot_deg` | the first two of them |
//! | `times_to_check_s` | per execute, t_peak - t_k (the time to check yaw / pitch) |
//! | `time_to_check_yaw_s` (horizontal), `time_to_check_pitch_s` (vertical) | the first of them |
//! | `periods_s` | t_k+2 - t_k, between successive executes to the same side |
//! | `period_s` | the first of them |
//! | `heading_peaks_deg` / `pitch_peaks_deg` | the successive local extrema of the zig-zag angle, signed ([`Series::peaks`]) |
//! | `depth_overshoots_m` (vertical) | per execute, abs(z0 at the first local extreme of z0 after t_k - z0(t_k)): the depth the boat keeps travelling after the planes are reversed |
//! | `first_depth_overshoot_m` (vertical) | the first of them |

use super::series::{Interpolation, Series, heading, pitch_rate};
use super::value::Metrics;
use crate::physics::sample::Sample;
use crate::physics::simulate::SwitchRecord;

/// Which zig-zag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// On heading, with the rudder.
    Horizontal,
    /// On pitch, with the stern planes.
    Vertical,
}

/// Inputs of [`zigzag`] besides the samples and switch records.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ZigZagParams {
    pub plane: Plane,
    /// The check (switch) angle psi_c or theta_c [rad], > 0.
    pub check_angle: f64,
    /// The first rudder (plane) order [s].
    pub t_start: f64,
    /// Hysteresis of the peak list [rad] (0: every strict reversal).
    pub peak_hysteresis: f64,
}

impl ZigZagParams {
    /// A zig-zag from t = 0 with check angle `check_angle` [rad].
    pub fn new(plane: Plane, check_angle: f64) -> Self {
        ZigZagParams {
            plane,
            check_angle,
            t_start: 0.0,
            peak_hysteresis: 0.0,
        }
    }
}

/// What happens after one execute.
struct AfterExecute {
    overshoot: f64,
    time_to_check: f64,
}

/// The zig-zag metrics of the module table, in that order; all present, not reached (or empty
/// lists) when the run is too short for them.
pub fn zigzag(samples: &[Sample], switches: &[SwitchRecord], p: &ZigZagParams) -> Metrics {
    let lin = Interpolation::Linear;
    let angle = match p.plane {
        Plane::Horizontal => {
            let psi = heading(samples);
            match psi.at(p.t_start, lin) {
                Some(psi0) => psi.offset(-psi0),
                None => Series::default(),
            }
        }
        Plane::Vertical => Series::with_rate(samples, |s| s.theta, pitch_rate),
    };
    let t_end = angle.t_end().unwrap_or(f64::NEG_INFINITY);
    let mut execs: Vec<f64> = switches
        .iter()
        .filter(|s| s.event && s.t >= p.t_start && s.t <= t_end)
        .map(|s| s.t)
        .collect();
    execs.sort_by(f64::total_cmp);

    let after: Vec<AfterExecute> = execs
        .iter()
        .enumerate()
        .map_while(|(k, &tk)| {
            let d = angle.at(tk, lin)?.signum();
            let to = execs.get(k + 1).copied().unwrap_or(t_end);
            let peak = angle.extreme(tk, to, d)?;
            if execs.get(k + 1).is_none() && peak.t >= t_end {
                return None;
            }
            Some(AfterExecute {
                overshoot: d * peak.value - p.check_angle,
                time_to_check: peak.t - tk,
            })
        })
        .collect();
    let overshoots: Vec<f64> = after.iter().map(|a| a.overshoot.to_degrees()).collect();
    let checks: Vec<f64> = after.iter().map(|a| a.time_to_check).collect();
    let periods: Vec<f64> = execs.windows(3).map(|w| w[2] - w[0]).collect();
    let speed = Series::of(samples, |s| s.speed);
    let track = execs.first().and_then(|&t1| speed.integral(p.t_start, t1));

    let mut m = Metrics::new();
    m.insert("execute_times_s", execs.clone());
    // The first order happened when the run reached it; each time to check and the first
    // period run from the first execute.
    let started = (p.t_start <= t_end).then_some(p.t_start);
    let first = execs.first().copied();
    m.insert_duration("time_to_first_execute_s", started, first);
    m.insert("track_at_first_execute_m", track);
    m.insert("first_overshoot_deg", overshoots.first().copied());
    m.insert("second_overshoot_deg", overshoots.get(1).copied());
    m.insert("overshoots_deg", overshoots);
    let (check_name, peaks_name) = match p.plane {
        Plane::Horizontal => ("time_to_check_yaw_s", "heading_peaks_deg"),
        Plane::Vertical => ("time_to_check_pitch_s", "pitch_peaks_deg"),
    };
    m.insert(check_name, checks.first().copied());
    m.record_start(check_name, first);
    m.insert("times_to_check_s", checks);
    m.insert_duration("period_s", first, execs.get(2).copied());
    m.insert("periods_s", periods);
    let peaks: Vec<f64> = angle
        .peaks(p.peak_hysteresis)
        .iter()
        .map(|pk| pk.value.to_degrees())
        .collect();
    m.insert(peaks_name, peaks);
    if p.plane == Plane::Vertical {
        let z = Series::of(samples, |s| s.z0);
        let z_peaks = z.peaks(0.0);
        let depth: Vec<f64> = execs
            .iter()
            .map_while(|&tk| {
                let pk = z_peaks.iter().find(|pk| pk.t > tk)?;
                Some((pk.value - z.at(tk, lin)?).abs())
            })
            .collect();
        m.insert("first_depth_overshoot_m", depth.first().copied());
        m.insert("depth_overshoots_m", depth);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::testing::grid;
    use approx::assert_abs_diff_eq;
    use std::f64::consts::PI;

    /// A zig-zag angle of half-cycles k = 0, 1, ... of period 2 pi / omega: -(-1)^k A_k sin(omega t)
    /// on [k pi, (k+1) pi] / omega. Executes where the angle reaches the check angle c on the way
    /// out: omega t_k = k pi + asin(c / A_k); peak k at the middle of half-cycle k, value
    /// -(-1)^k A_k, so overshoot k = A_k - c exactly.
    struct Zig {
        amps: Vec<f64>,
        omega: f64,
        check: f64,
    }

    impl Zig {
        fn half(&self, t: f64) -> (usize, f64) {
            let k = ((self.omega * t / PI).floor() as usize).min(self.amps.len() - 1);
            (k, if k.is_multiple_of(2) { -1.0 } else { 1.0 })
        }
        fn angle(&self, t: f64) -> (f64, f64) {
            let (k, sign) = self.half(t);
            let a = self.amps[k];
            let (s, c) = (self.omega * t).sin_cos();
            (sign * a * s.abs(), sign * a * self.omega * c * s.signum())
        }
        fn execute(&self, k: usize) -> f64 {
            (k as f64 * PI + (self.check / self.amps[k]).asin()) / self.omega
        }
        fn duration(&self) -> f64 {
            self.amps.len() as f64 * PI / self.omega
        }
        fn switches(&self) -> Vec<SwitchRecord> {
            let mut s = vec![SwitchRecord {
                t: 0.0,
                event: false,
            }];
            s.extend((0..self.amps.len()).map(|k| SwitchRecord {
                t: self.execute(k),
                event: true,
            }));
            s
        }
    }

    fn horizontal(z: &Zig, rudder: f64) -> Vec<Sample> {
        grid(0.5, z.duration())
            .map(|t| {
                let (psi, rate) = z.angle(t);
                let (k, sign) = z.half(t);
                Sample {
                    t,
                    psi,
                    r: rate,
                    speed: 2.5,
                    u: 2.5,
                    // The rudder alternates at +-delta with delta != psi_c.
                    dr: if t < z.execute(k) { -sign } else { sign } * rudder,
                    ..Sample::default()
                }
            })
            .collect()
    }

    fn zig() -> Zig {
        Zig {
            amps: vec![18.0, 22.0, 23.0, 21.5, 22.5]
                .into_iter()
                .map(f64::to_radians)
                .collect(),
            omega: 2.0 * PI / 120.0,
            check: 10f64.to_radians(),
        }
    }

    #[test]
    fn horizontal_overshoots_are_measured_against_the_check_angle() {
        let z = zig();
        let samples = horizontal(&z, 20f64.to_radians());
        let p = ZigZagParams::new(Plane::Horizontal, z.check);
        let m = zigzag(&samples, &z.switches(), &p);
        let over = m.list("overshoots_deg").unwrap();
        // The last peak (middle of the last half-cycle) is inside the run.
        assert_eq!(over.len(), 5);
        for (k, o) in over.iter().enumerate() {
            assert_abs_diff_eq!(*o, z.amps[k].to_degrees() - 10.0, epsilon = 1e-3);
        }
        assert_abs_diff_eq!(
            m.number("first_overshoot_deg").unwrap(),
            8.0,
            epsilon = 1e-3
        );
        assert_abs_diff_eq!(
            m.number("second_overshoot_deg").unwrap(),
            12.0,
            epsilon = 1e-3
        );
        let t1 = z.execute(0);
        assert_abs_diff_eq!(
            m.number("time_to_first_execute_s").unwrap(),
            t1,
            epsilon = 1e-12
        );
        assert_abs_diff_eq!(
            m.number("track_at_first_execute_m").unwrap(),
            2.5 * t1,
            epsilon = 1e-9
        );
        let check = PI / (2.0 * z.omega) - t1;
        assert_abs_diff_eq!(
            m.number("time_to_check_yaw_s").unwrap(),
            check,
            epsilon = 0.02
        );
        let period = z.execute(2) - z.execute(0);
        assert_abs_diff_eq!(m.number("period_s").unwrap(), period, epsilon = 1e-12);
        assert_eq!(m.list("periods_s").unwrap().len(), 3);
        let peaks = m.list("heading_peaks_deg").unwrap();
        assert_eq!(peaks.len(), 5);
        assert_abs_diff_eq!(peaks[0], -18.0, epsilon = 1e-3);
        assert_abs_diff_eq!(peaks[1], 22.0, epsilon = 1e-3);
    }

    #[test]
    fn times_of_a_zigzag_cut_short_are_bounded_from_their_start() {
        use crate::metrics::{EarlyValue, unreached_bound};
        let z = zig();
        let t1 = z.execute(0);
        let cut = |t_end: f64| {
            let mut samples = horizontal(&z, 20f64.to_radians());
            samples.retain(|s| s.t <= t_end);
            zigzag(
                &samples,
                &z.switches(),
                &ZigZagParams::new(Plane::Horizontal, z.check),
            )
        };
        let lower = |x: f64| Some((EarlyValue::Lower, x));
        // Cut before the first execute: the time to it is at least the run; the time to check
        // and the period have not started.
        let m = cut(5.0);
        assert!(m.get("time_to_first_execute_s").unwrap().is_not_reached());
        assert_eq!(
            unreached_bound("time_to_first_execute_s", 5.0, &m),
            lower(5.0)
        );
        assert_eq!(unreached_bound("time_to_check_yaw_s", 5.0, &m), None);
        assert_eq!(unreached_bound("period_s", 5.0, &m), None);
        // Cut after the first execute, before its peak (30 s): both run from the execute.
        let m = cut(20.0);
        assert!(m.number("time_to_first_execute_s").is_some());
        assert!(m.get("time_to_check_yaw_s").unwrap().is_not_reached());
        assert!(m.get("period_s").unwrap().is_not_reached());
        for name in ["time_to_check_yaw_s", "period_s"] {
            let (b, x) = unreached_bound(name, 20.0, &m).unwrap();
            assert_eq!(b, EarlyValue::Lower);
            assert_abs_diff_eq!(x, 20.0 - t1, epsilon = 1e-12);
        }
    }

    #[test]
    fn heading_offset_at_the_start_is_removed_and_last_open_peak_not_reached() {
        let z = zig();
        let mut samples = horizontal(&z, 0.1);
        samples.iter_mut().for_each(|s| s.psi += 1.0);
        // Cut the run before the last peak.
        let cut = z.execute(4) + 5.0;
        samples.retain(|s| s.t <= cut);
        let p = ZigZagParams::new(Plane::Horizontal, z.check);
        let m = zigzag(&samples, &z.switches(), &p);
        assert_eq!(m.list("execute_times_s").unwrap().len(), 5);
        let over = m.list("overshoots_deg").unwrap();
        assert_eq!(over.len(), 4);
        assert_abs_diff_eq!(over[3], 11.5, epsilon = 1e-3);
    }

    #[test]
    fn vertical_pitch_and_depth_overshoots() {
        let z = zig();
        let u = 2.5;
        // Depth from dz0/dt = -u sin theta, integrated finely; the extremes of z0 are where
        // theta = 0, at the ends of the half-cycles.
        let fine = 0.005;
        let mut depth = vec![(0.0, 200.0)];
        for t in grid(fine, z.duration()).skip(1) {
            let (th0, th1) = (z.angle(t - fine).0, z.angle(t).0);
            let last = depth.last().unwrap().1;
            depth.push((t, last - 0.5 * fine * u * (th0.sin() + th1.sin())));
        }
        let z_at = |t: f64| depth[(t / fine).round() as usize].1;
        let samples: Vec<Sample> = grid(0.5, z.duration())
            .map(|t| {
                let (theta, rate) = z.angle(t);
                Sample {
                    t,
                    theta,
                    q: rate,
                    z0: z_at(t),
                    u,
                    speed: u,
                    ..Sample::default()
                }
            })
            .collect();
        let p = ZigZagParams::new(Plane::Vertical, z.check);
        let m = zigzag(&samples, &z.switches(), &p);
        assert_abs_diff_eq!(
            m.number("first_overshoot_deg").unwrap(),
            8.0,
            epsilon = 1e-3
        );
        assert!(m.number("time_to_check_pitch_s").is_some());
        assert_eq!(m.list("pitch_peaks_deg").unwrap().len(), 5);
        let d = m.list("depth_overshoots_m").unwrap();
        // After the last execute z0 has no further extreme inside the run.
        assert_eq!(d.len(), 4);
        for (k, dk) in d.iter().enumerate() {
            let (tk, t_ext) = (z.execute(k), (k + 1) as f64 * PI / z.omega);
            // z0(t_k) is linear between samples: a few mm.
            assert_abs_diff_eq!(*dk, (z_at(t_ext) - z_at(tk)).abs(), epsilon = 5e-3);
        }
        assert_eq!(m.number("first_depth_overshoot_m"), Some(d[0]));
    }

    #[test]
    fn no_executes_or_no_samples_give_not_reached() {
        let z = zig();
        let samples = horizontal(&z, 0.1);
        let p = ZigZagParams::new(Plane::Horizontal, z.check);
        let m = zigzag(&samples, &[], &p);
        assert!(m.get("first_overshoot_deg").unwrap().is_not_reached());
        assert!(m.get("period_s").unwrap().is_not_reached());
        assert_eq!(m.list("overshoots_deg"), Some(&[][..]));
        let m = zigzag(&[], &z.switches(), &ZigZagParams::new(Plane::Vertical, 0.1));
        assert_eq!(m.len(), 13);
        assert!(m.get("time_to_first_execute_s").unwrap().is_not_reached());
    }
}
