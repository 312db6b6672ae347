//! Post-processing of every plan the anytime search finds, before it is
//! printed: a better schedule and fewer steps for the same plan.
//!
//! 1. [`deorder`]: the plan's happenings (snap actions and timed events) are
//!    lifted into a partial order that keeps only the orderings its causal
//!    structure needs: each condition after a step that establishes it (the
//!    first of a run of steps setting the fact the same way, not
//!    necessarily the last), before the next step that changes it,
//!    additive updates of one variable (`increase`, `decrease`) unordered
//!    among themselves, timed events at their times. Its earliest schedule
//!    gives a new linearisation (happenings sorted by that time).
//! 2. [`replay`]: a linearisation is re-applied through the search's own
//!    successor function ([`crate::search::successor::Successors`]) and
//!    scheduled by its simple temporal network, so the result is checked
//!    exactly as every plan the search emits (conditions, invariants,
//!    interference, durations, timed-literal windows, the goal), and placed
//!    at its earliest times with ε separation.
//! 3. [`redundant`]: greedy action elimination: each action in turn is left
//!    out, together with the later starts and instantaneous actions that
//!    no longer apply; the rest must still replay to the goal.
//!
//! A candidate replaces the plan only when it replays and is no worse under
//! the search's criterion (the metric, or the makespan without one), and
//! better by the makespan or the number of steps when the cost ties. The
//! work is deterministic: a fixed budget of replays and replayed happenings
//! per plan ([`MAX_REPLAYS`], [`MAX_HAPPENINGS`]), and the search's limits
//! are polled between replays (a time limit then ends the post-processing
//! with the best plan so far).

pub mod deorder;
pub mod redundant;
pub mod replay;

use crate::search::criterion::Criterion;
use crate::search::limits::Limits;
use crate::search::plan::Plan;
use crate::search::successor::Successors;

/// Replays allowed per plan (the elimination tries at most this many actions).
pub const MAX_REPLAYS: usize = 400;

/// Happenings replayed per plan, over all replays (a replay costs time
/// quadratic in the plan's length, so long plans get fewer tries).
pub const MAX_HAPPENINGS: usize = 60_000;

/// What post-processing did to one plan.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PostStats {
    /// Replays run (the original's included).
    pub replays: usize,
    /// Happenings applied over all replays.
    pub happenings: usize,
    /// A deordered schedule was kept.
    pub rescheduled: bool,
    /// Actions removed as redundant.
    pub removed: usize,
}

/// The plan post-processed: the better of `plan` and what the three steps
/// make of it, by `criterion`. `plan` is returned unchanged when it does not
/// replay (it always should) or nothing improves it.
pub fn improve(
    succ: &Successors<'_>,
    criterion: &Criterion,
    limits: &Limits,
    plan: Plan,
) -> (Plan, PostStats) {
    let mut stats = PostStats::default();
    let Some(cost) = criterion.cost(&plan) else {
        return (plan, stats);
    };
    let seq = replay::linearise(succ, &plan);
    stats.replays += 1;
    stats.happenings += seq.len();
    // The original must replay to a plan at least as good; otherwise the
    // replay does not see the plan as the search does, and nothing is tried.
    let Some(base) = replay::replay(succ, &seq) else {
        return (plan, stats);
    };
    match criterion.cost(&base) {
        Some(c) if !worse(criterion, c, cost) => {}
        _ => return (plan, stats),
    }
    let mut best = Best { cost, plan };
    best.offer(criterion, base);
    let within_budget = |stats: &PostStats| {
        stats.replays < MAX_REPLAYS
            && stats.happenings < MAX_HAPPENINGS
            && limits.check(0).is_none()
    };

    if within_budget(&stats) {
        stats.rescheduled |= reschedule(succ, criterion, &mut best, &mut stats);
    }
    let before = best.plan.steps.len();
    let mut position = 0usize;
    while within_budget(&stats) {
        let seq = replay::linearise(succ, &best.plan);
        let Some(step) = replay::nth_action(&seq, position) else {
            break;
        };
        stats.replays += 1;
        stats.happenings += seq.len();
        let kept = redundant::without(succ, &seq, step)
            .is_some_and(|candidate| best.offer(criterion, candidate));
        // A removal renumbers the rest: the same position is the next action.
        if !kept {
            position += 1;
        }
    }
    stats.removed = before.saturating_sub(best.plan.steps.len());
    if stats.removed > 0 && within_budget(&stats) {
        stats.rescheduled |= reschedule(succ, criterion, &mut best, &mut stats);
    }
    (best.plan, stats)
}

/// Deorders the best plan, replays the linearisation of its earliest
/// schedule, and keeps it when better.
fn reschedule(
    succ: &Successors<'_>,
    criterion: &Criterion,
    best: &mut Best,
    stats: &mut PostStats,
) -> bool {
    let seq = replay::linearise(succ, &best.plan);
    let Some(order) = deorder::linearisation(succ, &seq) else {
        return false;
    };
    stats.replays += 1;
    stats.happenings += order.len();
    replay::replay(succ, &order).is_some_and(|candidate| best.offer(criterion, candidate))
}

/// The best plan so far, with its cost.
struct Best {
    cost: f64,
    plan: Plan,
}

impl Best {
    /// Keeps `candidate` when it is better (see the module docs); true when kept.
    fn offer(&mut self, criterion: &Criterion, candidate: Plan) -> bool {
        let Some(cost) = criterion.cost(&candidate) else {
            return false;
        };
        if !better(criterion, &candidate, cost, &self.plan, self.cost) {
            return false;
        }
        self.cost = cost;
        self.plan = candidate;
        true
    }
}

/// `cost` is worse than `incumbent` beyond rounding.
fn worse(criterion: &Criterion, cost: f64, incumbent: f64) -> bool {
    criterion.improves(incumbent, cost)
}

/// `candidate` (of cost `cost`) beats `current`: a strictly better cost, or
/// a cost no higher with a shorter makespan or fewer steps.
fn better(
    criterion: &Criterion,
    candidate: &Plan,
    cost: f64,
    current: &Plan,
    current_cost: f64,
) -> bool {
    if criterion.improves(cost, current_cost) {
        return true;
    }
    if cost > current_cost + 1e-9 {
        return false;
    }
    (candidate.makespan, candidate.steps.len()) < (current.makespan, current.steps.len())
}

#[cfg(test)]
mod tests;
