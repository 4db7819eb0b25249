//! The simulation loop (docs/model.md Sec. 13): segments between scheduled command switches with
//! integrator restarts, state events located on the dense output, the sail-velocity history
//! appended at accepted steps, events and segment ends, output samples on a fixed grid from the
//! dense output, validity limits, and the run's outcome and work counters.
//!
//! What the commands are is decided by a [`Control`] (the manoeuvre); this loop only asks it for
//! the next scheduled time and its state-event function, and tells it when either fires.

use nalgebra::SVector;

use std::sync::Arc;

use super::contribution::{Contribution, ControlLaw};
use super::dynamics::{Commands, Model, ModelOptions};
use super::integrator::{Counters, IntegrationError, Method, OdeSystem, SolverOptions, Stepper};
use super::sample::{N_EXTRA_CHANNELS, Sample};
use super::state::{N_EXTENDED, N_EXTRA_MAX, N_STATES, State, StateVector, idx};

/// The integrated length of a run with at most two extra states (an autopilot's integrators):
/// the shorter vector costs less per step than [`N_EXTENDED`]; the padding is not
/// error-controlled either way, so the two give the same trajectory.
const N_SMALL: usize = N_STATES + 2;
use super::vessel::Vessel;

impl OdeSystem<N_STATES> for Model<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &StateVector) -> StateVector {
        self.derivative(t, y)
    }
}

/// The system the integrator advances: the composed model and, when the control has one, its
/// continuous control law (borrowed for one step; the control changes only between steps).
struct Plant<'m, 'v> {
    model: &'m Model<'v>,
    law: Option<&'m dyn ControlLaw>,
}

impl<const N: usize> OdeSystem<N> for Plant<'_, '_> {
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        self.model.derivative_with(t, y, self.law)
    }
}

/// The command logic of a manoeuvre: piecewise-constant commands changed at scheduled times and
/// at zero crossings of a state-event function.
pub trait Control {
    /// The commands in force now.
    fn commands(&self) -> Commands;
    /// The first scheduled switch time strictly after `t`, if any.
    fn next_switch(&self, t: f64) -> Option<f64>;
    /// Called when the scheduled time `t` is reached.
    fn on_switch(&mut self, t: f64, state: &State);
    /// The state-event function g(t, y) whose zero crossing switches the commands, if any.
    fn event(&self, _t: f64, _state: &State) -> Option<f64> {
        None
    }
    /// Called at a located zero crossing of [`Control::event`].
    fn on_event(&mut self, _t: f64, _state: &State) {}
    /// The continuous part of the control, evaluated inside the right-hand side (an autopilot),
    /// if any. It sees the commands of [`Control::commands`] and overwrites those it drives.
    fn law(&self) -> Option<&dyn ControlLaw> {
        None
    }
    /// Whether the control may set [`Commands::ballast`] during the run (open a blow valve or a
    /// hole: a casualty). When it does not, the vessel's contributions that are at rest unless
    /// commanded (the ballast, docs/model.md Sec. 16) are left out of the run, which is then the
    /// run of the vessel without them, bit for bit.
    fn drives_ballast(&self) -> bool {
        false
    }
    /// The scripted events that fired during the run (a casualty's), in firing order.
    fn fired_events(&self) -> Vec<FiredEvent> {
        Vec::new()
    }
}

/// An event of a scripted control that fired during the run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FiredEvent {
    /// The event's `name`, or `events[i]`.
    pub name: String,
    /// When it fired [s].
    pub t: f64,
    /// Whether it is a failure (an event with a `jam` or `flood` action).
    pub failure: bool,
}

/// Commands that never change.
#[derive(Debug, Clone, Copy)]
pub struct Constant(pub Commands);

impl Control for Constant {
    fn commands(&self) -> Commands {
        self.0
    }
    fn next_switch(&self, _t: f64) -> Option<f64> {
        None
    }
    fn on_switch(&mut self, _t: f64, _state: &State) {}
    fn drives_ballast(&self) -> bool {
        !self.0.ballast.is_idle()
    }
}

