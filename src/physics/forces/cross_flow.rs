//! Non-linear cross-flow drag of the hull, the strip integral of Eq 4.28-4.29 evaluated with the
//! trapezoid rule of Eq 5.1 over the hull sections (docs/model.md Sec. 6, decision 20). There is no X or
//! K part; heights go with Y and N, breadths with Z and M.

use super::Wrench;
use crate::physics::state::State;
use crate::physics::vessel::Vessel;

/// Y_CF, Z_CF, M_CF, N_CF of docs/model.md Sec. 6 with drag coefficient `cd` (0 switches it off).
#[inline]
pub fn cross_flow(vessel: &Vessel, s: &State, cd: f64) -> Wrench {
    if cd == 0.0 {
        return Wrench::zeros();
    }
    let xs = &vessel.section_x;
    let sections = &vessel.data.hull_sections;
    // Integrands at section i: fy = h v_i U_i, fz = b w_i U_i, and their x-moments.
    let at = |i: usize| {
        let x = xs[i];
        let vi = s.v + x * s.r;
        let wi = s.w - x * s.q;
        let ui = (vi * vi + wi * wi).sqrt();
        let fy = sections[i].height * vi * ui;
        let fz = sections[i].breadth * wi * ui;
        (x, fy, fz, x * fy, x * fz)
    };
    let (mut iy, mut iz, mut ixy, mut ixz) = (0.0, 0.0, 0.0, 0.0);
    let mut prev = at(0);
    for i in 1..xs.len() {
        let cur = at(i);
        let half_dx = 0.5 * (cur.0 - prev.0);
        iy += half_dx * (prev.1 + cur.1);
        iz += half_dx * (prev.2 + cur.2);
        ixy += half_dx * (prev.3 + cur.3);
        ixz += half_dx * (prev.4 + cur.4);
        prev = cur;
    }
    let k = 0.5 * vessel.data.rho * cd;
    Wrench::new(0.0, -k * iy, -k * iz, 0.0, k * ixz, -k * ixy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::testing::flipper;
    use approx::assert_relative_eq;

    #[test]
    fn pure_sway_gives_the_area_integral() {
        // v alone: v_i = v, U_i = |v|; Y = -rho/2 Cd v|v| Trap[h] and N = -rho/2 Cd v|v| Trap[x h].
        let vessel = flipper();
        let s = State {
            v: 0.4,
            ..State::default()
        };
        let f = cross_flow(&vessel, &s, 0.7);
        let (mut area, mut moment) = (0.0, 0.0);
        let xs = &vessel.section_x;
        let h: Vec<f64> = vessel.data.hull_sections.iter().map(|s| s.height).collect();
        for i in 0..xs.len() - 1 {
            let dx = xs[i + 1] - xs[i];
            area += dx * (h[i] + h[i + 1]) / 2.0;
            moment += dx * (xs[i] * h[i] + xs[i + 1] * h[i + 1]) / 2.0;
        }
        let k = 0.5 * 1025.0 * 0.7 * 0.4 * 0.4;
        assert_relative_eq!(f[1], -k * area, max_relative = 1e-12);
        assert_relative_eq!(f[5], -k * moment, max_relative = 1e-12);
        assert_eq!([f[0], f[2], f[3], f[4]], [0.0, 0.0, 0.0, 0.0]);
        // The lateral area of this hull is about 380 m^2 (41 circular sections, D = 7.3 m, 62 m).
        assert!((370.0..390.0).contains(&area), "{area}");
    }

    #[test]
    fn heave_drag_opposes_the_motion() {
        let vessel = flipper();
        let f = cross_flow(
            &vessel,
            &State {
                w: 0.3,
                ..State::default()
            },
            0.7,
        );
        assert!(f[2] < 0.0);
        let f = cross_flow(
            &vessel,
            &State {
                w: -0.3,
                ..State::default()
            },
            0.7,
        );
        assert!(f[2] > 0.0);
    }

    #[test]
    fn check_value_c2_cross_flow_part() {
        // docs/model.md Appendix, C2 split: [0, -38936.5317, 4619.180887, 0, 24066.64068, -364710.5935].
        let vessel = flipper();
        let s = State {
            v: 0.5,
            w: -0.08,
            q: -0.003,
            r: 0.012,
            ..State::default()
        };
        let f = cross_flow(&vessel, &s, vessel.data.cd);
        let want = [
            0.0,
            -38936.5317,
            4619.180887,
            0.0,
            24066.64068,
            -364710.5935,
        ];
        for i in 0..6 {
            assert_relative_eq!(f[i], want[i], max_relative = 1e-9, epsilon = 1e-9);
        }
    }

    #[test]
    fn zero_cd_switches_it_off() {
        let vessel = flipper();
        let s = State {
            v: 0.5,
            w: -0.08,
            r: 0.01,
            ..State::default()
        };
        assert_eq!(cross_flow(&vessel, &s, 0.0), Wrench::zeros());
    }
}
