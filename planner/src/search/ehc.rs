//! Enforced hill-climbing with helpful actions (FF): from the current state,
//! breadth-first search until a state with a strictly better heuristic
//! value, which becomes the current state. Fails (and the caller falls back
//! to best-first search) when a breadth-first search exhausts.

use super::engine::{Engine, NoPlan, Node};
use super::plan::Plan;
use std::collections::VecDeque;

/// Runs EHC from `start`; `Ok(goal state)` or why it stopped.
pub fn ehc(engine: &mut Engine<'_, '_>, start: Node) -> Result<Plan, NoPlan> {
    let mut closed = engine.closed();
    closed.insert(&start.state);
    let mut current = start;
    loop {
        let best_h = current.est.h;
        let mut queue: VecDeque<Node> = VecDeque::new();
        let mut stored = 0usize;
        queue.push_back(current);
        let mut improved = None;
        'bfs: while let Some(node) = queue.pop_front() {
            if let Some(hit) = engine.limit(stored + closed.bytes()) {
                return Err(NoPlan::Limit(hit));
            }
            for (_, next) in engine.expand(&node, true, &mut closed)? {
                if let Some(goal) = engine.goal(&next) {
                    return Ok(goal);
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
