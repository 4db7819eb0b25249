//! The report model: what the templates show, built from `results.json` (and the traces, for
//! the figures). Every field is plain data with numbers already formatted; nothing here knows
//! about HTML.

use std::path::Path;

use serde::Serialize;

use super::appendix::{Appendix, appendix};
use super::baseline::{BaselineView, compare};
use super::comparison::{self, ComparisonView};
use super::figures::{Figure, Shown, trace_figures};
use super::record::{CaseRecord, CaseView, VerdictView};
use super::sweep::{case_label, fixed_params, representatives, sweep_figures, swept_keys};
use super::track::Hull;
use crate::campaign::limit::Unit;
use crate::campaign::record::{CaseStatus, totals};
use crate::campaign::requirement::Status;
use crate::campaign::results::Results;

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub cover: Cover,
    /// The design iteration, with `--baseline`.
    pub baseline: Option<BaselineView>,
    /// One row per case x requirement, in case order.
    pub requirements: Vec<RequirementRow>,
    /// One section per manoeuvre, in campaign order.
    pub sections: Vec<Section>,
    /// Reference comparisons: one per case whose record has a `comparison` field (written by
    /// the comparison stage); the section is rendered only when there is one.
    pub comparisons: Vec<ComparisonView>,
    pub appendix: Appendix,
    /// Notes about inputs that could not be read.
    pub notes: Vec<String>,
}

/// The cover page.
#[derive(Debug, Clone, Serialize)]
pub struct Cover {
    pub campaign: String,
    pub campaign_file: String,
    pub campaign_sha256: String,
    pub vessel: String,
    pub vessel_file: String,
    pub vessel_sha256: String,
    /// The subsim that ran the campaign, and the one that rendered the report.
    pub subsim_version: String,
    pub report_version: String,
    pub date: String,
    /// `K/N` for a shard, else empty.
    pub shard: String,
    pub total_cases: usize,
    /// PASS, FAIL or ERROR (NO CASES for an empty run).
    pub verdict: String,
    pub verdict_class: String,
    pub cases: usize,
    pub pass: usize,
    pub fail: usize,
    pub errors: usize,
    pub verdicts: usize,
    pub verdicts_failed: usize,
    pub verdicts_not_reached: usize,
    pub advisory_failed: usize,
    pub manoeuvres: Vec<ManoeuvreSummary>,
}

/// One line of the cover's manoeuvre table.
#[derive(Debug, Clone, Serialize)]
pub struct ManoeuvreSummary {
    pub name: String,
    pub anchor: String,
    pub kind: String,
    pub cases: usize,
    pub pass: usize,
    pub fail: usize,
    pub errors: usize,
    pub class: String,
}

/// One case x requirement.
#[derive(Debug, Clone, Serialize)]
pub struct RequirementRow {
    pub case: String,
    pub case_index: usize,
    pub manoeuvre: String,
    pub anchor: String,
    pub id: String,
    pub source: String,
    pub metric: String,
    pub limit: String,
    pub value: String,
    /// Sort keys of the sortable table (empty: no value).
    pub value_sort: String,
    pub margin: String,
    pub margin_sort: String,
    pub status: String,
    pub class: String,
    pub severity: String,
    pub note: String,
}

/// One manoeuvre.
#[derive(Debug, Clone, Serialize)]
pub struct Section {
    pub name: String,
    pub anchor: String,
    pub kind: String,
    pub swept: Vec<String>,
    pub fixed: Vec<String>,
    pub requirements: Vec<String>,
    /// The cases listed: all of a small manoeuvre; of a large sweep only those that did not
    /// pass and those plotted.
    pub cases: Vec<CaseRow>,
    /// Cases of the manoeuvre, and the passing ones not listed.
    pub case_count: usize,
    pub hidden_cases: usize,
    /// Cases whose traces are plotted.
    pub shown: Vec<String>,
    pub figures: Vec<Figure>,
    pub notes: Vec<String>,
}

/// One case of a section.
#[derive(Debug, Clone, Serialize)]
pub struct CaseRow {
    pub id: String,
    pub label: String,
    pub outcome: String,
    pub status: String,
    pub class: String,
    pub verdicts: String,
    pub shown: bool,
}

