//! Reading a manoeuvre (campaign YAML through serde, the command line through `--set key=value`
//! pairs) and preparing a run: setup, control and what the metrics need to know. The enum of the
//! kinds is built by the registry ([`super::registry`]).

use serde::de::{DeserializeSeed, Deserializer};

use super::Manoeuvre;
use super::check::Checker;
use super::error::{ManoeuvreError, nearest};
use super::pairs::{Pairs, PairsError};
use super::registry::MetricFamily;
use super::start::Start;
use super::trim::NeutralTrim;
use crate::autopilot::{AutopilotRecord, ControlSpec, Modes, Order, Orders, StartPoint, Steered};
use crate::physics::dynamics::ModelOptions;
use crate::physics::integrator::SolverOptions;
use crate::physics::sample::Sample;
use crate::physics::simulate::{Control, RunSetup, RunSummary, simulate, trace_channels};
use crate::physics::solver::default_solver;
use crate::physics::state::N_STATES;
use crate::physics::vessel::Vessel;

/// What each kind adds to a run: its control logic and limits, and its part of the hints.
pub(crate) trait Plan {
    /// The bow-plane angle of the trim with `start_trim: neutral` [deg], and whether the kind
    /// always starts from the trim.
    fn trim_bow_deg(&self) -> (f64, bool) {
        (0.0, false)
    }
    /// Checks the kind's own keys and builds its control from the resolved start.
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError>;
    /// The modes the kind leaves to an autopilot (`control`); none for the open-loop definitions.
    fn free_modes(&self) -> Modes {
        Modes::default()
    }
    /// The autopilot orders a closed-loop kind always runs with (`None` for the others, which
    /// run the campaign's `control`).
    fn own_orders(&self) -> Option<Orders> {
        None
    }
    /// Whether the kind builds its autopilots itself from its `control` (a casualty script,
    /// which switches them during the run) instead of being wrapped by the campaign's.
    fn steers_itself(&self) -> bool {
        false
    }
}

/// What [`Plan::plan`] sees.
pub(crate) struct Context<'a> {
    pub check: Checker<'a>,
    pub start: &'a Start,
    /// The model switches of the run (for an autopilot's gain design).
    pub options: crate::physics::dynamics::ModelOptions,
}

impl Context<'_> {
    /// The start as the autopilot's design needs it.
    pub fn start_point(&self) -> StartPoint {
        start_point(self.start)
    }
}

fn start_point(start: &Start) -> StartPoint {
    StartPoint {
        speed_mps: start.speed_mps,
        depth_m: start.depth_m,
        heading_rad: start.heading_rad,
        datum: [start.datum.rudder, start.datum.stern, start.datum.bow],
    }
}

/// What [`Plan::plan`] returns.
pub(crate) struct Planned {
    pub control: Box<dyn Control + Send>,
    /// Largest rpm rate [rpm/s]; the data set's when `None`.
    pub ndot_max: Option<f64>,
    /// Largest shaft torque [N m]; the data set's when `None`.
    pub q_max: Option<f64>,
    /// The autopilot the run starts with, of a kind that steers itself.
    pub autopilot: Option<AutopilotRecord>,
}

impl Planned {
    /// A control with the data set's shaft limits.
    pub fn new(control: impl Control + Send + 'static) -> Planned {
        Planned {
            control: Box::new(control),
            ndot_max: None,
            q_max: None,
            autopilot: None,
        }
    }
}

/// A [`DeserializeSeed`] for the keys of one kind, for use in a campaign's own visitor
/// (`map.next_value_seed(KindSeed(kind))`).
#[derive(Debug, Clone, Copy)]
pub struct KindSeed<'k>(pub &'k str);

impl<'de> DeserializeSeed<'de> for KindSeed<'_> {
    type Value = Manoeuvre;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Manoeuvre, D::Error> {
        Manoeuvre::deserialize_kind(self.0, deserializer)
    }
}

