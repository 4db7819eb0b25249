//! Range checks of manoeuvre parameters, converting user units to SI once (STYLE.md "Naming").

use super::error::ManoeuvreError;
use crate::physics::vessel::Vessel;

/// Checks the values of one manoeuvre kind against the vessel's limits.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Checker<'v> {
    pub kind: &'static str,
    pub vessel: &'v Vessel,
    /// The vessel the autopilots are designed on: the run's own, or the nominal one of an
    /// uncertainty campaign's sampled run (the controller is designed on the model).
    pub design: &'v Vessel,
}

impl Checker<'_> {
    /// An [`ManoeuvreError::Invalid`] for `key`.
    pub fn invalid(&self, key: &str, message: impl Into<String>) -> ManoeuvreError {
        ManoeuvreError::Invalid {
            kind: self.kind,
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// A finite number.
    pub fn finite(&self, key: &str, v: f64) -> Result<f64, ManoeuvreError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(key, format!("must be a finite number, found {v}")))
        }
    }

    /// A finite number > 0.
    pub fn positive(&self, key: &str, v: f64) -> Result<f64, ManoeuvreError> {
        if self.finite(key, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(key, format!("must be > 0, found {v}")))
        }
    }

    /// A time from the start of the run [s]: finite and >= 0.
    pub fn time(&self, key: &str, t: f64) -> Result<f64, ManoeuvreError> {
        if self.finite(key, t)? >= 0.0 {
            Ok(t)
        } else {
            Err(self.invalid(key, format!("must be >= 0 s, found {t}")))
        }
    }

    /// The plane limit delta_max [deg].
    pub fn delta_max_deg(&self) -> f64 {
        self.vessel.data.control_surfaces.delta_max.to_degrees()
    }

    /// A plane angle given in degrees, within the plane limit +-delta_max; returned in rad.
    pub fn angle(&self, key: &str, deg: f64) -> Result<f64, ManoeuvreError> {
        let limit = self.delta_max_deg();
        if self.finite(key, deg)?.abs() <= limit + 1e-9 {
            Ok(deg.to_radians())
        } else {
            Err(self.invalid(
                key,
                format!("{deg} deg is beyond the plane limit of +-{limit} deg (delta_max_deg)"),
            ))
        }
    }

    /// A shaft speed [rpm] within +-n_max_rpm.
    pub fn rpm(&self, key: &str, rpm: f64) -> Result<f64, ManoeuvreError> {
        let limit = self.vessel.data.propeller.n_max_rpm;
        if self.finite(key, rpm)?.abs() <= limit {
            Ok(rpm)
        } else {
            Err(self.invalid(
                key,
                format!("{rpm} rpm is beyond the shaft limit of {limit} rpm (n_max_rpm)"),
            ))
        }
    }
}
