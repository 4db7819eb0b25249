//! [`LineChart`] to SVG with plotters.

use std::fmt::Display;
use std::sync::OnceLock;

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{LegendPosition, LimitLine, LineChart, LineStyle, PALETTE, PlotError};

/// Family name in the SVG and in plotters' font table: the viewer uses DejaVu Sans where it has
/// it and its sans-serif otherwise; layout is measured with the embedded DejaVu Sans.
const FONT: &str = "DejaVu Sans, sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

const MIN_SIZE: u32 = 160;
const TITLE_PX: f64 = 20.0;
const TICK_PX: f64 = 14.0;
const DESC_PX: f64 = 15.0;
const LEGEND_PX: f64 = 14.0;
const N_TICKS: usize = 8;
const MARGIN: i32 = 12;
const LEGEND_MARGIN: i32 = 8;
const LEGEND_SAMPLE: i32 = 30;
const LINE_WIDTH: u32 = 2;
const LIMIT_RGB: RGBColor = RGBColor(150, 0, 0);

/// Dashed lines are drawn as plain polylines whose opacity is one of these marks, and the marks
/// are then replaced by a `stroke-dasharray` (plotters' own dashed series writes one element per
/// dash: three to four times the file size, and dashes snapped to whole pixels). No other
/// element of a chart has these opacities; a test checks that none is left.
const DASH_MARKS: [(f64, &str, &str); 2] = [
    (
        0.996_1,
        "opacity=\"0.9961\"",
        "opacity=\"1\" stroke-dasharray=\"7 4\"",
    ),
    (
        0.996_2,
        "opacity=\"0.9962\"",
        "opacity=\"1\" stroke-dasharray=\"5 4\"",
    ),
];
const SERIES_DASH: usize = 0;
const LIMIT_DASH: usize = 1;

/// Opacity of a filled [`super::Area`].
const AREA_OPACITY: f64 = 0.22;

/// The finite vertices of the chart's areas.
fn area_points(chart: &LineChart) -> impl Iterator<Item = (f64, f64)> + '_ {
    chart
        .areas
        .iter()
        .flat_map(|a| a.points.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
}

/// Registers the embedded font once; later calls return the first outcome.
fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

fn drawing<E: Display>(e: E) -> PlotError {
    PlotError::Drawing(e.to_string())
}

/// Pixel size of `text` at `px`.
fn text_size(text: &str, px: f64) -> Result<(i32, i32), PlotError> {
    let (w, h) = (FONT, px).into_font().box_size(text).map_err(drawing)?;
    Ok((w as i32, h as i32))
}

/// Widest category label [px].
fn category_width(categories: &[(f64, String)]) -> Result<i32, PlotError> {
    let mut w = 0;
    for (_, label) in categories {
        w = w.max(text_size(label, TICK_PX)?.0);
    }
    Ok(w)
}

/// An axis: its range (in drawing order), tick positions and tick-label decimals.
#[derive(Debug, Clone)]
struct Axis {
    lo: f64,
    hi: f64,
    decimals: usize,
    ticks: Vec<f64>,
}

