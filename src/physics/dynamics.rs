//! The full right-hand side: F = sum of the force groups (docs/model.md Sec. 2), accelerations
//! A^-1 F (Eq 5.18-5.21), kinematics (Eq 5.22 with the x0 row of Eq 4.1, docs/model.md Sec. 11),
//! plane dynamics (Eq 5.10-5.11, Sec. 9.3) and shaft dynamics (Eq 5.14-5.17, Sec. 10).
//!
//! Nothing here allocates: the right-hand side runs millions of times per campaign.

pub use super::commands::Commands;
use super::contribution::{Contribution, ControlLaw, ExtraLayout};
use super::forces::propulsion::{ShaftLimits, TorqueLimiter, propeller_load, propulsion, rpm_rate};
use super::forces::vortex::{SailHistory, VortexHeaveSign, vortex};
use super::forces::{
    Wrench, cross_flow::cross_flow, hydrodynamic::hydrodynamic, hydrostatics::hydrostatics,
    rigid_body::rigid_body,
};
use super::state::{N_STATES, State, StateVector, idx};
use super::vessel::Vessel;
use nalgebra::SVector;
use std::sync::Arc;

/// Model switches (the thesis's verification steps and the printed-form options).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModelOptions {
    /// Include the cross-flow drag (Sec. 6). Off = Cd 0 (the "linear" step, Sec. 13.5).
    pub cross_flow: bool,
    /// Include the sail-vortex lift (Sec. 7). Off = Cl 0; the K_i term stays (Sec. 13.5).
    pub vortex: bool,
    /// Sign of Z_V (decision 14).
    pub vortex_heave_sign: VortexHeaveSign,
    /// Torque-limiter form (decision 28).
    pub torque_limiter: TorqueLimiter,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            cross_flow: true,
            vortex: true,
            vortex_heave_sign: VortexHeaveSign::Consistent,
            torque_limiter: TorqueLimiter::Continuous,
        }
    }
}

/// Everything the right-hand side reads besides the state: vessel, switches, commands, shaft
/// limits and the sail-velocity history.
#[derive(Debug, Clone)]
pub struct Model<'v> {
    pub vessel: &'v Vessel,
    pub options: ModelOptions,
    pub commands: Commands,
    pub shaft: ShaftLimits,
    pub history: SailHistory,
    /// The contributions added to the Thune force groups, with their extra states
    /// ([`super::contribution`]).
    pub extra: Vec<Arc<dyn Contribution>>,
    /// Where the extra states sit after the plant's 18.
    pub layout: ExtraLayout,
    cd: f64,
    cl: f64,
}

/// The force groups of one evaluation, for tests and diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceBreakdown {
    pub hydrodynamic: Wrench,
    pub hydrostatic: Wrench,
    pub cross_flow: Wrench,
    pub vortex: Wrench,
    pub propulsion: Wrench,
    pub rigid_body: Wrench,
}

impl ForceBreakdown {
    /// The total right-hand side F of Eq 5.18.
    pub fn total(&self) -> Wrench {
        self.hydrodynamic
            + self.hydrostatic
            + self.cross_flow
            + self.vortex
            + self.propulsion
            + self.rigid_body
    }
}

impl<'v> Model<'v> {
    /// A model with the data set's shaft limits (a manoeuvre may replace them) and a history
    /// holding only the initial point (0, vFW(y0)).
    pub fn new(
        vessel: &'v Vessel,
        options: ModelOptions,
        commands: Commands,
        y0: &StateVector,
    ) -> Self {
        let p = &vessel.data.propeller;
        let shaft = ShaftLimits {
            ndot_max: p.ndot_max_rpm_s,
            q_max: p.q_max,
            n_max: p.n_max_rpm,
            limiter: options.torque_limiter,
        };
        let s0 = State::from_vector(y0);
        let vfw0 = super::forces::vortex::sail_lateral_velocity(vessel, &s0);
        Model {
            vessel,
            options,
            commands,
            shaft,
            history: SailHistory::new(0.0, vfw0, 2048),
            extra: Vec::new(),
            layout: ExtraLayout::default(),
            cd: if options.cross_flow {
                vessel.data.cd
            } else {
                0.0
            },
            cl: if options.vortex {
                vessel.data.vortex.cl
            } else {
                0.0
            },
        }
    }

