//! Depth change at ordered depth (closed loop by definition): from level flight at `depth_m` the
//! ordered depth steps to `to_depth_m` at t = 0; the depth autopilot takes the boat there within
//! `pitch_max_deg` and the heading autopilot holds the start heading ([`crate::autopilot`]).

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::autopilot::{Modes, Order, Orders};
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `depth_change {speed_kn, to_depth_m, pitch_max_deg}`.
    "depth_change" => pub struct DepthChange {
        /// Speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Ordered depth [m] (the start depth is `depth_m`).
        pub to_depth_m: f64 ["m", Required],
        /// Largest pitch the autopilot orders [deg].
        #[serde(default = "default_pitch_max_deg")]
        pub pitch_max_deg: f64 ["deg", Value("10")],
    }
}

fn default_pitch_max_deg() -> f64 {
    10.0
}

impl Kind for DepthChange {
    const METRIC_FAMILY: MetricFamily = MetricFamily::ClosedLoop;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Vertical
    }
}

impl Plan for DepthChange {
    fn free_modes(&self) -> Modes {
        Modes::ALL
    }
    fn own_orders(&self) -> Option<Orders> {
        Some(Orders {
            depth: Some(Order::Value(self.to_depth_m)),
            heading: Some(Order::Hold),
            pitch_max_deg: self.pitch_max_deg,
            ..Orders::default()
        })
    }
    fn plan(&self, ctx: &Context, _hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        ctx.check.finite("to_depth_m", self.to_depth_m)?;
        ctx.check.finite("pitch_max_deg", self.pitch_max_deg)?;
        Ok(Planned::new(Constant(ctx.start.datum.commands())))
    }
}
