//! Passes 2 and 3: validate a campaign file against the manoeuvre kinds, the metrics and the
//! vessel, collecting every problem with file, line, column and YAML path, then resolve it into
//! the ordered list of fully specified cases.

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;
use serde_json::{Map, Value};
use serde_saphyr::Spanned;
use sha2::{Digest, Sha256};

pub use super::case::Case;
use super::envelope::plan::{EnvelopePlan, check_envelope};
use super::evaluate::{case_metric_names, metric_names};
use super::param_table::ParamTable;
use super::plots::{ChosenBy, DEFAULT_PLOTS, PlotCase, Plotted, default_plots};
use super::reference::{ReferencePlan, plan_reference};
use super::requirement::{Requirement, RequirementError};
use super::requirement_checks::{RequirementChecks, Written, case_context};
use super::shape::Unreadable;
use super::spec::{
    BudgetSpec, CampaignSpec, DefaultsSpec, EnvelopeSpec, ManoeuvreEntrySpec, RUN_KEYS, TraceMode,
    UncertaintySpec,
};
use super::uncertainty::plan::{UncertaintyPlan, plan_uncertainty};
use crate::dataset::{DatasetError, LoadedVessel, load_vessel};
use crate::manoeuvre::{Manoeuvre, ManoeuvreError, PreparedRun};
use crate::physics::solver;

use crate::yaml::{MAX_CAMPAIGN_BYTES, nearest, read_input};

/// One problem in a campaign or the files it names.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Problem {
    pub file: String,
    pub line: usize,
    pub column: usize,
    /// YAML path, e.g. `manoeuvres[2].with.rudder_deg`.
    pub path: String,
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.column, self.message
            )
        } else {
            write!(
                f,
                "{}:{}:{}: {}: {}",
                self.file, self.line, self.column, self.path, self.message
            )
        }
    }
}

/// Why a campaign cannot run (nothing runs: exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error("{file}: cannot read the campaign: {source}")]
    Io {
        file: String,
        source: std::io::Error,
    },
    /// A YAML syntax or shape error (serde stops at the first one).
    #[error("{0}")]
    Syntax(String),
    /// Every problem found, sorted by file and position.
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n"))]
    Invalid(Vec<Problem>),
}

/// A manoeuvre of the campaign, with its validated requirements.
#[derive(Debug, Clone, Serialize)]
pub struct ManoeuvrePlan {
    pub name: String,
    pub kind: String,
    pub requirements: Vec<Requirement>,
    /// The legacy reference of the manoeuvre's single case, if any.
    #[serde(skip)]
    pub reference: Option<ReferencePlan>,
    /// The uncertain coefficients its cases sample (its own block or the campaign's; shared, so
    /// every manoeuvre under the campaign's block draws the same boats).
    #[serde(skip)]
    pub uncertainty: Option<Arc<UncertaintyPlan>>,
    /// The cases the report draws the traces of ([`super::plots`]), chosen from the plan.
    #[serde(skip)]
    pub plotted: Plotted,
}

/// A validated, planned campaign.
#[derive(Debug)]
pub struct Campaign {
    pub name: String,
    pub description: Option<String>,
    pub file: PathBuf,
    pub sha256: String,
    pub vessel_file: PathBuf,
    pub vessel: LoadedVessel,
    pub manoeuvres: Vec<ManoeuvrePlan>,
    /// Where each manoeuvre's cases come from: the cases are resolved again from the campaign
    /// file when they are asked for ([`Campaign::case`]), not held, so the plan does not grow
    /// with the number of cases.
    sources: Vec<CaseSource>,
    /// The number of cases.
    case_total: usize,
    /// The campaign file as read, and its defaults, that the cases are resolved from.
    spec: CampaignSpec,
    defaults: DefaultsSpec,
    /// The envelope searches, one per manoeuvre with an `envelope`, in campaign order.
    pub envelopes: Vec<EnvelopePlan>,
    /// Which cases write their traces (`traces:`, default all).
    pub traces: TraceMode,
    /// `subsim run --sample K`: every case runs the vessel of sample K of its uncertainty
    /// design (with its trace) instead of the nominal one and its samples.
    pub sample: Option<usize>,
}

/// The cases of one manoeuvre: case indices `first..first + count`, the `count` combinations of
/// entry `entry` of the campaign file.
#[derive(Debug, Clone, Copy)]
struct CaseSource {
    entry: usize,
    kind: &'static str,
    manoeuvre: usize,
    first: usize,
    count: usize,
    /// The right-hand-side budget and the wall-clock limit of its cases.
    work: (u64, Option<f64>),
}

impl Campaign {
    /// The number of cases.
    pub fn case_count(&self) -> usize {
        self.case_total
    }

