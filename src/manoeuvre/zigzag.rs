//! Zig-zag (thesis Sec. 7.4, docs/model.md Sec. 14 `zigzag_horizontal`/`zigzag_vertical`, decision
//! 32): the plane is put to +deflection at t = 0; each time the heading (pitch, depth) change
//! from the start reaches the switch value on the side the plane drives it to, the plane is
//! reversed. The switch is the zero crossing of
//! ```text
//! heading: g = (psi - psi(0)) + s*sign(d)*psi_c       pitch: g = (theta - theta(0)) + s*sign(d)*theta_c
//! depth:   g = s*sign(d)*z_c - (z0 - z0(0))
//! ```
//! (s = +1 at the start, s <- -s at each switch, command s*d), located on the dense output so
//! that the switch happens exactly at the crossing (docs/model.md Sec. 13.4). Positive rudder turns to
//! port (psi falls) and positive stern planes pitch the bow down and dive (docs/model.md Sec. 1.3),
//! so with d > 0 the first switch comes at -psi_c (-theta_c, +z_c).
//!
//! With `executes: N` the plane is put over N times in all, the first included; after the N-th
//! the last command is held and no further switch happens.

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Plane, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::start::{Datum, manoeuvre_spec};
use crate::autopilot::Modes;
use crate::physics::dynamics::Commands;
use crate::physics::simulate::Control;
use crate::physics::state::State;

/// Which plane a zig-zag works.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ZigzagPlane {
    /// The rudder, switching on heading.
    Horizontal,
    /// The stern planes, switching on pitch or depth.
    Vertical,
}

/// What a vertical zig-zag switches on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SwitchOn {
    /// The pitch change, `switch_deg` (the default).
    Pitch,
    /// The depth change, `switch_m`.
    Depth,
}

manoeuvre_spec! {
    /// `zigzag {speed_kn, plane: horizontal|vertical, deflection_deg, switch_deg, executes,
    /// switch_on: pitch|depth, switch_m}`; the thesis tests are
    /// `{plane: horizontal, deflection_deg: 10, switch_deg: 10}` (10/10) and
    /// `{plane: vertical, deflection_deg: 5, switch_deg: 5}`.
    "zigzag" => pub struct Zigzag {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// `horizontal` (rudder, heading) or `vertical` (stern planes, pitch or depth).
        pub plane: ZigzagPlane ["", Required],
        /// Plane deflection d [deg], ordered first with its sign; not 0.
        pub deflection_deg: f64 ["deg", Required],
        /// Heading or pitch change at which the plane is reversed [deg], > 0 (not with
        /// `switch_on: depth`).
        #[serde(default)]
        pub switch_deg: Option<f64> ["deg", Unset("required unless switch_on: depth")],
        /// Number of plane executes including the first (default: unlimited).
        #[serde(default)]
        pub executes: Option<u32> ["", Unset("unlimited")],
        /// Vertical only: `pitch` (default) or `depth`.
        #[serde(default)]
        pub switch_on: Option<SwitchOn> ["", Unset("pitch (plane: vertical only)")],
        /// Depth change at which the plane is reversed [m], > 0 (only with `switch_on: depth`).
        #[serde(default)]
        pub switch_m: Option<f64> ["m", Unset("required with switch_on: depth")],
    }
}

impl Kind for Zigzag {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Zigzag;
    fn figure_family(&self) -> FigureFamily {
        match self.plane {
            ZigzagPlane::Horizontal => FigureFamily::ZigzagHorizontal,
            ZigzagPlane::Vertical => FigureFamily::ZigzagVertical,
        }
    }
}

/// The quantity a zig-zag switches on, measured from its start value.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Switching {
    Heading { psi0: f64, limit: f64 },
    Pitch { theta0: f64, limit: f64 },
    Depth { z0: f64, limit: f64 },
}

