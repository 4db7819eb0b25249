//! Per-channel and per-metric verdicts of a subsim run against a [`ReferenceSeries`].
//!
//! subsim's samples are resampled onto the reference time base ([`Resampler`]: linear
//! interpolation between the samples around each reference time; pass finer samples for a closer
//! resampling). At every reference time t_i the error is e_i = subsim(t_i) - reference(t_i);
//! the maximum |e_i|, the RMS sqrt(mean e_i^2) and the time of the worst point are reported, and
//! the [`Tolerance`] decides which points are outside.
//!
//! Tolerances and reported errors are in the channel's *user unit*, the unit its trace name
//! carries (deg for `psi_deg`, deg/s for `r_degps`, m, m/s, rpm, N m, -); they are converted to
//! SI once, here, with the channel's own conversion ([`Channel::scale`]).

use super::series::{ReferenceSeries, ResampleError, Resampler, range_on};
use crate::physics::channels::Scale;
use crate::physics::channels::{CHANNELS, Channel};
use crate::physics::sample::Sample;

/// How close a channel must be, in the channel's user unit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Tolerance {
    /// |e| <= `abs` at every reference time.
    Band { abs: f64 },
    /// A tube as in modelica-tools' csv-compare: the point of subsim's curve at reference time t
    /// passes when some point of the reference curve (piecewise linear, so points between
    /// reference samples count) with time in [t - dt, t + dt] lies within `dy` of it. `dt` [s].
    Tube { dy: f64, dt: f64 },
}

impl Tolerance {
    /// The same tolerance with its values converted from `channel`'s user unit to SI.
    pub fn to_si(self, channel: &Channel) -> Tolerance {
        match self {
            Tolerance::Band { abs } => Tolerance::Band {
                abs: from_user(channel, abs),
            },
            Tolerance::Tube { dy, dt } => Tolerance::Tube {
                dy: from_user(channel, dy),
                dt,
            },
        }
    }

    fn defect(self) -> Option<String> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        match self {
            Tolerance::Band { abs } if !ok(abs) => Some(format!("band abs = {abs}")),
            Tolerance::Tube { dy, dt } if !ok(dy) || !ok(dt) => {
                Some(format!("tube dy = {dy}, dt = {dt}"))
            }
            _ => None,
        }
    }
}

/// A user-unit value of `channel` in SI.
fn from_user(channel: &Channel, x: f64) -> f64 {
    match channel.scale {
        Scale::Identity => x,
        Scale::Degrees => x.to_radians(),
    }
}

/// An SI value of `channel` in its user unit.
fn to_user(channel: &Channel, x: f64) -> f64 {
    match channel.scale {
        Scale::Identity => x,
        Scale::Degrees => x.to_degrees(),
    }
}

/// The user unit of a channel, as its description states it (`deg`, `deg/s`, `m/s`, `N m`, `-`).
pub fn user_unit(channel: &Channel) -> &'static str {
    let d = channel.description;
    match (d.rfind('['), d.rfind(']')) {
        (Some(a), Some(b)) if a < b => &d[a + 1..b],
        _ => "",
    }
}

/// What to check for one channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelCheck {
    /// Trace channel name (`psi_deg`).
    pub channel: String,
    /// In the channel's user unit.
    pub tolerance: Tolerance,
}

/// One channel's result, errors in the channel's user unit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelComparison {
    pub channel: String,
    /// User unit of the errors and the tolerance (`deg`).
    pub unit: String,
    /// max |subsim - reference| over the reference times.
    pub max_abs_error: f64,
    /// sqrt(mean (subsim - reference)^2) over the reference times.
    pub rms_error: f64,
    /// Reference time of the largest |error| [s] (the first, on ties).
    pub worst_t_s: f64,
    /// As given, in the user unit.
    pub tolerance: Tolerance,
    /// No point outside the tolerance.
    pub pass: bool,
    /// Reference times at which the tolerance is not met.
    pub points_outside: usize,
}

