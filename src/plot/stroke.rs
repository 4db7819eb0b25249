//! How lines, fills and markers are written into the SVG: one element per line of output, with
//! coordinates to a tenth of a pixel.

use std::fmt::Write;

use super::{LineStyle, PALETTE};

/// Stroke width of a series [px].
pub(super) const LINE_WIDTH: f64 = 2.0;
/// The red of limit lines and failing values.
pub(super) const LIMIT_RED: &str = "#960000";
/// The dark grey of event lines and dimension lines.
pub(super) const EVENT_GREY: &str = "#444444";

/// A palette colour as `#RRGGBB`.
pub(super) fn hex(index: usize) -> String {
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    format!("#{r:02X}{g:02X}{b:02X}")
}

/// How a line is stroked.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Stroke {
    pub colour: String,
    pub width: f64,
    pub opacity: f64,
    pub dash: Option<&'static str>,
    /// The element's class: `series`, `faint`, `limit`, `event`, `dim` or `key`.
    pub class: &'static str,
}

/// Dash patterns [px] given to solid series that coincide with an earlier one, by how many
/// coinciding series lie under them.
const COINCIDENT_DASHES: [&str; 3] = ["7 4", "2 3", "10 3 2 3"];

impl Stroke {
    /// The stroke of a series of `style` in palette colour `colour`; `level` > 0 for a solid
    /// series drawn over that many coinciding ones.
    pub fn series(style: LineStyle, colour: usize, level: usize) -> Stroke {
        let base = Stroke {
            colour: hex(colour),
            width: LINE_WIDTH,
            opacity: 1.0,
            dash: None,
            class: "series",
        };
        match style {
            LineStyle::Solid if level > 0 => Stroke {
                dash: Some(COINCIDENT_DASHES[(level - 1).min(COINCIDENT_DASHES.len() - 1)]),
                ..base
            },
            LineStyle::Solid => base,
            LineStyle::Dashed => Stroke {
                dash: Some("7 4"),
                ..base
            },
            LineStyle::Dotted => Stroke {
                width: 1.5,
                dash: Some("2 3"),
                ..base
            },
            LineStyle::Faint => Stroke {
                width: 4.0,
                opacity: 0.3,
                class: "faint",
                ..base
            },
        }
    }

    /// A requirement or run limit line.
    pub fn limit() -> Stroke {
        Stroke {
            colour: LIMIT_RED.into(),
            width: 1.0,
            opacity: 1.0,
            dash: Some("5 4"),
            class: "limit",
        }
    }

    /// An event line (a failure, a counter action).
    pub fn event() -> Stroke {
        Stroke {
            colour: EVENT_GREY.into(),
            width: 1.2,
            opacity: 1.0,
            dash: Some("2 3"),
            class: "event",
        }
    }

    /// A dimension line.
    pub fn dimension() -> Stroke {
        Stroke {
            colour: EVENT_GREY.into(),
            width: 1.0,
            opacity: 1.0,
            dash: None,
            class: "dim",
        }
    }

    /// Half the width of the ink, with a pixel of clearance [px].
    pub fn halo(&self) -> f64 {
        0.5 * self.width + 1.0
    }
}

/// Writes a polyline through `points` [px] (at least two).
pub(super) fn polyline(out: &mut String, points: &[(f64, f64)], s: &Stroke) {
    let _ = write!(
        out,
        "<polyline fill=\"none\" opacity=\"{}\" stroke=\"{}\" stroke-width=\"{}\"",
        s.opacity, s.colour, s.width
    );
    if let Some(d) = s.dash {
        let _ = write!(out, " stroke-dasharray=\"{d}\"");
    }
    let _ = write!(out, " class=\"{}\" points=\"", s.class);
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let _ = write!(out, "{:.1},{:.1}", p.0, p.1);
    }
    out.push_str("\"/>\n");
}

/// Writes a filled polygon [px].
pub(super) fn polygon(out: &mut String, points: &[(f64, f64)], fill: &str, opacity: f64) {
    let _ = write!(
        out,
        "<polygon fill=\"{fill}\" fill-opacity=\"{opacity}\" stroke=\"none\" class=\"area\" points=\""
    );
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let _ = write!(out, "{:.1},{:.1}", p.0, p.1);
    }
    out.push_str("\"/>\n");
}

/// Writes a circle marker of radius `r` at `c` [px].
pub(super) fn circle(
    out: &mut String,
    c: (f64, f64),
    r: f64,
    fill: &str,
    stroke: &str,
    class: &str,
) {
    let _ = writeln!(
        out,
        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{r}\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"1.2\" class=\"{class}\"/>",
        c.0, c.1
    );
}

/// Writes a box behind text (or a legend), lightly opaque so that a grid line does not cross
/// the letters.
pub(super) fn backdrop(out: &mut String, r: super::ink::Rect, opacity: f64, border: bool) {
    let _ = write!(
        out,
        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#FFFFFF\" opacity=\"{opacity}\"",
        r.x, r.y, r.w, r.h
    );
    if border {
        out.push_str(" stroke=\"#A0A0A0\"");
    }
    out.push_str(" class=\"backdrop\"/>\n");
}
