//! Neutral level flight (ISO 13643-5, 3.3): the run starts in the trim at `speed_kn` with the
//! bow planes at `bow_deg` ([`neutral_level_flight`](super::trim::neutral_level_flight())) and holds it:
//! the planes stay at the trim angles and the shaft at the trim rpm. The trim is reported in
//! [`PreparedRun::trim`](super::PreparedRun::trim); the run shows how well it holds.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `neutral_level_flight {speed_kn, bow_deg (default 0)}`; it always starts from its trim
    /// (`start_trim` may be omitted or `neutral`; `initial_rpm` is solved, not given).
    "neutral_level_flight" => pub struct NeutralLevelFlight {
        /// Speed [kn], > 0.
        pub speed_kn: f64 ["kn", Required],
        /// Bow-plane angle delta_b [deg] (default 0).
        #[serde(default)]
        pub bow_deg: f64 ["deg", Value("0")],
    }
}

impl Kind for NeutralLevelFlight {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Steps;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Vertical
    }
}

impl Plan for NeutralLevelFlight {
    fn trim_bow_deg(&self) -> (f64, bool) {
        (self.bow_deg, true)
    }

    fn plan(&self, ctx: &Context, _hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        Ok(Planned::new(Constant(ctx.start.datum.commands())))
    }
}
