//! The extra trace channels of a run (`Sample::extra`, named by `RunSummary::channels`) reach
//! both trace files: as columns after the 26 of `trace.csv` and as fields after the 26 channels
//! of the `/sample` messages of `trace.mcap`; a run without them writes the 26 columns only.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use subsim::commands::bench::turning_circle_400s;
use subsim::output::{CSV_HEADER, CsvTraceWriter, McapTraceWriter, SAMPLE_TOPIC};
use subsim::physics::contribution::{Contribution, ExtraState};
use subsim::physics::dynamics::Commands;
use subsim::physics::forces::Wrench;
use subsim::physics::sample::Sample;
use subsim::physics::simulate::{RunSummary, simulate};
use subsim::physics::state::State;
use subsim::physics::vessel::Vessel;

/// No force; one state, the elapsed time (x' = 1), traced as `clock_s`.
#[derive(Debug)]
struct Clock {
    states: Vec<ExtraState>,
    channels: Vec<String>,
}

impl Contribution for Clock {
    fn name(&self) -> &str {
        "clock"
    }
    fn states(&self) -> &[ExtraState] {
        &self.states
    }
    fn evaluate(
        &self,
        _t: f64,
        _s: &State,
        _commands: &Commands,
        _x: &[f64],
        _f: &mut Wrench,
        dx: &mut [f64],
    ) {
        dx[0] = 1.0;
    }
    fn channels(&self) -> &[String] {
        &self.channels
    }
    fn channel_values(&self, _s: &State, x: &[f64], out: &mut [f64]) {
        out[0] = x[0];
    }
}

fn flipper() -> Vessel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    subsim::dataset::load_vessel(&path).expect("vessel").vessel
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("subsim-extra-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn run(vessel: &Vessel) -> (RunSummary, Vec<Sample>) {
    let (setup, mut schedule) = turning_circle_400s(vessel);
    let mut out = Vec::new();
    let summary = simulate(vessel, &setup, &mut schedule, &mut |s| out.push(*s));
    (summary, out)
}

/// Writes both trace files of a run into `dir`, as the campaign runner does.
fn write(dir: &Path, samples: &[Sample], channels: &[String]) {
    let mut csv = CsvTraceWriter::create_with_channels(dir.join("trace.csv"), channels).unwrap();
    let mut mcap = McapTraceWriter::create_with_channels(dir.join("trace.mcap"), channels).unwrap();
    for s in samples {
        csv.write_sample(s).unwrap();
        mcap.write_sample(s).unwrap();
    }
    csv.commit().unwrap();
    mcap.commit().unwrap();
}

/// The doubles of a `/sample` message after its timestamp (field 1), in field order.
fn sample_fields(data: &[u8]) -> Vec<f64> {
    let mut at = 0;
    let mut out = Vec::new();
    let varint = |at: &mut usize| {
        let mut v = 0u64;
        let mut shift = 0;
        loop {
            let b = data[*at];
            *at += 1;
            v |= u64::from(b & 0x7f) << shift;
            if b < 0x80 {
                return v;
            }
            shift += 7;
        }
    };
    let mut number = 1;
    while at < data.len() {
        let key = varint(&mut at);
        assert_eq!(key >> 3, number, "fields in order");
        number += 1;
        match key & 7 {
            1 => {
                out.push(f64::from_bits(u64::from_le_bytes(
                    data[at..at + 8].try_into().unwrap(),
                )));
                at += 8;
            }
            2 => {
                let n = varint(&mut at) as usize;
                at += n;
            }
            w => panic!("wire type {w}"),
        }
    }
    out
}

#[test]
fn csv_and_mcap_carry_the_extra_channel() {
    let mut vessel = flipper();
    vessel.contributions.push(Arc::new(Clock {
        states: vec![ExtraState {
            name: "clock_s".into(),
            atol: f64::INFINITY,
        }],
        channels: vec!["clock_s".into()],
    }));
    let (summary, samples) = run(&vessel);
    assert_eq!(summary.channels, ["clock_s"]);
    let dir = scratch("clock");
    write(&dir, &samples, &summary.channels);

    let text = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(format!("{CSV_HEADER},clock_s").as_str()));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), samples.len());
    for (row, s) in rows.iter().zip(&samples) {
        let fields: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(fields.len(), 27);
        assert_eq!(fields[26].to_bits(), s.extra[0].to_bits(), "t = {}", s.t);
        // the clock integrates x' = 1: it is the time
        assert!((fields[26] - fields[0]).abs() < 1e-9, "t = {}", s.t);
    }

    let bytes = std::fs::read(dir.join("trace.mcap")).unwrap();
    let messages: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == SAMPLE_TOPIC)
        .collect();
    assert_eq!(messages.len(), samples.len());
    for (m, s) in messages.iter().zip(&samples) {
        let fields = sample_fields(&m.data);
        assert_eq!(fields.len(), 27, "26 channels and clock_s");
        assert_eq!(fields[0], s.t);
        assert_eq!(fields[26].to_bits(), s.extra[0].to_bits(), "t = {}", s.t);
    }
    let schema = messages[0].channel.schema.as_ref().unwrap();
    assert_eq!(schema.name, "subsim.Sample");
    assert!(
        schema.data.windows(7).any(|w| w == b"clock_s"),
        "the schema names the channel"
    );
}

#[test]
fn a_run_without_extra_channels_writes_the_26_columns() {
    let (summary, samples) = run(&flipper());
    assert!(summary.channels.is_empty());
    let dir = scratch("plain");
    write(&dir, &samples, &summary.channels);
    let text = std::fs::read_to_string(dir.join("trace.csv")).unwrap();
    assert_eq!(text.lines().next(), Some(CSV_HEADER));
    let back = subsim::output::read_trace_csv(dir.join("trace.csv")).unwrap();
    assert_eq!(back.len(), samples.len());
}
