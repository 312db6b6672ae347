//! Scheduling: the simple temporal network over plan steps ([`stn`]).
//!
//! Times are integer ticks of 0.001 so the earliest schedule is exact and the
//! ε separation between ordered happenings holds in the printed plan.

pub mod stn;

pub use stn::{
    format_ticks, to_ticks, to_units, Edge, Inconsistent, Stn, Ticks, EPSILON, TICKS_PER_UNIT,
};
