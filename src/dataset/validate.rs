//! Pass 2: the value rules of docs/vessel-format.md Sec. 5 (rules 3-7) and its two warnings.
//!
//! Every rule is checked only when all the values it needs were read correctly in pass 1
//! ([`Read::all_read`]), so that a missing or ill-typed value is reported once, by pass 1, and not
//! again by every rule that depends on it. Numbers are compared in the file's units.

use nalgebra::{Matrix3, Matrix6, SymmetricEigen};

use crate::physics::ballast::{MAX_BALLAST_STATES, MAX_COMPARTMENTS, MAX_TANK_GROUPS};
use crate::physics::coefficients::{COEFFICIENT_KEYS, UNUSED_KEYS};
use crate::physics::vessel::{
    SternConfiguration, inertia_matrix, polynomial, self_propulsion_constant,
};

use super::read::Read;
use super::walk::Diagnostics;

/// Most integration points `vortex.n_points` may have (rule 3): the vortex force sums over them
/// at every right-hand-side evaluation, so the count bounds the work of each one.
pub const MAX_VORTEX_POINTS: usize = 10_000;

/// Tolerance of the geometry and copy checks (rules 4 and 7) [m, or relative].
const TOLERANCE: f64 = 1e-6;

pub(crate) fn validate(r: &Read, errors: &mut Diagnostics, warnings: &mut Diagnostics) {
    let mut c = Checker { r, errors };
    c.ranges();
    c.geometry();
    c.hull_sections();
    c.inertia();
    c.self_propulsion();
    c.copies();
    c.ballast();
    unused_keys(r, warnings);
    weight(r, warnings);
    magnitudes(r, warnings);
}

struct Checker<'r, 'o> {
    r: &'r Read,
    errors: &'o mut Diagnostics,
}

impl Checker<'_, '_> {
    /// Reports `path` when it was read and `ok(value)` is false: "must be {requirement}".
    fn check(&mut self, path: &str, ok: impl Fn(f64) -> bool, requirement: &str) {
        if let Some((v, at)) = self.r.num(path)
            && !ok(v)
        {
            self.errors
                .push(at, path, format!("must be {requirement}, found {v}"));
        }
    }

    /// Rule 3: signs and ranges of single values.
    fn ranges(&mut self) {
        for path in [
            "environment.rho",
            "environment.g",
            "geometry.length",
            "mass.mass",
            "mass.weight",
            "mass.buoyancy",
            "mass.kxx",
            "mass.kyy",
            "mass.kzz",
            "propeller.diameter",
            "propeller.Tn",
            "propeller.n_max_rpm",
            "propeller.ndot_max_rpm_s",
            "propeller.Q_max",
            "propeller.C",
            "control_surfaces.Tr",
            "control_surfaces.delta_rate_max_deg_s",
            "vortex.beta_st",
        ] {
            self.check(path, |v| v > 0.0, "> 0");
        }
        self.check(
            "control_surfaces.delta_max_deg",
            |v| v > 0.0 && v <= 90.0,
            "in (0, 90] degrees",
        );
        for path in ["mass.kxy", "mass.kzx", "mass.kyz"] {
            self.check(
                path,
                |v| v >= 0.0,
                ">= 0 (it enters squared, I = m (k l)^2, so a sign cannot be expressed)",
            );
        }
        for path in ["cross_flow.Cd", "vortex.Cl"] {
            self.check(path, |v| v >= 0.0, ">= 0 (0 switches the term off)");
        }
        for path in ["propeller.wake_fraction", "propeller.thrust_deduction"] {
            self.check(path, |v| (0.0..1.0).contains(&v), "in [0, 1)");
        }
        self.check("vortex.n_points", |v| v >= 2.0, ">= 2");
        self.check(
            "vortex.n_points",
            |v| v <= MAX_VORTEX_POINTS as f64,
            "<= 10000 (every point is evaluated at each right-hand-side evaluation)",
        );
    }

