//! The `subsim` binary as a user runs it: outputs, exit codes and error messages.

mod common;

use std::path::Path;

use common::{root, stderr, subsim, tempdir};

fn vessel() -> String {
    root()
        .join("coefficients/flipper_topolino.yaml")
        .display()
        .to_string()
}

fn read_csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

const HEADER: &str = "t_s,x0_m,y0_m,z0_m,phi_deg,theta_deg,psi_deg,u_mps,v_mps,w_mps,p_degps,q_degps,r_degps,delta1_deg,delta2_deg,delta3_deg,delta4_deg,deltab_deg,n_rpm,V_mps,dr_deg,ds_deg,beta_deg,J,T_N,Q_Nm";

#[test]
fn simulate_writes_trace_mcap_and_run_record() {
    let out = tempdir("turn");
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--speed-kn",
        "5",
        "--duration-s",
        "300",
        "--rudder-deg",
        "-20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = read_csv(&out.join("trace.csv"));
    assert_eq!(header, HEADER);
    assert_eq!(rows.len(), 601);
    assert!(rows.iter().all(|r| r.len() == 26));
    assert_eq!(rows[600][0], 300.0);
    // The starboard turn of the thesis: y0 grows positive, rudder -20 deg on all planes.
    assert!(rows[200][2] > 50.0);
    assert!((rows[600][20] + 20.0).abs() < 1e-4, "{}", rows[600][20]);
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["outcome"]["kind"], "completed");
    assert!(run["counters"]["rhs_evals"].as_u64().unwrap() > 100);
    assert_eq!(run["vessel_sha256"].as_str().unwrap().len(), 64);
    // The shipped data set gives every coefficient: none is defaulted.
    assert_eq!(run["defaulted_coefficients"], serde_json::json!([]));
    assert!((run["initial_rpm"].as_f64().unwrap() - 49.8755731).abs() < 1e-6);
    let mcap = std::fs::read(out.join("trace.mcap")).unwrap();
    assert!(mcap.starts_with(b"\x89MCAP0\r\n"));
    // No temporary files are left behind.
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 4, "{names:?}");
    // metrics.json: every metric of the manoeuvre with units in the names, and the analytic
    // companions of the data set beside them.
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert!(
        (m["min_depth_m"].as_f64().unwrap() - 197.7).abs() < 0.1,
        "{m}"
    );
    assert!(m["horizontal_stability_criterion"].as_f64().unwrap() < 0.0);
}

#[test]
fn simulate_runs_a_manoeuvre_of_the_library() {
    let out = tempdir("manoeuvre");
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--manoeuvre",
        "turning_circle",
        "--set",
        "rudder_deg=-20",
        "--speed-kn",
        "5",
        "--duration-s",
        "300",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    // thesis_reported.yaml: tactical diameter 152.729 m, advance 123.071 m (tol 0.5 m).
    assert!(
        (m["tactical_diameter_m"].as_f64().unwrap() - 152.729).abs() < 0.5,
        "{m}"
    );
    assert!(
        (m["advance_m"].as_f64().unwrap() - 123.071).abs() < 0.5,
        "{m}"
    );
    // --speed-kn and --set speed_kn are the same start key: conflicting values are an error.
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--manoeuvre",
        "turning_circle",
        "--set",
        "rudder_deg=-20",
        "--set",
        "speed_kn=6",
        "--speed-kn",
        "5",
        "--duration-s",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("disagree"), "{}", stderr(&o));
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--manoeuvre",
        "turning_circle",
        "--set",
        "rudder_dg=-20",
        "--speed-kn",
        "5",
        "--duration-s",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("did you mean `rudder_deg`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn simulate_matches_the_reference_turning_circle() {
    let out = tempdir("ref");
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--speed-kn",
        "5",
        "--duration-s",
        "300",
        "--rudder-deg",
        "-20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = read_csv(&out.join("trace.csv"));
    let (_, reference) = read_csv(&root().join("reference/flipper_topolino/turning_circle.csv"));
    for (a, b) in rows.iter().zip(&reference) {
        let d = ((a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2) + (a[3] - b[3]).powi(2)).sqrt();
        assert!(d < 0.05, "t = {}: {d} m", a[0]);
    }
}

