//! Start conditions (MODEL.md Sec. 14, "Common rules").

use crate::physics::state::{State, StateVector};
use crate::physics::vessel::Vessel;

/// One knot in m/s (exactly 1852/3600, MODEL.md Sec. 1.2).
pub const KNOT: f64 = 1852.0 / 3600.0;

/// Straight and level at surge speed `u0` [m/s] and depth `z0` [m], planes at zero, with shaft
/// speed `n0` [rpm] or, when `None`, the self-propulsion rpm of `u0` (MODEL.md Sec. 8.2).
pub fn straight_and_level(vessel: &Vessel, u0: f64, z0: f64, n0: Option<f64>) -> StateVector {
    State {
        u: u0,
        z0,
        n: n0.unwrap_or_else(|| vessel.rpm_for_speed(u0)),
        ..State::default()
    }
    .to_vector()
}
