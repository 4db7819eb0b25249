//! The seams of the right-hand side (src/physics/contribution.rs): a force contribution with
//! states of its own and a continuous control law plug into a run without touching the Thune
//! force groups, leave runs without them unchanged bit for bit, and do not allocate per step.

use std::path::Path;
use std::sync::Arc;

use subsim::commands::bench::turning_circle_400s;
use subsim::physics::contribution::{Contribution, ControlLaw, ExtraState};
use subsim::physics::dynamics::Commands;
use subsim::physics::forces::Wrench;
use subsim::physics::forces::planes::unmix;
use subsim::physics::sample::Sample;
use subsim::physics::simulate::{Constant, Control, Outcome, RunSummary, simulate};
use subsim::physics::state::State;
use subsim::physics::vessel::Vessel;

mod counting_alloc;
use counting_alloc::allocations;

fn flipper() -> Vessel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml");
    subsim::dataset::load_vessel(&path).expect("vessel").vessel
}

/// A point weight `dw` [N] at body point `at` (docs/model.md Sec. 16.6 form: F = dW e_g,
/// M = a x F), with one state: the elapsed time, integrated (x' = 1), traced as `clock_s`.
#[derive(Debug)]
struct PointWeight {
    dw: f64,
    at: [f64; 3],
    states: Vec<ExtraState>,
    channels: Vec<String>,
}

impl PointWeight {
    fn new(dw: f64, at: [f64; 3]) -> Self {
        Self::with_atol(dw, at, 1e-6)
    }

    fn with_atol(dw: f64, at: [f64; 3], atol: f64) -> Self {
        PointWeight {
            dw,
            at,
            states: vec![ExtraState {
                name: "clock_s".into(),
                atol,
            }],
            channels: vec!["clock_s".into()],
        }
    }
}

impl Contribution for PointWeight {
    fn name(&self) -> &str {
        "point weight"
    }
    fn states(&self) -> &[ExtraState] {
        &self.states
    }
    fn evaluate(
        &self,
        _t: f64,
        s: &State,
        _commands: &Commands,
        _x: &[f64],
        f: &mut Wrench,
        dx: &mut [f64],
    ) {
        let e = [
            -s.theta.sin(),
            s.theta.cos() * s.phi.sin(),
            s.theta.cos() * s.phi.cos(),
        ];
        let fv = e.map(|c| self.dw * c);
        let a = self.at;
        let m = [
            a[1] * fv[2] - a[2] * fv[1],
            a[2] * fv[0] - a[0] * fv[2],
            a[0] * fv[1] - a[1] * fv[0],
        ];
        for i in 0..3 {
            f[i] += fv[i];
            f[3 + i] += m[i];
        }
        dx[0] = 1.0;
    }
    fn channels(&self) -> &[String] {
        &self.channels
    }
    fn channel_values(&self, _s: &State, x: &[f64], out: &mut [f64]) {
        out[0] = x[0];
    }
}

fn run(vessel: &Vessel, control: &mut dyn Control) -> (RunSummary, Vec<Sample>) {
    let (setup, _) = turning_circle_400s(vessel);
    let mut out = Vec::new();
    let summary = simulate(vessel, &setup, control, &mut |s| out.push(*s));
    (summary, out)
}

fn turn(vessel: &Vessel) -> (RunSummary, Vec<Sample>) {
    let (setup, mut schedule) = turning_circle_400s(vessel);
    let mut out = Vec::new();
    let summary = simulate(vessel, &setup, &mut schedule, &mut |s| out.push(*s));
    (summary, out)
}

