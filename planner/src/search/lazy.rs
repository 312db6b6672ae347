//! Lazy greedy best-first search with preferred operators and a boosted
//! dual queue, as Fast Downward's lazy greedy search.
//!
//! A successor is not evaluated when its parent is expanded: the pair
//! (parent, snap action) waits in the open lists under the parent's
//! heuristic value, and the snap is applied and the state evaluated only
//! when the pair is taken. Two queues hold the pairs: one all of them, one
//! only the preferred ones (the parent's helpful actions, ends and timeline
//! events). The queues take turns, and each time the search reaches a
//! state with a new lowest `h` the preferred queue gets [`BOOST`] extra
//! turns. So where enforced hill-climbing gets stuck on a plateau and
//! weighted A* evaluates every sibling of every state, this search spends
//! one evaluation per state it enters and follows helpful actions first,
//! but, unlike hill-climbing, never commits: every pair stays queued.
//!
//! Duplicates are detected when a pair is taken ([`super::closed`]); ties
//! in the queues go first in, first out, so the search is deterministic.
//!
//! Compressed ([`lazy_greedy`] with `compressed`): every durative action
//! ends right after it starts, so a step is a whole action, as in a
//! classical planner: a start's snap is applied with the end's at once,
//! and no state has an action open. The space is far smaller where actions
//! need not overlap; a plan found is a sequence the real successor function
//! accepted step by step (start and end conditions, invariants, the
//! schedule), and post-processing ([`crate::post`]) then deorders it into
//! a concurrent schedule. Where the task requires concurrency the
//! compressed space has no plan, and exhausting it proves nothing.

use super::closed::Closed;
use super::engine::{Engine, NoPlan, Node};
use super::open_list::OpenList;
use super::plan::Plan;
use super::state::State;
use crate::step::Snap;
use std::rc::Rc;

/// Extra turns for the preferred queue at each new lowest `h` (Fast
/// Downward's default boost).
pub const BOOST: i64 = 1000;

/// A successor waiting to be generated: the snap applied to the parent.
struct Pending {
    parent: Rc<Expanded>,
    snap: Snap,
}

/// An expanded state, shared by its pending successors.
struct Expanded {
    state: State,
}

/// The two queues and their turns.
struct DualQueue<T> {
    /// Slab of pending successors (an entry is taken once, from either queue).
    pending: Vec<Option<T>>,
    all: OpenList<usize>,
    preferred: OpenList<usize>,
    /// Lower goes next; each pop adds one; a boost lowers the preferred one.
    turns: [i64; 2],
}

impl<T> DualQueue<T> {
    fn new() -> DualQueue<T> {
        DualQueue {
            pending: Vec::new(),
            all: OpenList::default(),
            preferred: OpenList::default(),
            turns: [0, 0],
        }
    }

    fn push(&mut self, h: u32, preferred: bool, item: T) {
        let id = self.pending.len();
        self.pending.push(Some(item));
        self.all.push(u64::from(h), 0, id);
        if preferred {
            self.preferred.push(u64::from(h), 0, id);
        }
    }

    fn boost(&mut self) {
        self.turns[1] -= BOOST;
    }

    /// The next pending successor not taken yet, by turns.
    fn pop(&mut self) -> Option<T> {
        loop {
            let use_preferred = match (self.all.is_empty(), self.preferred.is_empty()) {
                (true, true) => return None,
                (true, false) => true,
                (false, true) => false,
                (false, false) => self.turns[1] < self.turns[0],
            };
            let (queue, turn) = if use_preferred {
                (&mut self.preferred, 1)
            } else {
                (&mut self.all, 0)
            };
            let id = queue.pop()?;
            self.turns[turn] += 1;
            if let Some(item) = self.pending.get_mut(id).and_then(Option::take) {
                return Some(item);
            }
        }
    }
}

/// Bytes a pending entry takes in the queues.
const PENDING_BYTES: usize = 64;

/// The successor of `parent` by `snap`; compressed, a start is followed
/// by its end at once.
fn successor(
    engine: &Engine<'_, '_>,
    parent: &State,
    snap: Snap,
    compressed: bool,
) -> Option<State> {
    let next = engine.succ.apply(parent, snap)?;
    match snap {
        Snap::Start(a) if compressed => engine.succ.apply(&next, Snap::End(a)),
        _ => Some(next),
    }
}

/// A lazy greedy best-first search that can stop after a number of
/// evaluated states and resume where it stopped ([`LazyGreedy::run`]).
pub struct LazyGreedy {
    compressed: bool,
    closed: Closed,
    queue: DualQueue<Pending>,
    best_h: u32,
    /// Bytes of the states and pending entries the search keeps.
    stored: usize,
    snaps: Vec<Snap>,
    /// The state entered last, not yet expanded.
    current: Option<Node>,
}

impl LazyGreedy {
    /// The search from `start` (with durative actions compressed to
    /// single steps when `compressed`: see the module docs).
    pub fn new(engine: &mut Engine<'_, '_>, start: Node, compressed: bool) -> LazyGreedy {
        if compressed {
            // Plans that need overlapping actions are outside the space.
            engine.lossy = true;
        }
        let mut closed = engine.closed();
        closed.insert(&start.state);
        LazyGreedy {
            compressed,
            closed,
            queue: DualQueue::new(),
            best_h: start.est.h,
            stored: 0,
            snaps: Vec::new(),
            current: Some(start),
        }
    }