/// Depth limits beyond which the model is not valid or the run is of no further interest.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ValidityLimits {
    /// The run ends with [`Outcome::Surfaced`] when z0 rises above this depth [m].
    pub surface_m: Option<f64>,
    /// The run ends with [`Outcome::DepthLimit`] when z0 goes below this depth [m].
    pub depth_m: Option<f64>,
}

/// One run's inputs besides the vessel and the control.
#[derive(Debug, Clone)]
pub struct RunSetup {
    /// Initial state at t = 0.
    pub initial: StateVector,
    /// End time [s].
    pub duration: f64,
    /// Output sample interval [s] (samples at 0, dt, 2 dt, ..., and at the end time).
    pub sample_interval: f64,
    /// Model switches.
    pub options: ModelOptions,
    /// Integrator settings.
    pub solver: SolverOptions<N_STATES>,
    /// Largest rpm rate [rpm/s]; the data set's default when `None`.
    pub ndot_max: Option<f64>,
    /// Largest shaft torque [N m]; the data set's default when `None`.
    pub q_max: Option<f64>,
    /// Depth limits.
    pub limits: ValidityLimits,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// Reached the end time.
    Completed,
    /// z0 rose above the surface limit at `t`.
    Surfaced { t: f64 },
    /// z0 went below the depth limit at `t`.
    DepthLimit { t: f64 },
    /// The integration failed (non-finite state, step budget, step-size underflow).
    Diverged { t: f64, reason: String },
    /// The run used up its work budget (right-hand-side evaluations) or its wall-clock limit at
    /// `t`; `reason` says which.
    BudgetExceeded { t: f64, reason: String },
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Completed => write!(f, "completed"),
            Outcome::Surfaced { t } => write!(f, "surfaced at t = {t:.2} s"),
            Outcome::DepthLimit { t } => write!(f, "depth limit at t = {t:.2} s"),
            Outcome::Diverged { t, reason } => write!(f, "diverged at t = {t:.2} s: {reason}"),
            Outcome::BudgetExceeded { t, reason } => {
                write!(f, "budget exceeded at t = {t:.2} s: {reason}")
            }
        }
    }
}

/// A switch of the commands that happened during the run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SwitchRecord {
    /// Time [s].
    pub t: f64,
    /// `true` for a located state event, `false` for a scheduled switch.
    pub event: bool,
}

/// What a run returns besides its samples.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunSummary {
    pub outcome: Outcome,
    pub counters: Counters,
    /// Every command switch, in time order.
    pub switches: Vec<SwitchRecord>,
    /// The time the run ended [s].
    pub t_end: f64,
    /// Names of the extra trace channels of the samples ([`Sample::extra`]): the contributions',
    /// then the control law's.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channels: Vec<String>,
    /// The scripted events that fired ([`Control::fired_events`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FiredEvent>,
}

/// The outcome when state `y` at `t` is already beyond a validity limit.
fn beyond_limits<const N: usize>(
    limits: &ValidityLimits,
    t: f64,
    y: &SVector<f64, N>,
) -> Option<Outcome> {
    let z = y[idx::Z0];
    if limits.surface_m.is_some_and(|zs| z < zs) {
        Some(Outcome::Surfaced { t })
    } else if limits.depth_m.is_some_and(|zd| z > zd) {
        Some(Outcome::DepthLimit { t })
    } else {
        None
    }
}

/// Event-location tolerance [s], tighter than the 1e-6 s of docs/model.md Sec. 13.4.
const EVENT_TOL: f64 = 1e-7;

/// Which located crossing ends or switches the run, earliest first.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Crossing {
    Control,
    Surface,
    Depth,
}

