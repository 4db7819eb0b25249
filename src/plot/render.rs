//! [`LineChart`] to SVG: plotters draws the frame, grid, ticks and axis labels; the curves,
//! lines, labels and key are written here in fractional pixels, after a layout that keeps every
//! text off the drawn lines.

use std::fmt::Display;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{
    DESC_PX, Layout, MARGIN, N_TICKS, TICK_PX, bounded, extent, fixed, layout, padded,
};
use super::clip::clipped_runs;
use super::coincide;
use super::ink::{Ink, Rect};
use super::labels::{
    Anchor, Entry, KEY_ROW_PX, LABEL_PX, Label, Placer, Sample, candidates, key_layout, label_box,
    write_key, write_label, write_sample,
};
use super::stroke::{self, EVENT_GREY, LIMIT_RED, Stroke, hex};
use super::text::{FONT, ensure_font, line_box, write_centred};
use super::{LegendPosition, LimitKind, LimitLine, LineChart, LineStyle, PlotError};

const MIN_SIZE: u32 = 160;
const TITLE_PX: f64 = 20.0;
/// Opacity of a filled [`super::Area`].
const AREA_OPACITY: f64 = 0.22;
/// Opacity of a [`super::Band`]'s fill.
const BAND_OPACITY: f64 = 0.10;
/// Radius of an annotation marker [px].
const MARKER_R: f64 = 3.5;
/// Length of the end ticks of a dimension line [px].
const DIM_TICK: f64 = 5.0;

/// The finite vertices of the chart's areas.
fn area_points(chart: &LineChart) -> impl Iterator<Item = (f64, f64)> + '_ {
    chart
        .areas
        .iter()
        .flat_map(|a| a.points.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
}

fn drawing<E: Display>(e: E) -> PlotError {
    PlotError::Drawing(e.to_string())
}

impl LineChart {
    /// Renders the chart as a standalone SVG document `width` pixels wide and `height` pixels
    /// high plus the height of its key row (the legend and the labels that found no free spot
    /// inside the plot), so that the plot keeps its size (defined here, beside the drawing, so
    /// that the chart types of `plot` do not import the renderer). [`svg_height`] reads the
    /// height back.
    pub fn to_svg(&self, width: u32, height: u32) -> Result<String, PlotError> {
        to_svg(self, width, height)
    }
}

/// The height [px] of an SVG document written by [`LineChart::to_svg`].
pub fn svg_height(svg: &str) -> Option<u32> {
    let tag = &svg[..svg.find('>')?];
    let at = tag.find(" height=\"")? + 9;
    tag[at..].split('"').next()?.parse().ok()
}

/// The plotting frame: its data ranges and where it lies in the figure [px].
#[derive(Debug, Clone, Copy)]
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    px: Rect,
    invert_y: bool,
}

impl Frame {
    /// Data to figure pixels, unrounded.
    fn pixel(&self, p: (f64, f64)) -> (f64, f64) {
        let fx = (p.0 - self.x.0) / (self.x.1 - self.x.0);
        let fy = (p.1 - self.y.0) / (self.y.1 - self.y.0);
        let fy = if self.invert_y { fy } else { 1.0 - fy };
        (self.px.x + fx * self.px.w, self.px.y + fy * self.px.h)
    }

    fn contains_y(&self, v: f64) -> bool {
        v.is_finite() && v >= self.y.0.min(self.y.1) && v <= self.y.0.max(self.y.1)
    }

    fn contains_x(&self, v: f64) -> bool {
        v.is_finite() && v >= self.x.0.min(self.x.1) && v <= self.x.0.max(self.x.1)
    }
}

/// One laid-out chart: the frame, the pixel runs of the series, the labels' boxes (`None`: in
/// the key row), the key entries and where the legend goes.
struct Placed {
    lay: Layout,
    top: f64,
    /// Height of the figure [px]: the height asked for and the key row's.
    height: u32,
    frame: Frame,
    runs: Vec<Vec<Vec<(f64, f64)>>>,
    boxes: Vec<Option<Rect>>,
    key: Vec<Entry>,
    key_at: Vec<(f64, f64)>,
    /// The legend box inside the frame, when it went into a corner.
    corner: Option<Rect>,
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

