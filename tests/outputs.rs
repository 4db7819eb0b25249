//! The output folder of `subsim run` and `subsim merge`: exit code 4 for outputs that cannot be
//! written, results.json last, a run owning its folder (manifest, stale files, debris), case
//! manifests checked by merge, and `--resume` giving the results of an uninterrupted run.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{ONE_OK_ONE_DIVERGING, root, stderr, subsim, tempdir};
use subsim::output::checksum::sum_file;

/// Four short turning circles (two pass, two fail their advance criterion).
const FOUR: &str = r#"manoeuvres:
  - name: turn
    kind: turning_circle
    with: {duration_s: 60}
    sweep: {speed_kn: [5, 8], rudder_deg: [-20, 20]}
    requirements:
      - {id: REQ-1, metric: advance_m, limit: "<= 2000 m"}
"#;

fn campaign(dir: &Path, body: &str) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let path = dir.join("c.yaml");
    std::fs::write(&path, format!("vessel: {}\n{body}", vessel.display())).unwrap();
    path
}

fn run(c: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["run", c.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend(extra);
    args.extend(["--jobs", "2"]);
    subsim(&args)
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(path)).unwrap()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every file under `dir`, relative, sorted.
fn tree(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, rel: &Path, into: &mut Vec<String>) {
        for e in std::fs::read_dir(root.join(rel)).unwrap() {
            let e = e.unwrap();
            let child = rel.join(e.file_name());
            if e.path().is_dir() {
                walk(root, &child, into);
            } else {
                into.push(child.to_string_lossy().into_owned());
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, Path::new(""), &mut v);
    v.sort();
    v
}

const CASE: &str = "turn-speed_kn=5-rudder_deg=20";

#[test]
fn an_unwritable_out_exits_4_with_the_path_and_the_system_error() {
    let dir = tempdir("outputs-unwritable");
    let c = campaign(&dir, FOUR);
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    for out in [file.clone(), file.join("below")] {
        let o = run(&c, &out, &[]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(4), "{}: {e}", out.display());
        assert!(e.contains(&out.display().to_string()), "{e}");
        assert!(e.contains("os error"), "{e}");
    }
    assert_eq!(read(&file), b"x", "the file is left as it was");
    // A read-only folder (not read-only for a superuser: then there is nothing to check).
    let ro = dir.join("read-only");
    std::fs::create_dir_all(&ro).unwrap();
    set_mode(&ro, 0o555);
    if std::fs::write(ro.join("probe"), b"").is_err() {
        let o = run(&c, &ro, &[]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(4), "{e}");
        assert!(
            e.contains(&ro.display().to_string()) && e.contains("os error"),
            "{e}"
        );
    }
    set_mode(&ro, 0o755);
}

#[cfg(unix)]
fn set_mode(path: &Path, mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).unwrap();
}

#[cfg(not(unix))]
fn set_mode(_: &Path, _: u32) {}

/// Runs subsim with the size of any file it writes limited to `kib` KiB (`ulimit -f`, the
/// signal ignored so that a write past it fails with "File too large" as on a full disk).
#[cfg(unix)]
fn run_with_file_limit(kib: u64, c: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut cmd = Command::new("bash");
    cmd.arg("-c")
        .arg(format!("trap '' XFSZ; ulimit -f {kib}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_subsim"))
        .args(["run", c.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .args(extra)
        .current_dir(root());
    cmd.output().expect("bash runs")
}

#[cfg(unix)]
#[test]
fn a_report_that_cannot_be_written_exits_4_and_leaves_no_results_json() {
    let dir = tempdir("outputs-report-full");
    // One case passes, one diverges (exit 3 on its own): an output failure outranks it.
    let c = campaign(&dir, ONE_OK_ONE_DIVERGING);
    let whole = dir.join("whole");
    let o = run(&c, &whole, &["--traces", "none"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let report = std::fs::metadata(whole.join("report.html")).unwrap().len();
    let results = std::fs::metadata(whole.join("results.json")).unwrap().len();
    // A limit every other file fits under, the report does not.
    let kib = results / 1024 + 2;
    assert!(kib * 1024 < report, "{results} {report}");
    let out = dir.join("out");
    let o = run_with_file_limit(kib, &c, &out, &["--traces", "none"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{e}");
    assert!(
        e.contains(&out.join("report.html").display().to_string()),
        "{e}"
    );
    assert!(e.contains("File too large"), "{e}");
    assert!(
        !out.join("results.json").exists(),
        "results.json marks a complete folder"
    );
    assert!(
        !names(&out)
            .iter()
            .any(|n| n.contains(".tmp-") || n.contains(".spill-")),
        "{:?}",
        names(&out)
    );
    // A trace that cannot be written is an output failure too.
    let o = run_with_file_limit(kib, &c, &out, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{e}");
    assert!(e.contains("trace.") && e.contains("File too large"), "{e}");
    assert!(!out.join("results.json").exists());
}

/// results.json takes its name (a rename, which sets the file's change time) after every other
/// file of the run is complete.
#[cfg(unix)]
#[test]
fn results_json_is_written_after_every_other_output() {
    use std::os::unix::fs::MetadataExt;
    let dir = tempdir("outputs-last");
    let c = campaign(&dir, FOUR);
    let out = dir.join("out");
    let o = run(&c, &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let changed = |rel: &str| {
        let m = std::fs::metadata(out.join(rel)).unwrap();
        (m.ctime(), m.ctime_nsec())
    };
    let last = changed("results.json");
    for rel in tree(&out) {
        assert!(changed(&rel) <= last, "{rel} written after results.json");
    }
}

#[test]
fn a_rerun_clears_stale_case_folders_and_debris_and_refuses_a_foreign_folder() {
    let dir = tempdir("outputs-stale");
    let c = campaign(&dir, FOUR);
    let out = dir.join("out");
    assert_eq!(run(&c, &out, &[]).status.code(), Some(1));
    assert_eq!(names(&out.join("cases")).len(), 4);
    assert_eq!(
        names(&out),
        [
            "cases",
            "junit.xml",
            "manifest.json",
            "report.html",
            "results.json",
            "timings.json"
        ]
    );
    // The folder cannot be its own baseline: the run empties it first.
    let o = run(&c, &out, &["--baseline", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("the run's own output folder"), "{e}");
    assert!(out.join("results.json").exists(), "nothing is touched");
    // What a killed process leaves, and a file of the user's.
    std::fs::write(out.join("junit.xml.tmp-999999-0"), b"half").unwrap();
    std::fs::write(out.join(".results.json.spill-999999-1"), b"half").unwrap();
    std::fs::write(
        out.join("cases").join(CASE).join("trace.csv.tmp-999999-2"),
        b"",
    )
    .unwrap();
    std::fs::write(out.join("notes.txt"), b"mine").unwrap();
    let o = run(&c, &out, &["--filter", "*rudder_deg=20"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let r = json(&out.join("results.json"));
    assert_eq!(r["cases"].as_array().unwrap().len(), 2);
    assert_eq!(
        names(&out.join("cases")),
        [CASE, "turn-speed_kn=8-rudder_deg=20"],
        "the old case folders are gone"
    );
    assert!(
        !tree(&out)
            .iter()
            .any(|f| f.contains(".tmp-") || f.contains(".spill-")),
        "{:?}",
        tree(&out)
    );
    assert!(!out.join("notes.txt").exists());
    // A folder no subsim run made is refused, and left as it is.
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("thesis.docx"), b"words").unwrap();
    let o = run(&c, &foreign, &[]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&foreign.display().to_string())
            && e.contains("not empty and no subsim run made it"),
        "{e}"
    );
    assert_eq!(names(&foreign), ["thesis.docx"]);
    // An empty folder is taken.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert_eq!(run(&c, &empty, &[]).status.code(), Some(1));
}

#[test]
fn the_run_manifest_names_the_inputs_and_each_case_manifest_its_files() {
    let dir = tempdir("outputs-manifests");
    let c = campaign(&dir, FOUR);
    let out = dir.join("out");
    assert_eq!(
        run(&c, &out, &["--traces", "failed"]).status.code(),
        Some(1)
    );
    let m = json(&out.join("manifest.json"));
    assert_eq!(m["format"], "subsim-run/1");
    assert_eq!(m["inputs"][0]["role"], "campaign");
    assert_eq!(m["inputs"][1]["role"], "vessel");
    let results = json(&out.join("results.json"));
    assert_eq!(m["inputs"][0]["sha256"], results["campaign_sha256"]);
    assert_eq!(m["inputs"][1]["sha256"], results["vessel_sha256"]);
    assert_eq!(m["selection"]["traces"], "failed");
    assert_eq!(m["cases"], 4);
    let mut with_traces = 0;
    // The cases that wrote no file (the passing ones) have their manifests in the journal,
    // one line each, and no folder.
    let journal: Vec<serde_json::Value> = std::fs::read_to_string(out.join("journal.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(journal.len(), 2, "{journal:?}");
    for (i, case) in results["cases"].as_array().unwrap().iter().enumerate() {
        let id = case["id"].as_str().unwrap();
        let folder = out.join("cases").join(id);
        let passed = case["verdicts"][0]["status"] == "pass";
        assert_eq!(folder.exists(), !passed, "{id}");
        let cm = if passed {
            let line = journal.iter().find(|m| m["id"] == id).expect("journalled");
            assert_eq!(line["files"].as_array().map(Vec::len), Some(0));
            line.clone()
        } else {
            json(&folder.join("manifest.json"))
        };
        assert_eq!(cm["format"], "subsim-case/1");
        assert_eq!(
            (cm["index"].as_u64(), cm["id"].as_str()),
            (Some(i as u64), Some(id))
        );
        assert_eq!(
            &cm["record"], case,
            "the manifest holds the record of results.json"
        );
        for f in cm["files"].as_array().unwrap() {
            let path = out.join(f["path"].as_str().unwrap());
            let sum = sum_file(&path).unwrap();
            assert_eq!(f["bytes"].as_u64(), Some(sum.bytes), "{}", path.display());
            assert_eq!(f["xxh64"].as_str(), Some(sum.hex().as_str()));
            with_traces += 1;
        }
    }
    assert_eq!(
        with_traces, 4,
        "trace.csv and trace.mcap of the two failed cases"
    );
}

/// A single run of FOUR in `dir/single` and shards 0/2, 1/2 in `dir/s0`, `dir/s1`.
fn single_and_shards(dir: &Path) -> (PathBuf, PathBuf, [PathBuf; 2]) {
    let c = campaign(dir, FOUR);
    let single = dir.join("single");
    assert_eq!(run(&c, &single, &[]).status.code(), Some(1));
    let shards = [dir.join("s0"), dir.join("s1")];
    for (k, s) in shards.iter().enumerate() {
        let o = run(&c, s, &["--shard", &format!("{k}/2")]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    }
    (c, single, shards)
}

fn merge(out: &Path, shards: &[PathBuf]) -> Output {
    let mut args = vec!["merge", "--out", out.to_str().unwrap()];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    subsim(&args)
}

#[test]
fn merge_verifies_every_shard_file_and_copies_only_what_the_manifests_list() {
    let dir = tempdir("outputs-merge");
    let (_, single, shards) = single_and_shards(&dir);
    // Debris and a stray file in a shard are not merged.
    let case1 = shards[1].join("cases").join(CASE);
    std::fs::write(case1.join("trace.mcap.tmp-999999-0"), b"half").unwrap();
    std::fs::write(case1.join("plot.png"), b"png").unwrap();
    let merged = dir.join("merged");
    let o = merge(&merged, &shards);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("plot.png: no case manifest lists this file; not merged"),
        "{e}"
    );
    assert_eq!(
        read(&single.join("results.json")),
        read(&merged.join("results.json"))
    );
    assert_eq!(
        read(&single.join("junit.xml")),
        read(&merged.join("junit.xml"))
    );
    assert_eq!(
        read(&single.join("manifest.json")),
        read(&merged.join("manifest.json"))
    );
    let without_report =
        |d: &Path| -> Vec<String> { tree(d).into_iter().filter(|f| f != "report.html").collect() };
    assert_eq!(without_report(&single), without_report(&merged));
    // (the case manifests hold each case's timing, which may differ)
    for f in tree(&single.join("cases"))
        .iter()
        .filter(|f| !f.ends_with("manifest.json"))
    {
        assert_eq!(
            read(&single.join("cases").join(f)),
            read(&merged.join("cases").join(f)),
            "{f}"
        );
    }
    // A truncated trace.csv, a missing trace.mcap, a missing case manifest: refused, naming it.
    let csv = case1.join("trace.csv");
    let bytes = read(&csv);
    std::fs::write(&csv, &bytes[..bytes.len() / 2]).unwrap();
    let o = merge(&merged, &shards);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains(&csv.display().to_string()) && e.contains("its case manifest says"),
        "{e}"
    );
    std::fs::write(&csv, &bytes).unwrap();
    let mcap = case1.join("trace.mcap");
    std::fs::remove_file(&mcap).unwrap();
    let o = merge(&merged, &shards);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains(&format!("{}: missing", mcap.display())), "{e}");
    std::fs::remove_file(case1.join("manifest.json")).unwrap();
    let o = merge(&merged, &shards);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains(CASE) && e.contains("no case manifest"), "{e}");
    // A shard without a run manifest is not a subsim output folder.
    std::fs::remove_file(shards[0].join("manifest.json")).unwrap();
    let o = merge(&merged, &shards);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("no manifest.json"), "{e}");
}

#[test]
fn resume_reruns_only_incomplete_cases_and_gives_the_results_of_an_uninterrupted_run() {
    let dir = tempdir("outputs-resume");
    let c = campaign(&dir, FOUR);
    let out = dir.join("out");
    assert_eq!(run(&c, &out, &[]).status.code(), Some(1));
    let (results, junit) = (
        read(&out.join("results.json")),
        read(&out.join("junit.xml")),
    );
    let kept = "turn-speed_kn=8-rudder_deg=-20";
    let kept_csv = out.join("cases").join(kept).join("trace.csv");
    let kept_time = std::fs::metadata(&kept_csv).unwrap().modified().unwrap();
    // As after a kill: one case without its manifest, one with a truncated trace, one without
    // its folder, no results.json, the debris of a write.
    let cases = out.join("cases");
    std::fs::remove_file(cases.join(CASE).join("manifest.json")).unwrap();
    let truncated = cases
        .join("turn-speed_kn=5-rudder_deg=-20")
        .join("trace.mcap");
    let bytes = read(&truncated);
    std::fs::write(&truncated, &bytes[..100]).unwrap();
    std::fs::remove_dir_all(cases.join("turn-speed_kn=8-rudder_deg=20")).unwrap();
    std::fs::remove_file(out.join("results.json")).unwrap();
    std::fs::write(cases.join(kept).join("trace.csv.tmp-999999-0"), b"").unwrap();
    let o = run(&c, &out, &["--resume"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("resume: 1 of 4 case(s) complete"), "{e}");
    assert!(
        e.contains(&format!("case {CASE} runs again: no case manifest")),
        "{e}"
    );
    assert!(e.contains("trace.mcap: 100 bytes"), "{e}");
    assert_eq!(
        read(&out.join("results.json")),
        results,
        "byte-identical results.json"
    );
    assert_eq!(read(&out.join("junit.xml")), junit);
    assert_eq!(
        std::fs::metadata(&kept_csv).unwrap().modified().unwrap(),
        kept_time,
        "the complete case is not run again"
    );
    assert!(!tree(&out).iter().any(|f| f.contains(".tmp-")));
    let t = json(&out.join("timings.json"));
    assert_eq!(t["cases"].as_array().unwrap().len(), 4);
    // A resume of another campaign or selection is refused.
    let o = run(&c, &out, &["--resume", "--traces", "none"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("--resume:") && e.contains("records another run (selection"),
        "{e}"
    );
    // --resume into a new folder is a fresh run.
    let fresh = dir.join("fresh");
    let o = run(&c, &fresh, &["--resume"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(read(&fresh.join("results.json")), results);
    let other = campaign(&dir, &FOUR.replace("2000 m", "1500 m"));
    let o = run(&other, &out, &["--resume"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("campaign") && e.contains("changed since"), "{e}");
}

#[test]
fn resume_after_a_kill_gives_the_results_of_an_uninterrupted_run() {
    let dir = tempdir("outputs-kill");
    let body = r#"manoeuvres:
  - name: turn
    kind: turning_circle
    with: {duration_s: 300}
    sweep: {speed_kn: [5, 6, 7, 8, 9, 10], rudder_deg: [-20, 20]}
"#;
    let c = campaign(&dir, body);
    let whole = dir.join("whole");
    assert_eq!(run(&c, &whole, &[]).status.code(), Some(0));
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_subsim"))
        .args([
            "run",
            c.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
        ])
        .current_dir(root())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Killed once the first case is complete (or at the end, when the machine is fast).
    let first = out.join("cases/turn-speed_kn=5-rudder_deg=-20/manifest.json");
    let t0 = std::time::Instant::now();
    while !first.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let o = run(&c, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        read(&out.join("results.json")),
        read(&whole.join("results.json"))
    );
    assert_eq!(read(&out.join("junit.xml")), read(&whole.join("junit.xml")));
    assert!(
        !tree(&out)
            .iter()
            .any(|f| f.contains(".tmp-") || f.contains(".spill-"))
    );
}

const SAMPLED: &str = r#"uncertainty:
  samples: 3
  traces: 2
  coefficients:
    cross_flow.Cd: {rel_sd: 0.2}
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 6, rudder_deg: -20, duration_s: 60}
    requirements:
      - {id: REQ-1, metric: advance_m, limit: "<= 2000 m"}
"#;

#[test]
fn an_uncertainty_case_lists_its_sample_files_and_resumes_from_them() {
    let dir = tempdir("outputs-sampled");
    let c = campaign(&dir, SAMPLED);
    let out = dir.join("out");
    let o = run(&c, &out, &["--traces", "none"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let results = read(&out.join("results.json"));
    let id = json(&out.join("results.json"))["cases"][0]["id"]
        .as_str()
        .unwrap()
        .to_string();
    let cm = json(&out.join("cases").join(&id).join("manifest.json"));
    let paths: Vec<&str> = cm["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["path"].as_str().unwrap())
        .collect();
    let csv = format!("uncertainty/{id}.csv");
    let sample1 = format!("cases/{id}/samples/1/trace.mcap");
    assert!(
        paths.contains(&csv.as_str()) && paths.contains(&sample1.as_str()),
        "{paths:?}"
    );
    // A damaged sample trace makes the case run again, with the same results.
    std::fs::write(out.join(&sample1), b"damaged").unwrap();
    let o = run(&c, &out, &["--traces", "none", "--resume"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains("resume: 0 of 1 case(s) complete"), "{e}");
    assert_eq!(read(&out.join("results.json")), results);
}

#[cfg(unix)]
#[test]
fn a_sample_trace_that_cannot_be_written_exits_4() {
    let dir = tempdir("outputs-sampled-full");
    let c = campaign(&dir, SAMPLED);
    let whole = dir.join("whole");
    assert_eq!(
        run(&c, &whole, &["--traces", "none"]).status.code(),
        Some(0)
    );
    let results = std::fs::metadata(whole.join("results.json")).unwrap().len();
    let out = dir.join("out");
    let o = run_with_file_limit(results / 1024 + 2, &c, &out, &["--traces", "none"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{e}");
    assert!(e.contains("samples") && e.contains("File too large"), "{e}");
    assert!(!out.join("results.json").exists());
}

#[test]
fn cases_without_traces_keep_their_manifests_in_the_journal_and_resume_and_merge_from_it() {
    let dir = tempdir("outputs-journal");
    let c = campaign(&dir, FOUR);
    let whole = dir.join("whole");
    assert_eq!(
        run(&c, &whole, &["--traces", "none"]).status.code(),
        Some(1)
    );
    assert!(
        !whole.join("cases").exists(),
        "no case folder without files"
    );
    let lines = |out: &Path| -> Vec<serde_json::Value> {
        std::fs::read_to_string(out.join("journal.jsonl"))
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    let journal = lines(&whole);
    let results = json(&whole.join("results.json"));
    assert_eq!(journal.len(), 4);
    for (m, case) in journal.iter().zip(results["cases"].as_array().unwrap()) {
        assert_eq!(
            &m["record"], case,
            "in case order, with the record of results.json"
        );
    }
    // As after a kill in the middle of the last append: the torn case runs again, the others
    // are taken from the journal.
    let out = dir.join("out");
    assert_eq!(run(&c, &out, &["--traces", "none"]).status.code(), Some(1));
    let text = read(&out.join("journal.jsonl"));
    std::fs::write(out.join("journal.jsonl"), &text[..text.len() - 40]).unwrap();
    std::fs::remove_file(out.join("results.json")).unwrap();
    let o = run(&c, &out, &["--traces", "none", "--resume"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("resume: 3 of 4 case(s) complete"), "{e}");
    assert_eq!(
        read(&out.join("results.json")),
        read(&whole.join("results.json"))
    );
    assert_eq!(lines(&out).len(), 4, "the torn line is replaced");
    // Shards without traces merge from their journals into one journal in case order.
    let shards = [dir.join("s0"), dir.join("s1")];
    for (k, s) in shards.iter().enumerate() {
        let o = run(&c, s, &["--traces", "none", "--shard", &format!("{k}/2")]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    }
    let merged = dir.join("merged");
    let o = merge(&merged, &shards);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(
        read(&merged.join("results.json")),
        read(&whole.join("results.json"))
    );
    let records = |j: Vec<serde_json::Value>| -> Vec<serde_json::Value> {
        j.into_iter().map(|m| m["record"].clone()).collect()
    };
    assert_eq!(records(lines(&merged)), records(journal));
    // A shard whose journal lost a case is refused, naming the case.
    let text = std::fs::read_to_string(shards[1].join("journal.jsonl")).unwrap();
    let first = text.lines().next().unwrap().to_string();
    std::fs::write(
        shards[1].join("journal.jsonl"),
        text.replacen(&format!("{first}\n"), "", 1),
    )
    .unwrap();
    let o = merge(&dir.join("merged2"), &shards);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("no case manifest"), "{e}");
}
