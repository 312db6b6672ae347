//! Forward-chaining temporal search over snap actions, OPTIC/POPF style.
//!
//! - [`state`]: states (facts, values, open actions, timeline position, the
//!   plan so far with its STN);
//! - [`successor`]: applicable snap actions and their application, with
//!   partial-order lifting into the STN;
//! - [`ehc`] then [`astar`]: enforced hill-climbing with helpful actions,
//!   falling back to weighted A* (w = 5) when it fails;
//! - [`lazy`]: lazy greedy best-first search with preferred operators, the
//!   other way to a first plan ([`FirstSearch`]);
//! - [`anytime`]: after the first plan, restarts bounded by the incumbent
//!   until a limit or until no better plan exists ([`criterion`] says what
//!   "better" means);
//! - [`plan`]: the resulting plans and their printers.
//!
//! - [`portfolio`]: with [`SearchOptions::threads`] > 1, several anytime
//!   searches with different configurations, one per thread, merged.
//!
//! [`solve`] finds one plan; [`solve_anytime`] keeps improving it.

pub mod anytime;
pub mod aspire;
pub mod astar;
pub mod axioms;
pub mod bitset;
pub mod candidates;
pub mod closed;
pub mod continuous;
pub mod criterion;
pub mod delay;
pub mod dominance;
pub mod ehc;
pub mod engine;
pub mod eval;
pub mod extend;
pub mod interference;
pub mod interleave;
pub mod lazy;
pub mod makespan;
pub use crate::limits;
pub mod open_list;
pub mod plan;
pub mod portfolio;
pub mod reward_bound;
pub mod snap;
pub mod state;
pub mod successor;

pub use anytime::{AnytimeResult, Found, Stop};
pub use criterion::CriterionKind;
pub use engine::{NoPlan, SearchStats};
pub use limits::{LimitHit, Limits, Watch};
pub use plan::{plan_json, print_ipc, print_numbered, Plan, PlanStep};

use crate::heuristic::{Relaxation, Trpg};
use crate::task::Task;
use engine::{Engine, Node};
use snap::SnapTable;
use std::time::{Duration, Instant};
use successor::Successors;

/// The search for a first plan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FirstSearch {
    /// Enforced hill-climbing (when [`SearchOptions::ehc`]), then weighted
    /// A* with [`SearchOptions::weight`].
    #[default]
    EhcThenAstar,
    /// Lazy greedy best-first search with preferred operators and a
    /// boosted dual queue ([`lazy`]).
    LazyGreedy,
    /// The same search with every durative action compressed to one step
    /// (its end right after its start; the plan is deordered afterwards),
    /// then, when that space holds no plan (the task needs concurrency),
    /// the uncompressed lazy search; after its first
    /// [`interleave::SOLO_BUDGET`] evaluated states it takes turns with
    /// weighted A* ([`interleave`]; EHC is not used).
    Compressed,
}

/// How to search.
#[derive(Clone, Debug)]
pub struct SearchOptions {
    pub limits: Limits,
    /// The search for the first plan (the improvement rounds after it are
    /// the same for both).
    pub first_search: FirstSearch,
    /// Weight of the best-first fallback.
    pub weight: u64,
    /// Try enforced hill-climbing first.
    pub ehc: bool,
    /// Make the relaxation respect deadlines of timed initial literals
    /// ([`Trpg::use_deadlines`]).
    pub til_deadlines: bool,
    /// The relaxed planning graph of the heuristic: `Auto` (the default)
    /// picks the timed one for timed literals without timed fluents
    /// ([`Relaxation::for_task`]).
    pub relaxation: Relaxation,
    /// Improvement rounds for metrics aim well beyond the incumbent and
    /// continue after each improvement ([`aspire`]).
    pub aspiration: bool,
    /// For costs `a + b·makespan` (`b > 0`), every other improvement round
    /// is best-first search by makespan under the timed relaxation
    /// ([`makespan`]).
    pub makespan_rounds: bool,
    /// Prune states dominated in a monotone metric variable
    /// ([`dominance`], [`closed`]).
    pub dominance: bool,
    /// Prune improvement rounds by the time-aware reward bound
    /// ([`reward_bound`]) where the task has one.
    pub reward_bound: bool,
    /// Search threads: 1 runs one search; more run a portfolio of
    /// differently configured searches ([`portfolio`]); 0 means one per
    /// available core.
    pub threads: usize,
    /// Post-process every plan found: deorder, reschedule, remove redundant
    /// steps ([`crate::post`]).
    pub post: bool,
    /// The process exits right after this search: its tables and stored
    /// states are left to the operating system instead of being freed
    /// (`std::mem::forget`), which on a large task saves up to a second
    /// after the limit. Only for one-shot processes (the `tplan` binary);
    /// a long-lived caller would leak them.
    pub exit_after: bool,
}

