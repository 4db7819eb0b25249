//! The `control` key as a campaign or `--set` writes it: `off`, or
//! `{depth: hold | M, heading: hold | DEG, pitch_max_deg, rudder_max_deg, gains: auto | {...},
//! depth_reserve_deg}`.
//!
//! Read with hand-written visitors (no `untagged` enum), so an error points at the bad value.

use std::fmt;

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::ser::{SerializeMap, Serializer};
use serde::{Deserialize, Serialize};

/// The `control` key.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ControlSpec {
    /// Open loop (the default).
    #[default]
    Off,
    /// The autopilots of [`Orders`].
    On(Box<Orders>),
}

/// What the autopilots hold or follow.
#[derive(Debug, Clone, PartialEq)]
pub struct Orders {
    /// Depth order; `None` leaves the planes to the manoeuvre.
    pub depth: Option<Order>,
    /// Heading order; `None` leaves the rudder to the manoeuvre.
    pub heading: Option<Order>,
    /// Largest pitch the depth autopilot orders [deg] (default 10).
    pub pitch_max_deg: f64,
    /// Largest rudder the heading autopilot orders [deg] (default 20).
    pub rudder_max_deg: f64,
    /// `auto` (designed on the linearised model) or explicit gains.
    pub gains: GainsSpec,
    /// On the x stern, the travel the depth autopilot's delta_s keeps against the manoeuvre's
    /// rudder [deg] (default 0: the manoeuvre's rudder keeps priority in full).
    pub depth_reserve_deg: f64,
}

impl Default for Orders {
    fn default() -> Self {
        Orders {
            depth: None,
            heading: None,
            pitch_max_deg: 10.0,
            rudder_max_deg: 20.0,
            gains: GainsSpec::Auto,
            depth_reserve_deg: 0.0,
        }
    }
}

/// `hold` (the start value) or an ordered value (depth [m], heading [deg] from the initial
/// course).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Order {
    Hold,
    Value(f64),
}

/// `gains: auto` or explicit state-feedback gains.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum GainsSpec {
    #[default]
    Auto,
    Explicit(ExplicitGains),
}

/// Explicit gains, SI per state (see [`crate::autopilot::Gains`] for the state order).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExplicitGains {
    /// delta_s row over [w, q, theta, z, int z, delta_s, delta_b] [rad per SI unit].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stern: Option<[f64; 7]>,
    /// delta_b row over [w, q, theta, z, int z, delta_s, delta_b].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bow: Option<[f64; 7]>,
    /// delta_r row over [v, p, r, phi, psi, int psi, delta_r].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rudder: Option<[f64; 7]>,
}

impl Serialize for Order {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Order::Hold => s.serialize_str("hold"),
            Order::Value(x) => s.serialize_f64(*x),
        }
    }
}

