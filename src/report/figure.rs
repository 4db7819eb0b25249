//! What every figure of the report is made with, in a leaf file: the figure type, its size, the
//! rendering of a chart into it, the representative case with its trace ([`Shown`]), and small
//! helpers for series (decimated points, diamond markers, spans). The family figures
//! ([`super::figures`]), the track ([`super::track`]) and the zig-zag ([`super::zigzag`]) use it
//! without importing one another.

use serde::Serialize;

use super::record::CaseRecord;
use crate::physics::sample::Sample;
use crate::plot::{LineChart, LineStyle, Series, decimate, svg_height};

/// Points per plotted series: a few per pixel column of a figure.
pub const MAX_POINTS: usize = 600;
/// Figure width [px]: the A4 print column (186 mm at 96 px per inch is 703 px), so that print
/// shows the figure at its own scale; on screen the CSS stretches it to the column.
pub const WIDTH: u32 = 700;
/// Height of a time-series figure [px] (its key row included).
pub const TIME_H: u32 = 300;
/// Height of a track figure [px].
pub const TRACK_H: u32 = 620;
/// Height of a sweep figure [px].
pub const SWEEP_H: u32 = 380;
/// One figure: an inline SVG with its caption.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Figure {
    pub title: String,
    pub caption: String,
    pub svg: String,
    pub width: u32,
    pub height: u32,
}

/// Renders `chart` at [`WIDTH`] x `height` (and its key row).
pub fn render(chart: &LineChart, height: u32, caption: String) -> Result<Figure, String> {
    let svg = chart
        .to_svg(WIDTH, height)
        .map_err(|e| format!("figure `{}`: {e}", chart.title))?;
    let height = svg_height(&svg).unwrap_or(height);
    Ok(Figure {
        title: chart.title.clone(),
        caption,
        svg,
        width: WIDTH,
        height,
    })
}

/// A representative case with its trace.
#[derive(Debug, Clone)]
pub struct Shown<'a> {
    pub case: &'a CaseRecord,
    pub samples: Vec<Sample>,
    /// The names of the samples' extra channels ([`Sample::extra`]).
    pub channels: Vec<String>,
    /// Legend text: the swept values (or the case id).
    pub label: String,
    /// Palette index.
    pub colour: usize,
    /// The same case's trace in the baseline run (`--baseline`), drawn faintly behind.
    pub baseline: Option<Vec<Sample>>,
}

/// Legend text of a baseline curve.
pub const BASELINE: &str = "baseline";

impl Shown<'_> {
    /// The faint baseline curve of `f` against time, in the case's colour, when there is a
    /// baseline trace.
    pub fn faint(&self, f: impl Fn(&Sample) -> f64) -> Option<Series> {
        let b = self.baseline.as_ref().filter(|b| !b.is_empty())?;
        Some(faint_series(pts(b, f), self.colour))
    }
}

/// A faint baseline series of `points`.
pub fn faint_series(points: Vec<(f64, f64)>, colour: usize) -> Series {
    Series::new(BASELINE, points)
        .with_style(LineStyle::Faint)
        .with_colour(colour)
}

/// `f` over the trace, decimated.
pub fn pts(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    let p: Vec<(f64, f64)> = samples.iter().map(|s| (s.t, f(s))).collect();
    decimate(&p, MAX_POINTS)
}

/// Closed diamonds of half-size `half` (x, y) around `at`, separated by gaps: markers.
pub fn diamonds(at: &[(f64, f64)], half: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(at.len() * 6);
    for &(x, y) in at {
        out.extend([
            (x - half.0, y),
            (x, y + half.1),
            (x + half.0, y),
            (x, y - half.1),
            (x - half.0, y),
            (f64::NAN, f64::NAN),
        ]);
    }
    out
}

/// (min, max) of finite values.
pub fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo <= hi { (lo, hi) } else { (0.0, 1.0) }
}
