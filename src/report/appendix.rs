//! The appendix: a summary of the data set (read again from the vessel file named in
//! results.json, when it can be; a changed file is noted) with its key coefficients, the solver
//! defaults, and the solver counters and neutral trim of every case.

use std::path::Path;

use serde::Serialize;

use super::record::{CaseRecord, num};
use super::track::Hull;
use crate::campaign::results::Results;
use crate::physics::solver;

/// A name and a value.
#[derive(Debug, Clone, Serialize)]
pub struct Entry {
    pub key: String,
    pub value: String,
}

/// The appendix: the data set and the solver work per case.
#[derive(Debug, Clone, Serialize)]
pub struct Appendix {
    pub vessel: Vec<Entry>,
    pub coefficients: Vec<Entry>,
    pub vessel_note: String,
    pub solver: String,
    pub counters: Vec<SolverRow>,
}

/// Solver counters and trim of one case.
#[derive(Debug, Clone, Serialize)]
pub struct SolverRow {
    pub case: String,
    pub outcome: String,
    pub steps: String,
    pub rejected: String,
    pub rhs_evals: String,
    pub trim_iterations: String,
    pub trim_residual: String,
    pub trim_rpm: String,
    pub trim_theta_deg: String,
}

/// Coefficients shown in the appendix (the linear manoeuvring derivatives and the control
/// derivatives), where the data set format has them.
const KEY_COEFFICIENTS: [&str; 16] = [
    "X_uu", "X_udot", "Y_v", "Y_r", "N_v", "N_r", "Z_w", "Z_q", "M_w", "M_q", "Y_dr", "N_dr",
    "Z_ds", "M_ds", "Z_db", "M_db",
];

fn entry(key: &str, value: String) -> Entry {
    Entry {
        key: key.to_string(),
        value,
    }
}

pub fn appendix(results: &Results, cases: &[CaseRecord]) -> (Appendix, Hull) {
    let mut vessel = vec![
        entry("name", results.vessel.clone()),
        entry("file", results.vessel_file.clone()),
        entry("sha256", results.vessel_sha256.clone()),
    ];
    let mut coefficients = Vec::new();
    let mut hull = Hull::default();
    let vessel_note = match crate::dataset::load_vessel(Path::new(&results.vessel_file)) {
        Ok(loaded) => {
            let v = &loaded.vessel;
            let d = &v.data;
            let beam = d
                .hull_sections
                .iter()
                .map(|s| s.breadth)
                .fold(0.0, f64::max);
            hull = Hull {
                length: d.length,
                beam: if beam > 0.0 { beam } else { hull.beam },
            };
            vessel.extend([
                entry("length L [m]", num(d.length)),
                entry("largest beam [m]", num(beam)),
                entry("mass m [t]", num(d.mass / 1000.0)),
                entry(
                    "weight - buoyancy [kN]",
                    num((d.weight - d.buoyancy) / 1000.0),
                ),
                entry("centre of gravity (xG, yG, zG) [m]", triple(d.cg)),
                entry("centre of buoyancy (xB, yB, zB) [m]", triple(d.cb)),
                entry("propeller diameter [m]", num(d.propeller.diameter)),
                entry("largest shaft speed [rpm]", num(d.propeller.n_max_rpm)),
                entry("largest torque [kN m]", num(d.propeller.q_max / 1000.0)),
                entry("self-propulsion advance ratio J_ss", num(v.j_ss)),
                entry(
                    "stern configuration",
                    format!("{:?}", d.control_surfaces.stern_configuration),
                ),
                entry(
                    "largest plane deflection [deg]",
                    num(d.control_surfaces.delta_max.to_degrees()),
                ),
            ]);
            for k in KEY_COEFFICIENTS {
                if let Some(x) = d.hydro.get(k) {
                    coefficients.push(entry(k, num(x)));
                }
            }
            if loaded.sha256 != results.vessel_sha256 {
                format!(
                    "{}: the vessel file changed since the run (sha256 differs); the summary shows the current file",
                    results.vessel_file
                )
            } else {
                String::new()
            }
        }
        Err(e) => format!(
            "vessel data set not summarised: {}",
            e.to_string().lines().next().unwrap_or("")
        ),
    };
    let counter = |c: &CaseRecord, k: &str| {
        c.counters
            .get(k)
            .and_then(|v| v.as_u64())
            .map_or("-".into(), |n| n.to_string())
    };
    let trim = |c: &CaseRecord, k: &str, f: fn(f64) -> f64| {
        c.trim
            .as_ref()
            .and_then(|t| t.get(k))
            .and_then(|v| v.as_f64())
            .map_or("-".to_string(), |x| num(f(x)))
    };
    let counters = cases
        .iter()
        .map(|c| SolverRow {
            case: c.id.clone(),
            outcome: c.outcome.describe(),
            steps: counter(c, "steps"),
            rejected: counter(c, "rejected"),
            rhs_evals: counter(c, "rhs_evals"),
            trim_iterations: trim(c, "iterations", |x| x),
            trim_residual: trim(c, "residual", |x| x),
            trim_rpm: trim(c, "rpm", |x| x),
            trim_theta_deg: trim(c, "theta_rad", f64::to_degrees),
        })
        .collect();
    let solver = format!(
        "Adaptive Dormand-Prince 5(4); defaults: relative tolerance {}, absolute tolerances {} x those of docs/model.md Sec. 13.1, largest step {} s, step budget {} (a campaign may set its own tolerance; see the campaign file).",
        num(solver::RTOL),
        num(solver::ATOL_SCALE),
        num(solver::H_MAX),
        solver::MAX_STEPS
    );
    (
        Appendix {
            vessel,
            coefficients,
            vessel_note,
            solver,
            counters,
        },
        hull,
    )
}

fn triple(v: [f64; 3]) -> String {
    format!("{}, {}, {}", num(v[0]), num(v[1]), num(v[2]))
}