    let band_ys = chart.y_bands.iter().flat_map(|b| [b.from, b.to]);
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter(|p| p.1.is_finite()).map(|p| p.0))
        .chain(chart.x_limits.iter().map(|l| l.value))
        .chain(area_points(chart).map(|p| p.0))
        .chain(chart.dimensions.iter().flat_map(|d| [d.from.0, d.to.0]))
        .chain(chart.annotations.iter().map(|a| a.at.0));
    let ys = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter(|p| p.0.is_finite()).map(|p| p.1))
        .chain(chart.y_limits.iter().map(|l| l.value))
        .chain(area_points(chart).map(|p| p.1))
        .chain(band_ys)
        .chain(chart.dimensions.iter().flat_map(|d| [d.from.1, d.to.1]))
        .chain(chart.annotations.iter().map(|a| a.at.1));
    let x_range = bounded(fixed(chart.x_range).unwrap_or_else(|| padded(extent(xs))));
    let y_range = bounded(fixed(chart.y_range).unwrap_or_else(|| padded(extent(ys))));

    // Title: shrink until it fits the width.
    let mut title_px = TITLE_PX;
    while title_px > 10.0
        && line_box(&chart.title, title_px)?.0 > f64::from(width) - 2.0 * f64::from(MARGIN)
    {
        title_px -= 1.0;
    }
    let title_h = if chart.title.is_empty() {
        0.0
    } else {
        (line_box(&chart.title, title_px)?.1 + 10.0).ceil()
    };

    let placed = place(chart, (x_range, y_range), (width, height), title_h)?;
    let frame = placed.frame;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, placed.height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing)?;
        let area = root.margin(placed.top as i32, 0, 0, 0);
        let lay = &placed.lay;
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
            if !frame.contains_y(*y) {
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
        root.present().map_err(drawing)?;
    }
    let body = draw(chart, &placed)?;
    let mut head = svg.trim_end().trim_end_matches("</svg>").to_string();
    if !chart.title.is_empty() {
        write_centred(
            &mut head,
            (0.5 * f64::from(width), 5.0),
            &chart.title,
            title_px,
        );
    }
    head.push_str(&body);
    head.push_str("</svg>\n");
    Ok(head)
}

/// The predicted plotting frame of a layout with the plot area's top at `top` [px]: as
/// plotters' chart builder splits the area (margins, then the label areas).
fn frame_of(chart: &LineChart, lay: &Layout, top: f64, (w, h): (u32, u32)) -> Frame {
    let x0 = f64::from(MARGIN + lay.y_area);
    let x1 = f64::from(w as i32 - lay.margin_right);
    let y0 = top + f64::from(MARGIN);
    let y1 = f64::from(h as i32 - MARGIN - lay.x_area);
    Frame {
        x: (lay.x.lo, lay.x.hi),
        y: (lay.y.lo, lay.y.hi),
        px: Rect::new(x0, y0, x1 - x0, y1 - y0),
        invert_y: chart.invert_y,
    }
}