impl<'de> Deserialize<'de> for Order {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Order;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`hold` or a number")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Order, E> {
                match v {
                    "hold" => Ok(Order::Hold),
                    _ => v
                        .parse::<f64>()
                        .map(Order::Value)
                        .map_err(|_| E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Order, E> {
                Ok(Order::Value(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Order, E> {
                Ok(Order::Value(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Order, E> {
                Ok(Order::Value(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

impl Serialize for GainsSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            GainsSpec::Auto => s.serialize_str("auto"),
            GainsSpec::Explicit(g) => g.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for GainsSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = GainsSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`auto` or a map with `stern`, `bow`, `rudder` gain rows")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<GainsSpec, E> {
                match v {
                    "auto" => Ok(GainsSpec::Auto),
                    _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
            fn visit_map<M: MapAccess<'de>>(self, m: M) -> Result<GainsSpec, M::Error> {
                ExplicitGains::deserialize(de::value::MapAccessDeserializer::new(m))
                    .map(GainsSpec::Explicit)
            }
        }
        d.deserialize_any(V)
    }
}

const ORDER_KEYS: &[&str] = &[
    "depth",
    "heading",
    "pitch_max_deg",
    "rudder_max_deg",
    "gains",
    "depth_reserve_deg",
];

impl Serialize for ControlSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ControlSpec::Off => s.serialize_str("off"),
            ControlSpec::On(o) => {
                let mut m = s.serialize_map(None)?;
                if let Some(d) = &o.depth {
                    m.serialize_entry("depth", d)?;
                }
                if let Some(h) = &o.heading {
                    m.serialize_entry("heading", h)?;
                }
                m.serialize_entry("pitch_max_deg", &o.pitch_max_deg)?;
                m.serialize_entry("rudder_max_deg", &o.rudder_max_deg)?;
                m.serialize_entry("gains", &o.gains)?;
                if o.depth_reserve_deg != 0.0 {
                    m.serialize_entry("depth_reserve_deg", &o.depth_reserve_deg)?;
                }
                m.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for ControlSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ControlSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`off` or a map with `depth`, `heading`, `pitch_max_deg`, `rudder_max_deg`, `gains`, `depth_reserve_deg`")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<ControlSpec, E> {
                match v {
                    "off" => Ok(ControlSpec::Off),
                    _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
            /// `off` unquoted is a YAML 1.1 boolean: `false` reads as `off`.
            fn visit_bool<E: de::Error>(self, v: bool) -> Result<ControlSpec, E> {
                if v {
                    Err(E::invalid_value(de::Unexpected::Bool(v), &self))
                } else {
                    Ok(ControlSpec::Off)
                }
            }
            fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<ControlSpec, M::Error> {
                let mut o = Orders::default();
                let mut seen: Vec<String> = Vec::new();
                while let Some(key) = m.next_key::<String>()? {
                    if seen.contains(&key) {
                        return Err(de::Error::custom(format!("duplicate key `{key}`")));
                    }
                    match key.as_str() {
                        "depth" => o.depth = Some(m.next_value()?),
                        "heading" => o.heading = Some(m.next_value()?),
                        "pitch_max_deg" => o.pitch_max_deg = m.next_value()?,
                        "rudder_max_deg" => o.rudder_max_deg = m.next_value()?,
                        "gains" => o.gains = m.next_value()?,
                        "depth_reserve_deg" => o.depth_reserve_deg = m.next_value()?,
                        other => return Err(de::Error::unknown_field(other, ORDER_KEYS)),
                    }
                    seen.push(key);
                }
                Ok(ControlSpec::On(Box::new(o)))
            }
        }
        d.deserialize_any(V)
    }
}

impl ControlSpec {
    /// Whether any autopilot is on.
    pub fn is_on(&self) -> bool {
        matches!(self, ControlSpec::On(o) if o.depth.is_some() || o.heading.is_some())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(s: &str) -> Result<ControlSpec, String> {
        serde_json::from_str(s).map_err(|e| e.to_string())
    }

    #[test]
    fn off_hold_values_and_defaults_read_back() {
        assert_eq!(read("\"off\"").unwrap(), ControlSpec::Off);
        let ControlSpec::On(o) = read(r#"{"depth": "hold", "heading": 45}"#).unwrap() else {
            panic!()
        };
        assert_eq!(o.depth, Some(Order::Hold));
        assert_eq!(o.heading, Some(Order::Value(45.0)));
        assert_eq!(o.pitch_max_deg, 10.0);
        assert_eq!(o.rudder_max_deg, 20.0);
        assert_eq!(o.gains, GainsSpec::Auto);
        let back = serde_json::to_string(&ControlSpec::On(o.clone())).unwrap();
        assert_eq!(read(&back).unwrap(), ControlSpec::On(o));
    }

    #[test]
    fn bad_values_are_named() {
        assert!(read("\"on\"").unwrap_err().contains("`off`"));
        assert!(read(r#"{"depht": 1}"#).unwrap_err().contains("depht"));
        assert!(read(r#"{"depth": "keep"}"#).unwrap_err().contains("hold"));
        assert!(read(r#"{"gains": {"stern": [1, 2]}}"#).is_err());
    }
}
