//! Invariants of the simulator on test vessels derived from Flipper Topolino: equilibrium,
//! port/starboard mirror symmetry, convergence with step size and tolerance, and the history's
//! survival across integrator restarts.

use std::path::PathBuf;

use subsim::manoeuvre::schedule::{CommandChange, Schedule};
use subsim::manoeuvre::start::{KNOT, straight_and_level};
use subsim::physics::dynamics::{Commands, ModelOptions};
use subsim::physics::integrator::{Method, SolverOptions};
use subsim::physics::sample::Sample;
use subsim::physics::simulate::{Outcome, RunSetup, ValidityLimits, simulate};
use subsim::physics::solver::{self, default_solver};
use subsim::physics::vessel::{Vessel, VesselData};

fn flipper_data() -> VesselData {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    subsim::dataset::load_vessel(&path)
        .expect("shipped vessel loads")
        .vessel
        .data
}

/// Flipper Topolino without the offset (star) terms and without propeller torque (KQ = 0); it
/// keeps W = B and BG on the vertical.
fn balanced() -> VesselData {
    let mut d = flipper_data();
    for k in ["Y_star", "Z_star", "K_star", "M_star", "N_star"] {
        *d.hydro.get_mut(k).unwrap() = 0.0;
    }
    d.propeller.kq = [0.0; 5];
    assert_eq!(d.weight, d.buoyancy);
    assert_eq!((d.cg[0], d.cg[1]), (d.cb[0], d.cb[1]));
    d
}

/// `balanced()` and also without the port/starboard asymmetric products of inertia Ixy, Iyz.
fn symmetric() -> VesselData {
    let mut d = balanced();
    d.k_prod[0] = 0.0; // kxy
    d.k_prod[2] = 0.0; // kyz
    d
}

fn setup(vessel: &Vessel, duration: f64, solver: SolverOptions<18>) -> RunSetup {
    RunSetup {
        initial: straight_and_level(vessel, 5.0 * KNOT, 200.0, None),
        duration,
        sample_interval: 0.5,
        options: ModelOptions::default(),
        solver,
        ndot_max: None,
        q_max: None,
        limits: ValidityLimits::default(),
    }
}

fn run(vessel: &Vessel, setup: &RunSetup, steps: Vec<(f64, CommandChange)>) -> Vec<Sample> {
    let config = vessel.data.control_surfaces.stern_configuration;
    let commands = Commands {
        n: setup.initial[17],
        ..Commands::default()
    };
    let mut schedule = Schedule::new(config, commands, steps);
    let mut out = Vec::new();
    let summary = simulate(vessel, setup, &mut schedule, &mut |s| out.push(*s));
    assert_eq!(summary.outcome, Outcome::Completed);
    out
}

fn rudder(deg: f64) -> CommandChange {
    CommandChange {
        rudder: Some(deg.to_radians()),
        ..Default::default()
    }
}

#[test]
fn balanced_vessel_holds_straight_and_level_flight() {
    let v = Vessel::new(balanced()).unwrap();
    let s = setup(&v, 600.0, default_solver());
    let trace = run(&v, &s, vec![]);
    let last = trace.last().unwrap();
    let u0 = 5.0 * KNOT;
    assert!(
        (last.z0 - 200.0).abs() < 1e-9,
        "depth drift {}",
        last.z0 - 200.0
    );
    assert!(last.y0.abs() < 1e-9 && last.theta.abs() < 1e-12 && last.phi.abs() < 1e-12);
    assert!((last.u - u0).abs() < 1e-9, "u drift {}", last.u - u0);
    assert!((last.x0 - u0 * 600.0).abs() < 1e-6);

    // Flipper Topolino itself drifts (its offset terms and torque act), as its reference shows.
    let f = Vessel::new(flipper_data()).unwrap();
    let drift = run(&f, &setup(&f, 200.0, default_solver()), vec![]);
    assert!((drift.last().unwrap().z0 - 200.0).abs() > 1.0);
}

#[test]
fn port_turn_mirrors_starboard_turn_without_asymmetric_terms() {
    let v = Vessel::new(symmetric()).unwrap();
    let s = setup(&v, 300.0, default_solver());
    let stbd = run(&v, &s, vec![(0.0, rudder(-20.0))]);
    let port = run(&v, &s, vec![(0.0, rudder(20.0))]);
    assert!(
        stbd.iter().map(|s| s.y0).fold(0.0, f64::max) > 50.0,
        "a starboard turn goes to +y0"
    );
    let mut worst: f64 = 0.0;
    for (a, b) in stbd.iter().zip(&port) {
        for (x, y) in [
            (a.x0, b.x0),
            (a.y0, -b.y0),
            (a.z0, b.z0),
            (a.psi, -b.psi),
            (a.phi, -b.phi),
            (a.theta, b.theta),
            (a.v, -b.v),
            (a.r, -b.r),
        ] {
            worst = worst.max((x - y).abs());
        }
    }
    assert!(worst < 1e-6, "mirror mismatch {worst}");

    // With Flipper Topolino's asymmetric terms (torque, offsets, products of inertia) the two
    // turns differ measurably: the test above would see a broken mirror.
    let f = Vessel::new(flipper_data()).unwrap();
    let s = setup(&f, 300.0, default_solver());
    let (a, b) = (
        run(&f, &s, vec![(0.0, rudder(-20.0))]),
        run(&f, &s, vec![(0.0, rudder(20.0))]),
    );
    let asym = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (p.y0 + q.y0).abs().max((p.z0 - q.z0).abs()))
        .fold(0.0, f64::max);
    eprintln!("Flipper Topolino port/starboard difference: {asym} m");
    assert!(asym > 0.1, "{asym}");
}

