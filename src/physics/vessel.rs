//! A vessel's data, validated, and the quantities derived from it once at load time
//! (docs/vessel-format.md Sec. 5 "Derived at load time"; docs/model.md Sec. 1.5-1.6, 3.1, 8.2, 9.2).
//!
//! [`VesselData`] is the content of a data file in SI units (angles already in radians, rpm kept in
//! rpm). [`Vessel`] adds everything the right-hand side needs so that no derived value is
//! recomputed per evaluation: P2..P5, W and B, the inertias, sigma and the sigma-scaled stern keys,
//! the body x of every hull section, J_ss and the LU factorisation of the inertia matrix A.

use nalgebra::{Matrix6, Vector6};

use super::ballast::data::BallastData;
use super::coefficients::Coefficients;

/// Stern-plane arrangement (`control_surfaces.stern_configuration`, docs/model.md Sec. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SternConfiguration {
    /// x-stern (the thesis's "×"): sigma = 4.
    Cross,
    /// +-stern (cruciform): sigma = 2 sqrt 2.
    Cruciform,
}

impl SternConfiguration {
    /// The stern-plane factor sigma of docs/model.md Sec. 9.2.
    pub fn sigma(self) -> f64 {
        match self {
            SternConfiguration::Cross => 4.0,
            SternConfiguration::Cruciform => 2.0 * std::f64::consts::SQRT_2,
        }
    }
}

/// One strip of the cross-flow drag table (`hull_sections`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullSection {
    /// Position forward of the aft perpendicular [m].
    pub x_from_aft: f64,
    /// Local beam b(x) [m] (Z and M of the drag).
    pub breadth: f64,
    /// Local height h(x) [m] (Y and N of the drag).
    pub height: f64,
}

/// Sail horse-shoe vortex parameters (`vortex`, docs/model.md Sec. 7).
#[derive(Debug, Clone, PartialEq)]
pub struct VortexData {
    /// Sail lift parameter Cl [m] (a length, decision 15).
    pub cl: f64,
    /// Body x where the vortex starts, at the sail [m].
    pub x1: f64,
    /// Body x of the sail point whose lateral velocity is shed [m].
    pub x_fw: f64,
    /// Body z of the sail point [m].
    pub z_fw: f64,
    /// Detachment constant S1 [-] (Eq 5.2).
    pub s1: f64,
    /// Detachment constant S2 [1/rad] (Eq 5.2).
    pub s2: f64,
    /// Drift angle where detachment starts to move forward [rad].
    pub beta_st: f64,
    /// Number of integration points from x1 to x2.
    pub n_points: usize,
    /// Body z of the line of action of the vortex side force [m].
    pub z1: f64,
}

/// Propeller and shaft (`propeller`, docs/model.md Sec. 8, 10).
#[derive(Debug, Clone, PartialEq)]
pub struct PropellerData {
    /// Diameter D [m].
    pub diameter: f64,
    /// Taylor wake fraction wf [-].
    pub wake_fraction: f64,
    /// Thrust deduction tdf [-].
    pub thrust_deduction: f64,
    /// KT(J) polynomial coefficients kt0..kt4.
    pub kt: [f64; 5],
    /// KQ(J) polynomial coefficients kq0..kq4.
    pub kq: [f64; 5],
    /// rpm time constant Tn [s].
    pub tn: f64,
    /// Largest shaft speed [rpm].
    pub n_max_rpm: f64,
    /// Default largest rpm rate [rpm/s].
    pub ndot_max_rpm_s: f64,
    /// Default largest shaft torque [N m].
    pub q_max: f64,
    /// Revolution scaling ratio C of the eta terms [-].
    pub c: f64,
}

/// Hydroplanes (`control_surfaces`, docs/model.md Sec. 9).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSurfaceData {
    /// x- or +-stern.
    pub stern_configuration: SternConfiguration,
    /// Plane time constant Tr [s].
    pub tr: f64,
    /// Largest deflection [rad].
    pub delta_max: f64,
    /// Largest deflection rate [rad/s].
    pub delta_rate_max: f64,
}

