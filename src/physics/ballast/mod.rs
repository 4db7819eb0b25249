//! Ballast: emergency main-ballast blow and flooding (docs/model.md Sec. 16), a force contribution
//! with states of its own ([`crate::physics::contribution`]).
//!
//! - [`data`]: the vessel file's `ballast` section (docs/vessel-format.md Sec. 3.12);
//! - [`blow`]: air bank, blow valve and tank air of one tank group (Sec. 16.4);
//! - [`flood`]: inflow through a hole into one compartment (Sec. 16.5);
//! - [`commands`]: the valves and holes a casualty opens and closes, part of
//!   [`Commands`](crate::physics::dynamics::Commands);
//! - [`Ballast`]: the contribution: states (Sec. 16.3), point weights (Sec. 16.6), trace channels
//!   (Sec. 16.7).
//!
//! With every valve closed and no hole the ballast is at rest: its states keep their initial
//! values and it adds no force. A run whose control never drives the ballast
//! ([`Control::drives_ballast`](crate::physics::simulate::Control::drives_ballast)) therefore
//! leaves it out (see [`Contribution::at_rest_unless_commanded`]) and is, bit for bit, the run of
//! the vessel without the section.

pub mod blow;
pub mod commands;
pub mod data;
pub mod flood;

pub use commands::{BallastAction, BallastCommands};
pub use data::{
    AirBank, BallastData, Compartment, MAX_BALLAST_STATES, MAX_COMPARTMENTS, MAX_TANK_GROUPS,
    TankGroup,
};

use super::contribution::{Contribution, ExtraState};
use super::dynamics::Commands;
use super::forces::Wrench;
use super::state::State;
use super::vessel::Vessel;
use blow::{bank_state, sea_pressure, tank_air_mass, tank_air_rate, valve_flow};

/// Adds the [`Ballast`] of the vessel's `ballast` section, if it has one, to
/// [`Vessel::contributions`] (the loader does, after [`Vessel::new`]; so does anything that
/// derives a variant of a loaded vessel and wants to keep its ballast).
pub fn attach(vessel: &mut Vessel) {
    if let Some(b) = &vessel.data.ballast {
        let ballast = Ballast::new(b.clone(), vessel.data.rho, vessel.data.g);
        vessel.contributions.push(std::sync::Arc::new(ballast));
    }
}

/// Absolute tolerance of the bank air m_b [kg] (docs/model.md Sec. 16.3): the check values of
/// Sec. 16.8 and the mass bookkeeping (bank + tank + spilled = m_b0, with m_b and V_a integrated
/// separately) hold to 0.01 kg over a whole blow.
pub const ATOL_AIR_KG: f64 = 1e-4;
/// Absolute tolerance of the tank air volume V_a and the flooded volume V_f [m^3]: 1e-5 m^3 of
/// air at 20 bar is 2.4e-4 kg, of water 0.1 N.
pub const ATOL_VOLUME_M3: f64 = 1e-5;

/// The downward vertical in body axes, e_g = (-sin theta, cos theta sin phi, cos theta cos phi)
/// (docs/model.md Sec. 16.2).
#[inline]
pub fn down(s: &State) -> [f64; 3] {
    let (sth, cth) = s.theta.sin_cos();
    let (sph, cph) = s.phi.sin_cos();
    [-sth, cth * sph, cth * cph]
}

#[inline]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Depth of body point `a`, z_pt(a) = z0 + e_g . a [m] (docs/model.md Sec. 16.2).
#[inline]
pub fn point_depth(s: &State, e: &[f64; 3], a: &[f64; 3]) -> f64 {
    s.z0 + dot(e, a)
}

/// Depth rate of body point `a`, z_pt_dot(a) = e_g . (nu1 + omega x a) [m/s] (docs/model.md
/// Sec. 16.2).
#[inline]
pub fn point_depth_rate(s: &State, e: &[f64; 3], a: &[f64; 3]) -> f64 {
    let w = cross(&[s.p, s.q, s.r], a);
    dot(e, &[s.u + w[0], s.v + w[1], s.w + w[2]])
}

