//! A metric by name for a finished run, as the thesis table (`thesis_reported.yaml`) and the
//! reference comparisons name them: a metric the manoeuvre's family computed, or one of the
//! generic forms
//! - `<stem>_at_<T>s_<unit>`: a channel or alias (`depth`, `heading`, `pitch`, `speed`,
//!   `yaw_rate`, or a trace.csv channel such as `theta_deg`, `u_mps`) at time T, linearly
//!   interpolated ([`at_time`]);
//! - `depth_change_m`: z0 at the end minus z0 at the start.

use super::extrema::{Quantity, at_time};
use super::value::{MetricValue, Metrics};
use crate::physics::sample::Sample;

/// The value of metric `name` for the run with `samples`, whose manoeuvre metrics are `metrics`.
pub fn named(name: &str, samples: &[Sample], metrics: &Metrics) -> MetricValue {
    if let Some(v) = metrics.get(name) {
        return v.clone();
    }
    if name == "depth_change_m" {
        return match (samples.first(), samples.last()) {
            (Some(a), Some(b)) => MetricValue::from(b.z0 - a.z0),
            _ => MetricValue::NotReached,
        };
    }
    if let Some((stem, rest)) = name.split_once("_at_")
        && let Some((t, unit)) = rest.split_once("s_")
        && let Ok(t) = t.parse::<f64>()
    {
        let q = Quantity::by_name(stem)
            .filter(|q| q.name() == format!("{stem}_{unit}"))
            .or_else(|| Quantity::by_name(&format!("{stem}_{unit}")));
        if let Some(q) = q
            && let Some(v) = at_time(samples, q, t).get(name)
        {
            return v.clone();
        }
    }
    MetricValue::NotReached
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> Vec<Sample> {
        (0..=10)
            .map(|k| Sample {
                t: k as f64,
                z0: 200.0 + k as f64,
                theta: (k as f64).to_radians(),
                ..Sample::default()
            })
            .collect()
    }

    #[test]
    fn generic_forms_are_read_from_the_samples() {
        let s = ramp();
        let m = Metrics::new();
        assert_eq!(named("depth_change_m", &s, &m).number(), Some(10.0));
        let th = named("theta_at_2.5s_deg", &s, &m).number().unwrap();
        assert!((th - 2.5).abs() < 1e-12, "{th}");
        assert_eq!(named("depth_at_4s_m", &s, &m).number(), Some(204.0));
        assert!(named("depth_at_40s_m", &s, &m).is_not_reached());
        assert!(named("nonsense_m", &s, &m).is_not_reached());
    }

    #[test]
    fn family_metrics_come_first() {
        let mut m = Metrics::new();
        m.insert("depth_change_m", 3.0);
        assert_eq!(named("depth_change_m", &ramp(), &m).number(), Some(3.0));
    }
}