/// The limit and event lines of `chart` inside the frame, horizontal ones (constant y) first,
/// each with `true` when horizontal.
fn visible_limits<'c>(
    chart: &'c LineChart,
    frame: &'c Frame,
) -> impl Iterator<Item = (bool, &'c LimitLine)> + 'c {
    let horizontal = chart.y_limits.iter().map(|l| (true, l));
    let vertical = chart.x_limits.iter().map(|l| (false, l));
    horizontal.chain(vertical).filter(|(h, l)| {
        if *h {
            frame.contains_y(l.value)
        } else {
            frame.contains_x(l.value)
        }
    })
}

/// The labels of the chart, in drawing order: limit lines, bands, dimensions, annotations.
fn labels(chart: &LineChart, frame: &Frame) -> Vec<Label> {
    let mut out = Vec::new();
    let labelled = visible_limits(chart, frame).filter(|(_, l)| !l.label.is_empty());
    for (horizontal, l) in labelled {
        let p = frame.pixel((l.value, l.value));
        let (colour, stroke) = match l.kind {
            LimitKind::Limit => (LIMIT_RED, Stroke::limit()),
            LimitKind::Event => (EVENT_GREY, Stroke::event()),
        };
        out.push(Label {
            text: l.label.clone(),
            colour: colour.into(),
            anchor: if horizontal {
                Anchor::Horizontal(p.1)
            } else {
                Anchor::Vertical(p.0)
            },
            sample: Sample::Line(stroke),
        });
    }
    for b in chart.y_bands.iter().filter(|b| !b.label.is_empty()) {
        let (a, c) = (frame.pixel((0.0, b.from)).1, frame.pixel((0.0, b.to)).1);
        let colour = b.colour.map_or(LIMIT_RED.to_string(), hex);
        out.push(Label {
            text: b.label.clone(),
            colour: if b.colour.is_some() {
                "#000000".into()
            } else {
                LIMIT_RED.into()
            },
            anchor: Anchor::Band(a, c),
            sample: Sample::Fill(colour, 2.0 * BAND_OPACITY),
        });
    }
    for d in chart.dimensions.iter().filter(|d| !d.label.is_empty()) {
        out.push(Label {
            text: d.label.clone(),
            colour: EVENT_GREY.into(),
            anchor: Anchor::Segment(frame.pixel(d.from), frame.pixel(d.to)),
            sample: Sample::Line(Stroke::dimension()),
        });
    }
    for a in chart.annotations.iter().filter(|a| !a.text.is_empty()) {
        let (fill, colour) = marker_colours(a.failing);
        out.push(Label {
            text: a.text.clone(),
            colour: colour.into(),
            anchor: Anchor::Point(frame.pixel(a.at)),
            sample: Sample::Marker(fill.into(), colour.into()),
        });
    }
    out
}

/// Fill and stroke of an annotation marker.
fn marker_colours(failing: bool) -> (&'static str, &'static str) {
    if failing {
        (LIMIT_RED, LIMIT_RED)
    } else {
        ("#FFFFFF", "#000000")
    }
}

/// The legend entries: one per named series, the first of equal name and stroke.
fn legend_entries(chart: &LineChart, levels: &[usize]) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    for (s, level) in chart.series.iter().zip(levels) {
        if s.name.is_empty() {
            continue;
        }
        let e = Entry {
            text: s.name.clone(),
            sample: Sample::Line(Stroke::series(s.style, s.colour, *level)),
        };
        let same_faint = |o: &Entry| {
            o.text == e.text
                && matches!((&o.sample, &e.sample), (Sample::Line(a), Sample::Line(b)) if a.class == "faint" && b.class == "faint")
        };
        if !out.iter().any(|o| *o == e || same_faint(o)) {
            out.push(e);
        }
    }
    out
}

/// The pixel runs of every series inside the frame.
fn series_runs(chart: &LineChart, frame: &Frame) -> Vec<Vec<Vec<(f64, f64)>>> {
    chart
        .series
        .iter()
        .map(|s| {
            clipped_runs(&s.points, frame.x, frame.y)
                .into_iter()
                .map(|run| {
                    // Clipping is exact in chart units, but a segment between values near the
                    // largest float overflows on the way: keep the frame's pixels.
                    let r = frame.px;
                    let (x0, x1) = (r.x.min(r.x + r.w), r.x.max(r.x + r.w));
                    let (y0, y1) = (r.y.min(r.y + r.h), r.y.max(r.y + r.h));
                    run.into_iter()
                        .map(|p| frame.pixel(p))
                        .filter(|p| !(p.0.is_nan() || p.1.is_nan()))
                        .map(|p| (p.0.clamp(x0, x1), p.1.clamp(y0, y1)))
                        .collect::<Vec<_>>()
                })
                .filter(|run: &Vec<(f64, f64)>| !run.is_empty())
                .collect()
        })
        .collect()
}

/// The ink of everything drawn inside the frame: series, limit and event lines, band edges,
/// dimension lines and markers.
fn ink_of(chart: &LineChart, frame: &Frame, runs: &[Vec<Vec<(f64, f64)>>]) -> Ink {
    let mut ink = Ink::new(frame.px);
    for (s, runs) in chart.series.iter().zip(runs) {
        let halo = Stroke::series(s.style, s.colour, 0).halo();
        for run in runs {
            ink.polyline(run, halo.max(3.0));
        }
    }
    for (a, b) in limit_segments(chart, frame) {
        ink.segment(a, b, Stroke::limit().halo());
    }
    for d in &chart.dimensions {
        for seg in dimension_segments(frame, d) {
            ink.polyline(&seg, Stroke::dimension().halo());
        }
    }
    for a in &chart.annotations {
        let p = frame.pixel(a.at);
        ink.segment(p, p, MARKER_R + 1.5);
    }
    ink.finish();
    ink
}

