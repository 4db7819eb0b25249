use super::*;
use crate::physics::testing::flipper;
use nalgebra::SVector;

use crate::physics::units::KNOT;

/// The central differences agree with a second step size: the derivative is resolved.
#[test]
fn linearisation_agrees_at_two_step_sizes() {
    let v = flipper();
    let opts = ModelOptions::default();
    let a = linearise(&v, 8.0 * KNOT, 150.0, opts, 1e-6).unwrap();
    let b = linearise(&v, 8.0 * KNOT, 150.0, opts, 1e-4).unwrap();
    let scale_a = a.a.amax();
    let scale_b = a.b.amax();
    assert!(
        (a.a - b.a).amax() < 1e-5 * scale_a,
        "A: {}",
        (a.a - b.a).amax()
    );
    assert!(
        (a.b - b.b).amax() < 1e-5 * scale_b,
        "B: {}",
        (a.b - b.b).amax()
    );
}

/// The operating point is an equilibrium of the full model: f(0, 0) = 0 in the linear states
/// other than the depth-free x0/y0 (not among them).
#[test]
fn the_operating_point_is_an_equilibrium() {
    let v = flipper();
    let lin = linearise(&v, 8.0 * KNOT, 150.0, ModelOptions::default(), 1e-6).unwrap();
    let p = Point {
        vessel: &v,
        options: ModelOptions::default(),
        x0: {
            let mut x = SVector::<f64, NX>::zeros();
            x[0] = lin.speed_mps;
            x[2] = lin.trim.w_mps;
            x[6] = lin.trim.phi_rad;
            x[7] = lin.trim.theta_rad;
            x[9] = 150.0;
            x
        },
        trim: lin.trim,
        depth: 150.0,
    };
    let f0 = p.f(&SVector::zeros(), &SVector::zeros());
    // y/r are not trimmed (module docs of the trim): a tiny residual is allowed there
    for (i, x) in f0.iter().enumerate() {
        assert!(x.abs() < 1e-6, "state {} derivative {x}", STATES[i]);
    }
}

/// Hand check of two entries: d(theta_dot)/dq = cos(phi) and d(psi_dot)/dr = cos(phi)/cos(theta)
/// (Eq 5.22), and d(z0_dot)/dw = cos(theta) cos(phi) (Eq 4.1).
#[test]
fn kinematic_entries_match_their_closed_form() {
    let v = flipper();
    let lin = linearise(&v, 8.0 * KNOT, 150.0, ModelOptions::default(), 1e-6).unwrap();
    let (ph, th) = (lin.trim.phi_rad, lin.trim.theta_rad);
    assert!((lin.a[(7, 4)] - ph.cos()).abs() < 1e-8);
    assert!((lin.a[(8, 5)] - ph.cos() / th.cos()).abs() < 1e-8);
    assert!((lin.a[(9, 2)] - th.cos() * ph.cos()).abs() < 1e-8);
}

/// Simulated small steps of the full model agree with the linear model; large ones part.
#[test]
fn small_step_response_agrees_with_the_full_model_and_large_one_parts() {
    use crate::physics::dynamics::Commands;
    let v = flipper();
    let u = 8.0 * KNOT;
    let lin = linearise(&v, u, 150.0, ModelOptions::default(), 1e-6).unwrap();
    let config = v.data.control_surfaces.stern_configuration;
    let run = |ds: f64| -> (f64, f64) {
        // full model, explicit Euler-free: the project's integrator through Model's OdeSystem
        let mut s = crate::physics::state::State {
            u,
            w: lin.trim.w_mps,
            theta: lin.trim.theta_rad,
            phi: lin.trim.phi_rad,
            z0: 150.0,
            n: lin.trim.rpm,
            ..Default::default()
        };
        s.delta = unmix(config, 0.0, lin.trim.ds_rad + ds);
        s.delta_b = lin.trim.bow_rad;
        let y0 = s.to_vector();
        let cmd = Commands {
            delta: s.delta,
            delta_b: s.delta_b,
            n: s.n,
            ..Commands::default()
        };
        let mut model = Model::new(&v, ModelOptions::default(), cmd, &y0);
        let mut stepper =
            crate::physics::integrator::Stepper::new(crate::physics::solver::default_solver());
        stepper.start(&model, 0.0, y0);
        while stepper.t() < 20.0 {
            stepper.step(&model, 20.0).unwrap();
            let (t, y) = (stepper.t(), *stepper.y());
            model.record(t, &y);
        }
        let full = stepper.y()[idx::THETA] - lin.trim.theta_rad;
        // linear model, RK4 at 0.01 s
        let mut x = SVector::<f64, NX>::zeros();
        let mut du = SVector::<f64, NU>::zeros();
        du[1] = ds;
        let h = 0.01;
        for _ in 0..2000 {
            let k1 = lin.derivative(&x, &du);
            let k2 = lin.derivative(&(x + k1 * (h / 2.0)), &du);
            let k3 = lin.derivative(&(x + k2 * (h / 2.0)), &du);
            let k4 = lin.derivative(&(x + k3 * h), &du);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        (full, x[7])
    };
    let (full, linear) = run(0.2f64.to_radians());
    assert!(full.abs() > 1e-4, "the step must move the pitch: {full}");
    assert!(
        (full - linear).abs() < 0.05 * full.abs(),
        "small step: full {full:e} vs linear {linear:e}"
    );
    let (full, linear) = run(20f64.to_radians());
    assert!(
        (full - linear).abs() > 0.1 * full.abs(),
        "large step should part: full {full:e} vs linear {linear:e}"
    );
}

#[test]
fn modes_carry_consistent_frequency_damping_and_times() {
    let v = flipper();
    let lin = linearise(&v, 8.0 * KNOT, 150.0, ModelOptions::default(), 1e-6).unwrap();
    let m = modes(&lin);
    assert!(m.iter().any(|x| x.plane == Plane::Vertical));
    assert!(m.iter().any(|x| x.plane == Plane::Horizontal));
    for x in &m {
        assert!((x.natural_frequency_rad_s - x.re.hypot(x.im)).abs() < 1e-12);
        if let Some(t) = x.time_to_half_s {
            assert!((t * -x.re - std::f64::consts::LN_2).abs() < 1e-12);
        }
    }
}
