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
