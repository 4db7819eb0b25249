//! Explicit Runge-Kutta integration, generic and blind to submarines.

mod tableau;

pub use tableau::{ButcherTableau, DORMAND_PRINCE_54};
