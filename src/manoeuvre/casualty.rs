//! Casualty scripts (issue 10): a list of `events`, each a trigger and actions.
//!
//! Triggers: `at_s: T` (time from the start), `when: "<quantity> <op> <value>"` (a state event
//! located on the dense output; quantities `depth_m`, `depth_change_m` (positive deeper),
//! `theta_deg`, `depth_rate_mps` (positive going deeper), `speed_kn`, `t_s`; ops `>`, `>=`, `<`,
//! `<=`), or `after: NAME, delay_s: D` (counted from when the named event fired), which may be
//! combined with `when` (the condition is then armed from that time). A `when` event is armed at
//! t = 0 (or at its `after` time), fires at once if its condition holds when armed and otherwise
//! at the first crossing; every event fires at most once.
//!
//! Actions: `rudder_deg`, `stern_deg` (mixed angles), `bow_deg`, `plane1_deg`..`plane4_deg`
//! (relative to the datum, like every ordered deflection), `rpm`; `jam: {plane: 1-4|bow, deg}`
//! or `jam: {mode: stern|rudder, deg}` (absolute: the jammed planes run to that angle and ignore
//! later commands); `blow`, `stop_blow` (tank groups), `flood: {compartment, hole_area_m2}`,
//! `isolate` (a compartment); `control: off` or a `control` block (the autopilot switched off,
//! or on with new orders: [`pilots`]). Within one event the actions apply in that order, the
//! `control` switch last.
//!
//! The campaign's `control` of a casualty is the normal operation before it: that autopilot is
//! on from t = 0 until an event switches it off or another on. While an autopilot is on it
//! drives its modes (the planes for depth, the rudder for heading) whatever the events order
//! for them: an event that takes the planes by hand puts `control: off` beside its orders (an
//! event whose own `control` block drives a mode it also orders is refused). A jammed plane
//! stays at its jam angle whatever the autopilot commands: the autopilot does not know of the
//! jam and steers with the planes that still answer.

use serde::{Deserialize, Serialize};

use super::error::ManoeuvreError;
use super::prepare::{Context, MetricHints, Plan, Planned};
use super::registry::{FigureFamily, Kind, MetricFamily};
use super::schedule::CommandChange;
use super::start::{KNOT, manoeuvre_spec};
use crate::autopilot::{ControlSpec, Modes, Order, Orders};
use crate::physics::ballast::BallastAction;
use crate::physics::contribution::{ControlLaw, ExtraState};
use crate::physics::dynamics::Commands;
use crate::physics::forces::planes::unmix;
use crate::physics::simulate::Control;
use crate::physics::state::State;
use crate::physics::vessel::SternConfiguration;

manoeuvre_spec! {
    /// `casualty {speed_kn, events: [...]}`: the events of the module doc.
    "casualty" => pub struct Casualty {
        /// Approach speed [kn].
        pub speed_kn: f64 ["kn", Required],
        /// The events, each a trigger and actions.
        pub events: Vec<EventSpec> ["", Required],
    }
}

/// One event as written in a campaign.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EventSpec {
    /// Unique name, for `after`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Fires at this time from the start [s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_s: Option<f64>,
    /// Fires (or is armed) `delay_s` after the named event fired.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<String>,
    /// Delay after the `after` event [s] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_s: Option<f64>,
    /// Fires when the condition holds (from t = 0 or from the `after` time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub when: Option<Condition>,
    /// Mixed rudder angle [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rudder_deg: Option<f64>,
    /// Mixed stern-plane angle [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stern_deg: Option<f64>,
    /// Bow-plane angle [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bow_deg: Option<f64>,
    /// Stern plane 1 [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane1_deg: Option<f64>,
    /// Stern plane 2 [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane2_deg: Option<f64>,
    /// Stern plane 3 [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane3_deg: Option<f64>,
    /// Stern plane 4 [deg] relative to the datum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane4_deg: Option<f64>,
    /// Shaft-speed command [rpm].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm: Option<f64>,
    /// A plane (or the four stern planes of a mode) jams.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jam: Option<JamSpec>,
    /// The autopilot switched off (`off`) or on with these orders (from when the event fires).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSpec>,
    /// Tank groups whose blow valves open.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub blow: Vec<String>,
    /// Tank groups whose blow valves close.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stop_blow: Vec<String>,
    /// A hole opens in a compartment.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flood: Option<FloodSpec>,
    /// A compartment is isolated (its hole closed, the water taken in stays).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub isolate: Option<String>,
}

