//! Preferences judged on a goal state's whole trajectory rather than by
//! monitor facts: `always-within` (whose deadline starts whenever its
//! trigger is seen, which no fixed timed literal can mark), and every
//! preference when monitors would cost too much (see
//! [`super::MONITOR_BUDGET`]).
//!
//! The plan of the goal state is replayed from the initial state: its
//! happenings (snap actions and timeline events, at the times the schedule
//! gives them) are applied in time order, those at the same tick together
//! (they read the same state, as one happening does for VAL), and the state
//! after each instant is inspected with its time, as the validator does.
//! The value is exact; but states the search merged as duplicates may
//! differ in what these preferences saw, so the improvement rounds can miss
//! plans that are better only on them.

use crate::schedule::{to_units, Ticks};
use crate::search::axioms::apply_axioms;
use crate::search::bitset::FactSet;
use crate::search::eval::View;
use crate::search::state::{trace_iter, State, StepKind};
use crate::search::successor::apply_effects;
use crate::task::{Constraint, Effects, Formula, Task};
use rustc_hash::FxHashMap;

/// One state of a trajectory and its time (plan units).
pub(super) struct Point {
    time: f64,
    facts: FactSet,
    values: Vec<Option<f64>>,
}

/// The happenings of `s`'s plan: (time, rank, order, effects, duration).
fn happenings<'t>(task: &'t Task, s: &State) -> Vec<(Ticks, u8, usize, &'t Effects, f64)> {
    let est = s.times();
    let at = |node: u32| est.get(node as usize).copied().unwrap_or(0);
    let nodes: Vec<_> = trace_iter(&s.trace).collect();
    let mut end_of: FxHashMap<u32, u32> = FxHashMap::default();
    for n in &nodes {
        if let StepKind::End { start_node, .. } = n.kind {
            end_of.insert(start_node, n.node);
        }
    }
    let mut out = Vec::new();
    for (order, n) in nodes.iter().rev().enumerate() {
        let t = at(n.node);
        match n.kind {
            StepKind::Instant(a) => {
                if let Some(act) = task.actions.get(a.index()) {
                    out.push((t, 1, order, &act.start_eff, 0.0));
                }
            }
            StepKind::Start(a) => {
                if let Some(act) = task.actions.get(a.index()) {
                    let end = end_of.get(&n.node).map_or(t, |&e| at(e));
                    out.push((t, 1, order, &act.start_eff, to_units(end - t)));
                }
            }
            StepKind::End { action, start_node } => {
                if let Some(act) = task.actions.get(action.index()) {
                    out.push((t, 2, order, &act.end_eff, to_units(t - at(start_node))));
                }
            }
            StepKind::Event(k) => {
                if let Some(ev) = task.timeline.get(k as usize) {
                    out.push((t, 0, order, &ev.effects, 0.0));
                }
            }
        }
    }
    out.sort_by_key(|h| (h.0, h.1, h.2));
    out
}

/// The states of `s`'s plan: the initial one, then one per instant with
/// happenings; `None` when an effect reads an undefined value.
fn trajectory(task: &Task, s: &State) -> Option<Vec<Point>> {
    let mut facts = FactSet::new(task.facts.len());
    for &f in &task.init {
        facts.insert(f);
    }
    let mut values = task.init_values();
    apply_axioms(task, &mut facts, &values);
    let mut points = vec![Point {
        time: 0.0,
        facts: facts.clone(),
        values: values.clone(),
    }];
    let hs = happenings(task, s);
    let mut i = 0;
    while i < hs.len() {
        let t = hs[i].0;
        let (pre_facts, pre_values) = (facts.clone(), values.clone());
        while i < hs.len() && hs[i].0 == t {
            let (_, _, _, eff, duration) = hs[i];
            let pre = View {
                facts: &pre_facts,
                values: &pre_values,
                duration,
            };
            apply_effects(eff, pre, &mut facts, &mut values)?;
            i += 1;
        }
        apply_axioms(task, &mut facts, &values);
        points.push(Point {
            time: to_units(t),
            facts: facts.clone(),
            values: values.clone(),
        });
    }
    Some(points)
}

fn view(p: &Point) -> View<'_> {
    View {
        facts: &p.facts,
        values: &p.values,
        duration: 0.0,
    }
}

/// Whether `c` holds on `points` (the initial state first, the final state
/// last), read as the validator reads each operator.
pub(super) fn holds(points: &[Point], c: &Constraint) -> bool {
    let f = |p: &Point, x: &Formula| view(p).formula(x);
    match c {
        Constraint::AtEnd(a) => points.last().is_some_and(|p| f(p, a)),
        Constraint::Always(a) => points.iter().all(|p| f(p, a)),
        Constraint::Sometime(a) => points.iter().any(|p| f(p, a)),
        Constraint::Within(d, a) => points.iter().any(|p| p.time <= *d && f(p, a)),
        Constraint::AtMostOnce(a) => {
            let (mut was, mut rises) = (false, 0);
            for p in points {
                let now = f(p, a);
                if now && !was {
                    rises += 1;
                }
                was = now;
            }
            rises <= 1
        }
        Constraint::SometimeAfter(a, b) => {
            let mut pending = false;
            for p in points {
                if f(p, b) {
                    pending = false;
                } else if f(p, a) {
                    pending = true;
                }
            }
            !pending
        }
        Constraint::SometimeBefore(a, b) => {
            let mut seen_b = false;
            for p in points {
                if f(p, a) && !seen_b {
                    return false;
                }
                seen_b |= f(p, b);
            }
            true
        }
        Constraint::AlwaysWithin(d, a, b) => always_within(points, *d, a, b),
        Constraint::HoldDuring(t0, t1, a) => points
            .iter()
            .filter(|p| p.time >= *t0 && p.time < *t1)
            .all(|p| f(p, a)),
        Constraint::HoldAfter(t, a) => points.iter().filter(|p| p.time > *t).all(|p| f(p, a)),
    }
}

/// Whether `(always-within d trigger response)` holds on `points`: every
/// state where the trigger holds is answered by the response in it or in a
/// later state no more than `d` later (the validator's reading).
fn always_within(points: &[Point], d: f64, trigger: &Formula, response: &Formula) -> bool {
    let mut deadline: Option<f64> = None;
    for p in points {
        if deadline.is_some_and(|dl| p.time > dl) {
            return false;
        }
        if view(p).formula(response) {
            deadline = None;
        } else if deadline.is_none() && view(p).formula(trigger) {
            deadline = Some(p.time + d);
        }
    }
    deadline.is_none()
}

/// What the trajectory preferences of `task` violated by `s`'s plan add to
/// the metric expression (each violated instance its weight; all of them
/// when the plan cannot be replayed).
pub fn penalty(task: &Task, s: &State) -> f64 {
    if task.trajectory_preferences.is_empty() {
        return 0.0;
    }
    let points = trajectory(task, s);
    task.trajectory_preferences
        .iter()
        .filter(|p| match &points {
            Some(points) => !holds(points, &p.constraint),
            None => true,
        })
        .map(|p| p.weight)
        .sum()
}
