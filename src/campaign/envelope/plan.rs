//! The `envelope` key of a manoeuvre as written ([`EnvelopeSpec`]), validated into an
//! [`EnvelopePlan`]: the searched key, its range and sampling, the speeds, and the case every
//! run of the search copies.
//!
//! The runs of a search start from the manoeuvre's `defaults` and `with` keys; the envelope sets
//! `speed_kn` and the searched key. The manoeuvre's `sweep` and `cases` are not part of the
//! envelope (they run as the normal cases), and neither may set `speed_kn` or the searched key:
//! which of the two values counts would be a guess, so it is an error.

use serde_json::{Map, Value};
use serde_saphyr::{Location, Spanned};

use super::search::SearchRange;
use crate::campaign::case::Case;
use crate::campaign::requirement::Severity;
use crate::campaign::schema::key_schema;
use crate::campaign::spec::{EnvelopeSpec, ManoeuvreEntrySpec, RUN_KEYS};
use crate::manoeuvre::Manoeuvre;

/// Default number of coarse samples.
pub const DEFAULT_COARSE: i64 = 8;

/// Most coarse samples a search may ask for.
pub const MAX_COARSE: i64 = 10_000;

/// A key path inside a case's manoeuvre keys.
#[derive(Debug, Clone, PartialEq)]
pub enum SearchKey {
    /// A key of the manoeuvre (`depth_m`).
    Top(String),
    /// A key inside the event named `event`, possibly nested (`delay_s`, `flood.hole_area_m2`).
    Event { event: String, path: Vec<String> },
}

impl SearchKey {
    /// Parses `depth_m` or `events.<name>.<key>[.<key>...]`.
    pub fn parse(text: &str) -> Result<SearchKey, String> {
        let parts: Vec<&str> = text.split('.').collect();
        if parts.iter().any(|p| p.is_empty()) {
            return Err(format!(
                "`{text}`: expected a key path like `depth_m` or `events.<name>.delay_s`"
            ));
        }
        match parts.as_slice() {
            [key] => Ok(SearchKey::Top((*key).to_string())),
            ["events", event, rest @ ..] if !rest.is_empty() => Ok(SearchKey::Event {
                event: (*event).to_string(),
                path: rest.iter().map(|s| (*s).to_string()).collect(),
            }),
            _ => Err(format!(
                "`{text}`: expected a key of the manoeuvre (`depth_m`) or of a named event (`events.<name>.delay_s`)"
            )),
        }
    }

    /// The manoeuvre key the path starts with (`events` for an event key).
    pub fn top(&self) -> &str {
        match self {
            SearchKey::Top(k) => k,
            SearchKey::Event { .. } => "events",
        }
    }

    /// The last key of the path, which names the unit.
    pub fn leaf(&self) -> &str {
        match self {
            SearchKey::Top(k) => k,
            SearchKey::Event { path, .. } => path.last().map_or("", String::as_str),
        }
    }

    /// Sets the key to `value` in `params`, the manoeuvre keys of a case.
    pub fn apply(&self, params: &mut Map<String, Value>, value: f64) -> Result<(), String> {
        let number = Value::from(value);
        match self {
            SearchKey::Top(k) => {
                params.insert(k.clone(), number);
                Ok(())
            }
            SearchKey::Event { event, path } => {
                let events = params
                    .get_mut("events")
                    .and_then(Value::as_array_mut)
                    .ok_or_else(|| "the manoeuvre has no `events` list".to_string())?;
                let mut at = events
                    .iter_mut()
                    .find(|e| e.get("name").and_then(Value::as_str) == Some(event.as_str()))
                    .ok_or_else(|| format!("no event is named `{event}`"))?;
                for (i, key) in path.iter().enumerate() {
                    let map = at.as_object_mut().ok_or_else(|| {
                        format!("`{key}` is inside a value that is not a mapping")
                    })?;
                    if i + 1 == path.len() {
                        if let Some(old) = map.get(key)
                            && !old.is_number()
                        {
                            return Err(format!("`{key}` is {old}, not a number"));
                        }
                        map.insert(key.clone(), number);
                        return Ok(());
                    }
                    at = map
                        .entry(key.clone())
                        .or_insert_with(|| Value::Object(Map::new()));
                }
                Ok(())
            }
        }
    }
}

/// The unit of a key, from its name (`_m`, `_s`, `_deg`, `_kn`, `_m2`, `rpm`), or `kind_unit`
/// (the registry's) for a manoeuvre key.
pub fn unit_of(key: &str, kind_unit: Option<&str>) -> String {
    if let Some(u) = kind_unit.filter(|u| !u.is_empty()) {
        return u.to_string();
    }
    let suffixes = [
        ("_m2", "m^2"),
        ("_m3", "m^3"),
        ("_mps", "m/s"),
        ("_deg", "deg"),
        ("_kn", "kn"),
        ("_rpm", "rpm"),
        ("_m", "m"),
        ("_s", "s"),
    ];
    if key == "rpm" {
        return "rpm".into();
    }
    suffixes
        .iter()
        .find(|(s, _)| key.ends_with(s))
        .map_or_else(String::new, |(_, u)| (*u).to_string())
}