/// The pixel segments of the visible limit and event lines and band edges.
fn limit_segments(chart: &LineChart, frame: &Frame) -> Vec<((f64, f64), (f64, f64))> {
    let r = frame.px;
    let mut out = Vec::new();
    let hline = |y: f64| ((r.x, y), (r.x + r.w, y));
    for l in chart.y_limits.iter().filter(|l| frame.contains_y(l.value)) {
        out.push(hline(frame.pixel((0.0, l.value)).1));
    }
    for l in chart.x_limits.iter().filter(|l| frame.contains_x(l.value)) {
        let x = frame.pixel((l.value, 0.0)).0;
        out.push(((x, r.y), (x, r.y + r.h)));
    }
    for b in &chart.y_bands {
        for v in [b.from, b.to].into_iter().filter(|v| frame.contains_y(*v)) {
            out.push(hline(frame.pixel((0.0, v)).1));
        }
    }
    out
}

/// The pixel polylines of a dimension line: the line and its two end ticks.
fn dimension_segments(frame: &Frame, d: &super::Dimension) -> Vec<Vec<(f64, f64)>> {
    let (a, b) = (frame.pixel(d.from), frame.pixel(d.to));
    if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
        return Vec::new();
    }
    let len = (b.0 - a.0).hypot(b.1 - a.1).max(1e-9);
    let n = (-(b.1 - a.1) / len * DIM_TICK, (b.0 - a.0) / len * DIM_TICK);
    let tick = |p: (f64, f64)| vec![(p.0 - n.0, p.1 - n.1), (p.0 + n.0, p.1 + n.1)];
    vec![vec![a, b], tick(a), tick(b)]
}

/// The legend box [px] in `corner` of the frame, for `entries`.
fn corner_box(corner: LegendPosition, entries: &[Entry], frame: &Rect) -> Result<Rect, PlotError> {
    let mut w: f64 = 0.0;
    for e in entries {
        w = w.max(line_box(&e.text, LABEL_PX)?.0);
    }
    let (w, h) = (
        w + super::labels::SAMPLE_PX + 5.0 + 12.0,
        entries.len() as f64 * KEY_ROW_PX + 6.0,
    );
    let inner = frame.grown(-5.0);
    let (left, right) = (inner.x, inner.x + inner.w - w);
    let (top, bottom) = (inner.y, inner.y + inner.h - h);
    Ok(match corner {
        LegendPosition::UpperLeft => Rect::new(left, top, w, h),
        LegendPosition::LowerLeft => Rect::new(left, bottom, w, h),
        LegendPosition::LowerRight => Rect::new(right, bottom, w, h),
        _ => Rect::new(right, top, w, h),
    })
}