impl SearchOptions {
    /// The number of threads [`SearchOptions::threads`] asks for (0 resolved
    /// to the available cores).
    pub fn thread_count(&self) -> usize {
        match self.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        }
    }
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            limits: Limits::default(),
            first_search: FirstSearch::EhcThenAstar,
            weight: 5,
            ehc: true,
            til_deadlines: false,
            relaxation: Relaxation::Auto,
            aspiration: true,
            makespan_rounds: true,
            dominance: true,
            reward_bound: true,
            threads: 1,
            post: true,
            exit_after: false,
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

/// Plans for `task`: the first plan found (no improvement).
pub fn solve(task: &Task, opts: &SearchOptions) -> Result<SearchResult, SearchError> {
    let r = solve_anytime(task, opts, true, &mut |_| {})?;
    Ok(SearchResult {
        outcome: r.first,
        stats: r.stats,
        elapsed: r.elapsed,
    })
}

/// Plans for `task` and keeps improving until a limit or until no better
/// plan exists (see [`anytime`]); `first_only` stops after the first plan.
/// `on_plan` is called with each plan as it is found.
pub fn solve_anytime(
    task: &Task,
    opts: &SearchOptions,
    first_only: bool,
    on_plan: &mut dyn FnMut(&Found),
) -> Result<AnytimeResult, SearchError> {
    let t0 = Instant::now();
    if let Err(hit) = check_supported(task, &Watch::new(&opts.limits))? {
        return Ok(AnytimeResult::stopped_early(task, hit, t0));
    }
    let lp_before = crate::schedule::lp_stats();
    let mut result = solve_threads(task, opts, first_only, t0, on_plan)?;
    let lp_after = crate::schedule::lp_stats();
    result.stats.lp_calls = lp_after.calls.saturating_sub(lp_before.calls);
    result.stats.lp_micros = lp_after.nanos.saturating_sub(lp_before.nanos) / 1000;
    result.stats.lp_avoided = lp_after.avoided.saturating_sub(lp_before.avoided);
    Ok(result)
}

fn solve_threads(
    task: &Task,
    opts: &SearchOptions,
    first_only: bool,
    t0: Instant,
    on_plan: &mut dyn FnMut(&Found),
) -> Result<AnytimeResult, SearchError> {
    match opts.thread_count() {
        0 | 1 => solve_single(task, opts, first_only, t0, on_plan),
        n => {
            // A task error (a bad event time) is reported once, before the
            // members start; the tables are built under the limits.
            let watch = Watch::new(&opts.limits).leaking(opts.exit_after);
            match SnapTable::new_watched(task, &watch)? {
                Err(hit) => return Ok(AnytimeResult::stopped_early(task, hit, t0)),
                // Only the check was wanted: each member builds its own.
                Ok(table) => watch.discard(table),
            }
            portfolio::run(task, opts, n, first_only, t0, on_plan)
        }
    }
}

/// One anytime search on this thread.
fn solve_single(
    task: &Task,
    opts: &SearchOptions,
    first_only: bool,
    t0: Instant,
    on_plan: &mut dyn FnMut(&Found),
) -> Result<AnytimeResult, SearchError> {
    // Building the tables of a large task takes a second or more: the
    // limits are watched there too.
    let watch = Watch::new(&opts.limits).leaking(opts.exit_after);
    let table = match SnapTable::new_watched(task, &watch)? {
        Ok(table) => table,
        Err(hit) => return Ok(AnytimeResult::stopped_early(task, hit, t0)),
    };
    let succ = Successors::new(table);
    // Non-linear rates are shown to the relaxation as average rates.
    let relaxed = crate::heuristic::continuous::relaxation_task(task);
    let mut trpg = match Trpg::new_watched(relaxed.as_ref().unwrap_or(task), &watch) {
        Ok(trpg) => trpg,
        Err(hit) => {
            watch.discard(succ);
            return Ok(AnytimeResult::stopped_early(task, hit, t0));
        }
    };
    trpg.use_deadlines(opts.til_deadlines);
    trpg.set_relaxation(opts.relaxation);
    let result = anytime::run(&succ, &mut trpg, opts, first_only, t0, on_plan);
    if opts.exit_after {
        std::mem::forget(trpg);
        std::mem::forget(succ);
    }
    Ok(result)
}

