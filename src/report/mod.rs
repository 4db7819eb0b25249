//! The campaign report: one self-contained `report.html` per output folder, rendered from
//! `results.json` and the case traces (`cases/<id>/trace.csv`), never from live solver state.
//! `subsim run` writes it after `results.json`; `subsim report DIR [--baseline OLD_DIR]`
//! renders it again from the files alone.
//!
//! Data flows in three steps, and the case records are read one at a time ([`cases`]), a few
//! times over, so that the memory a report needs does not grow with the number of cases:
//!
//! 1. [`model`]: `results.json` is read into tolerant case records ([`record`]), summed up in
//!    a [`digest`] (totals, sweep points, the rows a section lists) and turned into a report
//!    model of plain, serialisable view types, every number already formatted for people: the
//!    cover, one section per manoeuvre in campaign order, the reference comparisons
//!    ([`model::Report::comparisons`], filled from a case's `comparison` field when the
//!    comparison stage wrote one; see [`comparison`]) and the head of the [`appendix`] (data
//!    set summary).
//! 2. [`figures`], [`track`], [`zigzag`] and [`sweep`]: the plots a naval architect expects
//!    per manoeuvre kind, as inline SVG from [`crate::plot`]: the horizontal track with hull
//!    outlines and the advance / transfer / tactical-diameter limits, zig-zag angle and rudder
//!    with the overshoots marked, depth / pitch / planes with the depth limits, speed / rpm /
//!    torque, and for a swept manoeuvre each required metric against speed (one series per
//!    other swept value, at most [`sweep::MAX_SERIES`]). Traces are read for the cases the
//!    campaign chose to plot (results.json `plotted`, [`crate::campaign::plots`]) and every
//!    series is decimated to [`figures::MAX_POINTS`] points. A trace that is missing or unreadable
//!    becomes a note in the report, not a failure.
//! 3. [`page`] and [`template`]: the page is written in page order from the Tera templates in
//!    `templates/` (compiled into the binary with `include_str!`, so the report needs nothing
//!    at run time): the model's parts as they are, and the rows of each case (the requirement
//!    table, case x requirement; solver counters and autopilot gains per case) as the records
//!    are read again. A section's case table and list of cases not plotted come from the
//!    digest up to [`digest::HELD_ROWS`] rows each, beyond from a pass over the records that
//!    ends after the manoeuvre's last case, so that memory does not grow with failing cases. The page has
//!    no external asset and no network access; the only script is a small inline table sorter.
//!    Print CSS lays it out on A4 (`@page { size: A4; margin: 12mm }`): a major part (a
//!    manoeuvre section, the appendix, ...) starts a new page when the page so far is about
//!    half full, no heading or table header is left alone at the foot of a page and no figure
//!    is split by a page break.
//!
//! When the output folder has an `envelope.json`, [`envelope`] adds the "Safe operating
//! envelope" section (diagram and table) from that file alone. When cases carry uncertainty
//! records, [`uncertainty`] adds the "Uncertainty" section (per requirement the metric's CDF
//! with the limit and P(pass), a tornado chart of its drivers, a table) and the cover lists the
//! requirements whose lower bound of P(pass) is below their target (0.95 without one).
//!
//! With a baseline ([`baseline`]), the report starts with the design iteration: the inputs that
//! changed (hashes, and value by value), requirements that newly fail or newly pass, outcome
//! changes, requirement margins ranked by their change against the limit, and metric deltas.
//!
//! With `--history OLD_DIR...`, [`history`] adds the "Trend across runs" section after the
//! design iteration: per requirement the worst margin of every run, per key metric its median
//! and range over the cases.
//!
//! With `--pdf`, [`pdf`] prints the written page to `report.pdf` with headless Chromium.
//!
//! Exit codes: `subsim report` exits with the campaign's code (0, 1 or 3, as `subsim run`), 2
//! when `results.json` is missing or unreadable (also for `--baseline` and `--history`), 4 when
//! report.html (or with `--pdf` report.pdf) could not be written.
//!
//! The output is deterministic: the same folder and date give the same bytes. The date is
//! [`ReportOptions::date`], else `SOURCE_DATE_EPOCH` (seconds since 1970, UTC), else the clock.

pub mod appendix;
pub mod baseline;
pub mod cases;
pub mod comparison;
pub mod comparison_error;
pub mod comparison_localise;
pub mod comparison_summary;
pub mod comparison_track;
pub mod digest;
pub mod envelope;
pub mod error;
pub mod figure;
pub mod figures;
pub mod history;
pub mod model;
pub mod page;
pub mod pdf;
pub mod record;
pub mod rollup;
pub mod signs;
pub mod sweep;
pub mod template;
pub mod track;
pub mod uncertainty;
pub mod zigzag;

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::campaign::results::Results;
use crate::output::AtomicFile;

pub use error::ReportError;
pub use template::report_date;