/// Lays the chart out: labels where no line passes, the rest into the key row; the key row
/// pushes the plot down (the figure grows by its height), so this repeats until no further
/// label has to move to the key row (each round moves at least one, so it ends).
fn place(
    chart: &LineChart,
    ranges: ((f64, f64), (f64, f64)),
    size: (u32, u32),
    title_h: f64,
) -> Result<Placed, PlotError> {
    let legend = legend_entries(chart, &vec![0; chart.series.len()]);
    let corner_wanted = matches!(
        chart.legend,
        LegendPosition::UpperLeft
            | LegendPosition::UpperRight
            | LegendPosition::LowerLeft
            | LegendPosition::LowerRight
    );
    let mut legend_in_key = !legend.is_empty() && chart.legend == LegendPosition::Auto;
    let mut in_key: Vec<bool> = Vec::new();
    let key_right = f64::from(size.0) - f64::from(MARGIN);
    loop {
        // Frame and labels of this round.
        let mut key: Vec<Entry> = Vec::new();
        let pre_lay = layout(
            chart,
            ranges.0,
            ranges.1,
            (size.0 as i32, size.1 as i32 - title_h as i32),
        )?;
        let pre_frame = frame_of(chart, &pre_lay, title_h, size);
        let labels0 = labels(chart, &pre_frame);
        in_key.resize(labels0.len(), false);
        if legend_in_key {
            key.extend(legend.iter().cloned());
        }
        key.extend(
            labels0
                .iter()
                .zip(&in_key)
                .filter(|(_, k)| **k)
                .map(|(l, _)| Entry {
                    text: l.text.clone(),
                    sample: l.sample.clone(),
                }),
        );
        let (key_at, rows) = key_layout(&key, f64::from(MARGIN), key_right)?;
        let key_h = if rows == 0 {
            0.0
        } else {
            rows as f64 * KEY_ROW_PX + 4.0
        };
        // The key row adds to the figure's height: the plot keeps its size, so the labels
        // that fitted keep fitting.
        let top = title_h + key_h;
        let total = (size.0, size.1 + key_h as u32);
        let avail = (size.0 as i32, size.1 as i32 - title_h as i32);
        let lay = layout(chart, ranges.0, ranges.1, avail)?;
        let frame = frame_of(chart, &lay, top, total);
        let labels = labels(chart, &frame);
        let runs = series_runs(chart, &frame);
        let ink = ink_of(chart, &frame, &runs);
        let mut placer = Placer {
            ink: &ink,
            taken: Vec::new(),
        };
        let mut corner = None;
        let mut moved = false;
        if corner_wanted && !legend.is_empty() && !legend_in_key {
            let r = corner_box(chart.legend, &legend, &frame.px)?;
            match placer.place(&[r]) {
                Some(r) => corner = Some(r),
                None => {
                    legend_in_key = true;
                    moved = true;
                }
            }
        }
        let mut boxes = Vec::with_capacity(labels.len());
        for (i, l) in labels.iter().enumerate() {
            if in_key[i] {
                boxes.push(None);
                continue;
            }
            let size = label_box(&l.text)?;
            let b = placer.place(&candidates(l.anchor, size, &frame.px));
            if b.is_none() {
                in_key[i] = true;
                moved = true;
            }
            boxes.push(b);
        }
        if !moved {
            return Ok(Placed {
                lay,
                top,
                height: total.1,
                frame,
                runs,
                boxes,
                key,
                key_at,
                corner,
            });
        }
    }
}

