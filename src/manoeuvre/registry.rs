//! The manoeuvre-kind registry: what every kind declares beside its command logic, and the one
//! list of kinds ([`kinds!`], invoked in `manoeuvre/mod.rs`) that builds
//! [`Manoeuvre`](super::Manoeuvre) from them.
//!
//! A kind declares, in its own file,
//! - its name and keys: the `manoeuvre_spec!` struct, whose fields carry their unit and default
//!   (the [`Key`] table `KEYS`, which the JSON schema, the docs test and the `--set` reader use);
//! - its [`Kind`]: the [`MetricFamily`] that picks its metrics in `campaign::evaluate` and the
//!   [`FigureFamily`] that picks its figures in the report (a function of the parsed manoeuvre,
//!   so a zig-zag or a step response can depend on its plane).
//!
//! Both families are matched exhaustively where they are used, and forgetting [`Kind`] for a
//! listed kind does not compile, so a new kind never falls back to another kind's metrics or
//! figures.

// The kind list is expanded in `manoeuvre/mod.rs`, where `Manoeuvre` is defined: this file
// names it only inside the macro, so it does not import from its parent.

/// Which metric extraction a kind's cases get (besides the extrema every case gets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricFamily {
    /// Turning-circle metrics (advance, transfer, tactical diameter, ...) from the order time.
    Turning,
    /// Zig-zag overshoots, in the plane of the hints (stern: vertical, otherwise horizontal).
    Zigzag,
    /// Failure-recovery metrics from the counter manoeuvre.
    Failure,
    /// Speed and shaft build-up.
    Acceleration,
    /// Meander (pitch reset) metrics.
    Meander,
    /// Step-response metrics (steady values and times after each step).
    Steps,
    /// Only the closed-loop metrics (depth or course change by the autopilot).
    ClosedLoop,
}

/// Which time-series figures a kind's section shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureFamily {
    /// Track with hull outlines and limits, depth, heel.
    Turning,
    /// Heading change and rudder per case with the overshoots marked, track.
    ZigzagHorizontal,
    /// Pitch and stern planes per case with the overshoots marked, depth.
    ZigzagVertical,
    /// Track, heading change and rudder, yaw rate.
    Horizontal,
    /// Depth, pitch, planes (and the four stern planes and heel for a jammed plane).
    Failure,
    /// Speed, shaft speed, torque.
    Acceleration,
    /// Depth, pitch, planes.
    Vertical,
}

/// What a kind declares besides its keys and command logic. Every kind listed in [`kinds!`]
/// must implement it (a missing implementation is a compile error).
pub trait Kind {
    /// The metric family of every manoeuvre of the kind.
    const METRIC_FAMILY: MetricFamily;
    /// The figure family of this manoeuvre (may depend on its keys, e.g. the plane).
    fn figure_family(&self) -> FigureFamily;
}

/// What a key means when it is left out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyDefault {
    /// The key must be given.
    Required,
    /// Left out, the key has this value (in the key's unit, as a campaign would write it).
    Value(&'static str),
    /// Left out, the key is unset; the text says what that means.
    Unset(&'static str),
}

/// One key of a manoeuvre kind, as a campaign or `--set` writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// The key's name (its unit is the name's suffix where it has one).
    pub name: &'static str,
    /// Unit of the value (`kn`, `deg`, `s`, `m`, `rpm`, ...); empty for a name, count or switch.
    pub unit: &'static str,
    /// What leaving the key out means.
    pub default: KeyDefault,
}

impl Key {
    /// Whether the key must be given.
    pub fn required(&self) -> bool {
        self.default == KeyDefault::Required
    }
}

/// The start keys every kind takes after its own (see [`crate::manoeuvre::start`]), in the
/// order of the struct fields `manoeuvre_spec!` adds.
pub const START_KEYS: [Key; 7] = [
    Key {
        name: "depth_m",
        unit: "m",
        default: KeyDefault::Value("200"),
    },
    Key {
        name: "heading_deg",
        unit: "deg",
        default: KeyDefault::Value("0"),
    },
    Key {
        name: "initial_rpm",
        unit: "rpm",
        default: KeyDefault::Unset("the self-propulsion rpm of speed_kn"),
    },
    Key {
        name: "start_trim",
        unit: "",
        default: KeyDefault::Unset("zero (neutral for neutral_level_flight)"),
    },
    Key {
        name: "surface_limit_m",
        unit: "m",
        default: KeyDefault::Value("10"),
    },
    Key {
        name: "depth_limit_m",
        unit: "m",
        default: KeyDefault::Unset("no depth limit"),
    },
    Key {
        name: "control",
        unit: "",
        default: KeyDefault::Unset("off (open loop)"),
    },
];

