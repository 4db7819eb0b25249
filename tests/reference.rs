//! Verification against the reference time series of an independent implementation of MODEL.md
//! (`reference/flipper_topolino/*.csv`, copied from the shared reference set), at every common
//! 0.5 s sample, with the tolerances of the core issue: position within max(1 m, 0.5 % of the
//! distance run), angles within 0.25 deg, u within 0.01 m/s, rpm within 0.2.

use std::path::PathBuf;

use subsim::manoeuvre::thesis::{ThesisRun, thesis_run};
use subsim::physics::sample::Sample;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A reference CSV as rows of the 26 channels (trace.csv units: deg, deg/s).
fn read_reference(name: &str) -> Vec<[f64; 26]> {
    let path = root()
        .join("reference/flipper_topolino")
        .join(format!("{name}.csv"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t_s,x0_m,y0_m,z0_m,phi_deg"), "{header}");
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect()
}

/// Largest errors of one run against its reference.
#[derive(Debug, Default)]
struct Errors {
    position_excess_m: f64,
    position_m: f64,
    angle_deg: f64,
    u_mps: f64,
    rpm: f64,
    worst: String,
}

fn compare(run: &[Sample], reference: &[[f64; 26]]) -> Errors {
    assert_eq!(run.len(), reference.len(), "sample count");
    let mut e = Errors {
        position_excess_m: f64::NEG_INFINITY,
        ..Errors::default()
    };
    let mut distance = 0.0;
    let mut prev: Option<[f64; 3]> = None;
    for (s, r) in run.iter().zip(reference) {
        assert!((s.t - r[0]).abs() < 1e-9, "time grid {} vs {}", s.t, r[0]);
        let pos = [r[1], r[2], r[3]];
        if let Some(p) = prev {
            distance +=
                ((pos[0] - p[0]).powi(2) + (pos[1] - p[1]).powi(2) + (pos[2] - p[2]).powi(2))
                    .sqrt();
        }
        prev = Some(pos);
        let dp = ((s.x0 - r[1]).powi(2) + (s.y0 - r[2]).powi(2) + (s.z0 - r[3]).powi(2)).sqrt();
        let allowed = (0.005 * distance).max(1.0);
        if dp - allowed > e.position_excess_m {
            e.position_excess_m = dp - allowed;
        }
        e.position_m = e.position_m.max(dp);
        let angles = [
            (s.phi, r[4]),
            (s.theta, r[5]),
            (s.psi, r[6]),
            (s.delta[0], r[13]),
            (s.delta[1], r[14]),
            (s.delta[2], r[15]),
            (s.delta[3], r[16]),
            (s.delta_b, r[17]),
        ];
        for (k, (a, b)) in angles.into_iter().enumerate() {
            let d = (a.to_degrees() - b).abs();
            if d > e.angle_deg {
                e.angle_deg = d;
                e.worst = format!("angle channel {k} at t = {} s", s.t);
            }
        }
        e.u_mps = e.u_mps.max((s.u - r[7]).abs());
        e.rpm = e.rpm.max((s.n - r[18]).abs());
    }
    e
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
    let e = compare(&samples, &read_reference(&name));
    eprintln!(
        "{name}: max position error {:.4} m, angle {:.5} deg ({}), u {:.2e} m/s, rpm {:.2e}; {:?}",
        e.position_m, e.angle_deg, e.worst, e.u_mps, e.rpm, summary.counters
    );
    assert!(
        e.position_excess_m <= 0.0,
        "{name}: position beyond max(1 m, 0.5 %) by {} m",
        e.position_excess_m
    );
    assert!(
        e.angle_deg <= 0.25,
        "{name}: angle error {} deg ({})",
        e.angle_deg,
        e.worst
    );
    assert!(e.u_mps <= 0.01, "{name}: u error {} m/s", e.u_mps);
    assert!(e.rpm <= 0.2, "{name}: rpm error {}", e.rpm);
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
