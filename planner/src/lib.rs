//! `planner`: the grounder (`ground`) that turns PDDL into a ground temporal
//! [`task::Task`], and the OPTIC-like forward-chaining temporal planner over it.

pub mod task;
