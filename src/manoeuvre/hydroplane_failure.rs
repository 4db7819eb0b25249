//! Hydroplane failure (thesis Sec. 7.3, docs/model.md Sec. 14 `hydroplane_failure`, decision 35): at
//! t = 0 one stern plane jams at `jam_deg`; after `counter_after_s` the other three stern planes
//! are put to the negative of the jammed one; after `neutral_after_s` all four, the jammed one
//! included, return to the datum. The jam and counter angles are absolute (a jammed plane is
//! where it is); until the counter manoeuvre the other planes, and the bow planes throughout,
//! hold the datum.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::schedule::{CommandChange, Schedule};
use super::start::manoeuvre_spec;

manoeuvre_spec! {
    /// `hydroplane_failure {speed_kn, depth_m, jammed_plane: 1-4, jam_deg, counter_after_s,
    /// neutral_after_s}`; the thesis test is `{speed_kn: 5, depth_m: 100, jammed_plane: 3,
    /// jam_deg: 35, counter_after_s: 11, neutral_after_s: 40}`.
    "hydroplane_failure" => pub struct HydroplaneFailure {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// The stern plane that jams, 1-4 (delta1..delta4 of docs/model.md Sec. 1.4).
        pub jammed_plane: u8 ["", Required],
        /// Jam angle of that plane [deg] (absolute).
        pub jam_deg: f64 ["deg", Required],
        /// Time of the counter manoeuvre, from the start of the run [s].
        pub counter_after_s: f64 ["s", Required],
        /// Time all planes return to the datum, from the start of the run [s]; after the
        /// counter manoeuvre.
        pub neutral_after_s: f64 ["s", Required],
    }
}

impl Kind for HydroplaneFailure {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Failure;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Failure
    }
}

impl Plan for HydroplaneFailure {
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let check = &ctx.check;
        if !(1..=4).contains(&self.jammed_plane) {
            return Err(check.invalid(
                "jammed_plane",
                format!("must be 1, 2, 3 or 4, found {}", self.jammed_plane),
            ));
        }
        let jammed = usize::from(self.jammed_plane - 1);
        let jam = check.angle("jam_deg", self.jam_deg)?;
        let counter = check.time("counter_after_s", self.counter_after_s)?;
        let neutral = check.time("neutral_after_s", self.neutral_after_s)?;
        if neutral <= counter {
            return Err(check.invalid(
                "neutral_after_s",
                format!("{neutral} s is not after counter_after_s ({counter} s)"),
            ));
        }
        let datum = &ctx.start.datum;
        let mut jam_change = CommandChange::default();
        jam_change.planes[jammed] = Some(jam);
        let counter_change = CommandChange {
            planes: std::array::from_fn(|i| Some(if i == jammed { jam } else { -jam })),
            ..CommandChange::default()
        };
        hints.scheduled_times_s = vec![counter, neutral];
        let schedule = Schedule::new(
            datum.config,
            datum.commands(),
            vec![
                (0.0, jam_change),
                (counter, counter_change),
                (neutral, datum.change(0.0, 0.0, 0.0)),
            ],
        );
        Ok(Planned::new(schedule))
    }
}
