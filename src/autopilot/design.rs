//! `gains: auto`: state-feedback gains by LQR on the linearised model at the case's speed
//! ([`crate::linear`]), with Bryson's rule for the weights (each state and input weighted by the
//! inverse square of its largest acceptable value, [`WEIGHTS`]).
//!
//! - Depth and pitch: states [w - w_trim, q, theta - theta_ref, z0 - z_ref, int (z0 - z_ref) dt,
//!   delta_s - datum, delta_b - datum], inputs the commands [delta_s_c, delta_b_c]: the block of
//!   rows and columns w, q, theta, z0 of A, the delta_s, delta_b columns of B, the integral of the
//!   depth error, and the plane lag delta' = (delta_c - delta)/T_r of docs/model.md Sec. 9.3
//!   (its rate limit is left out).
//! - Heading: states [v, p, r - r_ref, phi - phi_trim, psi - psi_ref, int (psi - psi_ref) dt,
//!   delta_r - datum], input [delta_r_c]: the block v, p, r, phi, psi, the heading-error integral
//!   and the rudder lag.
//!
//! The sail delay is treated quasi-steadily (see [`crate::linear`]). The stern-plane row keeps only
//! its pitch terms (w, q, theta, delta_s): the depth terms are the bow planes' (see [`design`]).

use nalgebra::DMatrix;
use serde::Serialize;

use crate::linear::{Linearisation, LqrError, lqr};

/// Largest acceptable values of Bryson's rule, SI (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights {
    /// Depth loop states: w [m/s], q [rad/s], theta [rad], z [m], int z [m s], delta_s,
    /// delta_b [rad]; then the commands delta_s_c, delta_b_c [rad].
    pub depth: [f64; 9],
    /// Heading loop states: v [m/s], p [rad/s], r [rad/s], phi [rad], psi [rad], int psi
    /// [rad s], delta_r [rad]; then the command delta_r_c [rad].
    pub heading: [f64; 8],
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The weights of `gains: auto`.
pub const WEIGHTS: Weights = Weights {
    depth: [
        0.5,
        0.5 * DEG,
        0.7 * DEG,
        0.2,
        10.0,
        20.0 * DEG,
        30.0 * DEG,
        15.0 * DEG,
        25.0 * DEG,
    ],
    heading: [
        1.0,
        2.0 * DEG,
        0.3 * DEG,
        10.0 * DEG,
        1.0 * DEG,
        30.0 * DEG,
        20.0 * DEG,
        10.0 * DEG,
    ],
};

/// State-feedback gains: each command deviation is minus the row times the state errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gains {
    /// `lqr` (auto) or `explicit`.
    pub method: &'static str,
    /// Speed the gains were designed for [m/s] (auto).
    pub design_speed_mps: Option<f64>,
    /// delta_s row over [w, q, theta, z, int z, delta_s, delta_b] [rad per SI unit].
    pub stern: [f64; 7],
    /// delta_b row over [w, q, theta, z, int z, delta_s, delta_b].
    pub bow: [f64; 7],
    /// delta_r row over [v, p, r, phi, psi, int psi, delta_r].
    pub rudder: [f64; 7],
    /// The weights (auto).
    pub weights: Option<Weights>,
}

/// The design model of one loop: `states` of the linearisation, the integral of the last one,
/// and the planes `inputs` as lagged states (time constant `tr`) driven by their commands.
fn block(
    lin: &Linearisation,
    states: &[usize],
    inputs: &[usize],
    tr: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let k = states.len();
    let m = inputs.len();
    let n = k + 1 + m;
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, m);
    for (i, &si) in states.iter().enumerate() {
        for (j, &sj) in states.iter().enumerate() {
            a[(i, j)] = lin.a[(si, sj)];
        }
        for (j, &uj) in inputs.iter().enumerate() {
            a[(i, k + 1 + j)] = lin.b[(si, uj)];
        }
    }
    // the integral of the last state's error
    a[(k, k - 1)] = 1.0;
    for j in 0..m {
        a[(k + 1 + j, k + 1 + j)] = -1.0 / tr;
        b[(k + 1 + j, j)] = 1.0 / tr;
    }
    (a, b)
}

