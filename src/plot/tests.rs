use super::*;
use super::{ink, stroke, text};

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
    assert_eq!(polylines(&svg, "limit").len(), 3, "three limit lines");
    let written: Vec<String> = text_boxes(&svg).into_iter().map(|t| t.0).collect();
    for label in ["limit 12 m", "step", "far right"] {
        assert!(written.iter().any(|t| t == label), "{label}: {written:?}");
    }
    assert!(overlaps(&svg).is_empty(), "{:?}", overlaps(&svg));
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

/// The value of attribute `name` in the tag text `tag`.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    tag[start..].split('"').next()
}

/// The polylines of `class` (`series`, `faint`, `limit`, `event`, `dim`, `key`), as pixel
/// points, with their tags.
fn polylines<'a>(svg: &'a str, class: &str) -> Vec<(&'a str, Vec<(f64, f64)>)> {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && attr(l, "class") == Some(class))
        .map(|l| {
            let pts = attr(l, "points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect();
            (l, pts)
        })
        .collect()
}

/// The texts this module writes (labels, key entries, the title) with their boxes [px],
/// measured with the embedded font as a browser lays out DejaVu Sans: (text, class, box).
fn text_boxes(svg: &str) -> Vec<(String, String, ink::Rect)> {
    svg.lines()
        .filter(|l| l.starts_with("<text") && attr(l, "class").is_some())
        .map(|l| {
            let body = l.split_once('>').unwrap().1.trim_end_matches("</text>");
            let body = body
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&quot;", "\"")
                .replace("&amp;", "&");
            let num = |n: &str| attr(l, n).unwrap().parse::<f64>().unwrap();
            let (x, y, px) = (num("x"), num("y"), num("font-size"));
            let (w, h) = text::line_box(&body, px).unwrap();
            let x = if attr(l, "text-anchor") == Some("middle") {
                x - 0.5 * w
            } else {
                x
            };
            let class = attr(l, "class").unwrap().to_string();
            (body, class, ink::Rect::new(x, y - 0.93 * px, w, h))
        })
        .collect()
}

/// Whether the segment a-b crosses or touches the box.
fn segment_hits(a: (f64, f64), b: (f64, f64), r: &ink::Rect) -> bool {
    let n = 64;
    (0..=n).any(|k| {
        let t = f64::from(k) / f64::from(n);
        let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        p.0 >= r.x && p.0 <= r.x + r.w && p.1 >= r.y && p.1 <= r.y + r.h
    })
}

/// Every text box that a drawn line (series, faint, limit, event or dimension line) crosses.
fn overlaps(svg: &str) -> Vec<String> {
    let mut lines = Vec::new();
    for class in ["series", "faint", "limit", "band", "event", "dim"] {
        lines.extend(polylines(svg, class).into_iter().map(|(_, p)| p));
    }
    let mut out = Vec::new();
    for (text, class, r) in text_boxes(svg) {
        for pts in &lines {
            if pts.windows(2).any(|w| segment_hits(w[0], w[1], &r)) {
                out.push(format!("{class} `{text}` at {r:?}"));
                break;
            }
        }
    }
    out
}

#[test]
fn series_paths_carry_fractional_coordinates_so_slow_signals_do_not_step() {
    // A 2 unit rise over 600 samples on a 0-100 axis: about 4 px of a 230 px plot. Rounded to
    // whole pixels it would take at most 6 distinct heights.
    let ramp: Vec<_> = (0..600)
        .map(|i| (f64::from(i), f64::from(i) / 300.0))
        .collect();
    let mut c = LineChart::new("slow", "t [s]", "y [m]").with_series(Series::new("ramp", ramp));
    c.y_range = Some((0.0, 100.0));
    let svg = c.to_svg(700, 300).expect("renders");
    assert_well_formed(&svg);
    let (_, pts) = polylines(&svg, "series").remove(0);
    let mut ys: Vec<i64> = pts.iter().map(|p| (p.1 * 10.0).round() as i64).collect();
    ys.dedup();
    assert!(ys.len() > 30, "{} distinct heights", ys.len());
    assert!(
        pts.iter().any(|p| p.1.fract().abs() > 0.05),
        "whole pixels only"
    );
    // Consecutive points never jump by a whole pixel on this slow rise.
    assert!(pts.windows(2).all(|w| (w[1].1 - w[0].1).abs() < 0.5));
}