/// An `envelope` whose keys are valid, before its base case is resolved.
#[derive(Debug, Clone)]
pub struct CheckedEnvelope {
    /// The key path as written (`depth_m`, `events.crew.delay_s`).
    pub search_text: String,
    pub search: SearchKey,
    /// Unit of the searched key (of the range, the resolution and every value found).
    pub unit: String,
    pub range: SearchRange,
    /// One search per speed [kn], in the order written.
    pub speeds_kn: Vec<f64>,
}

impl CheckedEnvelope {
    /// Sets `speed_kn` and the searched key in `params`, the manoeuvre keys of a case.
    pub fn set(
        &self,
        params: &mut Map<String, Value>,
        speed_kn: f64,
        value: f64,
    ) -> Result<(), String> {
        params.insert("speed_kn".into(), Value::from(speed_kn));
        self.search.apply(params, value)
    }
}

/// A validated envelope of one manoeuvre.
#[derive(Debug, Clone)]
pub struct EnvelopePlan {
    /// Index into [`crate::campaign::plan::Campaign::manoeuvres`].
    pub manoeuvre: usize,
    pub name: String,
    pub kind: String,
    pub search_text: String,
    pub search: SearchKey,
    /// Unit of the searched key.
    pub unit: String,
    pub range: SearchRange,
    /// [kn], in the order written.
    pub speeds_kn: Vec<f64>,
    checked: CheckedEnvelope,
    /// The case every run copies, with `speed_kn` and the searched key replaced.
    base: Case,
}

impl EnvelopePlan {
    /// The plan of the checked envelope `checked` of manoeuvre `manoeuvre` (named `name`, of kind
    /// `kind`), whose runs copy `base`.
    pub fn new(checked: CheckedEnvelope, base: Case, name: &str, kind: &str) -> EnvelopePlan {
        EnvelopePlan {
            manoeuvre: base.manoeuvre,
            name: name.to_string(),
            kind: kind.to_string(),
            search_text: checked.search_text.clone(),
            search: checked.search.clone(),
            unit: checked.unit.clone(),
            range: checked.range,
            speeds_kn: checked.speeds_kn.clone(),
            checked,
            base,
        }
    }

    /// The case of one run: the base with `speed_kn` = `speed_kn` and the key = `value`.
    pub fn case_at(&self, speed_kn: f64, value: f64) -> Result<Case, String> {
        let mut params = self.base.params.clone();
        self.checked.set(&mut params, speed_kn, value)?;
        let spec = Manoeuvre::from_kind_value(&self.kind, &Value::Object(params.clone()))
            .map_err(|e| e.to_string())?;
        Ok(Case {
            // Out of the campaign's case range: the run is prepared anew, never taking a case's
            // preparation (`Campaign::prepared`).
            index: usize::MAX,
            id: format!(
                "{}-envelope-speed_kn={speed_kn}-{}={value}",
                self.name, self.search_text
            ),
            params,
            spec,
            ..self.base.clone()
        })
    }
}

/// A problem: where, the YAML path, the message.
pub type EnvelopeProblem = (Location, String, String);

