//! The relaxed planning graph over snap actions with a numeric interval
//! relaxation (Metric-FF / POPF style).
//!
//! Relaxed actions are instantaneous actions, starts and ends of durative
//! actions (an end needs its start, or its action to be open), conditional
//! effects as separate actions, and the timeline events not yet applied
//! (free: they happen anyway; what they delete is ignored like every delete).
//! Negative conditions are reached when the fact is false in the state or
//! some reached action deletes it. The goal of the relaxation is the task's
//! goal plus the end of every open action. The relaxed plan counts snap
//! actions (a chosen start also counts its end); numeric conditions count
//! the repetitions of the best contributing action their deficit needs.
//! Helpful actions are the relaxed plan's actions applicable in the state.

mod deadline;
mod deadlock;
mod irreversible;
mod repeat;
mod resources;
mod settled;
mod timed;

use super::interval::{apply_op, eval_interval, Interval};
use super::view::{holds, OpenStep, StateView};
use crate::limits::{LimitHit, Watch};
use crate::numeric::{compare_zero, eval_expr};
use crate::schedule::{to_units, Ticks, EPSILON};
use crate::step::Snap;
use crate::task::{
    ActionId, CompOp, Condition, Effects, Formula, LinExpr, NumCond, NumEffect, Task,
};
use std::borrow::Cow;

const INF: u32 = u32::MAX;

/// Widens each variable's interval by the layer's summed additive gains
/// (`inc_hi`, positive) and losses (`inc_lo`, negative); true when any
/// interval now differs from the layer before (`cur`).
fn add_increments(
    next: &mut [Option<Interval>],
    cur: &[Option<Interval>],
    inc_lo: &[f64],
    inc_hi: &[f64],
) -> bool {
    let mut changed = false;
    for vi in 0..next.len() {
        if let Some(x) = next[vi].as_mut() {
            if inc_hi[vi] > 0.0 {
                x.hi += inc_hi[vi];
            }
            if inc_lo[vi] < 0.0 {
                x.lo += inc_lo[vi];
            }
        }
        changed |= next[vi] != cur[vi];
    }
    changed
}
/// The most layers the graph is built in which only numeric values move
/// (nothing new becomes true, no action is newly reached); past it the
/// graph stops with [`Built::Capped`]. Layers that reach facts, actions
/// or events are not counted: there are finitely many of those, and in
/// the timed graph one per distinct time, often thousands.
const MAX_LAYERS: u32 = 1000;

/// What building a relaxed planning graph gave.
// One per evaluation, moved once: boxing the graph would only add an
// allocation.
#[allow(clippy::large_enum_variant)]
enum Built {
    /// The goal (and the bound) holds at the graph's last layer.
    Reached(Graph),
    /// Nothing more can become true: the goal is unreachable from the
    /// state, even in the relaxation.
    Unreachable,
    /// [`MAX_LAYERS`] layers of numeric change without the goal: not a
    /// proof of anything (a value may need more repetitions).
    Capped,
}

/// [`Trpg::skip`]: the relaxed action is always reached.
const KEEP: u32 = u32::MAX;
/// [`Trpg::skip`]: the relaxed action may be left out (not a start).
const SKIP_PLAIN: u32 = u32::MAX - 1;

/// The estimate of a state whose graph was capped ([`Built::Capped`]):
/// kept, but behind every state with a real estimate.
const CAPPED_H: u32 = 100_000;
/// The most repetitions a numeric condition counts.
const MAX_REPEAT: f64 = 100.0;

#[derive(Clone, Debug)]
enum Origin {
    Snap(Snap),
    /// Timeline event `k`.
    Event(u32),
    /// A derived-predicate rule (free).
    Axiom,
}

#[derive(Clone, Debug)]
struct RelaxedAction<'t> {
    origin: Origin,
    /// Index of the relaxed action this conditional effect belongs to.
    parent: Option<usize>,
    /// Durative action whose `?duration` the expressions read.
    action: Option<ActionId>,
    /// Precondition over facts; pseudo facts `n_facts + k` mean "start k reached".
    pos: Vec<u32>,
    neg: Vec<u32>,
    num: Vec<NumCond>,
    /// Borrowed from the task where the condition is one of its own (a
    /// compiled PDDL3 task carries kilobytes of monitor formulas per action:
    /// copying them cost a second and a gigabyte on storage p16).
    complex: Vec<Cow<'t, Formula>>,
    add: Vec<u32>,
    del: Vec<u32>,
    effects: Vec<NumEffect>,
    cost: u32,
    /// For a start: the relaxed index of its end.
    end: Option<usize>,
}

/// The heuristic value and helpful actions of a state.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Relaxed plan length in snap actions (0 only at a goal with nothing open).
    pub h: u32,
    /// Relaxed-plan snap actions applicable now, in a fixed order.
    pub helpful: Vec<Snap>,
    /// The timed relaxation's earliest time (in time units, absolute) at
    /// which the goal (and the bound) holds and every open action has
    /// ended; `None` from the counting relaxation, which ignores time.
    pub makespan: Option<f64>,
}

/// Which relaxed planning graph [`Trpg`] builds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Relaxation {
    /// Choose by the task's features ([`Relaxation::for_task`]).
    #[default]
    Auto,
    /// Layers count steps and ignore time; timed events are free at once.
    Counting,
    /// Layers are points in time ([`timed`](self)): durations, event
    /// times and deadlines shape the graph.
    Timed,
}

impl Relaxation {
    /// `Auto` resolved for `task`: the timed graph when timed initial
    /// literals change facts and no timed initial fluent changes a number
    /// (windows and deadlines: there time decides what is reachable; with
    /// TIF-driven rewards, as in the UAV missions, the counting graph
    /// measured better), the counting graph otherwise (cheaper per state).
    pub fn for_task(self, task: &Task) -> Relaxation {
        let tils = task.timeline.iter().any(|e| {
            !e.effects.add.is_empty()
                || !e.effects.del.is_empty()
                || !e.effects.conditional.is_empty()
        });
        let tifs = task.timeline.iter().any(|e| {
            !e.effects.num.is_empty() || e.effects.conditional.iter().any(|c| !c.num.is_empty())
        });
        match self {
            Relaxation::Auto if tils && !tifs => Relaxation::Timed,
            Relaxation::Auto => Relaxation::Counting,
            r => r,
        }
    }
}