    /// Case `index` (`< case_count()`), resolved from the campaign file as the plan resolved
    /// and checked it: every case of a planned campaign resolves, so this never fails.
    ///
    /// # Panics
    /// On an index out of range.
    pub fn case(&self, index: usize) -> Case {
        assert!(
            index < self.case_total,
            "case {index} of {}",
            self.case_total
        );
        let at = self.sources.partition_point(|s| s.first + s.count <= index);
        let s = self.sources[at];
        let e = &self.spec.manoeuvres[s.entry].value;
        let path = format!("manoeuvres[{}]", s.entry);
        let mut p = Problems {
            file: "",
            list: Vec::new(),
        };
        let resolved = resolve_at(&path, e, &self.defaults, index - s.first);
        resolve_case(
            &mut p,
            &path,
            e,
            s.kind,
            resolved,
            (index, s.manoeuvre, s.work),
            &self.defaults,
        )
        .expect("a case of a planned campaign resolves")
    }

    /// Whether any of the cases `indices` samples an uncertainty design (its manoeuvre has
    /// one).
    pub fn has_uncertainty(&self, indices: &[usize]) -> bool {
        let sampled: Vec<&CaseSource> = self
            .sources
            .iter()
            .filter(|s| self.manoeuvres[s.manoeuvre].uncertainty.is_some())
            .collect();
        !sampled.is_empty()
            && indices.iter().any(|i| {
                sampled
                    .iter()
                    .any(|s| (s.first..s.first + s.count).contains(i))
            })
    }

    /// Every case, in case order, each resolved when it is reached.
    pub fn cases(&self) -> impl ExactSizeIterator<Item = Case> + '_ {
        (0..self.case_total).map(|i| self.case(i))
    }

    /// The prepared run of `case`. Validation prepared every case to check it and kept none
    /// (a prepared run is about 1.5 kB, so a large sweep would hold them all until they run):
    /// the case is prepared again when it runs, on the case's thread.
    pub fn prepared(&self, case: &Case) -> Result<PreparedRun, ManoeuvreError> {
        case.spec.prepare(&self.vessel.vessel, &case.run_settings())
    }
}

/// Default duration when neither the campaign nor the manoeuvre gives one [s].
pub const DEFAULT_DURATION_S: f64 = 300.0;

/// Default of [`PlanLimits::max_cases`] (`subsim run --max-cases` overrides it).
pub const DEFAULT_MAX_CASES: u64 = 100_000;

/// Bounds a campaign must stay within to be planned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanLimits {
    /// Most cases the campaign may resolve to, counted from the sweep sizes before any case is
    /// built.
    pub max_cases: u64,
    /// Wall-clock limit of each case's run [s] (`--case-timeout-s`); none by default.
    pub case_timeout_s: Option<f64>,
}

impl Default for PlanLimits {
    fn default() -> Self {
        PlanLimits {
            max_cases: DEFAULT_MAX_CASES,
            case_timeout_s: None,
        }
    }
}

/// Reads, validates and plans a campaign file within the default [`PlanLimits`].
pub fn load_campaign(path: &Path) -> Result<Campaign, CampaignError> {
    load_campaign_within(path, &PlanLimits::default())
}

/// Reads, validates and plans a campaign file within `limits`.
pub fn load_campaign_within(path: &Path, limits: &PlanLimits) -> Result<Campaign, CampaignError> {
    let file = path.display().to_string();
    let bytes = read_input(path, MAX_CAMPAIGN_BYTES).map_err(|source| CampaignError::Io {
        file: file.clone(),
        source,
    })?;
    let text = String::from_utf8(bytes.clone()).map_err(|_| {
        let (line, column) = crate::yaml::first_invalid_utf8(&bytes).unwrap_or((1, 1));
        CampaignError::Syntax(format!(
            "{file}:{line}:{column}: not UTF-8 text: this byte is not UTF-8 (save the file as UTF-8)"
        ))
    })?;
    let spec: CampaignSpec = serde_saphyr::from_str_with_options(&text, crate::yaml::options())
        .map_err(|e| match super::shape::unreadable(&file, &text, &e) {
            Unreadable::One(message) => CampaignError::Syntax(message),
            Unreadable::Many(problems) => CampaignError::Invalid(
                problems
                    .into_iter()
                    .map(|p| Problem {
                        file: file.clone(),
                        line: p.pos.line,
                        column: p.pos.column,
                        path: p.path,
                        message: p.message,
                    })
                    .collect(),
            ),
        })?;
    let sha256 = hex(&Sha256::digest(&bytes));
    plan(path, &file, spec, sha256, limits)
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Collects problems of one file.
struct Problems<'a> {
    file: &'a str,
    list: Vec<Problem>,
}

impl Problems<'_> {
    fn at(&mut self, loc: &serde_saphyr::Location, path: String, message: String) {
        self.list.push(Problem {
            file: self.file.to_string(),
            line: loc.line() as usize,
            column: loc.column() as usize,
            path,
            message,
        });
    }
}

