//! Units of the legacy simulator's columns and their conversion to the SI table of
//! [`ReferenceSeries`](super::ReferenceSeries) (angles rad, rates rad/s, torque N m, n rpm).

use std::fmt;
use std::str::FromStr;

/// What a legacy column measures; a unit must measure the same thing as its column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Time,
    Length,
    Angle,
    AngularRate,
    Speed,
    Torque,
    RotationRate,
    Dimensionless,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::Time => "a time",
            Quantity::Length => "a length",
            Quantity::Angle => "an angle",
            Quantity::AngularRate => "an angular rate",
            Quantity::Speed => "a speed",
            Quantity::Torque => "a torque",
            Quantity::RotationRate => "a propeller speed",
            Quantity::Dimensionless => "dimensionless",
        })
    }
}

/// A unit a legacy column may be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// `s`
    Second,
    /// `m`
    Metre,
    /// `deg`
    Degree,
    /// `rad`
    Radian,
    /// `deg/s`
    DegreePerSecond,
    /// `rad/s`
    RadianPerSecond,
    /// `m/s`
    MetrePerSecond,
    /// `kn` (1852 m per hour)
    Knot,
    /// `Nm` (also `N m`, `N*m`)
    NewtonMetre,
    /// `kNm` (also `kN m`, `kN*m`)
    KilonewtonMetre,
    /// `rpm` (also `1/min`)
    Rpm,
    /// `rps` (also `1/s`)
    Rps,
    /// `-` (also empty brackets)
    Dimensionless,
}

/// Every unit, for listing in error messages.
pub const UNITS: [Unit; 13] = [
    Unit::Second,
    Unit::Metre,
    Unit::Degree,
    Unit::Radian,
    Unit::DegreePerSecond,
    Unit::RadianPerSecond,
    Unit::MetrePerSecond,
    Unit::Knot,
    Unit::NewtonMetre,
    Unit::KilonewtonMetre,
    Unit::Rpm,
    Unit::Rps,
    Unit::Dimensionless,
];

impl Unit {
    /// The spelling used in headers and in messages.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Second => "s",
            Unit::Metre => "m",
            Unit::Degree => "deg",
            Unit::Radian => "rad",
            Unit::DegreePerSecond => "deg/s",
            Unit::RadianPerSecond => "rad/s",
            Unit::MetrePerSecond => "m/s",
            Unit::Knot => "kn",
            Unit::NewtonMetre => "Nm",
            Unit::KilonewtonMetre => "kNm",
            Unit::Rpm => "rpm",
            Unit::Rps => "rps",
            Unit::Dimensionless => "-",
        }
    }

    /// What the unit measures.
    pub fn quantity(self) -> Quantity {
        match self {
            Unit::Second => Quantity::Time,
            Unit::Metre => Quantity::Length,
            Unit::Degree | Unit::Radian => Quantity::Angle,
            Unit::DegreePerSecond | Unit::RadianPerSecond => Quantity::AngularRate,
            Unit::MetrePerSecond | Unit::Knot => Quantity::Speed,
            Unit::NewtonMetre | Unit::KilonewtonMetre => Quantity::Torque,
            Unit::Rpm | Unit::Rps => Quantity::RotationRate,
            Unit::Dimensionless => Quantity::Dimensionless,
        }
    }

    /// A value in this unit, converted to the crate's internal unit of its quantity
    /// (s, m, rad, rad/s, m/s, N m, rpm, -).
    pub fn to_internal(self, x: f64) -> f64 {
        match self {
            Unit::Degree | Unit::DegreePerSecond => x.to_radians(),
            Unit::Knot => x * crate::physics::units::KNOT,
            Unit::KilonewtonMetre => x * 1000.0,
            Unit::Rps => x * 60.0,
            Unit::Second
            | Unit::Metre
            | Unit::Radian
            | Unit::RadianPerSecond
            | Unit::MetrePerSecond
            | Unit::NewtonMetre
            | Unit::Rpm
            | Unit::Dimensionless => x,
        }
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// A unit name that is not one of [`UNITS`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown unit `{0}` (known: s, m, deg, rad, deg/s, rad/s, m/s, kn, Nm, kNm, rpm, rps, -)")]
pub struct UnknownUnit(pub String);

impl FromStr for Unit {
    type Err = UnknownUnit;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let found = UNITS.iter().copied().find(|u| u.symbol() == t);
        found
            .or(match t {
                "N m" | "N*m" | "N.m" => Some(Unit::NewtonMetre),
                "kN m" | "kN*m" | "kN.m" => Some(Unit::KilonewtonMetre),
                "1/min" => Some(Unit::Rpm),
                "1/s" => Some(Unit::Rps),
                "" => Some(Unit::Dimensionless),
                _ => None,
            })
            .ok_or_else(|| UnknownUnit(t.to_string()))
    }
}

