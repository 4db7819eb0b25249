//! Metrics of the failure runs (thesis Sec. 7.2 control-system failure, Sec. 7.3 hydroplane
//! failure) and of the acceleration run (thesis Sec. 6.3).
//!
//! Failure ([`failure`]):
//!
//! | metric | definition |
//! |---|---|
//! | `max_depth_excursion_m` | the largest abs(z0 - z0(t0)) over the run, signed (positive deeper), t0 the first sample |
//! | `max_depth_excursion_at_s` | its time |
//! | `max_depth_m`, `min_depth_m` | the extremes of z0 |
//! | `max_abs_theta_deg`, `max_abs_theta_at_s` | the largest abs(theta) and its time |
//! | `counter_manoeuvre_at_s` | [`FailureParams::t_counter`], or the first switch after the first sample |
//! | `depth_rate_arrested_at_s` | the first time after the counter manoeuvre at which dz0/dt (docs/model.md Sec. 11, from u v w phi theta of each sample) changes sign from its sign at the counter manoeuvre, linear between samples |
//! | `time_to_arrest_depth_rate_s` | that minus `counter_manoeuvre_at_s` |
//!
//! A casualty script counts the arrest from its first failure event instead, where the boat is
//! still at rest in depth: [`FailureParams::departure_mps`].
//! | `final_depth_m`, `final_theta_deg` | at the last sample |
//!
//! Acceleration ([`acceleration`]):
//!
//! | metric | definition |
//! |---|---|
//! | `final_speed_kn` | V at the last sample |
//! | `time_to_90pct_speed_s` | the first time V reaches 0.9 V_final, linear between samples, from the first sample |
//! | `torque_limited_from_s`, `torque_limited_until_s` | the first / last output sample with Q >= 0.995 Q_max (`thesis_reported.yaml`) |
//! | `rpm_at_torque_limit` | n at the first of them |
//! | `max_torque_kNm` | the largest Q of the samples |
//!
//! Extremes are refined as in [`Series::refine`].

use super::series::{Interpolation, KNOT, Series, earth_velocity};
use super::value::Metrics;
use crate::physics::sample::Sample;
use crate::physics::simulate::SwitchRecord;

/// Inputs of [`failure`] besides the samples and switches.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct FailureParams {
    /// Time of the counter manoeuvre [s]; `None`: the first switch record after the first sample
    /// (11 s in the thesis runs).
    pub t_counter: Option<f64>,
    /// Whether `t_counter` is final: `None` then means no counter manoeuvre (a casualty whose
    /// failure never fired) instead of the first switch.
    #[serde(default)]
    pub counter_given: bool,
    /// 0: the arrest is the first sign change of dz0/dt from its sign at `t_counter` (a counter
    /// manoeuvre, when the boat already moves off depth). > 0 [m/s]: the boat is at rest in
    /// depth at `t_counter` (a failure), so the arrest is that of its departure from depth: the
    /// first sign change of dz0/dt after abs(dz0/dt) first reaches this value (a boat that
    /// never departs that fast has no arrest: "not reached").
    #[serde(default)]
    pub departure_mps: f64,
}

/// The failure metrics of the module table, in that order.
pub fn failure(samples: &[Sample], switches: &[SwitchRecord], p: &FailureParams) -> Metrics {
    let z = Series::of(samples, |s| s.z0);
    let (t0, t_end) = match (z.t.first(), z.t.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, f64::NEG_INFINITY),
    };
    let excursion = z.y.first().and_then(|&z0| {
        let dz = z.clone().offset(-z0);
        let hi = dz.extreme(t0, t_end, 1.0)?;
        let lo = dz.extreme(t0, t_end, -1.0)?;
        Some(if hi.value.abs() >= lo.value.abs() {
            hi
        } else {
            lo
        })
    });
    let theta_abs = Series::of(samples, |s| s.theta.abs()).extreme(t0, t_end, 1.0);
    let t_counter = p
        .t_counter
        .or_else(|| {
            (!p.counter_given)
                .then(|| switches.iter().map(|s| s.t).find(|&t| t > t0))
                .flatten()
        })
        .filter(|&t| t >= t0 && t <= t_end);
    let zdot = Series::of(samples, |s| earth_velocity(s)[2]);
    let arrested = t_counter.and_then(|tc| arrest(&zdot, tc, p.departure_mps));

    let mut m = Metrics::new();
    m.insert("max_depth_excursion_m", excursion.map(|p| p.value));
    m.insert("max_depth_excursion_at_s", excursion.map(|p| p.t));
    m.insert("max_depth_m", z.extreme(t0, t_end, 1.0).map(|p| p.value));
    m.insert("min_depth_m", z.extreme(t0, t_end, -1.0).map(|p| p.value));
    m.insert("max_abs_theta_deg", theta_abs.map(|p| p.value.to_degrees()));
    m.insert("max_abs_theta_at_s", theta_abs.map(|p| p.t));
    m.insert("counter_manoeuvre_at_s", t_counter);
    m.insert("depth_rate_arrested_at_s", arrested);
    m.insert_duration("time_to_arrest_depth_rate_s", t_counter, arrested);
    m.insert("final_depth_m", samples.last().map(|s| s.z0));
    m.insert(
        "final_theta_deg",
        samples.last().map(|s| s.theta.to_degrees()),
    );
    m
}

