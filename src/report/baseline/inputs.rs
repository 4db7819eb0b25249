//! What changed in the inputs of the two runs, value by value, from their results.json alone
//! (a report never reads the campaign or vessel file again):
//!
//! - **Vessel data set**: every value of `vessel_summary` (main dimensions, mass properties,
//!   propulsion, planes, the key coefficients, ballast), by key (`Y_dr`, `cg_m.z`,
//!   `ballast.tank_groups.fwd.volume_m3`), with old and new value, their unit, and the relative
//!   change. Coefficients are non-dimensional, as the file writes them. results.json records
//!   every non-zero hydrodynamic coefficient (`vessel_summary.hydrodynamics`; a coefficient set
//!   to zero shows as removed); results of earlier versions hold only the key coefficients
//!   ([`KEY_COEFFICIENTS`]), and then a note says that other values may have changed too. When
//!   the vessel file's hash changed but no recorded value did, a note says so.
//! - **Requirements**, by id: added, removed, or another metric, limit (as written), severity
//!   or source.
//! - **Manoeuvres** added or removed (`manoeuvres` of results.json).
//! - **Case parameters and settings** (`params` and `settings` of the cases both runs have,
//!   nested keys joined with `.`): each change (key, old, new) once, with the cases it applies
//!   to (`all 62 cases`, `turning-circle (all 24)`, or the case ids). The campaign's `defaults`
//!   are not recorded as such: a changed default shows as a change in every case it reaches.
//!
//! The relative change of an input is new / old - 1, the factor it was scaled by (a
//! coefficient scaled by 0.8 shows -20 %, whatever its sign). It is shown for numbers under
//! the near-zero rule of [`super::metrics::relative`] (the scale of a vessel value is its own
//! size, so only a zero baseline has none; that of a case parameter the largest |value| of the
//! key in the cases compared), never for a coordinate (`cg_m.x`: a position has no natural
//! zero) and never for text.

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::{Map, Value};

use super::metrics::{percent, relative};
use crate::campaign::record::CaseRecord;
use crate::campaign::results::{KEY_COEFFICIENTS, Results};
use crate::report::record::{param_text, split_unit};

/// Case ids listed by name for a setting change before `and N more`.
const MAX_CASE_NAMES: usize = 3;

/// One value that changed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ValueChange {
    pub key: String,
    /// The values with their unit; `-` when absent from that run.
    pub old: String,
    pub new: String,
    /// `-20 %`, or `-` when not shown, `added` / `removed`.
    pub relative: String,
}

/// A requirement whose definition changed.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RequirementChange {
    pub id: String,
    /// `added`, `removed`, `metric`, `limit`, `severity` or `source`.
    pub what: String,
    pub old: String,
    pub new: String,
}

/// A case parameter or setting that changed the same way in one or more cases.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SettingChange {
    pub key: String,
    pub old: String,
    pub new: String,
    pub relative: String,
    /// The cases it applies to, for people.
    pub cases: String,
    pub count: usize,
}

/// The input diff of the two runs.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct InputDiff {
    pub vessel: Vec<ValueChange>,
    /// Why the vessel values cannot be (fully) compared, when they cannot.
    pub vessel_note: String,
    pub requirements: Vec<RequirementChange>,
    pub manoeuvres_added: Vec<String>,
    pub manoeuvres_removed: Vec<String>,
    pub settings: Vec<SettingChange>,
    /// Whether anything above changed.
    pub any: bool,
}

/// The unit of a vessel summary key, from its suffix (SI, as the summary writes them).
fn vessel_unit(key: &str) -> &'static str {
    const UNITS: [(&str, &str); 8] = [
        ("_m3", "m3"),
        ("_pa", "Pa"),
        ("_nm", "N m"),
        ("_n", "N"),
        ("_kg", "kg"),
        ("_rad", "rad"),
        ("_rpm", "rpm"),
        ("_m", "m"),
    ];
    UNITS
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map_or("", |(_, u)| u)
}

/// A leaf of a flattened value: its text without unit, and the number when it is one.
#[derive(Debug, Clone, PartialEq)]
struct Leaf {
    value: Value,
    /// The name whose suffix gives the unit (`cg_m` for `cg_m.z`).
    unit_key: String,
    /// A component of a coordinate vector.
    coordinate: bool,
}

