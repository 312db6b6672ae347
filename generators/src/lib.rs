//! `generators`: search-and-tracking (SaT) mission generation after
//! Bernardini, Fox & Long (2017).
//!
//! - [`map`]: road maps (file format, the built-in Scotland map, projection);
//! - [`geom`]: plane geometry;
//! - [`sat`]: the pipeline — search sector and δ-grid, road graph, Monte Carlo
//!   target prediction, candidate search patterns, windows and rewards, the UAV
//!   and quadcopter PDDL problems, and map pictures.

pub mod geom;
pub mod map;
pub mod sat;