/// One column of the legacy layout (thesis Sec. 6, docs/model.md Sec. 12).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegacyColumn {
    /// Name as the legacy header spells it (`psi`, `-psi`, `d1`).
    pub name: &'static str,
    /// The trace channel it fills (`psi_deg`), `None` for the time and the redundant `-psi`,
    /// `-ds` columns, which are read and checked as numbers but not kept.
    pub channel: Option<&'static str>,
    /// What it measures.
    pub quantity: Quantity,
    /// Its unit in the example files (`reference/*/ *.legacy.txt`).
    pub standard_unit: Unit,
}

const fn col(
    name: &'static str,
    channel: Option<&'static str>,
    quantity: Quantity,
    standard_unit: Unit,
) -> LegacyColumn {
    LegacyColumn {
        name,
        channel,
        quantity,
        standard_unit,
    }
}

use Quantity as Q;

/// The 24 legacy columns in file order:
/// `t x0 y0 z0 psi d1 d2 d3 d4 u v phi ds dr V -psi -ds beta theta r db Q n J`.
pub const LEGACY_COLUMNS: [LegacyColumn; 24] = [
    col("t", None, Q::Time, Unit::Second),
    col("x0", Some("x0_m"), Q::Length, Unit::Metre),
    col("y0", Some("y0_m"), Q::Length, Unit::Metre),
    col("z0", Some("z0_m"), Q::Length, Unit::Metre),
    col("psi", Some("psi_deg"), Q::Angle, Unit::Degree),
    col("d1", Some("delta1_deg"), Q::Angle, Unit::Degree),
    col("d2", Some("delta2_deg"), Q::Angle, Unit::Degree),
    col("d3", Some("delta3_deg"), Q::Angle, Unit::Degree),
    col("d4", Some("delta4_deg"), Q::Angle, Unit::Degree),
    col("u", Some("u_mps"), Q::Speed, Unit::MetrePerSecond),
    col("v", Some("v_mps"), Q::Speed, Unit::MetrePerSecond),
    col("phi", Some("phi_deg"), Q::Angle, Unit::Degree),
    col("ds", Some("ds_deg"), Q::Angle, Unit::Degree),
    col("dr", Some("dr_deg"), Q::Angle, Unit::Degree),
    col("V", Some("V_mps"), Q::Speed, Unit::MetrePerSecond),
    col("-psi", None, Q::Angle, Unit::Degree),
    col("-ds", None, Q::Angle, Unit::Degree),
    col("beta", Some("beta_deg"), Q::Angle, Unit::Degree),
    col("theta", Some("theta_deg"), Q::Angle, Unit::Degree),
    col("r", Some("r_degps"), Q::AngularRate, Unit::DegreePerSecond),
    col("db", Some("deltab_deg"), Q::Angle, Unit::Degree),
    col("Q", Some("Q_Nm"), Q::Torque, Unit::NewtonMetre),
    col("n", Some("n_rpm"), Q::RotationRate, Unit::Rpm),
    col("J", Some("J"), Q::Dimensionless, Unit::Dimensionless),
];

/// The position of legacy column `name` in [`LEGACY_COLUMNS`].
pub fn legacy_column_index(name: &str) -> Option<usize> {
    LEGACY_COLUMNS.iter().position(|c| c.name == name)
}

/// Why a unit cannot be given to a legacy column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UnitsError {
    #[error(
        "units map: `{0}` is not a legacy column (columns: t x0 y0 z0 psi d1 d2 d3 d4 u v phi ds dr V -psi -ds beta theta r db Q n J)"
    )]
    UnknownColumn(String),
    #[error("units map: `{column}`: {source}")]
    UnknownUnit {
        column: String,
        #[source]
        source: UnknownUnit,
    },
    #[error("units map: `{column}`: `{unit}` is {}, but `{column}` is {quantity}", unit.quantity())]
    WrongQuantity {
        column: String,
        unit: Unit,
        quantity: Quantity,
    },
}

/// The unit of every legacy column, for files without a `#` header line.
///
/// Starts from [`LegacyUnits::standard`] (the units of the example files: s, m, deg, deg/s, m/s,
/// Nm, rpm); the caller overrides the columns its file writes differently, e.g.
/// `LegacyUnits::from_pairs([("psi", "rad"), ("n", "rps"), ("Q", "kNm")])`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LegacyUnits {
    units: [Unit; 24],
}

impl Default for LegacyUnits {
    fn default() -> Self {
        Self::standard()
    }
}

impl LegacyUnits {
    /// The units the example files' headers name.
    pub fn standard() -> Self {
        LegacyUnits {
            units: LEGACY_COLUMNS.map(|c| c.standard_unit),
        }
    }

    /// Set the unit of `column` (a legacy name such as `psi` or `-ds`); builder form.
    pub fn with(mut self, column: &str, unit: Unit) -> Result<Self, UnitsError> {
        self.set(column, unit)?;
        Ok(self)
    }

