//! The binary against hostile or careless input: every reproducer of a crash, a hang or an
//! unbounded resource, and every input error that must be found before anything runs, with the
//! exit code and the position of the message.

mod common;

use std::path::{Path, PathBuf};

use common::{root, stderr, subsim, tempdir};

/// Writes `name` in `dir` with `text`, `VESSEL` replaced by the shipped vessel file.
fn campaign(dir: &Path, name: &str, text: &str) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let path = dir.join(name);
    std::fs::write(&path, text.replace("VESSEL", &vessel.display().to_string())).unwrap();
    path
}

/// A one-case campaign (a short turning circle) with one requirement on `metric`.
fn one_requirement(metric: &str, limit: &str, severity: &str) -> String {
    format!(
        "vessel: VESSEL\ndefaults: {{duration_s: 20}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{speed_kn: 8, rudder_deg: 20}}\n    requirements:\n      - {{id: R1, metric: {metric}, limit: \"{limit}\", severity: {severity}}}\n"
    )
}

/// Runs `subsim run FILE --out DIR/out` with `extra` arguments.
fn run(file: &Path, dir: &Path, extra: &[&str]) -> std::process::Output {
    let out = dir.join("out");
    let mut args = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    subsim(&args)
}

fn code(o: &std::process::Output) -> Option<i32> {
    o.status.code()
}