/// The relaxed planning graph builder for one task.
#[derive(Debug)]
pub struct Trpg<'t> {
    task: &'t Task,
    n_facts: usize,
    actions: Vec<RelaxedAction<'t>>,
    /// Relaxed index of each action's end (durative) or instantaneous/start snap.
    start_index: Vec<usize>,
    end_index: Vec<Option<usize>>,
    /// Relaxed indices of the events, by event number.
    event_index: Vec<Vec<usize>>,
    /// Pseudo fact of each durative action.
    started: Vec<Option<u32>>,
    /// Relaxed actions with each (pseudo) fact as a positive / negative precondition.
    by_pos: FlatLists,
    by_neg: FlatLists,
    /// Number of fact preconditions of each relaxed action.
    base_count: Vec<u32>,
    /// The relaxed action also has numeric or complex preconditions.
    needs_check: Vec<bool>,
    /// Per task action: some expression of it reads `?duration`.
    uses_duration: Vec<bool>,
    /// The numeric goal conditions: the task's, then the anytime bound's
    /// (see [`Trpg::set_bound`]).
    goal_num: Vec<NumCond>,
    /// How many of `goal_num` are the task's own.
    task_goal_num: usize,
    /// Facts that timed events take away for good (see [`deadline`]).
    deadlines: deadline::Deadlines,
    /// The add and delete lists of all relaxed actions, flat (the graph's
    /// inner loop reads them for every reached action: one contiguous run
    /// each instead of two heap blocks).
    adds: FlatLists,
    dels: FlatLists,
    /// The relaxed action has numeric effects.
    has_num_effects: Vec<bool>,
    /// Whether the counting graph may leave the relaxed action out once
    /// nothing it (or, for a start, its end) adds or deletes is new
    /// ([`Trpg::useful_effects`]): [`KEEP`], [`SKIP_PLAIN`], or for a start
    /// its start fact.
    skip: Vec<u32>,
    /// Per skippable relaxed action: how many facts (and negations some
    /// condition reads) it, or for a start its end, makes true; once all
    /// are reached it is left out ([`Trpg::useful_effects`]).
    useful_base: Vec<u32>,
    /// The skippable relaxed actions making each fact true (each negation).
    by_useful_pos: FlatLists,
    by_useful_neg: FlatLists,
    /// Skippable relaxed actions that make nothing true that anything reads.
    never_useful: Vec<usize>,
    /// Relaxed actions without fact preconditions, increasing.
    unconditioned: Vec<usize>,
    /// The relaxed action has a fact precondition with a deadline
    /// ([`deadline::Deadlines::has`]): only those can expire.
    has_deadline: Vec<bool>,
    /// Per task action: its duration bounds when they read no variable
    /// (most durations), so that evaluations need not recompute them.
    fixed_duration: Vec<Option<Interval>>,
    /// The graph built per state (never `Auto`).
    relaxation: Relaxation,
    /// Per relaxed action: its one-variable numeric bounds
    /// ([`resources`]).
    guards: Vec<Vec<resources::Guard>>,
    /// Per variable: the relaxed actions with an effect on it.
    producers: Vec<Vec<u32>>,
    /// How many variables some relaxed action guards (0: no accounting).
    guarded_vars: usize,
    /// Which open actions' ends block each other ([`deadlock`]).
    end_conflicts: deadlock::EndConflicts,
    /// Resource accounting in the relaxed plan is on ([`Trpg::use_resource_accounting`]).
    resource_accounting: bool,
    /// Which conditions read each numeric variable (the timed graph's
    /// [`settled`] variables), built at its first use.
    numeric_readers: std::sync::OnceLock<settled::NumericReaders>,
    /// The facts each relaxed action deletes for good ([`irreversible`]),
    /// built at the first evaluation.
    irreversible: std::sync::OnceLock<irreversible::Irreversible>,
    /// The buffers of the last evaluation, reused by the next: a large
    /// task's graph takes tens of megabytes, and fresh pages for each
    /// evaluation cost more than filling them.
    spare: std::sync::Mutex<Spare>,
}

/// The state being evaluated, read once through its view.
pub(super) struct Now<'a> {
    pub(super) facts: &'a [u64],
    pub(super) values: &'a [Option<f64>],
    pub(super) next_event: u32,
    /// Sorted by action.
    pub(super) open: Vec<OpenStep>,
    pub(super) view: &'a dyn StateView,
    /// Relaxed actions left out of the graph ([`irreversible`]).
    pub(super) left_out: Vec<usize>,
}

#[derive(Debug, Default)]
struct Spare {
    open: Vec<OpenStep>,
    graph: Option<Graph>,
    count: Vec<u32>,
    order: IndexOrder,
    chosen: Vec<u32>,
    fact_done: Vec<bool>,
    neg_done: Vec<bool>,
    durations: Vec<Interval>,
    useful_left: Vec<u32>,
}

/// One more fact (or negation) reached that `owners` make true: an owner
/// with none left to make true is never reached (`count` at `u32::MAX`).
#[inline]
fn useful_reached(owners: &[u32], left: &mut [u32], count: &mut [u32]) {
    for &i in owners {
        if let Some(l) = left.get_mut(i as usize) {
            *l = l.saturating_sub(1);
            if *l == 0 {
                if let Some(c) = count.get_mut(i as usize) {
                    *c = u32::MAX;
                }
            }
        }
    }
}

/// Clears `v` and fills it with `n` copies of `value`, keeping its allocation.
fn refill<T: Clone>(v: &mut Vec<T>, n: usize, value: T) {
    v.clear();
    v.resize(n, value);
}

/// Lists of facts stored end to end: list `i` is `items[start[i]..start[i + 1]]`.
#[derive(Debug, Default)]
struct FlatLists {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl FlatLists {
    fn new<'a>(lists: impl Iterator<Item = &'a [u32]>) -> FlatLists {
        let mut flat = FlatLists {
            start: vec![0],
            items: Vec::new(),
        };
        for list in lists {
            flat.items.extend_from_slice(list);
            flat.start.push(flat.items.len() as u32);
        }
        flat
    }

    /// For each of `n` facts, the (increasing) indices of the lists that
    /// hold it (`lists` yields facts below `n`).
    fn inverse<'a>(n: usize, lists: impl Iterator<Item = &'a [u32]> + Clone) -> FlatLists {
        let mut start = vec![0u32; n + 1];
        for &f in lists.clone().flatten() {
            if let Some(c) = start.get_mut(f as usize + 1) {
                *c += 1;
            }
        }
        for k in 1..start.len() {
            start[k] += start[k - 1];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start.last().copied().unwrap_or(0) as usize];
        for (i, list) in lists.enumerate() {
            for &f in list {
                if let Some(at) = fill.get_mut(f as usize) {
                    if let Some(slot) = items.get_mut(*at as usize) {
                        *slot = i as u32;
                    }
                    *at += 1;
                }
            }
        }
        FlatLists { start, items }
    }

    #[inline]
    fn get(&self, i: usize) -> &[u32] {
        match (self.start.get(i), self.start.get(i + 1)) {
            (Some(&a), Some(&b)) => self.items.get(a as usize..b as usize).unwrap_or(&[]),
            _ => &[],
        }
    }
}

#[derive(Debug, Default)]
struct Graph {
    fact_layer: Vec<u32>,
    neg_layer: Vec<u32>,
    fact_achiever: Vec<usize>,
    neg_achiever: Vec<usize>,
    action_layer: Vec<u32>,
    /// Interval of each variable per layer.
    vars: Vec<Vec<Option<Interval>>>,
    /// The timed graph ([`timed`]) built it: layers are points in time.
    timed: bool,
    /// The time of each layer (timed graph only).
    times: Vec<Ticks>,
    /// Per (pseudo) fact: true / false in the state (timed graph only).
    now_pos: Vec<bool>,
    now_neg: Vec<bool>,
}

