//! Step response (thesis Sec. 6.2 and 7.5, docs/model.md Sec. 14 `bowplane_step`, `step_horizontal`,
//! `step_vertical`): one plane is stepped to given angles at given times; the others hold the
//! datum. Before the first step the plane holds the datum too.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Plane, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::schedule::Schedule;
use super::start::manoeuvre_spec;
use crate::autopilot::Modes;

manoeuvre_spec! {
    /// `step_response {speed_kn, plane: rudder|stern|bow, steps: [[t_s, deg], ...]}`; on the
    /// command line `steps=0:10,100:5,200:-5,300:-10`.
    "step_response" => pub struct StepResponse {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// The plane that is stepped.
        pub plane: Plane ["", Required],
        /// `[t_s, deg]`: from time t_s (from the start of the run, strictly increasing) the
        /// plane stands at deg (relative to the datum).
        pub steps: Vec<[f64; 2]> ["[s, deg]", Required],
    }
}

impl Kind for StepResponse {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Steps;
    fn figure_family(&self) -> FigureFamily {
        match self.plane {
            Plane::Rudder => FigureFamily::Horizontal,
            Plane::Stern | Plane::Bow => FigureFamily::Vertical,
        }
    }
}

impl Plan for StepResponse {
    /// The steps drive one plane; the autopilot gets the other modes (a depth autopilot needs
    /// both the stern and the bow planes, so steps on either leave it only the heading).
    fn free_modes(&self) -> Modes {
        let rudder_steps = self.plane == Plane::Rudder;
        Modes {
            rudder: !rudder_steps,
            stern: rudder_steps,
            bow: rudder_steps,
        }
    }
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let check = &ctx.check;
        if self.steps.is_empty() {
            return Err(check.invalid("steps", "needs at least one [t_s, deg] step"));
        }
        let datum = &ctx.start.datum;
        let mut changes = Vec::with_capacity(self.steps.len());
        let mut last: Option<f64> = None;
        for (i, &[t, deg]) in self.steps.iter().enumerate() {
            let key = format!("steps[{i}]");
            let t = check.time(&key, t)?;
            if let Some(before) = last
                && t <= before
            {
                return Err(check.invalid(
                    &key,
                    format!("time {t} s is not after the previous step's {before} s"),
                ));
            }
            last = Some(t);
            let a = check.angle(&key, deg)?;
            let change = match self.plane {
                Plane::Rudder => datum.change(a, 0.0, 0.0),
                Plane::Stern => datum.change(0.0, a, 0.0),
                Plane::Bow => datum.change(0.0, 0.0, a),
            };
            changes.push((t, change));
            if i == 0 {
                hints.deflection_rad = Some(a);
                hints.order_time_s = t;
            }
            hints.scheduled_times_s.push(t);
        }
        hints.plane = Some(self.plane);
        Ok(Planned::new(Schedule::new(
            datum.config,
            datum.commands(),
            changes,
        )))
    }
}
