//! Restoring forces of weight and buoyancy, -g(eta) of Eq 4.27 (docs/model.md Sec. 5; the Y term as in
//! Eq 4.27, decision 6).

use super::Wrench;
use crate::physics::state::State;
use crate::physics::vessel::Vessel;

/// X_HS..N_HS of docs/model.md Sec. 5.
#[inline]
pub fn hydrostatics(vessel: &Vessel, s: &State) -> Wrench {
    let (w, b) = (vessel.w, vessel.b);
    let [xg, yg, zg] = vessel.data.cg;
    let [xb, yb, zb] = vessel.data.cb;
    let (sth, cth) = s.theta.sin_cos();
    let (sph, cph) = s.phi.sin_cos();
    let wb = w - b;
    let mx = xg * w - xb * b;
    let my = yg * w - yb * b;
    let mz = zg * w - zb * b;
    Wrench::new(
        -wb * sth,
        wb * cth * sph,
        wb * cth * cph,
        my * cth * cph - mz * cth * sph,
        -mx * cth * cph - mz * sth,
        mx * cth * sph - my * sth,
    )
}