/// The SVG elements drawn over plotters' frame: areas, bands, faint series, limit lines,
/// dimensions, series, markers, labels and the key.
fn draw(chart: &LineChart, p: &Placed) -> Result<String, PlotError> {
    let frame = &p.frame;
    let mut out = String::new();
    // Areas under everything, clamped to the frame.
    for a in &chart.areas {
        let clamp = |v: f64, (lo, hi): (f64, f64)| v.clamp(lo.min(hi), lo.max(hi));
        let points: Vec<(f64, f64)> = a
            .points
            .iter()
            .filter(|q| q.0.is_finite() && q.1.is_finite())
            .map(|q| frame.pixel((clamp(q.0, frame.x), clamp(q.1, frame.y))))
            .collect();
        if points.len() >= 3 {
            stroke::polygon(&mut out, &points, &hex(a.colour), AREA_OPACITY);
        }
    }
    let r = frame.px;
    for b in &chart.y_bands {
        let clamp = |v: f64| v.clamp(frame.y.0.min(frame.y.1), frame.y.0.max(frame.y.1));
        let (ya, yb) = (
            frame.pixel((0.0, clamp(b.from))).1,
            frame.pixel((0.0, clamp(b.to))).1,
        );
        let colour = b.colour.map_or(LIMIT_RED.to_string(), hex);
        stroke::polygon(
            &mut out,
            &[(r.x, ya), (r.x + r.w, ya), (r.x + r.w, yb), (r.x, yb)],
            &colour,
            BAND_OPACITY,
        );
        for v in [b.from, b.to].into_iter().filter(|v| frame.contains_y(*v)) {
            let y = frame.pixel((0.0, v)).1;
            let edge = Stroke {
                colour: colour.clone(),
                width: 0.8,
                opacity: 0.7,
                dash: None,
                class: "band",
            };
            stroke::polyline(&mut out, &[(r.x, y), (r.x + r.w, y)], &edge);
        }
    }
    // Coinciding solid series get dash patterns.
    let curves: Vec<Option<coincide::Runs>> = chart
        .series
        .iter()
        .zip(&p.runs)
        .map(|(s, runs)| {
            (s.style == LineStyle::Solid && !s.name.is_empty() && !runs.is_empty())
                .then(|| runs.clone())
        })
        .collect();
    let levels = coincide::levels(&curves);
    // Faint series first, behind the limit lines and every other series.
    let order = chart
        .series
        .iter()
        .enumerate()
        .filter(|(_, s)| s.style == LineStyle::Faint)
        .chain(
            chart
                .series
                .iter()
                .enumerate()
                .filter(|(_, s)| s.style != LineStyle::Faint),
        );
    let mut limits_drawn = false;
    for (i, s) in order {
        if s.style != LineStyle::Faint && !limits_drawn {
            draw_limits(&mut out, chart, frame);
            limits_drawn = true;
        }
        let st = Stroke::series(s.style, s.colour, levels[i]);
        for run in &p.runs[i] {
            if run.len() == 1 {
                stroke::circle(&mut out, run[0], 2.0, &st.colour, &st.colour, "series");
            } else {
                stroke::polyline(&mut out, run, &st);
            }
        }
    }
    if !limits_drawn {
        draw_limits(&mut out, chart, frame);
    }
    for a in &chart.annotations {
        let (fill, colour) = marker_colours(a.failing);
        let c = frame.pixel(a.at);
        // A point outside the frame gets no marker.
        if Rect::new(c.0, c.1, 0.0, 0.0).within(&r.grown(1.0)) {
            stroke::circle(&mut out, c, MARKER_R, fill, colour, "marker");
        }
    }
    let labels = labels(chart, frame);
    for (l, b) in labels.iter().zip(&p.boxes) {
        if let Some(b) = b {
            write_label(&mut out, *b, &l.text, &l.colour);
        }
    }
    // The key, with the strokes the series were drawn with.
    let legend = legend_entries(chart, &levels);
    let key: Vec<Entry> = p
        .key
        .iter()
        .map(|e| {
            legend
                .iter()
                .find(|l| l.text == e.text && matches!(e.sample, Sample::Line(_)))
                .cloned()
                .unwrap_or_else(|| e.clone())
        })
        .collect();
    let rows_h = if key.is_empty() {
        0.0
    } else {
        p.key_at.iter().map(|a| a.1).fold(0.0, f64::max) + KEY_ROW_PX + 4.0
    };
    write_key(&mut out, &key, &p.key_at, p.top - rows_h + 2.0);
    if let Some(b) = p.corner {
        stroke::backdrop(&mut out, b, 0.85, true);
        for (k, e) in legend.iter().enumerate() {
            let y = b.y + 3.0 + k as f64 * KEY_ROW_PX;
            let (_, th) = line_box(&e.text, LABEL_PX)?;
            let mid = y + 0.5 * KEY_ROW_PX;
            write_sample(&mut out, &e.sample, (b.x + 6.0, mid));
            super::text::write_text(
                &mut out,
                (b.x + 6.0 + super::labels::SAMPLE_PX + 5.0, mid - 0.5 * th),
                &e.text,
                LABEL_PX,
                "#000000",
                "key-text",
            );
        }
    }
    Ok(out)
}

/// The limit and event lines that fall inside the frame.
fn draw_limits(out: &mut String, chart: &LineChart, frame: &Frame) {
    let r = frame.px;
    for (horizontal, l) in visible_limits(chart, frame) {
        let p = frame.pixel((l.value, l.value));
        let line = if horizontal {
            [(r.x, p.1), (r.x + r.w, p.1)]
        } else {
            [(p.0, r.y), (p.0, r.y + r.h)]
        };
        let st = match l.kind {
            LimitKind::Limit => Stroke::limit(),
            LimitKind::Event => Stroke::event(),
        };
        stroke::polyline(out, &line, &st);
    }
    for d in &chart.dimensions {
        for seg in dimension_segments(frame, d) {
            stroke::polyline(out, &seg, &Stroke::dimension());
        }
    }
}
