//! Generic metrics of any channel, as the thesis table uses them (`thesis_reported.yaml` header):
//! the value at a time (`<stem>_at_<T>s_<unit>`, linear between output samples), the extremes over
//! the run (`min_<stem>_<unit>`, `max_<stem>_<unit>`) and the successive local extrema, signed
//! (`<stem>_peaks_<unit>`, with `<stem>_peak_times_s`).
//!
//! A [`Quantity`] names what is read from a sample, in the unit of the metric name: any trace
//! channel by its CSV header name (`theta_deg`, `Q_Nm`, `J`), or one of the aliases the reference
//! figures use: `depth` (z0, m), `heading` (psi, deg), `pitch` (theta, deg), `speed` (V, kn) and
//! `yaw_rate` (r, deg/s).
//!
//! Extremes and peaks are refined with the parabola through the extreme sample and its two
//! neighbours ([`Series::refine`]); an extreme at the first or last sample is that sample.

use std::fmt;

use super::series::{KNOT, Peak, Series, unwrap_angle};
use super::value::Metrics;
use crate::physics::channels::Channel;
use crate::physics::sample::Sample;

#[derive(Clone, Copy)]
enum Read {
    Channel(&'static Channel),
    Fn(fn(&Sample) -> f64),
}

/// Something read from every sample, in the unit its metric names carry.
#[derive(Clone, Copy)]
pub struct Quantity {
    stem: &'static str,
    unit: &'static str,
    read: Read,
    /// A heading: unwrapped before extrema and peaks are taken.
    heading: bool,
}

impl fmt::Debug for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Quantity({})", self.name())
    }
}

fn depth(s: &Sample) -> f64 {
    s.z0
}
fn heading_deg(s: &Sample) -> f64 {
    s.psi.to_degrees()
}
fn pitch_deg(s: &Sample) -> f64 {
    s.theta.to_degrees()
}
fn speed_kn(s: &Sample) -> f64 {
    s.speed / KNOT
}
fn yaw_rate_degps(s: &Sample) -> f64 {
    s.r.to_degrees()
}

impl Quantity {
    /// Depth z0 [m] (positive down).
    pub const DEPTH: Quantity = Quantity::alias("depth", "m", depth);
    /// Heading psi [deg], unwrapped.
    pub const HEADING: Quantity = Quantity {
        heading: true,
        ..Quantity::alias("heading", "deg", heading_deg)
    };
    /// Pitch theta [deg] (bow up positive).
    pub const PITCH: Quantity = Quantity::alias("pitch", "deg", pitch_deg);
    /// Total speed V [kn].
    pub const SPEED: Quantity = Quantity::alias("speed", "kn", speed_kn);
    /// Yaw rate r [deg/s].
    pub const YAW_RATE: Quantity = Quantity::alias("yaw_rate", "degps", yaw_rate_degps);

    const fn alias(stem: &'static str, unit: &'static str, f: fn(&Sample) -> f64) -> Quantity {
        Quantity {
            stem,
            unit,
            read: Read::Fn(f),
            heading: false,
        }
    }

    /// An alias (`depth`, `heading`, `pitch`, `speed`, `yaw_rate`) or a trace channel by its
    /// header name (`theta_deg`, `z0_m`, `Q_Nm`, `J`; values in the header's unit).
    pub fn by_name(name: &str) -> Option<Quantity> {
        let alias = [
            Quantity::DEPTH,
            Quantity::HEADING,
            Quantity::PITCH,
            Quantity::SPEED,
            Quantity::YAW_RATE,
        ]
        .into_iter()
        .find(|q| q.stem == name);
        if alias.is_some() {
            return alias;
        }
        let ch = Channel::by_name(name)?;
        let (stem, unit) = ch.name.rsplit_once('_').unwrap_or((ch.name, ""));
        Some(Quantity {
            stem,
            unit,
            read: Read::Channel(ch),
            heading: ch.name == "psi_deg",
        })
    }

    /// `<stem>_<unit>` (or `<stem>` when dimensionless).
    pub fn name(&self) -> String {
        self.metric("", "")
    }

    /// `<prefix><stem><infix>_<unit>`.
    fn metric(&self, prefix: &str, infix: &str) -> String {
        if self.unit.is_empty() {
            format!("{prefix}{}{infix}", self.stem)
        } else {
            format!("{prefix}{}{infix}_{}", self.stem, self.unit)
        }
    }

