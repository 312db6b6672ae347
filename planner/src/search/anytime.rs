//! The anytime loop: a first plan as fast as possible (EHC, then weighted
//! A*), then restarts that must strictly beat the incumbent, OPTIC style.
//!
//! Each improvement round searches again from the initial state with the
//! incumbent's cost as a bound ([`super::engine::Bound`]): goal states count
//! only when their plan is strictly better, and states that provably cannot
//! lead to one are pruned (the metric bound as a goal of the relaxation, the
//! makespan bound on earliest times; see [`super::criterion`]). Goal states
//! that do not improve are expanded further, so a better plan may extend a
//! worse one (the UAV adds a pattern) or be another plan entirely.
//!
//! When the metric bound is part of the relaxed goal (then `h` estimates the
//! distance to a better plan) and [`SearchOptions::aspiration`] is on (the
//! default), the rounds are [`aspire`]'s: climbs that aim beyond the
//! incumbent and record every improvement on their way, and every fourth
//! round a complete greedy search under a growing budget. Otherwise a round
//! tries enforced hill-climbing while it keeps succeeding, then best-first
//! search: greedy (weight 1000) with the metric bound, else weighted A*
//! whose weight steps down (5, 3, 2, 1) after each improvement it finds. The run ends at a limit, or when a round exhausts its bounded
//! space: then no better plan exists, unless duplicate pruning (which
//! ignores temporal constraints) may have hidden one, which the result says.
//!
//! For costs `a + b·makespan` (`b > 0`: no metric, `minimize (total-time)`)
//! with a durative action and [`SearchOptions::makespan_rounds`] on (the
//! default), the rounds are [`makespan`]'s instead, in cycles of three under
//! one evaluation budget that doubles after each cycle: greedy search by
//! relaxed plan length and makespan estimate under the timed relaxation on
//! helpful actions, weighted A* (the weight steps down after each round that
//! improves), the greedy search on all successors. Each continues after its
//! improvements. Measured in `benchmarks/results/quality.md`.
//!
//! Every plan is post-processed ([`crate::post`]), extended at its end
//! with more rewarding actions where the reward bound's sequence allows
//! ([`super::extend`]), and its ends are tried later, after richer
//! timed-fluent steps ([`super::delay`]), before it is recorded, unless
//! [`SearchOptions::post`] is off.
//!
//! Where the task has one and [`SearchOptions::reward_bound`] is on (the
//! default), every round's bound also prunes by the time-aware reward bound
//! ([`super::reward_bound`]): states whose remaining windows cannot add
//! enough to beat the incumbent.
//!
//! Every search of the run prunes states dominated in a monotone metric
//! variable ([`super::dominance`]) unless [`SearchOptions::dominance`] is off.

use super::aspire;
use super::astar;
use super::criterion::{Criterion, CriterionKind};
use super::delay;
use super::dominance::monotone_vars;
use super::ehc;
use super::engine::{Bound, Engine, NoPlan, Node, SearchStats};
use super::extend;
use super::limits::LimitHit;
use super::makespan;
use super::plan::Plan;
use super::reward_bound::RewardBound;
use super::successor::Successors;
use super::{Outcome, SearchOptions};
use crate::heuristic::{Relaxation, Trpg};
use serde::Serialize;
use std::time::{Duration, Instant};

/// A plan found by the anytime search.
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    pub plan: Plan,
    /// Its cost under the criterion (lower is better); `None` when its
    /// metric is undefined.
    pub cost: Option<f64>,
    /// Time since the search started.
    pub elapsed: Duration,
}

/// Why the improvement phase ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// Only the first plan was asked for.
    First,
    /// The bounded space was exhausted without losing anything: the last
    /// plan is optimal (for the criterion, among plans scheduled at the
    /// earliest times the search builds).
    Optimal,
    /// The bounded space was exhausted, but duplicate pruning ignoring
    /// temporal constraints may have hidden a better plan.
    Exhausted,
    /// A time or memory limit.
    Limit(LimitHit),
    /// The plan's metric is undefined, so nothing can be compared with it.
    Unmeasurable,
}

