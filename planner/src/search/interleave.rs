//! The lazy and the eager search for a first plan, interleaved.
//!
//! Two searches run in turn on one engine, each keeping its open lists
//! between turns: the lazy greedy search ([`super::lazy`]), first over
//! compressed actions and, once that space is exhausted, uncompressed; and
//! weighted A* ([`super::astar`]). The lazy search runs alone for its
//! first [`SOLO_BUDGET`] evaluated states, then the two take turns of
//! [`TURN`] evaluated states each until one finds a plan.
//!
//! Why: measured on the oracle sample (benchmarks/results/coverage.md),
//! the lazy search solves depots problems after 5-8 k evaluations that
//! weighted A* does not solve at all in 10 s, while weighted A* solves
//! parking problems the lazy search misses. One after the other, a fixed
//! budget must pick one of the two; in turns, each problem gets the
//! search that suits it at half speed.
//!
//! Turns are counted in evaluated states, not in time, so the sequence of
//! states (and the plan) does not depend on the machine's speed. Each
//! search keeps its own record of whether a pruned duplicate may have hid
//! a plan ([`Engine::lossy`]); a search that exhausts its space without
//! loss proves the task unsolvable, whichever it is.

use super::astar::WeightedAstar;
use super::engine::{Engine, NoPlan, Node};
use super::lazy::LazyGreedy;
use super::plan::Plan;

/// Evaluated states the lazy search gets before the first eager turn.
pub const SOLO_BUDGET: u64 = 3_000;
/// Evaluated states per turn after that.
pub const TURN: u64 = 1_000;

/// One of the two searches, with its own `lossy` record.
struct Member<S> {
    search: S,
    lossy: bool,
}

/// The lazy side: compressed first, then uncompressed.
struct LazySide {
    member: Member<LazyGreedy>,
    compressed: bool,
    start: Node,
}

/// Runs the interleaved search from `start` (see the module docs);
/// weighted A* uses `weight`. On exhaustion `engine.lossy` says whether
/// the exhausted search may have missed a plan.
pub fn lazy_and_eager(
    engine: &mut Engine<'_, '_>,
    start: Node,
    weight: u64,
) -> Result<Plan, NoPlan> {
    let initial_lossy = engine.lossy;
    let mut lazy = Some(LazySide::new(engine, &start, initial_lossy));
    let mut eager: Option<Member<WeightedAstar>> = None;
    let mut eager_start = Some(start);
    let mut until = engine.stats.evaluated.saturating_add(SOLO_BUDGET);
    // Which side runs the next turn.
    let mut lazy_turn = true;
    loop {
        if lazy_turn {
            if let Some(side) = lazy.as_mut() {
                let other = eager.as_ref().map_or(0, |m| m.search.bytes());
                match side.run(engine, until, other, initial_lossy) {
                    None => {}
                    Some(Ok(plan)) => return Ok(plan),
                    Some(Err(NoPlan::Limit(hit))) => return Err(NoPlan::Limit(hit)),
                    Some(Err(NoPlan::Exhausted)) => {
                        if !side.member.lossy {
                            engine.lossy = false;
                            return Err(NoPlan::Exhausted);
                        }
                        lazy = None;
                    }
                }
            }
        } else {
            if eager.is_none() {
                if let Some(s) = eager_start.take() {
                    eager = Some(Member {
                        search: WeightedAstar::new(engine, s, weight),
                        lossy: initial_lossy,
                    });
                }
            }
            if let Some(m) = eager.as_mut() {
                let other = lazy.as_ref().map_or(0, |l| l.member.search.bytes());
                engine.lossy = m.lossy;
                let outcome = m.search.run(engine, until, other);
                m.lossy = engine.lossy;
                match outcome {
                    None => {}
                    Some(Ok(plan)) => return Ok(plan),
                    Some(Err(NoPlan::Limit(hit))) => return Err(NoPlan::Limit(hit)),
                    Some(Err(NoPlan::Exhausted)) => {
                        if !m.lossy {
                            return Err(NoPlan::Exhausted);
                        }
                        eager = None;
                        eager_start = None;
                    }
                }
            }
        }
        let eager_alive = eager.is_some() || eager_start.is_some();
        match (lazy.is_some(), eager_alive) {
            (false, false) => {
                engine.lossy = true;
                return Err(NoPlan::Exhausted);
            }
            // One side left: it runs to the end.
            (true, false) | (false, true) => {
                lazy_turn = lazy.is_some();
                until = u64::MAX;
            }
            (true, true) => {
                lazy_turn = !lazy_turn;
                until = engine.stats.evaluated.saturating_add(TURN);
            }
        }
    }
}

impl LazySide {
    fn new(engine: &mut Engine<'_, '_>, start: &Node, initial_lossy: bool) -> LazySide {
        let search = LazyGreedy::new(engine, clone_node(start), true);
        let lossy = engine.lossy;
        engine.lossy = initial_lossy;
        LazySide {
            member: Member { search, lossy },
            compressed: true,
            start: clone_node(start),
        }
    }

    /// A turn of the lazy side; the compressed search's exhaustion starts
    /// the uncompressed one (its space says nothing about the other's).
    fn run(
        &mut self,
        engine: &mut Engine<'_, '_>,
        until: u64,
        other_bytes: usize,
        initial_lossy: bool,
    ) -> Option<Result<Plan, NoPlan>> {
        loop {
            engine.lossy = self.member.lossy;
            let outcome = self.member.search.run(engine, until, other_bytes);
            self.member.lossy = engine.lossy;
            match outcome {
                Some(Err(NoPlan::Exhausted)) if self.compressed => {
                    self.compressed = false;
                    engine.lossy = initial_lossy;
                    self.member.search = LazyGreedy::new(engine, clone_node(&self.start), false);
                    self.member.lossy = engine.lossy;
                }
                other => return other,
            }
        }
    }
}

fn clone_node(n: &Node) -> Node {
    Node {
        state: n.state.clone(),
        est: n.est.clone(),
    }
}
