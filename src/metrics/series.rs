//! One scalar signal on the output grid and the operations every metric family is built from:
//! interpolation, the first crossing of a level, time averages and integrals, and extrema
//! (single and successive) refined with a parabola.
//!
//! Interpolation between samples is linear, or cubic Hermite when the signal carries its time
//! derivative at the samples ([`Interpolation`]). The derivatives used are exact functions of the
//! sampled state, the kinematics of docs/model.md Sec. 11 ([`heading_rate`], [`pitch_rate`],
//! [`earth_velocity`]), so Hermite interpolation is fourth-order accurate in the sample interval
//! where linear interpolation is second-order.

use std::f64::consts::PI;

use crate::physics::roots::brent;
use crate::physics::sample::Sample;

pub(crate) use crate::physics::units::KNOT;

/// How a value between two output samples is reconstructed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// The straight line between the samples: the definition of the reference figures
    /// (`thesis_reported.yaml`); error O(dt^2) in the sample interval dt.
    #[default]
    Linear,
    /// The cubic through the two samples with the signal's rate at both (the kinematics of
    /// docs/model.md Sec. 11 evaluated on each sample); error O(dt^4). Falls back to linear on a segment
    /// where the signal has no rate or a rate is not finite.
    Hermite,
}

/// dpsi/dt = (q sin phi + r cos phi)/cos theta [rad/s] (docs/model.md Sec. 11).
pub fn heading_rate(s: &Sample) -> f64 {
    (s.q * s.phi.sin() + s.r * s.phi.cos()) / s.theta.cos()
}

/// dtheta/dt = q cos phi - r sin phi [rad/s] (docs/model.md Sec. 11).
pub fn pitch_rate(s: &Sample) -> f64 {
    s.q * s.phi.cos() - s.r * s.phi.sin()
}

/// (dx0/dt, dy0/dt, dz0/dt), the earth-frame velocity of the body origin [m/s] (docs/model.md Sec. 11,
/// the x0 row of Eq 4.1).
pub fn earth_velocity(s: &Sample) -> [f64; 3] {
    let (sf, cf) = s.phi.sin_cos();
    let (st, ct) = s.theta.sin_cos();
    let (sp, cp) = s.psi.sin_cos();
    let (u, v, w) = (s.u, s.v, s.w);
    [
        u * ct * cp + v * (sf * st * cp - cf * sp) + w * (sf * sp + cf * st * cp),
        u * ct * sp + v * (cf * cp + sf * st * sp) + w * (cf * st * sp - sf * cp),
        -u * st + v * ct * sf + w * ct * cf,
    ]
}

/// Removes the jumps of an angle series that was wrapped into one turn: wherever two successive
/// values differ by more than half a `period`, whole periods are added to the rest. Sampled at
/// 0.5 s this is exact for any rate below one turn per second; a series that is not wrapped
/// (as [`Sample::psi`]) is returned unchanged.
pub fn unwrap_angle(y: &mut [f64], period: f64) {
    let mut offset = 0.0;
    let mut prev_raw = match y.first() {
        Some(&v) => v,
        None => return,
    };
    for v in y.iter_mut().skip(1) {
        let raw = *v;
        let d = raw - prev_raw;
        if d > period / 2.0 {
            offset -= period;
        } else if d < -period / 2.0 {
            offset += period;
        }
        prev_raw = raw;
        *v = raw + offset;
    }
}

/// A local extreme: its time [s] and value (in the series' unit).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Peak {
    pub t: f64,
    pub value: f64,
}

/// A scalar signal at the sample times, optionally with its time derivative.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Sample times [s], non-decreasing.
    pub t: Vec<f64>,
    /// Values.
    pub y: Vec<f64>,
    /// dy/dt at the samples, for Hermite interpolation.
    pub dy: Option<Vec<f64>>,
}