impl Axis {
    fn new(lo: f64, hi: f64) -> Axis {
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

    fn label(&self, v: f64) -> String {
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
    fn label_extent(&self) -> Result<(i32, i32), PlotError> {
        let mut ext = (0, 0);
        for &t in &self.ticks {
            let (w, h) = text_size(&self.label(t), TICK_PX)?;
            ext = (ext.0.max(w), ext.1.max(h));
        }
        Ok(ext)
    }
}

/// Data extent of finite values, with a fallback.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A drawable range from a data extent: padded by 3 %, never empty or absurdly thin.
fn padded(ext: Option<(f64, f64)>) -> (f64, f64) {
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
const MAX_MAGNITUDE: f64 = 1e300;

/// `range` limited to +-[`MAX_MAGNITUDE`], so that its span is finite; values beyond are
/// clipped at the frame like any out-of-range point.
fn bounded(range: (f64, f64)) -> (f64, f64) {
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
fn fixed(range: Option<(f64, f64)>) -> Option<(f64, f64)> {
    let (a, b) = range?;
    (a.is_finite() && b.is_finite() && a != b).then(|| (a.min(b), a.max(b)))
}

/// Widens the shorter side so that a data unit has the same length in x and y.
fn equalise(x: (f64, f64), y: (f64, f64), plot_w: i32, plot_h: i32) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (f64::from(plot_w.max(1)), f64::from(plot_h.max(1)));
    let scale = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let widen = |r: (f64, f64), px: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - 0.5 * scale * px, c + 0.5 * scale * px)
    };
    (widen(x, pw), widen(y, ph))
}

/// The pieces of the finite, in-range parts of a polyline (Liang-Barsky clipping per segment).
fn clipped_runs(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let flush = |current: &mut Vec<(f64, f64)>, runs: &mut Vec<Vec<(f64, f64)>>| {
        if !current.is_empty() {
            runs.push(std::mem::take(current));
        }
    };
    for &p in points {
        if !(p.0.is_finite() && p.1.is_finite()) {
            flush(&mut current, &mut runs);
            prev = None;
            continue;
        }
        match prev {
            None => {
                if inside(p) {
                    current.push(p);
                }
            }
            Some(a) => match clip_segment(a, p, x, y) {
                None => flush(&mut current, &mut runs),
                Some((c0, c1)) => {
                    if current.last() != Some(&c0) {
                        flush(&mut current, &mut runs);
                        current.push(c0);
                    }
                    current.push(c1);
                    if c1 != p {
                        flush(&mut current, &mut runs);
                    }
                }
            },
        }
        prev = Some(p);
    }
    flush(&mut current, &mut runs);
    runs
}

type Pt = (f64, f64);

fn clip_segment(a: Pt, b: Pt, x: (f64, f64), y: (f64, f64)) -> Option<(Pt, Pt)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// The full layout of a chart: ranges and label-area sizes.
struct Layout {
    x: Axis,
    y: Axis,
    y_area: i32,
    x_area: i32,
    margin_right: i32,
}

fn layout(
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

fn colour(index: usize) -> RGBColor {
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Legend box size [px], as plotters lays it out.
fn legend_size(names: &[&str]) -> Result<(i32, i32), PlotError> {
    let (_, line_h) = text_size("Ag", LEGEND_PX)?;
    let mut w = 0;
    for n in names {
        w = w.max(text_size(n, LEGEND_PX)?.0);
    }
    let h = (f64::from(line_h) * 1.25 * names.len() as f64).ceil() as i32;
    Ok((w + LEGEND_SAMPLE + 2 * LEGEND_MARGIN, h + 2 * LEGEND_MARGIN))
}

/// Where the curves run, as points in plotting-area pixels (origin top left) about every 4 px
/// along each series, so that legend and labels can go where they hide the least.
struct Occupancy(Vec<(f64, f64)>);

impl Occupancy {
    fn new(chart: &LineChart, frame: &Frame) -> Occupancy {
        let mut pts = Vec::new();
        for s in &chart.series {
            for w in s.points.windows(2) {
                let (a, b) = (frame.to_px(w[0]), frame.to_px(w[1]));
                if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
                    continue;
                }
                let len = (b.0 - a.0).hypot(b.1 - a.1);
                let steps = ((len / 4.0).ceil() as usize).clamp(1, 200);
                pts.extend((0..steps).map(|k| {
                    let t = k as f64 / steps as f64;
                    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
                }));
            }
            if let Some(&last) = s.points.last() {
                pts.push(frame.to_px(last));
            }
        }
        Occupancy(pts)
    }

    /// Marks a pixel box as taken (a grid of samples dense enough to outweigh any curve).
    fn block(&mut self, at: (f64, f64), size: (f64, f64)) {
        let (nx, ny) = (
            (size.0 / 2.0).ceil() as usize,
            (size.1 / 2.0).ceil() as usize,
        );
        for i in 0..=nx {
            for j in 0..=ny {
                self.0.push((at.0 + 2.0 * i as f64, at.1 + 2.0 * j as f64));
            }
        }
    }

    /// Samples inside the pixel box with top-left corner `at` and size `size`.
    fn count(&self, at: (f64, f64), size: (f64, f64)) -> usize {
        self.0
            .iter()
            .filter(|p| p.0 >= at.0 && p.0 <= at.0 + size.0 && p.1 >= at.1 && p.1 <= at.1 + size.1)
            .count()
    }

    /// The candidate (top-left corners) covering the fewest samples; the first on ties.
    fn best(&self, candidates: &[(f64, f64)], size: (f64, f64)) -> usize {
        (0..candidates.len())
            .min_by_key(|&i| self.count(candidates[i], size))
            .unwrap_or(0)
    }
}

/// Top-left corner [px] of a legend box of `size` at `corner`, as plotters places it.
fn corner_at(corner: LegendPosition, plot: (f64, f64), size: (f64, f64)) -> (f64, f64) {
    let right = plot.0 - size.0 - 5.0;
    let bottom = plot.1 - size.1 - 5.0;
    match corner {
        LegendPosition::UpperLeft => (5.0, 5.0),
        LegendPosition::LowerLeft => (5.0, bottom),
        LegendPosition::LowerRight => (right, bottom),
        _ => (right, 5.0),
    }
}

/// The inside corner whose legend box covers the fewest samples of the curves.
fn auto_corner(occ: &Occupancy, plot: (f64, f64), size: (f64, f64)) -> LegendPosition {
    let corners = [
        LegendPosition::UpperRight,
        LegendPosition::UpperLeft,
        LegendPosition::LowerRight,
        LegendPosition::LowerLeft,
    ];
    let at = corners.map(|c| corner_at(c, plot, size));
    corners[occ.best(&at, size)]
}

impl LineChart {
    /// Renders the chart as a standalone SVG document of `width` x `height` pixels (defined
    /// here, beside the drawing, so that the chart types of `plot` do not import the renderer).
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, PlotError> {
        to_svg(self, width, height)
    }
}

fn to_svg(chart: &LineChart, width: u32, height: u32) -> Result<String, PlotError> {
    if width < MIN_SIZE || height < MIN_SIZE {
        return Err(PlotError::TooSmall {
            width,
            height,
            min: MIN_SIZE,
        });
    }
    ensure_font()?;

    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter(|p| p.1.is_finite()).map(|p| p.0))
        .chain(chart.x_limits.iter().map(|l| l.value))
        .chain(area_points(chart).map(|p| p.0));
    let ys = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter(|p| p.0.is_finite()).map(|p| p.1))
        .chain(chart.y_limits.iter().map(|l| l.value))
        .chain(area_points(chart).map(|p| p.1));
    let x_range = bounded(fixed(chart.x_range).unwrap_or_else(|| padded(extent(xs))));
    let y_range = bounded(fixed(chart.y_range).unwrap_or_else(|| padded(extent(ys))));

