//! Meander (thesis Sec. 7.1, docs/model.md Sec. 14 `meander`, decision 34): stern planes to
//! `stern_deg` and bow planes to `bow_deg` at t = 0; when the pitch change from the start first
//! reaches `trim_deg` in magnitude, every plane returns to the datum. The return is the zero
//! crossing of g = trim - |theta - theta(0)|, located on the dense output.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::{Datum, manoeuvre_spec};
use crate::physics::dynamics::Commands;
use crate::physics::simulate::Control;
use crate::physics::state::State;

manoeuvre_spec! {
    /// `meander {speed_kn, stern_deg, bow_deg, trim_deg}`; the thesis test is
    /// `{speed_kn: 5, stern_deg: 5, bow_deg: -10, trim_deg: 5}`.
    "meander" => pub struct Meander {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Stern-plane angle delta_s until the reset [deg].
        pub stern_deg: f64 ["deg", Required],
        /// Bow-plane angle delta_b until the reset [deg].
        pub bow_deg: f64 ["deg", Required],
        /// Pitch change that resets the planes [deg], > 0.
        pub trim_deg: f64 ["deg", Required],
    }
}

impl Kind for Meander {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Meander;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Vertical
    }
}

impl Plan for Meander {
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let check = &ctx.check;
        let ds = check.angle("stern_deg", self.stern_deg)?;
        let db = check.angle("bow_deg", self.bow_deg)?;
        let limit = check.positive("trim_deg", self.trim_deg)?.to_radians();
        hints.check_angle_rad = Some(limit);
        let datum = ctx.start.datum;
        Ok(Planned::new(MeanderControl {
            datum,
            theta0: ctx.start.pitch_rad,
            limit,
            commands: datum.offset(0.0, ds, db),
            reset: false,
        }))
    }
}

/// The meander's command logic.
#[derive(Debug, Clone)]
pub struct MeanderControl {
    datum: Datum,
    theta0: f64,
    limit: f64,
    commands: Commands,
    reset: bool,
}

impl Control for MeanderControl {
    fn commands(&self) -> Commands {
        self.commands
    }

    fn next_switch(&self, _t: f64) -> Option<f64> {
        None
    }

    fn on_switch(&mut self, _t: f64, _state: &State) {}

    fn event(&self, _t: f64, state: &State) -> Option<f64> {
        (!self.reset).then(|| self.limit - (state.theta - self.theta0).abs())
    }

    fn on_event(&mut self, _t: f64, _state: &State) {
        self.reset = true;
        self.commands = self.datum.commands();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::vessel::SternConfiguration;

    #[test]
    fn the_planes_return_to_the_datum_once() {
        let datum = Datum {
            rudder: 0.0,
            stern: 0.01,
            bow: 0.0,
            rpm: 50.0,
            config: SternConfiguration::Cross,
        };
        let mut c = MeanderControl {
            datum,
            theta0: -0.02,
            limit: 0.1,
            commands: datum.offset(0.0, 0.05, -0.1),
            reset: false,
        };
        let pitch = |theta: f64| State {
            theta,
            ..State::default()
        };
        assert!((c.event(0.0, &pitch(-0.02)).unwrap() - 0.1).abs() < 1e-15);
        assert!(c.event(0.0, &pitch(-0.12)).unwrap().abs() < 1e-15);
        assert!(c.event(0.0, &pitch(0.08)).unwrap().abs() < 1e-15);
        c.on_event(20.0, &pitch(-0.12));
        assert_eq!(c.commands(), datum.commands());
        assert_eq!(c.event(0.0, &pitch(-0.5)), None);
    }
}