/// Flattens `v` into `out`, keys joined with `.`: objects by key, arrays of objects by their
/// `key` or `name` field (`coefficients.Y_dr`, `tank_groups.fwd`), arrays of three numbers as
/// `x`, `y`, `z`, other arrays as one value.
fn flatten(prefix: &str, v: &Value, unit_key: &str, out: &mut BTreeMap<String, Leaf>) {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        Value::Object(map) => {
            for (k, x) in map {
                flatten(&join(k), x, k, out);
            }
        }
        Value::Array(items)
            if items.iter().all(|i| i.get("key").is_some()) && !items.is_empty() =>
        {
            for i in items {
                let name = i["key"].as_str().unwrap_or_default();
                // `{key, value}`: the value itself (`coefficients.Y_dr`).
                if let Some(x) = i.get("value") {
                    flatten(&join(name), x, name, out);
                }
            }
        }
        Value::Array(items)
            if items.iter().all(|i| i.get("name").is_some()) && !items.is_empty() =>
        {
            for i in items {
                let name = i["name"].as_str().unwrap_or_default();
                let mut rest = i.as_object().cloned().unwrap_or_default();
                rest.remove("name");
                flatten(&join(name), &Value::Object(rest), unit_key, out);
            }
        }
        Value::Array(items) if items.len() == 3 && items.iter().all(Value::is_number) => {
            for (axis, x) in ["x", "y", "z"].iter().zip(items) {
                out.insert(
                    join(axis),
                    Leaf {
                        value: x.clone(),
                        unit_key: unit_key.to_string(),
                        coordinate: true,
                    },
                );
            }
        }
        other => {
            out.insert(
                prefix.to_string(),
                Leaf {
                    value: other.clone(),
                    unit_key: unit_key.to_string(),
                    coordinate: false,
                },
            );
        }
    }
}

/// The text of a leaf with the unit `unit`.
fn leaf_text(leaf: Option<&Leaf>, unit: &str) -> String {
    match leaf {
        None => "-".to_string(),
        Some(l) => match (&l.value, unit) {
            (Value::Number(_), "") | (Value::Number(_), "-") => param_text(&l.value),
            (Value::Number(_), u) => format!("{} {u}", param_text(&l.value)),
            (Value::Bool(b), _) => b.to_string(),
            (v, _) => param_text(v),
        },
    }
}

/// The relative change of two leaves (absent: `added` / `removed`), under the near-zero rule
/// with `scale`.
fn relative_text(o: Option<&Leaf>, n: Option<&Leaf>, scale: f64) -> String {
    match (o, n) {
        (None, Some(_)) => "added".into(),
        (Some(_), None) => "removed".into(),
        (Some(o), Some(n)) if !o.coordinate => {
            match (o.value.as_f64(), n.value.as_f64()) {
                // new / old - 1: the factor the value was scaled by, whatever its sign.
                (Some(a), Some(b)) => {
                    relative(a, b, scale).map_or("-".into(), |_| percent(b / a - 1.0))
                }
                _ => "-".into(),
            }
        }
        _ => "-".into(),
    }
}

/// The changed values of two flattened maps, in key order (coefficients in the summary's
/// order), each number's scale being its own size.
fn vessel_changes(old: &BTreeMap<String, Leaf>, new: &BTreeMap<String, Leaf>) -> Vec<ValueChange> {
    let mut keys: Vec<&String> = old.keys().chain(new.keys()).collect();
    keys.sort_by_key(|k| {
        let coefficient = k.strip_prefix("coefficients.").map(|c| {
            KEY_COEFFICIENTS
                .iter()
                .position(|x| *x == c)
                .unwrap_or(usize::MAX)
        });
        (coefficient.is_none(), coefficient, k.to_string())
    });
    keys.dedup();
    keys.into_iter()
        .filter(|k| old.get(*k) != new.get(*k))
        .map(|k| {
            let (o, n) = (old.get(k), new.get(k));
            let unit = vessel_unit(&o.or(n).map(|l| l.unit_key.clone()).unwrap_or_default());
            let own = o.and_then(|l| l.value.as_f64()).map_or(0.0, f64::abs);
            ValueChange {
                key: k.strip_prefix("coefficients.").unwrap_or(k).to_string(),
                old: leaf_text(o, unit),
                new: leaf_text(n, unit),
                relative: relative_text(o, n, own),
            }
        })
        .collect()
}