/// Largest position difference between two traces on the same grid [m].
fn position_error(a: &[Sample], b: &[Sample]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            ((p.x0 - q.x0).powi(2) + (p.y0 - q.y0).powi(2) + (p.z0 - q.z0).powi(2)).sqrt()
        })
        .fold(0.0, f64::max)
}

fn fixed(h: f64) -> SolverOptions<18> {
    SolverOptions {
        method: Method::Fixed { h },
        max_steps: 10_000_000,
        max_rhs_evals: u64::MAX,
        wall_limit: None,
    }
}

/// Observed orders log2(e(h)/e(h/2)) of fixed-step turns against a 16x finer one. The turn starts
/// with the planes already at the commanded -20 deg, so that no rate-limit kink (a discontinuous
/// second derivative, which any one-step method resolves only to second order) hides the order.
fn observed_orders(vessel: &Vessel, options: ModelOptions, hs: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let run_h = |h: f64| {
        let mut s = setup(vessel, 120.0, fixed(h));
        s.options = options;
        for i in 12..16 {
            s.initial[i] = (-20.0f64).to_radians();
        }
        run(vessel, &s, vec![(0.0, rudder(-20.0))])
    };
    let truth = run_h(hs[hs.len() - 1] / 16.0);
    let errors: Vec<f64> = hs
        .iter()
        .map(|&h| position_error(&run_h(h), &truth))
        .collect();
    let orders = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    (errors, orders)
}

#[test]
fn fixed_step_results_converge_with_the_order_of_the_method() {
    let v = Vessel::new(flipper_data()).unwrap();
    let linear = ModelOptions {
        cross_flow: false,
        vortex: false,
        ..ModelOptions::default()
    };
    let hs = [0.8, 0.4, 0.2];
    let (e_lin, o_lin) = observed_orders(&v, linear, &hs);
    let (e_full, o_full) = observed_orders(&v, ModelOptions::default(), &hs);
    eprintln!("linear model: h {hs:?} s -> errors {e_lin:?} m, observed orders {o_lin:?}");
    eprintln!("full model:   h {hs:?} s -> errors {e_full:?} m, observed orders {o_full:?}");
    for e in [&e_lin, &e_full] {
        assert!(
            e.windows(2).all(|w| w[1] < w[0]),
            "errors must fall with h: {e:?}"
        );
    }
    // Dormand-Prince is of order 5 (24 integrator tests show 5.0 on smooth problems); the
    // model's |w|, |v|, |r| terms are not smooth where those velocities change sign, which here
    // gives observed orders of 3.4-3.9 at errors of nanometres.
    assert!(o_lin.iter().all(|&o| o > 3.0), "linear orders {o_lin:?}");
    // The delayed sail velocity is interpolated linearly between steps (decision 17): an O(h^2)
    // term that bounds the full model's order from below at 2.
    assert!(o_full.iter().all(|&o| o > 1.8), "full orders {o_full:?}");
}

#[test]
fn adaptive_results_converge_as_the_tolerance_tightens() {
    let v = Vessel::new(flipper_data()).unwrap();
    let turn = || vec![(0.0, rudder(-20.0))];
    // The delayed sail velocity is interpolated between accepted steps (decision 17), so the
    // largest step is part of the discretisation: it is tightened with the tolerance.
    let truth = run(
        &v,
        &setup(&v, 300.0, solver::adaptive(1e-11, 1e-5, 0.05)),
        turn(),
    );
    let errors: Vec<f64> = [(1e-5, 2.0), (1e-6, 1.0), (1e-7, 0.5), (1e-8, 0.25)]
        .iter()
        .map(|&(rtol, h_max)| {
            let s = setup(&v, 300.0, solver::adaptive(rtol, rtol / 1e-6, h_max));
            position_error(&run(&v, &s, turn()), &truth)
        })
        .collect();
    eprintln!("adaptive: rtol 1e-5..1e-8 -> position errors {errors:?} m");
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    // The default tolerance sits well inside the reference tolerance (1 m).
    assert!(errors[2] < 0.01, "{errors:?}");
}

#[test]
fn a_no_op_switch_keeps_the_trajectory_and_the_vortex_history() {
    // A scheduled switch that changes nothing restarts the integrator at t = 40 s; the history of
    // the sail velocity must survive the restart, so the trajectory stays the same to within the
    // integration tolerance (a lost history would shift the turn by metres).
    let v = Vessel::new(flipper_data()).unwrap();
    let s = setup(&v, 300.0, default_solver());
    let plain = run(&v, &s, vec![(0.0, rudder(-20.0))]);
    let restarted = run(&v, &s, vec![(0.0, rudder(-20.0)), (40.0, rudder(-20.0))]);
    let e = position_error(&plain, &restarted);
    assert!(e < 5e-3, "no-op switch moved the track by {e} m");
}