/// `jam: {plane: 1-4|bow, deg}` or `jam: {mode: stern|rudder, deg}`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct JamSpec {
    /// The physical plane: 1-4 or `bow`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<JamPlane>,
    /// The control mode whose four stern planes jam.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<JamMode>,
    /// Jam angle [deg] (absolute).
    pub deg: f64,
}

/// The plane of a `jam: {plane: ...}`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum JamPlane {
    /// Stern plane 1-4.
    Stern(u8),
    /// `bow`.
    Named(String),
}

/// The mode of a `jam: {mode: ...}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JamMode {
    /// The stern planes at the deflections of delta_s = deg, delta_r = 0.
    Stern,
    /// The stern planes at the deflections of delta_r = deg, delta_s = 0.
    Rudder,
}

/// `flood: {compartment, hole_area_m2}`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FloodSpec {
    /// Compartment name (the vessel's `ballast.compartments`).
    pub compartment: String,
    /// Hole area [m^2], > 0.
    pub hole_area_m2: f64,
}

/// A state quantity of a `when` condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// z0 [m].
    Depth,
    /// z0 - z0(0) [m], positive deeper.
    DepthChange,
    /// Pitch [deg].
    Theta,
    /// dz0/dt [m/s], positive going deeper.
    DepthRate,
    /// Speed through the water [kn].
    Speed,
    /// Time [s].
    Time,
}

const QUANTITIES: [(&str, Quantity); 6] = [
    ("depth_m", Quantity::Depth),
    ("depth_change_m", Quantity::DepthChange),
    ("theta_deg", Quantity::Theta),
    ("depth_rate_mps", Quantity::DepthRate),
    ("speed_kn", Quantity::Speed),
    ("t_s", Quantity::Time),
];

/// `"<quantity> <op> <value>"`, read from its string.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "String", into = "String")]
pub struct Condition {
    /// The quantity.
    pub quantity: Quantity,
    /// `>` or `>=` (true), `<` or `<=` (false).
    pub above: bool,
    /// Whether the op includes equality.
    pub or_equal: bool,
    /// The value, in the quantity's unit.
    pub value: f64,
}

impl TryFrom<String> for Condition {
    type Error = String;
    fn try_from(s: String) -> Result<Condition, String> {
        let form = "expected \"<quantity> <op> <value>\" such as \"depth_change_m > 20\"";
        let words: Vec<&str> = s.split_whitespace().collect();
        let [q, op, v] = words[..] else {
            return Err(format!("when: `{s}`: {form}"));
        };
        let quantity = QUANTITIES
            .iter()
            .find(|(n, _)| *n == q)
            .map(|(_, q)| *q)
            .ok_or_else(|| {
                let names: Vec<&str> = QUANTITIES.iter().map(|(n, _)| *n).collect();
                format!(
                    "when: `{s}`: unknown quantity `{q}`, expected one of {}",
                    names.join(", ")
                )
            })?;
        let (above, or_equal) = match op {
            ">" => (true, false),
            ">=" => (true, true),
            "<" => (false, false),
            "<=" => (false, true),
            _ => {
                return Err(format!(
                    "when: `{s}`: unknown operator `{op}`, expected >, >=, < or <="
                ));
            }
        };
        let value: f64 = v
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| format!("when: `{s}`: `{v}` is not a finite number"))?;
        Ok(Condition {
            quantity,
            above,
            or_equal,
            value,
        })
    }
}

impl From<Condition> for String {
    fn from(c: Condition) -> String {
        let q = QUANTITIES
            .iter()
            .find(|(_, q)| *q == c.quantity)
            .map_or("?", |(n, _)| *n);
        let op = match (c.above, c.or_equal) {
            (true, false) => ">",
            (true, true) => ">=",
            (false, false) => "<",
            (false, true) => "<=",
        };
        format!("{q} {op} {}", c.value)
    }
}