/// Runs one manoeuvre, handing every output sample to `sink` in time order.
///
/// The run never panics on numerics: a failed integration ends as [`Outcome::Diverged`] with the
/// samples up to that point delivered.
///
/// A run whose vessel carries contributions with states, or whose control has a law with states,
/// integrates the plant's 18 states followed by those extra states
/// ([`crate::physics::contribution`]); one without integrates the 18 alone.
pub fn simulate(
    vessel: &Vessel,
    setup: &RunSetup,
    control: &mut dyn Control,
    sink: &mut dyn FnMut(&Sample),
) -> RunSummary {
    let law_states = control.law().map_or(0, |l| l.states().len());
    let mut model = Model::new(vessel, setup.options, control.commands(), &setup.initial)
        .with_extra(active_contributions(vessel, control), law_states);
    if let Some(n) = setup.ndot_max {
        model.shaft.ndot_max = n;
    }
    if let Some(q) = setup.q_max {
        model.shaft.q_max = q;
    }
    let channels = trace_channels(vessel, control);
    let n_channels = channels.len();
    let n_extra = model.layout.total();
    if n_extra > N_EXTRA_MAX || n_channels > N_EXTRA_CHANNELS {
        return RunSummary {
            outcome: Outcome::Diverged {
                t: 0.0,
                reason: format!(
                    "the run has {n_extra} extra states and {n_channels} extra channels; at most \
                     {N_EXTRA_MAX} and {N_EXTRA_CHANNELS} are supported"
                ),
            },
            counters: Counters::default(),
            switches: Vec::new(),
            t_end: 0.0,
            channels,
            events: Vec::new(),
        };
    }
    let mut summary = if n_extra == 0 && n_channels == 0 {
        run::<N_STATES>(model, setup, setup.solver, setup.initial, control, sink)
    } else if n_extra <= N_SMALL - N_STATES {
        let (solver, initial) = extend::<N_SMALL>(&model, setup, control);
        run::<N_SMALL>(model, setup, solver, initial, control, sink)
    } else {
        let (solver, initial) = extend::<N_EXTENDED>(&model, setup, control);
        run::<N_EXTENDED>(model, setup, solver, initial, control, sink)
    };
    summary.channels = channels;
    summary.events = control.fired_events();
    summary
}

/// The names of the extra trace channels a run of `vessel` under `control` produces, in the
/// order of [`Sample::extra`]: the vessel's contributions', then the control law's (what
/// [`RunSummary::channels`] reports after the run; known before it, for writers that stream).
pub fn trace_channels(vessel: &Vessel, control: &dyn Control) -> Vec<String> {
    let mut channels: Vec<String> = active_contributions(vessel, control)
        .iter()
        .flat_map(|c| c.channels().iter().cloned())
        .collect();
    if let Some(law) = control.law() {
        channels.extend(law.channels().iter().cloned());
    }
    channels
}

/// The vessel's contributions that take part in a run under `control`: all of them, except those
/// at rest unless commanded when the control never drives the ballast
/// ([`Contribution::at_rest_unless_commanded`], [`Control::drives_ballast`]).
pub fn active_contributions(vessel: &Vessel, control: &dyn Control) -> Vec<Arc<dyn Contribution>> {
    let driven = control.drives_ballast();
    vessel
        .contributions
        .iter()
        .filter(|c| driven || !c.at_rest_unless_commanded())
        .cloned()
        .collect()
}

/// The solver settings and initial vector of a run with extra states: the plant's, then each
/// extra state's tolerance and initial value; the unused tail starts at 0 with infinite
/// tolerance (not error-controlled).
fn extend<const N: usize>(
    model: &Model<'_>,
    setup: &RunSetup,
    control: &dyn Control,
) -> (SolverOptions<N>, SVector<f64, N>) {
    let s0 = State::from_vector(&setup.initial);
    let mut y = SVector::<f64, N>::zeros();
    y.fixed_rows_mut::<N_STATES>(0).copy_from(&setup.initial);
    let mut atol = [f64::INFINITY; N_EXTRA_MAX];
    {
        let x = &mut y.as_mut_slice()[N_STATES..];
        for (i, c) in model.extra.iter().enumerate() {
            let r = model.layout.contribution(i);
            c.initial(&s0, &mut x[r.clone()]);
            for (a, st) in atol[r].iter_mut().zip(c.states()) {
                *a = st.atol;
            }
        }
        if let Some(law) = control.law() {
            let r = model.layout.law();
            law.initial(&s0, &mut x[r.clone()]);
            for (a, st) in atol[r].iter_mut().zip(law.states()) {
                *a = st.atol;
            }
        }
    }
    let method = match setup.solver.method {
        Method::Adaptive {
            rtol,
            atol: plant,
            h_max,
            h_init,
        } => {
            let mut full = SVector::<f64, N>::zeros();
            full.fixed_rows_mut::<N_STATES>(0).copy_from(&plant);
            full.as_mut_slice()[N_STATES..].copy_from_slice(&atol[..N - N_STATES]);
            Method::Adaptive {
                rtol,
                atol: full,
                h_max,
                h_init,
            }
        }
        Method::Fixed { h } => Method::Fixed { h },
    };
    let solver = SolverOptions {
        method,
        max_steps: setup.solver.max_steps,
        max_rhs_evals: setup.solver.max_rhs_evals,
        wall_limit: setup.solver.wall_limit,
    };
    (solver, y)
}

