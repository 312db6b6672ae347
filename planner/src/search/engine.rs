//! What the search algorithms share: successor generation, evaluation,
//! duplicate detection, limits and statistics.

use super::closed::Closed;
use super::criterion::{Criterion, MakespanPrune};
use super::dominance::Monotone;
use super::limits::{LimitHit, Limits, Watch};
use super::plan::Plan;
use super::reward_bound::RewardBound;
use super::state::{trace_iter, State, StepKind};
use super::successor::{Snap, Successors};
use crate::heuristic::{Estimate, Trpg};
use crate::schedule::to_units;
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
    /// States pruned because they cannot beat the incumbent plan.
    pub pruned_by_bound: u64,
    /// Enforced hill-climbing gave up and best-first search took over.
    pub ehc_failed: bool,
    /// LPs solved for continuous change / LP-chosen durations, and their
    /// total solve time (process-wide counters over the search, see
    /// [`crate::schedule::lp_stats`]).
    pub lp_calls: u64,
    pub lp_micros: u64,
    /// States scheduled without an LP (see [`crate::schedule::lp::fits_without_lp`]).
    pub lp_avoided: u64,
}

impl SearchStats {
    /// Adds the counters of another run.
    pub fn absorb(&mut self, o: &SearchStats) {
        self.generated += o.generated;
        self.expanded += o.expanded;
        self.evaluated += o.evaluated;
        self.duplicates += o.duplicates;
        self.dead_ends += o.dead_ends;
        self.inconsistent += o.inconsistent;
        self.pruned_by_bound += o.pruned_by_bound;
        self.ehc_failed |= o.ehc_failed;
        self.lp_calls += o.lp_calls;
        self.lp_micros += o.lp_micros;
        self.lp_avoided += o.lp_avoided;
    }
}

/// The incumbent a search must beat.
#[derive(Clone, Debug)]
pub struct Bound {
    pub criterion: Criterion,
    /// The incumbent's cost (see [`Criterion::cost`]).
    pub incumbent: f64,
    makespan: Option<MakespanPrune>,
    /// The time-aware reward bound, when the task has one
    /// ([`super::reward_bound`]).
    pub reward: Option<std::sync::Arc<RewardBound>>,
}

impl Bound {
    pub fn new(criterion: Criterion, incumbent: f64) -> Bound {
        let makespan = criterion.makespan_prune(incumbent);
        Bound {
            criterion,
            incumbent,
            makespan,
            reward: None,
        }
    }

