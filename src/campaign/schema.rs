//! The JSON Schema of the campaign format (`subsim schema`), for editors (a
//! `# yaml-language-server: $schema=...` line in a campaign picks it up).
//!
//! The keys of each manoeuvre kind are read from the kind's key table (`KEYS`, declared with its
//! serde struct; a registry test checks the two agree), so the schema cannot drift from what the
//! runner accepts.

use serde_json::{Value, json};

use super::evaluate::metric_names;
use super::spec::RUN_KEYS;
use crate::manoeuvre::Manoeuvre;

/// The keys of manoeuvre kind `kind`, in declaration order, from its key table (none for a
/// name that is not a kind).
pub fn kind_keys(kind: &str) -> Vec<&'static str> {
    Manoeuvre::kind_info(kind)
        .map_or_else(Vec::new, |info| info.keys.iter().map(|k| k.name).collect())
}

/// The JSON schema of one manoeuvre key, from its name.
pub fn key_schema(key: &str) -> Value {
    match key {
        "plane" => {
            json!({"type": "string", "enum": ["rudder", "stern", "bow", "horizontal", "vertical"]})
        }
        "switch_on" => json!({"type": "string", "enum": ["pitch", "depth"]}),
        "start_trim" => json!({"type": "string", "enum": ["zero", "neutral"]}),
        "steps" => json!({
            "type": "array", "description": "[t_s, deg] pairs",
            "items": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
        }),
        "events" => json!({
            "type": "array", "minItems": 1,
            "description": "casualty events: a trigger (at_s, when, after + delay_s) and actions",
            "items": {"type": "object"}
        }),
        "executes" | "jammed_plane" => json!({"type": "integer", "minimum": 1}),
        "cross_flow" | "vortex" => json!({"type": "boolean"}),
        "control" => control_schema(),
        _ => json!({"type": "number"}),
    }
}

/// The `control` key: `off` or the autopilot orders (crate::autopilot::spec).
fn control_schema() -> Value {
    let order = json!({"oneOf": [{"const": "hold"}, {"type": "number"}]});
    let row = |n: usize| json!({"type": "array", "items": {"type": "number"}, "minItems": n, "maxItems": n});
    json!({"oneOf": [
        {"const": "off"},
        {"type": "object", "additionalProperties": false, "properties": {
            "depth": order, "heading": order,
            "pitch_max_deg": {"type": "number"}, "rudder_max_deg": {"type": "number"},
            "depth_reserve_deg": {"type": "number"},
            "gains": {"oneOf": [{"const": "auto"}, {"type": "object", "additionalProperties": false,
                "properties": {"stern": row(7), "bow": row(7), "rudder": row(7)}}]}
        }}
    ]})
}

fn with_schema(kind: &str) -> Value {
    let mut props = serde_json::Map::new();
    for k in kind_keys(kind).into_iter().chain(RUN_KEYS.iter().copied()) {
        props.insert(k.to_string(), key_schema(k));
    }
    json!({"type": "object", "properties": props, "additionalProperties": false})
}

fn sweep_schema(kind: &str) -> Value {
    let mut props = serde_json::Map::new();
    for k in kind_keys(kind).into_iter().chain(RUN_KEYS.iter().copied()) {
        props.insert(
            k.to_string(),
            json!({"type": "array", "items": key_schema(k), "minItems": 1}),
        );
    }
    json!({"type": "object", "properties": props, "additionalProperties": false})
}

/// The `budget` key of the campaign and of a manoeuvre.
fn budget_schema() -> Value {
    json!({
        "type": "object", "additionalProperties": false,
        "description": "work budget of each case; a case that uses it up ends as budget exceeded",
        "properties": {
            "rhs_evaluations": {"type": "integer", "minimum": 1,
                "default": crate::physics::solver::MAX_RHS_EVALS}
        }
    })
}

