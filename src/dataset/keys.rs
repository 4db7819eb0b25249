//! The scalar values of a data set by their vessel-file key, section-qualified as the file
//! writes them (`hydrodynamics.M_q`, `cross_flow.Cd`, `vortex.Cl`, `mass.zG`): the keys an
//! uncertainty campaign may perturb (issue 12), read from and written into a
//! [`VesselData`] before [`Vessel::new`] derives the vessel again.
//!
//! The values are in the units the model uses (SI; the hydrodynamic coefficients
//! dimensionless); only keys whose file unit is the model's unit are listed, so a perturbation
//! written in the file's terms means the same in the model's. Angles (`vortex.beta_st`) and
//! rpm-scaled propeller data are left out.

use crate::physics::coefficients::{COEFFICIENT_KEYS, UNUSED_KEYS};
use crate::physics::vessel::{DeriveError, Vessel, VesselData};

/// The keys of the `mass` section that may be perturbed (metres, kilograms, newtons and the
/// dimensionless radii of gyration).
const MASS_KEYS: &[&str] = &[
    "mass", "weight", "buoyancy", "xG", "yG", "zG", "xB", "yB", "zB", "kxx", "kyy", "kzz", "kxy",
    "kzx", "kyz",
];

/// Every perturbable key, in file order: `mass.*`, the hydrodynamic coefficients that enter
/// the model (docs/model.md Sec. 4.7 lists those that do not), `cross_flow.Cd`, `vortex.Cl`.
pub fn scalar_keys() -> Vec<String> {
    let mut keys: Vec<String> = MASS_KEYS.iter().map(|k| format!("mass.{k}")).collect();
    keys.extend(
        COEFFICIENT_KEYS
            .iter()
            .filter(|k| !UNUSED_KEYS.contains(k))
            .map(|k| format!("hydrodynamics.{k}")),
    );
    keys.push("cross_flow.Cd".into());
    keys.push("vortex.Cl".into());
    keys
}

/// The slot of `key` in `data`, if it is a perturbable key.
pub fn value_mut<'d>(data: &'d mut VesselData, key: &str) -> Option<&'d mut f64> {
    let (section, name) = key.split_once('.')?;
    match section {
        "hydrodynamics" if !UNUSED_KEYS.contains(&name) => data.hydro.get_mut(name),
        "cross_flow" if name == "Cd" => Some(&mut data.cd),
        "vortex" if name == "Cl" => Some(&mut data.vortex.cl),
        "mass" => match name {
            "mass" => Some(&mut data.mass),
            "weight" => Some(&mut data.weight),
            "buoyancy" => Some(&mut data.buoyancy),
            "xG" => Some(&mut data.cg[0]),
            "yG" => Some(&mut data.cg[1]),
            "zG" => Some(&mut data.cg[2]),
            "xB" => Some(&mut data.cb[0]),
            "yB" => Some(&mut data.cb[1]),
            "zB" => Some(&mut data.cb[2]),
            "kxx" => Some(&mut data.k_diag[0]),
            "kyy" => Some(&mut data.k_diag[1]),
            "kzz" => Some(&mut data.k_diag[2]),
            "kxy" => Some(&mut data.k_prod[0]),
            "kzx" => Some(&mut data.k_prod[1]),
            "kyz" => Some(&mut data.k_prod[2]),
            _ => None,
        },
        _ => None,
    }
}

/// The value of `key` in `data`, if it is a perturbable key.
pub fn value(data: &VesselData, key: &str) -> Option<f64> {
    let mut copy = data.clone();
    value_mut(&mut copy, key).map(|v| *v)
}

/// `vessel` with the values `changes` (key, value) written into its data and every derived
/// quantity derived again; the force contributions beyond the Thune model (the ballast) are
/// kept, as they depend on no perturbable key. Unknown keys are ignored (the caller checked
/// them against [`scalar_keys`]).
pub fn with_values(vessel: &Vessel, changes: &[(&str, f64)]) -> Result<Vessel, DeriveError> {
    let mut data = vessel.data.clone();
    for (key, v) in changes {
        if let Some(slot) = value_mut(&mut data, key) {
            *slot = *v;
        }
    }
    let mut out = Vessel::new(data)?;
    out.contributions = vessel.contributions.clone();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncertainty_every_listed_key_reaches_a_value() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("coefficients/flipper_topolino.yaml");
        let loaded = crate::dataset::load_vessel(&path).unwrap();
        let data = &loaded.vessel.data;
        for k in scalar_keys() {
            assert!(value(data, &k).is_some(), "{k}");
        }
        assert_eq!(value(data, "mass.zG"), Some(-0.36697));
        assert_eq!(value(data, "hydrodynamics.X_udot"), Some(-0.00048129));
        assert_eq!(value(data, "hydrodynamics.K_4S"), None, "not in the model");
        assert_eq!(value(data, "vortex.beta_st"), None);
        let v = with_values(
            &loaded.vessel,
            &[("hydrodynamics.M_q", -0.02), ("cross_flow.Cd", 0.9)],
        )
        .unwrap();
        assert_eq!(v.data.hydro.m_q, -0.02);
        assert_eq!(v.data.cd, 0.9);
        assert_eq!(v.contributions.len(), loaded.vessel.contributions.len());
    }
}