/// What a report is rendered with besides the output folder.
#[derive(Debug, Clone)]
pub struct ReportOptions {
    /// A previous run's output folder to compare with (design iteration).
    pub baseline: Option<PathBuf>,
    /// The date printed on the cover; `None`: [`report_date`] of the environment.
    pub date: Option<String>,
    /// Most cases the default rule plots per manoeuvre for a results.json that does not
    /// record the campaign's choice (`plotted`); 4, as the planner.
    pub max_traces: usize,
    /// The results file to render, when not `DIR/results.json` (a run renders its report from
    /// results.json before giving it its name).
    pub results_file: Option<PathBuf>,
    /// Older runs' output folders, oldest first, for the trend across runs ([`history`]).
    pub history: Vec<PathBuf>,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            baseline: None,
            date: None,
            max_traces: 4,
            results_file: None,
            history: Vec::new(),
        }
    }
}

/// What a report rendered.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// Bytes of the page.
    pub bytes: usize,
    /// Manoeuvre sections.
    pub sections: usize,
    /// Figures (inline SVGs).
    pub figures: usize,
    /// Notes shown in the report about missing or unreadable inputs (e.g. a trace).
    pub notes: Vec<String>,
    /// The campaign's exit code (0, 1 or 3) of the results rendered.
    pub exit_code: u8,
    /// With a baseline: the requirements that newly fail, then those that newly pass, then the
    /// outcome changes, one line each for the terminal ([`baseline::status_changes`]).
    pub changes: Vec<String>,
}

/// The results file of the output folder `dir` (a file is taken as the results file itself).
fn results_file(dir: &Path) -> PathBuf {
    if dir.is_file() {
        dir.to_path_buf()
    } else {
        dir.join("results.json")
    }
}

/// Reads `dir/results.json` (a file is taken as the results file itself).
pub fn read_results(dir: &Path) -> Result<Results, ReportError> {
    Ok(Results::read(&results_file(dir))?)
}

/// Renders the report of the output folder `dir` into `out` (named `path` in errors).
pub fn render_report(
    dir: &Path,
    opts: &ReportOptions,
    out: &mut dyn Write,
    path: &Path,
) -> Result<Rendered, ReportError> {
    let results = opts
        .results_file
        .clone()
        .unwrap_or_else(|| results_file(dir));
    // The design iteration compares whole records: with a baseline, both runs are read.
    let baseline = match &opts.baseline {
        Some(old) => Some((old.as_path(), read_results(old)?, read_results(&results)?)),
        None => None,
    };
    let date = opts.date.clone().unwrap_or_else(report_date);
    let (report, cases) = model::build(
        dir,
        &results,
        baseline.as_ref().map(|(p, old, new)| (*p, old, new)),
        &date,
        opts.max_traces,
    )?;
    drop(baseline);
    let changes = report
        .baseline
        .as_ref()
        .map(baseline::status_changes)
        .unwrap_or_default();
    let (mut figures, mut notes) = (report.figure_count(), report.all_notes());
    // The envelope section ([`envelope`]), from envelope.json when the folder has one.
    let envelope = match envelope::envelope_view(dir) {
        Ok(view) => view,
        Err(note) => {
            notes.push(note);
            None
        }
    };
    if let Some(view) = &envelope {
        figures += view.diagrams.len();
        notes.extend(view.notes.iter().cloned());
    }
    // The uncertainty section ([`uncertainty`]), from the records of the cases that ran
    // samples (only those are held).
    let mut sampled = Vec::new();
    cases.for_each(&mut |c| {
        if c.uncertainty.is_some() {
            sampled.push(c.clone());
        }
    })?;
    let uncertain = uncertainty::uncertainty_view(dir, &sampled);
    drop(sampled);
    if let Some(view) = &uncertain {
        figures += view.figures.len();
        notes.extend(view.notes.iter().cloned());
    }
    // The trend across runs ([`history`]), with `--history`.
    let history = if opts.history.is_empty() {
        None
    } else {
        let older = history::run_order(&opts.history, opts.baseline.as_deref());
        Some(history::history_view(&older, dir, &results)?)
    };
    if let Some(view) = &history {
        figures += view.margin_figures.len() + view.metric_figures.len();
    }
    let sections = page::Sections {
        envelope: envelope.as_ref(),
        uncertainty: uncertain.as_ref(),
        history: history.as_ref(),
    };
    let bytes = page::write_page(out, path, &report, &cases, &sections)?;
    Ok(Rendered {
        bytes,
        sections: report.sections.len(),
        figures,
        notes,
        exit_code: report.exit_code,
        changes,
    })
}

/// Renders the report of `dir` and writes it atomically to `dir/report.html` (a temporary file
/// in the folder, renamed into place when complete); returns the path and what was rendered.
pub fn write_report(dir: &Path, opts: &ReportOptions) -> Result<(PathBuf, Rendered), ReportError> {
    let path = dir.join("report.html");
    let mut file = AtomicFile::create(&path)?;
    let rendered = render_report(dir, opts, &mut file, &path)?;
    file.commit()?;
    Ok((path, rendered))
}
