//! What the report states once about signs and paths: the sign conventions (which rudder sign
//! turns to starboard, which plane sign dives), read from the vessel's own control derivatives
//! (docs/model.md Sec. 1.3: the signs follow from the coefficients, no separate rule is
//! applied), and file paths as a reader writes them (`coefficients/boat.yaml`, not
//! `campaigns/../coefficients/boat.yaml`).

use std::path::{Component, Path, PathBuf};

use crate::campaign::results::VesselSummary;

/// The sign conventions of the report, one sentence each: the frames, then what a positive
/// rudder, stern-plane and bow-plane angle does with this vessel's N_dr, M_ds and M_db (a
/// derivative the summary does not have, or that is zero, is left out).
pub fn sign_conventions(summary: Option<&VesselSummary>) -> Vec<String> {
    let mut out = vec![
        "Depth z0 is positive downwards; heading ψ grows as the boat turns to starboard; heel φ \
         is positive starboard side down; pitch θ positive bow up (SNAME axes: x forward, y to \
         starboard, z down)."
            .to_string(),
        "A plane angle is positive when its trailing edge moves to port (rudder δr, stern planes \
         δs, bow planes δb)."
            .to_string(),
    ];
    let Some(s) = summary else {
        return out;
    };
    let coefficient = |key: &str| {
        s.coefficients
            .iter()
            .find(|c| c.key == key)
            .map(|c| c.value)
            .filter(|v| *v != 0.0)
    };
    if let Some(n) = coefficient("N_dr") {
        // N grows with N_dr δr: N < 0 turns the bow to port (docs/model.md Sec. 1.3).
        let (positive, negative) = if n < 0.0 {
            ("port", "starboard")
        } else {
            ("starboard", "port")
        };
        out.push(format!(
            "With this vessel (N_dr = {}): a positive rudder angle turns the boat to {positive}, \
             a negative one to {negative}.",
            people(n)
        ));
    }
    if let Some(m) = coefficient("M_ds") {
        let does = if m < 0.0 {
            "puts the bow down: the boat dives"
        } else {
            "puts the bow up: the boat rises"
        };
        out.push(format!(
            "A positive stern-plane angle (M_ds = {}) {does}.",
            people(m)
        ));
    }
    if let Some(m) = coefficient("M_db") {
        let does = if m > 0.0 {
            "puts the bow up: the boat rises"
        } else {
            "puts the bow down: the boat dives"
        };
        out.push(format!(
            "A positive bow-plane angle (M_db = {}) {does}.",
            people(m)
        ));
    }
    out
}

fn people(x: f64) -> String {
    crate::campaign::record::people(x)
}

/// `path` with its `.` and `dir/..` pairs removed as text (`campaigns/../coefficients/a.yaml`
/// -> `coefficients/a.yaml`); a leading `..` that has nothing to cancel is kept. Only for
/// showing: the file system is not asked (a symbolic link could make the two differ).
pub fn tidy_path(path: &str) -> String {
    let mut out: Vec<Component> = Vec::new();
    for c in Path::new(path).components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            other => out.push(other),
        }
    }
    if out.is_empty() {
        return ".".to_string();
    }
    out.iter()
        .collect::<PathBuf>()
        .to_string_lossy()
        .into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::results::Coefficient;

    #[test]
    fn paths_lose_their_detours() {
        assert_eq!(
            tidy_path("campaigns/../coefficients/flipper_topolino.yaml"),
            "coefficients/flipper_topolino.yaml"
        );
        assert_eq!(tidy_path("./a/./b/../c.csv"), "a/c.csv");
        assert_eq!(tidy_path("../other/x.yaml"), "../other/x.yaml");
        assert_eq!(tidy_path("a/../../x"), "../x");
        assert_eq!(tidy_path("/tmp/../etc/x"), "/etc/x");
        assert_eq!(tidy_path("a/.."), ".");
    }

    fn summary(n_dr: f64, m_ds: f64, m_db: f64) -> VesselSummary {
        let mut s: VesselSummary = serde_json::from_value(serde_json::json!({
            "name": "v", "length_m": 62.0, "beam_m": 7.3, "mass_kg": 1.0,
            "weight_minus_buoyancy_n": 0.0, "cg_m": [0.0, 0.0, 0.0], "cb_m": [0.0, 0.0, 0.0],
            "propeller_diameter_m": 3.7, "max_shaft_speed_rpm": 250.0, "max_torque_nm": 1.0,
            "j_ss": 0.6, "stern_configuration": "Cross", "max_deflection_rad": 0.61,
            "coefficients": []}))
        .unwrap();
        for (key, value) in [("N_dr", n_dr), ("M_ds", m_ds), ("M_db", m_db)] {
            s.coefficients.push(Coefficient {
                key: key.into(),
                value,
            });
        }
        s
    }

    #[test]
    fn the_signs_follow_the_vessel_s_control_derivatives() {
        // Flipper Topolino's signs (docs/model.md Sec. 1.3).
        let s = sign_conventions(Some(&summary(-0.0015498, -0.0071, 0.0025)));
        assert_eq!(s.len(), 5);
        assert!(
            s[2].contains(
                "a positive rudder angle turns the boat to port, a negative one to starboard"
            ),
            "{}",
            s[2]
        );
        assert!(s[3].ends_with("the boat dives."), "{}", s[3]);
        assert!(s[4].ends_with("the boat rises."), "{}", s[4]);
        // A vessel whose derivatives have the other signs reads the other way round.
        let s = sign_conventions(Some(&summary(0.0015, 0.0071, -0.0025)));
        assert!(s[2].contains("turns the boat to starboard, a negative one to port"));
        assert!(s[3].ends_with("the boat rises.") && s[4].ends_with("the boat dives."));
        // Without a summary: the frames only.
        assert_eq!(sign_conventions(None).len(), 2);
    }
}
