//! `subsim run` as a user runs it: a valid campaign end to end, one small bad campaign per kind
//! of error (each message must name file, line and key), determinism across `--jobs`, shard +
//! merge equal to a single run, a diverging case, and a JUnit file whose counts match.

mod common;

use std::path::{Path, PathBuf};

use common::{ONE_OK_ONE_DIVERGING, root, run_into, stderr, subsim, tempdir};

/// Writes a campaign into `dir` whose vessel path points at the shipped data set.
fn campaign(dir: &Path, name: &str, body: &str) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let text = format!("vessel: {}\n{body}", vessel.display());
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const SMALL: &str = r#"defaults: {depth_m: 200, duration_s: 200}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {speed_kn: [5, 8], rudder_deg: [-20, 20]}
    requirements:
      - {id: REQ-TD, metric: tactical_diameter_m, limit: "<= 5 L", source: "IMO MSC.137(76) 5.3.1.2"}
      - {id: REQ-ADV, metric: advance_m, limit: "<= 100 m", severity: advisory}
  - name: zz
    kind: zigzag
    with: {speed_kn: 5, plane: horizontal, deflection_deg: 10, switch_deg: 10, duration_s: 150}
    requirements:
      - {id: REQ-OS1, metric: first_overshoot_deg, limit: "<= clamp(5 + 0.5*L/V, 10, 20) deg"}
"#;

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&read(path)).unwrap()
}

