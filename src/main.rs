//! The `subsim` command line: parses arguments, calls the library, prints the error chain once and
//! exits with the documented code (see `subsim::commands`).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use subsim::commands::CommandError;
use subsim::commands::simulate::{SimulateOptions, run_simulate};
use subsim::physics::simulate::Outcome;

#[derive(Parser)]
#[command(
    name = "subsim",
    version,
    about = "Submarine manoeuvring simulator and requirement-campaign runner"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one open-loop manoeuvre from straight and level flight and write trace.csv,
    /// trace.mcap and run.json.
    Simulate(SimulateArgs),
    /// Time the 400 s turning circle (5 kn, rudder -20 deg) in memory and print the median.
    Bench(BenchArgs),
    /// Validate a campaign, run its cases in parallel, judge the requirements and write
    /// results.json, junit.xml, timings.json and the case folders.
    Run(RunArgs),
    /// Combine the output folders of `subsim run --shard K/N` into the outputs of a single run.
    Merge(MergeArgs),
    /// Render DIR/report.html again from DIR/results.json and the case traces; exits with the
    /// campaign's code (0 pass, 1 a required criterion failed, 3 a case errored; 4 the report
    /// could not be written).
    Report(ReportArgs),
    /// Print the JSON Schema of the campaign format.
    Schema,
    /// Linearise the model about neutral level flight: matrices, modes, critical speed.
    Linearise(LineariseArgs),
}

#[derive(Args)]
struct LineariseArgs {
    /// Vessel data file.
    #[arg(long)]
    vessel: PathBuf,
    /// Speed [kn].
    #[arg(long, required_unless_present = "speeds")]
    speed_kn: Option<f64>,
    /// A table of speeds LO:HI:STEP [kn] (e.g. 2:20:1), with the critical speed.
    #[arg(long)]
    speeds: Option<String>,
    /// Depth of the operating point [m].
    #[arg(long, default_value_t = 200.0)]
    depth_m: f64,
    /// Also write the report as JSON to this file.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct RunArgs {
    /// Campaign file (YAML).
    campaign: PathBuf,
    /// Output folder [default: out/<campaign file stem>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads [default: all cores]; results are identical for any value.
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the cases whose id matches (`*`, `?` wildcards; otherwise a substring).
    #[arg(long)]
    filter: Option<String>,
    /// Print the resolved cases and exit.
    #[arg(long)]
    list: bool,
    /// Run the cases whose index i has i mod N = K (K from 0 to N-1); `auto` takes K and N
    /// from a Slurm job array or GitLab `parallel:`, `auto/N` K from a Kubernetes Indexed Job.
    #[arg(long, value_name = "K/N|auto|auto/N")]
    shard: Option<String>,
    /// A previous run's output folder: the report compares every metric with it.
    #[arg(long, value_name = "OLD_DIR")]
    baseline: Option<PathBuf>,
    /// Which cases write trace.csv and trace.mcap: all, failed (failed or did not complete) or
    /// none [default: the campaign's `traces:`, else all].
    #[arg(long, value_name = "all|failed|none")]
    traces: Option<subsim::campaign::spec::TraceMode>,
    /// Rerun sample K of the cases' uncertainty design alone, with its trace, instead of the
    /// nominal vessel and its samples [default output folder: out/<stem>-sample-K].
    #[arg(long, value_name = "K")]
    sample: Option<usize>,
    /// Most cases the campaign may have; above it nothing runs (exit 2) [default: 100000].
    #[arg(long, value_name = "N")]
    max_cases: Option<u64>,
    /// Wall-clock limit of each case [s]; a case past it ends as budget exceeded, an outcome
    /// that depends on the machine (not deterministic) [default: none].
    #[arg(long, value_name = "S")]
    case_timeout_s: Option<f64>,
    /// Continue an interrupted run in --out (same campaign, inputs and options): run only the
    /// cases without a complete case manifest; a missing or empty folder starts afresh.
    #[arg(long)]
    resume: bool,
    /// Also print report.html to report.pdf (A4) with headless Chromium ($SUBSIM_CHROMIUM, else
    /// chromium, chromium-browser or google-chrome on PATH); exit 4 when none is found.
    #[arg(long)]
    pdf: bool,
}

#[derive(Args)]
struct ReportArgs {
    /// Output folder of `subsim run` (holds results.json and cases/).
    dir: PathBuf,
    /// A previous run's output folder: the report compares every metric with it.
    #[arg(long, value_name = "OLD_DIR")]
    baseline: Option<PathBuf>,
    /// Date printed on the cover [default: $SOURCE_DATE_EPOCH, else now].
    #[arg(long)]
    date: Option<String>,
    /// Older runs' output folders, oldest first (then --baseline, then DIR): the report's
    /// "Trend across runs" draws each requirement's worst margin and each key metric over them.
    #[arg(long, value_name = "OLD_DIR", num_args = 1..)]
    history: Vec<PathBuf>,
    /// Also print report.html to report.pdf (A4) with headless Chromium ($SUBSIM_CHROMIUM, else
    /// chromium, chromium-browser or google-chrome on PATH); exit 4 when none is found.
    #[arg(long)]
    pdf: bool,
}

