//! What the report keeps of the case records after one pass over `results.json`: the totals
//! of the cover and, per manoeuvre, the few numbers a sweep plot and the choice of plotted
//! cases need ([`CaseDigest`]: status, the parameters that differ from the manoeuvre's first
//! case, value / margin / limit per verdict), the case rows a section lists (those that did
//! not pass) and those it names under its figures when they are not plotted (failed, a metric
//! not reached, errored or ended early). A few hundred bytes per case instead of the record's several kB; everything
//! else of a record is rendered when a later pass reads it again.

use serde::Serialize;
use serde_json::{Map, Value};

use super::record::{CaseRecord, CaseView, VerdictView};
use crate::campaign::limit::Unit;
use crate::campaign::record::{CaseOutcome, CaseStatus, Totals};
use crate::campaign::requirement::Status;

/// A section lists every case up to this many; beyond, only those that did not pass.
pub const MAX_CASE_ROWS: usize = 30;

/// A section's rows (its case table, its list of cases not plotted) are held in the digest up
/// to this many each (about 0.5 MB); beyond, the page writes them as it reads the records
/// again ([`super::page`]), so that a sweep of thousands of failing cases costs no memory per
/// case. Each such pass costs about 15 ms per 1,000 cases of results.json, so a few hundred
/// rows are held rather than read again.
pub const HELD_ROWS: usize = 500;

/// One case of a section's case table.
#[derive(Debug, Clone, Serialize)]
pub struct CaseRow {
    pub id: String,
    pub outcome: String,
    pub status: String,
    pub class: String,
    pub verdicts: String,
    /// The run ended early and left metrics that are bounds or not reached.
    pub bounds: bool,
    pub shown: bool,
    /// Relative links to the case's trace files that exist in the output folder (`trace.csv`,
    /// `trace.mcap`), so the folder can be zipped with the report.
    pub traces: Vec<TraceLink>,
}

/// A link to one trace file of a case.
#[derive(Debug, Clone, Serialize)]
pub struct TraceLink {
    pub name: &'static str,
    pub href: String,
}

/// The trace files of case `id` that exist in the output folder `dir`, as links relative to it.
pub fn trace_links(dir: &std::path::Path, id: &str) -> Vec<TraceLink> {
    ["trace.csv", "trace.mcap"]
        .into_iter()
        .filter(|name| dir.join("cases").join(id).join(name).is_file())
        .map(|name| TraceLink {
            name,
            href: format!("cases/{}/{name}", href_escape(id)),
        })
        .collect()
}

/// A case id in a URL path: the characters case ids may hold are safe except `=`, which is
/// kept, and anything else (never written by the planner) percent-encoded.
fn href_escape(id: &str) -> String {
    id.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'=' => {
                (b as char).to_string()
            }
            other => format!("%{other:02X}"),
        })
        .collect()
}

impl CaseRow {
    /// The row of `c` (not marked as plotted).
    pub fn of(c: &CaseRecord) -> CaseRow {
        CaseRow {
            id: c.id.clone(),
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
            bounds: !c.bounds.is_empty(),
            shown: false,
            traces: Vec::new(),
        }
    }
}

/// A verdict as a sweep plot sees it.
#[derive(Debug, Clone, Copy)]
pub struct VerdictPoint {
    /// Index into [`ManoeuvreDigest::plotted`].
    pub req: usize,
    pub value: Option<f64>,
    pub margin: Option<f64>,
    /// The (upper, for `between`) limit value, when the limit evaluated.
    pub limit: Option<f64>,
    pub status: Status,
    pub advisory: bool,
    /// `value` is a lower or upper bound (the case's run ended early).
    pub bound: Option<crate::metrics::EarlyValue>,
}

/// One case of a manoeuvre, in brief.
#[derive(Debug, Clone)]
pub struct CaseDigest {
    pub index: usize,
    pub status: CaseStatus,
    /// The parameters that differ from those of the manoeuvre's first case (`None`: the case
    /// has no such key), by index into the manoeuvre's key table.
    params: Vec<(usize, Option<Value>)>,
    pub verdicts: Vec<VerdictPoint>,
}

/// A requirement as the sweep plots name it, in order of first appearance.
#[derive(Debug, Clone)]
pub struct PlottedRequirement {
    pub id: String,
    pub metric: String,
    pub unit: Unit,
    pub limit_text: String,
}

