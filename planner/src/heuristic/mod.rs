//! The temporal relaxed planning graph heuristic ([`trpg`]) with its numeric
//! interval relaxation ([`interval`]).

pub mod continuous;
pub mod interval;
pub mod trpg;

pub use trpg::{Estimate, Trpg};
