//! The appendix: a summary of the data set (the vessel summary results.json records; a record
//! of an older subsim without one is noted) with its key coefficients, the solver defaults, and
//! the solver counters and neutral trim of every case ([`solver_row`]) and the gains of every
//! steered case ([`autopilot_row`]), rendered as the records are read.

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

/// The appendix, but for its per-case rows ([`solver_row`], [`autopilot_row`]).
#[derive(Debug, Clone, Serialize)]
pub struct Appendix {
    pub vessel: Vec<Entry>,
    pub coefficients: Vec<Entry>,
    pub vessel_note: String,
    pub solver: String,
}

/// The autopilot of one steered case: orders and the gains used.
#[derive(Debug, Clone, Serialize)]
pub struct AutopilotRow {
    pub case: String,
    pub orders: String,
    pub method: String,
    pub stern: String,
    pub bow: String,
    pub rudder: String,
}

/// One case's autopilot row, from its record (`None` for an open-loop case).
pub fn autopilot_row(c: &CaseRecord) -> Option<AutopilotRow> {
    let a = c.autopilot.as_ref()?;
    let row = |k: &str| -> String {
        a["gains"][k].as_array().map_or("-".into(), |v| {
            v.iter()
                .map(|x| x.as_f64().map_or("-".into(), num))
                .collect::<Vec<_>>()
                .join(", ")
        })
    };
    let mut orders = Vec::new();
    if let Some(z) = a["ordered_depth_m"].as_f64() {
        orders.push(format!("depth {} m", num(z)));
    }
    if let Some(h) = a["ordered_heading_deg"].as_f64() {
        orders.push(format!("heading {} deg", num(h)));
    }
    if let Some(p) = a["pitch_max_deg"].as_f64() {
        orders.push(format!("pitch max {} deg", num(p)));
    }
    Some(AutopilotRow {
        case: c.id.clone(),
        orders: orders.join(", "),
        method: a["gains"]["method"].as_str().unwrap_or("-").to_string(),
        stern: row("stern"),
        bow: row("bow"),
        rudder: row("rudder"),
    })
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

fn entry(key: &str, value: String) -> Entry {
    Entry {
        key: key.to_string(),
        value,
    }
}

/// The appendix of `results`, and the hull outline the track plots draw (from the vessel
/// summary of results.json; the vessel file is not read again).
pub fn appendix(results: &Results) -> (Appendix, Hull) {
    let mut vessel = vec![
        entry("name", results.vessel.clone()),
        entry("file", super::signs::tidy_path(&results.vessel_file)),
        entry("sha256", results.vessel_sha256.clone()),
    ];
    let mut coefficients = Vec::new();
    let mut hull = Hull::default();
    let vessel_note = match &results.vessel_summary {
        Some(d) => {
            hull = Hull {
                length: d.length_m,
                beam: if d.beam_m > 0.0 { d.beam_m } else { hull.beam },
            };
            vessel.extend([
                entry("length L [m]", num(d.length_m)),
                entry("largest beam [m]", num(d.beam_m)),
                entry("mass m [t]", num(d.mass_kg / 1000.0)),
                entry(
                    "weight - buoyancy [kN]",
                    num(d.weight_minus_buoyancy_n / 1000.0),
                ),
                entry("centre of gravity (xG, yG, zG) [m]", triple(d.cg_m)),
                entry("centre of buoyancy (xB, yB, zB) [m]", triple(d.cb_m)),
                entry("propeller diameter [m]", num(d.propeller_diameter_m)),
                entry("largest shaft speed [rpm]", num(d.max_shaft_speed_rpm)),
                entry("largest torque [kN m]", num(d.max_torque_nm / 1000.0)),
                entry("self-propulsion advance ratio J_ss", num(d.j_ss)),
                entry("stern configuration", d.stern_configuration.clone()),
                entry(
                    "largest plane deflection [deg]",
                    num(d.max_deflection_rad.to_degrees()),
                ),
            ]);
            coefficients.extend(d.coefficients.iter().map(|c| entry(&c.key, num(c.value))));
            String::new()
        }
        None => "vessel data set not summarised: results.json has no vessel summary (written by an older subsim)".to_string(),
    };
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
        },
        hull,
    )
}

/// The solver counters and trim of case `c`.
pub fn solver_row(c: &CaseRecord) -> SolverRow {
    let counter = |n: u64| n.to_string();
    let trim = |k: &str, f: fn(f64) -> f64| {
        c.trim
            .as_ref()
            .and_then(|t| t.get(k))
            .and_then(|v| v.as_f64())
            .map_or("-".to_string(), |x| num(f(x)))
    };
    SolverRow {
        case: c.id.clone(),
        outcome: c.outcome.describe(),
        steps: counter(c.counters.steps),
        rejected: counter(c.counters.rejected),
        rhs_evals: counter(c.counters.rhs_evals),
        trim_iterations: trim("iterations", |x| x),
        trim_residual: trim("residual", |x| x),
        trim_rpm: trim("rpm", |x| x),
        trim_theta_deg: trim("theta_rad", f64::to_degrees),
    }
}

fn triple(v: [f64; 3]) -> String {
    format!("{}, {}, {}", num(v[0]), num(v[1]), num(v[2]))
}