/// A contribution that adds no force and one state that is not error-controlled (infinite
/// tolerance) makes the run integrate 32 entries instead of 18; the padding and the extra state
/// must not change a single bit of the plant's trajectory.
#[test]
fn padding_and_uncontrolled_states_leave_the_trajectory_bit_identical() {
    let plain = flipper();
    let mut with = flipper();
    with.contributions.push(Arc::new(PointWeight::with_atol(
        0.0,
        [0.0; 3],
        f64::INFINITY,
    )));
    let (a, sa) = turn(&plain);
    let (b, sb) = turn(&with);
    assert_eq!(a.counters, b.counters);
    assert_eq!(sa.len(), sb.len());
    for (x, y) in sa.iter().zip(&sb) {
        let mut y = *y;
        // the clock channel integrates x' = 1 exactly (RK is exact on a constant)
        assert!(
            (y.extra[0] - y.t).abs() < 1e-9,
            "clock {} at t {}",
            y.extra[0],
            y.t
        );
        y.extra = x.extra;
        assert_eq!(*x, y, "at t = {}", x.t);
    }
}

/// An error-controlled extra state joins the error norm (19 components instead of 18): the steps
/// differ, the trajectory agrees to the integration tolerance.
#[test]
fn a_controlled_extra_state_changes_steps_not_the_trajectory() {
    let plain = flipper();
    let mut with = flipper();
    with.contributions
        .push(Arc::new(PointWeight::new(0.0, [0.0; 3])));
    let (_, sa) = turn(&plain);
    let (_, sb) = turn(&with);
    assert_eq!(sa.len(), sb.len());
    for (x, y) in sa.iter().zip(&sb) {
        assert!(
            (x.x0 - y.x0).abs() < 0.01 && (x.y0 - y.y0).abs() < 0.01,
            "t {}",
            x.t
        );
        assert!((x.psi - y.psi).abs() < 1e-5, "t {}", x.t);
        assert!(
            (y.extra[0] - y.t).abs() < 1e-9,
            "clock {} at t {}",
            y.extra[0],
            y.t
        );
    }
}

/// A point weight at the centre of buoyancy is a loss of buoyancy: the same run as a vessel
/// whose `mass.weight` is larger by the same amount (B = W - (weight - buoyancy), docs/model.md
/// Sec. 1.6), to the integration tolerance.
#[test]
fn a_point_weight_at_the_centre_of_buoyancy_equals_a_loss_of_buoyancy() {
    let dw = 20_000.0;
    let mut with = flipper();
    let cb = with.data.cb;
    with.contributions.push(Arc::new(PointWeight::new(dw, cb)));
    let mut heavier = flipper();
    heavier.data.weight += dw;
    let heavier = Vessel::new(heavier.data).expect("derive");
    let (_, sa) = turn(&with);
    let (_, sb) = turn(&heavier);
    let (za, zb) = (sa.last().unwrap().z0, sb.last().unwrap().z0);
    let z0 = sa[0].z0;
    assert!(za - z0 > 1.0, "the weight must sink the boat: {z0} -> {za}");
    for (x, y) in sa.iter().zip(&sb) {
        assert!(
            (x.z0 - y.z0).abs() < 0.01,
            "t {}: {} vs {}",
            x.t,
            x.z0,
            y.z0
        );
        assert!((x.theta - y.theta).abs() < 1e-5, "t {}", x.t);
        assert!((x.psi - y.psi).abs() < 1e-5, "t {}", x.t);
    }
    assert!((za - zb).abs() < 0.01);
}

/// A law that sets constant commands inside the right-hand side gives bit for bit the run of
/// the same commands held piecewise constant.
#[derive(Debug)]
struct FixedLaw(Commands);

impl ControlLaw for FixedLaw {
    fn commands(&self, _t: f64, _s: &State, _x: &[f64], c: &mut Commands, _dx: &mut [f64]) {
        *c = self.0;
    }
}

struct WithLaw<L: ControlLaw> {
    base: Commands,
    law: L,
}

impl<L: ControlLaw> Control for WithLaw<L> {
    fn commands(&self) -> Commands {
        self.base
    }
    fn next_switch(&self, _t: f64) -> Option<f64> {
        None
    }
    fn on_switch(&mut self, _t: f64, _state: &State) {}
    fn law(&self) -> Option<&dyn ControlLaw> {
        Some(&self.law)
    }
}