impl<'t> Trpg<'t> {
    pub fn new(task: &'t Task) -> Trpg<'t> {
        match Self::new_watched(task, &Watch::unlimited()) {
            Ok(t) => t,
            // An unlimited watch never stops: the graph is complete.
            Err(_) => Self::new(task),
        }
    }

    /// [`Trpg::new`], polling `watch` over the actions (a task with a
    /// million actions takes about a second): `Err` when a limit is seen.
    pub fn new_watched(task: &'t Task, watch: &Watch) -> Result<Trpg<'t>, LimitHit> {
        let stopped = || watch.hit().unwrap_or(LimitHit::Time);
        let n_facts = task.facts.len();
        let mut t = Trpg {
            task,
            n_facts,
            actions: Vec::new(),
            start_index: Vec::new(),
            end_index: Vec::new(),
            event_index: Vec::new(),
            started: Vec::new(),
            by_pos: FlatLists::default(),
            by_neg: FlatLists::default(),
            base_count: Vec::new(),
            needs_check: Vec::new(),
            uses_duration: vec![false; task.actions.len()],
            goal_num: task.goal.num.to_vec(),
            task_goal_num: task.goal.num.len(),
            deadlines: deadline::Deadlines::default(),
            adds: FlatLists::default(),
            dels: FlatLists::default(),
            has_num_effects: Vec::new(),
            skip: Vec::new(),
            useful_base: Vec::new(),
            by_useful_pos: FlatLists::default(),
            by_useful_neg: FlatLists::default(),
            never_useful: Vec::new(),
            unconditioned: Vec::new(),
            has_deadline: Vec::new(),
            fixed_duration: Vec::new(),
            relaxation: Relaxation::Auto.for_task(task),
            guards: Vec::new(),
            producers: Vec::new(),
            guarded_vars: 0,
            resource_accounting: true,
            end_conflicts: deadlock::EndConflicts::new(task),
            numeric_readers: Default::default(),
            irreversible: Default::default(),
            spare: Default::default(),
        };
        let mut next_pseudo = n_facts as u32;
        for (i, a) in task.actions.iter().enumerate() {
            // An action with complex conditions (e.g. compiled PDDL3
            // monitors, kilobytes of formula each) costs as much to copy as
            // thousands of plain ones: read the clock for each of them.
            let heavy = !(a.start_cond.complex.is_empty()
                && a.end_cond.complex.is_empty()
                && a.inv.complex.is_empty());
            if watch.tick() || (heavy && watch.poll().is_some()) {
                watch.discard(t);
                return Err(stopped());
            }
            let id = ActionId(i as u32);
            let pseudo = if a.durative {
                next_pseudo += 1;
                Some(next_pseudo - 1)
            } else {
                None
            };
            t.started.push(pseudo);
            let snap = if a.durative {
                Snap::Start(id)
            } else {
                Snap::Instant(id)
            };
            let dur = a.durative.then_some(id);
            let mut extra_add = Vec::new();
            extra_add.extend(pseudo);
            let start_eff = super::continuous::start_effects_with_rates(a);
            let si = t.push(
                Origin::Snap(snap),
                dur,
                &a.start_cond,
                a.start_cond.complex.iter().map(Cow::Borrowed).collect(),
                &[],
                &start_eff,
                &extra_add,
                1,
            );
            t.start_index.push(si);
            if let Some(p) = pseudo {
                let mut cond = simple_part(&a.end_cond);
                merge_simple(&mut cond, &a.inv);
                super::continuous::add_invariant_shifts(task, a, &mut cond);
                let complex = (a.end_cond.complex.iter())
                    .chain(&a.inv.complex)
                    .map(Cow::Borrowed)
                    .collect();
                // Continuous effects as bounded increments ([`super::continuous`]).
                let end_eff = super::continuous::end_effects_with_rates(a);
                let ei = t.push(
                    Origin::Snap(Snap::End(id)),
                    dur,
                    &cond,
                    complex,
                    &[p],
                    &end_eff,
                    &[],
                    1,
                );
                if let Some(ra) = t.actions.get_mut(si) {
                    ra.end = Some(ei);
                }
                t.end_index.push(Some(ei));
            } else {
                t.end_index.push(None);
            }
        }
        for ax in task.axiom_strata.iter().flatten() {
            let eff = Effects {
                add: vec![ax.head].into(),
                ..Effects::default()
            };
            t.push(
                Origin::Axiom,
                None,
                &ax.body,
                ax.body.complex.iter().map(Cow::Borrowed).collect(),
                &[],
                &eff,
                &[],
                0,
            );
        }
        for (k, ev) in task.timeline.iter().enumerate() {
            let first = t.actions.len();
            t.push(
                Origin::Event(k as u32),
                None,
                &Condition::default(),
                Vec::new(),
                &[],
                &ev.effects,
                &[],
                0,
            );
            t.event_index.push((first..t.actions.len()).collect());
        }
        let n_all = t.n_all();
        for k in 0..t.actions.len() {
            if watch.tick() {
                watch.discard(t);
                return Err(stopped());
            }
            let Some(a) = t.actions.get_mut(k) else {
                break;
            };
            a.pos.sort_unstable();
            a.pos.dedup();
            a.neg.sort_unstable();
            a.neg.dedup();
            a.pos.retain(|&f| (f as usize) < n_all);
            a.neg.retain(|&f| (f as usize) < n_all);
            t.base_count.push((a.pos.len() + a.neg.len()) as u32);
            t.needs_check
                .push(!a.num.is_empty() || !a.complex.is_empty());
            let uses = a.effects.iter().any(|e| e.expr.duration != 0.0)
                || a.num.iter().any(|c| c.expr.duration != 0.0)
                || !a.complex.is_empty();
            if let Some(id) = a.action {
                if uses {
                    if let Some(u) = t.uses_duration.get_mut(id.index()) {
                        *u = true;
                    }
                }
            }
        }
        t.by_pos = FlatLists::inverse(n_all, t.actions.iter().map(|a| a.pos.as_slice()));
        t.by_neg = FlatLists::inverse(n_all, t.actions.iter().map(|a| a.neg.as_slice()));
        t.deadlines = deadline::Deadlines::new(&t);
        t.adds = FlatLists::new(t.actions.iter().map(|a| a.add.as_slice()));
        t.dels = FlatLists::new(t.actions.iter().map(|a| a.del.as_slice()));
        t.has_num_effects = t.actions.iter().map(|a| !a.effects.is_empty()).collect();
        t.unconditioned = (0..t.actions.len())
            .filter(|&i| t.base_count[i] == 0)
            .collect();
        t.skip = t.skippable_actions();
        t.useful_effects();
        t.guards = t.actions.iter().map(resources::guards_of).collect();
        t.producers = t.producer_lists();
        // Continuous change is accounted by its own relaxation
        // ([`super::continuous`]): concurrent rates on one variable sum,
        // which an order-free balance of amounts cannot see.
        let continuous = task.actions.iter().any(|a| !a.continuous.is_empty());
        t.guarded_vars = if continuous {
            0
        } else {
            resources::count_guarded(&t.guards, task.vars.len())
        };
        t.has_deadline = (t.actions.iter())
            .map(|a| {
                a.pos
                    .iter()
                    .any(|&f| (f as usize) < n_facts && t.deadlines.has(f))
            })
            .collect();
        t.fixed_duration = (task.actions.iter())
            .map(|a| {
                let d = &a.duration;
                let constant = |e: &LinExpr| e.terms.is_empty() && e.nonlinear.is_none();
                (d.min.iter().all(constant) && d.max.iter().all(constant))
                    .then(|| duration_bounds(a, &[]))
            })
            .collect();
        match watch.poll() {
            Some(hit) => {
                watch.discard(t);
                Err(hit)
            }
            None => Ok(t),
        }
    }

    /// Pushes a relaxed action and its conditional effects; returns its index.
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        origin: Origin,
        action: Option<ActionId>,
        cond: &Condition,
        complex: Vec<Cow<'t, Formula>>,
        extra_pos: &[u32],
        eff: &Effects,
        extra_add: &[u32],
        cost: u32,
    ) -> usize {
        let mut pos: Vec<u32> = cond.pos.iter().map(|f| f.0).collect();
        pos.extend_from_slice(extra_pos);
        let mut add: Vec<u32> = eff.add.iter().map(|f| f.0).collect();
        add.extend_from_slice(extra_add);
        let idx = self.actions.len();
        self.actions.push(RelaxedAction {
            origin: origin.clone(),
            parent: None,
            action,
            pos,
            neg: cond.neg.iter().map(|f| f.0).collect(),
            num: cond.num.to_vec(),
            complex,
            add,
            del: eff.del.iter().map(|f| f.0).collect(),
            effects: eff.num.to_vec(),
            cost,
            end: None,
        });
        for ce in &eff.conditional {
            let mut c = simple_part(cond);
            merge_simple(&mut c, &ce.cond);
            // The parent's formulas (borrowed ones stay borrowed), then the
            // effect's own.
            let mut complex = self
                .actions
                .get(idx)
                .map(|a| a.complex.clone())
                .unwrap_or_default();
            complex.extend(ce.cond.complex.iter().cloned().map(Cow::Owned));
            let mut p = c.pos.iter().map(|f| f.0).collect::<Vec<_>>();
            p.extend_from_slice(extra_pos);
            self.actions.push(RelaxedAction {
                origin: origin.clone(),
                parent: Some(idx),
                action,
                pos: p,
                neg: c.neg.iter().map(|f| f.0).collect(),
                num: c.num.to_vec(),
                complex,
                add: ce.add.iter().map(|f| f.0).collect(),
                del: ce.del.iter().map(|f| f.0).collect(),
                effects: ce.num.to_vec(),
                cost: 0,
                end: None,
            });
        }
        idx
    }

    /// Which relaxed actions the counting graph may leave out when they
    /// bring nothing new (see [`Trpg::skip`]): instantaneous actions,
    /// axioms, events and starts without numeric effects or conditional
    /// effects of their own; a start only when nothing that needs it (its
    /// end and the end's conditional effects) has numeric effects. Ends
    /// and conditional effects are always kept: extraction chooses an open
    /// action's end and a conditional effect's parent directly.
    fn skippable_actions(&self) -> Vec<u32> {
        let mut has_children = vec![false; self.actions.len()];
        for a in &self.actions {
            if let Some(c) = a.parent.and_then(|p| has_children.get_mut(p)) {
                *c = true;
            }
        }
        (self.actions.iter().enumerate())
            .map(|(i, a)| {
                if !a.effects.is_empty() || a.parent.is_some() || has_children[i] {
                    return KEEP;
                }
                match a.origin {
                    Origin::Snap(Snap::End(_)) => KEEP,
                    Origin::Snap(Snap::Start(id)) => match self.started.get(id.index()) {
                        Some(Some(p))
                            if (self.by_pos.get(*p as usize).iter())
                                .all(|&d| self.actions[d as usize].effects.is_empty()) =>
                        {
                            *p
                        }
                        _ => KEEP,
                    },
                    Origin::Snap(Snap::Instant(_) | Snap::Event) => SKIP_PLAIN,
                    Origin::Axiom | Origin::Event(_) => SKIP_PLAIN,
                }
            })
            .collect()
    }

    /// Fills [`Trpg::useful_base`] and the lists behind it: for each
    /// skippable relaxed action, the facts it adds and the facts it
    /// deletes that some condition reads negated (no other negation is
    /// ever looked at), and for a start those of everything that needs its
    /// start fact (its end and the end's conditional effects).
    fn useful_effects(&mut self) {
        let neg_read = self.negations_read();
        let n = self.actions.len();
        let mut pos_lists: Vec<Vec<u32>> = vec![Vec::new(); n];
        let mut neg_lists: Vec<Vec<u32>> = vec![Vec::new(); n];
        for i in 0..n {
            let skip = self.skip[i];
            if skip == KEEP {
                continue;
            }
            let mut owners = vec![i as u32];
            if skip != SKIP_PLAIN {
                owners.extend_from_slice(self.by_pos.get(skip as usize));
            }
            for &d in &owners {
                let d = d as usize;
                pos_lists[i]
                    .extend((self.adds.get(d).iter()).filter(|&&f| (f as usize) < self.n_facts));
                neg_lists[i].extend(
                    (self.dels.get(d).iter()).filter(|&&f| neg_read.get(f as usize) == Some(&true)),
                );
            }
            for l in [&mut pos_lists[i], &mut neg_lists[i]] {
                l.sort_unstable();
                l.dedup();
            }
        }
        self.useful_base = (0..n)
            .map(|i| (pos_lists[i].len() + neg_lists[i].len()) as u32)
            .collect();
        self.never_useful = (0..n)
            .filter(|&i| self.skip[i] != KEEP && self.useful_base[i] == 0)
            .collect();
        self.by_useful_pos = FlatLists::inverse(self.n_facts, pos_lists.iter().map(Vec::as_slice));
        self.by_useful_neg = FlatLists::inverse(self.n_facts, neg_lists.iter().map(Vec::as_slice));
    }

    /// Per fact: some condition (of a relaxed action or the goal) reads it
    /// negated.
    fn negations_read(&self) -> Vec<bool> {
        let mut read = vec![false; self.n_facts];
        let mut mark = |f: usize| {
            if let Some(r) = read.get_mut(f) {
                *r = true;
            }
        };
        for f in 0..self.n_facts {
            if !self.by_neg.get(f).is_empty() {
                mark(f);
            }
        }
        let goal = &self.task.goal;
        goal.neg.iter().for_each(|f| mark(f.index()));
        let mut formulas: Vec<&Formula> = goal.complex.iter().collect();
        for a in &self.actions {
            formulas.extend(a.complex.iter().map(|c| c.as_ref()));
        }
        while let Some(f) = formulas.pop() {
            match f {
                Formula::NotFact(p) => mark(p.index()),
                Formula::And(parts) | Formula::Or(parts) => formulas.extend(parts.iter()),
                _ => {}
            }
        }
        read
    }

    /// Leaves out relaxed actions that come too late for a fact a timed
    /// event deletes for good (see [`deadline`]); off by default: it costs
    /// about 3x per evaluation and, measured, solved nothing more at 10 s.
    pub fn use_deadlines(&mut self, on: bool) {
        self.deadlines.enabled = on;
    }

    /// Counts the relaxed plan's consumption of guarded resources and adds
    /// producers for a shortfall ([`resources`]); on by default.
    pub fn use_resource_accounting(&mut self, on: bool) {
        self.resource_accounting = on;
    }

    /// Chooses the graph ([`Relaxation::Auto`] resolves by the task).
    pub fn set_relaxation(&mut self, r: Relaxation) {
        self.relaxation = r.for_task(self.task);
    }

    /// The graph this heuristic builds.
    pub fn relaxation(&self) -> Relaxation {
        self.relaxation
    }

    /// Adds `bound` (e.g. "the metric beats the incumbent") to the goal of
    /// the relaxation, replacing any previous bound; `None` removes it. A
    /// state whose relaxation cannot meet the bound is a dead end.
    pub fn set_bound(&mut self, bound: Option<NumCond>) {
        self.goal_num.truncate(self.task_goal_num);
        self.goal_num.extend(bound);
    }

    /// The relaxed plan estimate of `s`; `None` when the relaxation cannot
    /// reach the goal (and the bound, if set).
    pub fn estimate(&self, s: &dyn StateView) -> Option<Estimate> {
        self.estimate_watched(s, &Watch::unlimited()).ok().flatten()
    }

    /// [`Trpg::estimate`], stopping with the limit `watch` sees (it is
    /// polled inside the graph's loops).
    pub fn estimate_watched(
        &self,
        view: &dyn StateView,
        watch: &Watch,
    ) -> Result<Option<Estimate>, LimitHit> {
        let mut spare = std::mem::take(&mut *self.spare.lock().unwrap_or_else(|e| e.into_inner()));
        let mut open = std::mem::take(&mut spare.open);
        open.clear();
        view.open_steps(&mut open);
        let mut now = Now {
            facts: view.fact_words(),
            values: view.values(),
            next_event: view.next_event(),
            open,
            view,
            left_out: Vec::new(),
        };
        let s = &now;
        if self.end_conflicts.may_deadlock(s.open.len())
            && self
                .end_conflicts
                .deadlocked(&s.open.iter().map(|o| o.action.index()).collect::<Vec<_>>())
        {
            spare.open = now.open;
            *self.spare.lock().unwrap_or_else(|e| e.into_inner()) = spare;
            return Ok(None);
        }
        // The timed graph falls back to the counting one when capped;
        // a capped counting graph keeps the state with a weak estimate.
        let built = match self.relaxation {
            Relaxation::Timed => match self.build_timed(s, watch, &mut spare) {
                Ok(Built::Capped) => self.build(s, watch, &mut spare),
                other => other,
            },
            _ => self.build(s, watch, &mut spare),
        };
        let result = match built {
            Ok(Built::Reached(g)) => {
                let e = self.extract(s, &g, &mut spare);
                let irreversible = self
                    .irreversible
                    .get_or_init(|| irreversible::Irreversible::new(self));
                let left_out = irreversible.conflicts(self, s, &g, &spare.chosen);
                spare.graph = Some(g);
                if left_out.is_empty() {
                    Ok(Some(e))
                } else {
                    let again = Now { left_out, ..now };
                    let e = self.estimate_without(&again, watch, &mut spare, e);
                    now = Now {
                        left_out: Vec::new(),
                        ..again
                    };
                    e
                }
            }
            Ok(Built::Unreachable) => Ok(None),
            Ok(Built::Capped) => Ok(Some(Estimate {
                h: CAPPED_H,
                helpful: Vec::new(),
                makespan: None,
            })),
            Err(hit) => Err(hit),
        };
        spare.open = now.open;
        *self.spare.lock().unwrap_or_else(|e| e.into_inner()) = spare;
        result
    }

    /// The estimate of `s` with its left-out actions ([`irreversible`]):
    /// `first` (the estimate with them) when the goal needs them.
    fn estimate_without(
        &self,
        s: &Now<'_>,
        watch: &Watch,
        spare: &mut Spare,
        first: Estimate,
    ) -> Result<Option<Estimate>, LimitHit> {
        let built = match self.relaxation {
            Relaxation::Timed => self.build_timed(s, watch, spare)?,
            _ => self.build(s, watch, spare)?,
        };
        Ok(Some(match built {
            Built::Reached(g) => {
                let e = self.extract(s, &g, spare);
                spare.graph = Some(g);
                e
            }
            _ => first,
        }))
    }

    /// False for events already applied and starts of open actions.
    fn live(&self, a: &RelaxedAction, s: &Now<'_>) -> bool {
        match a.origin {
            Origin::Event(k) => k >= s.next_event,
            Origin::Snap(Snap::Start(id)) => !s.open.iter().any(|o| o.action == id),
            _ => true,
        }
    }

    fn n_all(&self) -> usize {
        self.n_facts + self.started.iter().flatten().count()
    }

    /// The `?duration` interval of every action whose expressions read it
    /// (a point at 0 for the others), in state `s`.
    fn durations(&self, s: &Now<'_>) -> Vec<Interval> {
        let mut out = Vec::new();
        self.durations_into(s, &mut out);
        out
    }

    /// [`Trpg::durations`] into `out`, keeping its allocation.
    fn durations_into(&self, s: &Now<'_>, out: &mut Vec<Interval>) {
        out.clear();
        out.extend(self.uses_duration.iter().enumerate().map(|(i, &u)| {
            if u {
                self.duration_of(s, Some(ActionId(i as u32)))
            } else {
                Interval::point(0.0)
            }
        }));
    }

    fn duration_of(&self, s: &Now<'_>, a: Option<ActionId>) -> Interval {
        let Some(id) = a else {
            return Interval::point(0.0);
        };
        if let Some(o) = s.open.iter().find(|o| o.action == id) {
            return Interval::point(o.duration);
        }
        if let Some(Some(d)) = self.fixed_duration.get(id.index()) {
            return *d;
        }
        match self.task.actions.get(id.index()) {
            Some(act) => duration_bounds(act, s.values),
            None => Interval::point(0.0),
        }
    }

    /// Marks the relaxed actions that cannot happen in `s`: the starts of
    /// open actions (with their conditional effects) and the events already
    /// applied (as [`Trpg::live`] says, without visiting every action).
    fn mark_dead(&self, s: &Now<'_>, count: &mut [u32]) {
        for o in &s.open {
            let id = o.action.index();
            let (Some(&first), Some(&Some(end))) =
                (self.start_index.get(id), self.end_index.get(id))
            else {
                continue;
            };
            for c in count.iter_mut().take(end).skip(first) {
                *c = u32::MAX;
            }
        }
        for list in self.event_index.iter().take(s.next_event as usize) {
            for &i in list {
                if let Some(c) = count.get_mut(i) {
                    *c = u32::MAX;
                }
            }
        }
        for &i in &s.left_out {
            if let Some(c) = count.get_mut(i) {
                *c = u32::MAX;
            }
        }
    }

    fn build(&self, s: &Now<'_>, watch: &Watch, spare: &mut Spare) -> Result<Built, LimitHit> {
        let mut durations = std::mem::take(&mut spare.durations);
        self.durations_into(s, &mut durations);
        let built = self.build_with(s, watch, spare, &durations);
        spare.durations = durations;
        built
    }

    /// [`Trpg::build`] with the state's `?duration` intervals.
    fn build_with(
        &self,
        s: &Now<'_>,
        watch: &Watch,
        spare: &mut Spare,
        durations: &[Interval],
    ) -> Result<Built, LimitHit> {
        let stopped = || watch.hit().unwrap_or(LimitHit::Time);
        let n = self.n_all();
        let mut g = spare.graph.take().unwrap_or_default();
        g.timed = false;
        refill(&mut g.fact_layer, n, INF);
        refill(&mut g.neg_layer, n, INF);
        refill(&mut g.fact_achiever, n, usize::MAX);
        refill(&mut g.neg_achiever, n, usize::MAX);
        refill(&mut g.action_layer, self.actions.len(), INF);
        g.vars.clear();
        g.vars
            .push(s.values.iter().map(|v| v.map(Interval::point)).collect());
        for f in 0..self.n_facts {
            let derived = self.task.facts.get(f).is_some_and(|x| x.derived);
            if holds(s.facts, crate::task::FactId(f as u32)) {
                g.fact_layer[f] = 0;
                if derived {
                    // Derived facts may turn false when what they read changes.
                    g.neg_layer[f] = 0;
                }
            } else {
                g.neg_layer[f] = 0;
            }
        }
        // The start facts (every index from `n_facts` on): false but for
        // the open actions'.
        if let Some(pseudo) = g.neg_layer.get_mut(self.n_facts..) {
            pseudo.fill(0);
        }
        for o in &s.open {
            if let Some(Some(p)) = self.started.get(o.action.index()) {
                g.fact_layer[*p as usize] = 0;
                g.neg_layer[*p as usize] = INF;
            }
        }
        let count = &mut spare.count;
        count.clear();
        count.extend_from_slice(&self.base_count);
        self.mark_dead(s, count);
        // Skippable actions whose effects are all reached are left out:
        // they cannot be the first achiever of anything, so leaving them
        // out changes no estimate, only the work.
        let left = &mut spare.useful_left;
        left.clear();
        left.extend_from_slice(&self.useful_base);
        for &i in &self.never_useful {
            count[i] = u32::MAX;
        }
        for f in 0..self.n_facts {
            if g.fact_layer[f] == 0 {
                useful_reached(self.by_useful_pos.get(f), left, count);
            }
            if g.neg_layer[f] == 0 {
                useful_reached(self.by_useful_neg.get(f), left, count);
            }
        }
        let late = self.too_late(s);
        for (i, &is_late) in late.iter().enumerate() {
            if is_late {
                count[i] = u32::MAX;
            }
        }
        if watch.poll().is_some() {
            return Err(stopped());
        }
        // Actions whose fact preconditions all hold: `ready` fire at once,
        // `checklist` wait for their numeric/complex conditions.
        let mut ready: Vec<usize> = Vec::new();
        let mut checklist: Vec<usize> = Vec::new();
        let mut reached_facts: Vec<(u32, bool)> = Vec::new();
        // Only facts some action reads count down anything (most of a large
        // task's facts are the pseudo facts of starts, false and unread).
        // Of the start facts only the open actions' are read (no condition
        // reads a start fact negated).
        let open_starts = (s.open.iter())
            .filter_map(|o| self.started.get(o.action.index()).copied().flatten())
            .map(|p| p as usize);
        for f in (0..self.n_facts).chain(open_starts) {
            if g.fact_layer[f] == 0 && !self.by_pos.get(f).is_empty() {
                reached_facts.push((f as u32, true));
            }
            if g.neg_layer[f] == 0 && !self.by_neg.get(f).is_empty() {
                reached_facts.push((f as u32, false));
            }
        }
        for &i in &self.unconditioned {
            let c = count[i];
            if c == 0 {
                if self.needs_check[i] {
                    checklist.push(i);
                } else {
                    ready.push(i);
                }
            }
        }
        self.release(&reached_facts, count, &mut ready, &mut checklist, watch)?;
        let dur = |a: &RelaxedAction| {
            a.action
                .and_then(|id| durations.get(id.index()).copied())
                .unwrap_or(Interval::point(0.0))
        };
        let mut numeric_active: Vec<usize> = Vec::new();
        let order = &mut spare.order;
        order.reset(self.actions.len());
        let mut layer = 0u32;
        // Layers in which only numeric values moved (see `MAX_LAYERS`).
        let mut numeric_only = 0u32;
        loop {
            if watch.poll().is_some() {
                return Err(stopped());
            }
            if self.goal_reached(s, &g, layer) {
                return Ok(Built::Reached(g));
            }
            if numeric_only >= MAX_LAYERS {
                return Ok(Built::Capped);
            }
            let cur = g.vars.last().cloned().unwrap_or_default();
            let mut newly = std::mem::take(&mut ready);
            checklist.retain(|&i| {
                let a = &self.actions[i];
                if self.pre_holds(a, &g, &cur, dur(a)) {
                    newly.push(i);
                    false
                } else {
                    true
                }
            });
            // `newly` before skipping decides the layer's bookkeeping, so
            // that skipping changes nothing but the work.
            let newly_any = !newly.is_empty();
            let skipped = |i: usize, left: &[u32]| {
                self.skip.get(i).is_some_and(|&k| k != KEEP) && left.get(i) == Some(&0)
            };
            newly.retain(|&i| !skipped(i, left));
            order.sort(&mut newly);
            let mut changed = newly_any;
            reached_facts.clear();
            for &i in &newly {
                if watch.tick() {
                    return Err(stopped());
                }
                // An earlier action of this layer may have reached the rest.
                if skipped(i, left) {
                    continue;
                }
                g.action_layer[i] = layer;
                for &f in self.adds.get(i) {
                    if let Some(l) = g.fact_layer.get_mut(f as usize) {
                        if *l == INF {
                            *l = layer + 1;
                            g.fact_achiever[f as usize] = i;
                            reached_facts.push((f, true));
                            useful_reached(self.by_useful_pos.get(f as usize), left, count);
                        }
                    }
                }
                for &f in self.dels.get(i) {
                    if let Some(l) = g.neg_layer.get_mut(f as usize) {
                        if *l == INF {
                            *l = layer + 1;
                            g.neg_achiever[f as usize] = i;
                            reached_facts.push((f, false));
                            useful_reached(self.by_useful_neg.get(f as usize), left, count);
                        }
                    }
                }
                if self.has_num_effects[i] {
                    numeric_active.push(i);
                }
            }
            // Numeric effects of every reached action, once per layer, summed.
            let mut next = cur.clone();
            let mut inc_hi = vec![0.0f64; cur.len()];
            let mut inc_lo = vec![0.0f64; cur.len()];
            for &i in &numeric_active {
                let a = &self.actions[i];
                for e in &a.effects {
                    let Some(value) = eval_interval(&e.expr, &cur, dur(a)) else {
                        continue;
                    };
                    let vi = e.var.index();
                    let Some(old) = cur.get(vi).copied() else {
                        continue;
                    };
                    match e.op {
                        crate::task::AssignOp::Increase | crate::task::AssignOp::Decrease => {
                            let v = if e.op == crate::task::AssignOp::Increase {
                                value
                            } else {
                                Interval {
                                    lo: -value.hi,
                                    hi: -value.lo,
                                }
                            };
                            if old.is_some() {
                                inc_hi[vi] += v.hi.max(0.0);
                                inc_lo[vi] += v.lo.min(0.0);
                            }
                        }
                        _ => {
                            if let Some(r) = apply_op(e.op, old, value) {
                                next[vi] = Some(next[vi].map_or(r, |x| x.hull(r)));
                            }
                        }
                    }
                }
            }
            changed |= add_increments(&mut next, &cur, &inc_lo, &inc_hi);
            let fact_change = !reached_facts.is_empty();
            self.release(&reached_facts, count, &mut ready, &mut checklist, watch)?;
            if !changed && !fact_change {
                return Ok(Built::Unreachable);
            }
            // A layer where only unbounded numeric growth happens and nothing
            // new becomes applicable: stop once no pending condition moves.
            if !newly_any && !fact_change {
                if !self.numeric_progress(s, &checklist, &cur, &next, &dur) {
                    return Ok(Built::Unreachable);
                }
                numeric_only += 1;
            }
            g.vars.push(next);
            layer += 1;
        }
    }

    /// Counts down the fact preconditions `facts` satisfy; actions left
    /// with none go to `ready` (or `checklist` when they have numeric or
    /// complex conditions).
    fn release(
        &self,
        facts: &[(u32, bool)],
        count: &mut [u32],
        ready: &mut Vec<usize>,
        checklist: &mut Vec<usize>,
        watch: &Watch,
    ) -> Result<(), LimitHit> {
        for &(f, positive) in facts {
            if watch.tick() {
                return Err(watch.hit().unwrap_or(LimitHit::Time));
            }
            let users = if positive {
                self.by_pos.get(f as usize)
            } else {
                self.by_neg.get(f as usize)
            };
            for &i in users {
                let i = i as usize;
                let Some(c) = count.get_mut(i) else { continue };
                if *c == u32::MAX || *c == 0 {
                    continue;
                }
                *c -= 1;
                if *c == 0 {
                    if self.needs_check[i] {
                        checklist.push(i);
                    } else {
                        ready.push(i);
                    }
                }
            }
        }
        Ok(())
    }

    /// True when some pending action's (or the goal's) unsatisfied numeric
    /// condition is closer to holding in `next` than in `cur`.
    fn numeric_progress(
        &self,
        _s: &Now<'_>,
        pending: &[usize],
        cur: &[Option<Interval>],
        next: &[Option<Interval>],
        dur: &dyn Fn(&RelaxedAction) -> Interval,
    ) -> bool {
        let moves = |c: &NumCond, d: Interval| -> bool {
            let a = eval_interval(&c.expr, cur, d);
            let b = eval_interval(&c.expr, next, d);
            match (a, b) {
                (None, Some(_)) => true,
                (Some(a), Some(b)) => {
                    if a.may_satisfy(c.op) {
                        return false;
                    }
                    match c.op {
                        CompOp::Ge | CompOp::Gt => b.hi > a.hi,
                        CompOp::Le | CompOp::Lt => b.lo < a.lo,
                        CompOp::Eq => b.hi > a.hi || b.lo < a.lo,
                    }
                }
                _ => false,
            }
        };
        let goal = &self.task.goal;
        if self.goal_num.iter().any(|c| moves(c, Interval::point(0.0)))
            || goal.complex.iter().any(|f| {
                formula_nums(f)
                    .iter()
                    .any(|c| moves(c, Interval::point(0.0)))
            })
        {
            return true;
        }
        pending.iter().any(|&i| {
            let a = &self.actions[i];
            let d = dur(a);
            a.num.iter().any(|c| moves(c, d))
                || a.complex
                    .iter()
                    .any(|f| formula_nums(f).iter().any(|c| moves(c, d)))
        })
    }

    fn goal_reached(&self, s: &Now<'_>, g: &Graph, layer: u32) -> bool {
        let vars = g.vars.last().map(Vec::as_slice).unwrap_or(&[]);
        let goal = &self.task.goal;
        let facts_ok = goal
            .pos
            .iter()
            .all(|f| g.fact_layer.get(f.index()).is_some_and(|&l| l <= layer))
            && goal
                .neg
                .iter()
                .all(|f| g.neg_layer.get(f.index()).is_some_and(|&l| l <= layer));
        if !facts_ok {
            return false;
        }
        let d = Interval::point(0.0);
        let nums_ok = self.goal_num.iter().all(|c| num_holds(c, vars, d))
            && goal
                .complex
                .iter()
                .all(|f| formula_holds(f, g, vars, d, layer));
        nums_ok
            && s.open.iter().all(|o| {
                self.end_index
                    .get(o.action.index())
                    .copied()
                    .flatten()
                    .and_then(|e| self.actions.get(e))
                    .is_some_and(|a| self.pre_holds(a, g, vars, Interval::point(o.duration)))
            })
    }

    fn pre_holds(
        &self,
        a: &RelaxedAction,
        g: &Graph,
        vars: &[Option<Interval>],
        d: Interval,
    ) -> bool {
        let layer = g.vars.len() as u32 - 1;
        a.pos
            .iter()
            .all(|&f| g.fact_layer.get(f as usize).is_some_and(|&l| l <= layer))
            && a.neg
                .iter()
                .all(|&f| g.neg_layer.get(f as usize).is_some_and(|&l| l <= layer))
            && a.num.iter().all(|c| num_holds(c, vars, d))
            && a.complex
                .iter()
                .all(|f| formula_holds(f, g, vars, d, layer))
    }

    fn extract(&self, s: &Now<'_>, g: &Graph, spare: &mut Spare) -> Estimate {
        let top = (g.vars.len() as u32).saturating_sub(1);
        refill(&mut spare.chosen, self.actions.len(), 0u32);
        refill(&mut spare.fact_done, g.fact_layer.len(), false);
        refill(&mut spare.neg_done, g.neg_layer.len(), false);
        let mut ex = Extraction {
            t: self,
            s,
            g,
            chosen: std::mem::take(&mut spare.chosen),
            fact_done: std::mem::take(&mut spare.fact_done),
            neg_done: std::mem::take(&mut spare.neg_done),
            agenda: vec![Vec::new(); top as usize + 2],
        };
        let goal = &self.task.goal;
        ex.condition(
            &goal.pos,
            &goal.neg,
            &self.goal_num,
            &goal.complex,
            top,
            Interval::point(0.0),
        );
        for o in &s.open {
            if let Some(e) = self.end_index.get(o.action.index()).copied().flatten() {
                ex.choose(e, 1);
            }
        }
        ex.run_agenda();
        if self.resource_accounting {
            ex.account_resources();
        }
        let mut h = 0u32;
        let mut helpful = Vec::new();
        for (i, &count) in ex.chosen.iter().enumerate() {
            if count == 0 {
                continue;
            }
            let a = &self.actions[i];
            h = h.saturating_add(a.cost.saturating_mul(count));
            let now = if g.timed {
                self.applicable_now(a, g)
            } else {
                g.action_layer.get(i) == Some(&0)
            };
            if now {
                match a.origin {
                    Origin::Snap(sn) => helpful.push(sn),
                    Origin::Event(_) => helpful.push(Snap::Event),
                    Origin::Axiom => {}
                }
            }
        }
        helpful.sort_unstable();
        helpful.dedup();
        spare.chosen = ex.chosen;
        spare.fact_done = ex.fact_done;
        spare.neg_done = ex.neg_done;
        let makespan = g.timed.then(|| {
            let t = g.times.get(top as usize).copied().unwrap_or(0);
            to_units((t - EPSILON).max(0))
        });
        Estimate {
            h,
            helpful,
            makespan,
        }
    }

    /// In the timed graph: the relaxed action's conditions hold in the state.
    fn applicable_now(&self, a: &RelaxedAction, g: &Graph) -> bool {
        let vars = g.vars.first().map(Vec::as_slice).unwrap_or(&[]);
        let d = Interval::point(0.0);
        a.pos
            .iter()
            .all(|&f| g.now_pos.get(f as usize) == Some(&true))
            && a.neg
                .iter()
                .all(|&f| g.now_neg.get(f as usize) == Some(&true))
            && a.num.iter().all(|c| num_holds(c, vars, d))
            && a.complex.iter().all(|f| formula_now(f, g, vars))
    }
}

#[derive(Clone, Copy, Debug)]
enum Goal {
    Fact(u32),
    NotFact(u32),
    /// A numeric condition of relaxed action `usize` (or the goal: `usize::MAX`), index in its list.
    Num(usize, usize),
}

struct Extraction<'a, 't> {
    t: &'a Trpg<'t>,
    s: &'a Now<'a>,
    g: &'a Graph,
    chosen: Vec<u32>,
    fact_done: Vec<bool>,
    neg_done: Vec<bool>,
    agenda: Vec<Vec<Goal>>,
}

impl Extraction<'_, '_> {
    /// Achieves the goals on the agenda, from the top layer down.
    fn run_agenda(&mut self) {
        for layer in (1..self.agenda.len()).rev() {
            while let Some(goal) = self.agenda.get_mut(layer).and_then(Vec::pop) {
                self.achieve(goal, layer as u32);
            }
        }
    }

