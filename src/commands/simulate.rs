//! `subsim simulate`: one open-loop run (commanded plane angles and rpm as step functions of
//! time) from straight and level flight, written to `trace.csv`, `trace.mcap` and `run.json`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::CommandError;
use crate::campaign::evaluate::case_metrics;
use crate::dataset::{LoadedVessel, load_vessel};
use crate::manoeuvre::schedule::{CommandChange, Schedule};
use crate::manoeuvre::start::{KNOT, straight_and_level};
use crate::manoeuvre::{
    FinishedRun, Kind, Manoeuvre, MetricHints, PreparedRun, RunSettings, StepResponse,
};
use crate::output::{CsvTraceWriter, McapTraceWriter, OutputError, write_json_atomic};
use crate::physics::dynamics::{Commands, ModelOptions};
use crate::physics::integrator::Counters;
use crate::physics::integrator::{Method, SolverOptions};
use crate::physics::sample::Sample;
use crate::physics::simulate::{Outcome, RunSetup, SwitchRecord, ValidityLimits};
use crate::physics::solver;
use crate::physics::state::N_STATES;
use crate::physics::vessel::Vessel;

/// Everything `subsim simulate` takes, in user units.
#[derive(Debug, Clone, Serialize)]
pub struct SimulateOptions {
    /// Vessel data file.
    pub vessel: PathBuf,
    /// Start speed [kn] (required without `--manoeuvre`).
    pub speed_kn: Option<f64>,
    /// Duration [s].
    pub duration_s: f64,
    /// Start depth [m] (default 200 m).
    pub depth_m: Option<f64>,
    /// Manoeuvre kind (`--manoeuvre`), with its keys in `set`.
    pub manoeuvre: Option<String>,
    /// `--set key=value` pairs of the manoeuvre.
    pub set: Vec<(String, String)>,
    /// `--depth-hold [M]`: the depth autopilot holds the start depth (or goes to M).
    pub depth_hold: Option<Option<f64>>,
    /// `--heading-hold [DEG]`: the heading autopilot holds the start heading (or turns to DEG).
    pub heading_hold: Option<Option<f64>>,
    /// Rudder command from t = 0 [deg].
    pub rudder_deg: Option<f64>,
    /// Stern-plane command from t = 0 [deg].
    pub stern_deg: Option<f64>,
    /// Bow-plane command from t = 0 [deg].
    pub bow_deg: Option<f64>,
    /// Shaft-speed command from t = 0 [rpm] (default: the self-propulsion rpm of the start speed).
    pub rpm: Option<f64>,
    /// Timed command steps (YAML list).
    pub schedule: Option<PathBuf>,
    /// Torque limit [kN m] (default: the data set's).
    pub max_torque_knm: Option<f64>,
    /// rpm-rate limit [rpm/s] (default: the data set's).
    pub max_rpm_rate: Option<f64>,
    /// Switch the cross-flow drag off.
    pub no_cross_flow: bool,
    /// Switch the sail vortex off.
    pub no_vortex: bool,
    /// Output sample interval [s].
    pub sample_s: f64,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Fixed integration step [s] instead of the adaptive one.
    pub fixed_step_s: Option<f64>,
    /// Output folder.
    pub out: PathBuf,
}

/// One line of a `--schedule` file: `- {t_s: 100, bow_deg: 5}`.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleStepSpec {
    /// Time from the start of the run [s].
    pub t_s: f64,
    pub rudder_deg: Option<f64>,
    pub stern_deg: Option<f64>,
    pub bow_deg: Option<f64>,
    pub plane1_deg: Option<f64>,
    pub plane2_deg: Option<f64>,
    pub plane3_deg: Option<f64>,
    pub plane4_deg: Option<f64>,
    pub rpm: Option<f64>,
}

impl ScheduleStepSpec {
    fn change(&self) -> CommandChange {
        let r = |d: Option<f64>| d.map(f64::to_radians);
        CommandChange {
            rudder: r(self.rudder_deg),
            stern: r(self.stern_deg),
            bow: r(self.bow_deg),
            planes: [
                r(self.plane1_deg),
                r(self.plane2_deg),
                r(self.plane3_deg),
                r(self.plane4_deg),
            ],
            rpm: self.rpm,
            ballast: None,
        }
    }

