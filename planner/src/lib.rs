//! `planner`: the grounder ([`ground`]) that turns PDDL into a ground temporal
//! [`task::Task`], and the OPTIC-like forward-chaining temporal planner over it
//! ([`search`], [`heuristic`], [`schedule`]), whose plans [`post`] deorders,
//! reschedules and shortens.

pub mod cancel;
pub mod constraints;
pub mod dispose;
pub mod ground;
pub mod heuristic;
pub mod limits;
pub mod numeric;
pub mod pipeline;
pub mod post;
pub mod schedule;
pub mod search;
pub mod step;
pub mod task;