fn plan(
    path: &Path,
    file: &str,
    spec: CampaignSpec,
    sha256: String,
    limits: &PlanLimits,
) -> Result<Campaign, CampaignError> {
    let mut p = Problems {
        file,
        list: Vec::new(),
    };
    let base_dir = path.parent().unwrap_or(Path::new("."));
    let vessel_file = base_dir.join(&spec.vessel.value);
    let vessel = match load_vessel(&vessel_file) {
        Ok(v) => Some(v),
        Err(DatasetError::Io { source, .. }) => {
            p.at(
                &spec.vessel.referenced,
                "vessel".into(),
                format!(
                    "cannot read the vessel file {}: {source}",
                    vessel_file.display()
                ),
            );
            None
        }
        Err(DatasetError::Invalid { diagnostics, .. }) => {
            for d in diagnostics {
                p.list.push(Problem {
                    file: d.file.clone(),
                    line: d.line,
                    column: d.column,
                    path: d.path.clone(),
                    message: d.message.clone(),
                });
            }
            None
        }
    };
    let defaults = spec
        .defaults
        .as_ref()
        .map(|d| d.value.clone())
        .unwrap_or_default();
    if let Some(d) = &spec.defaults {
        for (key, v) in [
            ("duration_s", d.value.duration_s),
            ("sample_s", d.value.sample_s),
            ("rtol", d.value.rtol),
            ("fixed_step_s", d.value.fixed_step_s),
        ] {
            if let Some(v) = v
                && !(v > 0.0 && v.is_finite())
            {
                p.at(
                    &d.referenced,
                    format!("defaults.{key}"),
                    format!("expected a positive number, found {v}"),
                );
            }
        }
    }
    if spec.manoeuvres.is_empty() {
        p.at(
            &spec.vessel.referenced,
            "manoeuvres".into(),
            "expected at least one manoeuvre".into(),
        );
    }

    // The cases are counted from the sweep sizes before any is built: a campaign over the
    // maximum builds none (its other problems are still reported).
    let within_max_cases = check_case_count(&mut p, &spec, limits.max_cases);
    let campaign_budget = check_budget(&mut p, spec.budget.as_ref(), "budget".into());
    let mut manoeuvres = Vec::new();
    let mut sources: Vec<CaseSource> = Vec::new();
    let mut case_total = 0usize;
    let mut names = BTreeSet::new();
    let mut requirement_ids = BTreeSet::new();
    let mut case_ids = BTreeSet::new();
    let mut envelopes = Vec::new();
    let uncertain = |p: &mut Problems, u: &serde_saphyr::Spanned<UncertaintySpec>, at: &str| {
        let v = vessel.as_ref()?;
        match plan_uncertainty(u, at, &v.vessel.data) {
            Ok(plan) => Some(Arc::new(plan)),
            Err(problems) => {
                for (loc, path, message) in problems {
                    p.at(&loc, path, message);
                }
                None
            }
        }
    };
    let campaign_uncertainty = spec
        .uncertainty
        .as_ref()
        .and_then(|u| uncertain(&mut p, u, "uncertainty"));
    for (mi, entry) in spec.manoeuvres.iter().enumerate() {
        let e = &entry.value;
        let at = format!("manoeuvres[{mi}]");
        if !names.insert(e.name.value.clone()) {
            p.at(
                &e.name.referenced,
                format!("{at}.name"),
                format!("duplicate manoeuvre name `{}`", e.name.value),
            );
        }
        if let Err(m) = check_name(&e.name.value) {
            p.at(&e.name.referenced, format!("{at}.name"), m);
        }
        let Some(kind) = Manoeuvre::KINDS.iter().find(|k| **k == e.kind.value) else {
            let hint = nearest(&e.kind.value, Manoeuvre::KINDS)
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            p.at(
                &e.kind.referenced,
                format!("{at}.kind"),
                format!(
                    "unknown manoeuvre kind `{}`{hint} (kinds: {})",
                    e.kind.value,
                    Manoeuvre::KINDS.join(", ")
                ),
            );
            continue;
        };
        let checked = check_requirements(&mut p, &at, e, kind, &mut requirement_ids);
        let requirements: Vec<Requirement> = checked.iter().map(|(_, r)| r.clone()).collect();
        let mut checks = RequirementChecks::new(&checked);
        let reference = e.reference.as_ref().and_then(|r| {
            let known = metric_names(kind);
            match plan_reference(
                &r.value,
                base_dir,
                vessel.as_ref().map(|v| &v.vessel),
                &known,
            ) {
                Ok(plan) => Some(plan),
                Err(problems) => {
                    for (loc, key, message) in problems {
                        p.at(&loc, format!("{at}.reference.{key}"), message);
                    }
                    None
                }
            }
        });
        let uncertainty = match &e.uncertainty {
            Some(u) => uncertain(&mut p, u, &format!("{at}.uncertainty")),
            None => campaign_uncertainty.clone(),
        };
        let declared = e.uncertainty.is_some() || spec.uncertainty.is_some();
        for (ri, r) in e.requirements.iter().enumerate() {
            if r.value.probability.is_some() && !declared {
                p.at(
                    &r.referenced,
                    format!("{at}.requirements[{ri}].probability"),
                    "a probability target needs an `uncertainty` block (in the campaign or the manoeuvre)".into(),
                );
            }
        }
        manoeuvres.push(ManoeuvrePlan {
            name: e.name.value.clone(),
            kind: kind.to_string(),
            requirements,
            reference,
            uncertainty,
            plotted: Plotted {
                chosen_by: ChosenBy::Default,
                cases: Vec::new(),
            },
        });
        let budget = check_budget(&mut p, e.budget.as_ref(), format!("{at}.budget"))
            .unwrap_or(campaign_budget.unwrap_or(solver::MAX_RHS_EVALS));
        let work = (budget, limits.case_timeout_s);
        let first_case = case_total;
        let unknown = super::case_keys::unknown_keys(&at, e, kind);
        let keys_known = unknown.is_empty();
        for (loc, path, message) in unknown {
            p.at(&loc, path, message);
        }
        let count = if within_max_cases && keys_known {
            check_sweep_lists(&mut p, &at, e);
            case_count(e) as usize
        } else {
            0
        };
        // Each case is resolved, checked and dropped: `Campaign::case` resolves it again when
        // it runs, so the plan holds no case. What the `plots:` choice needs is kept for this
        // manoeuvre only: the parameters, each distinct value once, for the default rule; the
        // ids and swept keys of every case only when `plots:` picks cases by them.
        let picks = matches!(
            e.plots.as_ref().map(|p| &p.value),
            Some(super::spec::PlotsSpec::Picks(_))
        );
        let mut plot_cases: Vec<PlotCase> = Vec::new();
        let mut built = ParamTable::default();
        for k in 0..count {
            let index = case_total;
            let resolved = resolve_at(&at, e, &defaults, k);
            if picks {
                plot_cases.push(PlotCase {
                    id: case_id(&e.name.value, &resolved.id_keys, resolved.explicit_index),
                    keys: resolved.id_keys.clone(),
                });
            }
            let Some(case) = resolve_case(
                &mut p,
                &at,
                e,
                kind,
                resolved,
                (index, manoeuvres.len() - 1, work),
                &defaults,
            ) else {
                continue;
            };
            // Prepared to check it and its requirements, and dropped: the run prepares it
            // again (`Campaign::prepared`).
            if let Some(v) = &vessel {
                match case.spec.prepare(&v.vessel, &case.run_settings()) {
                    Ok(run) => checks.case(
                        &case.id,
                        &case_context(v.vessel.length(), &case.params),
                        Some(&case_metric_names(&run.metric_hints)),
                    ),
                    Err(err) => p.at(
                        &entry.referenced,
                        format!("{at} case `{}`", case.id),
                        err.to_string(),
                    ),
                }
            }
            if !case_ids.insert(case.id.clone()) {
                p.at(
                    &entry.referenced,
                    at.clone(),
                    format!("two cases have the id `{}`: give the manoeuvres different names or the cases different keys", case.id),
                );
            }
            built.push(&case.params);
            case_total += 1;
        }
        sources.push(CaseSource {
            entry: mi,
            kind,
            manoeuvre: manoeuvres.len() - 1,
            first: first_case,
            count: case_total - first_case,
            work,
        });
        // Checked only when the cases were built (a campaign over the maximum or with unknown
        // keys builds none, and its plots would name cases that are not there).
        if within_max_cases
            && keys_known
            && let Some(plotted) =
                plotted_cases(&mut p, (&at, e, &defaults), (count, &plot_cases), &built)
            && let Some(m) = manoeuvres.last_mut()
        {
            m.plotted = plotted;
        }
        if let Some(env) = &e.envelope
            && let Some(plan) = plan_envelope(
                &mut p,
                &at,
                e,
                env,
                kind,
                &defaults,
                (manoeuvres.len() - 1, work),
            )
        {
            if let Some(v) = &vessel {
                for &speed in &plan.speeds_kn {
                    let params = Map::from_iter([("speed_kn".to_string(), Value::from(speed))]);
                    checks.case(
                        &format!("{} envelope at {speed} kn", e.name.value),
                        &case_context(v.vessel.length(), &params),
                        None,
                    );
                }
            }
            envelopes.push(plan);
        }
        for (loc, path, message) in checks.problems() {
            p.at(&loc, path, message);
        }
        if let Some(r) = &e.reference
            && case_total - first_case > 1
        {
            p.at(
                &r.referenced,
                format!("{at}.reference"),
                format!(
                    "a reference belongs to one case, but this manoeuvre has {}: give it no sweep (or one case)",
                    case_total - first_case
                ),
            );
        }
    }
    let mut list = p.list;
    list.sort();
    list.dedup();
    match (vessel, list.is_empty()) {
        (Some(vessel), true) => Ok(Campaign {
            name: spec.name.clone().unwrap_or_else(|| {
                path.file_stem()
                    .map_or("campaign".into(), |s| s.to_string_lossy().into_owned())
            }),
            description: spec.description.clone(),
            file: path.to_path_buf(),
            sha256,
            vessel_file,
            vessel,
            manoeuvres,
            sources,
            case_total,
            traces: spec.traces.unwrap_or_default(),
            spec,
            defaults,
            envelopes,
            sample: None,
        }),
        _ => Err(CampaignError::Invalid(list)),
    }
}