impl Condition {
    fn quantity_value(&self, t: f64, s: &State, z_start: f64) -> f64 {
        match self.quantity {
            Quantity::Depth => s.z0,
            Quantity::DepthChange => s.z0 - z_start,
            Quantity::Theta => s.theta.to_degrees(),
            Quantity::DepthRate => {
                let (sf, cf) = s.phi.sin_cos();
                let (st, ct) = s.theta.sin_cos();
                -s.u * st + s.v * ct * sf + s.w * ct * cf
            }
            Quantity::Speed => (s.u * s.u + s.v * s.v + s.w * s.w).sqrt() / KNOT,
            Quantity::Time => t,
        }
    }

    /// The event function: > 0 while the condition does not hold, crossing zero when it
    /// starts to.
    fn g(&self, t: f64, s: &State, z_start: f64) -> f64 {
        let q = self.quantity_value(t, s, z_start);
        if self.above {
            self.value - q
        } else {
            q - self.value
        }
    }

    fn holds(&self, t: f64, s: &State, z_start: f64) -> bool {
        let g = self.g(t, s, z_start);
        g < 0.0 || (self.or_equal && g == 0.0)
    }
}

impl Kind for Casualty {
    const METRIC_FAMILY: MetricFamily = MetricFamily::Failure;
    fn figure_family(&self) -> FigureFamily {
        FigureFamily::Failure
    }
}

mod pilots;
use pilots::{Pilot, Pilots};

/// One resolved event.
#[derive(Debug, Clone)]
struct Event {
    /// `name`, or `events[i]`.
    label: String,
    /// Whether the event is a failure (has a `jam` or `flood` action).
    failure: bool,
    /// `Some(None)`: `control: off`; `Some(Some(k))`: autopilot k on.
    control: Option<Option<usize>>,
    /// Arming time when known before the run (`at_s`, or 0 for a bare `when`).
    at: Option<f64>,
    /// (event index, delay [s]) of an `after` trigger.
    after: Option<(usize, f64)>,
    when: Option<Condition>,
    change: CommandChange,
    /// Jammed stern planes (absolute angles [rad]) and bow plane.
    jam_planes: [Option<f64>; 4],
    jam_bow: Option<f64>,
    ballast: Vec<BallastAction>,
}

