//! Straight line (thesis Sec. 6.1, docs/model.md Sec. 14 `straight_line`): the planes hold the datum
//! and the shaft its start rpm for the whole run.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::autopilot::Modes;
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `straight_line {speed_kn}`.
    "straight_line" => pub struct StraightLine {
        /// Start speed [kn].
        pub speed_kn: f64 ["kn", Required],
    }
}

impl Kind for StraightLine {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Steps;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Vertical
    }
}

impl Plan for StraightLine {
    fn free_modes(&self) -> Modes {
        Modes::ALL
    }
    fn plan(&self, ctx: &Context, _hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        Ok(Planned::new(Constant(ctx.start.datum.commands())))
    }
}
