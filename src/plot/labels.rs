//! Text inside a chart: where each label may go (beside its line, around its point, along its
//! dimension), the first of those spots that no drawn line and no other label covers, and the
//! key row above the plot for the legend and for labels that found no free spot.

use super::PlotError;
use super::ink::{Ink, Rect};
use super::stroke::Stroke;
use super::text::{line_box, write_text};

/// Font size of labels and of the key row [px].
pub(super) const LABEL_PX: f64 = 14.0;
/// Space between a label's text and its box [px].
const PAD: f64 = 2.0;
/// Gap between a line and the box of its label [px]: more than the line's ink reaches (half
/// its width, a pixel of clearance and a grid cell).
const GAP: f64 = 5.0;
/// Step between two tried positions along a line [px].
const SLIDE: f64 = 6.0;
/// Length of a line sample in the key row [px].
pub(super) const SAMPLE_PX: f64 = 26.0;
/// Space between a sample and its text, and between two key entries [px].
const SAMPLE_GAP: f64 = 5.0;
const ENTRY_GAP: f64 = 16.0;
/// Height of a key row [px].
pub(super) const KEY_ROW_PX: f64 = 21.0;

/// What a label belongs to, in pixels of the figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Anchor {
    /// A horizontal line at this y.
    Horizontal(f64),
    /// A vertical line at this x.
    Vertical(f64),
    /// A band between these two y.
    Band(f64, f64),
    /// A marked point.
    Point((f64, f64)),
    /// A dimension line between two points.
    Segment((f64, f64), (f64, f64)),
}

/// How an entry of the key row is drawn left of its text.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Sample {
    Line(Stroke),
    /// A filled swatch in a colour at an opacity, with a dashed edge in the same colour.
    Fill(String, f64),
    /// A circle marker: fill and stroke colours.
    Marker(String, String),
}

/// A label to place: its text and colour, its anchor, and its key-row sample when it has to go
/// there.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Label {
    pub text: String,
    pub colour: String,
    pub anchor: Anchor,
    pub sample: Sample,
}

/// A key-row entry.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    pub text: String,
    pub sample: Sample,
}

/// The box [px] of a label's text with its padding.
pub(super) fn label_box(text: &str) -> Result<(f64, f64), PlotError> {
    let (w, h) = line_box(text, LABEL_PX)?;
    Ok((w + 2.0 * PAD, h + 2.0 * PAD))
}

/// Positions along [lo, hi - len] every [`SLIDE`] px, from the `hi` end first when `from_hi`.
fn slide(lo: f64, hi: f64, len: f64, from_hi: bool) -> Vec<f64> {
    let span = hi - lo - len;
    if span < 0.0 {
        return Vec::new();
    }
    let n = (span / SLIDE).floor() as usize;
    let mut v: Vec<f64> = (0..=n).map(|k| lo + k as f64 * SLIDE).collect();
    v.push(hi - len);
    if from_hi {
        v.reverse();
    }
    v
}

/// The boxes a label of `size` may take beside its anchor, best first, inside `frame`.
pub(super) fn candidates(anchor: Anchor, size: (f64, f64), frame: &Rect) -> Vec<Rect> {
    let (w, h) = size;
    let inner = frame.grown(-2.0);
    let mut out = Vec::new();
    let beside_h = |y: f64, out: &mut Vec<Rect>| {
        for x in slide(inner.x, inner.x + inner.w, w, true) {
            out.push(Rect::new(x, y - GAP - h, w, h));
            out.push(Rect::new(x, y + GAP, w, h));
        }
    };
    match anchor {
        Anchor::Horizontal(y) => beside_h(y, &mut out),
        Anchor::Band(a, b) => {
            let (top, bottom) = (a.min(b), a.max(b));
            for x in slide(inner.x, inner.x + inner.w, w, true) {
                out.push(Rect::new(x, top + GAP, w, h));
                out.push(Rect::new(x, bottom - GAP - h, w, h));
                out.push(Rect::new(x, top - GAP - h, w, h));
                out.push(Rect::new(x, bottom + GAP, w, h));
            }
        }
        Anchor::Vertical(x) => {
            for y in slide(inner.y, inner.y + inner.h, h, false) {
                out.push(Rect::new(x + GAP, y, w, h));
                out.push(Rect::new(x - GAP - w, y, w, h));
            }
        }
        Anchor::Point(p) => {
            for r in [8.0, 12.0, 18.0, 26.0, 36.0, 48.0, 62.0, 80.0] {
                let d = r * std::f64::consts::FRAC_1_SQRT_2;
                for (x, y) in [
                    (p.0 + d, p.1 - d - h),
                    (p.0 + d, p.1 + d),
                    (p.0 - d - w, p.1 - d - h),
                    (p.0 - d - w, p.1 + d),
                    (p.0 - 0.5 * w, p.1 - r - h),
                    (p.0 - 0.5 * w, p.1 + r),
                    (p.0 + r, p.1 - 0.5 * h),
                    (p.0 - r - w, p.1 - 0.5 * h),
                ] {
                    out.push(Rect::new(x, y, w, h));
                }
            }
        }
        Anchor::Segment(a, b) => {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy).max(1e-9);
            let n = (-dy / len, dx / len);
            for t in [0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8] {
                let c = (a.0 + t * dx, a.1 + t * dy);
                // Distance from the box centre to its edge along the normal.
                let reach = 0.5 * (n.0.abs() * w + n.1.abs() * h);
                for d in [GAP, 6.0, 12.0, 20.0, 30.0] {
                    for s in [1.0, -1.0] {
                        let m = (c.0 + s * n.0 * (d + reach), c.1 + s * n.1 * (d + reach));
                        out.push(Rect::new(m.0 - 0.5 * w, m.1 - 0.5 * h, w, h));
                    }
                }
            }
        }
    }
    out.retain(|r| r.within(&inner));
    out
}