/// The cases of one manoeuvre, in brief, in case order.
#[derive(Debug, Clone, Default)]
pub struct ManoeuvreDigest {
    pub name: String,
    /// The kind of its first case.
    pub kind: String,
    /// The parameters of its first case.
    pub first: Map<String, Value>,
    /// Parameter keys that some case has with another value than the first (or only some
    /// cases have).
    keys: Vec<String>,
    pub totals: Totals,
    /// The requirement lines of the section (`id: metric limit (advisory) - source`), each once.
    pub requirements: Vec<String>,
    pub plotted: Vec<PlottedRequirement>,
    pub cases: Vec<CaseDigest>,
    /// The rows the section lists so far, by position in `cases`: every case while there are
    /// at most [`MAX_CASE_ROWS`], beyond only those that did not pass; none once there are
    /// more than [`HELD_ROWS`] ([`ManoeuvreDigest::rows_streamed`]).
    pub rows: Vec<(usize, CaseRow)>,
    /// The cases a reader must find whether plotted or not, by position in `cases`: failed, a
    /// verdict not reached, errored or ended early ([`needs_a_look`]); none once there are
    /// more than [`HELD_ROWS`] ([`ManoeuvreDigest::flagged_streamed`]).
    pub flagged: Vec<(usize, CaseRow)>,
    /// Cases that did not pass.
    pub failing: usize,
    /// Cases that [`needs_a_look`].
    pub flagged_count: usize,
    /// More rows than [`HELD_ROWS`]: `rows` is empty and the page reads them again.
    pub rows_streamed: bool,
    /// More flagged cases than [`HELD_ROWS`]: `flagged` is empty and the page reads them again.
    pub flagged_streamed: bool,
    /// The largest case index of the manoeuvre: a pass for its rows ends there.
    pub last_index: usize,
}

/// Whether case `c` failed, has a verdict not reached (advisory ones too), errored or ended
/// before its end time (surfaced, depth limit): the cases listed under a section's figures
/// when they are not among the plotted ones.
pub fn needs_a_look(c: &CaseRecord) -> bool {
    c.status() != CaseStatus::Pass
        || !matches!(c.outcome, CaseOutcome::Completed)
        || c.verdicts.iter().any(|v| v.status == Status::NotReached)
}

impl ManoeuvreDigest {
    /// A manoeuvre named `name`, no case yet.
    pub fn new(name: &str) -> ManoeuvreDigest {
        ManoeuvreDigest {
            name: name.to_string(),
            ..ManoeuvreDigest::default()
        }
    }

    /// Counts one more case of this manoeuvre (cases come in case order).
    pub fn add(&mut self, c: &CaseRecord) {
        if self.cases.is_empty() {
            self.kind = c.kind.clone();
            self.first = c.params.clone();
        }
        self.totals.add(c);
        let mut params = Vec::new();
        let first = &self.first;
        let differ = first
            .iter()
            .filter(|(k, v)| c.params.get(*k) != Some(*v))
            .map(|(k, _)| (k, c.params.get(k)))
            .chain(
                c.params
                    .iter()
                    .filter(|(k, _)| !first.contains_key(*k))
                    .map(|(k, v)| (k, Some(v))),
            );
        for (k, v) in differ {
            let at = match self.keys.iter().position(|x| x == k) {
                Some(at) => at,
                None => {
                    self.keys.push(k.clone());
                    self.keys.len() - 1
                }
            };
            params.push((at, v.cloned()));
        }
        let mut verdicts = Vec::with_capacity(c.verdicts.len());
        for v in &c.verdicts {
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
            if !self.requirements.contains(&text) {
                self.requirements.push(text);
            }
            let req = match self.plotted.iter().position(|r| r.id == v.id) {
                Some(at) => at,
                None => {
                    self.plotted.push(PlottedRequirement {
                        id: v.id.clone(),
                        metric: v.metric.clone(),
                        unit: v.unit,
                        limit_text: v.limit_text.clone(),
                    });
                    self.plotted.len() - 1
                }
            };
            verdicts.push(VerdictPoint {
                req,
                value: v.value,
                margin: v.margin,
                limit: v.limit_values().last().copied(),
                status: v.status,
                advisory: v.advisory(),
                bound: v.bound,
            });
        }
        let status = c.status();
        self.cases.push(CaseDigest {
            index: c.index,
            status,
            params,
            verdicts,
        });
        let n = self.cases.len();
        self.last_index = self.last_index.max(c.index);
        if needs_a_look(c) {
            self.flagged_count += 1;
            if self.flagged_count > HELD_ROWS {
                self.flagged_streamed = true;
                self.flagged = Vec::new();
            } else {
                self.flagged.push((n - 1, CaseRow::of(c)));
            }
        }
        if status != CaseStatus::Pass {
            self.failing += 1;
        }
        if !self.rows_streamed && (n <= MAX_CASE_ROWS || status != CaseStatus::Pass) {
            self.rows.push((n - 1, CaseRow::of(c)));
        }
        if n == MAX_CASE_ROWS + 1 {
            self.rows
                .retain(|(at, _)| self.cases[*at].status != CaseStatus::Pass);
        }
        if self.rows.len() > HELD_ROWS {
            self.rows_streamed = true;
            self.rows = Vec::new();
        }
    }