/// Whether a flattened summary records every hydrodynamic coefficient (`hydrodynamics.*`; the
/// results of subsim versions before it have the key coefficients only).
fn has_hydrodynamics(summary: &BTreeMap<String, Leaf>) -> bool {
    summary.keys().any(|k| k.starts_with("hydrodynamics."))
}

/// A flattened summary with every coefficient as `coefficients.KEY` (the key coefficients'
/// entries replaced by the full list, which holds them).
fn every_coefficient(summary: BTreeMap<String, Leaf>) -> BTreeMap<String, Leaf> {
    summary
        .into_iter()
        .filter(|(k, _)| !k.starts_with("coefficients."))
        .map(|(k, v)| match k.strip_prefix("hydrodynamics.") {
            Some(c) => (format!("coefficients.{c}"), v),
            None => (k, v),
        })
        .collect()
}

/// A flattened summary of the key coefficients only (a results.json that has every coefficient
/// compared with one that does not).
fn key_coefficients(summary: BTreeMap<String, Leaf>) -> BTreeMap<String, Leaf> {
    summary
        .into_iter()
        .filter(|(k, _)| !k.starts_with("hydrodynamics."))
        .collect()
}

/// Each requirement id's definition in a run: (metric, limit as written, severity, source), in
/// order of first appearance.
fn requirement_specs(r: &Results) -> Vec<(String, [String; 4])> {
    let mut out: Vec<(String, [String; 4])> = Vec::new();
    for c in &r.cases {
        for v in &c.verdicts {
            if !out.iter().any(|(id, _)| *id == v.id) {
                let severity = serde_json::to_value(v.severity)
                    .ok()
                    .and_then(|s| s.as_str().map(str::to_string))
                    .unwrap_or_default();
                out.push((
                    v.id.clone(),
                    [
                        v.metric.clone(),
                        v.limit_text.clone(),
                        severity,
                        v.source.clone().unwrap_or_else(|| "-".into()),
                    ],
                ));
            }
        }
    }
    out
}

fn requirement_changes(old: &Results, new: &Results) -> Vec<RequirementChange> {
    const FIELDS: [&str; 4] = ["metric", "limit", "severity", "source"];
    let (o, n) = (requirement_specs(old), requirement_specs(new));
    let find = |list: &[(String, [String; 4])], id: &str| {
        list.iter().find(|(i, _)| i == id).map(|(_, s)| s.clone())
    };
    let text = |s: &[String; 4]| format!("{} {} ({})", s[0], s[1], s[2]);
    let mut out = Vec::new();
    for (id, spec) in &n {
        match find(&o, id) {
            None => out.push(RequirementChange {
                id: id.clone(),
                what: "added".into(),
                old: "-".into(),
                new: text(spec),
            }),
            Some(was) => {
                for (i, field) in FIELDS.iter().enumerate() {
                    if was[i] != spec[i] {
                        out.push(RequirementChange {
                            id: id.clone(),
                            what: field.to_string(),
                            old: was[i].clone(),
                            new: spec[i].clone(),
                        });
                    }
                }
            }
        }
    }
    for (id, spec) in &o {
        if find(&n, id).is_none() {
            out.push(RequirementChange {
                id: id.clone(),
                what: "removed".into(),
                old: text(spec),
                new: "-".into(),
            });
        }
    }
    out
}

/// The params and settings of a case, flattened.
fn case_inputs(c: &CaseRecord) -> BTreeMap<String, Leaf> {
    let mut out = BTreeMap::new();
    let mut both = Map::new();
    both.extend(c.params.clone());
    both.extend(c.settings.clone());
    flatten("", &Value::Object(both), "", &mut out);
    out
}

