//! Durations of runs that ended early (issue 11, honest values): a time from a start event to a
//! later one that the run did not reach is at least the time since the start. The campaign
//! `tests/campaigns/bounds.yaml` jams the stern planes at 12 kn from 150 m (the depth rate is
//! arrested after the counter manoeuvre) and from 250 m (the run reaches the depth limit first),
//! then the same campaign runs on a vessel variant with the stern-plane derivatives 10 % larger,
//! rendered with `--baseline` the first run and `--history` it: results.json, the baseline's
//! margin tables and the trend table must show the 250 m margins as bounds.

mod common;

use std::path::{Path, PathBuf};

use common::{case, results, root, run_into, scratch, stderr, subsim, verdict, vessel_variant};
use serde_json::Value;

const DEEP: &str = "stern-plane-jam-depth_m=250";
const SHALLOW: &str = "stern-plane-jam-depth_m=150";

/// The bounds campaign with its vessel line pointing at `vessel`, written into `dir`.
fn campaign_on(dir: &Path, name: &str, vessel: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tests/campaigns/bounds.yaml")).unwrap();
    let text = text.replace(
        "vessel: ../../coefficients/flipper_topolino.yaml",
        &format!("vessel: {}", vessel.display()),
    );
    assert!(text.contains(&vessel.display().to_string()));
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_time_to_arrest_cut_by_the_depth_limit_is_at_least_the_time_since_the_counter_manoeuvre() {
    let out = scratch("bounds-results");
    let o = run_into(&root().join("tests/campaigns/bounds.yaml"), &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let r = results(&out);

    let deep = case(&r, DEEP);
    assert_eq!(deep["outcome"]["kind"], "depth_limit");
    let t_end = deep["outcome"]["t"].as_f64().unwrap();
    let t_counter = deep["metrics"]["counter_manoeuvre_at_s"].as_f64().unwrap();
    assert!(
        t_counter < t_end,
        "the counter manoeuvre came before the end"
    );
    // the metric itself stays not reached; the verdicts judge its bound
    assert!(deep["metrics"]["time_to_arrest_depth_rate_s"].is_null());
    assert!(deep["metrics"]["depth_rate_arrested_at_s"].is_null());
    let expected = t_end - t_counter;
    for (id, status) in [
        ("REQ-B-FAST", "fail"),
        ("REQ-B-SLOW", "not_reached"),
        ("REQ-B-NOT-ABRUPT", "pass"),
    ] {
        let v = verdict(deep, id);
        assert_eq!(v["status"], status, "{id}: {v}");
        assert_eq!(v["bound"], "lower", "{id}");
        assert_eq!(v["ended"]["kind"], "depth_limit", "{id}");
        let x = v["value"].as_f64().unwrap();
        assert!((x - expected).abs() < 1e-9, "{id}: {x} against {expected}");
        let note = v["note"].as_str().unwrap();
        assert!(note.starts_with('≥'), "{id}: {note}");
        assert!(note.contains("(from 11 s)"), "{id}: {note}");
    }
    assert!(
        verdict(deep, "REQ-B-FAST")["note"]
            .as_str()
            .unwrap()
            .contains("whatever the rest of the run")
    );

    // From 150 m the arrest happened: exact, no bound.
    let shallow = case(&r, SHALLOW);
    assert_eq!(shallow["outcome"]["kind"], "completed");
    let exact = shallow["metrics"]["time_to_arrest_depth_rate_s"]
        .as_f64()
        .unwrap();
    for id in ["REQ-B-FAST", "REQ-B-SLOW", "REQ-B-NOT-ABRUPT"] {
        let v = verdict(shallow, id);
        assert!(v["bound"].is_null(), "{id}");
        assert_eq!(v["value"].as_f64(), Some(exact), "{id}");
    }

    // The terminal names the bound of the failed verdict.
    let summary = stderr(&o);
    assert!(
        summary
            .lines()
            .any(|l| l.contains("REQ-B-FAST") && l.contains("≥")),
        "{summary}"
    );
}

/// The body rows of the table with id `id` in `html`, each the text of its cells (tags
/// dropped) and the class attribute of each cell.
fn rows(html: &str, id: &str) -> Vec<Vec<(String, String)>> {
    let at = html
        .find(&format!("id=\"{id}\""))
        .unwrap_or_else(|| panic!("no #{id}"));
    let table = &html[at..];
    let table = &table[..table.find("</table>").unwrap()];
    common::body_rows(table)
}

/// The number after the bound symbol of `text` (`≤ -3.317 s`).
fn bound_number(text: &str, symbol: char) -> f64 {
    let rest = text
        .strip_prefix(symbol)
        .unwrap_or_else(|| panic!("{text:?} does not start with {symbol}"));
    rest.split_whitespace()
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no number in {text:?}"))
}

#[test]
fn the_baseline_and_history_tables_show_bound_margins_as_bounds() {
    let dir = scratch("bounds-baseline");
    let v0 = vessel_variant(&dir, "v0.yaml", &[]);
    let v1 = vessel_variant(
        &dir,
        "v1.yaml",
        &[
            ("Z_ds", 1.1),
            ("Z_ds_eta", 1.1),
            ("M_ds", 1.1),
            ("M_ds_eta", 1.1),
        ],
    );
    let (old, new) = (dir.join("old"), dir.join("new"));
    let o = run_into(&campaign_on(&dir, "c0.yaml", &v0), &old, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = run_into(
        &campaign_on(&dir, "c1.yaml", &v1),
        &new,
        &["--baseline", old.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let (r0, r1) = (results(&old), results(&new));
    for r in [&r0, &r1] {
        assert_eq!(case(r, DEEP)["outcome"]["kind"], "depth_limit");
    }
    let margin = |r: &Value, c: &str, id: &str| {
        verdict(case(r, c), id)["margin"]
            .as_f64()
            .unwrap_or_else(|| panic!("{c} {id}: no margin"))
    };
    let html = std::fs::read_to_string(new.join("report.html")).unwrap();

    // Per case: the 250 m margins are bounds (at most: a lower bound on `<= 15 s`), the change
    // reads `bound` and comes after the exact change of the 150 m case.
    let cases = rows(&html, "margin-cases");
    let fast: Vec<&Vec<(String, String)>> = cases
        .iter()
        .filter(|r| r[1].0.starts_with("REQ-B-FAST"))
        .collect();
    assert_eq!(fast.len(), 2, "{cases:?}");
    let at = |case: &str| {
        cases
            .iter()
            .position(|r| r[0].0 == case && r[1].0.starts_with("REQ-B-FAST"))
    };
    assert!(
        at(SHALLOW) < at(DEEP),
        "the bound after the exact change: {cases:?}"
    );
    let deep = &cases[at(DEEP).unwrap()];
    for (cell, r) in [(&deep[2], &r0), (&deep[3], &r1)] {
        assert!(cell.1.contains("bound bound-upper"), "{cell:?}");
        let x = bound_number(&cell.0, '≤');
        let m = margin(r, DEEP, "REQ-B-FAST");
        assert!((x - m).abs() < 0.01, "{cell:?} against {m}");
    }
    assert_eq!((deep[4].0.as_str(), deep[5].0.as_str()), ("bound", "bound"));
    let shallow = &cases[at(SHALLOW).unwrap()];
    assert!(!shallow[3].1.contains("bound"), "{shallow:?}");
    assert!(
        shallow[4].0.starts_with('-'),
        "an exact, signed change: {shallow:?}"
    );

    // Per requirement: REQ-B-NOT-ABRUPT's worst margin is the 250 m bound (at least: a lower
    // bound on `>= 10 s`), both times; its change reads `bound`.
    let rollup = rows(&html, "margin-rollup");
    let row = rollup
        .iter()
        .find(|r| r[0].0.starts_with("REQ-B-NOT-ABRUPT"))
        .unwrap_or_else(|| panic!("{rollup:?}"));
    for (cell, r) in [(&row[2], &r0), (&row[3], &r1)] {
        assert!(cell.1.contains("bound bound-lower"), "{cell:?}");
        assert!(cell.0.ends_with(DEEP), "{cell:?}");
        let x = bound_number(&cell.0, '≥');
        let m = margin(r, DEEP, "REQ-B-NOT-ABRUPT");
        assert!((x - m).abs() < 0.01, "{cell:?} against {m}");
    }
    assert_eq!(row[4].0, "bound");

    // The metric deltas: the 250 m case's maxima are bounds, marked, after the exact changes.
    let deltas = rows(&html, "metric-deltas");
    let first_bound = deltas.iter().position(|r| r[4].0 == "bound");
    let last_exact = deltas.iter().rposition(|r| r[4].0 != "bound");
    let first_bound = first_bound.unwrap_or_else(|| panic!("no bound delta: {deltas:?}"));
    assert!(last_exact.is_none_or(|e| e < first_bound), "{deltas:?}");
    for r in &deltas[first_bound..] {
        assert_eq!(r[0].0, DEEP, "{r:?}");
        assert!(r[3].1.contains("bound bound-"), "{r:?}");
        assert!(r[3].0.starts_with('≥') || r[3].0.starts_with('≤'), "{r:?}");
    }

    // The trend table: the 250 m worst margin of REQ-B-NOT-ABRUPT is marked in both runs.
    let o = subsim(&[
        "report",
        new.to_str().unwrap(),
        "--history",
        old.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let html = std::fs::read_to_string(new.join("report.html")).unwrap();
    let at = html
        .find("class=\"history-margins\"")
        .expect("the trend table");
    let table = &html[at..];
    let table = &table[..table.find("</table>").unwrap()];
    let row = table
        .split("<tr")
        .find(|r| r.contains("REQ-B-NOT-ABRUPT"))
        .expect("a trend row");
    assert_eq!(row.matches("bound bound-lower").count(), 2, "{row}");
    assert!(row.contains("title=\"depth limit at"), "{row}");
    assert!(row.contains("<td class=\"num\">bound</td>"), "{row}");
    assert!(html.contains("open triangle(s): a margin of a run that ended early"));
}
