//! Forward-chaining temporal search over snap actions, OPTIC/POPF style.
//!
//! - [`state`]: states (facts, values, open actions, timeline position, the
//!   plan so far with its STN);
//! - [`successor`]: applicable snap actions and their application, with
//!   partial-order lifting into the STN;
//! - [`ehc`] then [`astar`]: enforced hill-climbing with helpful actions,
//!   falling back to weighted A* (w = 5) when it fails;
//! - [`plan`]: the resulting plan and its printers.
//!
//! [`solve`] runs the whole pipeline on a ground [`Task`].

pub mod astar;
pub mod axioms;
pub mod bitset;
pub mod closed;
pub mod ehc;
pub mod engine;
pub mod eval;
pub mod limits;
pub mod open_list;
pub mod plan;
pub mod snap;
pub mod state;
pub mod successor;

pub use engine::{NoPlan, SearchStats};
pub use limits::{LimitHit, Limits};
pub use plan::{plan_json, print_ipc, Plan, PlanStep};

use crate::heuristic::Trpg;
use crate::task::Task;
use engine::{Engine, Node};
use snap::SnapTable;
use std::time::{Duration, Instant};
use successor::Successors;

/// How to search.
#[derive(Clone, Copy, Debug)]
pub struct SearchOptions {
    pub limits: Limits,
    /// Weight of the best-first fallback.
    pub weight: u64,
    /// Try enforced hill-climbing first.
    pub ehc: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            limits: Limits::default(),
            weight: 5,
            ehc: true,
        }
    }
}

/// How a search ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// A plan (scheduled at the earliest times).
    Solved(Plan),
    /// Proved unsolvable; the reason says how.
    Unsolvable(String),
    /// The search space was exhausted, but duplicate pruning that ignores
    /// temporal constraints may have hidden a plan: not a proof.
    Exhausted,
    /// A limit was hit first.
    Limit(LimitHit),
}

/// The outcome with statistics.
#[derive(Clone, Debug)]
pub struct SearchResult {
    pub outcome: Outcome,
    pub stats: SearchStats,
    pub elapsed: Duration,
}

/// The task uses something the search cannot handle.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SearchError {
    #[error("{0} are not supported by the planner yet")]
    Unsupported(&'static str),
    #[error(transparent)]
    BadEventTime(#[from] snap::BadEventTime),
}

/// Plans for `task`.
pub fn solve(task: &Task, opts: &SearchOptions) -> Result<SearchResult, SearchError> {
    let t0 = Instant::now();
    if task.actions.iter().any(|a| !a.continuous.is_empty()) {
        return Err(SearchError::Unsupported("continuous effects"));
    }
    if !task.constraints.is_empty() {
        return Err(SearchError::Unsupported(
            "PDDL3 trajectory constraints (`:constraints`)",
        ));
    }
    if task.has_nonlinear() {
        return Err(SearchError::Unsupported(
            "non-linear numeric expressions (products or quotients of fluents)",
        ));
    }
    let table = SnapTable::new(task)?;
    let succ = Successors::new(table);
    let trpg = Trpg::new(task);
    let mut engine = Engine::new(&succ, &trpg, opts.limits);
    let outcome = run(&mut engine, opts);
    Ok(SearchResult {
        outcome,
        stats: engine.stats,
        elapsed: t0.elapsed(),
    })
}

fn run(engine: &mut Engine<'_, '_>, opts: &SearchOptions) -> Outcome {
    let task = engine.succ.task();
    let init = engine.succ.initial();
    if let Some(goal) = engine.succ.finish(&init) {
        return Outcome::Solved(Plan::from_state(task, &goal.state, &goal.metric_values));
    }
    let Some(est) = engine.evaluate(&init) else {
        return Outcome::Unsolvable(
            "the goal is unreachable even in the relaxation (ignoring deletes and time)".into(),
        );
    };
    if opts.ehc {
        let start = Node {
            state: init.clone(),
            est: est.clone(),
        };
        match ehc::ehc(engine, start) {
            Ok(goal) => {
                return Outcome::Solved(Plan::from_state(task, &goal.state, &goal.metric_values))
            }
            Err(NoPlan::Limit(hit)) => return Outcome::Limit(hit),
            Err(NoPlan::Exhausted) => engine.stats.ehc_failed = true,
        }
    }
    let start = Node { state: init, est };
    match astar::weighted_astar(engine, start, opts.weight) {
        Ok(goal) => Outcome::Solved(Plan::from_state(task, &goal.state, &goal.metric_values)),
        Err(NoPlan::Limit(hit)) => Outcome::Limit(hit),
        Err(NoPlan::Exhausted) if !engine.lossy => {
            Outcome::Unsolvable("the search space was exhausted".into())
        }
        Err(NoPlan::Exhausted) => Outcome::Exhausted,
    }
}

#[cfg(test)]
mod tests;