#[test]
fn schedule_file_steps_change_only_what_they_name() {
    let out = tempdir("schedule");
    let schedule = out.join("steps.yaml");
    std::fs::write(&schedule, "- {t_s: 0, bow_deg: 10}\n- {t_s: 100, bow_deg: 5}\n- {t_s: 200, bow_deg: -5}\n- {t_s: 300, bow_deg: -10}\n").unwrap();
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--speed-kn",
        "5",
        "--duration-s",
        "400",
        "--schedule",
        schedule.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, rows) = read_csv(&out.join("trace.csv"));
    let (_, reference) = read_csv(&root().join("reference/flipper_topolino/bowplane_step.csv"));
    let last = (&rows[800], &reference[800]);
    assert!(
        (last.0[3] - last.1[3]).abs() < 0.05,
        "depth {} vs {}",
        last.0[3],
        last.1[3]
    );
    assert!((rows[700][17] + 10.0).abs() < 1e-4, "{}", rows[700][17]);
}

#[test]
fn bad_schedule_names_file_line_and_key() {
    let out = tempdir("badschedule");
    let schedule = out.join("steps.yaml");
    std::fs::write(
        &schedule,
        "- {t_s: 100, bow_deg: 5}\n- {t_s: 150, bow_dge: 5}\n",
    )
    .unwrap();
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--speed-kn",
        "5",
        "--duration-s",
        "300",
        "--schedule",
        schedule.to_str().unwrap(),
        "--out",
        out.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("steps.yaml:2:14:"), "{e}");
    assert!(
        e.contains("bow_dge") && e.contains("did you mean `bow_deg`?"),
        "{e}"
    );
    assert!(!out.join("o/trace.csv").exists());
}

#[test]
fn bad_vessel_file_is_rejected_with_its_position() {
    let dir = tempdir("badvessel");
    let text = std::fs::read_to_string(vessel())
        .unwrap()
        .replace("  X_qabsq: 0.0", "  X_qabq: 0.0");
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, text).unwrap();
    let o = subsim(&[
        "simulate",
        "--vessel",
        bad.to_str().unwrap(),
        "--speed-kn",
        "5",
        "--duration-s",
        "10",
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("bad.yaml:") && e.contains("hydrodynamics.X_qabq"),
        "{e}"
    );
    assert!(e.contains("X_qabsq"), "{e}");
}

#[test]
fn a_diverging_run_exits_3_and_keeps_what_it_computed() {
    let out = tempdir("diverge");
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--speed-kn",
        "20",
        "--duration-s",
        "300",
        "--rudder-deg",
        "-35",
        "--fixed-step-s",
        "10",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("diverged at t = "), "{}", stderr(&o));
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["outcome"]["kind"], "diverged");
    let (_, rows) = read_csv(&out.join("trace.csv"));
    assert!(!rows.is_empty() && rows.len() < 601);
}

#[test]
fn invalid_options_exit_2() {
    let out = tempdir("opts");
    let o = subsim(&[
        "simulate",
        "--vessel",
        &vessel(),
        "--speed-kn",
        "5",
        "--duration-s",
        "-3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--duration-s"), "{}", stderr(&o));
    let o = subsim(&["simulate", "--speed-kn", "5"]);
    assert_eq!(o.status.code(), Some(2), "usage errors exit 2");
}

