//! The legacy-comparison section as a reviewer reads it (issue 11): the campaign
//! `tests/campaigns/localise.yaml` compares a turning circle with the legacy program's trace
//! (with a discrepancy localisation over the rudder coefficients) and the same turn against a
//! heading band too tight to pass. The checks read results.json and report.html: the
//! localisation ranking in the order and with the values results.json gives, the cover's line
//! on the comparisons against the numbers of results.json, and the track overlay with both
//! tracks and the distance between them; with headless Chromium, that no text box of the
//! comparison figures lies over a plotted line (the probe of tests/report_figures.rs).
//!
//! The Chromium check needs the Debian package `chromium`; without it, it prints a skip line.

mod common;

use std::path::PathBuf;

use common::probe::probe;
use common::{Scratch, case, chromium_bin, results, root, run_into, scratch, stderr, svg_figures};
use serde_json::Value;
use subsim::report::record::num;

/// Runs the comparison campaign into a fresh folder: (folder, report page, its HTML).
fn run(name: &str) -> (Scratch, PathBuf, String) {
    let out = scratch(name);
    let o = run_into(&root().join("tests/campaigns/localise.yaml"), &out, &[]);
    // The tight heading band fails: a failed comparison fails the campaign.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let page = out.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    (out, page, html)
}

/// The text between `open` (from its end) and the next `close`, after `from`.
fn between<'h>(html: &'h str, from: usize, open: &str, close: &str) -> Option<(&'h str, usize)> {
    let start = from + html[from..].find(open)? + open.len();
    let end = start + html[start..].find(close)?;
    Some((&html[start..end], end))
}

/// The texts of every `<td class="class">` inside `block`, in order.
fn cells<'h>(block: &'h str, class: &str) -> Vec<&'h str> {
    let open = format!("<td class=\"{class}\">");
    let mut out = Vec::new();
    let mut at = 0;
    while let Some((text, end)) = between(block, at, &open, "</td>") {
        out.push(text);
        at = end;
    }
    out
}

/// The candidate's name as the ranking writes it.
fn candidate_name(c: &Value) -> String {
    let v = &c["variant"];
    match v["kind"].as_str().unwrap() {
        "scale_coefficient" => format!("{} (scaled)", v["key"].as_str().unwrap()),
        "cross_flow_off" => "cross-flow off".into(),
        "vortex_off" => "vortex off".into(),
        other => other.into(),
    }
}

#[test]
fn the_localisation_ranking_lists_every_candidate_by_the_share_it_explains() {
    let (out, _, html) = run("cmp-ranking");
    let r = results(&out);
    let case = case(&r, "turning-circle");
    let mut candidates = case["localisation"]["candidates"]
        .as_array()
        .unwrap()
        .clone();
    assert!(candidates.len() >= 4, "two coefficients and two switches");
    // Largest share explained first; a stable sort keeps ties in the recorded order.
    candidates.sort_by(|a, b| {
        let e = |c: &Value| c["explained"].as_f64().unwrap_or(f64::NEG_INFINITY);
        e(b).total_cmp(&e(a))
    });
    let (table, _) = between(&html, 0, "<table class=\"localisation\">", "</table>")
        .expect("a localisation table");
    let names = cells(table, "candidate");
    let expected: Vec<String> = candidates.iter().map(candidate_name).collect();
    assert_eq!(names, expected);
    // The rank, the runs and the share explained of each row, as results.json has them.
    let nums = cells(table, "num");
    assert_eq!(nums.len(), 5 * candidates.len(), "{nums:?}");
    for (i, c) in candidates.iter().enumerate() {
        let row = &nums[5 * i..5 * i + 5];
        assert_eq!(row[0], (i + 1).to_string());
        let factor = c["best_factor"].as_f64().map_or("-".to_string(), num);
        assert!(row[1].starts_with(&factor), "{row:?}");
        let explained = c["explained"].as_f64().unwrap();
        if explained >= 0.0 {
            assert_eq!(row[2], format!("{} %", num(100.0 * explained)));
        } else {
            assert!(row[2].starts_with("none (residual "), "{row:?}");
        }
        let residual = num(c["residual"].as_f64().unwrap());
        assert!(row[3].starts_with(&residual), "{row:?}");
        assert_eq!(row[4], c["runs"].to_string());
    }
    // Only the localised case has a ranking.
    assert_eq!(html.matches("<table class=\"localisation\">").count(), 1);
}

/// |error| / tolerance of a channel with a band, or of a metric.
fn shares(case: &Value) -> Vec<(String, f64)> {
    let cmp = &case["comparison"];
    let mut out = Vec::new();
    for ch in cmp["channels"].as_array().unwrap() {
        if ch["tolerance"]["kind"] == "band" {
            let share =
                ch["max_abs_error"].as_f64().unwrap() / ch["tolerance"]["abs"].as_f64().unwrap();
            out.push((ch["channel"].as_str().unwrap().to_string(), share));
        }
    }
    for m in cmp["metrics"].as_array().into_iter().flatten() {
        let share = m["error"].as_f64().unwrap().abs() / m["tolerance"].as_f64().unwrap();
        out.push((m["name"].as_str().unwrap().to_string(), share));
    }
    out
}

