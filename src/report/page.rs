//! Writes the page in page order, piece by piece ([`super::template::PIECES`]), so that it
//! never sits whole in memory: the model's parts (cover, sections, comparisons, the head of the
//! appendix) as they are, and the per-case rows (requirement table, solver counters, autopilot
//! gains) as the case records are read again, one record at a time.

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use tera::{Context, Tera};

use super::appendix::{autopilot_row, solver_row};
use super::cases::Cases;
use super::envelope::EnvelopeView;
use super::error::ReportError;
use super::history::HistoryView;
use super::model::{Report, requirement_rows};
use super::template::engine;
use super::uncertainty::UncertaintyView;
use crate::output::OutputError;

/// The page being written: the templates, and the output (named `path` in errors).
struct Page<'w> {
    tera: Tera,
    out: &'w mut dyn Write,
    path: &'w Path,
    /// Bytes written.
    bytes: usize,
}

impl Page<'_> {
    /// Renders the template `name` with `ctx` and writes it.
    fn piece(&mut self, name: &str, ctx: &Context) -> Result<(), ReportError> {
        let text = self
            .tera
            .render(name, ctx)
            .map_err(|e| ReportError::Template(format!("{e:?}")))?;
        self.out
            .write_all(text.as_bytes())
            .map_err(|source| OutputError::Io {
                path: self.path.to_path_buf(),
                action: "write".into(),
                source,
            })?;
        self.bytes += text.len();
        Ok(())
    }

    /// Renders the rows template `name` with `rows` as `key`, unless there are none.
    fn rows<T: Serialize>(&mut self, name: &str, key: &str, rows: &[T]) -> Result<(), ReportError> {
        if rows.is_empty() {
            return Ok(());
        }
        let mut ctx = Context::new();
        ctx.insert(key.to_string(), rows);
        self.piece(name, &ctx)
    }

    /// Writes the rows `rows_of` makes of each case record, by case index.
    fn rows_of_cases<T: Serialize>(
        &mut self,
        cases: &Cases,
        name: &str,
        key: &str,
        rows_of: impl Fn(&super::record::CaseRecord) -> Vec<T>,
    ) -> Result<(), ReportError> {
        let mut failed = None;
        cases.for_each(&mut |c| {
            if failed.is_none()
                && let Err(e) = self.rows(name, key, &rows_of(c))
            {
                failed = Some(e);
            }
        })?;
        failed.map_or(Ok(()), Err)
    }
}

/// The sections after the comparisons that come from other files of the output folder than
/// the case records.
pub struct Sections<'a> {
    /// From envelope.json ([`super::envelope`]).
    pub envelope: Option<&'a EnvelopeView>,
    /// From the cases' uncertainty records ([`super::uncertainty`]); the cover lists its
    /// requirements short of their target.
    pub uncertainty: Option<&'a UncertaintyView>,
    /// From older runs' results.json (`--history`, [`super::history`]), after the design
    /// iteration.
    pub history: Option<&'a HistoryView>,
}

/// Writes the page of `report`, whose case records are `cases`, to `out` (named `path` in
/// errors), with the sections of `extra`; returns the bytes written.
pub fn write_page(
    out: &mut dyn Write,
    path: &Path,
    report: &Report,
    cases: &Cases,
    extra: &Sections<'_>,
) -> Result<usize, ReportError> {
    let mut page = Page {
        tera: engine()?,
        out,
        path,
        bytes: 0,
    };
    let mut ctx = Context::new();
    ctx.insert("cover", &report.cover);
    ctx.insert("baseline", &report.baseline);
    ctx.insert("comparisons", &!report.comparisons.is_empty());
    ctx.insert("requirements", &(report.cover.verdicts > 0));
    ctx.insert("envelope", &extra.envelope.is_some());
    if let Some(view) = extra.uncertainty {
        ctx.insert("uncertainty", view);
    }
    ctx.insert("rollup", &report.rollup);
    if let Some(view) = extra.history {
        ctx.insert("history", view);
    }
    page.piece("report.html", &ctx)?;
    // The rows not met first, then those met, each in case order.
    for met in [false, true] {
        page.rows_of_cases(cases, "requirement_rows.html", "requirements", |c| {
            let mut rows = requirement_rows(c);
            rows.retain(|r| (r.class == "pass") == met);
            rows
        })?;
    }
    page.piece("requirements_end.html", &ctx)?;

    let mut ctx = Context::new();
    ctx.insert("sections", &report.sections);
    ctx.insert("comparisons", &report.comparisons);
    if let Some(view) = extra.envelope {
        ctx.insert("envelope", view);
    }
    if let Some(view) = extra.uncertainty {
        ctx.insert("uncertainty", view);
    }
    page.piece("sections.html", &ctx)?;

    let mut ctx = Context::new();
    ctx.insert("appendix", &report.appendix);
    ctx.insert("autopilots", &(report.autopilots > 0));
    page.piece("appendix.html", &ctx)?;
    page.rows_of_cases(cases, "counter_rows.html", "counters", |c| {
        vec![solver_row(c)]
    })?;
    page.piece("autopilots.html", &ctx)?;
    if report.autopilots > 0 {
        page.rows_of_cases(cases, "autopilot_rows.html", "autopilots", |c| {
            autopilot_row(c).into_iter().collect()
        })?;
    }
    page.piece("report_end.html", &ctx)?;
    Ok(page.bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::results::Results;
    use serde_json::json;

    #[test]
    fn the_page_renders_the_same_twice_and_streams_the_rows() {
        let r: Results = serde_json::from_value(json!({"subsim_version": "0.1.0", "campaign": "c",
            "campaign_file": "c.yaml", "campaign_sha256": "11", "vessel": "v",
            "vessel_file": "/nonexistent/v.yaml", "vessel_sha256": "aa", "total_cases": 2,
            "shard": null, "totals": {}, "manoeuvres": ["turn", "dive"], "cases": [
            {"index": 0, "id": "turn-a", "manoeuvre": "turn", "kind": "turning_circle",
                "outcome": {"kind": "completed"}, "verdicts": [{"id": "R1", "metric": "advance_m",
                "unit": "m", "value": 100.0, "limit": {"op": "<=", "value": 279.0},
                "limit_text": "<= 4.5 L", "margin": 179.0, "status": "pass", "severity": "required"}]},
            {"index": 1, "id": "dive-a", "manoeuvre": "dive", "kind": "meander",
                "outcome": {"kind": "error", "message": "no trim"}, "verdicts": []}]}))
        .unwrap();
        let dir = std::env::temp_dir().join(format!("subsim-page-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        std::fs::write(&file, serde_json::to_string(&r).unwrap()).unwrap();
        let (report, cases) =
            super::super::model::build(Path::new("/nonexistent"), &file, None, "today", 4).unwrap();
        let render = || {
            let mut page = Vec::new();
            let bytes = write_page(
                &mut page,
                Path::new("report.html"),
                &report,
                &cases,
                &Sections {
                    envelope: None,
                    uncertainty: None,
                    history: None,
                },
            )
            .unwrap();
            assert_eq!(bytes, page.len());
            String::from_utf8(page).unwrap()
        };
        let page = render();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(page.contains("dive-a: no trace (error: no trim)"));
        assert!(page.contains("&lt;= 4.5 L (&lt;= 279 m)"));
        assert_eq!(
            page.matches("<tr><td>turn-a</td>").count(),
            1,
            "a counter row"
        );
        assert_eq!(page.matches("<td>R1</td>").count(), 1, "a requirement row");
        assert!(page.ends_with("</html>\n"));
    }
}
