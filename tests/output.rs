//! Output writers through the public API: a run's trace fanned out to CSV and MCAP plus its
//! `run.json`, and the shared reference series read with the trace reader.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use subsim::output::{
    CHANNELS, CsvTraceWriter, FanOut, McapTraceWriter, TraceSink, read_trace_csv, write_json_atomic,
};
use subsim::physics::sample::Sample;

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// A smooth turning-circle-like trace, 0.5 s grid.
fn turning_trace(n: usize) -> Vec<Sample> {
    (0..n)
        .map(|k| {
            let t = k as f64 * 0.5;
            let r = 0.01 * (1.0 - (-t / 20.0).exp());
            let psi = 0.01 * (t - 20.0 * (1.0 - (-t / 20.0).exp()));
            let u = 2.57222 * (1.0 - 0.3 * (1.0 - (-t / 40.0).exp()));
            Sample {
                t,
                x0: 250.0 * psi.sin(),
                y0: 250.0 * (1.0 - psi.cos()),
                z0: 200.0 + 0.01 * t,
                phi: -0.02 * r * t,
                theta: 1e-4,
                psi,
                u,
                v: -0.05 * u * r / 0.01,
                w: 1e-5,
                p: -1e-4,
                q: 0.0,
                r,
                delta: [0.35, 0.35, 0.35, 0.35],
                delta_b: 0.0,
                n: 49.8756,
                speed: u,
                dr: 0.35,
                ds: 0.0,
                beta: 0.05,
                j: 0.6356,
                thrust: 17013.9,
                torque: 9229.94,
                extra: Default::default(),
            }
        })
        .collect()
}

#[derive(serde::Serialize)]
struct RunRecord<'a> {
    case: &'a str,
    samples: usize,
    files: Vec<&'a str>,
    metrics: BTreeMap<&'a str, f64>,
}

/// Writes one run's outputs into `dir` the way a campaign case would.
fn write_run(dir: &Path, samples: &[Sample]) {
    let mut sink: Box<dyn TraceSink> = Box::new(
        FanOut::new()
            .with(Box::new(
                CsvTraceWriter::create(dir.join("trace.csv")).expect("csv"),
            ))
            .with(Box::new(
                McapTraceWriter::create(dir.join("trace.mcap")).expect("mcap"),
            )),
    );
    for s in samples {
        sink.write(s).expect("write sample");
    }
    assert!(!dir.join("trace.csv").exists() && !dir.join("trace.mcap").exists());
    sink.finish().expect("finish");
    let metrics = [("final_psi_deg", samples[samples.len() - 1].psi.to_degrees())]
        .into_iter()
        .collect();
    let record = RunRecord {
        case: "turn_35deg",
        samples: samples.len(),
        files: vec!["trace.csv", "trace.mcap"],
        metrics,
    };
    write_json_atomic(dir.join("run.json"), &record).expect("run.json");
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_run_writes_csv_mcap_and_run_json() {
    let dir = scratch("run_outputs");
    let samples = turning_trace(401);
    write_run(&dir, &samples);
    assert_eq!(listing(&dir), ["run.json", "trace.csv", "trace.mcap"]);

    let back = read_trace_csv(dir.join("trace.csv")).expect("read csv");
    assert_eq!(back.len(), samples.len());
    for (a, b) in samples.iter().zip(&back) {
        for c in &CHANNELS {
            let (x, y) = (c.si(a), c.si(b));
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
                "{} at t = {}: {x:e} vs {y:e}",
                c.name,
                a.t
            );
        }
    }

    let bytes = std::fs::read(dir.join("trace.mcap")).expect("read mcap");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary parses")
        .expect("summary present");
    let mut topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    topics.sort_unstable();
    assert_eq!(topics, ["/sample", "/tf"]);
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, 2 * 401);
    assert_eq!(stats.message_end_time, 200_000_000_000);

    let run: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("run.json")).expect("read run.json"))
            .expect("run.json parses");
    assert_eq!(run["samples"], 401);
    assert_eq!(run["case"], "turn_35deg");
}

#[test]
fn two_runs_write_byte_identical_files() {
    let samples = turning_trace(203);
    let (a, b) = (scratch("determinism_a"), scratch("determinism_b"));
    write_run(&a, &samples);
    write_run(&b, &samples);
    for name in ["trace.csv", "trace.mcap", "run.json"] {
        let x = std::fs::read(a.join(name)).expect("a");
        let y = std::fs::read(b.join(name)).expect("b");
        assert!(x == y, "{name} differs between two identical runs");
    }
}

#[test]
fn an_abandoned_run_leaves_no_trace_files() {
    let dir = scratch("abandoned");
    {
        let mut sink: Box<dyn TraceSink> = Box::new(
            FanOut::new()
                .with(Box::new(
                    CsvTraceWriter::create(dir.join("trace.csv")).expect("csv"),
                ))
                .with(Box::new(
                    McapTraceWriter::create(dir.join("trace.mcap")).expect("mcap"),
                )),
        );
        for s in &turning_trace(100) {
            sink.write(s).expect("write");
        }
        // the case errors out here; the sink is dropped without finish
    }
    assert!(listing(&dir).is_empty(), "{:?}", listing(&dir));
}

/// The reference series of the repository (`reference/flipper_topolino/*.csv`, 6 significant
/// digits) load with the trace reader, sit on the 0.5 s grid of docs/model.md Sec. 13.3, and
/// survive a rewrite unchanged.
#[test]
fn reference_series_load_and_round_trip() {
    let ref_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/flipper_topolino");
    let entries =
        std::fs::read_dir(&ref_dir).unwrap_or_else(|e| panic!("{}: {e}", ref_dir.display()));
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no CSV in {}", ref_dir.display());
    let out = scratch("reference_rewrite");
    for file in &files {
        let samples = read_trace_csv(file).unwrap_or_else(|e| panic!("{e}"));
        assert!(samples.len() > 100, "{}", file.display());
        for (k, s) in samples.iter().enumerate() {
            assert!(
                (s.t - 0.5 * k as f64).abs() < 1e-9,
                "{}: sample {k} at t = {}",
                file.display(),
                s.t
            );
        }
        // every reference run starts at 200 m depth: the z0_m column lands in z0
        assert_eq!(samples[0].z0, 200.0, "{}", file.display());

        let copy = out.join(file.file_name().expect("file name"));
        let mut w = CsvTraceWriter::create(&copy).expect("create");
        for s in &samples {
            w.write_sample(s).expect("write");
        }
        w.commit().expect("commit");
        let again = read_trace_csv(&copy).expect("read copy");
        assert_eq!(again.len(), samples.len());
        for (a, b) in samples.iter().zip(&again) {
            for c in &CHANNELS {
                let (x, y) = (c.value(a), c.value(b));
                assert!(
                    (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
                    "{} {} at t = {}: {x:e} vs {y:e}",
                    file.display(),
                    c.name,
                    a.t
                );
            }
        }
    }
}