/// One output sample at `t`: the 26 channels of the plant, the contributions' channels and the
/// control law's.
fn sample_at<const N: usize>(
    model: &Model<'_>,
    law: Option<&dyn ControlLaw>,
    t: f64,
    y: &SVector<f64, N>,
) -> Sample {
    let mut sample = Sample::from_state(model.vessel, t, y);
    if N > N_STATES {
        let s = State::from_vector(y);
        let x = &y.as_slice()[N_STATES..];
        let mut at = 0;
        for (i, c) in model.extra.iter().enumerate() {
            let k = c.channels().len();
            c.channel_values(
                &s,
                &x[model.layout.contribution(i)],
                &mut sample.extra[at..at + k],
            );
            at += k;
        }
        if let Some(law) = law {
            let k = law.channels().len();
            law.channel_values(
                t,
                &s,
                &x[model.layout.law()],
                &model.commands,
                &mut sample.extra[at..at + k],
            );
        }
    }
    sample
}

/// The integrated system for the next step.
fn plant<'m, 'v>(model: &'m Model<'v>, control: &'m dyn Control) -> Plant<'m, 'v> {
    Plant {
        model,
        law: control.law(),
    }
}

/// The simulation loop over an integrated vector of length `N` (18, or 18 plus extra states).
fn run<const N: usize>(
    mut model: Model<'_>,
    setup: &RunSetup,
    solver: SolverOptions<N>,
    initial: SVector<f64, N>,
    control: &mut dyn Control,
    sink: &mut dyn FnMut(&Sample),
) -> RunSummary {
    let mut stepper = Stepper::new(solver);
    let t_end = setup.duration;
    let dt = setup.sample_interval;
    let mut switches = Vec::new();

    let mut t = 0.0;
    let mut y = initial;
    sink(&sample_at(&model, control.law(), 0.0, &y));
    // Samples at k dt for k = 0 .. n_samples - 1, the last one clipped to the end time.
    let n_samples = ((t_end / dt - 1e-9).ceil().max(0.0) as usize).saturating_add(1);
    let sample_time = |k: usize| (k as f64 * dt).min(t_end);
    let mut next_sample = 1usize;

    stepper.start(&plant(&model, control), t, y);
    let outcome = loop {
        if t >= t_end {
            break Outcome::Completed;
        }
        let t_switch = control.next_switch(t).filter(|&ts| ts < t_end);
        let t_stop = t_switch.unwrap_or(t_end);
        if let Err(e) = stepper.step(&plant(&model, control), t_stop) {
            let (t_fail, reason) = match e {
                IntegrationError::NonFinite { t } => (t, "non-finite state".to_string()),
                IntegrationError::StepBudget { t, steps } => {
                    (t, format!("step budget exhausted after {steps} steps"))
                }
                IntegrationError::WorkBudget { t, rhs_evals } => {
                    break Outcome::BudgetExceeded {
                        t,
                        reason: format!(
                            "work budget of {} right-hand-side evaluations used up ({rhs_evals} evaluations)",
                            setup.solver.max_rhs_evals
                        ),
                    };
                }
                IntegrationError::WallClock { t, seconds } => {
                    break Outcome::BudgetExceeded {
                        t,
                        reason: format!(
                            "wall-clock limit of {seconds} s reached (--case-timeout-s; this outcome depends on the machine and its load: it is not deterministic)"
                        ),
                    };
                }
                IntegrationError::StepSizeUnderflow { t } => (t, "step size underflow".to_string()),
                IntegrationError::InvalidRequest { t, reason } => (t, reason.to_string()),
            };
            break Outcome::Diverged { t: t_fail, reason };
        }
        let (t_old, t_new) = (stepper.t_prev(), stepper.t());

        // Earliest located crossing of the control event and the validity limits on this step.
        let mut first: Option<(f64, Crossing)> = None;
        let mut consider = |tc: Option<f64>, kind: Crossing| {
            if let Some(tc) = tc
                && first.is_none_or(|(t0, _)| tc < t0)
            {
                first = Some((tc, kind));
            }
        };
        if control
            .event(t_old, &State::from_vector(stepper.y_prev()))
            .is_some()
        {
            let ctl: &dyn Control = control;
            consider(
                stepper.locate(
                    |tt, yy| ctl.event(tt, &State::from_vector(yy)).unwrap_or(1.0),
                    EVENT_TOL,
                ),
                Crossing::Control,
            );
        }
        if let Some(zs) = setup.limits.surface_m {
            consider(
                stepper.locate(|_, yy| yy[idx::Z0] - zs, EVENT_TOL),
                Crossing::Surface,
            );
        }
        if let Some(zd) = setup.limits.depth_m {
            consider(
                stepper.locate(|_, yy| zd - yy[idx::Z0], EVENT_TOL),
                Crossing::Depth,
            );
        }

        let t_reached = first.map_or(t_new, |(tc, _)| tc);
        while next_sample < n_samples && sample_time(next_sample) <= t_reached {
            let ts = sample_time(next_sample);
            let ys = if ts == t_new {
                *stepper.y()
            } else {
                stepper.dense(ts)
            };
            sink(&sample_at(&model, control.law(), ts, &ys));
            next_sample += 1;
        }

        match first {
            Some((tc, kind)) => {
                let yc = stepper.dense(tc);
                model.record(tc, &yc);
                t = tc;
                y = yc;
                match kind {
                    Crossing::Surface => break Outcome::Surfaced { t: tc },
                    Crossing::Depth => break Outcome::DepthLimit { t: tc },
                    Crossing::Control => {
                        control.on_event(tc, &State::from_vector(&y));
                        switches.push(SwitchRecord { t: tc, event: true });
                        // An event located on the scheduled switch time must not swallow it.
                        if Some(tc) == t_switch {
                            control.on_switch(tc, &State::from_vector(&y));
                            switches.push(SwitchRecord {
                                t: tc,
                                event: false,
                            });
                        }
                        // The restart point may lie within the location tolerance beyond a
                        // validity limit crossed at the same instant: end the run there.
                        if let Some(o) = beyond_limits(&setup.limits, tc, &y) {
                            break o;
                        }
                        model.commands = control.commands();
                        stepper.start(&plant(&model, control), t, y);
                    }
                }
            }
            None => {
                t = t_new;
                y = *stepper.y();
                model.record(t, &y);
                if Some(t) == t_switch {
                    control.on_switch(t, &State::from_vector(&y));
                    switches.push(SwitchRecord { t, event: false });
                    model.commands = control.commands();
                    stepper.start(&plant(&model, control), t, y);
                }
            }
        }
    };
    // A run ended early delivers its last state as a final sample.
    if !matches!(outcome, Outcome::Completed | Outcome::Diverged { .. })
        && sample_time(next_sample - 1) < t
    {
        sink(&sample_at(&model, control.law(), t, &y));
    }
    RunSummary {
        outcome,
        counters: stepper.counters(),
        switches,
        t_end: t,
        channels: Vec::new(),
        events: Vec::new(),
    }
}
