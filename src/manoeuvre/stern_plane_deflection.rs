//! Stern-plane deflection (thesis Sec. 6.5, docs/model.md Sec. 14 `sternplane`): the stern planes are
//! put to `stern_deg` at t = 0 and held. Positive delta_s pitches the bow down (docs/model.md
//! Sec. 1.3).

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Plane, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::manoeuvre_spec;
use crate::physics::simulate::Constant;

manoeuvre_spec! {
    /// `stern_plane_deflection {speed_kn, stern_deg}`.
    "stern_plane_deflection" => pub struct SternPlaneDeflection {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Stern-plane angle delta_s [deg]; positive dives.
        pub stern_deg: f64 ["deg", Required],
    }
}

impl Kind for SternPlaneDeflection {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Steps;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Vertical
    }
}

impl Plan for SternPlaneDeflection {
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let ds = ctx.check.angle("stern_deg", self.stern_deg)?;
        hints.plane = Some(Plane::Stern);
        hints.deflection_rad = Some(ds);
        Ok(Planned::new(Constant(ctx.start.datum.offset(0.0, ds, 0.0))))
    }
}