/// The content of a vessel data file in SI units (radians, rpm), before derivation.
#[derive(Debug, Clone, PartialEq)]
pub struct VesselData {
    /// `vessel.name`.
    pub name: String,
    /// Water density rho [kg/m^3].
    pub rho: f64,
    /// Gravity g [m/s^2].
    pub g: f64,
    /// Reference length l [m].
    pub length: f64,
    /// Body x of the aft perpendicular [m] (negative).
    pub xap: f64,
    /// Height of the bow-plane drag above the body x axis [m].
    pub dbp: f64,
    /// Mass m [kg].
    pub mass: f64,
    /// `mass.weight` [N]; only weight - buoyancy is used.
    pub weight: f64,
    /// `mass.buoyancy` [N]; only weight - buoyancy is used.
    pub buoyancy: f64,
    /// Centre of gravity (xG, yG, zG), body frame [m].
    pub cg: [f64; 3],
    /// Centre of buoyancy (xB, yB, zB), body frame [m].
    pub cb: [f64; 3],
    /// Radii of gyration / l: kxx, kyy, kzz [-].
    pub k_diag: [f64; 3],
    /// Product "radii" / l: kxy, kzx, kyz [-].
    pub k_prod: [f64; 3],
    /// Hydrodynamic prime coefficients.
    pub hydro: Coefficients,
    /// Cross-flow strip table.
    pub hull_sections: Vec<HullSection>,
    /// Cross-flow drag coefficient Cd [-].
    pub cd: f64,
    /// Sail vortex parameters.
    pub vortex: VortexData,
    /// Propeller and shaft.
    pub propeller: PropellerData,
    /// Hydroplanes.
    pub control_surfaces: ControlSurfaceData,
    /// Main-ballast tanks and floodable compartments (`ballast`, docs/model.md Sec. 16), if the
    /// file has the section.
    pub ballast: Option<BallastData>,
}

/// The stern-plane coefficients already multiplied by sigma (docs/model.md Sec. 9.2), so the
/// right-hand side never multiplies by sigma itself.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SternKeys {
    pub x_drdr: f64,
    pub x_drdr_eta: f64,
    pub x_ds: f64,
    pub x_dsds: f64,
    pub x_dsds_eta: f64,
    pub y_dr: f64,
    pub y_drabsdr: f64,
    pub y_dr_eta: f64,
    pub y_absrdr: f64,
    pub z_ds: f64,
    pub z_dsabsds: f64,
    pub z_ds_eta: f64,
    pub z_absqds: f64,
    pub m_ds: f64,
    pub m_dsabsds: f64,
    pub m_ds_eta: f64,
    pub m_absqds: f64,
    pub n_dr: f64,
    pub n_drabsdr: f64,
    pub n_dr_eta: f64,
    pub n_absrdr: f64,
}

impl SternKeys {
    fn scaled(c: &Coefficients, sigma: f64) -> Self {
        SternKeys {
            x_drdr: sigma * c.x_drdr,
            x_drdr_eta: sigma * c.x_drdr_eta,
            x_ds: sigma * c.x_ds,
            x_dsds: sigma * c.x_dsds,
            x_dsds_eta: sigma * c.x_dsds_eta,
            y_dr: sigma * c.y_dr,
            y_drabsdr: sigma * c.y_drabsdr,
            y_dr_eta: sigma * c.y_dr_eta,
            y_absrdr: sigma * c.y_absrdr,
            z_ds: sigma * c.z_ds,
            z_dsabsds: sigma * c.z_dsabsds,
            z_ds_eta: sigma * c.z_ds_eta,
            z_absqds: sigma * c.z_absqds,
            m_ds: sigma * c.m_ds,
            m_dsabsds: sigma * c.m_dsabsds,
            m_ds_eta: sigma * c.m_ds_eta,
            m_absqds: sigma * c.m_absqds,
            n_dr: sigma * c.n_dr,
            n_drabsdr: sigma * c.n_drabsdr,
            n_dr_eta: sigma * c.n_dr_eta,
            n_absrdr: sigma * c.n_absrdr,
        }
    }
}

