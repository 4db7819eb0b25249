//! Verification figures and error table: subsim against the reference series of an independent
//! implementation of docs/model.md (`reference/flipper_topolino/`).
//!
//! ```text
//! cargo run --release --example verification
//! ```
//!
//! For each open-loop thesis run (docs/model.md Sec. 14), with and without cross-flow drag and sail
//! vortex (`_linear`), it runs subsim on the inputs of `subsim::manoeuvre::thesis`, reads the
//! reference CSV, compares every 0.5 s sample as `tests/reference.rs` does, writes SVG overlays
//! (subsim solid, reference dashed) into `docs/figures/`, and prints a markdown table of the
//! largest errors against the tolerances. Exit status 1 if a run misses a tolerance.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use subsim::compare::{
    ANGLE_TOL_DEG, POS_TOL_FRACTION, POS_TOL_MIN_M, RPM_TOL, TraceAgreement as Errors, U_TOL_MPS,
    trace_agreement,
};
use subsim::manoeuvre::thesis::{ThesisRun, thesis_run};
use subsim::output::read_trace_csv;
use subsim::physics::sample::Sample;
use subsim::physics::simulate::Outcome;
use subsim::physics::vessel::Vessel;
use subsim::plot::{LimitLine, LineChart, LineStyle, Series, decimate};

/// Points per drawn series: a few per pixel column of a 720 px figure.
const MAX_POINTS: usize = 600;
const WIDTH: u32 = 720;
const HEIGHT: u32 = 380;

/// One run of subsim beside its reference series.
struct Pair {
    linear: bool,
    sim: Vec<Sample>,
    reference: Vec<Sample>,
}

impl Pair {
    fn name(&self, run: ThesisRun) -> String {
        format!("{}{}", run.id(), if self.linear { "_linear" } else { "" })
    }
}

/// A channel to plot against time.
struct Channel {
    key: &'static str,
    title: &'static str,
    label: &'static str,
    value: fn(&Sample) -> f64,
    invert_y: bool,
}

const Z0: Channel = Channel {
    key: "z0",
    title: "depth",
    label: "z0 (depth) [m]",
    value: |s| s.z0,
    invert_y: true,
};
const THETA: Channel = Channel {
    key: "theta",
    title: "pitch",
    label: "θ (pitch, bow up +) [deg]",
    value: |s| s.theta.to_degrees(),
    invert_y: false,
};
const PSI: Channel = Channel {
    key: "psi",
    title: "heading",
    label: "ψ (heading) [deg]",
    value: |s| s.psi.to_degrees(),
    invert_y: false,
};
const U: Channel = Channel {
    key: "u",
    title: "surge velocity",
    label: "u [m/s]",
    value: |s| s.u,
    invert_y: false,
};
const RPM: Channel = Channel {
    key: "rpm",
    title: "propeller speed",
    label: "n [rpm]",
    value: |s| s.n,
    invert_y: false,
};
const PHI: Channel = Channel {
    key: "phi",
    title: "roll",
    label: "φ (roll, stbd down +) [deg]",
    value: |s| s.phi.to_degrees(),
    invert_y: false,
};

fn channels(run: ThesisRun) -> Vec<Channel> {
    match run {
        ThesisRun::StraightLine => vec![Z0, THETA, U],
        ThesisRun::BowplaneStep => vec![Z0, THETA, U],
        ThesisRun::Acceleration => vec![U, RPM, Z0, THETA],
        ThesisRun::TurningCircle => vec![PSI, U, PHI, Z0],
        ThesisRun::Sternplane => vec![Z0, THETA, U],
    }
}

fn title(run: ThesisRun) -> &'static str {
    match run {
        ThesisRun::StraightLine => "Straight line, 5 kn, planes 0",
        ThesisRun::BowplaneStep => "Bow-plane steps 10/5/-5/-10 deg",
        ThesisRun::Acceleration => "Acceleration from rest to n_c = 100 rpm",
        ThesisRun::TurningCircle => "Turning circle, 5 kn, rudder -20 deg",
        ThesisRun::Sternplane => "Stern planes +10 deg, 5 kn",
    }
}

/// Command changes worth marking on time plots.
fn time_marks(run: ThesisRun) -> Vec<LimitLine> {
    match run {
        ThesisRun::BowplaneStep => vec![
            LimitLine::new(100.0, "δb 5°"),
            LimitLine::new(200.0, "δb −5°"),
            LimitLine::new(300.0, "δb −10°"),
        ],
        _ => vec![],
    }
}

/// Overlay series: subsim solid and reference dashed, per variant.
fn overlay(pairs: &[Pair], xy: impl Fn(&Sample) -> (f64, f64)) -> Vec<Series> {
    let mut out = Vec::new();
    for (k, p) in pairs.iter().enumerate() {
        let suffix = if p.linear { ", linear" } else { "" };
        let pts = |v: &[Sample]| decimate(&v.iter().map(&xy).collect::<Vec<_>>(), MAX_POINTS);
        out.push(Series::new(format!("subsim{suffix}"), pts(&p.sim)).with_colour(2 * k));
        out.push(
            Series::new(format!("reference{suffix}"), pts(&p.reference))
                .with_style(LineStyle::Dashed)
                .with_colour(2 * k + 1),
        );
    }
    out
}

fn write_svg(dir: &Path, file: &str, chart: &LineChart, size: (u32, u32)) -> Result<(), String> {
    let svg = chart
        .to_svg(size.0, size.1)
        .map_err(|e| format!("{file}: {e}"))?;
    let path = dir.join(file);
    std::fs::write(&path, svg).map_err(|e| format!("{}: {e}", path.display()))
}

