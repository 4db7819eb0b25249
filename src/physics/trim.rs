//! Neutral level flight (ISO 13643-5, 3.3): the stern-plane angle, pitch, heave velocity and
//! shaft speed for which the boat runs straight at a given speed without changing depth.
//!
//! At surge speed u (v = p = q = r = 0, rudder 0, bow planes at a given angle) the unknowns
//! x = [delta_s, theta, w, n, phi] solve
//! ```text
//! X(x) = 0,   Z(x) = 0,   M(x) = 0,   z0_dot(x) = 0,   K(x) = 0
//! ```
//! with X, Z, K, M the total right-hand side F of docs/model.md Sec. 2 at t = 0 with a sail history
//! holding the state's own vFW (0 here), and z0_dot the depth rate of docs/model.md Sec. 11
//! (-u sin theta + w cos theta cos phi at v = 0). Newton's method with a central-difference
//! Jacobian, the equations scaled to be dimensionless: X and Z by P2 u^2, K and M by P3 u^2,
//! z0_dot by u.
//!
//! The heel phi is the fifth unknown, beyond ISO's four, because the propeller torque
//! (K = -Q, about -94 kN m at 16 kn for Flipper Topolino) is otherwise unbalanced: started at
//! phi = 0 the boat rolls, the roll transient seeds its slow yaw divergence, and after a few
//! minutes it turns and leaves its depth (20 m in 300 s at 16 kn). With the heel (-1.5 deg there)
//! F = 0 in all six components for this vessel and the run holds depth to well under a
//! millimetre. Y and N are not trimmed (no rudder or sway unknown): a vessel with non-zero
//! `Y_star`/`N_star` would still turn. At the heel the heave velocity has a small sideways earth
//! component, so y0 drifts slowly (about 0.7 m in 300 s at 16 kn).

use nalgebra::{SMatrix, SVector};

type Vector5 = SVector<f64, 5>;
type Matrix5 = SMatrix<f64, 5, 5>;

use super::dynamics::{Commands, Model, ModelOptions, kinematics};
use super::forces::planes::unmix;
use super::state::State;
use super::units::KNOT;
use super::vessel::Vessel;

pub use super::neutral::{NeutralTrim, TrimError, TrimFailure};

/// Newton stops when the largest scaled residual is below this.
const TOL: f64 = 1e-13;
/// A solution is accepted when the largest scaled residual is below this.
const ACCEPT: f64 = 1e-9;
const MAX_ITERATIONS: u32 = 50;

/// Solves the neutral level flight at `speed_mps` with the bow planes at `bow_rad` (see the
/// module docs). Fails with a [`TrimError`] when Newton's method does not converge or
/// the solution needs the stern planes beyond delta_max, the shaft beyond n_max or a pitch beyond
/// 45 deg.
///
/// A vessel remembers the trims it solved ([`super::neutral::TrimCache`]): the same vessel,
/// speed, bow-plane angle and options give the remembered result, bit for bit the one a new
/// solve would give.
pub fn neutral_level_flight(
    vessel: &Vessel,
    speed_mps: f64,
    bow_rad: f64,
    options: ModelOptions,
) -> Result<NeutralTrim, TrimError> {
    let key = [speed_mps.to_bits(), bow_rad.to_bits(), options_key(options)];
    vessel
        .trims
        .get_or_solve(key, || solve(vessel, speed_mps, bow_rad, options))
}

/// The model options as one number for [`super::neutral::TrimKey`] (every field: a new option
/// is a compile error here until it is part of the key).
fn options_key(options: ModelOptions) -> u64 {
    let ModelOptions {
        cross_flow,
        vortex,
        vortex_heave_sign,
        torque_limiter,
    } = options;
    u64::from(cross_flow)
        | u64::from(vortex) << 1
        | (vortex_heave_sign as u64) << 2
        | (torque_limiter as u64) << 10
}

/// [`neutral_level_flight`] without the memo.
fn solve(
    vessel: &Vessel,
    speed_mps: f64,
    bow_rad: f64,
    options: ModelOptions,
) -> Result<NeutralTrim, TrimError> {
    let fail = |reason| TrimError {
        speed_kn: speed_mps / KNOT,
        bow_deg: bow_rad.to_degrees(),
        reason,
    };
    if !(speed_mps > 0.0 && speed_mps.is_finite()) {
        return Err(fail(TrimFailure::NoSpeed));
    }
    let u = speed_mps;
    let eqs = Equations {
        vessel,
        options,
        u,
        bow: bow_rad,
    };
    let mut x = Vector5::from([0.0, 0.0, 0.0, vessel.rpm_for_speed(u), 0.0]);
    let mut r = eqs.residual(&x);
    let mut norm = r.amax();
    let mut iterations = 0;
    while norm > TOL && iterations < MAX_ITERATIONS {
        iterations += 1;
        let Some(dx) = eqs.jacobian(&x).lu().solve(&(-r)) else {
            break;
        };
        // Backtracking: halve the step until the residual decreases.
        let mut lambda = 1.0;
        let mut improved = false;
        for _ in 0..30 {
            let trial = x + dx * lambda;
            let rt = eqs.residual(&trial);
            if rt.amax() < norm {
                (x, r, norm) = (trial, rt, rt.amax());
                improved = true;
                break;
            }
            lambda *= 0.5;
        }
        if !improved {
            break;
        }
    }
    if norm.is_nan() || norm > ACCEPT {
        return Err(fail(TrimFailure::NotConverged {
            iterations,
            residual: norm,
        }));
    }
    let [ds, theta, w, n, phi] = [x[0], x[1], x[2], x[3], x[4]];
    let cs = &vessel.data.control_surfaces;
    if ds.abs() > cs.delta_max {
        return Err(fail(TrimFailure::PlaneLimit {
            ds_deg: ds.to_degrees(),
            limit_deg: cs.delta_max.to_degrees(),
        }));
    }
    if theta.abs() > std::f64::consts::FRAC_PI_4 {
        return Err(fail(TrimFailure::PitchLimit {
            theta_deg: theta.to_degrees(),
        }));
    }
    let n_max = vessel.data.propeller.n_max_rpm;
    if n.abs() > n_max {
        return Err(fail(TrimFailure::RpmLimit {
            rpm: n,
            limit_rpm: n_max,
        }));
    }
    Ok(NeutralTrim {
        speed_mps: u,
        bow_rad,
        ds_rad: ds,
        theta_rad: theta,
        w_mps: w,
        rpm: n,
        phi_rad: phi,
        residual: norm,
        iterations,
    })
}