    // Title: shrink until it fits the width.
    let mut title_px = TITLE_PX;
    while title_px > 10.0 && text_size(&chart.title, title_px)?.0 > width as i32 - 2 * MARGIN {
        title_px -= 1.0;
    }

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let area = if chart.title.is_empty() {
            root.clone()
        } else {
            root.titled(&chart.title, (FONT, title_px))
                .map_err(drawing)?
        };
        let (aw, ah) = area.dim_in_pixel();
        let lay = layout(chart, x_range, y_range, (aw as i32, ah as i32))?;
        let (xr, yr) = (lay.x.lo..lay.x.hi, lay.y.lo..lay.y.hi);
        let yr = if chart.invert_y { yr.end..yr.start } else { yr };

        let mut ctx = ChartBuilder::on(&area)
            .margin_top(MARGIN)
            .margin_bottom(MARGIN)
            .margin_left(MARGIN)
            .margin_right(lay.margin_right)
            .x_label_area_size(lay.x_area)
            .y_label_area_size(lay.y_area)
            .build_cartesian_2d(xr, yr)
            .map_err(drawing)?;

        let x_fmt = |v: &f64| lay.x.label(*v);
        let y_fmt = |v: &f64| lay.y.label(*v);
        let categorical = !chart.y_categories.is_empty();
        ctx.configure_mesh()
            .x_desc(chart.x_label.as_str())
            .y_desc(chart.y_label.as_str())
            .x_labels(N_TICKS)
            .y_labels(if categorical { 0 } else { N_TICKS })
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, DESC_PX))
            .bold_line_style(RGBColor(205, 205, 205))
            .light_line_style(RGBColor(238, 238, 238))
            .max_light_lines(4)
            .draw()
            .map_err(drawing)?;

        // Category labels left of the plotting area, each centred on its own y.
        let tick_font = (FONT, TICK_PX).into_font().color(&BLACK);
        for (y, label) in &chart.y_categories {
            if !(y.is_finite() && *y >= lay.y.lo.min(lay.y.hi) && *y <= lay.y.lo.max(lay.y.hi)) {
                continue;
            }
            let (px, py) = ctx.backend_coord(&(lay.x.lo, *y));
            root.draw(&Text::new(
                label.as_str(),
                (px - 6, py),
                tick_font.clone().pos(Pos::new(HPos::Right, VPos::Center)),
            ))
            .map_err(drawing)?;
        }

        let plot = ctx.plotting_area().dim_in_pixel();
        let (plot_w, plot_h) = (plot.0 as i32, plot.1 as i32);

        let frame = Frame {
            x: (lay.x.lo, lay.x.hi),
            y: (lay.y.lo, lay.y.hi),
            size: (f64::from(plot_w), f64::from(plot_h)),
            invert_y: chart.invert_y,
        };
        // Areas under everything, clamped to the frame.
        for a in &chart.areas {
            let clamp = |v: f64, (lo, hi): (f64, f64)| v.clamp(lo.min(hi), lo.max(hi));
            let points: Vec<(f64, f64)> = a
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|p| (clamp(p.0, frame.x), clamp(p.1, frame.y)))
                .collect();
            if points.len() >= 3 {
                let fill = colour(a.colour).mix(AREA_OPACITY).filled();
                ctx.draw_series(std::iter::once(Polygon::new(points, fill)))
                    .map_err(drawing)?;
            }
        }
        // Lines under the curves, labels over them.
        frame.draw_limit_lines(&mut ctx, &chart.y_limits, true)?;
        frame.draw_limit_lines(&mut ctx, &chart.x_limits, false)?;
        let (xb, yb) = (frame.x, frame.y);

        for s in &chart.series {
            let solid = colour(s.colour).stroke_width(LINE_WIDTH);
            let style = match s.style {
                LineStyle::Solid => solid,
                LineStyle::Dashed => colour(s.colour)
                    .mix(DASH_MARKS[SERIES_DASH].0)
                    .stroke_width(LINE_WIDTH),
            };
            if !s.name.is_empty() {
                // The legend entry rides on an empty series, so that it exists once whatever
                // the number of pieces (none for a series without finite points).
                ctx.draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                    .map_err(drawing)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + LEGEND_SAMPLE - 8, y)], style)
                    });
            }
            for run in clipped_runs(&s.points, xb, yb) {
                if run.len() == 1 {
                    ctx.draw_series(std::iter::once(Circle::new(run[0], 2, solid.filled())))
                } else {
                    ctx.draw_series(LineSeries::new(run, style))
                }
                .map_err(drawing)?;
            }
        }

        let mut occ = Occupancy::new(chart, &frame);
        let names: Vec<&str> = chart
            .series
            .iter()
            .filter(|s| !s.name.is_empty())
            .map(|s| s.name.as_str())
            .collect();
        let legend = if names.is_empty() {
            None
        } else {
            let (w, h) = legend_size(&names)?;
            let size = (f64::from(w), f64::from(h));
            let corner = match chart.legend {
                LegendPosition::Hidden => None,
                LegendPosition::Auto => Some(auto_corner(&occ, frame.size, size)),
                fixed => Some(fixed),
            };
            corner.map(|c| {
                // Keep the limit labels off the legend.
                occ.block(corner_at(c, frame.size, size), size);
                match c {
                    LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
                    LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
                    LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
                    _ => SeriesLabelPosition::UpperRight,
                }
            })
        };

        let limit_font = (FONT, TICK_PX).into_font().color(&LIMIT_RGB);
        frame.draw_limit_labels(&mut ctx, &chart.y_limits, true, &occ, &limit_font)?;
        frame.draw_limit_labels(&mut ctx, &chart.x_limits, false, &occ, &limit_font)?;

        if let Some(pos) = legend {
            ctx.configure_series_labels()
                .position(pos)
                .margin(LEGEND_MARGIN)
                .legend_area_size(LEGEND_SAMPLE)
                .label_font((FONT, LEGEND_PX))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()
                .map_err(drawing)?;
        }
        root.present().map_err(drawing)?;
    }
    for (_, mark, dashed) in DASH_MARKS {
        svg = svg.replace(mark, dashed);
    }
    Ok(svg)
}