/// The plotted cases of entry `e` ([`super::plots`]): those its `plots:` selects among
/// `plot_cases` (every one of its `count` cases, in order, when `plots:` picks cases), else
/// the default rule on the parameters of the cases that resolved (`built`); `None` (with
/// problems at `plots:`) when the selection is invalid or a case did not resolve. The ids of
/// the chosen cases are made again from their sweep position.
fn plotted_cases(
    p: &mut Problems,
    (at, e, defaults): (&str, &ManoeuvreEntrySpec, &DefaultsSpec),
    (count, plot_cases): (usize, &[PlotCase]),
    built: &ParamTable,
) -> Option<Plotted> {
    let positions = match &e.plots {
        Some(plots) => {
            let every = |n: usize| (0..n).collect::<Vec<usize>>();
            match &plots.value {
                super::spec::PlotsSpec::All => every(count),
                super::spec::PlotsSpec::None => Vec::new(),
                super::spec::PlotsSpec::Picks(_) => {
                    match super::plots::chosen(at, plots, plot_cases) {
                        Ok(positions) => positions,
                        Err(problems) => {
                            for (loc, path, message) in problems {
                                p.at(&loc, path, message);
                            }
                            return None;
                        }
                    }
                }
            }
        }
        None => {
            let keys = built.varying_keys();
            default_plots(built.len(), &keys, &|c, k| built.get(c, k), DEFAULT_PLOTS)
        }
    };
    if built.len() != count {
        return None;
    }
    Some(Plotted {
        chosen_by: if e.plots.is_some() {
            ChosenBy::Plots
        } else {
            ChosenBy::Default
        },
        cases: positions
            .iter()
            .map(|&c| {
                let r = resolve_at(at, e, defaults, c);
                case_id(&e.name.value, &r.id_keys, r.explicit_index)
            })
            .collect(),
    })
}