    fn push(&mut self, goal: Goal, layer: u32) {
        if layer == 0 || layer == INF {
            return;
        }
        if let Some(list) = self.agenda.get_mut(layer as usize) {
            list.push(goal);
        }
    }

    fn condition(
        &mut self,
        pos: &[crate::task::FactId],
        neg: &[crate::task::FactId],
        num: &[NumCond],
        complex: &[Formula],
        cap: u32,
        _d: Interval,
    ) {
        for f in pos {
            self.fact(f.0);
        }
        for f in neg {
            self.not_fact(f.0);
        }
        for (i, _) in num.iter().enumerate() {
            self.push(Goal::Num(usize::MAX, i), cap.max(1));
        }
        for f in complex {
            self.formula(f);
        }
    }

    fn fact(&mut self, f: u32) {
        if self.g.timed && self.g.now_pos.get(f as usize) == Some(&true) {
            return;
        }
        if let Some(done) = self.fact_done.get_mut(f as usize) {
            if !*done {
                *done = true;
                let l = self.g.fact_layer[f as usize];
                self.push(Goal::Fact(f), l);
            }
        }
    }

    fn not_fact(&mut self, f: u32) {
        if self.g.timed && self.g.now_neg.get(f as usize) == Some(&true) {
            return;
        }
        if let Some(done) = self.neg_done.get_mut(f as usize) {
            if !*done {
                *done = true;
                let l = self.g.neg_layer[f as usize];
                self.push(Goal::NotFact(f), l);
            }
        }
    }