/// Adds a weight change `dw` [N] at body point `a` to `f`: F = dW e_g, M = a x F (docs/model.md
/// Sec. 16.6).
#[inline]
pub fn add_point_weight(f: &mut Wrench, dw: f64, e: &[f64; 3], a: &[f64; 3]) {
    let force = [dw * e[0], dw * e[1], dw * e[2]];
    let m = cross(a, &force);
    for i in 0..3 {
        f[i] += force[i];
        f[3 + i] += m[i];
    }
}

/// The ballast contribution of docs/model.md Sec. 16 for one vessel.
///
/// Its states, in file order (Sec. 16.3): per tank group m_b [kg] and V_a [m^3], then per
/// compartment V_f [m^3]. Its channels (Sec. 16.7): per group `blown_<group>_m3` and
/// `air_<group>_kg`, per compartment `flooded_<compartment>_m3`, then `weight_change_kN`.
#[derive(Debug, Clone)]
pub struct Ballast {
    data: BallastData,
    rho_g: f64,
    g: f64,
    /// m_b0 per tank group [kg].
    full: Vec<f64>,
    states: Vec<ExtraState>,
    channels: Vec<String>,
}

/// The rates of one tank group's states and what they follow from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupRates {
    /// Sea pressure at the tank point p_s [Pa].
    pub p_s: f64,
    /// Its rate [Pa/s].
    pub p_s_dot: f64,
    /// Bank pressure p_b [Pa].
    pub p_b: f64,
    /// Valve mass flow m_dot [kg/s] (m_b_dot = -m_dot).
    pub m_dot: f64,
    /// V_a_dot [m^3/s], after the clamp.
    pub v_a_dot: f64,
}

impl Ballast {
    /// The contribution of `data` in water of density `rho` [kg/m^3] under gravity `g` [m/s^2].
    ///
    /// # Panics
    /// When `data` has more than [`MAX_TANK_GROUPS`] groups or [`MAX_COMPARTMENTS`]
    /// compartments (the loader rejects such a file).
    pub fn new(data: BallastData, rho: f64, g: f64) -> Ballast {
        assert!(
            data.tanks.len() <= MAX_TANK_GROUPS && data.compartments.len() <= MAX_COMPARTMENTS,
            "at most {MAX_TANK_GROUPS} tank groups and {MAX_COMPARTMENTS} compartments"
        );
        let mut states = Vec::new();
        let mut channels = Vec::new();
        for t in &data.tanks {
            states.push(ExtraState {
                name: format!("air_{}_kg", t.name),
                atol: ATOL_AIR_KG,
            });
            states.push(ExtraState {
                name: format!("blown_{}_m3", t.name),
                atol: ATOL_VOLUME_M3,
            });
            channels.push(format!("blown_{}_m3", t.name));
            channels.push(format!("air_{}_kg", t.name));
        }
        for c in &data.compartments {
            states.push(ExtraState {
                name: format!("flooded_{}_m3", c.name),
                atol: ATOL_VOLUME_M3,
            });
            channels.push(format!("flooded_{}_m3", c.name));
        }
        channels.push("weight_change_kN".to_string());
        Ballast {
            full: data.tanks.iter().map(|t| blow::full_mass(&t.air)).collect(),
            data,
            rho_g: rho * g,
            g,
            states,
            channels,
        }
    }

    /// The section this contribution was made from.
    pub fn data(&self) -> &BallastData {
        &self.data
    }

    /// The air of the full bank of group `k`, m_b0 [kg].
    pub fn full_bank(&self, k: usize) -> f64 {
        self.full[k]
    }