/// The result of an anytime run.
#[derive(Clone, Debug)]
pub struct AnytimeResult {
    /// How the search for the first plan ended (`Solved` holds the first plan).
    pub first: Outcome,
    /// Every plan found, each strictly better than the one before.
    pub plans: Vec<Found>,
    /// Why the improvement phase ended (`None` without a first plan).
    pub stop: Option<Stop>,
    pub criterion: CriterionKind,
    pub stats: SearchStats,
    /// Improvement rounds run (after the first plan).
    pub rounds: u32,
    pub elapsed: Duration,
}

impl AnytimeResult {
    /// A run stopped by `hit` before its search began (while the search
    /// structures of `task` were built).
    pub fn stopped_early(task: &crate::task::Task, hit: LimitHit, t0: Instant) -> AnytimeResult {
        AnytimeResult {
            first: Outcome::Limit(hit),
            plans: Vec::new(),
            stop: None,
            criterion: Criterion::new(task).kind(),
            stats: SearchStats::default(),
            rounds: 0,
            elapsed: t0.elapsed(),
        }
    }

    /// The best (last) plan.
    pub fn best(&self) -> Option<&Found> {
        self.plans.last()
    }
}

/// Weights of weighted A* in the improvement rounds, after the first.
const WEIGHT_STEPS: [u64; 4] = [5, 3, 2, 1];
/// The weight of rounds whose relaxed goal includes the metric bound
/// (practically greedy best-first search on `h`, ties by `g`).
const GREEDY_WEIGHT: u64 = 1000;