impl Plan for Casualty {
    fn plan(&self, ctx: &Context, hints: &mut MetricHints) -> Result<Planned, ManoeuvreError> {
        let check = &ctx.check;
        let ballast = check.vessel.data.ballast.as_ref();
        let datum = &ctx.start.datum;
        let datum_planes = datum.commands().delta;
        if self.events.is_empty() {
            return Err(check.invalid("events", "needs at least one event"));
        }
        let names: Vec<Option<&str>> = self.events.iter().map(|e| e.name.as_deref()).collect();
        let mut events = Vec::with_capacity(self.events.len());
        let mut pilots: Vec<Pilot> = Vec::new();
        let mut records = Vec::new();
        // builds autopilot `o` (refused when it drives a mode in `ordered`), returns its index
        let mut pilot = |pilots: &mut Vec<Pilot>,
                         o: &Orders,
                         k: &str,
                         ordered: Modes|
         -> Result<usize, ManoeuvreError> {
            let bad = |m: String| check.invalid(k, m);
            if o.depth.is_none() && o.heading.is_none() {
                return Err(bad(
                    "a `control` block needs `depth` or `heading` (or write `control: off`)".into(),
                ));
            }
            if (o.depth.is_some() && (ordered.stern || ordered.bow))
                || (o.heading.is_some() && ordered.rudder)
            {
                return Err(bad(
                    "this event orders a plane mode its own autopilot drives: give the orders \
                     with `control: off`, or leave them to the autopilot"
                        .into(),
                ));
            }
            let (law, record) = crate::autopilot::build(
                o,
                check.design,
                ctx.options,
                ctx.start_point(),
                Modes::ALL,
            )
            .map_err(|e| bad(e.to_string()))?;
            pilots.push(Pilot {
                law,
                hold_depth: matches!(o.depth, Some(Order::Hold)),
                hold_heading: matches!(o.heading, Some(Order::Hold)),
            });
            records.push(record);
            Ok(pilots.len() - 1)
        };
        // the campaign's `control`: normal operation, on from the start
        let normal = match &self.control {
            Some(ControlSpec::On(o)) if o.depth.is_some() || o.heading.is_some() => {
                Some(pilot(&mut pilots, o, "control", Modes::default())?)
            }
            _ => None,
        };
        for (i, e) in self.events.iter().enumerate() {
            let label = match &e.name {
                Some(n) => format!("events[{i}] ({n})"),
                None => format!("events[{i}]"),
            };
            let key = |k: &str| format!("{label}.{k}");
            let bad = |k: &str, m: String| check.invalid(&key(k), m);
            if let Some(n) = &e.name
                && let Some(j) = names[..i].iter().position(|m| *m == Some(n.as_str()))
            {
                return Err(bad(
                    "name",
                    format!("`{n}` is already the name of events[{j}]"),
                ));
            }
            let control = match &e.control {
                None => None,
                Some(ControlSpec::Off) => Some(None),
                Some(ControlSpec::On(o)) => {
                    let orders_modes = Modes {
                        rudder: e.rudder_deg.is_some(),
                        stern: e.stern_deg.is_some()
                            || [e.plane1_deg, e.plane2_deg, e.plane3_deg, e.plane4_deg]
                                .iter()
                                .any(Option::is_some),
                        bow: e.bow_deg.is_some(),
                    };
                    let k = pilot(&mut pilots, o, &key("control"), orders_modes)?;
                    Some(Some(k))
                }
            };
            let after = match &e.after {
                Some(a) => {
                    let Some(j) = names.iter().position(|m| *m == Some(a.as_str())) else {
                        let known: Vec<&str> = names.iter().flatten().copied().collect();
                        return Err(bad(
                            "after",
                            format!(
                                "no event is named `{a}` (named events: {})",
                                if known.is_empty() {
                                    "none".to_string()
                                } else {
                                    known.join(", ")
                                }
                            ),
                        ));
                    };
                    if j == i {
                        return Err(bad("after", format!("`{a}` is this event itself")));
                    }
                    let d = check.time(&key("delay_s"), e.delay_s.unwrap_or(0.0))?;
                    Some((j, d))
                }
                None => {
                    if e.delay_s.is_some() {
                        return Err(bad("delay_s", "needs `after: <event name>`".into()));
                    }
                    None
                }
            };
            let at = match (e.at_s, &after, &e.when) {
                (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                    return Err(bad(
                        "at_s",
                        "give one trigger: `at_s`, `when`, or `after` (optionally with `when`)"
                            .into(),
                    ));
                }
                (Some(t), None, None) => Some(check.time(&key("at_s"), t)?),
                (None, None, Some(_)) => Some(0.0),
                (None, Some(_), _) => None,
                (None, None, None) => {
                    return Err(check.invalid(
                        &label,
                        "needs a trigger: `at_s`, `when` or `after` (with `delay_s`)",
                    ));
                }
            };
            let angle = |k: &str, v: Option<f64>| -> Result<Option<f64>, ManoeuvreError> {
                v.map(|d| check.angle(&key(k), d)).transpose()
            };
            let plane_keys = [
                ("plane1_deg", e.plane1_deg),
                ("plane2_deg", e.plane2_deg),
                ("plane3_deg", e.plane3_deg),
                ("plane4_deg", e.plane4_deg),
            ];
            let mut planes = [None; 4];
            for (k, (name, v)) in plane_keys.iter().enumerate() {
                planes[k] = angle(name, *v)?.map(|d| datum_planes[k] + d);
            }
            let change = CommandChange {
                rudder: angle("rudder_deg", e.rudder_deg)?.map(|d| datum.rudder + d),
                stern: angle("stern_deg", e.stern_deg)?.map(|d| datum.stern + d),
                bow: angle("bow_deg", e.bow_deg)?.map(|d| datum.bow + d),
                planes,
                rpm: e.rpm.map(|n| check.rpm(&key("rpm"), n)).transpose()?,
                ballast: None,
            };
            let (mut jam_planes, mut jam_bow) = ([None; 4], None);
            if let Some(j) = &e.jam {
                let deg = check.angle(&key("jam.deg"), j.deg)?;
                match (&j.plane, j.mode) {
                    (Some(JamPlane::Stern(k @ 1..=4)), None) => {
                        jam_planes[usize::from(*k - 1)] = Some(deg);
                    }
                    (Some(JamPlane::Named(b)), None) if b == "bow" => jam_bow = Some(deg),
                    (Some(p), None) => {
                        let p = match p {
                            JamPlane::Stern(k) => k.to_string(),
                            JamPlane::Named(s) => format!("`{s}`"),
                        };
                        return Err(bad(
                            "jam.plane",
                            format!("must be 1, 2, 3, 4 or bow, found {p}"),
                        ));
                    }
                    (None, Some(mode)) => {
                        let (dr, ds) = match mode {
                            JamMode::Rudder => (deg, 0.0),
                            JamMode::Stern => (0.0, deg),
                        };
                        jam_planes = unmix(datum.config, dr, ds).map(Some);
                    }
                    _ => {
                        return Err(bad(
                            "jam",
                            "give exactly one of `plane: 1-4|bow` and `mode: stern|rudder`".into(),
                        ));
                    }
                }
            }
            let mut actions = Vec::new();
            let no_ballast = || {
                bad(
                    "",
                    "the vessel has no `ballast` section for blow, flood or isolate".into(),
                )
            };
            let group = |k: &str, g: &str| -> Result<usize, ManoeuvreError> {
                let b = ballast.ok_or_else(no_ballast)?;
                b.group_index(g).ok_or_else(|| {
                    let names: Vec<&str> = b.tanks.iter().map(|t| t.name.as_str()).collect();
                    bad(
                        k,
                        format!("no tank group `{g}`, the vessel has {}", names.join(", ")),
                    )
                })
            };
            let compartment = |k: &str, c: &str| -> Result<usize, ManoeuvreError> {
                let b = ballast.ok_or_else(no_ballast)?;
                b.compartment_index(c).ok_or_else(|| {
                    let names: Vec<&str> = b.compartments.iter().map(|t| t.name.as_str()).collect();
                    bad(
                        k,
                        format!("no compartment `{c}`, the vessel has {}", names.join(", ")),
                    )
                })
            };
            for g in &e.blow {
                actions.push(BallastAction::Blow(group("blow", g)?));
            }
            for g in &e.stop_blow {
                actions.push(BallastAction::StopBlow(group("stop_blow", g)?));
            }
            if let Some(f) = &e.flood {
                let c = compartment("flood.compartment", &f.compartment)?;
                let a = check.positive(&key("flood.hole_area_m2"), f.hole_area_m2)?;
                actions.push(BallastAction::Flood {
                    compartment: c,
                    hole_area_m2: a,
                });
            }
            if let Some(c) = &e.isolate {
                actions.push(BallastAction::Isolate(compartment("isolate", c)?));
            }
            events.push(Event {
                failure: e.jam.is_some() || e.flood.is_some(),
                label: e.name.clone().unwrap_or_else(|| format!("events[{i}]")),
                control,
                at,
                after,
                when: e.when.clone(),
                change,
                jam_planes,
                jam_bow,
                ballast: actions,
            });
        }
        // an `after` chain that never reaches a root never fires
        for i in 0..events.len() {
            let mut j = i;
            for _ in 0..=events.len() {
                match events[j].after {
                    Some((k, _)) => j = k,
                    None => break,
                }
            }
            if events[j].after.is_some() {
                return Err(check.invalid(
                    &format!("events[{i}].after"),
                    "the `after` references form a cycle: none of them would ever fire",
                ));
            }
        }
        // the times known before the run: `at_s` events and `after` chains of them, no `when`
        let mut fixed: Vec<Option<f64>> = events
            .iter()
            .map(|e| e.at.filter(|_| e.when.is_none()))
            .collect();
        for _ in 0..events.len() {
            for i in 0..events.len() {
                if let (None, Some((j, d)), None) = (fixed[i], events[i].after, &events[i].when)
                    && let Some(tj) = fixed[j]
                {
                    fixed[i] = Some(tj + d);
                }
            }
        }
        let mut times: Vec<f64> = fixed.into_iter().flatten().collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        hints.scheduled_times_s = times;
        hints.has_ballast = ballast.is_some();
        let n_states: usize = pilots.iter().map(|p| p.law.states().len()).sum();
        let max = crate::physics::state::N_EXTRA_MAX;
        let n_ballast = ballast.map_or(0, |b| 2 * b.tanks.len() + b.compartments.len());
        if n_states + n_ballast > max {
            return Err(check.invalid(
                "events",
                format!(
                    "the script's autopilots need {n_states} integrator states and the ballast \
                     {n_ballast}; at most {max} extra states are supported: use fewer `control` \
                     blocks"
                ),
            ));
        }
        let state = State::from_vector(&ctx.start.initial);
        let control = CasualtyControl::new(
            datum.config,
            datum.commands(),
            events,
            ctx.start.depth_m,
            Pilots::new(pilots),
            normal,
            &state,
        );
        let autopilot = normal.map(|k| records[k].clone());
        Ok(Planned {
            autopilot,
            ..Planned::new(control)
        })
    }