fn figures(dir: &Path, run: ThesisRun, pairs: &[Pair], errors: &[Errors]) -> Result<(), String> {
    let id = run.id();
    // Track.
    let track = if run == ThesisRun::TurningCircle {
        // North up, east right: a starboard turn runs clockwise.
        let mut c = LineChart::new(
            format!("{}: track", title(run)),
            "y0 (east) [m]",
            "x0 (north) [m]",
        );
        c.series = overlay(pairs, |s| (s.y0, s.x0));
        c.equal_axes = true;
        c
    } else {
        let mut c = LineChart::new(
            format!("{}: track in the vertical plane", title(run)),
            "x0 (along initial course) [m]",
            "z0 (depth) [m]",
        );
        c.series = overlay(pairs, |s| (s.x0, s.z0));
        c.invert_y = true;
        c
    };
    let size = if track.equal_axes {
        (WIDTH, 620)
    } else {
        (WIDTH, HEIGHT)
    };
    write_svg(dir, &format!("{id}_track.svg"), &track, size)?;

    for ch in channels(run) {
        let mut c = LineChart::new(format!("{}: {}", title(run), ch.title), "t [s]", ch.label);
        c.series = overlay(pairs, |s| (s.t, (ch.value)(s)));
        c.invert_y = ch.invert_y;
        c.x_limits = time_marks(run);
        if ch.key == "rpm" && run == ThesisRun::Acceleration {
            c.y_limits.push(LimitLine::new(100.0, "n_c = 100 rpm"));
        }
        write_svg(dir, &format!("{id}_{}.svg", ch.key), &c, (WIDTH, HEIGHT))?;
    }

    // In mm: the errors are some thousand times below the tolerance (>= 1 m), which would
    // flatten them onto the axis if drawn to scale with it.
    let mut c = LineChart::new(
        format!("{}: position error (tolerance ≥ 1000 mm)", title(run)),
        "t [s]",
        "|subsim − reference| position [mm]",
    );
    for (k, (p, e)) in pairs.iter().zip(errors).enumerate() {
        let name = if p.linear { "linear" } else { "non-linear" };
        let mm: Vec<_> = e
            .position_trace
            .iter()
            .map(|&(t, d)| (t, 1e3 * d))
            .collect();
        c.series
            .push(Series::new(name, decimate(&mm, MAX_POINTS)).with_colour(2 * k));
    }
    c.x_limits = time_marks(run);
    write_svg(dir, &format!("{id}_error.svg"), &c, (WIDTH, HEIGHT))
}

fn simulate(vessel: &Vessel, run: ThesisRun, linear: bool) -> Result<Vec<Sample>, String> {
    let mut samples = Vec::new();
    let summary = thesis_run(vessel, run, linear, &mut |s| samples.push(*s));
    if summary.outcome != Outcome::Completed {
        return Err(format!("{}: {}", run.id(), summary.outcome));
    }
    Ok(samples)
}

fn run() -> Result<bool, String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let vessel_path = root.join("coefficients/flipper_topolino.yaml");
    let vessel = subsim::dataset::load_vessel(&vessel_path)
        .map_err(|e| e.to_string())?
        .vessel;
    let fig_dir = root.join("docs/figures");
    std::fs::create_dir_all(&fig_dir).map_err(|e| format!("{}: {e}", fig_dir.display()))?;

    let mut rows = Vec::new();
    let mut all_pass = true;
    for run in ThesisRun::ALL {
        let mut pairs = Vec::new();
        let mut errors = Vec::new();
        for linear in [false, true] {
            let name = format!("{}{}", run.id(), if linear { "_linear" } else { "" });
            let ref_path = root.join(format!("reference/flipper_topolino/{name}.csv"));
            let reference = read_trace_csv(&ref_path).map_err(|e| e.to_string())?;
            let pair = Pair {
                linear,
                sim: simulate(&vessel, run, linear)?,
                reference,
            };
            let e = trace_agreement(&pair.sim, &pair.reference)
                .map_err(|e| format!("{}: {e}", pair.name(run)))?;
            all_pass &= e.pass();
            rows.push((pair.name(run), row(&e)));
            pairs.push(pair);
            errors.push(e);
        }
        figures(&fig_dir, run, &pairs, &errors)?;
    }

    println!(
        "| run | samples | distance run [m] | position [m] (tol. at end) | angle [deg] (where) | u [m/s] | rpm | pass |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|:---:|");
    for (name, r) in &rows {
        println!("| {name} | {r} |");
    }
    println!();
    println!(
        "Tolerances: position max({POS_TOL_MIN_M} m, {:.1} % of the distance run so far) at every sample, \
         angles (phi, theta, psi, delta1-4, delta_b) {ANGLE_TOL_DEG} deg, u {U_TOL_MPS} m/s, rpm {RPM_TOL}.",
        POS_TOL_FRACTION * 100.0
    );
    println!("Figures: docs/figures/");
    Ok(all_pass)
}

fn row(e: &Errors) -> String {
    let tol_end = (POS_TOL_FRACTION * e.distance_m).max(POS_TOL_MIN_M);
    format!(
        "{} | {:.1} | {:.2e} ({:.2}) | {:.2e} ({}) | {:.2e} | {:.2e} | {}",
        e.samples,
        e.distance_m,
        e.position_m,
        tol_end,
        e.angle_deg,
        e.angle_where,
        e.u_mps,
        e.rpm,
        if e.pass() { "yes" } else { "**no**" }
    )
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("verification: a run misses a tolerance (see the table)");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("verification: {e}");
            ExitCode::from(2)
        }
    }
}
