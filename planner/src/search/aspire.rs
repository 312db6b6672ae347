//! Aspiration rounds: the improvement rounds for metrics whose bound is a
//! goal of the relaxation ([`super::criterion::Criterion::relaxed_bound`]),
//! such as an accumulated reward to maximise.
//!
//! With the relaxed goal "the metric beats the incumbent" (by a hair), the
//! heuristic counts the steps to *some* improvement: from the initial state
//! and from a state that has already earned most of the incumbent's value
//! alike, one more rewarding step looks enough, so search wanders on
//! plateaus, and every round restarts from the initial state. Two changes:
//!
//! - **Climbs** ([`climb`]): enforced hill-climbing with helpful actions
//!   whose relaxed goal asks for more than the incumbent, a cost
//!   `α·|incumbent|` better ([`target`]; α cycles through 0, 1/4, 1/10, 1/2).
//!   The relaxation repeats its best contributor as often as the deficit
//!   needs, so the heuristic falls as the state earns more and the climb
//!   heads for the states that earn most. A climb does not stop at its first
//!   improvement: every goal state beating the incumbent is recorded (the
//!   caller post-processes and reports it), becomes the bound of the goal
//!   test, and the climb goes on from where it is. It ends when the
//!   incumbent reaches the aspiration, or when it gets stuck (its
//!   breadth-first search exhausts), which proves nothing: the aspiration
//!   pruned states. Climbs after the first take the successors in a random
//!   order fixed by the round number, so they explore differently.
//! - **Complete rounds** ([`round`], every [`COMPLETE_EVERY`]th round):
//!   greedy best-first search with the real bound (α = 0), ties to fewer
//!   steps, ended by its first improvement, under an evaluation budget that
//!   doubles each time ([`FIRST_BUDGET`]); after climbs that all got stuck
//!   the budget is lifted. Exhausting its space is the usual proof (see
//!   [`super::anytime`]).
//!
//! Measured on generated UAV missions against the exact optimum in
//! `benchmarks/results/planner.md` (UAV section).

use super::criterion::Criterion;
use super::engine::{Engine, NoPlan, Node};
use super::open_list::OpenList;
use super::plan::Plan;

/// Every this many rounds is complete (greedy best-first search with the
/// real bound, under a budget); the others are climbs.
pub const COMPLETE_EVERY: u32 = 4;
/// The evaluation budget of the first complete round; it doubles each time.
pub const FIRST_BUDGET: u64 = 1000;

/// What a round runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Hill-climbing, successors in the order of this seed (0: as generated).
    Climb(u64),
    /// Greedy best-first search with this evaluation budget.
    Complete(u64),
}

/// The aspirations of the climbs, in turn.
const CLIMB_ASPIRATIONS: [f64; 4] = [0.0, 0.25, 0.1, 0.5];

/// The aspiration of climb `climb` (0-based, counting climbs only).
pub fn climb_aspiration(climb: u32) -> f64 {
    CLIMB_ASPIRATIONS[climb as usize % CLIMB_ASPIRATIONS.len()]
}

/// The cost the relaxation is asked to reach: `α·|incumbent|` better (at
/// least `α` when the incumbent is 0).
pub fn target(incumbent: f64, alpha: f64) -> f64 {
    let scale = if incumbent == 0.0 {
        1.0
    } else {
        incumbent.abs()
    };
    incumbent - alpha * scale
}

/// How an aspiration round ended without exhausting its space.
#[derive(Debug, PartialEq)]
pub enum RoundEnd {
    /// The incumbent reached the aspiration.
    Reached,
    /// The round evaluated its budget of states.
    Budget,
}