    fn steers_itself(&self) -> bool {
        true
    }
}

/// The command logic of a casualty script.
#[derive(Debug, Clone)]
pub struct CasualtyControl {
    config: SternConfiguration,
    current: Commands,
    events: Vec<Event>,
    /// When each event is armed (or fires, without `when`) next, if it is known and not yet
    /// reached.
    arm_at: Vec<Option<f64>>,
    /// Armed `when` events waiting for their crossing.
    armed: Vec<bool>,
    /// When each event fired.
    fired: Vec<Option<f64>>,
    jam_planes: [Option<f64>; 4],
    jam_bow: Option<f64>,
    z_start: f64,
    ballast: bool,
    pilots: Pilots,
}

impl CasualtyControl {
    fn new(
        config: SternConfiguration,
        initial: Commands,
        events: Vec<Event>,
        z_start: f64,
        pilots: Pilots,
        normal: Option<usize>,
        state: &State,
    ) -> CasualtyControl {
        let n = events.len();
        let mut c = CasualtyControl {
            config,
            current: initial,
            arm_at: events.iter().map(|e| e.at).collect(),
            armed: vec![false; n],
            fired: vec![None; n],
            ballast: events.iter().any(|e| !e.ballast.is_empty()),
            events,
            jam_planes: [None; 4],
            jam_bow: None,
            z_start,
            pilots,
        };
        if normal.is_some() {
            c.pilots.switch(normal, 0.0, state);
        }
        c.on_switch(0.0, state);
        c
    }

