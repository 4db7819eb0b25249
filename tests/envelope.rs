//! The safe operating envelope (issue 10) on a real but small casualty campaign
//! (`tests/campaigns/envelope.yaml`): its boundaries agree with the grid at the resolution and
//! cost at most a fifth of it, shards merge into the single run's envelope.json (bit for bit,
//! whatever `--jobs`), bad `envelope` keys give located errors, and the report shows the section.

mod common;

use std::path::{Path, PathBuf};

use common::{root, stderr, subsim, tempdir};
use subsim::campaign::envelope::run::{run_search, safety_of, searches};
use subsim::campaign::envelope::search::grid_changes;
use subsim::campaign::plan::load_campaign;
use subsim::campaign::runner::run_case_to;

fn test_campaign() -> PathBuf {
    root().join("tests/campaigns/envelope.yaml")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn run(args: &[&str]) -> std::process::Output {
    let o = subsim(args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    o
}

#[test]
fn every_boundary_agrees_with_the_grid_at_a_fifth_of_its_runs() {
    let campaign = load_campaign(&test_campaign()).unwrap_or_else(|e| panic!("{e}"));
    let all = searches(&campaign);
    assert_eq!(all.len(), 3);
    for s in &all {
        let found = run_search(&campaign, s);
        let r = s.plan.range;
        // The grid at the resolution: LO + k R for k = 0 ..= floor((HI - LO) / R).
        let grid: Vec<(f64, bool)> = (0..r.grid_runs())
            .map(|k| {
                let x = r.lo + k as f64 * r.resolution;
                let case = s.plan.case_at(s.speed_kn, x).expect("a valid case");
                let record = run_case_to(&campaign, &case, None).record;
                (x, safety_of(&record).is_safe())
            })
            .collect();
        let changes = grid_changes(&grid);
        eprintln!(
            "{}: {} runs against a grid of {}, boundaries {:?}, grid {:?}",
            s.id(),
            found.runs,
            found.grid_runs,
            found
                .boundaries
                .iter()
                .map(|b| (b.safe, b.unsafe_))
                .collect::<Vec<_>>(),
            changes
        );
        assert_eq!(found.grid_runs, grid.len());
        assert!(
            !changes.is_empty(),
            "{}: the test case has a boundary",
            s.id()
        );
        assert_eq!(changes.len(), found.boundaries.len(), "{}", s.id());
        for (b, (safe, unsafe_)) in found.boundaries.iter().zip(&changes) {
            assert!(
                (b.safe - safe).abs() <= r.resolution,
                "{}: {b:?} vs grid {safe}",
                s.id()
            );
            assert!(
                (b.unsafe_ - unsafe_).abs() <= r.resolution,
                "{}: {b:?} vs grid {unsafe_}",
                s.id()
            );
            assert!((b.safe - b.unsafe_).abs() <= r.resolution);
            assert!(b.failed.starts_with("REQ-"), "{b:?}");
        }
        assert!(
            5 * found.runs <= found.grid_runs,
            "{}: {} runs for a grid of {}",
            s.id(),
            found.runs,
            found.grid_runs
        );
    }
}

#[test]
fn shards_merge_into_the_single_runs_envelope_whatever_the_jobs() {
    let dir = tempdir("envelope-shards");
    let c = test_campaign();
    let c = c.to_str().unwrap();
    let single = dir.join("single");
    run(&["run", c, "--out", single.to_str().unwrap(), "--jobs", "2"]);
    let mut shards = Vec::new();
    for k in 0..2 {
        let out = dir.join(format!("shard{k}"));
        run(&[
            "run",
            c,
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
            "--shard",
            &format!("{k}/2"),
        ]);
        let part: serde_json::Value =
            serde_json::from_str(&read(&out.join("envelope.json"))).unwrap();
        assert_eq!(part["shard"], format!("{k}/2"));
        shards.push(out);
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    run(&args);
    assert_eq!(
        read(&single.join("envelope.json")),
        read(&merged.join("envelope.json")),
        "merged shards (1 thread) == single run (2 threads)"
    );
    // A doubled shard is refused.
    let twice = dir.join("twice");
    let o = subsim(&[
        "merge",
        "--out",
        twice.to_str().unwrap(),
        shards[0].to_str().unwrap(),
        shards[0].to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn the_run_writes_envelope_json_and_the_report_shows_the_envelope() {
    let dir = tempdir("envelope-report");
    let out = dir.join("out");
    let o = run(&[
        "run",
        test_campaign().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert!(
        e.contains("envelope jam-dive at 4 kn: depth_m safe "),
        "{e}"
    );
    assert!(e.contains("against a grid of 151"), "{e}");
    let env: serde_json::Value = serde_json::from_str(&read(&out.join("envelope.json"))).unwrap();
    assert_eq!(env["campaign"], "envelope-test");
    assert_eq!(env["total_searches"], 3);
    let jam = &env["manoeuvres"][0];
    assert_eq!(
        (jam["search"].as_str(), jam["unit"].as_str()),
        (Some("depth_m"), Some("m"))
    );
    let at4 = &jam["speeds"][0];
    assert_eq!(at4["speed_kn"], 4.0);
    assert_eq!(at4["boundaries"].as_array().map(Vec::len), Some(2));
    assert_eq!(at4["grid_runs"], 151);
    let html = read(&out.join("report.html"));
    assert!(html.contains("<h2>Safe operating envelope</h2>"));
    assert!(
        html.contains("Safe operating envelope: depth_m"),
        "the depth diagram"
    );
    assert!(
        html.contains("Safe operating envelope: events.crew.delay_s"),
        "the delay diagram"
    );
    // the casualty figures draw the ballast channels of a case that floods and blows
    for what in ["blown volume", "flooded volume", "air in the banks"] {
        assert!(html.contains(&format!("flood-crew: {what}")), "{what}");
    }
    assert!(
        !html.contains("jam-dive: blown volume"),
        "no ballast channels, no figure"
    );
    // The report renders from the folder alone, and without envelope.json has no section.
    let r = subsim(&["report", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    std::fs::remove_file(out.join("envelope.json")).unwrap();
    let r = subsim(&["report", out.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(0), "{}", stderr(&r));
    assert!(!read(&out.join("report.html")).contains("Safe operating envelope"));
}

/// A campaign in `dir` with one casualty manoeuvre whose `envelope` line is `envelope`.
fn bad_campaign(dir: &Path, name: &str, extra: &str, envelope: &str) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let text = format!(
        "vessel: {}
defaults: {{duration_s: 30}}
manoeuvres:
  - name: jam
    kind: casualty
    with:
      speed_kn: 6
      events:
        - {{name: jam, at_s: 0, jam: {{mode: stern, deg: 15}}}}
{extra}    envelope: {envelope}
    requirements:
      - {{id: REQ-DEEP, metric: max_depth_m, limit: \"<= 300 m\"}}
",
        vessel.display()
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn errors_of(path: &Path) -> String {
    let o = subsim(&["run", path.to_str().unwrap(), "--list"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    stderr(&o)
}

#[test]
fn bad_envelope_keys_are_located_errors_reported_together() {
    let dir = tempdir("envelope-bad");
    let all = bad_campaign(
        &dir,
        "all.yaml",
        "",
        "{speeds_kn: [], search: depth_m, range: [300, 10], resolution: 0, coarse: 1}",
    );
    let e = errors_of(&all);
    for path in ["speeds_kn", "range", "resolution", "coarse"] {
        assert!(
            e.contains("all.yaml:10:") && e.contains(&format!("manoeuvres[0].envelope.{path}")),
            "{path}: {e}"
        );
    }
    let cases: [(&str, &str, &str, &str); 4] = [
        (
            "unknown",
            "",
            "{speeds_kn: [4], search: rudder_deg, range: [0, 10], resolution: 1}",
            "is not a key of a casualty",
        ),
        (
            "nobody",
            "",
            "{speeds_kn: [4], search: events.crew.delay_s, range: [0, 10], resolution: 1}",
            "no event is named `crew`",
        ),
        (
            "speed",
            "",
            "{speeds_kn: [4], search: speed_kn, range: [2, 10], resolution: 1}",
            "the envelope's other axis",
        ),
        (
            "text",
            "",
            "{speeds_kn: [4], search: start_trim, range: [0, 1], resolution: 1}",
            "`start_trim` is not a numeric key",
        ),
    ];
    for (name, extra, envelope, expected) in cases {
        let file = format!("{name}.yaml");
        let e = errors_of(&bad_campaign(&dir, &file, extra, envelope));
        assert!(
            e.contains(&format!("{file}:")) && e.contains(expected),
            "{name}: {e}"
        );
    }
    // A typo in a key of `envelope` is a syntax error that names the key.
    let e = errors_of(&bad_campaign(
        &dir,
        "typo.yaml",
        "",
        "{speeds_kn: [4], search: depth_m, range: [20, 300], resolutoin: 1}",
    ));
    assert!(e.contains("typo.yaml:") && e.contains("resolutoin"), "{e}");
}

/// The bands of manoeuvre `name` of `env`: (speed [kn], from, to) of its one band per speed.
fn one_band_per_speed(env: &serde_json::Value, name: &str) -> Vec<(f64, f64, f64)> {
    let m = env["manoeuvres"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == name)
        .unwrap_or_else(|| panic!("no envelope of {name}"));
    m["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let bands = s["bands"].as_array().unwrap();
            assert_eq!(bands.len(), 1, "{name} at {}: {bands:?}", s["speed_kn"]);
            let f = |k: &str| bands[0][k].as_f64().unwrap();
            (s["speed_kn"].as_f64().unwrap(), f("from"), f("to"))
        })
        .collect()
}

#[test]
fn the_casualty_campaign_gives_the_boats_envelope() {
    let dir = tempdir("envelope-casualties");
    let out = dir.join("out");
    let campaign = root().join("campaigns/casualties.yaml");
    let o = subsim(&[
        "run",
        campaign.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--traces",
        "none",
    ]);
    // some deep starts of the large floods pass the test depth: a failed review, not an error
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let env: serde_json::Value = serde_json::from_str(&read(&out.join("envelope.json"))).unwrap();
    assert_eq!(env["total_searches"], 6 * 7 + 6);
    let (runs, grid) = (
        env["runs"].as_f64().unwrap(),
        env["grid_runs"].as_f64().unwrap(),
    );
    assert!(runs <= grid / 5.0, "{runs} runs against {grid}");
    // A stern-plane jam to dive is the more dangerous the faster the boat goes: the deepest
    // safe start depth falls with speed; a jam to rise the same for the shallowest (broaching).
    let dive = one_band_per_speed(&env, "jam-dive");
    let rise = one_band_per_speed(&env, "jam-rise");
    for w in dive.windows(2) {
        assert!(w[1].2 <= w[0].2, "jam-dive upper bound {w:?}");
    }
    for w in rise.windows(2) {
        assert!(w[1].1 >= w[0].1, "jam-rise lower bound {w:?}");
    }
    assert!(dive[0].2 - dive[6].2 > 30.0, "{dive:?}");
    assert!(rise[6].1 - rise[0].1 > 100.0, "{rise:?}");
    // how long the crew may take to answer the jam falls with speed too
    let delay = one_band_per_speed(&env, "jam-dive-reaction");
    assert!(delay.last().unwrap().2 < delay[0].2, "{delay:?}");
    let html = read(&out.join("report.html"));
    assert!(html.contains("shaded where every one of them is safe (the combined envelope)"));
    assert!(html.contains("Safe operating envelope: events.react.delay_s"));
}
