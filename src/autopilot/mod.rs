//! Depth, pitch and heading autopilots: the `control` key ([`spec`]), the `gains: auto` design on
//! the linearised model ([`design`]), and the continuous control law with its reference profiles,
//! mixing and priority rules ([`law`]).
//!
//! A manoeuvre kind declares which modes it leaves free (docs/manoeuvres: `turning_circle` leaves
//! the depth, a vertical zig-zag the heading); [`build`] checks the orders against them and
//! returns the law and what results.json records of it ([`AutopilotRecord`]).

pub mod design;
pub mod law;
pub mod spec;

pub use design::{Gains, WEIGHTS, Weights, design};
pub use law::{Autopilot, CHANNELS, DepthLoop, HeadingLoop, Modes, Profile, SATURATED, Steered};
pub use spec::{ControlSpec, ExplicitGains, GainsSpec, Order, Orders};

use serde::Serialize;

use crate::linear::linearise;
use crate::physics::dynamics::ModelOptions;
use crate::physics::vessel::Vessel;

/// Why the autopilot cannot be set up as ordered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AutopilotError {
    #[error(
        "this kind leaves no mode to an autopilot (it is an open-loop test by definition): use `control: off`"
    )]
    OpenLoop,
    #[error("this kind drives the {0} itself: it cannot also be held by the autopilot")]
    Driven(&'static str),
    #[error("{key} must be finite and > 0, found {value}")]
    Limit { key: &'static str, value: f64 },
    #[error("cannot design the `auto` gains: {0}")]
    Design(String),
    #[error("depth_reserve_deg must be between 0 and the plane travel {max} deg, found {value}")]
    Reserve { value: f64, max: f64 },
    #[error("explicit gains need the `{0}` row for the autopilot ordered")]
    MissingRow(&'static str),
}

/// What the run starts from, as the autopilot needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartPoint {
    /// u0 [m/s].
    pub speed_mps: f64,
    /// z0(0) [m].
    pub depth_m: f64,
    /// psi(0) [rad].
    pub heading_rad: f64,
    /// The command datum the feedback adds to: delta_r, delta_s, delta_b [rad].
    pub datum: [f64; 3],
}

/// The autopilot of a case as results.json records it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AutopilotRecord {
    /// Ordered depth [m], when the depth autopilot is on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ordered_depth_m: Option<f64>,
    /// Ordered heading [deg], when the heading autopilot is on (same frame as psi).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ordered_heading_deg: Option<f64>,
    pub pitch_max_deg: f64,
    pub rudder_max_deg: f64,
    /// x-stern travel the depth autopilot keeps against the manoeuvre's rudder [deg].
    pub depth_reserve_deg: f64,
    pub gains: Gains,
}

/// Wraps `x` into (-pi, pi].
fn wrap_pi(x: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut y = x % two_pi;
    if y <= -std::f64::consts::PI {
        y += two_pi;
    } else if y > std::f64::consts::PI {
        y -= two_pi;
    }
    y
}

