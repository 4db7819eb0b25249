//! The report's figures as a reader meets them: no legend, label or annotation over a plotted
//! line (checked in headless Chromium from the laid-out SVG geometry), dimension lines on the
//! turning-circle track, overshoot values at the zig-zag peaks (a failing one named), and a
//! casualty's depth with its events, its deepest points and one band per start depth.
//!
//! The Chromium check needs the Debian package `chromium`; without it the test prints why and
//! passes (CI installs it).

mod common;

use std::path::{Path, PathBuf};

use common::probe::probe;
use common::{chromium_bin, root, run_into, scratch, stderr, svg_figures as figures};

/// A small campaign with the figure families the checks sample: two mirror turning circles, a
/// 20/20 zig-zag whose first overshoot fails a tight limit, and a stern-plane jam from three
/// start depths.
const CAMPAIGN: &str = r#"name: figures
description: figure readability checks
vessel: VESSEL
defaults:
  depth_m: 150
  duration_s: 300
  start_trim: neutral
  surface_limit_m: 10
  depth_limit_m: 300
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {speed_kn: [8], rudder_deg: [-20, 20]}
    requirements:
      - {id: REQ-T1, metric: tactical_diameter_m, limit: "<= 5 L"}
      - {id: REQ-T2, metric: advance_m, limit: "<= 4.5 L"}
      - {id: REQ-T3, metric: max_depth_change_m, limit: "<= 50 m"}
  - name: zz
    kind: zigzag
    with: {plane: horizontal, deflection_deg: 20, switch_deg: 20, executes: 4}
    sweep: {speed_kn: [8]}
    requirements:
      - {id: REQ-Z1, metric: first_overshoot_deg, limit: "<= 1 deg"}
  - name: jam
    kind: control_system_failure
    with: {stern_deg: 35, bow_deg: -35, counter_after_s: 11, neutral_after_s: 40, duration_s: 200}
    sweep: {speed_kn: [8], depth_m: [100, 150, 250]}
    requirements:
      - {id: REQ-J1, metric: max_depth_change_m, limit: "<= 40 m"}
"#;

/// Runs the campaign into `dir/out` and returns the report's HTML and its path.
fn report(dir: &Path) -> (String, PathBuf) {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let campaign = dir.join("figures.yaml");
    std::fs::write(
        &campaign,
        CAMPAIGN.replace("VESSEL", vessel.to_str().expect("a UTF-8 path")),
    )
    .unwrap();
    let out = dir.join("out");
    let o = run_into(&campaign, &out, &[]);
    let page = out.join("report.html");
    assert!(page.exists(), "{}", stderr(&o));
    (std::fs::read_to_string(&page).unwrap(), page)
}

/// The texts of `class` in `svg`.
fn texts<'s>(svg: &'s str, class: &str) -> Vec<&'s str> {
    svg.lines()
        .filter(|l| l.starts_with("<text") && l.contains(&format!("class=\"{class}\"")))
        .filter_map(|l| Some(l.split_once('>')?.1.trim_end_matches("</text>")))
        .collect()
}

/// Elements of `class` in `svg`.
fn count(svg: &str, tag: &str, class: &str) -> usize {
    svg.lines()
        .filter(|l| l.starts_with(&format!("<{tag}")) && l.contains(&format!("class=\"{class}\"")))
        .count()
}

