//! The sail horse-shoe vortex (Eq 4.31-4.33, 5.2-5.4; docs/model.md Sec. 7): the sail sheds its lateral
//! velocity vFW, which reaches hull station x after the delay tau(x) = (x1 - x)/u and induces side
//! and vertical forces between the detachment point x2(beta) and the sail x1.
//!
//! The delayed values come from [`SailHistory`], a time-stamped record of vFW at the integrator's
//! accepted steps, events and segment ends, interpolated linearly (decision 17).

use super::Wrench;
use crate::physics::state::State;
use crate::physics::vessel::Vessel;

/// Sign convention of Z_V (decision 14).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VortexHeaveSign {
    /// Z_V = +rho/2 Cl I_v, consistent with M_V as printed (the default).
    #[default]
    Consistent,
    /// Z_V = -rho/2 Cl I_v as printed in Eq 4.32.
    Literal,
}

/// The sail lateral velocity vFW = v + xFW r - zFW p [m/s] (docs/model.md Sec. 7.1, decision 16).
#[inline]
pub fn sail_lateral_velocity(vessel: &Vessel, s: &State) -> f64 {
    let vx = &vessel.data.vortex;
    s.v + vx.x_fw * s.r - vx.z_fw * s.p
}

/// History of (t, vFW) pairs (docs/model.md Sec. 7.1). Times are strictly increasing; the first point
/// is the initial state at t = 0. It survives integrator restarts.
#[derive(Debug, Clone, Default)]
pub struct SailHistory {
    times: Vec<f64>,
    values: Vec<f64>,
}

impl SailHistory {
    /// A history holding the single point (t0, vfw0), with room reserved for `capacity` points.
    pub fn new(t0: f64, vfw0: f64, capacity: usize) -> Self {
        let mut times = Vec::with_capacity(capacity.max(1));
        let mut values = Vec::with_capacity(capacity.max(1));
        times.push(t0);
        values.push(vfw0);
        SailHistory { times, values }
    }

    /// Appends (t, vfw) if t is strictly later than the last stored time.
    pub fn push(&mut self, t: f64, vfw: f64) {
        if t > self.last_time() {
            self.times.push(t);
            self.values.push(vfw);
        }
    }

    /// Number of stored points.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether no point is stored (never true for a history made by [`SailHistory::new`]).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The last stored time.
    #[inline]
    pub fn last_time(&self) -> f64 {
        *self.times.last().unwrap_or(&f64::NEG_INFINITY)
    }

    /// Drops every point after time `t` (used when a step is discarded at an event).
    pub fn truncate_after(&mut self, t: f64) {
        let keep = self.times.partition_point(|&ti| ti <= t).max(1);
        self.times.truncate(keep);
        self.values.truncate(keep);
    }

    /// H(t_q) of docs/model.md Sec. 7.1 for a right-hand-side evaluation at time `t` whose (trial)
    /// state has sail velocity `vfw_now`.
    #[inline]
    pub fn query(&self, t_q: f64, t: f64, vfw_now: f64) -> f64 {
        let mut cursor = self.times.len();
        self.query_from(&mut cursor, t_q, t, vfw_now)
    }

    /// [`SailHistory::query`] with a search cursor: successive queries with decreasing `t_q` walk
    /// backwards from the cursor instead of searching the whole record.
    #[inline]
    fn query_from(&self, cursor: &mut usize, t_q: f64, t: f64, vfw_now: f64) -> f64 {
        let n = self.times.len();
        let (t_last, v_last) = (self.times[n - 1], self.values[n - 1]);
        if t_q > t_last {
            return if t > t_last {
                v_last + (vfw_now - v_last) * (t_q - t_last) / (t - t_last)
            } else {
                vfw_now
            };
        }
        if t_q <= self.times[0] {
            return self.values[0];
        }
        // Find k with times[k - 1] < t_q <= times[k].
        let mut k = (*cursor).min(n - 1);
        while k > 1 && self.times[k - 1] >= t_q {
            k -= 1;
        }
        while k < n - 1 && self.times[k] < t_q {
            k += 1;
        }
        *cursor = k;
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let (v0, v1) = (self.values[k - 1], self.values[k]);
        v0 + (v1 - v0) * (t_q - t0) / (t1 - t0)
    }
}

