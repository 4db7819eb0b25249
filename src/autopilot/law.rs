//! The autopilot as a continuous control law ([`ControlLaw`]) evaluated inside the right-hand
//! side, and [`Steered`]: a manoeuvre's control with the autopilot on the modes it leaves free.
//!
//! # Depth and pitch
//! The ordered depth is approached along a reference z_ref(t): a trapezoidal depth-rate profile
//! from the start depth with the largest rate U sin(pitch_max - |theta_trim| - 2 deg) and a
//! 30 s ramp to it, so that the reference pitch theta_ref = theta_trim + asin(-z_ref'/U) stays
//! within the pitch limit. Stern and bow planes follow the state feedback
//! [delta_s, delta_b] = datum - K [w_e - w_trim cos(phi_trim), theta', theta - theta_ref,
//! z0 - z_ref, xi_z] with xi_z' = clamp(z0 - z_ref, +-2 m) (integral action; frozen while both
//! depth modes saturate: anti-windup by conditional integration). The depth error orders pitch
//! as well: theta_ref gains clamp(PITCH_PER_DEPTH (z0 - z_ref) + PITCH_PER_DEPTH_INTEGRAL xi_z,
//! +-PITCH_FROM_DEPTH_MAX), bow up when too deep, so that the stern planes (whose row keeps only
//! its pitch terms, [`super::design`]) take part in the depth keeping when the bow planes run
//! out of travel (at low speed, in a tight turn).
//!
//! The feedback acts on the Euler-angle rates theta' = q cos(phi) - r sin(phi) and
//! psi' = (q sin(phi) + r cos(phi))/cos(theta) (docs/model.md Sec. 11) and on the velocities in
//! the body's cross plane, w_e = w cos(phi) + v sin(phi) (vertical) and
//! v_e = v cos(phi) - w sin(phi) (horizontal), not on q, r, w, v: in a heeled steady turn
//! q = psi' sin(phi) cos(theta) and w = -v tan(phi) carry the turn itself, which is no pitching
//! and no sinking (fed back as such, they drove the stern planes to dive a sinking boat). In
//! level flight, where the gains are designed, both sets are equal.
//!
//! # Heading
//! The ordered heading is approached along psi_ref(t): a trapezoidal yaw-rate profile with the
//! largest rate U/(3 L) and a 20 s ramp to it, turning the shorter way. The rudder follows
//! delta_r = datum - K [v, p, r - r_ref, phi - phi_trim, psi - psi_ref, xi_psi] with
//! xi_psi' = clamp(psi - psi_ref, +-5 deg), frozen while the rudder saturates.
//!
//! # Modes, mixing and priority
//! The autopilots command the mixed modes delta_r, delta_s (docs/model.md Sec. 9.1) and delta_b;
//! the per-plane commands follow from the mixing. The manoeuvre's own modes keep priority: on the
//! x stern a plane carries delta_r + delta_s or delta_r - delta_s, so an autopilot mode is
//! clamped to what the manoeuvre's mode leaves of delta_max (|delta_r| + |delta_s| <= delta_max);
//! unless `depth_reserve_deg` (default 0) is set: the depth mode then always keeps that much,
//! and when it uses more than the manoeuvre's rudder leaves, the rudder gives way by as much.
//! (At 16 kn and 35 deg rudder the bow planes alone cannot stop the sinking while the boat
//! loses half its speed: with the strict rule the depth error reaches about 7 m, with a 7 deg
//! reserve 2.6 m; campaigns/nightly.yaml sets 7 deg.) Between two autopilot modes, depth (delta_s) comes
//! before heading (delta_r). The rudder is
//! also clamped at `rudder_max_deg`, every plane at delta_max. On the + stern the modes use
//! separate planes and are clamped independently.
//!
//! A mode *saturates* (the `ap_saturated` channel, the `plane_saturation_pct` metric) when the
//! autopilot's command for it is clipped at the plane's travel (delta_max, or `rudder_max_deg`
//! for the rudder); clipping to the share the manoeuvre's own mode leaves is the priority rule at
//! work, not a saturation of the autopilot. The depth integral stops (anti-windup) only when both
//! depth modes are clipped.

