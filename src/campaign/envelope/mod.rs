//! The safe operating envelope (issue 10): for each speed of a manoeuvre's `envelope`, the
//! band(s) of one numeric key (the start depth, an event's delay, ...) for which every required
//! criterion of the manoeuvre passes.
//!
//! - [`search`]: the search itself, blind to submarines: coarse samples, then bisection of every
//!   safe/unsafe change to the resolution.

pub mod search;