    /// Rule 4 for the body origin and the start of the vortex.
    fn geometry(&mut self) {
        let Some((l, _)) = self.r.num("geometry.length") else {
            return;
        };
        self.check(
            "geometry.xap",
            |xap| -l < xap && xap < 0.0,
            &format!(
                "between -length and 0 (-{l} < xap < 0: the body origin lies inside the hull)"
            ),
        );
        if let Some((xap, _)) = self.r.num("geometry.xap") {
            self.check(
                "vortex.x1",
                |x1| xap < x1 && x1 <= xap + l,
                &format!(
                    "on the hull, xap < x1 <= xap + length ({xap} < x1 <= {})",
                    xap + l
                ),
            );
        }
    }

    /// Rule 4 for the strip table.
    fn hull_sections(&mut self) {
        let Some(at) = self.r.pos("hull_sections") else {
            return;
        };
        let n = self.r.data.hull_sections.len();
        if n < 2 {
            self.errors.push(
                at,
                "hull_sections",
                format!("at least 2 sections are required, found {n}"),
            );
        }
        let length = self.r.num("geometry.length").map(|(l, _)| l);
        let mut previous: Option<(usize, f64)> = None;
        for i in 0..n {
            let path = |key: &str| format!("hull_sections[{i}].{key}");
            for key in ["breadth", "height"] {
                self.check(&path(key), |v| v >= 0.0, ">= 0");
            }
            let x_path = path("x_from_aft");
            let Some((x, _)) = self.r.num(&x_path) else {
                previous = None;
                continue;
            };
            if let Some(l) = length {
                self.check(
                    &x_path,
                    |x| (-TOLERANCE..=l + TOLERANCE).contains(&x),
                    &format!("in [0, length] = [0, {l}]"),
                );
            }
            if let Some((j, before)) = previous {
                self.check(
                    &x_path,
                    |x| x > before,
                    &format!(
                        "greater than hull_sections[{j}].x_from_aft ({before}; sections are in strictly increasing x_from_aft)"
                    ),
                );
            }
            previous = Some((i, x));
        }
    }

    /// Rule 5: the rigid-body tensor is positive definite; A has a positive diagonal, is
    /// non-singular and its symmetric part is positive definite.
    fn inertia(&mut self) {
        const A_KEYS: [&str; 14] = [
            "X_udot", "Y_vdot", "Y_pdot", "Y_rdot", "Z_wdot", "Z_qdot", "K_vdot", "K_pdot",
            "K_rdot", "M_wdot", "M_qdot", "N_vdot", "N_pdot", "N_rdot",
        ];
        let mut needs: Vec<String> = [
            "environment.rho",
            "geometry.length",
            "mass.mass",
            "mass.xG",
            "mass.yG",
            "mass.zG",
            "mass.kxx",
            "mass.kyy",
            "mass.kzz",
            "mass.kxy",
            "mass.kzx",
            "mass.kyz",
        ]
        .map(String::from)
        .to_vec();
        if !self.r.all_read(&needs) {
            return;
        }
        let d = &self.r.data;
        let (m, l) = (d.mass, d.length);
        let sq = |k: f64| m * (k * l).powi(2);
        let ([ixx, iyy, izz], [ixy, izx, iyz]) = (d.k_diag.map(sq), d.k_prod.map(sq));
        #[rustfmt::skip]
        let tensor = Matrix3::new(
            ixx, -ixy, -izx,
            -ixy, iyy, -iyz,
            -izx, -iyz, izz,
        );
        if tensor.cholesky().is_none() {
            let at = self.r.pos("mass").unwrap_or_default();
            self.errors.push(
                at,
                "mass",
                format!(
                    "the rigid-body inertia tensor [[Ixx, -Ixy, -Izx], [-Ixy, Iyy, -Iyz], [-Izx, -Iyz, Izz]] is not positive definite (smallest eigenvalue {:.6e} kg m^2): the products kxy, kzx, kyz are too large for kxx, kyy, kzz",
                    smallest_eigenvalue3(&tensor)
                ),
            );
        }
        needs.extend(A_KEYS.iter().map(|k| format!("hydrodynamics.{k}")));
        if !self.r.all_read(&needs) {
            return;
        }
        let half_rho = 0.5 * d.rho;
        let (p3, p4, p5) = (
            half_rho * l.powi(3),
            half_rho * l.powi(4),
            half_rho * l.powi(5),
        );
        let a = inertia_matrix(d, m, [ixx, iyy, izz], [ixy, izx, iyz], p3, p4, p5);
        let diagonal = [
            ("m - P3 X_udot", "X_udot"),
            ("m - P3 Y_vdot", "Y_vdot"),
            ("m - P3 Z_wdot", "Z_wdot"),
            ("Ixx - P5 K_pdot", "K_pdot"),
            ("Iyy - P5 M_qdot", "M_qdot"),
            ("Izz - P5 N_rdot", "N_rdot"),
        ];
        for (i, (formula, key)) in diagonal.into_iter().enumerate() {
            if a[(i, i)].is_nan() || a[(i, i)] <= 0.0 {
                let path = format!("hydrodynamics.{key}");
                let at = self.r.pos(&path).unwrap_or_default();
                self.errors.push(
                    at,
                    &path,
                    format!(
                        "the diagonal entry A[{i}][{i}] = {formula} = {:.6e} of the inertia matrix (docs/model.md Sec. 3.1) must be > 0",
                        a[(i, i)]
                    ),
                );
            }
        }
        let symmetric = (a + a.transpose()) * 0.5;
        let singular = a.try_inverse().is_none();
        if symmetric.cholesky().is_none() || singular {
            let at = self.r.pos("hydrodynamics").unwrap_or_default();
            self.errors.push(
                at,
                "hydrodynamics",
                format!(
                    "the inertia matrix A (docs/model.md Sec. 3.1){} must have a positive definite symmetric part (A + A^T)/2, whose smallest eigenvalue is {:.6e}: check the acceleration derivatives (*_dot)",
                    if singular { " is singular; it" } else { "" },
                    smallest_eigenvalue6(&symmetric)
                ),
            );
        }
    }

