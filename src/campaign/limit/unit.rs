//! Units of limits and metrics, and conversion between them.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::manoeuvre::start::KNOT;

/// A unit a limit or a metric can be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Unit {
    #[serde(rename = "m")]
    Metre,
    #[serde(rename = "deg")]
    Degree,
    #[serde(rename = "s")]
    Second,
    #[serde(rename = "kn")]
    Knot,
    #[serde(rename = "m/s")]
    MetrePerSecond,
    #[serde(rename = "rpm")]
    Rpm,
    #[serde(rename = "kN m")]
    KiloNewtonMetre,
    #[serde(rename = "kg")]
    Kilogram,
    #[serde(rename = "m3")]
    CubicMetre,
    #[serde(rename = "%")]
    Percent,
    #[serde(rename = "-")]
    Dimensionless,
}

/// What a unit measures; only units of the same quantity convert into each other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Length,
    Angle,
    Time,
    Speed,
    ShaftSpeed,
    Torque,
    Mass,
    Volume,
    Ratio,
}

impl Unit {
    /// The unit of a metric, from its name's suffix: `_m` m, `_deg` deg, `_s` s, `_kn` kn,
    /// `_mps` m/s, `_rpm` rpm, `_knm` kN m, `_kg` kg, `_m3` m3 (ballast: air used, volumes
    /// blown and flooded), `_pct` %, anything else dimensionless.
    pub fn of_metric(metric: &str) -> Unit {
        const SUFFIXES: [(&str, Unit); 10] = [
            ("_kg", Unit::Kilogram),
            ("_m3", Unit::CubicMetre),
            ("_mps", Unit::MetrePerSecond),
            ("_knm", Unit::KiloNewtonMetre),
            ("_deg", Unit::Degree),
            ("_rpm", Unit::Rpm),
            ("_pct", Unit::Percent),
            ("_kn", Unit::Knot),
            ("_m", Unit::Metre),
            ("_s", Unit::Second),
        ];
        SUFFIXES
            .iter()
            .find(|(suffix, _)| metric.ends_with(suffix))
            .map_or(Unit::Dimensionless, |&(_, unit)| unit)
    }

    /// The symbol as written in files and reports (`kN m` for torque, `-` for dimensionless).
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Degree => "deg",
            Unit::Second => "s",
            Unit::Knot => "kn",
            Unit::MetrePerSecond => "m/s",
            Unit::Rpm => "rpm",
            Unit::KiloNewtonMetre => "kN m",
            Unit::Kilogram => "kg",
            Unit::CubicMetre => "m3",
            Unit::Percent => "%",
            Unit::Dimensionless => "-",
        }
    }

    /// The factor `f` with `value in to = value in self * f`, or `None` when the units measure
    /// different quantities.
    pub fn factor_to(self, to: Unit) -> Option<f64> {
        (self.quantity() == to.quantity()).then(|| self.in_base() / to.in_base())
    }

    fn quantity(self) -> Quantity {
        match self {
            Unit::Metre => Quantity::Length,
            Unit::Degree => Quantity::Angle,
            Unit::Second => Quantity::Time,
            Unit::Knot | Unit::MetrePerSecond => Quantity::Speed,
            Unit::Rpm => Quantity::ShaftSpeed,
            Unit::KiloNewtonMetre => Quantity::Torque,
            Unit::Kilogram => Quantity::Mass,
            Unit::CubicMetre => Quantity::Volume,
            Unit::Percent | Unit::Dimensionless => Quantity::Ratio,
        }
    }

    /// Size of the unit in its quantity's base unit (m/s for speeds, 1 for ratios).
    fn in_base(self) -> f64 {
        match self {
            Unit::Knot => KNOT,
            Unit::Percent => 0.01,
            _ => 1.0,
        }
    }

    /// "in m", or "dimensionless": for messages.
    pub(super) fn phrase(self) -> String {
        match self {
            Unit::Dimensionless => "dimensionless".to_string(),
            u => format!("in {u}"),
        }
    }

    pub(super) fn from_symbol(word: &str) -> Option<Unit> {
        Some(match word {
            "m" => Unit::Metre,
            "deg" => Unit::Degree,
            "s" => Unit::Second,
            "kn" => Unit::Knot,
            "m/s" => Unit::MetrePerSecond,
            "rpm" => Unit::Rpm,
            "kNm" | "kN m" => Unit::KiloNewtonMetre,
            "kg" => Unit::Kilogram,
            "m3" => Unit::CubicMetre,
            "%" => Unit::Percent,
            "-" => Unit::Dimensionless,
            _ => return None,
        })
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}