/// The right-hand-side budget of a `budget` block, if one is given and valid (a problem at it
/// otherwise).
fn check_budget(
    p: &mut Problems,
    budget: Option<&serde_saphyr::Spanned<BudgetSpec>>,
    path: String,
) -> Option<u64> {
    let b = budget?;
    match b.value.rhs_evaluations {
        Some(n) if n >= 1 => Some(n),
        Some(_) => {
            p.at(
                &b.referenced,
                format!("{path}.rhs_evaluations"),
                "expected a positive whole number of right-hand-side evaluations, found 0".into(),
            );
            None
        }
        None => None,
    }
}

/// The number of cases of manoeuvre `e`: the product of its sweep sizes, times the number of
/// explicit cases (an empty sweep list, an error of its own, counts as one value). Saturates
/// instead of overflowing.
pub fn case_count(e: &ManoeuvreEntrySpec) -> u64 {
    let sweep = e
        .sweep
        .0
        .iter()
        .map(|(_, list)| list.value.len().max(1) as u64)
        .fold(1u64, u64::saturating_mul);
    sweep.saturating_mul(e.cases.len().max(1) as u64)
}

/// Whether the campaign's cases, counted by [`case_count`], stay within `max`; when they do
/// not, a problem at each manoeuvre whose own cases pass it (naming its sweep sizes), or at
/// `manoeuvres` for the total.
fn check_case_count(p: &mut Problems, spec: &CampaignSpec, max: u64) -> bool {
    let counts: Vec<u64> = spec
        .manoeuvres
        .iter()
        .map(|m| case_count(&m.value))
        .collect();
    let total = counts.iter().copied().fold(0u64, u64::saturating_add);
    if total <= max {
        return true;
    }
    let people = |n: u64| {
        if n == u64::MAX {
            format!("more than {}", u64::MAX)
        } else {
            n.to_string()
        }
    };
    let advice = format!("the maximum is {max} cases (`subsim run --max-cases N` raises it)");
    let mut named = false;
    for (mi, (m, n)) in spec.manoeuvres.iter().zip(&counts).enumerate() {
        if *n <= max {
            continue;
        }
        named = true;
        let e = &m.value;
        let mut factors: Vec<String> = e
            .sweep
            .0
            .iter()
            .map(|(k, list)| format!("{k}: {}", list.value.len()))
            .collect();
        if !e.cases.is_empty() {
            factors.push(format!("cases: {}", e.cases.len()));
        }
        let (loc, path) = match e.sweep.0.first() {
            Some((_, list)) => (list.referenced, format!("manoeuvres[{mi}].sweep")),
            None => (e.name.referenced, format!("manoeuvres[{mi}].cases")),
        };
        p.at(
            &loc,
            path,
            format!(
                "manoeuvre `{}` has {} cases ({}); {advice}",
                e.name.value,
                people(*n),
                factors.join(" x ")
            ),
        );
    }
    if !named {
        let sizes: Vec<String> = spec
            .manoeuvres
            .iter()
            .zip(&counts)
            .map(|(m, n)| format!("{} {n}", m.value.name.value))
            .collect();
        p.at(
            &spec.vessel.referenced,
            "manoeuvres".into(),
            format!(
                "the campaign has {} cases ({}); {advice}",
                people(total),
                sizes.join(", ")
            ),
        );
    }
    false
}