#[test]
fn the_legend_is_a_key_row_above_the_data_and_a_corner_only_when_it_is_free() {
    // Noise that fills the whole frame: no inside corner is free.
    let noise: Vec<_> = (0..400)
        .map(|i| (f64::from(i), if i % 2 == 0 { 1.0 } else { -1.0 }))
        .collect();
    let mut c = LineChart::new("noise", "t [s]", "y [m]")
        .with_series(Series::new("noise", noise))
        .with_series(Series::new("zero", vec![(0.0, 0.0), (399.0, 0.0)]).with_colour(1));
    for legend in [
        LegendPosition::Auto,
        LegendPosition::UpperRight,
        LegendPosition::LowerLeft,
    ] {
        c.legend = legend;
        let svg = c.to_svg(600, 400).expect("renders");
        assert_well_formed(&svg);
        let top = polylines(&svg, "series")
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.1))
            .fold(f64::MAX, f64::min);
        let keys: Vec<_> = text_boxes(&svg)
            .into_iter()
            .filter(|t| t.1 == "key-text")
            .collect();
        assert_eq!(keys.len(), 2, "{legend:?}");
        for (text, _, r) in &keys {
            assert!(
                r.y + r.h < top,
                "{legend:?}: `{text}` at {r:?}, data from y = {top}"
            );
        }
        assert!(overlaps(&svg).is_empty(), "{:?}", overlaps(&svg));
    }
    // Rising to the upper right: the upper left corner is free, and a box goes there.
    let rising: Vec<_> = (0..=100)
        .map(|i| (f64::from(i), f64::from(i * i)))
        .collect();
    let mut c = LineChart::new("rising", "t [s]", "y [m]").with_series(Series::new("y", rising));
    c.legend = LegendPosition::UpperLeft;
    let svg = c.to_svg(600, 400).expect("renders");
    let boxed = svg
        .lines()
        .find(|l| {
            l.starts_with("<rect") && l.contains("class=\"backdrop\"") && l.contains("stroke=")
        })
        .expect("a legend box");
    let x: f64 = attr(boxed, "x").unwrap().parse().unwrap();
    assert!(x < 300.0, "{boxed}");
    assert!(overlaps(&svg).is_empty(), "{:?}", overlaps(&svg));
    // Hidden draws none.
    c.legend = LegendPosition::Hidden;
    let svg = c.to_svg(600, 400).expect("renders");
    assert!(!svg.contains("key-text") && !svg.contains("stroke=\"#A0A0A0\""));
}

#[test]
fn coinciding_series_get_different_dash_patterns() {
    let depth: Vec<_> = (0..300)
        .map(|i| (f64::from(i), 150.0 + 20.0 * (f64::from(i) * 0.02).sin()))
        .collect();
    // A mirror run 0.2 m off (well under a pixel) and a third run 30 m away.
    let mirror: Vec<_> = depth.iter().map(|&(t, z)| (t, z + 0.2)).collect();
    let apart: Vec<_> = depth.iter().map(|&(t, z)| (t, z + 30.0)).collect();
    let c = LineChart::new("depth", "t [s]", "z0 [m]")
        .with_series(Series::new("port", depth.clone()))
        .with_series(Series::new("starboard", mirror.clone()).with_colour(1))
        .with_series(Series::new("other", apart).with_colour(2))
        .with_series(Series::new("third on top", depth).with_colour(3));
    let svg = c.to_svg(700, 300).expect("renders");
    let dash = |colour: usize| -> Vec<Option<String>> {
        let c = format!("stroke=\"{}\"", stroke::hex(colour));
        svg.lines()
            .filter(|l| l.starts_with("<polyline") && l.contains(&c))
            .map(|l| attr(l, "stroke-dasharray").map(str::to_string))
            .collect()
    };
    // Each: the curve and its key sample, with the same pattern.
    assert_eq!(dash(0), vec![None, None]);
    assert_eq!(dash(2), vec![None, None]);
    let second = dash(1);
    assert!(second[0].is_some() && second[0] == second[1], "{second:?}");
    let third = dash(3);
    assert!(third[0].is_some() && third[0] == third[1], "{third:?}");
    assert_ne!(
        second[0], third[0],
        "three coinciding curves need three patterns"
    );
    // Apart, nothing is dashed.
    let c = LineChart::new("depth", "t [s]", "z0 [m]")
        .with_series(Series::new("a", vec![(0.0, 0.0), (1.0, 1.0)]))
        .with_series(Series::new("b", vec![(0.0, 1.0), (1.0, 0.0)]).with_colour(1));
    let svg = c.to_svg(700, 300).expect("renders");
    assert!(!svg.contains("stroke-dasharray"));
}