/// Refuses what the search cannot handle, by name; `Ok(Err(hit))` when a
/// limit passes first (a compiled task's formulas can take a large share
/// of a second to walk, so the walk over the actions is watched).
fn check_supported(task: &Task, watch: &Watch) -> Result<Result<(), LimitHit>, SearchError> {
    continuous::ContinuousModel::new(task).map_err(SearchError::Unsupported)?;
    if !task.constraints.is_empty() {
        return Err(SearchError::Unsupported(
            "PDDL3 trajectory constraints (`:constraints`)",
        ));
    }
    if !task.preferences.is_empty() {
        return Err(SearchError::Unsupported(
            "PDDL3 preferences not compiled into the task (`planner::constraints::compile`)",
        ));
    }
    let nonlinear = SearchError::Unsupported(
        "non-linear numeric expressions (products or quotients of fluents)",
    );
    for a in &task.actions {
        if watch.tick() || (snap::is_heavy(a) && watch.poll().is_some()) {
            return Ok(Err(watch.hit().unwrap_or(LimitHit::Time)));
        }
        if crate::task::action_has_nonlinear_besides_rates(a) {
            return Err(nonlinear);
        }
    }
    if task.rest_has_nonlinear() {
        return Err(nonlinear);
    }
    Ok(Ok(()))
}

/// The search for a first plan: EHC, then weighted A*, or lazy greedy
/// best-first search ([`SearchOptions::first_search`]).
fn first_plan(engine: &mut Engine<'_, '_>, opts: &SearchOptions) -> Outcome {
    let init = engine.succ.initial();
    if let Some(plan) = engine.goal(&init) {
        return Outcome::Solved(plan);
    }
    let est = match engine.evaluate(&init) {
        Ok(Some(est)) => est,
        Ok(None) => {
            let ignoring = match engine.trpg.relaxation() {
                Relaxation::Timed => "ignoring deletes",
                _ => "ignoring deletes and time",
            };
            return Outcome::Unsolvable(format!(
                "the goal is unreachable even in the relaxation ({ignoring})"
            ));
        }
        Err(hit) => return Outcome::Limit(hit),
    };
    match opts.first_search {
        FirstSearch::EhcThenAstar => {}
        FirstSearch::LazyGreedy => {
            let start = Node { state: init, est };
            let found = lazy::lazy_greedy(engine, start, false, u64::MAX);
            return ended(engine, found);
        }
        FirstSearch::Compressed => {
            let start = Node { state: init, est };
            let found = interleave::lazy_and_eager(engine, start, opts.weight);
            return ended(engine, found);
        }
    }
    if opts.ehc {
        let start = Node {
            state: init.clone(),
            est: est.clone(),
        };
        match ehc::ehc(engine, start) {
            Ok(plan) => return Outcome::Solved(plan),
            Err(NoPlan::Limit(hit)) => return Outcome::Limit(hit),
            Err(NoPlan::Exhausted) => engine.stats.ehc_failed = true,
        }
    }
    let start = Node { state: init, est };
    let found = astar::weighted_astar(engine, start, opts.weight);
    ended(engine, found)
}

/// The outcome of a complete search for a first plan.
fn ended(engine: &Engine<'_, '_>, found: Result<plan::Plan, NoPlan>) -> Outcome {
    match found {
        Ok(plan) => Outcome::Solved(plan),
        Err(NoPlan::Limit(hit)) => Outcome::Limit(hit),
        Err(NoPlan::Exhausted) if !engine.lossy => {
            Outcome::Unsolvable("the search space was exhausted".into())
        }
        Err(NoPlan::Exhausted) => Outcome::Exhausted,
    }
}

#[cfg(test)]
mod tests;
