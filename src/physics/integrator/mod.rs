//! Explicit Runge-Kutta integration, generic and blind to submarines.
//!
//! The pieces are separate types: the equations ([`OdeSystem`]), the method's coefficients as data
//! ([`ButcherTableau`], [`DORMAND_PRINCE_54`]), its configuration ([`SolverOptions`], [`Method`]),
//! the state of one integration ([`Stepper`]), its failures ([`IntegrationError`], each carrying
//! the time `t` it happened at) and its work ([`Counters`]). [`catalogue`] holds the analytic
//! problems the tests (and benchmarks) run.
//!
//! The caller drives the integration one accepted step at a time (docs/model.md Sec. 13):
//!
//! ```text
//! stepper.start(&sys, t0, y0)
//! loop {
//!     stepper.step(&sys, t_switch)?          // never beyond t_switch, lands on it exactly
//!     append (t, y) to the system's history  // the system may change between steps
//!     if let Some(tc) = stepper.locate(g, 1e-6) { y_c = stepper.dense(tc); ...; stepper.start(&sys, tc, y_c) }
//!     sample output times in (t_prev, t] with stepper.dense
//!     at t == t_switch: change the command, stepper.start(&sys, t, y)
//! }
//! ```
//!
//! The stepper reuses the last stage of a step, f(t, y), as the first stage of the next (FSAL).
//! A system that changes between steps must therefore not change its value at the step's end
//! point (t, y); when it does, call [`Stepper::start`] to evaluate it afresh.
//!
//! Nothing here allocates: states are `SVector`s on the stack.

pub mod catalogue;
mod stepper;
mod tableau;

pub use stepper::Stepper;
pub use tableau::{ButcherTableau, DORMAND_PRINCE_54};

use nalgebra::SVector;
use serde::Serialize;

/// A system of first-order ordinary differential equations y' = f(t, y) of dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// The right-hand side f(t, y).
    fn rhs(&self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;
}

/// How steps are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method<const N: usize> {
    /// Error-controlled steps: the local error estimate in the RMS norm with weights
    /// `sc_i = atol_i + rtol * max(|y_i|, |y_new_i|)` is kept at or below 1.
    Adaptive {
        /// Relative tolerance, >= 0.
        rtol: f64,
        /// Absolute tolerance per component, > 0, in the component's unit. A component whose
        /// tolerance is `+inf` is not error-controlled: it is left out of the error norm (which
        /// averages over the controlled components only), e.g. unused padding states.
        atol: SVector<f64, N>,
        /// Largest step [s]; `f64::INFINITY` for none.
        h_max: f64,
        /// First step after each (re)start [s]; `None` for Hairer's heuristic.
        h_init: Option<f64>,
    },
    /// Constant steps `h` [s] without error control; the last one or two steps before a stop time
    /// share the remainder (each between h/2 and 1.1 h, unless the whole segment is shorter) so
    /// that no tiny step is left over. A non-finite state is reported at once, not retried.
    Fixed {
        /// Step [s], > 0.
        h: f64,
    },
}

/// Configuration of a [`Stepper`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions<const N: usize> {
    pub method: Method<N>,
    /// Budget of attempted (accepted + rejected) steps over the stepper's life, restarts included.
    pub max_steps: usize,
    /// Budget of right-hand-side evaluations over the stepper's life, restarts included: the
    /// deterministic work budget of a run (the same evaluations on every machine). `u64::MAX`
    /// for none. Checked before each step attempt, so a run may pass it by one attempt's
    /// evaluations.
    pub max_rhs_evals: u64,
    /// Wall-clock time the stepper may take from its creation; `None` for no limit. Unlike the
    /// budgets above, where it stops depends on the machine and its load.
    pub wall_limit: Option<std::time::Duration>,
}

impl<const N: usize> SolverOptions<N> {
    /// Default step budget of the constructors below.
    pub const DEFAULT_MAX_STEPS: usize = 100_000;

    /// Adaptive steps with no maximum step and Hairer's initial step.
    pub fn adaptive(rtol: f64, atol: SVector<f64, N>) -> Self {
        Self {
            method: Method::Adaptive {
                rtol,
                atol,
                h_max: f64::INFINITY,
                h_init: None,
            },
            max_steps: Self::DEFAULT_MAX_STEPS,
            max_rhs_evals: u64::MAX,
            wall_limit: None,
        }
    }

    /// Constant steps `h`.
    pub fn fixed(h: f64) -> Self {
        Self {
            method: Method::Fixed { h },
            max_steps: Self::DEFAULT_MAX_STEPS,
            max_rhs_evals: u64::MAX,
            wall_limit: None,
        }
    }

    /// The first reason these options cannot be used, if any.
    pub fn check(&self) -> Result<(), &'static str> {
        match self.method {
            Method::Adaptive {
                rtol,
                atol,
                h_max,
                h_init,
            } => {
                if !(rtol >= 0.0 && rtol.is_finite()) {
                    return Err("rtol must be finite and >= 0");
                }
                if !atol.iter().all(|&a| a > 0.0) {
                    return Err("every atol must be > 0");
                }
                if !atol.iter().any(|a| a.is_finite()) {
                    return Err("at least one atol must be finite");
                }
                if h_max.is_nan() || h_max <= 0.0 {
                    return Err("h_max must be > 0");
                }
                if let Some(h) = h_init
                    && !(h > 0.0 && h.is_finite())
                {
                    return Err("h_init must be finite and > 0");
                }
            }
            Method::Fixed { h } => {
                if !(h > 0.0 && h.is_finite()) {
                    return Err("the fixed step h must be finite and > 0");
                }
            }
        }
        Ok(())
    }
}

/// Work done by a [`Stepper`] since it was created (kept across restarts).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct Counters {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts (error too large or non-finite state).
    pub rejected: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evals: u64,
}

/// Why an integration stopped. Every variant carries the time of the last accepted state [s].
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// The state or its derivative became NaN or infinite and smaller steps did not help.
    #[error("diverged at t = {t} s: non-finite state")]
    NonFinite { t: f64 },
    /// `max_steps` attempted steps were used up.
    #[error("step budget exhausted at t = {t} s: {steps} steps attempted")]
    StepBudget { t: f64, steps: u64 },
    /// `max_rhs_evals` right-hand-side evaluations were used up.
    #[error("work budget exhausted at t = {t} s: {rhs_evals} right-hand-side evaluations")]
    WorkBudget { t: f64, rhs_evals: u64 },
    /// The wall-clock limit passed.
    #[error("wall-clock limit of {seconds} s reached at t = {t} s")]
    WallClock { t: f64, seconds: f64 },
    /// The error control asked for a step too small to advance t.
    #[error("step size underflow at t = {t} s")]
    StepSizeUnderflow { t: f64 },
    /// The stepper was used against its contract (bad options, stop time not ahead, no start).
    #[error("invalid integrator request at t = {t} s: {reason}")]
    InvalidRequest { t: f64, reason: &'static str },
}

#[cfg(test)]
mod tests;
