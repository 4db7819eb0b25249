//! Analytic companions of the manoeuvring metrics, from the data set's linear coefficients alone:
//! the linear (straight-line) stability criteria of the horizontal and the vertical plane and the
//! stern-plane reversal speed.
//!
//! # Horizontal plane
//! Linearise the sway and yaw equations (Eq 4.48, 4.52 with the rigid-body terms of docs/model.md
//! Sec. 3.2) about straight running at speed u: to first order in v and r only the accelerations,
//! P2 Y_v u v + P3 Y_r u r, P3 N_v u v + P4 N_r u r and the rigid-body terms -m u r (sway) and
//! -m xG u r (yaw) remain; the cross-flow drag and the sail vortex are quadratic in (v, r) and
//! drop out, and constant terms (Y_star, N_star) do not affect stability. Dividing the sway
//! equation by P2 u^2 and the yaw equation by P3 u^2, with v' = v/u, r' = r l/u, m' = m/P3 and
//! x'G = xG/l:
//!
//! ```text
//! [mass] d/dt (v', r') = (u/l) K (v', r'),   K = | Y'v   Y'r - m'      |
//!                                                 | N'v   N'r - m' x'G  |
//! ```
//!
//! The characteristic polynomial is det(mass) s^2 + b s + (u/l)^2 det(K) with det(mass) > 0 and
//! b > 0 for any hull with damping Y'v < 0, N'r < 0, so (Routh-Hurwitz) the straight course is
//! stable exactly when
//!
//! ```text
//! C_h = Y'v (N'r - m' x'G) - N'v (Y'r - m')   > 0,     for xG = 0:  C_h = Y'v N'r - N'v (Y'r - m')
//! ```
//!
//! Here Y'v is `Y_v` (the coefficient of u v), Y'r `Y_r`, N'v `N_v`, N'r `N_r`. Flipper Topolino:
//! C_h = -4.06e-5 < 0, directionally unstable (as many submarines are); the steady turn still
//! exists because the non-linear terms bound it.
//!
//! # Vertical plane
//! Likewise with heave and pitch (Eq 4.49, 4.51): Z = P2 Z_w u w + P3 Z_q u q + m u q and
//! M = P3 M_w u w + P4 M_q u q - m xG u q, so
//!
//! ```text
//! C_v = Z'w (M'q - m' x'G) - M'w (Z'q + m'),     for xG = 0:  C_v = Z'w M'q - M'w (Z'q + m')
//! ```
//!
//! This is the criterion *without* the hydrostatic restoring moment -BG W sin(theta) (the
//! "neutral" or high-speed criterion): BG only adds stability, most at low speed, where it
//! dominates (it does not scale with u^2).
//!
//! # Stern-plane reversal speed
//! In steady straight flight (q = 0, phi = 0, E = 0 at self-propulsion) with small w, theta and
//! stern-plane angle ds, heave and pitch balance (sigma-scaled stern keys, docs/model.md Sec. 9.2):
//!
//! ```text
//! Z:  P2 (Z'w u w + Z'ds u^2 ds) + const = 0
//! M:  P3 (M'w u w + M'ds u^2 ds) - BGW theta + const = 0,   BGW = zG W - zB B
//! dz0/dt = -u sin(theta) + w cos(theta) ~ -u theta + w
//! ```
//!
//! The constants (Z_star u^2, M_star u^2, W - B, xG W - xB B) shift the trim but not the
//! derivatives: dw/dds = -Z'ds u / Z'w and
//! dtheta/dds = P3 u^2 (M'ds Z'w - M'w Z'ds) / (Z'w BGW), so
//!
//! ```text
//! d(dz0/dt)/dds = -(u / Z'w) (P3 u^2 (M'ds Z'w - M'w Z'ds) / BGW + Z'ds)
//! ```
//!
//! which vanishes at the reversal speed
//!
//! ```text
//! u_r = sqrt( -Z'ds BGW / (P3 (M'ds Z'w - M'w Z'ds)) )
//! ```
//!
//! Above u_r a positive ds dives the boat (the moment wins, bow down); below it the plane's heave
//! force wins and the same deflection makes the boat rise. Flipper Topolino: u_r = 1.384 m/s
//! (2.69 kn).

use super::series::KNOT;
use super::value::Metrics;
use crate::physics::vessel::Vessel;

/// m' = m / (rho/2 l^3) and x'G = xG / l.
fn mass_prime(v: &Vessel) -> (f64, f64) {
    (v.data.mass / v.p3, v.data.cg[0] / v.data.length)
}

/// C_h = Y'v (N'r - m' x'G) - N'v (Y'r - m') [-]: straight course stable when > 0 (module docs).
pub fn horizontal_stability(v: &Vessel) -> f64 {
    let h = &v.data.hydro;
    let (m, xg) = mass_prime(v);
    h.y_v * (h.n_r - m * xg) - h.n_v * (h.y_r - m)
}

/// C_v = Z'w (M'q - m' x'G) - M'w (Z'q + m') [-], without the BG restoring moment (module docs).
pub fn vertical_stability(v: &Vessel) -> f64 {
    let h = &v.data.hydro;
    let (m, xg) = mass_prime(v);
    h.z_w * (h.m_q - m * xg) - h.m_w * (h.z_q + m)
}

