//! `executor`: the plan executor and closed-loop mission simulator behind
//! `tplan sim` (docs/sim.md).
//!
//! - [`config`]: the settings file (`executor/sim.toml`);
//! - [`world`]: the area of operations, its road graph and the target's routes;
//! - [`roads`]: the target's true path along the map's roads;
//! - [`target`]: the target's journey (speeds drawn per road segment);
//! - [`sensor`]: the imager's detection model;
//! - [`vehicle`]: the UAV and quadcopter state and motion;
//! - [`observer`]: the observer's belief (the one module calling `generators`' mission pipeline);
//! - [`planning`]: the in-process planner call and the validator gate;
//! - [`dispatch`]: plan execution in simulated time, with deviations;
//! - [`mission`]: one closed-loop run with the three strategies;
//! - [`diagnose`]: why a failed search failed, against the true journey;
//! - [`experiment`], [`stats`], [`figures`]: routes x runs x strategies, `results.csv`,
//!   `summary.md`, Figs. 11 and 12 and the picture of one run;
//! - [`quadcopter`]: a quadcopter search mission dispatched end to end.

pub mod config;
pub mod diagnose;
pub mod dispatch;
pub mod experiment;
pub mod figures;
pub mod mission;
pub mod observer;
pub mod output;
pub mod planning;
pub mod quadcopter;
pub mod roads;
pub mod sensor;
pub mod stats;
pub mod target;
pub mod vehicle;
pub mod world;