type Ctx<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The plotting frame: its data ranges and pixel size.
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    /// Plotting-area size [px].
    size: (f64, f64),
    invert_y: bool,
}

impl Frame {
    /// Data units per pixel on (x, y).
    fn per_px(&self) -> (f64, f64) {
        (
            (self.x.1 - self.x.0) / self.size.0.max(1.0),
            (self.y.1 - self.y.0) / self.size.1.max(1.0),
        )
    }

    /// Data to plotting-area pixels (origin top left).
    fn to_px(&self, p: (f64, f64)) -> (f64, f64) {
        let (ux, uy) = self.per_px();
        let py = if self.invert_y {
            (p.1 - self.y.0) / uy
        } else {
            (self.y.1 - p.1) / uy
        };
        ((p.0 - self.x.0) / ux, py)
    }

    /// Plotting-area pixels to data.
    fn to_data(&self, p: (f64, f64)) -> (f64, f64) {
        let (ux, uy) = self.per_px();
        let y = if self.invert_y {
            self.y.0 + p.1 * uy
        } else {
            self.y.1 - p.1 * uy
        };
        (self.x.0 + p.0 * ux, y)
    }

    /// Draws the limit lines that fall inside the frame: horizontal ones (constant y) or
    /// vertical ones (constant x).
    fn draw_limit_lines(
        &self,
        ctx: &mut Ctx<'_, '_>,
        limits: &[LimitLine],
        horizontal: bool,
    ) -> Result<(), PlotError> {
        let style = LIMIT_RGB.mix(DASH_MARKS[LIMIT_DASH].0).stroke_width(1);
        for l in self.visible(limits, horizontal) {
            let line = if horizontal {
                vec![(self.x.0, l.value), (self.x.1, l.value)]
            } else {
                vec![(l.value, self.y.0), (l.value, self.y.1)]
            };
            ctx.draw_series(LineSeries::new(line, style))
                .map_err(drawing)?;
        }
        Ok(())
    }