#[test]
fn the_figures_carry_dimension_lines_peak_values_and_casualty_marks() {
    let dir = scratch("figures-marks");
    let (html, _) = report(&dir);

    // Turning circle: three dimension lines, each with its value in metres, for the first of
    // the overlaid turns (twelve labels for four turns covered the tracks); the caption gives
    // every turn's values.
    let track = figures(&html, "turn: horizontal track");
    assert_eq!(track.len(), 1, "one track of the two turns");
    assert_eq!(
        count(track[0], "polyline", "dim"),
        9,
        "line and two end ticks each"
    );
    let labels = [texts(track[0], "label"), texts(track[0], "key-text")].concat();
    for what in ["advance", "transfer", "tactical diameter"] {
        let found: Vec<&&str> = labels.iter().filter(|t| t.contains(what)).collect();
        assert_eq!(found.len(), 1, "{what}: {labels:?}");
        assert!(found.iter().all(|t| t.contains(" m")), "{found:?}");
    }
    assert!(
        html.contains("Dimension lines of"),
        "the caption says whose"
    );

    // Zig-zag: the axis names its quantities, each peak has its overshoot, the failing first
    // one names its requirement in red.
    let zz = figures(&html, "zig-zag heading change and rudder");
    assert_eq!(zz.len(), 1);
    assert!(zz[0].contains("heading change / rudder delta_r [deg]"));
    let markers = count(zz[0], "circle", "marker");
    assert!(markers >= 3, "{markers} peaks marked");
    let values = [texts(zz[0], "label"), texts(zz[0], "key-text")].concat();
    let with_deg = values
        .iter()
        .filter(|t| t.ends_with(" deg") || t.contains(" deg,"))
        .count();
    assert!(with_deg >= markers, "{values:?}");
    let failing: Vec<&&str> = values
        .iter()
        .filter(|t| t.contains("REQ-Z1 fails"))
        .collect();
    assert_eq!(failing.len(), 1, "{values:?}");
    assert!(
        zz[0].contains("fill=\"#960000\" stroke=\"#960000\""),
        "a red marker"
    );
    // The check angle is dotted and drawn before (under) the rudder.
    let check = zz[0]
        .find("stroke-dasharray=\"2 3\"")
        .expect("a dotted check angle");
    let rudder = zz[0]
        .find("stroke=\"#D55E00\" stroke-width=\"2\" class=\"series\"")
        .expect("the rudder");
    assert!(check < rudder);

    // Casualty depth: failure, counter and neutral marked, a deepest point per case, one band
    // per start depth and only the run limits as lines.
    let depth = figures(&html, "jam: depth");
    assert_eq!(depth.len(), 1);
    let all = [texts(depth[0], "label"), texts(depth[0], "key-text")].concat();
    for event in ["planes jam 0 s", "counter 11 s", "neutral 40 s"] {
        assert!(all.contains(&event), "{event}: {all:?}");
    }
    assert_eq!(
        all.iter().filter(|t| t.contains("deepest")).count(),
        3,
        "{all:?}"
    );
    assert_eq!(
        count(depth[0], "polyline", "band"),
        2 * 3,
        "the edges of three bands"
    );
    assert_eq!(
        count(depth[0], "polyline", "limit"),
        2,
        "the surface and depth limits only"
    );
    assert_eq!(
        all.iter().filter(|t| t.starts_with("REQ-J1")).count(),
        3,
        "{all:?}"
    );
}

#[test]
fn no_text_box_in_the_figures_overlaps_a_plotted_line() {
    if chromium_bin().is_none() {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium)");
        return;
    }
    let dir = scratch("figures-overlap");
    let (html, page) = report(&dir);
    let p = probe(&html, &page, &dir);
    println!("{}", p.body);
    // Every figure of the page was measured: sweep, track, depth, heel, zig-zag, pitch, planes.
    assert!(p.figures >= 10, "{}", p.body);
    assert!(p.texts >= 10 * p.figures, "{}", p.body);
    assert!(p.lines >= 3 * p.figures, "{}", p.body);
    assert!(
        p.overlaps.is_empty(),
        "text over a plotted line:\n{}",
        p.overlaps.join("\n")
    );
}

/// The autopilot manoeuvres at ordered depth: depth changes up and down at three speeds (the
/// two faster ones up to 100 m coincide for most of the run) and a course change at three.
const CLOSED_LOOP: &str = r#"name: closed-loop-figures
description: closed-loop figure readability checks
vessel: VESSEL
defaults:
  depth_m: 150
  start_trim: neutral
  surface_limit_m: 10
  depth_limit_m: 300
manoeuvres:
  - name: depth-change
    kind: depth_change
    with: {duration_s: 400}
    sweep: {speed_kn: [4, 8, 12], to_depth_m: [100, 200]}
    requirements:
      - {id: REQ-DC-01, metric: depth_overshoot_m, limit: "<= 0.3 m"}
      - {id: REQ-DC-02, metric: settling_time_s, limit: "<= 300 s"}
  - name: course-change
    kind: course_change
    with: {change_deg: 90, duration_s: 400}
    sweep: {speed_kn: [4, 8, 12]}
    requirements:
      - {id: REQ-CC-01, metric: heading_overshoot_deg, limit: "<= 5 deg"}
"#;

