//! Turning circle (thesis Sec. 6.4, docs/model.md Sec. 14 `turning_circle`): the rudder is put over
//! to `rudder_deg` at t = 0 and held. Negative rudder turns to starboard (docs/model.md Sec. 1.3).

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Plane, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::autopilot::Modes;
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `turning_circle {speed_kn, rudder_deg}`.
    "turning_circle" => pub struct TurningCircle {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Rudder angle delta_r [deg]; negative turns to starboard.
        pub rudder_deg: f64 ["deg", Required],
    }
}

impl Kind for TurningCircle {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Turning;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Turning
    }
}

impl Plan for TurningCircle {
    fn free_modes(&self) -> Modes {
        Modes::DEPTH
    }
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let dr = ctx.check.angle("rudder_deg", self.rudder_deg)?;
        hints.plane = Some(Plane::Rudder);
        hints.deflection_rad = Some(dr);
        Ok(Planned::new(Constant(ctx.start.datum.offset(dr, 0.0, 0.0))))
    }
}