/// SplitMix64: a well-mixed 64-bit hash (the random order of a climb).
fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Greedy best-first search from `start` for plans beating the engine's
/// bound; `record` post-processes and reports each one and returns its
/// cost, which becomes the bound. Ends when the incumbent reaches
/// `aspired` (a cost), at a limit, or when the space is exhausted
/// (`Err(NoPlan::Exhausted)`, also after improvements).
pub fn round(
    engine: &mut Engine<'_, '_>,
    criterion: &Criterion,
    start: Node,
    aspired: f64,
    budget: u64,
    record: &mut dyn FnMut(Plan) -> Option<f64>,
) -> Result<RoundEnd, NoPlan> {
    let budget = engine.stats.evaluated.saturating_add(budget);
    let mut closed = engine.closed();
    closed.insert(&start.state);
    let mut open = OpenList::default();
    let mut stored = start.state.bytes();
    let key = |n: &Node| (n.est.h as u64, n.state.steps as u64);
    let (h, t) = key(&start);
    open.push(h, t, start);
    while let Some(node) = open.pop() {
        stored = stored.saturating_sub(node.state.bytes());
        if let Some(hit) = engine.limit(stored + closed.bytes()) {
            return Err(NoPlan::Limit(hit));
        }
        if engine.stats.evaluated >= budget {
            return Ok(RoundEnd::Budget);
        }
        for (_, next) in engine.expand(&node, false, &mut closed)? {
            if let Some(plan) = engine.goal(&next) {
                if let Some(end) = adopt(engine, criterion, aspired, record(plan)) {
                    return Ok(end);
                }
            }
            let Some(est) = engine.evaluate(&next)? else {
                continue;
            };
            let child = Node { state: next, est };
            stored += child.state.bytes();
            let (h, t) = key(&child);
            open.push(h, t, child);
        }
    }
    Err(NoPlan::Exhausted)
}

/// A recorded plan's cost becomes the engine's bound; the round ends once
/// the cost reaches `aspired`, or at once when the metric is undefined
/// (nothing to compare with).
fn adopt(
    engine: &mut Engine<'_, '_>,
    criterion: &Criterion,
    aspired: f64,
    cost: Option<f64>,
) -> Option<RoundEnd> {
    let Some(cost) = cost else {
        return Some(RoundEnd::Reached);
    };
    engine.tighten(criterion, cost);
    (!criterion.improves(aspired, cost)).then_some(RoundEnd::Reached)
}

/// Enforced hill-climbing from `start` with helpful actions (as
/// [`super::ehc`]) that records every goal state beating the engine's bound
/// on its way and climbs on; ends as [`round`] does.
pub fn climb(
    engine: &mut Engine<'_, '_>,
    criterion: &Criterion,
    start: Node,
    aspired: f64,
    seed: u64,
    record: &mut dyn FnMut(Plan) -> Option<f64>,
) -> Result<RoundEnd, NoPlan> {
    let mut closed = engine.closed();
    closed.insert(&start.state);
    let mut current = start;
    let mut draws = 0u64;
    loop {
        let best_h = current.est.h;
        let mut queue = std::collections::VecDeque::new();
        let mut stored = 0usize;
        queue.push_back(current);
        let mut improved = None;
        'bfs: while let Some(node) = queue.pop_front() {
            if let Some(hit) = engine.limit(stored + closed.bytes()) {
                return Err(NoPlan::Limit(hit));
            }
            let mut children = engine.expand(&node, true, &mut closed)?;
            if seed != 0 {
                // A random order of the successors, fixed by the seed.
                let mut keyed: Vec<(u64, (super::successor::Snap, super::state::State))> = children
                    .into_iter()
                    .map(|c| {
                        draws += 1;
                        (mix(seed ^ mix(draws)), c)
                    })
                    .collect();
                keyed.sort_by_key(|k| k.0);
                children = keyed.into_iter().map(|k| k.1).collect();
            }
            for (_, next) in children {
                if let Some(plan) = engine.goal(&next) {
                    if let Some(end) = adopt(engine, criterion, aspired, record(plan)) {
                        return Ok(end);
                    }
                }
                let Some(est) = engine.evaluate(&next)? else {
                    continue;
                };
                let child = Node { state: next, est };
                if child.est.h < best_h {
                    improved = Some(child);
                    break 'bfs;
                }
                stored += child.state.bytes();
                queue.push_back(child);
            }
        }
        match improved {
            Some(n) => current = n,
            None => return Err(NoPlan::Exhausted),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn climbs_cycle_through_the_aspirations() {
        let seen: Vec<f64> = (0..5).map(climb_aspiration).collect();
        assert_eq!(seen, vec![0.0, 0.25, 0.1, 0.5, 0.0]);
    }

    #[test]
    fn the_target_is_better_by_a_fraction_of_the_incumbent() {
        // maximize reward 2: cost -2, twice the reward is cost -4.
        assert_eq!(target(-2.0, 1.0), -4.0);
        assert_eq!(target(10.0, 0.5), 5.0);
        assert_eq!(target(0.0, 1.0), -1.0);
        assert_eq!(target(-2.0, 0.0), -2.0);
    }

    #[test]
    fn the_mix_spreads_neighbouring_inputs() {
        assert_ne!(mix(1), mix(2));
        assert_ne!(mix(1) % 7, mix(2) % 7);
    }
}