    /// Whether the case table of a manoeuvre with more than [`MAX_CASE_ROWS`] cases lists
    /// `c`, one of its cases, whose trace is drawn when `shown`: the rule the held rows follow,
    /// for the rows the page reads again.
    pub fn lists(c: &CaseRecord, shown: bool) -> bool {
        shown || c.status() != CaseStatus::Pass
    }

    /// The value of parameter `key` of `case`.
    pub fn param<'a>(&'a self, case: &'a CaseDigest, key: &str) -> Option<&'a Value> {
        match case.params.iter().find(|(k, _)| self.keys[*k] == key) {
            Some((_, v)) => v.as_ref(),
            None => self.first.get(key),
        }
    }

    /// The parameters whose values differ between the cases: `speed_kn` first, then
    /// deflections (`*_deg`), then the others, each group in key order.
    pub fn swept_keys(&self) -> Vec<String> {
        let mut keys = self.keys.clone();
        // The order the default rule of the plotted cases uses too.
        crate::campaign::plots::order_keys(&mut keys);
        keys
    }

    /// The positions in `cases` of the default rule of the plotted cases
    /// ([`crate::campaign::plots::default_plots`]) on the recorded parameters, at most `max`:
    /// for a results.json from before the plan recorded its choice (`plotted`).
    pub fn default_plots(&self, max: usize) -> Vec<usize> {
        let keys = self.swept_keys();
        crate::campaign::plots::default_plots(
            self.cases.len(),
            &keys,
            &|c, k| self.param(&self.cases[c], k),
            max,
        )
    }
}

/// The whole campaign in brief: the cover's totals and one [`ManoeuvreDigest`] per manoeuvre.
#[derive(Debug, Clone, Default)]
pub struct Digest {
    pub totals: Totals,
    pub verdicts: usize,
    /// Required verdicts failed, and not reached; advisory verdicts not met.
    pub verdicts_failed: usize,
    pub verdicts_not_reached: usize,
    pub advisory_failed: usize,
    /// Cases with an autopilot record.
    pub autopilots: usize,
    /// In order of appearance; [`Digest::in_campaign_order`] puts them in campaign order.
    pub manoeuvres: Vec<ManoeuvreDigest>,
}

impl Digest {
    /// The manoeuvres in campaign order (`names`, each even without a case), then those only
    /// the cases name.
    pub fn in_campaign_order(&mut self, names: &[String]) {
        let mut seen = std::mem::take(&mut self.manoeuvres);
        for n in names {
            let m = match seen.iter().position(|m| &m.name == n) {
                Some(at) => seen.remove(at),
                None => ManoeuvreDigest::new(n),
            };
            self.manoeuvres.push(m);
        }
        self.manoeuvres.extend(seen);
    }

    /// Counts one more case (cases come in case order).
    pub fn add(&mut self, c: &CaseRecord) {
        self.totals.add(c);
        for v in &c.verdicts {
            self.verdicts += 1;
            match (v.advisory(), v.status) {
                (false, Status::Fail) => self.verdicts_failed += 1,
                (false, Status::NotReached) => self.verdicts_not_reached += 1,
                (true, s) if s != Status::Pass => self.advisory_failed += 1,
                _ => {}
            }
        }
        self.autopilots += usize::from(c.autopilot.is_some());
        let m = match self.manoeuvres.iter().position(|m| m.name == c.manoeuvre) {
            Some(at) => at,
            None => {
                self.manoeuvres.push(ManoeuvreDigest::new(&c.manoeuvre));
                self.manoeuvres.len() - 1
            }
        };
        self.manoeuvres[m].add(c);
    }
}
