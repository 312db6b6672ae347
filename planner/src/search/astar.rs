//! Weighted A*: `f = g + w·h` over snap-action steps, ties broken by lower
//! `h`, then insertion order. With duplicate pruning as in [`super::closed`].

use super::closed::Closed;
use super::engine::{Engine, NoPlan, Node};
use super::open_list::OpenList;
use super::plan::Plan;

/// A weighted A* search that can stop after a number of evaluated states
/// and resume where it stopped ([`WeightedAstar::run`]).
pub struct WeightedAstar {
    weight: u64,
    closed: Closed,
    open: OpenList<Node>,
    /// Bytes of the states in the open list.
    stored: usize,
}

impl WeightedAstar {
    /// The search from `start` with weight `weight`.
    pub fn new(engine: &Engine<'_, '_>, start: Node, weight: u64) -> WeightedAstar {
        let mut closed = engine.closed();
        closed.insert(&start.state);
        let mut search = WeightedAstar {
            weight,
            closed,
            open: OpenList::default(),
            stored: start.state.bytes(),
        };
        search.push(start);
        search
    }

    fn push(&mut self, n: Node) {
        let f = n.state.steps as u64 + self.weight * n.est.h as u64;
        self.open.push(f, n.est.h as u64, n);
    }

    /// Bytes the search keeps (open states, duplicate detection).
    pub fn bytes(&self) -> usize {
        self.stored + self.closed.bytes()
    }

    /// Searches until a plan, the end of the space or a limit
    /// (`Some(outcome)`), or until the engine has evaluated `until` states
    /// in all, checked between expansions (`None`: call again to go on).
    /// `other_bytes` are stored by other searches sharing the memory limit.
    pub fn run(
        &mut self,
        engine: &mut Engine<'_, '_>,
        until: u64,
        other_bytes: usize,
    ) -> Option<Result<Plan, NoPlan>> {
        while engine.stats.evaluated < until {
            let Some(node) = self.open.pop() else {
                return Some(Err(NoPlan::Exhausted));
            };
            self.stored = self.stored.saturating_sub(node.state.bytes());
            if let Some(hit) = engine.limit(self.bytes() + other_bytes) {
                return Some(Err(NoPlan::Limit(hit)));
            }
            let children = match engine.expand(&node, false, &mut self.closed) {
                Ok(children) => children,
                Err(hit) => return Some(Err(NoPlan::Limit(hit))),
            };
            for (_, next) in children {
                if let Some(goal) = engine.goal(&next) {
                    return Some(Ok(goal));
                }
                let est = match engine.evaluate(&next) {
                    Ok(Some(est)) => est,
                    Ok(None) => continue,
                    Err(hit) => return Some(Err(NoPlan::Limit(hit))),
                };
                let child = Node { state: next, est };
                self.stored += child.state.bytes();
                self.push(child);
            }
        }
        None
    }
}

/// Runs weighted A* from `start` with weight `w`.
pub fn weighted_astar(engine: &mut Engine<'_, '_>, start: Node, w: u64) -> Result<Plan, NoPlan> {
    let mut search = WeightedAstar::new(engine, start, w);
    search
        .run(engine, u64::MAX, 0)
        .unwrap_or(Err(NoPlan::Exhausted))
}
