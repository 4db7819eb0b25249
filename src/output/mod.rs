//! Output files of a run: the sampled trace (CSV and MCAP) and the run record (`run.json`).
//!
//! Everything here sits at the edge of the crate: [`Sample`] is SI (rad, rad/s) and is converted
//! to the units named in the file (deg, deg/s) exactly once, in [`channels`].
//!
//! - [`TraceSink`]: a trace is streamed sample by sample, so memory does not grow with the run
//!   length; [`FanOut`] feeds several sinks at once.
//! - [`CsvTraceWriter`] / [`read_trace_csv`]: the 26-channel CSV layout of docs/model.md Sec. 12
//!   ([`CSV_HEADER`]), numbers in shortest round-trip form, so output is deterministic.
//! - [`McapTraceWriter`]: `trace.mcap` for Foxglove, protobuf messages with their schemas
//!   embedded: the boat's pose as `foxglove.FrameTransform` on `/tf` ([`world_pose`], z up), and
//!   every channel (the 26 and the run's extra channels) as `subsim.Sample` on `/sample`; log
//!   time = simulation time (docs/traces.md). Written with a small MCAP writer of its own
//!   (`mcap_file`) that compresses whole chunks in one call.
//! - [`AtomicFile`], [`write_atomic`], [`write_json_atomic`]: every file is written to
//!   `<name>.tmp-<pid>-<seq>` in the target directory and renamed on commit; a writer dropped
//!   before commit removes its temporary file, so a reader never sees a half-written file under
//!   the final name.
//!
//! Every error is an [`OutputError`] naming the file.

mod atomic;
mod buffers;
pub mod checksum;
mod csv_trace;
pub mod journal;
pub mod junit;
pub mod manifest;
mod mcap_file;
mod mcap_trace;
mod protobuf;
mod spill;
mod world_pose;
pub mod xml;

use std::path::{Path, PathBuf};

pub use crate::physics::channels::{self, CHANNELS, CSV_HEADER, Channel};
pub use atomic::{AtomicFile, write_atomic, write_json_atomic};
pub use checksum::FileSum;
pub use csv_trace::{CsvTraceWriter, parse_trace_csv, read_trace_channels, read_trace_csv};
pub use mcap_trace::{
    FRAME_TRANSFORM, McapTraceWriter, SAMPLE_SCHEMA, SAMPLE_TOPIC, TF_TOPIC, sample_type,
};
pub use spill::Spill;
pub use world_pose::{BOAT_FRAME, WORLD_FRAME, WorldPose, world_pose};

use crate::physics::sample::{N_EXTRA_CHANNELS, Sample};

/// A failure to write or read an output file. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// An operating-system I/O failure; `action` says what was being done ("create", "write",
    /// "rename to `...`", ...).
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        path: PathBuf,
        action: String,
        #[source]
        source: std::io::Error,
    },
    /// The MCAP library refused a record.
    #[error("{}: MCAP: {source}", path.display())]
    Mcap {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
    /// A value could not be serialized to JSON.
    #[error("{}: JSON: {source}", path.display())]
    Json {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
    /// A sample time that has no place on the MCAP time axis (negative or not finite).
    #[error("{}: sample time t = {t} s cannot be a log time (must be finite and >= 0)", path.display())]
    Time { path: PathBuf, t: f64 },
    /// A malformed trace CSV; `line` is 1-based, `column` is the header name of the column
    /// concerned (or what was expected there).
    #[error("{}:{line}: column `{column}`: {message}", path.display())]
    Csv {
        path: PathBuf,
        line: usize,
        column: String,
        message: String,
    },
    /// A trace CSV without a header line.
    #[error("{}: empty file, expected the header line `{}`", path.display(), CSV_HEADER)]
    EmptyCsv { path: PathBuf },
}

impl OutputError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            OutputError::Io { path, .. }
            | OutputError::Mcap { path, .. }
            | OutputError::Json { path, .. }
            | OutputError::Time { path, .. }
            | OutputError::Csv { path, .. }
            | OutputError::EmptyCsv { path } => path,
        }
    }

    pub(crate) fn io(path: &Path, action: impl Into<String>, source: std::io::Error) -> Self {
        OutputError::Io {
            path: path.to_path_buf(),
            action: action.into(),
            source,
        }
    }
}

/// A consumer of a trace, fed one sample at a time in time order.
///
/// `finish` completes the output (for files: flush, write trailers, rename into place). A sink
/// dropped without `finish` leaves no output under its final name.
pub trait TraceSink: Send {
    /// Append one sample.
    fn write(&mut self, s: &Sample) -> Result<(), OutputError>;
    /// Complete the output. Consumes the sink.
    fn finish(self: Box<Self>) -> Result<(), OutputError>;
}

/// Writes each sample to several sinks, in the order they were added.
///
/// `write` stops at the first failing sink and returns its error. `finish` finishes every sink
/// even when an earlier one fails (so independent files still land) and returns the first error.
#[derive(Default)]
pub struct FanOut {
    sinks: Vec<Box<dyn TraceSink>>,
}

impl FanOut {
    /// A fan-out with no sinks (accepts and discards samples).
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a sink; builder form.
    pub fn with(mut self, sink: Box<dyn TraceSink>) -> Self {
        self.sinks.push(sink);
        self
    }

    /// Add a sink.
    pub fn push(&mut self, sink: Box<dyn TraceSink>) {
        self.sinks.push(sink);
    }