/// The linear states of the depth loop (w, q, theta, z0) and its inputs (delta_s, delta_b).
const DEPTH_STATES: [usize; 4] = [2, 4, 7, 9];
const DEPTH_INPUTS: [usize; 2] = [1, 2];
/// The linear states of the heading loop (v, p, r, phi, psi) and its input (delta_r).
const HEADING_STATES: [usize; 5] = [1, 3, 5, 6, 8];
const HEADING_INPUTS: [usize; 1] = [0];

fn bryson(max: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        max.len(),
        max.iter().map(|x| 1.0 / (x * x)),
    ))
}

/// Designs the depth and heading gains on `lin` with `weights`.
/// `tr` is the plane time constant T_r [s].
pub fn design(lin: &Linearisation, tr: f64, weights: &Weights) -> Result<Gains, LqrError> {
    let (a, b) = block(lin, &DEPTH_STATES, &DEPTH_INPUTS, tr);
    let q = bryson(&weights.depth[..7]);
    let r = bryson(&weights.depth[7..]);
    let (k, _) = lqr(&a, &b, &q, &r)?;
    let (ah, bh) = block(lin, &HEADING_STATES, &HEADING_INPUTS, tr);
    let qh = bryson(&weights.heading[..7]);
    let rh = bryson(&weights.heading[7..]);
    let (kh, _) = lqr(&ah, &bh, &qh, &rh)?;
    Ok(Gains {
        method: "lqr",
        design_speed_mps: Some(lin.speed_mps),
        // the stern planes on pitch: their depth terms and their cross term on the bow-plane
        // state are left out (depth is the bow planes' and the pitch reference's; near the
        // stern-plane reversal speed the stern planes' depth effect is weak and of uncertain
        // sign, and the full LQR row lost the nightly 12-16 kn, 20 deg turns to the depth limit)
        stern: std::array::from_fn(|j| {
            if j == 3 || j == 4 || j == 6 {
                0.0
            } else {
                k[(0, j)]
            }
        }),
        bow: std::array::from_fn(|j| k[(1, j)]),
        rudder: std::array::from_fn(|j| kh[(0, j)]),
        weights: Some(*weights),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::linearise;
    use crate::physics::dynamics::ModelOptions;
    use crate::physics::testing::flipper;
    use crate::physics::units::KNOT;

    /// The designed gains stabilise the linear design model and push the planes the right way:
    /// too deep (z > z_ref) asks for rise: delta_s < 0 and delta_b > 0 (docs/model.md Sec. 1.3).
    #[test]
    fn auto_gains_stabilise_and_have_the_physical_signs() {
        let v = flipper();
        for kn in [4.0, 8.0, 16.0] {
            let lin = linearise(&v, kn * KNOT, 150.0, ModelOptions::default(), 1e-6).unwrap();
            let g = design(&lin, v.data.control_surfaces.tr, &WEIGHTS).unwrap();
            // u = -K x. Too deep (x_z = +1 m): the bow planes rise (> 0). Bow down
            // (x_theta = -1 rad): the stern planes put the bow up (delta_s = K_theta < 0).
            assert!(-g.bow[3] > 0.0, "{kn} kn: bow {:?}", g.bow);
            assert!(g.stern[2] < 0.0, "{kn} kn: stern {:?}", g.stern);
            // heading to starboard of the order (psi > psi_ref) asks for port rudder (> 0)
            assert!(-g.rudder[4] > 0.0, "{kn} kn: rudder {:?}", g.rudder);
            let (a, b) = block(
                &lin,
                &DEPTH_STATES,
                &DEPTH_INPUTS,
                v.data.control_surfaces.tr,
            );
            let k = DMatrix::from_row_slice(2, 7, &[g.stern, g.bow].concat());
            let cl = &a - &b * k;
            assert!(cl.complex_eigenvalues().iter().all(|l| l.re < 0.0));
        }
    }
}