/// Runs `campaign` (a text with `VESSEL` for the vessel file, or a file of the repository)
/// into `dir/name` and returns the report's HTML and its path.
fn report_of(dir: &Path, name: &str, campaign: Result<&str, &str>) -> (String, PathBuf) {
    let file = match campaign {
        Ok(text) => {
            let vessel = root().join("coefficients/flipper_topolino.yaml");
            let file = dir.join(format!("{name}.yaml"));
            let text = text.replace("VESSEL", vessel.to_str().expect("a UTF-8 path"));
            std::fs::write(&file, text).unwrap();
            file
        }
        Err(path) => root().join(path),
    };
    let out = dir.join(name);
    let o = run_into(&file, &out, &[]);
    let page = out.join("report.html");
    assert!(page.exists(), "{}", stderr(&o));
    (std::fs::read_to_string(&page).unwrap(), page)
}

/// The key entries of `svg` drawn as a line: (stroke colour, dash pattern) and the text.
fn key_lines(svg: &str) -> Vec<((String, String), String)> {
    let attr = |l: &str, name: &str| {
        l.split_once(&format!(" {name}=\""))
            .and_then(|(_, r)| r.split_once('"'))
            .map_or(String::new(), |(v, _)| v.to_string())
    };
    let lines: Vec<&str> = svg.lines().collect();
    lines
        .windows(2)
        .filter(|w| w[0].starts_with("<polyline") && w[0].contains("class=\"key\""))
        .filter(|w| w[1].contains("class=\"key-text\""))
        .map(|w| {
            let text = w[1].split_once('>').unwrap().1.trim_end_matches("</text>");
            (
                (attr(w[0], "stroke"), attr(w[0], "stroke-dasharray")),
                text.to_string(),
            )
        })
        .collect()
}

/// The coordinates of the plotted curves of `svg` (series polylines).
fn curve_coordinates(svg: &str) -> Vec<&str> {
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("class=\"series\""))
        .filter_map(|l| {
            l.split_once(" points=\"")
                .map(|(_, r)| r.split('"').next().unwrap())
        })
        .flat_map(|p| p.split([' ', ',']))
        .filter(|c| !c.is_empty())
        .collect()
}

#[test]
fn the_closed_loop_and_envelope_figures_name_their_quantities_and_keep_their_series_apart() {
    let dir = scratch("figures-closed-loop");
    let (html, _) = report_of(&dir, "loop", Ok(CLOSED_LOOP));

    // Depth change: ordered against actual depth, one settling band per ordered depth, one
    // mark per case with its overshoot and settling time, the failing ones naming REQ-DC-01.
    let depth = figures(&html, "depth-change: ordered and actual depth");
    assert_eq!(depth.len(), 1);
    assert!(
        depth[0].contains("depth z0 [m]"),
        "the axis names the quantity"
    );
    let all = [texts(depth[0], "label"), texts(depth[0], "key-text")].concat();
    for order in ["ordered 100 m ±1 m", "ordered 200 m ±1 m"] {
        assert!(all.contains(&order), "{order}: {all:?}");
    }
    assert_eq!(count(depth[0], "polyline", "band"), 2 * 2, "two bands");
    let marks: Vec<&&str> = all
        .iter()
        .filter(|t| t.contains("settled") || t.contains("overshoot"))
        .collect();
    assert_eq!(marks.len(), count(depth[0], "circle", "marker"), "{all:?}");
    assert!(marks.len() >= 3, "{all:?}");
    assert!(
        marks
            .iter()
            .any(|t| t.contains("overshoot") && t.ends_with("REQ-DC-01 fails")),
        "{all:?}"
    );

    // Course change: the heading against its order, the rudder in a figure of its own.
    let heading = figures(&html, "course-change: ordered and actual heading");
    assert_eq!(heading.len(), 1);
    assert!(heading[0].contains("heading psi [deg]"));
    assert!(!heading[0].contains("delta_r"), "the rudder is drawn apart");
    let rudder = figures(&html, "course-change: rudder");
    assert_eq!(rudder.len(), 1);
    assert!(rudder[0].contains("rudder delta_r [deg]"));

    // Every key entry of these figures is drawn unlike every other (a dash pattern for a
    // curve that coincides with another), and every curve in fractional pixels.
    for svg in [depth[0], heading[0], rudder[0]] {
        let keys = key_lines(svg);
        assert!(keys.len() >= 3, "{keys:?}");
        for (i, (style, text)) in keys.iter().enumerate() {
            let twin = keys[i + 1..].iter().find(|(s, _)| s == style);
            assert!(twin.is_none(), "`{text}` and `{twin:?}` drawn alike");
        }
        let coords = curve_coordinates(svg);
        assert!(coords.len() > 100);
        assert!(
            coords.iter().all(|c| c.contains('.')),
            "whole-pixel coordinates"
        );
        assert!(svg.contains("width=\"700\""), "the print column's width");
    }
    let dashed = depth[0]
        .lines()
        .filter(|l| l.contains("class=\"series\"") && l.contains("stroke-dasharray"))
        .count();
    assert!(
        dashed >= 1,
        "the coinciding climbs to 100 m are dashed apart"
    );

    // The envelope: the axis names the searched quantity with its unit, and a band that
    // reaches an end of the searched range draws no boundary there.
    let (html, _) = report_of(&dir, "envelope", Err("tests/campaigns/envelope.yaml"));
    let depth = figures(&html, "Safe operating envelope: depth_m (start depth)");
    assert_eq!(depth.len(), 1, "one depth diagram");
    assert!(depth[0].contains("start depth [m]"));
    let delay = figures(
        &html,
        "Safe operating envelope: events.crew.delay_s (delay of crew)",
    );
    assert_eq!(delay.len(), 1);
    assert!(delay[0].contains("delay of crew [s]"));
    let envelope: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("envelope/envelope.json")).unwrap())
            .unwrap();
    let crew = &envelope["manoeuvres"][1];
    assert_eq!(crew["speeds"][0]["bands"][0]["from"], crew["range"][0]);
    let lines: Vec<&str> = delay[0]
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("class=\"series\""))
        .collect();
    assert_eq!(lines.len(), 1, "the upper boundary only: {lines:?}");
    for svg in [depth[0], delay[0]] {
        assert!(curve_coordinates(svg).iter().all(|c| c.contains('.')));
        assert!(svg.contains("width=\"700\""));
    }
}

