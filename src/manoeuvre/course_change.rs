//! Course change at ordered depth (closed loop by definition): the ordered heading steps by
//! `change_deg` at t = 0 (positive to starboard, psi increasing; changes beyond 180 deg turn the
//! shorter way); the heading autopilot turns the boat within `rudder_max_deg` of the `control`
//! block (default 20) and the depth autopilot holds the start depth ([`crate::autopilot`]).

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::autopilot::{Modes, Order, Orders};
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `course_change {speed_kn, change_deg}`.
    "course_change" => pub struct CourseChange {
        /// Speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Ordered heading change [deg], positive to starboard.
        pub change_deg: f64 ["deg", Required],
    }
}

impl Kind for CourseChange {
    const METRIC_FAMILY: MetricFamily = MetricFamily::ClosedLoop;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Horizontal
    }
}

impl Plan for CourseChange {
    fn free_modes(&self) -> Modes {
        Modes::ALL
    }
    fn own_orders(&self) -> Option<Orders> {
        Some(Orders {
            depth: Some(Order::Hold),
            heading: Some(Order::Value(self.change_deg)),
            ..Orders::default()
        })
    }
    fn plan(&self, ctx: &Context, _hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        ctx.check.finite("change_deg", self.change_deg)?;
        Ok(Planned::new(Constant(ctx.start.datum.commands())))
    }
}