/// The first time after `tc` at which the depth rate `zdot` takes the sign opposite to the one it
/// has at `tc` (or, when it is 0 there, the first non-zero one after): the zero of the straight
/// line between the last sample with that sign (or `tc`) and the first sample past zero. With
/// a `departure` rate > 0 [m/s] the sign is that of the first sample past `tc` with
/// abs(zdot) >= `departure`, and the change is looked for after it.
fn arrest(zdot: &Series, tc: f64, departure: f64) -> Option<f64> {
    let at_tc = zdot.at(tc, Interpolation::Linear)?;
    let mut from = tc;
    let sign = if departure > 0.0 {
        let k = (0..zdot.len()).find(|&k| zdot.t[k] > tc && zdot.y[k].abs() >= departure)?;
        from = zdot.t[k];
        zdot.y[k].signum()
    } else if at_tc != 0.0 {
        at_tc.signum()
    } else {
        let (_, &v) = zdot
            .t
            .iter()
            .zip(&zdot.y)
            .find(|&(&t, &v)| t > tc && v != 0.0)?;
        v.signum()
    };
    let i = (1..zdot.len()).find(|&i| zdot.t[i] > from && sign * zdot.y[i] < 0.0)?;
    let (t0, t1) = (zdot.t[i - 1], zdot.t[i]);
    let (y0, y1) = (zdot.y[i - 1], zdot.y[i]);
    let t = if sign * y0 <= 0.0 {
        t0
    } else {
        t0 + (t1 - t0) * y0 / (y0 - y1)
    };
    Some(t.max(tc))
}

/// Inputs of [`acceleration`] besides the samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AccelerationParams {
    /// The run's torque limit Q_max [N m] (50 kN m in the thesis test).
    pub q_max: f64,
    /// A sample is torque-limited when Q >= this fraction of Q_max (0.995).
    pub torque_fraction: f64,
}

impl AccelerationParams {
    /// The definition of `thesis_reported.yaml` for a limit `q_max` [N m].
    pub fn new(q_max: f64) -> Self {
        AccelerationParams {
            q_max,
            torque_fraction: 0.995,
        }
    }
}

