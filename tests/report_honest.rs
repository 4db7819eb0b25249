//! Honest values (issue 11): a metric of a run that ended early (surfaced, depth limit) is a
//! bound or not reached, never an exact value. The campaign `tests/campaigns/honest.yaml` has
//! the nightly's 12 kn stern-plane jam from 150 m and from 250 m (the latter reaches the depth
//! limit at 30 s, so its 50 m looked better than the 76 m from 150 m) and a hydroplane jam that
//! surfaces. The checks read results.json, junit.xml, the summary and report.html, and (with
//! headless Chromium) the rendered page: a bound marker for exactly the bound values, and no
//! sweep line through a bound point (geometry from the SVG).
//!
//! The Chromium check needs the Debian package `chromium`; without it, it prints a skip line.

mod common;

use std::collections::BTreeSet;

use common::{Scratch, case, chromium, chromium_bin, results, root, run_into, scratch, verdict};
use serde_json::Value;

/// Runs the honest-values campaign into a fresh folder: (folder, exit code, the summary it
/// printed on standard error).
fn run_honest(name: &str) -> (Scratch, i32, String) {
    let out = scratch(name);
    let o = run_into(&root().join("tests/campaigns/honest.yaml"), &out, &[]);
    let code = o.status.code().expect("an exit code");
    (out, code, common::stderr(&o))
}

/// (case id, requirement id, bound) of every verdict results.json records as a bound.
fn bound_verdicts(r: &Value) -> BTreeSet<(String, String, String)> {
    let mut out = BTreeSet::new();
    for c in r["cases"].as_array().unwrap() {
        for v in c["verdicts"].as_array().unwrap() {
            if let Some(b) = v["bound"].as_str() {
                let id = |x: &Value| x.as_str().unwrap().to_string();
                out.insert((id(&c["id"]), id(&v["id"]), b.to_string()));
            }
        }
    }
    out
}

const DEEP: &str = "stern-plane-jam-speed_kn=12-depth_m=250";
const SHALLOWER: &str = "stern-plane-jam-speed_kn=12-depth_m=150";

#[test]
fn the_jam_that_reached_the_depth_limit_is_a_bound_and_does_not_pass_on_it() {
    let (out, code, summary) = run_honest("honest-values");
    assert_eq!(code, 1, "{summary}");
    let r = results(&out);

    // 12 kn from 250 m stops at the depth limit at 30 s: at least 50 m, which passes `<= 60 m`
    // only if the rest of the run adds nothing: undecided, not passed.
    let deep = case(&r, DEEP);
    assert_eq!(deep["outcome"]["kind"], "depth_limit");
    let t = deep["outcome"]["t"].as_f64().unwrap();
    assert!((29.0..31.0).contains(&t), "{t}");
    let depth = verdict(deep, "REQ-H-DEPTH");
    let x = depth["value"].as_f64().unwrap();
    assert!(
        x > 49.0 && x <= 60.0,
        "{x}: below the limit on the shortened run"
    );
    assert_eq!(depth["bound"], "lower");
    assert_eq!(depth["status"], "not_reached");
    assert_eq!(depth["ended"]["kind"], "depth_limit");
    let note = depth["note"].as_str().unwrap();
    assert!(note.starts_with("≥ 50 m, depth limit at 30.04 s"), "{note}");
    assert_eq!(deep["bounds"]["max_depth_change_m"], "lower");
    assert_eq!(deep["bounds"]["min_depth_m"], "upper");
    assert_eq!(deep["bounds"]["final_depth_m"], "not_reached");
    // a lower bound on `>= 10 deg` at or above it passes whatever the rest of the run
    let pitch = verdict(deep, "REQ-H-PITCH");
    assert_eq!(
        (&pitch["bound"], &pitch["status"]),
        (&"lower".into(), &"pass".into())
    );
    // a final value of a run that stopped is not reached, and says why
    let last = verdict(deep, "REQ-H-FINAL");
    assert_eq!(
        (&last["status"], &last["value"]),
        (&"not_reached".into(), &Value::Null)
    );
    assert_eq!(last["note"], "not reached: depth limit at 30.04 s");

    // 12 kn from 150 m completed: exact, failed, no bound keys at all
    let shallower = case(&r, SHALLOWER);
    assert_eq!(shallower["outcome"]["kind"], "completed");
    assert!(shallower.get("bounds").is_none());
    let v = verdict(shallower, "REQ-H-DEPTH");
    assert!(v.get("bound").is_none() && v.get("ended").is_none(), "{v}");
    assert_eq!(v["status"], "fail");
    assert!(
        v["value"].as_f64().unwrap() > x,
        "the deeper start only looked better"
    );

    // the surfaced boat's shallowest point is at most the surface limit: misses `>= 20 m`
    let surfaced = case(&r, "hydroplane-jam");
    assert_eq!(surfaced["outcome"]["kind"], "surfaced");
    let shallow = verdict(surfaced, "REQ-H-SHALLOW");
    assert_eq!(
        (&shallow["bound"], &shallow["status"]),
        (&"upper".into(), &"fail".into())
    );
    assert!(
        shallow["note"]
            .as_str()
            .unwrap()
            .contains("whatever the rest of the run")
    );

    // the totals count the undecided bound as not reached
    assert!(r["totals"]["verdicts_not_reached"].as_u64().unwrap() >= 2);

    // the terminal summary and JUnit say bound and why
    assert!(
        summary.contains("REQ-H-DEPTH: value ≥ 50 m, depth limit at 30.04 s"),
        "{summary}"
    );
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(
        junit.contains("metric max_depth_change_m: ≥ 50 m"),
        "{junit}"
    );

    // the report's requirement row carries the marker and the early end
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let row = requirement_row(&html, DEEP, "REQ-H-DEPTH");
    assert!(row.contains("bound bound-lower"), "{row}");
    assert!(row.contains("≥ 50 m"), "{row}");
    assert!(
        row.contains("<span class=\"ended\">depth limit at 30.04 s</span>"),
        "{row}"
    );
    let row = requirement_row(&html, SHALLOWER, "REQ-H-DEPTH");
    assert!(!row.contains("bound"), "{row}");
}

