//! The design-iteration section of the report on a real iteration: a small campaign runs on
//! the repository's vessel, then on a copy with the rudder derivatives Y_dr and N_dr scaled by
//! 0.8, and the second run is rendered with `--baseline` the first. The report must list the
//! changed coefficients with their old and new values, rank the tactical-diameter margin change
//! first, and show no relative change of a value near zero; headless Chromium must show the
//! coefficient diff on screen and in print (skipped, with a message, when Chromium is not
//! installed).

mod common;

use std::path::{Path, PathBuf};

use common::{
    chromium, chromium_bin, find_tool, run_into, stderr, subsim, tempdir, vessel_variant,
};
use serde_json::Value;

/// The campaign of both runs; only the vessel differs.
fn campaign(dir: &Path, name: &str, vessel: &Path) -> PathBuf {
    let text = format!(
        r#"name: iteration
vessel: {}
defaults: {{depth_m: 150, duration_s: 300}}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {{speed_kn: [4, 8], rudder_deg: [-35, 20]}}
    requirements:
      - {{id: REQ-TD, metric: tactical_diameter_m, limit: "<= 5 L"}}
      - {{id: REQ-AD, metric: advance_m, limit: "<= 4.5 L"}}
"#,
        vessel.display()
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs the baseline and the variant (rudder derivatives x 0.8) into `dir/old` and `dir/new`,
/// the variant with `--baseline dir/old`; returns the folders and the variant run's output.
fn iteration(dir: &Path) -> (PathBuf, PathBuf, std::process::Output) {
    let v0 = vessel_variant(dir, "v0.yaml", &[]);
    let v1 = vessel_variant(dir, "v1.yaml", &[("Y_dr", 0.8), ("N_dr", 0.8)]);
    let (old, new) = (dir.join("old"), dir.join("new"));
    let o = run_into(&campaign(dir, "c0.yaml", &v0), &old, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run_into(
        &campaign(dir, "c1.yaml", &v1),
        &new,
        &["--baseline", old.to_str().unwrap()],
    );
    assert!(new.join("report.html").exists(), "{}", stderr(&o));
    (old, new, o)
}

/// The part of `html` from the element with id `id` to the end of its table.
fn table<'h>(html: &'h str, id: &str) -> &'h str {
    let at = html
        .find(&format!("id=\"{id}\""))
        .unwrap_or_else(|| panic!("no #{id}"));
    let rest = &html[at..];
    &rest[..rest.find("</table>").unwrap()]
}

/// The text of the cells of each body row of a table's HTML.
fn rows(table: &str) -> Vec<Vec<String>> {
    common::body_rows(table)
        .into_iter()
        .map(|row| row.into_iter().map(|(text, _)| text).collect())
        .collect()
}

/// The value of a coefficient in a run's results.json.
fn coefficient(results: &Value, key: &str) -> f64 {
    results["vessel_summary"]["coefficients"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["key"] == key)
        .unwrap()["value"]
        .as_f64()
        .unwrap()
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

/// A number as the report writes it (4 significant digits), for comparison.
fn people(x: f64) -> String {
    subsim::campaign::record::people(x)
}

/// A cell `12.5 m` or `not reached` as a number.
fn number(cell: &str) -> Option<f64> {
    cell.split_whitespace().next()?.parse().ok()
}

#[test]
fn a_changed_vessel_file_shows_its_coefficients_and_the_margins_it_moved() {
    let dir = tempdir("baseline-iteration");
    let (old, new, out) = iteration(&dir);
    let html = std::fs::read_to_string(new.join("report.html")).unwrap();
    let (r0, r1) = (results(&old), results(&new));

    // The coefficient diff: exactly the two scaled derivatives, with old and new values and
    // -20 %.
    let vessel = rows(table(&html, "vessel-diff"));
    assert_eq!(vessel.len(), 2, "{vessel:?}");
    for (row, key) in vessel.iter().zip(["Y_dr", "N_dr"]) {
        let (a, b) = (coefficient(&r0, key), coefficient(&r1, key));
        assert_eq!(
            row,
            &[key.to_string(), people(a), people(b), "-20 %".to_string()]
        );
    }
    // The trace figures draw the baseline run faintly behind (the same case ids ran in both
    // folders, with traces), and only with a baseline.
    let faint = html.matches("class=\"faint\"").count();
    assert!(faint >= 4, "faint baseline curves: {faint}");
    assert!(html.contains("Faint: the baseline run."));
    let plain = std::fs::read_to_string(old.join("report.html")).unwrap();
    assert_eq!(plain.matches("class=\"faint\"").count(), 0);
    // results.json records every coefficient: the two are all that changed, and no note says
    // that other values may have changed too.
    assert!(!html.contains("may have changed too"));
    // Only the vessel changed: no requirement, manoeuvre or case setting is listed.
    for id in ["requirement-diff", "settings-diff"] {
        assert!(!html.contains(&format!("id=\"{id}\"")), "#{id} listed");
    }

    // The tactical diameter grew in every turn: its margin change leads, per requirement and
    // per case, and every turn is worse.
    let by_requirement = rows(table(&html, "margin-rollup"));
    assert!(
        by_requirement[0][0].starts_with("REQ-TD"),
        "{by_requirement:?}"
    );
    assert!(
        by_requirement[0][6].starts_with("4 / 0 / 4"),
        "{by_requirement:?}"
    );
    let by_case = rows(table(&html, "margin-cases"));
    assert!(by_case[0][1].starts_with("REQ-TD"), "{by_case:?}");
    // Each row: change / limit = (new margin - old margin) / 310 m (5 L).
    for row in &by_case {
        let (a, b) = (number(&row[2]).unwrap(), number(&row[3]).unwrap());
        let limit = if row[1].starts_with("REQ-TD") {
            310.0
        } else {
            279.0
        };
        let f = number(row[5].trim_end_matches(" %")).unwrap() / 100.0;
        assert!(((b - a) / limit - f).abs() < 1e-3, "{row:?}");
    }
    let fractions: Vec<f64> = by_case
        .iter()
        .map(|r| number(&r[5]).unwrap().abs())
        .collect();
    assert!(fractions.windows(2).all(|w| w[0] >= w[1]), "{fractions:?}");

    // No relative change of a value near zero: a percentage only where the baseline value is
    // at least a tenth of the metric's scale (its largest |value| in either run, at least
    // the floor of its unit), checked against results.json.
    let deltas = &html[html.find("<h3>Metric deltas").unwrap()..];
    let deltas = &deltas[deltas.find("<table").unwrap()..];
    let deltas = rows(&deltas[..deltas.find("</table>").unwrap()]);
    assert!(deltas.len() > 10, "{deltas:?}");
    let floor = |metric: &str| -> f64 {
        let ends = |s: &[&str]| s.iter().any(|s| metric.ends_with(s));
        if ends(&["_m3"]) {
            0.01
        } else if ends(&["_kn", "_mps", "_pct"]) {
            0.1
        } else if ends(&["_m", "_deg", "_s", "_rpm", "_knm", "_kg"]) {
            1.0
        } else {
            0.0
        }
    };
    let scale = |metric: &str| {
        [&r0, &r1]
            .iter()
            .flat_map(|r| r["cases"].as_array().unwrap())
            .filter_map(|c| c["metrics"][metric].as_f64())
            .fold(floor(metric), |s, x| s.max(x.abs()))
    };
    let mut percents = 0;
    for row in &deltas {
        if row[5].ends_with('%') {
            percents += 1;
            let old = number(&row[2]).unwrap();
            let s = scale(&row[1]);
            assert!(
                old.abs() >= 0.0999 * s,
                "near-zero {old} of {s} as %: {row:?}"
            );
        } else {
            assert!(matches!(row[5].as_str(), "near 0" | "-"), "{row:?}");
        }
    }
    assert!(percents > 0);
    // The tactical diameter, which grew in every turn, is among the listed deltas with its
    // relative change.
    let td: Vec<&Vec<String>> = deltas
        .iter()
        .filter(|r| r[1] == "tactical_diameter_m")
        .collect();
    assert!(!td.is_empty(), "{deltas:?}");
    for row in td {
        let (a, b) = (number(&row[2]).unwrap(), number(&row[3]).unwrap());
        let relative = number(&row[5]).unwrap() / 100.0;
        assert!(
            relative > 0.05 && ((b - a) / a - relative).abs() < 1e-3,
            "{row:?}"
        );
    }

    // The terminal names no outcome change (every turn completed in both runs) and the
    // report of the folder renders the same section again.
    assert!(
        !stderr(&out).contains("outcome changed"),
        "{}",
        stderr(&out)
    );
    let o = subsim(&[
        "report",
        new.to_str().unwrap(),
        "--baseline",
        old.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let again = std::fs::read_to_string(new.join("report.html")).unwrap();
    assert_eq!(table(&again, "vessel-diff"), table(&html, "vessel-diff"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn chromium_shows_and_prints_the_coefficient_diff() {
    if chromium_bin().is_none() {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium poppler-utils)");
        return;
    }
    let dir = tempdir("baseline-chromium");
    let (old, new, _) = iteration(&dir);
    let (r0, r1) = (results(&old), results(&new));
    let html = std::fs::read_to_string(new.join("report.html")).unwrap();

    // On screen: the page with a probe appended that reads, after layout, the rendered text of
    // the coefficient diff and whether the table is visible and fits the page.
    let probe = r#"<script>
(function () {
  var t = document.getElementById("vessel-diff");
  var main = document.querySelector("main").getBoundingClientRect();
  var box = t.getBoundingClientRect();
  var rows = Array.prototype.map.call(t.tBodies[0].rows, function (r) {
    return Array.prototype.map.call(r.cells, function (c) { return c.innerText.trim(); }).join("|");
  });
  var pre = document.createElement("pre");
  pre.id = "probe";
  pre.textContent = JSON.stringify({
    visible: box.width > 0 && box.height > 0 && getComputedStyle(t).visibility === "visible",
    fits: box.left >= main.left - 0.5 && box.right <= main.right + 0.5 && t.scrollWidth <= t.clientWidth + 1,
    rows: rows
  });
  document.body.appendChild(pre);
})();
</script>"#;
    let page = dir.join("probed.html");
    std::fs::write(&page, html.replace("</body>", &format!("{probe}</body>"))).unwrap();
    let dom = chromium(&page, &["--dump-dom", "--window-size=1280,2000"], &dir);
    let dom = String::from_utf8_lossy(&dom.stdout).into_owned();
    let at = dom.find("<pre id=\"probe\">").expect("the probe ran") + 16;
    let json = &dom[at..at + dom[at..].find("</pre>").unwrap()];
    let probe: Value = serde_json::from_str(&json.replace("&quot;", "\"")).unwrap();
    assert_eq!(probe["visible"], true, "{probe}");
    assert_eq!(probe["fits"], true, "{probe}");
    let expected: Vec<String> = ["Y_dr", "N_dr"]
        .iter()
        .map(|k| {
            format!(
                "{k}|{}|{}|-20 %",
                people(coefficient(&r0, k)),
                people(coefficient(&r1, k))
            )
        })
        .collect();
    assert_eq!(probe["rows"], serde_json::json!(expected), "{probe}");

    // In print: the A4 PDF carries the diff rows as text.
    let Some(pdftotext) = find_tool(&["pdftotext"]) else {
        println!("SKIPPED: the PDF check needs poppler-utils (pdftotext)");
        return;
    };
    let pdf = dir.join("report.pdf");
    let o = chromium(
        &new.join("report.html"),
        &[&format!("--print-to-pdf={}", pdf.display())],
        &dir,
    );
    assert!(pdf.exists(), "{}", stderr(&o));
    let text = std::process::Command::new(pdftotext)
        .args(["-layout"])
        .arg(&pdf)
        .arg("-")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    for k in ["Y_dr", "N_dr"] {
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{k} ")))
            .unwrap_or_else(|| panic!("no {k} row in the PDF"));
        let cells: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(
            cells,
            [
                k,
                &people(coefficient(&r0, k)),
                &people(coefficient(&r1, k)),
                "-20",
                "%"
            ],
            "{line}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_turn_that_now_surfaces_is_an_outcome_change_in_the_terminal_and_the_report() {
    // From 50 m the 8 kn, 20 deg turn rises about 29 m; with the weaker rudder about 42 m, past
    // the 10 m surface limit.
    let dir = tempdir("baseline-outcome");
    let case = |name: &str, vessel: &Path| {
        let text = format!(
            "name: shallow\nvessel: {}\ndefaults: {{depth_m: 50, duration_s: 300}}\nmanoeuvres:\n  - name: shallow-turn\n    kind: turning_circle\n    with: {{speed_kn: 8, rudder_deg: 20}}\n    requirements:\n      - {{id: REQ-TD, metric: tactical_diameter_m, limit: \"<= 5 L\"}}\n",
            vessel.display()
        );
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let v0 = vessel_variant(&dir, "v0.yaml", &[]);
    let v1 = vessel_variant(&dir, "v1.yaml", &[("Y_dr", 0.8), ("N_dr", 0.8)]);
    let (old, new) = (dir.join("old"), dir.join("new"));
    let o = run_into(&case("c0.yaml", &v0), &old, &[]);
    assert!(
        stderr(&o).contains("shallow-turn: pass (completed)"),
        "{}",
        stderr(&o)
    );
    let o = run_into(
        &case("c1.yaml", &v1),
        &new,
        &["--baseline", old.to_str().unwrap()],
    );
    let err = stderr(&o);
    let line = err
        .lines()
        .find(|l| l.starts_with("outcome changed: "))
        .unwrap_or_else(|| panic!("no outcome change printed: {err}"));
    assert!(
        line.starts_with("outcome changed: shallow-turn: completed -> surfaced at t = "),
        "{line}"
    );
    let html = std::fs::read_to_string(new.join("report.html")).unwrap();
    let outcomes = rows(table(&html, "outcome-table"));
    assert_eq!(outcomes.len(), 1, "{outcomes:?}");
    assert_eq!(outcomes[0][0], "shallow-turn");
    assert_eq!(outcomes[0][1], "completed");
    assert!(
        outcomes[0][2].starts_with("surfaced at t = ")
            && outcomes[0][2].ends_with("(completed -> surfaced)"),
        "{outcomes:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