    fn values(&self) -> [(&'static str, Option<f64>); 9] {
        [
            ("t_s", Some(self.t_s)),
            ("rudder_deg", self.rudder_deg),
            ("stern_deg", self.stern_deg),
            ("bow_deg", self.bow_deg),
            ("plane1_deg", self.plane1_deg),
            ("plane2_deg", self.plane2_deg),
            ("plane3_deg", self.plane3_deg),
            ("plane4_deg", self.plane4_deg),
            ("rpm", self.rpm),
        ]
    }
}

/// Reads a schedule file, reporting every problem with file, line and key.
pub fn read_schedule(path: &Path) -> Result<Vec<ScheduleStepSpec>, CommandError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CommandError::Input(format!("{name}: cannot read the schedule: {e}")))?;
    let steps: Vec<serde_saphyr::Spanned<ScheduleStepSpec>> = serde_saphyr::from_str(&text)
        .map_err(|e| CommandError::Input(crate::yaml::describe(&name, &e)))?;
    let mut problems = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        let at = &s.referenced;
        for (key, v) in s.value.values() {
            if let Some(v) = v
                && !v.is_finite()
            {
                problems.push(format!(
                    "{name}:{}:{}: [{i}].{key}: expected a finite number, found {v}",
                    at.line(),
                    at.column()
                ));
            }
        }
        if s.value.t_s < 0.0 {
            problems.push(format!(
                "{name}:{}:{}: [{i}].t_s: expected a time >= 0 s, found {}",
                at.line(),
                at.column(),
                s.value.t_s
            ));
        }
    }
    if problems.is_empty() {
        Ok(steps.into_iter().map(|s| s.value).collect())
    } else {
        Err(CommandError::Input(problems.join("\n")))
    }
}

/// The record written to `run.json`.
#[derive(Debug, Serialize)]
pub struct RunRecord<'a> {
    pub subsim_version: &'static str,
    pub vessel_name: &'a str,
    pub vessel_file: String,
    pub vessel_sha256: &'a str,
    /// Hydrodynamic coefficients absent from the vessel file, taken as 0.
    pub defaulted_coefficients: &'a [String],
    pub inputs: &'a SimulateOptions,
    pub schedule: &'a [ScheduleStepSpec],
    pub model: ModelOptions,
    pub solver: SolverRecord,
    pub ndot_max_rpm_s: f64,
    pub q_max_nm: f64,
    pub initial_rpm: f64,
    /// The manoeuvre of `--manoeuvre`, with every key resolved.
    pub manoeuvre: Option<serde_json::Value>,
    /// The neutral trim the run started from, if any.
    pub trim: Option<serde_json::Value>,
    pub outcome: Outcome,
    pub t_end_s: f64,
    pub counters: Counters,
    pub switches: Vec<SwitchRecord>,
    pub samples: u64,
}

/// Solver settings as written to `run.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SolverRecord {
    pub method: &'static str,
    pub rtol: Option<f64>,
    pub atol: Option<Vec<f64>>,
    pub h_max_s: Option<f64>,
    pub fixed_step_s: Option<f64>,
    pub max_steps: usize,
}

/// What a finished `simulate` reports to the caller.
#[derive(Debug)]
pub struct SimulateReport {
    pub outcome: Outcome,
    pub counters: Counters,
    pub samples: u64,
    pub warnings: Vec<String>,
}

fn input(msg: String) -> CommandError {
    CommandError::Input(msg)
}

/// Pairs for `Manoeuvre::from_pairs`: `--set` plus `--speed-kn`/`--depth-m`, which are the same
/// start keys (giving both with different values is an error).
fn manoeuvre_pairs(opts: &SimulateOptions) -> Result<Vec<(String, String)>, CommandError> {
    let mut pairs = opts.set.clone();
    for (key, flag, v) in [
        ("speed_kn", "--speed-kn", opts.speed_kn),
        ("depth_m", "--depth-m", opts.depth_m),
    ] {
        let Some(v) = v else { continue };
        match pairs.iter().find(|(k, _)| k == key) {
            Some((_, given)) if given.trim().parse::<f64>().ok() != Some(v) => {
                return Err(input(format!(
                    "{flag} {v} and --set {key}={given} disagree: give the start condition once"
                )));
            }
            Some(_) => {}
            None => pairs.push((key.to_string(), format!("{v}"))),
        }
    }
    Ok(pairs)
}