    /// Rule 6: resistance, and a bracketed self-propulsion advance ratio (docs/model.md Sec. 8.2).
    fn self_propulsion(&mut self) {
        self.check(
            "hydrodynamics.X_uu",
            |v| v < 0.0,
            "< 0 (the hull resistance)",
        );
        let needs = [
            "environment.rho",
            "geometry.length",
            "hydrodynamics.X_uu",
            "propeller.diameter",
            "propeller.wake_fraction",
            "propeller.thrust_deduction",
            "propeller.kt",
        ];
        if !self.r.all_read(&needs) {
            return;
        }
        let d = &self.r.data;
        let p2 = 0.5 * d.rho * d.length.powi(2);
        let c_sp = self_propulsion_constant(d, p2);
        let f = |j: f64| polynomial(&d.propeller.kt, j) - c_sp * j * j;
        let (f_lo, f_hi) = (f(0.001), f(2.0));
        if !(f_lo > 0.0 && f_hi < 0.0) {
            let at = self.r.pos("propeller.kt").unwrap_or_default();
            self.errors.push(
                at,
                "propeller.kt",
                format!(
                    "no self-propulsion point: f(J) = KT(J) - c_sp J^2 must have f(0.001) > 0 > f(2) (docs/model.md Sec. 8.2), found f(0.001) = {f_lo:.6e}, f(2) = {f_hi:.6e} with c_sp = {c_sp:.6e}"
                ),
            );
        }
    }

    /// `copy` (if given) must equal `expected` within the tolerance (relative when `relative`).
    fn same(&mut self, copy: &str, expected: f64, what: &str, relative: bool) {
        let tol = if relative {
            TOLERANCE * expected.abs()
        } else {
            TOLERANCE
        };
        self.check(
            copy,
            |v| (v - expected).abs() <= tol,
            &format!("equal to {what} ({expected})"),
        );
    }

