use std::path::PathBuf;

use serde_json::{Value, json};

use crate::manoeuvre::{Manoeuvre, ManoeuvreError, RunSettings};
use crate::physics::forces::planes::unmix;
use crate::physics::sample::Sample;
use crate::physics::simulate::RunSummary;
use crate::physics::vessel::Vessel;

fn flipper() -> Vessel {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    crate::dataset::load_vessel(&path)
        .expect("shipped vessel loads")
        .vessel
}

fn manoeuvre(kind: &str, keys: Value) -> Manoeuvre {
    Manoeuvre::from_kind_value(kind, &keys).unwrap_or_else(|e| panic!("{e}"))
}

fn run(v: &Vessel, m: &Manoeuvre, duration_s: f64) -> (RunSummary, Vec<Sample>) {
    let mut samples = Vec::new();
    let finished = m
        .prepare_and_run(v, &RunSettings::new(duration_s), &mut |s| samples.push(*s))
        .unwrap_or_else(|e| panic!("{e}"));
    (finished.summary, samples)
}

fn prepare_err(v: &Vessel, events: Value) -> String {
    let m = manoeuvre(
        "casualty",
        json!({"speed_kn": 5, "depth_m": 100, "events": events}),
    );
    match m.prepare(v, &RunSettings::new(10.0)) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("prepared"),
    }
}

fn assert_same_trace(a: &(RunSummary, Vec<Sample>), b: &(RunSummary, Vec<Sample>)) {
    assert_eq!(a.0.outcome, b.0.outcome);
    assert_eq!(a.0.switches, b.0.switches);
    assert_eq!(a.1.len(), b.1.len());
    for (x, y) in a.1.iter().zip(&b.1) {
        assert_eq!(x, y, "at t = {}", x.t);
    }
}

#[test]
fn a_script_of_the_hydroplane_failure_gives_its_trace() {
    let v = flipper();
    let thesis = manoeuvre(
        "hydroplane_failure",
        json!({"speed_kn": 5, "depth_m": 100, "jammed_plane": 3, "jam_deg": 35,
               "counter_after_s": 11, "neutral_after_s": 40}),
    );
    let script = manoeuvre(
        "casualty",
        json!({"speed_kn": 5, "depth_m": 100, "events": [
            {"name": "jam", "at_s": 0, "plane3_deg": 35},
            {"name": "counter", "after": "jam", "delay_s": 11,
             "plane1_deg": -35, "plane2_deg": -35, "plane3_deg": 35, "plane4_deg": -35},
            {"at_s": 40, "plane1_deg": 0, "plane2_deg": 0, "plane3_deg": 0, "plane4_deg": 0,
             "bow_deg": 0}
        ]}),
    );
    let a = run(&v, &thesis, 120.0);
    let b = run(&v, &script, 120.0);
    assert_eq!(b.0.switches.len(), 2);
    assert_same_trace(&a, &b);
    let hints = |m: &Manoeuvre| {
        m.prepare(&v, &RunSettings::new(120.0))
            .unwrap()
            .metric_hints
            .scheduled_times_s
    };
    assert_eq!(hints(&script), hints(&thesis));
}

#[test]
fn a_script_of_the_control_system_failure_gives_its_trace() {
    let v = flipper();
    let thesis = manoeuvre(
        "control_system_failure",
        json!({"speed_kn": 5, "depth_m": 100, "stern_deg": 35, "bow_deg": -35,
               "counter_after_s": 11, "neutral_after_s": 40}),
    );
    let script = manoeuvre(
        "casualty",
        json!({"speed_kn": 5, "depth_m": 100, "events": [
            {"at_s": 0, "rudder_deg": 0, "stern_deg": 35, "bow_deg": -35},
            {"at_s": 11, "rudder_deg": 0, "stern_deg": -35, "bow_deg": 35},
            {"at_s": 40, "rudder_deg": 0, "stern_deg": 0, "bow_deg": 0}
        ]}),
    );
    assert_same_trace(&run(&v, &thesis, 100.0), &run(&v, &script, 100.0));
}

#[test]
fn a_jammed_plane_ignores_later_commands() {
    let v = flipper();
    let script = manoeuvre(
        "casualty",
        json!({"speed_kn": 5, "depth_m": 100, "events": [
            {"at_s": 0, "jam": {"plane": 2, "deg": 20}},
            {"at_s": 5, "jam": {"plane": "bow", "deg": -10}},
            {"at_s": 10, "rudder_deg": 0, "stern_deg": -10, "bow_deg": 10}
        ]}),
    );
    let (_, s) = run(&v, &script, 40.0);
    let last = s.last().unwrap();
    assert!((last.delta[1].to_degrees() - 20.0).abs() < 1e-6, "{last:?}");
    assert!((last.delta_b.to_degrees() + 10.0).abs() < 1e-6);
    // the other stern planes follow the stern command
    let config = v.data.control_surfaces.stern_configuration;
    let ordered = unmix(config, 0.0, (-10.0f64).to_radians());
    for k in [0, 2, 3] {
        assert!((last.delta[k] - ordered[k]).abs() < 1e-6, "{last:?}");
    }
}