    /// Bytes the search keeps (states, pending entries, duplicate detection).
    pub fn bytes(&self) -> usize {
        self.stored + self.closed.bytes()
    }

    /// Searches until a plan, the end of the space or a limit
    /// (`Some(outcome)`), or until the engine has evaluated `until` states
    /// in all (`None`: call again to go on). `other_bytes` are stored by
    /// other searches sharing the memory limit.
    pub fn run(
        &mut self,
        engine: &mut Engine<'_, '_>,
        until: u64,
        other_bytes: usize,
    ) -> Option<Result<Plan, NoPlan>> {
        loop {
            if let Some(current) = self.current.take() {
                if let Err(hit) = self.expand(engine, current) {
                    return Some(Err(NoPlan::Limit(hit)));
                }
            }
            // Take pending successors until one is new, consistent and alive.
            let next = loop {
                if let Some(hit) = engine.limit(self.bytes() + other_bytes) {
                    return Some(Err(NoPlan::Limit(hit)));
                }
                if engine.stats.evaluated >= until {
                    return None;
                }
                let Some(item) = self.queue.pop() else {
                    return Some(Err(NoPlan::Exhausted));
                };
                if let Some(hit) = engine.watch().poll() {
                    return Some(Err(NoPlan::Limit(hit)));
                }
                let Some(next) = successor(engine, &item.parent.state, item.snap, self.compressed)
                else {
                    engine.stats.inconsistent += 1;
                    continue;
                };
                drop(item);
                engine.stats.generated += 1;
                if !self.closed.insert(&next) {
                    engine.stats.duplicates += 1;
                    engine.note_duplicate();
                    continue;
                }
                if let Some(goal) = engine.goal(&next) {
                    return Some(Ok(goal));
                }
                let est = match engine.evaluate(&next) {
                    Ok(Some(est)) => est,
                    Ok(None) => continue,
                    Err(hit) => return Some(Err(NoPlan::Limit(hit))),
                };
                if est.h < self.best_h {
                    self.best_h = est.h;
                    self.queue.boost();
                }
                break Node { state: next, est };
            };
            self.current = Some(next);
        }
    }

    /// Queues the applicable snaps of `current` under its h.
    fn expand(
        &mut self,
        engine: &mut Engine<'_, '_>,
        mut current: Node,
    ) -> Result<(), crate::limits::LimitHit> {
        engine.stats.expanded += 1;
        self.snaps.clear();
        engine
            .succ
            .applicable_watched(&current.state, &mut self.snaps, engine.watch())?;
        self.stored += current.state.bytes() + self.snaps.len() * PENDING_BYTES;
        let h = current.est.h;
        let helpful = std::mem::take(&mut current.est.helpful);
        let parent = Rc::new(Expanded {
            state: current.state,
        });
        for &snap in &self.snaps {
            let preferred =
                matches!(snap, Snap::End(_) | Snap::Event) || helpful.binary_search(&snap).is_ok();
            self.queue.push(
                h,
                preferred,
                Pending {
                    parent: Rc::clone(&parent),
                    snap,
                },
            );
        }
        Ok(())
    }
}

/// Runs lazy greedy best-first search from `start` (with durative actions
/// compressed to single steps when `compressed`: see the module docs).
/// It gives up, as if exhausted but with `engine.lossy` set, once the
/// engine has evaluated `max_evaluated` states in all.
pub fn lazy_greedy(
    engine: &mut Engine<'_, '_>,
    start: Node,
    compressed: bool,
    max_evaluated: u64,
) -> Result<Plan, NoPlan> {
    let mut search = LazyGreedy::new(engine, start, compressed);
    match search.run(engine, max_evaluated, 0) {
        Some(outcome) => outcome,
        None => {
            engine.lossy = true;
            Err(NoPlan::Exhausted)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_alternate_boosts_favour_preferred_and_entries_are_taken_once() {
        let mut q = DualQueue::new();
        q.push(5, false, "a");
        q.push(7, true, "b");
        q.push(6, true, "c");
        q.push(4, false, "d");
        // Unboosted: the plain queue first (lowest h), then turns alternate.
        assert_eq!(q.pop(), Some("d"));
        assert_eq!(q.pop(), Some("c"));
        assert_eq!(q.pop(), Some("a"));
        assert_eq!(q.pop(), Some("b"));
        assert_eq!(q.pop(), None);

        let mut q = DualQueue::new();
        q.push(5, false, "a");
        q.push(7, true, "b");
        q.push(6, true, "c");
        q.boost();
        // Boosted: the preferred queue by h, then the rest; "b" and "c" are
        // also in the plain queue but are not taken twice.
        assert_eq!(q.pop(), Some("c"));
        assert_eq!(q.pop(), Some("b"));
        assert_eq!(q.pop(), Some("a"));
        assert_eq!(q.pop(), None);
    }
}
