//! The force groups of the right-hand side of Eq 4.47-4.52, one pure function per group (docs/model.md
//! Sec. 2): each returns the generalised force [X, Y, Z, K, M, N] it contributes, in the body frame
//! (N, N m).
//!
//! | module | group | thesis |
//! |---|---|---|
//! | [`rigid_body`] | rigid-body velocity terms moved to the right-hand side | Eq 4.9-4.14 |
//! | [`hydrostatics`] | weight and buoyancy restoring terms | Eq 4.27 |
//! | [`hydrodynamic`] | prime-coefficient terms incl. planes and eta terms | Eq 4.47-4.52 |
//! | [`cross_flow`] | non-linear cross-flow drag strip integral | Eq 4.28-4.29, 5.1 |
//! | [`vortex`] | sail horse-shoe vortex with delayed sail lateral velocity | Eq 4.31-4.33, 5.2-5.4 |
//! | [`propulsion`] | propeller thrust and torque | Eq 4.34-4.39, 5.12-5.13 |
//! | [`planes`] | stern-plane mixing | Eq 5.6-5.9 |

use nalgebra::Vector6;

pub mod cross_flow;
pub mod hydrodynamic;
pub mod hydrostatics;
pub mod planes;
pub mod propulsion;
pub mod rigid_body;
pub mod vortex;

/// A generalised force [X, Y, Z, K, M, N] in the body frame: N for X..Z, N m for K..N.
pub type Wrench = Vector6<f64>;