/// A scalar figure against its reference value.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MetricCheck {
    pub name: String,
    pub subsim: f64,
    pub reference: f64,
    /// subsim - reference.
    pub error: f64,
    /// Largest allowed |error|, in the metric's unit.
    pub tolerance: f64,
    pub pass: bool,
}

/// The result of comparing one run with one reference file (an entry of results.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    pub reference_file: String,
    pub channels: Vec<ChannelComparison>,
    pub metrics: Vec<MetricCheck>,
    /// Every channel and every metric passes.
    pub pass: bool,
}

impl Comparison {
    /// Add a metric verdict, updating `pass`.
    pub fn push_metric(&mut self, metric: MetricCheck) {
        self.pass &= metric.pass;
        self.metrics.push(metric);
    }
}

/// Why a comparison cannot be made (the inputs, not the verdict).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    #[error("unknown channel `{0}` (channels are the trace.csv column names, e.g. `psi_deg`)")]
    UnknownChannel(String),
    #[error("channel `{0}` is not in the reference")]
    MissingChannel(String),
    #[error("channel `{channel}`: invalid tolerance ({what}): values must be finite and >= 0")]
    InvalidTolerance { channel: String, what: String },
    #[error("{0}")]
    Reference(String),
    #[error(transparent)]
    Resample(#[from] ResampleError),
}

/// |subsim - reference| <= `tol`, for a scalar figure (same unit for all three).
pub fn metric_check(name: &str, subsim_value: f64, reference_value: f64, tol: f64) -> MetricCheck {
    let error = subsim_value - reference_value;
    MetricCheck {
        name: name.to_string(),
        subsim: subsim_value,
        reference: reference_value,
        error,
        tolerance: tol,
        pass: error.abs() <= tol,
    }
}

/// The trace channel named `name`, with its SI reference values.
pub(crate) fn reference_channel<'r>(
    reference: &'r ReferenceSeries,
    name: &str,
) -> Result<(&'static Channel, &'r [f64]), CompareError> {
    let channel = CHANNELS
        .iter()
        .find(|c| c.name == name && c.name != "t_s")
        .ok_or_else(|| CompareError::UnknownChannel(name.to_string()))?;
    let values = reference
        .channel(name)
        .ok_or_else(|| CompareError::MissingChannel(name.to_string()))?;
    Ok((channel, values))
}

/// Compare the channels of `checks`; `reference_file` is recorded as given. Metrics are added
/// afterwards with [`Comparison::push_metric`].
pub fn compare(
    reference_file: &str,
    samples: &[Sample],
    reference: &ReferenceSeries,
    checks: &[ChannelCheck],
) -> Result<Comparison, CompareError> {
    if let Some(defect) = reference.defect() {
        return Err(CompareError::Reference(defect));
    }
    let resampler = Resampler::new(samples, &reference.times)?;
    let channels = checks
        .iter()
        .map(|c| check_channel(&resampler, samples, reference, &c.channel, c.tolerance))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Comparison {
        reference_file: reference_file.to_string(),
        pass: channels.iter().all(|c| c.pass),
        channels,
        metrics: Vec::new(),
    })
}

/// Compare one channel.
pub fn compare_channel(
    samples: &[Sample],
    reference: &ReferenceSeries,
    channel: &str,
    tolerance: Tolerance,
) -> Result<ChannelComparison, CompareError> {
    if let Some(defect) = reference.defect() {
        return Err(CompareError::Reference(defect));
    }
    let resampler = Resampler::new(samples, &reference.times)?;
    check_channel(&resampler, samples, reference, channel, tolerance)
}