#[test]
fn a_law_of_constant_commands_equals_the_constant_control() {
    let v = flipper();
    let (setup, schedule) = turning_circle_400s(&v);
    let mut cmd = schedule.commands();
    let config = v.data.control_surfaces.stern_configuration;
    cmd.delta = unmix(config, (-20.0f64).to_radians(), 0.0);
    let (a, sa) = run(&v, &mut Constant(cmd));
    let base = Commands {
        n: setup.initial[17],
        ..Commands::default()
    };
    let (b, sb) = run(
        &v,
        &mut WithLaw {
            base,
            law: FixedLaw(cmd),
        },
    );
    assert_eq!(a.counters, b.counters);
    assert_eq!(sa, sb);
}

/// A heading-hold PI law on the rudder with its integral as an extra state: a continuous
/// autopilot without a single integrator restart. From a 20 deg heading error it turns the boat
/// onto the ordered heading and holds it.
#[derive(Debug)]
struct HeadingHold {
    psi_c: f64,
    config: subsim::physics::vessel::SternConfiguration,
    states: Vec<ExtraState>,
}

impl ControlLaw for HeadingHold {
    fn states(&self) -> &[ExtraState] {
        &self.states
    }
    fn commands(&self, _t: f64, s: &State, x: &[f64], c: &mut Commands, dx: &mut [f64]) {
        let e = s.psi - self.psi_c;
        // positive rudder turns to port (psi decreasing): rudder = k (psi - psi_c) + ...
        let dr = (2.0 * e + 0.05 * x[0] + 20.0 * s.r).clamp(-0.35, 0.35);
        let (_, ds) = subsim::physics::forces::planes::mix(self.config, &c.delta);
        c.delta = unmix(self.config, dr, ds);
        dx[0] = e;
    }
}

#[test]
fn a_continuous_heading_autopilot_with_integral_state_holds_the_ordered_heading() {
    let v = flipper();
    let (setup, _) = turning_circle_400s(&v);
    let base = Commands {
        n: setup.initial[17],
        ..Commands::default()
    };
    let law = HeadingHold {
        psi_c: 20f64.to_radians(),
        config: v.data.control_surfaces.stern_configuration,
        states: vec![ExtraState {
            name: "heading_error_integral_rad_s".into(),
            atol: 1e-6,
        }],
    };
    let mut control = WithLaw { base, law };
    let (summary, samples) = run(&v, &mut control);
    assert_eq!(summary.outcome, Outcome::Completed);
    assert!(summary.switches.is_empty(), "no restart, no switch");
    let last = samples.last().unwrap();
    assert!(
        (last.psi.to_degrees() - 20.0).abs() < 0.5,
        "psi = {} deg",
        last.psi.to_degrees()
    );
    // the rudder moved: the law acted through the plane dynamics
    let max_dr = samples.iter().map(|s| s.dr.abs()).fold(0.0, f64::max);
    assert!(max_dr > 5f64.to_radians(), "max rudder {max_dr}");
}

#[test]
fn contributions_and_laws_do_not_allocate_per_step() {
    let mut v = flipper();
    v.contributions
        .push(Arc::new(PointWeight::new(1000.0, [10.0, 0.0, 0.0])));
    let (setup, _) = turning_circle_400s(&v);
    let base = Commands {
        n: setup.initial[17],
        ..Commands::default()
    };
    let law = HeadingHold {
        psi_c: 0.2,
        config: v.data.control_surfaces.stern_configuration,
        states: vec![ExtraState {
            name: "i".into(),
            atol: 1e-6,
        }],
    };
    let mut control = WithLaw { base, law };
    let mut n = 0usize;
    let before = allocations();
    let summary = simulate(&v, &setup, &mut control, &mut |_| n += 1);
    let during = allocations() - before;
    assert_eq!(n, 801);
    assert!(summary.counters.steps > 100);
    // the model's history buffer, the layout and the cloned contribution list: a handful for the
    // whole run, none per step
    assert!(
        during <= 10,
        "{during} allocations in {} steps",
        summary.counters.steps
    );
}
