//! Flooding of one compartment through a hole (docs/model.md Sec. 16.5).

/// Inflow V_f_dot [m^3/s] through a hole of area `hole_area` [m^2] with discharge coefficient
/// `hole_cd` at depth `z` [m], into a compartment at atmospheric pressure holding `v_f` of its
/// `v_c` [m^3]: C_h A_h sqrt(2 g z) when A_h > 0, z > 0 and V_f < V_c, else 0.
#[inline]
pub fn inflow(hole_cd: f64, hole_area: f64, g: f64, z: f64, v_f: f64, v_c: f64) -> f64 {
    if hole_area > 0.0 && z > 0.0 && v_f < v_c {
        hole_cd * hole_area * (2.0 * g * z).sqrt()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_inflow_without_a_hole_above_the_surface_or_into_a_full_compartment() {
        assert_eq!(inflow(0.6, 0.0, 9.81, 100.0, 0.0, 250.0), 0.0);
        assert_eq!(inflow(0.6, 0.01, 9.81, -1.0, 0.0, 250.0), 0.0);
        assert_eq!(inflow(0.6, 0.01, 9.81, 100.0, 250.0, 250.0), 0.0);
        assert!(inflow(0.6, 0.01, 9.81, 100.0, 249.0, 250.0) > 0.0);
    }
}