fn check_channel(
    resampler: &Resampler,
    samples: &[Sample],
    reference: &ReferenceSeries,
    name: &str,
    tolerance: Tolerance,
) -> Result<ChannelComparison, CompareError> {
    let (channel, expected) = reference_channel(reference, name)?;
    if let Some(what) = tolerance.defect() {
        return Err(CompareError::InvalidTolerance {
            channel: name.to_string(),
            what,
        });
    }
    let got = resampler.values(samples, channel);
    let times = &reference.times;
    let si = tolerance.to_si(channel);
    let (mut max_abs, mut worst_t, mut sum_sq) = (0.0f64, times[0], 0.0);
    let mut outside = 0usize;
    for (i, (&y, &r)) in got.iter().zip(expected).enumerate() {
        let e = y - r;
        let a = e.abs();
        // A NaN point becomes (and stays) the worst.
        if !max_abs.is_nan() && (a.is_nan() || a > max_abs) {
            max_abs = a;
            worst_t = times[i];
        }
        sum_sq += e * e;
        let inside = match si {
            Tolerance::Band { abs } => a <= abs,
            Tolerance::Tube { dy, dt } => {
                let (lo, hi) = range_on(times, expected, times[i] - dt, times[i] + dt);
                y >= lo - dy && y <= hi + dy
            }
        };
        outside += usize::from(!inside);
    }
    let rms = (sum_sq / got.len() as f64).sqrt();
    Ok(ChannelComparison {
        channel: name.to_string(),
        unit: user_unit(channel).to_string(),
        max_abs_error: to_user(channel, max_abs),
        rms_error: to_user(channel, rms),
        worst_t_s: worst_t,
        tolerance,
        pass: outside == 0,
        points_outside: outside,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn user_units_come_from_the_channel_table() {
        let unit = |n| Channel::by_name(n).map(user_unit);
        assert_eq!(unit("psi_deg"), Some("deg"));
        assert_eq!(unit("r_degps"), Some("deg/s"));
        assert_eq!(unit("u_mps"), Some("m/s"));
        assert_eq!(unit("Q_Nm"), Some("N m"));
        assert_eq!(unit("n_rpm"), Some("rpm"));
        assert_eq!(unit("J"), Some("-"));
        for c in &CHANNELS {
            assert!(!user_unit(c).is_empty(), "{}", c.name);
        }
    }

    #[test]
    fn tolerances_serialise_tagged() {
        let band = serde_json::to_string(&Tolerance::Band { abs: 0.25 }).expect("json");
        assert_eq!(band, r#"{"kind":"band","abs":0.25}"#);
        let tube: Tolerance =
            serde_json::from_str(r#"{"kind":"tube","dy":0.1,"dt":0.5}"#).expect("parse");
        assert_eq!(tube, Tolerance::Tube { dy: 0.1, dt: 0.5 });
        assert!(serde_json::from_str::<Tolerance>(r#"{"kind":"band","abs":1,"x":2}"#).is_err());
    }

    #[test]
    fn metric_checks_are_absolute() {
        let m = metric_check("advance_m", 123.3, 123.071, 0.5);
        assert!(m.pass);
        approx::assert_relative_eq!(m.error, 0.229, max_relative = 1e-9);
        assert!(!metric_check("x", 1.0, 0.0, 0.5).pass);
        assert!(!metric_check("x", f64::NAN, 0.0, 0.5).pass);
    }

    #[test]
    fn bad_tolerances_and_channels_are_errors() {
        let samples: Vec<Sample> = (0..3)
            .map(|i| Sample {
                t: f64::from(i),
                ..Sample::default()
            })
            .collect();
        let reference = ReferenceSeries::from_samples(&samples);
        let band = |abs| Tolerance::Band { abs };
        assert_eq!(
            compare_channel(&samples, &reference, "psi", band(1.0)),
            Err(CompareError::UnknownChannel("psi".into()))
        );
        assert!(compare_channel(&samples, &reference, "t_s", band(1.0)).is_err());
        let e = compare_channel(&samples, &reference, "psi_deg", band(-1.0)).expect_err("neg");
        assert_eq!(
            e.to_string(),
            "channel `psi_deg`: invalid tolerance (band abs = -1): values must be finite and >= 0"
        );
        let mut partial = reference.clone();
        partial.channels.remove("T_N");
        assert_eq!(
            compare_channel(&samples, &partial, "T_N", band(1.0)),
            Err(CompareError::MissingChannel("T_N".into()))
        );
    }
}
