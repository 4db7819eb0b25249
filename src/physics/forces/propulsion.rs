//! Propeller thrust and torque (Eq 4.34-4.39, 5.12-5.13; docs/model.md Sec. 8.1) and the shaft-speed
//! dynamics with rate, maximum and torque limits (Eq 5.14-5.17; docs/model.md Sec. 10).

use super::Wrench;
use crate::physics::vessel::{Vessel, polynomial};

/// Advance ratio, thrust and torque of the propeller at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropellerLoad {
    /// Advance ratio J = u (1 - wf)/(n_s D) [-] (Eq 4.36), 0 when the shaft stands still.
    pub j: f64,
    /// Thrust T [N] (Eq 4.34, n_s |n_s| for reverse, decision 27).
    pub thrust: f64,
    /// Torque Q [N m] (Eq 4.35).
    pub torque: f64,
}

/// J, T and Q at surge speed `u` [m/s] and shaft speed `n_rpm` (docs/model.md Sec. 8.1).
#[inline]
pub fn propeller_load(vessel: &Vessel, u: f64, n_rpm: f64) -> PropellerLoad {
    let p = &vessel.data.propeller;
    let ns = n_rpm / 60.0;
    if ns.abs() < 1e-9 {
        return PropellerLoad::default();
    }
    let j = u * (1.0 - p.wake_fraction) / (ns * p.diameter);
    let kt = polynomial(&p.kt, j);
    let kq = polynomial(&p.kq, j);
    let d2 = p.diameter * p.diameter;
    let d4 = d2 * d2;
    let nn = ns * ns.abs();
    PropellerLoad {
        j,
        thrust: vessel.data.rho * kt * nn * d4,
        torque: vessel.data.rho * kq * nn * d4 * p.diameter,
    }
}

/// The propulsion part of the right-hand side: X_P = T (1 - tdf), K_P = -Q (Eq 4.38-4.39).
#[inline]
pub fn propulsion(vessel: &Vessel, load: &PropellerLoad) -> Wrench {
    Wrench::new(
        load.thrust * (1.0 - vessel.data.propeller.thrust_deduction),
        0.0,
        0.0,
        -load.torque,
        0.0,
        0.0,
    )
}

/// How the torque limit acts on the shaft speed (docs/model.md Sec. 10, decision 28).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueLimiter {
    /// The continuous form: n_dot <= (Q_max/|Q| - 1)|n| for n >= 0 (the default).
    #[default]
    Continuous,
    /// Eq 5.16-5.17 as printed: acts only above Q_max (discontinuous).
    Thesis,
}

/// The shaft's limits for one run (a manoeuvre may override the data set's defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftLimits {
    /// Largest rpm rate n_dot_max [rpm/s].
    pub ndot_max: f64,
    /// Largest torque Q_max [N m].
    pub q_max: f64,
    /// Largest shaft speed n_max [rpm].
    pub n_max: f64,
    /// Limiter form.
    pub limiter: TorqueLimiter,
}