/// The autopilot for `orders` on a kind that leaves the modes `free` (and drives the others),
/// from `start`.
pub fn build(
    orders: &Orders,
    vessel: &Vessel,
    options: ModelOptions,
    start: StartPoint,
    free: Modes,
) -> Result<(Autopilot, AutopilotRecord), AutopilotError> {
    if !(free.rudder || free.stern) {
        return Err(AutopilotError::OpenLoop);
    }
    if orders.depth.is_some() && !free.stern {
        return Err(AutopilotError::Driven("planes (depth)"));
    }
    if orders.heading.is_some() && !free.rudder {
        return Err(AutopilotError::Driven("rudder (heading)"));
    }
    for (key, value) in [
        ("pitch_max_deg", orders.pitch_max_deg),
        ("rudder_max_deg", orders.rudder_max_deg),
    ] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(AutopilotError::Limit { key, value });
        }
    }
    let cs = &vessel.data.control_surfaces;
    let reserve = orders.depth_reserve_deg;
    let travel = cs.delta_max.to_degrees();
    if !(0.0..=travel).contains(&reserve) {
        return Err(AutopilotError::Reserve {
            value: reserve,
            max: travel,
        });
    }
    let lin = linearise(vessel, start.speed_mps, start.depth_m, options, 1e-6)
        .map_err(|e| AutopilotError::Design(e.to_string()))?;
    let gains = match &orders.gains {
        GainsSpec::Auto => {
            design(&lin, cs.tr, &WEIGHTS).map_err(|e| AutopilotError::Design(e.to_string()))?
        }
        GainsSpec::Explicit(g) => {
            let stern = match (orders.depth.is_some(), g.stern) {
                (true, None) => return Err(AutopilotError::MissingRow("stern")),
                (_, s) => s.unwrap_or_default(),
            };
            let bow = match (orders.depth.is_some(), g.bow) {
                (true, None) => return Err(AutopilotError::MissingRow("bow")),
                (_, b) => b.unwrap_or_default(),
            };
            let rudder = match (orders.heading.is_some(), g.rudder) {
                (true, None) => return Err(AutopilotError::MissingRow("rudder")),
                (_, r) => r.unwrap_or_default(),
            };
            Gains {
                method: "explicit",
                design_speed_mps: None,
                stern,
                bow,
                rudder,
                weights: None,
            }
        }
    };
    let u = start.speed_mps;
    let pitch_max = orders.pitch_max_deg.to_radians();
    let depth = orders.depth.map(|o| {
        let ordered = match o {
            Order::Hold => start.depth_m,
            Order::Value(z) => z,
        };
        let margin = 2f64.to_radians();
        let climb = (pitch_max - lin.trim.theta_rad.abs() - margin).max(0.2 * pitch_max);
        DepthLoop {
            profile: Profile::new(start.depth_m, ordered, u * climb.sin(), 30.0),
            ordered_m: ordered,
            w_trim: lin.trim.w_mps,
            theta_trim: lin.trim.theta_rad,
            phi_trim: lin.trim.phi_rad,
            ds_datum: start.datum[1],
            db_datum: start.datum[2],
        }
    });
    let heading = orders.heading.map(|o| {
        let ordered = match o {
            Order::Hold => start.heading_rad,
            Order::Value(h) => start.heading_rad + wrap_pi(h.to_radians()),
        };
        HeadingLoop {
            profile: Profile::new(
                start.heading_rad,
                ordered,
                u / (3.0 * vessel.length()),
                20.0,
            ),
            ordered_rad: ordered,
            phi_trim: lin.trim.phi_rad,
            dr_datum: start.datum[0],
        }
    });
    let record = AutopilotRecord {
        ordered_depth_m: depth.as_ref().map(|d| d.ordered_m),
        ordered_heading_deg: heading.as_ref().map(|h| h.ordered_rad.to_degrees()),
        pitch_max_deg: orders.pitch_max_deg,
        rudder_max_deg: orders.rudder_max_deg,
        depth_reserve_deg: reserve,
        gains: gains.clone(),
    };
    let driven = Modes {
        rudder: !free.rudder,
        stern: !free.stern,
        bow: !free.bow,
    };
    let law = Autopilot::new(
        cs.stern_configuration,
        cs.delta_max,
        orders.rudder_max_deg.to_radians(),
        reserve.to_radians(),
        u,
        gains,
        depth,
        heading,
        driven,
    );
    Ok((law, record))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_turns_the_shorter_way() {
        assert!((wrap_pi(270f64.to_radians()) - (-90f64).to_radians()).abs() < 1e-12);
        assert!((wrap_pi(45f64.to_radians()) - 45f64.to_radians()).abs() < 1e-12);
        assert!((wrap_pi(-190f64.to_radians()) - 170f64.to_radians()).abs() < 1e-12);
    }
}
