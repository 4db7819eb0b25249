use super::*;

fn sine(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.5;
            (t, (t * 0.05).sin() * 10.0)
        })
        .collect()
}

fn count(svg: &str, needle: &str) -> usize {
    svg.matches(needle).count()
}

/// Every opened element is closed, in order (the SVG backend writes no comments, CDATA or
/// processing instructions, so a tag scanner is enough).
fn assert_well_formed(svg: &str) {
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
    assert!(svg.trim_end().ends_with("</svg>"));
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("unterminated tag") + start;
        let tag = &rest[start + 1..end];
        assert!(!tag.contains('<'), "'<' inside a tag: {tag}");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "mismatched close"
            );
        } else if !tag.ends_with('/') {
            let name = tag.split_whitespace().next().unwrap_or("");
            stack.push(name.to_string());
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
}

fn chart() -> LineChart {
    let pts = sine(400);
    let shifted: Vec<_> = pts.iter().map(|&(t, y)| (t, y + 0.1)).collect();
    LineChart::new("Depth during the bow-plane step", "t [s]", "z0 [m]")
        .with_series(Series::new("subsim", pts))
        .with_series(
            Series::new("reference", shifted)
                .with_style(LineStyle::Dashed)
                .with_colour(1),
        )
}

#[test]
fn svg_is_well_formed_with_title_labels_and_a_line_per_series() {
    let svg = chart().to_svg(640, 400).expect("renders");
    assert_well_formed(&svg);
    assert!(svg.contains("Depth during the bow-plane step"));
    assert!(svg.contains("t [s]") && svg.contains("z0 [m]"));
    assert!(svg.contains(">\nsubsim\n<") || svg.contains("subsim"));
    assert!(svg.contains("reference"));
    // Both colours are stroked: the solid series and the dashes of the reference.
    let (r0, g0, b0) = PALETTE[0];
    let (r1, g1, b1) = PALETTE[1];
    let c0 = format!("stroke=\"#{r0:02X}{g0:02X}{b0:02X}\"");
    let c1 = format!("stroke=\"#{r1:02X}{g1:02X}{b1:02X}\"");
    assert_eq!(count(&svg, &c0), 2, "solid line and its legend sample");
    assert_eq!(count(&svg, &c1), 2, "dashed line and its legend sample");
    let dashed: Vec<&str> = svg.lines().filter(|l| l.contains(&c1)).collect();
    assert!(
        dashed
            .iter()
            .all(|l| l.contains("stroke-dasharray=\"7 4\""))
    );
    assert!(
        svg.lines()
            .filter(|l| l.contains(&c0))
            .all(|l| !l.contains("dasharray"))
    );
    assert!(!svg.contains("0.996"), "a dash mark was left");
    assert!(svg.contains("font-family=\"DejaVu Sans, sans-serif\""));
}

#[test]
fn text_is_escaped() {
    let c = LineChart::new("u & v <fast>", "t [s]", "u [m/s]")
        .with_series(Series::new("a<b", vec![(0.0, 1.0), (1.0, 2.0)]));
    let svg = c.to_svg(400, 300).expect("renders");
    assert_well_formed(&svg);
    assert!(svg.contains("u &amp; v &lt;fast&gt;"));
}

#[test]
fn empty_chart_and_empty_series_render() {
    let svg = LineChart::new("nothing", "x [m]", "y [m]")
        .to_svg(400, 300)
        .expect("renders");
    assert_well_formed(&svg);
    let svg = LineChart::new("empty series", "x [m]", "y [m]")
        .with_series(Series::new("no data", vec![]))
        .with_series(Series::new("one point", vec![(1.0, 1.0)]))
        .to_svg(400, 300)
        .expect("renders");
    assert_well_formed(&svg);
    assert!(svg.contains("no data") && svg.contains("one point"));
}

#[test]
fn nan_points_are_skipped_and_break_the_line() {
    let pts = vec![
        (0.0, 0.0),
        (1.0, 1.0),
        (2.0, f64::NAN),
        (f64::INFINITY, 3.0),
        (3.0, 2.0),
        (4.0, 3.0),
    ];
    let svg = LineChart::new("gaps", "t [s]", "y [-]")
        .with_series(Series::new("s", pts))
        .with_series(Series::new("no finite point", vec![(f64::NAN, f64::NAN); 3]).with_colour(1))
        .to_svg(400, 300)
        .expect("renders");
    assert_well_formed(&svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    let (r, g, b) = PALETTE[0];
    let stroke = format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"");
    // Two pieces and the legend sample.
    assert_eq!(count(&svg, &stroke), 3, "{svg}");
}