/// Why a data set cannot be turned into a [`Vessel`] (the loader reports these with file and key).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DeriveError {
    #[error("the 6x6 inertia matrix A (Eq 5.19) is singular")]
    SingularInertia,
    #[error(
        "no self-propulsion advance ratio: KT(J) - c_sp J^2 does not change sign on [0.001, 2] (X_uu must be < 0)"
    )]
    NoSelfPropulsion,
}

/// A validated vessel with every derived quantity (see the module docs).
#[derive(Debug, Clone)]
pub struct Vessel {
    /// The data as loaded.
    pub data: VesselData,
    /// rho/2 l^2 [kg/m].
    pub p2: f64,
    /// rho/2 l^3 [kg].
    pub p3: f64,
    /// rho/2 l^4 [kg m].
    pub p4: f64,
    /// rho/2 l^5 [kg m^2].
    pub p5: f64,
    /// Weight W = m g [N] (docs/model.md Sec. 1.6).
    pub w: f64,
    /// Buoyancy B = W - (weight - buoyancy) [N].
    pub b: f64,
    /// Ixx, Iyy, Izz [kg m^2].
    pub i_diag: [f64; 3],
    /// Ixy, Izx, Iyz [kg m^2] (positive, as printed; decision 11).
    pub i_prod: [f64; 3],
    /// sigma (docs/model.md Sec. 9.2).
    pub sigma: f64,
    /// The 21 stern keys times sigma.
    pub stern: SternKeys,
    /// Body x of every hull section [m] (x_from_aft + xap).
    pub section_x: Vec<f64>,
    /// Self-propulsion advance ratio J_ss (docs/model.md Sec. 8.2).
    pub j_ss: f64,
    /// The inertia matrix A (docs/model.md Sec. 3.1).
    pub a: Matrix6<f64>,
    /// A^-1, computed once (it does not depend on the state).
    pub a_inv: Matrix6<f64>,
    /// Force contributions beyond the Thune model that the data set carries (e.g. from an
    /// optional data-file section), with their extra states; every run of this vessel adds them
    /// to the right-hand side ([`crate::physics::contribution`]). Empty for a Thune-only data set;
    /// the loader puts the ballast of a `ballast` section here
    /// ([`crate::physics::ballast::attach`]).
    pub contributions: Vec<std::sync::Arc<dyn crate::physics::contribution::Contribution>>,
    /// The neutral level flights solved for this vessel ([`crate::physics::trim`]).
    pub trims: super::neutral::TrimCache,
}

impl Vessel {
    /// Derives everything from validated data (docs/vessel-format.md Sec. 5, last paragraph).
    pub fn new(data: VesselData) -> Result<Vessel, DeriveError> {
        let l = data.length;
        let half_rho = 0.5 * data.rho;
        let (p2, p3, p4, p5) = (
            half_rho * l.powi(2),
            half_rho * l.powi(3),
            half_rho * l.powi(4),
            half_rho * l.powi(5),
        );
        let m = data.mass;
        let w = m * data.g;
        let b = w - (data.weight - data.buoyancy);
        let sq = |k: f64| m * (k * l).powi(2);
        let i_diag = data.k_diag.map(sq);
        let i_prod = data.k_prod.map(sq);
        let sigma = data.control_surfaces.stern_configuration.sigma();
        let stern = SternKeys::scaled(&data.hydro, sigma);
        let section_x = data
            .hull_sections
            .iter()
            .map(|s| s.x_from_aft + data.xap)
            .collect();
        let a = inertia_matrix(&data, m, i_diag, i_prod, p3, p4, p5);
        let a_inv = a.try_inverse().ok_or(DeriveError::SingularInertia)?;
        let j_ss = self_propulsion_j(&data, p2).ok_or(DeriveError::NoSelfPropulsion)?;
        Ok(Vessel {
            data,
            p2,
            p3,
            p4,
            p5,
            w,
            b,
            i_diag,
            i_prod,
            sigma,
            stern,
            section_x,
            j_ss,
            a,
            a_inv,
            contributions: Vec::new(),
            trims: Default::default(),
        })
    }

    /// The vessel length l [m].
    pub fn length(&self) -> f64 {
        self.data.length
    }

