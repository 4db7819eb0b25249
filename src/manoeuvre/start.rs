//! Start conditions (docs/model.md Sec. 14, "Common rules"): the keys every manoeuvre kind shares,
//! the initial state they give, and the command datum that a kind's deflections are added to.
//!
//! With `start_trim: zero` (the default) the boat starts straight and level at `speed_kn` with
//! every plane, the pitch and the heave velocity at 0, and the datum is 0 for every plane. With
//! `start_trim: neutral` it starts in the neutral level flight at that speed
//! ([`neutral_level_flight`]): stern planes at the trim angle, pitch, heel and heave velocity of
//! the trim, shaft at the trim rpm; that trim is the datum, and a kind's ordered deflections
//! (rudder, stern, bow angles, zig-zag deflections, step angles) are added to it. The jam and
//! counter angles of the failure kinds are absolute: a jammed plane is where it is.

use super::check::Checker;
use super::error::ManoeuvreError;
use super::schedule::CommandChange;
use super::trim::{NeutralTrim, neutral_level_flight};
use crate::physics::dynamics::{Commands, ModelOptions};
use crate::physics::forces::planes::unmix;
use crate::physics::simulate::ValidityLimits;
use crate::physics::state::{State, StateVector};
use crate::physics::vessel::{SternConfiguration, Vessel};

pub use crate::physics::units::KNOT;

/// Default start depth [m] (docs/model.md Sec. 14).
pub const DEFAULT_DEPTH_M: f64 = 200.0;

/// Default surface limit [m]: the run ends as surfaced above this depth.
pub const DEFAULT_SURFACE_LIMIT_M: f64 = 10.0;

/// Straight and level at surge speed `u0` [m/s] and depth `z0` [m], planes at zero, with shaft
/// speed `n0` [rpm] or, when `None`, the self-propulsion rpm of `u0` (docs/model.md Sec. 8.2).
pub fn straight_and_level(vessel: &Vessel, u0: f64, z0: f64, n0: Option<f64>) -> StateVector {
    State {
        u: u0,
        z0,
        n: n0.unwrap_or_else(|| vessel.rpm_for_speed(u0)),
        ..State::default()
    }
    .to_vector()
}

/// How the run starts (key `start_trim`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StartTrim {
    /// Planes, pitch and heave velocity 0 (docs/model.md Sec. 14).
    #[default]
    Zero,
    /// The neutral level flight at the start speed (ISO 13643-5 3.3).
    Neutral,
}

/// The start keys common to every kind, in the units of their names.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StartConditions {
    /// Start (approach) speed u0 [kn].
    pub speed_kn: f64,
    /// Start depth z0 [m].
    pub depth_m: f64,
    /// Start heading [deg].
    pub heading_deg: f64,
    /// Start shaft speed [rpm]; `None`: the self-propulsion rpm of the speed.
    pub initial_rpm: Option<f64>,
    /// `None` is [`StartTrim::Zero`] except for the neutral-level-flight kind.
    pub start_trim: Option<StartTrim>,
    /// Surface limit [m].
    pub surface_limit_m: f64,
    /// Depth limit [m].
    pub depth_limit_m: Option<f64>,
    /// The autopilots (`control`); `None` is `off`.
    pub control: Option<crate::autopilot::ControlSpec>,
}

pub(crate) fn default_depth_m() -> f64 {
    DEFAULT_DEPTH_M
}

pub(crate) fn default_surface_limit_m() -> f64 {
    DEFAULT_SURFACE_LIMIT_M
}