    /// Records the sail velocity of state `y` at time `t` in the history (after an accepted step,
    /// an event or a segment end; docs/model.md Sec. 7.1).
    pub fn record<const N: usize>(&mut self, t: f64, y: &SVector<f64, N>) {
        let s = State::from_vector(y);
        let vfw = super::forces::vortex::sail_lateral_velocity(self.vessel, &s);
        self.history.push(t, vfw);
    }

    /// Every force group at (t, s).
    pub fn forces(&self, t: f64, s: &State) -> ForceBreakdown {
        let v = self.vessel;
        let load = propeller_load(v, s.u, s.n);
        ForceBreakdown {
            hydrodynamic: hydrodynamic(v, s),
            hydrostatic: hydrostatics(v, s),
            cross_flow: cross_flow(v, s, self.cd),
            vortex: vortex(
                v,
                s,
                t,
                &self.history,
                self.cl,
                self.options.vortex_heave_sign,
            ),
            propulsion: propulsion(v, &load),
            rigid_body: rigid_body(v, s),
        }
    }

    /// Adds the contributions `extra` to the Thune force groups, with `law_states` control-law
    /// states after theirs.
    pub fn with_extra(mut self, extra: Vec<Arc<dyn Contribution>>, law_states: usize) -> Self {
        self.layout = ExtraLayout::new(&extra, law_states);
        self.extra = extra;
        self
    }

    /// The 18-element state derivative at (t, y) of the plant alone, with the piecewise-constant
    /// commands (docs/model.md Sec. 2, 9.3, 10, 11).
    #[inline]
    pub fn derivative(&self, t: f64, y: &StateVector) -> StateVector {
        self.derivative_with(t, y, None)
    }

    /// The state derivative of the composed right-hand side: the Thune force groups plus the
    /// extra contributions, the commands of the control law `law` when there is one (else the
    /// piecewise-constant commands), accelerations A^-1 F (Eq 5.18), kinematics (Eq 5.22), plane
    /// dynamics (Eq 5.10-5.11) and shaft dynamics (Eq 5.14). `y` holds the plant's 18 states and,
    /// when `N > 18`, the extra states of [`Model::layout`] (the rest of the tail has zero
    /// derivative).
    #[inline]
    pub fn derivative_with<const N: usize>(
        &self,
        t: f64,
        y: &SVector<f64, N>,
        law: Option<&dyn ControlLaw>,
    ) -> SVector<f64, N> {
        let v = self.vessel;
        let s = State::from_vector(y);
        let load = propeller_load(v, s.u, s.n);
        let mut f = hydrodynamic(v, &s)
            + hydrostatics(v, &s)
            + cross_flow(v, &s, self.cd)
            + vortex(
                v,
                &s,
                t,
                &self.history,
                self.cl,
                self.options.vortex_heave_sign,
            )
            + propulsion(v, &load)
            + rigid_body(v, &s);

        let mut dy = SVector::<f64, N>::zeros();
        let mut commands = self.commands;
        if N > N_STATES {
            let x = &y.as_slice()[N_STATES..];
            let dx = &mut dy.as_mut_slice()[N_STATES..];
            for (i, c) in self.extra.iter().enumerate() {
                let r = self.layout.contribution(i);
                c.evaluate(t, &s, &self.commands, &x[r.clone()], &mut f, &mut dx[r]);
            }
            if let Some(law) = law {
                let r = self.layout.law();
                law.commands(t, &s, &x[r.clone()], &mut commands, &mut dx[r]);
            }
        } else if let Some(law) = law {
            law.commands(t, &s, &[], &mut commands, &mut []);
        }
        let nu_dot = v.accelerations(&f);

        for i in 0..6 {
            dy[i] = nu_dot[i];
        }
        let k = kinematics(&s);
        for i in 0..6 {
            dy[idx::PHI + i] = k[i];
        }
        let cs = &v.data.control_surfaces;
        for i in 0..4 {
            dy[idx::DELTA1 + i] = plane_rate(
                s.delta[i],
                commands.delta[i],
                cs.tr,
                cs.delta_max,
                cs.delta_rate_max,
            );
        }
        dy[idx::DELTA_B] = plane_rate(
            s.delta_b,
            commands.delta_b,
            cs.tr,
            cs.delta_max,
            cs.delta_rate_max,
        );
        dy[idx::N] = rpm_rate(
            s.n,
            commands.n,
            load.torque,
            v.data.propeller.tn,
            &self.shaft,
        );
        dy
    }
}

