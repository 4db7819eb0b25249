//! Control-system failure (thesis Sec. 7.2, docs/model.md Sec. 14 `control_failure`): at t = 0 the
//! stern and bow planes jam at `stern_deg` and `bow_deg`; after `counter_after_s` the crew has
//! them at the opposite angles (the counter manoeuvre); after `neutral_after_s` they return to
//! the datum. The jam and counter angles are absolute (a jammed plane is where it is, whatever
//! the trim); the rudder holds the datum throughout.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::schedule::Schedule;
use super::start::manoeuvre_spec;

manoeuvre_spec! {
    /// `control_system_failure {speed_kn, depth_m, stern_deg, bow_deg, counter_after_s,
    /// neutral_after_s}`; the thesis test is `{speed_kn: 5, depth_m: 100, stern_deg: 35,
    /// bow_deg: -35, counter_after_s: 11, neutral_after_s: 40}`.
    "control_system_failure" => pub struct ControlSystemFailure {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// Jammed stern-plane angle delta_s [deg] (absolute).
        pub stern_deg: f64 ["deg", Required],
        /// Jammed bow-plane angle delta_b [deg] (absolute).
        pub bow_deg: f64 ["deg", Required],
        /// Time of the counter manoeuvre, from the start of the run [s].
        pub counter_after_s: f64 ["s", Required],
        /// Time the planes return to the datum, from the start of the run [s]; after the
        /// counter manoeuvre.
        pub neutral_after_s: f64 ["s", Required],
    }
}

impl Kind for ControlSystemFailure {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Failure;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Failure
    }
}

impl Plan for ControlSystemFailure {
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let check = &ctx.check;
        let ds = check.angle("stern_deg", self.stern_deg)?;
        let db = check.angle("bow_deg", self.bow_deg)?;
        let counter = check.time("counter_after_s", self.counter_after_s)?;
        let neutral = check.time("neutral_after_s", self.neutral_after_s)?;
        if neutral <= counter {
            return Err(check.invalid(
                "neutral_after_s",
                format!("{neutral} s is not after counter_after_s ({counter} s)"),
            ));
        }
        let datum = &ctx.start.datum;
        hints.scheduled_times_s = vec![counter, neutral];
        let schedule = Schedule::new(
            datum.config,
            datum.commands(),
            vec![
                (0.0, datum.absolute(datum.rudder, ds, db)),
                (counter, datum.absolute(datum.rudder, -ds, -db)),
                (neutral, datum.change(0.0, 0.0, 0.0)),
            ],
        );
        Ok(Planned::new(schedule))
    }
}
