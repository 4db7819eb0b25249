//! What outlives a case once it has run: its record and its times. A leaf, shared by the runner
//! (which makes it) and the results (which collect it).

use super::record::CaseRecord;
use crate::output::FileSum;

/// What a case produced: its record (results.json) and its wall time (timings.json).
#[derive(Debug, Clone)]
pub struct CaseResult {
    pub record: CaseRecord,
    /// Wall time [s].
    pub wall_s: f64,
    /// Stage times [s] (timings.json).
    pub stages: StageTimes,
    /// The files the case wrote, relative to the output folder (`/`-separated), with their
    /// sizes and checksums (for its manifest).
    pub files: Vec<(String, FileSum)>,
    /// A file of the case that could not be written (the path and the system's error): the run's
    /// outputs are incomplete.
    pub output_failure: Option<String>,
}

/// The stage times of one case, kept with its result until timings.json is written.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    pub simulate_s: f64,
    pub metrics_s: f64,
    pub write_s: f64,
}
