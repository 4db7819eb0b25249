//! The emergency blow of one main-ballast-tank group (docs/model.md Sec. 16.4): the isentropic
//! expansion of the air bank, the choked and subsonic flow through the blow valve against the sea
//! pressure at the tank, and the volume of the air in the tank with its rate clamp.

use super::data::AirBank;

/// Atmospheric pressure p_atm [Pa] (docs/model.md Sec. 16.1).
pub const P_ATM: f64 = 101_325.0;
/// Gas constant of air R_g [J/(kg K)].
pub const R_AIR: f64 = 287.05;
/// Ratio of specific heats of air gamma [-].
pub const GAMMA: f64 = 1.4;
/// Critical pressure ratio Pi_c = (2/(gamma+1))^(gamma/(gamma-1)) [-].
pub const PI_CRITICAL: f64 = 0.528_281_787_717_174_2;
/// Choked-flow factor C_ch = (2/(gamma+1))^((gamma+1)/(2(gamma-1))) [-].
pub const C_CHOKED: f64 = 0.578_703_703_703_703_7;
/// Pressure ratio Pi_l above which the valve flow falls linearly to zero at Pi = 1 [-]
/// (docs/model.md Sec. 16.4: keeps the right-hand side Lipschitz near exhaustion).
pub const PI_LINEAR: f64 = 0.99;

/// The air of the full bank, m_b0 = p_b0 V_b/(R_g T_b0) [kg] (docs/model.md Sec. 16.3).
pub fn full_mass(air: &AirBank) -> f64 {
    air.pressure * air.bottle_volume / (R_AIR * air.temperature)
}

/// Sea pressure p_s and its rate at a body point at depth `z` [m] moving down at `z_dot` [m/s]:
/// p_s = p_atm + rho g max(z, 0), p_s_dot = rho g z_dot when z > 0, else 0 (docs/model.md
/// Sec. 16.4). `rho_g` is rho g [N/m^3]. Returns (p_s [Pa], p_s_dot [Pa/s]).
#[inline]
pub fn sea_pressure(rho_g: f64, z: f64, z_dot: f64) -> (f64, f64) {
    if z > 0.0 {
        (P_ATM + rho_g * z, rho_g * z_dot)
    } else {
        (P_ATM, 0.0)
    }
}

/// Pressure p_b [Pa] and temperature T_b [K] of a bank that has `m_b` [kg] left of its full
/// `m_b0` (isentropic expansion, docs/model.md Sec. 16.4).
#[inline]
pub fn bank_state(air: &AirBank, m_b0: f64, m_b: f64) -> (f64, f64) {
    let ratio = m_b.max(0.0) / m_b0;
    let t_ratio = ratio.powf(GAMMA - 1.0);
    (air.pressure * ratio * t_ratio, air.temperature * t_ratio)
}

/// sqrt(2 gamma/((gamma-1) R_g T_b) (Pi^(2/gamma) - Pi^((gamma+1)/gamma))): the subsonic mass
/// flux per unit of Cv Av p_b [1/(m/s)].
#[inline]
fn subsonic(pi: f64, t_b: f64) -> f64 {
    let a = pi.powf(2.0 / GAMMA);
    let b = a * pi.powf((GAMMA - 1.0) / GAMMA);
    (2.0 * GAMMA / ((GAMMA - 1.0) * R_AIR * t_b) * (a - b)).sqrt()
}

/// Mass flow m_dot [kg/s] through an open blow valve from a bank at `p_b`, `t_b` into sea
/// pressure `p_s` (docs/model.md Sec. 16.4): zero for Pi = p_s/p_b >= 1 (no reverse flow, and an
/// empty bank), choked for Pi <= Pi_c, subsonic up to Pi_l, then linear down to zero at Pi = 1.
#[inline]
pub fn valve_flow(air: &AirBank, p_b: f64, t_b: f64, p_s: f64) -> f64 {
    if p_b.is_nan() || p_b <= p_s {
        return 0.0;
    }
    let pi = p_s / p_b;
    let k = air.valve_cd * air.valve_area * p_b;
    if pi <= PI_CRITICAL {
        k * (GAMMA / (R_AIR * t_b)).sqrt() * C_CHOKED
    } else if pi <= PI_LINEAR {
        k * subsonic(pi, t_b)
    } else {
        k * subsonic(PI_LINEAR, t_b) * (1.0 - pi) / (1.0 - PI_LINEAR)
    }
}

