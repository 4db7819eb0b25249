//! Axes: data ranges (padded, bounded, equalised for tracks), ticks with their decimals, and
//! the sizes of the label areas around the plot.

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;

use super::LineChart;
use super::PlotError;
use super::text::text_size;

/// Tick-label and axis-description font sizes [px], ticks per axis, and the margin around
/// the plot [px].
pub(super) const TICK_PX: f64 = 14.0;
pub(super) const DESC_PX: f64 = 15.0;
pub(super) const N_TICKS: usize = 8;
pub(super) const MARGIN: i32 = 12;

/// Widest category label [px].
pub(super) fn category_width(categories: &[(f64, String)]) -> Result<i32, PlotError> {
    let mut w = 0;
    for (_, label) in categories {
        w = w.max(text_size(label, TICK_PX)?.0);
    }
    Ok(w)
}

/// An axis: its range (in drawing order), tick positions and tick-label decimals.
#[derive(Debug, Clone)]
pub(super) struct Axis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) decimals: usize,
    pub(super) ticks: Vec<f64>,
}

impl Axis {
    pub(super) fn new(lo: f64, hi: f64) -> Axis {
        let ticks = RangedCoordf64::from(lo..hi).key_points(N_TICKS);
        let step = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(f64::INFINITY, f64::min);
        let step = if step.is_finite() {
            step
        } else {
            (hi - lo).abs()
        };
        let decimals = (0..=12)
            .find(|&d| {
                ticks.iter().all(|&v| {
                    let s = 10f64.powi(d as i32);
                    ((v * s).round() / s - v).abs() <= step * 1e-6
                })
            })
            .unwrap_or(12);
        Axis {
            lo,
            hi,
            decimals,
            ticks,
        }
    }

    pub(super) fn label(&self, v: f64) -> String {
        let s = format!("{:.*}", self.decimals, v);
        // No "-0.0": a tick that rounds to zero is zero.
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }

    /// Widest and tallest tick label [px].
    pub(super) fn label_extent(&self) -> Result<(i32, i32), PlotError> {
        let mut ext = (0, 0);
        for &t in &self.ticks {
            let (w, h) = text_size(&self.label(t), TICK_PX)?;
            ext = (ext.0.max(w), ext.1.max(h));
        }
        Ok(ext)
    }
}

/// Data extent of finite values, with a fallback.
pub(super) fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A drawable range from a data extent: padded by 3 %, never empty or absurdly thin.
pub(super) fn padded(ext: Option<(f64, f64)>) -> (f64, f64) {
    let (lo, hi) = ext.unwrap_or((0.0, 1.0));
    let mag = lo.abs().max(hi.abs());
    let min_span = if mag > 0.0 { mag * 1e-6 } else { 1e-9 };
    if hi - lo < min_span {
        let c = 0.5 * (lo + hi);
        let half = if mag > 0.0 { mag * 0.01 } else { 1.0 };
        return (c - half, c + half);
    }
    let pad = 0.03 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Largest magnitude drawn: beyond it plotters' tick search does not end (an infinite span).
pub(super) const MAX_MAGNITUDE: f64 = 1e300;

/// `range` limited to +-[`MAX_MAGNITUDE`], so that its span is finite; values beyond are
/// clipped at the frame like any out-of-range point.
pub(super) fn bounded(range: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = (
        range.0.clamp(-MAX_MAGNITUDE, MAX_MAGNITUDE),
        range.1.clamp(-MAX_MAGNITUDE, MAX_MAGNITUDE),
    );
    if lo < hi {
        (lo, hi)
    } else {
        padded(Some((lo, hi)))
    }
}

/// A fixed range as given (ordered, finite, not empty), else `None`.
pub(super) fn fixed(range: Option<(f64, f64)>) -> Option<(f64, f64)> {
    let (a, b) = range?;
    (a.is_finite() && b.is_finite() && a != b).then(|| (a.min(b), a.max(b)))
}

/// Widens the shorter side so that a data unit has the same length in x and y.
pub(super) fn equalise(
    x: (f64, f64),
    y: (f64, f64),
    plot_w: i32,
    plot_h: i32,
) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (f64::from(plot_w.max(1)), f64::from(plot_h.max(1)));
    let scale = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * scale * px, c + 0.5 * scale * px)
    };
    (widen(x, pw), widen(y, ph))
}

/// The full layout of a chart: ranges and label-area sizes.
pub(super) struct Layout {
    pub(super) x: Axis,
    pub(super) y: Axis,
    pub(super) y_area: i32,
    pub(super) x_area: i32,
    pub(super) margin_right: i32,
}

pub(super) fn layout(
    chart: &LineChart,
    x_range: (f64, f64),
    y_range: (f64, f64),
    area: (i32, i32),
) -> Result<Layout, PlotError> {
    let (_, desc_h) = text_size("Ag", DESC_PX)?;
    let mut x = Axis::new(x_range.0, x_range.1);
    let mut y = Axis::new(y_range.0, y_range.1);
    let mut y_area = 0;
    // The tick labels depend on the ranges and, with equal axes, the ranges on the space the
    // labels leave: iterate to a fixed point (two or three rounds).
    for _ in 0..4 {
        let yw = if chart.y_categories.is_empty() {
            y.label_extent()?.0
        } else {
            category_width(&chart.y_categories)?
        };
        let (xw, xh) = x.label_extent()?;
        let new_y_area = yw + desc_h + 22;
        let x_area = xh + desc_h + 22;
        let margin_right = MARGIN.max(xw / 2 + 4);
        let stable = new_y_area == y_area;
        y_area = new_y_area;
        if stable || !chart.equal_axes {
            return Ok(Layout {
                x,
                y,
                y_area,
                x_area,
                margin_right,
            });
        }
        let plot_w = area.0 - MARGIN - margin_right - y_area;
        let plot_h = area.1 - 2 * MARGIN - x_area;
        let (xr, yr) = equalise(x_range, y_range, plot_w, plot_h);
        let (xr, yr) = (bounded(xr), bounded(yr));
        x = Axis::new(xr.0, xr.1);
        y = Axis::new(yr.0, yr.1);
    }
    let (xw, xh) = x.label_extent()?;
    Ok(Layout {
        x,
        y,
        y_area,
        x_area: xh + desc_h + 22,
        margin_right: MARGIN.max(xw / 2 + 4),
    })
}
