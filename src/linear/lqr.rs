//! Linear-quadratic regulator: the gain K = R^-1 B' P minimising the integral of x'Qx + u'Ru for
//! x' = Ax + Bu, with P the stabilising solution of the continuous algebraic Riccati equation
//! A'P + PA - P B R^-1 B' P + Q = 0.
//!
//! P is read off the stable invariant subspace of the Hamiltonian H = [A, -G; -Q, -A'],
//! G = B R^-1 B', through the matrix sign function W = sign(H) (Roberts 1971; Newton iteration
//! Z <- (Z/c + c Z^-1)/2 with determinant scaling c = |det Z|^(1/2n)): on that subspace, spanned by
//! [I; P], W = -I, so [W12; W22 + I] P = -[W11 + I; W21], solved in the least-squares sense.

use nalgebra::DMatrix;

/// Why no gain could be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqrError {
    #[error("the matrix dimensions do not agree")]
    Dimensions,
    #[error("R is singular")]
    SingularR,
    #[error(
        "the sign iteration of the Hamiltonian did not converge (an eigenvalue on the imaginary axis: the system is not stabilisable or detectable)"
    )]
    NoConvergence,
    #[error("the Riccati solution is not finite")]
    NotFinite,
    #[error("no stabilising solution (a mode is not stabilisable through the inputs)")]
    NotStabilising,
}

/// The LQR gain K (m x n) and the Riccati solution P (n x n) of (A, B, Q, R).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), LqrError> {
    let n = a.nrows();
    let m = b.ncols();
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(LqrError::Dimensions);
    }
    let r_inv = r.clone().try_inverse().ok_or(LqrError::SingularR)?;
    let g = b * &r_inv * b.transpose();
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));

    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let det = z.determinant().abs();
        let Some(z_inv) = z.clone().try_inverse() else {
            return Err(LqrError::NoConvergence);
        };
        let c = if det > 0.0 && det.is_finite() {
            det.powf(1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let next = (&z / c + z_inv * c) * 0.5;
        let change = (&next - &z).abs().sum();
        let size = z.abs().sum();
        z = next;
        if !change.is_finite() {
            return Err(LqrError::NotFinite);
        }
        if change <= 1e-12 * size {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(LqrError::NoConvergence);
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| LqrError::NotFinite)?;
    let p = (&p + p.transpose()) * 0.5;
    if !p.iter().all(|x| x.is_finite()) {
        return Err(LqrError::NotFinite);
    }
    let k = r_inv * b.transpose() * &p;
    // The least-squares P solves the Riccati equation only when the stable subspace is a graph
    // over the first n coordinates; check the residual and the closed loop.
    let residual = a.transpose() * &p + &p * a - &p * &g * &p + q;
    let scale = (a.transpose() * &p).amax() + q.amax() + (&p * &g * &p).amax();
    if residual.amax() > 1e-8 * scale.max(f64::MIN_POSITIVE) {
        return Err(LqrError::NotStabilising);
    }
    let closed = a - b * &k;
    if closed.complex_eigenvalues().iter().any(|l| l.re >= 0.0) {
        return Err(LqrError::NotStabilising);
    }
    Ok((k, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_riccati_has_its_closed_form() {
        // a = 1, b = 1, q = 1, r = 1: 2p - p^2 + 1 = 0, p = 1 + sqrt 2 = k
        let one = DMatrix::from_element(1, 1, 1.0);
        let (k, p) = lqr(&one, &one, &one, &one).unwrap();
        assert!((p[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-12);
        assert!((k[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn double_integrator_gain_and_riccati_residual() {
        // x'' = u, q = diag(1, 0), r = 1: K = [1, sqrt 2]
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        let r = DMatrix::from_element(1, 1, 1.0);
        let (k, p) = lqr(&a, &b, &q, &r).unwrap();
        assert!((k[(0, 0)] - 1.0).abs() < 1e-10, "{k}");
        assert!((k[(0, 1)] - 2f64.sqrt()).abs() < 1e-10, "{k}");
        let res = a.transpose() * &p + &p * &a - &p * &b * b.transpose() * &p + &q;
        assert!(res.amax() < 1e-10, "{res}");
    }

    #[test]
    fn an_uncontrollable_unstable_mode_is_refused() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let r = DMatrix::from_element(1, 1, 1.0);
        assert!(lqr(&a, &b, &q, &r).is_err());
    }
}
