//! Why a report could not be rendered or written.

use crate::campaign::results::ResultsError;
use crate::output::OutputError;

/// Why a report could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// `results.json` (of the run or of the baseline) is missing or not a subsim results file
    /// (the error names the file and the JSON path).
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// A template did not render (a bug of subsim, not of the data).
    #[error("report template: {0}")]
    Template(String),
    /// `report.html` could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `report.pdf` could not be printed (no browser, or the browser failed).
    #[error(transparent)]
    Pdf(#[from] super::pdf::PdfError),
}
