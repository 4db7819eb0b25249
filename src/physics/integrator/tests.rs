//! The stepper against the analytic problems of [`super::catalogue`]. Tolerances are stated
//! per assertion; the measured values they guard are in the comments.

use std::f64::consts::{FRAC_PI_2, PI};

use approx::assert_abs_diff_eq;
use nalgebra::SVector;

use super::catalogue::{
    AnalyticProblem, ExpOfSine, ExponentialDecay, HarmonicOscillator, Logistic, ProtheroRobinson,
};
use super::*;

const DECAY: ExponentialDecay = ExponentialDecay { rate: 1.0 };
const OSCILLATOR: HarmonicOscillator = HarmonicOscillator { omega: 1.0 };
const LOGISTIC: Logistic = Logistic { rate: 1.0, y0: 0.1 };
const STIFFISH: ProtheroRobinson = ProtheroRobinson { lambda: -100.0 };

fn adaptive<const N: usize>(rtol: f64, atol: f64) -> SolverOptions<N> {
    SolverOptions::adaptive(rtol, SVector::repeat(atol))
}

/// The largest error (max norm) at the accepted steps and at the dense output in the middle of
/// each step.
#[derive(Debug, Clone, Copy)]
struct Errors {
    steps: f64,
    dense: f64,
}

/// Integrates `p` over its span in one segment.
fn solve<const N: usize>(
    p: &impl AnalyticProblem<N>,
    options: SolverOptions<N>,
) -> (Stepper<N>, Errors) {
    let (t0, t_end) = p.span();
    let mut s = Stepper::new(options);
    s.start(p, t0, p.exact(t0));
    let mut errors = Errors {
        steps: 0.0,
        dense: 0.0,
    };
    while s.t() < t_end {
        s.step(p, t_end).expect("the catalogue problems integrate");
        let mid = 0.5 * (s.t_prev() + s.t());
        errors.steps = errors.steps.max((s.y() - p.exact(s.t())).amax());
        errors.dense = errors.dense.max((s.dense(mid) - p.exact(mid)).amax());
    }
    assert_eq!(s.t(), t_end);
    (s, errors)
}

/// Runs until the first error.
fn fail<const N: usize>(
    sys: &impl OdeSystem<N>,
    options: SolverOptions<N>,
    y0: SVector<f64, N>,
    t_stop: f64,
) -> (Stepper<N>, IntegrationError) {
    let mut s = Stepper::new(options);
    s.start(sys, 0.0, y0);
    while s.t() < t_stop {
        if let Err(e) = s.step(sys, t_stop) {
            return (s, e);
        }
    }
    panic!("reached t_stop = {t_stop} without error");
}

