//! Verification against the reference time series of an independent implementation of docs/model.md
//! (`reference/flipper_topolino/*.csv`, copied from the shared reference set), at every common
//! 0.5 s sample, with the tolerances of the core issue: position within max(1 m, 0.5 % of the
//! distance run), angles within 0.25 deg, u within 0.01 m/s, rpm within 0.2.

use std::path::PathBuf;

use subsim::compare::{
    ANGLE_TOL_DEG, POS_TOL_FRACTION, POS_TOL_MIN_M, RPM_TOL, U_TOL_MPS, trace_agreement,
};
use subsim::manoeuvre::thesis::{ThesisRun, thesis_run};
use subsim::output::read_trace_csv;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(run: ThesisRun, linear: bool) {
    let vessel = subsim::dataset::load_vessel(&root().join("coefficients/flipper_topolino.yaml"))
        .expect("shipped vessel loads")
        .vessel;
    let mut samples = Vec::new();
    let summary = thesis_run(&vessel, run, linear, &mut |s| samples.push(*s));
    assert_eq!(
        summary.outcome,
        subsim::physics::simulate::Outcome::Completed
    );
    let name = format!("{}{}", run.id(), if linear { "_linear" } else { "" });
    let path = root()
        .join("reference/flipper_topolino")
        .join(format!("{name}.csv"));
    let reference = read_trace_csv(&path).unwrap_or_else(|e| panic!("{e}"));
    let e = trace_agreement(&samples, &reference).unwrap_or_else(|e| panic!("{name}: {e}"));
    eprintln!(
        "{name}: max position error {:.4} m, angle {:.5} deg ({}), u {:.2e} m/s, rpm {:.2e}; {:?}",
        e.position_m, e.angle_deg, e.angle_where, e.u_mps, e.rpm, summary.counters
    );
    assert!(
        e.position_excess_m <= 0.0,
        "{name}: position beyond max({POS_TOL_MIN_M} m, {POS_TOL_FRACTION}) by {} m",
        e.position_excess_m
    );
    assert!(
        e.angle_deg <= ANGLE_TOL_DEG,
        "{name}: angle error {} deg ({})",
        e.angle_deg,
        e.angle_where
    );
    assert!(e.u_mps <= U_TOL_MPS, "{name}: u error {} m/s", e.u_mps);
    assert!(e.rpm <= RPM_TOL, "{name}: rpm error {}", e.rpm);
}

#[test]
fn straight_line_matches_reference() {
    check(ThesisRun::StraightLine, false);
}

#[test]
fn straight_line_linear_matches_reference() {
    check(ThesisRun::StraightLine, true);
}

#[test]
fn bowplane_step_matches_reference() {
    check(ThesisRun::BowplaneStep, false);
}

#[test]
fn bowplane_step_linear_matches_reference() {
    check(ThesisRun::BowplaneStep, true);
}

#[test]
fn acceleration_matches_reference() {
    check(ThesisRun::Acceleration, false);
}

#[test]
fn acceleration_linear_matches_reference() {
    check(ThesisRun::Acceleration, true);
}

#[test]
fn turning_circle_matches_reference() {
    check(ThesisRun::TurningCircle, false);
}

#[test]
fn turning_circle_linear_matches_reference() {
    check(ThesisRun::TurningCircle, true);
}

#[test]
fn sternplane_matches_reference() {
    check(ThesisRun::Sternplane, false);
}

#[test]
fn sternplane_linear_matches_reference() {
    check(ThesisRun::Sternplane, true);
}
