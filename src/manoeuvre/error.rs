//! The errors of reading and preparing a manoeuvre.

use crate::physics::trim::TrimError;
pub use crate::physics::trim::TrimFailure;

/// Why a manoeuvre could not be read or prepared. Every message names the manoeuvre kind and,
/// where there is one, the key (`zigzag: switch_deg: must be > 0, found -5`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManoeuvreError {
    /// The kind is not one of [`Manoeuvre::KINDS`](super::Manoeuvre::KINDS).
    #[error("unknown manoeuvre kind `{kind}`{}, expected one of {}", hint(.suggestion), list(.valid))]
    UnknownKind {
        kind: String,
        suggestion: Option<&'static str>,
        valid: &'static [&'static str],
    },
    /// A key that the kind does not have.
    #[error("{kind}: {key}: unknown key{}, valid keys are {}", hint(.suggestion), list(.valid))]
    UnknownKey {
        kind: &'static str,
        key: String,
        suggestion: Option<&'static str>,
        valid: &'static [&'static str],
    },
    /// A required key that was not given.
    #[error("{kind}: {key}: required key missing")]
    MissingKey { kind: &'static str, key: String },
    /// A value of the wrong type or form (`speed_kn: expected a number, found `fast``).
    #[error("{kind}: {key}: {message}")]
    BadValue {
        kind: &'static str,
        key: String,
        message: String,
    },
    /// Any other problem reported while deserializing (message from the deserializer).
    #[error("{kind}: {message}")]
    Parse { kind: &'static str, message: String },
    /// A value of the right type outside its valid range, or keys that contradict each other.
    #[error("{kind}: {key}: {message}")]
    Invalid {
        kind: &'static str,
        key: String,
        message: String,
    },
    /// A run setting (duration, sample interval, solver) that cannot be used.
    #[error("{kind}: run settings: {message}")]
    Settings { kind: &'static str, message: String },
    /// No neutral level flight (ISO 13643-5 3.3) exists at the speed within the vessel's limits.
    #[error(
        "no neutral level flight at {speed_kn:.3} kn with the bow planes at {bow_deg:.2} deg: {reason}"
    )]
    NoTrim {
        speed_kn: f64,
        bow_deg: f64,
        reason: TrimFailure,
    },
}

impl From<TrimError> for ManoeuvreError {
    fn from(e: TrimError) -> Self {
        ManoeuvreError::NoTrim {
            speed_kn: e.speed_kn,
            bow_deg: e.bow_deg,
            reason: e.reason,
        }
    }
}

fn hint(suggestion: &Option<&'static str>) -> String {
    suggestion.map_or_else(String::new, |s| format!(" (did you mean `{s}`?)"))
}

fn list(valid: &[&str]) -> String {
    let names: Vec<String> = valid.iter().map(|k| format!("`{k}`")).collect();
    names.join(", ")
}

pub use crate::yaml::nearest;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_finds_misspellings_only() {
        const KEYS: &[&str] = &["speed_kn", "rudder_deg", "depth_m"];
        assert_eq!(nearest("rudder_dg", KEYS), Some("rudder_deg"));
        assert_eq!(nearest("Speed_kn", KEYS), Some("speed_kn"));
        assert_eq!(nearest("trim", KEYS), None);
    }

    #[test]
    fn unknown_key_message_names_kind_key_suggestion_and_valid_keys() {
        let e = ManoeuvreError::UnknownKey {
            kind: "turning_circle",
            key: "rudder_dg".into(),
            suggestion: Some("rudder_deg"),
            valid: &["speed_kn", "rudder_deg"],
        };
        assert_eq!(
            e.to_string(),
            "turning_circle: rudder_dg: unknown key (did you mean `rudder_deg`?), \
             valid keys are `speed_kn`, `rudder_deg`"
        );
    }
}