/// Rate of the air volume in the tank V_a_dot [m^3/s] (docs/model.md Sec. 16.4): the air coming
/// in, `m_dot` [kg/s] at sea pressure `p_s` and temperature `t_s`, and the expansion of the air
/// already there as the sea pressure changes at `p_s_dot`; clamped to 0 when it would push V_a
/// beyond the tank volume `v_k` (the air spills out of the flood holes) or below 0.
#[inline]
pub fn tank_air_rate(m_dot: f64, v_a: f64, v_k: f64, p_s: f64, p_s_dot: f64, t_s: f64) -> f64 {
    let rate = (R_AIR * t_s * m_dot - v_a * p_s_dot) / p_s;
    if (v_a >= v_k && rate > 0.0) || (v_a <= 0.0 && rate < 0.0) {
        0.0
    } else {
        rate
    }
}

/// Mass of the air in a tank holding `v_a` [m^3] at sea pressure `p_s` and temperature `t_s`,
/// p_s clamp(V_a, 0, V_k)/(R_g T_s) [kg].
#[inline]
pub fn tank_air_mass(v_a: f64, v_k: f64, p_s: f64, t_s: f64) -> f64 {
    p_s * v_a.clamp(0.0, v_k) / (R_AIR * t_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_ratio_and_choked_factor_follow_from_gamma() {
        let g = GAMMA;
        assert!((PI_CRITICAL - (2.0 / (g + 1.0)).powf(g / (g - 1.0))).abs() < 1e-15);
        assert!((C_CHOKED - (2.0 / (g + 1.0)).powf((g + 1.0) / (2.0 * (g - 1.0)))).abs() < 1e-15);
        // docs/model.md Sec. 16.1 prints them to 6 digits
        assert!((PI_CRITICAL - 0.528282).abs() < 5e-7);
        assert!((C_CHOKED - 0.578704).abs() < 5e-7);
    }

    fn bank() -> AirBank {
        AirBank {
            bottle_volume: 2.0,
            pressure: 25e6,
            temperature: 288.15,
            valve_area: 0.0008,
            valve_cd: 0.8,
        }
    }

    #[test]
    fn valve_flow_is_continuous_across_its_three_regimes() {
        let air = bank();
        let (p_b, t_b) = (1e6, 250.0);
        for pi in [PI_CRITICAL, PI_LINEAR] {
            let below = valve_flow(&air, p_b, t_b, p_b * pi * (1.0 - 1e-12));
            let above = valve_flow(&air, p_b, t_b, p_b * pi * (1.0 + 1e-12));
            assert!(
                (below - above).abs() <= 1e-9 * below,
                "{pi}: {below} vs {above}"
            );
        }
        assert_eq!(valve_flow(&air, p_b, t_b, p_b), 0.0);
        assert_eq!(valve_flow(&air, p_b, t_b, 2.0 * p_b), 0.0);
        assert_eq!(valve_flow(&air, 0.0, 0.0, P_ATM), 0.0);
        // linear fall-off: half way between Pi_l and 1 is half of m_dot(Pi_l)
        let at_l = valve_flow(&air, p_b, t_b, p_b * PI_LINEAR);
        let half = valve_flow(&air, p_b, t_b, p_b * (1.0 + PI_LINEAR) / 2.0);
        assert!((half - at_l / 2.0).abs() < 1e-12 * at_l);
    }

    #[test]
    fn the_tank_rate_clamps_at_full_and_empty_and_expands_with_falling_pressure() {
        let (p_s, t_s) = (2e6, 288.15);
        assert!(tank_air_rate(10.0, 50.0, 110.0, p_s, 0.0, t_s) > 0.0);
        assert_eq!(tank_air_rate(10.0, 110.0, 110.0, p_s, 0.0, t_s), 0.0);
        assert_eq!(tank_air_rate(0.0, 0.0, 110.0, p_s, 1e4, t_s), 0.0);
        // rising (p_s falling) with the valve closed: the air expands, V_a p_s stays constant
        let rate = tank_air_rate(0.0, 50.0, 110.0, p_s, -1e4, t_s);
        assert!((rate - 50.0 * 1e4 / p_s).abs() < 1e-15);
        // diving with a full tank: the air is compressed, the clamp does not hold it
        assert!(tank_air_rate(0.0, 110.0, 110.0, p_s, 1e4, t_s) < 0.0);
    }
}