/// Runs the anytime loop; `on_plan` sees every plan as it is found.
pub(crate) fn run(
    succ: &Successors<'_>,
    trpg: &mut Trpg<'_>,
    opts: &SearchOptions,
    first_only: bool,
    t0: Instant,
    on_plan: &mut dyn FnMut(&Found),
) -> AnytimeResult {
    let task = succ.task();
    let criterion = Criterion::new(task);
    let mut stats = SearchStats::default();
    let monotone = if opts.dominance {
        monotone_vars(task)
    } else {
        Vec::new()
    };
    // The reward bound's tables serve the pruning and the extension of
    // every plan found ([`super::extend`]).
    let tables = if opts.reward_bound || opts.post {
        RewardBound::new(succ).map(std::sync::Arc::new)
    } else {
        None
    };
    let reward = tables.clone().filter(|_| opts.reward_bound);
    let first = {
        let mut engine = Engine::new(succ, trpg, opts.limits.clone());
        engine.monotone = monotone.clone();
        let outcome = super::first_plan(&mut engine, opts);
        stats.absorb(&engine.stats);
        if opts.exit_after && matches!(outcome, Outcome::Limit(_)) {
            std::mem::forget(engine);
        }
        outcome
    };
    let mut result = AnytimeResult {
        first: first.clone(),
        plans: Vec::new(),
        stop: None,
        criterion: criterion.kind(),
        stats: SearchStats::default(),
        rounds: 0,
        elapsed: Duration::ZERO,
    };
    let Outcome::Solved(plan) = first else {
        result.stats = stats;
        result.elapsed = t0.elapsed();
        return result;
    };
    let mut record = |plan: Plan, result: &mut AnytimeResult| -> Option<f64> {
        // Deorder, reschedule and shorten the plan before anyone sees it;
        // the bound of the next round is the improved cost.
        let plan = if opts.post {
            let plan = crate::post::improve(succ, &criterion, &opts.limits, plan).0;
            let plan = match &tables {
                Some(bound) => extend::extend_at_end(succ, bound, &criterion, &opts.limits, plan),
                None => plan,
            };
            delay::wait_for_richer_steps(succ, &criterion, &opts.limits, plan)
        } else {
            plan
        };
        let found = Found {
            cost: criterion.cost(&plan),
            plan,
            elapsed: t0.elapsed(),
        };
        on_plan(&found);
        let cost = found.cost;
        result.plans.push(found);
        cost
    };
    let mut incumbent = record(plan, &mut result);
    let mut use_ehc = opts.ehc;
    let mut weight_step = WEIGHT_STEPS
        .iter()
        .position(|&w| w <= opts.weight)
        .unwrap_or(WEIGHT_STEPS.len() - 1);
    let mut attempts = 0u32;
    let mut climbs = 0u32;
    let mut climbs_stuck = false;
    let mut complete_budget = aspire::FIRST_BUDGET;
    let mut makespan_rounds = 0u32;
    let stop = loop {
        if first_only {
            break Stop::First;
        }
        let Some(best) = incumbent else {
            break Stop::Unmeasurable;
        };
        if let Some(hit) = opts.limits.check(0) {
            break Stop::Limit(hit);
        }
        result.rounds += 1;
        let bound = criterion.relaxed_bound(best);
        if opts.makespan_rounds && criterion.makespan_prune(best).is_some_and(|p| p.timed) {
            // A cycle of three rounds under one budget, doubling after each
            // cycle: greedy by makespan on helpful actions, weighted A*
            // (steps and relaxed plan length, the task's relaxation), greedy
            // by makespan on all successors.
            let turn = makespan_rounds % 3;
            let budget = makespan::FIRST_BUDGET.saturating_mul(1 << (makespan_rounds / 3).min(30));
            makespan_rounds += 1;
            let (order, helpful) = match turn {
                0 => (makespan::Order::Makespan, true),
                1 => (makespan::Order::Weighted(WEIGHT_STEPS[weight_step]), false),
                _ => (makespan::Order::Makespan, false),
            };
            let before = trpg.relaxation();
            trpg.set_bound(None);
            if order == makespan::Order::Makespan {
                trpg.set_relaxation(Relaxation::Timed);
            }
            let mut engine = Engine::new(succ, trpg, opts.limits.clone());
            engine.monotone = monotone.clone();
            engine.bound = Some(Bound::new(criterion.clone(), best).with_reward(reward.clone()));
            let plans_before = result.plans.len();
            let ended = makespan_round(
                &mut engine,
                &criterion,
                order,
                helpful,
                budget,
                &mut |plan| {
                    incumbent = record(plan, &mut result);
                    incumbent
                },
            );
            stats.absorb(&engine.stats);
            let lossy = engine.lossy;
            if opts.exit_after && matches!(ended, Err(NoPlan::Limit(_))) {
                std::mem::forget(engine);
            }
            trpg.set_relaxation(before);
            if turn == 1
                && result.plans.len() > plans_before
                && weight_step + 1 < WEIGHT_STEPS.len()
            {
                weight_step += 1;
            }
            match ended {
                Ok(_) => continue,
                Err(NoPlan::Limit(hit)) => break Stop::Limit(hit),
                // Helpful actions only prove nothing.
                Err(NoPlan::Exhausted) if helpful => continue,
                Err(NoPlan::Exhausted) if lossy => break Stop::Exhausted,
                Err(NoPlan::Exhausted) => break Stop::Optimal,
            }
        }
        if bound.is_some() && opts.aspiration {
            attempts += 1;
            let complete = attempts.is_multiple_of(aspire::COMPLETE_EVERY);
            let alpha = if complete {
                0.0
            } else {
                climbs += 1;
                aspire::climb_aspiration(climbs - 1)
            };

            let aspired = aspire::target(best, alpha);
            trpg.set_bound(criterion.relaxed_bound(aspired));
            let mut engine = Engine::new(succ, trpg, opts.limits.clone());
            engine.monotone = monotone.clone();
            engine.bound = Some(Bound::new(criterion.clone(), best).with_reward(reward.clone()));
            let mode = if complete {
                // After climbs that all got stuck, the complete round runs
                // until it improves (or exhausts); otherwise under a budget
                // that doubles each time.
                let budget = if climbs_stuck {
                    u64::MAX
                } else {
                    complete_budget
                };
                complete_budget = complete_budget.saturating_mul(2);
                climbs_stuck = true;
                aspire::Mode::Complete(budget)
            } else {
                aspire::Mode::Climb(u64::from(attempts - 1))
            };
            let before = result.plans.len();
            let ended = aspiration_round(&mut engine, &criterion, aspired, mode, &mut |plan| {
                incumbent = record(plan, &mut result);
                incumbent
            });
            stats.absorb(&engine.stats);
            if !complete && result.plans.len() > before {
                climbs_stuck = false;
            }
            match ended {
                Ok(_) => {}
                Err(NoPlan::Limit(hit)) => {
                    if opts.exit_after {
                        std::mem::forget(engine);
                    }
                    break Stop::Limit(hit);
                }
                // A climb that gets stuck proves nothing.
                Err(NoPlan::Exhausted) if !complete => {}
                Err(NoPlan::Exhausted) if engine.lossy => break Stop::Exhausted,
                Err(NoPlan::Exhausted) => break Stop::Optimal,
            }
            continue;
        }
        // With the bound in the relaxed goal, h measures the distance to an
        // improvement, and greedy search on it finds one fastest (UAV: 10
        // plans in 10 s instead of 5); otherwise h only measures the
        // distance to the goal and the weights step down as in LAMA.
        let weight = if bound.is_some() {
            GREEDY_WEIGHT
        } else {
            WEIGHT_STEPS[weight_step]
        };
        trpg.set_bound(bound);
        let mut engine = Engine::new(succ, trpg, opts.limits.clone());
        engine.monotone = monotone.clone();
        engine.bound = Some(Bound::new(criterion.clone(), best).with_reward(reward.clone()));
        let found = improve(&mut engine, &mut use_ehc, weight);
        stats.absorb(&engine.stats);
        match found {
            Ok((plan, by_astar)) => {
                if by_astar && weight_step + 1 < WEIGHT_STEPS.len() {
                    weight_step += 1;
                }
                incumbent = record(plan, &mut result);
            }
            Err(NoPlan::Limit(hit)) => {
                if opts.exit_after {
                    std::mem::forget(engine);
                }
                break Stop::Limit(hit);
            }
            Err(NoPlan::Exhausted) if engine.lossy => break Stop::Exhausted,
            Err(NoPlan::Exhausted) => break Stop::Optimal,
        }
    };
    trpg.set_bound(None);
    result.stop = Some(stop);
    result.stats = stats;
    result.elapsed = t0.elapsed();
    result
}