/// The setup, control and metric hints of the run the options describe.
struct Planned {
    /// Setup, control and metric hints (a manoeuvre's as it prepared them, or the open-loop
    /// run's), run through [`PreparedRun::run`] like every case.
    run: PreparedRun,
    trim: Option<serde_json::Value>,
    manoeuvre: Option<serde_json::Value>,
}

fn solver_options(opts: &SimulateOptions) -> Result<SolverOptions<N_STATES>, CommandError> {
    match opts.fixed_step_s {
        Some(h) if h > 0.0 && h.is_finite() => Ok(SolverOptions {
            method: Method::Fixed { h },
            max_steps: solver::MAX_STEPS,
            max_rhs_evals: solver::MAX_RHS_EVALS,
            wall_limit: None,
        }),
        Some(h) => Err(input(format!("--fixed-step-s: invalid value {h}"))),
        None => Ok(solver::adaptive(
            opts.rtol,
            solver::ATOL_SCALE,
            solver::H_MAX,
        )),
    }
}

fn model_options(opts: &SimulateOptions) -> ModelOptions {
    ModelOptions {
        cross_flow: !opts.no_cross_flow,
        vortex: !opts.no_vortex,
        ..ModelOptions::default()
    }
}

/// `--manoeuvre KIND --set key=value ...`.
fn plan_manoeuvre(
    opts: &SimulateOptions,
    kind: &str,
    vessel: &Vessel,
) -> Result<Planned, CommandError> {
    let open_loop = opts.rudder_deg.is_some()
        || opts.stern_deg.is_some()
        || opts.bow_deg.is_some()
        || opts.rpm.is_some()
        || opts.schedule.is_some()
        || opts.max_torque_knm.is_some()
        || opts.max_rpm_rate.is_some();
    if open_loop {
        return Err(input(
            "--manoeuvre takes its parameters as --set key=value; the open-loop options \
             (--rudder-deg, --stern-deg, --bow-deg, --rpm, --schedule, --max-torque-knm, \
             --max-rpm-rate) apply without --manoeuvre"
                .into(),
        ));
    }
    let mut m =
        Manoeuvre::from_pairs(kind, &manoeuvre_pairs(opts)?).map_err(|e| input(e.to_string()))?;
    if opts.depth_hold.is_some() || opts.heading_hold.is_some() {
        use crate::autopilot::{ControlSpec, Order, Orders};
        let order = |o: Option<f64>| o.map_or(Order::Hold, Order::Value);
        m.set_control(Some(ControlSpec::On(Box::new(Orders {
            depth: opts.depth_hold.map(order),
            heading: opts.heading_hold.map(order),
            ..Orders::default()
        }))));
    }
    let settings = RunSettings {
        duration_s: opts.duration_s,
        sample_s: opts.sample_s,
        solver: solver_options(opts)?,
        options: model_options(opts),
    };
    let p = m
        .prepare(vessel, &settings)
        .map_err(|e| input(e.to_string()))?;
    Ok(Planned {
        trim: p.trim.as_ref().and_then(|t| serde_json::to_value(t).ok()),
        run: p,
        manoeuvre: serde_json::to_value(&m).ok(),
    })
}