/// Declares the serde struct of one manoeuvre kind: the kind's own keys as written, followed by
/// the common start keys (repeated in every struct rather than `#[serde(flatten)]`ed, which
/// would spoil the error positions), plus `KIND`, the key table `KEYS` and `start()`. Each struct
/// must declare `speed_kn` itself (its default differs between kinds).
///
/// Every own key states its unit and default after its type, for the key table:
/// `pub rudder_deg: f64 ["deg", Required],`, `pub bow_deg: f64 ["deg", Value("0")],` or
/// `pub executes: Option<u32> ["", Unset("unlimited")],` (a
/// [`KeyDefault`](crate::manoeuvre::registry::KeyDefault)). A key that is not `Required` also
/// needs its `#[serde(default)]`; a registry test checks that the two agree.
macro_rules! manoeuvre_spec {
    (
        $(#[$meta:meta])*
        $kind:literal => pub struct $name:ident {
            $(
                $(#[$fmeta:meta])*
                pub $field:ident : $ty:ty [$unit:literal, $default:ident $(($text:literal))?],
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, ::serde::Deserialize, ::serde::Serialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
            /// Start depth z0 [m] (default 200).
            #[serde(default = "crate::manoeuvre::start::default_depth_m")]
            pub depth_m: f64,
            /// Start heading [deg] (default 0); heading changes are measured from it.
            #[serde(default)]
            pub heading_deg: f64,
            /// Start shaft speed [rpm], also the rpm command unless the kind orders one
            /// (default: the self-propulsion rpm of `speed_kn`, docs/model.md Sec. 8.2).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub initial_rpm: Option<f64>,
            /// `zero` (default) or `neutral` (start from the neutral level flight, which then
            /// is the datum of every ordered deflection; see [`crate::manoeuvre::start`]).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub start_trim: Option<$crate::manoeuvre::start::StartTrim>,
            /// The run ends as surfaced when z0 rises above this depth [m] (default 10).
            #[serde(default = "crate::manoeuvre::start::default_surface_limit_m")]
            pub surface_limit_m: f64,
            /// The run ends at the depth limit when z0 goes below this depth [m] (default none).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub depth_limit_m: Option<f64>,
            /// The autopilots: `off` (default) or `{depth: hold | M, heading: hold | DEG, ...}`
            /// ([`crate::autopilot`]); accepted by the kinds that leave a mode free.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub control: Option<$crate::autopilot::ControlSpec>,
        }

        impl $name {
            /// The kind's name in campaigns and on the command line.
            pub const KIND: &'static str = $kind;

            /// The kind's keys with their units and defaults: its own, then the start keys.
            pub const KEYS: &'static [$crate::manoeuvre::registry::Key] = &[
                $(
                    $crate::manoeuvre::registry::Key {
                        name: stringify!($field),
                        unit: $unit,
                        default: $crate::manoeuvre::registry::KeyDefault::$default $(($text))?,
                    },
                )*
                $crate::manoeuvre::registry::START_KEYS[0],
                $crate::manoeuvre::registry::START_KEYS[1],
                $crate::manoeuvre::registry::START_KEYS[2],
                $crate::manoeuvre::registry::START_KEYS[3],
                $crate::manoeuvre::registry::START_KEYS[4],
                $crate::manoeuvre::registry::START_KEYS[5],
                $crate::manoeuvre::registry::START_KEYS[6],
            ];

            /// The common start keys.
            pub fn start(&self) -> $crate::manoeuvre::start::StartConditions {
                $crate::manoeuvre::start::StartConditions {
                    speed_kn: self.speed_kn,
                    depth_m: self.depth_m,
                    heading_deg: self.heading_deg,
                    initial_rpm: self.initial_rpm,
                    start_trim: self.start_trim,
                    surface_limit_m: self.surface_limit_m,
                    depth_limit_m: self.depth_limit_m,
                    control: self.control.clone(),
                }
            }
        }
    };
}
pub(crate) use manoeuvre_spec;

/// The commands a manoeuvre's ordered deflections are added to: the trim with
/// `start_trim: neutral`, zero otherwise. Angles [rad], shaft speed [rpm].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Datum {
    /// Mixed rudder angle delta_r [rad] (always 0).
    pub rudder: f64,
    /// Mixed stern-plane angle delta_s [rad].
    pub stern: f64,
    /// Bow-plane angle delta_b [rad].
    pub bow: f64,
    /// Shaft-speed command [rpm].
    pub rpm: f64,
    /// Stern arrangement, for the mixing of docs/model.md Sec. 9.1.
    pub config: SternConfiguration,
}

impl Datum {
    /// The datum plus mixed rudder `dr`, stern `ds` and bow `db` deflections [rad].
    pub fn offset(&self, dr: f64, ds: f64, db: f64) -> Commands {
        Commands {
            delta: unmix(self.config, self.rudder + dr, self.stern + ds),
            delta_b: self.bow + db,
            n: self.rpm,
            ..Commands::default()
        }
    }

    /// The datum itself.
    pub fn commands(&self) -> Commands {
        self.offset(0.0, 0.0, 0.0)
    }

    /// A schedule change setting all five planes to the datum plus `dr`, `ds`, `db` [rad].
    pub fn change(&self, dr: f64, ds: f64, db: f64) -> CommandChange {
        self.absolute(self.rudder + dr, self.stern + ds, self.bow + db)
    }

    /// A schedule change setting all five planes to the mixed angles `dr`, `ds` and the bow
    /// angle `db` [rad], regardless of the datum.
    pub fn absolute(&self, dr: f64, ds: f64, db: f64) -> CommandChange {
        CommandChange {
            planes: unmix(self.config, dr, ds).map(Some),
            bow: Some(db),
            ..CommandChange::default()
        }
    }
}

/// Start conditions resolved against a vessel: SI values, the initial state and the datum.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// Initial state at t = 0.
    pub initial: StateVector,
    /// The command datum.
    pub datum: Datum,
    /// The trim, with `start_trim: neutral`.
    pub trim: Option<NeutralTrim>,
    /// Validity limits of the run.
    pub limits: ValidityLimits,
    /// u0 [m/s].
    pub speed_mps: f64,
    /// z0(0) [m].
    pub depth_m: f64,
    /// psi(0) [rad].
    pub heading_rad: f64,
    /// theta(0) [rad].
    pub pitch_rad: f64,
}