/// The cases a change applies to, for people.
fn case_list(cases: &[&CaseRecord], pairs: &[(&CaseRecord, &CaseRecord)]) -> String {
    if cases.len() == pairs.len() {
        return format!("all {} cases", cases.len());
    }
    let mut parts = Vec::new();
    let mut loose: Vec<&str> = Vec::new();
    let mut manoeuvres: Vec<&str> = cases.iter().map(|c| c.manoeuvre.as_str()).collect();
    manoeuvres.dedup();
    for m in manoeuvres {
        let of_m = pairs.iter().filter(|(_, n)| n.manoeuvre == m).count();
        let here: Vec<&str> = cases
            .iter()
            .filter(|c| c.manoeuvre == m)
            .map(|c| c.id.as_str())
            .collect();
        if here.len() == of_m && of_m > 1 {
            parts.push(format!("{m} (all {of_m})"));
        } else {
            loose.extend(here);
        }
    }
    if !loose.is_empty() {
        let named = loose[..loose.len().min(MAX_CASE_NAMES)].join(", ");
        parts.push(match loose.len().saturating_sub(MAX_CASE_NAMES) {
            0 => named,
            more => format!("{named} and {more} more"),
        });
    }
    parts.join("; ")
}

fn setting_changes(pairs: &[(&CaseRecord, &CaseRecord)]) -> Vec<SettingChange> {
    // (key, old, new) -> the cases, in order of first appearance.
    type Change<'a> = (String, Option<Leaf>, Option<Leaf>, Vec<&'a CaseRecord>);
    let mut changes: Vec<Change> = Vec::new();
    let mut scales: BTreeMap<String, f64> = BTreeMap::new();
    for (o, n) in pairs {
        let (a, b) = (case_inputs(o), case_inputs(n));
        let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
        keys.sort();
        keys.dedup();
        for k in keys {
            let (x, y) = (a.get(k).cloned(), b.get(k).cloned());
            for l in x.iter().chain(&y) {
                if let Some(v) = l.value.as_f64() {
                    let s = scales.entry(k.clone()).or_insert(0.0);
                    *s = s.max(v.abs());
                }
            }
            if x == y {
                continue;
            }
            match changes
                .iter_mut()
                .find(|(key, p, q, _)| key == k && *p == x && *q == y)
            {
                Some(c) => c.3.push(n),
                None => changes.push((k.clone(), x, y, vec![n])),
            }
        }
    }
    changes
        .into_iter()
        .map(|(key, o, n, cases)| {
            let unit = split_unit(
                &o.as_ref()
                    .or(n.as_ref())
                    .map(|l| l.unit_key.clone())
                    .unwrap_or_default(),
            )
            .1
            .unwrap_or("");
            let scale = scales.get(&key).copied().unwrap_or(0.0);
            SettingChange {
                relative: relative_text(o.as_ref(), n.as_ref(), scale),
                old: leaf_text(o.as_ref(), unit),
                new: leaf_text(n.as_ref(), unit),
                cases: case_list(&cases, pairs),
                count: cases.len(),
                key,
            }
        })
        .collect()
}