#[test]
fn faint_baseline_is_drawn_first_and_named_once() {
    let now: Vec<_> = (0..100).map(|i| (f64::from(i), f64::from(i))).collect();
    let base: Vec<_> = (0..100)
        .map(|i| (f64::from(i), 1.1 * f64::from(i)))
        .collect();
    let base2: Vec<_> = (0..100)
        .map(|i| (f64::from(i), 0.5 * f64::from(i)))
        .collect();
    let mut c = LineChart::new("now and baseline", "t [s]", "y [m]")
        .with_series(Series::new("now", now))
        .with_series(Series::new("baseline", base).with_style(LineStyle::Faint))
        .with_series(
            Series::new("baseline", base2)
                .with_style(LineStyle::Faint)
                .with_colour(1),
        );
    c.y_limits.push(LimitLine::new(50.0, "limit 50 m"));
    let svg = c.to_svg(600, 300).expect("renders");
    assert_well_formed(&svg);
    let pos = |needle: &str| svg.find(needle).unwrap_or_else(|| panic!("no {needle}"));
    let faint = pos("class=\"faint\"");
    assert!(
        faint < pos("class=\"series\""),
        "faint drawn after a series"
    );
    assert!(
        faint < pos("class=\"limit\""),
        "faint drawn after a limit line"
    );
    let faint_line = svg.lines().find(|l| l.contains("class=\"faint\"")).unwrap();
    assert_eq!(attr(faint_line, "opacity"), Some("0.3"));
    assert_eq!(polylines(&svg, "faint").len(), 2);
    let keys: Vec<String> = text_boxes(&svg)
        .into_iter()
        .filter(|t| t.1 == "key-text")
        .map(|t| t.0)
        .collect();
    assert_eq!(keys, vec!["now".to_string(), "baseline".to_string()]);
}

#[test]
fn labels_annotations_and_dimensions_stay_off_every_drawn_line() {
    // A busy chart: two sines, limit lines crossing them, events, a band, marked peaks and a
    // dimension line.
    let a = sine(600);
    let b: Vec<_> = a.iter().map(|&(t, y)| (t, 0.6 * y + 3.0)).collect();
    let mut c = LineChart::new("busy", "t [s]", "y [m]")
        .with_series(Series::new("a", a.clone()))
        .with_series(Series::new("b", b).with_colour(1));
    c.y_limits.push(LimitLine::new(8.0, "REQ-1 <= 8 m"));
    c.y_limits.push(LimitLine::new(0.0, "REQ-2 zero crossing"));
    c.x_limits.push(LimitLine::event(31.4, "jam 31.4 s"));
    c.x_limits.push(LimitLine::event(120.0, "counter 120 s"));
    c.y_bands.push(Band {
        from: -4.0,
        to: 4.0,
        label: "REQ-3 +-4 m from 0 m".into(),
        colour: Some(2),
    });
    for p in [a[31], a[94], a[157], a[220]] {
        c.annotations.push(Annotation {
            at: p,
            text: format!("peak {:.1} m", p.1),
            failing: p.1 > 9.0,
        });
    }
    c.dimensions.push(Dimension {
        from: (31.4, -10.0),
        to: (157.0, -10.0),
        label: "period 125.6 s".into(),
    });
    let svg = c.to_svg(700, 300).expect("renders");
    assert_well_formed(&svg);
    for needle in [
        "REQ-1",
        "REQ-2",
        "jam 31.4 s",
        "counter 120 s",
        "REQ-3",
        "period 125.6 s",
    ] {
        assert!(svg.contains(needle), "{needle} missing");
    }
    assert_eq!(count(&svg, "class=\"marker\""), 4);
    assert!(
        svg.contains(&format!("fill=\"{}\"", stroke::LIMIT_RED)),
        "a failing peak in red"
    );
    let hits = overlaps(&svg);
    assert!(hits.is_empty(), "{hits:#?}");
}

#[test]
fn a_label_with_no_free_spot_goes_to_the_key_row() {
    // A dense up-and-down signal covers the whole frame: the limit label cannot sit inside.
    let dense: Vec<_> = (0..600)
        .map(|i| (f64::from(i), if i % 2 == 0 { 10.0 } else { -10.0 }))
        .collect();
    let mut c = LineChart::new("dense", "t [s]", "y [m]").with_series(Series::new("d", dense));
    c.y_limits.push(LimitLine::new(5.0, "REQ-9 <= 5 m"));
    let svg = c.to_svg(600, 300).expect("renders");
    let texts = text_boxes(&svg);
    let (_, class, _) = texts
        .iter()
        .find(|t| t.0 == "REQ-9 <= 5 m")
        .expect("the label is written");
    assert_eq!(class, "key-text");
    assert_eq!(
        polylines(&svg, "key").len(),
        2,
        "a series sample and a limit sample"
    );
    assert!(overlaps(&svg).is_empty());
}
