//! Deadlines of timed initial literals in the relaxation.
//!
//! A fact that no action adds and that a timed event deletes for good (the
//! last future event touching it deletes it, at time `D`) cannot support a
//! step at or after `D`: the search orders every step that reads a fact
//! before the next event touching it. The plain relaxation ignores deletes,
//! so it would let a UAV fly a search pattern after its window closed.
//!
//! Before the layered graph is built, a temporal reachability pass
//! (Dijkstra over relaxed actions, a temporal h_max) computes a lower bound
//! on the time of every relaxed action from the state:
//! - a fact true in the state is available from the time of the last step
//!   that wrote it (a new step reading it is ordered after that step);
//! - a start, instantaneous action or axiom happens no earlier than its
//!   latest fact precondition; an end no earlier than its start plus the
//!   minimum duration (for an open action: its start's earliest time plus
//!   that); an event at its fixed time;
//! - numeric and negative conditions are ignored (that only lowers the bounds).
//!
//! A relaxed action whose lower bound is later than the deadline of one of
//! its fact preconditions is left out of the relaxation. Every bound is a
//! lower bound on the time of that step in any plan extending the state, so
//! this never removes a step a real plan could take: pruning stays sound.

use super::{Now, Origin, RelaxedAction, Trpg};
use crate::heuristic::view::holds;
use crate::schedule::{Ticks, TICKS_PER_UNIT};
use crate::step::Snap;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Per fact, the timed events that touch it, for facts no action adds.
#[derive(Clone, Debug, Default)]
pub(super) struct Deadlines {
    /// `events[f]`: `(event index, adds)` sorted by index; empty when no
    /// event deletes `f` or some action adds it.
    events: Vec<Vec<(u32, bool)>>,
    /// The time of each event, in ticks.
    pub(super) times: Vec<Ticks>,
    /// Some fact has a deadline.
    pub(super) any: bool,
    /// The pass is switched on ([`Trpg::use_deadlines`]).
    pub(super) enabled: bool,
}

impl Deadlines {
    pub(super) fn new(t: &Trpg<'_>) -> Deadlines {
        let n = t.n_facts;
        let mut added_by_action = vec![false; n];
        let mut events: Vec<Vec<(u32, bool)>> = vec![Vec::new(); n];
        let mut unclear = vec![false; n];
        for a in &t.actions {
            match a.origin {
                Origin::Event(k) => {
                    let conditional = a.parent.is_some();
                    for &f in &a.add {
                        if let Some(list) = events.get_mut(f as usize) {
                            list.push((k, true));
                            unclear[f as usize] |= conditional;
                        }
                    }
                    for &f in &a.del {
                        if let Some(list) = events.get_mut(f as usize) {
                            list.push((k, false));
                            unclear[f as usize] |= conditional;
                        }
                    }
                }
                _ => {
                    for &f in &a.add {
                        if let Some(x) = added_by_action.get_mut(f as usize) {
                            *x = true;
                        }
                    }
                }
            }
        }
        let derived = |f: usize| t.task.facts.get(f).is_some_and(|x| x.derived);
        let mut any = false;
        for (f, list) in events.iter_mut().enumerate() {
            if added_by_action[f] || unclear[f] || derived(f) || list.iter().all(|e| e.1) {
                list.clear();
                continue;
            }
            list.sort_unstable();
            any = true;
        }
        let times = t
            .task
            .timeline
            .iter()
            .map(|e| (e.time * TICKS_PER_UNIT as f64).round() as Ticks)
            .collect();
        Deadlines {
            events,
            times,
            any,
            enabled: false,
        }
    }

    /// Fact `f` has a deadline in some state (see [`Deadlines::of`]).
    pub(super) fn has(&self, f: u32) -> bool {
        self.events.get(f as usize).is_some_and(|l| !l.is_empty())
    }