/// One makespan round from the initial state ([`makespan`]).
fn makespan_round(
    engine: &mut Engine<'_, '_>,
    criterion: &Criterion,
    order: makespan::Order,
    helpful: bool,
    budget: u64,
    record: &mut dyn FnMut(Plan) -> Option<f64>,
) -> Result<makespan::RoundEnd, NoPlan> {
    let init = engine.succ.initial();
    if let Some(plan) = engine.goal(&init) {
        record(plan);
        return Ok(makespan::RoundEnd::Budget);
    }
    let Some(est) = engine.evaluate(&init)? else {
        return Err(NoPlan::Exhausted);
    };
    makespan::round(
        engine,
        criterion,
        Node { state: init, est },
        order,
        helpful,
        budget,
        record,
    )
}

/// One aspiration round from the initial state ([`aspire`]).
fn aspiration_round(
    engine: &mut Engine<'_, '_>,
    criterion: &Criterion,
    aspired: f64,
    mode: aspire::Mode,
    record: &mut dyn FnMut(Plan) -> Option<f64>,
) -> Result<aspire::RoundEnd, NoPlan> {
    let init = engine.succ.initial();
    if let Some(plan) = engine.goal(&init) {
        record(plan);
        return Ok(aspire::RoundEnd::Reached);
    }
    let Some(est) = engine.evaluate(&init)? else {
        return Err(NoPlan::Exhausted);
    };
    let start = Node { state: init, est };
    match mode {
        aspire::Mode::Climb(seed) => aspire::climb(engine, criterion, start, aspired, seed, record),
        aspire::Mode::Complete(budget) => {
            aspire::round(engine, criterion, start, aspired, budget, record)
        }
    }
}

/// One improvement round from the initial state; the plan and whether
/// weighted A* (rather than EHC) found it.
fn improve(
    engine: &mut Engine<'_, '_>,
    use_ehc: &mut bool,
    weight: u64,
) -> Result<(Plan, bool), NoPlan> {
    let init = engine.succ.initial();
    if let Some(plan) = engine.goal(&init) {
        return Ok((plan, false));
    }
    let Some(est) = engine.evaluate(&init)? else {
        return Err(NoPlan::Exhausted);
    };
    if *use_ehc {
        let start = Node {
            state: init.clone(),
            est: est.clone(),
        };
        match ehc::ehc(engine, start) {
            Ok(plan) => return Ok((plan, false)),
            Err(NoPlan::Limit(hit)) => return Err(NoPlan::Limit(hit)),
            Err(NoPlan::Exhausted) => {
                engine.stats.ehc_failed = true;
                *use_ehc = false;
            }
        }
    }
    let start = Node { state: init, est };
    astar::weighted_astar(engine, start, weight).map(|p| (p, true))
}
