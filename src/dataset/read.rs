//! Pass 1: walk the tree section by section (docs/vessel-format.md Sec. 3), check structure and types
//! (Sec. 5 rules 1-2) and assemble [`VesselData`] in SI units.
//!
//! The reading code is the key table: every key a section may hold is looked up here, and
//! [`MapReader::finish`] reports all others as unknown. A value that is missing or ill-typed is
//! reported and replaced by a placeholder in `data`; only values that were read correctly (or
//! defaulted) are entered in [`Read::leaves`], and pass 2 checks a rule only when every value it
//! needs is there, so one mistake is reported once.

use std::collections::{BTreeMap, HashMap};

use crate::physics::ballast::{AirBank, BallastData, Compartment, TankGroup};
use crate::physics::coefficients::{COEFFICIENT_KEYS, Coefficients};
use crate::physics::vessel::{
    ControlSurfaceData, HullSection, PropellerData, SternConfiguration, VesselData, VortexData,
};

use super::walk::{
    Diagnostics, MapReader, boolean, check_keys, finite, integer, list, nearest, string,
};
use crate::yaml::tree::{Node, Pos, SpannedNode, pos};

/// The top-level sections, in file order (docs/vessel-format.md Sec. 1).
pub(crate) const SECTIONS: &[&str] = &[
    "vessel",
    "environment",
    "geometry",
    "mass",
    "hydrodynamics",
    "hull_sections",
    "cross_flow",
    "vortex",
    "propeller",
    "control_surfaces",
    "ballast",
    "provenance",
];

/// A value that was read correctly (or defaulted): where it is and, for numbers, its value in the
/// file's units (degrees stay degrees here).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Leaf {
    pub pos: Pos,
    pub number: Option<f64>,
}

/// The outcome of pass 1.
#[derive(Debug)]
pub(crate) struct Read {
    /// The data in SI units; placeholders where a value is missing or ill-typed.
    pub data: VesselData,
    /// Every value read correctly or defaulted, and every section present, by YAML path.
    pub leaves: HashMap<String, Leaf>,
    /// `control_surfaces.stern_coefficients_per_plane`, if given and a boolean.
    pub per_plane: Option<(bool, Pos)>,
    /// Hydrodynamic keys absent from the file (defaulted to 0).
    pub defaulted: Vec<String>,
    pub provenance: BTreeMap<String, String>,
    pub description: Option<String>,
    pub sources: Vec<String>,
}

impl Read {
    /// The file value at `path` and its position, if it was read correctly.
    pub fn num(&self, path: &str) -> Option<(f64, Pos)> {
        self.leaves
            .get(path)
            .and_then(|l| l.number.map(|v| (v, l.pos)))
    }

    /// Where `path` is (a value or a section), if it was read correctly.
    pub fn pos(&self, path: &str) -> Option<Pos> {
        self.leaves.get(path).map(|l| l.pos)
    }

    /// Whether every one of `paths` was read correctly.
    pub fn all_read<S: AsRef<str>>(&self, paths: &[S]) -> bool {
        paths.iter().all(|p| self.leaves.contains_key(p.as_ref()))
    }
}

