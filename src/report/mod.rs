//! The campaign report: one self-contained `report.html` per output folder, rendered from
//! `results.json` and the case traces (`cases/<id>/trace.csv`), never from live solver state.
//! `subsim run` writes it after `results.json`; `subsim report DIR [--baseline OLD_DIR]`
//! renders it again from the files alone.
//!
//! Data flows in three steps:
//!
//! 1. [`model`]: `results.json` is read into tolerant case records ([`record`]) and turned into
//!    a report model of plain, serialisable view types, every number already formatted for
//!    people: the cover, the requirement table (case x requirement), one section per manoeuvre
//!    in campaign order, the reference comparisons ([`model::Report::comparisons`], filled from
//!    a case's `comparison` field when the comparison stage wrote one; see [`comparison`]) and
//!    the [`appendix`] (data set summary, solver counters per case).
//! 2. [`figures`], [`track`], [`zigzag`] and [`sweep`]: the plots a naval architect expects
//!    per manoeuvre kind, as inline SVG from [`crate::plot`]: the horizontal track with hull
//!    outlines and the advance / transfer / tactical-diameter limits, zig-zag angle and rudder
//!    with the overshoots marked, depth / pitch / planes with the depth limits, speed / rpm /
//!    torque, and for a swept manoeuvre each required metric against speed (one series per
//!    other swept value, at most [`sweep::MAX_SERIES`]). Traces are read for at most
//!    [`ReportOptions::max_traces`] representative cases per manoeuvre and every series is
//!    decimated to [`figures::MAX_POINTS`] points. A trace that is missing or unreadable
//!    becomes a note in the report, not a failure.
//! 3. [`template`]: the model is the context of the Tera templates in `templates/`, compiled
//!    into the binary with `include_str!`, so the report needs nothing at run time. The page has
//!    no external asset and no network access; the only script is a small inline table sorter.
//!    Print CSS lays it out on A4 (`@page { size: A4; margin: 12mm }`), every manoeuvre section
//!    starts a new page and no figure is split by a page break.
//!
//! When the output folder has an `envelope.json`, [`envelope`] adds the "Safe operating
//! envelope" section (diagram and table) from that file alone. When cases carry uncertainty
//! records, [`uncertainty`] adds the "Uncertainty" section (per requirement the metric's CDF
//! with the limit and P(pass), a tornado chart of its drivers, a table) and the cover lists the
//! requirements whose lower bound of P(pass) is below their target (0.95 without one).
//!
//! With a baseline ([`baseline`]), the report starts with the design iteration: changed inputs
//! (campaign and vessel hashes), requirements that newly fail or newly pass, and the metric
//! deltas sorted by relative change.
//!
//! Exit codes: `subsim report` exits with the campaign's code (0, 1 or 3, as `subsim run`), 2
//! when `results.json` is missing or unreadable (also for `--baseline`).
//!
//! The output is deterministic: the same folder and date give the same bytes. The date is
//! [`ReportOptions::date`], else `SOURCE_DATE_EPOCH` (seconds since 1970, UTC), else the clock.

pub mod appendix;
pub mod baseline;
pub mod comparison;
pub mod envelope;
pub mod figures;
pub mod model;
pub mod record;
pub mod sweep;
pub mod template;
pub mod track;
pub mod uncertainty;
pub mod zigzag;

use std::path::{Path, PathBuf};

use crate::campaign::results::{Results, ResultsError};
use crate::output::{OutputError, write_atomic};

pub use template::report_date;

/// What a report is rendered with besides the output folder.
#[derive(Debug, Clone)]
pub struct ReportOptions {
    /// A previous run's output folder to compare with (design iteration).
    pub baseline: Option<PathBuf>,
    /// The date printed on the cover; `None`: [`report_date`] of the environment.
    pub date: Option<String>,
    /// Representative cases whose traces are overlaid per manoeuvre.
    pub max_traces: usize,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            baseline: None,
            date: None,
            max_traces: 4,
        }
    }
}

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
}

/// A rendered report.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The page.
    pub html: String,
    /// Manoeuvre sections.
    pub sections: usize,
    /// Figures (inline SVGs).
    pub figures: usize,
    /// Notes shown in the report about missing or unreadable inputs (e.g. a trace).
    pub notes: Vec<String>,
    /// The campaign's exit code (0, 1 or 3) of the results rendered.
    pub exit_code: u8,
}

/// Reads `dir/results.json` (a file is taken as the results file itself).
pub fn read_results(dir: &Path) -> Result<Results, ReportError> {
    let file = if dir.is_file() {
        dir.to_path_buf()
    } else {
        dir.join("results.json")
    };
    Ok(Results::read(&file)?)
}

/// Renders the report of the output folder `dir`.
pub fn render_report(dir: &Path, opts: &ReportOptions) -> Result<Rendered, ReportError> {
    let results = read_results(dir)?;
    let baseline = match &opts.baseline {
        Some(old) => Some((old.as_path(), read_results(old)?)),
        None => None,
    };
    let date = opts.date.clone().unwrap_or_else(report_date);
    let report = model::build(
        dir,
        &results,
        baseline.as_ref().map(|(p, r)| (*p, r)),
        &date,
        opts.max_traces,
    );
    // Each stage's input is dropped once the next is built (records, then the model, then
    // the template context), so that a large sweep holds at most two of them at a time.
    let exit_code = results.exit_code();
    let uncertain = uncertainty::uncertainty_view(dir, &results.cases);
    drop(results);
    drop(baseline);
    let (sections, mut figures, mut notes) = (
        report.sections.len(),
        report.figure_count(),
        report.all_notes(),
    );
    let mut ctx = template::context(&report)?;
    drop(report);
    // The envelope section ([`envelope`]), from envelope.json when the folder has one.
    match envelope::envelope_view(dir) {
        Ok(Some(view)) => {
            figures += view.diagrams.len();
            notes.extend(view.notes.iter().cloned());
            ctx.insert("envelope", &view);
        }
        Ok(None) => {}
        Err(note) => notes.push(note),
    }
    if let Some(view) = &uncertain {
        figures += view.figures.len();
        notes.extend(view.notes.iter().cloned());
        ctx.insert("uncertainty", view);
    }
    Ok(Rendered {
        html: template::render_context(&ctx)?,
        exit_code,
        sections,
        figures,
        notes,
    })
}

/// Renders the report of `dir` and writes it atomically to `dir/report.html`; returns the path
/// and what was rendered.
pub fn write_report(dir: &Path, opts: &ReportOptions) -> Result<(PathBuf, Rendered), ReportError> {
    let rendered = render_report(dir, opts)?;
    let path = dir.join("report.html");
    write_atomic(&path, rendered.html.as_bytes())?;
    Ok((path, rendered))
}