/// Checks the keys of the `envelope` of manoeuvre entry `e` (at YAML path `at`, kind `kind`),
/// reporting every problem at once.
pub fn check_envelope(
    at: &str,
    e: &ManoeuvreEntrySpec,
    env: &Spanned<EnvelopeSpec>,
    kind: &str,
) -> Result<CheckedEnvelope, Vec<EnvelopeProblem>> {
    let mut problems: Vec<EnvelopeProblem> = Vec::new();
    let mut problem = |loc: &Location, path: String, message: String| {
        problems.push((*loc, path, message));
    };
    let s = &env.value;
    let eat = format!("{at}.envelope");
    let speeds = &s.speeds_kn;
    if speeds.value.is_empty() {
        problem(
            &speeds.referenced,
            format!("{eat}.speeds_kn"),
            "expected a non-empty list of speeds [kn]".into(),
        );
    }
    for (i, v) in speeds.value.iter().enumerate() {
        if !v.is_finite() {
            problem(
                &speeds.referenced,
                format!("{eat}.speeds_kn[{i}]"),
                format!("expected a finite speed [kn], found {v}"),
            );
        } else if speeds.value[..i].contains(v) {
            problem(
                &speeds.referenced,
                format!("{eat}.speeds_kn[{i}]"),
                format!("speed {v} kn is listed twice"),
            );
        }
    }
    let search = match SearchKey::parse(&s.search.value) {
        Ok(k) => Some(k),
        Err(m) => {
            problem(&s.search.referenced, format!("{eat}.search"), m);
            None
        }
    };
    let info = Manoeuvre::kind_info(kind);
    let kind_key = |name: &str| info.and_then(|i| i.keys.iter().find(|k| k.name == name));
    let mut unit = String::new();
    if let Some(k) = &search {
        let bad = |m: String| (s.search.referenced, format!("{eat}.search"), m);
        let wrong = match k {
            SearchKey::Top(name) if name == "speed_kn" => Some(bad(
                "`speed_kn` is the envelope's other axis (`speeds_kn`), not a searched key".into(),
            )),
            SearchKey::Top(name) if RUN_KEYS.contains(&name.as_str()) => Some(bad(format!(
                "`{name}` is a run setting, not a manoeuvre key: an envelope searches a key of the manoeuvre"
            ))),
            SearchKey::Top(name) if kind_key(name).is_none() => Some(bad(format!(
                "`{name}` is not a key of a {kind} (keys: {})",
                crate::campaign::schema::kind_keys(kind).join(", ")
            ))),
            SearchKey::Top(name) if key_schema(name)["type"] != "number" => Some(bad(format!(
                "`{name}` is not a numeric key: an envelope searches a number"
            ))),
            SearchKey::Event { .. } if kind_key("events").is_none() => {
                Some(bad(format!("a {kind} has no events")))
            }
            _ => None,
        };
        if let Some((loc, path, m)) = wrong {
            problem(&loc, path, m);
        }
        unit = unit_of(k.leaf(), kind_key(k.leaf()).map(|k| k.unit));
    }
    let range = &s.range;
    let (lo, hi) = match range.value.as_slice() {
        [lo, hi] if lo.is_finite() && hi.is_finite() && lo < hi => (*lo, *hi),
        _ => {
            problem(
                &range.referenced,
                format!("{eat}.range"),
                format!(
                    "expected [LO, HI] with LO < HI, two finite numbers in {}, found {:?}",
                    if unit.is_empty() {
                        "the key's unit"
                    } else {
                        &unit
                    },
                    range.value
                ),
            );
            (0.0, 1.0)
        }
    };
    let resolution = s.resolution.value;
    if !(resolution > 0.0 && resolution.is_finite()) {
        problem(
            &s.resolution.referenced,
            format!("{eat}.resolution"),
            format!("expected a positive number, found {resolution}"),
        );
    }
    let coarse = s.coarse.as_ref().map_or(DEFAULT_COARSE, |c| c.value);
    if let Some(c) = &s.coarse
        && !(2..=MAX_COARSE).contains(&c.value)
    {
        problem(
            &c.referenced,
            format!("{eat}.coarse"),
            format!(
                "expected an integer from 2 to {MAX_COARSE}, found {}",
                c.value
            ),
        );
    }
    if !e
        .requirements
        .iter()
        .any(|r| r.value.severity == Severity::Required)
    {
        problem(
            &env.referenced,
            eat.clone(),
            "an envelope is the band where every required criterion passes: give the manoeuvre at least one required requirement".into(),
        );
    }
    if let Some(r) = &e.reference {
        problem(
            &r.referenced,
            format!("{at}.reference"),
            "a manoeuvre with a reference cannot have an envelope: the reference belongs to one case".into(),
        );
    }
    match search {
        Some(search) if problems.is_empty() => Ok(CheckedEnvelope {
            search_text: s.search.value.clone(),
            search,
            unit,
            range: SearchRange {
                lo,
                hi,
                resolution,
                coarse: coarse as usize,
            },
            speeds_kn: speeds.value.clone(),
        }),
        _ => Err(problems),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_paths_parse_into_manoeuvre_and_event_keys() {
        assert_eq!(
            SearchKey::parse("depth_m"),
            Ok(SearchKey::Top("depth_m".into()))
        );
        assert_eq!(
            SearchKey::parse("events.crew.delay_s"),
            Ok(SearchKey::Event {
                event: "crew".into(),
                path: vec!["delay_s".into()]
            })
        );
        assert!(SearchKey::parse("events.crew").is_err());
        assert!(SearchKey::parse("depth_m.").is_err());
        assert!(SearchKey::parse("with.depth_m").is_err());
    }

    #[test]
    fn an_event_key_is_set_in_the_named_event_only() {
        let mut params = serde_json::json!({"events": [
            {"name": "jam", "at_s": 0},
            {"name": "crew", "after": "jam", "delay_s": 5, "stern_deg": -20}
        ]});
        let key = SearchKey::parse("events.crew.delay_s").unwrap();
        key.apply(params.as_object_mut().unwrap(), 12.5).unwrap();
        assert_eq!(params["events"][1]["delay_s"], 12.5);
        assert_eq!(params["events"][0].get("delay_s"), None);
        let missing = SearchKey::parse("events.nobody.delay_s").unwrap();
        assert!(missing.apply(params.as_object_mut().unwrap(), 1.0).is_err());
        let text = SearchKey::parse("events.crew.after").unwrap();
        assert!(text.apply(params.as_object_mut().unwrap(), 1.0).is_err());
    }

    #[test]
    fn units_come_from_the_key_name() {
        assert_eq!(unit_of("delay_s", None), "s");
        assert_eq!(unit_of("hole_area_m2", None), "m^2");
        assert_eq!(unit_of("depth_m", Some("m")), "m");
        assert_eq!(unit_of("rpm", None), "rpm");
    }
}
