//! The SaT pipeline: sector and δ-grid ([`grid`]), shortest paths
//! ([`paths`]), Monte Carlo target prediction ([`mcs`]), the hand-built
//! baseline distribution ([`heuristic`]), search-pattern geometry
//! ([`patterns`]), candidate selection, windows and rewards ([`candidates`],
//! [`reward`]), the settings ([`config`]) and mission assembly ([`mission`]), PDDL emission ([`emit`])
//! and pictures ([`picture`]).

pub mod candidates;
pub mod config;
pub mod emit;
pub mod grid;
pub mod heuristic;
pub mod mcs;
pub mod mission;
pub mod paths;
pub mod patterns;
pub mod picture;
pub mod quad;
pub mod reward;