/// The input diff of `old` and `new`, whose cases both have are `pairs` (old, new).
pub fn input_diff(old: &Results, new: &Results, pairs: &[(&CaseRecord, &CaseRecord)]) -> InputDiff {
    let summary = |r: &Results| {
        r.vessel_summary.as_ref().map(|s| {
            let mut out = BTreeMap::new();
            flatten(
                "",
                &serde_json::to_value(s).unwrap_or_default(),
                "",
                &mut out,
            );
            out
        })
    };
    let mut d = InputDiff::default();
    match (summary(old), summary(new)) {
        (Some(a), Some(b)) if has_hydrodynamics(&a) && has_hydrodynamics(&b) => {
            // Every coefficient is recorded: the key coefficients are among them.
            d.vessel = vessel_changes(&every_coefficient(a), &every_coefficient(b));
            if old.vessel_sha256 != new.vessel_sha256 && d.vessel.is_empty() {
                d.vessel_note = "The vessel file changed, but none of the values results.json \
                                 records did (the change is in a comment, the layout or a \
                                 section it does not summarise)."
                    .into();
            }
        }
        (Some(a), Some(b)) => {
            d.vessel = vessel_changes(&key_coefficients(a), &key_coefficients(b));
            let kept = format!(
                "results.json keeps the main dimensions, mass properties, propulsion, planes, \
                 ballast and the key coefficients {} only",
                KEY_COEFFICIENTS.join(", ")
            );
            if old.vessel_sha256 != new.vessel_sha256 {
                d.vessel_note = if d.vessel.is_empty() {
                    format!(
                        "The vessel file changed, but none of the values results.json \
                         summarises did: the change is elsewhere ({kept})."
                    )
                } else {
                    format!(
                        "The vessel file changed; other values than these may have changed too \
                         ({kept}; e.g. the _eta terms are not among them)."
                    )
                };
            }
        }
        _ => {
            d.vessel_note = "The vessel values cannot be compared: a results.json without a \
                             vessel summary (written by an older subsim)."
                .into();
        }
    }
    d.requirements = requirement_changes(old, new);
    d.manoeuvres_added = new
        .manoeuvres
        .iter()
        .filter(|m| !old.manoeuvres.contains(m))
        .cloned()
        .collect();
    d.manoeuvres_removed = old
        .manoeuvres
        .iter()
        .filter(|m| !new.manoeuvres.contains(m))
        .cloned()
        .collect();
    d.settings = setting_changes(pairs);
    d.any = !(d.vessel.is_empty()
        && d.requirements.is_empty()
        && d.manoeuvres_added.is_empty()
        && d.manoeuvres_removed.is_empty()
        && d.settings.is_empty());
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn results(summary: serde_json::Value, cases: serde_json::Value) -> Results {
        serde_json::from_value(json!({"subsim_version": "0.1.0", "campaign": "c",
            "campaign_file": "c.yaml", "campaign_sha256": "11", "vessel": "v",
            "vessel_file": "v.yaml", "vessel_sha256": summary["name"], "vessel_summary": summary,
            "total_cases": 1, "shard": null, "totals": {}, "manoeuvres": ["turn"],
            "cases": cases}))
        .unwrap()
    }

    fn summary(name: &str, y_dr: f64, n_dr: f64, zg: f64) -> serde_json::Value {
        json!({"name": name, "length_m": 62.0, "beam_m": 7.3, "mass_kg": 1990932.5,
            "weight_minus_buoyancy_n": 0.0, "cg_m": [0.0, 0.0, zg], "cb_m": [0.0, 0.0, -0.54848],
            "propeller_diameter_m": 3.7, "max_shaft_speed_rpm": 250.0, "max_torque_nm": 180000.0,
            "j_ss": 0.6356, "stern_configuration": "Cross", "max_deflection_rad": 0.61,
            "coefficients": [{"key": "Y_v", "value": -0.061469}, {"key": "Y_dr", "value": y_dr},
                {"key": "N_dr", "value": n_dr}]})
    }

    #[test]
    fn changed_coefficients_are_listed_with_old_new_and_relative_change() {
        let old = results(summary("a", 0.0034403, -0.0015498, -0.36697), json!([]));
        let new = results(
            summary("b", 0.0034403 * 0.8, -0.0015498 * 0.8, -0.4),
            json!([]),
        );
        let d = input_diff(&old, &new, &[]);
        let rows: Vec<(&str, &str, &str, &str)> = d
            .vessel
            .iter()
            .map(|c| {
                (
                    c.key.as_str(),
                    c.old.as_str(),
                    c.new.as_str(),
                    c.relative.as_str(),
                )
            })
            .collect();
        // Coefficients first, in the summary's order; a coordinate gets no relative change.
        assert_eq!(
            rows,
            [
                ("Y_dr", "0.00344", "0.002752", "-20 %"),
                ("N_dr", "-0.00155", "-0.00124", "-20 %"),
                ("cg_m.z", "-0.367 m", "-0.4 m", "-"),
                ("name", "a", "b", "-"),
            ]
        );
        // The hashes differ: other values may have changed too, and the note says so.
        assert!(d.any && d.vessel_note.contains("may have changed too"));
    }

    #[test]
    fn with_every_coefficient_recorded_the_eta_terms_are_listed_and_no_note_is_needed() {
        let with_all = |name: &str, f: f64| {
            let mut s = summary(name, 0.0034403 * f, -0.0015498 * f, -0.36697);
            s["hydrodynamics"] = json!([{"key": "Y_v", "value": -0.061469},
                {"key": "Y_dr", "value": 0.0034403 * f}, {"key": "N_dr", "value": -0.0015498 * f},
                {"key": "Y_dr_eta", "value": -0.0008 * f}, {"key": "N_dr_eta", "value": 0.0004 * f}]);
            s
        };
        let old = results(with_all("a", 1.0), json!([]));
        let new = results(with_all("b", 0.8), json!([]));
        let d = input_diff(&old, &new, &[]);
        let keys: Vec<&str> = d.vessel.iter().map(|c| c.key.as_str()).collect();
        // Each coefficient once (not also as a key coefficient), the eta terms among them.
        assert_eq!(keys, ["Y_dr", "N_dr", "N_dr_eta", "Y_dr_eta", "name"]);
        assert!(d.vessel.iter().take(4).all(|c| c.relative == "-20 %"));
        assert!(d.vessel_note.is_empty(), "{}", d.vessel_note);
        // Against an older results.json (key coefficients only): those, and the note.
        let older = results(summary("a", 0.0034403, -0.0015498, -0.36697), json!([]));
        let d = input_diff(&older, &new, &[]);
        let keys: Vec<&str> = d.vessel.iter().map(|c| c.key.as_str()).collect();
        assert_eq!(keys, ["Y_dr", "N_dr", "name"]);
        assert!(d.vessel_note.contains("may have changed too"));
    }

    #[test]
    fn a_vessel_change_outside_the_summary_is_said_so() {
        let mut old = results(summary("a", 1.0, 1.0, 0.0), json!([]));
        let mut new = old.clone();
        old.vessel_sha256 = "11".into();
        new.vessel_sha256 = "22".into();
        let d = input_diff(&old, &new, &[]);
        assert!(d.vessel.is_empty());
        assert!(d.vessel_note.contains("Y_dr"), "{}", d.vessel_note);
        assert!(!d.any);
        new.vessel_summary = None;
        assert!(
            input_diff(&old, &new, &[])
                .vessel_note
                .contains("older subsim")
        );
    }

    fn case(id: &str, m: &str, rtol: f64, speed: f64, limit: &str, sev: &str) -> serde_json::Value {
        json!({"id": id, "index": 0, "manoeuvre": m, "outcome": {"kind": "completed"},
            "params": {"speed_kn": speed, "control": {"depth": "hold"}},
            "settings": {"rtol": rtol, "duration_s": 300.0},
            "verdicts": [{"id": format!("R-{m}"), "metric": "advance_m", "unit": "m",
                "value": 1.0, "limit_text": limit, "status": "pass", "severity": sev}]})
    }

    #[test]
    fn campaign_settings_and_requirement_changes_are_listed() {
        let s = summary("a", 1.0, 1.0, 0.0);
        let old = results(
            s.clone(),
            json!([
                case("t1", "turn", 1e-7, 4.0, "<= 5 L", "required"),
                case("t2", "turn", 1e-7, 8.0, "<= 5 L", "required"),
                case("z1", "zigzag", 1e-7, 4.0, "<= 1 L", "required")
            ]),
        );
        let mut new = results(
            s,
            json!([
                case("t1", "turn", 1e-8, 4.0, "<= 4 L", "advisory"),
                case("t2", "turn", 1e-8, 8.0, "<= 4 L", "advisory"),
                case("z1", "zigzag", 1e-7, 5.0, "<= 1 L", "required")
            ]),
        );
        new.manoeuvres.push("dive".into());
        let pairs: Vec<_> = old.cases.iter().zip(&new.cases).collect();
        let d = input_diff(&old, &new, &pairs);
        let req: Vec<(&str, &str, &str, &str)> = d
            .requirements
            .iter()
            .map(|c| {
                (
                    c.id.as_str(),
                    c.what.as_str(),
                    c.old.as_str(),
                    c.new.as_str(),
                )
            })
            .collect();
        assert_eq!(
            req,
            [
                ("R-turn", "limit", "<= 5 L", "<= 4 L"),
                ("R-turn", "severity", "required", "advisory")
            ]
        );
        assert_eq!(d.manoeuvres_added, ["dive"]);
        let set: Vec<(&str, &str, &str, &str, &str)> = d
            .settings
            .iter()
            .map(|c| {
                (
                    c.key.as_str(),
                    c.old.as_str(),
                    c.new.as_str(),
                    c.relative.as_str(),
                    c.cases.as_str(),
                )
            })
            .collect();
        // Grouped by (key, old, new): rtol changed in every turn, the speed in one case (4 kn
        // is not near zero against the 8 kn of the other cases).
        assert_eq!(
            set,
            [
                ("rtol", "1.000e-7", "1.000e-8", "-90 %", "turn (all 2)"),
                ("speed_kn", "4 kn", "5 kn", "+25 %", "z1"),
            ]
        );
    }
}