impl Manoeuvre {
    /// The kind name `kind` as written, or [`ManoeuvreError::UnknownKind`].
    fn known_kind(kind: &str) -> Result<&'static str, ManoeuvreError> {
        Manoeuvre::KINDS
            .iter()
            .find(|k| **k == kind)
            .copied()
            .ok_or_else(|| ManoeuvreError::UnknownKind {
                kind: kind.to_string(),
                suggestion: nearest(kind, Manoeuvre::KINDS),
                valid: Manoeuvre::KINDS,
            })
    }

    /// The manoeuvre of the command line's `--manoeuvre KIND --set key=value ...`: the same
    /// serde struct as in a campaign, built from the pairs (numbers as numbers, enums by name,
    /// `steps` as `t_s:deg,t_s:deg`). An unknown key names the valid ones and the nearest.
    pub fn from_pairs(kind: &str, pairs: &[(String, String)]) -> Result<Manoeuvre, ManoeuvreError> {
        let kind = Manoeuvre::known_kind(kind)?;
        Manoeuvre::deserialize_kind(kind, Pairs(pairs)).map_err(|e| match e {
            PairsError::UnknownKey { key, valid } => ManoeuvreError::UnknownKey {
                kind,
                suggestion: nearest(&key, valid),
                key,
                valid,
            },
            PairsError::MissingKey(key) => ManoeuvreError::MissingKey {
                kind,
                key: key.to_string(),
            },
            PairsError::Value { key, message } => ManoeuvreError::BadValue { kind, key, message },
            PairsError::Message(message) => ManoeuvreError::Parse { kind, message },
        })
    }

    /// The manoeuvre of kind `kind` from a JSON value (or a YAML mapping read into one): the
    /// deserializer's message, which names the key, becomes [`ManoeuvreError::Parse`]. Campaign
    /// code that wants file positions uses [`Manoeuvre::deserialize_kind`] or [`KindSeed`] with
    /// its own deserializer instead.
    pub fn from_kind_value(
        kind: &str,
        value: &serde_json::Value,
    ) -> Result<Manoeuvre, ManoeuvreError> {
        let kind = Manoeuvre::known_kind(kind)?;
        Manoeuvre::deserialize_kind(kind, value).map_err(|e| ManoeuvreError::Parse {
            kind,
            message: e.to_string(),
        })
    }

    /// Checks every key against the vessel, resolves the start (solving the neutral level flight
    /// when asked) and builds the run: setup, control, trim and metric hints.
    pub fn prepare(
        &self,
        vessel: &Vessel,
        run: &RunSettings,
    ) -> Result<PreparedRun, ManoeuvreError> {
        self.prepare_designed(vessel, vessel, run)
    }

    /// Prepares the run on `vessel` like [`Manoeuvre::prepare`] (its checks, its trim), with
    /// the `gains: auto` of every autopilot designed on `design` instead: a sampled vessel of
    /// an uncertainty campaign steered by the controller of the nominal one (issue 12).
    pub fn prepare_designed(
        &self,
        vessel: &Vessel,
        design: &Vessel,
        run: &RunSettings,
    ) -> Result<PreparedRun, ManoeuvreError> {
        let kind = self.kind();
        run.check(kind)?;
        let check = Checker {
            kind,
            vessel,
            design,
        };
        let plan = self.plan_of();
        let (bow_deg, always_neutral) = plan.trim_bow_deg();
        let bow = check.angle("bow_deg", bow_deg)?;
        let start = self
            .start()
            .resolve(&check, run.options, bow, always_neutral)?;
        let p = &vessel.data.propeller;
        let mut hints = MetricHints {
            approach_speed_mps: start.speed_mps,
            start_depth_m: start.depth_m,
            start_heading_rad: start.heading_rad,
            start_pitch_rad: start.pitch_rad,
            rpm_command: start.datum.rpm,
            ndot_max_rpm_s: p.ndot_max_rpm_s,
            q_max_nm: p.q_max,
            ..MetricHints::new(kind, self.metric_family())
        };
        let ctx = Context {
            check,
            start: &start,
            options: run.options,
        };
        let mut planned = plan.plan(&ctx, &mut hints)?;
        let autopilot = if plan.steers_itself() {
            planned.autopilot.take()
        } else {
            steer(self, plan, &start, design, run, &mut hints, &mut planned)?
        };
        if let Some(n) = planned.ndot_max {
            hints.ndot_max_rpm_s = n;
        }
        if let Some(q) = planned.q_max {
            hints.q_max_nm = q;
        }
        hints.scheduled_times_s.retain(|&t| t > 0.0);
        let setup = RunSetup {
            initial: start.initial,
            duration: run.duration_s,
            sample_interval: run.sample_s,
            options: run.options,
            solver: run.solver,
            ndot_max: planned.ndot_max,
            q_max: planned.q_max,
            limits: start.limits,
        };
        Ok(PreparedRun {
            setup,
            control: planned.control,
            trim: start.trim,
            metric_hints: hints,
            autopilot,
        })
    }
}