/// Plane rate delta_dot = clamp((clamp(c, +-dmax) - delta)/Tr, +-rate_max) (Eq 5.10-5.11,
/// docs/model.md Sec. 9.3).
#[inline]
pub fn plane_rate(delta: f64, command: f64, tr: f64, delta_max: f64, rate_max: f64) -> f64 {
    let c = command.clamp(-delta_max, delta_max);
    ((c - delta) / tr).clamp(-rate_max, rate_max)
}

/// [phi_dot, theta_dot, psi_dot, x0_dot, y0_dot, z0_dot] (Eq 5.22 and Eq 4.1, docs/model.md Sec. 11).
#[inline]
pub fn kinematics(s: &State) -> [f64; 6] {
    let (sph, cph) = s.phi.sin_cos();
    let (sth, cth) = s.theta.sin_cos();
    let (sps, cps) = s.psi.sin_cos();
    let tth = sth / cth;
    let (u, v, w, p, q, r) = (s.u, s.v, s.w, s.p, s.q, s.r);
    [
        p + q * sph * tth + r * cph * tth,
        q * cph - r * sph,
        (q * sph + r * cph) / cth,
        u * cth * cps + v * (sph * sth * cps - cph * sps) + w * (sph * sps + cph * sth * cps),
        u * cth * sps + v * (cph * cps + sph * sth * sps) + w * (cph * sth * sps - sph * cps),
        -u * sth + v * cth * sph + w * cth * cph,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::{c2_state, flipper};
    use approx::assert_relative_eq;

    fn assert_vec(got: &[f64], want: &[f64], rel: f64, abs: f64) {
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w).abs() <= abs.max(rel * w.abs()),
                "component {i}: got {g:.10e}, want {w:.10e}"
            );
        }
    }

    fn c2_vector() -> StateVector {
        c2_state().to_vector()
    }

    fn c2_commands() -> Commands {
        Commands {
            delta: [-0.08, 0.7, 0.1, 0.12],
            delta_b: 0.05,
            n: 80.0,
            ..Commands::default()
        }
    }

    #[test]
    fn inertia_matrix_matches_the_model_text() {
        let v = flipper();
        #[rustfmt::skip]
        let want = [
            2049718.75, 0.0, 0.0, 0.0, -730612.5, 0.0,
            0.0, 4121108.16, 0.0, 4508945.63, 0.0, 12613375.9,
            0.0, 0.0, 3620321.45, 0.0, 1542896.98, 0.0,
            0.0, 4508945.63, 0.0, 26904573.9, -8123.95136, 20216268.0,
            -730612.5, 0.0, 4215742.23, -8123.95136, 837469580.0, -36930.1792,
            0.0, -485966.355, 0.0, 20216268.0, -36930.1792, 906405949.0,
        ];
        for r in 0..6 {
            for c in 0..6 {
                let w = want[6 * r + c];
                assert!(
                    (v.a[(r, c)] - w).abs() <= 1e-8 * w.abs().max(1.0),
                    "A[{r},{c}]"
                );
            }
        }
        assert!((v.a * v.a_inv - nalgebra::Matrix6::identity()).amax() < 1e-12);
    }

    #[test]
    fn check_value_c1_initial_turning_circle() {
        let v = flipper();
        let u = 5.0 * 1852.0 / 3600.0;
        let y0 = State {
            u,
            z0: 200.0,
            n: 49.8755731,
            ..State::default()
        }
        .to_vector();
        let d = (-20.0f64).to_radians();
        let cmd = Commands {
            delta: [d; 4],
            delta_b: 0.0,
            n: 49.8755731,
            ..Commands::default()
        };
        let m = Model::new(&v, ModelOptions::default(), cmd, &y0);
        let f = m.forces(0.0, &State::from_vector(&y0)).total();
        assert!(f[0].abs() < 1e-2, "X = {}", f[0]); // n is given to 9 digits: |X| ~ 1e-3 N
        assert!(f[1].abs() < 1e-9 && f[5].abs() < 1e-9);
        assert_vec(
            &[f[2], f[3], f[4]],
            &[-3908.393422, -9229.939999, 15844.36755],
            1e-7,
            0.0,
        );
        let dy = m.derivative(0.0, &y0);
        let mut want = [0.0; 18];
        want[..6].copy_from_slice(&[
            8.700854814e-06,
            4.331206872e-04,
            -1.089973833e-03,
            -4.229043415e-04,
            2.44100741e-05,
            9.665571018e-06,
        ]);
        want[9] = 2.572222222;
        for w in &mut want[12..16] {
            *w = -0.1221730476;
        }
        assert_vec(&dy.as_slice()[1..], &want[1..], 1e-7, 1e-12);
        // u_dot depends on X ~ 0, which the 9-digit n cannot give to 1e-9: a looser check.
        assert!((dy[0] - want[0]).abs() < 1e-8);
    }

    #[test]
    fn check_value_c2_general_state() {
        let v = flipper();
        let y = c2_vector();
        let m = Model::new(&v, ModelOptions::default(), c2_commands(), &y);
        let b = m.forces(0.0, &State::from_vector(&y));
        let want_f = [
            55266.2614,
            -218525.3111,
            79974.09796,
            -947069.7635,
            527261.6873,
            -3533423.532,
        ];
        assert_vec(b.total().as_slice(), &want_f, 1e-9, 1e-9);
        let dy = m.derivative(0.0, &y);
        let want = [
            0.0271563293,
            -0.008984455563,
            0.02185900214,
            -0.03128674339,
            0.0005427993929,
            -0.003205261885,
            0.003404272783,
            -0.003358596104,
            0.01191951019,
            1.206746283,
            1.673001277,
            0.03507327684,
            0.04,
            0.1221730476,
            0.1221730476,
            0.0,
            -0.02,
            10.0,
        ];
        assert_vec(dy.as_slice(), &want, 1e-8, 1e-15);
    }

    #[test]
    fn check_value_c3_interpolated_history() {
        let v = flipper();
        let y = c2_vector();
        let mut m = Model::new(&v, ModelOptions::default(), c2_commands(), &y);
        m.history = SailHistory::new(0.0, 0.0, 2);
        m.history.push(10.0, 0.3);
        let f = m.forces(12.0, &State::from_vector(&y)).total();
        let want = [
            55266.2614,
            -241102.0772,
            8087.429429,
            -969646.5296,
            -52428.76185,
            -3216892.014,
        ];
        assert_vec(f.as_slice(), &want, 1e-8, 1e-9);
    }

    #[test]
    fn linear_switch_removes_exactly_cross_flow_and_vortex() {
        let v = flipper();
        let y = c2_vector();
        let s = State::from_vector(&y);
        let full = Model::new(&v, ModelOptions::default(), c2_commands(), &y);
        let lin = Model::new(
            &v,
            ModelOptions {
                cross_flow: false,
                vortex: false,
                ..ModelOptions::default()
            },
            c2_commands(),
            &y,
        );
        let (bf, bl) = (full.forces(0.0, &s), lin.forces(0.0, &s));
        assert_eq!(bl.cross_flow, Wrench::zeros());
        assert_eq!(bl.vortex, Wrench::zeros());
        let diff = bf.total() - bl.total() - bf.cross_flow - bf.vortex;
        assert!(diff.amax() < 1e-8, "{diff}");
    }

    #[test]
    fn plane_rate_limits() {
        let (tr, dmax, rate) = (0.5, 35f64.to_radians(), 7f64.to_radians());
        assert_relative_eq!(plane_rate(0.0, 1.0, tr, dmax, rate), rate);
        assert_relative_eq!(plane_rate(0.0, -1.0, tr, dmax, rate), -rate);
        assert_relative_eq!(plane_rate(0.6, 1.0, tr, dmax, rate), (dmax - 0.6) / tr);
        assert_relative_eq!(plane_rate(0.01, 0.0, tr, dmax, rate), -0.02);
    }

    #[test]
    fn kinematics_of_a_level_straight_course() {
        let s = State {
            u: 2.0,
            psi: 0.5,
            ..State::default()
        };
        let k = kinematics(&s);
        assert_relative_eq!(k[3], 2.0 * 0.5f64.cos());
        assert_relative_eq!(k[4], 2.0 * 0.5f64.sin());
        assert_eq!([k[0], k[1], k[2], k[5]], [0.0, 0.0, 0.0, 0.0]);
        // Bow up (theta > 0) at forward speed rises: z0 decreases.
        let k = kinematics(&State {
            u: 2.0,
            theta: 0.1,
            ..State::default()
        });
        assert!(k[5] < 0.0);
    }
}