/// n_dot [rpm/s] for shaft speed `n` and command `n_c` [rpm] at torque `q` [N m]
/// (Eq 5.14-5.17, docs/model.md Sec. 10 with decisions 28-29).
#[inline]
pub fn rpm_rate(n: f64, n_c: f64, q: f64, tn: f64, lim: &ShaftLimits) -> f64 {
    let ndot1 = ((n_c - n) / tn).clamp(-lim.ndot_max, lim.ndot_max);
    let ndot2 = match lim.limiter {
        TorqueLimiter::Continuous => {
            if q.abs() > 1e-9 && n >= 0.0 {
                ndot1.min((lim.q_max / q.abs() - 1.0) * n.abs())
            } else {
                ndot1
            }
        }
        TorqueLimiter::Thesis => {
            if q > lim.q_max {
                (lim.q_max / q - 1.0) * n
            } else if q < -lim.q_max {
                (-lim.q_max / q - 1.0) * n
            } else {
                ndot1
            }
        }
    };
    if (n >= lim.n_max && ndot2 > 0.0) || (n <= -lim.n_max && ndot2 < 0.0) {
        0.0
    } else {
        ndot2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::flipper;
    use approx::assert_relative_eq;

    fn c4_limits(limiter: TorqueLimiter) -> ShaftLimits {
        ShaftLimits {
            ndot_max: 25.0,
            q_max: 50_000.0,
            n_max: 250.0,
            limiter,
        }
    }

    #[test]
    fn thrust_and_torque_at_self_propulsion_5_kn() {
        // docs/model.md Sec. 8.2: n_sp(5 kn) = 49.8755731 rpm, T = 17 013.850 N, Q = 9 229.940 N m.
        let v = flipper();
        let u = 5.0 * 1852.0 / 3600.0;
        let n = v.rpm_for_speed(u);
        assert_relative_eq!(n, 49.8755731, max_relative = 1e-8);
        let l = propeller_load(&v, u, n);
        assert_relative_eq!(l.j, v.j_ss, max_relative = 1e-12);
        assert_relative_eq!(l.thrust, 17_013.850, max_relative = 1e-7);
        assert_relative_eq!(l.torque, 9_229.940, max_relative = 1e-7);
        // Self-propulsion: T (1 - tdf) balances the resistance -P2 X_uu u^2.
        let x = propulsion(&v, &l)[0] + v.p2 * v.data.hydro.x_uu * u * u;
        assert!(x.abs() < 1e-6, "{x}");
    }

    #[test]
    fn thrust_by_hand_at_c2_state() {
        // docs/model.md C2: u = 2, n = 60 rpm -> J = 0.4108108108, T = 40463.08234, Q = 18232.05984.
        let v = flipper();
        let l = propeller_load(&v, 2.0, 60.0);
        // By hand: J = 2 * 0.76 / (1 * 3.7); KT = 0.33 - 0.241265 J - 0.12 J^2; T = rho KT D^4.
        let j: f64 = 2.0 * 0.76 / 3.7;
        let kt = 0.33 - 0.241265 * j - 0.12 * j * j;
        assert_relative_eq!(l.j, 0.4108108108, max_relative = 1e-9);
        assert_relative_eq!(l.thrust, 1025.0 * kt * 3.7f64.powi(4), max_relative = 1e-12);
        assert_relative_eq!(l.thrust, 40463.08234, max_relative = 1e-9);
        assert_relative_eq!(l.torque, 18232.05984, max_relative = 1e-9);
        let k = propulsion(&v, &l);
        assert_relative_eq!(k[0], 40463.08234 * 0.85, max_relative = 1e-9);
        assert_relative_eq!(k[3], -18232.05984, max_relative = 1e-9);
    }

    #[test]
    fn reverse_rpm_gives_reverse_thrust_and_standstill_gives_nothing() {
        let v = flipper();
        assert_eq!(propeller_load(&v, 1.0, 0.0), PropellerLoad::default());
        let l = propeller_load(&v, 0.0, -60.0);
        assert!(l.thrust < 0.0 && l.torque < 0.0);
    }

    #[test]
    fn rpm_rate_check_values_c4() {
        let v = flipper();
        let tn = v.data.propeller.tn;
        // (u, n, n_c, Q, continuous, thesis) from docs/model.md C4.
        let rows = [
            (1.0, 85.0, 200.0, 45926.935, 7.538288549, 25.0),
            (1.0, 95.0, 100.0, 57946.809, -13.02827315, -13.02827315),
            (4.0, 120.0, 60.0, 72928.239, -37.72734332, -37.72734332),
        ];
        for (u, n, n_c, q, cont, thesis) in rows {
            let l = propeller_load(&v, u, n);
            assert_relative_eq!(l.torque, q, max_relative = 1e-7);
            let rc = rpm_rate(n, n_c, l.torque, tn, &c4_limits(TorqueLimiter::Continuous));
            let rt = rpm_rate(n, n_c, l.torque, tn, &c4_limits(TorqueLimiter::Thesis));
            assert_relative_eq!(rc, cont, max_relative = 1e-8);
            assert_relative_eq!(rt, thesis, max_relative = 1e-8);
        }
    }

    #[test]
    fn rpm_limit_stops_outward_motion_only() {
        let lim = ShaftLimits {
            ndot_max: 25.0,
            q_max: 1e12,
            n_max: 250.0,
            limiter: TorqueLimiter::Continuous,
        };
        assert_eq!(rpm_rate(250.0, 300.0, 1.0, 2.0, &lim), 0.0);
        assert_eq!(rpm_rate(250.0, 200.0, 1.0, 2.0, &lim), -25.0);
        assert_eq!(rpm_rate(-250.0, -300.0, -1.0, 2.0, &lim), 0.0);
        assert_eq!(rpm_rate(0.0, 100.0, 0.0, 2.0, &lim), 25.0);
    }
}