/// Puts the autopilot of the case's `control` (or of a closed-loop kind's own orders) on the
/// modes the kind leaves free, wrapping the kind's control; `control: off` on a closed-loop
/// kind and any `control` on an open-loop one are input errors naming the `control` key.
fn steer(
    m: &Manoeuvre,
    plan: &dyn Plan,
    start: &super::start::Start,
    vessel: &Vessel,
    run: &RunSettings,
    hints: &mut MetricHints,
    planned: &mut Planned,
) -> Result<Option<AutopilotRecord>, ManoeuvreError> {
    let kind = m.kind();
    let bad = |message: String| ManoeuvreError::BadValue {
        kind,
        key: "control".to_string(),
        message,
    };
    let spec = m.start().control;
    let own = plan.own_orders();
    let change = own.as_ref().map(|o| {
        (
            matches!(o.depth, Some(Order::Value(_))),
            matches!(o.heading, Some(Order::Value(_))),
        )
    });
    let orders = match (own, spec) {
        (Some(_), Some(ControlSpec::Off)) => {
            return Err(bad(
                "this kind is closed loop by definition: `control: off` is not allowed".into(),
            ));
        }
        // a closed-loop kind's own orders and pitch limit; `control` may set the gains, the
        // rudder limit and the depth reserve
        (Some(own), Some(ControlSpec::On(o))) => Orders {
            rudder_max_deg: o.rudder_max_deg,
            gains: o.gains,
            depth_reserve_deg: o.depth_reserve_deg,
            ..own
        },
        (Some(own), None) => own,
        (None, Some(ControlSpec::On(o))) if o.depth.is_some() || o.heading.is_some() => *o,
        (None, _) => return Ok(None),
    };
    let point = start_point(start);
    let (law, record) =
        crate::autopilot::build(&orders, vessel, run.options, point, plan.free_modes())
            .map_err(|e| bad(e.to_string()))?;
    hints.ordered_depth_m = record.ordered_depth_m;
    hints.ordered_heading_rad = record.ordered_heading_deg.map(f64::to_radians);
    hints.pitch_max_rad = Some(orders.pitch_max_deg.to_radians());
    if let Some((depth, heading)) = change {
        hints.depth_target_m = record.ordered_depth_m.filter(|_| depth);
        hints.heading_target_rad = record
            .ordered_heading_deg
            .map(f64::to_radians)
            .filter(|_| heading);
    }
    let inner = std::mem::replace(
        &mut planned.control,
        Box::new(crate::physics::simulate::Constant(Default::default())),
    );
    planned.control = Box::new(Steered { inner, law });
    Ok(Some(record))
}

/// Settings of a run that are not manoeuvre parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Duration [s].
    pub duration_s: f64,
    /// Output sample interval [s].
    pub sample_s: f64,
    /// Integrator settings.
    pub solver: SolverOptions<N_STATES>,
    /// Model switches.
    pub options: ModelOptions,
}

