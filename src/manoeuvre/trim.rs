//! The neutral level flight a manoeuvre may start from ([`crate::physics::trim`]), with its
//! failure as a manoeuvre error.

use super::error::ManoeuvreError;
use crate::physics::dynamics::ModelOptions;
use crate::physics::vessel::Vessel;

pub use crate::physics::trim::NeutralTrim;

/// [`crate::physics::trim::neutral_level_flight`], failing with [`ManoeuvreError::NoTrim`].
pub fn neutral_level_flight(
    vessel: &Vessel,
    speed_mps: f64,
    bow_rad: f64,
    options: ModelOptions,
) -> Result<NeutralTrim, ManoeuvreError> {
    Ok(crate::physics::trim::neutral_level_flight(
        vessel, speed_mps, bow_rad, options,
    )?)
}
