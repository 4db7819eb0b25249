//! Butcher tableaux as data: the Dormand-Prince 5(4) pair with its continuous extension.
//!
//! The coefficients are the published ones (Dormand & Prince 1980; the dense-output coefficients
//! of Hairer, Nørsett & Wanner, *Solving ODEs I*, Sec. II.6). The stepper reads them from here and
//! nowhere else; the tests below check them against the order conditions.

/// An explicit Runge-Kutta pair with an embedded error estimate and a continuous extension.
///
/// With stages `k_i = f(t + c_i h, y + h Σ_j a_ij k_j)` a step gives
/// `y_new = y + h Σ_i b_i k_i`, the error estimate `h Σ_i e_i k_i` with `e = b - b̂`, and the
/// dense output `y(t + θh) = y + h Σ_i b_i(θ) k_i` with `b_i(θ) = Σ_m dense[i][m] θ^(m+1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ButcherTableau<const S: usize> {
    /// Nodes c_i.
    pub c: [f64; S],
    /// Stage coefficients a_ij, strictly lower triangular.
    pub a: [[f64; S]; S],
    /// Weights of the propagated solution (order [`Self::order`]).
    pub b: [f64; S],
    /// Error weights b_i - b̂_i, where b̂ is the embedded solution of order [`Self::embedded_order`].
    pub e: [f64; S],
    /// Continuous-extension polynomials: `b_i(θ) = Σ_m dense[i][m] θ^(m+1)`, `b_i(1) = b_i`.
    pub dense: [[f64; 4]; S],
    /// Order of the propagated solution.
    pub order: u8,
    /// Order of the embedded solution; the error estimate is O(h^(embedded_order + 1)).
    pub embedded_order: u8,
}

impl<const S: usize> ButcherTableau<S> {
    /// First same as last: the last stage is evaluated at (t + h, y_new), so it is the next step's
    /// first stage. The stepper relies on this.
    pub fn is_fsal(&self) -> bool {
        self.c[S - 1] == 1.0 && self.a[S - 1] == self.b && self.b[S - 1] == 0.0
    }
}

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

const A: [[f64; 7]; 7] = [
    [0.0; 7],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
        0.0,
    ],
    B,
];

/// Hairer's coefficients d_i of the fourth-order continuous extension of DOPRI5.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// `b - b_hat`, componentwise.
const fn difference<const S: usize>(b: [f64; S], b_hat: [f64; S]) -> [f64; S] {
    let mut e = [0.0; S];
    let mut i = 0;
    while i < S {
        e[i] = b[i] - b_hat[i];
        i += 1;
    }
    e
}

/// Hairer's form of the continuous extension,
/// `y + θΔ + θ(1-θ)(h k_1 - Δ) + θ²(1-θ)(2Δ - h k_1 - h k_S) + θ²(1-θ)² h Σ d_i k_i` with
/// `Δ = h Σ b_i k_i`, expanded into one polynomial in θ per stage.
const fn hermite_dense<const S: usize>(b: [f64; S], d: [f64; S]) -> [[f64; 4]; S] {
    let mut p = [[0.0; 4]; S];
    let mut i = 0;
    while i < S {
        let first = if i == 0 { 1.0 } else { 0.0 };
        let last = if i == S - 1 { 1.0 } else { 0.0 };
        p[i] = [
            first,
            3.0 * b[i] - 2.0 * first - last + d[i],
            -2.0 * b[i] + first + last - 2.0 * d[i],
            d[i],
        ];
        i += 1;
    }
    p
}

