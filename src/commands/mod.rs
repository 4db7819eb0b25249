//! The subcommands of the `subsim` binary, as library functions (the binary only parses the
//! command line, calls these, prints and exits).
//!
//! Exit codes (documented in the README): 0 success (a run completed or ended at a validity
//! limit; every required criterion passed), 1 a required criterion failed, 2 invalid input or
//! usage, 3 a run diverged, exceeded its budget or could not run, 4 an output could not be
//! written (the message names the file and the system's error). When several apply, the first
//! of 2, 4, 3, 1 wins.

pub mod bench;
pub mod linearise;
pub mod merge;
pub mod outdir;
pub mod run;
pub mod shard;
pub mod simulate;

use std::path::PathBuf;

use crate::output::OutputError;
use crate::report::ReportError;

/// A failure of a subcommand, mapped to the exit code.
#[derive(Debug, thiserror::Error)]
pub enum CommandError {
    /// Bad input (files, options): exit 2.
    #[error("{0}")]
    Input(String),
    /// Outputs could not be written: exit 4.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// An output of a case could not be written (the text names the file and the system's
    /// error): exit 4.
    #[error("{0}")]
    OutputFailed(String),
}

/// The exit code of an output that could not be written.
pub const OUTPUT_FAILED: u8 = 4;

impl CommandError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CommandError::Input(_) => 2,
            CommandError::Output(_) | CommandError::OutputFailed(_) => OUTPUT_FAILED,
        }
    }
}

impl From<ReportError> for CommandError {
    /// Unreadable results are bad input (exit 2); a report that cannot be rendered, written or
    /// printed to PDF is an output failure (exit 4).
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::Results(r) => CommandError::Input(r.to_string()),
            ReportError::Output(o) => CommandError::Output(o),
            ReportError::Pdf(p) => CommandError::OutputFailed(p.to_string()),
            ReportError::Template(m) => CommandError::Output(OutputError::Io {
                path: PathBuf::from("report.html"),
                action: "render the report".into(),
                source: std::io::Error::other(m),
            }),
        }
    }
}