    /// Self-propulsion rpm for a speed, n_sp(u) = 60 u (1 - wf)/(J_ss D) [rpm] (docs/model.md Sec. 8.2).
    pub fn rpm_for_speed(&self, u: f64) -> f64 {
        let p = &self.data.propeller;
        60.0 * u * (1.0 - p.wake_fraction) / (self.j_ss * p.diameter)
    }

    /// Steady straight-line speed for an rpm, u_c(n) = (n/60) D J_ss/(1 - wf) [m/s] (docs/model.md Sec. 8.2).
    pub fn speed_for_rpm(&self, n_rpm: f64) -> f64 {
        let p = &self.data.propeller;
        n_rpm / 60.0 * p.diameter * self.j_ss / (1.0 - p.wake_fraction)
    }

    /// Accelerations A^-1 F (Eq 5.20; docs/model.md Sec. 2).
    #[inline]
    pub fn accelerations(&self, f: &Vector6<f64>) -> Vector6<f64> {
        self.a_inv * f
    }
}

/// The matrix A of docs/model.md Sec. 3.1 (Eq 5.19 with decision 9). `m`, `i_diag` (Ixx, Iyy, Izz),
/// `i_prod` (Ixy, Izx, Iyz) and `p3..p5` are those of [`Vessel`]; of `d` only `cg` and the
/// acceleration derivatives in `hydro` are read (the loader uses it to check docs/vessel-format.md Sec. 5
/// rule 5 before the rest of the data set is known to be valid).
pub fn inertia_matrix(
    d: &VesselData,
    m: f64,
    i_diag: [f64; 3],
    i_prod: [f64; 3],
    p3: f64,
    p4: f64,
    p5: f64,
) -> Matrix6<f64> {
    let c = &d.hydro;
    let [xg, yg, zg] = d.cg;
    let [ixx, iyy, izz] = i_diag;
    let [ixy, izx, iyz] = i_prod;
    #[rustfmt::skip]
    let a = Matrix6::new(
        m - p3 * c.x_udot, 0.0, 0.0, 0.0, m * zg, -m * yg,
        0.0, m - p3 * c.y_vdot, 0.0, -m * zg - p4 * c.y_pdot, 0.0, m * xg - p4 * c.y_rdot,
        0.0, 0.0, m - p3 * c.z_wdot, m * yg, -m * xg - p4 * c.z_qdot, 0.0,
        0.0, -m * zg - p4 * c.k_vdot, m * yg, ixx - p5 * c.k_pdot, -ixy, -izx - p5 * c.k_rdot,
        m * zg, 0.0, -m * xg - p4 * c.m_wdot, -ixy, iyy - p5 * c.m_qdot, -iyz,
        -m * yg, m * xg - p4 * c.n_vdot, 0.0, -izx - p5 * c.n_pdot, -iyz, izz - p5 * c.n_rdot,
    );
    a
}

/// The coefficient c_sp of KT(J) = c_sp J^2 in steady self-propelled running (docs/model.md Sec. 8.2).
pub fn self_propulsion_constant(d: &VesselData, p2: f64) -> f64 {
    let p = &d.propeller;
    -p2 * d.hydro.x_uu
        / (d.rho
            * p.diameter.powi(2)
            * (1.0 - p.thrust_deduction)
            * (1.0 - p.wake_fraction).powi(2))
}

/// J_ss: the root of KT(J) - c_sp J^2 in [0.001, 2] (docs/model.md Sec. 8.2), or `None` when it is not
/// bracketed (docs/vessel-format.md Sec. 5 rule 6).
pub fn self_propulsion_j(d: &VesselData, p2: f64) -> Option<f64> {
    let c_sp = self_propulsion_constant(d, p2);
    let kt = d.propeller.kt;
    let f = |j: f64| polynomial(&kt, j) - c_sp * j * j;
    let (lo, hi) = (0.001, 2.0);
    if !(f(lo) > 0.0 && f(hi) < 0.0) {
        return None;
    }
    crate::physics::roots::brent(f, lo, hi, 1e-13)
}

/// sum_i c_i x^i (Horner), for the KT/KQ polynomials of Eq 5.12-5.13.
#[inline]
pub fn polynomial(c: &[f64; 5], x: f64) -> f64 {
    (((c[4] * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0]
}