/// Boxes taken so far, and the ink they must avoid.
pub(super) struct Placer<'a> {
    pub ink: &'a Ink,
    pub taken: Vec<Rect>,
}

impl Placer<'_> {
    /// The first candidate free of ink and of the boxes taken, which it then takes.
    pub fn place(&mut self, candidates: &[Rect]) -> Option<Rect> {
        let found = candidates
            .iter()
            .copied()
            .find(|r| self.ink.free(*r) && !self.taken.iter().any(|t| t.overlaps(r)))?;
        self.taken.push(found);
        Some(found)
    }
}

/// Writes a placed label: its text on a light box.
pub(super) fn write_label(out: &mut String, at: Rect, text: &str, colour: &str) {
    super::stroke::backdrop(out, at, 0.8, false);
    write_text(
        out,
        (at.x + PAD, at.y + PAD),
        text,
        LABEL_PX,
        colour,
        "label",
    );
}

/// The width [px] of a key entry.
fn entry_width(e: &Entry) -> Result<f64, PlotError> {
    Ok(SAMPLE_PX + SAMPLE_GAP + line_box(&e.text, LABEL_PX)?.0)
}

/// The key entries laid out in rows from `left` to `right` [px]: the top left corner of each
/// entry (relative to the key's top) and the number of rows.
pub(super) fn key_layout(
    entries: &[Entry],
    left: f64,
    right: f64,
) -> Result<(Vec<(f64, f64)>, usize), PlotError> {
    let mut at = Vec::with_capacity(entries.len());
    let (mut x, mut row) = (left, 0usize);
    for e in entries {
        let w = entry_width(e)?;
        if x > left && x + w > right {
            row += 1;
            x = left;
        }
        at.push((x, row as f64 * KEY_ROW_PX));
        x += w + ENTRY_GAP;
    }
    Ok((at, if entries.is_empty() { 0 } else { row + 1 }))
}

/// Writes the key row with its top at `top` [px].
pub(super) fn write_key(out: &mut String, entries: &[Entry], at: &[(f64, f64)], top: f64) {
    for (e, &(x, y)) in entries.iter().zip(at) {
        let (_, text_h) = line_box(&e.text, LABEL_PX).unwrap_or((0.0, LABEL_PX));
        let y = top + y + 0.5 * (KEY_ROW_PX - text_h);
        let mid = y + 0.5 * text_h;
        write_sample(out, &e.sample, (x, mid));
        write_text(
            out,
            (x + SAMPLE_PX + SAMPLE_GAP, y),
            &e.text,
            LABEL_PX,
            "#000000",
            "key-text",
        );
    }
}

/// Writes a key sample starting at `(x, mid)` [px], `mid` its vertical centre.
pub(super) fn write_sample(out: &mut String, sample: &Sample, (x, mid): (f64, f64)) {
    match sample {
        Sample::Line(s) => {
            let s = Stroke {
                class: "key",
                width: s.width.min(4.0),
                ..s.clone()
            };
            super::stroke::polyline(out, &[(x + 2.0, mid), (x + SAMPLE_PX - 2.0, mid)], &s);
        }
        Sample::Fill(colour, opacity) => {
            let r = [
                (x + 2.0, mid - 5.0),
                (x + SAMPLE_PX - 2.0, mid - 5.0),
                (x + SAMPLE_PX - 2.0, mid + 5.0),
                (x + 2.0, mid + 5.0),
            ];
            super::stroke::polygon(out, &r, colour, *opacity);
        }
        Sample::Marker(fill, stroke) => {
            super::stroke::circle(out, (x + 0.5 * SAMPLE_PX, mid), 3.5, fill, stroke, "key");
        }
    }
}
