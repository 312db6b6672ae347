//! Makespan rounds: improvement rounds ordered by time, for costs of the
//! form `a + b·makespan` (`b > 0`: no `:metric`, or `minimize (total-time)`).
//!
//! The weighted A* rounds of [`super::anytime`] order states by steps and a
//! relaxed plan length, which know nothing of time: on satellite they load
//! every image onto the one satellite the first plan used, and the makespan
//! bound only prunes. A makespan round is greedy best-first search under
//! the timed relaxation (the caller switches it on for the round) ordered by
//!
//! - the relaxed plan length `h`, then
//! - the makespan estimate: the later of the state's makespan lower bound
//!   (the latest step scheduled so far, and every open action's earliest
//!   end) and the timed relaxation's earliest time at which the goal holds
//!   ([`crate::heuristic::Estimate::makespan`], which starts from the
//!   state's schedule), then insertion order.
//!
//! Where two successors make the same progress (the same image taken by
//! one satellite or another), the one that keeps the schedule short comes
//! first: adding a step to an idle resource does not move the estimate,
//! loading a busy one does, so the search spreads work over parallel
//! resources. The same round also runs as budgeted weighted A*
//! ([`Order::Weighted`], `steps + w·h`), which measured better on
//! trucks-time; [`super::anytime`] cycles through the orders.
//!
//! (Measured, satellite time p07 at 10 s: ordering by the makespan estimate
//! first, A* style, found no plan; the counting relaxation's `h` with the
//! state's lower bound as the tie-break reached 210, the timed one 78.)
//!
//! A round does not stop at its first improvement: each plan found is
//! recorded (the caller post-processes it), its cost becomes the bound,
//! states it beats are dropped as they leave the open list, and the search
//! goes on. It ends at a limit, at its evaluation budget, or when its space
//! is exhausted (with all successors and without lossy duplicate pruning,
//! the last plan is then optimal among the schedules the search builds).

use super::criterion::Criterion;
use super::engine::{Engine, NoPlan, Node};
use super::open_list::OpenList;
use super::plan::Plan;
use super::state::State;
use super::successor::action_makespan;
use crate::schedule::{Ticks, TICKS_PER_UNIT};

/// The evaluation budget of the first makespan round; it doubles each time.
pub const FIRST_BUDGET: u64 = 8000;

/// How a makespan round ended without exhausting its space.
#[derive(Debug, PartialEq, Eq)]
pub enum RoundEnd {
    /// The round evaluated its budget of states.
    Budget,
}

/// The state's makespan lower bound in ticks: its latest scheduled step, or
/// an open action's earliest end if later.
pub fn lower_bound(s: &State) -> Ticks {
    let opened = s
        .open
        .iter()
        .map(|o| s.stn.earliest(o.start_node).saturating_add(o.lo))
        .max()
        .unwrap_or(0);
    action_makespan(s).max(opened)
}

/// Makespans in the key are counted in this many ticks (so that up to
/// [`MS_SLOTS`] of them fit beside the relaxed plan length).
const MS_TICKS: u64 = 10;
/// The number of distinct makespans the key tells apart (41,943 time units
/// at [`MS_TICKS`]); later ones tie.
const MS_SLOTS: u64 = 1 << 23;

/// How a round orders its open list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// The relaxed plan length, ties by the makespan estimate (the module docs).
    Makespan,
    /// Weighted A*: `steps + w·h`, ties by `h` (as [`super::astar`]).
    Weighted(u64),
}

/// The ordering key of `n` under `order`.
fn key(n: &Node, order: Order) -> (u64, u64) {
    match order {
        Order::Makespan => (makespan_key(n), 0),
        Order::Weighted(w) => (
            (n.state.steps as u64).saturating_add(w.saturating_mul(u64::from(n.est.h))),
            u64::from(n.est.h),
        ),
    }
}

/// The relaxed plan length, ties by the makespan estimate.
fn makespan_key(n: &Node) -> u64 {
    let lower = lower_bound(&n.state).max(0) as u64;
    let relaxed = n
        .est
        .makespan
        .filter(|m| m.is_finite() && *m > 0.0)
        .map_or(0, |m| (m * TICKS_PER_UNIT as f64).round() as u64);
    let makespan = (lower.max(relaxed) / MS_TICKS).min(MS_SLOTS - 1);
    u64::from(n.est.h).saturating_mul(MS_SLOTS) + makespan
}

/// Best-first search by makespan from `start` for plans beating the
/// engine's bound (see the module docs); `record` post-processes and
/// reports each plan and returns its cost.
pub fn round(
    engine: &mut Engine<'_, '_>,
    criterion: &Criterion,
    start: Node,
    order: Order,
    helpful: bool,
    budget: u64,
    record: &mut dyn FnMut(Plan) -> Option<f64>,
) -> Result<RoundEnd, NoPlan> {
    let budget = engine.stats.evaluated.saturating_add(budget);
    let mut closed = engine.closed();
    closed.insert(&start.state);
    let mut open = OpenList::default();
    let mut stored = start.state.bytes();
    let (primary, secondary) = key(&start, order);
    open.push(primary, secondary, start);
    while let Some(node) = open.pop() {
        stored = stored.saturating_sub(node.state.bytes());
        if let Some(hit) = engine.limit(stored + closed.bytes()) {
            return Err(NoPlan::Limit(hit));
        }
        if engine.stats.evaluated >= budget {
            return Ok(RoundEnd::Budget);
        }
        if engine.beaten(&node.state) {
            engine.stats.pruned_by_bound += 1;
            continue;
        }
        for (_, next) in engine.expand(&node, helpful, &mut closed)? {
            if let Some(plan) = engine.goal(&next) {
                if let Some(cost) = record(plan) {
                    engine.tighten(criterion, cost);
                }
                continue;
            }
            let Some(est) = engine.evaluate(&next)? else {
                continue;
            };
            let child = Node { state: next, est };
            stored += child.state.bytes();
            let (primary, secondary) = key(&child, order);
            open.push(primary, secondary, child);
        }
    }
    Err(NoPlan::Exhausted)
}