/// The acceleration metrics of the module table, in that order.
pub fn acceleration(samples: &[Sample], p: &AccelerationParams) -> Metrics {
    let speed = Series::of(samples, |s| s.speed);
    let v_final = speed.y.last().copied();
    let t0 = speed.t.first().copied().unwrap_or(0.0);
    let t90 = v_final
        .filter(|v| *v > 0.0)
        .and_then(|v| speed.first_crossing(0.9 * v, t0, Interpolation::Linear))
        .map(|t| t - t0);
    let limit = p.torque_fraction * p.q_max;
    let first = samples.iter().find(|s| s.torque >= limit);
    let last = samples.iter().rev().find(|s| s.torque >= limit);
    let max_q = samples.iter().map(|s| s.torque).reduce(f64::max);

    let mut m = Metrics::new();
    m.insert("final_speed_kn", v_final.map(|v| v / KNOT));
    m.insert("time_to_90pct_speed_s", t90);
    m.insert("torque_limited_from_s", first.map(|s| s.t));
    m.insert("torque_limited_until_s", last.map(|s| s.t));
    m.insert("rpm_at_torque_limit", first.map(|s| s.n));
    m.insert("max_torque_kNm", max_q.map(|q| q / 1000.0));
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::testing::{grid, read_reference};
    use approx::assert_abs_diff_eq;
    use std::f64::consts::PI;

    const A: f64 = 10.0;
    const OMEGA: f64 = 2.0 * PI / 80.0;
    const LAMBDA: f64 = 0.01;

    /// z0 = 100 + a sin(omega t) e^(-lambda t), written through w so that dz0/dt is exact, with
    /// theta = -0.1 sin(2 pi t / 60) rad and u = 2.5 m/s.
    fn excursion_run(a: f64) -> Vec<Sample> {
        grid(0.5, 200.0)
            .map(|t| {
                let e = (-LAMBDA * t).exp();
                let zdot = a * e * (OMEGA * (OMEGA * t).cos() - LAMBDA * (OMEGA * t).sin());
                let theta = -0.1 * (2.0 * PI * t / 60.0).sin();
                let u = 2.5;
                Sample {
                    t,
                    z0: 100.0 + a * (OMEGA * t).sin() * e,
                    theta,
                    u,
                    // dz0/dt = -u sin theta + w cos theta.
                    w: (zdot + u * theta.sin()) / theta.cos(),
                    ..Sample::default()
                }
            })
            .collect()
    }

    fn switches() -> Vec<SwitchRecord> {
        vec![
            SwitchRecord {
                t: 0.0,
                event: false,
            },
            SwitchRecord {
                t: 11.0,
                event: false,
            },
            SwitchRecord {
                t: 40.0,
                event: false,
            },
        ]
    }

    #[test]
    fn an_arrest_cut_short_is_bounded_from_the_counter_manoeuvre() {
        use crate::metrics::{EarlyValue, unreached_bound};
        // Counter manoeuvre at 11 s (the first switch after the start), arrest at 18.4 s.
        let cut = |t_end: f64| {
            let mut samples = excursion_run(A);
            samples.retain(|s| s.t <= t_end);
            failure(&samples, &switches(), &FailureParams::default())
        };
        let m = cut(15.0);
        assert!(
            m.get("time_to_arrest_depth_rate_s")
                .unwrap()
                .is_not_reached()
        );
        assert_eq!(
            unreached_bound("time_to_arrest_depth_rate_s", 15.0, &m),
            Some((EarlyValue::Lower, 4.0))
        );
        // cut before the counter manoeuvre: the arrest has not started to be timed
        let m = cut(8.0);
        assert_eq!(
            unreached_bound("time_to_arrest_depth_rate_s", 8.0, &m),
            None
        );
        // the arrest itself is an event time: at least the end either way
        assert_eq!(
            unreached_bound("depth_rate_arrested_at_s", 8.0, &m),
            Some((EarlyValue::Lower, 8.0))
        );
    }

    #[test]
    fn depth_excursion_arrest_and_pitch() {
        // dz0/dt = 0 where tan(omega t) = omega / lambda.
        let t1 = (OMEGA / LAMBDA).atan() / OMEGA;
        let z_max = A * (OMEGA * t1).sin() * (-LAMBDA * t1).exp();
        let t2 = t1 + PI / OMEGA;
        let z_min = A * (OMEGA * t2).sin() * (-LAMBDA * t2).exp();
        let m = failure(&excursion_run(A), &switches(), &FailureParams::default());
        assert_abs_diff_eq!(
            m.number("max_depth_excursion_m").unwrap(),
            z_max,
            epsilon = 1e-4
        );
        assert_abs_diff_eq!(
            m.number("max_depth_excursion_at_s").unwrap(),
            t1,
            epsilon = 0.01
        );
        assert_abs_diff_eq!(
            m.number("max_depth_m").unwrap(),
            100.0 + z_max,
            epsilon = 1e-4
        );
        assert_abs_diff_eq!(
            m.number("min_depth_m").unwrap(),
            100.0 + z_min,
            epsilon = 1e-4
        );
        assert_abs_diff_eq!(
            m.number("max_abs_theta_deg").unwrap(),
            0.1f64.to_degrees(),
            epsilon = 1e-6
        );
        assert_eq!(m.number("counter_manoeuvre_at_s"), Some(11.0));
        assert_abs_diff_eq!(
            m.number("depth_rate_arrested_at_s").unwrap(),
            t1,
            epsilon = 5e-3
        );
        assert_abs_diff_eq!(
            m.number("time_to_arrest_depth_rate_s").unwrap(),
            t1 - 11.0,
            epsilon = 5e-3
        );
        let z_end = A * (OMEGA * 200.0).sin() * (-LAMBDA * 200.0f64).exp();
        assert_abs_diff_eq!(
            m.number("final_depth_m").unwrap(),
            100.0 + z_end,
            epsilon = 1e-9
        );

        // Rising instead: the excursion is negative; a given counter time after the first
        // extreme finds the next sign change.
        let p = FailureParams {
            t_counter: Some(30.0),
            counter_given: true,
            departure_mps: 0.0,
        };
        let m = failure(&excursion_run(-A), &switches(), &p);
        assert_abs_diff_eq!(
            m.number("max_depth_excursion_m").unwrap(),
            -z_max,
            epsilon = 1e-4
        );
        assert_abs_diff_eq!(
            m.number("depth_rate_arrested_at_s").unwrap(),
            t2,
            epsilon = 5e-3
        );
    }

    #[test]
    fn failure_on_empty_or_single_sample_runs() {
        let m = failure(&[], &switches(), &FailureParams::default());
        assert_eq!(m.len(), 11);
        assert!(m.iter().all(|(_, v)| v.is_not_reached()));
        let one = &excursion_run(A)[..1];
        let m = failure(one, &switches(), &FailureParams::default());
        assert!(m.get("depth_rate_arrested_at_s").unwrap().is_not_reached());
        assert_eq!(m.number("max_depth_excursion_m"), Some(0.0));
    }

    /// V = 5 (1 - e^(-t/30)); Q = Q_max min(1, t/6) up to 80 s, then falling 1 % per 10 s;
    /// n = 14 t rpm.
    fn speed_ramp(q_max: f64) -> Vec<Sample> {
        grid(0.5, 200.0)
            .map(|t| Sample {
                t,
                speed: 5.0 * (1.0 - (-t / 30.0).exp()),
                torque: q_max
                    * if t <= 80.0 {
                        (t / 6.0).min(1.0)
                    } else {
                        1.0 - (t - 80.0) / 1000.0
                    },
                n: 14.0 * t,
                ..Sample::default()
            })
            .collect()
    }

    #[test]
    fn speed_ramp_with_a_torque_plateau() {
        let m = acceleration(&speed_ramp(50e3), &AccelerationParams::new(50e3));
        let v_end = 5.0 * (1.0 - (-200.0f64 / 30.0).exp());
        assert_abs_diff_eq!(
            m.number("final_speed_kn").unwrap(),
            v_end / KNOT,
            epsilon = 1e-12
        );
        let t90 = -30.0 * (1.0 - 0.9 * v_end / 5.0).ln();
        assert_abs_diff_eq!(
            m.number("time_to_90pct_speed_s").unwrap(),
            t90,
            epsilon = 2e-3
        );
        // Q >= 0.995 Q_max from t >= 5.97 s (first sample 6.0) to t <= 85 s (last sample 85.0).
        assert_eq!(m.number("torque_limited_from_s"), Some(6.0));
        assert_eq!(m.number("torque_limited_until_s"), Some(85.0));
        assert_eq!(m.number("rpm_at_torque_limit"), Some(84.0));
        assert_abs_diff_eq!(m.number("max_torque_kNm").unwrap(), 50.0);
        // A limit never reached.
        let m = acceleration(&speed_ramp(50e3), &AccelerationParams::new(60e3));
        assert!(m.get("torque_limited_from_s").unwrap().is_not_reached());
        let m = acceleration(&[], &AccelerationParams::new(60e3));
        assert!(m.iter().all(|(_, v)| v.is_not_reached()));
    }

    #[test]
    fn reference_acceleration_reproduces_thesis_reported() {
        let m = acceleration(
            &read_reference("acceleration"),
            &AccelerationParams::new(50e3),
        );
        assert_abs_diff_eq!(m.number("final_speed_kn").unwrap(), 9.749, epsilon = 0.01);
        assert_abs_diff_eq!(
            m.number("torque_limited_from_s").unwrap(),
            6.0,
            epsilon = 1e-9
        );
        assert_abs_diff_eq!(
            m.number("torque_limited_until_s").unwrap(),
            80.0,
            epsilon = 1e-9
        );
        assert_abs_diff_eq!(
            m.number("rpm_at_torque_limit").unwrap(),
            85.445,
            epsilon = 0.01
        );
    }
}
