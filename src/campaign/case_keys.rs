//! The keys a manoeuvre gives its cases (`with`, `sweep`, `cases`), checked against its kind's
//! key table before any case is built: every unknown key is reported, each at its value, with
//! the nearest valid key. (The kind's serde struct stops at the first unknown key of a case, and
//! a sweep repeats it in every case.)

use serde_saphyr::Location;

use super::schema::kind_keys;
use super::spec::{ManoeuvreEntrySpec, RUN_KEYS};
use crate::yaml::nearest;

/// One unknown key: (position of its value, YAML path, message).
pub type KeyProblem = (Location, String, String);

/// Every key of `e`'s `with`, `sweep` and `cases` that a `kind` case does not take; `at` is the
/// manoeuvre's YAML path (`manoeuvres[2]`).
pub fn unknown_keys(at: &str, e: &ManoeuvreEntrySpec, kind: &str) -> Vec<KeyProblem> {
    let mut known = kind_keys(kind);
    known.extend(RUN_KEYS.iter().copied());
    let mut out = Vec::new();
    let mut check = |key: &str, loc: Location, path: String| {
        if known.contains(&key) {
            return;
        }
        let hint = nearest(key, &known)
            .map(|k| format!("; did you mean `{k}`?"))
            .unwrap_or_default();
        let message = format!(
            "unknown key `{key}` for a {kind}{hint} (keys: {})",
            known.join(", ")
        );
        out.push((loc, path, message));
    };
    for (k, v) in &e.with.0 {
        check(k, v.referenced, format!("{at}.with.{k}"));
    }
    for (k, list) in &e.sweep.0 {
        check(k, list.referenced, format!("{at}.sweep.{k}"));
    }
    for (ci, case) in e.cases.iter().enumerate() {
        for (k, v) in &case.value.0 {
            check(k, v.referenced, format!("{at}.cases[{ci}].{k}"));
        }
    }
    out
}

/// Where a problem about the manoeuvre's keys as a whole (a missing key) is placed: the first
/// value of its `with`, else its `kind`.
pub fn keys_position(e: &ManoeuvreEntrySpec) -> Location {
    e.with
        .0
        .first()
        .map_or(e.kind.referenced, |(_, v)| v.referenced)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(yaml: &str) -> ManoeuvreEntrySpec {
        serde_saphyr::from_str(yaml).unwrap()
    }

    #[test]
    fn every_unknown_key_is_named_at_its_value_with_the_nearest_key() {
        let e = entry(
            "name: zz\nkind: zigzag\nwith: {speed_kn: 5, ruder_deg: 10}\nsweep:\n  check_deg: [10, 5]\ncases:\n  - {executs: 2}\n",
        );
        let found: Vec<(u64, u64, String, String)> = unknown_keys("manoeuvres[1]", &e, "zigzag")
            .into_iter()
            .map(|(l, p, m)| (l.line(), l.column(), p, m))
            .collect();
        assert_eq!(found.len(), 3, "{found:?}");
        assert_eq!((found[0].0, found[0].1), (3, 32));
        assert_eq!(found[0].2, "manoeuvres[1].with.ruder_deg");
        assert!(
            found[0]
                .3
                .starts_with("unknown key `ruder_deg` for a zigzag"),
            "{}",
            found[0].3
        );
        assert_eq!(found[1].2, "manoeuvres[1].sweep.check_deg");
        assert_eq!((found[1].0, found[1].1), (5, 14));
        assert_eq!(found[2].2, "manoeuvres[1].cases[0].executs");
        assert!(
            found[2].3.contains("did you mean `executes`?"),
            "{}",
            found[2].3
        );
    }

    #[test]
    fn the_keys_of_the_kind_and_the_run_keys_are_known() {
        let e = entry(
            "name: tc\nkind: turning_circle\nwith: {speed_kn: 5, rudder_deg: 10, duration_s: 100, depth_m: 50}\n",
        );
        assert!(unknown_keys("m", &e, "turning_circle").is_empty());
        assert_eq!(keys_position(&e).line(), 3);
    }
}