#[derive(Args)]
struct MergeArgs {
    /// Output folder of the merged results.
    #[arg(long)]
    out: PathBuf,
    /// Shard output folders.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
}

#[derive(Args)]
struct SimulateArgs {
    /// Vessel data file (YAML, see docs/vessel-format.md).
    #[arg(long)]
    vessel: PathBuf,
    /// Start speed [kn]; the start rpm is the self-propulsion rpm of this speed (the manoeuvre's
    /// `speed_kn`).
    #[arg(long = "speed-kn")]
    speed_kn: Option<f64>,
    /// Duration [s].
    #[arg(long = "duration-s")]
    duration_s: f64,
    /// Start depth [m] [default: 200] (the manoeuvre's `depth_m`).
    #[arg(long = "depth-m")]
    depth_m: Option<f64>,
    /// Manoeuvre kind (turning_circle, zigzag, meander, ...; see the README), with its keys
    /// given by --set.
    #[arg(long)]
    manoeuvre: Option<String>,
    /// A key of the manoeuvre, e.g. --set rudder_deg=-20 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = parse_pair, allow_hyphen_values = true)]
    set: Vec<(String, String)>,
    /// The depth autopilot holds the start depth, or goes to M [m] (with --manoeuvre).
    #[arg(long = "depth-hold", value_name = "M", num_args = 0..=1)]
    depth_hold: Option<Option<f64>>,
    /// The heading autopilot holds the start heading, or turns to DEG from the initial course
    /// (with --manoeuvre).
    #[arg(long = "heading-hold", value_name = "DEG", num_args = 0..=1, allow_hyphen_values = true)]
    heading_hold: Option<Option<f64>>,
    /// Rudder command from t = 0 [deg] (negative turns to starboard).
    #[arg(long = "rudder-deg", allow_hyphen_values = true)]
    rudder_deg: Option<f64>,
    /// Stern-plane command from t = 0 [deg] (positive dives).
    #[arg(long = "stern-deg", allow_hyphen_values = true)]
    stern_deg: Option<f64>,
    /// Bow-plane command from t = 0 [deg] (positive rises).
    #[arg(long = "bow-deg", allow_hyphen_values = true)]
    bow_deg: Option<f64>,
    /// Shaft-speed command from t = 0 [rpm].
    #[arg(long, allow_hyphen_values = true)]
    rpm: Option<f64>,
    /// YAML list of timed command steps, e.g. `- {t_s: 100, bow_deg: 5}`.
    #[arg(long)]
    schedule: Option<PathBuf>,
    /// Torque limit [kN m] (default: the data set's Q_max).
    #[arg(long = "max-torque-knm")]
    max_torque_knm: Option<f64>,
    /// rpm-rate limit [rpm/s] (default: the data set's ndot_max_rpm_s).
    #[arg(long = "max-rpm-rate")]
    max_rpm_rate: Option<f64>,
    /// Switch the non-linear cross-flow drag off.
    #[arg(long = "no-cross-flow")]
    no_cross_flow: bool,
    /// Switch the sail horse-shoe vortex off.
    #[arg(long = "no-vortex")]
    no_vortex: bool,
    /// Output sample interval [s].
    #[arg(long = "sample-s", default_value_t = 0.5)]
    sample_s: f64,
    /// Relative tolerance of the adaptive integrator.
    #[arg(long, default_value_t = subsim::physics::solver::RTOL)]
    rtol: f64,
    /// Integrate with this fixed step [s] instead of the adaptive step.
    #[arg(long = "fixed-step-s")]
    fixed_step_s: Option<f64>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Args)]
