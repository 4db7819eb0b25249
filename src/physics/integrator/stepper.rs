//! The Dormand-Prince 5(4) stepper: one accepted step per call, dense output and event location
//! on the last step.

use nalgebra::SVector;

use super::tableau::{ButcherTableau, DORMAND_PRINCE_54};
use super::{Counters, IntegrationError, Method, OdeSystem, SolverOptions};
use crate::physics::roots::brent;

const STAGES: usize = 7;
const TABLEAU: ButcherTableau<STAGES> = DORMAND_PRINCE_54;
const LAST: usize = STAGES - 1;

/// Step-size controller (Hairer, Nørsett & Wanner I, Sec. II.4, with Gustafsson's PI term as in
/// DOPRI5): `h_new = h * clamp(SAFETY * err^-ALPHA * err_prev^BETA, FACTOR_MIN, FACTOR_MAX)`.
const SAFETY: f64 = 0.9;
const FACTOR_MIN: f64 = 0.2;
const FACTOR_MAX: f64 = 10.0;
const BETA: f64 = 0.04;
/// 1 / (embedded order + 1): the error estimate is O(h^5) for the 5(4) pair.
const EXPONENT: f64 = 1.0 / (TABLEAU.embedded_order as f64 + 1.0);
const ALPHA: f64 = EXPONENT - 0.75 * BETA;
/// err_prev after a restart and lower bound for it (as in DOPRI5).
const ERR_PREV_FLOOR: f64 = 1e-4;
/// A step may be stretched by up to this factor to land on the stop time.
const STRETCH: f64 = 1.1;
/// Consecutive non-finite attempts in one step before giving up.
const MAX_NONFINITE_ATTEMPTS: u32 = 10;

/// Integrates an [`OdeSystem`] with the Dormand-Prince 5(4) pair, one accepted step per
/// [`Stepper::step`], keeping the last step's stages for [`Stepper::dense`] and
/// [`Stepper::locate`].
#[derive(Debug, Clone)]
pub struct Stepper<const N: usize> {
    options: SolverOptions<N>,
    /// When the stepper was made (for [`SolverOptions::wall_limit`]).
    created: std::time::Instant,
    invalid: Option<&'static str>,
    started: bool,
    t: f64,
    y: SVector<f64, N>,
    t_prev: f64,
    y_prev: SVector<f64, N>,
    /// Two stage sets: the last accepted step's and the one being tried.
    stages: [[SVector<f64, N>; STAGES]; 2],
    /// Index in `stages` of the last accepted step; its last stage is f(t, y).
    accepted: usize,
    /// Proposed next step; `None` right after a (re)start.
    h_next: Option<f64>,
    err_prev: f64,
    counters: Counters,
    /// Number of error-controlled components (finite atol); N for fixed steps.
    controlled: usize,
}

impl<const N: usize> Stepper<N> {
    /// A stepper with these options; call [`Stepper::start`] before stepping. Invalid options are
    /// reported by the first [`Stepper::step`] as [`IntegrationError::InvalidRequest`].
    pub fn new(options: SolverOptions<N>) -> Self {
        let zero = SVector::zeros();
        Self {
            options,
            created: std::time::Instant::now(),
            invalid: options.check().err(),
            started: false,
            t: 0.0,
            y: zero,
            t_prev: 0.0,
            y_prev: zero,
            stages: [[zero; STAGES]; 2],
            accepted: 0,
            h_next: None,
            err_prev: ERR_PREV_FLOOR,
            counters: Counters::default(),
            controlled: match options.method {
                Method::Adaptive { atol, .. } => atol.iter().filter(|a| a.is_finite()).count(),
                Method::Fixed { .. } => N,
            },
        }
    }

    /// (Re)starts at (t0, y0): evaluates f(t0, y0) afresh and forgets the step-size history.
    /// Counters are kept. Until the next step, `t_prev() == t()`.
    pub fn start(&mut self, sys: &impl OdeSystem<N>, t0: f64, y0: SVector<f64, N>) {
        self.started = true;
        self.t = t0;
        self.y = y0;
        self.t_prev = t0;
        self.y_prev = y0;
        self.stages[self.accepted][LAST] = sys.rhs(t0, &y0);
        self.counters.rhs_evals += 1;
        self.h_next = None;
        self.err_prev = ERR_PREV_FLOOR;
    }

