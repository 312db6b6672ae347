//! What the search algorithms share: successor generation, evaluation,
//! duplicate detection, limits and statistics.

use super::closed::Closed;
use super::limits::{LimitHit, Limits};
use super::state::State;
use super::successor::{Snap, Successors};
use crate::heuristic::{Estimate, Trpg};
use serde::Serialize;

/// Search statistics.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    pub generated: u64,
    pub expanded: u64,
    pub evaluated: u64,
    pub duplicates: u64,
    pub dead_ends: u64,
    /// Successors refused because their schedule or an invariant fails.
    pub inconsistent: u64,
    /// Enforced hill-climbing gave up and best-first search took over.
    pub ehc_failed: bool,
}

/// An evaluated state.
#[derive(Debug)]
pub struct Node {
    pub state: State,
    pub est: Estimate,
}

/// Why a search ended without a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoPlan {
    /// The search space was exhausted.
    Exhausted,
    /// A limit was hit.
    Limit(LimitHit),
}

/// Successors, heuristic, limits and statistics for one run.
pub struct Engine<'a, 't> {
    pub succ: &'a Successors<'t>,
    pub trpg: &'a Trpg<'t>,
    pub limits: Limits,
    pub stats: SearchStats,
    /// A pruned duplicate may have hidden a schedulable plan.
    pub lossy: bool,
    scratch: Vec<Snap>,
}

impl<'a, 't> Engine<'a, 't> {
    pub fn new(succ: &'a Successors<'t>, trpg: &'a Trpg<'t>, limits: Limits) -> Engine<'a, 't> {
        Engine {
            succ,
            trpg,
            limits,
            stats: SearchStats::default(),
            lossy: false,
            scratch: Vec::new(),
        }
    }

    /// Heuristic estimate; `None` for a dead end.
    pub fn evaluate(&mut self, s: &State) -> Option<Estimate> {
        self.stats.evaluated += 1;
        let e = self.trpg.estimate(s);
        if e.is_none() {
            self.stats.dead_ends += 1;
        }
        e
    }

    /// The successors of `n` (only helpful ones, ends and events when
    /// `helpful_only`), with the snap that made each, duplicates removed.
    pub fn expand(
        &mut self,
        n: &Node,
        helpful_only: bool,
        closed: &mut Closed,
    ) -> Vec<(Snap, State)> {
        self.stats.expanded += 1;
        let mut snaps = std::mem::take(&mut self.scratch);
        snaps.clear();
        self.succ.applicable(&n.state, &mut snaps);
        let mut out = Vec::new();
        for &snap in &snaps {
            if helpful_only
                && !matches!(snap, Snap::End(_) | Snap::Event)
                && n.est.helpful.binary_search(&snap).is_err()
            {
                continue;
            }
            match self.succ.apply(&n.state, snap) {
                Some(next) => {
                    self.stats.generated += 1;
                    if closed.insert(&next) {
                        out.push((snap, next));
                    } else {
                        self.stats.duplicates += 1;
                        if self.temporal() {
                            self.lossy = true;
                        }
                    }
                }
                None => self.stats.inconsistent += 1,
            }
        }
        self.scratch = snaps;
        out
    }

    /// True when temporal constraints can make otherwise equal states differ.
    fn temporal(&self) -> bool {
        let task = self.succ.task();
        !task.timeline.is_empty() || task.actions.iter().any(|a| a.durative)
    }

    /// The first limit reached, counting `stored` bytes of states kept.
    pub fn limit(&self, stored: usize) -> Option<LimitHit> {
        self.limits.check(stored)
    }
}