/// The four scaled trim equations at one speed.
struct Equations<'v> {
    vessel: &'v Vessel,
    options: ModelOptions,
    u: f64,
    bow: f64,
}

impl Equations<'_> {
    /// The straight, level state of the unknowns x = [delta_s, theta, w, n].
    fn state(&self, x: &Vector5) -> State {
        let config = self.vessel.data.control_surfaces.stern_configuration;
        State {
            u: self.u,
            w: x[2],
            theta: x[1],
            phi: x[4],
            delta: unmix(config, 0.0, x[0]),
            delta_b: self.bow,
            n: x[3],
            ..State::default()
        }
    }

    /// [X/(P2 u^2), Z/(P2 u^2), M/(P3 u^2), z0_dot/u].
    fn residual(&self, x: &Vector5) -> Vector5 {
        let s = self.state(x);
        let y = s.to_vector();
        let commands = Commands {
            delta: s.delta,
            delta_b: s.delta_b,
            n: s.n,
            ..Commands::default()
        };
        let model = Model::new(self.vessel, self.options, commands, &y);
        let f = model.forces(0.0, &s).total();
        let uu = self.u * self.u;
        let z0_dot = kinematics(&s)[5];
        Vector5::from([
            f[0] / (self.vessel.p2 * uu),
            f[2] / (self.vessel.p2 * uu),
            f[4] / (self.vessel.p3 * uu),
            z0_dot / self.u,
            f[3] / (self.vessel.p3 * uu),
        ])
    }

    /// Central-difference Jacobian of [`Equations::residual`].
    fn jacobian(&self, x: &Vector5) -> Matrix5 {
        let h = [1e-6, 1e-6, 1e-6 * self.u, 1e-6 * x[3].abs().max(1.0), 1e-6];
        let mut jac = Matrix5::zeros();
        for (j, hj) in h.iter().enumerate() {
            let mut plus = *x;
            let mut minus = *x;
            plus[j] += hj;
            minus[j] -= hj;
            let column = (self.residual(&plus) - self.residual(&minus)) / (2.0 * hj);
            jac.set_column(j, &column);
        }
        jac
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::flipper;

    #[test]
    fn a_remembered_trim_is_the_solved_one_and_keyed_by_every_argument() {
        let v = flipper();
        let options = ModelOptions::default();
        let u = 8.0 * KNOT;
        assert!(v.trims.is_empty());
        let first = neutral_level_flight(&v, u, 0.0, options).expect("trims at 8 kn");
        assert_eq!(v.trims.len(), 1);
        assert_eq!(first, solve(&v, u, 0.0, options).unwrap());
        // remembered: bit for bit the same, no new entry
        let again = neutral_level_flight(&v, u, 0.0, options).unwrap();
        assert_eq!(again.ds_rad.to_bits(), first.ds_rad.to_bits());
        assert_eq!(again.rpm.to_bits(), first.rpm.to_bits());
        assert_eq!(v.trims.len(), 1);
        // every argument is part of the key
        let other_speed = neutral_level_flight(&v, 10.0 * KNOT, 0.0, options).unwrap();
        assert_ne!(other_speed.rpm, first.rpm);
        let bow = neutral_level_flight(&v, u, 5f64.to_radians(), options).unwrap();
        assert_ne!(bow.ds_rad, first.ds_rad);
        let linear = ModelOptions {
            cross_flow: false,
            ..options
        };
        let off = neutral_level_flight(&v, u, 0.0, linear).unwrap();
        assert_eq!(off, solve(&v, u, 0.0, linear).unwrap());
        assert_eq!(v.trims.len(), 4);
        // failures are remembered as failures
        assert!(neutral_level_flight(&v, 0.0, 0.0, options).is_err());
        assert!(neutral_level_flight(&v, 0.0, 0.0, options).is_err());
        assert_eq!(v.trims.len(), 5);
        // a clone (the start of a changed vessel) remembers nothing
        assert!(v.clone().trims.is_empty());
    }
}