    /// The value of one sample in the metric's unit.
    pub fn value(&self, s: &Sample) -> f64 {
        match self.read {
            Read::Channel(ch) => ch.value(s),
            Read::Fn(f) => f(s),
        }
    }

    /// The quantity over the run (a heading unwrapped).
    pub fn series(&self, samples: &[Sample]) -> Series {
        let mut s = Series::of(samples, |s| self.value(s));
        if self.heading {
            unwrap_angle(&mut s.y, 360.0);
        }
        s
    }
}

/// The value at time `t`, linear between the output samples; `None` outside the run.
pub fn value_at(samples: &[Sample], q: Quantity, t: f64) -> Option<f64> {
    q.series(samples).at(t, super::Interpolation::Linear)
}

/// `<stem>_at_<T>s_<unit>`: [`value_at`], not reached when `t` is outside the run (e.g. the run
/// ended early). `T` is written in Rust's shortest form (`200`, `23.5`).
pub fn at_time(samples: &[Sample], q: Quantity, t: f64) -> Metrics {
    let mut m = Metrics::new();
    m.insert(q.metric("", &format!("_at_{t}s")), value_at(samples, q, t));
    m
}

/// `min_<stem>_<unit>`, `max_<stem>_<unit>`: the extremes over the whole run, refined (module
/// docs).
pub fn extrema(samples: &[Sample], q: Quantity) -> Metrics {
    let s = q.series(samples);
    let end = s.t_end().unwrap_or(0.0);
    let start = s.t.first().copied().unwrap_or(0.0);
    let mut m = Metrics::new();
    m.insert(
        q.metric("min_", ""),
        s.extreme(start, end, -1.0).map(|p| p.value),
    );
    m.insert(
        q.metric("max_", ""),
        s.extreme(start, end, 1.0).map(|p| p.value),
    );
    m
}

/// The successive local extrema of `q` ([`Series::peaks`], with `hysteresis` in the unit of
/// `q`), signed, in time order.
pub fn peaks(samples: &[Sample], q: Quantity, hysteresis: f64) -> Vec<Peak> {
    q.series(samples).peaks(hysteresis)
}