#[test]
fn no_text_box_in_the_envelope_or_closed_loop_figures_overlaps_a_plotted_line() {
    if chromium_bin().is_none() {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium)");
        return;
    }
    let dir = scratch("figures-overlap-closed-loop");
    let (closed, page) = report_of(&dir, "loop", Ok(CLOSED_LOOP));
    let p = probe(&closed, &page, &dir);
    println!("{}", p.body);
    for title in [
        "depth-change: ordered and actual depth",
        "course-change: ordered and actual heading",
        "course-change: rudder",
    ] {
        let m = p.measured(title);
        assert_eq!(m.len(), 1, "{title} not measured: {}", p.body);
        assert!(m[0].1 >= 12 && m[0].2 >= 3, "{title}: {:?}", m[0]);
    }
    assert!(
        p.overlaps.is_empty(),
        "text over a plotted line:\n{}",
        p.overlaps.join("\n")
    );

    let (envelope, page) = report_of(&dir, "envelope", Err("tests/campaigns/envelope.yaml"));
    let p = probe(&envelope, &page, &dir);
    println!("{}", p.body);
    for title in [
        "Safe operating envelope: depth_m (start depth)",
        "Safe operating envelope: events.crew.delay_s (delay of crew)",
    ] {
        let m = p.measured(title);
        assert_eq!(m.len(), 1, "{title} not measured: {}", p.body);
        assert!(m[0].1 >= 10 && m[0].2 >= 1, "{title}: {:?}", m[0]);
    }
    assert!(
        p.overlaps.is_empty(),
        "text over a plotted line:\n{}",
        p.overlaps.join("\n")
    );

    // The check finds an overlap there: the envelope's limit label moved onto the start of
    // its deep boundary is reported, and nothing else is.
    let svg = figures(&envelope, "Safe operating envelope: depth_m (start depth)")[0];
    let curve = svg
        .lines()
        .find(|l| l.starts_with("<polyline") && l.contains("class=\"series\""))
        .unwrap();
    let first = curve
        .split_once(" points=\"")
        .unwrap()
        .1
        .split(' ')
        .next()
        .unwrap();
    let (x, y) = first.split_once(',').unwrap();
    let label = svg
        .lines()
        .find(|l| l.starts_with("<text") && l.contains("class=\"label\""))
        .expect("a label inside the diagram");
    let at = |name: &str| {
        let v = label.split_once(&format!(" {name}=\"")).unwrap().1;
        format!(" {name}=\"{}\"", v.split('"').next().unwrap())
    };
    let moved = label
        .replace(&at("x"), &format!(" x=\"{x}\""))
        .replace(&at("y"), &format!(" y=\"{y}\""));
    let broken = envelope.replacen(label, &moved, 1);
    let p = probe(&broken, &page, &dir);
    assert_eq!(p.overlaps.len(), 1, "{}", p.body);
    assert!(
        p.overlaps[0].starts_with("Safe operating envelope: depth_m (start depth)"),
        "{}",
        p.overlaps[0]
    );
}