    /// The bound, also pruning by `reward` ([`super::reward_bound`]).
    pub fn with_reward(mut self, reward: Option<std::sync::Arc<RewardBound>>) -> Bound {
        self.reward = reward;
        self
    }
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

impl From<LimitHit> for NoPlan {
    fn from(hit: LimitHit) -> NoPlan {
        NoPlan::Limit(hit)
    }
}

/// Successors, heuristic, limits and statistics for one run.
pub struct Engine<'a, 't> {
    pub succ: &'a Successors<'t>,
    pub trpg: &'a Trpg<'t>,
    pub limits: Limits,
    pub stats: SearchStats,
    /// A pruned duplicate may have hidden a schedulable plan.
    pub lossy: bool,
    /// Only plans beating this count as goals (anytime improvement).
    pub bound: Option<Bound>,
    /// Variables for dominance pruning ([`super::dominance`]).
    pub monotone: Vec<Monotone>,
    /// Polled inside successor generation and evaluation.
    watch: Watch,
    scratch: Vec<Snap>,
}

impl<'a, 't> Engine<'a, 't> {
    /// An engine for one search, without dominance pruning until
    /// [`Engine::monotone`] is set.
    pub fn new(succ: &'a Successors<'t>, trpg: &'a Trpg<'t>, limits: Limits) -> Engine<'a, 't> {
        Engine {
            succ,
            trpg,
            watch: Watch::new(&limits),
            limits,
            stats: SearchStats::default(),
            // LP schedules are rounded to the tick grid, so a dropped state
            // may have had a schedule: exhausting the space proves nothing.
            lossy: succ.continuous.is_some(),
            bound: None,
            monotone: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// The plan `s` completes to, when it is a goal state (and beats the
    /// bound, if one is set).
    pub fn goal(&self, s: &State) -> Option<Plan> {
        let done = self.succ.finish(s)?;
        let plan = Plan::from_state(self.succ.task(), &done.state, &done.metric_values);
        match &self.bound {
            None => Some(plan),
            Some(b) => {
                let cost = b.criterion.cost(&plan)?;
                b.criterion.improves(cost, b.incumbent).then_some(plan)
            }
        }
    }

    /// A recorded plan's `cost` becomes the bound to beat (keeping the
    /// reward bound).
    pub(super) fn tighten(&mut self, criterion: &Criterion, cost: f64) {
        let reward = self.bound.as_ref().and_then(|b| b.reward.clone());
        self.bound = Some(Bound::new(criterion.clone(), cost).with_reward(reward));
    }

    /// True when the bound's makespan test shows `s` cannot beat the incumbent.
    pub(super) fn beaten(&self, s: &State) -> bool {
        if let Some(b) = &self.bound {
            if (b.reward.as_ref()).is_some_and(|r| r.prunes(s, &b.criterion, b.incumbent)) {
                return true;
            }
        }
        let Some(prune) = self.bound.as_ref().and_then(|b| b.makespan) else {
            return false;
        };
        let lower = if prune.timed {
            to_units(super::makespan::lower_bound(s))
        } else {
            trace_iter(&s.trace)
                .filter(|n| !matches!(n.kind, StepKind::Event(_)))
                .count() as f64
        };
        prune.prunes(lower)
    }

    /// Heuristic estimate; `None` for a dead end (or, with a bound, a state
    /// that cannot lead to a better plan); `Err` when the time limit passes
    /// or the run is cancelled during the evaluation.
    pub fn evaluate(&mut self, s: &State) -> Result<Option<Estimate>, LimitHit> {
        self.stats.evaluated += 1;
        if self.beaten(s) {
            self.stats.pruned_by_bound += 1;
            return Ok(None);
        }
        let e = self.trpg.estimate_watched(s, &self.watch)?;
        if e.is_none() {
            self.stats.dead_ends += 1;
        }
        Ok(e)
    }

    /// The successors of `n` (only helpful ones, ends and events when
    /// `helpful_only`), with the snap that made each, duplicates removed;
    /// `Err` when the time limit passes or the run is cancelled meanwhile.
    pub fn expand(
        &mut self,
        n: &Node,
        helpful_only: bool,
        closed: &mut Closed,
    ) -> Result<Vec<(Snap, State)>, LimitHit> {
        self.stats.expanded += 1;
        let mut snaps = std::mem::take(&mut self.scratch);
        snaps.clear();
        self.succ
            .applicable_watched(&n.state, &mut snaps, &self.watch)?;
        let mut out = Vec::new();
        for &snap in &snaps {
            if let Some(hit) = self.watch.poll() {
                return Err(hit);
            }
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
                        self.note_duplicate();
                    }
                }
                None => self.stats.inconsistent += 1,
            }
        }
        self.scratch = snaps;
        Ok(out)
    }

    /// Records that a duplicate was pruned (lossy for temporal tasks).
    pub fn note_duplicate(&mut self) {
        if self.temporal() {
            self.lossy = true;
        }
    }

    /// True when temporal constraints can make otherwise equal states differ.
    fn temporal(&self) -> bool {
        let task = self.succ.task();
        !task.timeline.is_empty() || task.actions.iter().any(|a| a.durative)
    }

    /// A duplicate detection for this task (with dominance when it has
    /// monotone variables).
    pub fn closed(&self) -> Closed {
        Closed::new(&self.monotone)
    }

    /// The first limit reached, counting `stored` bytes of states kept.
    pub fn limit(&self, stored: usize) -> Option<LimitHit> {
        self.watch.hit().or_else(|| self.limits.check(stored))
    }

    /// The watch the engine's loops poll.
    pub fn watch(&self) -> &Watch {
        &self.watch
    }
}
