//! The vessel data-file loader: YAML in the format of docs/vessel-format.md -> a validated
//! [`Vessel`](crate::physics::vessel::Vessel).
//!
//! ```no_run
//! # use std::path::Path;
//! let loaded = subsim::dataset::load_vessel(Path::new("coefficients/flipper_topolino.yaml"))?;
//! for w in &loaded.warnings {
//!     eprintln!("warning: {w}");
//! }
//! println!("{}: J_ss = {}", loaded.vessel.data.name, loaded.vessel.j_ss);
//! # Ok::<(), subsim::dataset::DatasetError>(())
//! ```
//!
//! A file is processed in documented passes, and **every** problem of a file is reported
//! together, each as a [`Diagnostic`] with file, line, column and YAML path:
//!
//! 1. `crate::yaml::tree`: the text is parsed (serde-saphyr) into a tree of nodes that keep their positions.
//!    Only a YAML syntax error stops here, since nothing after it can be trusted.
//! 2. `read`: the tree is walked section by section; structure and types are checked
//!    (docs/vessel-format.md Sec. 5 rules 1-2: unknown keys with the nearest valid name, missing required
//!    keys, duplicate keys, strings or `.nan` where numbers belong, ...), and the values are
//!    assembled in SI units (degrees converted to radians here, once; rpm stay rpm).
//! 3. `validate`: the value rules 3-7 (ranges, geometry, inertia, self-propulsion, consistency
//!    of copies) and the two warnings. A rule is checked only when every value it needs was
//!    read correctly, so a mistake is reported once.
//! 4. If there was no error, [`Vessel::new`](crate::physics::vessel::Vessel::new) derives
//!    P2..P5, W, B, the inertias, sigma and the sigma-scaled stern keys, J_ss and A^-1.
//!
//! The reading code is the key table: the keys a section may hold are exactly the keys
//! `read` looks up (the hydrodynamic ones come from
//! [`COEFFICIENT_KEYS`](crate::physics::coefficients::COEFFICIENT_KEYS)).

mod diagnostic;
mod load;
mod read;

mod validate;
mod walk;

pub mod keys;

pub use load::{DatasetError, Diagnostic, LoadedVessel, load_vessel, parse_vessel};