#[test]
fn a_filter_of_many_stars_answers_at_once() {
    let stars = format!("{}x", "*".repeat(30));
    let o = subsim(&[
        "run",
        "campaigns/nightly.yaml",
        "--list",
        "--filter",
        &stars,
    ]);
    assert_eq!(code(&o), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no case selected"), "{}", stderr(&o));
    let o = subsim(&[
        "run",
        "campaigns/nightly.yaml",
        "--list",
        "--filter",
        "*****t*u*r*n*****",
    ]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("turning"));
}

#[test]
fn a_long_operator_chain_in_a_limit_is_refused_at_its_position() {
    let dir = tempdir("hostile-limit-chain");
    for terms in [15_000, 100_000] {
        let limit = format!("<= {} m", vec!["1"; terms].join("+"));
        let file = campaign(
            &dir,
            "chain.yaml",
            &one_requirement("tactical_diameter_m", &limit, "required"),
        );
        let o = run(&file, &dir, &[]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{}", &e[..e.len().min(2000)]);
        assert!(
            e.contains(
                "chain.yaml:8:257: manoeuvres[0].requirements[0].limit: limit longer than 200 tokens"
            ),
            "{}",
            &e[..e.len().min(2000)]
        );
        assert!(!dir.join("out/results.json").exists());
    }
}

fn values(n: usize, from: f64, step: f64) -> String {
    let v: Vec<String> = (0..n)
        .map(|i| format!("{}", from + step * i as f64))
        .collect();
    format!("[{}]", v.join(", "))
}

#[test]
fn a_billion_case_sweep_is_refused_at_once_naming_its_size() {
    let dir = tempdir("hostile-billion");
    let text = format!(
        "vessel: VESSEL\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    sweep:\n      speed_kn: {}\n      rudder_deg: {}\n      heading_deg: {}\n",
        values(1000, 1.0, 0.01),
        values(1000, -30.0, 0.05),
        values(1000, 0.0, 0.3)
    );
    let file = campaign(&dir, "billion.yaml", &text);
    for extra in [&["--list"][..], &[][..]] {
        let started = std::time::Instant::now();
        let o = run(&file, &dir, extra);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{e}");
        assert!(
            e.contains("billion.yaml:6:17: manoeuvres[0].sweep: manoeuvre `turn` has 1000000000 cases (speed_kn: 1000 x rudder_deg: 1000 x heading_deg: 1000); the maximum is 100000 cases"),
            "{e}"
        );
        assert!(started.elapsed().as_secs() < 60);
    }
    assert!(!dir.join("out").exists());
}

#[test]
fn max_cases_counts_every_manoeuvre_and_the_flag_raises_it() {
    let dir = tempdir("hostile-max-cases");
    let text = "vessel: VESSEL\ndefaults: {duration_s: 5}\nmanoeuvres:\n  - name: a\n    kind: turning_circle\n    sweep: {speed_kn: [4, 8, 12], rudder_deg: [-20, 20]}\n  - name: b\n    kind: straight_line\n    cases: [{speed_kn: 4}, {speed_kn: 8}]\n";
    let file = campaign(&dir, "eight.yaml", text);
    let o = run(&file, &dir, &["--list", "--max-cases", "7"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("eight.yaml:1:9: manoeuvres: the campaign has 8 cases (a 6, b 2); the maximum is 7 cases (`subsim run --max-cases N` raises it)"),
        "{e}"
    );
    let o = run(&file, &dir, &["--list", "--max-cases", "5"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("manoeuvres[0].sweep: manoeuvre `a` has 6 cases (speed_kn: 3 x rudder_deg: 2)"),
        "{e}"
    );
    let o = run(&file, &dir, &["--list", "--max-cases", "8"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("8 of 8 cases"));
    let o = run(&file, &dir, &["--list", "--max-cases", "0"]);
    assert_eq!(code(&o), Some(2), "{}", stderr(&o));
}

/// A campaign naming `vessel` and, when given, a reference file.
fn naming(vessel: &str, reference: Option<&str>) -> String {
    let reference = reference
        .map(|r| format!("    reference: {{file: {r}, channels: {{z0_m: {{band: 1}}}}}}\n"))
        .unwrap_or_default();
    format!(
        "vessel: {vessel}\ndefaults: {{duration_s: 5}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{speed_kn: 8, rudder_deg: 20}}\n{reference}"
    )
}

#[test]
fn input_files_that_are_not_regular_files_are_refused_before_reading() {
    let dir = tempdir("hostile-dev-zero");
    // `subsim run /dev/zero`
    let o = run(Path::new("/dev/zero"), &dir, &[]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("/dev/zero: cannot read the campaign: not a regular file (a character device)"),
        "{e}"
    );
    // `vessel: /dev/zero`, and a directory
    for (vessel, what) in [("/dev/zero", "a character device"), ("/tmp", "a directory")] {
        let file = campaign(&dir, "vessel.yaml", &naming(vessel, None));
        let o = run(&file, &dir, &[]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{e}");
        assert!(
            e.contains(&format!("vessel.yaml:1:9: vessel: cannot read the vessel file {vessel}: not a regular file ({what})")),
            "{e}"
        );
    }
    // `reference: /dev/zero`, and a FIFO (opening it would wait for a writer)
    let fifo = dir.join("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    let mut refs = vec![("/dev/zero".to_string(), "a character device")];
    if made.is_ok_and(|s| s.success()) {
        refs.push((fifo.display().to_string(), "a FIFO"));
    }
    for (reference, what) in refs {
        let file = campaign(&dir, "reference.yaml", &naming("VESSEL", Some(&reference)));
        let o = run(&file, &dir, &[]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{e}");
        assert!(
            e.contains(&format!("reference.yaml:7:23: manoeuvres[0].reference.file: {reference}: cannot read: not a regular file ({what})")),
            "{e}"
        );
    }
    assert!(!dir.join("out").exists());
}

#[test]
fn input_files_above_the_size_limit_are_refused_before_reading() {
    let dir = tempdir("hostile-large");
    let big = dir.join("big.yaml");
    // Sparse: 9 MiB of size, no data written.
    std::fs::File::create(&big)
        .unwrap()
        .set_len(9 << 20)
        .unwrap();
    let o = run(&big, &dir, &[]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("big.yaml: cannot read the campaign: the file has 9437184 bytes, more than the 8 MiB an input file may have"),
        "{e}"
    );
    let file = campaign(&dir, "vessel.yaml", &naming(big.to_str().unwrap(), None));
    let o = run(&file, &dir, &[]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("vessel.yaml:1:9: vessel: cannot read the vessel file"),
        "{e}"
    );
    assert!(e.contains("more than the 8 MiB"), "{e}");
}

/// The shipped vessel file with `from` replaced by `to`, written into `dir`.
fn edited_vessel(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("coefficients/flipper_topolino.yaml")).unwrap();
    assert!(text.contains(from), "{from}");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

/// A campaign of a 600 s turning circle and a 60 s straight line on `vessel`, with `extra`
/// lines at the top level.
fn two_manoeuvres(vessel: &Path, extra: &str) -> String {
    format!(
        "vessel: {}\n{extra}defaults: {{duration_s: 600}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{speed_kn: 8, rudder_deg: 20}}\n  - name: straight\n    kind: straight_line\n    with: {{speed_kn: 8, duration_s: 60}}\n",
        vessel.display()
    )
}

#[test]
fn a_billion_vortex_points_are_refused_at_their_line() {
    let dir = tempdir("hostile-n-points");
    for (written, message) in [
        ("1000000000", "vortex.n_points: must be <= 10000"),
        ("1e9", "vortex.n_points: expected an integer"),
    ] {
        let vessel = edited_vessel(
            &dir,
            "boat.yaml",
            "  n_points: 20\n",
            &format!("  n_points: {written}\n"),
        );
        let file = campaign(&dir, "c.yaml", &two_manoeuvres(&vessel, ""));
        let o = run(&file, &dir, &[]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{e}");
        assert!(e.contains(&format!("boat.yaml:310:13: {message}")), "{e}");
    }
}

#[test]
fn absurd_coefficients_end_as_budget_exceeded_and_the_rest_of_the_campaign_runs() {
    let dir = tempdir("hostile-budget");
    for (key, from, to) in [
        ("M_vw", "  M_vw: 0.0\n", "  M_vw: -1e8\n"),
        ("M_qabsq", "  M_qabsq: 0.0\n", "  M_qabsq: -1e8\n"),
    ] {
        let vessel = edited_vessel(&dir, &format!("{key}.yaml"), from, to);
        // A small budget keeps the test short; the default ends these runs within seconds too.
        let file = campaign(
            &dir,
            "c.yaml",
            &two_manoeuvres(&vessel, "budget: {rhs_evaluations: 20000}\n"),
        );
        let started = std::time::Instant::now();
        let o = run(&file, &dir, &["--traces", "none"]);
        let e = stderr(&o);
        assert!(started.elapsed().as_secs() < 120, "{key}: {e}");
        let results: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("out/results.json")).unwrap())
                .unwrap();
        let outcomes: Vec<&str> = results["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["outcome"]["kind"].as_str().unwrap())
            .collect();
        assert!(
            outcomes.contains(&"budget_exceeded"),
            "{key}: {outcomes:?} {e}"
        );
        assert_eq!(outcomes.len(), 2, "{key}: the other case still runs");
        assert_eq!(code(&o), Some(3), "{key}: {e}");
        assert!(
            e.contains("budget exceeded at t = ")
                && e.contains("work budget of 20000 right-hand-side evaluations used up"),
            "{key}: {e}"
        );
        // The vessel loader says why, without refusing the file.
        assert!(
            e.contains(&format!("warning: {}:", vessel.display()))
                && e.contains(&format!("hydrodynamics.{key}")),
            "{key}: {e}"
        );
    }
}

#[test]
fn a_budget_is_refused_when_zero_and_the_manoeuvre_budget_replaces_the_campaign_one() {
    let dir = tempdir("hostile-budget-keys");
    let text = "vessel: VESSEL\nbudget: {rhs_evaluations: 0}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {speed_kn: 8, rudder_deg: 20}\n    budget: {rhs_evaluation: 5}\n";
    let file = campaign(&dir, "c.yaml", text);
    let o = run(&file, &dir, &["--list"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    // Both problems of the file, each at its own position.
    assert!(
        e.contains(
            "c.yaml:7:14: manoeuvres[0].budget.rhs_evaluation: unknown key `rhs_evaluation`"
        ),
        "{e}"
    );
    assert!(
        e.contains("c.yaml:2:27: budget.rhs_evaluations: must be >= 1, found 0"),
        "{e}"
    );
    let text = "vessel: VESSEL\nbudget: {rhs_evaluations: 0}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {speed_kn: 8, rudder_deg: 20, duration_s: 50}\n    budget: {rhs_evaluations: 100}\n  - name: straight\n    kind: straight_line\n    with: {speed_kn: 8, duration_s: 50}\n";
    let file = campaign(&dir, "c.yaml", text);
    let o = run(&file, &dir, &["--list"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("c.yaml:2:9: budget.rhs_evaluations: expected a positive whole number"),
        "{e}"
    );
    let file = campaign(
        &dir,
        "c.yaml",
        &text.replace("budget: {rhs_evaluations: 0}\n", ""),
    );
    let o = run(&file, &dir, &["--traces", "none"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(3), "{e}");
    assert!(
        e.contains("turn-") || e.contains("turn:") || e.contains("turn "),
        "{e}"
    );
    assert!(
        e.contains("work budget of 100 right-hand-side evaluations used up"),
        "{e}"
    );
    assert!(e.contains("| cases | pass | fail | errors |"), "{e}");
}

#[test]
fn a_case_timeout_ends_the_case_as_non_deterministic_budget_exceeded() {
    let dir = tempdir("hostile-timeout");
    let file = campaign(
        &dir,
        "c.yaml",
        &two_manoeuvres(&root().join("coefficients/flipper_topolino.yaml"), ""),
    );
    let o = run(
        &file,
        &dir,
        &["--traces", "none", "--case-timeout-s", "1e-9"],
    );
    let e = stderr(&o);
    assert_eq!(code(&o), Some(3), "{e}");
    assert!(
        e.contains("wall-clock limit of 0.000000001 s reached (--case-timeout-s;"),
        "{e}"
    );
    assert!(e.contains("not deterministic"), "{e}");
    let o = run(&file, &dir, &["--list", "--case-timeout-s", "-1"]);
    assert_eq!(code(&o), Some(2), "{}", stderr(&o));
}

#[test]
fn ten_thousand_jobs_are_clamped_to_the_machine_with_a_warning() {
    let dir = tempdir("hostile-jobs");
    let file = campaign(
        &dir,
        "c.yaml",
        &one_requirement("tactical_diameter_m", "<= 100 L", "advisory"),
    );
    let o = run(&file, &dir, &["--jobs", "10000", "--traces", "none"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(0), "{e}");
    assert!(e.contains("warning: --jobs 10000: more than the"), "{e}");
}

#[test]
fn output_errors_say_cannot_once() {
    let dir = tempdir("hostile-cannot");
    let file = campaign(
        &dir,
        "c.yaml",
        &one_requirement("tactical_diameter_m", "<= 100 L", "advisory"),
    );
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, "x").unwrap();
    let out = blocker.join("out");
    let o = subsim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert_ne!(code(&o), Some(0), "{e}");
    assert!(e.contains(": cannot create the output folder: "), "{e}");
    assert!(!e.contains("cannot cannot"), "{e}");
}

#[test]
fn manoeuvre_names_are_valid_path_components() {
    let dir = tempdir("hostile-names");
    let long = "n".repeat(101);
    for (name, message) in [
        ("..", "`..` cannot be a manoeuvre name"),
        (".", "`.` cannot be a manoeuvre name"),
        ("\"a/b\"", "expected a name of letters, digits"),
        ("\"\"", "expected a name of letters, digits"),
        (long.as_str(), "the name has 101 bytes, more than the 100"),
    ] {
        let text = format!(
            "vessel: VESSEL\nmanoeuvres:\n  - name: {name}\n    kind: straight_line\n    with: {{speed_kn: 8}}\n"
        );
        let file = campaign(&dir, "c.yaml", &text);
        let o = run(&file, &dir, &["--list"]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{name}: {e}");
        assert!(
            e.contains(&format!("c.yaml:3:11: manoeuvres[0].name: {message}")),
            "{name}: {e}"
        );
    }
    let text = format!(
        "vessel: VESSEL\nmanoeuvres:\n  - name: {}\n    kind: straight_line\n    with: {{speed_kn: 8}}\n",
        "n".repeat(100)
    );
    let o = run(&campaign(&dir, "c.yaml", &text), &dir, &["--list"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
}

#[test]
fn limits_that_cannot_be_evaluated_are_refused_before_running_whatever_the_severity() {
    let dir = tempdir("hostile-unevaluable");
    for limit in ["<= 1/0 L", "<= 1/(V-V) m", "<= L/(L-62)"] {
        for severity in ["advisory", "required"] {
            let file = campaign(
                &dir,
                "c.yaml",
                &one_requirement("tactical_diameter_m", limit, severity),
            );
            let o = run(&file, &dir, &[]);
            let e = stderr(&o);
            assert_eq!(code(&o), Some(2), "{limit} {severity}: {e}");
            assert!(
                e.contains(&format!(
                    "c.yaml:8:54: manoeuvres[0].requirements[0].limit: limit `{limit}` cannot be evaluated for L = 62 m, V = 4.116 m/s: the bound is inf, not a finite number (case `turn`)"
                )),
                "{limit} {severity}: {e}"
            );
            assert!(!dir.join("out").exists(), "nothing runs");
        }
    }
}

#[test]
fn a_metric_the_case_never_computes_is_refused_before_running() {
    let dir = tempdir("hostile-impossible-metric");
    let text = "vessel: VESSEL\ndefaults: {duration_s: 20}\nmanoeuvres:\n  - name: zz\n    kind: zigzag\n    with: {plane: horizontal, deflection_deg: 10, switch_deg: 10}\n    sweep: {speed_kn: [4, 8]}\n    requirements:\n      - {id: R1, metric: first_depth_overshoot_m, limit: \"<= 3 m\", severity: advisory}\n";
    let file = campaign(&dir, "c.yaml", text);
    let o = run(&file, &dir, &["--list"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("c.yaml:9:26: manoeuvres[0].requirements[0].metric: metric `first_depth_overshoot_m` is never computed for this manoeuvre's cases (2 of 2 cases, the first `zz-speed_kn=4`), so the requirement could never be judged"),
        "{e}"
    );
    // The same metric on a vertical zig-zag is computed.
    let file = campaign(&dir, "c.yaml", &text.replace("horizontal", "vertical"));
    let o = run(&file, &dir, &["--list"]);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    // A closed-loop metric needs the autopilot.
    let file = campaign(
        &dir,
        "c.yaml",
        &one_requirement("max_depth_error_m", "<= 5 m", "required"),
    );
    let o = run(&file, &dir, &["--list"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("metric `max_depth_error_m` is never computed"),
        "{e}"
    );
}

/// A trace-CSV reference with the rows `times` (every other value 0).
fn trace_reference(dir: &Path, times: &[&str]) -> PathBuf {
    let header = subsim::output::CSV_HEADER;
    let width = header.split(',').count();
    let mut text = format!("{header}\n");
    for t in times {
        let mut row = vec!["0"; width];
        row[0] = t;
        text += &row.join(",");
        text += "\n";
    }
    let path = dir.join("ref.trace.csv");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_broken_trace_csv_reference_is_refused_before_running_at_its_line() {
    let dir = tempdir("hostile-trace-reference");
    for (times, at) in [
        (
            &["0", "1", "1"][..],
            "ref.trace.csv:4: column 1 `t_s`: t = 1 s does not come after the previous row's t = 1 s",
        ),
        (
            &["0", "2", "1"][..],
            "ref.trace.csv:4: column 1 `t_s`: t = 1 s does not come after the previous row's t = 2 s",
        ),
        (
            &["0", "NaN"][..],
            "ref.trace.csv:3: column 1 `t_s`: `NaN` is not a finite number",
        ),
        (
            &["0", "inf"][..],
            "ref.trace.csv:3: column 1 `t_s`: `inf` is not a finite number",
        ),
        (
            &[][..],
            "ref.trace.csv: no data rows: the file has only its header line",
        ),
    ] {
        let reference = trace_reference(&dir, times);
        let file = campaign(
            &dir,
            "c.yaml",
            &naming("VESSEL", Some(reference.to_str().unwrap())),
        );
        let o = run(&file, &dir, &[]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{times:?}: {e}");
        assert!(
            e.contains("c.yaml:7:23: manoeuvres[0].reference.file: ") && e.contains(at),
            "{times:?}: {e}"
        );
        assert!(!dir.join("out").exists(), "nothing runs");
    }
    // A NaN in another channel too.
    let reference = trace_reference(&dir, &["0", "1"]);
    let text = std::fs::read_to_string(&reference).unwrap();
    std::fs::write(&reference, text.replacen(",0,", ",nan,", 1)).unwrap();
    let file = campaign(
        &dir,
        "c.yaml",
        &naming("VESSEL", Some(reference.to_str().unwrap())),
    );
    let o = run(&file, &dir, &["--list"]);
    let e = stderr(&o);
    assert_eq!(code(&o), Some(2), "{e}");
    assert!(
        e.contains("ref.trace.csv:2: column 2 `x0_m`: `nan` is not a finite number"),
        "{e}"
    );
}

#[test]
fn only_true_and_false_are_booleans_in_campaigns_as_in_vessel_files() {
    let dir = tempdir("hostile-booleans");
    for word in ["yes", "no", "on", "off", "y", "n"] {
        let text = format!(
            "vessel: VESSEL\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{speed_kn: 8, rudder_deg: 20, cross_flow: {word}}}\n"
        );
        let o = run(&campaign(&dir, "c.yaml", &text), &dir, &["--list"]);
        let e = stderr(&o);
        assert_eq!(code(&o), Some(2), "{word}: {e}");
        assert!(
            e.contains(&format!(
                "c.yaml:5:53: manoeuvres[0].with.cross_flow: expected true or false, found \"{word}\""
            )),
            "{word}: {e}"
        );
        let text = format!(
            "vessel: VESSEL\ndefaults: {{vortex: {word}}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {{speed_kn: 8, rudder_deg: 20}}\n"
        );
        let o = run(&campaign(&dir, "c.yaml", &text), &dir, &["--list"]);
        assert_eq!(code(&o), Some(2), "{word}: {}", stderr(&o));
        assert!(stderr(&o).contains("c.yaml:2:"), "{word}: {}", stderr(&o));
        // The vessel file refuses them too.
        let vessel = edited_vessel(
            &dir,
            "boat.yaml",
            "  stern_coefficients_per_plane: true\n",
            &format!("  stern_coefficients_per_plane: {word}\n"),
        );
        let o = run(
            &campaign(&dir, "c.yaml", &naming(vessel.to_str().unwrap(), None)),
            &dir,
            &["--list"],
        );
        assert_eq!(code(&o), Some(2), "{word}: {}", stderr(&o));
    }
    // `control: off` is the word `off`, read as the autopilot off.
    let text = "vessel: VESSEL\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    with: {speed_kn: 8, rudder_deg: 20, control: off, cross_flow: true}\n";
    let o = run(&campaign(&dir, "c.yaml", text), &dir, &["--list"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(code(&o), Some(0), "{}", stderr(&o));
    assert!(out.contains(r#""control":"off""#), "{out}");
}
