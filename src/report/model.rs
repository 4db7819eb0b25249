//! The report model: what the templates show, built from `results.json` (and the traces, for
//! the figures). Every field is plain data with numbers already formatted; nothing here knows
//! about HTML.
//!
//! The model holds what does not grow with the number of cases: the cover, the sections (with
//! their figures and the cases they list), the comparisons and the head of the appendix. The
//! rows of one case (its requirement rows, [`requirement_rows`]; its solver counters and
//! autopilot, [`super::appendix`]) are made when the page is written, as the records are read
//! again ([`super::page`]).

use std::path::Path;

use serde::Serialize;

use super::appendix::{Appendix, appendix};
use super::baseline::{BaselineView, compare};
use super::cases::Cases;
use super::comparison::{self, ComparisonView};
pub use super::digest::{CaseRow, MAX_CASE_ROWS};
use super::digest::{Digest, ManoeuvreDigest};
use super::figures::{Figure, Shown, trace_figures};
use super::record::{CaseRecord, CaseView, VerdictView};
use super::rollup::{Rollup, RollupRow};
use super::signs::tidy_path;
use super::sweep::{case_label, fixed_params, sweep_figures};
use super::track::Hull;
use crate::campaign::limit::Unit;
use crate::campaign::plots::ChosenBy;
use crate::campaign::results::{Results, ResultsError};

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub cover: Cover,
    /// The design iteration, with `--baseline`.
    pub baseline: Option<BaselineView>,
    /// One section per manoeuvre, in campaign order.
    pub sections: Vec<Section>,
    /// Reference comparisons: one per case whose record has a `comparison` field (written by
    /// the comparison stage); the section is rendered only when there is one.
    pub comparisons: Vec<ComparisonView>,
    /// Per requirement id, failures first ([`super::rollup`]).
    pub rollup: Vec<RollupRow>,
    pub appendix: Appendix,
    /// Cases with an autopilot (rows of the appendix's gain table).
    pub autopilots: usize,
    /// Notes about inputs that could not be read.
    pub notes: Vec<String>,
    /// The campaign's exit code (0, 1 or 3) of the cases.
    pub exit_code: u8,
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
    /// The sign conventions, stated once ([`super::signs::sign_conventions`]).
    pub signs: Vec<String>,
    /// The reference comparisons in one line, when a case was compared.
    pub reference: Option<super::comparison_summary::ReferenceSummary>,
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
    /// `lower`, `upper` (a bound of a run that ended early) or `not_reached` (a value it
    /// withdrew); empty for an exact value. [`VerdictView::bound_class`]
    pub bound: String,
    /// The early end behind a bound or a withdrawn value: `surfaced at 485.7 s`.
    pub ended: String,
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
    /// The cases the campaign chose to plot ([`crate::campaign::plots`]), found in the results,
    /// in case order (a chosen case without a trace is here, not in `shown`).
    pub plotted: Vec<String>,
    /// How the plotted cases were chosen, for the reader.
    pub plots_note: String,
    /// The cases that failed, did not reach a metric, errored or ended early and are not
    /// plotted, with links to their traces (empty when [`Section::streamed`] says the page
    /// reads them again).
    pub unplotted: Vec<CaseRow>,
    /// How many cases [`Section::unplotted`] lists, or the page will list.
    pub unplotted_count: usize,
    pub figures: Vec<Figure>,
    pub notes: Vec<String>,
    /// The rows too many to hold ([`super::digest::HELD_ROWS`]), which the page writes as it
    /// reads the records again.
    #[serde(skip)]
    pub streamed: Streamed,
}

/// Which of a section's row lists the page writes from a pass over the records, and what it
/// needs for them.
#[derive(Debug, Clone, Default)]
pub struct Streamed {
    /// The case table ([`super::digest::ManoeuvreDigest::lists`]).
    pub table: bool,
    /// The cases not plotted ([`super::digest::needs_a_look`], not in [`Section::plotted`]).
    pub unplotted: bool,
    /// The manoeuvre's largest case index: the pass ends after it.
    pub last_index: usize,
    /// The output folder, for the trace links.
    pub dir: std::path::PathBuf,
}

