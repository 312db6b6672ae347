//! The timed relaxation: the relaxed planning graph with its layers at
//! points in time (POPF's temporal RPG), instead of counting layers.
//!
//! - A fact true in the state is available ε after the last step of the
//!   plan so far that wrote it (a new step reading it is ordered after that
//!   step), or from time 0 when no step wrote it.
//! - A relaxed action fires at the earliest layer time at which its
//!   conditions hold; what it adds and deletes is available ε later, except
//!   a start's "started" pseudo fact, which its end needs: that comes after
//!   the action's minimum duration. An open action's end comes no earlier
//!   than its start's earliest time plus its minimum duration.
//! - Timed events (TILs and TIF steps) fire at their fixed times, not at
//!   once as in the counting graph.
//! - A fact that a timed event deletes for good (see [`super::deadline`])
//!   cannot support an action at or after that event: such an action is
//!   left out once the graph's time passes the deadline.
//! - Numeric effects of a reached action apply once per layer for
//!   instantaneous actions, but at most once per minimum duration for the
//!   snaps of a durative action (an action never overlaps itself in the
//!   search, so its effects cannot accumulate faster in a real plan).
//!
//! The next layer is the earliest time at which something new becomes
//! available. The time of the goal layer less ε (the last step's effects
//! count ε after it) is the makespan estimate. The
//! relaxed plan is extracted over the layers as in the counting graph;
//! facts true in the state are free even when the graph makes them
//! available late, so the count measures the same thing in both graphs.

use super::repeat::Repeats;
use super::settled::NumericReaders;
use super::{refill, Built, Now, Origin, RelaxedAction, Spare, Trpg, INF, MAX_LAYERS};
use crate::heuristic::interval::Interval;
use crate::heuristic::view::holds;
use crate::limits::{LimitHit, Watch};
use crate::schedule::{Ticks, EPSILON, TICKS_PER_UNIT};
use crate::step::Snap;
use crate::task::{ActionId, FactId};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Something that becomes available at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Due {
    /// A fact (`true`) or its negation (`false`), with its achiever
    /// (`u32::MAX`: the state).
    Fact(u32, bool, u32),
    /// A relaxed action without conditions left (a timed event).
    Action(u32),
}

/// What becomes available when: a heap by time, with the entries due at
/// time 0 (most of the state's facts and negations, thousands on a large
/// task) in a plain list beside it, which costs no heap operations.
#[derive(Default)]
struct Agenda {
    heap: BinaryHeap<Reverse<(Ticks, Due)>>,
    at_zero: Vec<Due>,
}

impl Agenda {
    fn push(&mut self, t: Ticks, item: Due) {
        if t <= 0 {
            self.at_zero.push(item);
        } else {
            self.heap.push(Reverse((t, item)));
        }
    }

    /// An entry due by `now`, if any is left.
    fn pop_due(&mut self, now: Ticks) -> Option<Due> {
        if let Some(item) = self.at_zero.pop() {
            return Some(item);
        }
        match self.heap.peek() {
            Some(&Reverse((t, item))) if t <= now => {
                self.heap.pop();
                Some(item)
            }
            _ => None,
        }
    }

    /// The time of the next entry.
    fn next_time(&self) -> Option<Ticks> {
        if self.at_zero.is_empty() {
            self.heap.peek().map(|Reverse((t, _))| *t)
        } else {
            Some(0)
        }
    }
}

/// Puts fact `item` on the agenda at `t` unless it is already due by then.
fn schedule(heap: &mut Agenda, pending: &mut usize, due: &mut [Ticks], t: Ticks, item: Due) {
    let Due::Fact(f, _, _) = item else { return };
    if let Some(d) = due.get_mut(f as usize) {
        if t < *d {
            *d = t;
            heap.push(t, item);
            *pending += 1;
        }
    }
}

const STATE: u32 = u32::MAX;

fn earliest(slot: &mut Option<Ticks>, t: Ticks) {
    *slot = Some(slot.map_or(t, |x| x.min(t)));
}

