//! `subsim bench`: the median wall time of the 400 s turning circle (5 kn, rudder -20 deg) with
//! the full non-linear model at the default tolerances, producing the in-memory trajectory
//! sampled every 0.5 s (no file output). The criterion benchmark in `benches/` runs the same case.

use std::time::Instant;

use crate::manoeuvre::schedule::{CommandChange, Schedule};
use crate::manoeuvre::start::{KNOT, straight_and_level};
use crate::physics::dynamics::{Commands, ModelOptions};
use crate::physics::integrator::Counters;
use crate::physics::sample::Sample;
use crate::physics::simulate::{RunSetup, RunSummary, ValidityLimits, simulate};
use crate::physics::solver::default_solver;
use crate::physics::vessel::Vessel;

/// Setup and schedule of the benchmark case.
pub fn turning_circle_400s(vessel: &Vessel) -> (RunSetup, Schedule) {
    let initial = straight_and_level(vessel, 5.0 * KNOT, 200.0, None);
    let commands = Commands {
        n: initial[17],
        ..Commands::default()
    };
    let rudder = CommandChange {
        rudder: Some((-20.0f64).to_radians()),
        ..Default::default()
    };
    let config = vessel.data.control_surfaces.stern_configuration;
    let setup = RunSetup {
        initial,
        duration: 400.0,
        sample_interval: 0.5,
        options: ModelOptions::default(),
        solver: default_solver(),
        ndot_max: None,
        q_max: None,
        limits: ValidityLimits::default(),
    };
    (setup, Schedule::new(config, commands, vec![(0.0, rudder)]))
}

/// Runs the benchmark case once into `trajectory` (cleared first).
pub fn run_turning_circle(vessel: &Vessel, trajectory: &mut Vec<Sample>) -> RunSummary {
    trajectory.clear();
    let (setup, mut schedule) = turning_circle_400s(vessel);
    simulate(vessel, &setup, &mut schedule, &mut |s| trajectory.push(*s))
}

/// Result of `subsim bench`.
#[derive(Debug, Clone)]
pub struct BenchResult {
    pub iterations: usize,
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    pub counters: Counters,
    pub samples: usize,
}

/// Times `iterations` runs (after a warm-up run) and returns the median.
pub fn bench_turning_circle(vessel: &Vessel, iterations: usize) -> BenchResult {
    let mut trajectory = Vec::with_capacity(801);
    let summary = run_turning_circle(vessel, &mut trajectory);
    let times: Vec<f64> = (0..iterations.max(1))
        .map(|_| {
            let t0 = Instant::now();
            let s = run_turning_circle(vessel, &mut trajectory);
            let dt = t0.elapsed().as_secs_f64() * 1e3;
            std::hint::black_box(s);
            dt
        })
        .collect();
    result(times, summary.counters, trajectory.len())
}

/// The median, minimum and maximum of `times` [ms] (at least one) with the run's counters.
fn result(mut times: Vec<f64>, counters: Counters, samples: usize) -> BenchResult {
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 {
        times[n / 2]
    } else {
        0.5 * (times[n / 2 - 1] + times[n / 2])
    };
    BenchResult {
        iterations: n,
        median_ms: median,
        min_ms: times[0],
        max_ms: times[n - 1],
        counters,
        samples,
    }
}

/// The benchmark turning circle with `control: {depth: hold}` (the autopilot designed and the
/// case prepared once, outside the timing), timed like [`bench_turning_circle`].
pub fn bench_turning_circle_depth_hold(
    vessel: &Vessel,
    iterations: usize,
) -> Result<BenchResult, crate::manoeuvre::ManoeuvreError> {
    use crate::manoeuvre::{Manoeuvre, RunSettings};
    let spec = serde_json::json!({
        "speed_kn": 5.0, "rudder_deg": -20.0, "depth_m": 200.0, "control": {"depth": "hold"}
    });
    let m = Manoeuvre::from_kind_value("turning_circle", &spec)?;
    let settings = RunSettings::new(400.0);
    let mut trajectory = Vec::with_capacity(801);
    let mut once = || -> Result<(f64, RunSummary), crate::manoeuvre::ManoeuvreError> {
        let p = m.prepare(vessel, &settings)?;
        trajectory.clear();
        let t0 = Instant::now();
        let s = p.run(vessel, &mut |x| trajectory.push(*x)).summary;
        Ok((t0.elapsed().as_secs_f64() * 1e3, s))
    };
    let (_, summary) = once()?;
    let mut times = Vec::with_capacity(iterations.max(1));
    for _ in 0..iterations.max(1) {
        times.push(once()?.0);
    }
    Ok(result(times, summary.counters, trajectory.len()))
}
