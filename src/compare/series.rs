//! The common column table both reference layouts are read into, and the two pieces of
//! arithmetic on time series the comparison needs: resampling subsim's samples onto the
//! reference time base, and the range of a piecewise-linear curve over a time window.

use std::collections::BTreeMap;

use crate::physics::channels::{CHANNELS, Channel};
use crate::physics::sample::Sample;

/// A reference time series in SI units (angles rad, rates rad/s, torque N m, n rpm), keyed by
/// trace channel name (`psi_deg`, `z0_m`, `n_rpm`: the name says the *file* unit, the values are
/// SI like [`Sample`]'s). A legacy file fills 21 channels, a trace CSV all 25.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct ReferenceSeries {
    /// Sample times [s], strictly increasing.
    pub times: Vec<f64>,
    /// Channel name -> one SI value per entry of `times`.
    pub channels: BTreeMap<String, Vec<f64>>,
}

impl ReferenceSeries {
    /// Every channel of `samples` except `t_s` (e.g. a trace CSV read with
    /// [`read_trace_csv`](crate::output::read_trace_csv), or a run used as a reference).
    pub fn from_samples(samples: &[Sample]) -> ReferenceSeries {
        let channels = CHANNELS
            .iter()
            .filter(|c| c.name != "t_s")
            .map(|c| {
                (
                    c.name.to_string(),
                    samples.iter().map(|s| c.si(s)).collect(),
                )
            })
            .collect();
        ReferenceSeries {
            times: samples.iter().map(|s| s.t).collect(),
            channels,
        }
    }

    /// The SI values of channel `name`, if the reference has it.
    pub fn channel(&self, name: &str) -> Option<&[f64]> {
        self.channels.get(name).map(Vec::as_slice)
    }

    /// Number of reference times.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no reference times.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Why the table is not usable as a time base, if it is not: times empty, not finite or not
    /// strictly increasing, or a channel of the wrong length.
    pub fn defect(&self) -> Option<String> {
        if self.times.is_empty() {
            return Some("the reference has no samples".into());
        }
        if let Some(t) = self.times.iter().find(|t| !t.is_finite()) {
            return Some(format!("reference time {t} is not finite"));
        }
        if let Some(w) = self.times.windows(2).find(|w| w[1] <= w[0]) {
            return Some(format!(
                "reference times are not strictly increasing ({} s then {} s)",
                w[0], w[1]
            ));
        }
        self.channels
            .iter()
            .find(|(_, v)| v.len() != self.times.len())
            .map(|(name, v)| {
                format!(
                    "reference channel `{name}` has {} values for {} times",
                    v.len(),
                    self.times.len()
                )
            })
    }
}

/// Where each reference time falls among subsim's samples: linear interpolation between the two
/// samples around it (so the result is as good as the sample spacing; give finer samples, e.g.
/// from the dense output, for a closer resampling). Built once per pair of time bases and applied
/// to every channel.
#[derive(Debug, Clone)]
pub struct Resampler {
    /// (left sample, right sample, weight of the right one) per reference time.
    taps: Vec<(usize, usize, f64)>,
}

/// Reference times this close to the ends of subsim's span (relative to 1 + |t|) count as
/// covered, so a run ending at 199.99999999 s still covers a reference at 200 s.
const COVER_SLACK: f64 = 1e-9;

/// Why subsim's samples cannot be resampled onto a reference time base.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResampleError {
    #[error("subsim produced no samples")]
    NoSamples,
    #[error(
        "subsim sample {index} has time {t} s, which is not finite or precedes the one before it"
    )]
    Unordered { index: usize, t: f64 },
    #[error(
        "subsim's samples span [{first}, {last}] s but the reference needs [{needed_first}, {needed_last}] s"
    )]
    NotCovered {
        first: f64,
        last: f64,
        needed_first: f64,
        needed_last: f64,
    },
}

impl Resampler {
    /// Taps for `samples` (time order, repeated times allowed: the later sample wins) at `times`.
    pub fn new(samples: &[Sample], times: &[f64]) -> Result<Resampler, ResampleError> {
        let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
            return Err(ResampleError::NoSamples);
        };
        if !first.t.is_finite() {
            return Err(ResampleError::Unordered {
                index: 0,
                t: first.t,
            });
        }
        for (index, w) in samples.windows(2).enumerate() {
            if !w[1].t.is_finite() || w[1].t < w[0].t {
                return Err(ResampleError::Unordered {
                    index: index + 1,
                    t: w[1].t,
                });
            }
        }
        let not_covered = || ResampleError::NotCovered {
            first: first.t,
            last: last.t,
            needed_first: times.first().copied().unwrap_or(f64::NAN),
            needed_last: times.last().copied().unwrap_or(f64::NAN),
        };
        let n = samples.len();
        let mut taps = Vec::with_capacity(times.len());
        for &t in times {
            let slack = COVER_SLACK * (1.0 + t.abs());
            let covered = t >= first.t - slack && t <= last.t + slack;
            if !covered {
                return Err(not_covered());
            }
            // First sample after t; the one before it is the last at or before t.
            let right = samples.partition_point(|s| s.t <= t);
            let tap = if right == 0 {
                (0, 0, 0.0)
            } else if right == n || samples[right - 1].t == t {
                (right - 1, right - 1, 0.0)
            } else {
                let (a, b) = (&samples[right - 1], &samples[right]);
                (right - 1, right, (t - a.t) / (b.t - a.t))
            };
            taps.push(tap);
        }
        Ok(Resampler { taps })
    }

    /// The SI values of `channel` at the reference times.
    pub fn values(&self, samples: &[Sample], channel: &Channel) -> Vec<f64> {
        self.taps
            .iter()
            .map(|&(a, b, w)| {
                let ya = channel.si(&samples[a]);
                if w == 0.0 {
                    ya
                } else {
                    ya + w * (channel.si(&samples[b]) - ya)
                }
            })
            .collect()
    }
}

