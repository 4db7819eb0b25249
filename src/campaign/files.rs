//! The files of a finished run: results.json, timings.json and junit.xml (the verdicts mapped by
//! [`super::junit`]).

use std::path::Path;

use super::junit::junit_report;
use super::results::{Results, Timings};
use crate::output::junit::write_junit;
use crate::output::{OutputError, write_json_atomic};

/// Writes results.json, timings.json and junit.xml into `out`.
pub fn write_all(out: &Path, results: &Results, timings: &Timings) -> Result<(), OutputError> {
    write_json_atomic(out.join("results.json"), results)?;
    write_json_atomic(out.join("timings.json"), timings)?;
    write_junit(out.join("junit.xml"), &junit_report(results))?;
    Ok(())
}