#[test]
fn bench_prints_its_closing_line() {
    let o = subsim(&["bench", "--iterations", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    let open = lines[lines.len() - 2];
    assert!(open.starts_with("turning_circle_400s median_ms="), "{open}");
    assert!(open.contains(" rhs_evals="), "{open}");
    let hold = lines[lines.len() - 1];
    assert!(
        hold.starts_with("turning_circle_400s_depth_hold median_ms="),
        "{hold}"
    );
    assert!(hold.contains(" ratio_to_open_loop="), "{hold}");
}

#[test]
fn linearise_prints_modes_and_writes_json() {
    let dir = std::env::temp_dir().join(format!("subsim-linearise-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("lin.json");
    let vessel = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/coefficients/flipper_topolino.yaml"
    );
    let o = subsim(&[
        "linearise",
        "--vessel",
        vessel,
        "--speeds",
        "4:16:4",
        "--out",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("quasi-steady"), "{stdout}");
    assert!(
        stdout.contains("16 kn") && stdout.contains("omega_n"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["speeds"].as_array().unwrap().len(), 4);
    assert_eq!(
        v["speeds"][0]["linearisation"]["a"]
            .as_array()
            .unwrap()
            .len(),
        10
    );
    let o = subsim(&["linearise", "--vessel", vessel, "--speeds", "4:2:1"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn simulate_depth_hold_steers_and_traces_the_autopilot() {
    let dir = std::env::temp_dir().join(format!("subsim-depth-hold-{}", std::process::id()));
    let vessel = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/coefficients/flipper_topolino.yaml"
    );
    let o = subsim(&[
        "simulate",
        "--vessel",
        vessel,
        "--duration-s",
        "120",
        "--manoeuvre",
        "turning_circle",
        "--set",
        "speed_kn=8",
        "--set",
        "rudder_deg=-20",
        "--set",
        "start_trim=neutral",
        "--depth-hold",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with(",ap_saturated,ap_depth_ref_m,ap_heading_ref_deg"),
        "{header}"
    );
    let metrics = std::fs::read_to_string(dir.join("metrics.json")).unwrap();
    assert!(metrics.contains("max_depth_error_m"), "{metrics}");
    // without a manoeuvre the flag is a usage error
    let o = subsim(&[
        "simulate",
        "--vessel",
        vessel,
        "--duration-s",
        "10",
        "--speed-kn",
        "5",
        "--depth-hold",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--manoeuvre"), "{}", stderr(&o));
}

#[test]
fn the_run_summary_names_the_requirement_of_each_failed_verdict_in_case_order() {
    let dir = tempdir("summary-ids");
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let campaign = dir.join("c.yaml");
    std::fs::write(
        &campaign,
        format!(
            "vessel: {}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {{speed_kn: [8], rudder_deg: [35, -35, 20]}}
    with: {{duration_s: 120}}
    requirements:
      - {{id: REQ-ADV-SHORT, metric: advance_m, limit: \"<= 10 m\"}}
      - {{id: REQ-TD-OK, metric: tactical_diameter_m, limit: \"<= 10 L\"}}
",
            vessel.display()
        ),
    )
    .unwrap();
    let o = subsim(&[
        "run",
        campaign.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
    let failed: Vec<&str> = text.lines().filter(|l| l.starts_with("fail ")).collect();
    assert_eq!(
        failed,
        [
            "fail turn-speed_kn=8-rudder_deg=35: completed",
            "fail turn-speed_kn=8-rudder_deg=-35: completed",
            "fail turn-speed_kn=8-rudder_deg=20: completed",
        ],
        "{text}"
    );
    let named = text
        .lines()
        .filter(|l| l.trim_start().starts_with("REQ-ADV-SHORT: value "))
        .count();
    assert_eq!(named, 3, "{text}");
    assert!(
        !text.contains("REQ-TD-OK:"),
        "a met requirement is not listed"
    );
}

#[test]
fn a_run_with_a_baseline_prints_the_requirements_that_newly_fail_and_newly_pass() {
    let dir = tempdir("summary-baseline");
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let campaign = |name: &str, adv: &str, td: &str| {
        let path = dir.join(name);
        std::fs::write(
            &path,
            format!(
                "vessel: {}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {{speed_kn: [8], rudder_deg: [35, -35]}}
    with: {{duration_s: 120}}
    requirements:
      - {{id: REQ-ADV, metric: advance_m, limit: \"{adv}\"}}
      - {{id: REQ-TD, metric: tactical_diameter_m, limit: \"{td}\"}}
",
                vessel.display()
            ),
        )
        .unwrap();
        path
    };
    // night 1: the advance fails, the tactical diameter passes; night 2 the other way round
    let (one, two) = (dir.join("one"), dir.join("two"));
    let a = campaign("a.yaml", "<= 10 m", "<= 10 L");
    let b = campaign("b.yaml", "<= 1000 m", "<= 10 m");
    let o = subsim(&["run", a.to_str().unwrap(), "--out", one.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = subsim(&[
        "run",
        b.to_str().unwrap(),
        "--out",
        two.to_str().unwrap(),
        "--baseline",
        one.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    let changes: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("newly "))
        .map(|l| l.split(" (value").next().unwrap())
        .collect();
    assert_eq!(
        changes,
        [
            "newly failing: REQ-TD on turn-speed_kn=8-rudder_deg=35: pass -> fail",
            "newly failing: REQ-TD on turn-speed_kn=8-rudder_deg=-35: pass -> fail",
            "newly passing: REQ-ADV on turn-speed_kn=8-rudder_deg=35: fail -> pass",
            "newly passing: REQ-ADV on turn-speed_kn=8-rudder_deg=-35: fail -> pass",
        ],
        "{err}"
    );
    // without a baseline, no such lines
    assert!(!stderr(&subsim(&["report", one.to_str().unwrap()])).contains("newly "));
}