impl Report {
    /// Figures in the whole report.
    pub fn figure_count(&self) -> usize {
        self.sections.iter().map(|s| s.figures.len()).sum::<usize>()
            + self
                .comparisons
                .iter()
                .map(|c| c.figures.len())
                .sum::<usize>()
    }

    /// Every note of the report.
    pub fn all_notes(&self) -> Vec<String> {
        let mut out = self.notes.clone();
        out.extend(self.sections.iter().flat_map(|s| s.notes.iter().cloned()));
        out.extend(
            self.comparisons
                .iter()
                .flat_map(|c| c.notes.iter().cloned()),
        );
        if !self.appendix.vessel_note.is_empty() {
            out.push(self.appendix.vessel_note.clone());
        }
        out
    }
}

/// An HTML id for a manoeuvre name.
pub fn anchor(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    format!("m-{s}")
}

/// Builds the report of the output folder `dir` (results `results`), compared with `baseline`
/// (folder, results) when given, dated `date`, plotting at most `max_traces` cases per figure.
pub fn build(
    dir: &Path,
    results: &Results,
    baseline: Option<(&Path, &Results)>,
    date: &str,
    max_traces: usize,
) -> Report {
    let notes = Vec::new();
    // By case index; results.json is written in that order, so the records are used as read
    // (a copy of every record would double the report's memory for a large sweep).
    let sorted_copy;
    let cases: &[CaseRecord] = if results.cases.is_sorted_by_key(|c| c.index) {
        &results.cases
    } else {
        let mut copy = results.cases.clone();
        copy.sort_by_key(|c| c.index);
        sorted_copy = copy;
        &sorted_copy
    };
    let comparisons = cases
        .iter()
        .filter_map(|c| comparison::view(dir, c))
        .collect();
    let (appendix, hull) = appendix(results, cases);
    // Sections in campaign order; manoeuvres only the cases name come last.
    let mut names: Vec<String> = results.manoeuvres.clone();
    for c in cases {
        if !names.contains(&c.manoeuvre) {
            names.push(c.manoeuvre.clone());
        }
    }
    let sections: Vec<Section> = names
        .iter()
        .map(|m| {
            let of: Vec<&CaseRecord> = cases.iter().filter(|c| &c.manoeuvre == m).collect();
            section(dir, m, &of, hull, max_traces.max(1))
        })
        .collect();
    Report {
        cover: cover(results, cases, &sections, date),
        baseline: baseline.map(|(d, old)| compare(&d.display().to_string(), old, results)),
        requirements: requirement_rows(cases),
        sections,
        comparisons,
        appendix,
        notes,
    }
}

fn cover(results: &Results, cases: &[CaseRecord], sections: &[Section], date: &str) -> Cover {
    let t = totals(cases);
    let (pass, fail, errors) = (t.pass, t.fail, t.errors);
    let verdicts = cases.iter().flat_map(|c| c.verdicts.iter());
    let (verdict, verdict_class) = if cases.is_empty() {
        ("NO CASES", "advisory")
    } else if errors > 0 {
        ("ERROR", "error")
    } else if fail > 0 {
        ("FAIL", "fail")
    } else {
        ("PASS", "pass")
    };
    let manoeuvres = sections
        .iter()
        .map(|s| {
            let of = totals(cases.iter().filter(|c| c.manoeuvre == s.name));
            let (p, f, e) = (of.pass, of.fail, of.errors);
            ManoeuvreSummary {
                name: s.name.clone(),
                anchor: s.anchor.clone(),
                kind: s.kind.clone(),
                cases: of.cases,
                pass: p,
                fail: f,
                errors: e,
                class: if e > 0 {
                    "error"
                } else if f > 0 {
                    "fail"
                } else {
                    "pass"
                }
                .into(),
            }
        })
        .collect();
    Cover {
        campaign: results.campaign.clone(),
        campaign_file: results.campaign_file.clone(),
        campaign_sha256: results.campaign_sha256.clone(),
        vessel: results.vessel.clone(),
        vessel_file: results.vessel_file.clone(),
        vessel_sha256: results.vessel_sha256.clone(),
        subsim_version: results.subsim_version.clone(),
        report_version: env!("CARGO_PKG_VERSION").to_string(),
        date: date.to_string(),
        shard: results.shard.clone().unwrap_or_default(),
        total_cases: results.total_cases,
        verdict: verdict.into(),
        verdict_class: verdict_class.into(),
        cases: cases.len(),
        pass,
        fail,
        errors,
        verdicts: verdicts.clone().count(),
        verdicts_failed: verdicts
            .clone()
            .filter(|v| !v.advisory() && v.status == Status::Fail)
            .count(),
        verdicts_not_reached: verdicts
            .clone()
            .filter(|v| !v.advisory() && v.status == Status::NotReached)
            .count(),
        advisory_failed: verdicts
            .filter(|v| v.advisory() && v.status != Status::Pass)
            .count(),
        manoeuvres,
    }
}