#[test]
fn the_cover_counts_the_compared_cases_and_names_the_worst_share_of_a_tolerance() {
    let (out, _, html) = run("cmp-cover");
    let r = results(&out);
    let compared: Vec<&Value> = r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["comparison"].is_object())
        .collect();
    let within = compared
        .iter()
        .filter(|c| c["comparison"]["pass"] == true)
        .count();
    assert_eq!((compared.len(), within), (2, 1));
    let mut worst: Option<(String, String, f64)> = None;
    for c in &compared {
        for (what, share) in shares(c) {
            if worst.as_ref().is_none_or(|w| share > w.2) {
                worst = Some((c["id"].as_str().unwrap().to_string(), what, share));
            }
        }
    }
    let (case, what, share) = worst.expect("a share");
    assert!(share > 1.0, "the tight band fails: {share}");
    let cover = &html[..html.find("</section>").unwrap()];
    let (line, _) = between(cover, 0, "<span class=\"reference-text\">", "</span>")
        .expect("a reference line on the cover");
    assert_eq!(
        line,
        format!(
            "2 cases compared, 1 within tolerance; worst: {case} {what}, {} of its tolerance.",
            num(share)
        )
    );
    assert!(cover.contains("<a href=\"#comparisons\">Reference comparison</a>"));
    assert!(html.contains("<section id=\"comparisons\""));
}

#[test]
fn a_campaign_without_references_has_no_reference_line_on_the_cover() {
    let dir = scratch("cmp-none");
    let campaign = dir.join("plain.yaml");
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    std::fs::write(
        &campaign,
        format!(
            "vessel: {}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{speed_kn: 5, rudder_deg: -20, duration_s: 60}}\n",
            vessel.display()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let o = run_into(&campaign, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(!html.contains("<p class=\"reference-summary"));
    assert!(!html.contains("<section id=\"comparisons\""));
}

#[test]
fn the_turning_circle_is_drawn_over_the_reference_track_with_the_distance_between_them() {
    let (out, _, html) = run("cmp-track");
    let svg = svg_figures(&html, "turning-circle: track against the reference")
        .first()
        .copied()
        .expect("a track overlay of the localised turning circle");
    assert!(svg.contains(">subsim</text>") && svg.contains(">reference</text>"));
    // Two long polylines: subsim's track and the reference's, with different strokes.
    let tracks: Vec<&str> = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("class=\"series\""))
        .filter(|l| l.matches(',').count() > 100)
        .collect();
    assert_eq!(tracks.len(), 2, "{svg}");
    assert_ne!(
        tracks[0].contains("stroke-dasharray"),
        tracks[1].contains("stroke-dasharray"),
        "the coinciding tracks are stroked differently"
    );
    // The largest distance lies between the larger of the x0 and y0 errors and their hypotenuse.
    let r = results(&out);
    let case = case(&r, "turning-circle");
    let err = |name: &str| {
        case["comparison"]["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["channel"] == name)
            .and_then(|c| c["max_abs_error"].as_f64())
            .unwrap()
    };
    let (ex, ey) = (err("x0_m"), err("y0_m"));
    let tail = "largest distance between the tracks ";
    let at = html.find(tail).expect("the distance in the caption") + tail.len();
    let (d, _) = html[at..].split_once(" m").unwrap();
    let d: f64 = d.parse().unwrap();
    assert!(
        d >= 0.999 * ex.max(ey) && d <= 1.001 * ex.hypot(ey),
        "{d} against {ex}, {ey}"
    );
    // The tight case compares only the heading: its reference still has the position, so it
    // gets a track too; no note says a position is missing.
    assert!(!svg_figures(&html, "turning-circle-tight: track against the reference").is_empty());
    assert!(!html.contains("no track overlay"));
}

#[test]
fn no_text_box_of_the_comparison_figures_overlaps_a_plotted_line() {
    if chromium_bin().is_none() {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium)");
        return;
    }
    let (out, page, html) = run("cmp-overlap");
    // The comparison section alone, so that the count below is of its figures.
    let start = html.find("<section id=\"comparisons\"").unwrap();
    let end = start + html[start..].find("</section>").unwrap() + "</section>".len();
    let page_head = &html[..html.find("<body").unwrap()];
    let section = format!("{page_head}<body>{}\n</body></html>", &html[start..end]);
    let p = probe(&section, &page, &out);
    let body = &p.body;
    println!("{body}");
    let figures = html[start..end].matches("<figure>").count();
    assert_eq!(
        p.figures, figures,
        "every comparison figure measured: {body}"
    );
    assert!(
        figures >= 2 + 4 * 2 + 2,
        "two tracks, four channels with errors, one more: {body}"
    );
    assert!(p.texts >= 5 * figures, "{body}");
    assert_eq!(p.measured.len(), figures, "{body}");
    assert_eq!(p.measured("track against the reference").len(), 2, "{body}");
    let overlaps = &p.overlaps;
    assert!(
        overlaps.is_empty(),
        "text over a plotted line:\n{}",
        overlaps.join("\n")
    );
}
