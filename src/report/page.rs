//! Writes the page in page order, piece by piece ([`super::template::PIECES`]), so that it
//! never sits whole in memory: the model's parts (cover, sections, comparisons, the head of the
//! appendix) as they are, and the per-case rows (requirement table, solver counters, autopilot
//! gains) as the case records are read again, one record at a time.

use std::io::Write;
use std::ops::ControlFlow;
use std::path::Path;

use serde::Serialize;
use tera::{Context, Tera};

use super::appendix::{autopilot_row, solver_row};
use super::cases::Cases;
use super::digest::{CaseRow, ManoeuvreDigest, needs_a_look, trace_links};
use super::envelope::EnvelopeView;
use super::error::ReportError;
use super::history::HistoryView;
use super::model::{Report, Section, requirement_rows};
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

    /// Writes the row `row_of` makes of each case record of `section`'s manoeuvre, if any, by
    /// case index; the pass ends after the manoeuvre's last case.
    fn rows_of_section(
        &mut self,
        cases: &Cases,
        section: &Section,
        name: &str,
        row_of: impl Fn(&super::record::CaseRecord) -> Option<CaseRow>,
    ) -> Result<(), ReportError> {
        let mut failed = None;
        cases.for_each_until(&mut |c| {
            if c.manoeuvre == section.name
                && let Some(row) = row_of(c)
                && let Err(e) = self.rows(name, "rows", &[row])
            {
                failed = Some(e);
            }
            if failed.is_some() || c.index >= section.streamed.last_index {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })?;
        failed.map_or(Ok(()), Err)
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

/// Writes one manoeuvre's section: its head, the figures, the cases not plotted and the case
/// table (before the figures for a manoeuvre of at most 6 cases). Rows the digest held come
/// from the section; the others from a pass over the records that ends at the manoeuvre's last
/// case ([`Section::streamed`]).
fn write_section(page: &mut Page<'_>, section: &Section, cases: &Cases) -> Result<(), ReportError> {
    let mut ctx = Context::new();
    ctx.insert("section", section);
    let mut part = |page: &mut Page<'_>, name: &str| {
        ctx.insert("part", name);
        page.piece("section.html", &ctx)
    };
    let dir = &section.streamed.dir;
    let table = |page: &mut Page<'_>| {
        if section.streamed.table {
            page.rows_of_section(cases, section, "case_rows.html", |c| {
                ManoeuvreDigest::lists(c, section.shown.contains(&c.id))
                    .then(|| section.table_row(c, dir))
            })
        } else {
            page.rows("case_rows.html", "rows", &section.cases)
        }
    };
    part(page, "head")?;
    let small = section.case_count <= 6;
    if small {
        part(page, "cases_head")?;
        table(page)?;
        part(page, "cases_end")?;
    }
    part(page, "figures")?;
    if section.unplotted_count > 0 {
        part(page, "unplotted_head")?;
        if section.streamed.unplotted {
            page.rows_of_section(cases, section, "unplotted_rows.html", |c| {
                (needs_a_look(c) && !section.plotted.contains(&c.id)).then(|| CaseRow {
                    traces: trace_links(dir, &c.id),
                    ..CaseRow::of(c)
                })
            })?;
        } else {
            page.rows("unplotted_rows.html", "rows", &section.unplotted)?;
        }
        part(page, "unplotted_end")?;
    }
    if !small {
        part(page, "cases_head")?;
        table(page)?;
        part(page, "cases_end")?;
    }
    part(page, "end")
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

    for section in &report.sections {
        write_section(&mut page, section, cases)?;
    }
    let mut ctx = Context::new();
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

    /// A sweep of `n` cases of `turn` (case i fails when `fails(i)`), then one case of `dive`.
    fn sweep(n: usize, fails: impl Fn(usize) -> bool) -> Results {
        let mut cases: Vec<serde_json::Value> = (0..n)
            .map(|i| {
                let fail = fails(i);
                json!({"index": i, "id": format!("turn-rudder_deg={i}"), "manoeuvre": "turn",
                    "kind": "turning_circle", "params": {"rudder_deg": i},
                    "outcome": {"kind": "completed"}, "verdicts": [{"id": "R1",
                    "metric": "advance_m", "unit": "m", "value": if fail { 300.0 } else { 100.0 },
                    "limit": {"op": "<=", "value": 279.0}, "limit_text": "<= 279 m",
                    "margin": if fail { -21.0 } else { 179.0 },
                    "status": if fail { "fail" } else { "pass" }, "severity": "required"}]})
            })
            .collect();
        cases.push(
            json!({"index": n, "id": "dive-a", "manoeuvre": "dive", "kind": "meander",
            "outcome": {"kind": "error", "message": "no trim"}, "verdicts": []}),
        );
        serde_json::from_value(json!({"subsim_version": "0.1.0", "campaign": "c",
            "campaign_file": "c.yaml", "campaign_sha256": "11", "vessel": "v",
            "vessel_file": "/nonexistent/v.yaml", "vessel_sha256": "aa", "total_cases": n + 1,
            "shard": null, "totals": {}, "manoeuvres": ["turn", "dive"],
            "plotted": [{"manoeuvre": "turn", "chosen_by": "plots", "cases": ["turn-rudder_deg=1"]}],
            "cases": cases}))
        .unwrap()
    }

    /// The page of `r`, and whether the digest held the rows of its first section.
    fn page_of(r: &Results, name: &str) -> (String, bool) {
        let dir = std::env::temp_dir().join(format!("subsim-rows-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        std::fs::write(&file, serde_json::to_string(r).unwrap()).unwrap();
        let (report, cases) =
            super::super::model::build(Path::new("/nonexistent"), &file, None, "today", 4).unwrap();
        let mut page = Vec::new();
        let none = Sections {
            envelope: None,
            uncertainty: None,
            history: None,
        };
        write_page(&mut page, Path::new("report.html"), &report, &cases, &none).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let held = !report.sections[0].streamed.table;
        (String::from_utf8(page).unwrap(), held)
    }

    /// The case ids of the table rows and of the list of cases not plotted, in page order.
    fn listed(page: &str) -> (Vec<String>, Vec<String>) {
        let ids = |marker: &str, end: char| -> Vec<String> {
            page.match_indices(marker)
                .map(|(at, _)| {
                    let rest = &page[at + marker.len()..];
                    rest[..rest.find(end).unwrap()].to_string()
                })
                .collect()
        };
        let table = ids("<tr class=\"fail\"><td>", '<')
            .into_iter()
            .chain(ids("<tr class=\"pass\"><td>", '<'))
            .filter(|id| id.starts_with("turn"))
            .collect();
        (table, ids("<li class=\"unplotted-case\" data-case=\"", '"'))
    }

    #[test]
    fn rows_too_many_to_hold_are_written_from_a_second_pass_the_same() {
        use crate::report::digest::HELD_ROWS;
        // Every other case fails: HELD_ROWS failing cases are held, twice as many are not.
        for (n, held) in [(2 * HELD_ROWS, true), (4 * HELD_ROWS + 2, false)] {
            let (page, was_held) = page_of(&sweep(n, |i| i % 2 == 0), &format!("{n}"));
            assert_eq!(was_held, held, "{n} cases");
            let (mut table, unplotted) = listed(&page);
            table.sort_by_key(|id| id[16..].parse::<usize>().unwrap());
            // The failing cases (even), each once; the plotted passing case 1 has no trace
            // here, so it is not drawn and not listed.
            let want: Vec<String> = (0..n)
                .filter(|i| i % 2 == 0)
                .map(|i| format!("turn-rudder_deg={i}"))
                .collect();
            assert_eq!(table, want, "{n} cases");
            assert_eq!(unplotted, want, "{n} cases, in case order");
            let hidden = n / 2;
            assert!(
                page.contains(&format!("{hidden} passing cases are not listed")),
                "{n} cases"
            );
            let unplotted_turns = n / 2;
            assert!(page.contains(&format!("Not plotted: {unplotted_turns} cases")));
            // The second section comes after the first one's rows, complete.
            let dive = page.find("id=\"m-dive\"").expect("the dive section");
            let turn = page.find("id=\"m-turn\"").expect("the turn section");
            let (mut inside, _) = listed(&page[turn..dive]);
            inside.sort_by_key(|id| id[16..].parse::<usize>().unwrap());
            assert_eq!(inside, table, "every row inside its section");
            assert!(page.ends_with("</html>\n"));
        }
    }
}