use crate::physics::contribution::{ControlLaw, ExtraState};
use crate::physics::dynamics::Commands;
use crate::physics::forces::planes::{mix, unmix};
use crate::physics::simulate::Control;
use crate::physics::state::State;
use crate::physics::vessel::SternConfiguration;

use super::design::Gains;

/// A trapezoidal rate profile from `from` to `to` starting at t = 0: (value, rate) at t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Profile {
    from: f64,
    to: f64,
    rate_max: f64,
    accel: f64,
}

impl Profile {
    /// A profile with largest rate `rate_max` reached in `ramp_s`.
    pub fn new(from: f64, to: f64, rate_max: f64, ramp_s: f64) -> Profile {
        Profile {
            from,
            to,
            rate_max,
            accel: rate_max / ramp_s,
        }
    }

    /// The reference value and rate at time `t`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let d = self.to - self.from;
        let dist = d.abs();
        if dist == 0.0 || t <= 0.0 {
            return (self.from, 0.0);
        }
        let sign = d.signum();
        let (a, vmax) = (self.accel, self.rate_max);
        // triangular when the distance is too short to reach the largest rate
        let (v_peak, t_acc) = if dist < vmax * vmax / a {
            let v = (dist * a).sqrt();
            (v, v / a)
        } else {
            (vmax, vmax / a)
        };
        let d_acc = 0.5 * a * t_acc * t_acc;
        let t_cruise = (dist - 2.0 * d_acc) / v_peak;
        let t_end = 2.0 * t_acc + t_cruise;
        let (x, v) = if t < t_acc {
            (0.5 * a * t * t, a * t)
        } else if t < t_acc + t_cruise {
            (d_acc + v_peak * (t - t_acc), v_peak)
        } else if t < t_end {
            let tr = t_end - t;
            (dist - 0.5 * a * tr * tr, a * tr)
        } else {
            (dist, 0.0)
        };
        (self.from + sign * x, sign * v)
    }
}

/// The modes of the stern and bow planes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Modes {
    pub rudder: bool,
    pub stern: bool,
    pub bow: bool,
}

impl Modes {
    /// All three modes (a kind that drives none itself).
    pub const ALL: Modes = Modes {
        rudder: true,
        stern: true,
        bow: true,
    };
    /// The depth modes delta_s and delta_b (a kind that drives the rudder).
    pub const DEPTH: Modes = Modes {
        rudder: false,
        stern: true,
        bow: true,
    };
}

/// The depth loop's reference and trim.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthLoop {
    pub profile: Profile,
    pub ordered_m: f64,
    pub w_trim: f64,
    pub theta_trim: f64,
    /// The trim heel [rad] (the propeller torque's), for the vertical velocity at trim.
    pub phi_trim: f64,
    /// The datum of delta_s and delta_b the feedback adds to [rad].
    pub ds_datum: f64,
    pub db_datum: f64,
}

/// The heading loop's reference and trim.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingLoop {
    pub profile: Profile,
    pub ordered_rad: f64,
    pub phi_trim: f64,
    /// The datum of delta_r the feedback adds to [rad].
    pub dr_datum: f64,
}

/// The autopilot law.
#[derive(Debug, Clone)]
pub struct Autopilot {
    pub config: SternConfiguration,
    pub delta_max: f64,
    pub rudder_max: f64,
    /// On the x stern, the travel delta_s keeps against the manoeuvre's rudder [rad].
    pub depth_reserve: f64,
    pub speed: f64,
    pub gains: Gains,
    pub depth: Option<DepthLoop>,
    pub heading: Option<HeadingLoop>,
    /// The modes the manoeuvre drives itself (they keep priority).
    pub manoeuvre_modes: Modes,
    /// When the references start [s]: 0, or the time an event switched the autopilot on
    /// ([`Autopilot::arm`]).
    pub armed_at: f64,
    states: Vec<ExtraState>,
    channels: Vec<String>,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The pitch the depth error adds to the reference pitch (bow up when too deep): per metre of
/// depth error [rad/m], per metre-second of its integral [rad/(m s)], and at most [rad].
pub const PITCH_PER_DEPTH: f64 = 0.8 * DEG;
pub const PITCH_PER_DEPTH_INTEGRAL: f64 = 0.03 * DEG;
pub const PITCH_FROM_DEPTH_MAX: f64 = 4.0 * DEG;

/// The channels the autopilot traces (after the contributions').
pub const CHANNELS: [&str; 6] = [
    "ap_ds_deg",
    "ap_db_deg",
    "ap_dr_deg",
    "ap_saturated",
    "ap_depth_ref_m",
    "ap_heading_ref_deg",
];

/// Index of `ap_saturated` in [`CHANNELS`].
pub const SATURATED: usize = 3;

/// What the law commands at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Output {
    dr: f64,
    ds: f64,
    db: f64,
    saturated: bool,
    depth_saturated: bool,
    depth_windup: bool,
    rudder_saturated: bool,
    z_ref: f64,
    psi_ref: f64,
    e_z: f64,
    e_psi: f64,
}

