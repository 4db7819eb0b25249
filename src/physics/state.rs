//! The 18 states of docs/model.md Sec. 1.4 (thesis Sec. 5.6) and their mapping to the flat vector the
//! integrator advances. The mapping is written here and nowhere else.

use nalgebra::SVector;

/// Number of states of the Thune model (the plant).
pub const N_STATES: usize = 18;

/// Largest number of extra continuous states a run may add after the plant's 18 (states of force
/// contributions such as a ballast model, and of control laws such as a PID integrator).
pub const N_EXTRA_MAX: usize = 14;

/// Length of the integrated vector of a run with extra states: the plant's 18 states, then the
/// extra states, padded with unused slots (zero derivative, left out of the error norm).
pub const N_EXTENDED: usize = N_STATES + N_EXTRA_MAX;

/// The flat state vector [u v w p q r phi theta psi x0 y0 z0 d1 d2 d3 d4 db n].
pub type StateVector = SVector<f64, N_STATES>;

/// Index of each state in [`StateVector`].
pub mod idx {
    pub const U: usize = 0;
    pub const V: usize = 1;
    pub const W: usize = 2;
    pub const P: usize = 3;
    pub const Q: usize = 4;
    pub const R: usize = 5;
    pub const PHI: usize = 6;
    pub const THETA: usize = 7;
    pub const PSI: usize = 8;
    pub const X0: usize = 9;
    pub const Y0: usize = 10;
    pub const Z0: usize = 11;
    /// First stern plane; the four stern planes are `DELTA1..DELTA1 + 4`.
    pub const DELTA1: usize = 12;
    pub const DELTA_B: usize = 16;
    pub const N: usize = 17;
}

/// The state as named quantities (SI; n in rpm).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Surge, sway, heave velocity u, v, w [m/s] (body frame).
    pub u: f64,
    pub v: f64,
    pub w: f64,
    /// Roll, pitch, yaw rate p, q, r [rad/s].
    pub p: f64,
    pub q: f64,
    pub r: f64,
    /// Euler angles phi (roll), theta (pitch), psi (heading, not wrapped) [rad].
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
    /// Earth position x0 (along the initial course), y0 (to starboard), z0 (depth) [m].
    pub x0: f64,
    pub y0: f64,
    pub z0: f64,
    /// Stern-plane deflections delta1..delta4 [rad].
    pub delta: [f64; 4],
    /// Bow-plane deflection delta_b [rad].
    pub delta_b: f64,
    /// Propeller speed n [rpm].
    pub n: f64,
}

impl State {
    /// Reads the named state from the first 18 entries of a flat vector (the plant's states; a
    /// run with extra states integrates a longer vector whose tail this does not read).
    #[inline]
    pub fn from_vector<const N: usize>(y: &SVector<f64, N>) -> State {
        const { assert!(N >= N_STATES) };
        State {
            u: y[0],
            v: y[1],
            w: y[2],
            p: y[3],
            q: y[4],
            r: y[5],
            phi: y[6],
            theta: y[7],
            psi: y[8],
            x0: y[9],
            y0: y[10],
            z0: y[11],
            delta: [y[12], y[13], y[14], y[15]],
            delta_b: y[16],
            n: y[17],
        }
    }

    /// Writes the named state into a flat vector.
    pub fn to_vector(&self) -> StateVector {
        let mut y = StateVector::zeros();
        y[0] = self.u;
        y[1] = self.v;
        y[2] = self.w;
        y[3] = self.p;
        y[4] = self.q;
        y[5] = self.r;
        y[6] = self.phi;
        y[7] = self.theta;
        y[8] = self.psi;
        y[9] = self.x0;
        y[10] = self.y0;
        y[11] = self.z0;
        for (i, d) in self.delta.iter().enumerate() {
            y[idx::DELTA1 + i] = *d;
        }
        y[16] = self.delta_b;
        y[17] = self.n;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_round_trip_keeps_every_state_in_its_slot() {
        let y = StateVector::from_fn(|i, _| i as f64 + 0.5);
        let s = State::from_vector(&y);
        assert_eq!(s.u, 0.5);
        assert_eq!(s.z0, idx::Z0 as f64 + 0.5);
        assert_eq!(s.delta[3], 15.5);
        assert_eq!(s.delta_b, idx::DELTA_B as f64 + 0.5);
        assert_eq!(s.n, idx::N as f64 + 0.5);
        assert_eq!(s.to_vector(), y);
    }
}
