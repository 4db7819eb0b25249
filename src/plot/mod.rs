//! Small SVG line charts: time series overlays, x-y tracks and error plots, for the verification
//! figures and the HTML report.
//!
//! A [`LineChart`] is plain data (title, axis labels with units, [`Series`], optional
//! [`LimitLine`]s, [`Band`]s, [`Annotation`]s at data points and [`Dimension`] lines, equal
//! axis scaling for tracks); [`LineChart::to_svg`] renders it into a `String`: plotters' SVG
//! backend draws the frame, grid, ticks and axis labels; the curves, lines and all text inside
//! the figure are written here with fractional pixel coordinates (plotters rounds to whole
//! pixels, which draws a slow signal as a staircase). Long series should go through
//! [`decimate`] first: a figure needs a few points per pixel column, not one per solver sample.
//!
//! Text never covers data: the legend is a key row between the title and the plot area (or a
//! corner box, when asked for and that corner is free of ink); line labels, annotations and
//! dimension values go where no drawn line passes, else into the key row. Two solid series
//! that coincide over most of their length (a port and a starboard run of the same depth) get
//! different dash patterns, so that both stay visible.
//!
//! Text layout (title fitting, tick-label widths, legend size) uses DejaVu Sans, embedded in the
//! library (`assets/DejaVuSans.ttf`), so nothing depends on fonts installed on the machine. The
//! SVG asks the viewer for `DejaVu Sans` and falls back to its `sans-serif`, which is no wider.

mod axis;
mod clip;
mod coincide;
mod decimate;
mod ink;
mod labels;
mod render;
mod stroke;
mod text;

pub use decimate::decimate;
pub use render::svg_height;

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Continuous line.
    #[default]
    Solid,
    /// Dashes (e.g. a reference drawn over a solid result).
    Dashed,
    /// Dots (reference lines such as a check angle, drawn under the curves that reach it).
    Dotted,
    /// A faint, wide, translucent stroke drawn behind every other series: the same quantity of
    /// the baseline design, for comparison (its legend entry is shown once per name).
    Faint,
}

/// One named curve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) in chart units. Non-finite points are skipped and break the line.
    pub points: Vec<(f64, f64)>,
    /// Stroke style.
    pub style: LineStyle,
    /// Index into [`PALETTE`] (taken modulo its length).
    pub colour: usize,
}

impl Series {
    /// A solid series in colour 0.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            style: LineStyle::Solid,
            colour: 0,
        }
    }

    /// The same series with another stroke style.
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// The same series with another palette colour.
    pub fn with_colour(mut self, colour: usize) -> Self {
        self.colour = colour;
        self
    }
}

/// What a [`LimitLine`] stands for, which decides its stroke.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitKind {
    /// A requirement or run limit: red, dashed.
    #[default]
    Limit,
    /// An event in time (a failure, a counter action): dark grey, dotted.
    Event,
}

/// A labelled horizontal (constant y) or vertical (constant x) line, e.g. a tolerance or a
/// command change. It is included in the axis range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LimitLine {
    /// Position on its axis, in chart units.
    pub value: f64,
    /// Text drawn beside the line.
    pub label: String,
    /// Limit or event.
    pub kind: LimitKind,
}

impl LimitLine {
    /// A limit line at `value`.
    pub fn new(value: f64, label: impl Into<String>) -> Self {
        LimitLine {
            value,
            label: label.into(),
            kind: LimitKind::Limit,
        }
    }

    /// An event marker at `value` (a time, on the x axis).
    pub fn event(value: f64, label: impl Into<String>) -> Self {
        LimitLine {
            value,
            label: label.into(),
            kind: LimitKind::Event,
        }
    }
}

/// A labelled horizontal band between two y values (an allowed range, e.g. a depth change
/// either way from one start depth): a light fill with thin edges, one label. Both
/// edges are included in the axis range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Band {
    /// Lower and upper y, in chart units (either order).
    pub from: f64,
    pub to: f64,
    /// Text drawn once, beside an edge.
    pub label: String,
    /// Index into [`PALETTE`] of the fill; `None`: the limit red.
    pub colour: Option<usize>,
}

/// A marked data point with a text placed near it where no line passes (a peak value, the
/// deepest point).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Annotation {
    /// (x, y) in chart units.
    pub at: (f64, f64),
    pub text: String,
    /// Drawn in the limit red with a filled marker (a value that fails its requirement).
    pub failing: bool,
}

/// A dimension line between two points with its value written beside it (advance, transfer,
/// tactical diameter on a track).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Dimension {
    /// Ends, in chart units.
    pub from: (f64, f64),
    pub to: (f64, f64),
    /// E.g. `advance 312 m`.
    pub label: String,
}

/// A filled polygon under the curves (e.g. a safe band), in chart units, drawn translucent in
/// a palette colour so that overlapping areas show through each other.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Area {
    /// Vertices in order; non-finite ones are skipped. It is included in the axis range.
    pub points: Vec<(f64, f64)>,
    /// Index into [`PALETTE`] (taken modulo its length).
    pub colour: usize,
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// A key row between the title and the plot area, outside the data.
    #[default]
    Auto,
    /// A box in that inside corner when no drawn line passes there, else the key row.
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    /// No legend.
    Hidden,
}

/// A line chart.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LineChart {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis label, with its unit, e.g. `"t [s]"`.
    pub x_label: String,
    /// Vertical axis label, with its unit, e.g. `"z0 [m]"`.
    pub y_label: String,
    /// Curves, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Filled areas, drawn under the limit lines and the curves.
    pub areas: Vec<Area>,
    /// Horizontal lines (constant y).
    pub y_limits: Vec<LimitLine>,
    /// Horizontal bands (constant y edges), drawn under the curves.
    pub y_bands: Vec<Band>,
    /// Marked points with their texts, over the curves.
    pub annotations: Vec<Annotation>,
    /// Dimension lines with their values.
    pub dimensions: Vec<Dimension>,
    /// Vertical lines (constant x).
    pub x_limits: Vec<LimitLine>,
    /// One unit is as long on both axes (x-y tracks).
    pub equal_axes: bool,
    /// y grows downwards (depth).
    pub invert_y: bool,
    /// Fixed x range instead of the data extent.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range instead of the data extent.
    pub y_range: Option<(f64, f64)>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Named positions on the y axis (a bar chart's categories): when given, they replace the
    /// numeric tick labels and the horizontal grid, each label written at its own y.
    pub y_categories: Vec<(f64, String)>,
}

impl LineChart {
    /// An empty chart with a title and axis labels (with units).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..LineChart::default()
        }
    }

    /// Adds a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
}

/// Series colours (Okabe-Ito, readable by most colour-blind viewers, without its yellow), as
/// RGB. The HTML report can use the same values for its own elements.
pub const PALETTE: [(u8, u8, u8); 7] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
];

/// Why a chart could not be rendered.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Too small to hold the axes and labels.
    #[error("chart size {width} x {height} px is too small (at least {min} x {min})")]
    TooSmall { width: u32, height: u32, min: u32 },
    /// The embedded font could not be registered (a build problem, not a data problem).
    #[error("the embedded font could not be loaded")]
    Font,
    /// plotters reported an error while drawing.
    #[error("drawing the chart: {0}")]
    Drawing(String),
}

#[cfg(test)]
mod tests;
