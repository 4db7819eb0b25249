//! Rigid-body velocity terms of the equations about an origin that is not the CG (Eq 4.9-4.14),
//! moved to the right-hand side with the sign changed (docs/model.md Sec. 3.2). Their acceleration
//! terms are in the inertia matrix A.

use super::Wrench;
use crate::physics::state::State;
use crate::physics::vessel::Vessel;

/// X_RB..N_RB of docs/model.md Sec. 3.2.
#[inline]
pub fn rigid_body(vessel: &Vessel, s: &State) -> Wrench {
    let m = vessel.data.mass;
    let [xg, yg, zg] = vessel.data.cg;
    let [ixx, iyy, izz] = vessel.i_diag;
    let [ixy, izx, iyz] = vessel.i_prod;
    let (u, v, w, p, q, r) = (s.u, s.v, s.w, s.p, s.q, s.r);
    Wrench::new(
        m * (v * r - w * q + xg * (q * q + r * r) - yg * p * q - zg * p * r),
        m * (w * p - u * r + yg * (r * r + p * p) - zg * q * r - xg * q * p),
        m * (u * q - v * p + zg * (p * p + q * q) - xg * r * p - yg * r * q),
        -(izz - iyy) * q * r + izx * p * q
            - iyz * (r * r - q * q)
            - ixy * p * r
            - m * (yg * (v * p - u * q) - zg * (u * r - w * p)),
        -(ixx - izz) * r * p + ixy * q * r
            - izx * (p * p - r * r)
            - iyz * q * p
            - m * (zg * (w * q - v * r) - xg * (v * p - u * q)),
        -(iyy - ixx) * p * q + iyz * r * p
            - ixy * (q * q - p * p)
            - izx * r * q
            - m * (xg * (u * r - w * p) - yg * (w * q - v * r)),
    )
}