/// A kind's entry in the registry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KindInfo {
    /// The kind name, as in campaigns and on the command line.
    pub kind: &'static str,
    /// Its keys, its own first, then [`START_KEYS`], in declaration order.
    pub keys: &'static [Key],
    /// Its metric family.
    pub metric_family: MetricFamily,
}

/// Builds [`Manoeuvre`](super::Manoeuvre) and its registry from the list of kind structs: the
/// enum (one variant per kind, named like its struct), `Manoeuvre::KINDS`,
/// `Manoeuvre::REGISTRY`, `Manoeuvre::kind_info` and the per-manoeuvre dispatch. Each struct must come from `manoeuvre_spec!` and implement
/// [`Plan`](super::prepare::Plan) and [`Kind`].
macro_rules! kinds {
    ($($variant:ident),* $(,)?) => {
        /// One manoeuvre with its parameters. In YAML it is a single-key mapping from the kind to
        /// its keys (`turning_circle: {speed_kn: 5, rudder_deg: -20}`); see also
        /// [`Manoeuvre::deserialize_kind`] for a kind given beside its keys.
        #[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
        #[serde(rename_all = "snake_case")]
        pub enum Manoeuvre {
            $(
                #[doc = concat!("See [`", stringify!($variant), "`].")]
                $variant($variant),
            )*
        }

        impl Manoeuvre {
            /// The kind names, as in campaigns and on the command line.
            pub const KINDS: &'static [&'static str] = &[$($variant::KIND),*];

            /// Every kind's registry entry, in the order of [`Manoeuvre::KINDS`].
            pub const REGISTRY: &'static [$crate::manoeuvre::registry::KindInfo] = &[$(
                $crate::manoeuvre::registry::KindInfo {
                    kind: $variant::KIND,
                    keys: $variant::KEYS,
                    metric_family:
                        <$variant as $crate::manoeuvre::registry::Kind>::METRIC_FAMILY,
                }
            ),*];

            /// The registry entry of the kind named `kind`, or `None` for a name that is not a
            /// kind.
            pub fn kind_info(kind: &str) -> Option<&'static $crate::manoeuvre::registry::KindInfo> {
                Manoeuvre::REGISTRY.iter().find(|k| k.kind == kind)
            }

            /// This manoeuvre's kind name.
            pub fn kind(&self) -> &'static str {
                match self { $(Manoeuvre::$variant(_) => $variant::KIND),* }
            }

            /// The common start keys.
            pub fn start(&self) -> $crate::manoeuvre::StartConditions {
                match self { $(Manoeuvre::$variant(m) => m.start()),* }
            }

            /// Sets the `control` start key (the autopilots; `None` is `off`).
            pub fn set_control(&mut self, control: Option<$crate::autopilot::ControlSpec>) {
                match self { $(Manoeuvre::$variant(m) => m.control = control),* }
            }

            /// This manoeuvre's metric family.
            pub fn metric_family(&self) -> $crate::manoeuvre::registry::MetricFamily {
                match self {
                    $(Manoeuvre::$variant(_) =>
                        <$variant as $crate::manoeuvre::registry::Kind>::METRIC_FAMILY),*
                }
            }

            /// This manoeuvre's figure family.
            pub fn figure_family(&self) -> $crate::manoeuvre::registry::FigureFamily {
                match self {
                    $(Manoeuvre::$variant(m) =>
                        $crate::manoeuvre::registry::Kind::figure_family(m)),*
                }
            }

            pub(crate) fn plan_of(&self) -> &dyn $crate::manoeuvre::prepare::Plan {
                match self { $(Manoeuvre::$variant(m) => m),* }
            }

            /// Deserializes the keys of the kind named `kind` from any serde deserializer (for a
            /// campaign that gives the kind beside its keys); an unknown kind is the
            /// deserializer's `unknown_variant` error.
            pub fn deserialize_kind<'de, D: serde::Deserializer<'de>>(
                kind: &str,
                deserializer: D,
            ) -> Result<Manoeuvre, D::Error> {
                use serde::Deserialize;
                $(
                    if kind == $variant::KIND {
                        return $variant::deserialize(deserializer).map(Manoeuvre::$variant);
                    }
                )*
                Err(serde::de::Error::unknown_variant(kind, Manoeuvre::KINDS))
            }
        }
    };
}
pub(crate) use kinds;