/// The envelope of entry `e` ([`super::envelope`]): its keys checked, then the case its runs
/// copy, resolved from `defaults` and `with` with `speed_kn` and the searched key set by the
/// envelope (at each end of the range, so that a value the kind refuses is found now).
fn plan_envelope(
    p: &mut Problems,
    at: &str,
    e: &ManoeuvreEntrySpec,
    env: &serde_saphyr::Spanned<EnvelopeSpec>,
    kind: &str,
    defaults: &DefaultsSpec,
    (manoeuvre, work): (usize, (u64, Option<f64>)),
) -> Option<EnvelopePlan> {
    let checked = match check_envelope(at, e, env, kind) {
        Ok(c) => c,
        Err(problems) => {
            for (loc, path, message) in problems {
                p.at(&loc, path, message);
            }
            return None;
        }
    };
    let mut base = None;
    for value in [checked.range.lo, checked.range.hi] {
        let mut keys = base_keys(at, e, defaults);
        let mut params: Map<String, Value> = keys
            .iter()
            .map(|(k, v, ..)| (k.clone(), v.clone()))
            .collect();
        if let Err(m) = checked.set(&mut params, checked.speeds_kn[0], value) {
            p.at(
                &env.value.search.referenced,
                format!("{at}.envelope.search"),
                m,
            );
            return None;
        }
        for (k, v) in params {
            if keys.iter().all(|(key, old, ..)| *key != k || *old != v) {
                set_key(&mut keys, &k, v, env.referenced, format!("{at}.envelope"));
            }
        }
        let resolved = Resolved {
            keys,
            id_keys: Vec::new(),
            explicit_index: None,
        };
        base = resolve_case(
            p,
            at,
            e,
            kind,
            resolved,
            (usize::MAX, manoeuvre, work),
            defaults,
        );
        base.as_ref()?;
    }
    Some(EnvelopePlan::new(checked, base?, &e.name.value, kind))
}

/// Longest manoeuvre name [bytes]: case ids start with it and name the case folders, so it
/// must leave room for the swept keys within a file name.
pub const MAX_NAME_BYTES: usize = 100;

/// A manoeuvre name is a path component of every case folder: letters, digits, `-`, `_` and
/// `.` (so no `/`, `\` or NUL), not empty, not `.` or `..`, at most [`MAX_NAME_BYTES`] bytes.
fn check_name(name: &str) -> Result<(), String> {
    if !is_id(name) {
        return Err("expected a name of letters, digits, `-`, `_` and `.`".into());
    }
    if name == "." || name == ".." {
        return Err(format!(
            "`{name}` cannot be a manoeuvre name: it names the case folders"
        ));
    }
    if name.len() > MAX_NAME_BYTES {
        return Err(format!(
            "the name has {} bytes, more than the {MAX_NAME_BYTES} a manoeuvre name may have",
            name.len()
        ));
    }
    Ok(())
}

