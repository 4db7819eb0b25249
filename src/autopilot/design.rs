//! `gains: auto`: state-feedback gains by LQR on the linearised model at the case's speed
//! ([`crate::linear`]), with Bryson's rule for the weights (each state and input weighted by the
//! inverse square of its largest acceptable value, [`WEIGHTS`]).
//!
//! - Depth and pitch: states [w - w_trim, q, theta - theta_ref, z0 - z_ref, int (z0 - z_ref) dt],
//!   inputs [delta_s, delta_b]: the block of rows and columns w, q, theta, z0 of A and the
//!   delta_s, delta_b columns of B, augmented with the integral of the depth error.
//! - Heading: states [v, p, r - r_ref, phi - phi_trim, psi - psi_ref, int (psi - psi_ref) dt],
//!   input [delta_r]: the block v, p, r, phi, psi, augmented with the heading-error integral.
//!
//! The design model leaves out the plane lags and the sail delay (see [`crate::linear`]); the
//! weights keep the bandwidth well below the plane rate limits.

use nalgebra::DMatrix;
use serde::Serialize;

use crate::linear::{Linearisation, LqrError, lqr};

/// Largest acceptable values of Bryson's rule, SI (angles in rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weights {
    /// Depth loop: w [m/s], q [rad/s], theta [rad], z [m], int z [m s], delta_s, delta_b [rad].
    pub depth: [f64; 7],
    /// Heading loop: v [m/s], p [rad/s], r [rad/s], phi [rad], psi [rad], int psi [rad s],
    /// delta_r [rad].
    pub heading: [f64; 7],
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The weights of `gains: auto`.
pub const WEIGHTS: Weights = Weights {
    depth: [0.5, 0.5 * DEG, 3.0 * DEG, 0.5, 20.0, 15.0 * DEG, 15.0 * DEG],
    heading: [1.0, 2.0 * DEG, 0.3 * DEG, 10.0 * DEG, 1.0 * DEG, 30.0 * DEG, 10.0 * DEG],
};

/// State-feedback gains: each command deviation is minus the row times the state errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gains {
    /// `lqr` (auto) or `explicit`.
    pub method: &'static str,
    /// Speed the gains were designed for [m/s] (auto).
    pub design_speed_mps: Option<f64>,
    /// delta_s row over [w, q, theta, z, int z] [rad per SI unit].
    pub stern: [f64; 5],
    /// delta_b row over [w, q, theta, z, int z].
    pub bow: [f64; 5],
    /// delta_r row over [v, p, r, phi, psi, int psi].
    pub rudder: [f64; 6],
    /// The weights (auto).
    pub weights: Option<Weights>,
}

fn block(lin: &Linearisation, states: &[usize], inputs: &[usize]) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = states.len() + 1;
    let m = inputs.len();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, m);
    for (i, &si) in states.iter().enumerate() {
        for (j, &sj) in states.iter().enumerate() {
            a[(i, j)] = lin.a[(si, sj)];
        }
        for (j, &uj) in inputs.iter().enumerate() {
            b[(i, j)] = lin.b[(si, uj)];
        }
    }
    // the integral of the last state's error
    a[(n - 1, n - 2)] = 1.0;
    (a, b)
}

fn bryson(max: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        max.len(),
        max.iter().map(|x| 1.0 / (x * x)),
    ))
}

/// Designs the depth and heading gains on `lin` with `weights`.
pub fn design(lin: &Linearisation, weights: &Weights) -> Result<Gains, LqrError> {
    let (a, b) = block(lin, &[2, 4, 7, 9], &[1, 2]);
    let q = bryson(&weights.depth[..5]);
    let r = bryson(&weights.depth[5..]);
    let (k, _) = lqr(&a, &b, &q, &r)?;
    let (ah, bh) = block(lin, &[1, 3, 5, 6, 8], &[0]);
    let qh = bryson(&weights.heading[..6]);
    let rh = bryson(&weights.heading[6..]);
    let (kh, _) = lqr(&ah, &bh, &qh, &rh)?;
    Ok(Gains {
        method: "lqr",
        design_speed_mps: Some(lin.speed_mps),
        stern: std::array::from_fn(|j| k[(0, j)]),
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
            let g = design(&lin, &WEIGHTS).unwrap();
            // u = -K x with x_z = +1 m too deep
            assert!(-g.stern[3] < 0.0, "{kn} kn: stern {:?}", g.stern);
            assert!(-g.bow[3] > 0.0, "{kn} kn: bow {:?}", g.bow);
            // heading to port of the order (psi > psi_ref) asks for starboard rudder (< 0)
            assert!(-g.rudder[4] < 0.0, "{kn} kn: rudder {:?}", g.rudder);
            let (a, b) = block(&lin, &[2, 4, 7, 9], &[1, 2]);
            let k = DMatrix::from_row_slice(2, 5, &[g.stern, g.bow].concat());
            let cl = &a - &b * k;
            assert!(cl.complex_eigenvalues().iter().all(|l| l.re < 0.0));
        }
    }
}