struct BenchArgs {
    /// Vessel data file.
    #[arg(long, default_value = "coefficients/flipper_topolino.yaml")]
    vessel: PathBuf,
    /// Timed iterations.
    #[arg(long, default_value_t = 200)]
    iterations: usize,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(a) => simulate(a),
        Command::Bench(a) => bench(a),
        Command::Linearise(a) => linearise(a),
        Command::Run(a) => run(a),
        Command::Merge(a) => subsim::commands::merge::merge(&a.out, &a.shards),
        Command::Report(a) => report(a),
        Command::Schema => {
            println!("{:#}", subsim::campaign::schema::campaign_schema());
            Ok(0)
        }
    };
    match result {
        Ok(code) => ExitCode::from(code),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn simulate(a: SimulateArgs) -> Result<u8, CommandError> {
    let opts = SimulateOptions {
        vessel: a.vessel,
        speed_kn: a.speed_kn,
        duration_s: a.duration_s,
        depth_m: a.depth_m,
        manoeuvre: a.manoeuvre,
        set: a.set,
        depth_hold: a.depth_hold,
        heading_hold: a.heading_hold,
        rudder_deg: a.rudder_deg,
        stern_deg: a.stern_deg,
        bow_deg: a.bow_deg,
        rpm: a.rpm,
        schedule: a.schedule,
        max_torque_knm: a.max_torque_knm,
        max_rpm_rate: a.max_rpm_rate,
        no_cross_flow: a.no_cross_flow,
        no_vortex: a.no_vortex,
        sample_s: a.sample_s,
        rtol: a.rtol,
        fixed_step_s: a.fixed_step_s,
        out: a.out,
    };
    let report = run_simulate(&opts)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    let c = report.counters;
    eprintln!(
        "{}: {} samples, {} steps ({} rejected), {} rhs evaluations -> {}",
        report.outcome,
        report.samples,
        c.steps,
        c.rejected,
        c.rhs_evals,
        opts.out.display()
    );
    Ok(match report.outcome {
        Outcome::Diverged { .. } | Outcome::BudgetExceeded { .. } => 3,
        _ => 0,
    })
}

fn bench(a: BenchArgs) -> Result<u8, CommandError> {
    let loaded =
        subsim::dataset::load_vessel(&a.vessel).map_err(|e| CommandError::Input(e.to_string()))?;
    let r = subsim::commands::bench::bench_turning_circle(&loaded.vessel, a.iterations);
    println!(
        "turning circle 400 s, 5 kn, rudder -20 deg, default tolerances: {} iterations, min {:.4} ms, max {:.4} ms, {} samples, {} steps ({} rejected)",
        r.iterations, r.min_ms, r.max_ms, r.samples, r.counters.steps, r.counters.rejected
    );
    println!(
        "turning_circle_400s median_ms={:.4} rhs_evals={}",
        r.median_ms, r.counters.rhs_evals
    );
    let h = subsim::commands::bench::bench_turning_circle_depth_hold(&loaded.vessel, a.iterations)
        .map_err(|e| CommandError::Input(e.to_string()))?;
    println!(
        "turning_circle_400s_depth_hold median_ms={:.4} rhs_evals={} ratio_to_open_loop={:.2}",
        h.median_ms,
        h.counters.rhs_evals,
        h.median_ms / r.median_ms
    );
    Ok(0)
}

fn linearise(a: LineariseArgs) -> Result<u8, CommandError> {
    let loaded =
        subsim::dataset::load_vessel(&a.vessel).map_err(|e| CommandError::Input(e.to_string()))?;
    let speeds = match (&a.speeds, a.speed_kn) {
        (Some(t), _) => {
            subsim::commands::linearise::parse_speeds(t).map_err(CommandError::Input)?
        }
        (None, Some(v)) if v > 0.0 && v.is_finite() => vec![v],
        (None, v) => {
            return Err(CommandError::Input(format!(
                "--speed-kn must be finite and > 0, found {v:?}"
            )));
        }
    };
    let r = subsim::commands::linearise::linearise_table(&loaded.vessel, &speeds, a.depth_m)?;
    print!("{}", subsim::commands::linearise::text(&r));
    if let Some(out) = &a.out {
        subsim::output::write_json_atomic(out, &r)?;
    }
    Ok(0)
}

fn run(a: RunArgs) -> Result<u8, CommandError> {
    let opts = subsim::commands::run::RunOptions {
        campaign: a.campaign,
        out: a.out,
        jobs: a.jobs,
        filter: a.filter,
        list: a.list,
        shard: a.shard,
        baseline: a.baseline,
        traces: a.traces,
        sample: a.sample,
        max_cases: a.max_cases,
        case_timeout_s: a.case_timeout_s,
        resume: a.resume,
    };
    let done = subsim::commands::run::run_campaign(&opts)?;
    if a.pdf && !a.list {
        print_pdf(&done.out)?;
    }
    Ok(done.exit_code)
}

/// Prints DIR/report.html to DIR/report.pdf (`--pdf`).
fn print_pdf(dir: &std::path::Path) -> Result<(), CommandError> {
    let t0 = std::time::Instant::now();
    let pdf = subsim::report::pdf::write_pdf(dir).map_err(subsim::report::ReportError::from)?;
    eprintln!(
        "report: {} in {:.2} s",
        pdf.display(),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

fn parse_pair(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
        _ => Err(format!("expected KEY=VALUE, found `{s}`")),
    }
}

fn report(a: ReportArgs) -> Result<u8, CommandError> {
    let t0 = std::time::Instant::now();
    let opts = subsim::report::ReportOptions {
        baseline: a.baseline,
        date: a.date,
        history: a.history,
        ..Default::default()
    };
    let (path, r) = subsim::report::write_report(&a.dir, &opts)?;
    for n in &r.notes {
        eprintln!("note: {n}");
    }
    for c in &r.changes {
        eprintln!("{c}");
    }
    eprintln!(
        "report: {} ({} sections, {} figures, {} kB) in {:.2} s",
        path.display(),
        r.sections,
        r.figures,
        r.bytes / 1024,
        t0.elapsed().as_secs_f64()
    );
    if a.pdf {
        print_pdf(&a.dir)?;
    }
    Ok(r.exit_code)
}
