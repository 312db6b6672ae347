//! The temporal relaxed planning graph heuristic ([`trpg`]) with its numeric
//! interval relaxation ([`interval`]).

pub mod continuous;
pub mod interval;
pub mod trpg;
pub mod view;

pub use trpg::{Estimate, Relaxation, Trpg};
pub use view::{OpenStep, StateView};

#[cfg(test)]
mod tests;