/// The open-loop run: commands from t = 0 and the schedule's steps.
fn plan_open_loop(
    opts: &SimulateOptions,
    vessel: &Vessel,
    schedule: &[ScheduleStepSpec],
) -> Result<Planned, CommandError> {
    let speed_kn = opts.speed_kn.ok_or_else(|| {
        input("--speed-kn is required (or give --manoeuvre KIND --set speed_kn=...)".into())
    })?;
    if !(speed_kn >= 0.0 && speed_kn.is_finite()) {
        return Err(input(format!("--speed-kn: invalid value {speed_kn}")));
    }
    let depth_m = opts
        .depth_m
        .unwrap_or(crate::manoeuvre::start::DEFAULT_DEPTH_M);
    if !depth_m.is_finite() {
        return Err(input(format!("--depth-m: invalid value {depth_m}")));
    }
    for (key, v) in [
        ("--max-torque-knm", opts.max_torque_knm),
        ("--max-rpm-rate", opts.max_rpm_rate),
    ] {
        if let Some(v) = v
            && !(v > 0.0 && v.is_finite())
        {
            return Err(input(format!(
                "{key}: expected a positive number, found {v}"
            )));
        }
    }
    if !opts.set.is_empty() {
        return Err(input("--set needs --manoeuvre KIND".into()));
    }
    if opts.depth_hold.is_some() || opts.heading_hold.is_some() {
        return Err(input(
            "--depth-hold/--heading-hold steer a manoeuvre: give --manoeuvre KIND (e.g. \
             --manoeuvre turning_circle --set rudder_deg=-20 --depth-hold)"
                .into(),
        ));
    }
    for (key, v) in [
        ("--rudder-deg", opts.rudder_deg),
        ("--stern-deg", opts.stern_deg),
        ("--bow-deg", opts.bow_deg),
        ("--rpm", opts.rpm),
    ] {
        if let Some(v) = v
            && !v.is_finite()
        {
            return Err(input(format!("{key}: expected a finite number, found {v}")));
        }
    }
    if opts.duration_s / opts.sample_s > crate::manoeuvre::MAX_SAMPLES {
        return Err(input(format!(
            "--duration-s / --sample-s gives more than {} samples: use a longer --sample-s",
            crate::manoeuvre::MAX_SAMPLES
        )));
    }
    let u0 = speed_kn * KNOT;
    let initial = straight_and_level(vessel, u0, depth_m, None);
    let n0 = initial[17];
    let from_start = CommandChange {
        rudder: opts.rudder_deg.map(f64::to_radians),
        stern: opts.stern_deg.map(f64::to_radians),
        bow: opts.bow_deg.map(f64::to_radians),
        planes: [None; 4],
        rpm: opts.rpm,
        ballast: None,
    };
    let mut steps = vec![(0.0, from_start)];
    steps.extend(schedule.iter().map(|s| (s.t_s, s.change())));
    let config = vessel.data.control_surfaces.stern_configuration;
    let control = Schedule::new(
        config,
        Commands {
            n: n0,
            ..Commands::default()
        },
        steps,
    );
    let q_max = opts.max_torque_knm.map(|q| q * 1000.0);
    let p = &vessel.data.propeller;
    let mut scheduled: Vec<f64> = schedule
        .iter()
        .map(|s| s.t_s)
        .filter(|t| *t > 0.0)
        .collect();
    scheduled.sort_by(f64::total_cmp);
    let hints = MetricHints {
        approach_speed_mps: u0,
        start_depth_m: depth_m,
        scheduled_times_s: scheduled,
        rpm_command: opts.rpm.unwrap_or(n0),
        ndot_max_rpm_s: opts.max_rpm_rate.unwrap_or(p.ndot_max_rpm_s),
        q_max_nm: q_max.unwrap_or(p.q_max),
        ..MetricHints::new(StepResponse::KIND, StepResponse::METRIC_FAMILY)
    };
    Ok(Planned {
        run: PreparedRun {
            setup: RunSetup {
                initial,
                duration: opts.duration_s,
                sample_interval: opts.sample_s,
                options: model_options(opts),
                solver: solver_options(opts)?,
                ndot_max: opts.max_rpm_rate,
                q_max,
                limits: ValidityLimits::default(),
            },
            control: Box::new(control),
            trim: None,
            metric_hints: hints,
            autopilot: None,
        },
        trim: None,
        manoeuvre: None,
    })
}

