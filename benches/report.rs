//! Criterion benchmark of the report issue's figure: rendering the report of
//! `campaigns/sweep1000.yaml` (1,000 cases, every trace kept) from its output folder, as
//! `subsim report DIR` does (read results.json and the traces the figures need, render, write
//! report.html atomically). The campaign runs once, untimed, before the samples.

use std::path::Path;
use std::process::Command;

use criterion::{Criterion, criterion_group, criterion_main};
use subsim::report::{ReportOptions, write_report};

fn sweep1000_report(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("subsim-bench-report-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_subsim"))
        .arg("run")
        .arg(root.join("campaigns/sweep1000.yaml"))
        .arg("--out")
        .arg(&out)
        .status()
        .expect("subsim runs");
    // 1: a requirement of the sweep fails, which is what the report is for.
    assert!(matches!(status.code(), Some(0 | 1)), "{status}");
    c.bench_function("sweep1000_report_render", |b| {
        b.iter(|| write_report(&out, &ReportOptions::default()).expect("report written"))
    });
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = sweep1000_report
}
criterion_main!(benches);