    fn formula(&mut self, f: &Formula) {
        match f {
            Formula::Fact(p) => self.fact(p.0),
            Formula::NotFact(p) => self.not_fact(p.0),
            Formula::And(parts) => parts.iter().for_each(|p| self.formula(p)),
            Formula::Or(parts) => {
                // The disjunct reached earliest.
                let best = parts.iter().min_by_key(|p| formula_layer(p, self.g));
                if let Some(p) = best {
                    self.formula(p);
                }
            }
            Formula::True | Formula::False | Formula::Num(_) => {}
        }
    }

    fn choose(&mut self, i: usize, count: u32) {
        let Some(slot) = self.chosen.get_mut(i) else {
            return;
        };
        let first = *slot == 0;
        *slot = (*slot).max(count);
        if !first {
            return;
        }
        let a = &self.t.actions[i];
        let layer = self.g.action_layer.get(i).copied().unwrap_or(INF);
        for &f in &a.pos {
            self.fact(f);
        }
        for &f in &a.neg {
            self.not_fact(f);
        }
        for k in 0..a.num.len() {
            if layer != INF && layer > 0 {
                self.push(Goal::Num(i, k), layer);
            }
        }
        for f in a.complex.iter() {
            self.formula(f);
        }
        if let Some(p) = a.parent {
            self.choose(p, 1);
        }
        if let Some(e) = a.end {
            if self.g.action_layer.get(e).is_some_and(|&l| l != INF) {
                self.choose(e, 1);
            } else if let Some(c) = self.chosen.get_mut(e) {
                *c = (*c).max(1);
            }
        }
    }

