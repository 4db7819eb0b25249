//! The 26 post-processed output channels of docs/model.md Sec. 12 (thesis Sec. 5.7), computed from the
//! state alone.

/// One output sample, SI units (angles in rad, rates in rad/s, n in rpm). Output writers convert
/// to the units of the CSV header (deg, deg/s) at the edge.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Sample {
    /// Time t [s].
    pub t: f64,
    /// Earth position [m].
    pub x0: f64,
    pub y0: f64,
    pub z0: f64,
    /// Euler angles [rad].
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
    /// Body velocities [m/s].
    pub u: f64,
    pub v: f64,
    pub w: f64,
    /// Body rates [rad/s].
    pub p: f64,
    pub q: f64,
    pub r: f64,
    /// Stern-plane deflections delta1..delta4 [rad].
    pub delta: [f64; 4],
    /// Bow-plane deflection [rad].
    pub delta_b: f64,
    /// Propeller speed [rpm].
    pub n: f64,
    /// Total speed V = sqrt(u^2 + v^2 + w^2) [m/s].
    pub speed: f64,
    /// Mixed rudder and stern-plane angles delta_r, delta_s [rad] (Eq 5.6-5.9).
    pub dr: f64,
    pub ds: f64,
    /// Drift angle beta = -atan2(v, max(u, 1e-9)) [rad].
    pub beta: f64,
    /// Advance ratio J [-].
    pub j: f64,
    /// Thrust T [N].
    pub thrust: f64,
    /// Torque Q [N m].
    pub torque: f64,
    /// The trace channels of the run's extra contributions, in the order of their names
    /// ([`Contribution::channels`](super::contribution::Contribution::channels)); unused slots 0.
    #[serde(skip)]
    pub extra: [f64; N_EXTRA_CHANNELS],
}

/// Largest number of extra trace channels a run may add after the 26 of docs/model.md Sec. 12.
pub const N_EXTRA_CHANNELS: usize = 16;

use super::forces::planes::mix;
use super::forces::propulsion::propeller_load;
use super::state::State;
use super::vessel::Vessel;
use nalgebra::SVector;

impl Sample {
    /// The output channels at time `t` for state `y` (docs/model.md Sec. 12; commands do not appear).
    /// `y` may carry extra states after the plant's 18; they do not enter (see
    /// [`Sample::extra`]).
    pub fn from_state<const N: usize>(vessel: &Vessel, t: f64, y: &SVector<f64, N>) -> Sample {
        let s = State::from_vector(y);
        let (dr, ds) = mix(vessel.data.control_surfaces.stern_configuration, &s.delta);
        let load = propeller_load(vessel, s.u, s.n);
        Sample {
            t,
            x0: s.x0,
            y0: s.y0,
            z0: s.z0,
            phi: s.phi,
            theta: s.theta,
            psi: s.psi,
            u: s.u,
            v: s.v,
            w: s.w,
            p: s.p,
            q: s.q,
            r: s.r,
            delta: s.delta,
            delta_b: s.delta_b,
            n: s.n,
            speed: (s.u * s.u + s.v * s.v + s.w * s.w).sqrt(),
            dr,
            ds,
            beta: -s.v.atan2(s.u.max(1e-9)),
            j: load.j,
            thrust: load.thrust,
            torque: load.torque,
            extra: [0.0; N_EXTRA_CHANNELS],
        }
    }
}