fn requirement_rows(cases: &[CaseRecord]) -> Vec<RequirementRow> {
    let mut rows = Vec::new();
    for c in cases {
        for v in &c.verdicts {
            let limit = match (&v.limit, v.limit_text.as_str()) {
                (Some(b), text) => {
                    let resolved = b.to_string();
                    let unit = if v.unit == Unit::Dimensionless {
                        String::new()
                    } else {
                        format!(" {}", v.unit)
                    };
                    // `<= 5 L` is worth resolving; `<= 50 m` is not.
                    if text.replace(' ', "") == format!("{resolved}{unit}").replace(' ', "") {
                        text.to_string()
                    } else {
                        format!("{text} ({resolved}{unit})")
                    }
                }
                (None, text) => text.to_string(),
            };
            let sort = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:e}"));
            rows.push(RequirementRow {
                case: c.id.clone(),
                case_index: c.index,
                manoeuvre: c.manoeuvre.clone(),
                anchor: anchor(&c.manoeuvre),
                id: v.id.clone(),
                source: v.source.clone().unwrap_or_default(),
                // Break points after underscores for the narrow column.
                metric: v.metric.replace('_', "_\u{200b}"),
                limit,
                value: v.with_unit(v.value),
                value_sort: sort(v.value),
                margin: v.with_unit(v.margin),
                margin_sort: sort(v.margin),
                status: v.status_text(),
                class: v.class().into(),
                severity: v.severity_text(),
                note: v.note.clone().unwrap_or_default(),
            });
        }
    }
    rows
}

fn section(
    dir: &Path,
    name: &str,
    cases: &[&CaseRecord],
    hull: Hull,
    max_traces: usize,
) -> Section {
    let swept = swept_keys(cases);
    let picked = representatives(cases, max_traces);
    let mut notes = Vec::new();
    let mut shown: Vec<Shown<'_>> = Vec::new();
    for c in &picked {
        match c.trace(dir) {
            Ok(samples) => shown.push(Shown {
                case: c,
                channels: c.trace_channels(dir),
                samples,
                label: case_label(c, &swept),
                colour: shown.len(),
            }),
            Err(e) => notes.push(e),
        }
    }
    let mut figures = Vec::new();
    if cases.len() > 1 {
        for f in sweep_figures(cases, &swept) {
            match f {
                Ok(f) => figures.push(f),
                Err(e) => notes.push(e),
            }
        }
    }
    let (trace_figs, trace_notes) = trace_figures(&shown, hull);
    figures.extend(trace_figs);
    notes.extend(trace_notes);
    let mut requirements: Vec<String> = Vec::new();
    for v in cases.iter().flat_map(|c| c.verdicts.iter()) {
        let text = format!(
            "{}: {} {}{}{}",
            v.id,
            v.metric,
            v.limit_text,
            if v.advisory() { " (advisory)" } else { "" },
            v.source
                .as_ref()
                .map_or(String::new(), |s| format!(" - {s}"))
        );
        if !requirements.contains(&text) {
            requirements.push(text);
        }
    }
    let shown_ids: Vec<String> = shown.iter().map(|s| s.case.id.clone()).collect();
    let listed: Vec<&&CaseRecord> = cases
        .iter()
        .filter(|c| {
            cases.len() <= MAX_CASE_ROWS
                || c.status() != CaseStatus::Pass
                || shown_ids.contains(&c.id)
        })
        .collect();
    Section {
        name: name.to_string(),
        anchor: anchor(name),
        kind: cases.first().map_or(String::new(), |c| c.kind.clone()),
        swept: swept.iter().map(|k| super::record::axis_label(k)).collect(),
        fixed: fixed_params(cases, &swept),
        requirements,
        case_count: cases.len(),
        hidden_cases: cases.len() - listed.len(),
        cases: listed
            .iter()
            .map(|c| CaseRow {
                id: c.id.clone(),
                label: case_label(c, &swept),
                outcome: c.outcome.describe(),
                status: c.status().to_string(),
                class: c.class().into(),
                verdicts: if c.verdicts.is_empty() {
                    "-".to_string()
                } else {
                    format!(
                        "{} / {}",
                        c.verdicts
                            .iter()
                            .filter(|v| v.status == Status::Pass)
                            .count(),
                        c.verdicts.len()
                    )
                },
                shown: shown_ids.contains(&c.id),
            })
            .collect(),
        shown: shown_ids,
        figures,
        notes,
    }
}

