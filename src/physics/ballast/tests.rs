//! The check values of docs/model.md Sec. 16.8 on the Flipper Topolino ballast section, and the
//! forces of Sec. 16.6.

use nalgebra::SVector;

use super::blow::{P_ATM, R_AIR};
use super::*;
use crate::physics::integrator::{OdeSystem, SolverOptions, Stepper};
use crate::physics::testing::flipper_data;

fn ballast() -> Ballast {
    let d = flipper_data();
    Ballast::new(
        d.ballast.expect("the shipped file has a ballast section"),
        d.rho,
        d.g,
    )
}

/// Level at rest at depth `z0` [m].
fn level(z0: f64) -> State {
    State {
        z0,
        ..State::default()
    }
}

fn blowing(groups: &[usize]) -> Commands {
    let mut c = Commands::default();
    for &k in groups {
        BallastAction::Blow(k).apply(&mut c.ballast);
    }
    c
}

fn initial(b: &Ballast) -> Vec<f64> {
    let mut x = vec![f64::NAN; b.states().len()];
    b.initial(&State::default(), &mut x);
    x
}

/// (forces, state derivatives) of the ballast at `s` with states `x` under `c`.
fn evaluate(b: &Ballast, s: &State, c: &Commands, x: &[f64]) -> (Wrench, Vec<f64>) {
    let mut f = Wrench::zeros();
    let mut dx = vec![f64::NAN; x.len()];
    b.evaluate(0.0, s, c, x, &mut f, &mut dx);
    (f, dx)
}

#[test]
fn full_bank_holds_604_50_kg() {
    let b = ballast();
    for k in 0..2 {
        assert!(
            (b.full_bank(k) - 604.50).abs() < 0.005,
            "{}",
            b.full_bank(k)
        );
    }
    let x = initial(&b);
    assert_eq!(x, [b.full_bank(0), 0.0, b.full_bank(1), 0.0, 0.0, 0.0]);
}

#[test]
fn states_and_channels_are_in_file_order() {
    let b = ballast();
    let names: Vec<&str> = b.states().iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "air_fwd_kg",
            "blown_fwd_m3",
            "air_aft_kg",
            "blown_aft_m3",
            "flooded_engine_room_m3",
            "flooded_torpedo_room_m3"
        ]
    );
    assert_eq!(
        b.channels(),
        [
            "blown_fwd_m3",
            "air_fwd_kg",
            "blown_aft_m3",
            "air_aft_kg",
            "flooded_engine_room_m3",
            "flooded_torpedo_room_m3",
            "weight_change_kN"
        ]
    );
    let mut out = [f64::NAN; 7];
    b.channel_values(
        &level(200.0),
        &[500.0, 10.0, 600.0, 120.0, 5.0, -1.0],
        &mut out,
    );
    let rho_g = 1025.0 * 9.81;
    // V_a and V_f clamped to [0, V], m_b as is
    assert_eq!(&out[..6], &[10.0, 500.0, 110.0, 600.0, 5.0, 0.0]);
    assert!((out[6] - rho_g * (5.0 - 120.0) / 1000.0).abs() < 1e-9);
}

#[test]
fn check_values_at_the_start_of_a_blow_at_200_m() {
    let b = ballast();
    let s = level(200.0);
    let x = initial(&b);
    let r = b.group_rates(0, &s, true, x[0], x[1]);
    assert!((r.p_s - 2_117_403.0).abs() < 0.5, "p_s = {}", r.p_s);
    assert_eq!(r.p_s_dot, 0.0);
    let pi = r.p_s / r.p_b;
    assert!((pi - 0.08470).abs() < 5e-6, "Pi = {pi}");
    assert!(pi < blow::PI_CRITICAL, "choked");
    assert!((r.m_dot - 38.094).abs() < 5e-4, "m_dot = {}", r.m_dot);
    assert!((r.v_a_dot - 1.4881).abs() < 5e-5, "V_a_dot = {}", r.v_a_dot);
    // the contribution writes the same rates for both groups when both valves are open
    let (_, dx) = evaluate(&b, &s, &blowing(&[0, 1]), &x);
    for k in 0..2 {
        assert_eq!(dx[2 * k], -r.m_dot);
        assert_eq!(dx[2 * k + 1], r.v_a_dot);
    }
    assert_eq!(&dx[4..], &[0.0, 0.0]);
}