/// The `reference` key of a manoeuvre (crate::campaign::reference).
fn reference_schema() -> Value {
    let number = json!({"type": "number"});
    json!({
        "type": "object", "additionalProperties": false, "required": ["file"],
        "description": "a legacy simulator's output to compare the manoeuvre's single case with",
        "properties": {
            "file": {"type": "string", "description": "legacy whitespace matrix or trace.csv layout, relative to the campaign file"},
            "units": {"type": "object", "additionalProperties": {"type": "string"},
                "description": "units of the legacy columns of a file without a unit header (psi: rad, n: rps)"},
            "channels": {"type": "object", "additionalProperties": {"oneOf": [
                {"type": "object", "additionalProperties": false, "required": ["band"], "properties": {"band": number}},
                {"type": "object", "additionalProperties": false, "required": ["tube"], "properties": {"tube": {
                    "type": "object", "additionalProperties": false, "required": ["dy", "dt"],
                    "properties": {"dy": number, "dt": number}}}}
            ]}},
            "metrics": {"type": "object", "additionalProperties": {
                "type": "object", "additionalProperties": false, "required": ["tol"],
                "properties": {"tol": number, "value": number}}},
            "localise": {"type": "object", "additionalProperties": false, "properties": {
                "coefficients": {"type": "array", "items": {"type": "string"}},
                "equations": {"type": "array", "items": {"enum": ["X", "Y", "Z", "K", "M", "N"]}},
                "switches": {"type": "boolean"}
            }}
        }
    })
}

/// The `plots` key of a manoeuvre (crate::campaign::plots).
fn plots_schema() -> Value {
    json!({
        "description": "the cases whose traces the report draws, chosen by the campaign so that every run draws the same: all, none, or a list of case ids and mappings of swept keys to values ({speed_kn: 16, rudder_deg: 35}); default: at most 4 cases at the lowest, highest and middle values of the swept keys",
        "oneOf": [
            {"enum": ["all", "none"]},
            {"type": "array", "items": {"oneOf": [
                {"type": "string", "description": "a case id"},
                {"type": "object", "minProperties": 1,
                    "description": "swept keys and values: every case with these values"}
            ]}}
        ]
    })
}

/// The `envelope` key of a manoeuvre (crate::campaign::envelope).
fn envelope_schema() -> Value {
    json!({
        "type": "object", "additionalProperties": false,
        "required": ["speeds_kn", "search", "range", "resolution"],
        "description": "safe operating envelope: per speed, the band(s) of the searched key where every required criterion passes",
        "properties": {
            "speeds_kn": {"type": "array", "items": {"type": "number"}, "minItems": 1},
            "search": {"type": "string", "description": "a numeric manoeuvre key (depth_m) or events.<name>.<key>"},
            "range": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
            "resolution": {"type": "number", "exclusiveMinimum": 0},
            "coarse": {"type": "integer", "minimum": 2, "default": 8}
        }
    })
}

/// The `uncertainty` block (crate::campaign::uncertainty), at the top level or of a manoeuvre.
fn uncertainty_schema() -> Value {
    let positive = json!({"type": "number", "exclusiveMinimum": 0});
    json!({
        "type": "object", "additionalProperties": false,
        "required": ["samples", "coefficients"],
        "description": "uncertain coefficients: every case also runs N sampled vessels and reports P(pass) per requirement",
        "properties": {
            "samples": {"type": "integer", "minimum": 1, "description": "N sampled vessels (with method sobol: base samples, N (k + 2) runs)"},
            "method": {"enum": ["lhs", "sobol", "random"], "default": "lhs"},
            "seed": {"type": "integer", "minimum": 0, "default": 1},
            "confidence": {"type": "number", "exclusiveMinimum": 0.5, "exclusiveMaximum": 1, "default": 0.95},
            "traces": {"type": "integer", "minimum": 0, "default": 0, "description": "the first K samples keep their traces"},
            "coefficients": {
                "type": "object", "minProperties": 1,
                "description": "vessel-file key or glob pattern (hydrodynamics.M_*, cross_flow.Cd, vortex.Cl, mass.zG; a bare name is hydrodynamics.) -> distribution",
                "additionalProperties": {"oneOf": [
                    {"type": "object", "additionalProperties": false, "required": ["rel_sd"], "properties": {"rel_sd": positive}},
                    {"type": "object", "additionalProperties": false, "required": ["rel_range"], "properties": {"rel_range": positive}},
                    {"type": "object", "additionalProperties": false, "required": ["sd"], "properties": {"sd": positive}},
                    {"type": "object", "additionalProperties": false, "required": ["range"], "properties": {"range": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}}}
                ]}
            },
            "correlate": {"type": "array", "items": {"type": "array", "minItems": 3, "maxItems": 3,
                "prefixItems": [{"type": "string"}, {"type": "string"}, {"type": "number", "exclusiveMinimum": -1, "exclusiveMaximum": 1}]}}
        }
    })
}