fn is_id(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

fn check_requirements(
    p: &mut Problems,
    at: &str,
    e: &ManoeuvreEntrySpec,
    kind: &str,
    ids: &mut BTreeSet<String>,
) -> Vec<(Written, Requirement)> {
    let known_owned = metric_names(kind);
    let known: Vec<&str> = known_owned.iter().map(String::as_str).collect();
    let mut out = Vec::new();
    for (ri, r) in e.requirements.iter().enumerate() {
        let rat = format!("{at}.requirements[{ri}]");
        if !ids.insert(r.value.id.value.clone()) {
            p.at(
                &r.value.id.referenced,
                format!("{rat}.id"),
                format!("duplicate requirement id `{}`", r.value.id.value),
            );
        }
        if !known.contains(&r.value.metric.value.as_str()) {
            let hint = nearest(&r.value.metric.value, &known)
                .map(|s| format!("; did you mean `{s}`?"))
                .unwrap_or_default();
            p.at(
                &r.value.metric.referenced,
                format!("{rat}.metric"),
                format!(
                    "unknown metric `{}` for a {kind}{hint} (metrics: {})",
                    r.value.metric.value,
                    known.join(", ")
                ),
            );
            continue;
        }
        match Requirement::from_spec(&r.value) {
            Ok(req) => out.push((
                Written {
                    path: rat.clone(),
                    limit: r.value.limit.referenced,
                    metric: r.value.metric.referenced,
                },
                req,
            )),
            Err(errors) => {
                for RequirementError {
                    field,
                    column,
                    message,
                } in errors
                {
                    let col = column
                        .filter(|_| !message.contains("column"))
                        .map(|c| format!(" (column {c} of the limit)"))
                        .unwrap_or_default();
                    let (line, column) = match field {
                        "id" => line_column(&r.value.id.referenced),
                        "metric" => line_column(&r.value.metric.referenced),
                        "limit" => {
                            let (line, start) = line_column(&r.value.limit.referenced);
                            let quote = usize::from(quoted(&r.value.limit));
                            (line, start + quote + column.unwrap_or(1) - 1)
                        }
                        _ => line_column(&r.referenced),
                    };
                    p.list.push(Problem {
                        file: p.file.to_string(),
                        line,
                        column,
                        path: format!("{rat}.{field}"),
                        message: format!("{message}{col}"),
                    });
                }
            }
        }
    }
    out
}

fn line_column(loc: &serde_saphyr::Location) -> (usize, usize) {
    (loc.line() as usize, loc.column() as usize)
}

/// Whether a string scalar was written in quotes (its source is longer than its text), so that a
/// column within the text is one further in the file.
fn quoted(s: &Spanned<String>) -> bool {
    s.referenced.span().len() as usize >= s.value.chars().count() + 2
}

/// A case's keys before typing, each with the position and YAML path of the value that set it.
type Keys = Vec<(String, Value, serde_saphyr::Location, String)>;

/// A case before typing: keys with the position of the value that set each (for errors).
struct Resolved {
    keys: Keys,
    /// The keys that distinguish this case (sweep and explicit-case keys), for the id.
    id_keys: Vec<(String, Value)>,
    explicit_index: Option<usize>,
}

/// Sets key `k` of `keys` (replacing an earlier value).
fn set_key(
    keys: &mut Vec<(String, Value, serde_saphyr::Location, String)>,
    k: &str,
    v: Value,
    loc: serde_saphyr::Location,
    path: String,
) {
    if let Some(slot) = keys.iter_mut().find(|(key, ..)| key == k) {
        *slot = (k.to_string(), v, loc, path);
    } else {
        keys.push((k.to_string(), v, loc, path));
    }
}

/// The keys every case of entry `e` (at YAML path `at`) starts from: the defaults' start keys,
/// then `with`.
fn base_keys(at: &str, e: &ManoeuvreEntrySpec, defaults: &DefaultsSpec) -> Keys {
    let entry_loc = e.name.referenced;
    let mut base = Vec::new();
    for (k, v) in defaults.start_keys() {
        set_key(&mut base, k, v, entry_loc, format!("defaults.{k}"));
    }
    for (k, v) in &e.with.0 {
        set_key(
            &mut base,
            k,
            v.value.clone(),
            v.referenced,
            format!("{at}.with.{k}"),
        );
    }
    base
}

/// A problem at each empty sweep list of entry `e` (which [`case_count`] counts as one value
/// and [`resolve_at`] skips).
fn check_sweep_lists(p: &mut Problems, at: &str, e: &ManoeuvreEntrySpec) {
    for (k, list) in &e.sweep.0 {
        if list.value.is_empty() {
            p.at(
                &list.referenced,
                format!("{at}.sweep.{k}"),
                "expected a non-empty list of values".into(),
            );
        }
    }
}

/// Combination `k` (`< case_count(e)`) of entry `e`: the explicit cases in order (one, none,
/// when there are none), each over the cartesian product of the sweep, first sweep key
/// slowest; the keys start from [`base_keys`], the explicit case's keys, then the swept values.
fn resolve_at(at: &str, e: &ManoeuvreEntrySpec, defaults: &DefaultsSpec, k: usize) -> Resolved {
    let lists: Vec<_> = e
        .sweep
        .0
        .iter()
        .filter(|(_, l)| !l.value.is_empty())
        .collect();
    let combos: usize = lists.iter().map(|(_, l)| l.value.len()).product();
    let (ci, mut combo) = (k / combos, k % combos);
    let explicit = (!e.cases.is_empty()).then_some(ci);
    let mut keys = base_keys(at, e, defaults);
    let mut id_keys = Vec::new();
    if let Some(ci) = explicit {
        for (key, v) in &e.cases[ci].value.0 {
            set_key(
                &mut keys,
                key,
                v.value.clone(),
                v.referenced,
                format!("{at}.cases[{ci}].{key}"),
            );
            id_keys.push((key.clone(), v.value.clone()));
        }
    }
    // Mixed radix, the last key fastest.
    let mut picks = vec![0; lists.len()];
    for (pick, (_, list)) in picks.iter_mut().zip(&lists).rev() {
        *pick = combo % list.value.len();
        combo /= list.value.len();
    }
    for ((key, list), pick) in lists.iter().zip(picks) {
        let v = list.value[pick].clone();
        set_key(
            &mut keys,
            key,
            v.clone(),
            list.referenced,
            format!("{at}.sweep.{key}"),
        );
        id_keys.push(((*key).clone(), v));
    }
    Resolved {
        keys,
        id_keys,
        explicit_index: explicit,
    }
}

fn resolve_case(
    p: &mut Problems,
    at: &str,
    e: &ManoeuvreEntrySpec,
    kind: &str,
    r: Resolved,
    (index, manoeuvre, (rhs_budget, timeout_s)): (usize, usize, (u64, Option<f64>)),
    defaults: &DefaultsSpec,
) -> Option<Case> {
    let mut settings = defaults.clone();
    let mut params = Map::new();
    let mut ok = true;
    for (k, v, loc, path) in &r.keys {
        if RUN_KEYS.contains(&k.as_str()) {
            let bad = |p: &mut Problems, what: &str| {
                p.at(loc, path.clone(), format!("expected {what}, found {v}"))
            };
            match k.as_str() {
                "cross_flow" | "vortex" => match v.as_bool() {
                    Some(b) if k == "cross_flow" => settings.cross_flow = Some(b),
                    Some(b) => settings.vortex = Some(b),
                    None => {
                        bad(p, "true or false");
                        ok = false;
                    }
                },
                _ => match v.as_f64().filter(|x| *x > 0.0 && x.is_finite()) {
                    Some(x) if k == "duration_s" => settings.duration_s = Some(x),
                    Some(x) if k == "sample_s" => settings.sample_s = Some(x),
                    Some(x) if k == "fixed_step_s" => settings.fixed_step_s = Some(x),
                    Some(x) => settings.rtol = Some(x),
                    None => {
                        bad(p, "a positive number");
                        ok = false;
                    }
                },
            }
        } else {
            params.insert(k.clone(), v.clone());
        }
    }
    let spec = match Manoeuvre::from_kind_value(kind, &Value::Object(params.clone())) {
        Ok(m) => m,
        Err(err) => {
            let key = error_key(&err);
            let (loc, path) = key
                .and_then(|k| r.keys.iter().find(|(key, ..)| key == k))
                .map_or(
                    (super::case_keys::keys_position(e), format!("{at}.with")),
                    |(_, _, loc, path)| (*loc, path.clone()),
                );
            p.at(&loc, path, err.to_string());
            return None;
        }
    };
    if !ok {
        return None;
    }
    Some(Case {
        index,
        id: case_id(&e.name.value, &r.id_keys, r.explicit_index),
        manoeuvre,
        params,
        duration_s: settings.duration_s.unwrap_or(DEFAULT_DURATION_S),
        sample_s: settings.sample_s.unwrap_or(0.5),
        rtol: settings.rtol.unwrap_or(solver::RTOL),
        fixed_step_s: settings.fixed_step_s,
        cross_flow: settings.cross_flow.unwrap_or(true),
        vortex: settings.vortex.unwrap_or(true),
        spec,
        rhs_budget,
        timeout_s,
    })
}

/// The key a manoeuvre error is about, if it names one.
fn error_key(e: &ManoeuvreError) -> Option<&str> {
    match e {
        ManoeuvreError::UnknownKey { key, .. }
        | ManoeuvreError::MissingKey { key, .. }
        | ManoeuvreError::BadValue { key, .. } => Some(key),
        ManoeuvreError::Parse { message, .. } => message.split('`').nth(1),
        _ => None,
    }
}

/// `name-key=value-key=value`, with characters unsafe in file names replaced by `_`.
pub fn case_id(name: &str, keys: &[(String, Value)], explicit: Option<usize>) -> String {
    let mut id = name.to_string();
    let mut scalar = true;
    for (k, v) in keys {
        match v {
            Value::Number(n) => id.push_str(&format!(
                "-{k}={}",
                n.as_f64().map_or(n.to_string(), fmt_num)
            )),
            Value::String(s) => id.push_str(&format!("-{k}={s}")),
            Value::Bool(b) => id.push_str(&format!("-{k}={b}")),
            _ => scalar = false,
        }
    }
    if !scalar && let Some(i) = explicit {
        id.push_str(&format!("-case{i}"));
    }
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '=') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn fmt_num(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_resolve_in_order_explicit_cases_outer_first_sweep_key_slowest() {
        let dir = std::env::temp_dir().join(format!("subsim-plan-order-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let vessel =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
        let file = dir.join("c.yaml");
        std::fs::write(
            &file,
            format!(
                "vessel: {}\nmanoeuvres:\n  - name: t\n    kind: turning_circle\n    with: {{duration_s: 10}}\n    sweep: {{speed_kn: [5, 8], rudder_deg: [-20, 0, 20]}}\n    cases: [{{sample_s: 1}}, {{sample_s: 2}}]\n  - name: z\n    kind: straight_line\n    with: {{speed_kn: 6, duration_s: 10}}\n",
                vessel.display()
            ),
        )
        .unwrap();
        let campaign = load_campaign(&file).expect("valid");
        assert_eq!(campaign.case_count(), 13);
        let cases: Vec<Case> = campaign.cases().collect();
        let ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        let sweep = |s: &str| -> Vec<String> {
            let mut v = Vec::new();
            for speed in ["5", "8"] {
                for rudder in ["-20", "0", "20"] {
                    v.push(format!("t-{s}speed_kn={speed}-rudder_deg={rudder}"));
                }
            }
            v
        };
        let mut expected = sweep("sample_s=1-");
        expected.extend(sweep("sample_s=2-"));
        expected.push("z".into());
        assert_eq!(ids, expected);
        for (i, c) in cases.iter().enumerate() {
            assert_eq!(c.index, i);
            assert_eq!(c.manoeuvre, usize::from(i == 12));
        }
        assert_eq!(cases[7].sample_s, 2.0);
        assert_eq!(cases[7].params["rudder_deg"], 0);
        assert!(!campaign.has_uncertainty(&[0, 12]));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_case_runs_twice_alike() {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("campaigns/thesis.yaml");
        let campaign = load_campaign(&file).expect("the thesis campaign");
        let case = campaign.case(1);
        let once = super::super::runner::run_in_memory(&campaign, &case).expect("runs");
        let again = super::super::runner::run_in_memory(&campaign, &case).expect("runs again");
        assert_eq!(once.samples, again.samples);
    }
}