fn log2_ratios(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// Global errors at rtol = atol = tol for one problem; checks size and proportionality.
fn check_tolerance_proportionality<const N: usize>(p: &impl AnalyticProblem<N>, factor: f64) {
    let tols = [1e-4, 1e-6, 1e-8, 1e-10];
    let errors: Vec<Errors> = tols.iter().map(|&t| solve(p, adaptive(t, t)).1).collect();
    for (tol, e) in tols.iter().zip(&errors) {
        assert!(e.steps <= factor * tol, "{}: {tol:e}: {e:?}", p.name());
        assert!(e.dense <= factor * tol, "{}: {tol:e}: {e:?}", p.name());
    }
    // 100 times tighter tolerance, at least 50 times smaller error (measured: 70-145 times).
    for w in errors.windows(2) {
        assert!(w[1].steps * 50.0 <= w[0].steps, "{}: {errors:?}", p.name());
    }
}

#[test]
fn global_error_follows_the_tolerance_on_every_catalogue_problem() {
    // Measured max error / tol at the steps over tol = 1e-4..1e-10: decay 0.10-0.17,
    // oscillator (20 s) 6.9-8.0, exp(sin t) (20 s) 7.5-11.4, logistic 0.27-0.45,
    // Prothero-Robinson 0.86-2.0; at mid-step dense output the same within a factor 1.5 except
    // logistic, whose dense error grows to 2.5 tol at 1e-10 (order 4 against 5). Bound: 20.
    check_tolerance_proportionality(&DECAY, 20.0);
    check_tolerance_proportionality(&OSCILLATOR, 20.0);
    check_tolerance_proportionality(&ExpOfSine, 20.0);
    check_tolerance_proportionality(&LOGISTIC, 20.0);
    check_tolerance_proportionality(&STIFFISH, 20.0);
}

#[test]
fn stiffish_problem_is_held_to_the_stability_limit() {
    // Accuracy alone would allow a few dozen steps over 10 s at these tolerances; stability of
    // DOPRI5 (|hλ| <= about 3.3) needs at least 10 * 100 / 3.3 = 300, whatever the tolerance.
    // Measured: 303 and 305 steps (18 rejected), error 2.0 and 2.1 times the tolerance.
    for tol in [1e-2, 1e-3] {
        let (s, e) = solve(&STIFFISH, adaptive(tol, tol));
        let steps = s.counters().steps;
        assert!((300..320).contains(&steps), "{tol:e}: {steps} steps");
        assert!(e.steps < 3.0 * tol, "{tol:e}: {e:?}");
    }
}

#[test]
fn fixed_steps_converge_with_order_5() {
    // Largest error at the steps over [0, 20] (oscillator) and [0, 10] (logistic) for
    // h = 0.1, 0.05, 0.025: measured log2 ratios 5.01, 5.00 (oscillator), 5.13, 5.07 (logistic;
    // 5.31 and 5.22 at h = 0.4, 0.2, still pre-asymptotic).
    let hs = [0.1, 0.05, 0.025];
    let osc: Vec<f64> = hs
        .iter()
        .map(|&h| solve(&OSCILLATOR, SolverOptions::fixed(h)).1.steps)
        .collect();
    let logistic: Vec<f64> = hs
        .iter()
        .map(|&h| solve(&LOGISTIC, SolverOptions::fixed(h)).1.steps)
        .collect();
    let expected = f64::from(DORMAND_PRINCE_54.order);
    for order in log2_ratios(&osc).into_iter().chain(log2_ratios(&logistic)) {
        assert_abs_diff_eq!(order, expected, epsilon = 0.15);
    }
}

#[test]
fn dense_output_has_order_4() {
    // One step of length h from the exact state at t = 0.3; the error of the continuous
    // extension inside the step is O(h^5) for an extension of order 4 (the step's end point,
    // O(h^6)). Measured log2 ratios of the largest error at θ = 1/4, 1/2, 3/4 for
    // h = 0.1, 0.05, 0.025: logistic 5.00, 4.98; exp(sin t) 4.88, 4.95; oscillator 5.03, 5.01.
    fn local_dense_error<const N: usize>(p: &impl AnalyticProblem<N>, h: f64) -> f64 {
        let t0 = 0.3;
        let mut s = Stepper::new(SolverOptions::fixed(h));
        s.start(p, t0, p.exact(t0));
        s.step(p, t0 + h).unwrap();
        [0.25, 0.5, 0.75]
            .iter()
            .map(|theta| {
                let t = t0 + theta * h;
                (s.dense(t) - p.exact(t)).amax()
            })
            .fold(0.0, f64::max)
    }
    let hs = [0.1, 0.05, 0.025];
    for errors in [
        hs.map(|h| local_dense_error(&LOGISTIC, h)),
        hs.map(|h| local_dense_error(&ExpOfSine, h)),
        hs.map(|h| local_dense_error(&OSCILLATOR, h)),
    ] {
        for local_order in log2_ratios(&errors) {
            assert_abs_diff_eq!(local_order, 5.0, epsilon = 0.2);
        }
    }
}

#[test]
fn dense_output_returns_the_step_ends_exactly() {
    let mut s = Stepper::new(adaptive::<2>(1e-6, 1e-6));
    s.start(&OSCILLATOR, 0.0, OSCILLATOR.exact(0.0));
    assert_eq!(s.dense(0.0), OSCILLATOR.exact(0.0));
    s.step(&OSCILLATOR, 5.0).unwrap();
    s.step(&OSCILLATOR, 5.0).unwrap();
    assert_eq!(s.dense(s.t()), *s.y());
    assert_eq!(s.dense(s.t_prev()), *s.y_prev());
    // ... and is continuous there: just before the end it is y - δ f(y) (to 1e-15).
    let delta = 1e-9 * (s.t() - s.t_prev());
    let slope = OSCILLATOR.rhs(s.t(), s.y());
    assert_abs_diff_eq!(
        s.dense(s.t() - delta),
        s.y() - slope * delta,
        epsilon = 1e-15
    );
}

#[test]
fn locates_the_zero_crossing_of_the_oscillator_at_half_pi() {
    let mut s = Stepper::new(adaptive::<2>(1e-10, 1e-12));
    s.start(&OSCILLATOR, 0.0, OSCILLATOR.exact(0.0));
    let x = |_t: f64, y: &SVector<f64, 2>| y[0];
    let mut found = None;
    while found.is_none() {
        s.step(&OSCILLATOR, 10.0).unwrap();
        found = s.locate(x, 1e-12);
        assert!(found.is_some() || s.t() < FRAC_PI_2);
    }
    // Measured: tc - π/2 = -8.2e-13 (Brent tol 1e-12), -1.4e-7 (tol 1e-6).
    let tc = found.unwrap();
    assert_abs_diff_eq!(tc, FRAC_PI_2, epsilon = 1e-9);
    assert!(s.t_prev() <= tc && tc <= s.t());
    // The simulator's tolerance, 1e-6 s, is met as well.
    assert_abs_diff_eq!(s.locate(x, 1e-6).unwrap(), FRAC_PI_2, epsilon = 1e-6);
}

#[test]
fn locate_reports_a_root_at_the_step_end_and_nothing_without_a_sign_change() {
    let mut s = Stepper::new(adaptive::<2>(1e-8, 1e-8));
    s.start(&OSCILLATOR, 0.0, OSCILLATOR.exact(0.0));
    let at_one = |t: f64, _: &SVector<f64, 2>| t - 1.0;
    assert_eq!(s.locate(at_one, 1e-9), None, "no step yet");
    while s.t() < 1.0 {
        s.step(&OSCILLATOR, 1.0).unwrap();
        if s.t() < 1.0 {
            assert_eq!(s.locate(at_one, 1e-9), None);
        }
    }
    assert_eq!(s.locate(at_one, 1e-9), Some(1.0));
    // A g that touches zero only at the step start does not fire (docs/model.md Sec. 13.4).
    s.start(&OSCILLATOR, 1.0, *s.y());
    s.step(&OSCILLATOR, 2.0).unwrap();
    assert_eq!(s.locate(at_one, 1e-9), None);
}

/// Integrates through `stops` (restarting at each, as the simulator does at switch times) and
/// returns the steps of each segment.
fn segments(options: SolverOptions<2>, stops: &[f64]) -> Vec<Vec<f64>> {
    let mut s = Stepper::new(options);
    s.start(&OSCILLATOR, 0.0, OSCILLATOR.exact(0.0));
    let mut out = vec![];
    for &stop in stops {
        let mut steps = vec![];
        while s.t() < stop {
            s.step(&OSCILLATOR, stop).unwrap();
            assert!(s.t() <= stop, "passed t_stop = {stop}: t = {}", s.t());
            steps.push(s.t() - s.t_prev());
        }
        assert_eq!(s.t(), stop, "lands exactly");
        out.push(steps);
        s.start(&OSCILLATOR, s.t(), *s.y());
    }
    out
}

const STOPS: [f64; 7] = [0.3, 1.0 / 3.0, 1.0 / 3.0 + 1e-9, 2.7, PI, 10.0, 25.0];

#[test]
fn adaptive_steps_land_on_each_stop_without_a_tiny_last_step() {
    for options in [
        adaptive(1e-8, 1e-8),
        adaptive(1e-3, 1e-3),
        SolverOptions {
            method: Method::Adaptive {
                rtol: 1e-6,
                atol: SVector::repeat(1e-6),
                h_max: 0.7,
                h_init: Some(0.05),
            },
            max_steps: 10_000,
            max_rhs_evals: u64::MAX,
            wall_limit: None,
        },
    ] {
        for steps in segments(options, &STOPS) {
            // Every step before the last leaves at least its own length, so the landing step
            // is never shorter than the one before it (up to rounding).
            if let [.., before, last] = steps[..] {
                assert!(last >= before * (1.0 - 1e-12), "{steps:?}");
            }
        }
    }
}

#[test]
fn fixed_steps_land_on_each_stop_and_stay_near_h() {
    let h = 0.1;
    for steps in segments(SolverOptions::fixed(h), &STOPS) {
        let n = steps.len();
        for (i, &step) in steps.iter().enumerate() {
            if i + 2 < n {
                assert_abs_diff_eq!(step, h, epsilon = 1e-12);
            } else if n > 1 {
                assert!((0.5 * h..=1.1 * h).contains(&step), "{steps:?}");
            }
        }
    }
    // A span that is a multiple of h takes exactly span / h steps despite rounding.
    assert_eq!(
        solve(&OSCILLATOR, SolverOptions::fixed(0.1))
            .0
            .counters()
            .steps,
        200
    );
}

#[test]
fn h_max_and_h_init_are_honoured() {
    let options = SolverOptions {
        method: Method::Adaptive {
            rtol: 1e-3,
            atol: SVector::repeat(1e-3),
            h_max: 0.5,
            h_init: Some(0.01),
        },
        max_steps: 10_000,
        max_rhs_evals: u64::MAX,
        wall_limit: None,
    };
    let mut s = Stepper::new(options);
    s.start(&DECAY, 0.0, DECAY.exact(0.0));
    s.step(&DECAY, 10.0).unwrap();
    assert_eq!(s.t(), 0.01);
    while s.t() < 10.0 {
        s.step(&DECAY, 10.0).unwrap();
        assert!(s.t() - s.t_prev() <= 0.5);
    }
}

#[test]
fn restart_keeps_counters_and_forgets_the_step_size_history() {
    let options = adaptive::<2>(1e-8, 1e-8);
    let mut s = Stepper::new(options);
    s.start(&OSCILLATOR, 0.0, OSCILLATOR.exact(0.0));
    while s.t() < 1.0 {
        s.step(&OSCILLATOR, 1.0).unwrap();
    }
    let before = s.counters();
    s.start(&OSCILLATOR, s.t(), *s.y());
    assert_eq!(s.t_prev(), s.t());
    // A fresh stepper from the same point does exactly the same work and lands on the same state.
    let mut fresh = Stepper::new(options);
    fresh.start(&OSCILLATOR, s.t(), *s.y());
    while s.t() < 3.0 {
        s.step(&OSCILLATOR, 3.0).unwrap();
        fresh.step(&OSCILLATOR, 3.0).unwrap();
        assert_eq!((s.t(), s.y()), (fresh.t(), fresh.y()));
    }
    let (after, work) = (s.counters(), fresh.counters());
    assert_eq!(after.steps, before.steps + work.steps);
    assert_eq!(after.rejected, before.rejected + work.rejected);
    assert_eq!(after.rhs_evals, before.rhs_evals + work.rhs_evals);
}

#[test]
fn counters_are_pinned_for_reference_problems() {
    // A change here means the step sequence changed: check the errors before re-pinning.
    // Oscillator over [0, 20] at rtol = atol = 1e-6: no rejections, 1 + 1 + 6 * steps evaluations
    // (start, initial-step heuristic, six new stages per step thanks to FSAL).
    let (s, _) = solve(&OSCILLATOR, adaptive(1e-6, 1e-6));
    let expected = Counters {
        steps: 78,
        rejected: 0,
        rhs_evals: 470,
    };
    assert_eq!(s.counters(), expected);
    // exp(sin t) over [0, 20] at 1e-6 exercises rejections.
    let (s, _) = solve(&ExpOfSine, adaptive(1e-6, 1e-6));
    let expected = Counters {
        steps: 63,
        rejected: 12,
        rhs_evals: 452,
    };
    assert_eq!(s.counters(), expected);
    // Fixed steps: 1 + 6 * steps.
    let (s, _) = solve(&OSCILLATOR, SolverOptions::fixed(0.4));
    let expected = Counters {
        steps: 50,
        rejected: 0,
        rhs_evals: 301,
    };
    assert_eq!(s.counters(), expected);
}

/// y' = y², y(0) = 1: y = 1 / (1 - t), which blows up at t = 1.
struct Square;

impl OdeSystem<1> for Square {
    fn rhs(&self, _t: f64, y: &SVector<f64, 1>) -> SVector<f64, 1> {
        y.component_mul(y)
    }
}

/// y' = sqrt(1 - t): NaN for t > 1, like a model pushed out of its domain.
struct OutOfDomain;

impl OdeSystem<1> for OutOfDomain {
    fn rhs(&self, t: f64, _y: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::from([(1.0 - t).sqrt()])
    }
}

#[test]
fn a_blow_up_is_a_typed_error_carrying_t() {
    let one = SVector::from([1.0]);
    // Fixed steps jump the pole and overflow soon after (measured: t = 1.1, y = 1.6e47).
    let (s, e) = fail(&Square, SolverOptions::fixed(0.1), one, 2.0);
    assert!(
        matches!(e, IntegrationError::NonFinite { t } if t == s.t()),
        "{e}"
    );
    assert!(s.y()[0].is_finite(), "the last accepted state is kept");
    // Error control follows the pole until the step underflows (measured: t - 1 = 3.3e-7).
    let (s, e) = fail(&Square, adaptive(1e-6, 1e-6), one, 2.0);
    assert!(
        matches!(e, IntegrationError::StepSizeUnderflow { t } if t == s.t()),
        "{e}"
    );
    assert_abs_diff_eq!(s.t(), 1.0, epsilon = 1e-5);
}

#[test]
fn non_finite_attempts_are_retried_smaller_then_reported() {
    // Attempts past t = 1 give NaN; they are rejected and retried with smaller steps until the
    // steps underflow next to the edge of the domain (measured: 1 - t = 1.6e-15).
    let (s, e) = fail(
        &OutOfDomain,
        adaptive(1e-6, 1e-6),
        SVector::from([0.0]),
        2.0,
    );
    assert!(
        matches!(e, IntegrationError::NonFinite { t } if t == s.t()),
        "{e}"
    );
    assert_abs_diff_eq!(s.t(), 1.0, epsilon = 1e-12);
    assert!(s.counters().rejected > 0);
    // y(1) = 2/3; f is not smooth at t = 1, so the accuracy there is lower (measured 1.0e-6).
    assert_abs_diff_eq!(s.y()[0], 2.0 / 3.0, epsilon = 1e-5);
}

#[test]
fn the_step_budget_counts_accepted_and_rejected_steps() {
    let options = SolverOptions {
        max_steps: 10,
        ..adaptive::<2>(1e-8, 1e-8)
    };
    let (s, e) = fail(&OSCILLATOR, options, OSCILLATOR.exact(0.0), 100.0);
    assert_eq!(
        e,
        IntegrationError::StepBudget {
            t: s.t(),
            steps: 10
        }
    );
    assert_eq!(s.counters().steps + s.counters().rejected, 10);
    // With rejections in the mix (exp(sin t) rejects early on).
    let options = SolverOptions {
        max_steps: 20,
        ..adaptive::<1>(1e-6, 1e-6)
    };
    let (s, e) = fail(&ExpOfSine, options, ExpOfSine.exact(0.0), 20.0);
    assert_eq!(
        e,
        IntegrationError::StepBudget {
            t: s.t(),
            steps: 20
        }
    );
    assert!(s.counters().rejected > 0);
}

#[test]
fn misuse_is_a_typed_error() {
    let invalid = |e| matches!(e, Err(IntegrationError::InvalidRequest { .. }));
    let mut s = Stepper::new(adaptive::<1>(1e-6, 1e-6));
    assert!(invalid(s.step(&DECAY, 1.0)), "before start");
    s.start(&DECAY, 0.0, DECAY.exact(0.0));
    assert!(invalid(s.step(&DECAY, 0.0)), "t_stop == t");
    assert!(invalid(s.step(&DECAY, f64::NAN)), "t_stop NaN");
    for options in [
        adaptive::<1>(-1e-6, 1e-6),
        adaptive::<1>(1e-6, 0.0),
        SolverOptions::fixed(0.0),
        SolverOptions::fixed(f64::NAN),
    ] {
        let mut s = Stepper::new(options);
        s.start(&DECAY, 0.0, DECAY.exact(0.0));
        assert!(invalid(s.step(&DECAY, 1.0)), "{options:?}");
    }
    let mut s = Stepper::new(adaptive::<1>(1e-6, 1e-6));
    s.start(&DECAY, 0.0, SVector::from([f64::NAN]));
    assert_eq!(
        s.step(&DECAY, 1.0),
        Err(IntegrationError::NonFinite { t: 0.0 })
    );
}

#[test]
fn error_messages_name_the_time() {
    let e = IntegrationError::NonFinite { t: 12.3 };
    assert_eq!(e.to_string(), "diverged at t = 12.3 s: non-finite state");
    let e = IntegrationError::StepBudget { t: 4.5, steps: 10 };
    assert_eq!(
        e.to_string(),
        "step budget exhausted at t = 4.5 s: 10 steps attempted"
    );
    let e = IntegrationError::StepSizeUnderflow { t: 1.0 };
    assert_eq!(e.to_string(), "step size underflow at t = 1 s");
}

#[test]
fn the_work_budget_counts_right_hand_side_evaluations() {
    let options = SolverOptions {
        max_rhs_evals: 50,
        ..adaptive::<2>(1e-8, 1e-8)
    };
    let (s, e) = fail(&OSCILLATOR, options, OSCILLATOR.exact(0.0), 100.0);
    let IntegrationError::WorkBudget { t, rhs_evals } = e else {
        panic!("{e:?}");
    };
    assert_eq!(t, s.t());
    assert_eq!(rhs_evals, s.counters().rhs_evals);
    // Checked before each attempt: at most one attempt's evaluations past the budget.
    assert!((50..50 + 7).contains(&rhs_evals), "{rhs_evals}");
    // The same budget stops at the same point every time.
    let (again, _) = fail(&OSCILLATOR, options, OSCILLATOR.exact(0.0), 100.0);
    assert_eq!(again.counters(), s.counters());
}

#[test]
fn the_wall_clock_limit_stops_a_long_integration() {
    let options = SolverOptions {
        max_steps: usize::MAX,
        wall_limit: Some(std::time::Duration::ZERO),
        ..adaptive::<2>(1e-8, 1e-8)
    };
    let (_, e) = fail(&OSCILLATOR, options, OSCILLATOR.exact(0.0), 1e9);
    assert!(matches!(e, IntegrationError::WallClock { .. }), "{e:?}");
}
