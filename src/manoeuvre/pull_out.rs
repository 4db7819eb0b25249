//! Pull-out: the rudder is put over to `rudder_deg` at t = 0 and returned amidships (the datum)
//! at `turn_s`; the yaw rate then decays to its residual value.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Plane, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::schedule::Schedule;
use super::start::manoeuvre_spec;
use crate::autopilot::Modes;

manoeuvre_spec! {
    /// `pull_out {speed_kn, rudder_deg, turn_s}`.
    "pull_out" => pub struct PullOut {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Rudder angle delta_r during the turn [deg]; negative turns to starboard.
        pub rudder_deg: f64 ["deg", Required],
        /// Time the rudder returns amidships, from the start of the run [s].
        pub turn_s: f64 ["s", Required],
    }
}

impl Kind for PullOut {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Turning;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Horizontal
    }
}

impl Plan for PullOut {
    fn free_modes(&self) -> Modes {
        Modes::DEPTH
    }
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let dr = ctx.check.angle("rudder_deg", self.rudder_deg)?;
        let turn = ctx.check.time("turn_s", self.turn_s)?;
        let datum = &ctx.start.datum;
        hints.plane = Some(Plane::Rudder);
        hints.deflection_rad = Some(dr);
        hints.scheduled_times_s = vec![turn];
        let schedule = Schedule::new(
            datum.config,
            datum.commands(),
            vec![
                (0.0, datum.change(dr, 0.0, 0.0)),
                (turn, datum.change(0.0, 0.0, 0.0)),
            ],
        );
        Ok(Planned::new(schedule))
    }
}