    /// Arms event `i` at `t`: fires it at once when it has no condition or its condition holds.
    fn arm(&mut self, i: usize, t: f64, state: &State) {
        self.arm_at[i] = None;
        if self.fired[i].is_some() {
            return;
        }
        match &self.events[i].when {
            Some(c) if !c.holds(t, state, self.z_start) => self.armed[i] = true,
            _ => self.fire(i, t, state),
        }
    }

    fn fire(&mut self, i: usize, t: f64, state: &State) {
        self.armed[i] = false;
        self.fired[i] = Some(t);
        let e = &self.events[i];
        e.change.apply(self.config, &mut self.current);
        for (j, p) in self.jam_planes.iter_mut().enumerate() {
            if e.jam_planes[j].is_some() {
                *p = e.jam_planes[j];
            }
        }
        if e.jam_bow.is_some() {
            self.jam_bow = e.jam_bow;
        }
        for a in &e.ballast {
            a.apply(&mut self.current.ballast);
        }
        for (d, j) in self.current.delta.iter_mut().zip(self.jam_planes) {
            if let Some(j) = j {
                *d = j;
            }
        }
        if let Some(b) = self.jam_bow {
            self.current.delta_b = b;
        }
        if let Some(to) = e.control {
            self.pilots.switch(to, t, state);
        }
        let dependents: Vec<(usize, f64)> = (0..self.events.len())
            .filter_map(|j| match self.events[j].after {
                Some((k, d)) if k == i && self.fired[j].is_none() => Some((j, d)),
                _ => None,
            })
            .collect();
        for (j, d) in dependents {
            if d == 0.0 {
                self.arm(j, t, state);
            } else {
                self.arm_at[j] = Some(t + d);
            }
        }
    }