    /// Takes exactly one accepted step towards `t_stop` (> t): never beyond it, and landing on it
    /// exactly (bit for bit) when it reaches it. When the remainder is at most 1.1 proposals (and
    /// at most `h_max`) the step is stretched to land; when it is less than two proposals it is
    /// split into two equal steps. So the landing step is never shorter than the one before it.
    ///
    /// Adaptive: a rejected attempt is retried with a smaller step; an attempt with a non-finite
    /// state or error counts as rejected and is retried with a step 5 times smaller.
    ///
    /// On error the last accepted step (t, y, dense output) is unchanged.
    pub fn step(&mut self, sys: &impl OdeSystem<N>, t_stop: f64) -> Result<(), IntegrationError> {
        let t = self.t;
        let invalid = |reason| Err(IntegrationError::InvalidRequest { t, reason });
        if let Some(reason) = self.invalid {
            return invalid(reason);
        }
        if !self.started {
            return invalid("step called before start");
        }
        if t_stop.is_nan() || t_stop <= t {
            return invalid("t_stop is not after the current time");
        }
        if !is_finite(&self.y) || !is_finite(&self.stages[self.accepted][LAST]) {
            return Err(IntegrationError::NonFinite { t });
        }
        match self.options.method {
            Method::Fixed { h } => self.step_fixed(sys, h, t_stop),
            Method::Adaptive {
                rtol,
                atol,
                h_max,
                h_init,
            } => self.step_adaptive(sys, rtol, &atol, h_max, h_init, t_stop),
        }
    }

    fn step_fixed(
        &mut self,
        sys: &impl OdeSystem<N>,
        h: f64,
        t_stop: f64,
    ) -> Result<(), IntegrationError> {
        self.check_budget()?;
        let (h, lands) = fit(h, t_stop - self.t, f64::INFINITY);
        let t_new = if lands { t_stop } else { self.t + h };
        if t_new <= self.t {
            return Err(IntegrationError::StepSizeUnderflow { t: self.t });
        }
        let y_new = self.attempt(sys, t_new);
        if !is_finite(&y_new) || !is_finite(&self.trial()[LAST]) {
            return Err(IntegrationError::NonFinite { t: self.t });
        }
        self.accept(t_new, y_new);
        Ok(())
    }

    fn step_adaptive(
        &mut self,
        sys: &impl OdeSystem<N>,
        rtol: f64,
        atol: &SVector<f64, N>,
        h_max: f64,
        h_init: Option<f64>,
        t_stop: f64,
    ) -> Result<(), IntegrationError> {
        let mut h = match (self.h_next, h_init) {
            (Some(h), _) | (None, Some(h)) => h,
            (None, None) => self.initial_step(sys, rtol, atol, h_max),
        }
        .min(h_max);
        let mut rejected = false;
        let mut nonfinite_run = 0;
        loop {
            self.check_budget()?;
            let (h_try, lands) = fit(h, t_stop - self.t, h_max);
            let t_new = if lands { t_stop } else { self.t + h_try };
            if (!lands && h_try <= 10.0 * f64::EPSILON * self.t.abs()) || t_new <= self.t {
                let t = self.t;
                return Err(if nonfinite_run > 0 {
                    IntegrationError::NonFinite { t }
                } else {
                    IntegrationError::StepSizeUnderflow { t }
                });
            }
            let y_new = self.attempt(sys, t_new);
            let err = self.error_norm(t_new - self.t, &y_new, rtol, atol);
            if !(err.is_finite() && is_finite(&y_new) && is_finite(&self.trial()[LAST])) {
                self.counters.rejected += 1;
                nonfinite_run += 1;
                if nonfinite_run >= MAX_NONFINITE_ATTEMPTS {
                    return Err(IntegrationError::NonFinite { t: self.t });
                }
                rejected = true;
                h = h_try * FACTOR_MIN;
                continue;
            }
            nonfinite_run = 0;
            if err <= 1.0 {
                // err = 0 gives an infinite factor, clamped to FACTOR_MAX.
                let mut factor = (SAFETY * err.powf(-ALPHA) * self.err_prev.powf(BETA))
                    .clamp(FACTOR_MIN, FACTOR_MAX);
                if rejected {
                    factor = factor.min(1.0);
                }
                let h_taken = t_new - self.t;
                let mut h_next = h_taken * factor;
                if h_taken < h {
                    // Shortened to land: that says nothing against the proposal, keep it.
                    h_next = h_next.max(h);
                }
                self.h_next = Some(h_next);
                self.err_prev = err.max(ERR_PREV_FLOOR);
                self.accept(t_new, y_new);
                return Ok(());
            }
            self.counters.rejected += 1;
            rejected = true;
            h = h_try * (SAFETY * err.powf(-EXPONENT)).max(FACTOR_MIN);
        }
    }