/// Runs `subsim simulate`.
pub fn run_simulate(opts: &SimulateOptions) -> Result<SimulateReport, CommandError> {
    for (key, v, ok) in [
        ("--duration-s", opts.duration_s, opts.duration_s > 0.0),
        ("--sample-s", opts.sample_s, opts.sample_s > 0.0),
        ("--rtol", opts.rtol, opts.rtol > 0.0),
    ] {
        if !v.is_finite() || !ok {
            return Err(input(format!("{key}: invalid value {v}")));
        }
    }
    let LoadedVessel {
        vessel,
        warnings,
        sha256,
        defaulted,
        ..
    } = load_vessel(&opts.vessel).map_err(|e| input(e.to_string()))?;
    let schedule = match &opts.schedule {
        Some(p) => read_schedule(p)?,
        None => Vec::new(),
    };
    let Planned {
        run,
        trim,
        manoeuvre,
    } = match &opts.manoeuvre {
        Some(kind) => plan_manoeuvre(opts, kind, &vessel)?,
        None => plan_open_loop(opts, &vessel, &schedule)?,
    };
    let n0 = run.setup.initial[17];

    std::fs::create_dir_all(&opts.out).map_err(|e| {
        CommandError::Output(OutputError::Io {
            path: opts.out.clone(),
            action: "create the output folder".into(),
            source: e,
        })
    })?;
    let channels = run.channels(&vessel);
    let mut csv = CsvTraceWriter::create_with_channels(opts.out.join("trace.csv"), &channels)?;
    let mut mcap = McapTraceWriter::create_with_channels(opts.out.join("trace.mcap"), &channels)?;
    let mut write_error: Option<OutputError> = None;
    let mut samples: Vec<Sample> = Vec::new();
    let ran = run.run(&vessel, &mut |s| {
        samples.push(*s);
        if write_error.is_none() {
            let r = csv.write_sample(s).and_then(|_| mcap.write_sample(s));
            if let Err(e) = r {
                write_error = Some(e);
            }
        }
    });
    if let Some(e) = write_error {
        return Err(e.into());
    }
    csv.commit()?;
    mcap.commit()?;
    let FinishedRun {
        summary,
        setup,
        metric_hints: hints,
        ..
    } = ran;

    let solver_record = match setup.solver.method {
        crate::physics::integrator::Method::Adaptive {
            rtol, atol, h_max, ..
        } => SolverRecord {
            method: "dormand_prince_5_4",
            rtol: Some(rtol),
            atol: Some(atol.iter().copied().collect()),
            h_max_s: Some(h_max),
            fixed_step_s: None,
            max_steps: setup.solver.max_steps,
        },
        crate::physics::integrator::Method::Fixed { h } => SolverRecord {
            method: "dormand_prince_5_fixed",
            rtol: None,
            atol: None,
            h_max_s: None,
            fixed_step_s: Some(h),
            max_steps: setup.solver.max_steps,
        },
    };
    let record = RunRecord {
        subsim_version: env!("CARGO_PKG_VERSION"),
        vessel_name: &vessel.data.name,
        vessel_file: opts.vessel.display().to_string(),
        vessel_sha256: &sha256,
        defaulted_coefficients: &defaulted,
        inputs: opts,
        schedule: &schedule,
        model: setup.options,
        solver: solver_record,
        ndot_max_rpm_s: setup
            .ndot_max
            .unwrap_or(vessel.data.propeller.ndot_max_rpm_s),
        q_max_nm: setup.q_max.unwrap_or(vessel.data.propeller.q_max),
        initial_rpm: n0,
        manoeuvre,
        trim,
        outcome: summary.outcome.clone(),
        t_end_s: summary.t_end,
        counters: summary.counters,
        switches: summary.switches.clone(),
        samples: samples.len() as u64,
    };
    write_json_atomic(opts.out.join("run.json"), &record)?;
    let mut metrics = case_metrics(vessel.length(), &hints, &samples, &summary);
    // The analytic companions of the data set, beside the simulated numbers.
    metrics.extend(crate::metrics::analytic(&vessel));
    write_json_atomic(opts.out.join("metrics.json"), &metrics)?;
    Ok(SimulateReport {
        outcome: summary.outcome,
        counters: summary.counters,
        samples: samples.len() as u64,
        warnings: warnings.iter().map(|w| w.to_string()).collect(),
    })
}