#[test]
fn a_valid_campaign_runs_end_to_end() {
    let dir = tempdir("valid");
    let c = campaign(&dir, "small.yaml", SMALL);
    let out = dir.join("out");
    let o = subsim(&[
        "run",
        c.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r = json(&out.join("results.json"));
    assert_eq!(r["totals"]["cases"], 5);
    let ids: Vec<&str> = r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids,
        [
            "turn-speed_kn=5-rudder_deg=-20",
            "turn-speed_kn=5-rudder_deg=20",
            "turn-speed_kn=8-rudder_deg=-20",
            "turn-speed_kn=8-rudder_deg=20",
            "zz"
        ]
    );
    let first = &r["cases"][0];
    assert_eq!(first["verdicts"][0]["status"], "pass");
    assert!((first["metrics"]["tactical_diameter_m"].as_f64().unwrap() - 152.7).abs() < 1.0);
    // The advisory advance limit fails but does not change the exit code.
    assert_eq!(first["verdicts"][1]["status"], "fail");
    for id in &ids {
        assert!(
            out.join("cases").join(id).join("trace.csv").exists(),
            "{id}"
        );
        assert!(
            out.join("cases").join(id).join("trace.mcap").exists(),
            "{id}"
        );
    }
    assert!(json(&out.join("timings.json"))["wall_s"].as_f64().unwrap() > 0.0);
    // --list prints the resolved cases and runs nothing.
    let o = subsim(&[
        "run",
        c.to_str().unwrap(),
        "--list",
        "--out",
        dir.join("none").to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let listing = String::from_utf8_lossy(&o.stdout);
    assert!(
        listing.contains("turn-speed_kn=8-rudder_deg=-20"),
        "{listing}"
    );
    assert!(!dir.join("none").exists());
}

#[test]
fn a_failed_required_criterion_exits_1_and_junit_counts_match() {
    let dir = tempdir("fail");
    let body = SMALL.replace("<= 5 L", "<= 2 L");
    let c = campaign(&dir, "strict.yaml", &body);
    let out = dir.join("out");
    let o = subsim(&["run", c.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let r = json(&out.join("results.json"));
    let verdicts: Vec<&serde_json::Value> = r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| c["verdicts"].as_array().unwrap())
        .collect();
    let failed_required = verdicts
        .iter()
        .filter(|v| v["severity"] == "required" && v["status"] != "pass")
        .count();
    let failed_advisory = verdicts
        .iter()
        .filter(|v| v["severity"] == "advisory" && v["status"] != "pass")
        .count();
    assert!(failed_required > 0);
    // junit.xml: one testsuite per manoeuvre, one testcase per case x requirement.
    let xml = read(&out.join("junit.xml"));
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut suites, mut cases, mut failures, mut skipped) = (0, 0, 0, 0);
    loop {
        match reader.read_event().expect("junit.xml is well-formed XML") {
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e) => {
                match e.name().as_ref() {
                    "testsuite" => suites += 1,
                    "testcase" => cases += 1,
                    "failure" => failures += 1,
                    "skipped" => skipped += 1,
                    _ => {}
                }
            }
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(suites, 2);
    assert_eq!(cases, verdicts.len());
    assert_eq!(failures, failed_required);
    assert_eq!(skipped, failed_advisory);
    assert!(xml.contains(&format!("tests=\"{}\"", verdicts.len())));
}

#[test]
fn results_are_byte_identical_for_any_number_of_jobs() {
    let dir = tempdir("jobs");
    let c = campaign(&dir, "small.yaml", SMALL);
    let (a, b) = (dir.join("j1"), dir.join("j2"));
    for (out, jobs) in [(&a, "1"), (&b, "2")] {
        let o = subsim(&[
            "run",
            c.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            jobs,
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    assert_eq!(read(&a.join("results.json")), read(&b.join("results.json")));
    assert_eq!(read(&a.join("junit.xml")), read(&b.join("junit.xml")));
    let id = "turn-speed_kn=8-rudder_deg=20";
    assert_eq!(
        read(&a.join("cases").join(id).join("trace.csv")),
        read(&b.join("cases").join(id).join("trace.csv"))
    );
}

#[test]
fn shards_merge_into_exactly_a_single_run() {
    let dir = tempdir("shard");
    let c = campaign(&dir, "small.yaml", SMALL);
    let single = dir.join("single");
    let o = run_into(&c, &single, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let mut shard_dirs = Vec::new();
    for k in 0..3 {
        let d = dir.join(format!("shard{k}"));
        let o = subsim(&[
            "run",
            c.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "--shard",
            &format!("{k}/3"),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        shard_dirs.push(d.to_str().unwrap().to_string());
    }
    let shard0 = json(&dir.join("shard0/results.json"));
    assert_eq!(
        shard0["cases"].as_array().unwrap().len(),
        2,
        "cases 0 and 3"
    );
    let merged = dir.join("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shard_dirs.iter().map(String::as_str));
    let o = subsim(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        read(&single.join("results.json")),
        read(&merged.join("results.json"))
    );
    assert_eq!(
        read(&single.join("junit.xml")),
        read(&merged.join("junit.xml"))
    );
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d.join("cases"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&single), names(&merged));
    let id = "turn-speed_kn=5-rudder_deg=20";
    assert_eq!(
        read(&single.join("cases").join(id).join("trace.csv")),
        read(&merged.join("cases").join(id).join("trace.csv"))
    );
    // --filter selects by id.
    let f = dir.join("filtered");
    let o = subsim(&[
        "run",
        c.to_str().unwrap(),
        "--out",
        f.to_str().unwrap(),
        "--filter",
        "turn-*rudder_deg=20",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        json(&f.join("results.json"))["cases"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
}

#[test]
fn a_diverging_case_exits_3_and_the_others_complete() {
    let dir = tempdir("diverge");
    let c = campaign(&dir, "diverge.yaml", ONE_OK_ONE_DIVERGING);
    let out = dir.join("out");
    let o = run_into(&c, &out, &[]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let r = json(&out.join("results.json"));
    assert_eq!(r["totals"]["cases"], 2);
    assert_eq!(r["totals"]["errors"], 1);
    assert_eq!(r["cases"][0]["outcome"]["kind"], "completed");
    assert_eq!(r["cases"][1]["outcome"]["kind"], "diverged");
    assert!(r["cases"][1]["outcome"]["t"].as_f64().is_some());
    assert_eq!(r["cases"][1]["verdicts"][0]["status"], "not_reached");
    assert!(stderr(&o).contains("diverged at t = "), "{}", stderr(&o));
    assert!(read(&out.join("junit.xml")).contains("<error"));
}

/// Runs a bad campaign and returns its error message; it must exit 2 and run nothing.
fn bad(name: &str, body: &str) -> String {
    let dir = tempdir(name);
    let c = campaign(&dir, &format!("{name}.yaml"), body);
    let out = dir.join("out");
    let o = subsim(&["run", c.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
    assert!(!out.join("results.json").exists(), "{name}: nothing runs");
    stderr(&o)
}

#[test]
fn syntax_error_names_file_and_line() {
    let e = bad(
        "syntax",
        "manoeuvres:\n  - name: a\n    kind: [turning_circle\n",
    );
    assert!(e.contains("syntax.yaml:"), "{e}");
}

#[test]
fn unknown_key_names_file_line_key_and_suggestion() {
    let e = bad(
        "unknown",
        "manoeuvres:\n  - name: a\n    kind: turning_circle\n    with: {speed_kn: 5, rudder_dg: -20}\n",
    );
    assert!(e.contains("unknown.yaml:5:"), "{e}");
    assert!(e.contains("rudder_dg") && e.contains("rudder_deg"), "{e}");
}

#[test]
fn wrong_unit_in_a_limit_is_reported() {
    let e = bad(
        "unit",
        "manoeuvres:\n  - name: a\n    kind: turning_circle\n    with: {speed_kn: 5, rudder_deg: -20}\n    requirements:\n      - {id: R1, metric: advance_m, limit: \"<= 10 deg\"}\n",
    );
    assert!(
        e.contains("unit.yaml:7:") && e.contains("requirements[0].limit"),
        "{e}"
    );
    assert!(e.contains("deg") && e.contains("advance_m"), "{e}");
}

#[test]
fn limit_without_unit_is_reported() {
    let e = bad(
        "nounit",
        "manoeuvres:\n  - name: a\n    kind: turning_circle\n    with: {speed_kn: 5, rudder_deg: -20}\n    requirements:\n      - {id: R1, metric: advance_m, limit: \"<= 300\"}\n",
    );
    assert!(
        e.contains("nounit.yaml:7:") && e.contains("requirements[0].limit"),
        "{e}"
    );
    assert!(e.contains("without unit"), "{e}");
}

#[test]
fn unknown_metric_is_reported_with_a_suggestion() {
    let e = bad(
        "metric",
        "manoeuvres:\n  - name: a\n    kind: turning_circle\n    with: {speed_kn: 5, rudder_deg: -20}\n    requirements:\n      - {id: R1, metric: tactical_diametre_m, limit: \"<= 5 L\"}\n",
    );
    assert!(
        e.contains("metric.yaml:7:") && e.contains("requirements[0].metric"),
        "{e}"
    );
    assert!(e.contains("tactical_diameter_m"), "{e}");
}

#[test]
fn missing_vessel_file_is_reported() {
    let dir = tempdir("novessel");
    let path = dir.join("novessel.yaml");
    std::fs::write(&path, "vessel: does/not/exist.yaml\nmanoeuvres:\n  - name: a\n    kind: straight_line\n    with: {speed_kn: 5}\n").unwrap();
    let o = subsim(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("novessel.yaml:1:") && e.contains("vessel") && e.contains("exist.yaml"),
        "{e}"
    );
}

#[test]
fn every_problem_of_a_campaign_is_reported_at_once() {
    let e = bad(
        "many",
        "manoeuvres:\n  - name: a\n    kind: turning_circel\n  - name: b\n    kind: turning_circle\n    with: {speed_kn: 5, rudder_deg: -20}\n    requirements:\n      - {id: R1, metric: advance_m, limit: \"<= 10 deg\"}\n      - {id: R2, metric: nope_m, limit: \"<= 1 m\"}\n",
    );
    assert!(
        e.contains("many.yaml:4:") && e.contains("did you mean `turning_circle`"),
        "{e}"
    );
    assert!(
        e.contains("many.yaml:9:") && e.contains("many.yaml:10:"),
        "{e}"
    );
}

#[test]
fn the_shipped_campaigns_are_valid_and_the_schema_is_json() {
    for c in [
        "campaigns/thesis.yaml",
        "campaigns/nightly.yaml",
        "campaigns/sweep1000.yaml",
    ] {
        let o = subsim(&["run", c, "--list"]);
        assert!(o.status.success(), "{c}: {}", stderr(&o));
    }
    let o = subsim(&["schema"]);
    assert!(o.status.success());
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(schema["title"], "subsim campaign");
    let text = schema.to_string();
    assert!(
        text.contains("rudder_deg") && text.contains("tactical_diameter_m"),
        "schema names kind keys and metrics"
    );
}

#[test]
fn a_legacy_comparison_fails_the_campaign_and_localisation_finds_a_planted_factor() {
    // The "legacy" reference is made by subsim itself with X_dsds x4 (the thesis's stern-plane
    // discrepancy); the campaign runs the unmodified data set against it.
    let dir = tempdir("localise");
    let text = read(&root().join("coefficients/flipper_topolino.yaml"));
    assert!(text.contains("  X_dsds: -0.0015181\n"));
    let planted = dir.join("x4.yaml");
    std::fs::write(
        &planted,
        text.replace("  X_dsds: -0.0015181\n", "  X_dsds: -0.0060724\n"),
    )
    .unwrap();
    let legacy = dir.join("legacy");
    let o = subsim(&[
        "simulate",
        "--vessel",
        planted.to_str().unwrap(),
        "--speed-kn",
        "5",
        "--duration-s",
        "200",
        "--stern-deg",
        "10",
        "--out",
        legacy.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let body = format!(
        r#"manoeuvres:
  - name: sternplane
    kind: stern_plane_deflection
    with: {{speed_kn: 5, stern_deg: 10, duration_s: 200}}
    reference:
      file: {}
      channels: {{u_mps: {{band: 0.01}}, theta_deg: {{tube: {{dy: 0.25, dt: 1.0}}}}, z0_m: {{band: 1.0}}}}
      metrics: {{min_theta_deg: {{tol: 0.1}}}}
      localise: {{coefficients: [X_dsds, M_ds, Z_ds, X_uu], switches: true}}
"#,
        legacy.join("trace.csv").display()
    );
    let c = campaign(&dir, "verify.yaml", &body);
    let out = dir.join("out");
    let o = subsim(&["run", c.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "a failed comparison fails the campaign: {}",
        stderr(&o)
    );
    let r = json(&out.join("results.json"));
    let case = &r["cases"][0];
    assert_eq!(case["comparison"]["pass"], false);
    let u = &case["comparison"]["channels"][0];
    assert_eq!(u["channel"], "u_mps");
    assert!(u["max_abs_error"].as_f64().unwrap() > 0.01, "{u}");
    let top = &case["localisation"]["candidates"][0];
    assert_eq!(top["variant"]["key"], "X_dsds", "{top}");
    let factor = top["best_factor"].as_f64().unwrap();
    assert!((factor - 4.0).abs() < 0.2, "best factor {factor}");
    assert!(top["explained"].as_f64().unwrap() > 0.9, "{top}");
    assert!(
        read(&out.join("junit.xml")).contains("reference"),
        "the comparison is a JUnit testcase"
    );
}

#[test]
fn an_unevaluable_limit_is_refused_before_running_and_a_merge_matches_a_single_run() {
    // L/V with V = 0 (acceleration from rest) cannot be evaluated: an input error found at plan
    // time, at the limit, although the criterion is advisory (exit 2, nothing written).
    let dir = tempdir("invalid-limit");
    let body = r#"manoeuvres:
  - name: acc
    kind: acceleration
    with: {speed_kn: 0, rpm: 100, duration_s: 60}
    requirements:
      - {id: R1, metric: time_to_90pct_speed_s, limit: "<= 2*L/V s", severity: advisory}
  - name: turn
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20, duration_s: 60}
"#;
    let c = campaign(&dir, "v0.yaml", body);
    let single = dir.join("single");
    let o = run_into(&c, &single, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "v0.yaml:7:56: manoeuvres[0].requirements[0].limit: limit `<= 2*L/V s` cannot be evaluated for L = 62 m, V = 0 m/s: the bound is inf, not a finite number (case `acc`)"
        ),
        "{}",
        stderr(&o)
    );
    assert!(!single.exists());
    let c = campaign(&dir, "v0.yaml", &body.replace("2*L/V s", "2*L/(V+1) s"));
    let o = subsim(&[
        "run",
        c.to_str().unwrap(),
        "--out",
        single.to_str().unwrap(),
    ]);
    assert_ne!(o.status.code(), Some(2), "{}", stderr(&o));
    let single_code = o.status.code();
    let (s0, s1) = (dir.join("s0"), dir.join("s1"));
    for (k, d) in [("0/2", &s0), ("1/2", &s1)] {
        subsim(&[
            "run",
            c.to_str().unwrap(),
            "--out",
            d.to_str().unwrap(),
            "--shard",
            k,
        ]);
    }
    let merged = dir.join("merged");
    let o = subsim(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), single_code, "{}", stderr(&o));
    assert_eq!(
        read(&single.join("results.json")),
        read(&merged.join("results.json"))
    );
    // A missing shard is an error, not a smaller campaign.
    let o = subsim(&[
        "merge",
        "--out",
        dir.join("partial").to_str().unwrap(),
        s0.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("missing case indices [1]"),
        "{}",
        stderr(&o)
    );
    // A filter that selects nothing is an error too.
    let o = subsim(&[
        "run",
        c.to_str().unwrap(),
        "--out",
        dir.join("none").to_str().unwrap(),
        "--filter",
        "nothing",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn an_unreadable_verdict_is_an_error_naming_the_file_and_the_json_path() {
    // A verdict is read as a typed record: one that cannot be read stops merge and report with
    // the file and the JSON path, instead of being dropped from junit.xml.
    let dir = tempdir("bad-verdict");
    let c = campaign(&dir, "small.yaml", SMALL);
    let shard = dir.join("shard");
    let o = subsim(&[
        "run",
        c.to_str().unwrap(),
        "--out",
        shard.to_str().unwrap(),
        "--shard",
        "0/1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let path = shard.join("results.json");
    let mut r = json(&path);
    r["cases"][1]["verdicts"][0]["status"] = serde_json::json!("maybe");
    std::fs::write(&path, serde_json::to_string_pretty(&r).unwrap()).unwrap();
    let merged = dir.join("merged");
    let o = subsim(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        shard.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains(&path.display().to_string()), "{e}");
    assert!(e.contains("cases[1].verdicts[0].status"), "{e}");
    assert!(e.contains("unknown variant `maybe`"), "{e}");
    assert!(!merged.join("junit.xml").exists(), "nothing is written");
    let o = subsim(&["report", shard.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("cases[1].verdicts[0].status"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_merged_record_is_the_run_record_and_renders_without_the_vessel_file() {
    // Reading results.json into typed records and writing it again gives the same bytes, and
    // the report needs only the output folder: the vessel summary is in results.json.
    let dir = tempdir("record-round-trip");
    let c = campaign(&dir, "small.yaml", SMALL);
    let single = dir.join("single");
    let o = run_into(&c, &single, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let merged = dir.join("merged");
    let o = subsim(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        single.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        read(&single.join("results.json")),
        read(&merged.join("results.json"))
    );
    let r = json(&single.join("results.json"));
    assert_eq!(r["vessel_summary"]["name"], "Flipper Topolino");
    assert_eq!(r["vessel_summary"]["length_m"], 62.0);
    assert_eq!(r["vessel_summary"]["coefficients"][0]["key"], "X_uu");
    // The campaign names the vessel by an absolute path: hide the data set by pointing the
    // record at a file that does not exist; the appendix still summarises it.
    let path = merged.join("results.json");
    let mut m = json(&path);
    m["vessel_file"] = serde_json::json!("/nonexistent/vessel.yaml");
    std::fs::write(&path, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    let o = subsim(&["report", merged.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = read(&merged.join("report.html"));
    assert!(html.contains("length L [m]"), "the data set is summarised");
    assert!(!html.contains("not summarised"));
    // An older record without the summary still renders, and says what is missing.
    m.as_object_mut().unwrap().remove("vessel_summary");
    std::fs::write(&path, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    let o = subsim(&["report", merged.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(read(&merged.join("report.html")).contains("vessel data set not summarised"));
}