    /// Hairer's initial step (Hairer, Nørsett & Wanner I, Sec. II.4): one extra evaluation of f.
    fn initial_step(
        &mut self,
        sys: &impl OdeSystem<N>,
        rtol: f64,
        atol: &SVector<f64, N>,
        h_max: f64,
    ) -> f64 {
        let f0 = self.stages[self.accepted][LAST];
        let sc = atol + self.y.abs() * rtol;
        let n = self.controlled;
        let d0 = rms(&self.y.component_div(&sc), n);
        let d1 = rms(&f0.component_div(&sc), n);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        }
        .min(h_max);
        let y1 = self.y + f0 * h0;
        let f1 = sys.rhs(self.t + h0, &y1);
        self.counters.rhs_evals += 1;
        let d2 = rms(&(f1 - f0).component_div(&sc), n) / h0;
        // f64::max ignores a NaN d2 (f non-finite at y1): the step loop deals with that.
        let d12 = d1.max(d2);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(EXPONENT)
        };
        (100.0 * h0).min(h1).min(h_max)
    }

    /// Fills the trial stage set for a step from (t, y) to t_new and returns y_new.
    fn attempt(&mut self, sys: &impl OdeSystem<N>, t_new: f64) -> SVector<f64, N> {
        let h = t_new - self.t;
        let trial = 1 - self.accepted;
        self.stages[trial][0] = self.stages[self.accepted][LAST];
        for i in 1..LAST {
            let y_i = combine(&self.y, h, &TABLEAU.a[i][..i], &self.stages[trial][..i]);
            self.stages[trial][i] = sys.rhs(self.t + TABLEAU.c[i] * h, &y_i);
        }
        // FSAL: the last stage is f(t_new, y_new).
        let y_new = combine(&self.y, h, &TABLEAU.b[..LAST], &self.stages[trial][..LAST]);
        self.stages[trial][LAST] = sys.rhs(t_new, &y_new);
        self.counters.rhs_evals += LAST as u64;
        y_new
    }

    fn trial(&self) -> &[SVector<f64, N>; STAGES] {
        &self.stages[1 - self.accepted]
    }

    /// Hairer's RMS norm of the trial step's error estimate, weights
    /// `sc_i = atol_i + rtol * max(|y_i|, |y_new_i|)`.
    fn error_norm(
        &self,
        h: f64,
        y_new: &SVector<f64, N>,
        rtol: f64,
        atol: &SVector<f64, N>,
    ) -> f64 {
        let estimate = combine(&SVector::zeros(), h, &TABLEAU.e, self.trial());
        let mut sum = 0.0;
        for i in 0..N {
            let sc = atol[i] + rtol * self.y[i].abs().max(y_new[i].abs());
            sum += (estimate[i] / sc).powi(2);
        }
        (sum / self.controlled as f64).sqrt()
    }

    fn accept(&mut self, t_new: f64, y_new: SVector<f64, N>) {
        self.t_prev = self.t;
        self.y_prev = self.y;
        self.t = t_new;
        self.y = y_new;
        self.accepted = 1 - self.accepted;
        self.counters.steps += 1;
    }

    fn check_budget(&self) -> Result<(), IntegrationError> {
        let attempted = self.counters.steps + self.counters.rejected;
        if attempted >= self.options.max_steps as u64 {
            return Err(IntegrationError::StepBudget {
                t: self.t,
                steps: attempted,
            });
        }
        if self.counters.rhs_evals >= self.options.max_rhs_evals {
            return Err(IntegrationError::WorkBudget {
                t: self.t,
                rhs_evals: self.counters.rhs_evals,
            });
        }
        // The clock is read every 16th attempt only.
        if let Some(limit) = self.options.wall_limit
            && attempted.is_multiple_of(16)
            && self.created.elapsed() > limit
        {
            return Err(IntegrationError::WallClock {
                t: self.t,
                seconds: limit.as_secs_f64(),
            });
        }
        Ok(())
    }

    /// Time of the last accepted state [s].
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The last accepted state.
    pub fn y(&self) -> &SVector<f64, N> {
        &self.y
    }

    /// Start of the last accepted step [s] (equal to `t()` right after a start).
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// State at the start of the last accepted step.
    pub fn y_prev(&self) -> &SVector<f64, N> {
        &self.y_prev
    }

    /// The continuous extension (order 4) of the last accepted step, meant for
    /// `t_prev() <= t <= t()`; it returns `y_prev()` and `y()` exactly at the ends. Outside the step
    /// it extrapolates.
    pub fn dense(&self, t: f64) -> SVector<f64, N> {
        let h = self.t - self.t_prev;
        if t == self.t || h == 0.0 {
            return self.y;
        }
        if t == self.t_prev {
            return self.y_prev;
        }
        let theta = (t - self.t_prev) / h;
        let weights: [f64; STAGES] = std::array::from_fn(|i| {
            let p = &TABLEAU.dense[i];
            theta * (p[0] + theta * (p[1] + theta * (p[2] + theta * p[3])))
        });
        combine(&self.y_prev, h, &weights, &self.stages[self.accepted])
    }

    /// Work done so far.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The root of `g(t, y(t))` on the last accepted step (docs/model.md Sec. 13.4): `t()` when
    /// `g(t(), y()) == 0`; otherwise, when `g` changes sign between the step's ends, the crossing
    /// on the dense output to within `tol` (Brent); otherwise (and before any step) `None`.
    pub fn locate(&self, g: impl Fn(f64, &SVector<f64, N>) -> f64, tol: f64) -> Option<f64> {
        if self.t == self.t_prev {
            return None;
        }
        let g_new = g(self.t, &self.y);
        if g_new == 0.0 {
            return Some(self.t);
        }
        // A NaN product goes on to Brent, which rejects non-finite values.
        if g(self.t_prev, &self.y_prev) * g_new >= 0.0 {
            return None;
        }
        brent(|s| g(s, &self.dense(s)), self.t_prev, self.t, tol)
    }
}

/// The step to try from the proposal `h` with `remaining` left to the stop time, and whether it
/// lands there: stretch by up to [`STRETCH`] (never beyond `h_max`) to land, split the remainder
/// in two when less than two proposals are left, else `h`.
fn fit(h: f64, remaining: f64, h_max: f64) -> (f64, bool) {
    if remaining <= (h * STRETCH).min(h_max) {
        (remaining, true)
    } else if remaining < 2.0 * h {
        (0.5 * remaining, false)
    } else {
        (h, false)
    }
}

/// `y + h Σ_j w_j k_j`, skipping zero weights.
fn combine<const N: usize>(
    y: &SVector<f64, N>,
    h: f64,
    w: &[f64],
    k: &[SVector<f64, N>],
) -> SVector<f64, N> {
    let mut sum = *y;
    for (&w_j, k_j) in w.iter().zip(k) {
        if w_j != 0.0 {
            sum.axpy(h * w_j, k_j, 1.0);
        }
    }
    sum
}

fn is_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// RMS over the `n` controlled components (the others are exactly 0 after division by an
/// infinite weight).
fn rms<const N: usize>(v: &SVector<f64, N>, n: usize) -> f64 {
    (v.norm_squared() / n as f64).sqrt()
}
