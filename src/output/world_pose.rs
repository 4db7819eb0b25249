//! The boat's pose in Foxglove's z-up frames, for the `/tf` topic of `trace.mcap`
//! (docs/traces.md gives the same conversion for readers of the file).

use crate::physics::sample::Sample;

/// The parent frame of `/tf`: earth-fixed, z up (x0, -y0, -z0 of the model's earth frame).
pub const WORLD_FRAME: &str = "world";
/// The child frame of `/tf`: the boat's body frame turned z up (x forward, y to port, z up).
pub const BOAT_FRAME: &str = "boat";

/// The boat's pose in Foxglove's z-up convention (docs/traces.md).
///
/// The model's earth frame is x0 along the initial course, y0 to starboard, z0 down; its body
/// frame x forward, y to starboard, z down, with the attitude R = Rz(psi) Ry(theta) Rx(phi). Both
/// are turned half a turn about x (C = diag(1, -1, -1)): `world` has x along the initial
/// course, y to port, z up, and `boat` has x forward, y to port, z up. Then the translation is
/// (x0, -y0, -z0) and the rotation C R C = Rz(-psi) Ry(-theta) Rx(phi), whose quaternion is the
/// model's q = (w, x, y, z) with y and z negated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldPose {
    /// Position of the boat's origin in `world` [m].
    pub translation: [f64; 3],
    /// Orientation of `boat` in `world`, unit quaternion `[x, y, z, w]`.
    pub rotation: [f64; 4],
}

/// The [`WorldPose`] of sample `s`.
pub fn world_pose(s: &Sample) -> WorldPose {
    let (sf, cf) = (0.5 * s.phi).sin_cos();
    let (st, ct) = (0.5 * s.theta).sin_cos();
    let (sp, cp) = (0.5 * s.psi).sin_cos();
    // q = qz(psi) qy(theta) qx(phi), the model's body-to-earth rotation.
    let w = cf * ct * cp + sf * st * sp;
    let x = sf * ct * cp - cf * st * sp;
    let y = cf * st * cp + sf * ct * sp;
    let z = cf * ct * sp - sf * st * cp;
    WorldPose {
        translation: [s.x0, -s.y0, -s.z0],
        rotation: [x, -y, -z, w],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_flight_on_course_zero_is_the_identity_turned_z_up() {
        let s = Sample {
            x0: 10.0,
            y0: 2.0,
            z0: 200.0,
            ..Sample::default()
        };
        let p = world_pose(&s);
        assert_eq!(p.translation, [10.0, -2.0, -200.0]);
        assert_eq!(p.rotation, [0.0, -0.0, -0.0, 1.0]);
    }

    /// Heading to starboard (psi > 0) turns the nose clockwise seen from above: in the z-up
    /// world that is a negative rotation about z; nose up (theta > 0) points the nose to +z.
    #[test]
    fn heading_and_pitch_point_the_nose_where_expected() {
        let rotate = |q: [f64; 4], v: [f64; 3]| {
            let [x, y, z, w] = q;
            let r = [
                [
                    1.0 - 2.0 * (y * y + z * z),
                    2.0 * (x * y - w * z),
                    2.0 * (x * z + w * y),
                ],
                [
                    2.0 * (x * y + w * z),
                    1.0 - 2.0 * (x * x + z * z),
                    2.0 * (y * z - w * x),
                ],
                [
                    2.0 * (x * z - w * y),
                    2.0 * (y * z + w * x),
                    1.0 - 2.0 * (x * x + y * y),
                ],
            ];
            r.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
        };
        let (psi, theta) = (0.7_f64, 0.2_f64);
        let s = Sample {
            psi,
            theta,
            phi: 0.3,
            ..Sample::default()
        };
        let nose = rotate(world_pose(&s).rotation, [1.0, 0.0, 0.0]);
        let expected = [
            psi.cos() * theta.cos(),
            -psi.sin() * theta.cos(),
            theta.sin(),
        ];
        for (a, b) in nose.iter().zip(expected) {
            assert!((a - b).abs() < 1e-15, "{nose:?} vs {expected:?}");
        }
    }
}