/// A section lists every case up to this many; beyond, only those that did not pass.
pub const MAX_CASE_ROWS: usize = 30;

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn results(cases: Vec<serde_json::Value>) -> Results {
        serde_json::from_value(json!({"subsim_version": "0.1.0", "campaign": "c",
            "campaign_file": "c.yaml", "campaign_sha256": "11", "vessel": "v",
            "vessel_file": "/nonexistent/v.yaml", "vessel_sha256": "aa", "total_cases": cases.len(),
            "shard": null, "totals": {}, "manoeuvres": ["turn", "dive"], "cases": cases}))
        .unwrap()
    }

    #[test]
    fn errors_and_missing_traces_become_notes() {
        let r = results(vec![
            json!({"index": 0, "id": "turn-a", "manoeuvre": "turn", "kind": "turning_circle",
                "outcome": {"kind": "completed"}, "verdicts": [{"id": "R1", "metric": "advance_m",
                "unit": "m", "value": 100.0, "limit": {"op": "<=", "value": 279.0},
                "limit_text": "<= 4.5 L", "margin": 179.0, "status": "pass", "severity": "required"}]}),
            json!({"index": 1, "id": "dive-a", "manoeuvre": "dive", "kind": "meander",
                "outcome": {"kind": "error", "message": "no trim"}, "verdicts": [{"id": "R2",
                "metric": "max_depth_change_m", "unit": "m", "limit_text": "<= 20 m",
                "status": "not_reached", "severity": "required"}]}),
        ]);
        let report = build(Path::new("/nonexistent"), &r, None, "today", 4);
        assert_eq!(report.cover.verdict, "ERROR");
        assert_eq!((report.cover.pass, report.cover.errors), (1, 1));
        assert_eq!(report.sections.len(), 2);
        assert_eq!(report.sections[0].figures.len(), 0);
        assert_eq!(report.requirements.len(), 2);
        assert_eq!(report.requirements[0].limit, "<= 4.5 L (<= 279 m)");
        assert_eq!(report.requirements[1].class, "not-reached");
        let notes = report.all_notes();
        assert!(
            notes.iter().any(|n| n.starts_with("turn-a: no trace")),
            "{notes:?}"
        );
        assert!(
            notes
                .iter()
                .any(|n| n.starts_with("dive-a: no trace (error: no trim)"))
        );
        assert!(
            notes
                .iter()
                .any(|n| n.contains("vessel data set not summarised"))
        );
        // Renders, and the same input renders the same page.
        let page = super::super::template::render(&report).unwrap();
        assert!(page.contains("dive-a: no trace (error: no trim)"));
        assert_eq!(page, super::super::template::render(&report).unwrap());
    }
}
