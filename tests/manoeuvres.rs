//! Every manoeuvre kind end to end on Flipper Topolino: read from `--set` pairs or YAML, prepared,
//! simulated. Closed-loop switch times against docs/model.md Sec. 14, the open-loop kinds against the
//! thesis runs that `tests/reference.rs` checks against the reference series, the neutral level
//! flight, validity limits and the error messages a user sees.

use std::path::PathBuf;

use subsim::manoeuvre::thesis::{ThesisRun, thesis_run};
use subsim::manoeuvre::{
    Manoeuvre, ManoeuvreError, PreparedRun, RunSettings, TrimFailure, neutral_level_flight,
    start::KNOT,
};
use subsim::physics::dynamics::{Model, ModelOptions};
use subsim::physics::forces::planes::unmix;
use subsim::physics::sample::Sample;
use subsim::physics::simulate::{Outcome, RunSummary, simulate};
use subsim::physics::state::State;
use subsim::physics::vessel::{SternConfiguration, Vessel};

fn flipper() -> Vessel {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    subsim::dataset::load_vessel(&path)
        .expect("shipped vessel loads")
        .vessel
}

/// `key=value` pairs as the command line gives them.
type Pairs<'a> = &'a [(&'a str, &'a str)];

fn pairs(p: &[(&str, &str)]) -> Vec<(String, String)> {
    p.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn manoeuvre(kind: &str, p: &[(&str, &str)]) -> Manoeuvre {
    Manoeuvre::from_pairs(kind, &pairs(p)).unwrap_or_else(|e| panic!("{e}"))
}

fn prepare(v: &Vessel, kind: &str, p: &[(&str, &str)], duration_s: f64) -> PreparedRun {
    manoeuvre(kind, p)
        .prepare(v, &RunSettings::new(duration_s))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn run_prepared(v: &Vessel, mut prep: PreparedRun) -> (RunSummary, Vec<Sample>) {
    let mut samples = Vec::new();
    let summary = simulate(v, &prep.setup, prep.control.as_mut(), &mut |s| {
        samples.push(*s)
    });
    (summary, samples)
}

fn run(v: &Vessel, kind: &str, p: &[(&str, &str)], duration_s: f64) -> (RunSummary, Vec<Sample>) {
    run_prepared(v, prepare(v, kind, p, duration_s))
}

fn at(samples: &[Sample], t: f64) -> &Sample {
    samples
        .iter()
        .find(|s| (s.t - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no sample at {t} s"))
}

fn event_times(summary: &RunSummary) -> Vec<f64> {
    summary
        .switches
        .iter()
        .filter(|s| s.event)
        .map(|s| s.t)
        .collect()
}

fn assert_times(got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "switches {got:?}, want {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() < tol,
            "switch at {g} s, want {w} s (all: {got:?})"
        );
    }
}

const ZIGZAG_10_10: &[(&str, &str)] = &[
    ("speed_kn", "5"),
    ("plane", "horizontal"),
    ("deflection_deg", "10"),
    ("switch_deg", "10"),
];

#[test]
fn every_kind_runs_end_to_end() {
    let v = flipper();
    let cases: &[(&str, Pairs)] = &[
        ("straight_line", &[("speed_kn", "5")]),
        ("acceleration", &[("rpm", "100"), ("max_torque_knm", "50")]),
        (
            "turning_circle",
            &[("speed_kn", "5"), ("rudder_deg", "-20")],
        ),
        (
            "stern_plane_deflection",
            &[("speed_kn", "5"), ("stern_deg", "10")],
        ),
        (
            "step_response",
            &[
                ("speed_kn", "5"),
                ("plane", "bow"),
                ("steps", "0:10,20:-10"),
            ],
        ),
        (
            "meander",
            &[
                ("speed_kn", "5"),
                ("stern_deg", "5"),
                ("bow_deg", "-10"),
                ("trim_deg", "5"),
            ],
        ),
        ("zigzag", ZIGZAG_10_10),
        (
            "control_system_failure",
            &[
                ("speed_kn", "5"),
                ("depth_m", "100"),
                ("stern_deg", "35"),
                ("bow_deg", "-35"),
                ("counter_after_s", "11"),
                ("neutral_after_s", "40"),
            ],
        ),
        (
            "hydroplane_failure",
            &[
                ("speed_kn", "5"),
                ("depth_m", "100"),
                ("jammed_plane", "3"),
                ("jam_deg", "35"),
                ("counter_after_s", "11"),
                ("neutral_after_s", "40"),
            ],
        ),
        (
            "pull_out",
            &[("speed_kn", "10"), ("rudder_deg", "20"), ("turn_s", "30")],
        ),
        ("neutral_level_flight", &[("speed_kn", "10")]),
        ("depth_change", &[("speed_kn", "8"), ("to_depth_m", "190")]),
        ("course_change", &[("speed_kn", "8"), ("change_deg", "30")]),
    ];
    // `casualty` takes a list of events, which `--set` pairs cannot write: it is read from JSON
    let casualty = Manoeuvre::from_kind_value(
        "casualty",
        &serde_json::json!({"speed_kn": 5, "depth_m": 100, "events": [
            {"name": "jam", "at_s": 0, "jam": {"plane": 3, "deg": 35}},
            {"after": "jam", "delay_s": 11, "stern_deg": -35},
            {"when": "depth_change_m > 5", "blow": ["fwd"]}
        ]}),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut kinds: Vec<&str> = cases.iter().map(|(k, _)| *k).collect();
    kinds.push("casualty");
    assert_eq!(kinds, Manoeuvre::KINDS, "every kind has a case");
    let runs = cases
        .iter()
        .map(|(kind, p)| (*kind, run(&v, kind, p, 60.0)))
        .chain(std::iter::once((
            "casualty",
            run_prepared(
                &v,
                casualty
                    .prepare(&v, &RunSettings::new(60.0))
                    .unwrap_or_else(|e| panic!("{e}")),
            ),
        )));
    for (kind, (summary, samples)) in runs {
        assert_eq!(summary.outcome, Outcome::Completed, "{kind}");
        assert_eq!(samples.len(), 121, "{kind}");
        assert!(
            samples.iter().all(|s| s.z0.is_finite() && s.u.is_finite()),
            "{kind}"
        );
    }
}

/// The open-loop kinds with the thesis inputs give the thesis runs of `tests/reference.rs`
/// sample for sample.
#[test]
fn open_loop_kinds_reproduce_the_thesis_runs() {
    let v = flipper();
    let cases: [(ThesisRun, &str, Pairs); 5] = [
        (
            ThesisRun::StraightLine,
            "straight_line",
            &[("speed_kn", "5")],
        ),
        (
            ThesisRun::BowplaneStep,
            "step_response",
            &[
                ("speed_kn", "5"),
                ("plane", "bow"),
                ("steps", "0:10,100:5,200:-5,300:-10"),
            ],
        ),
        (
            ThesisRun::Acceleration,
            "acceleration",
            &[
                ("rpm", "100"),
                ("max_rpm_rate", "25"),
                ("max_torque_knm", "50"),
            ],
        ),
        (
            ThesisRun::TurningCircle,
            "turning_circle",
            &[("speed_kn", "5"), ("rudder_deg", "-20")],
        ),
        (
            ThesisRun::Sternplane,
            "stern_plane_deflection",
            &[("speed_kn", "5"), ("stern_deg", "10")],
        ),
    ];
    for (thesis, kind, p) in cases {
        let mut want = Vec::new();
        thesis_run(&v, thesis, false, &mut |s| want.push(*s));
        let (summary, got) = run(&v, kind, p, thesis.duration());
        assert_eq!(summary.outcome, Outcome::Completed);
        assert_eq!(got.len(), want.len(), "{kind}");
        for (g, w) in got.iter().zip(&want) {
            let worst = [
                g.x0 - w.x0,
                g.y0 - w.y0,
                g.z0 - w.z0,
                g.psi - w.psi,
                g.theta - w.theta,
                g.u - w.u,
                g.n - w.n,
                g.delta_b - w.delta_b,
                g.ds - w.ds,
                g.dr - w.dr,
            ]
            .iter()
            .fold(0.0f64, |m, d| m.max(d.abs()));
            assert!(worst < 1e-9, "{kind} at t = {}: differs by {worst}", g.t);
        }
    }
}

#[test]
fn horizontal_zigzag_switches_at_the_reference_times() {
    let v = flipper();
    let (summary, samples) = run(&v, "zigzag", ZIGZAG_10_10, 400.0);
    // docs/model.md Sec. 14 zigzag_horizontal. Measured: 21.6084, 80.7267, 151.0238, 224.0465,
    // 297.9024, 371.8643 s.
    let want = [21.61, 80.73, 151.02, 224.05, 297.90, 371.86];
    assert_times(&event_times(&summary), &want, 0.05);
    // +10 deg first: the boat turns to port, the first switch is at psi = -10 deg.
    assert!(at(&samples, 20.0).psi < 0.0);
    assert!((at(&samples, 20.0).dr.to_degrees() - 10.0).abs() < 1e-6);
    assert!((at(&samples, 40.0).dr.to_degrees() + 10.0).abs() < 1e-6);

    // The heading change is measured from the start heading: the same switches heading east,
    // to the integration accuracy (x0 and y0 differ, so the step sizes do; measured up to
    // 1.2e-4 s; docs/model.md Sec. 13.1 gives 1 ms as the scale of tolerance effects on event times).
    let mut east = ZIGZAG_10_10.to_vec();
    east.push(("heading_deg", "90"));
    let (summary_east, _) = run(&v, "zigzag", &east, 400.0);
    assert_times(&event_times(&summary_east), &event_times(&summary), 1e-3);
}

#[test]
fn vertical_zigzag_switches_at_the_reference_times() {
    let v = flipper();
    let p = [
        ("speed_kn", "5"),
        ("plane", "vertical"),
        ("deflection_deg", "5"),
        ("switch_deg", "5"),
    ];
    let (summary, samples) = run(&v, "zigzag", &p, 200.0);
    // docs/model.md Sec. 14 zigzag_vertical. Measured: 26.2941, 66.1746, 107.6725, 150.4599,
    // 192.1192 s.
    let want = [26.29, 66.17, 107.67, 150.46, 192.12];
    assert_times(&event_times(&summary), &want, 0.05);
    assert!(at(&samples, 25.0).theta < 0.0, "+ds pitches the bow down");
}

#[test]
fn zigzag_executes_limit_holds_the_last_command() {
    let v = flipper();
    let mut p = ZIGZAG_10_10.to_vec();
    p.push(("executes", "3"));
    let (summary, samples) = run(&v, "zigzag", &p, 400.0);
    // Three executes: +10 at 0, -10 at the first crossing, +10 at the second; then held.
    assert_times(&event_times(&summary), &[21.61, 80.73], 0.05);
    let end = samples.last().unwrap();
    assert!((end.dr.to_degrees() - 10.0).abs() < 1e-6);
    // Held at +10 deg the boat keeps turning to port far past the -10 deg switch heading.
    assert!(
        end.psi.to_degrees() < -100.0,
        "psi {}",
        end.psi.to_degrees()
    );

    let mut once = ZIGZAG_10_10.to_vec();
    once.push(("executes", "1"));
    let (summary, _) = run(&v, "zigzag", &once, 100.0);
    assert!(summary.switches.is_empty());
}

#[test]
fn depth_zigzag_switches_when_the_depth_change_reaches_switch_m() {
    let v = flipper();
    let p = [
        ("speed_kn", "8"),
        ("plane", "vertical"),
        ("switch_on", "depth"),
        ("deflection_deg", "10"),
        ("switch_m", "5"),
    ];
    let (summary, samples) = run(&v, "zigzag", &p, 300.0);
    let times = event_times(&summary);
    assert!(times.len() >= 3, "{times:?}");
    for (i, t) in times.iter().enumerate() {
        // Depth at the switch, interpolated between the samples around it.
        let k = samples.iter().position(|s| s.t > *t).unwrap();
        let (a, b) = (&samples[k - 1], &samples[k]);
        let z = a.z0 + (b.z0 - a.z0) * (t - a.t) / (b.t - a.t);
        // +ds dives first: +5 m, then -5 m, ...
        let want = if i % 2 == 0 { 205.0 } else { 195.0 };
        assert!((z - want).abs() < 0.01, "switch {i} at {t} s: z0 {z}");
    }
}

#[test]
fn meander_resets_the_planes_once_at_the_reference_time() {
    let v = flipper();
    let p = [
        ("speed_kn", "5"),
        ("stern_deg", "5"),
        ("bow_deg", "-10"),
        ("trim_deg", "5"),
    ];
    let (summary, samples) = run(&v, "meander", &p, 200.0);
    // docs/model.md Sec. 14: t = 23.28 s. Measured: 23.2791 s.
    assert_times(&event_times(&summary), &[23.279], 0.005);
    let before = at(&samples, 23.0);
    assert!(before.theta.to_degrees() < -4.5 && before.theta.to_degrees() > -5.0);
    let after = at(&samples, 30.0);
    assert!(after.ds.abs() < 1e-6 && after.delta_b.abs() < 1e-6);
}

#[test]
fn control_system_failure_commands_in_sequence() {
    let v = flipper();
    let p = [
        ("speed_kn", "5"),
        ("depth_m", "100"),
        ("stern_deg", "35"),
        ("bow_deg", "-35"),
        ("counter_after_s", "11"),
        ("neutral_after_s", "40"),
    ];
    let prep = prepare(&v, "control_system_failure", &p, 200.0);
    assert_eq!(prep.metric_hints.scheduled_times_s, vec![11.0, 40.0]);
    let (summary, samples) = run_prepared(&v, prep);
    let scheduled: Vec<f64> = summary.switches.iter().map(|s| s.t).collect();
    assert_eq!(scheduled, vec![11.0, 40.0]);
    assert!(summary.switches.iter().all(|s| !s.event));
    let deg = |s: &Sample| (s.ds.to_degrees(), s.dr.to_degrees(), s.delta_b.to_degrees());
    let close = |(a, b, c): (f64, f64, f64), (x, y, z): (f64, f64, f64)| {
        (a - x).abs() < 0.01 && (b - y).abs() < 0.01 && (c - z).abs() < 0.01
    };
    // Planes move at 7 deg/s: jammed by ~5 s, countered by ~21 s, neutral by ~45 s.
    assert!(close(deg(at(&samples, 10.5)), (35.0, 0.0, -35.0)));
    assert!(close(deg(at(&samples, 30.0)), (-35.0, 0.0, 35.0)));
    assert!(close(deg(at(&samples, 60.0)), (0.0, 0.0, 0.0)));
    // The jam pitches the bow down and dives the boat; the counter manoeuvre brings it back
    // up. Measured: deepest 107.6 m near 40 s, then up to 84.6 m near 115 s.
    let deepest = samples.iter().map(|s| s.z0).fold(f64::MIN, f64::max);
    let highest = samples.iter().map(|s| s.z0).fold(f64::MAX, f64::min);
    assert!(at(&samples, 20.0).theta.to_degrees() < -10.0);
    assert!(deepest > 105.0 && highest < 90.0, "{deepest} .. {highest}");
}

#[test]
fn hydroplane_failure_commands_in_sequence() {
    let v = flipper();
    let p = [
        ("speed_kn", "5"),
        ("depth_m", "100"),
        ("jammed_plane", "3"),
        ("jam_deg", "35"),
        ("counter_after_s", "11"),
        ("neutral_after_s", "40"),
    ];
    let (summary, samples) = run(&v, "hydroplane_failure", &p, 200.0);
    let scheduled: Vec<f64> = summary.switches.iter().map(|s| s.t).collect();
    assert_eq!(scheduled, vec![11.0, 40.0]);
    let planes = |t: f64| at(&samples, t).delta.map(f64::to_degrees);
    let close = |a: [f64; 4], b: [f64; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.01);
    assert!(
        close(planes(10.5), [0.0, 0.0, 35.0, 0.0]),
        "{:?}",
        planes(10.5)
    );
    assert!(
        close(planes(30.0), [-35.0, -35.0, 35.0, -35.0]),
        "{:?}",
        planes(30.0)
    );
    assert!(close(planes(60.0), [0.0; 4]), "{:?}", planes(60.0));
    assert!(samples.iter().all(|s| s.delta_b == 0.0));
}

#[test]
fn pull_out_returns_the_rudder_amidships_at_turn_s() {
    let v = flipper();
    let p = [("speed_kn", "10"), ("rudder_deg", "-20"), ("turn_s", "60")];
    let (summary, samples) = run(&v, "pull_out", &p, 200.0);
    let times: Vec<f64> = summary.switches.iter().map(|s| s.t).collect();
    assert_eq!(times, vec![60.0]);
    assert!((at(&samples, 59.5).dr.to_degrees() + 20.0).abs() < 1e-6);
    assert!(at(&samples, 70.0).dr.to_degrees().abs() < 1e-4);
    // Measured: r = 2.37 deg/s at 60 s, 0.96 at 80 s, 0.48 at 200 s (the residual rate of a
    // boat that is slightly unstable in yaw).
    let r = |t: f64| at(&samples, t).r;
    assert!(r(60.0) > 0.0, "negative rudder turns to starboard");
    assert!(r(200.0) > 0.0 && r(200.0) < r(80.0) && r(80.0) < 0.5 * r(60.0));
}

#[test]
fn port_and_starboard_turning_circles_mirror_each_other() {
    let v = flipper();
    let turn = |rudder: &str| {
        let (summary, samples) = run(
            &v,
            "turning_circle",
            &[("speed_kn", "5"), ("rudder_deg", rudder)],
            300.0,
        );
        assert_eq!(summary.outcome, Outcome::Completed);
        let y: Vec<f64> = samples.iter().map(|s| s.y0).collect();
        let (lo, hi) = y
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        (samples.last().unwrap().psi.to_degrees(), lo, hi)
    };
    let (psi_s, lo_s, hi_s) = turn("-20");
    let (psi_p, lo_p, hi_p) = turn("20");
    // Negative rudder: starboard turn, psi grows and the boat moves to +y0 (docs/model.md Sec. 1.3).
    assert!(
        psi_s > 180.0 && lo_s > -1.0,
        "starboard: psi {psi_s}, y0 {lo_s}..{hi_s}"
    );
    assert!(
        psi_p < -180.0 && hi_p < 1.0,
        "port: psi {psi_p}, y0 {lo_p}..{hi_p}"
    );
    // The propeller torque and the offset terms break the symmetry only slightly.
    // Measured: y0 max 153.99 m (starboard) and min -154.24 m (port); psi(300 s) 363.49 and
    // -363.03 deg.
    let rel = (hi_s + lo_p).abs() / hi_s;
    assert!(rel < 0.02, "diameters {hi_s} vs {}", -lo_p);
    assert!((psi_s + psi_p).abs() / psi_s < 0.02, "{psi_s} vs {psi_p}");
}

#[test]
fn neutral_level_flight_balances_the_forces() {
    let v = flipper();
    for kn in [5.0, 10.0, 16.0, 20.0] {
        let u = kn * KNOT;
        let trim = neutral_level_flight(&v, u, 0.0, ModelOptions::default()).unwrap();
        assert!(trim.residual < 1e-6, "{kn} kn: {trim:?}");
        let s = State {
            u,
            w: trim.w_mps,
            theta: trim.theta_rad,
            phi: trim.phi_rad,
            delta: unmix(SternConfiguration::Cross, 0.0, trim.ds_rad),
            n: trim.rpm,
            z0: 200.0,
            ..State::default()
        };
        let y = s.to_vector();
        let model = Model::new(&v, ModelOptions::default(), Default::default(), &y);
        let f = model.forces(0.0, &s).total();
        for (i, name) in ["X", "Y", "Z", "K", "M", "N"].iter().enumerate() {
            assert!(f[i].abs() < 1e-3, "{kn} kn: {name} = {}", f[i]);
        }
        let z0_dot = -u * s.theta.sin() + s.w * s.theta.cos() * s.phi.cos();
        assert!(z0_dot.abs() < 1e-9);
        assert!(
            (trim.rpm - v.rpm_for_speed(u)).abs() < 0.1,
            "{kn} kn: {trim:?}"
        );
    }
}

#[test]
fn a_run_started_from_the_trim_holds_depth() {
    let v = flipper();
    let depth_change = |trim: &str| {
        let (summary, samples) = run(
            &v,
            "straight_line",
            &[("speed_kn", "16"), ("start_trim", trim)],
            300.0,
        );
        assert_eq!(summary.outcome, Outcome::Completed);
        samples
            .iter()
            .map(|s| s.z0 - 200.0)
            .fold(0.0f64, |m, d| if d.abs() > m.abs() { d } else { m })
    };
    let neutral = depth_change("neutral");
    let zero = depth_change("zero");
    // Measured: |dz| < 1e-9 m from the trim; the zero-plane start dives 115.9 m.
    assert!(neutral.abs() < 0.5, "from the trim: {neutral} m");
    assert!(zero > 100.0, "from zero planes: {zero} m");

    let (_, samples) = run(&v, "neutral_level_flight", &[("speed_kn", "16")], 300.0);
    assert!(samples.iter().all(|s| (s.z0 - 200.0).abs() < 0.5));
}

#[test]
fn start_trim_neutral_adds_the_ordered_deflections_to_the_trim() {
    let v = flipper();
    let p = [
        ("speed_kn", "10"),
        ("rudder_deg", "-20"),
        ("start_trim", "neutral"),
    ];
    let prep = prepare(&v, "turning_circle", &p, 10.0);
    let trim = prep.trim.expect("the trim is reported");
    let start = State::from_vector(&prep.setup.initial);
    assert_eq!(start.theta, trim.theta_rad);
    assert_eq!(start.w, trim.w_mps);
    assert_eq!(start.n, trim.rpm);
    assert_eq!(
        start.delta,
        unmix(SternConfiguration::Cross, 0.0, trim.ds_rad)
    );
    let c = prep.control.commands();
    assert_eq!(
        c.delta,
        unmix(SternConfiguration::Cross, -20f64.to_radians(), trim.ds_rad)
    );
    assert_eq!(c.n, trim.rpm);
    assert_eq!(prep.metric_hints.start_pitch_rad, trim.theta_rad);

    // Failure jam angles are absolute.
    let p = [
        ("speed_kn", "10"),
        ("stern_deg", "20"),
        ("bow_deg", "0"),
        ("counter_after_s", "10"),
        ("neutral_after_s", "20"),
        ("start_trim", "neutral"),
    ];
    let prep = prepare(&v, "control_system_failure", &p, 10.0);
    let c = prep.control.commands();
    assert_eq!(
        c.delta,
        unmix(SternConfiguration::Cross, 0.0, 20f64.to_radians())
    );
}

#[test]
fn no_trim_is_a_typed_error() {
    let v = flipper();
    // 0.5 % heavier than buoyant: at 2 kn the stern planes cannot carry the weight.
    let mut d = v.data.clone();
    d.weight *= 1.005;
    let heavy = Vessel::new(d).unwrap();
    let e = neutral_level_flight(&heavy, 2.0 * KNOT, 0.0, ModelOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            ManoeuvreError::NoTrim {
                reason: TrimFailure::PlaneLimit { .. },
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("beyond the limit of 35.00 deg"),
        "{e}"
    );

    let m = manoeuvre("neutral_level_flight", &[("speed_kn", "2")]);
    let e = m.prepare(&heavy, &RunSettings::new(10.0)).unwrap_err();
    assert!(matches!(e, ManoeuvreError::NoTrim { .. }), "{e:?}");

    // At rest there is no trim.
    let m = manoeuvre("acceleration", &[("rpm", "100"), ("start_trim", "neutral")]);
    let e = m.prepare(&v, &RunSettings::new(10.0)).unwrap_err();
    assert!(
        matches!(
            e,
            ManoeuvreError::NoTrim {
                reason: TrimFailure::NoSpeed,
                ..
            }
        ),
        "{e:?}"
    );

    // Faster than the shaft can drive the boat.
    let e = neutral_level_flight(&v, 26.0 * KNOT, 0.0, ModelOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            ManoeuvreError::NoTrim {
                reason: TrimFailure::RpmLimit { .. },
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn a_rising_manoeuvre_started_shallow_surfaces() {
    let v = flipper();
    let p = [("speed_kn", "5"), ("depth_m", "15"), ("stern_deg", "-10")];
    let (summary, samples) = run(&v, "stern_plane_deflection", &p, 200.0);
    let Outcome::Surfaced { t } = summary.outcome else {
        panic!("{:?}", summary.outcome);
    };
    assert!(t < 200.0 && (samples.last().unwrap().z0 - 10.0).abs() < 1e-3);

    let p = [
        ("speed_kn", "5"),
        ("stern_deg", "10"),
        ("depth_limit_m", "220"),
    ];
    let (summary, _) = run(&v, "stern_plane_deflection", &p, 200.0);
    assert!(
        matches!(summary.outcome, Outcome::DepthLimit { .. }),
        "{:?}",
        summary.outcome
    );
}

#[test]
fn from_pairs_errors_name_the_key() {
    let err = |kind: &str, p: &[(&str, &str)]| Manoeuvre::from_pairs(kind, &pairs(p)).unwrap_err();

    let e = err("turning_circle", &[("speed_kn", "5"), ("rudder_dg", "-20")]);
    assert!(
        matches!(&e, ManoeuvreError::UnknownKey { key, suggestion: Some("rudder_deg"), .. } if key == "rudder_dg"),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with(
            "turning_circle: rudder_dg: unknown key (did you mean `rudder_deg`?), valid keys are `speed_kn`, `rudder_deg`, `depth_m`"
        ),
        "{text}"
    );

    let e = err(
        "turning_circle",
        &[("speed_kn", "fast"), ("rudder_deg", "-20")],
    );
    assert_eq!(
        e.to_string(),
        "turning_circle: speed_kn: expected a finite number, found `fast`"
    );

    let e = err("turning_circle", &[("speed_kn", "5")]);
    assert_eq!(
        e,
        ManoeuvreError::MissingKey {
            kind: "turning_circle",
            key: "rudder_deg".into()
        }
    );
    assert_eq!(
        e.to_string(),
        "turning_circle: rudder_deg: required key missing"
    );

    let e = err("zigzag", &[("speed_kn", "5"), ("plane", "sideways")]);
    assert!(
        e.to_string()
            .starts_with("zigzag: plane: unknown variant `sideways`"),
        "{e}"
    );

    let e = err("zig_zag", &[]);
    assert!(
        e.to_string()
            .starts_with("unknown manoeuvre kind `zig_zag` (did you mean `zigzag`?)"),
        "{e}"
    );

    let e = err(
        "step_response",
        &[("speed_kn", "5"), ("plane", "bow"), ("steps", "0:10,100")],
    );
    assert!(
        e.to_string()
            .starts_with("step_response: steps: invalid length 1"),
        "{e}"
    );
}

#[test]
fn prepare_errors_name_the_key() {
    let v = flipper();
    let err = |kind: &str, p: &[(&str, &str)]| {
        manoeuvre(kind, p)
            .prepare(&v, &RunSettings::new(100.0))
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err("turning_circle", &[("speed_kn", "5"), ("rudder_deg", "40")]),
        "turning_circle: rudder_deg: 40 deg is beyond the plane limit of +-35 deg (delta_max_deg)"
    );
    assert_eq!(
        err("straight_line", &[("speed_kn", "5"), ("depth_m", "8")]),
        "straight_line: depth_m: 8 m is not below surface_limit_m (10 m)"
    );
    assert_eq!(
        err(
            "zigzag",
            &[
                ("speed_kn", "5"),
                ("plane", "horizontal"),
                ("deflection_deg", "10")
            ]
        ),
        "zigzag: switch_deg: required key missing"
    );
    assert_eq!(
        err(
            "straight_line",
            &[
                ("speed_kn", "5"),
                ("start_trim", "neutral"),
                ("initial_rpm", "50")
            ]
        ),
        "straight_line: initial_rpm: cannot be given with start_trim: neutral (the trim solves the rpm)"
    );
    assert_eq!(
        err(
            "step_response",
            &[
                ("speed_kn", "5"),
                ("plane", "rudder"),
                ("steps", "0:5,0:10")
            ]
        ),
        "step_response: steps[1]: time 0 s is not after the previous step's 0 s"
    );
    let e = manoeuvre("straight_line", &[("speed_kn", "5")])
        .prepare(&v, &RunSettings::new(0.0))
        .unwrap_err();
    assert!(matches!(e, ManoeuvreError::Settings { .. }), "{e:?}");
}

/// Campaign YAML: `{kind: {keys}}` through serde, and a kind beside its keys through
/// `from_kind_value`, give the same manoeuvre as the command line.
#[test]
fn yaml_and_command_line_give_the_same_manoeuvre() {
    let from_cli = manoeuvre("zigzag", ZIGZAG_10_10);
    let yaml =
        "zigzag:\n  speed_kn: 5\n  plane: horizontal\n  deflection_deg: 10\n  switch_deg: 10\n";
    let from_yaml: Manoeuvre = serde_saphyr::from_str(yaml).unwrap();
    assert_eq!(from_yaml, from_cli);
    let value = serde_json::json!({
        "speed_kn": 5, "plane": "horizontal", "deflection_deg": 10, "switch_deg": 10
    });
    assert_eq!(
        Manoeuvre::from_kind_value("zigzag", &value).unwrap(),
        from_cli
    );

    let bad = serde_json::json!({"speed_kn": 5, "rudder_dg": 1});
    let e = Manoeuvre::from_kind_value("turning_circle", &bad).unwrap_err();
    assert!(e.to_string().contains("unknown field `rudder_dg`"), "{e}");

    // Every kind survives a round trip through its serialized form.
    let all = [
        manoeuvre(
            "step_response",
            &[("speed_kn", "5"), ("plane", "stern"), ("steps", "0:1,5:2")],
        ),
        manoeuvre("acceleration", &[("rpm", "80")]),
        from_cli,
    ];
    for m in all {
        let json = serde_json::to_value(&m).unwrap();
        let back: Manoeuvre = serde_json::from_value(json.clone()).unwrap();
        assert_eq!(back, m);
        assert_eq!(json.as_object().unwrap().keys().next().unwrap(), m.kind());
    }
}