impl Series {
    /// `value` of every sample, without a rate.
    pub fn of(samples: &[Sample], value: impl Fn(&Sample) -> f64) -> Series {
        Series {
            t: samples.iter().map(|s| s.t).collect(),
            y: samples.iter().map(value).collect(),
            dy: None,
        }
    }

    /// `value` and its time derivative `rate` of every sample.
    pub fn with_rate(
        samples: &[Sample],
        value: impl Fn(&Sample) -> f64,
        rate: impl Fn(&Sample) -> f64,
    ) -> Series {
        Series {
            dy: Some(samples.iter().map(rate).collect()),
            ..Series::of(samples, value)
        }
    }

    /// The series with `c` added to every value.
    pub fn offset(mut self, c: f64) -> Series {
        self.y.iter_mut().for_each(|y| *y += c);
        self
    }

    /// The series times `c` (values and rates).
    pub fn scaled(mut self, c: f64) -> Series {
        self.y.iter_mut().for_each(|y| *y *= c);
        if let Some(dy) = &mut self.dy {
            dy.iter_mut().for_each(|d| *d *= c);
        }
        self
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// `true` without samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The last sample time, if any.
    pub fn t_end(&self) -> Option<f64> {
        self.t.last().copied()
    }

    /// The segment [t_i, t_i+1] holding `time`, or `None` outside the samples (or with fewer
    /// than two).
    fn segment(&self, time: f64) -> Option<usize> {
        let n = self.len();
        if n < 2 || !(time >= self.t[0] && time <= self.t[n - 1]) {
            return None;
        }
        let i = self.t.partition_point(|&x| x <= time);
        Some(i.saturating_sub(1).min(n - 2))
    }

    fn linear(&self, i: usize, time: f64) -> f64 {
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let h = t1 - t0;
        if h <= 0.0 {
            return self.y[i + 1];
        }
        let s = (time - t0) / h;
        self.y[i] + s * (self.y[i + 1] - self.y[i])
    }

    fn eval(&self, i: usize, time: f64, interp: Interpolation) -> f64 {
        let rates = match (&self.dy, interp) {
            (Some(dy), Interpolation::Hermite) if dy[i].is_finite() && dy[i + 1].is_finite() => {
                (dy[i], dy[i + 1])
            }
            _ => return self.linear(i, time),
        };
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        let h = t1 - t0;
        if h <= 0.0 {
            return self.y[i + 1];
        }
        let s = (time - t0) / h;
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * self.y[i] + h10 * h * rates.0 + h01 * self.y[i + 1] + h11 * h * rates.1
    }

    /// The value at `time`, or `None` outside the sampled interval.
    pub fn at(&self, time: f64, interp: Interpolation) -> Option<f64> {
        if self.len() == 1 && time == self.t[0] {
            return Some(self.y[0]);
        }
        self.segment(time).map(|i| self.eval(i, time, interp))
    }

    /// The first time at or after `from` at which the signal equals `level`, found from the
    /// signs of the samples (a double crossing inside one sample interval is not seen) and
    /// located on the interpolant of that interval. `None` when it never gets there.
    pub fn first_crossing(&self, level: f64, from: f64, interp: Interpolation) -> Option<f64> {
        let n = self.len();
        if n < 2 {
            return (n == 1 && self.t[0] >= from && self.y[0] == level).then(|| self.t[0]);
        }
        let start = from.max(self.t[0]);
        let i0 = self.segment(start)?;
        let mut ga = self.eval(i0, start, interp) - level;
        if ga == 0.0 {
            return Some(start);
        }
        for i in i0..n - 1 {
            let a = if i == i0 { start } else { self.t[i] };
            let gb = self.y[i + 1] - level;
            if gb == 0.0 {
                return Some(self.t[i + 1]);
            }
            if ga * gb < 0.0 {
                return Some(self.root(i, a, level, interp));
            }
            ga = gb;
        }
        None
    }

    /// The root of y - level on [a, t_i+1] of segment i, where the ends have opposite signs.
    fn root(&self, i: usize, a: f64, level: f64, interp: Interpolation) -> f64 {
        let b = self.t[i + 1];
        let linear = || {
            let (y0, y1) = (self.y[i], self.y[i + 1]);
            let s = (y0 - level) / (y0 - y1);
            (self.t[i] + s * (b - self.t[i])).clamp(a, b)
        };
        match interp {
            Interpolation::Linear => linear(),
            Interpolation::Hermite => {
                brent(|x| self.eval(i, x, interp) - level, a, b, 1e-10).unwrap_or_else(linear)
            }
        }
    }

    /// The integral of the linear interpolant over [from, to] (trapezoid rule, exact for the
    /// piecewise-linear signal), or `None` outside the samples or with from > to.
    pub fn integral(&self, from: f64, to: f64) -> Option<f64> {
        let (i0, i1) = (self.segment(from)?, self.segment(to)?);
        if from > to {
            return None;
        }
        let mut sum = 0.0;
        for i in i0..=i1 {
            let a = self.t[i].max(from);
            let b = self.t[i + 1].min(to);
            if b > a {
                sum += 0.5 * (b - a) * (self.linear(i, a) + self.linear(i, b));
            }
        }
        Some(sum)
    }

    /// The time average over [from, to] (the value at `from` when the interval is empty).
    pub fn mean(&self, from: f64, to: f64) -> Option<f64> {
        if to == from {
            return self.at(from, Interpolation::Linear);
        }
        Some(self.integral(from, to)? / (to - from))
    }

    /// The sample index of the largest `sign * y` among the samples with from <= t <= to
    /// (`sign` = 1 for the maximum, -1 for the minimum); the first such sample on ties.
    fn arg_extreme(&self, from: f64, to: f64, sign: f64) -> Option<usize> {
        let mut best: Option<usize> = None;
        for (i, (&t, &y)) in self.t.iter().zip(&self.y).enumerate() {
            if t >= from
                && t <= to
                && y.is_finite()
                && best.is_none_or(|b| sign * y > sign * self.y[b])
            {
                best = Some(i);
            }
        }
        best
    }

    /// The extreme (`sign` = 1 maximum, -1 minimum) over the samples in [from, to], refined with
    /// [`Series::refine`].
    pub fn extreme(&self, from: f64, to: f64, sign: f64) -> Option<Peak> {
        self.arg_extreme(from, to, sign).map(|i| self.refine(i))
    }

    /// The extreme at sample `i`, moved to the vertex of the parabola through samples i-1, i,
    /// i+1 when sample i is a strict local extreme of the three; otherwise (first or last sample,
    /// or a sample that is not a local extreme) the sample itself. For a smooth signal the
    /// vertex value is within O(dt^3) of the true extreme (O(dt^4) where the extreme is
    /// symmetric), the sample only within |y''| dt^2 / 8.
    pub fn refine(&self, i: usize) -> Peak {
        let at_sample = Peak {
            t: self.t[i],
            value: self.y[i],
        };
        if i == 0 || i + 1 >= self.len() {
            return at_sample;
        }
        let (t0, t1, t2) = (self.t[i - 1], self.t[i], self.t[i + 1]);
        let (y0, y1, y2) = (self.y[i - 1], self.y[i], self.y[i + 1]);
        let is_max = y1 >= y0 && y1 >= y2;
        let is_min = y1 <= y0 && y1 <= y2;
        if !(is_max || is_min) || (y0 == y1 && y1 == y2) || t0 >= t1 || t1 >= t2 {
            return at_sample;
        }
        // Newton form p(t) = y0 + d01 (t - t0) + a (t - t0)(t - t1).
        let d01 = (y1 - y0) / (t1 - t0);
        let d12 = (y2 - y1) / (t2 - t1);
        let a = (d12 - d01) / (t2 - t0);
        let tv = 0.5 * (t0 + t1) - d01 / (2.0 * a);
        if !(a != 0.0 && tv.is_finite() && (t0..=t2).contains(&tv)) {
            return at_sample;
        }
        Peak {
            t: tv,
            value: y0 + d01 * (tv - t0) + a * (tv - t0) * (tv - t1),
        }
    }

    /// The successive local extrema, alternating maximum and minimum, in time order, each
    /// refined with [`Series::refine`]. An extreme counts once the signal has moved back from it
    /// by more than `hysteresis` (0: any strict reversal), so the first and last samples are never
    /// peaks and small ripples below `hysteresis` are ignored.
    pub fn peaks(&self, hysteresis: f64) -> Vec<Peak> {
        let mut out = Vec::new();
        let Some(&y0) = self.y.first() else {
            return out;
        };
        let h = hysteresis.max(0.0);
        // dir: +1 while rising (cand is the running maximum), -1 while falling, 0 before the
        // first move.
        let (mut dir, mut cand) = (0.0, 0usize);
        for (i, &y) in self.y.iter().enumerate().skip(1) {
            if !y.is_finite() {
                continue;
            }
            if dir == 0.0 {
                if y - y0 > h {
                    (dir, cand) = (1.0, i);
                } else if y0 - y > h {
                    (dir, cand) = (-1.0, i);
                }
            } else if dir * (y - self.y[cand]) > 0.0 {
                cand = i;
            } else if dir * (self.y[cand] - y) > h {
                out.push(self.refine(cand));
                (dir, cand) = (-dir, i);
            }
        }
        out
    }
}

/// The heading psi [rad] of every sample, unwrapped ([`unwrap_angle`]), with its rate.
pub fn heading(samples: &[Sample]) -> Series {
    let mut s = Series::with_rate(samples, |s| s.psi, heading_rate);
    unwrap_angle(&mut s.y, 2.0 * PI);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn sine(dt: f64, n: usize, rate: bool) -> Series {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        Series {
            y: t.iter().map(|t| t.sin()).collect(),
            dy: rate.then(|| t.iter().map(|t| t.cos()).collect()),
            t,
        }
    }

    #[test]
    fn hermite_beats_linear_by_orders_of_magnitude() {
        let s = sine(0.5, 20, true);
        let lin = (s.at(1.3, Interpolation::Linear).unwrap() - 1.3f64.sin()).abs();
        let her = (s.at(1.3, Interpolation::Hermite).unwrap() - 1.3f64.sin()).abs();
        assert!(
            lin > 1e-2 && her < 1e-2 * lin,
            "linear {lin}, hermite {her}"
        );
        // Without rates Hermite is linear.
        let s = sine(0.5, 20, false);
        assert_eq!(
            s.at(1.3, Interpolation::Hermite),
            s.at(1.3, Interpolation::Linear)
        );
        assert_eq!(s.at(9.6, Interpolation::Linear), None);
    }

    #[test]
    fn first_crossing_from_a_time_between_samples() {
        let s = sine(0.1, 100, true);
        let t = s.first_crossing(0.5, 0.0, Interpolation::Hermite).unwrap();
        // Hermite error about h^4/384 = 3e-7 for h = 0.1.
        assert_abs_diff_eq!(t, 0.5f64.asin(), epsilon = 1e-6);
        let t = s.first_crossing(0.5, 1.0, Interpolation::Linear).unwrap();
        assert_abs_diff_eq!(t, PI - 0.5f64.asin(), epsilon = 1e-3);
        assert_eq!(s.first_crossing(2.0, 0.0, Interpolation::Linear), None);
        assert_eq!(s.first_crossing(0.0, 20.0, Interpolation::Linear), None);
        assert_eq!(
            Series::default().first_crossing(0.0, 0.0, Interpolation::Linear),
            None
        );
    }

    #[test]
    fn integral_and_mean_are_exact_for_piecewise_linear_signals() {
        let s = Series {
            t: vec![0.0, 1.0, 2.0, 4.0],
            y: vec![0.0, 2.0, 2.0, 0.0],
            dy: None,
        };
        assert_abs_diff_eq!(s.integral(0.0, 4.0).unwrap(), 5.0, epsilon = 1e-15);
        assert_abs_diff_eq!(
            s.integral(0.5, 3.0).unwrap(),
            0.75 + 2.0 + 1.5,
            epsilon = 1e-15
        );
        assert_abs_diff_eq!(s.mean(1.0, 2.0).unwrap(), 2.0, epsilon = 1e-15);
        assert_eq!(s.mean(3.0, 3.0), Some(1.0));
        assert_eq!(s.integral(3.0, 1.0), None);
        assert_eq!(s.integral(-1.0, 1.0), None);
    }

    #[test]
    fn peaks_are_successive_extrema_refined_with_a_parabola() {
        let s = sine(0.5, 20, false);
        let p = s.peaks(0.0);
        assert_eq!(p.len(), 3);
        for (k, peak) in p.iter().enumerate() {
            let t = PI / 2.0 + k as f64 * PI;
            assert_abs_diff_eq!(peak.t, t, epsilon = 0.01);
            // The vertex is off by about y'''' h^4 / 24 = 3e-3 at most for h = 0.5; the nearest
            // sample by up to y'' (h/2)^2 / 2 = 3e-2.
            assert_abs_diff_eq!(peak.value, t.sin(), epsilon = 2e-3);
        }
        // A ripple smaller than the hysteresis is not a peak; a plateau gives one peak.
        let ripple = Series {
            t: (0..7).map(f64::from).collect(),
            y: vec![0.0, 1.0, 0.99, 1.0, 1.0, 0.0, -1.0],
            dy: None,
        };
        assert_eq!(ripple.peaks(0.0).len(), 3);
        let p = ripple.peaks(0.1);
        assert_eq!(p.len(), 1);
        // The first maximum, at t = 1, moved towards the ripple by its parabola.
        assert!(p[0].t > 1.0 && p[0].t < 2.0 && p[0].value > 1.0, "{p:?}");
        assert!(Series::default().peaks(0.0).is_empty());
    }

    #[test]
    fn unwrap_removes_wraps_and_leaves_unwrapped_series_alone() {
        let mut y = vec![3.0, -3.0, -2.5, 3.1, 2.0];
        unwrap_angle(&mut y, 2.0 * PI);
        assert_abs_diff_eq!(y[1], 2.0 * PI - 3.0, epsilon = 1e-12);
        assert_abs_diff_eq!(y[3], 3.1, epsilon = 1e-12);
        let mut z = vec![0.0, 3.0, 6.0, 9.0];
        unwrap_angle(&mut z, 360.0);
        assert_eq!(z, vec![0.0, 3.0, 6.0, 9.0]);
    }

    #[test]
    fn kinematic_rates_match_model_rows() {
        let s = Sample {
            phi: 0.1,
            theta: -0.2,
            psi: 0.7,
            u: 2.0,
            v: 0.3,
            w: -0.1,
            q: 0.01,
            r: 0.02,
            ..Sample::default()
        };
        let psi_dot = (0.01 * 0.1f64.sin() + 0.02 * 0.1f64.cos()) / 0.2f64.cos();
        assert_abs_diff_eq!(heading_rate(&s), psi_dot, epsilon = 1e-15);
        assert_abs_diff_eq!(pitch_rate(&s), 0.01 * 0.1f64.cos() - 0.02 * 0.1f64.sin());
        let [_, _, zd] = earth_velocity(&s);
        let expected = 2.0 * 0.2f64.sin() + 0.3 * 0.2f64.cos() * 0.1f64.sin()
            - 0.1 * 0.2f64.cos() * 0.1f64.cos();
        assert_abs_diff_eq!(zd, expected, epsilon = 1e-15);
    }
}
