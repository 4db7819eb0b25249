//! Helpers shared by the integration tests that run the `subsim` binary.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `subsim` binary in the project root.
pub fn subsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_subsim"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the subsim binary runs")
}

/// A fresh, empty temporary folder named after the test.
pub fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("subsim-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The process's standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `subsim run CAMPAIGN --out OUT EXTRA...`.
pub fn run_into(campaign: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "run",
        campaign.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ];
    args.extend_from_slice(extra);
    subsim(&args)
}

/// A campaign body (after the vessel line) with one case that completes and one that diverges
/// (20 kn, rudder hard over, 10 s fixed steps).
pub const ONE_OK_ONE_DIVERGING: &str = r#"manoeuvres:
  - name: ok
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20, duration_s: 100}
    requirements:
      - {id: REQ-1, metric: advance_m, limit: "<= 200 m"}
  - name: blows-up
    kind: turning_circle
    with: {speed_kn: 20, rudder_deg: -35, duration_s: 100, fixed_step_s: 10}
    requirements:
      - {id: REQ-2, metric: advance_m, limit: "<= 200 m"}
"#;