    /// Number of sinks.
    pub fn len(&self) -> usize {
        self.sinks.len()
    }

    /// Whether there are no sinks.
    pub fn is_empty(&self) -> bool {
        self.sinks.is_empty()
    }
}

impl TraceSink for FanOut {
    fn write(&mut self, s: &Sample) -> Result<(), OutputError> {
        self.sinks.iter_mut().try_for_each(|sink| sink.write(s))
    }

    fn finish(self: Box<Self>) -> Result<(), OutputError> {
        let mut first_error = None;
        for sink in self.sinks {
            if let Err(e) = sink.finish() {
                first_error.get_or_insert(e);
            }
        }
        first_error.map_or(Ok(()), Err)
    }
}

/// A trace writer for `path` accepts at most [`N_EXTRA_CHANNELS`] extra channels (the size of
/// [`Sample::extra`]).
fn check_extra_channels(path: &Path, extra: &[String]) -> Result<(), OutputError> {
    if extra.len() > N_EXTRA_CHANNELS {
        return Err(OutputError::io(
            path,
            "write",
            std::io::Error::other(format!(
                "{} extra channels, at most {N_EXTRA_CHANNELS} are supported",
                extra.len()
            )),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    /// Records what it is fed into a shared log; fails on demand.
    struct Probe {
        name: &'static str,
        log: Arc<Mutex<Vec<String>>>,
        fail_write_at: Option<f64>,
        fail_finish: bool,
    }

    impl Probe {
        fn boxed(name: &'static str, log: &Arc<Mutex<Vec<String>>>) -> Box<Self> {
            Box::new(Probe {
                name,
                log: Arc::clone(log),
                fail_write_at: None,
                fail_finish: false,
            })
        }
        fn push(&self, what: String) {
            if let Ok(mut log) = self.log.lock() {
                log.push(what);
            }
        }
        fn error(&self) -> OutputError {
            OutputError::io(Path::new(self.name), "probe", std::io::Error::other("fail"))
        }
    }

    impl TraceSink for Probe {
        fn write(&mut self, s: &Sample) -> Result<(), OutputError> {
            if self.fail_write_at == Some(s.t) {
                return Err(self.error());
            }
            self.push(format!("{} write {}", self.name, s.t));
            Ok(())
        }
        fn finish(self: Box<Self>) -> Result<(), OutputError> {
            self.push(format!("{} finish", self.name));
            if self.fail_finish {
                Err(self.error())
            } else {
                Ok(())
            }
        }
    }

    fn sample(t: f64) -> Sample {
        Sample {
            t,
            ..Sample::default()
        }
    }

    fn log_of(log: &Arc<Mutex<Vec<String>>>) -> Vec<String> {
        log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    #[test]
    fn fan_out_feeds_every_sink_in_order() {
        let log = Arc::new(Mutex::new(Vec::new()));
        let mut fan = Box::new(
            FanOut::new()
                .with(Probe::boxed("a", &log))
                .with(Probe::boxed("b", &log)),
        );
        assert_eq!(fan.len(), 2);
        fan.write(&sample(0.0)).expect("write");
        fan.write(&sample(0.5)).expect("write");
        fan.finish().expect("finish");
        assert_eq!(
            log_of(&log),
            [
                "a write 0",
                "b write 0",
                "a write 0.5",
                "b write 0.5",
                "a finish",
                "b finish"
            ]
        );
    }

    #[test]
    fn fan_out_write_stops_at_first_error() {
        let log = Arc::new(Mutex::new(Vec::new()));
        let mut failing = Probe::boxed("a", &log);
        failing.fail_write_at = Some(0.5);
        let mut fan = FanOut::new().with(failing).with(Probe::boxed("b", &log));
        fan.write(&sample(0.0)).expect("write");
        let err = fan.write(&sample(0.5)).expect_err("a fails");
        assert_eq!(err.path(), Path::new("a"));
        assert_eq!(log_of(&log), ["a write 0", "b write 0"]);
    }

    #[test]
    fn fan_out_finishes_all_and_reports_first_error() {
        let log = Arc::new(Mutex::new(Vec::new()));
        let mut a = Probe::boxed("a", &log);
        a.fail_finish = true;
        let mut c = Probe::boxed("c", &log);
        c.fail_finish = true;
        let fan = Box::new(FanOut::new().with(a).with(Probe::boxed("b", &log)).with(c));
        let err = fan.finish().expect_err("a and c fail");
        assert_eq!(err.path(), Path::new("a"));
        assert_eq!(log_of(&log), ["a finish", "b finish", "c finish"]);
    }

    #[test]
    fn empty_fan_out_accepts_samples() {
        let mut fan = Box::new(FanOut::new());
        assert!(fan.is_empty());
        fan.write(&sample(1.0)).expect("write");
        fan.finish().expect("finish");
    }

    #[test]
    fn error_messages_name_the_file() {
        let e = OutputError::Csv {
            path: PathBuf::from("ref/turn.csv"),
            line: 7,
            column: "psi_deg".into(),
            message: "`abc` is not a number".into(),
        };
        assert_eq!(
            e.to_string(),
            "ref/turn.csv:7: column `psi_deg`: `abc` is not a number"
        );
        let e = OutputError::io(
            Path::new("out/trace.csv"),
            "create",
            std::io::Error::other("disk full"),
        );
        assert_eq!(e.to_string(), "out/trace.csv: cannot create: disk full");
    }
}