impl Autopilot {
    /// An autopilot with these loops; `manoeuvre_modes` are the modes the manoeuvre drives.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        config: SternConfiguration,
        delta_max: f64,
        rudder_max: f64,
        depth_reserve: f64,
        speed: f64,
        gains: Gains,
        depth: Option<DepthLoop>,
        heading: Option<HeadingLoop>,
        manoeuvre_modes: Modes,
    ) -> Autopilot {
        let mut states = Vec::new();
        if depth.is_some() {
            states.push(ExtraState {
                name: "ap_depth_integral_m_s".into(),
                atol: 1e-3,
            });
        }
        if heading.is_some() {
            states.push(ExtraState {
                name: "ap_heading_integral_rad_s".into(),
                atol: 1e-5,
            });
        }
        Autopilot {
            config,
            delta_max,
            rudder_max,
            depth_reserve,
            speed,
            gains,
            depth,
            heading,
            manoeuvre_modes,
            armed_at: 0.0,
            states,
            channels: CHANNELS.iter().map(|c| c.to_string()).collect(),
        }
    }

    /// The modes the autopilot drives.
    pub fn modes(&self) -> Modes {
        Modes {
            rudder: self.heading.is_some(),
            stern: self.depth.is_some(),
            bow: self.depth.is_some(),
        }
    }

    /// Switches the autopilot on at `t` in state `s` (a casualty event's `control`): the
    /// references start there, from the present depth and heading; a `hold` order holds the
    /// depth or heading of that moment (`hold_depth`, `hold_heading`), an ordered value is
    /// approached from it (a heading the shorter way). Its integrators are its own states,
    /// which stay at 0 until it is on.
    pub fn arm(&mut self, t: f64, s: &State, hold_depth: bool, hold_heading: bool) {
        self.armed_at = t;
        if let Some(d) = &mut self.depth {
            if hold_depth {
                d.ordered_m = s.z0;
            }
            d.profile.from = s.z0;
            d.profile.to = d.ordered_m;
        }
        if let Some(h) = &mut self.heading {
            if hold_heading {
                h.ordered_rad = s.psi;
            } else {
                h.ordered_rad = s.psi + super::wrap_pi(h.ordered_rad - s.psi);
            }
            h.profile.from = s.psi;
            h.profile.to = h.ordered_rad;
        }
    }

    fn output(&self, t: f64, s: &State, x: &[f64], c: &Commands) -> Output {
        let (dr_m, ds_m) = mix(self.config, &c.delta);
        // the planes' present mixed angles, for the actuator terms of the feedback
        let (dr_now, ds_now) = mix(self.config, &s.delta);
        let mut o = Output {
            dr: dr_m,
            ds: ds_m,
            db: c.delta_b,
            ..Output::default()
        };
        let cross = self.config == SternConfiguration::Cross;
        // The feedback acts on the earth-referenced rates: in a heeled turn the body rates q
        // and w carry the turn itself (q = psi' sin(phi) cos(theta) when theta' = 0), which
        // is no pitching and no sinking; theta', psi' and the vertical and horizontal
        // velocities in the body's cross plane equal q, r, w and v in level flight, where the
        // gains are designed (docs/model.md Sec. 11 for the Euler-angle rates).
        let (sphi, cphi) = s.phi.sin_cos();
        let theta_dot = s.q * cphi - s.r * sphi;
        let psi_dot = (s.q * sphi + s.r * cphi) / s.theta.cos();
        let w_vertical = s.w * cphi + s.v * sphi;
        let v_horizontal = s.v * cphi - s.w * sphi;
        let mut k = 0;
        if let Some(d) = &self.depth {
            let (z_ref, zdot_ref) = d.profile.at(t - self.armed_at);
            let u = self.speed.max(0.1);
            // the depth error orders pitch too (bow up when too deep), so that the stern planes
            // take part in depth keeping when the bow planes run out of travel
            let e_z = s.z0 - z_ref;
            let lift = (PITCH_PER_DEPTH * e_z + PITCH_PER_DEPTH_INTEGRAL * x[k])
                .clamp(-PITCH_FROM_DEPTH_MAX, PITCH_FROM_DEPTH_MAX);
            let theta_ref = d.theta_trim + (-zdot_ref / u).clamp(-1.0, 1.0).asin() + lift;
            let e = [
                w_vertical - d.w_trim * d.phi_trim.cos(),
                theta_dot,
                s.theta - theta_ref,
                s.z0 - z_ref,
                x[k],
                ds_now - d.ds_datum,
                s.delta_b - d.db_datum,
            ];
            let dot = |g: &[f64; 7]| g.iter().zip(&e).map(|(a, b)| a * b).sum::<f64>();
            let ds_want = d.ds_datum - dot(&self.gains.stern);
            let db_want = d.db_datum - dot(&self.gains.bow);
            let ds_lim = if cross && self.manoeuvre_modes.rudder {
                (self.delta_max - dr_m.abs()).max(self.depth_reserve)
            } else {
                self.delta_max
            };
            o.ds = ds_want.clamp(-ds_lim, ds_lim);
            if cross && self.manoeuvre_modes.rudder && o.dr.abs() + o.ds.abs() > self.delta_max {
                o.dr = o.dr.signum() * (self.delta_max - o.ds.abs());
            }
            o.db = db_want.clamp(-self.delta_max, self.delta_max);
            // at the plane travel (the share left to the manoeuvre's own mode is not a limit
            // of the autopilot's: see the module docs)
            let stern_at_travel = o.ds != ds_want && ds_lim >= self.delta_max;
            let bow_at_travel = o.db != db_want;
            o.depth_saturated = stern_at_travel || bow_at_travel;
            // the integral keeps working while either plane mode still has authority
            o.depth_windup = bow_at_travel && (o.ds != ds_want);
            o.z_ref = z_ref;
            o.e_z = s.z0 - z_ref;
            k += 1;
        }
        if let Some(h) = &self.heading {
            let (psi_ref, r_ref) = h.profile.at(t - self.armed_at);
            let e = [
                v_horizontal,
                s.p,
                psi_dot - r_ref,
                s.phi - h.phi_trim,
                s.psi - psi_ref,
                x[k],
                dr_now - h.dr_datum,
            ];
            let g = &self.gains.rudder;
            let dr_want = h.dr_datum - g.iter().zip(&e).map(|(a, b)| a * b).sum::<f64>();
            let taken = if cross { o.ds.abs() } else { 0.0 };
            let dr_lim = self.rudder_max.min((self.delta_max - taken).max(0.0));
            o.dr = dr_want.clamp(-dr_lim, dr_lim);
            o.rudder_saturated = o.dr != dr_want;
            o.psi_ref = psi_ref;
            o.e_psi = s.psi - psi_ref;
        }
        o.saturated = o.depth_saturated || o.rudder_saturated;
        o
    }
}