    /// The deadline of fact `f` in a state whose next event is `next`.
    pub(super) fn of(&self, f: u32, next: u32) -> Option<Ticks> {
        let list = self.events.get(f as usize)?;
        let &(k, adds) = list.last()?;
        if adds || k < next {
            return None;
        }
        self.times.get(k as usize).copied()
    }
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Item {
    Fact(u32),
    Action(u32),
}

impl Trpg<'_> {
    /// Relaxed actions that cannot happen before a deadline of one of their
    /// fact preconditions, in state `s` (empty when the task has none).
    pub(super) fn too_late(&self, s: &Now<'_>) -> Vec<bool> {
        let d = &self.deadlines;
        if !(d.any && d.enabled) {
            return Vec::new();
        }
        let n_all = self.n_all();
        let mut when: Vec<Ticks> = vec![Ticks::MAX; n_all];
        let mut heap: BinaryHeap<Reverse<(Ticks, Item)>> = BinaryHeap::new();
        // Facts of the state, from their last writer.
        let mut seen = vec![false; self.n_facts];
        s.view.visit_writes(&mut |t, facts, _vars| {
            for f in facts {
                if let Some(x) = seen.get_mut(f.index()) {
                    if !*x {
                        *x = true;
                        if holds(s.facts, *f) {
                            when[f.index()] = t;
                        }
                    }
                }
            }
        });
        for f in 0..self.n_facts {
            if holds(s.facts, crate::task::FactId(f as u32)) {
                if !seen[f] {
                    when[f] = 0;
                }
                heap.push(Reverse((when[f], Item::Fact(f as u32))));
            }
        }
        for o in &s.open {
            if let Some(Some(p)) = self.started.get(o.action.index()) {
                let t = o.start.saturating_add(o.min_duration);
                if let Some(w) = when.get_mut(*p as usize) {
                    *w = t;
                    heap.push(Reverse((t, Item::Fact(*p))));
                }
            }
        }
        let mut count: Vec<u32> = self.base_count.clone();
        for (i, a) in self.actions.iter().enumerate() {
            if !self.live(a, s) {
                count[i] = u32::MAX;
            } else if count[i] == 0 {
                heap.push(Reverse((self.base_time(a), Item::Action(i as u32))));
            }
        }
        let mut late = vec![false; self.actions.len()];
        let mut done = vec![false; n_all];
        let mut durations: Vec<Option<Ticks>> = vec![None; self.task.actions.len()];
        while let Some(Reverse((t, item))) = heap.pop() {
            match item {
                Item::Fact(f) => {
                    let fi = f as usize;
                    if done[fi] || when[fi] != t {
                        continue;
                    }
                    done[fi] = true;
                    for &i in self.by_pos.get(fi) {
                        let Some(c) = count.get_mut(i as usize) else {
                            continue;
                        };
                        if *c == u32::MAX || *c == 0 {
                            continue;
                        }
                        *c -= 1;
                        if *c == 0 {
                            let base = self.base_time(&self.actions[i as usize]);
                            heap.push(Reverse((t.max(base), Item::Action(i))));
                        }
                    }
                }
                Item::Action(i) => {
                    let a = &self.actions[i as usize];
                    let missed = a.pos.iter().any(|&f| {
                        (f as usize) < self.n_facts
                            && d.of(f, s.next_event).is_some_and(|dl| t > dl)
                    });
                    if missed {
                        late[i as usize] = true;
                        continue;
                    }
                    let delay = match a.origin {
                        Origin::Snap(Snap::Start(id)) => match durations.get(id.index()) {
                            Some(Some(d)) => *d,
                            _ => {
                                let lo = self.duration_of(s, Some(id)).lo;
                                let d =
                                    (lo * TICKS_PER_UNIT as f64 - 1e-6).floor().max(0.0) as Ticks;
                                if let Some(slot) = durations.get_mut(id.index()) {
                                    *slot = Some(d);
                                }
                                d
                            }
                        },
                        _ => 0,
                    };
                    for &g in &a.add {
                        let pseudo = g as usize >= self.n_facts;
                        let tg = if pseudo { t.saturating_add(delay) } else { t };
                        if let Some(w) = when.get_mut(g as usize) {
                            if tg < *w {
                                *w = tg;
                                heap.push(Reverse((tg, Item::Fact(g))));
                            }
                        }
                    }
                }
            }
        }
        late
    }

    /// The earliest an action with no fact precondition can happen.
    fn base_time(&self, a: &RelaxedAction) -> Ticks {
        match a.origin {
            Origin::Event(k) => self.deadlines.times.get(k as usize).copied().unwrap_or(0),
            _ => 0,
        }
    }
}
