//! What every figure of the report is made with, in a leaf file: the figure type, its size, the
//! rendering of a chart into it, the representative case with its trace ([`Shown`]), and small
//! helpers for series (decimated points, diamond markers, spans). The family figures
//! ([`super::figures`]), the track ([`super::track`]) and the zig-zag ([`super::zigzag`]) use it
//! without importing one another.

use serde::Serialize;

use super::record::CaseRecord;
use crate::physics::sample::Sample;
use crate::plot::{LineChart, decimate};

/// Points per plotted series: a few per pixel column of a figure.
pub const MAX_POINTS: usize = 600;
/// Figure width [px] (the print column is about 700 px; figures scale down to it).
pub const WIDTH: u32 = 760;
/// Height of a time-series figure [px].
pub const TIME_H: u32 = 290;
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

/// Renders `chart` at [`WIDTH`] x `height`.
pub fn render(chart: &LineChart, height: u32, caption: String) -> Result<Figure, String> {
    let svg = chart
        .to_svg(WIDTH, height)
        .map_err(|e| format!("figure `{}`: {e}", chart.title))?;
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
