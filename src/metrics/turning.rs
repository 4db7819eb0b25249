//! Turning-circle metrics (IMO MSC.137(76) Sec. 4.2.3-4.2.4; thesis Sec. 6.4).
//!
//! Everything is measured from the rudder order at `t_order`, in the original-course frame: the
//! origin is the body-origin position at the order, the first axis the heading psi0 at the order
//! (advance, along the original course), the second axis 90 deg to the side of the turn
//! (transfer), so port and starboard turns both give positive distances. The heading change is
//! psi - psi0 with psi unwrapped, so a run past 360 deg (or a heading series wrapped into one
//! turn) is handled.
//!
//! | metric | definition |
//! |---|---|
//! | `turn_direction` | `starboard` (psi increasing) or `port`: the side on which the heading change first reaches 90 deg, else the sign of the final heading change |
//! | `advance_m`, `transfer_m` | position when the heading change first reaches 90 deg (IMO 4.2.3: advance; transfer) |
//! | `time_to_90_s` | that instant minus `t_order` |
//! | `tactical_diameter_m` | transfer when the heading change first reaches 180 deg (IMO 4.2.4) |
//! | `time_to_180_s` | that instant minus `t_order` |
//! | `steady_yaw_rate_degps` | the mean heading rate over the steady window: abs(psi(t_end) - psi(t_a)) / (t_end - t_a) |
//! | `steady_turning_diameter_m` | D = 2 V_h / abs(psi_dot) over the steady window, V_h the time-averaged horizontal earth-frame speed of the body origin (docs/model.md Sec. 11); exact for a steady circle, also when the boat drifts, heels or changes depth |
//! | `speed_approach_kn`, `speed_final_kn` | V at `t_order` and at the last sample |
//! | `speed_loss_kn`, `speed_loss_pct` | approach - final, and that in % of approach |
//! | `steady_drift_angle_deg` | mean beta over the steady window, signed with the turn (bow-in drift positive both ways) |
//! | `steady_heel_deg` | mean phi over the steady window, signed with the turn (positive = heel into the turn) |
//! | `max_heel_deg` | max abs(phi) after the order |
//! | `max_depth_change_m` | max abs(z0 - z0(t_order)) over the samples after the order |
//! | `final_depth_change_m` | z0(t_end) - z0(t_order) (positive deeper) |
//! | `advance_L`, `tactical_diameter_L`, `steady_turning_diameter_L` | the same in ship lengths, only with [`TurningCircleParams::length`] |
//!
//! The steady window is the last [`TurningCircleParams::steady_fraction`] of [t_order, t_end].
//! Crossing instants are found on the heading series (linear, or Hermite with the heading rate of
//! docs/model.md Sec. 11) and the positions interpolated at them the same way (Hermite with dx0/dt,
//! dy0/dt).

use super::series::{Interpolation, KNOT, Series, earth_velocity, heading};
use super::value::Metrics;
use crate::physics::sample::Sample;

/// Inputs of [`turning_circle`] besides the samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TurningCircleParams {
    /// Time of the rudder order [s] (0 for the thesis run).
    pub t_order: f64,
    /// Share of [t_order, t_end] at the end of the run over which steady values are averaged.
    pub steady_fraction: f64,
    /// How crossing instants and positions are located between samples.
    pub interpolation: Interpolation,
    /// Ship length [m] for the metrics in ship lengths (`_L`); `None` leaves them out.
    pub length: Option<f64>,
}

impl Default for TurningCircleParams {
    fn default() -> Self {
        TurningCircleParams {
            t_order: 0.0,
            steady_fraction: 0.2,
            interpolation: Interpolation::Linear,
            length: None,
        }
    }
}