/// Reads the whole document; problems go to `out`.
pub(crate) fn read(root: &SpannedNode, out: &mut Diagnostics) -> Read {
    let mut r = Reader {
        out,
        leaves: HashMap::new(),
    };
    let mut doc = match &root.value {
        Node::Map(_) => MapReader::new(root, String::new(), pos(root), r.out),
        other => {
            r.out.push(
                pos(root),
                "",
                format!(
                    "expected a mapping with the sections {}, found {}",
                    SECTIONS.join(", "),
                    other.describe()
                ),
            );
            MapReader::absent(String::new(), pos(root))
        }
    };
    let (name, description, sources) = r.vessel(&mut doc);
    let mut env = r.section(&mut doc, "environment");
    let rho = r.number(&mut env, "rho");
    let g = r.number(&mut env, "g");
    env.finish(r.out);

    let mut geo = r.section(&mut doc, "geometry");
    let length = r.number(&mut geo, "length");
    let xap = r.number(&mut geo, "xap");
    let dbp = r.number(&mut geo, "dbp");
    for info in ["xfp", "hull_diameter", "z1"] {
        r.optional_number(&mut geo, info);
    }
    geo.finish(r.out);

    let mut mass = r.section(&mut doc, "mass");
    let m = r.number(&mut mass, "mass");
    let weight = r.number(&mut mass, "weight");
    let buoyancy = r.number(&mut mass, "buoyancy");
    let cg = ["xG", "yG", "zG"].map(|k| r.number(&mut mass, k));
    let cb = ["xB", "yB", "zB"].map(|k| r.number(&mut mass, k));
    let k_diag = ["kxx", "kyy", "kzz"].map(|k| r.number(&mut mass, k));
    let k_prod = ["kxy", "kzx", "kyz"].map(|k| r.number_or(&mut mass, k, 0.0));
    r.optional_string(&mut mass, "products_of_inertia_convention");
    mass.finish(r.out);

    let (hydro, defaulted) = r.hydrodynamics(&mut doc);
    let hull_sections = r.hull_sections(&mut doc);

    let mut cross = r.section(&mut doc, "cross_flow");
    let cd = r.number(&mut cross, "Cd");
    cross.finish(r.out);

    let vortex = r.vortex(&mut doc);
    let propeller = r.propeller(&mut doc);
    let (control_surfaces, per_plane) = r.control_surfaces(&mut doc);
    let ballast = r.ballast(&mut doc);
    let provenance = r.provenance(&mut doc);
    doc.finish(r.out);

    let data = VesselData {
        name,
        rho,
        g,
        length,
        xap,
        dbp,
        mass: m,
        weight,
        buoyancy,
        cg,
        cb,
        k_diag,
        k_prod,
        hydro,
        hull_sections,
        cd,
        vortex,
        propeller,
        control_surfaces,
        ballast,
    };
    Read {
        data,
        leaves: r.leaves,
        per_plane,
        defaulted,
        provenance,
        description,
        sources,
    }
}

struct Reader<'o> {
    out: &'o mut Diagnostics,
    leaves: HashMap<String, Leaf>,
}