    /// Set the unit of `column`.
    pub fn set(&mut self, column: &str, unit: Unit) -> Result<(), UnitsError> {
        let i = legacy_column_index(column)
            .ok_or_else(|| UnitsError::UnknownColumn(column.to_string()))?;
        let quantity = LEGACY_COLUMNS[i].quantity;
        if unit.quantity() != quantity {
            return Err(UnitsError::WrongQuantity {
                column: column.to_string(),
                unit,
                quantity,
            });
        }
        self.units[i] = unit;
        Ok(())
    }

    /// The standard units overridden by `pairs` of (column, unit name), as a spec file gives them.
    pub fn from_pairs<K, V>(pairs: impl IntoIterator<Item = (K, V)>) -> Result<Self, UnitsError>
    where
        K: AsRef<str>,
        V: AsRef<str>,
    {
        let mut units = Self::standard();
        for (column, unit) in pairs {
            let column = column.as_ref();
            let unit: Unit = unit
                .as_ref()
                .parse()
                .map_err(|source| UnitsError::UnknownUnit {
                    column: column.to_string(),
                    source,
                })?;
            units.set(column, unit)?;
        }
        Ok(units)
    }

    /// The unit of column `index` of [`LEGACY_COLUMNS`].
    pub fn unit(&self, index: usize) -> Unit {
        self.units[index]
    }

    pub(crate) fn from_array(units: [Unit; 24]) -> Self {
        LegacyUnits { units }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn every_unit_parses_from_its_symbol_and_aliases() {
        for u in UNITS {
            assert_eq!(u.symbol().parse::<Unit>(), Ok(u));
            assert_eq!(u.to_string(), u.symbol());
        }
        assert_eq!("N m".parse::<Unit>(), Ok(Unit::NewtonMetre));
        assert_eq!(" kN m ".parse::<Unit>(), Ok(Unit::KilonewtonMetre));
        assert_eq!("".parse::<Unit>(), Ok(Unit::Dimensionless));
        let e = "furlong".parse::<Unit>().expect_err("bad");
        assert!(e.to_string().starts_with("unknown unit `furlong`"), "{e}");
    }

    #[test]
    fn conversions_to_internal_units() {
        assert_relative_eq!(Unit::Degree.to_internal(180.0), std::f64::consts::PI);
        assert_relative_eq!(
            Unit::DegreePerSecond.to_internal(-90.0),
            -std::f64::consts::FRAC_PI_2
        );
        assert_relative_eq!(
            Unit::Knot.to_internal(5.0),
            2.572_222_222_222_222,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            Unit::KilonewtonMetre.to_internal(9.22994),
            9229.94,
            max_relative = 1e-15
        );
        assert_eq!(Unit::Rps.to_internal(0.5), 30.0);
        assert_eq!(Unit::Radian.to_internal(0.25), 0.25);
        assert_eq!(Unit::Rpm.to_internal(49.8756), 49.8756);
    }

    #[test]
    fn columns_map_to_trace_channels() {
        for c in &LEGACY_COLUMNS {
            assert_eq!(c.standard_unit.quantity(), c.quantity, "{}", c.name);
            if let Some(ch) = c.channel {
                assert!(
                    crate::physics::channels::Channel::by_name(ch).is_some(),
                    "{ch}"
                );
            }
        }
        let kept = LEGACY_COLUMNS
            .iter()
            .filter(|c| c.channel.is_some())
            .count();
        assert_eq!(kept, 21);
        assert_eq!(legacy_column_index("-ds"), Some(16));
        assert_eq!(legacy_column_index("db"), Some(20));
    }

    #[test]
    fn units_map_rejects_unknown_columns_units_and_quantities() {
        let u = LegacyUnits::from_pairs([("psi", "rad"), ("n", "rps"), ("Q", "kNm")])
            .expect("valid map");
        assert_eq!(u.unit(4), Unit::Radian);
        assert_eq!(u.unit(22), Unit::Rps);
        assert_eq!(u.unit(21), Unit::KilonewtonMetre);
        assert_eq!(u.unit(19), Unit::DegreePerSecond);

        let e = LegacyUnits::from_pairs([("psi", "grad")]).expect_err("bad unit");
        assert!(
            e.to_string()
                .starts_with("units map: `psi`: unknown unit `grad`"),
            "{e}"
        );
        let e = LegacyUnits::from_pairs([("yaw", "deg")]).expect_err("bad column");
        assert!(
            e.to_string()
                .starts_with("units map: `yaw` is not a legacy column"),
            "{e}"
        );
        let e = LegacyUnits::standard()
            .with("r", Unit::Degree)
            .expect_err("angle for a rate");
        assert_eq!(
            e.to_string(),
            "units map: `r`: `deg` is an angle, but `r` is an angular rate"
        );
    }
}