/// The turning-circle metrics of the module table, in that order. Every metric is present; those
/// whose event did not occur (or all, for fewer than two samples or an order outside the run) are
/// not reached.
pub fn turning_circle(samples: &[Sample], p: &TurningCircleParams) -> Metrics {
    let psi = heading(samples);
    // The earth-frame velocity once per sample (it is the rate of x0 and y0 and gives V_h).
    let velocity: Vec<[f64; 3]> = samples.iter().map(earth_velocity).collect();
    let rate = |k: usize| Some(velocity.iter().map(|v| v[k]).collect());
    let x = Series {
        dy: rate(0),
        ..Series::of(samples, |s| s.x0)
    };
    let y = Series {
        dy: rate(1),
        ..Series::of(samples, |s| s.y0)
    };
    let ip = p.interpolation;
    let t0 = p.t_order;
    let t_end = psi.t_end().unwrap_or(f64::NAN);
    let origin = match (psi.at(t0, ip), x.at(t0, ip), y.at(t0, ip)) {
        (Some(psi0), Some(x0), Some(y0)) if samples.len() >= 2 => Some((psi0, x0, y0)),
        _ => None,
    };
    let dpsi = origin.map(|(psi0, _, _)| psi.clone().offset(-psi0));

    // Direction: the side on which 90 deg is reached first, else the final heading change.
    let quarter = std::f64::consts::FRAC_PI_2;
    let t90 = |side: f64| dpsi.as_ref()?.first_crossing(side * quarter, t0, ip);
    let first90 = match (t90(1.0), t90(-1.0)) {
        (Some(a), Some(b)) => Some(if a <= b { (a, 1.0) } else { (b, -1.0) }),
        (Some(a), None) => Some((a, 1.0)),
        (None, Some(b)) => Some((b, -1.0)),
        (None, None) => None,
    };
    let side = first90.map(|(_, s)| s).or_else(|| {
        let d = *dpsi.as_ref()?.y.last()?;
        (d != 0.0).then(|| d.signum())
    });
    let t180 = side.and_then(|s| dpsi.as_ref()?.first_crossing(s * 2.0 * quarter, t0, ip));

    // Position at `t` in the original-course frame: (advance, transfer towards the turn).
    let frame = |t: f64| -> Option<(f64, f64)> {
        let (psi0, x0, y0) = origin?;
        let (dx, dy) = (x.at(t, ip)? - x0, y.at(t, ip)? - y0);
        let (sn, cs) = psi0.sin_cos();
        Some((dx * cs + dy * sn, side? * (-dx * sn + dy * cs)))
    };
    let at90 = first90.and_then(|(t, _)| frame(t));
    let at180 = t180.and_then(frame);

    // Steady window.
    let window = origin.and_then(|_| {
        let a = t_end - p.steady_fraction.clamp(0.0, 1.0) * (t_end - t0);
        (t_end > a && a >= t0).then_some((a, t_end))
    });
    let lin = Interpolation::Linear;
    let steady_rate = window.and_then(|(a, b)| {
        let r = (psi.at(b, lin)? - psi.at(a, lin)?) / (b - a);
        (r != 0.0).then_some(r.abs())
    });
    let v_h = Series {
        t: x.t.clone(),
        y: velocity.iter().map(|v| v[0].hypot(v[1])).collect(),
        dy: None,
    };
    let diameter = window
        .zip(steady_rate)
        .and_then(|((a, b), r)| Some(2.0 * v_h.mean(a, b)? / r));
    let turn_sign = side.unwrap_or(1.0);
    let steady_mean = |f: fn(&Sample) -> f64| {
        let (a, b) = window?;
        Some(turn_sign * Series::of(samples, f).mean(a, b)?)
    };

    let speed = Series::of(samples, |s| s.speed);
    let v_approach = origin.and_then(|_| speed.at(t0, lin));
    let v_final = speed.y.last().copied().filter(|_| origin.is_some());
    let loss = v_approach.zip(v_final).map(|(a, f)| a - f);

    let after: Vec<&Sample> = match origin {
        Some(_) => samples.iter().filter(|s| s.t >= t0).collect(),
        None => Vec::new(),
    };
    let z = Series::of(samples, |s| s.z0);
    let z_order = origin.and_then(|_| z.at(t0, lin));
    let max_heel = after.iter().map(|s| s.phi.abs()).reduce(f64::max);
    let max_dz = z_order.and_then(|z0| after.iter().map(|s| (s.z0 - z0).abs()).reduce(f64::max));
    let final_dz = z_order.zip(z.y.last().copied()).map(|(z0, z1)| z1 - z0);

    let mut m = Metrics::new();
    match side {
        Some(s) if s > 0.0 => m.insert("turn_direction", "starboard"),
        Some(_) => m.insert("turn_direction", "port"),
        None => m.insert("turn_direction", None),
    }
    m.insert("advance_m", at90.map(|a| a.0));
    m.insert("transfer_m", at90.map(|a| a.1));
    // Both times run from the order, which happened when the run has its origin.
    let ordered = origin.map(|_| t0);
    m.insert_duration("time_to_90_s", ordered, first90.map(|(t, _)| t));
    m.insert("tactical_diameter_m", at180.map(|a| a.1));
    m.insert_duration("time_to_180_s", ordered, t180);
    m.insert("steady_yaw_rate_degps", steady_rate.map(f64::to_degrees));
    m.insert("steady_turning_diameter_m", diameter);
    m.insert("speed_approach_kn", v_approach.map(|v| v / KNOT));
    m.insert("speed_final_kn", v_final.map(|v| v / KNOT));
    m.insert("speed_loss_kn", loss.map(|v| v / KNOT));
    m.insert(
        "speed_loss_pct",
        loss.zip(v_approach).map(|(l, a)| 100.0 * l / a),
    );
    m.insert(
        "steady_drift_angle_deg",
        steady_mean(|s| s.beta).map(f64::to_degrees),
    );
    m.insert(
        "steady_heel_deg",
        steady_mean(|s| s.phi).map(f64::to_degrees),
    );
    m.insert("max_heel_deg", max_heel.map(f64::to_degrees));
    m.insert("max_depth_change_m", max_dz);
    m.insert("final_depth_change_m", final_dz);
    if let Some(l) = p.length {
        m.insert("advance_L", at90.map(|a| a.0 / l));
        m.insert("tactical_diameter_L", at180.map(|a| a.1 / l));
        m.insert("steady_turning_diameter_L", diameter.map(|d| d / l));
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::testing::{CircleRun, read_reference};
    use approx::assert_abs_diff_eq;

    fn params(interpolation: Interpolation, t_order: f64) -> TurningCircleParams {
        TurningCircleParams {
            t_order,
            interpolation,
            length: Some(62.0),
            ..TurningCircleParams::default()
        }
    }

    /// An exact circle of radius R after a straight approach: advance = transfer = R at 90 deg,
    /// tactical diameter 2R at 180 deg, times pi R/(2V) and pi R/V, steady diameter 2R.
    fn check_circle(run: &CircleRun, ip: Interpolation, tol: f64) {
        let m = turning_circle(&run.samples(), &params(ip, run.t_order));
        let r = run.radius;
        let dir = if run.starboard { "starboard" } else { "port" };
        assert_eq!(m.get("turn_direction"), Some(&dir.into()), "{run:?}");
        assert_abs_diff_eq!(m.number("advance_m").unwrap(), r, epsilon = tol);
        assert_abs_diff_eq!(m.number("transfer_m").unwrap(), r, epsilon = tol);
        assert_abs_diff_eq!(
            m.number("tactical_diameter_m").unwrap(),
            2.0 * r,
            epsilon = tol
        );
        let quarter = std::f64::consts::FRAC_PI_2 * r / run.speed;
        assert_abs_diff_eq!(m.number("time_to_90_s").unwrap(), quarter, epsilon = 1e-6);
        assert_abs_diff_eq!(
            m.number("time_to_180_s").unwrap(),
            2.0 * quarter,
            epsilon = 1e-6
        );
        let d = m.number("steady_turning_diameter_m").unwrap();
        assert_abs_diff_eq!(d, 2.0 * r, epsilon = 1e-6);
        assert_abs_diff_eq!(m.number("steady_turning_diameter_L").unwrap(), d / 62.0);
        assert_abs_diff_eq!(m.number("advance_L").unwrap(), r / 62.0, epsilon = tol);
        let rate = (run.speed / r).to_degrees();
        assert_abs_diff_eq!(
            m.number("steady_yaw_rate_degps").unwrap(),
            rate,
            epsilon = 1e-9
        );
    }

    #[test]
    fn exact_circle_port_and_starboard_with_wrap_around() {
        for starboard in [true, false] {
            for (psi0, wrapped) in [(0.0, false), (350.0, true), (-170.0, true), (200.0, false)] {
                let run = CircleRun {
                    starboard,
                    psi0_deg: psi0,
                    wrapped,
                    ..CircleRun::default()
                };
                // Linear: positions on chords, off by at most the sagitta R (omega dt)^2 / 8 = 2.6e-3 m.
                check_circle(&run, Interpolation::Linear, 3e-3);
                check_circle(&run, Interpolation::Hermite, 1e-6);
            }
        }
    }

    #[test]
    fn hermite_stays_accurate_on_a_coarse_grid() {
        let run = CircleRun {
            dt: 5.0,
            t_order: 10.0,
            ..CircleRun::default()
        };
        let lin = turning_circle(&run.samples(), &params(Interpolation::Linear, 10.0));
        let her = turning_circle(&run.samples(), &params(Interpolation::Hermite, 10.0));
        let e_lin = (lin.number("advance_m").unwrap() - run.radius).abs();
        let e_her = (her.number("advance_m").unwrap() - run.radius).abs();
        assert!(
            e_lin > 0.05 && e_her < 1e-3,
            "linear {e_lin}, hermite {e_her}"
        );
    }

    #[test]
    fn steady_drift_heel_speed_loss_and_depth_change() {
        let run = CircleRun {
            starboard: false,
            drift_deg: 8.0,
            approach_speed: 3.0,
            duration: 600.0,
            ..CircleRun::default()
        };
        let m = turning_circle(&run.samples(), &params(Interpolation::Hermite, run.t_order));
        assert_abs_diff_eq!(
            m.number("steady_drift_angle_deg").unwrap(),
            8.0,
            epsilon = 1e-9
        );
        let d = m.number("steady_turning_diameter_m").unwrap();
        assert_abs_diff_eq!(d, 2.0 * run.radius, epsilon = 1e-6);
        assert_abs_diff_eq!(m.number("speed_approach_kn").unwrap(), 3.0 / KNOT);
        assert_abs_diff_eq!(m.number("speed_final_kn").unwrap(), run.speed / KNOT);
        let pct = 100.0 * (3.0 - run.speed) / 3.0;
        assert_abs_diff_eq!(m.number("speed_loss_pct").unwrap(), pct, epsilon = 1e-9);

        let run = CircleRun {
            heel_deg: 3.0,
            sink_rate: 0.02,
            ..CircleRun::default()
        };
        let m = turning_circle(&run.samples(), &params(Interpolation::Hermite, run.t_order));
        assert_abs_diff_eq!(m.number("steady_heel_deg").unwrap(), 3.0, epsilon = 1e-9);
        assert_abs_diff_eq!(m.number("max_heel_deg").unwrap(), 3.0, epsilon = 1e-9);
        let dz = 0.02 * (run.duration - run.t_order);
        assert_abs_diff_eq!(
            m.number("final_depth_change_m").unwrap(),
            dz,
            epsilon = 1e-9
        );
        assert_abs_diff_eq!(m.number("max_depth_change_m").unwrap(), dz, epsilon = 1e-9);
        let d = m.number("steady_turning_diameter_m").unwrap();
        assert_abs_diff_eq!(d, 2.0 * run.radius, epsilon = 1e-6);
    }

    #[test]
    fn times_from_the_order_of_a_run_cut_short_are_bounded_from_the_order() {
        use crate::metrics::{EarlyValue, unreached_bound};
        // Order at 20 s; 90 deg of heading change at 20 + 47.1 s: a run cut at 50 s has
        // turned for 30 s, one cut at 10 s had no order.
        let cut = |duration: f64| {
            let run = CircleRun {
                duration,
                ..CircleRun::default()
            };
            turning_circle(&run.samples(), &params(Interpolation::Linear, 20.0))
        };
        let m = cut(50.0);
        for name in ["time_to_90_s", "time_to_180_s"] {
            assert!(m.get(name).unwrap().is_not_reached(), "{name}");
            assert_eq!(
                unreached_bound(name, 50.0, &m),
                Some((EarlyValue::Lower, 30.0)),
                "{name}"
            );
        }
        let m = cut(10.0);
        assert_eq!(m.start_of("time_to_90_s"), None);
        assert_eq!(unreached_bound("time_to_90_s", 10.0, &m), None);
        // a full run records the order too, and its times are exact
        let m = cut(400.0);
        assert_eq!(m.start_of("time_to_180_s"), Some(20.0));
        assert!(m.number("time_to_180_s").is_some());
    }

    #[test]
    fn short_runs_and_straight_runs_are_not_reached() {
        for samples in [vec![], CircleRun::default().samples()[..1].to_vec()] {
            let m = turning_circle(&samples, &TurningCircleParams::default());
            assert_eq!(m.len(), 17);
            assert!(m.iter().all(|(_, v)| v.is_not_reached()), "{m:?}");
        }
        // A run that ends before 180 deg: 90 deg reached, tactical diameter not.
        let run = CircleRun {
            duration: 100.0,
            ..CircleRun::default()
        };
        let m = turning_circle(&run.samples(), &TurningCircleParams::default());
        assert!(m.number("advance_m").is_some());
        assert!(m.get("tactical_diameter_m").unwrap().is_not_reached());
        // An order after the end of the run.
        let p = TurningCircleParams {
            t_order: 1e4,
            ..TurningCircleParams::default()
        };
        assert!(
            turning_circle(&run.samples(), &p)
                .get("advance_m")
                .unwrap()
                .is_not_reached()
        );
    }

    #[test]
    fn reference_turning_circle_reproduces_thesis_reported() {
        let samples = read_reference("turning_circle");
        for ip in [Interpolation::Linear, Interpolation::Hermite] {
            let m = turning_circle(&samples, &params(ip, 0.0));
            assert_eq!(m.get("turn_direction"), Some(&"starboard".into()));
            assert_abs_diff_eq!(m.number("advance_m").unwrap(), 123.071, epsilon = 0.01);
            assert_abs_diff_eq!(m.number("transfer_m").unwrap(), 63.976, epsilon = 0.01);
            assert_abs_diff_eq!(
                m.number("tactical_diameter_m").unwrap(),
                152.729,
                epsilon = 0.01
            );
            assert_abs_diff_eq!(
                m.number("steady_drift_angle_deg").unwrap(),
                10.235,
                epsilon = 0.1
            );
        }
    }
}