/// `<stem>_peaks_<unit>` and `<stem>_peak_times_s`: [`peaks`] as lists.
pub fn peak_metrics(samples: &[Sample], q: Quantity, hysteresis: f64) -> Metrics {
    let p = peaks(samples, q, hysteresis);
    let mut m = Metrics::new();
    m.insert(
        q.metric("", "_peaks"),
        p.iter().map(|p| p.value).collect::<Vec<_>>(),
    );
    m.insert(
        format!("{}_peak_times_s", q.stem),
        p.iter().map(|p| p.t).collect::<Vec<_>>(),
    );
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn run() -> Vec<Sample> {
        (0..=400)
            .map(|i| {
                let t = 0.5 * i as f64;
                Sample {
                    t,
                    z0: 200.0 + 5.0 * (t / 20.0).sin(),
                    theta: (-0.1 * (t / 20.0).cos()).to_radians(),
                    // Wrapped heading, 1 deg/s from 170 deg.
                    psi: ((170.0 + t + 180.0).rem_euclid(360.0) - 180.0).to_radians(),
                    speed: 5.0 * KNOT,
                    ..Sample::default()
                }
            })
            .collect()
    }

    #[test]
    fn names_follow_the_reference_table() {
        let s = run();
        let m = at_time(&s, Quantity::DEPTH, 200.0);
        assert_eq!(m.names().collect::<Vec<_>>(), ["depth_at_200s_m"]);
        let m = at_time(&s, Quantity::by_name("theta_deg").unwrap(), 120.5);
        assert_eq!(m.names().next(), Some("theta_at_120.5s_deg"));
        let m = extrema(&s, Quantity::by_name("J").unwrap());
        assert_eq!(m.names().collect::<Vec<_>>(), ["min_J", "max_J"]);
        let m = peak_metrics(&s, Quantity::PITCH, 0.0);
        assert_eq!(
            m.names().collect::<Vec<_>>(),
            ["pitch_peaks_deg", "pitch_peak_times_s"]
        );
        assert!(Quantity::by_name("nonsense").is_none());
        assert_eq!(Quantity::YAW_RATE.name(), "yaw_rate_degps");
    }

    #[test]
    fn values_at_times_interpolate_and_are_not_reached_outside_the_run() {
        let s = run();
        let m = at_time(&s, Quantity::SPEED, 100.25);
        assert_abs_diff_eq!(
            m.number("speed_at_100.25s_kn").unwrap(),
            5.0,
            epsilon = 1e-12
        );
        let z = value_at(&s, Quantity::DEPTH, 10.25).unwrap();
        assert_abs_diff_eq!(z, 200.0 + 5.0 * (10.25f64 / 20.0).sin(), epsilon = 2e-4);
        assert!(
            at_time(&s, Quantity::DEPTH, 201.0)
                .get("depth_at_201s_m")
                .unwrap()
                .is_not_reached()
        );
        assert!(
            at_time(&[], Quantity::DEPTH, 0.0)
                .get("depth_at_0s_m")
                .unwrap()
                .is_not_reached()
        );
    }

    #[test]
    fn extremes_are_refined_and_headings_unwrapped() {
        let s = run();
        let m = extrema(&s, Quantity::DEPTH);
        assert_abs_diff_eq!(m.number("max_depth_m").unwrap(), 205.0, epsilon = 1e-5);
        assert_abs_diff_eq!(m.number("min_depth_m").unwrap(), 195.0, epsilon = 1e-5);
        let m = extrema(&s, Quantity::HEADING);
        assert_abs_diff_eq!(m.number("min_heading_deg").unwrap(), 170.0, epsilon = 1e-9);
        assert_abs_diff_eq!(m.number("max_heading_deg").unwrap(), 370.0, epsilon = 1e-9);
        let m = extrema(&[], Quantity::DEPTH);
        assert!(m.get("max_depth_m").unwrap().is_not_reached());
    }

    #[test]
    fn reference_series_reproduce_thesis_reported() {
        use crate::metrics::testing::read_reference;
        // (series, quantity, time or None for min/max, name, reference value); the CSV values
        // have 6 significant digits.
        let cases: [(&str, &str, Option<f64>, &str, f64); 8] = [
            (
                "straight_line",
                "theta_deg",
                Some(200.0),
                "theta_at_200s_deg",
                -0.423,
            ),
            ("straight_line", "y0_m", Some(200.0), "y0_at_200s_m", -0.315),
            ("sternplane", "theta_deg", None, "min_theta_deg", -19.035),
            (
                "sternplane",
                "theta_deg",
                Some(120.0),
                "theta_at_120s_deg",
                -17.566,
            ),
            (
                "sternplane",
                "depth",
                Some(200.0),
                "depth_at_200s_m",
                288.787,
            ),
            ("sternplane", "speed", Some(200.0), "speed_at_200s_kn", 4.84),
            ("bowplane_step", "depth", None, "min_depth_m", 184.929),
            (
                "bowplane_step",
                "depth",
                Some(400.0),
                "depth_at_400s_m",
                194.006,
            ),
        ];
        for (series, q, t, name, reference) in cases {
            let s = read_reference(series);
            let q = Quantity::by_name(q).unwrap();
            let m = match t {
                Some(t) => at_time(&s, q, t),
                None => extrema(&s, q),
            };
            let got = m
                .number(name)
                .unwrap_or_else(|| panic!("{series}: {name} in {m:?}"));
            assert_abs_diff_eq!(got, reference, epsilon = 0.005);
        }
    }

    #[test]
    fn peaks_are_signed_and_in_order() {
        let s = run();
        // theta = -0.1 cos(t/20) deg: minimum at t = 0 (the first sample, not a peak), then
        // +0.1, -0.1, +0.1 at t = 20 pi, 40 pi, 60 pi.
        let p = peaks(&s, Quantity::PITCH, 0.0);
        assert_eq!(p.len(), 3);
        for (k, peak) in p.iter().enumerate() {
            let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            let t = 20.0 * (k + 1) as f64 * std::f64::consts::PI;
            assert_abs_diff_eq!(peak.t, t, epsilon = 1e-3);
            assert_abs_diff_eq!(peak.value, sign * 0.1, epsilon = 1e-9);
        }
    }
}