impl RunSettings {
    /// `duration_s` with samples every 0.5 s (docs/model.md Sec. 13.3), the default solver and the
    /// full model.
    pub fn new(duration_s: f64) -> RunSettings {
        RunSettings {
            duration_s,
            sample_s: 0.5,
            solver: default_solver(),
            options: ModelOptions::default(),
        }
    }

    fn check(&self, kind: &'static str) -> Result<(), ManoeuvreError> {
        let bad = |message: String| ManoeuvreError::Settings { kind, message };
        if !(self.duration_s > 0.0 && self.duration_s.is_finite()) {
            return Err(bad(format!(
                "duration_s must be finite and > 0, found {}",
                self.duration_s
            )));
        }
        if !(self.sample_s > 0.0 && self.sample_s.is_finite()) {
            return Err(bad(format!(
                "sample_s must be finite and > 0, found {}",
                self.sample_s
            )));
        }
        if self.duration_s / self.sample_s > MAX_SAMPLES {
            return Err(bad(format!(
                "duration_s / sample_s = {:.0} samples, more than the {MAX_SAMPLES:.0} one run may keep: use a longer sample_s",
                self.duration_s / self.sample_s
            )));
        }
        self.solver.check().map_err(|m| bad(format!("solver: {m}")))
    }
}

/// The most output samples one run may produce (each is kept in memory while its case runs).
pub const MAX_SAMPLES: f64 = 1e6;

/// A run ready for [`simulate`](crate::physics::simulate::simulate).
pub struct PreparedRun {
    /// Initial state, duration, sampling, model, solver, shaft and validity limits.
    pub setup: RunSetup,
    /// The command logic.
    pub control: Box<dyn Control + Send>,
    /// The neutral level flight the run starts from (`start_trim: neutral` and the
    /// neutral-level-flight kind).
    pub trim: Option<NeutralTrim>,
    /// What the metrics need to know about the manoeuvre.
    pub metric_hints: MetricHints,
    /// The autopilot the run steers with (its orders and gains), when `control` is on.
    pub autopilot: Option<AutopilotRecord>,
}

/// What a prepared run leaves once it has run: the run's summary and what the metrics and the
/// records need of its preparation.
#[derive(Debug)]
pub struct FinishedRun {
    /// Outcome, counters, switches and the extra channels' names.
    pub summary: RunSummary,
    /// The setup the run integrated.
    pub setup: RunSetup,
    /// The neutral level flight the run started from, when it did.
    pub trim: Option<NeutralTrim>,
    /// What the metrics need to know about the manoeuvre.
    pub metric_hints: MetricHints,
    /// The autopilot the run steered with, when `control` is on.
    pub autopilot: Option<AutopilotRecord>,
}

impl PreparedRun {
    /// The names of the extra trace channels the run will write (contributions and control law).
    pub fn channels(&self, vessel: &Vessel) -> Vec<String> {
        trace_channels(vessel, self.control.as_ref())
    }

    /// Runs the prepared case on `vessel` (the one it was prepared for), handing every sample to
    /// `sink` in time order: the one run path of `subsim run`, `subsim simulate`, localisation
    /// (its baseline and variant runs) and the benchmarks.
    pub fn run(self, vessel: &Vessel, sink: &mut dyn FnMut(&Sample)) -> FinishedRun {
        let PreparedRun {
            setup,
            mut control,
            trim,
            metric_hints,
            autopilot,
        } = self;
        let summary = simulate(vessel, &setup, control.as_mut(), sink);
        FinishedRun {
            summary,
            setup,
            trim,
            metric_hints,
            autopilot,
        }
    }
}

impl Manoeuvre {
    /// Prepares the manoeuvre on `vessel` and runs it ([`Manoeuvre::prepare`], then
    /// [`PreparedRun::run`]), for a caller that has not prepared it already.
    pub fn prepare_and_run(
        &self,
        vessel: &Vessel,
        run: &RunSettings,
        sink: &mut dyn FnMut(&Sample),
    ) -> Result<FinishedRun, ManoeuvreError> {
        Ok(self.prepare(vessel, run)?.run(vessel, sink))
    }
}

