//! The `ballast` section of a vessel file in SI units (docs/vessel-format.md Sec. 3.12): the
//! main-ballast-tank groups with their air banks and blow valves, and the floodable compartments.
//! Plain data: the vessel holds it (`VesselData::ballast`) without depending on the model.

/// Most main-ballast-tank groups a vessel may have (the size of
/// [`BallastCommands::blow`](super::BallastCommands::blow)).
pub const MAX_TANK_GROUPS: usize = 4;

/// Most floodable compartments a vessel may have (the size of
/// [`BallastCommands::hole_area_m2`](super::BallastCommands::hole_area_m2)).
pub const MAX_COMPARTMENTS: usize = 4;

/// Most ballast states, 2 per tank group plus 1 per compartment: the ballast's trace channels
/// (one per state and `weight_change_kN`) then leave room for the autopilot's 6 of the 16 extra
/// channels of a trace.
pub const MAX_BALLAST_STATES: usize = 9;

/// The air bank and blow valve of one tank group (`air`).
#[derive(Debug, Clone, PartialEq)]
pub struct AirBank {
    /// Volume of the air bank V_b [m^3] (`bottle_volume_m3`).
    pub bottle_volume: f64,
    /// Initial bank pressure p_b0 [Pa] (`pressure_Pa`).
    pub pressure: f64,
    /// Initial bank temperature T_b0 [K] (`temperature_K`).
    pub temperature: f64,
    /// Effective valve area Av [m^2] (`valve_area_m2`).
    pub valve_area: f64,
    /// Valve discharge coefficient Cv [-] (`valve_cd`), in (0, 1].
    pub valve_cd: f64,
}

/// One main-ballast-tank group with its own air bank and blow valve.
#[derive(Debug, Clone, PartialEq)]
pub struct TankGroup {
    /// Unique name (letters, digits, `_`).
    pub name: String,
    /// Floodable volume V_k [m^3].
    pub volume: f64,
    /// Tank point a_k, body axes [m].
    pub at: [f64; 3],
    /// Its air bank.
    pub air: AirBank,
}

/// One floodable compartment.
#[derive(Debug, Clone, PartialEq)]
pub struct Compartment {
    /// Unique name.
    pub name: String,
    /// Floodable volume V_c [m^3].
    pub volume: f64,
    /// Compartment point a_c (where the water collects and where the hole is), body axes [m].
    pub at: [f64; 3],
    /// Discharge coefficient C_h of a hole [-], in (0, 1].
    pub hole_cd: f64,
}

/// The `ballast` section.
#[derive(Debug, Clone, PartialEq)]
pub struct BallastData {
    /// Temperature of the air in the tanks T_s [K] (`sea_temperature_K`, default 288.15).
    pub sea_temperature: f64,
    /// Main-ballast-tank groups, in file order.
    pub tanks: Vec<TankGroup>,
    /// Floodable compartments, in file order.
    pub compartments: Vec<Compartment>,
}

impl BallastData {
    /// Default of `sea_temperature_K` [K].
    pub const DEFAULT_SEA_TEMPERATURE: f64 = 288.15;

    /// Index of the tank group `name` (file order), for the blow valves of
    /// [`BallastCommands`](super::BallastCommands).
    pub fn group_index(&self, name: &str) -> Option<usize> {
        self.tanks.iter().position(|t| t.name == name)
    }

    /// Index of the compartment `name` (file order), for the holes of
    /// [`BallastCommands`](super::BallastCommands).
    pub fn compartment_index(&self, name: &str) -> Option<usize> {
        self.compartments.iter().position(|c| c.name == name)
    }

    /// Number of extra states: m_b and V_a per group, V_f per compartment (docs/model.md
    /// Sec. 16.3).
    pub fn n_states(&self) -> usize {
        2 * self.tanks.len() + self.compartments.len()
    }
}