impl Plan for Zigzag {
    fn free_modes(&self) -> Modes {
        let horizontal = self.plane == ZigzagPlane::Horizontal;
        Modes {
            rudder: !horizontal,
            stern: horizontal,
            bow: horizontal,
        }
    }
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let check = &ctx.check;
        let start = ctx.start;
        let d = check.angle("deflection_deg", self.deflection_deg)?;
        if d == 0.0 {
            return Err(check.invalid("deflection_deg", "must not be 0"));
        }
        let switch_on = match (self.plane, self.switch_on) {
            (ZigzagPlane::Horizontal, Some(_)) => {
                return Err(check.invalid(
                    "switch_on",
                    "only for plane: vertical (a horizontal zig-zag switches on heading)",
                ));
            }
            (ZigzagPlane::Horizontal, None) => None,
            (ZigzagPlane::Vertical, s) => Some(s.unwrap_or(SwitchOn::Pitch)),
        };
        let angle = |switch_m: Option<f64>| -> Result<f64, ManoeuvreError> {
            if switch_m.is_some() {
                return Err(check.invalid(
                    "switch_m",
                    "only with switch_on: depth (this zig-zag switches on switch_deg)",
                ));
            }
            match self.switch_deg {
                Some(deg) => Ok(check.positive("switch_deg", deg)?.to_radians()),
                None => Err(check.invalid("switch_deg", "required key missing")),
            }
        };
        let switching = match switch_on {
            None => Switching::Heading {
                psi0: start.heading_rad,
                limit: angle(self.switch_m)?,
            },
            Some(SwitchOn::Pitch) => Switching::Pitch {
                theta0: start.pitch_rad,
                limit: angle(self.switch_m)?,
            },
            Some(SwitchOn::Depth) => {
                if self.switch_deg.is_some() {
                    return Err(check.invalid(
                        "switch_deg",
                        "not with switch_on: depth (it switches on switch_m)",
                    ));
                }
                let limit = match self.switch_m {
                    Some(m) => check.positive("switch_m", m)?,
                    None => return Err(check.invalid("switch_m", "required key missing")),
                };
                Switching::Depth {
                    z0: start.depth_m,
                    limit,
                }
            }
        };
        if let Some(0) = self.executes {
            return Err(check.invalid("executes", "must be >= 1 (the first execute counts)"));
        }
        hints.plane = Some(match self.plane {
            ZigzagPlane::Horizontal => Plane::Rudder,
            ZigzagPlane::Vertical => Plane::Stern,
        });
        hints.deflection_rad = Some(d);
        hints.executes = self.executes;
        match switching {
            Switching::Heading { limit, .. } | Switching::Pitch { limit, .. } => {
                hints.check_angle_rad = Some(limit)
            }
            Switching::Depth { limit, .. } => hints.check_depth_m = Some(limit),
        }
        let mut control = ZigzagControl {
            datum: start.datum,
            switching,
            deflection: d,
            s: 1.0,
            executes: 1,
            max_executes: self.executes,
            commands: Commands::default(),
        };
        control.commands = control.ordered();
        Ok(Planned::new(control))
    }
}

/// The zig-zag's command logic.
#[derive(Debug, Clone)]
pub struct ZigzagControl {
    datum: Datum,
    switching: Switching,
    /// Signed deflection d [rad].
    deflection: f64,
    /// +1 or -1: the command is s*d.
    s: f64,
    /// Executes so far, the first included.
    executes: u32,
    max_executes: Option<u32>,
    commands: Commands,
}

impl ZigzagControl {
    fn ordered(&self) -> Commands {
        let a = self.s * self.deflection;
        match self.switching {
            Switching::Heading { .. } => self.datum.offset(a, 0.0, 0.0),
            Switching::Pitch { .. } | Switching::Depth { .. } => self.datum.offset(0.0, a, 0.0),
        }
    }
}

impl Control for ZigzagControl {
    fn commands(&self) -> Commands {
        self.commands
    }

    fn next_switch(&self, _t: f64) -> Option<f64> {
        None
    }

    fn on_switch(&mut self, _t: f64, _state: &State) {}