impl std::fmt::Debug for PreparedRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedRun")
            .field("setup", &self.setup)
            .field("trim", &self.trim)
            .field("metric_hints", &self.metric_hints)
            .finish_non_exhaustive()
    }
}

/// The plane a manoeuvre's order acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// The mixed rudder angle delta_r of the stern planes.
    Rudder,
    /// The mixed stern-plane angle delta_s.
    Stern,
    /// The bow (sail) planes delta_b.
    Bow,
}

/// Facts about a prepared manoeuvre that metric extraction needs besides the trajectory. SI
/// units; angles relative to the datum unless stated.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MetricHints {
    /// The kind name.
    pub kind: &'static str,
    /// The kind's metric family, which decides the metrics of the run.
    pub family: MetricFamily,
    /// Approach speed u0 [m/s].
    pub approach_speed_mps: f64,
    /// z0(0) [m]; depth changes are measured from it.
    pub start_depth_m: f64,
    /// psi(0) [rad]; heading changes are measured from it.
    pub start_heading_rad: f64,
    /// theta(0) [rad] (the trim pitch with `start_trim: neutral`); pitch changes are measured
    /// from it.
    pub start_pitch_rad: f64,
    /// Time of the first order (rudder or plane execute) [s]: 0 for every kind.
    pub order_time_s: f64,
    /// The plane of the order, when the kind works one plane.
    pub plane: Option<Plane>,
    /// The first ordered deflection [rad] (signed, relative to the datum).
    pub deflection_rad: Option<f64>,
    /// Zig-zag switch angle (heading or pitch change) or meander pitch threshold [rad].
    pub check_angle_rad: Option<f64>,
    /// Zig-zag switch depth change [m].
    pub check_depth_m: Option<f64>,
    /// Zig-zag executes limit (including the first), when given.
    pub executes: Option<u32>,
    /// Times of the scheduled command changes after t = 0 [s], ascending.
    pub scheduled_times_s: Vec<f64>,
    /// Shaft-speed command [rpm].
    pub rpm_command: f64,
    /// Largest rpm rate of the run [rpm/s].
    pub ndot_max_rpm_s: f64,
    /// Largest shaft torque of the run [N m].
    pub q_max_nm: f64,
    /// The depth the autopilot holds or goes to [m], when it steers the depth.
    pub ordered_depth_m: Option<f64>,
    /// The heading the autopilot holds or turns to [rad], when it steers the heading.
    pub ordered_heading_rad: Option<f64>,
    /// The autopilot's pitch limit [rad], when it steers.
    pub pitch_max_rad: Option<f64>,
    /// The ordered depth of a depth change [m] (the `depth_change` kind).
    pub depth_target_m: Option<f64>,
    /// The ordered heading of a course change [rad] (the `course_change` kind).
    pub heading_target_rad: Option<f64>,
    /// Whether the vessel has a ballast section (a casualty that never blows or floods then
    /// used 0 kg of air and flooded 0 m^3, rather than "not reached").
    pub has_ballast: bool,
}

impl MetricHints {
    /// The hints of a manoeuvre of `kind` (metric family `family`) with every other fact zero
    /// or unset, to be filled in by the kind.
    pub fn new(kind: &'static str, family: MetricFamily) -> MetricHints {
        MetricHints {
            kind,
            family,
            approach_speed_mps: 0.0,
            start_depth_m: 0.0,
            start_heading_rad: 0.0,
            start_pitch_rad: 0.0,
            order_time_s: 0.0,
            plane: None,
            deflection_rad: None,
            check_angle_rad: None,
            check_depth_m: None,
            executes: None,
            scheduled_times_s: Vec::new(),
            rpm_command: 0.0,
            ndot_max_rpm_s: 0.0,
            q_max_nm: 0.0,
            ordered_depth_m: None,
            ordered_heading_rad: None,
            pitch_max_rad: None,
            depth_target_m: None,
            heading_target_rad: None,
            has_ballast: false,
        }
    }
}
