//! Weighted A*: `f = g + w·h` over snap-action steps, ties broken by lower
//! `h`, then insertion order. With duplicate pruning as in [`super::closed`].

use super::engine::{Engine, NoPlan, Node};
use super::open_list::OpenList;
use super::plan::Plan;

/// Runs weighted A* from `start` with weight `w`.
pub fn weighted_astar(engine: &mut Engine<'_, '_>, start: Node, w: u64) -> Result<Plan, NoPlan> {
    let mut closed = engine.closed();
    closed.insert(&start.state);
    let mut open = OpenList::default();
    let mut stored = start.state.bytes();
    let f = |n: &Node| n.state.steps as u64 + w * n.est.h as u64;
    open.push(f(&start), start.est.h as u64, start);
    while let Some(node) = open.pop() {
        stored = stored.saturating_sub(node.state.bytes());
        if let Some(hit) = engine.limit(stored + closed.bytes()) {
            return Err(NoPlan::Limit(hit));
        }
        for (_, next) in engine.expand(&node, false, &mut closed)? {
            if let Some(goal) = engine.goal(&next) {
                return Ok(goal);
            }
            let Some(est) = engine.evaluate(&next)? else {
                continue;
            };
            let child = Node { state: next, est };
            stored += child.state.bytes();
            open.push(f(&child), child.est.h as u64, child);
        }
    }
    Err(NoPlan::Exhausted)
}