impl Trpg<'_> {
    /// The earliest a relaxed action may fire: an event's fixed time.
    fn not_before(&self, a: &RelaxedAction) -> Ticks {
        match a.origin {
            Origin::Event(k) => self.deadlines.times.get(k as usize).copied().unwrap_or(0),
            _ => 0,
        }
    }

    /// The minimum duration of a durative action in ticks (at least ε).
    fn min_ticks(&self, s: &Now<'_>, id: ActionId, cache: &mut [Option<Ticks>]) -> Ticks {
        if let Some(Some(d)) = cache.get(id.index()) {
            return *d;
        }
        let lo = self.duration_of(s, Some(id)).lo;
        // The search rounds a fixed duration and rounds a range's minimum
        // up: the smaller of the two is a lower bound on either.
        let x = lo * TICKS_PER_UNIT as f64;
        let d = (x.round().min((x - 1e-6).ceil()).max(0.0) as Ticks).max(EPSILON);
        if let Some(slot) = cache.get_mut(id.index()) {
            *slot = Some(d);
        }
        d
    }

    /// How long after firing at one layer a relaxed action's numeric
    /// effects may apply again.
    fn period(&self, s: &Now<'_>, a: &RelaxedAction, cache: &mut [Option<Ticks>]) -> Ticks {
        match a.origin {
            Origin::Snap(Snap::Start(id)) | Origin::Snap(Snap::End(id)) => {
                self.min_ticks(s, id, cache)
            }
            _ => EPSILON,
        }
    }

    /// True when a fact precondition of `a` is gone for good at `time`.
    pub(super) fn expired(&self, s: &Now<'_>, i: usize, time: Ticks) -> bool {
        let d = &self.deadlines;
        let a = &self.actions[i];
        self.has_deadline.get(i) == Some(&true)
            && a.pos.iter().any(|&f| {
                (f as usize) < self.n_facts && d.of(f, s.next_event).is_some_and(|dl| time >= dl)
            })
    }

    /// Builds the timed graph of `s` (see [`Built`]).
    pub(super) fn build_timed(
        &self,
        s: &Now<'_>,
        watch: &Watch,
        spare: &mut Spare,
    ) -> Result<Built, LimitHit> {
        let stopped = || watch.hit().unwrap_or(LimitHit::Time);
        let n = self.n_all();
        let mut g = spare.graph.take().unwrap_or_default();
        refill(&mut g.fact_layer, n, INF);
        refill(&mut g.neg_layer, n, INF);
        refill(&mut g.fact_achiever, n, usize::MAX);
        refill(&mut g.neg_achiever, n, usize::MAX);
        refill(&mut g.action_layer, self.actions.len(), INF);
        refill(&mut g.now_pos, n, false);
        refill(&mut g.now_neg, n, false);
        g.timed = true;
        g.times.clear();
        g.times.push(0);
        g.vars.clear();
        g.vars
            .push(s.values.iter().map(|v| v.map(Interval::point)).collect());

        let mut written: Vec<Ticks> = vec![-1; self.n_facts];
        s.view.visit_writes(&mut |t, facts, _vars| {
            for f in facts {
                if let Some(w) = written.get_mut(f.index()) {
                    if *w < 0 {
                        *w = t;
                    }
                }
            }
        });
        let mut heap = Agenda::default();
        let mut due_pos = vec![Ticks::MAX; n];
        let mut due_neg = vec![Ticks::MAX; n];
        let mut pending = 0usize;
        for (f, &w) in written.iter().enumerate() {
            let derived = self.task.facts.get(f).is_some_and(|x| x.derived);
            let at = w.checked_add(EPSILON).filter(|&t| t > 0).unwrap_or(0);
            let fu = f as u32;
            if holds(s.facts, FactId(fu)) {
                g.now_pos[f] = true;
                schedule(
                    &mut heap,
                    &mut pending,
                    &mut due_pos,
                    at,
                    Due::Fact(fu, true, STATE),
                );
                if derived {
                    g.now_neg[f] = true;
                    schedule(
                        &mut heap,
                        &mut pending,
                        &mut due_neg,
                        0,
                        Due::Fact(fu, false, STATE),
                    );
                }
            } else {
                g.now_neg[f] = true;
                schedule(
                    &mut heap,
                    &mut pending,
                    &mut due_neg,
                    at,
                    Due::Fact(fu, false, STATE),
                );
            }
        }
        for (i, p) in self.started.iter().enumerate() {
            let Some(p) = *p else { continue };
            match s.open.iter().find(|o| o.action.index() == i) {
                Some(o) => {
                    g.now_pos[p as usize] = true;
                    let at = o.start.saturating_add(o.min_duration).max(0);
                    schedule(
                        &mut heap,
                        &mut pending,
                        &mut due_pos,
                        at,
                        Due::Fact(p, true, STATE),
                    );
                }
                None => {
                    g.now_neg[p as usize] = true;
                    schedule(
                        &mut heap,
                        &mut pending,
                        &mut due_neg,
                        0,
                        Due::Fact(p, false, STATE),
                    );
                }
            }
        }
        let count = &mut spare.count;
        count.clear();
        count.extend_from_slice(&self.base_count);
        self.mark_dead(s, count);
        let mut ready: Vec<usize> = Vec::new();
        let mut checklist: Vec<usize> = Vec::new();
        for (i, &c) in count.iter().enumerate() {
            if c == 0 {
                let a = &self.actions[i];
                if self.needs_check[i] {
                    checklist.push(i);
                } else if self.not_before(a) > 0 {
                    heap.push(self.not_before(a), Due::Action(i as u32));
                    pending += 1;
                } else {
                    ready.push(i);
                }
            }
        }
        let durations = self.durations(s);
        let dur = |a: &RelaxedAction| {
            a.action
                .and_then(|id| durations.get(id.index()).copied())
                .unwrap_or(Interval::point(0.0))
        };
        let mut min_cache: Vec<Option<Ticks>> = vec![None; self.task.actions.len()];
        // Reached actions with numeric effects and the time they apply next.
        let mut repeats = Repeats::default();
        if let Some(values) = g.vars.first() {
            let readers = (self.numeric_readers).get_or_init(|| NumericReaders::new(self));
            readers.settled(self, values, &dur, &mut repeats.settled);
        }
        let order = &mut spare.order;
        order.reset(self.actions.len());
        let mut reached_facts: Vec<(u32, bool)> = Vec::new();
        let mut layer = 0u32;
        // Layers in which nothing became available and nothing fired: only
        // numeric values moved (see `MAX_LAYERS`). The others are bounded
        // by the agenda's entries and the actions.
        let mut numeric_only = 0u32;
        // The checklist's first `checked` entries were checked against the
        // values of the last layer; `vars_moved`: those values changed since.
        let mut checked = 0usize;
        let mut vars_moved = true;
        let mut now: Ticks = 0;
        let mut cur: Vec<Option<Interval>> = Vec::new();
        let mut newly: Vec<usize> = Vec::new();
        loop {
            if watch.poll().is_some() {
                return Err(stopped());
            }
            // What becomes available by now.
            reached_facts.clear();
            while let Some(item) = heap.pop_due(now) {
                match item {
                    Due::Fact(f, positive, by) => {
                        pending -= 1;
                        let (layers, achievers) = if positive {
                            (&mut g.fact_layer, &mut g.fact_achiever)
                        } else {
                            (&mut g.neg_layer, &mut g.neg_achiever)
                        };
                        let fi = f as usize;
                        if layers.get(fi) == Some(&INF) {
                            layers[fi] = layer;
                            achievers[fi] = if by == STATE { usize::MAX } else { by as usize };
                            reached_facts.push((f, positive));
                        }
                    }
                    Due::Action(i) => {
                        pending -= 1;
                        ready.push(i as usize);
                    }
                }
            }
            self.release(&reached_facts, count, &mut ready, &mut checklist, watch)?;
            if self.goal_reached(s, &g, layer) {
                return Ok(Built::Reached(g));
            }
            if numeric_only >= MAX_LAYERS {
                return Ok(Built::Capped);
            }
            // The values of the last layer, in buffers kept across layers.
            match g.vars.last() {
                Some(last) => cur.clone_from(last),
                None => cur.clear(),
            }
            newly.clear();
            for i in ready.drain(..) {
                let at = self.not_before(&self.actions[i]);
                if at > now {
                    heap.push(at, Due::Action(i as u32));
                    pending += 1;
                } else {
                    newly.push(i);
                }
            }
            // An entry checked at an earlier layer gives the same answer
            // while the values stay put (its facts held already), unless a
            // complex condition reads facts or it is an event waiting for
            // its time: the graph has thousands of layers, most without
            // numeric change.
            let mut k = 0usize;
            checklist.retain(|&i| {
                let a = &self.actions[i];
                let settled = k < checked
                    && !vars_moved
                    && a.complex.is_empty()
                    && !matches!(a.origin, Origin::Event(_));
                k += 1;
                if !settled && self.not_before(a) <= now && self.pre_holds(a, &g, &cur, dur(a)) {
                    newly.push(i);
                    false
                } else {
                    true
                }
            });
            checked = checklist.len();
            order.sort(&mut newly);
            let mut fired = false;
            for &i in &newly {
                if watch.tick() {
                    return Err(stopped());
                }
                let a = &self.actions[i];
                if g.action_layer[i] != INF {
                    continue;
                }
                if self.expired(s, i, now) {
                    count[i] = u32::MAX;
                    continue;
                }
                fired = true;
                g.action_layer[i] = layer;
                let delay = self.period(s, a, &mut min_cache);
                for &f in self.adds.get(i) {
                    let at = if f as usize >= self.n_facts {
                        now.saturating_add(delay)
                    } else {
                        now + EPSILON
                    };
                    if g.fact_layer.get(f as usize) == Some(&INF) {
                        schedule(
                            &mut heap,
                            &mut pending,
                            &mut due_pos,
                            at,
                            Due::Fact(f, true, i as u32),
                        );
                    }
                }
                for &f in self.dels.get(i) {
                    if g.neg_layer.get(f as usize) == Some(&INF) {
                        let at = now + EPSILON;
                        schedule(
                            &mut heap,
                            &mut pending,
                            &mut due_neg,
                            at,
                            Due::Fact(f, false, i as u32),
                        );
                    }
                }
                if self.has_num_effects[i] {
                    repeats.push(self, i, now, delay);
                }
            }
            // Numeric effects of the reached actions due now, summed.
            let mut next = cur.clone();
            let applied = repeats.apply(self, s, now, &cur, &mut next, &dur);
            let progress =
                applied.changed && self.numeric_progress(s, &checklist, &cur, &next, &dur);
            // The next layer: the next fact or event, a repetition that
            // needs a layer of its own, and, while numeric conditions move,
            // one ε on (the repetitions of instantaneous effects).
            let mut upcoming = heap.next_time();
            if let Some(t) = applied.forced_next {
                earliest(&mut upcoming, t);
            }
            if progress || (applied.changed && applied.retrying) {
                earliest(&mut upcoming, now + EPSILON);
            }
            if progress {
                if let Some(t) = applied.instant_next {
                    earliest(&mut upcoming, t);
                }
            }
            // A lazy durative repetition gets a layer only when it comes
            // before the next one and would move a pending condition.
            let mut wanted = false;
            if let Some(t) = applied.lazy_next {
                if upcoming.is_none_or(|u| t < u)
                    && repeats.would_progress(self, s, &checklist, &next, &dur)
                {
                    earliest(&mut upcoming, t);
                    wanted = true;
                }
            }
            // Nothing more can appear: no fact or event pending, and numeric
            // effects that move no pending condition.
            if pending == 0 && !fired && !progress && !wanted {
                return Ok(Built::Unreachable);
            }
            if !fired && reached_facts.is_empty() {
                numeric_only += 1;
            }
            let Some(upcoming) = upcoming else {
                return Ok(Built::Unreachable);
            };
            now = upcoming.max(now + EPSILON);
            vars_moved = next != cur;
            g.vars.push(next);
            g.times.push(now);
            layer += 1;
        }
    }
}