impl Section {
    /// The row of case `c` in the case table, if the table lists it: with its plotted mark
    /// and the links to its traces in `dir`.
    pub fn table_row(&self, c: &CaseRecord, dir: &Path) -> CaseRow {
        let mut row = CaseRow::of(c);
        row.shown = self.shown.contains(&row.id);
        row.traces = super::digest::trace_links(dir, &row.id);
        row
    }
}

/// The cases a section plots: those results.json records (`plotted`, chosen from the plan), or
/// for an older results.json the default rule on the recorded parameters.
#[derive(Debug, Clone)]
struct Selection {
    /// `None`: the results did not record the choice.
    chosen_by: Option<ChosenBy>,
    /// Case ids (recorded) or case indices (the default rule applied here).
    ids: Vec<String>,
    indices: Vec<usize>,
}

impl Selection {
    /// The selection of manoeuvre `m` by the results `head`, the default rule capped at `max`
    /// cases when it records none.
    fn of(head: &Results, m: &ManoeuvreDigest, max: usize) -> Selection {
        let recorded = head
            .plotted
            .as_ref()
            .and_then(|all| all.iter().find(|p| p.manoeuvre == m.name));
        match recorded {
            Some(p) => Selection {
                chosen_by: Some(p.chosen_by),
                ids: p.cases.clone(),
                indices: Vec::new(),
            },
            None => Selection {
                chosen_by: None,
                ids: Vec::new(),
                indices: m
                    .default_plots(max)
                    .into_iter()
                    .map(|at| m.cases[at].index)
                    .collect(),
            },
        }
    }

    fn holds(&self, c: &CaseRecord) -> bool {
        self.indices.contains(&c.index) || self.ids.contains(&c.id)
    }

