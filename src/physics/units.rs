//! Unit constants used at the edges (campaign keys, outputs), defined once.

/// One knot in m/s (exactly 1852/3600, docs/model.md Sec. 1.2).
pub const KNOT: f64 = 1852.0 / 3600.0;