/// The piecewise-linear curve through (`times`, `values`) evaluated at `t` (clamped to its ends).
pub fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
    let right = times.partition_point(|&x| x <= t);
    if right == 0 {
        return values.first().copied().unwrap_or(f64::NAN);
    }
    if right == times.len() || times[right - 1] == t {
        return values[right - 1];
    }
    let (ta, tb) = (times[right - 1], times[right]);
    let (ya, yb) = (values[right - 1], values[right]);
    ya + (t - ta) / (tb - ta) * (yb - ya)
}

/// The smallest and largest value the piecewise-linear curve through (`times`, `values`) takes on
/// `[a, b]` (clipped to the curve's span). A continuous curve on an interval takes every value in
/// between, so "some point of the curve within [a, b] lies within dy of y" is exactly
/// `lo - dy <= y <= hi + dy`. The extremes of a polyline lie at its vertices or at the window's
/// ends, which is all this looks at.
pub fn range_on(times: &[f64], values: &[f64], a: f64, b: f64) -> (f64, f64) {
    let (Some(&t0), Some(&tn)) = (times.first(), times.last()) else {
        return (f64::NAN, f64::NAN);
    };
    let (a, b) = (a.max(t0), b.min(tn));
    let (ya, yb) = (interpolate(times, values, a), interpolate(times, values, b));
    let (mut lo, mut hi) = (ya.min(yb), ya.max(yb));
    let start = times.partition_point(|&x| x <= a);
    let end = times.partition_point(|&x| x < b);
    for &y in values.get(start..end).unwrap_or_default() {
        lo = lo.min(y);
        hi = hi.max(y);
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(times: &[f64]) -> Vec<Sample> {
        times
            .iter()
            .map(|&t| Sample {
                t,
                z0: 2.0 * t,
                ..Sample::default()
            })
            .collect()
    }

    fn z0() -> &'static Channel {
        Channel::by_name("z0_m").expect("z0_m")
    }

    #[test]
    fn resampling_is_linear_between_samples() {
        let samples = ramp(&[0.0, 1.0, 3.0]);
        let r = Resampler::new(&samples, &[0.0, 0.5, 1.0, 2.5, 3.0]).expect("covered");
        assert_eq!(r.values(&samples, z0()), [0.0, 1.0, 2.0, 5.0, 6.0]);
    }

    #[test]
    fn repeated_sample_times_take_the_later_sample() {
        let mut samples = ramp(&[0.0, 1.0, 1.0, 2.0]);
        samples[2].z0 = 10.0;
        let r = Resampler::new(&samples, &[1.0, 1.5]).expect("covered");
        assert_eq!(r.values(&samples, z0()), [10.0, 7.0]);
    }

    #[test]
    fn resampling_needs_ordered_covering_samples() {
        let samples = ramp(&[0.0, 1.0]);
        let e = Resampler::new(&samples, &[0.0, 1.5]).expect_err("beyond the end");
        assert_eq!(
            e.to_string(),
            "subsim's samples span [0, 1] s but the reference needs [0, 1.5] s"
        );
        assert!(Resampler::new(&samples, &[1.0 + 1e-12]).is_ok());
        let e = Resampler::new(&ramp(&[0.0, 2.0, 1.0]), &[0.5]).expect_err("unordered");
        assert_eq!(e, ResampleError::Unordered { index: 2, t: 1.0 });
        assert_eq!(
            Resampler::new(&[], &[0.0]).err(),
            Some(ResampleError::NoSamples)
        );
    }

    #[test]
    fn range_of_a_polyline_on_a_window() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let y = [0.0, 4.0, -2.0, 0.0];
        assert_eq!(range_on(&t, &y, 0.25, 0.75), (1.0, 3.0));
        assert_eq!(range_on(&t, &y, 0.5, 2.5), (-2.0, 4.0));
        assert_eq!(range_on(&t, &y, -5.0, 0.5), (0.0, 2.0));
        assert_eq!(range_on(&t, &y, 1.0, 1.0), (4.0, 4.0));
        assert_eq!(interpolate(&t, &y, 1.5), 1.0);
        assert_eq!(interpolate(&t, &y, 9.0), 0.0);
    }

    #[test]
    fn a_reference_from_samples_has_every_channel_but_time() {
        let series = ReferenceSeries::from_samples(&ramp(&[0.0, 0.5]));
        assert_eq!(series.channels.len(), 25);
        assert_eq!(series.times, [0.0, 0.5]);
        assert_eq!(series.channel("z0_m"), Some(&[0.0, 1.0][..]));
        assert!(series.channel("t_s").is_none());
        assert_eq!(series.defect(), None);
        let mut bad = series.clone();
        bad.times[1] = 0.0;
        assert!(
            bad.defect()
                .is_some_and(|d| d.contains("strictly increasing"))
        );
        let mut bad = series;
        bad.channels.insert("x".into(), vec![1.0]);
        assert_eq!(
            bad.defect().as_deref(),
            Some("reference channel `x` has 1 values for 2 times")
        );
    }
}