/// The campaign schema (draft 2020-12).
pub fn campaign_schema() -> Value {
    let variants: Vec<Value> = Manoeuvre::KINDS
        .iter()
        .map(|kind| {
            json!({
                "if": {"properties": {"kind": {"const": kind}}, "required": ["kind"]},
                "then": {"properties": {
                    "with": with_schema(kind),
                    "sweep": sweep_schema(kind),
                    "cases": {"type": "array", "items": with_schema(kind)},
                    "requirements": {"type": "array", "items": {"$ref": "#/$defs/requirement",
                        "properties": {"metric": {"enum": metric_names(kind)}}}}
                }}
            })
        })
        .collect();
    let number = json!({"type": "number"});
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "subsim campaign",
        "type": "object",
        "required": ["vessel", "manoeuvres"],
        "additionalProperties": false,
        "properties": {
            "name": {"type": "string"},
            "description": {"type": "string"},
            "vessel": {"type": "string", "description": "vessel data file, relative to the campaign file"},
            "traces": {"enum": ["all", "failed", "none"], "description": "which cases write trace.csv and trace.mcap: all (default), failed (failed or did not complete), none"},
            "uncertainty": uncertainty_schema(),
            "budget": budget_schema(),
            "defaults": {
                "type": "object", "additionalProperties": false,
                "properties": {
                    "duration_s": number, "sample_s": number, "rtol": number, "fixed_step_s": number,
                    "cross_flow": {"type": "boolean"}, "vortex": {"type": "boolean"},
                    "depth_m": number, "heading_deg": number,
                    "start_trim": {"enum": ["zero", "neutral"]},
                    "surface_limit_m": number, "depth_limit_m": number,
                    "control": control_schema()
                }
            },
            "manoeuvres": {"type": "array", "items": {
                "type": "object", "required": ["name", "kind"], "additionalProperties": false,
                "properties": {
                    "name": {"type": "string", "pattern": "^[A-Za-z0-9._-]+$"},
                    "kind": {"enum": Manoeuvre::KINDS},
                    "with": {"type": "object"}, "sweep": {"type": "object"},
                    "cases": {"type": "array"}, "requirements": {"type": "array"},
                    "reference": reference_schema(),
                    "envelope": envelope_schema(),
                    "uncertainty": uncertainty_schema(),
                    "budget": budget_schema(),
                    "plots": plots_schema()
                },
                "allOf": variants
            }}
        },
        "$defs": {"requirement": {
            "type": "object", "required": ["id", "metric", "limit"], "additionalProperties": false,
            "properties": {
                "id": {"type": "string", "pattern": "^[A-Za-z0-9._-]+$"},
                "metric": {"type": "string"},
                "limit": {"type": "string", "description": "e.g. \"<= 5 L\", \"<= clamp(5 + 0.5*L/V, 10, 20) deg\""},
                "source": {"type": "string"},
                "severity": {"enum": ["required", "advisory"]},
                "probability": {"type": "string", "pattern": "^\\s*>=", "description": "with an uncertainty block: the verdict passes only if the lower bound of P(pass) meets it, e.g. \">= 0.95\""}
            }
        }}
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manoeuvre::Manoeuvre;

    #[test]
    fn every_kind_has_a_schema_entry_with_its_keys_and_metrics() {
        let schema = campaign_schema();
        let entry = &schema["properties"]["manoeuvres"]["items"];
        let kinds = entry["properties"]["kind"]["enum"].as_array().unwrap();
        let variants = entry["allOf"].as_array().unwrap();
        assert_eq!(variants.len(), Manoeuvre::KINDS.len());
        for info in Manoeuvre::REGISTRY {
            assert!(kinds.iter().any(|k| k == info.kind), "{}", info.kind);
            let v = variants
                .iter()
                .find(|v| v["if"]["properties"]["kind"]["const"] == info.kind)
                .unwrap_or_else(|| panic!("{}: no schema entry", info.kind));
            let with = &v["then"]["properties"]["with"]["properties"];
            for key in info.keys {
                assert!(with.get(key.name).is_some(), "{}: {}", info.kind, key.name);
            }
            let metrics = &v["then"]["properties"]["requirements"]["items"]["properties"]["metric"];
            let metrics = metrics["enum"].as_array().unwrap();
            assert!(
                metrics.iter().any(|m| m == "max_depth_change_m"),
                "{}",
                info.kind
            );
            assert_eq!(
                metrics.len(),
                crate::campaign::evaluate::metric_names(info.kind).len()
            );
        }
    }
}