/// Group `fwd` blowing at a constant depth, as an ODE in (m_b, V_a).
struct ConstantDepth<'b> {
    b: &'b Ballast,
    s: State,
}

impl OdeSystem<2> for ConstantDepth<'_> {
    fn rhs(&self, _t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        let r = self.b.group_rates(0, &self.s, true, y[0], y[1]);
        SVector::from([-r.m_dot, r.v_a_dot])
    }
}

#[test]
fn a_bank_emptied_at_200_5_m_stops_at_sea_pressure_with_103_65_kg_left() {
    let b = ballast();
    let sys = ConstantDepth {
        b: &b,
        s: level(200.0),
    };
    let m_b0 = b.full_bank(0);
    let atol = SVector::from([ATOL_AIR_KG, ATOL_VOLUME_M3]);
    let mut stepper = Stepper::new(SolverOptions::adaptive(1e-7, atol));
    stepper.start(&sys, 0.0, SVector::from([m_b0, 0.0]));
    let t_end = 1200.0;
    while stepper.t() < t_end {
        stepper.step(&sys, t_end).expect("the blow integrates");
    }
    let y = *stepper.y();
    let r = b.group_rates(0, &sys.s, true, y[0], y[1]);
    assert!(
        (r.p_b / r.p_s - 1.0).abs() < 1e-4,
        "p_b {} p_s {}",
        r.p_b,
        r.p_s
    );
    assert!((y[0] - 103.65).abs() < 0.005, "left {}", y[0]);
    assert!(
        (m_b0 - y[0] - 500.84).abs() < 0.005,
        "delivered {}",
        m_b0 - y[0]
    );
    assert!((y[1] - 19.56).abs() < 0.005, "blown {}", y[1]);
    // the bank stops at p_b = p_s: the exact end point
    let exact = m_b0 * (r.p_s / 25e6).powf(1.0 / blow::GAMMA);
    assert!((y[0] - exact).abs() < 1e-3, "{} vs {exact}", y[0]);
    // at constant depth the tank holds exactly the air that left the bank
    let in_tank = blow::tank_air_mass(y[1], 110.0, r.p_s, 288.15);
    assert!((in_tank - (m_b0 - y[0])).abs() < 1e-3);
    // the linear fall-off above Pi_l keeps the steps long near exhaustion
    let c = stepper.counters();
    assert!(c.steps < 400 && c.rejected < 20, "{c:?}");
}

#[test]
fn a_hole_in_the_engine_room_at_200_m_takes_in_0_3773_m3_per_s() {
    let b = ballast();
    let mut c = Commands::default();
    BallastAction::Flood {
        compartment: 0,
        hole_area_m2: 0.01,
    }
    .apply(&mut c.ballast);
    let x = initial(&b);
    let (_, dx) = evaluate(&b, &level(200.0), &c, &x);
    assert!((dx[4] - 0.3773).abs() < 5e-5, "V_f_dot = {}", dx[4]);
    assert_eq!(dx[5], 0.0);
    assert_eq!(&dx[..4], &[0.0; 4]);
    // the point at twice the depth (403 m): sqrt 2 times the inflow
    let (_, deeper) = evaluate(&b, &level(2.0 * 201.5 - 1.5), &c, &x);
    assert!((deeper[4] / dx[4] - 2f64.sqrt()).abs() < 1e-12);
    // isolated: no more inflow, the water stays
    BallastAction::Isolate(0).apply(&mut c.ballast);
    let mut flooded = x.clone();
    flooded[4] = 40.0;
    let (f, dx) = evaluate(&b, &level(200.0), &c, &flooded);
    assert_eq!(dx[4], 0.0);
    assert!(f[2] > 0.0);
}

