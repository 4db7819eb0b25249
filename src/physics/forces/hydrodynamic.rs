//! The hydrodynamic prime-coefficient terms of Eq 4.47-4.52 as docs/model.md Sec. 4 sums them: velocity
//! and rate terms, offset (star) terms, stern-plane (sigma-scaled), bow-plane and per-plane roll
//! terms, the eta (propeller-ratio) terms and the bow-plane drag moment.
//!
//! Hydrostatics, propulsion, cross-flow, vortex and rigid-body parts are separate force groups.
//! The xi (bottom-clearance) keys, K_4S, K_8S and N_vw do not enter (Sec. 4.7, deep water).

use super::Wrench;
use super::planes::mix;
use crate::physics::state::State;
use crate::physics::vessel::Vessel;

/// E = C u u_c(n) - u^2 [m^2/s^2], the evaluated form of u^2 (eta - 1/C) C (docs/model.md Sec. 8.3,
/// decision 21), with u_c the steady straight-line speed of the current rpm.
#[inline]
pub fn eta_term(vessel: &Vessel, u: f64, n_rpm: f64) -> f64 {
    vessel.data.propeller.c * u * vessel.speed_for_rpm(n_rpm) - u * u
}

/// Sum of the coefficient terms of docs/model.md Sec. 4.1-4.6 (Eq 4.47-4.52) at state `s`.
#[inline]
pub fn hydrodynamic(vessel: &Vessel, s: &State) -> Wrench {
    let c = &vessel.data.hydro;
    let st = &vessel.stern;
    let (p2, p3, p4, p5) = (vessel.p2, vessel.p3, vessel.p4, vessel.p5);
    let (u, v, w, p, q, r) = (s.u, s.v, s.w, s.p, s.q, s.r);
    let (dr, ds) = mix(vessel.data.control_surfaces.stern_configuration, &s.delta);
    let db = s.delta_b;
    let [d1, d2, d3, d4] = s.delta;
    let big_r = (v * v + w * w).sqrt();
    let e = eta_term(vessel, u, s.n);
    let uu = u * u;

    // Eq 4.47 (surge), docs/model.md Sec. 4.1.
    let x = p4 * (c.x_qq * q * q + c.x_qabsq * q * q.abs() + c.x_rr * r * r + c.x_rp * r * p)
        + p3 * (c.x_vr * v * r + c.x_wq * w * q + c.x_wabsq * w * q.abs())
        + p2 * (c.x_uu * uu + c.x_vv * v * v + c.x_ww * w * w + c.x_wabsw * w * w.abs())
        + p2 * uu
            * (st.x_drdr * dr * dr
                + st.x_ds * ds
                + st.x_dsds * ds * ds
                + c.x_db * db
                + c.x_dbdb * db * db)
        + p2 * e * (st.x_drdr_eta * dr * dr + st.x_dsds_eta * ds * ds);

    // Eq 4.48 (sway), docs/model.md Sec. 4.2.
    let y = p4 * (c.y_rabsr * r * r.abs() + c.y_pq * p * q)
        + p3 * (c.y_r * u * r
            + c.y_p * u * p
            + c.y_vabsr * v * r.abs()
            + c.y_absvr * v.abs() * r
            + c.y_wp * w * p
            + c.y_wr * w * r
            + st.y_absrdr * u * r.abs() * dr)
        + p2 * (c.y_star * uu + c.y_v * u * v + c.y_vabsv_r * v * big_r + c.y_vw * v * w)
        + p2 * (st.y_dr * uu * dr + st.y_drabsdr * uu * dr * dr.abs() + st.y_dr_eta * dr * e);

    // Eq 4.49 (heave), docs/model.md Sec. 4.3.
    let z = p4 * (c.z_qabsq * q * q.abs() + c.z_rr * r * r)
        + p3 * (c.z_q * u * q
            + c.z_vp * v * p
            + c.z_vr * v * r
            + c.z_wabsq * w * q.abs()
            + c.z_wq * w * q
            + st.z_absqds * u * q.abs() * ds)
        + p2 * (c.z_star * uu + c.z_w * u * w + c.z_vw * v * w + c.z_vv * v * v)
        + p2 * (c.z_absw * u * w.abs() + c.z_ww * w.abs() * big_r + c.z_wabsw_r * w * big_r)
        + p2 * (st.z_ds * uu * ds
            + st.z_dsabsds * uu * ds * ds.abs()
            + c.z_db * uu * db
            + c.z_dbabsdb * uu * db * db.abs()
            + st.z_ds_eta * ds * e);

    // Eq 4.50 (roll), docs/model.md Sec. 4.4; K_dr keys act per plane, not scaled by sigma.
    let k = p5 * (c.k_qr * q * r + c.k_pabsp * p * p.abs() + c.k_rabsr * r * r.abs())
        + p4 * (c.k_p * u * p + c.k_r * u * r + c.k_wp * w * p)
        + p3 * (c.k_star * uu + c.k_v * u * v + c.k_vabsv * v * v.abs())
        + p3 * uu * (c.k_dr1 * d1 - c.k_dr2 * d2 - c.k_dr3 * d3 + c.k_dr4 * d4)
        + p3 * uu
            * (c.k_dr1absdr1 * d1 * d1.abs()
                - c.k_dr2absdr2 * d2 * d2.abs()
                - c.k_dr3absdr3 * d3 * d3.abs()
                + c.k_dr4absdr4 * d4 * d4.abs());

    // Eq 4.51 (pitch), docs/model.md Sec. 4.5, with M_wabsw_R (decision 4) and the bow-plane drag
    // moment -P2 X_dbdb u^2 db^2 dbp (decision 25).
    let m = p5 * (c.m_rp * r * p + c.m_qabsq * q * q.abs() + c.m_rr * r * r)
        + p4 * (c.m_q * u * q
            + c.m_vr * v * r
            + c.m_wq * w * q
            + c.m_wabsq * w * q.abs()
            + st.m_absqds * u * q.abs() * ds)
        + p3 * (c.m_star * uu + c.m_w * u * w + c.m_vv * v * v)
        + p3 * (c.m_vw * v * w
            + c.m_absw * u * w.abs()
            + c.m_ww * w.abs() * big_r
            + c.m_wabsw_r * w * big_r)
        + p3 * (st.m_ds * uu * ds
            + st.m_dsabsds * uu * ds * ds.abs()
            + c.m_db * uu * db
            + c.m_dbabsdb * uu * db * db.abs()
            + st.m_ds_eta * ds * e)
        - p2 * c.x_dbdb * uu * db * db * vessel.data.dbp;

    // Eq 4.52 (yaw), docs/model.md Sec. 4.6.
    let n = p5 * (c.n_rabsr * r * r.abs() + c.n_pq * p * q)
        + p4 * (c.n_p * u * p
            + c.n_r * u * r
            + c.n_vabsr * v * r.abs()
            + c.n_absvr * v.abs() * r
            + c.n_wr * w * r
            + st.n_absrdr * u * r.abs() * dr)
        + p3 * (c.n_star * uu + c.n_v * u * v + c.n_vabsv_r * v * big_r)
        + p3 * (st.n_dr * uu * dr + st.n_drabsdr * uu * dr * dr.abs() + st.n_dr_eta * dr * e);

    Wrench::new(x, y, z, k, m, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::{c2_state, flipper};
    use approx::assert_relative_eq;

    #[test]
    fn eta_term_at_c2() {
        // docs/model.md C2: u_c = 3.094367117 m/s, E = 2.188734235.
        let v = flipper();
        assert_relative_eq!(v.speed_for_rpm(60.0), 3.094367117, max_relative = 1e-9);
        assert_relative_eq!(eta_term(&v, 2.0, 60.0), 2.188734235, max_relative = 1e-9);
    }

    #[test]
    fn straight_running_leaves_resistance_and_offset_terms() {
        // Only X_uu, Z_star and M_star act at u alone, planes at zero, E = 0 at n_sp.
        let v = flipper();
        let u = 2.5722222;
        let s = State {
            u,
            n: v.rpm_for_speed(u),
            ..State::default()
        };
        let f = hydrodynamic(&v, &s);
        assert_relative_eq!(f[0], 1_970_050.0 * -0.0011095 * u * u, max_relative = 1e-12);
        assert_relative_eq!(f[2], -3908.393422, max_relative = 1e-6);
        assert_relative_eq!(f[4], 15844.36755, max_relative = 1e-6);
        assert_eq!([f[1], f[3], f[5]], [0.0, 0.0, 0.0]);
    }

    #[test]
    fn rudder_terms_by_hand() {
        // dr = -0.1 rad on all four planes, u = 2, n at self-propulsion of 2 m/s (E = 0):
        // Y = P2 * 4 * Y_dr * u^2 * dr; N = P3 * 4 * N_dr * u^2 * dr; X = P2 u^2 (4 X_drdr dr^2) + resistance.
        let v = flipper();
        let s = State {
            u: 2.0,
            delta: [-0.1; 4],
            n: v.rpm_for_speed(2.0),
            ..State::default()
        };
        let f = hydrodynamic(&v, &s);
        let p2 = 0.5 * 1025.0 * 62.0f64.powi(2);
        let p3 = p2 * 62.0;
        assert_relative_eq!(f[1], p2 * 4.0 * 0.0034403 * 4.0 * -0.1, max_relative = 1e-9);
        assert_relative_eq!(
            f[5],
            p3 * 4.0 * -0.0015498 * 4.0 * -0.1,
            max_relative = 1e-9
        );
        let x = p2 * 4.0 * (-0.0011095 + 4.0 * -0.0015181 * 0.01);
        assert_relative_eq!(f[0], x, max_relative = 1e-9);
        // A pure rudder deflection is roll-free (decision 22: + - - + signs of K_dr1..4).
        assert!(f[3].abs() < 1e-9 * p3);
    }

    #[test]
    fn bow_plane_terms_by_hand() {
        let v = flipper();
        let (u, db) = (2.0, 0.1);
        let s = State {
            u,
            delta_b: db,
            n: v.rpm_for_speed(u),
            ..State::default()
        };
        let f = hydrodynamic(&v, &s);
        let p2 = v.p2;
        let p3 = v.p3;
        let z = p2 * (-0.00029985 * u * u + -0.003852 * u * u * db);
        let m = p3 * (1.9606e-05 * u * u + 0.00073669 * u * u * db)
            - p2 * -0.0017798 * u * u * db * db * 5.0;
        let x = p2 * (-0.0011095 * u * u + -0.0017798 * u * u * db * db);
        assert_relative_eq!(f[2], z, max_relative = 1e-12);
        assert_relative_eq!(f[4], m, max_relative = 1e-12);
        assert_relative_eq!(f[0], x, max_relative = 1e-12);
    }

    #[test]
    fn r_terms_use_the_resultant_cross_velocity() {
        // Y_vabsv_R v R, Z_ww |w| R, M_wabsw_R w R with R = sqrt(v^2 + w^2) = 0.5 for (0.3, -0.4).
        let v = flipper();
        let s = State {
            v: 0.3,
            w: -0.4,
            ..State::default()
        };
        let f = hydrodynamic(&v, &s);
        let p2 = v.p2;
        let p3 = v.p3;
        let y = p2 * (-0.063314 * 0.3 * 0.5);
        let z = p2 * (0.0033377 * 0.4 * 0.5);
        let x = p2 * (0.011293 * 0.09 + 0.0037018 * 0.16);
        let m = p3 * (-0.0036253 * -0.4 * 0.5);
        let n = p3 * (0.0080467 * 0.3 * 0.5);
        let k = p3 * (-0.0072963 * 0.3 * 0.3);
        assert_relative_eq!(f[0], x, max_relative = 1e-12);
        assert_relative_eq!(f[1], y, max_relative = 1e-12);
        assert_relative_eq!(f[2], z, max_relative = 1e-12);
        assert_relative_eq!(f[3], k, max_relative = 1e-12);
        assert_relative_eq!(f[4], m, max_relative = 1e-12);
        assert_relative_eq!(f[5], n, max_relative = 1e-12);
    }

    #[test]
    fn c2_state_is_finite_and_stern_planes_scale_by_sigma() {
        let v = flipper();
        let f = hydrodynamic(&v, &c2_state());
        assert!(f.iter().all(|x| x.is_finite()));
        assert_eq!(v.stern.z_ds, 4.0 * v.data.hydro.z_ds);
    }
}