    fn event(&self, _t: f64, state: &State) -> Option<f64> {
        if self.max_executes.is_some_and(|n| self.executes >= n) {
            return None;
        }
        let side = self.s * self.deflection.signum();
        Some(match self.switching {
            Switching::Heading { psi0, limit } => (state.psi - psi0) + side * limit,
            Switching::Pitch { theta0, limit } => (state.theta - theta0) + side * limit,
            Switching::Depth { z0, limit } => side * limit - (state.z0 - z0),
        })
    }

    fn on_event(&mut self, _t: f64, _state: &State) {
        self.s = -self.s;
        self.executes += 1;
        self.commands = self.ordered();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::vessel::SternConfiguration;

    fn control(switching: Switching, deflection: f64, max_executes: Option<u32>) -> ZigzagControl {
        let datum = Datum {
            rudder: 0.0,
            stern: 0.02,
            bow: 0.0,
            rpm: 50.0,
            config: SternConfiguration::Cross,
        };
        let mut c = ZigzagControl {
            datum,
            switching,
            deflection,
            s: 1.0,
            executes: 1,
            max_executes,
            commands: Commands::default(),
        };
        c.commands = c.ordered();
        c
    }

    fn heading(psi: f64) -> State {
        State {
            psi,
            ..State::default()
        }
    }

    #[test]
    fn heading_switches_alternate_sides_measured_from_the_start_heading() {
        let (psi0, limit) = (1.0, 0.1);
        let mut c = control(Switching::Heading { psi0, limit }, 0.2, None);
        let (dr, ds) =
            crate::physics::forces::planes::mix(SternConfiguration::Cross, &c.commands().delta);
        assert!(
            (dr - 0.2).abs() < 1e-15 && (ds - 0.02).abs() < 1e-15,
            "datum kept"
        );
        // +d turns to port: g falls to 0 at psi0 - limit.
        assert!(c.event(0.0, &heading(psi0)).unwrap() > 0.0);
        assert!(c.event(0.0, &heading(psi0 - limit)).unwrap().abs() < 1e-15);
        c.on_event(10.0, &heading(psi0 - limit));
        let (dr, _) =
            crate::physics::forces::planes::mix(SternConfiguration::Cross, &c.commands().delta);
        assert!((dr + 0.2).abs() < 1e-15);
        // Now the switch is at psi0 + limit, and g starts away from zero.
        assert!(c.event(0.0, &heading(psi0 - limit)).unwrap() < 0.0);
        assert!(c.event(0.0, &heading(psi0 + limit)).unwrap().abs() < 1e-15);
    }

    #[test]
    fn a_negative_deflection_switches_first_on_the_other_side() {
        let mut c = control(
            Switching::Heading {
                psi0: 0.0,
                limit: 0.1,
            },
            -0.2,
            None,
        );
        assert!(c.event(0.0, &heading(0.1)).unwrap().abs() < 1e-15);
        c.on_event(1.0, &heading(0.1));
        assert!(c.event(0.0, &heading(-0.1)).unwrap().abs() < 1e-15);
    }

    #[test]
    fn depth_switches_dive_first_then_rise() {
        let z = |z0: f64| State {
            z0,
            ..State::default()
        };
        let mut c = control(
            Switching::Depth {
                z0: 100.0,
                limit: 5.0,
            },
            0.1,
            None,
        );
        assert!(c.event(0.0, &z(100.0)).unwrap() > 0.0);
        assert_eq!(c.event(0.0, &z(105.0)), Some(0.0));
        c.on_event(1.0, &z(105.0));
        assert_eq!(c.event(0.0, &z(95.0)), Some(0.0));
    }

    #[test]
    fn executes_limit_stops_the_event() {
        let mut c = control(
            Switching::Pitch {
                theta0: 0.0,
                limit: 0.1,
            },
            0.1,
            Some(2),
        );
        assert!(c.event(0.0, &State::default()).is_some());
        c.on_event(1.0, &State::default());
        assert_eq!(c.event(0.0, &State::default()), None);
        let held = c.commands();
        c.on_switch(2.0, &State::default());
        assert_eq!(c.commands(), held);
    }
}