#[test]
fn a_forward_blow_and_an_aft_flood_both_raise_the_bow() {
    let b = ballast();
    let s = level(150.0);
    let rho_g = 1025.0 * 9.81;
    let mut x = initial(&b);
    x[1] = 10.0; // fwd tank, 10 m^3 blown
    let (f, _) = evaluate(&b, &s, &Commands::default(), &x);
    let dw = -rho_g * 10.0;
    // F = dW e_g, M = a x F with a = (24, 0, 0.5), e_g = (0, 0, 1)
    let want = [0.0, 0.0, dw, 0.0, -24.0 * dw, 0.0];
    for i in 0..6 {
        assert!(
            (f[i] - want[i]).abs() < 1e-6,
            "{i}: {} vs {}",
            f[i],
            want[i]
        );
    }
    assert!(f[2] < 0.0 && f[4] > 0.0, "lighter forward: up and bow up");
    let mut x = initial(&b);
    x[4] = 10.0; // engine room (aft), 10 m^3 flooded
    let (f, _) = evaluate(&b, &s, &Commands::default(), &x);
    assert!(f[2] > 0.0 && f[4] > 0.0, "heavier aft: down and bow up");
    assert!((f[4] - 18.0 * rho_g * 10.0).abs() < 1e-6);
}

#[test]
fn the_point_weights_follow_the_attitude() {
    let b = ballast();
    let s = State {
        z0: 150.0,
        theta: 0.2,
        phi: -0.1,
        ..State::default()
    };
    let mut x = initial(&b);
    x[3] = 30.0; // aft tank
    let (f, _) = evaluate(&b, &s, &Commands::default(), &x);
    let dw = -1025.0 * 9.81 * 30.0;
    let e = [
        -(0.2f64).sin(),
        (0.2f64).cos() * (-0.1f64).sin(),
        (0.2f64).cos() * (-0.1f64).cos(),
    ];
    let a = [-25.0, 0.0, 0.5];
    let fv = e.map(|c| dw * c);
    let m = [
        a[1] * fv[2] - a[2] * fv[1],
        a[2] * fv[0] - a[0] * fv[2],
        a[0] * fv[1] - a[1] * fv[0],
    ];
    for i in 0..3 {
        assert!((f[i] - fv[i]).abs() < 1e-6);
        assert!((f[3 + i] - m[i]).abs() < 1e-5);
    }
}

#[test]
fn rising_expands_the_tank_air_and_a_full_tank_spills() {
    let b = ballast();
    // rising at 1 m/s (w = -1, level): p_s falls at rho g
    let s = State {
        z0: 100.0,
        w: -1.0,
        ..State::default()
    };
    let mut x = initial(&b);
    x[1] = 50.0;
    let r = b.group_rates(0, &s, false, x[0], x[1]);
    assert!((r.p_s_dot + 1025.0 * 9.81).abs() < 1e-9);
    assert!((r.v_a_dot - 50.0 * 1025.0 * 9.81 / r.p_s).abs() < 1e-12);
    // full: the blow goes on out of the bank, the tank volume stays (the air spills)
    x[1] = 110.0;
    let r = b.group_rates(0, &s, true, x[0], x[1]);
    assert!(r.m_dot > 0.0);
    assert_eq!(r.v_a_dot, 0.0);
    // the bookkeeping then counts it as spilled
    let spilled = b.spilled_air(0, &s, &[x[0] - 5.0, 110.0]);
    let in_tank = r.p_s * 110.0 / (R_AIR * 288.15);
    assert!((spilled - (5.0 - in_tank)).abs() < 1e-9);
    assert!(r.p_s > P_ATM);
}

#[test]
fn at_rest_without_commands_no_force_and_no_change() {
    let b = ballast();
    let s = State {
        z0: 180.0,
        u: 4.0,
        w: 0.3,
        q: 0.01,
        theta: 0.05,
        ..State::default()
    };
    let x = initial(&b);
    let (f, dx) = evaluate(&b, &s, &Commands::default(), &x);
    assert_eq!(f, Wrench::zeros());
    assert!(dx.iter().all(|&d| d == 0.0), "{dx:?}");
    assert!(b.at_rest_unless_commanded());
}
