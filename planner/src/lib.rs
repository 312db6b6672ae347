//! `planner`: the grounder ([`ground`]) that turns PDDL into a ground temporal
//! [`task::Task`], and the OPTIC-like forward-chaining temporal planner over it
//! ([`search`], [`heuristic`], [`schedule`]).

pub mod cancel;
pub mod constraints;
pub mod dispose;
pub mod ground;
pub mod heuristic;
pub mod pipeline;
pub mod schedule;
pub mod search;
pub mod task;