    /// What the section says about the choice; `missing`: chosen cases not in the results.
    fn note(&self, missing: &[String]) -> String {
        let mut note = match self.chosen_by {
            Some(ChosenBy::Plots) => {
                "Trace figures show the cases the campaign names under plots:, the same in every run."
                    .to_string()
            }
            Some(ChosenBy::Default) => format!(
                "Trace figures show the cases the campaign's default rule chooses from the swept                  values (lowest, highest and middle, at most {} cases), the same every run; the                  manoeuvre's `plots:` key chooses others.",
                crate::campaign::plots::DEFAULT_PLOTS
            ),
            None => "Trace figures show the cases of the default rule on the swept values                      (lowest, highest and middle), applied to the recorded parameters: this                      results.json does not record the campaign's choice."
                .to_string(),
        };
        if !missing.is_empty() {
            note.push_str(&format!(
                " Not in these results (another shard or --filter): {}.",
                missing.join(", ")
            ));
        }
        note
    }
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

pub use super::record::anchor;

/// The first pass over the records: the digest and the comparisons.
#[derive(Default)]
struct Gathered {
    digest: Digest,
    comparisons: Vec<ComparisonView>,
    rollup: Rollup,
}

impl Gathered {
    fn add(&mut self, dir: &Path, c: &CaseRecord) {
        self.digest.add(c);
        self.rollup.add(c);
        self.comparisons.extend(comparison::view(dir, c));
    }
}

/// Builds the report of the output folder `dir` from its results file `file`, compared with
/// `baseline` (folder, results, and this run's results, both with their cases) when given,
/// dated `date`; returns it with the case records for the page's rows. The trace figures draw
/// the cases the campaign chose (results.json `plotted`); for a results.json without that
/// field, the default rule on the recorded parameters, at most `max_traces` cases (4, as the
/// planner). Reads the records twice: once for the totals, the sweep points and the
/// comparisons, once for the few cases whose traces are plotted.
pub fn build(
    dir: &Path,
    file: &Path,
    baseline: Option<(&Path, &Results, &Results)>,
    date: &str,
    max_traces: usize,
) -> Result<(Report, Cases), ResultsError> {
    let mut first = Gathered::default();
    let (head, cases, in_order) = Cases::open(file, &mut |c| first.add(dir, c))?;
    if !in_order {
        first = Gathered::default();
        cases.for_each(&mut |c| first.add(dir, c))?;
    }
    let Gathered {
        mut digest,
        comparisons,
        rollup,
    } = first;
    digest.in_campaign_order(&head.manoeuvres);
    let picked: Vec<Selection> = digest
        .manoeuvres
        .iter()
        .map(|m| Selection::of(&head, m, max_traces.max(1)))
        .collect();
    let mut plotted: Vec<CaseRecord> = Vec::new();
    cases.for_each(&mut |c| {
        let of = digest.manoeuvres.iter().position(|m| m.name == c.manoeuvre);
        if of.is_some_and(|m| picked[m].holds(c)) {
            plotted.push(c.clone());
        }
    })?;
    let (appendix, hull) = appendix(&head);
    let sections: Vec<Section> = digest
        .manoeuvres
        .iter()
        .zip(&picked)
        .map(|(m, picked)| {
            let of: Vec<&CaseRecord> = plotted.iter().filter(|c| c.manoeuvre == m.name).collect();
            let missing: Vec<String> = picked
                .ids
                .iter()
                .filter(|id| of.iter().all(|c| &c.id != *id))
                .cloned()
                .collect();
            section(
                (dir, baseline.map(|(d, ..)| d)),
                m,
                &of,
                hull,
                picked.note(&missing),
            )
        })
        .collect();
    let report = Report {
        cover: Cover {
            reference: super::comparison_summary::summary(&comparisons),
            ..cover(&head, &digest, &sections, date)
        },
        baseline: baseline.map(|(d, old, new)| compare(&d.display().to_string(), old, new)),
        sections,
        comparisons,
        rollup: rollup.rows(),
        appendix,
        autopilots: digest.autopilots,
        notes: Vec::new(),
        exit_code: digest.totals.exit_code(),
    };
    Ok((report, cases))
}

fn cover(results: &Results, d: &Digest, sections: &[Section], date: &str) -> Cover {
    let t = &d.totals;
    let (pass, fail, errors) = (t.pass, t.fail, t.errors);
    let (verdict, verdict_class) = if t.cases == 0 {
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
        .zip(&d.manoeuvres)
        .map(|(s, m)| {
            let of = &m.totals;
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
        campaign_file: tidy_path(&results.campaign_file),
        campaign_sha256: results.campaign_sha256.clone(),
        vessel: results.vessel.clone(),
        vessel_file: tidy_path(&results.vessel_file),
        vessel_sha256: results.vessel_sha256.clone(),
        subsim_version: results.subsim_version.clone(),
        report_version: env!("CARGO_PKG_VERSION").to_string(),
        date: date.to_string(),
        shard: results.shard.clone().unwrap_or_default(),
        total_cases: results.total_cases,
        verdict: verdict.into(),
        verdict_class: verdict_class.into(),
        cases: t.cases,
        pass,
        fail,
        errors,
        verdicts: d.verdicts,
        verdicts_failed: d.verdicts_failed,
        verdicts_not_reached: d.verdicts_not_reached,
        advisory_failed: d.advisory_failed,
        manoeuvres,
        signs: super::signs::sign_conventions(results.vessel_summary.as_ref()),
        reference: None,
    }
}

/// The rows of case `c` in the requirement table, one per verdict.
pub fn requirement_rows(c: &CaseRecord) -> Vec<RequirementRow> {
    let mut rows = Vec::new();
    {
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
                // As written in campaigns (it copies as it is); the table's CSS breaks it.
                metric: v.metric.clone(),
                limit,
                value: v.value_text(),
                value_sort: sort(v.value),
                margin: v.margin_text(),
                margin_sort: sort(v.margin),
                status: v.status_text(),
                class: v.class().into(),
                severity: v.severity_text(),
                note: v.note.clone().unwrap_or_default(),
                bound: v.bound_class().to_string(),
                ended: v.ended_text().unwrap_or_default(),
            });
        }
    }
    rows
}

