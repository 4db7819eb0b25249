//! Durations of runs that ended early (issue 11, honest values): a time from a start event to a
//! later one that the run did not reach is at least the time since the start. The campaign
//! `tests/campaigns/bounds.yaml` jams the stern planes at 12 kn from 150 m (the depth rate is
//! arrested after the counter manoeuvre) and from 250 m (the run reaches the depth limit first).

mod common;

use std::path::Path;

use common::{root, run_into, scratch, stderr};
use serde_json::Value;

const DEEP: &str = "stern-plane-jam-depth_m=250";
const SHALLOW: &str = "stern-plane-jam-depth_m=150";

fn results(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn case<'a>(r: &'a Value, id: &str) -> &'a Value {
    r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == id)
        .unwrap_or_else(|| panic!("no case {id}"))
}

fn verdict<'a>(c: &'a Value, id: &str) -> &'a Value {
    c["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["id"] == id)
        .unwrap_or_else(|| panic!("no verdict {id} in {}", c["id"]))
}

#[test]
fn a_time_to_arrest_cut_by_the_depth_limit_is_at_least_the_time_since_the_counter_manoeuvre() {
    let out = scratch("bounds-results");
    let o = run_into(&root().join("tests/campaigns/bounds.yaml"), &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let r = results(&out);

    let deep = case(&r, DEEP);
    assert_eq!(deep["outcome"]["kind"], "depth_limit");
    let t_end = deep["outcome"]["t"].as_f64().unwrap();
    let t_counter = deep["metrics"]["counter_manoeuvre_at_s"].as_f64().unwrap();
    assert!(
        t_counter < t_end,
        "the counter manoeuvre came before the end"
    );
    // the metric itself stays not reached; the verdicts judge its bound
    assert!(deep["metrics"]["time_to_arrest_depth_rate_s"].is_null());
    assert!(deep["metrics"]["depth_rate_arrested_at_s"].is_null());
    let expected = t_end - t_counter;
    for (id, status) in [
        ("REQ-B-FAST", "fail"),
        ("REQ-B-SLOW", "not_reached"),
        ("REQ-B-NOT-ABRUPT", "pass"),
    ] {
        let v = verdict(deep, id);
        assert_eq!(v["status"], status, "{id}: {v}");
        assert_eq!(v["bound"], "lower", "{id}");
        assert_eq!(v["ended"]["kind"], "depth_limit", "{id}");
        let x = v["value"].as_f64().unwrap();
        assert!((x - expected).abs() < 1e-9, "{id}: {x} against {expected}");
        let note = v["note"].as_str().unwrap();
        assert!(note.starts_with('≥'), "{id}: {note}");
        assert!(note.contains("(from 11 s)"), "{id}: {note}");
    }
    assert!(
        verdict(deep, "REQ-B-FAST")["note"]
            .as_str()
            .unwrap()
            .contains("whatever the rest of the run")
    );

    // From 150 m the arrest happened: exact, no bound.
    let shallow = case(&r, SHALLOW);
    assert_eq!(shallow["outcome"]["kind"], "completed");
    let exact = shallow["metrics"]["time_to_arrest_depth_rate_s"]
        .as_f64()
        .unwrap();
    for id in ["REQ-B-FAST", "REQ-B-SLOW", "REQ-B-NOT-ABRUPT"] {
        let v = verdict(shallow, id);
        assert!(v["bound"].is_null(), "{id}");
        assert_eq!(v["value"].as_f64(), Some(exact), "{id}");
    }

    // The terminal names the bound of the failed verdict.
    let summary = stderr(&o);
    assert!(
        summary
            .lines()
            .any(|l| l.contains("REQ-B-FAST") && l.contains("≥")),
        "{summary}"
    );
}