    fn achieve(&mut self, goal: Goal, layer: u32) {
        match goal {
            Goal::Fact(f) => {
                let a = self
                    .g
                    .fact_achiever
                    .get(f as usize)
                    .copied()
                    .unwrap_or(usize::MAX);
                if a != usize::MAX {
                    self.choose(a, 1);
                }
            }
            Goal::NotFact(f) => {
                let a = self
                    .g
                    .neg_achiever
                    .get(f as usize)
                    .copied()
                    .unwrap_or(usize::MAX);
                if a != usize::MAX {
                    self.choose(a, 1);
                }
            }
            Goal::Num(owner, k) => {
                let (cond, action) = if owner == usize::MAX {
                    (self.t.goal_num.get(k), None)
                } else {
                    let a = self.t.actions.get(owner);
                    (a.and_then(|a| a.num.get(k)), a.and_then(|a| a.action))
                };
                if let Some(c) = cond.cloned() {
                    // `?duration` (an invariant shifted by the action's own
                    // continuous change reads it) at its most helpful value.
                    let d = self.t.duration_of(self.s, action);
                    self.numeric(&c, layer, d);
                }
            }
        }
    }

    /// Chooses the action contributing most to `c` and repeats it as often as
    /// the deficit in the current state needs.
    fn numeric(&mut self, c: &NumCond, layer: u32, duration: Interval) {
        let grow = matches!(c.op, CompOp::Ge | CompOp::Gt);
        let d = if (c.expr.duration > 0.0) == grow && duration.hi.is_finite() {
            duration.hi
        } else {
            duration.lo
        };
        let value = eval_expr(&c.expr, self.s.values, d);
        if value.is_some_and(|v| compare_zero(v, c.op)) {
            return;
        }
        // Direction: +1 when the expression must grow.
        let dir = match (c.op, value) {
            (CompOp::Ge | CompOp::Gt, _) => 1.0,
            (CompOp::Le | CompOp::Lt, _) => -1.0,
            (CompOp::Eq, Some(v)) if v < 0.0 => 1.0,
            (CompOp::Eq, _) => -1.0,
        };
        let deficit = value.map_or(1.0, |v| {
            (-(v * dir)).max(0.0)
                + if matches!(c.op, CompOp::Gt | CompOp::Lt) {
                    1e-6
                } else {
                    0.0
                }
        });
        let vars0 = self.g.vars.first().map(Vec::as_slice).unwrap_or(&[]);
        let mut best: Option<(f64, u32, usize)> = None;
        for (i, a) in self.t.actions.iter().enumerate() {
            let l = self.g.action_layer.get(i).copied().unwrap_or(INF);
            if l == INF || l >= layer || a.effects.is_empty() {
                continue;
            }
            let vars_l = self
                .g
                .vars
                .get(l as usize)
                .map(Vec::as_slice)
                .unwrap_or(vars0);
            let mut gain = 0.0;
            for e in &a.effects {
                let Some(&(_, coef)) = c.expr.terms.iter().find(|(v, _)| *v == e.var) else {
                    continue;
                };
                let Some(v) = eval_interval(&e.expr, vars_l, self.t.duration_of(self.s, a.action))
                else {
                    continue;
                };
                let per = match e.op {
                    crate::task::AssignOp::Increase => {
                        coef * dir * if coef * dir > 0.0 { v.hi } else { v.lo }
                    }
                    crate::task::AssignOp::Decrease => {
                        -coef * dir * if coef * dir > 0.0 { v.lo } else { v.hi }
                    }
                    _ => {
                        let cur = self
                            .s
                            .values
                            .get(e.var.index())
                            .copied()
                            .flatten()
                            .unwrap_or(0.0);
                        coef * dir * ((if coef * dir > 0.0 { v.hi } else { v.lo }) - cur)
                    }
                };
                if per.is_finite() {
                    gain += per;
                }
            }
            if gain > 1e-9 {
                let better = match best {
                    None => true,
                    Some((bg, bl, _)) => gain > bg + 1e-9 || ((gain - bg).abs() <= 1e-9 && l < bl),
                };
                if better {
                    best = Some((gain, l, i));
                }
            }
        }
        if let Some((gain, _, i)) = best {
            let reps = (deficit / gain).ceil().clamp(1.0, MAX_REPEAT) as u32;
            self.choose(i, reps);
        }
    }
}

/// Puts the action indices reached in one layer in increasing order (the
/// first achiever of a fact is the lowest index): by sorting when they are
/// few, by a bitmap pass when they are many (a layer of a large task can
/// reach a million actions, and sorting them cost more than the rest of the
/// layer).
#[derive(Debug, Default)]
struct IndexOrder {
    bits: Vec<u64>,
}

impl IndexOrder {
    /// Room for indices below `n` (the bitmap is all zeros between uses).
    fn reset(&mut self, n: usize) {
        self.bits.resize(n.div_ceil(64), 0);
    }