/// The section of manoeuvre `m`: its sweep figures, and the trace figures of the `picked`
/// cases read from `dir`, each with the same case's trace in the baseline folder drawn faintly
/// behind when there is one (a case the baseline did not run, or ran without traces, has none).
fn section(
    (dir, baseline_dir): (&Path, Option<&Path>),
    m: &ManoeuvreDigest,
    picked: &[&CaseRecord],
    hull: Hull,
    plots_note: String,
) -> Section {
    let swept = m.swept_keys();
    let mut notes = Vec::new();
    let mut shown: Vec<Shown<'_>> = Vec::new();
    for c in picked {
        match c.trace(dir) {
            Ok(samples) => shown.push(Shown {
                case: c,
                channels: c.trace_channels(dir),
                samples,
                label: case_label(c, &swept),
                colour: shown.len(),
                baseline: baseline_dir.and_then(|b| c.trace(b).ok()),
            }),
            Err(e) => notes.push(e),
        }
    }
    let mut figures = Vec::new();
    if m.cases.len() > 1 {
        for f in sweep_figures(m, &swept) {
            match f {
                Ok(f) => figures.push(f),
                Err(e) => notes.push(e),
            }
        }
    }
    let (trace_figs, trace_notes) = trace_figures(&shown, hull);
    figures.extend(trace_figs);
    notes.extend(trace_notes);
    let shown_ids: Vec<String> = shown.iter().map(|s| s.case.id.clone()).collect();
    // The rows the digest kept (all cases of a small manoeuvre, else those that did not
    // pass), and the plotted cases, in case order.
    let mut listed = m.rows.clone();
    for s in &shown {
        if let Some(at) = m.cases.iter().position(|d| d.index == s.case.index)
            && !listed.iter().any(|(a, _)| *a == at)
        {
            listed.push((at, CaseRow::of(s.case)));
        }
    }
    listed.sort_by_key(|(at, _)| *at);
    let cases: Vec<CaseRow> = listed
        .into_iter()
        .map(|(_, mut row)| {
            row.shown = shown_ids.contains(&row.id);
            row.traces = super::digest::trace_links(dir, &row.id);
            row
        })
        .collect();
    // Rows beyond those held: every case that did not pass, and the plotted ones that did.
    let listed = if m.rows_streamed {
        m.failing
            + shown
                .iter()
                .filter(|s| s.case.status() == crate::campaign::record::CaseStatus::Pass)
                .count()
    } else {
        cases.len()
    };
    let plotted: Vec<String> = picked.iter().map(|c| c.id.clone()).collect();
    let unplotted: Vec<CaseRow> = m
        .flagged
        .iter()
        .filter(|(_, row)| !plotted.contains(&row.id))
        .map(|(_, row)| CaseRow {
            traces: super::digest::trace_links(dir, &row.id),
            ..row.clone()
        })
        .collect();
    let unplotted_count = if m.flagged_streamed {
        m.flagged_count
            - picked
                .iter()
                .filter(|c| super::digest::needs_a_look(c))
                .count()
    } else {
        unplotted.len()
    };
    Section {
        name: m.name.clone(),
        anchor: anchor(&m.name),
        kind: m.kind.clone(),
        swept: swept.iter().map(|k| super::record::axis_label(k)).collect(),
        fixed: fixed_params(m, &swept),
        requirements: m.requirements.clone(),
        case_count: m.cases.len(),
        hidden_cases: m.cases.len() - listed,
        cases,
        shown: shown_ids,
        plotted,
        plots_note,
        unplotted,
        unplotted_count,
        figures,
        notes,
        streamed: Streamed {
            table: m.rows_streamed,
            unplotted: m.flagged_streamed && unplotted_count > 0,
            last_index: m.last_index,
            dir: dir.to_path_buf(),
        },
    }
}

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

    /// A 3 x 2 sweep of `turn` whose cases with an index in `failing` fail REQ-A.
    fn sweep_results(failing: &[usize], plotted: Option<serde_json::Value>) -> Results {
        let mut cases = Vec::new();
        for (i, (s, r)) in [(4, -35), (4, 35), (8, -35), (8, 35), (12, -35), (12, 35)]
            .into_iter()
            .enumerate()
        {
            let fail = failing.contains(&i);
            cases.push(json!({"index": i, "id": format!("turn-speed_kn={s}-rudder_deg={r}"),
                "manoeuvre": "turn", "kind": "turning_circle",
                "params": {"speed_kn": s, "rudder_deg": r, "depth_m": 100},
                "outcome": {"kind": "completed"}, "verdicts": [{"id": "REQ-A", "metric": "advance_m",
                "unit": "m", "value": if fail { 300.0 } else { 100.0 },
                "limit": {"op": "<=", "value": 279.0}, "limit_text": "<= 279 m",
                "margin": if fail { -21.0 } else { 179.0 },
                "status": if fail { "fail" } else { "pass" }, "severity": "required"}]}));
        }
        let mut r = results(cases);
        r.manoeuvres = vec!["turn".into()];
        r.plotted = plotted.map(|p| serde_json::from_value(p).unwrap());
        r
    }

    /// The plotted ids and the listed failing, unplotted ids of `r`'s section.
    fn plotted_of(r: &Results, name: &str) -> (Vec<String>, Vec<String>, String) {
        let dir = std::env::temp_dir().join(format!("subsim-plots-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        std::fs::write(&file, serde_json::to_string(r).unwrap()).unwrap();
        let (report, _) = build(Path::new("/nonexistent"), &file, None, "today", 4).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let s = &report.sections[0];
        let unplotted = s.unplotted.iter().map(|c| c.id.clone()).collect();
        (s.plotted.clone(), unplotted, s.plots_note.clone())
    }

    #[test]
    fn the_plotted_cases_are_the_recorded_ones_whatever_fails() {
        let chosen = json!([{"manoeuvre": "turn", "chosen_by": "plots",
            "cases": ["turn-speed_kn=4-rudder_deg=35", "turn-speed_kn=12-rudder_deg=-35"]}]);
        let (a, none_listed, note) = plotted_of(&sweep_results(&[], Some(chosen.clone())), "a");
        let (b, listed, _) = plotted_of(&sweep_results(&[1, 2, 3], Some(chosen)), "b");
        assert_eq!(
            a,
            [
                "turn-speed_kn=4-rudder_deg=35",
                "turn-speed_kn=12-rudder_deg=-35"
            ]
        );
        assert_eq!(a, b);
        assert!(none_listed.is_empty());
        // case 1 fails but is plotted; 2 and 3 are listed
        assert_eq!(
            listed,
            [
                "turn-speed_kn=8-rudder_deg=-35",
                "turn-speed_kn=8-rudder_deg=35"
            ]
        );
        assert!(note.contains("names under plots:"), "{note}");
    }

    #[test]
    fn an_older_results_file_plots_the_default_rule_of_its_parameters() {
        let (a, _, note) = plotted_of(&sweep_results(&[], None), "c");
        let (b, _, _) = plotted_of(&sweep_results(&[0, 4, 5], None), "d");
        // lowest (4, -35), highest (12, 35), middle (8, -35), speed highest (12, -35)
        assert_eq!(
            a,
            [
                "turn-speed_kn=4-rudder_deg=-35",
                "turn-speed_kn=8-rudder_deg=-35",
                "turn-speed_kn=12-rudder_deg=-35",
                "turn-speed_kn=12-rudder_deg=35"
            ]
        );
        assert_eq!(a, b, "chosen by the parameters, not by the verdicts");
        assert!(note.contains("does not record"), "{note}");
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
        let dir = std::env::temp_dir().join(format!("subsim-model-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("results.json");
        std::fs::write(&file, serde_json::to_string(&r).unwrap()).unwrap();
        let (report, _) = build(Path::new("/nonexistent"), &file, None, "today", 4).unwrap();
        assert_eq!(report.cover.verdict, "ERROR");
        assert_eq!((report.cover.pass, report.cover.errors), (1, 1));
        assert_eq!(report.sections.len(), 2);
        assert_eq!(report.sections[0].figures.len(), 0);
        let rows: Vec<RequirementRow> = r.cases.iter().flat_map(requirement_rows).collect();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].limit, "<= 4.5 L (<= 279 m)");
        assert_eq!(rows[1].class, "not-reached");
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
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
