//! The nightly job: `subsim report --pdf` (headless Chromium), `--history` (the trend across
//! runs) and `examples/nightly/nightly.sh` run twice on two vessel variants.
//!
//! The Chromium checks need the Debian packages `chromium` and `poppler-utils`; without them
//! those tests print why and pass (CI installs them).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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

/// A scratch folder, removed when the test passes (kept for a look when it fails).
struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn tempdir(name: &str) -> Scratch {
    let d = std::env::temp_dir().join(format!("subsim-nightly-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    Scratch(d)
}

fn find_tool(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    names.iter().find_map(|n| {
        std::env::split_paths(&path)
            .map(|d| d.join(n))
            .find(|p| p.is_file())
    })
}

fn browser() -> Option<PathBuf> {
    find_tool(&["chromium", "chromium-browser", "google-chrome"])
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