impl ControlLaw for Autopilot {
    fn states(&self) -> &[ExtraState] {
        &self.states
    }

    fn commands(&self, t: f64, s: &State, x: &[f64], c: &mut Commands, dx: &mut [f64]) {
        let o = self.output(t, s, x, c);
        c.delta = unmix(self.config, o.dr, o.ds);
        c.delta_b = o.db;
        let mut k = 0;
        if self.depth.is_some() {
            dx[k] = if o.depth_windup {
                0.0
            } else {
                o.e_z.clamp(-2.0, 2.0)
            };
            k += 1;
        }
        if self.heading.is_some() {
            let lim = 5f64.to_radians();
            dx[k] = if o.rudder_saturated {
                0.0
            } else {
                o.e_psi.clamp(-lim, lim)
            };
        }
    }

    fn channels(&self) -> &[String] {
        &self.channels
    }

    fn channel_values(&self, t: f64, s: &State, x: &[f64], c: &Commands, out: &mut [f64]) {
        let o = self.output(t, s, x, c);
        out[0] = o.ds.to_degrees();
        out[1] = o.db.to_degrees();
        out[2] = o.dr.to_degrees();
        out[SATURATED] = if o.saturated { 1.0 } else { 0.0 };
        out[4] = o.z_ref;
        out[5] = o.psi_ref.to_degrees();
    }
}