    /// The rates of group `k` at state `s` with bank air `m_b` and tank air volume `v_a`, its
    /// valve open or not (docs/model.md Sec. 16.4).
    pub fn group_rates(&self, k: usize, s: &State, open: bool, m_b: f64, v_a: f64) -> GroupRates {
        let tank = &self.data.tanks[k];
        let e = down(s);
        let (p_s, p_s_dot) = sea_pressure(
            self.rho_g,
            point_depth(s, &e, &tank.at),
            point_depth_rate(s, &e, &tank.at),
        );
        let (p_b, t_b) = bank_state(&tank.air, self.full[k], m_b);
        let m_dot = if open {
            valve_flow(&tank.air, p_b, t_b, p_s)
        } else {
            0.0
        };
        let v_a_dot = tank_air_rate(
            m_dot,
            v_a,
            tank.volume,
            p_s,
            p_s_dot,
            self.data.sea_temperature,
        );
        GroupRates {
            p_s,
            p_s_dot,
            p_b,
            m_dot,
            v_a_dot,
        }
    }

    /// The air of group `k` that has spilled out of its tank so far, m_spill = m_b0 - m_b -
    /// p_s clamp(V_a, 0, V_k)/(R_g T_s) [kg] (docs/model.md Sec. 16.4), at state `s` with the
    /// contribution's states `x`.
    pub fn spilled_air(&self, k: usize, s: &State, x: &[f64]) -> f64 {
        let tank = &self.data.tanks[k];
        let e = down(s);
        let (p_s, _) = sea_pressure(self.rho_g, point_depth(s, &e, &tank.at), 0.0);
        self.full[k]
            - x[2 * k]
            - tank_air_mass(x[2 * k + 1], tank.volume, p_s, self.data.sea_temperature)
    }

    /// Index of compartment `c`'s state in the contribution's states.
    #[inline]
    fn flooded_index(&self, c: usize) -> usize {
        2 * self.data.tanks.len() + c
    }
}

impl Contribution for Ballast {
    fn name(&self) -> &str {
        "ballast"
    }

    fn states(&self) -> &[ExtraState] {
        &self.states
    }

    /// Banks full, tanks full of water, no flooding (docs/model.md Sec. 16.3).
    fn initial(&self, _s: &State, x: &mut [f64]) {
        for (k, m_b0) in self.full.iter().enumerate() {
            x[2 * k] = *m_b0;
            x[2 * k + 1] = 0.0;
        }
        for c in 0..self.data.compartments.len() {
            x[self.flooded_index(c)] = 0.0;
        }
    }

    fn evaluate(
        &self,
        _t: f64,
        s: &State,
        commands: &Commands,
        x: &[f64],
        f: &mut Wrench,
        dx: &mut [f64],
    ) {
        let e = down(s);
        let cmd = &commands.ballast;
        for (k, tank) in self.data.tanks.iter().enumerate() {
            let r = self.group_rates(k, s, cmd.blow[k], x[2 * k], x[2 * k + 1]);
            dx[2 * k] = -r.m_dot;
            dx[2 * k + 1] = r.v_a_dot;
            let v_a = x[2 * k + 1].clamp(0.0, tank.volume);
            add_point_weight(f, -self.rho_g * v_a, &e, &tank.at);
        }
        for (c, comp) in self.data.compartments.iter().enumerate() {
            let i = self.flooded_index(c);
            dx[i] = flood::inflow(
                comp.hole_cd,
                cmd.hole_area_m2[c],
                self.g,
                point_depth(s, &e, &comp.at),
                x[i],
                comp.volume,
            );
            let v_f = x[i].clamp(0.0, comp.volume);
            add_point_weight(f, self.rho_g * v_f, &e, &comp.at);
        }
    }

    fn channels(&self) -> &[String] {
        &self.channels
    }

    fn channel_values(&self, _s: &State, x: &[f64], out: &mut [f64]) {
        let mut weight = 0.0;
        for (k, tank) in self.data.tanks.iter().enumerate() {
            let v_a = x[2 * k + 1].clamp(0.0, tank.volume);
            out[2 * k] = v_a;
            out[2 * k + 1] = x[2 * k];
            weight -= self.rho_g * v_a;
        }
        for (c, comp) in self.data.compartments.iter().enumerate() {
            let i = self.flooded_index(c);
            let v_f = x[i].clamp(0.0, comp.volume);
            out[i] = v_f;
            weight += self.rho_g * v_f;
        }
        out[self.states.len()] = weight / 1000.0;
    }

    fn at_rest_unless_commanded(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests;
