//! The run-time part of the ballast: which blow valves are open and which holes are open, as part
//! of the piecewise-constant [`Commands`](crate::physics::dynamics::Commands) that the scheduled
//! and event switches of a manoeuvre set (docs/model.md Sec. 16.4-16.5).

use super::data::{MAX_COMPARTMENTS, MAX_TANK_GROUPS};

/// The ballast commands in force: blow valves and holes, indexed in file order of the vessel's
/// `ballast` section ([`BallastData::group_index`](super::BallastData::group_index),
/// [`BallastData::compartment_index`](super::BallastData::compartment_index)). The default is
/// every valve closed and no hole.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct BallastCommands {
    /// Blow valve of tank group k open.
    pub blow: [bool; MAX_TANK_GROUPS],
    /// Area A_h [m^2] of the hole in compartment c (0: no hole, or isolated).
    pub hole_area_m2: [f64; MAX_COMPARTMENTS],
}

impl BallastCommands {
    /// Every valve closed and no hole open.
    pub fn is_idle(&self) -> bool {
        *self == BallastCommands::default()
    }
}

/// One casualty action on the ballast commands (what a `casualty` manoeuvre's `blow`,
/// `stop_blow`, `flood` and `isolate` entries become once their names are resolved to indices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BallastAction {
    /// Opens the blow valve of tank group `k`.
    Blow(usize),
    /// Closes the blow valve of tank group `k`; the bank keeps what is left.
    StopBlow(usize),
    /// Opens a hole of `hole_area_m2` [m^2] (> 0) in compartment `compartment`.
    Flood {
        compartment: usize,
        hole_area_m2: f64,
    },
    /// Isolates compartment `c`: its hole area is 0 from then on, the water taken in stays.
    Isolate(usize),
}

impl BallastAction {
    /// Applies the action to `c`.
    ///
    /// # Panics
    /// When the index is beyond [`MAX_TANK_GROUPS`] or [`MAX_COMPARTMENTS`].
    pub fn apply(self, c: &mut BallastCommands) {
        match self {
            BallastAction::Blow(k) => c.blow[k] = true,
            BallastAction::StopBlow(k) => c.blow[k] = false,
            BallastAction::Flood {
                compartment,
                hole_area_m2,
            } => c.hole_area_m2[compartment] = hole_area_m2,
            BallastAction::Isolate(i) => c.hole_area_m2[i] = 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn actions_open_and_close_valves_and_holes() {
        let mut c = BallastCommands::default();
        assert!(c.is_idle());
        BallastAction::Blow(1).apply(&mut c);
        BallastAction::Flood {
            compartment: 0,
            hole_area_m2: 0.01,
        }
        .apply(&mut c);
        assert_eq!(c.blow, [false, true, false, false]);
        assert_eq!(c.hole_area_m2[0], 0.01);
        BallastAction::StopBlow(1).apply(&mut c);
        BallastAction::Isolate(0).apply(&mut c);
        assert!(c.is_idle());
    }
}