#[test]
fn a_flood_then_a_blow_when_the_boat_is_20_m_deeper_brings_it_up() {
    let v = flipper();
    let script = manoeuvre(
        "casualty",
        json!({"speed_kn": 5, "depth_m": 100, "events": [
            {"name": "hole", "at_s": 5,
             "flood": {"compartment": "engine_room", "hole_area_m2": 0.05}},
            {"name": "blow", "when": "depth_change_m > 20", "blow": ["fwd", "aft"]},
            {"after": "blow", "delay_s": 10, "isolate": "engine_room"}
        ]}),
    );
    let (summary, s) = run(&v, &script, 600.0);
    let located: Vec<f64> = summary
        .switches
        .iter()
        .filter(|w| w.event)
        .map(|w| w.t)
        .collect();
    assert_eq!(located.len(), 1, "{:?}", summary.switches);
    let t_blow = located[0];
    assert!(t_blow > 5.0);
    // the depth at the located crossing, from the samples either side
    let before = s.iter().rfind(|x| x.t <= t_blow).unwrap();
    let after = s.iter().find(|x| x.t > t_blow).unwrap();
    assert!(before.z0 - 100.0 <= 20.0 && after.z0 - 100.0 > 20.0);
    // the blow valves are open from then on: the tanks hold air
    let idx = summary
        .channels
        .iter()
        .position(|c| c == "blown_fwd_m3")
        .expect("ballast channels");
    assert_eq!(before.extra[idx], 0.0);
    let deepest = s.iter().map(|x| x.z0).fold(f64::MIN, f64::max);
    let last = s.last().unwrap();
    assert!(last.extra[idx] > 1.0, "{}", last.extra[idx]);
    assert!(
        last.z0 < deepest - 20.0,
        "the boat rises: deepest {deepest}, end {}",
        last.z0
    );
}

#[test]
fn a_when_condition_that_holds_when_armed_fires_at_once() {
    let v = flipper();
    let script = manoeuvre(
        "casualty",
        json!({"speed_kn": 5, "depth_m": 100, "events": [
            {"name": "a", "at_s": 3, "stern_deg": 5},
            {"after": "a", "delay_s": 2, "when": "depth_m > 50", "stern_deg": -5}
        ]}),
    );
    let (summary, s) = run(&v, &script, 20.0);
    assert!(summary.switches.iter().all(|w| !w.event));
    let times: Vec<f64> = summary.switches.iter().map(|w| w.t).collect();
    assert_eq!(times, vec![3.0, 5.0]);
    let config = v.data.control_surfaces.stern_configuration;
    let ordered = unmix(config, 0.0, (-5.0f64).to_radians());
    assert!((s.last().unwrap().delta[0] - ordered[0]).abs() < 1e-6);
}

#[test]
fn script_errors_name_the_event_and_key() {
    let v = flipper();
    let e = prepare_err(&v, json!([{"after": "nope", "rpm": 50}]));
    assert_eq!(
        e,
        "casualty: events[0].after: no event is named `nope` (named events: none)"
    );
    let e = prepare_err(
        &v,
        json!([{"name": "a", "at_s": 0}, {"name": "a", "at_s": 1}]),
    );
    assert_eq!(
        e,
        "casualty: events[1] (a).name: `a` is already the name of events[0]"
    );
    let e = prepare_err(&v, json!([{"at_s": 1, "blow": ["middle"]}]));
    assert_eq!(
        e,
        "casualty: events[0].blow: no tank group `middle`, the vessel has fwd, aft"
    );
    let e = prepare_err(
        &v,
        json!([{"at_s": 1, "flood": {"compartment": "galley", "hole_area_m2": 0.1}}]),
    );
    assert!(
        e.contains("events[0].flood.compartment: no compartment `galley`"),
        "{e}"
    );
    let e = prepare_err(&v, json!([{"at_s": 1, "control": "off"}]));
    assert!(
        e.contains("events[0].control: ") && e.contains("not supported yet"),
        "{e}"
    );
    let e = prepare_err(&v, json!([{"stern_deg": 5}]));
    assert!(e.contains("events[0]: needs a trigger"), "{e}");
    let e = prepare_err(
        &v,
        json!([{"name": "a", "after": "b"}, {"name": "b", "after": "a"}]),
    );
    assert!(e.contains("cycle"), "{e}");
    let e = prepare_err(&v, json!([{"at_s": 1, "jam": {"plane": 5, "deg": 3}}]));
    assert!(
        e.contains("events[0].jam.plane: must be 1, 2, 3, 4 or bow"),
        "{e}"
    );
}

#[test]
fn read_errors_name_the_key() {
    let parse = |events: Value| -> ManoeuvreError {
        Manoeuvre::from_kind_value("casualty", &json!({"speed_kn": 5, "events": events}))
            .unwrap_err()
    };
    let e = parse(json!([{"at_s": 1, "sten_deg": 5}])).to_string();
    assert!(e.contains("unknown field `sten_deg`"), "{e}");
    let e = parse(json!([{"when": "depth_m >> 5"}])).to_string();
    assert!(e.contains("unknown operator `>>`"), "{e}");
    let e = parse(json!([{"when": "pressure > 5"}])).to_string();
    assert!(e.contains("unknown quantity `pressure`"), "{e}");
    let e = parse(json!([{"when": "depth_m > "}])).to_string();
    assert!(
        e.contains("expected \\\"<quantity>") || e.contains("expected \""),
        "{e}"
    );
}

#[test]
fn the_yaml_reader_locates_a_bad_when() {
    let text = "speed_kn: 5\nevents:\n  - at_s: 1\n    rpm: 40\n  - when: \"theta_deg ~ 3\"\n";
    let e = serde_saphyr::from_str::<super::Casualty>(text)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown operator `~`") && e.contains("line 5"),
        "{e}"
    );
}
