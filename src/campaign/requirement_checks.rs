//! The plan-time checks of every requirement against every case it will judge, so that a
//! requirement that can never be judged is an input error (exit code 2, nothing runs) instead of
//! a verdict after the run:
//!
//! - its limit must evaluate for the case's `L` and `V` (`"<= 1/0 L"`, `"<= 1/(V-V) m"` or
//!   `"<= L/(L-62)"` on a 62 m boat do not), whatever the requirement's severity;
//! - the case must compute its metric (`first_depth_overshoot_m` is a metric of a zig-zag in
//!   the vertical plane only: a horizontal zig-zag never has it).
//!
//! A requirement is reported once, at its `limit` or `metric`, naming the first case that fails
//! the check and how many of the manoeuvre's cases do. Evaluating a limit of at most
//! [`super::limit::MAX_TOKENS`] tokens costs well under a microsecond, so checking every case
//! of a 100,000-case campaign stays a small part of its planning.

use serde_json::{Map, Value};
use serde_saphyr::Location;

use super::limit::Context;
use super::requirement::Requirement;
use crate::manoeuvre::start::KNOT;

/// One problem: (position, YAML path, message).
pub type CheckProblem = (Location, String, String);

/// The limit context of a case: the vessel length and the case's `speed_kn` (0 when it has
/// none) as the approach speed. The runner judges the case with the same context.
pub fn case_context(length_m: f64, params: &Map<String, Value>) -> Context {
    Context {
        length_m,
        approach_speed_mps: params
            .get("speed_kn")
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
            * KNOT,
    }
}

/// Where a requirement of the manoeuvre is written, for its problems.
#[derive(Debug, Clone)]
pub struct Written {
    /// YAML path of the requirement, e.g. `manoeuvres[1].requirements[0]`.
    pub path: String,
    /// Position of its `limit` value.
    pub limit: Location,
    /// Position of its `metric` value.
    pub metric: Location,
}

/// The first case a check failed on, with the reason, and how many cases failed it.
#[derive(Debug, Clone)]
struct Failure {
    case: String,
    reason: String,
    count: usize,
}

impl Failure {
    fn add(slot: &mut Option<Failure>, case: &str, reason: impl FnOnce() -> String) {
        match slot {
            Some(f) => f.count += 1,
            None => {
                *slot = Some(Failure {
                    case: case.to_string(),
                    reason: reason(),
                    count: 1,
                })
            }
        }
    }
}

/// The checks of one manoeuvre's requirements over its cases.
#[derive(Debug)]
pub struct RequirementChecks<'a> {
    requirements: &'a [(Written, Requirement)],
    cases: usize,
    limits: Vec<Option<Failure>>,
    metrics: Vec<Option<Failure>>,
}

impl<'a> RequirementChecks<'a> {
    /// Checks of `requirements`, none run yet.
    pub fn new(requirements: &'a [(Written, Requirement)]) -> Self {
        RequirementChecks {
            requirements,
            cases: 0,
            limits: vec![None; requirements.len()],
            metrics: vec![None; requirements.len()],
        }
    }

    /// Checks the case `id`, judged with `ctx`, whose run computes the metrics `names` (`None`:
    /// not known, only the limits are checked).
    pub fn case(&mut self, id: &str, ctx: &Context, names: Option<&[String]>) {
        self.cases += 1;
        for (k, (_, r)) in self.requirements.iter().enumerate() {
            if let Err(e) = r.limit.evaluate(ctx) {
                Failure::add(&mut self.limits[k], id, || e.to_string());
            }
            if let Some(names) = names
                && !names.contains(&r.metric)
            {
                Failure::add(&mut self.metrics[k], id, || {
                    let known: Vec<&str> = names.iter().map(String::as_str).collect();
                    let hint = crate::yaml::nearest(&r.metric, &known)
                        .map(|s| format!("did you mean `{s}`? "))
                        .unwrap_or_default();
                    format!("{hint}the case computes {}", known.join(", "))
                });
            }
        }
    }

    /// The problems found, one per requirement and check.
    pub fn problems(&self) -> Vec<CheckProblem> {
        let mut out = Vec::new();
        let share = |f: &Failure| {
            if self.cases == 1 {
                format!("case `{}`", f.case)
            } else {
                format!(
                    "{} of {} cases, the first `{}`",
                    f.count, self.cases, f.case
                )
            }
        };
        for (k, (w, r)) in self.requirements.iter().enumerate() {
            if let Some(f) = &self.limits[k] {
                out.push((
                    w.limit,
                    format!("{}.limit", w.path),
                    format!(
                        "{} ({}); a limit must evaluate for every case, whatever its severity",
                        f.reason,
                        share(f)
                    ),
                ));
            }
            if let Some(f) = &self.metrics[k] {
                out.push((
                    w.metric,
                    format!("{}.metric", w.path),
                    format!(
                        "metric `{}` is never computed for this manoeuvre's cases ({}), so the requirement could never be judged; {}",
                        r.metric,
                        share(f),
                        f.reason
                    ),
                ));
            }
        }
        out
    }
}