/// BGW = zG W - zB B [N m]: the restoring pitch moment per radian of pitch (docs/model.md Sec. 5).
fn bg_moment(v: &Vessel) -> f64 {
    v.data.cg[2] * v.w - v.data.cb[2] * v.b
}

/// d(dz0/dt)/d(ds) in steady straight flight at speed `u` [m/s per rad] (module docs): positive
/// when a positive stern-plane angle makes the boat go deeper.
pub fn depth_rate_per_stern_plane(v: &Vessel, u: f64) -> f64 {
    let h = &v.data.hydro;
    let (z_ds, m_ds) = (v.stern.z_ds, v.stern.m_ds);
    -(u / h.z_w) * (v.p3 * u * u * (m_ds * h.z_w - h.m_w * z_ds) / bg_moment(v) + z_ds)
}

/// The speed [m/s] at which [`depth_rate_per_stern_plane`] changes sign, or `None` when it does
/// not for any speed (no BG, or coefficients of other signs).
pub fn stern_plane_reversal_speed(v: &Vessel) -> Option<f64> {
    let h = &v.data.hydro;
    let (z_ds, m_ds) = (v.stern.z_ds, v.stern.m_ds);
    let u2 = -z_ds * bg_moment(v) / (v.p3 * (m_ds * h.z_w - h.m_w * z_ds));
    (u2.is_finite() && u2 > 0.0).then(|| u2.sqrt())
}

/// `horizontal_stability_criterion`, `vertical_stability_criterion` (dimensionless),
/// `stern_plane_reversal_speed_mps`, `stern_plane_reversal_speed_kn`.
pub fn analytic(v: &Vessel) -> Metrics {
    let u_r = stern_plane_reversal_speed(v);
    let mut m = Metrics::new();
    m.insert("horizontal_stability_criterion", horizontal_stability(v));
    m.insert("vertical_stability_criterion", vertical_stability(v));
    m.insert("stern_plane_reversal_speed_mps", u_r);
    m.insert("stern_plane_reversal_speed_kn", u_r.map(|u| u / KNOT));
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::testing::flipper;
    use approx::{assert_abs_diff_eq, assert_relative_eq};

    /// Flipper Topolino's values, typed from the data file, for the hand derivations.
    const M: f64 = 1990932.5;
    const P3: f64 = 0.5 * 1025.0 * 62.0 * 62.0 * 62.0;

    #[test]
    fn horizontal_criterion_is_negative_as_the_thesis_data_imply() {
        let v = flipper();
        let c = horizontal_stability(&v);
        assert_relative_eq!(c, -4.1e-5, max_relative = 0.02);
        // By hand: m' = 0.0163, Y'v N'r = 2.7985e-4, N'v (Y'r - m') = 3.2044e-4.
        let m = M / P3;
        let hand = -0.061469 * -0.0045527 - -0.018713 * (-0.00082411 - m);
        assert_relative_eq!(c, hand, max_relative = 1e-12);
        assert_abs_diff_eq!(m, 0.0163, epsilon = 1e-6);
    }

    #[test]
    fn vertical_criterion_is_positive() {
        let v = flipper();
        let c = vertical_stability(&v);
        assert!(c > 0.0);
        // Z'w M'q = 7.4975e-5, M'w (Z'q + m') = 5.4156e-5.
        assert_relative_eq!(c, 2.0819e-5, max_relative = 1e-4);
    }

    #[test]
    fn xg_enters_the_yaw_and_pitch_damping() {
        let mut v = flipper();
        v.data.cg[0] = 0.62;
        let (m, xg) = (M / P3, 0.01);
        let h = -0.061469 * (-0.0045527 - m * xg) - -0.018713 * (-0.00082411 - m);
        assert_relative_eq!(horizontal_stability(&v), h, max_relative = 1e-12);
        let c = -0.023841 * (-0.0031448 - m * xg) - 0.0044211 * (-0.0040505 + m);
        assert_relative_eq!(vertical_stability(&v), c, max_relative = 1e-12);
    }

    #[test]
    fn reversal_speed_matches_the_hand_derivation() {
        let mut v = flipper();
        // sigma = 4: Z'ds = -0.0137612, M'ds = -0.0061992; BGW = m g (zG - zB).
        let bgw = M * 9.81 * (-0.36697 + 0.54848);
        let (z_ds, m_ds, z_w, m_w) = (-0.0137612, -0.0061992, -0.023841, 0.0044211);
        let hand = (-z_ds * bgw / (P3 * (m_ds * z_w - m_w * z_ds))).sqrt();
        assert_relative_eq!(hand, 1.38361, max_relative = 1e-5);
        let u_r = stern_plane_reversal_speed(&v).unwrap();
        assert_relative_eq!(u_r, hand, max_relative = 1e-9);
        // Below it a positive ds makes the boat rise, above it dive.
        assert!(depth_rate_per_stern_plane(&v, 0.9 * u_r) < 0.0);
        assert!(depth_rate_per_stern_plane(&v, 1.1 * u_r) > 0.0);
        assert_abs_diff_eq!(depth_rate_per_stern_plane(&v, u_r), 0.0, epsilon = 1e-12);
        let m = analytic(&v);
        assert_relative_eq!(
            m.number("stern_plane_reversal_speed_kn").unwrap(),
            2.68952,
            max_relative = 1e-5
        );
        // Without BG there is no reversal.
        v.data.cg[2] = v.data.cb[2];
        assert_eq!(stern_plane_reversal_speed(&v), None);
    }
}
