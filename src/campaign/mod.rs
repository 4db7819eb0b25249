//! Requirement campaigns: what a manoeuvre's results must satisfy.
//!
//! - [`limit`]: the limit strings of requirements (`"<= 5 L"`, `">= 9 kn"`,
//!   `"<= clamp(5 + 0.5*L/V, 10, 20) deg"`): grammar, parser, units, evaluation per case.
//! - [`requirement`]: a requirement as written ([`requirement::RequirementSpec`]), validated
//!   ([`requirement::Requirement`]), and its [`requirement::Verdict`] on one case's metric value.

pub mod limit;
pub mod requirement;