impl Reader<'_> {
    fn record(&mut self, path: String, at: Pos, number: Option<f64>) {
        self.leaves.insert(path, Leaf { pos: at, number });
    }

    /// A required section that must be a mapping; absent stand-in otherwise.
    fn section<'a>(&mut self, doc: &mut MapReader<'a>, key: &'static str) -> MapReader<'a> {
        let path = doc.key_path(key);
        match doc.entry(key) {
            Some((at, node)) => {
                let map = MapReader::new(node, path.clone(), at, self.out);
                if !map.absent {
                    self.record(path, map.pos, None);
                }
                map
            }
            None => {
                if !doc.absent {
                    self.out.push(doc.pos, &path, "required section is missing");
                }
                MapReader::absent(path, doc.pos)
            }
        }
    }

    /// A required finite number; 0 as a placeholder when missing or ill-typed.
    fn number(&mut self, map: &mut MapReader, key: &'static str) -> f64 {
        let path = map.key_path(key);
        let value = map
            .require(key, self.out)
            .and_then(|node| finite(node, &path, self.out).map(|v| (v, pos(node))));
        match value {
            Some((v, at)) => {
                self.record(path, at, Some(v));
                v
            }
            None => 0.0,
        }
    }

    /// An optional finite number.
    fn optional_number(&mut self, map: &mut MapReader, key: &'static str) -> Option<f64> {
        let path = map.key_path(key);
        let node = map.get(key)?;
        let v = finite(node, &path, self.out)?;
        self.record(path, pos(node), Some(v));
        Some(v)
    }

    /// An optional number with a default; a defaulted value is placed at its mapping.
    fn number_or(&mut self, map: &mut MapReader, key: &'static str, default: f64) -> f64 {
        let path = map.key_path(key);
        match map.get(key) {
            Some(node) => finite(node, &path, self.out).map_or(0.0, |v| {
                self.record(path, pos(node), Some(v));
                v
            }),
            None => {
                if !map.absent {
                    self.record(path, map.pos, Some(default));
                }
                default
            }
        }
    }

    fn optional_string(&mut self, map: &mut MapReader, key: &'static str) -> Option<String> {
        let path = map.key_path(key);
        let node = map.get(key)?;
        let s = string(node, &path, self.out)?;
        self.record(path, pos(node), None);
        Some(s)
    }

    fn vessel(&mut self, doc: &mut MapReader) -> (String, Option<String>, Vec<String>) {
        let mut map = self.section(doc, "vessel");
        let name_path = map.key_path("name");
        let name = map
            .require("name", self.out)
            .and_then(|node| string(node, &name_path, self.out))
            .unwrap_or_default();
        let description = self.optional_string(&mut map, "description");
        let mut sources = Vec::new();
        let sources_path = map.key_path("sources");
        if let Some(items) = map
            .get("sources")
            .and_then(|node| list(node, &sources_path, self.out))
        {
            for (i, item) in items.iter().enumerate() {
                sources.extend(string(item, &format!("{sources_path}[{i}]"), self.out));
            }
        }
        map.finish(self.out);
        (name, description, sources)
    }

    /// Every key of Tables E.1-E.2 is optional with default 0; absent ones are listed.
    fn hydrodynamics(&mut self, doc: &mut MapReader) -> (Coefficients, Vec<String>) {
        let mut map = self.section(doc, "hydrodynamics");
        let mut hydro = Coefficients::default();
        let mut defaulted = Vec::new();
        for &key in COEFFICIENT_KEYS {
            let path = map.key_path(key);
            let value = match map.get(key) {
                Some(node) => finite(node, &path, self.out).map(|v| (v, pos(node))),
                None if map.absent => None,
                None => {
                    defaulted.push(key.to_string());
                    Some((0.0, map.pos))
                }
            };
            if let Some((v, at)) = value {
                self.record(path, at, Some(v));
                if let Some(field) = hydro.get_mut(key) {
                    *field = v;
                }
            }
        }
        map.finish(self.out);
        (hydro, defaulted)
    }

    /// The strip table: a list of mappings with exactly `x_from_aft`, `breadth`, `height`.
    /// One entry per list item (placeholders for bad items) so that indices match the file.
    fn hull_sections(&mut self, doc: &mut MapReader) -> Vec<HullSection> {
        let path = doc.key_path("hull_sections");
        let Some((at, node)) = doc.entry("hull_sections") else {
            if !doc.absent {
                self.out.push(doc.pos, &path, "required section is missing");
            }
            return Vec::new();
        };
        let Some(items) = list(node, &path, self.out) else {
            return Vec::new();
        };
        self.record(path.clone(), at, None);
        let mut sections = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let mut map = MapReader::new(item, format!("{path}[{i}]"), pos(item), self.out);
            sections.push(HullSection {
                x_from_aft: self.number(&mut map, "x_from_aft"),
                breadth: self.number(&mut map, "breadth"),
                height: self.number(&mut map, "height"),
            });
            map.finish(self.out);
        }
        sections
    }

    fn vortex(&mut self, doc: &mut MapReader) -> VortexData {
        let mut map = self.section(doc, "vortex");
        let cl = self.number(&mut map, "Cl");
        let x1 = self.number(&mut map, "x1");
        let x_fw = self.number(&mut map, "xFW");
        let z_fw = self.number(&mut map, "zFW");
        let s1 = self.number(&mut map, "S1");
        let s2 = self.number(&mut map, "S2");
        let beta_st = self.number(&mut map, "beta_st");
        let n_path = map.key_path("n_points");
        let n_points = match map.require("n_points", self.out) {
            Some(node) => match integer(node, &n_path, self.out) {
                // Negative counts are left to rule 3 (n_points >= 2).
                Some(n) if n < 0 || usize::try_from(n).is_ok() => {
                    self.record(n_path, pos(node), Some(n as f64));
                    usize::try_from(n).unwrap_or(0)
                }
                Some(n) => {
                    self.out
                        .push(pos(node), &n_path, format!("is too large, found {n}"));
                    0
                }
                None => 0,
            },
            None => 0,
        };
        let z1 = self.number(&mut map, "z1");
        self.optional_number(&mut map, "Ki");
        self.optional_string(&mut map, "Cl_units");
        map.finish(self.out);
        VortexData {
            cl,
            x1,
            x_fw,
            z_fw,
            s1,
            s2,
            beta_st,
            n_points,
            z1,
        }
    }

    /// `kt`, `kq`: lists of exactly 5 finite numbers.
    fn polynomial(&mut self, map: &mut MapReader, key: &'static str) -> [f64; 5] {
        let path = map.key_path(key);
        let mut c = [0.0; 5];
        let Some((at, node)) = map.require_entry(key, self.out) else {
            return c;
        };
        let Some(items) = list(node, &path, self.out) else {
            return c;
        };
        if items.len() != 5 {
            self.out.push(
                at,
                &path,
                format!(
                    "expected a list of exactly 5 numbers [c0, c1, c2, c3, c4], found {} item{}",
                    items.len(),
                    if items.len() == 1 { "" } else { "s" }
                ),
            );
            return c;
        }
        let mut ok = true;
        for (i, item) in items.iter().enumerate() {
            match finite(item, &format!("{path}[{i}]"), self.out) {
                Some(v) => c[i] = v,
                None => ok = false,
            }
        }
        if ok {
            self.record(path, at, None);
        }
        c
    }

    fn propeller(&mut self, doc: &mut MapReader) -> PropellerData {
        let mut map = self.section(doc, "propeller");
        let p = PropellerData {
            diameter: self.number(&mut map, "diameter"),
            wake_fraction: self.number(&mut map, "wake_fraction"),
            thrust_deduction: self.number(&mut map, "thrust_deduction"),
            kt: self.polynomial(&mut map, "kt"),
            kq: self.polynomial(&mut map, "kq"),
            tn: self.number(&mut map, "Tn"),
            n_max_rpm: self.number(&mut map, "n_max_rpm"),
            ndot_max_rpm_s: self.number(&mut map, "ndot_max_rpm_s"),
            q_max: self.number(&mut map, "Q_max"),
            c: self.number_or(&mut map, "C", 1.0),
        };
        map.finish(self.out);
        p
    }

    fn control_surfaces(
        &mut self,
        doc: &mut MapReader,
    ) -> (ControlSurfaceData, Option<(bool, Pos)>) {
        let mut map = self.section(doc, "control_surfaces");
        let path = map.key_path("stern_configuration");
        let mut stern_configuration = SternConfiguration::Cross;
        if let Some(node) = map.require("stern_configuration", self.out) {
            let found = match &node.value {
                Node::Str(s) if s == "cross" => Some(SternConfiguration::Cross),
                Node::Str(s) if s == "cruciform" => Some(SternConfiguration::Cruciform),
                _ => None,
            };
            match found {
                Some(c) => {
                    stern_configuration = c;
                    self.record(path, pos(node), None);
                }
                None => {
                    let hint = match &node.value {
                        Node::Str(s) => nearest(s, &["cross", "cruciform"])
                            .map(|n| format!(", did you mean `{n}`?"))
                            .unwrap_or_default(),
                        _ => String::new(),
                    };
                    self.out.push(
                        pos(node),
                        &path,
                        format!(
                            "expected `cross` or `cruciform`, found {}{hint}",
                            node.value.describe()
                        ),
                    );
                }
            }
        }
        let per_plane_path = map.key_path("stern_coefficients_per_plane");
        let per_plane = map
            .get("stern_coefficients_per_plane")
            .and_then(|node| boolean(node, &per_plane_path, self.out).map(|b| (b, pos(node))));
        let cs = ControlSurfaceData {
            stern_configuration,
            tr: self.number(&mut map, "Tr"),
            // Degrees are converted once, here; the file value stays in `leaves`.
            delta_max: self.number(&mut map, "delta_max_deg").to_radians(),
            delta_rate_max: self.number(&mut map, "delta_rate_max_deg_s").to_radians(),
        };
        self.optional_number(&mut map, "stern_multiplier");
        self.optional_number(&mut map, "bow_plane_vertical_lever_dbp");
        map.finish(self.out);
        (cs, per_plane)
    }

    /// The optional `ballast` section (docs/vessel-format.md Sec. 3.12): `None` when absent.
    fn ballast(&mut self, doc: &mut MapReader) -> Option<BallastData> {
        let path = doc.key_path("ballast");
        let (at, node) = doc.entry("ballast")?;
        let mut map = MapReader::new(node, path.clone(), at, self.out);
        if map.absent {
            return None;
        }
        self.record(path, map.pos, None);
        let sea_temperature = self.number_or(
            &mut map,
            "sea_temperature_K",
            BallastData::DEFAULT_SEA_TEMPERATURE,
        );
        let tanks = self.ballast_list(&mut map, "main_ballast_tanks", true, |r, m| {
            let name = r.name(m);
            let volume = r.number(m, "volume_m3");
            let at = r.point(m);
            let air_path = m.key_path("air");
            let air = match m.require_entry("air", r.out) {
                Some((at, node)) => {
                    let mut a = MapReader::new(node, air_path, at, r.out);
                    let air = AirBank {
                        bottle_volume: r.number(&mut a, "bottle_volume_m3"),
                        pressure: r.number(&mut a, "pressure_Pa"),
                        temperature: r.number(&mut a, "temperature_K"),
                        valve_area: r.number(&mut a, "valve_area_m2"),
                        valve_cd: r.number(&mut a, "valve_cd"),
                    };
                    a.finish(r.out);
                    air
                }
                None => AirBank {
                    bottle_volume: 0.0,
                    pressure: 0.0,
                    temperature: 0.0,
                    valve_area: 0.0,
                    valve_cd: 0.0,
                },
            };
            TankGroup {
                name,
                volume,
                at,
                air,
            }
        });
        let compartments = self.ballast_list(&mut map, "compartments", false, |r, m| {
            let name = r.name(m);
            Compartment {
                name,
                volume: r.number(m, "volume_m3"),
                at: r.point(m),
                hole_cd: r.number(m, "hole_cd"),
            }
        });
        map.finish(self.out);
        Some(BallastData {
            sea_temperature,
            tanks,
            compartments,
        })
    }

    /// A list of mappings in the `ballast` section, each read by `item` (which must ask for
    /// every key it knows; the others are reported as unknown).
    fn ballast_list<T>(
        &mut self,
        map: &mut MapReader,
        key: &'static str,
        required: bool,
        mut item: impl FnMut(&mut Self, &mut MapReader) -> T,
    ) -> Vec<T> {
        let path = map.key_path(key);
        let entry = if required {
            map.require_entry(key, self.out)
        } else {
            map.entry(key)
        };
        let Some((at, node)) = entry else {
            return Vec::new();
        };
        let Some(items) = list(node, &path, self.out) else {
            return Vec::new();
        };
        self.record(path.clone(), at, None);
        let mut out = Vec::with_capacity(items.len());
        for (i, node) in items.iter().enumerate() {
            let mut m = MapReader::new(node, format!("{path}[{i}]"), pos(node), self.out);
            out.push(item(self, &mut m));
            m.finish(self.out);
        }
        out
    }

    /// The required `name` of a tank group or compartment ("" when missing or not a string).
    fn name(&mut self, map: &mut MapReader) -> String {
        let path = map.key_path("name");
        let Some(node) = map.require("name", self.out) else {
            return String::new();
        };
        let Some(name) = string(node, &path, self.out) else {
            return String::new();
        };
        self.record(path, pos(node), None);
        name
    }

    /// A body point `x_m`, `y_m` (default 0), `z_m` [m].
    fn point(&mut self, map: &mut MapReader) -> [f64; 3] {
        [
            self.number(map, "x_m"),
            self.number_or(map, "y_m", 0.0),
            self.number(map, "z_m"),
        ]
    }

    /// Optional free-form section: label -> non-empty string; labels are not checked against keys.
    fn provenance(&mut self, doc: &mut MapReader) -> BTreeMap<String, String> {
        let mut labels = BTreeMap::new();
        let Some(node) = doc.get("provenance") else {
            return labels;
        };
        let Node::Map(entries) = &node.value else {
            self.out.push(
                pos(node),
                "provenance",
                format!(
                    "expected a mapping of labels to strings, found {}",
                    node.value.describe()
                ),
            );
            return labels;
        };
        check_keys(entries, "provenance", self.out, None);
        for (key, value) in entries {
            let Node::Str(label) = &key.value else {
                continue; // reported by check_keys
            };
            let path = format!("provenance.{label}");
            match &value.value {
                Node::Str(text) if !text.trim().is_empty() => {
                    labels.entry(label.clone()).or_insert_with(|| text.clone());
                }
                other => self.out.push(
                    pos(value),
                    &path,
                    format!("expected a non-empty string, found {}", other.describe()),
                ),
            }
        }
        labels
    }
}
