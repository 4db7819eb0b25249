//! Test fixtures: the Flipper Topolino vessel and variants of it.
#![cfg(test)]

use super::ballast::{AirBank, BallastData, Compartment, TankGroup};
use super::vessel::{
    ControlSurfaceData, HullSection, PropellerData, SternConfiguration, Vessel, VesselData,
    VortexData,
};
use serde_json::Value;

const FLIPPER: &str = include_str!("../../coefficients/flipper_topolino.yaml");

/// The shipped Flipper Topolino data set, read with a minimal reader that trusts the file (the
/// validating loader lives in `dataset`).
pub fn flipper_data() -> VesselData {
    let doc: Value = serde_saphyr::from_str(FLIPPER).expect("shipped data set parses");
    let f = |sec: &str, key: &str| {
        doc[sec][key]
            .as_f64()
            .unwrap_or_else(|| panic!("{sec}.{key}"))
    };
    let deg = std::f64::consts::PI / 180.0;
    let mut hydro = super::coefficients::Coefficients::default();
    for (k, v) in doc["hydrodynamics"].as_object().unwrap() {
        *hydro.get_mut(k).unwrap() = v.as_f64().unwrap();
    }
    let list = |sec: &str, key: &str| -> [f64; 5] {
        let a = doc[sec][key].as_array().unwrap();
        std::array::from_fn(|i| a[i].as_f64().unwrap())
    };
    VesselData {
        name: doc["vessel"]["name"].as_str().unwrap().to_string(),
        rho: f("environment", "rho"),
        g: f("environment", "g"),
        length: f("geometry", "length"),
        xap: f("geometry", "xap"),
        dbp: f("geometry", "dbp"),
        mass: f("mass", "mass"),
        weight: f("mass", "weight"),
        buoyancy: f("mass", "buoyancy"),
        cg: [f("mass", "xG"), f("mass", "yG"), f("mass", "zG")],
        cb: [f("mass", "xB"), f("mass", "yB"), f("mass", "zB")],
        k_diag: [f("mass", "kxx"), f("mass", "kyy"), f("mass", "kzz")],
        k_prod: [f("mass", "kxy"), f("mass", "kzx"), f("mass", "kyz")],
        hydro,
        hull_sections: doc["hull_sections"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| HullSection {
                x_from_aft: s["x_from_aft"].as_f64().unwrap(),
                breadth: s["breadth"].as_f64().unwrap(),
                height: s["height"].as_f64().unwrap(),
            })
            .collect(),
        cd: f("cross_flow", "Cd"),
        vortex: VortexData {
            cl: f("vortex", "Cl"),
            x1: f("vortex", "x1"),
            x_fw: f("vortex", "xFW"),
            z_fw: f("vortex", "zFW"),
            s1: f("vortex", "S1"),
            s2: f("vortex", "S2"),
            beta_st: f("vortex", "beta_st"),
            n_points: f("vortex", "n_points") as usize,
            z1: f("vortex", "z1"),
        },
        propeller: PropellerData {
            diameter: f("propeller", "diameter"),
            wake_fraction: f("propeller", "wake_fraction"),
            thrust_deduction: f("propeller", "thrust_deduction"),
            kt: list("propeller", "kt"),
            kq: list("propeller", "kq"),
            tn: f("propeller", "Tn"),
            n_max_rpm: f("propeller", "n_max_rpm"),
            ndot_max_rpm_s: f("propeller", "ndot_max_rpm_s"),
            q_max: f("propeller", "Q_max"),
            c: f("propeller", "C"),
        },
        control_surfaces: ControlSurfaceData {
            stern_configuration: SternConfiguration::Cross,
            tr: f("control_surfaces", "Tr"),
            delta_max: f("control_surfaces", "delta_max_deg") * deg,
            delta_rate_max: f("control_surfaces", "delta_rate_max_deg_s") * deg,
        },
        ballast: ballast(&doc["ballast"]),
    }
}

/// The `ballast` section, if there is one.
fn ballast(b: &Value) -> Option<BallastData> {
    let point = |v: &Value| {
        [
            v["x_m"].as_f64().unwrap(),
            v["y_m"].as_f64().unwrap_or(0.0),
            v["z_m"].as_f64().unwrap(),
        ]
    };
    let items = |key: &str| b[key].as_array().cloned().unwrap_or_default();
    Some(BallastData {
        sea_temperature: b.get("sea_temperature_K")?.as_f64().unwrap(),
        tanks: items("main_ballast_tanks")
            .iter()
            .map(|t| TankGroup {
                name: t["name"].as_str().unwrap().to_string(),
                volume: t["volume_m3"].as_f64().unwrap(),
                at: point(t),
                air: AirBank {
                    bottle_volume: t["air"]["bottle_volume_m3"].as_f64().unwrap(),
                    pressure: t["air"]["pressure_Pa"].as_f64().unwrap(),
                    temperature: t["air"]["temperature_K"].as_f64().unwrap(),
                    valve_area: t["air"]["valve_area_m2"].as_f64().unwrap(),
                    valve_cd: t["air"]["valve_cd"].as_f64().unwrap(),
                },
            })
            .collect(),
        compartments: items("compartments")
            .iter()
            .map(|c| Compartment {
                name: c["name"].as_str().unwrap().to_string(),
                volume: c["volume_m3"].as_f64().unwrap(),
                at: point(c),
                hole_cd: c["hole_cd"].as_f64().unwrap(),
            })
            .collect(),
    })
}

/// Flipper Topolino, derived.
pub fn flipper() -> Vessel {
    Vessel::new(flipper_data()).expect("shipped data set derives")
}

/// The general state of the docs/model.md check values C2/C3.
pub fn c2_state() -> super::state::State {
    super::state::State {
        u: 2.0,
        v: 0.5,
        w: -0.08,
        p: 0.004,
        q: -0.003,
        r: 0.012,
        phi: 0.03,
        theta: -0.05,
        psi: 0.7,
        x0: 100.0,
        y0: -20.0,
        z0: 210.0,
        delta: [-0.1, 0.05, -0.08, 0.12],
        delta_b: 0.06,
        n: 60.0,
    }
}