    /// The time each event fired, `None` for those that did not.
    pub fn fired(&self) -> &[Option<f64>] {
        &self.fired
    }
}

impl Control for CasualtyControl {
    fn commands(&self) -> Commands {
        self.current
    }

    fn next_switch(&self, t: f64) -> Option<f64> {
        self.arm_at
            .iter()
            .flatten()
            .copied()
            .filter(|&a| a > t)
            .min_by(f64::total_cmp)
    }

    fn on_switch(&mut self, t: f64, state: &State) {
        for i in 0..self.events.len() {
            if self.arm_at[i].is_some_and(|a| a <= t) {
                self.arm(i, t, state);
            }
        }
    }

    fn event(&self, t: f64, state: &State) -> Option<f64> {
        self.events
            .iter()
            .zip(&self.armed)
            .filter(|(_, a)| **a)
            .filter_map(|(e, _)| e.when.as_ref())
            .map(|c| c.g(t, state, self.z_start))
            .min_by(f64::total_cmp)
    }

    fn on_event(&mut self, t: f64, state: &State) {
        let g: Vec<(usize, f64)> = (0..self.events.len())
            .filter(|&i| self.armed[i])
            .filter_map(|i| {
                let c = self.events[i].when.as_ref()?;
                Some((i, c.g(t, state, self.z_start)))
            })
            .collect();
        let first = g.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map(|p| p.0);
        for (i, gi) in g {
            if Some(i) == first || gi <= 0.0 {
                self.fire(i, t, state);
            }
        }
    }

    fn drives_ballast(&self) -> bool {
        self.ballast
    }

    fn law(&self) -> Option<&dyn ControlLaw> {
        self.pilots.any().then_some(self as &dyn ControlLaw)
    }

    fn fired_events(&self) -> Vec<crate::physics::simulate::FiredEvent> {
        let mut fired: Vec<_> = self
            .events
            .iter()
            .zip(&self.fired)
            .filter_map(|(e, t)| {
                t.map(|t| crate::physics::simulate::FiredEvent {
                    name: e.label.clone(),
                    t,
                    failure: e.failure,
                })
            })
            .collect();
        fired.sort_by(|a, b| a.t.total_cmp(&b.t));
        fired
    }
}

impl CasualtyControl {
    /// Puts the jammed planes back at their jam angles after an autopilot's commands.
    fn hold_jams(&self, c: &mut Commands) {
        for (d, j) in c.delta.iter_mut().zip(self.jam_planes) {
            if let Some(j) = j {
                *d = j;
            }
        }
        if let Some(b) = self.jam_bow {
            c.delta_b = b;
        }
    }
}

/// The script's autopilots as the run's control law (only when it has any).
impl ControlLaw for CasualtyControl {
    fn states(&self) -> &[ExtraState] {
        self.pilots.states()
    }

    fn commands(&self, t: f64, s: &State, x: &[f64], c: &mut Commands, dx: &mut [f64]) {
        self.pilots.commands(t, s, x, c, dx);
        self.hold_jams(c);
    }

    fn channels(&self) -> &[String] {
        self.pilots.channels()
    }

    fn channel_values(&self, t: f64, s: &State, x: &[f64], c: &Commands, out: &mut [f64]) {
        self.pilots.channel_values(self.config, t, s, x, c, out);
    }
}

#[cfg(test)]
mod tests;
