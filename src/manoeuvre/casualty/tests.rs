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

/// The column of extra channel `name` in the samples of `summary`.
fn channel(summary: &RunSummary, name: &str) -> usize {
    summary
        .channels
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no channel {name} in {:?}", summary.channels))
}

#[test]
fn the_campaigns_control_holds_depth_until_an_event_switches_it_off() {
    let v = flipper();
    let keys = |events: Value| {
        json!({"speed_kn": 8, "depth_m": 120, "start_trim": "neutral",
               "control": {"depth": "hold"}, "events": events})
    };
    // a 10 deg stern order the autopilot overrides while it is on ...
    let held = manoeuvre("casualty", keys(json!([{"at_s": 20, "stern_deg": 10}])));
    let (s_held, held) = run(&v, &held, 150.0);
    let dz_held = held
        .iter()
        .map(|s| (s.z0 - 120.0).abs())
        .fold(0.0, f64::max);
    assert!(dz_held < 0.5, "held within {dz_held} m");
    assert_eq!(
        s_held.channels.last().map(String::as_str),
        Some("ap_heading_ref_deg")
    );
    // ... and that takes the boat off depth once the event also switches it off
    let off = manoeuvre(
        "casualty",
        keys(json!([{"at_s": 20, "stern_deg": 10, "control": "off"}])),
    );
    let (s_off, off) = run(&v, &off, 150.0);
    let dz_off = off.iter().map(|s| (s.z0 - 120.0).abs()).fold(0.0, f64::max);
    assert!(dz_off > 10.0, "left depth by {dz_off} m");
    // before the switch both runs are the same run
    for (a, b) in held.iter().zip(&off).take_while(|(a, _)| a.t <= 20.0) {
        assert_eq!(a, b, "at t = {}", a.t);
    }
    // with the autopilot off its channels show the script's commands and no reference
    let r = channel(&s_off, "ap_depth_ref_m");
    let ds = channel(&s_off, "ap_ds_deg");
    let last = off.last().unwrap();
    assert!(last.extra[r].is_nan());
    assert!((last.extra[ds] - (10.0 + off[0].extra[ds])).abs() < 1e-9);
    assert!(!held.last().unwrap().extra[r].is_nan());
}

#[test]
fn an_events_control_block_takes_the_boat_from_the_depth_it_is_at_when_it_fires() {
    let v = flipper();
    let m = manoeuvre(
        "casualty",
        json!({"speed_kn": 8, "depth_m": 120, "start_trim": "neutral", "events": [
            {"name": "dive", "at_s": 5, "stern_deg": 8},
            {"name": "recover", "when": "depth_change_m > 15", "control": {"depth": "hold"}}
        ]}),
    );
    let ap = m.prepare(&v, &RunSettings::new(400.0)).unwrap().autopilot;
    assert!(ap.is_none(), "no autopilot at the start: {ap:?}");
    let (summary, samples) = run(&v, &m, 400.0);
    let fired: Vec<(&str, f64)> = summary
        .events
        .iter()
        .map(|e| (e.name.as_str(), e.t))
        .collect();
    assert_eq!(fired.len(), 2, "{fired:?}");
    assert_eq!(fired[0], ("dive", 5.0));
    let t_rec = fired[1].1;
    let at = |t: f64| samples.iter().find(|s| s.t >= t).unwrap();
    // the first sample at or after the event (up to 0.5 s later, at under 1 m/s)
    let z_rec = at(t_rec).z0;
    assert!((z_rec - 135.0).abs() < 0.5, "fired at {z_rec} m");
    // the hold order is the depth at the event: the reference starts there and stays
    let r = channel(&summary, "ap_depth_ref_m");
    assert!(at(t_rec - 1.0).extra[r].is_nan());
    let last = samples.last().unwrap();
    assert!(
        (last.extra[r] - z_rec).abs() < 0.5,
        "{} vs {z_rec}",
        last.extra[r]
    );
    // the boat overshoots the held depth and comes back to it
    assert!(
        (last.z0 - last.extra[r]).abs() < 1.0,
        "ended at {} m",
        last.z0
    );
}

#[test]
fn an_autopilot_does_not_move_a_jammed_plane() {
    let v = flipper();
    let m = manoeuvre(
        "casualty",
        json!({"speed_kn": 8, "depth_m": 150, "start_trim": "neutral",
               "control": {"depth": "hold"}, "events": [
            {"at_s": 5, "jam": {"plane": 2, "deg": 20}}
        ]}),
    );
    let (_, samples) = run(&v, &m, 120.0);
    let last = samples.last().unwrap();
    assert!(
        (last.delta[1] - 20f64.to_radians()).abs() < 1e-9,
        "{}",
        last.delta[1]
    );
    // the other planes still answer the autopilot
    assert!(
        samples
            .iter()
            .any(|s| (s.delta[0] - samples[0].delta[0]).abs() > 1e-3)
    );
}

#[test]
fn control_errors_name_the_event() {
    let v = flipper();
    let e = prepare_err(
        &v,
        json!([{"at_s": 1, "stern_deg": 5, "control": {"depth": "hold"}}]),
    );
    assert!(
        e.contains("events[0].control") && e.contains("control: off"),
        "{e}"
    );
    let e = prepare_err(&v, json!([{"at_s": 1, "control": {"pitch_max_deg": 5}}]));
    assert!(
        e.contains("events[0].control") && e.contains("`depth` or `heading`"),
        "{e}"
    );
    // a bare heading order with a rudder order in the same event is refused too
    let e = prepare_err(
        &v,
        json!([{"at_s": 1, "rudder_deg": 5, "control": {"heading": "hold"}}]),
    );
    assert!(e.contains("events[0].control"), "{e}");
}

#[test]
fn fired_events_say_which_are_failures() {
    let v = flipper();
    let m = manoeuvre(
        "casualty",
        json!({"speed_kn": 6, "depth_m": 100, "events": [
            {"name": "order", "at_s": 2, "rpm": 80},
            {"name": "jam", "at_s": 4, "jam": {"mode": "stern", "deg": 10}},
            {"name": "never", "when": "depth_m > 1000", "rpm": 0}
        ]}),
    );
    let (summary, _) = run(&v, &m, 20.0);
    let fired: Vec<(&str, f64, bool)> = summary
        .events
        .iter()
        .map(|e| (e.name.as_str(), e.t, e.failure))
        .collect();
    assert_eq!(fired, vec![("order", 2.0, false), ("jam", 4.0, true)]);
}
