//! The autopilots against the targets of the control issue, run through the campaign path
//! (kind keys -> prepare -> simulate -> metrics): depth held in turning circles and zig-zags,
//! 50 m depth changes, a 90 deg course change. Cases the autopilot does not meet today are named
//! in the README (Autopilots) and left out here rather than given looser limits.

use std::path::Path;

use serde_json::json;
use subsim::campaign::evaluate::case_metrics;
use subsim::manoeuvre::{Manoeuvre, ManoeuvreError, RunSettings};
use subsim::metrics::Metrics;
use subsim::physics::simulate::{Outcome, simulate};
use subsim::physics::vessel::Vessel;

fn flipper() -> Vessel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    subsim::dataset::load_vessel(&path).expect("vessel").vessel
}

fn run(v: &Vessel, kind: &str, keys: serde_json::Value, duration: f64) -> Metrics {
    let m = Manoeuvre::from_kind_value(kind, &keys).unwrap_or_else(|e| panic!("{kind}: {e}"));
    let mut p = m
        .prepare(v, &RunSettings::new(duration))
        .unwrap_or_else(|e| panic!("{kind} {keys}: {e}"));
    assert!(p.autopilot.is_some(), "{kind} {keys}: steered");
    let mut samples = Vec::new();
    let summary = simulate(v, &p.setup, p.control.as_mut(), &mut |s| samples.push(*s));
    assert_eq!(summary.outcome, Outcome::Completed, "{kind} {keys}");
    // the autopilot never restarts the integrator: only the manoeuvre's own switches remain
    // (a zig-zag's executes; none for the others)
    assert!(
        kind == "zigzag" || summary.switches.is_empty(),
        "{kind}: {:?}",
        summary.switches
    );
    case_metrics(v.length(), &p.metric_hints, &samples, &summary)
}

fn value(m: &Metrics, name: &str) -> f64 {
    m.number(name)
        .unwrap_or_else(|| panic!("{name} missing or not reached"))
}

#[test]
fn turning_circles_at_ordered_depth_hold_it_within_3_m() {
    let v = flipper();
    let mut cases: Vec<(f64, f64)> = Vec::new();
    for kn in [4.0, 8.0, 12.0, 16.0] {
        for dr in [-35.0, -20.0, -10.0, 10.0, 20.0, 35.0] {
            cases.push((kn, dr));
        }
    }
    for (kn, dr) in cases {
        let keys = json!({"speed_kn": kn, "rudder_deg": dr, "depth_m": 150, "start_trim": "neutral",
                          "control": {"depth": "hold", "depth_reserve_deg": 7}});
        let m = run(&v, "turning_circle", keys, 600.0);
        let err = value(&m, "max_depth_error_m");
        let sat = value(&m, "plane_saturation_pct");
        assert!(err <= 3.0, "{kn} kn {dr} deg: depth error {err} m");
        assert!(sat <= 20.0, "{kn} kn {dr} deg: saturation {sat} %");
    }
}

/// With the default reserve of 0 the manoeuvre's rudder keeps priority in full: the 16 kn,
/// 35 deg turn then runs with the whole x-stern travel on the rudder and the bow planes alone
/// lose more than 3 m (the reason campaigns/nightly.yaml sets `depth_reserve_deg: 7`).
#[test]
fn without_a_depth_reserve_full_rudder_leaves_the_depth_to_the_bow_planes() {
    let v = flipper();
    let strict = json!({"speed_kn": 16, "rudder_deg": 35, "depth_m": 150, "start_trim": "neutral",
                        "control": {"depth": "hold"}});
    let reserved = json!({"speed_kn": 16, "rudder_deg": 35, "depth_m": 150,
                          "start_trim": "neutral",
                          "control": {"depth": "hold", "depth_reserve_deg": 7}});
    let e_strict = value(
        &run(&v, "turning_circle", strict, 600.0),
        "max_depth_error_m",
    );
    let e_reserved = value(
        &run(&v, "turning_circle", reserved, 600.0),
        "max_depth_error_m",
    );
    assert!(
        e_strict > 3.0 && e_reserved < 3.0,
        "{e_strict} m, {e_reserved} m"
    );
}