/// A manoeuvre's control with the autopilot on the modes it leaves free.
pub struct Steered {
    pub inner: Box<dyn Control + Send>,
    pub law: Autopilot,
}

impl Control for Steered {
    fn commands(&self) -> Commands {
        self.inner.commands()
    }
    fn next_switch(&self, t: f64) -> Option<f64> {
        self.inner.next_switch(t)
    }
    fn on_switch(&mut self, t: f64, state: &State) {
        self.inner.on_switch(t, state)
    }
    fn event(&self, t: f64, state: &State) -> Option<f64> {
        self.inner.event(t, state)
    }
    fn on_event(&mut self, t: f64, state: &State) {
        self.inner.on_event(t, state)
    }
    fn law(&self) -> Option<&dyn ControlLaw> {
        Some(&self.law)
    }
    fn drives_ballast(&self) -> bool {
        self.inner.drives_ballast()
    }
    fn fired_events(&self) -> Vec<crate::physics::simulate::FiredEvent> {
        self.inner.fired_events()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The x-stern depth reserve of the tests [rad].
    const RESERVE: f64 = 7.0 * DEG;

    /// A depth autopilot with unit-free test gains on an x stern; the manoeuvre drives the rudder.
    fn depth_pilot(stern: [f64; 7], bow: [f64; 7]) -> Autopilot {
        let gains = Gains {
            method: "explicit",
            design_speed_mps: None,
            stern,
            bow,
            rudder: [0.0; 7],
            weights: None,
        };
        let depth = DepthLoop {
            profile: Profile::new(150.0, 150.0, 0.1, 30.0),
            ordered_m: 150.0,
            w_trim: 0.0,
            theta_trim: 0.0,
            phi_trim: 0.0,
            ds_datum: 0.0,
            db_datum: 0.0,
        };
        Autopilot::new(
            SternConfiguration::Cross,
            35f64.to_radians(),
            35f64.to_radians(),
            RESERVE,
            4.0,
            gains,
            Some(depth),
            None,
            Modes {
                rudder: true,
                stern: false,
                bow: false,
            },
        )
    }

    fn level(z0: f64) -> State {
        State {
            u: 4.0,
            z0,
            ..State::default()
        }
    }

    /// In a steady heeled turn (theta' = 0, no sinking) the body rates q = psi' sin(phi) and
    /// w = -v tan(phi) are the turn, not pitching or heave: the feedback sees none of them.
    #[test]
    fn a_steady_heeled_turn_is_no_pitch_rate_and_no_heave() {
        let ap = depth_pilot([1.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 7]);
        let phi = -10f64.to_radians();
        let psi_dot = -3.5f64.to_radians();
        let v = 0.85;
        let s = State {
            phi,
            q: psi_dot * phi.sin(),
            r: psi_dot * phi.cos(),
            v,
            w: -v * phi.tan(),
            ..level(150.0)
        };
        assert!(s.q.abs() > 0.01 && s.w.abs() > 0.1);
        let o = ap.output(0.0, &s, &[0.0], &Commands::default());
        assert!(o.ds.abs() < 1e-15, "stern {}", o.ds);
        // a real pitch rate is still fed back
        let pitching = State {
            q: 0.01,
            ..level(150.0)
        };
        let o = ap.output(0.0, &pitching, &[0.0], &Commands::default());
        assert!((o.ds + 0.1).abs() < 1e-12, "stern {}", o.ds);
    }

    /// Too deep, the reference pitch rises by PITCH_PER_DEPTH per metre (and its integral),
    /// at most PITCH_FROM_DEPTH_MAX: the stern planes' pitch loop joins the depth keeping.
    #[test]
    fn the_depth_error_orders_bow_up_pitch_within_its_limit() {
        // delta_s = -k_theta (theta - theta_ref): with k_theta = 1, delta_s = theta_ref
        let ap = depth_pilot([0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0], [0.0; 7]);
        let no_rudder = Commands::default();
        let o = ap.output(0.0, &level(152.0), &[0.0], &no_rudder);
        assert!((o.ds - 2.0 * PITCH_PER_DEPTH).abs() < 1e-12, "{}", o.ds);
        let o = ap.output(0.0, &level(152.0), &[10.0], &no_rudder);
        let want = 2.0 * PITCH_PER_DEPTH + 10.0 * PITCH_PER_DEPTH_INTEGRAL;
        assert!((o.ds - want).abs() < 1e-12, "{}", o.ds);
        let o = ap.output(0.0, &level(100.0), &[0.0], &no_rudder);
        assert!((o.ds + PITCH_FROM_DEPTH_MAX).abs() < 1e-12, "{}", o.ds);
    }

    /// On the x stern, full rudder leaves the depth mode its reserve (when one is set): the rudder gives way so
    /// that |delta_r| + |delta_s| stays at delta_max; within what the rudder leaves, it keeps
    /// its order.
    #[test]
    fn full_rudder_leaves_the_depth_reserve_on_the_x_stern() {
        let ap = depth_pilot([0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0], [0.0; 7]);
        let full = 35f64.to_radians();
        let rudder = |dr: f64| Commands {
            delta: unmix(SternConfiguration::Cross, dr, 0.0),
            ..Commands::default()
        };
        // wants delta_s = PITCH_FROM_DEPTH_MAX (4 deg) < reserve (5 deg)
        let o = ap.output(0.0, &level(100.0), &[0.0], &rudder(full));
        assert!((o.ds + PITCH_FROM_DEPTH_MAX).abs() < 1e-12);
        assert!(
            (o.dr - (full - PITCH_FROM_DEPTH_MAX)).abs() < 1e-12,
            "{}",
            o.dr
        );
        assert!(!o.depth_saturated);
        // a large order is clipped at the reserve, the rudder at delta_max - reserve
        let strong = depth_pilot([0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0], [0.0; 7]);
        let o = strong.output(0.0, &level(100.0), &[0.0], &rudder(-full));
        assert!((o.ds + RESERVE).abs() < 1e-12, "{}", o.ds);
        assert!((o.dr + (full - RESERVE)).abs() < 1e-12, "{}", o.dr);
        // without a reserve the rudder keeps priority in full
        let strict = Autopilot {
            depth_reserve: 0.0,
            ..strong.clone()
        };
        let o = strict.output(0.0, &level(100.0), &[0.0], &rudder(-full));
        assert_eq!((o.ds, o.dr), (0.0, -full));
        // with 20 deg of rudder, 15 deg are left and the rudder keeps its order
        let twenty = 20f64.to_radians();
        let o = strong.output(0.0, &level(100.0), &[0.0], &rudder(twenty));
        assert!((o.ds + 15f64.to_radians()).abs() < 1e-12, "{}", o.ds);
        assert!((o.dr - twenty).abs() < 1e-12, "{}", o.dr);
    }

    #[test]
    fn profile_is_continuous_rate_limited_and_reaches_its_target() {
        let p = Profile::new(150.0, 100.0, 0.5, 30.0);
        let mut prev = p.at(0.0);
        assert_eq!(prev, (150.0, 0.0));
        let mut t = 0.0;
        while t < 400.0 {
            t += 0.1;
            let (x, v) = p.at(t);
            assert!(v.abs() <= 0.5 + 1e-12 && v <= 0.0);
            assert!((x - prev.0).abs() <= 0.05 + 1e-9, "jump at {t}");
            prev = (x, v);
        }
        assert_eq!(p.at(400.0), (100.0, 0.0));
        // a short move is triangular and still ends at rest on the target
        let q = Profile::new(0.0, 1.0, 0.5, 30.0);
        assert!((q.at(1000.0).0 - 1.0).abs() < 1e-12);
        let peak = (0..1000)
            .map(|k| q.at(k as f64 * 0.1).1)
            .fold(0.0, f64::max);
        assert!(peak < 0.5 && (peak - (1.0f64 * 0.5 / 30.0).sqrt()).abs() < 1e-3);
    }
}
