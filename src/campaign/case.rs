//! One fully resolved case of a campaign ([`Case`]): its manoeuvre keys, run settings and typed
//! manoeuvre, as [`super::plan`] resolves it and the runner and the envelope searches run it.

use serde::Serialize;
use serde_json::{Map, Value};

use crate::manoeuvre::{Manoeuvre, RunSettings};
use crate::physics::dynamics::ModelOptions;
use crate::physics::integrator::{Method, SolverOptions};
use crate::physics::solver;

/// One fully resolved case.
#[derive(Debug, Clone, Serialize)]
pub struct Case {
    /// Position in the campaign (results are ordered by it).
    pub index: usize,
    /// Stable, readable, unique id, e.g. `turning-circle-speed_kn=8-rudder_deg=-35`.
    pub id: String,
    /// Index into [`super::plan::Campaign::manoeuvres`].
    pub manoeuvre: usize,
    /// The manoeuvre keys of this case, as resolved (defaults, `with`, sweep, case).
    pub params: Map<String, Value>,
    /// Duration [s].
    pub duration_s: f64,
    /// Output sample interval [s].
    pub sample_s: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Constant step [s] instead of the adaptive one.
    pub fixed_step_s: Option<f64>,
    /// Cross-flow drag on.
    pub cross_flow: bool,
    /// Sail vortex on.
    pub vortex: bool,
    /// The typed manoeuvre.
    #[serde(skip)]
    pub spec: Manoeuvre,
    /// Work budget: right-hand-side evaluations (`budget.rhs_evaluations`).
    #[serde(skip)]
    pub rhs_budget: u64,
    /// Wall-clock limit of the run [s] (`subsim run --case-timeout-s`), none by default.
    #[serde(skip)]
    pub timeout_s: Option<f64>,
}

impl Case {
    /// The run settings of this case.
    pub fn run_settings(&self) -> RunSettings {
        let mut solver = match self.fixed_step_s {
            Some(h) => SolverOptions {
                method: Method::Fixed { h },
                max_steps: solver::MAX_STEPS,
                max_rhs_evals: solver::MAX_RHS_EVALS,
                wall_limit: None,
            },
            None => solver::adaptive(self.rtol, solver::ATOL_SCALE, solver::H_MAX),
        };
        solver.max_rhs_evals = self.rhs_budget;
        solver.wall_limit = self.timeout_s.map(std::time::Duration::from_secs_f64);
        RunSettings {
            duration_s: self.duration_s,
            sample_s: self.sample_s,
            solver,
            options: ModelOptions {
                cross_flow: self.cross_flow,
                vortex: self.vortex,
                ..ModelOptions::default()
            },
        }
    }
}