/// The requirement-table row of `case` and requirement `id` in the report's HTML.
fn requirement_row<'h>(html: &'h str, case: &str, id: &str) -> &'h str {
    let table = &html[html
        .find("id=\"requirement-table\"")
        .expect("requirement table")..];
    let table = &table[..table.find("</table>").unwrap()];
    table
        .split("<tr")
        .find(|row| {
            row.contains(&format!(">{case}</a>")) && row.contains(&format!("<td>{id}</td>"))
        })
        .unwrap_or_else(|| panic!("no row {case} {id}"))
}

/// The points of every `<polyline>` of an SVG.
fn polylines(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| {
            let pts = p.split("points=\"").nth(1)?.split('"').next()?;
            Some(
                pts.split_whitespace()
                    .filter_map(|xy| {
                        let (x, y) = xy.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect(),
            )
        })
        .collect()
}

/// The distance from `p` to the segment `a`-`b` [px].
fn distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let s = if len2 == 0.0 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    ((p.0 - a.0 - s * dx).powi(2) + (p.1 - a.1 - s * dy).powi(2)).sqrt()
}

/// The inline SVG of the figure whose title is `title`.
fn figure_svg<'h>(dom: &'h str, title: &str) -> &'h str {
    let at = dom
        .find(title)
        .unwrap_or_else(|| panic!("no figure {title}"));
    let start = dom[..at].rfind("<svg").expect("an inline svg");
    let end = at + dom[at..].find("</svg>").expect("the svg's end");
    &dom[start..end]
}

#[test]
fn chromium_shows_a_marker_for_exactly_the_bound_values_and_no_sweep_line_through_them() {
    if chromium_bin().is_none() {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium)");
        return;
    }
    let (out, code, summary) = run_honest("honest-browser");
    assert_eq!(code, 1, "{summary}");
    let r = results(&out);
    let bounds = bound_verdicts(&r);
    assert!(bounds.len() >= 3, "{bounds:?}");
    let o = chromium(&out.join("report.html"), &["--dump-dom"], &out);
    let dom = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(dom.contains("id=\"requirement-table\""), "no DOM dumped");

    // The requirement table marks exactly the bound values, each with its symbol.
    let table = &dom[dom.find("id=\"requirement-table\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    let mut marked = BTreeSet::new();
    for row in table.split("<tr").skip(1) {
        let Some(at) = row
            .find("bound bound-lower")
            .or_else(|| row.find("bound bound-upper"))
        else {
            continue;
        };
        let bound = if row[at..].starts_with("bound bound-lower") {
            "lower"
        } else {
            "upper"
        };
        let cell = &row[row[..at].rfind("<td").unwrap()..];
        let text = &cell[cell.find('>').unwrap() + 1..];
        let symbol = if bound == "lower" { "≥ " } else { "≤ " };
        assert!(text.starts_with(symbol), "{bound}: {text}");
        let a_end = row.find("</a>").expect("a case link");
        let case = &row[row[..a_end].rfind('>').unwrap() + 1..a_end];
        let id = row
            .split("<td>")
            .nth(1)
            .unwrap()
            .split("</td>")
            .next()
            .unwrap();
        marked.insert((case.to_string(), id.to_string(), bound.to_string()));
    }
    assert_eq!(marked, bounds);

    // The sweep plot of the depth change: one open triangle (a closed three-cornered
    // polyline) per bound value of the requirement, and no other line comes within 3 px of
    // its centre, the bound point.
    let svg = figure_svg(
        &dom,
        "stern-plane-jam: REQ-H-DEPTH max_depth_change_m against speed [kn]",
    );
    let lines = polylines(svg);
    let is_triangle = |l: &Vec<(f64, f64)>| l.len() == 4 && l[0] == l[3];
    let centres: Vec<(f64, f64)> = lines
        .iter()
        .filter(|l| is_triangle(l))
        .map(|l| {
            (
                (l[0].0 + l[1].0 + l[2].0) / 3.0,
                (l[0].1 + l[1].1 + l[2].1) / 3.0,
            )
        })
        .collect();
    let expected = bounds.iter().filter(|b| b.1 == "REQ-H-DEPTH").count();
    assert_eq!(centres.len(), expected, "{centres:?}");
    for c in centres {
        for l in lines.iter().filter(|l| !is_triangle(l)) {
            for w in l.windows(2) {
                let d = distance(c, w[0], w[1]);
                assert!(
                    d >= 3.0,
                    "a line passes {d} px from the bound at {c:?}: {l:?}"
                );
            }
        }
    }
}