    /// Rule 7: informational copies agree with the values the model reads.
    fn copies(&mut self) {
        let r = self.r;
        if let Some((z1, _)) = r.num("vortex.z1") {
            self.same("geometry.z1", z1, "vortex.z1", false);
        }
        if let Some((dbp, _)) = r.num("geometry.dbp") {
            self.same(
                "control_surfaces.bow_plane_vertical_lever_dbp",
                dbp,
                "geometry.dbp",
                false,
            );
        }
        if let Some((ki, _)) = r.num("hydrodynamics.K_i") {
            self.same("vortex.Ki", ki, "hydrodynamics.K_i", false);
        }
        if let (Some((xap, _)), Some((l, _))) = (r.num("geometry.xap"), r.num("geometry.length")) {
            self.same("geometry.xfp", xap + l, "xap + length", false);
        }
        let n = r.data.hull_sections.len();
        let breadths: Vec<String> = (0..n)
            .map(|i| format!("hull_sections[{i}].breadth"))
            .collect();
        if n > 0 && r.all_read(&breadths) {
            let largest = r
                .data
                .hull_sections
                .iter()
                .map(|s| s.breadth)
                .fold(f64::MIN, f64::max);
            self.same(
                "geometry.hull_diameter",
                largest,
                "the largest hull_sections breadth",
                false,
            );
        }
        if r.pos("control_surfaces.stern_configuration").is_some() {
            let stern = r.data.control_surfaces.stern_configuration;
            let name = match stern {
                SternConfiguration::Cross => "cross",
                SternConfiguration::Cruciform => "cruciform",
            };
            self.same(
                "control_surfaces.stern_multiplier",
                stern.sigma(),
                &format!("sigma of stern_configuration `{name}`"),
                true,
            );
        }
        if let Some((false, at)) = r.per_plane {
            self.errors.push(
                at,
                "control_surfaces.stern_coefficients_per_plane",
                "must be `true`: the stern coefficients are per plane (thesis Sec. 5.4), the only supported convention",
            );
        }
    }
}

impl Checker<'_, '_> {
    /// The `ballast` section (docs/vessel-format.md Sec. 3.12): volumes, pressures,
    /// temperatures and areas > 0, discharge coefficients in (0, 1], points inside the hull,
    /// names of letters, digits and `_`, unique across tanks and compartments, and no more
    /// groups, compartments and states than a run has room for.
    fn ballast(&mut self) {
        let Some(b) = &self.r.data.ballast else {
            return;
        };
        self.check("ballast.sea_temperature_K", |v| v > 0.0, "> 0");
        // only against a valid hull: a wrong xap is reported once, by rule 4
        let hull = match (self.r.num("geometry.xap"), self.r.num("geometry.length")) {
            (Some((xap, _)), Some((l, _))) if -l < xap && xap < 0.0 => Some((xap, xap + l)),
            _ => None,
        };
        let mut names: Vec<(String, String)> = Vec::new();
        let groups = b.tanks.len();
        for i in 0..groups {
            let p = format!("ballast.main_ballast_tanks[{i}]");
            for key in [
                "volume_m3",
                "air.bottle_volume_m3",
                "air.pressure_Pa",
                "air.temperature_K",
                "air.valve_area_m2",
            ] {
                self.check(&format!("{p}.{key}"), |v| v > 0.0, "> 0");
            }
            self.check(
                &format!("{p}.air.valve_cd"),
                |v| v > 0.0 && v <= 1.0,
                "in (0, 1]",
            );
            self.inside(&format!("{p}.x_m"), hull);
            names.push((format!("{p}.name"), b.tanks[i].name.clone()));
        }
        for i in 0..b.compartments.len() {
            let p = format!("ballast.compartments[{i}]");
            self.check(&format!("{p}.volume_m3"), |v| v > 0.0, "> 0");
            self.check(
                &format!("{p}.hole_cd"),
                |v| v > 0.0 && v <= 1.0,
                "in (0, 1]",
            );
            self.inside(&format!("{p}.x_m"), hull);
            names.push((format!("{p}.name"), b.compartments[i].name.clone()));
        }
        for (i, (path, name)) in names.iter().enumerate() {
            let Some(at) = self.r.pos(path) else {
                continue;
            };
            let valid =
                !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if !valid {
                self.errors.push(
                    at,
                    path,
                    format!(
                        "must be a name of letters, digits and `_` (it names trace channels), found {name:?}"
                    ),
                );
            } else if let Some((first, _)) = names[..i]
                .iter()
                .find(|(p, n)| n == name && self.r.pos(p).is_some())
            {
                let line = self.r.pos(first).map_or(0, |p| p.line);
                self.errors.push(
                    at,
                    path,
                    format!(
                        "must be unique across tanks and compartments, found `{name}` again (first given at line {line}, {first})"
                    ),
                );
            }
        }
        let at = self.r.pos("ballast").unwrap_or_default();
        let compartments = b.compartments.len();
        let states = b.n_states();
        if groups > MAX_TANK_GROUPS
            || compartments > MAX_COMPARTMENTS
            || states > MAX_BALLAST_STATES
        {
            self.errors.push(
                at,
                "ballast",
                format!(
                    "at most {MAX_TANK_GROUPS} main_ballast_tanks, {MAX_COMPARTMENTS} compartments and {MAX_BALLAST_STATES} states (2 per tank group, 1 per compartment) are supported, found {groups}, {compartments} and {states}"
                ),
            );
        }
    }