    fn sort(&mut self, indices: &mut Vec<usize>) {
        if indices.len() < self.bits.len() {
            indices.sort_unstable();
            return;
        }
        for &i in indices.iter() {
            if let Some(w) = self.bits.get_mut(i / 64) {
                *w |= 1 << (i % 64);
            }
        }
        indices.clear();
        for (k, w) in self.bits.iter_mut().enumerate() {
            let mut word = std::mem::take(w);
            while word != 0 {
                indices.push(k * 64 + word.trailing_zeros() as usize);
                word &= word - 1;
            }
        }
    }
}

/// The bounds on `act`'s duration with the variables at `values` (`[0, ∞)`
/// when a bound cannot be evaluated).
fn duration_bounds(act: &crate::task::GroundAction, values: &[Option<f64>]) -> Interval {
    let unknown = Interval {
        lo: 0.0,
        hi: f64::INFINITY,
    };
    let mut lo = 0.0f64;
    let mut hi = f64::INFINITY;
    for e in &act.duration.min {
        match eval_expr(e, values, 0.0) {
            Some(v) => lo = lo.max(v),
            None => return unknown,
        }
    }
    for e in &act.duration.max {
        match eval_expr(e, values, 0.0) {
            Some(v) => hi = hi.min(v),
            None => return unknown,
        }
    }
    Interval { lo, hi: hi.max(lo) }
}

fn num_holds(c: &NumCond, vars: &[Option<Interval>], d: Interval) -> bool {
    eval_interval(&c.expr, vars, d).is_some_and(|i| i.may_satisfy(c.op))
}

fn formula_holds(
    f: &Formula,
    g: &Graph,
    vars: &[Option<Interval>],
    d: Interval,
    layer: u32,
) -> bool {
    match f {
        Formula::True => true,
        Formula::False => false,
        Formula::Fact(p) => g.fact_layer.get(p.index()).is_some_and(|&l| l <= layer),
        Formula::NotFact(p) => g.neg_layer.get(p.index()).is_some_and(|&l| l <= layer),
        Formula::Num(c) => num_holds(c, vars, d),
        Formula::And(parts) => parts.iter().all(|p| formula_holds(p, g, vars, d, layer)),
        Formula::Or(parts) => parts.iter().any(|p| formula_holds(p, g, vars, d, layer)),
    }
}

/// A formula in the state as the timed graph records it.
fn formula_now(f: &Formula, g: &Graph, vars: &[Option<Interval>]) -> bool {
    match f {
        Formula::True => true,
        Formula::False => false,
        Formula::Fact(p) => g.now_pos.get(p.index()) == Some(&true),
        Formula::NotFact(p) => g.now_neg.get(p.index()) == Some(&true),
        Formula::Num(c) => num_holds(c, vars, Interval::point(0.0)),
        Formula::And(parts) => parts.iter().all(|p| formula_now(p, g, vars)),
        Formula::Or(parts) => parts.iter().any(|p| formula_now(p, g, vars)),
    }
}

/// The layer at which a formula's facts are all reached (numeric parts count as 0).
fn formula_layer(f: &Formula, g: &Graph) -> u32 {
    match f {
        Formula::True | Formula::Num(_) => 0,
        Formula::False => INF,
        Formula::Fact(p) => g.fact_layer.get(p.index()).copied().unwrap_or(INF),
        Formula::NotFact(p) => g.neg_layer.get(p.index()).copied().unwrap_or(INF),
        Formula::And(parts) => parts.iter().map(|p| formula_layer(p, g)).max().unwrap_or(0),
        Formula::Or(parts) => parts
            .iter()
            .map(|p| formula_layer(p, g))
            .min()
            .unwrap_or(INF),
    }
}

fn formula_nums(f: &Formula) -> Vec<&NumCond> {
    match f {
        Formula::Num(c) => vec![c],
        Formula::And(p) | Formula::Or(p) => p.iter().flat_map(formula_nums).collect(),
        _ => Vec::new(),
    }
}

/// The facts and numeric comparisons of a condition, without its complex
/// formulas (those are passed on separately, borrowed where possible).
fn simple_part(c: &Condition) -> Condition {
    Condition {
        pos: c.pos.clone(),
        neg: c.neg.clone(),
        num: c.num.clone(),
        complex: Default::default(),
    }
}

/// Adds the facts and numeric comparisons of `other` to `into`.
fn merge_simple(into: &mut Condition, other: &Condition) {
    into.pos.extend(other.pos.iter().copied());
    into.neg.extend(other.neg.iter().copied());
    into.num.extend(other.num.iter().cloned());
}
