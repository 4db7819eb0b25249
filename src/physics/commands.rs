//! The commanded values of a run (docs/model.md Sec. 9.3, 10, 16.4-16.5), in a leaf file: the
//! right-hand side ([`super::dynamics`]) and the seams of [`super::contribution`] both read
//! them, and neither imports the other for them.

use super::ballast::BallastCommands;

/// Commanded values, piecewise constant in time (docs/model.md Sec. 9.3, 10).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Commands {
    /// Stern-plane commands delta1c..delta4c [rad].
    pub delta: [f64; 4],
    /// Bow-plane command [rad].
    pub delta_b: f64,
    /// Shaft-speed command n_c [rpm].
    pub n: f64,
    /// Blow valves and holes of the vessel's ballast (docs/model.md Sec. 16.4-16.5); idle (every
    /// valve closed, no hole) unless a casualty sets them.
    #[serde(skip_serializing_if = "BallastCommands::is_idle")]
    pub ballast: BallastCommands,
}