    /// `path` (a body x [m]) lies on the hull, xap <= x <= xap + length.
    fn inside(&mut self, path: &str, hull: Option<(f64, f64)>) {
        if let Some((aft, fwd)) = hull {
            self.check(
                path,
                |x| (aft..=fwd).contains(&x),
                &format!("inside the hull, xap <= x <= xap + length ({aft} <= x <= {fwd})"),
            );
        }
    }
}

/// Warning 1: a key the model ignores has a non-zero value.
fn unused_keys(r: &Read, warnings: &mut Diagnostics) {
    for key in UNUSED_KEYS {
        let path = format!("hydrodynamics.{key}");
        if let Some((v, at)) = r.num(&path)
            && v != 0.0
        {
            warnings.push(
                at,
                &path,
                format!("is {v}, but the model does not use this term (docs/model.md Sec. 4.7): it is ignored"),
            );
        }
    }
}

/// Largest magnitude of a dimensionless (prime) hydrodynamic derivative before warning 3 fires.
/// The derivatives of a submarine in the prime system of docs/model.md are small numbers: the
/// largest of Flipper Topolino is |Y_vabsv_R| = 0.063, and the usual range of every kind
/// (velocity, acceleration, rate and cross-flow derivatives, the control-surface and propeller
/// terms) stays below 0.1 in the published data sets. A value above 1 is an order of magnitude
/// outside that range: usually a dimensional value, a wrong exponent or a typo, and a model that
/// may stiffen into millions of integration steps.
pub const MAX_HYDRODYNAMIC_MAGNITUDE: f64 = 1.0;

/// Warning 3: a hydrodynamic derivative the model uses is larger in magnitude than
/// [`MAX_HYDRODYNAMIC_MAGNITUDE`].
fn magnitudes(r: &Read, warnings: &mut Diagnostics) {
    for key in COEFFICIENT_KEYS.iter().filter(|k| !UNUSED_KEYS.contains(k)) {
        let path = format!("hydrodynamics.{key}");
        if let Some((v, at)) = r.num(&path)
            && v.abs() > MAX_HYDRODYNAMIC_MAGNITUDE
        {
            warnings.push(
                at,
                &path,
                format!(
                    "is {v}, outside the usual range of a dimensionless hydrodynamic derivative (|x| <= {MAX_HYDRODYNAMIC_MAGNITUDE}; the usual ones are below 0.1): check its unit and exponent"
                ),
            );
        }
    }
}

/// Warning 2: the file's weight is not m g (the model uses m g and only weight - buoyancy).
fn weight(r: &Read, warnings: &mut Diagnostics) {
    let (Some((weight, at)), Some((m, _)), Some((g, _))) = (
        r.num("mass.weight"),
        r.num("mass.mass"),
        r.num("environment.g"),
    ) else {
        return;
    };
    let w = m * g;
    if (weight - w).abs() > 1e-6 * w.abs() {
        warnings.push(
            at,
            "mass.weight",
            format!(
                "is {weight} N but mass * g = {w} N: the model uses W = mass * g and takes only weight - buoyancy from the file"
            ),
        );
    }
}

fn smallest_eigenvalue3(m: &Matrix3<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.min()
}

fn smallest_eigenvalue6(m: &Matrix6<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.min()
}
