//! The nightly job: `subsim report --pdf` (headless Chromium), `--history` (the trend across
//! runs) and `examples/nightly/nightly.sh` run twice on two vessel variants.
//!
//! The Chromium checks need the Debian packages `chromium` and `poppler-utils`; without them
//! those tests print why and pass (CI installs them).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{Scratch, find_tool};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The smoke campaign of the nightly job (a few cases, a few milliseconds).
fn smoke() -> PathBuf {
    root().join("examples/nightly/smoke.yaml")
}

/// `subsim ARGS` in the project root with the environment changes `env` (`None` removes).
fn subsim(args: &[&str], env: &[(&str, Option<&str>)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_subsim"));
    cmd.args(args).current_dir(root());
    for (k, v) in env {
        match v {
            Some(v) => cmd.env(k, v),
            None => cmd.env_remove(k),
        };
    }
    cmd.output().expect("the subsim binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tempdir(name: &str) -> Scratch {
    common::scratch(&format!("nightly-{name}"))
}

fn browser() -> Option<PathBuf> {
    common::chromium_bin()
}

/// Runs the smoke campaign into `out`; returns the exit code.
fn run_smoke(out: &Path) -> i32 {
    let o = subsim(
        &[
            "run",
            smoke().to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(out.join("report.html").exists(), "{}", stderr(&o));
    o.status.code().unwrap()
}

/// Files of `dir` whose names contain `.tmp-` (left-over temporary files).
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

#[test]
fn report_pdf_prints_the_report_with_headless_chromium() {
    let Some(_) = browser() else {
        println!("SKIPPED: chromium is not installed (apt-get install -y chromium poppler-utils)");
        return;
    };
    let out = tempdir("pdf");
    run_smoke(&out);
    let o = subsim(
        &["report", out.to_str().unwrap(), "--pdf"],
        &[("SUBSIM_CHROMIUM", None)],
    );
    let pdf = out.join("report.pdf");
    assert!(pdf.is_file(), "{}", stderr(&o));
    // The smoke campaign passes its required criteria: exit 0 with the PDF.
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("report.pdf"), "{}", stderr(&o));
    assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
    let bytes = std::fs::read(&pdf).unwrap();
    assert!(bytes.starts_with(b"%PDF-"));
    let Some(pdfinfo) = find_tool(&["pdfinfo"]) else {
        println!("SKIPPED: the page count needs poppler-utils (pdfinfo)");
        return;
    };
    let info = Command::new(pdfinfo).arg(&pdf).output().unwrap();
    assert!(info.status.success(), "pdfinfo: {}", stderr(&info));
    let info = String::from_utf8_lossy(&info.stdout);
    let pages: usize = info
        .lines()
        .find_map(|l| l.strip_prefix("Pages:"))
        .and_then(|n| n.trim().parse().ok())
        .expect("pdfinfo gives the page count");
    assert!(pages >= 1, "{info}");
    assert!(info.contains("(A4)"), "A4 pages: {info}");

    // `run --pdf` prints it too.
    let again = tempdir("pdf-run");
    let o = subsim(
        &[
            "run",
            smoke().to_str().unwrap(),
            "--out",
            again.to_str().unwrap(),
            "--pdf",
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(again.join("report.pdf").is_file(), "{}", stderr(&o));
}

#[test]
fn report_pdf_without_a_browser_names_what_it_looked_for() {
    let out = tempdir("no-browser");
    run_smoke(&out);
    // The override points to nothing.
    let o = subsim(
        &["report", out.to_str().unwrap(), "--pdf"],
        &[("SUBSIM_CHROMIUM", Some("/nonexistent/chromium"))],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("report.pdf: cannot print the report"), "{e}");
    assert!(e.contains("SUBSIM_CHROMIUM=/nonexistent/chromium"), "{e}");
    // Nothing on PATH and no override.
    let o = subsim(
        &["report", out.to_str().unwrap(), "--pdf"],
        &[("SUBSIM_CHROMIUM", None), ("PATH", Some("/nonexistent"))],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("none of chromium, chromium-browser, google-chrome is on PATH"),
        "{e}"
    );
    assert!(!out.join("report.pdf").exists());
    assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
    // report.html was still written (the PDF comes after it).
    assert!(out.join("report.html").is_file());
    // `run --pdf` fails the same way, after writing the run's files.
    let run = tempdir("no-browser-run");
    let o = subsim(
        &[
            "run",
            smoke().to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
            "--pdf",
        ],
        &[("SUBSIM_CHROMIUM", Some("/nonexistent/chromium"))],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(run.join("results.json").is_file());
}

#[test]
fn report_history_draws_the_trend_and_names_an_unreadable_folder() {
    let root = tempdir("history");
    let (a, b, now) = (root.join("n1"), root.join("n2"), root.join("n3"));
    for d in [&a, &b, &now] {
        assert_eq!(run_smoke(d), 0);
    }
    let o = subsim(
        &[
            "report",
            now.to_str().unwrap(),
            "--baseline",
            b.to_str().unwrap(),
            "--history",
            a.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let html = std::fs::read_to_string(now.join("report.html")).unwrap();
    assert!(html.contains("<section id=\"history\" class=\"history\">"));
    // The history folder, then the baseline, then this run.
    let at = |s: &str| html.find(s).unwrap_or_else(|| panic!("no {s}"));
    assert!(at(&a.display().to_string()) < at(&format!("{} (this run)", now.display())));
    assert!(html.contains("3 runs, oldest first"));
    // One worst-margin chart per requirement of the smoke campaign, after the design iteration.
    assert_eq!(
        html.matches("the smallest margin over the cases of each run;")
            .count(),
        5
    );
    assert!(at("id=\"iteration\"") < at("id=\"history\""));
    assert!(at("id=\"history\"") < at("id=\"requirements\""));

    // A history folder without results.json: exit 2, naming it.
    let o = subsim(
        &[
            "report",
            now.to_str().unwrap(),
            "--history",
            root.join("gone").to_str().unwrap(),
            a.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&root.join("gone").join("results.json").display().to_string()),
        "{}",
        stderr(&o)
    );
}

/// Runs examples/nightly/nightly.sh with `args` in the project root, subsim being the binary
/// under test.
fn nightly(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new("bash");
    cmd.arg(root().join("examples/nightly/nightly.sh"))
        .args(args)
        .current_dir(root())
        .env("SUBSIM", env!("CARGO_BIN_EXE_subsim"))
        .env_remove("SOURCE_DATE_EPOCH");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("bash runs the nightly script")
}

/// The design file with the rudder coefficients Y_dr, N_dr and their eta terms times `factor`.
fn rudder_scaled(factor: f64) -> String {
    let text = std::fs::read_to_string(root().join("coefficients/flipper_topolino.yaml")).unwrap();
    let mut scaled = 0;
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            let key = l.trim_start().split(':').next().unwrap_or("");
            match (
                ["Y_dr", "N_dr", "Y_dr_eta", "N_dr_eta"].contains(&key),
                l.split_once(": "),
            ) {
                (true, Some((k, v))) if v.trim().parse::<f64>().is_ok() => {
                    scaled += 1;
                    format!("{k}: {:?}", v.trim().parse::<f64>().unwrap() * factor)
                }
                _ => l.to_string(),
            }
        })
        .collect();
    assert_eq!(scaled, 4, "the four rudder coefficients are in the file");
    lines.join("\n") + "\n"
}

/// The output folders kept in the nightly history, by name.
fn nights(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("history"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn the_nightly_script_keeps_the_history_renders_the_trend_and_fails_only_on_required_criteria() {
    let scratch = tempdir("job");
    let design = scratch.join("design");
    std::fs::create_dir_all(&design).unwrap();
    let vessel = design.join("flipper_topolino.yaml");
    std::fs::copy(root().join("coefficients/flipper_topolino.yaml"), &vessel).unwrap();
    let job = scratch.join("nightly");
    let publish = job.join("publish");
    let smoke = smoke();
    let args = |pdf: &'static str| -> Vec<String> {
        [
            "--campaign",
            smoke.to_str().unwrap(),
            "--vessel",
            design.to_str().unwrap(),
            "--dir",
            job.to_str().unwrap(),
            "--keep",
            "2",
            "--pdf",
            pdf,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let run = |pdf: &'static str| {
        let a = args(pdf);
        nightly(&a.iter().map(String::as_str).collect::<Vec<_>>(), &[])
    };
    let published = |name: &str| std::fs::read_to_string(publish.join(name)).unwrap();

    // Night 1, the design files as they are: the advisory heel criterion fails, every required
    // one passes: exit 0.
    let o = run(if browser().is_some() { "yes" } else { "no" });
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let first = nights(&job);
    assert_eq!(first.len(), 1, "{first:?}");
    assert!(first[0].starts_with("0001-"), "{first:?}");
    let results =
        std::fs::read_to_string(job.join("history").join(&first[0]).join("results.json")).unwrap();
    let results: serde_json::Value = serde_json::from_str(&results).unwrap();
    let advisory_failed = results["cases"].as_array().unwrap().iter().any(|c| {
        c["verdicts"].as_array().unwrap().iter().any(|v| {
            v["id"] == "REQ-TURN-04" && v["severity"] == "advisory" && v["status"] == "fail"
        })
    });
    assert!(advisory_failed, "an advisory criterion failed on night 1");
    let html = published("report.html");
    assert!(
        !html.contains("id=\"iteration\""),
        "no baseline on the first night"
    );
    assert!(!html.contains("id=\"history\""));
    assert!(published("junit.xml").contains("<testsuites"));
    assert_eq!(browser().is_some(), publish.join("report.pdf").is_file());
    // The campaign copy names the design file by its absolute path.
    let copy = std::fs::read_to_string(job.join("inputs/smoke.yaml")).unwrap();
    assert!(
        copy.contains(&format!("vessel: '{}'", vessel.display())),
        "{copy}"
    );

    // Night 2, the rudder forces 20 % smaller: the tight turning criterion fails: exit 1, with
    // night 1 as the baseline and in the trend.
    std::fs::write(&vessel, rudder_scaled(0.8)).unwrap();
    let o = run("no");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let log = stderr(&o);
    assert!(
        log.contains("newly failing: REQ-TURN-07 on turning-circle"),
        "{log}"
    );
    let second = nights(&job);
    assert_eq!(second.len(), 2, "{second:?}");
    assert_eq!(second[0], first[0]);
    assert!(second[1].starts_with("0002-"), "{second:?}");
    let html = published("report.html");
    assert!(html.contains("id=\"iteration\""), "the baseline section");
    assert!(html.contains(&format!(
        "Compared with the run in <span class=\"file\">{}",
        job.join("history").join(&first[0]).display()
    )));
    assert!(html.contains("vessel file (sha256)</td><td class=\"hash\">"));
    assert!(
        html.contains("<section id=\"history\" class=\"history\">"),
        "the trend section"
    );
    assert!(html.contains("2 runs, oldest first"));
    assert!(html.contains("REQ-TURN-07 (tactical_diameter_m, required): the smallest margin"));
    let junit = published("junit.xml");
    assert!(junit.contains("REQ-TURN-07"), "{junit}");
    assert!(
        !publish.join("report.pdf").exists(),
        "no stale PDF beside a new report"
    );
    assert_eq!(published("night.txt").trim(), second[1]);

    // Night 3: the oldest night is rotated out (keep 2); the trend covers the kept nights.
    let o = run("no");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let third = nights(&job);
    assert_eq!(third.len(), 2, "{third:?}");
    assert_eq!(third[0], second[1]);
    assert!(third[1].starts_with("0003-"), "{third:?}");
    let html = published("report.html");
    assert!(html.contains("2 runs, oldest first"));
    assert!(
        !html.contains(&first[0]),
        "the rotated night is gone from the report"
    );

    // Invalid input: exit 2, nothing runs, the history and the publish folder stay as they were.
    let o = nightly(
        &[
            "--campaign",
            scratch.join("missing.yaml").to_str().unwrap(),
            "--dir",
            job.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing.yaml"), "{}", stderr(&o));
    assert_eq!(nights(&job), third);
    assert_eq!(published("night.txt").trim(), third[1]);
}

#[test]
fn the_nightly_script_fails_on_a_case_that_could_not_run_and_on_a_missing_browser() {
    let scratch = tempdir("job-codes");
    let campaign = scratch.join("diverging.yaml");
    // One case completes, one blows up (20 kn, rudder hard over, 10 s fixed steps).
    std::fs::write(
        &campaign,
        format!(
            "name: diverging\nvessel: {}\nmanoeuvres:\n  - name: ok\n    kind: turning_circle\n    with: {{speed_kn: 5, rudder_deg: -20, duration_s: 100}}\n    requirements:\n      - {{id: REQ-1, metric: advance_m, limit: \"<= 200 m\"}}\n  - name: blows-up\n    kind: turning_circle\n    with: {{speed_kn: 20, rudder_deg: -35, duration_s: 100, fixed_step_s: 10}}\n    requirements:\n      - {{id: REQ-2, metric: advance_m, limit: \"<= 200 m\"}}\n",
            root().join("coefficients/flipper_topolino.yaml").display()
        ),
    )
    .unwrap();
    let job = scratch.join("nightly");
    let base = |pdf: &str| {
        vec![
            "--campaign".to_string(),
            campaign.to_str().unwrap().to_string(),
            "--dir".into(),
            job.to_str().unwrap().to_string(),
            "--pdf".into(),
            pdf.to_string(),
        ]
    };
    let o = nightly(
        &base("no").iter().map(String::as_str).collect::<Vec<_>>(),
        &[],
    );
    // A case that could not run leaves its required criterion unjudged: the job fails (3), and
    // the night is kept and published.
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert_eq!(nights(&job).len(), 1);
    assert!(job.join("publish/report.html").is_file());
    assert!(job.join("publish/junit.xml").is_file());

    // --pdf yes without a browser: an output failure (4) outranks the campaign's 3; the report
    // is still published and the night kept.
    let o = nightly(
        &base("yes").iter().map(String::as_str).collect::<Vec<_>>(),
        &[("SUBSIM_CHROMIUM", "/nonexistent/chromium")],
    );
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("SUBSIM_CHROMIUM=/nonexistent/chromium"),
        "{}",
        stderr(&o)
    );
    assert_eq!(nights(&job).len(), 2);
    assert!(job.join("publish/report.html").is_file());
    assert!(!job.join("publish/report.pdf").exists());
}