    fn visible<'l>(
        &self,
        limits: &'l [LimitLine],
        horizontal: bool,
    ) -> impl Iterator<Item = &'l LimitLine> {
        let (lo, hi) = if horizontal { self.y } else { self.x };
        limits
            .iter()
            .filter(move |l| l.value.is_finite() && l.value >= lo && l.value <= hi)
    }

    /// Draws the labels of the limit lines on a light box, beside their line where they hide
    /// the fewest curve samples: a horizontal line's label above or below it at the right or
    /// left end, a vertical line's label right or left of it at the top or bottom.
    fn draw_limit_labels(
        &self,
        ctx: &mut Ctx<'_, '_>,
        limits: &[LimitLine],
        horizontal: bool,
        occ: &Occupancy,
        font: &TextStyle<'_>,
    ) -> Result<(), PlotError> {
        let (pw, ph) = self.size;
        for l in self.visible(limits, horizontal) {
            if l.label.is_empty() {
                continue;
            }
            let (w, h) = text_size(&l.label, TICK_PX)?;
            let size = (f64::from(w + 4), f64::from(h + 2));
            let (lx, ly) = self.to_px((l.value, l.value));
            let candidates = if horizontal {
                let (above, below) = (ly - size.1 - 2.0, ly + 2.0);
                let (right, left) = (pw - size.0 - 4.0, 4.0);
                [(right, above), (left, above), (right, below), (left, below)]
            } else {
                let (right, left) = (lx + 2.0, lx - size.0 - 2.0);
                let (top, bottom) = (2.0, ph - size.1 - 2.0);
                [(right, top), (right, bottom), (left, top), (left, bottom)]
            };
            let at = candidates[occ.best(&candidates, size)];
            ctx.draw_series(std::iter::once(Rectangle::new(
                [
                    self.to_data(at),
                    self.to_data((at.0 + size.0, at.1 + size.1)),
                ],
                WHITE.mix(0.8).filled(),
            )))
            .map_err(drawing)?;
            ctx.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                self.to_data((at.0 + 2.0, at.1 + 1.0)),
                font.clone().pos(Pos::new(HPos::Left, VPos::Top)),
            )))
            .map_err(drawing)?;
        }
        Ok(())
    }
}
