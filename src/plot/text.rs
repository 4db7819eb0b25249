//! Text measured with the embedded font, and written into the SVG.

use std::fmt::Write;
use std::sync::OnceLock;

use plotters::prelude::IntoFont;
use plotters::style::FontStyle;

use super::PlotError;
use crate::output::xml;

/// Family name in the SVG and in plotters' font table: the viewer uses DejaVu Sans where it has
/// it and its sans-serif otherwise; layout is measured with the embedded DejaVu Sans.
pub(super) const FONT: &str = "DejaVu Sans, sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// DejaVu Sans ascent and descent as fractions of the font size: a browser's box of a text
/// line (getBBox) reaches this far above and below the baseline.
const ASCENT: f64 = 0.93;
const DESCENT: f64 = 0.24;

/// Registers the embedded font once; later calls return the first outcome.
pub(super) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Pixel size of `text` at `px`, as the embedded font lays it out.
pub(super) fn text_size(text: &str, px: f64) -> Result<(i32, i32), PlotError> {
    let (w, h) = (FONT, px)
        .into_font()
        .box_size(text)
        .map_err(|e| PlotError::Drawing(e.to_string()))?;
    Ok((w as i32, h as i32))
}

/// The box [px] a line of `text` at `px` takes in a browser: its advance width and the font's
/// ascent plus descent. The font table scales a font so that ascent plus descent (not the em)
/// spans the size asked for, so the width is measured at the size whose em is `px`, with a
/// pixel to spare for rounding.
pub(super) fn line_box(text: &str, px: f64) -> Result<(f64, f64), PlotError> {
    let em = (ASCENT + DESCENT) * px;
    Ok((f64::from(text_size(text, em)?.0) + 1.0, em))
}

/// Writes a `<text>` element whose line box has its top left corner at `(x, y)` [px].
pub(super) fn write_text(
    out: &mut String,
    (x, y): (f64, f64),
    text: &str,
    px: f64,
    fill: &str,
    class: &str,
) {
    let _ = writeln!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" font-family=\"{FONT}\" font-size=\"{px}\" fill=\"{fill}\" class=\"{class}\">{}</text>",
        x,
        y + ASCENT * px,
        xml::text(text)
    );
}

/// Writes a `<text>` centred on `x` whose line box has its top at `y` [px].
pub(super) fn write_centred(out: &mut String, (x, y): (f64, f64), text: &str, px: f64) {
    let _ = writeln!(
        out,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-family=\"{FONT}\" font-size=\"{px}\" fill=\"#000000\" class=\"title\">{}</text>",
        x,
        y + ASCENT * px,
        xml::text(text)
    );
}
