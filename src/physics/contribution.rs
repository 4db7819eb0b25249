//! The seams of the right-hand side: force contributions with states of their own, and control
//! laws evaluated inside the right-hand side.
//!
//! The right-hand side F of docs/model.md Sec. 2 is a sum of contributions. The Thune force groups
//! (rigid body, hydrostatics, coefficient terms, cross-flow, sail vortex, propulsion; the files of
//! [`forces`](super::forces)) are the first one, called directly for speed; every further
//! contribution (a ballast model, a towed body, ...) implements [`Contribution`] and brings
//!
//! - its extra continuous states ([`Contribution::states`], their initial values and derivatives),
//! - its forces and moments, added to F in the body frame,
//! - its trace channels ([`Contribution::channels`]), appended after the 26 channels of Sec. 12,
//!
//! without any edit to the Thune force files. A control law that needs continuous states (the
//! integrator of a PID, a filter) declares them the same way through [`ControlLaw::states`].
//!
//! The extra states sit after the plant's 18 in the integrated vector, in this order: each
//! contribution's states in the order the contributions are given, then the control law's. A run
//! with no extra state integrates exactly the 18 plant states; one with extra states integrates
//! [`N_EXTENDED`](super::state::N_EXTENDED) entries, the unused tail with zero derivative and
//! left out of the error norm, so results do not depend on the padding.
//!
//! Nothing here may allocate inside [`Contribution::evaluate`] or [`ControlLaw::commands`]: both
//! run at every right-hand-side evaluation.

use std::fmt::Debug;

use super::commands::Commands;
use super::forces::Wrench;
use super::state::State;

/// One extra continuous state: its name (a trace/diagnostic label with its unit) and the absolute
/// tolerance of its error control.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraState {
    /// Name with unit suffix, e.g. `air_aft_kg`.
    pub name: String,
    /// Absolute tolerance of the adaptive error control, in the state's unit (> 0).
    pub atol: f64,
}

/// A force contribution with optional extra states.
pub trait Contribution: Debug + Send + Sync {
    /// Short name, for diagnostics.
    fn name(&self) -> &str;

    /// The contribution's extra states (empty for a stateless force).
    fn states(&self) -> &[ExtraState] {
        &[]
    }

    /// Writes the initial values of its states (`x.len() == self.states().len()`) for the start
    /// state `s`.
    fn initial(&self, _s: &State, _x: &mut [f64]) {}

    /// Adds its generalised force [X Y Z K M N] (body frame, N and N m) at time `t` to `f`, and
    /// writes the derivatives of its states into `dx` (`x`, `dx` have the length of
    /// [`Contribution::states`]). `commands` are the piecewise-constant commands of the
    /// scheduled and event switches (a contribution driven by commands, such as the ballast's
    /// valves and holes, reads its part of them; a control law's plane and shaft orders are not
    /// applied to them).
    fn evaluate(
        &self,
        t: f64,
        s: &State,
        commands: &Commands,
        x: &[f64],
        f: &mut Wrench,
        dx: &mut [f64],
    );

    /// Names (with unit suffix) of the trace channels it adds after the 26 of docs/model.md Sec. 12.
    fn channels(&self) -> &[String] {
        &[]
    }

    /// The values of its trace channels for state `s` and its states `x`, in the units of their names.
    fn channel_values(&self, _s: &State, _x: &[f64], _out: &mut [f64]) {}

    /// Whether the contribution is at rest (its states keep their initial values, it adds no
    /// force) for as long as the commands leave it alone, as the ballast of docs/model.md Sec. 16
    /// is with every valve closed and no hole. A run whose control never drives it
    /// ([`Control::drives_ballast`](super::simulate::Control::drives_ballast) false) leaves such
    /// a contribution out: no extra states, no channels, the same steps as without it.
    fn at_rest_unless_commanded(&self) -> bool {
        false
    }
}

/// Commands as a continuous function of time and state, evaluated inside the right-hand side
/// (an autopilot), with optional states of its own (a PID's integrators).
///
/// The simulation loop hands the law the piecewise-constant commands of the scheduled and event
/// switches; the law overwrites the commands it drives and leaves the others. The actuators
/// (plane and shaft dynamics with their rate and angle limits) then follow the result, as they
/// follow any command.
pub trait ControlLaw {
    /// The law's extra states.
    fn states(&self) -> &[ExtraState] {
        &[]
    }

    /// Writes the initial values of its states for the start state `s`.
    fn initial(&self, _s: &State, _x: &mut [f64]) {}

    /// Overwrites the driven commands in `commands` for time `t`, plant state `s` and the law's
    /// states `x`, and writes the derivatives of its states into `dx`.
    fn commands(&self, t: f64, s: &State, x: &[f64], commands: &mut Commands, dx: &mut [f64]);

    /// Names (with unit suffix) of the trace channels it adds after the contributions' channels
    /// (e.g. its own commands and whether they saturate).
    fn channels(&self) -> &[String] {
        &[]
    }

    /// The values of its trace channels at time `t` for the piecewise-constant `commands`, plant
    /// state `s` and its states `x`.
    fn channel_values(
        &self,
        _t: f64,
        _s: &State,
        _x: &[f64],
        _commands: &Commands,
        _out: &mut [f64],
    ) {
    }
}

/// Where each block of extra states sits in the tail of the integrated vector (offsets from the
/// first extra state).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExtraLayout {
    /// Start of each contribution's states, and one past the last contribution's.
    pub contribution_starts: Vec<usize>,
    /// Number of the control law's states (after the contributions').
    pub law_states: usize,
}

impl ExtraLayout {
    /// The layout of `contributions` followed by `law_states` control-law states.
    pub fn new<C: AsRef<dyn Contribution>>(contributions: &[C], law_states: usize) -> Self {
        let mut starts = Vec::with_capacity(contributions.len() + 1);
        let mut at = 0;
        starts.push(at);
        for c in contributions {
            at += c.as_ref().states().len();
            starts.push(at);
        }
        ExtraLayout {
            contribution_starts: starts,
            law_states,
        }
    }

    /// The contributions' state count.
    pub fn contribution_states(&self) -> usize {
        self.contribution_starts.last().copied().unwrap_or(0)
    }

    /// Every extra state.
    pub fn total(&self) -> usize {
        self.contribution_states() + self.law_states
    }

    /// The range of contribution `i`'s states.
    #[inline]
    pub fn contribution(&self, i: usize) -> std::ops::Range<usize> {
        self.contribution_starts[i]..self.contribution_starts[i + 1]
    }

    /// The range of the control law's states.
    #[inline]
    pub fn law(&self) -> std::ops::Range<usize> {
        let start = self.contribution_states();
        start..start + self.law_states
    }
}
