//! The linearised model: the full non-linear model of docs/model.md differentiated numerically
//! about neutral level flight at one speed, its modes, and the critical speed of the vertical
//! plane. The autopilot's `auto` gains are designed on it ([`crate::autopilot`]).
//!
//! # Method
//! The operating point is the neutral trim of [`neutral_level_flight`] (zero bow-plane angle):
//! u = U, w, theta, phi, delta_s and n of the trim, v = p = q = r = psi = 0. The states are
//! x = [u v w p q r phi theta psi z0] ([`STATES`]; x0 and y0 do not feed back) and the inputs
//! [delta_r delta_s delta_b n] ([`INPUTS`]) as deviations from the trim. The plane and shaft lags
//! are dropped: the inputs are the plane angles and the shaft speed themselves (per-plane angles by
//! the mixing of docs/model.md Sec. 9.1), so a design on this model must leave the actuators a
//! bandwidth margin. The sail-velocity delay is treated quasi-steadily: the delayed value is
//! taken equal to the present one (a history holding the evaluated state's own vFW).
//!
//! A = df/dx and B = df/du by central differences with steps h_j = 1e-6 max(|x_j|, s_j), s_j
//! the scale of the state (U for velocities, U/L for rates, 1 rad for angles, L for depth,
//! 1 rad for planes, the trim rpm for n); truncation error O(h^2). The vertical-plane modes are
//! the eigenvalues of the block [u w q theta], the horizontal-plane modes those of [v p r phi]
//! (the couplings between the two blocks vanish at zero heel and are small at the trim heel; psi
//! and z0 are pure integrators, eigenvalue 0, and are left out of the blocks).

mod lqr;
mod modes;

pub use lqr::{LqrError, lqr};
pub use modes::{Mode, Plane, critical_speed, modes};

use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use crate::physics::dynamics::{Commands, Model, ModelOptions};
use crate::physics::forces::planes::unmix;
use crate::physics::state::{State, StateVector, idx};
use crate::physics::trim::{NeutralTrim, TrimError, neutral_level_flight};
use crate::physics::vessel::Vessel;

/// Number of linear states.
pub const NX: usize = 10;
/// Number of inputs.
pub const NU: usize = 4;
/// State names, with units.
pub const STATES: [&str; NX] = [
    "u_mps",
    "v_mps",
    "w_mps",
    "p_radps",
    "q_radps",
    "r_radps",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "z0_m",
];
/// Input names, with units.
pub const INPUTS: [&str; NU] = ["dr_rad", "ds_rad", "db_rad", "n_rpm"];

/// Index of each linear state in the full 18-state vector.
const FULL: [usize; NX] = [
    idx::U,
    idx::V,
    idx::W,
    idx::P,
    idx::Q,
    idx::R,
    idx::PHI,
    idx::THETA,
    idx::PSI,
    idx::Z0,
];

/// Indices of the vertical-plane block [u w q theta] and the horizontal-plane block [v p r phi].
pub const VERTICAL: [usize; 4] = [0, 2, 4, 7];
pub const HORIZONTAL: [usize; 4] = [1, 3, 5, 6];

/// The linearised model at one speed.
#[derive(Debug, Clone, Serialize)]
pub struct Linearisation {
    /// Speed [m/s].
    pub speed_mps: f64,
    /// Depth of the operating point [m] (the model does not depend on it).
    pub depth_m: f64,
    /// The operating point.
    pub trim: NeutralTrim,
    /// State matrix A (NX x NX), row-major.
    #[serde(serialize_with = "rows")]
    pub a: SMatrix<f64, NX, NX>,
    /// Input matrix B (NX x NU), row-major.
    #[serde(serialize_with = "rows")]
    pub b: SMatrix<f64, NX, NU>,
}

fn rows<S: serde::Serializer, const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
    s: S,
) -> Result<S::Ok, S::Error> {
    let v: Vec<Vec<f64>> = (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect();
    v.serialize(s)
}

/// The operating point as a full state and commands, with the deviations `dx`, `du` added.
struct Point<'v> {
    vessel: &'v Vessel,
    options: ModelOptions,
    x0: SVector<f64, NX>,
    trim: NeutralTrim,
    depth: f64,
}

impl Point<'_> {
    /// f(x, u): the derivatives of the linear states.
    fn f(&self, dx: &SVector<f64, NX>, du: &SVector<f64, NU>) -> SVector<f64, NX> {
        let config = self.vessel.data.control_surfaces.stern_configuration;
        let mut y = StateVector::zeros();
        for (i, &k) in FULL.iter().enumerate() {
            y[k] = self.x0[i] + dx[i];
        }
        let planes = unmix(config, du[0], self.trim.ds_rad + du[1]);
        for (i, d) in planes.iter().enumerate() {
            y[idx::DELTA1 + i] = *d;
        }
        y[idx::DELTA_B] = self.trim.bow_rad + du[2];
        y[idx::N] = self.trim.rpm + du[3];
        let s = State::from_vector(&y);
        let commands = Commands {
            delta: s.delta,
            delta_b: s.delta_b,
            n: s.n,
            ..Commands::default()
        };
        // Model::new seeds the sail history with the state's own vFW: quasi-steady delay.
        let model = Model::new(self.vessel, self.options, commands, &y);
        let dy = model.derivative(0.0, &y);
        SVector::<f64, NX>::from_fn(|i, _| dy[FULL[i]])
    }
}

/// Linearises the model of `vessel` about neutral level flight at `speed_mps` (see the module
/// docs), with central-difference steps `rel` times the state and input scales (1e-6 by default).
pub fn linearise(
    vessel: &Vessel,
    speed_mps: f64,
    depth_m: f64,
    options: ModelOptions,
    rel: f64,
) -> Result<Linearisation, TrimError> {
    let trim = neutral_level_flight(vessel, speed_mps, 0.0, options)?;
    let mut x0 = SVector::<f64, NX>::zeros();
    x0[0] = speed_mps;
    x0[2] = trim.w_mps;
    x0[6] = trim.phi_rad;
    x0[7] = trim.theta_rad;
    x0[9] = depth_m;
    let point = Point {
        vessel,
        options,
        x0,
        trim,
        depth: depth_m,
    };
    let l = vessel.length();
    let u = speed_mps;
    let sx = [u, u, u, u / l, u / l, u / l, 1.0, 1.0, 1.0, l];
    let su = [1.0, 1.0, 1.0, trim.rpm.abs().max(1.0)];
    let zu = SVector::<f64, NU>::zeros();
    let zx = SVector::<f64, NX>::zeros();
    let mut a = SMatrix::<f64, NX, NX>::zeros();
    for j in 0..NX {
        let h = rel * x0[j].abs().max(sx[j]);
        let mut e = zx;
        e[j] = h;
        let col = (point.f(&e, &zu) - point.f(&(-e), &zu)) / (2.0 * h);
        a.set_column(j, &col);
    }
    let mut b = SMatrix::<f64, NX, NU>::zeros();
    for j in 0..NU {
        let h = rel * su[j];
        let mut e = zu;
        e[j] = h;
        let col = (point.f(&zx, &e) - point.f(&zx, &(-e))) / (2.0 * h);
        b.set_column(j, &col);
    }
    Ok(Linearisation {
        speed_mps,
        depth_m: point.depth,
        trim,
        a,
        b,
    })
}

impl Linearisation {
    /// The derivative of the linear model, A dx + B du.
    pub fn derivative(&self, dx: &SVector<f64, NX>, du: &SVector<f64, NU>) -> SVector<f64, NX> {
        self.a * dx + self.b * du
    }
}

#[cfg(test)]
mod tests;