#[test]
fn limit_lines_and_fixed_ranges() {
    let mut c = chart();
    c.y_limits.push(LimitLine::new(12.0, "limit 12 m"));
    c.x_limits.push(LimitLine::new(100.0, "step"));
    c.x_limits.push(LimitLine::new(1e3, "far right"));
    c.invert_y = true;
    let svg = c.to_svg(640, 400).expect("renders");
    assert_well_formed(&svg);
    // Limits widen the automatic range, so all are drawn.
    assert!(svg.contains("limit 12 m") && svg.contains("step") && svg.contains("far right"));
    assert_eq!(
        count(&svg, "stroke-dasharray=\"5 4\""),
        3,
        "three limit lines"
    );
    assert!(!svg.contains("0.996"), "a dash mark was left");
    // A fixed range leaves out limits beyond it and clips the curves to the frame.
    c.x_range = Some((150.0, 100.0));
    c.y_range = Some((-1.0, 1.0));
    let svg = c.to_svg(640, 400).expect("renders");
    assert_well_formed(&svg);
    assert!(svg.contains("step") && !svg.contains("far right") && !svg.contains("limit 12"));
    let frame_x = |svg: &str| -> Vec<f64> {
        svg.lines()
            .filter(|l| l.starts_with("<polyline") && l.contains("#0072B2"))
            .flat_map(|l| {
                l.split("points=\"")
                    .nth(1)
                    .unwrap_or("")
                    .split('"')
                    .next()
                    .unwrap_or("")
                    .split_whitespace()
                    .map(|p| p.split(',').next().unwrap_or("").parse::<f64>().expect("x"))
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let xs = frame_x(&svg);
    assert!(!xs.is_empty());
    assert!(xs.iter().all(|&x| (0.0..=640.0).contains(&x)));
}

#[test]
fn equal_axes_give_equal_pixels_per_unit() {
    // A circle of radius 100 m centred at (0, 300): one unit must be as long on both axes.
    let circle: Vec<_> = (0..=360)
        .map(|d| {
            let a = f64::from(d).to_radians();
            (100.0 * a.cos(), 300.0 + 100.0 * a.sin())
        })
        .collect();
    let mut c = LineChart::new("track", "y0 [m]", "x0 [m]").with_series(Series::new("c", circle));
    c.equal_axes = true;
    let svg = c.to_svg(700, 450).expect("renders");
    assert_well_formed(&svg);
    let line = svg
        .lines()
        .find(|l| l.starts_with("<polyline") && l.contains("#0072B2"))
        .expect("the circle");
    let pts: Vec<(f64, f64)> = line
        .split("points=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .expect("points")
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            (x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect();
    let w = pts.iter().map(|p| p.0).fold(f64::MIN, f64::max)
        - pts.iter().map(|p| p.0).fold(f64::MAX, f64::min);
    let h = pts.iter().map(|p| p.1).fold(f64::MIN, f64::max)
        - pts.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    assert!((w - h).abs() <= 3.0, "circle drawn {w} x {h} px");
}

#[test]
fn too_small_is_an_error() {
    assert!(matches!(
        chart().to_svg(50, 400),
        Err(PlotError::TooSmall { .. })
    ));
}

#[test]
fn decimate_keeps_short_input() {
    let pts = sine(10);
    assert_eq!(decimate(&pts, 10), pts);
    assert_eq!(decimate(&pts, 100), pts);
    assert!(decimate(&pts, 0).is_empty());
    assert!(decimate(&[], 5).is_empty());
}

#[test]
fn decimate_keeps_first_last_and_extrema_within_budget() {
    // Noisy signal: a spike and a dip in the middle must survive.
    let mut pts = sine(10_001);
    pts[3_333].1 = 50.0;
    pts[6_666].1 = -50.0;
    for max in [8, 9, 50, 600, 601, 5_000] {
        let d = decimate(&pts, max);
        assert!(d.len() <= max, "{} > {max}", d.len());
        assert!(d.len() >= max / 2, "{} uses too little of {max}", d.len());
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        assert!(
            d.contains(&pts[3_333]) && d.contains(&pts[6_666]),
            "max {max}"
        );
        // A subsequence, in order.
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
    }
    for max in 1..8 {
        let d = decimate(&pts, max);
        assert!(!d.is_empty() && d.len() <= max);
        assert_eq!(d[0], pts[0]);
        if max >= 2 {
            assert_eq!(d.last(), pts.last());
        }
        if max >= 4 {
            assert!(d.contains(&pts[3_333]) && d.contains(&pts[6_666]));
        }
    }
}

#[test]
fn decimate_keeps_the_envelope_per_bucket() {
    // Alternating +-1: every bucket of the output must still reach both +1 and -1.
    let pts: Vec<_> = (0..10_000)
        .map(|i| (i as f64, if i % 2 == 0 { 1.0 } else { -1.0 }))
        .collect();
    let d = decimate(&pts, 400);
    for chunk in d.chunks(40) {
        assert!(chunk.iter().any(|p| p.1 == 1.0) && chunk.iter().any(|p| p.1 == -1.0));
    }
}

#[test]
fn decimate_keeps_track_extrema_in_x() {
    // A circle traversed twice: leftmost/rightmost points are x extrema, not y extrema.
    let pts: Vec<_> = (0..20_000)
        .map(|i| {
            let a = i as f64 * 0.001;
            (a.cos(), a.sin())
        })
        .collect();
    let d = decimate(&pts, 600);
    let xmin = d.iter().map(|p| p.0).fold(f64::MAX, f64::min);
    let xmax = d.iter().map(|p| p.0).fold(f64::MIN, f64::max);
    assert!(xmin < -0.999_999 && xmax > 0.999_999);
}

#[test]
fn decimate_keeps_gaps() {
    let mut pts = sine(10_000);
    pts[5_000].1 = f64::NAN;
    let d = decimate(&pts, 600);
    assert!(d.len() <= 600);
    assert_eq!(d.iter().filter(|p| p.1.is_nan()).count(), 1);
}

/// x of the legend box (the only rect drawn at opacity 0.85).
fn legend_x(svg: &str) -> f64 {
    let line = svg
        .lines()
        .find(|l| l.starts_with("<rect") && l.contains("opacity=\"0.85\""))
        .expect("a legend box");
    line.split("x=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .and_then(|s| s.parse().ok())
        .expect("x")
}

#[test]
fn auto_legend_avoids_the_curves() {
    // Rising to the upper right: the legend goes to the upper left.
    let rising: Vec<_> = (0..=100)
        .map(|i| (f64::from(i), f64::from(i * i)))
        .collect();
    let c = LineChart::new("rising", "t [s]", "y [m]").with_series(Series::new("y", rising));
    assert!(legend_x(&c.to_svg(600, 400).expect("renders")) < 300.0);
    // Falling from the upper left: upper right is free.
    let falling: Vec<_> = (0..=100)
        .map(|i| (f64::from(i), f64::from((100 - i) * (100 - i))))
        .collect();
    let c = LineChart::new("falling", "t [s]", "y [m]").with_series(Series::new("y", falling));
    assert!(legend_x(&c.to_svg(600, 400).expect("renders")) > 300.0);
    // A fixed corner is obeyed; Hidden draws none.
    let mut c = c;
    c.legend = LegendPosition::LowerLeft;
    assert!(legend_x(&c.to_svg(600, 400).expect("renders")) < 300.0);
    c.legend = LegendPosition::Hidden;
    let svg = c.to_svg(600, 400).expect("renders");
    assert!(!svg.contains("opacity=\"0.85\""));
}

#[test]
fn extreme_values_neither_panic_nor_hang() {
    for v in [f64::MAX, -f64::MAX, 1e300, 1e-300, 5e-324] {
        let c = LineChart::new("extreme", "t [s]", "y [-]")
            .with_series(Series::new("s", vec![(0.0, -v), (1.0, v), (2.0, 0.0)]));
        let svg = c.to_svg(400, 300).expect("renders");
        assert_well_formed(&svg);
        let mut c = c;
        c.equal_axes = true;
        c.x_range = Some((-v, v));
        assert_well_formed(&c.to_svg(400, 300).expect("renders"));
    }
}

/// The (x, y) attributes of the `<text>` element whose content is `label`.
fn text_at(svg: &str, label: &str) -> Option<(f64, f64)> {
    let attr = |tag: &str, name: &str| -> Option<f64> {
        let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
        tag[start..].split('"').next()?.parse().ok()
    };
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        let end = rest[i..].find("</text>")? + i;
        let element = &rest[i..end];
        let (tag, body) = element.split_once('>')?;
        if body.trim() == label {
            return Some((attr(tag, "x")?, attr(tag, "y")?));
        }
        rest = &rest[end..];
    }
    None
}

#[test]
fn y_categories_name_their_rows_left_of_the_frame_in_order() {
    let mut c = LineChart::new("What drives TD", "rho [-]", "coefficient");
    for (i, (name, x)) in [("M_q", 0.8), ("Z_w", -0.4), ("N_r", 0.1)]
        .iter()
        .enumerate()
    {
        let y = 3.0 - i as f64;
        c.areas.push(Area {
            points: vec![
                (0.0, y - 0.35),
                (*x, y - 0.35),
                (*x, y + 0.35),
                (0.0, y + 0.35),
            ],
            colour: 0,
        });
        c.y_categories.push((y, name.to_string()));
    }
    c.x_range = Some((-1.0, 1.0));
    c.y_range = Some((0.4, 3.6));
    let svg = c.to_svg(640, 300).expect("renders");
    assert_well_formed(&svg);
    let at: Vec<(f64, f64)> = ["M_q", "Z_w", "N_r"]
        .iter()
        .map(|l| text_at(&svg, l).unwrap_or_else(|| panic!("no label {l}")))
        .collect();
    // Strongest on top (smaller pixel y), all in one column left of the x axis's first tick.
    assert!(at[0].1 < at[1].1 && at[1].1 < at[2].1, "{at:?}");
    assert!(at.iter().all(|p| p.0 == at[0].0));
    let first_tick = text_at(&svg, "-1.0").expect("x tick -1.0");
    assert!(at[0].0 < first_tick.0, "{at:?} vs {first_tick:?}");
    // No numeric y ticks beside the names.
    for tick in ["1.5", "2.0", "2.5", "3.0", "3.5"] {
        assert!(text_at(&svg, tick).is_none(), "numeric y tick {tick}");
    }
}
