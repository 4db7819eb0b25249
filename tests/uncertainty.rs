//! Uncertainty campaigns (issue 12): the `uncertainty` block is validated with located errors
//! and resolves keys and patterns against the vessel file; every case runs its nominal vessel
//! plus the sampled ones, reports P(pass) with its Wilson bound, quantiles and the failed
//! samples, writes `uncertainty/<case id>.csv`, and does so bit for bit whatever `--jobs`.

mod common;

use std::path::{Path, PathBuf};

use common::{root, stderr, subsim, tempdir};
use subsim::campaign::plan::{CampaignError, load_campaign};

/// A campaign file in `dir` with `body` after the vessel line.
fn campaign_file(dir: &Path, body: &str) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let path = dir.join("c.yaml");
    std::fs::write(&path, format!("vessel: {}\n{body}", vessel.display())).unwrap();
    path
}

const TURN: &str = "manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 35, duration_s: 120}
    requirements:
      - {id: REQ-ADV, metric: advance_m, limit: \"<= 300 m\"}
";

fn problems(body: &str, name: &str) -> String {
    let dir = tempdir(name);
    match load_campaign(&campaign_file(&dir, body)) {
        Err(CampaignError::Invalid(list)) => list
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n"),
        Err(e) => panic!("not a validation error: {e}"),
        Ok(_) => panic!("accepted:\n{body}"),
    }
}

#[test]
fn uncertainty_block_resolves_keys_patterns_and_overrides() {
    let dir = tempdir("uncertainty-resolve");
    let body = format!(
        "uncertainty:
  samples: 16
  coefficients:
    \"hydrodynamics.M_*\": {{rel_sd: 0.1}}
    M_q: {{rel_range: 0.3}}
    cross_flow.Cd: {{rel_sd: 0.2}}
    mass.zG: {{range: [-0.40, -0.33]}}
  correlate: [[M_q, M_w, 0.5]]
{TURN}"
    );
    let c = load_campaign(&campaign_file(&dir, &body)).unwrap_or_else(|e| panic!("{e}"));
    let u = c.manoeuvres[0].uncertainty.as_ref().expect("a plan");
    assert_eq!(u.samples, 16);
    let keys = u.keys();
    assert!(keys.contains(&"hydrodynamics.M_q".to_string()));
    assert!(keys.contains(&"cross_flow.Cd".to_string()));
    assert!(keys.contains(&"mass.zG".to_string()));
    // the pattern covers only the non-zero M coefficients that enter the model
    for k in &keys {
        if let Some(name) = k.strip_prefix("hydrodynamics.") {
            assert!(name.starts_with("M_"), "{k}");
            assert_ne!(name, "M_xi", "not in the model");
            let v = c.vessel.vessel.data.hydro.get(name).unwrap();
            assert_ne!(v, 0.0, "{k}");
        }
    }
    let m_q = u
        .inputs
        .iter()
        .find(|i| i.key == "hydrodynamics.M_q")
        .unwrap();
    assert!(
        m_q.text.starts_with("uniform"),
        "the later entry wins: {}",
        m_q.text
    );
    assert_eq!(u.correlations.len(), 1);
}

#[test]
fn uncertainty_input_errors_are_located() {
    let text = problems(
        &format!(
            "uncertainty:
  samples: 0
  method: latin
  coefficients:
    M_qq: {{rel_sd: 0.1}}
    \"vortex.X*\": {{rel_sd: 0.1}}
    cross_flow.Cd: {{rel_sd: 0.1, sd: 0.2}}
    X_qabsq: {{rel_sd: 0.1}}
    Z_q: {{rel_sd: 0.1}}
  correlate: [[Z_q, Z_w, 0.3]]
{TURN}"
        ),
        "uncertainty-errors",
    );
    eprintln!("{text}");
    for expected in [
        "c.yaml:3:12: uncertainty.samples: expected an integer from 1",
        "uncertainty.method: unknown method `latin`",
        "uncertainty.coefficients.M_qq: unknown vessel-file key `hydrodynamics.M_qq`",
        "uncertainty.coefficients.vortex.X*: the pattern `vortex.X*` matches no key",
        "uncertainty.coefficients.cross_flow.Cd: cross_flow.Cd: expected exactly one of",
        "uncertainty.coefficients.X_qabsq: hydrodynamics.X_qabsq: its nominal value is 0",
        "uncertainty.correlate[0]: `hydrodynamics.Z_w` is not one of the uncertain coefficients",
    ] {
        assert!(text.contains(expected), "missing `{expected}` in\n{text}");
    }
    let text = problems(
        "manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 35}
    requirements:
      - {id: REQ-ADV, metric: advance_m, limit: \"<= 300 m\", probability: \">= 0.9\"}
      - {id: REQ-TD, metric: tactical_diameter_m, limit: \"<= 300 m\", probability: \"0.9\"}
",
        "uncertainty-probability",
    );
    assert!(
        text.contains("manoeuvres[0].requirements[0].probability: a probability target needs an `uncertainty` block"),
        "{text}"
    );
    assert!(
        text.contains("requirements[1].probability: `0.9`: expected `>= P`"),
        "{text}"
    );
}

#[test]
fn uncertainty_block_is_in_the_schema() {
    let o = subsim(&["schema"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let schema: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let top = &schema["properties"]["uncertainty"];
    assert_eq!(top["properties"]["method"]["enum"][1], "sobol");
    let entry = &schema["properties"]["manoeuvres"]["items"]["properties"]["uncertainty"];
    assert_eq!(entry, top);
    assert!(schema["$defs"]["requirement"]["properties"]["probability"].is_object());
    let file = std::fs::read_to_string(root().join("docs/campaign.schema.json")).unwrap();
    let shipped: serde_json::Value = serde_json::from_str(&file).unwrap();
    assert_eq!(
        shipped, schema,
        "docs/campaign.schema.json is `subsim schema`"
    );
}

fn test_campaign() -> PathBuf {
    root().join("tests/campaigns/uncertainty.yaml")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn run_ok(args: &[&str]) {
    let o = subsim(args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

fn results(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&read(&dir.join("results.json"))).unwrap()
}

/// Runs the test campaign into a new folder `name`; the folder and its results.json.
fn run_test_campaign(name: &str) -> (PathBuf, serde_json::Value) {
    let dir = tempdir(name);
    run_ok(&[
        "run",
        test_campaign().to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let r = results(&dir);
    (dir, r)
}

#[test]
fn uncertainty_results_are_bit_identical_for_any_jobs_and_shards() {
    let dir = tempdir("uncertainty-jobs");
    let (one, two) = (dir.join("one"), dir.join("two"));
    let c = test_campaign();
    let c = c.to_str().unwrap();
    run_ok(&["run", c, "--out", one.to_str().unwrap(), "--jobs", "1"]);
    run_ok(&["run", c, "--out", two.to_str().unwrap(), "--jobs", "2"]);
    assert_eq!(
        read(&one.join("results.json")),
        read(&two.join("results.json"))
    );
    let csvs: Vec<_> = std::fs::read_dir(one.join("uncertainty"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(csvs.len(), 3, "{csvs:?}");
    for f in &csvs {
        let a = read(&one.join("uncertainty").join(f));
        assert_eq!(a, read(&two.join("uncertainty").join(f)), "{f:?}");
    }
    // shards, merged, give the single run's results
    let shards: Vec<PathBuf> = (0..2).map(|k| dir.join(format!("shard{k}"))).collect();
    for (k, s) in shards.iter().enumerate() {
        let shard = format!("{k}/2");
        run_ok(&["run", c, "--out", s.to_str().unwrap(), "--shard", &shard]);
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    run_ok(&args);
    assert_eq!(
        read(&one.join("results.json")),
        read(&merged.join("results.json"))
    );
    for f in &csvs {
        let a = read(&one.join("uncertainty").join(f));
        assert_eq!(a, read(&merged.join("uncertainty").join(f)), "{f:?}");
    }
    assert!(
        merged
            .join("cases/turn-speed_kn=8-rudder_deg=35/samples/1/trace.csv")
            .is_file()
    );
}

#[test]
fn uncertainty_cases_record_p_pass_quantiles_and_samples() {
    let (dir, r) = run_test_campaign("uncertainty-record");
    let turn = &r["cases"][1];
    let u = &turn["uncertainty"];
    assert_eq!(u["samples"], 24);
    assert_eq!(u["runs"], 24);
    assert_eq!(u["method"], "lhs");
    let td = &u["requirements"][1];
    assert_eq!(td["id"], "REQ-TD");
    assert_eq!(td["target"], 0.5);
    let spread = &td["spread"];
    let (p5, p50, p95) = (
        spread["p5"].as_f64().unwrap(),
        spread["p50"].as_f64().unwrap(),
        spread["p95"].as_f64().unwrap(),
    );
    assert!(p5 < p50 && p50 < p95, "{spread}");
    let nominal = turn["metrics"]["tactical_diameter_m"].as_f64().unwrap();
    assert!(p5 < nominal && nominal < p95, "{nominal} in {spread}");
    let p = td["p_pass"].as_f64().unwrap();
    let lower = td["p_lower"].as_f64().unwrap();
    assert!(lower <= p && lower > 0.0);
    // the verdict with a target is decided by the lower bound and says so
    let verdict = &turn["verdicts"][1];
    assert!(
        verdict["note"]
            .as_str()
            .unwrap()
            .contains("the target >= 0.5"),
        "{verdict}"
    );
    // the cross-flow drag and the yaw derivatives drive the turn
    let ranking = &u["sensitivity"][1]["ranking"];
    assert_eq!(
        ranking.as_array().unwrap().len(),
        u["coefficients"].as_array().unwrap().len()
    );
    // the course change has its own block (8 samples of M_q)
    let hold = &r["cases"][2]["uncertainty"];
    assert_eq!(hold["samples"], 8);
    assert_eq!(hold["coefficients"][0]["key"], "hydrodynamics.M_q");
    // the per-sample CSV: a header, one row per sample
    let csv = read(&dir.join("uncertainty/turn-speed_kn=8-rudder_deg=35.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 25);
    assert!(lines[0].starts_with("sample,hydrodynamics.Y_"));
    assert!(lines[0].ends_with("REQ-TD:tactical_diameter_m,REQ-TD:verdict,failure"));
    assert!(
        dir.join("cases/turn-speed_kn=8-rudder_deg=35/samples/0/trace.csv")
            .is_file()
    );
    assert!(
        !dir.join("cases/turn-speed_kn=8-rudder_deg=35/samples/2")
            .exists()
    );
}

#[test]
fn uncertainty_sample_k_reruns_alone_with_its_trace() {
    let dir = tempdir("uncertainty-sample");
    let (all, one) = (dir.join("all"), dir.join("one"));
    let c = test_campaign();
    let c = c.to_str().unwrap();
    run_ok(&["run", c, "--out", all.to_str().unwrap()]);
    run_ok(&[
        "run",
        c,
        "--out",
        one.to_str().unwrap(),
        "--filter",
        "turn-*=35",
        "--sample",
        "5",
    ]);
    let csv = read(&all.join("uncertainty/turn-speed_kn=8-rudder_deg=35.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(6).unwrap().split(',').collect();
    assert_eq!(row[0], "5");
    let col = header
        .iter()
        .position(|h| *h == "REQ-TD:tactical_diameter_m")
        .unwrap();
    let r = results(&one);
    assert_eq!(r["cases"].as_array().unwrap().len(), 1);
    let case = &r["cases"][0];
    assert_eq!(case["uncertainty"]["sample"], 5);
    let td = case["metrics"]["tactical_diameter_m"].as_f64().unwrap();
    assert_eq!(
        td.to_string(),
        row[col],
        "the rerun is sample 5 of the campaign run"
    );
    assert!(
        one.join("cases/turn-speed_kn=8-rudder_deg=35/trace.csv")
            .is_file()
    );
    assert!(!one.join("uncertainty").exists());
    // a sample beyond the design is bad input
    let o = subsim(&[
        "run",
        c,
        "--out",
        one.to_str().unwrap(),
        "--filter",
        "hold",
        "--sample",
        "8",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--sample 8: case hold has samples 0 to 7"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn uncertainty_untrimmable_samples_fail_every_required_criterion() {
    let dir = tempdir("uncertainty-untrimmable");
    let body = "defaults: {depth_m: 150, duration_s: 300, start_trim: neutral}
uncertainty:
  samples: 10
  coefficients:
    mass.weight: {range: [19000000, 23000000]}
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 4, rudder_deg: 35}
    requirements:
      - {id: REQ-ADV, metric: advance_m, limit: \"<= 4 L\"}
";
    let file = campaign_file(&dir, body);
    let out = dir.join("out");
    let o = subsim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "the nominal verdict decides: {}",
        stderr(&o)
    );
    let r = results(&out);
    let u = &r["cases"][0]["uncertainty"];
    let failed = u["failed_runs"].as_array().unwrap();
    assert!(!failed.is_empty());
    let req = &u["requirements"][0];
    for f in failed {
        assert!(
            f["reason"]
                .as_str()
                .unwrap()
                .contains("no neutral level flight"),
            "{f}"
        );
        assert!(
            req["failed_samples"]
                .as_array()
                .unwrap()
                .contains(&f["sample"])
        );
    }
    assert!(req["not_reached"].as_u64().unwrap() >= failed.len() as u64);
}

#[test]
fn uncertainty_absent_leaves_the_record_as_it_was() {
    let dir = tempdir("uncertainty-absent");
    let file = campaign_file(&dir, TURN);
    let out = dir.join("out");
    run_ok(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let r = results(&out);
    assert!(
        r["cases"][0].get("uncertainty").is_none(),
        "no uncertainty key without a block"
    );
    assert!(!out.join("uncertainty").exists());
}

#[test]
fn uncertainty_shipped_campaigns_are_valid() {
    for c in [
        "campaigns/uncertainty.yaml",
        "campaigns/uncertainty-bench.yaml",
    ] {
        let o = subsim(&["run", c, "--list"]);
        assert!(o.status.success(), "{c}: {}", stderr(&o));
    }
    let c = load_campaign(&root().join("campaigns/uncertainty.yaml")).unwrap();
    let u = c.manoeuvres[0].uncertainty.as_ref().unwrap();
    assert_eq!(u.samples, 200);
    assert_eq!(c.case_count(), 62);
    assert!(c.manoeuvres.iter().all(|m| {
        m.uncertainty
            .as_ref()
            .is_some_and(|x| std::sync::Arc::ptr_eq(x, u))
    }));
}

#[test]
fn uncertainty_sobol_method_runs_saltelli_designs_and_ranks_by_total_index() {
    // k = 3 inputs, N = 64 base samples: N (k + 2) = 320 runs. The yaw damping N_r and the
    // rudder's N_dr drive the tactical diameter; the heave derivative Z_w hardly does.
    let dir = tempdir("uncertainty-sobol");
    let body = "uncertainty:
  samples: 64
  method: sobol
  seed: 11
  coefficients:
    N_r: {rel_sd: 0.2}
    N_dr: {rel_sd: 0.2}
    Z_w: {rel_sd: 0.1}
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 35, duration_s: 120}
    requirements:
      - {id: REQ-TD, metric: tactical_diameter_m, limit: \"<= 4 L\"}
";
    let campaign = campaign_file(&dir, body);
    let (one, two) = (dir.join("one"), dir.join("two"));
    for (out, jobs) in [(&one, "1"), (&two, "2")] {
        let c = campaign.to_str().unwrap();
        run_ok(&["run", c, "--out", out.to_str().unwrap(), "--jobs", jobs]);
    }
    assert_eq!(
        read(&one.join("results.json")),
        read(&two.join("results.json"))
    );
    let r = results(&one);
    let u = &r["cases"][0]["uncertainty"];
    assert_eq!(u["method"], "sobol");
    assert_eq!(u["samples"], 64);
    assert_eq!(u["runs"], 320);
    let td = u["sensitivity"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["metric"] == "tactical_diameter_m")
        .expect("sensitivity of the tactical diameter");
    let sobol = td["sobol"].as_array().expect("sobol indices");
    let names: Vec<&str> = sobol
        .iter()
        .map(|x| x["coefficient"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "hydrodynamics.N_r",
            "hydrodynamics.N_dr",
            "hydrodynamics.Z_w"
        ]
    );
    let get = |x: &serde_json::Value, which: &str, part: &str| x[which][part].as_f64().unwrap();
    for x in sobol {
        for which in ["first", "total"] {
            let (lo, v, hi) = (
                get(x, which, "lo"),
                get(x, which, "value"),
                get(x, which, "hi"),
            );
            assert!(lo <= v && v <= hi, "{which} of {x}");
        }
    }
    // a nearly additive response: S1 close to ST; the two yaw derivatives explain it all
    let (n_r, n_dr, z_w) = (&sobol[0], &sobol[1], &sobol[2]);
    assert!(
        get(n_r, "first", "lo") > 0.3 && get(n_dr, "first", "lo") > 0.15,
        "{td}"
    );
    assert!(get(z_w, "total", "hi") < 0.02 && get(z_w, "first", "value").abs() < 0.05);
    let sum_total = get(n_r, "total", "value") + get(n_dr, "total", "value");
    assert!((0.85..1.2).contains(&sum_total), "{sum_total}");
    // Spearman's ranking agrees on the order of the two drivers
    assert_eq!(td["ranking"][0]["coefficient"], "hydrodynamics.N_r");
    // the per-sample CSV holds the N rows of A
    let csv = read(&one.join("uncertainty/turn.csv"));
    assert_eq!(csv.lines().count(), 65);
    // the report names the indices
    let html = read(&one.join("report.html"));
    assert!(html.contains("N_r (S1 "), "no Sobol indices in the report");
}

#[test]
fn uncertainty_report_section_and_cover_follow_the_records() {
    let (dir, r) = run_test_campaign("uncertainty-report");
    let html = read(&dir.join("report.html"));
    assert!(html.contains("<section class=\"uncertainty\" id=\"uncertainty\">"));
    // the cover lists exactly the requirements whose lower bound is below its target
    // (0.95 without one), case by case
    let mut expected = Vec::new();
    let mut rows = 0;
    let mut ids = Vec::new();
    for c in r["cases"].as_array().unwrap() {
        for p in c["uncertainty"]["requirements"].as_array().unwrap() {
            rows += 1;
            let target = p["target"].as_f64().unwrap_or(0.95);
            if p["p_lower"].as_f64().unwrap() < target {
                expected.push(format!(
                    "{} on {}:",
                    p["id"].as_str().unwrap(),
                    c["id"].as_str().unwrap()
                ));
            }
            if !ids.contains(&p["id"]) {
                ids.push(p["id"].clone());
            }
        }
    }
    let cover = html
        .split("<ul class=\"below\">")
        .nth(1)
        .and_then(|s| s.split("</ul>").next())
        .expect("the cover's list of requirements below target");
    let items: Vec<&str> = cover.split("<li>").skip(1).collect();
    assert_eq!(items.len(), expected.len(), "{cover}");
    for (item, want) in items.iter().zip(&expected) {
        assert!(item.starts_with(want.as_str()), "{item} vs {want}");
    }
    assert!(!expected.is_empty(), "the 8-sample hold cannot reach 0.95");
    // one table row per case and requirement, a CDF and a tornado per requirement id
    let section = html.split("id=\"uncertainty\"").nth(1).unwrap();
    let section = section.split("</section>").next().unwrap();
    let body = section.split("<tbody>").nth(1).unwrap();
    assert_eq!(body.matches("<tr").count(), rows);
    for id in &ids {
        let id = id.as_str().unwrap();
        assert!(section.contains(&format!("{id} on ")), "no CDF for {id}");
        assert!(
            section.contains(&format!("{id}: what drives")),
            "no tornado for {id}"
        );
    }
}