/// The detachment point x2(beta) [m] of Eq 5.2-5.3 (docs/model.md Sec. 7.2, decision 18).
#[inline]
pub fn detachment_point(vessel: &Vessel, s: &State) -> f64 {
    let vx = &vessel.data.vortex;
    let xap = vessel.data.xap;
    let beta = -s.v.atan2(s.u.max(1e-6));
    if beta.abs() <= vx.beta_st {
        xap
    } else {
        (vx.x1 - (vx.x1 - xap) * (vx.s1 + vx.s2 * beta.abs())).clamp(xap, vx.x1)
    }
}

/// Y_V, Z_V, K_V, M_V, N_V of docs/model.md Sec. 7.3-7.5 at time `t` and state `s`, with lift
/// parameter `cl` [m] (0 removes the lift terms; the K_i term stays, as in Sec. 13.5).
#[inline]
pub fn vortex(
    vessel: &Vessel,
    s: &State,
    t: f64,
    history: &SailHistory,
    cl: f64,
    heave_sign: VortexHeaveSign,
) -> Wrench {
    let vx = &vessel.data.vortex;
    let k_i = vessel.data.hydro.k_i;
    if cl == 0.0 && k_i == 0.0 {
        return Wrench::zeros();
    }
    let vfw_now = sail_lateral_velocity(vessel, s);
    let u_e = s.u.max(0.05);
    let x1 = vx.x1;
    let mut cursor = history.len();

    let (mut i_w, mut i_v, mut i_xw, mut i_xv) = (0.0, 0.0, 0.0, 0.0);
    let x2 = detachment_point(vessel, s);
    let np = vx.n_points;
    if cl != 0.0 && x2 < x1 {
        let step = (x2 - x1) / (np - 1) as f64;
        for j in 0..np {
            let xi = x1 + step * j as f64;
            let tau = (x1 - xi) / u_e;
            let vj = history.query_from(&mut cursor, t - tau, t, vfw_now);
            let v_x = s.v + xi * s.r;
            let w_x = s.w - xi * s.q;
            let weight = if j == 0 || j == np - 1 { 0.5 } else { 1.0 };
            let gw = weight * w_x * vj;
            let gv = weight * v_x * vj;
            i_w += gw;
            i_v += gv;
            i_xw += xi * gw;
            i_xv += xi * gv;
        }
        let delta = (x1 - x2) / (np - 1) as f64;
        i_w *= delta;
        i_v *= delta;
        i_xw *= delta;
        i_xv *= delta;
    }
    let c_v = 0.5 * vessel.data.rho * cl;
    let z_sign = match heave_sign {
        VortexHeaveSign::Consistent => 1.0,
        VortexHeaveSign::Literal => -1.0,
    };
    let k_delay = if k_i != 0.0 {
        let tau_t = (x1 - vessel.data.xap) / u_e;
        k_i * vessel.p3 * s.u * history.query(t - tau_t, t, vfw_now)
    } else {
        0.0
    };
    Wrench::new(
        0.0,
        -c_v * i_w,
        z_sign * c_v * i_v,
        k_delay + c_v * vx.z1 * i_w,
        -c_v * i_xv,
        -c_v * i_xw,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::{c2_state, flipper};
    use approx::assert_relative_eq;

    #[test]
    fn history_query_follows_the_four_rules() {
        let mut h = SailHistory::new(0.0, 1.0, 4);
        h.push(10.0, 3.0);
        h.push(10.0, 99.0); // not strictly later: ignored
        assert_eq!(h.len(), 2);
        assert_eq!(h.query(-5.0, 12.0, 7.0), 1.0); // before the start
        assert_relative_eq!(h.query(5.0, 12.0, 7.0), 2.0); // interpolated
        assert_relative_eq!(h.query(11.0, 12.0, 7.0), 5.0); // towards the trial state
        assert_eq!(h.query(11.0, 10.0, 7.0), 7.0); // t <= t_last
        h.truncate_after(5.0);
        assert_eq!(h.len(), 1);
    }

    #[test]
    fn cursor_walk_equals_fresh_search() {
        let mut h = SailHistory::new(0.0, 0.0, 64);
        for k in 1..50 {
            let t = k as f64 * 0.7;
            h.push(t, (t * 0.3).sin());
        }
        let mut cursor = h.len();
        for i in 0..200 {
            let tq = 40.0 - i as f64 * 0.23;
            assert_eq!(
                h.query_from(&mut cursor, tq, 40.0, 0.1),
                h.query(tq, 40.0, 0.1)
            );
        }
    }

    #[test]
    fn detachment_point_check_value_c2() {
        // docs/model.md C2: beta = -0.244978663, x2 = -27.534537 m.
        let v = flipper();
        let s = c2_state();
        assert_relative_eq!(-s.v.atan2(s.u), -0.244978663, max_relative = 1e-8);
        assert_relative_eq!(detachment_point(&v, &s), -27.534537, max_relative = 1e-7);
        // Small drift: detachment at the aft perpendicular.
        assert_eq!(
            detachment_point(
                &v,
                &State {
                    u: 2.0,
                    v: 0.1,
                    ..State::default()
                }
            ),
            v.data.xap
        );
    }

    #[test]
    fn check_value_c2_vortex_part() {
        // History {(0, vFW of this state)}: every delayed value equals vFW = 0.6299.
        let v = flipper();
        let s = c2_state();
        let vfw = sail_lateral_velocity(&v, &s);
        assert_relative_eq!(vfw, 0.5 + 10.825 * 0.012, max_relative = 1e-15);
        let h = SailHistory::new(0.0, vfw, 1);
        let f = vortex(
            &v,
            &s,
            0.0,
            &h,
            v.data.vortex.cl,
            VortexHeaveSign::Consistent,
        );
        let want = [
            0.0,
            26021.00255,
            99003.25121,
            26021.00255,
            460699.0425,
            -309012.0041,
        ];
        for i in 0..6 {
            assert_relative_eq!(f[i], want[i], max_relative = 1e-9, epsilon = 1e-9);
        }
        let lit = vortex(&v, &s, 0.0, &h, v.data.vortex.cl, VortexHeaveSign::Literal);
        assert_relative_eq!(lit[2], -want[2], max_relative = 1e-9);
    }

    #[test]
    fn check_value_c3_vortex_part() {
        // History {(0, 0), (10, 0.3)}, t = 12 s.
        let v = flipper();
        let s = c2_state();
        let mut h = SailHistory::new(0.0, 0.0, 2);
        h.push(10.0, 0.3);
        let f = vortex(
            &v,
            &s,
            12.0,
            &h,
            v.data.vortex.cl,
            VortexHeaveSign::Consistent,
        );
        let want = [
            0.0,
            3444.23645,
            27116.58267,
            3444.23645,
            -118991.4066,
            7519.514091,
        ];
        for i in 0..6 {
            assert_relative_eq!(f[i], want[i], max_relative = 1e-8, epsilon = 1e-9);
        }
    }

    #[test]
    fn by_hand_uniform_delay_free_integral() {
        // With a constant history V and r = q = 0, x2 = xap: I_w = w V (x1 - xap),
        // so Y_V = -rho/2 Cl w V (x1 - xap) and N_V = -rho/2 Cl w V (x1^2 - xap^2)/2.
        let v = flipper();
        let s = State {
            u: 2.0,
            v: 0.05,
            w: 0.1,
            ..State::default()
        };
        let vfw = sail_lateral_velocity(&v, &s);
        let h = SailHistory::new(0.0, vfw, 1);
        let f = vortex(&v, &s, 0.0, &h, 20.0, VortexHeaveSign::Consistent);
        let (x1, xap) = (10.825, -33.978);
        let c = 0.5 * 1025.0 * 20.0;
        assert_relative_eq!(f[1], -c * 0.1 * vfw * (x1 - xap), max_relative = 1e-12);
        assert_relative_eq!(
            f[5],
            -c * 0.1 * vfw * (x1 * x1 - xap * xap) / 2.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(f[3], -1.0 * -f[1], max_relative = 1e-12); // K_V = -z1 Y_V, z1 = -1
        assert_relative_eq!(f[2], c * 0.05 * vfw * (x1 - xap), max_relative = 1e-12);
    }

    #[test]
    fn zero_lift_and_zero_ki_contribute_nothing() {
        let v = flipper();
        let s = c2_state();
        let h = SailHistory::new(0.0, 0.3, 1);
        assert_eq!(
            vortex(&v, &s, 0.0, &h, 0.0, VortexHeaveSign::Consistent),
            Wrench::zeros()
        );
    }
}