/// The Dormand-Prince 5(4) pair (7 stages, FSAL) with Hairer's fourth-order dense output.
pub const DORMAND_PRINCE_54: ButcherTableau<7> = ButcherTableau {
    c: C,
    a: A,
    b: B,
    e: difference(B, B_HAT),
    dense: hermite_dense(B, D),
    order: 5,
    embedded_order: 4,
};

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    const T: ButcherTableau<7> = DORMAND_PRINCE_54;

    fn dot(u: &[f64; 7], v: &[f64; 7]) -> f64 {
        u.iter().zip(v).map(|(a, b)| a * b).sum()
    }

    /// (A v)_i
    fn a_times(v: &[f64; 7]) -> [f64; 7] {
        let mut out = [0.0; 7];
        for (o, row) in out.iter_mut().zip(&T.a) {
            *o = dot(row, v);
        }
        out
    }

    fn hadamard(u: &[f64; 7], v: &[f64; 7]) -> [f64; 7] {
        let mut out = [0.0; 7];
        for i in 0..7 {
            out[i] = u[i] * v[i];
        }
        out
    }

    /// The rooted-tree order conditions up to order 5 as (Σ w_i φ_i(tree), 1/γ(tree)) pairs.
    fn order_conditions(w: &[f64; 7], max_order: usize) -> Vec<(f64, f64)> {
        let one = [1.0; 7];
        let c = T.c;
        let c2 = hadamard(&c, &c);
        let c3 = hadamard(&c2, &c);
        let ac = a_times(&c);
        let ac2 = a_times(&c2);
        let aac = a_times(&ac);
        let mut out = vec![(dot(w, &one), 1.0)];
        if max_order >= 2 {
            out.push((dot(w, &c), 1.0 / 2.0));
        }
        if max_order >= 3 {
            out.push((dot(w, &c2), 1.0 / 3.0));
            out.push((dot(w, &ac), 1.0 / 6.0));
        }
        if max_order >= 4 {
            out.push((dot(w, &c3), 1.0 / 4.0));
            out.push((dot(w, &hadamard(&c, &ac)), 1.0 / 8.0));
            out.push((dot(w, &ac2), 1.0 / 12.0));
            out.push((dot(w, &aac), 1.0 / 24.0));
        }
        if max_order >= 5 {
            out.push((dot(w, &hadamard(&c3, &c)), 1.0 / 5.0));
            out.push((dot(w, &hadamard(&c2, &ac)), 1.0 / 10.0));
            out.push((dot(w, &hadamard(&c, &ac2)), 1.0 / 15.0));
            out.push((dot(w, &hadamard(&c, &aac)), 1.0 / 30.0));
            out.push((dot(w, &hadamard(&ac, &ac)), 1.0 / 20.0));
            out.push((dot(w, &a_times(&c3)), 1.0 / 20.0));
            out.push((dot(w, &a_times(&hadamard(&c, &ac))), 1.0 / 40.0));
            out.push((dot(w, &a_times(&ac2)), 1.0 / 60.0));
            out.push((dot(w, &a_times(&aac)), 1.0 / 120.0));
        }
        out
    }

    #[test]
    fn rows_of_a_sum_to_the_nodes() {
        for (row, c) in T.a.iter().zip(&T.c) {
            assert_abs_diff_eq!(row.iter().sum::<f64>(), *c, epsilon = 1e-14);
        }
    }

    #[test]
    fn a_is_strictly_lower_triangular_and_the_pair_is_fsal() {
        for (i, row) in T.a.iter().enumerate() {
            assert!(row[i..].iter().all(|&x| x == 0.0), "row {i}");
        }
        assert!(T.is_fsal());
    }

    #[test]
    fn propagated_weights_satisfy_all_17_conditions_of_order_5() {
        let conditions = order_conditions(&T.b, 5);
        assert_eq!(conditions.len(), 17);
        for (lhs, rhs) in conditions {
            assert_abs_diff_eq!(lhs, rhs, epsilon = 1e-14);
        }
    }

    #[test]
    fn embedded_weights_have_order_4_and_not_5() {
        let b_hat = difference(T.b, T.e);
        for (x, published) in b_hat.iter().zip(&B_HAT) {
            assert_abs_diff_eq!(x, published, epsilon = 1e-16);
        }
        for (lhs, rhs) in order_conditions(&b_hat, 4) {
            assert_abs_diff_eq!(lhs, rhs, epsilon = 1e-14);
        }
        let worst = order_conditions(&b_hat, 5)[8..]
            .iter()
            .map(|(lhs, rhs)| (lhs - rhs).abs())
            .fold(0.0, f64::max);
        assert!(
            worst > 1e-4,
            "the embedded solution should not be of order 5: {worst}"
        );
    }

    #[test]
    fn dense_output_ends_on_the_weights_and_has_order_4() {
        for (p, b) in T.dense.iter().zip(&T.b) {
            assert_abs_diff_eq!(p.iter().sum::<f64>(), *b, epsilon = 1e-14);
        }
        // A continuous extension of order 4: Σ b_i(θ) Φ_i(τ) = θ^ρ(τ) / γ(τ) for every tree τ
        // with ρ(τ) <= 4, at every θ.
        let rho = [1, 2, 3, 3, 4, 4, 4, 4];
        for theta in [0.1, 0.37, 0.5, 0.8, 1.0] {
            let w: [f64; 7] = std::array::from_fn(|i| {
                let p = &T.dense[i];
                theta * (p[0] + theta * (p[1] + theta * (p[2] + theta * p[3])))
            });
            for ((lhs, rhs), rho) in order_conditions(&w, 4).into_iter().zip(rho) {
                assert_abs_diff_eq!(lhs, rhs * theta.powi(rho), epsilon = 1e-14);
            }
        }
    }
}
