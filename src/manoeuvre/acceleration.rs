//! Acceleration (thesis Sec. 6.3, docs/model.md Sec. 14 `acceleration`): from the start speed
//! (default at rest) the shaft is ordered to `rpm`, its speed limited by `max_rpm_rate` and the
//! torque limit `max_torque_knm` (docs/model.md Sec. 10); the planes hold the datum.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::autopilot::Modes;
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `acceleration {speed_kn (default 0), rpm, max_rpm_rate, max_torque_knm}`; the thesis
    /// test is `{rpm: 100, max_rpm_rate: 25, max_torque_knm: 50}` from rest.
    "acceleration" => pub struct Acceleration {
        /// Start speed [kn] (default 0: from rest, shaft stopped).
        #[serde(default)]
        pub speed_kn: f64 ["kn", Value("0")],
        /// Ordered shaft speed n_c [rpm].
        pub rpm: f64 ["rpm", Required],
        /// Largest rpm rate [rpm/s] (default: the data set's `ndot_max_rpm_s`).
        #[serde(default)]
        pub max_rpm_rate: Option<f64> ["rpm/s", Unset("the data set's ndot_max_rpm_s")],
        /// Largest shaft torque [kN m] (default: the data set's `Q_max`).
        #[serde(default)]
        pub max_torque_knm: Option<f64> ["kN m", Unset("the data set's Q_max")],
    }
}

impl Kind for Acceleration {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Acceleration;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Acceleration
    }
}

impl Plan for Acceleration {
    fn free_modes(&self) -> Modes {
        Modes::ALL
    }
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let rpm = ctx.check.rpm("rpm", self.rpm)?;
        let ndot_max = self
            .max_rpm_rate
            .map(|r| ctx.check.positive("max_rpm_rate", r))
            .transpose()?;
        let q_max = self
            .max_torque_knm
            .map(|q| ctx.check.positive("max_torque_knm", q).map(|q| q * 1e3))
            .transpose()?;
        let mut commands = ctx.start.datum.commands();
        commands.n = rpm;
        hints.rpm_command = rpm;
        Ok(Planned {
            ndot_max,
            q_max,
            ..Planned::new(Constant(commands))
        })
    }
}