#[test]
fn horizontal_zigzags_at_ordered_depth_hold_it_within_3_m() {
    let v = flipper();
    for d in [10.0, 20.0] {
        for kn in [4.0, 8.0, 12.0] {
            let keys = json!({"speed_kn": kn, "plane": "horizontal", "deflection_deg": d,
                              "switch_deg": d, "executes": 5, "depth_m": 150,
                              "start_trim": "neutral",
                              "control": {"depth": "hold", "depth_reserve_deg": 7}});
            let m = run(&v, "zigzag", keys, 600.0);
            assert!(value(&m, "max_depth_error_m") <= 3.0, "{d}/{d} at {kn} kn");
            assert!(
                value(&m, "plane_saturation_pct") <= 20.0,
                "{d}/{d} at {kn} kn"
            );
        }
    }
}

#[test]
fn fifty_metre_depth_changes_settle_without_overshoot() {
    let v = flipper();
    let cases = [
        (4.0, 100.0),
        (4.0, 200.0),
        (8.0, 100.0),
        (8.0, 200.0),
        (12.0, 100.0),
        (12.0, 200.0),
    ];
    for (kn, to) in cases {
        let keys =
            json!({"speed_kn": kn, "depth_m": 150, "to_depth_m": to, "start_trim": "neutral"});
        let m = run(&v, "depth_change", keys, 400.0);
        let at = format!("{kn} kn to {to} m");
        assert!(value(&m, "depth_overshoot_m") <= 2.0, "{at}: {m:?}");
        assert!(value(&m, "max_abs_theta_deg") <= 11.0, "{at}: {m:?}");
        assert!(value(&m, "settling_time_s") <= 300.0, "{at}: {m:?}");
        assert!(
            m.get("max_depth_error_m").is_none(),
            "{at}: not defined for a depth change"
        );
    }
}

#[test]
fn a_90_degree_course_change_overshoots_less_than_5_degrees() {
    let v = flipper();
    for (kn, change) in [(8.0, 90.0), (8.0, -90.0), (4.0, 90.0), (12.0, 90.0)] {
        let keys =
            json!({"speed_kn": kn, "change_deg": change, "depth_m": 150, "start_trim": "neutral"});
        let m = run(&v, "course_change", keys, 400.0);
        assert!(
            value(&m, "heading_overshoot_deg") <= 5.0,
            "{kn} kn {change} deg: {m:?}"
        );
        assert!(
            value(&m, "max_depth_error_m") <= 3.0,
            "{kn} kn {change} deg"
        );
        assert!(
            value(&m, "settling_time_s") <= 300.0,
            "{kn} kn {change} deg"
        );
    }
}

#[test]
fn control_is_refused_where_the_definition_leaves_no_mode_free() {
    let v = flipper();
    let prepare = |kind: &str, keys: serde_json::Value| -> Result<(), ManoeuvreError> {
        Manoeuvre::from_kind_value(kind, &keys)?
            .prepare(&v, &RunSettings::new(10.0))
            .map(|_| ())
    };
    let on = json!({"depth": "hold"});
    let e = prepare(
        "meander",
        json!({"speed_kn": 5, "stern_deg": 5, "bow_deg": -10,
                                        "trim_deg": 5, "control": on}),
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("control") && e.to_string().contains("open-loop"),
        "{e}"
    );
    // a turning circle drives the rudder: no heading autopilot
    let e = prepare(
        "turning_circle",
        json!({"speed_kn": 5, "rudder_deg": 20,
                                              "control": {"heading": "hold"}}),
    )
    .unwrap_err();
    assert!(e.to_string().contains("rudder"), "{e}");
    // the closed-loop kinds refuse `control: off`
    let e = prepare(
        "depth_change",
        json!({"speed_kn": 5, "to_depth_m": 100, "control": "off"}),
    )
    .unwrap_err();
    assert!(e.to_string().contains("closed loop"), "{e}");
    // `control: off` keeps an open-loop kind open loop
    prepare(
        "turning_circle",
        json!({"speed_kn": 5, "rudder_deg": 20, "control": "off"}),
    )
    .unwrap();
}

/// The gains used are recorded and the stern planes keep to pitch (no depth terms).
#[test]
fn the_prepared_run_records_its_gains() {
    let v = flipper();
    let m = Manoeuvre::from_kind_value(
        "turning_circle",
        &json!({"speed_kn": 8, "rudder_deg": 20, "control": {"depth": 120}}),
    )
    .unwrap();
    let p = m.prepare(&v, &RunSettings::new(10.0)).unwrap();
    let a = p.autopilot.expect("autopilot");
    assert_eq!(a.ordered_depth_m, Some(120.0));
    assert_eq!(a.gains.method, "lqr");
    assert_eq!(a.gains.stern[3], 0.0);
    assert!(a.gains.bow[3] != 0.0);
}