impl StartConditions {
    /// Checks the keys and builds the start. `bow` [rad] is the bow-plane angle of the trim
    /// (0 except for the neutral-level-flight kind, which also sets `always_neutral`).
    pub(crate) fn resolve(
        &self,
        check: &Checker,
        options: ModelOptions,
        bow: f64,
        always_neutral: bool,
    ) -> Result<Start, ManoeuvreError> {
        let vessel = check.vessel;
        let speed_kn = check.finite("speed_kn", self.speed_kn)?;
        if speed_kn < 0.0 {
            return Err(check.invalid(
                "speed_kn",
                format!("must be >= 0 kn (the model is for headway), found {speed_kn}"),
            ));
        }
        let u0 = speed_kn * KNOT;
        let depth = check.finite("depth_m", self.depth_m)?;
        let surface = check.finite("surface_limit_m", self.surface_limit_m)?;
        if depth <= surface {
            return Err(check.invalid(
                "depth_m",
                format!("{depth} m is not below surface_limit_m ({surface} m)"),
            ));
        }
        if let Some(limit) = self.depth_limit_m
            && check.finite("depth_limit_m", limit)? <= depth
        {
            return Err(check.invalid(
                "depth_limit_m",
                format!("{limit} m is not below depth_m ({depth} m)"),
            ));
        }
        let heading = check.finite("heading_deg", self.heading_deg)?.to_radians();
        let neutral = match self.start_trim {
            Some(StartTrim::Zero) if always_neutral => {
                return Err(check.invalid(
                    "start_trim",
                    "this kind always starts from its neutral level flight; `zero` contradicts it",
                ));
            }
            t => always_neutral || t == Some(StartTrim::Neutral),
        };
        let config = vessel.data.control_surfaces.stern_configuration;
        let limits = ValidityLimits {
            surface_m: Some(surface),
            depth_m: self.depth_limit_m,
        };
        let (state, datum, trim) = if neutral {
            if self.initial_rpm.is_some() {
                return Err(check.invalid(
                    "initial_rpm",
                    "cannot be given with start_trim: neutral (the trim solves the rpm)",
                ));
            }
            let trim = neutral_level_flight(vessel, u0, bow, options)?;
            let state = State {
                u: u0,
                w: trim.w_mps,
                theta: trim.theta_rad,
                phi: trim.phi_rad,
                psi: heading,
                z0: depth,
                delta: unmix(config, 0.0, trim.ds_rad),
                delta_b: bow,
                n: trim.rpm,
                ..State::default()
            };
            let datum = Datum {
                rudder: 0.0,
                stern: trim.ds_rad,
                bow,
                rpm: trim.rpm,
                config,
            };
            (state, datum, Some(trim))
        } else {
            let n0 = match self.initial_rpm {
                Some(n) => check.rpm("initial_rpm", n)?,
                None => {
                    let n = vessel.rpm_for_speed(u0);
                    let limit = vessel.data.propeller.n_max_rpm;
                    if n > limit {
                        return Err(check.invalid(
                            "speed_kn",
                            format!(
                                "{speed_kn} kn needs {n:.1} rpm to hold, beyond n_max_rpm ({limit})"
                            ),
                        ));
                    }
                    n
                }
            };
            let state = State {
                u: u0,
                psi: heading,
                z0: depth,
                n: n0,
                ..State::default()
            };
            let datum = Datum {
                rudder: 0.0,
                stern: 0.0,
                bow: 0.0,
                rpm: n0,
                config,
            };
            (state, datum, None)
        };
        Ok(Start {
            initial: state.to_vector(),
            datum,
            trim,
            limits,
            speed_mps: u0,
            depth_m: depth,
            heading_rad: heading,
            pitch_rad: state.theta,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::forces::planes::mix;

    fn flipper() -> Vessel {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("coefficients/flipper_topolino.yaml");
        crate::dataset::load_vessel(&path)
            .expect("shipped vessel loads")
            .vessel
    }

    fn conditions() -> StartConditions {
        StartConditions {
            speed_kn: 5.0,
            depth_m: 200.0,
            heading_deg: 0.0,
            initial_rpm: None,
            start_trim: None,
            surface_limit_m: DEFAULT_SURFACE_LIMIT_M,
            depth_limit_m: None,
            control: None,
        }
    }

    fn resolve(
        v: &Vessel,
        c: StartConditions,
        always_neutral: bool,
    ) -> Result<Start, ManoeuvreError> {
        let check = Checker {
            kind: "test",
            vessel: v,
            design: v,
        };
        c.resolve(&check, ModelOptions::default(), 0.0, always_neutral)
    }

    #[test]
    fn zero_start_is_the_model_text_start() {
        let v = flipper();
        let s = resolve(&v, conditions(), false).unwrap();
        assert_eq!(s.initial, straight_and_level(&v, 5.0 * KNOT, 200.0, None));
        assert_eq!(s.datum.commands().n, v.rpm_for_speed(5.0 * KNOT));
        assert_eq!(s.datum.commands().delta, [0.0; 4]);
        assert_eq!(s.limits.surface_m, Some(10.0));
        assert!(s.trim.is_none());
    }

    #[test]
    fn heading_and_rpm_are_taken_as_given() {
        let v = flipper();
        let c = StartConditions {
            heading_deg: 90.0,
            initial_rpm: Some(60.0),
            ..conditions()
        };
        let s = resolve(&v, c, false).unwrap();
        let st = State::from_vector(&s.initial);
        assert!((st.psi - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!((st.n, s.datum.rpm), (60.0, 60.0));
    }

    #[test]
    fn neutral_start_makes_the_trim_the_datum() {
        let v = flipper();
        let c = StartConditions {
            start_trim: Some(StartTrim::Neutral),
            ..conditions()
        };
        let s = resolve(&v, c, false).unwrap();
        let trim = s.trim.unwrap();
        let (dr, ds) = mix(
            SternConfiguration::Cross,
            &s.datum.offset(0.1, 0.0, 0.0).delta,
        );
        assert!((dr - 0.1).abs() < 1e-15 && (ds - trim.ds_rad).abs() < 1e-15);
        assert_eq!(s.pitch_rad, trim.theta_rad);
        let abs = s.datum.absolute(0.0, 0.3, 0.0);
        assert_eq!(
            abs.planes.map(Option::unwrap),
            unmix(SternConfiguration::Cross, 0.0, 0.3)
        );
    }

    #[test]
    fn contradictions_are_errors_naming_the_key() {
        let v = flipper();
        let key = |c: StartConditions, always: bool| match resolve(&v, c, always) {
            Err(ManoeuvreError::Invalid { key, .. }) => key,
            other => panic!("{other:?}"),
        };
        let zero = StartConditions {
            start_trim: Some(StartTrim::Zero),
            ..conditions()
        };
        assert_eq!(key(zero, true), "start_trim");
        let shallow = StartConditions {
            depth_m: 5.0,
            ..conditions()
        };
        assert_eq!(key(shallow, false), "depth_m");
        let limit = StartConditions {
            depth_limit_m: Some(150.0),
            ..conditions()
        };
        assert_eq!(key(limit, false), "depth_limit_m");
        let fast = StartConditions {
            speed_kn: 30.0,
            ..conditions()
        };
        assert_eq!(key(fast, false), "speed_kn");
        let astern = StartConditions {
            speed_kn: -1.0,
            ..conditions()
        };
        assert_eq!(key(astern, false), "speed_kn");
        let nan = StartConditions {
            heading_deg: f64::NAN,
            ..conditions()
        };
        assert_eq!(key(nan, false), "heading_deg");
    }
}
