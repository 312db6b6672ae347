//! Successor generation: which snap actions apply in a state, and the state
//! each one leads to, with POPF-style ordering constraints in the STN.
//!
//! A new step is ordered (ε after) the last step that changed each fact or
//! variable it reads or writes, and after every step that read a fact or
//! variable it writes since that change (threats). Steps touching nothing in
//! common stay unordered, so they may overlap. A step touching a fact or
//! variable that a future timed event touches must happen ε before that
//! event. Open actions' invariants are checked after every step.

use super::axioms::apply_axioms;
use super::bitset::FactSet;
use super::candidates::Candidates;
use super::continuous::{ContinuousModel, StepInfo};
use super::eval::{eval_expr, Touch, View};
use super::limits::{LimitHit, Watch};
use super::snap::{SnapTable, SnapTouch};
use super::state::{trace_iter, OpenAction, State, StepKind, TraceNode};
use crate::schedule::duration::{choose_duration, DurationChoice, DurationMode};
use crate::schedule::{Stn, Ticks, EPSILON};
use crate::task::{ActionId, AssignOp, Condition, Effects, GroundAction, Task};
use std::rc::Rc;

pub use crate::step::Snap;

/// A goal state with every timed event applied.
#[derive(Clone, Debug)]
pub struct Finished {
    pub state: State,
    /// Values at the plan's last action happening (before later events),
    /// where the metric is read.
    pub metric_values: Vec<Option<f64>>,
}

/// The latest end of any action step in `s`'s earliest schedule.
pub fn action_makespan(s: &State) -> Ticks {
    trace_iter(&s.trace)
        .filter(|n| !matches!(n.kind, StepKind::Event(_)))
        .map(|n| s.time_of(n.node))
        .max()
        .unwrap_or(0)
}

/// Generates and applies snap actions.
#[derive(Debug)]
pub struct Successors<'t> {
    pub table: SnapTable<'t>,
    /// Continuous change and LP-chosen durations; `None` when the STN alone
    /// schedules the task (the fast path).
    pub continuous: Option<ContinuousModel>,
    /// Per action, what a durative start needs of the state beyond its own
    /// conditions ([`StartFilter`]).
    start_filter: Vec<StartFilter>,
    /// The actions that may apply, by the facts they need ([`Candidates`]).
    candidates: Candidates,
}

/// Facts a durative action's start can be ruled out by without applying
/// it: its invariant's facts that the start's effects do not set (they
/// must already hold before the start, or the invariant fails right after
/// it), and the facts the start surely deletes (an open action's invariant
/// must not need them). Derived facts are left out (axioms may change
/// them), as are facts a conditional effect touches.
#[derive(Clone, Debug, Default)]
struct StartFilter {
    pos: Vec<crate::task::FactId>,
    neg: Vec<crate::task::FactId>,
    kills: Vec<crate::task::FactId>,
}

impl StartFilter {
    fn new(task: &Task, a: &GroundAction) -> StartFilter {
        if !a.durative {
            return StartFilter::default();
        }
        let eff = &a.start_eff;
        let touched = |f: &crate::task::FactId| {
            task.facts.get(f.index()).is_none_or(|x| x.derived)
                || eff
                    .conditional
                    .iter()
                    .any(|c| c.add.contains(f) || c.del.contains(f))
        };
        StartFilter {
            pos: (a.inv.pos.iter())
                .filter(|f| !touched(f) && !eff.add.contains(f))
                .copied()
                .collect(),
            neg: (a.inv.neg.iter())
                .filter(|f| !touched(f) && !eff.del.contains(f) && !eff.add.contains(f))
                .copied()
                .collect(),
            kills: (eff.del.iter())
                .filter(|f| !touched(f) && !eff.add.contains(f))
                .copied()
                .collect(),
        }
    }
}

impl<'t> Successors<'t> {
    /// Successors for `table`'s task. A task the continuous model refuses
    /// ([`super::solve_anytime`] refuses it first) is planned without it.
    pub fn new(table: SnapTable<'t>) -> Successors<'t> {
        let continuous = ContinuousModel::new(table.task).ok().flatten();
        let task = table.task;
        let start_filter: Vec<StartFilter> = task
            .actions
            .iter()
            .map(|a| StartFilter::new(task, a))
            .collect();
        let candidates = Candidates::new(task.facts.len(), task.actions.len(), |i| {
            let Some(a) = task.actions.get(i) else {
                return Vec::new();
            };
            let mut needs = a.start_cond.pos.to_vec();
            if let (true, Some(f)) = (a.durative, start_filter.get(i)) {
                needs.extend_from_slice(&f.pos);
            }
            needs
        });
        Successors {
            table,
            continuous,
            start_filter,
            candidates,
        }
    }

    /// `cond` in `view`; with continuous change, numeric conditions on
    /// tracked values are left to the LP rows.
    fn holds(&self, view: &View<'_>, cond: &Condition, action: Option<ActionId>) -> bool {
        match &self.continuous {
            None => view.condition(cond),
            Some(m) => m.discrete_holds(view, cond, action.is_some_and(|a| m.lp_duration(a))),
        }
    }

    pub fn task(&self) -> &'t Task {
        self.table.task
    }

    /// The initial state (derived facts computed).
    pub fn initial(&self) -> State {
        let task = self.task();
        let mut facts = FactSet::new(task.facts.len());
        for &f in &task.init {
            facts.insert(f);
        }
        let values = task.init_values();
        apply_axioms(task, &mut facts, &values);
        let cont = self.continuous.as_ref().map(|m| m.initial(&values));
        State {
            facts,
            values,
            open: Vec::new(),
            next_event: 0,
            trace: None,
            stn: Stn::new(),
            steps: 0,
            cont,
        }
    }

    /// The snap actions whose conditions hold in `s`, in a fixed order
    /// (ends of open actions, the next event, then actions by id).
    pub fn applicable(&self, s: &State, out: &mut Vec<Snap>) {
        let _ = self.applicable_watched(s, out, &Watch::unlimited());
    }

    /// [`Successors::applicable`], polling `watch` while it scans the
    /// actions; `Err` (with `out` incomplete) when a limit is seen.
    pub fn applicable_watched(
        &self,
        s: &State,
        out: &mut Vec<Snap>,
        watch: &Watch,
    ) -> Result<(), LimitHit> {
        let task = self.task();
        for o in &s.open {
            if let Some(a) = task.actions.get(o.action.index()) {
                let view = View {
                    facts: &s.facts,
                    values: &s.values,
                    duration: o.value,
                };
                if self.holds(&view, &a.end_cond, Some(o.action)) {
                    out.push(Snap::End(o.action));
                }
            }
        }
        if (s.next_event as usize) < task.timeline.len() {
            out.push(Snap::Event);
        }
        let view = View {
            facts: &s.facts,
            values: &s.values,
            duration: 0.0,
        };
        // Facts the open actions' invariants need: a start deleting one
        // breaks an invariant.
        let protected: Vec<crate::task::FactId> = {
            let mut v: Vec<_> = (s.open.iter())
                .filter_map(|o| task.actions.get(o.action.index()))
                .flat_map(|a| a.inv.pos.iter().copied())
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        // The candidates may be too few for a tick to read the clock.
        if let Some(hit) = watch.poll() {
            return Err(hit);
        }
        let mut picked = Vec::new();
        let indices: Box<dyn Iterator<Item = usize>> =
            if self.candidates.collect(&s.facts, &mut picked) {
                Box::new(picked.iter().map(|&i| i as usize))
            } else {
                Box::new(0..task.actions.len())
            };
        for i in indices {
            if watch.tick() {
                return Err(watch.hit().unwrap_or(LimitHit::Time));
            }
            let Some(a) = task.actions.get(i) else {
                continue;
            };
            let id = ActionId(i as u32);
            if a.durative {
                if s.open.iter().any(|o| o.action == id) {
                    continue;
                }
                // Conditions reading ?duration are checked when applied.
                let filter = self.start_filter.get(i);
                if a.start_cond.pos.iter().all(|&p| s.facts.contains(p))
                    && a.start_cond.neg.iter().all(|&p| !s.facts.contains(p))
                    && filter.is_none_or(|f| {
                        f.pos.iter().all(|&p| s.facts.contains(p))
                            && f.neg.iter().all(|&p| !s.facts.contains(p))
                            && f.kills.iter().all(|p| protected.binary_search(p).is_err())
                    })
                {
                    out.push(Snap::Start(id));
                }
            } else if self.holds(&view, &a.start_cond, None) {
                out.push(Snap::Instant(id));
            }
        }
        Ok(())
    }

    /// The state after `snap`, or `None` when it does not apply (conditions,
    /// undefined values, a broken invariant, or an inconsistent schedule).
    pub fn apply(&self, s: &State, snap: Snap) -> Option<State> {
        match snap {
            Snap::Instant(a) => self.apply_instant(s, a),
            Snap::Start(a) => self.apply_start(s, a),
            Snap::End(a) => self.apply_end(s, a),
            Snap::Event => self.apply_event(s),
        }
    }

    fn apply_instant(&self, s: &State, id: ActionId) -> Option<State> {
        let a = self.task().actions.get(id.index())?;
        let pre = View {
            facts: &s.facts,
            values: &s.values,
            duration: 0.0,
        };
        if a.durative || !self.holds(&pre, &a.start_cond, None) {
            return None;
        }
        let mut next = s.clone();
        let writes = apply_effects(&a.start_eff, pre, &mut next.facts, &mut next.values)?;
        self.settle(&mut next);
        if !self.invariants_hold(&next) {
            return None;
        }
        let touch = self.table.snap(id, false)?;
        self.commit(
            s,
            next,
            StepKind::Instant(id),
            touch,
            writes,
            None,
            |_, _| Ok(()),
        )
    }

    fn apply_start(&self, s: &State, id: ActionId) -> Option<State> {
        let a = self.task().actions.get(id.index())?;
        if !a.durative || s.open.iter().any(|o| o.action == id) {
            return None;
        }
        let lp = self.continuous.as_ref().is_some_and(|m| m.lp_duration(id));
        let DurationChoice { lo, hi, value } = self.duration_choice(s, id, a, lp)?;
        let pre = View {
            facts: &s.facts,
            values: &s.values,
            duration: value,
        };
        if !self.holds(&pre, &a.start_cond, Some(id)) {
            return None;
        }
        let mut next = s.clone();
        let writes = apply_effects(&a.start_eff, pre, &mut next.facts, &mut next.values)?;
        self.settle(&mut next);
        let post = View {
            facts: &next.facts,
            values: &next.values,
            duration: value,
        };
        if !self.holds(&post, &a.inv, Some(id)) || !self.invariants_hold(&next) {
            return None;
        }
        let node = next.stn.len() as u32;
        // An LP-chosen duration reserves the end's node now.
        let end_node = lp.then_some(node + 1);
        let pos = next.open.partition_point(|o| o.action < id);
        next.open.insert(
            pos,
            OpenAction {
                action: id,
                start_node: node,
                lo,
                hi,
                value,
                end_node,
            },
        );
        let touch = self.table.snap(id, false)?;
        self.commit(
            s,
            next,
            StepKind::Start(id),
            touch,
            writes,
            None,
            |stn, node| match end_node {
                Some(_) => {
                    let end = stn.add_node();
                    stn.add_interval(node, end, lo, hi).map_err(|_| ())
                }
                None => Ok(()),
            },
        )
    }

    fn apply_end(&self, s: &State, id: ActionId) -> Option<State> {
        let a = self.task().actions.get(id.index())?;
        let idx = s.open.iter().position(|o| o.action == id)?;
        let open = s.open.get(idx)?.clone();
        let pre = View {
            facts: &s.facts,
            values: &s.values,
            duration: open.value,
        };
        if !self.holds(&pre, &a.end_cond, Some(id)) || !self.holds(&pre, &a.inv, Some(id)) {
            return None;
        }
        let mut next = s.clone();
        next.open.remove(idx);
        let writes = apply_effects(&a.end_eff, pre, &mut next.facts, &mut next.values)?;
        self.settle(&mut next);
        if !self.invariants_hold(&next) {
            return None;
        }
        let touch = self.table.snap(id, true)?;
        let kind = StepKind::End {
            action: id,
            start_node: open.start_node,
        };
        match open.end_node {
            // The interval was added when the node was reserved.
            Some(end) => self.commit(s, next, kind, touch, writes, Some(end), |_, _| Ok(())),
            None => self.commit(s, next, kind, touch, writes, None, |stn, node| {
                stn.add_interval(open.start_node, node, open.lo, open.hi)
                    .map_err(|_| ())
            }),
        }
    }

    fn apply_event(&self, s: &State) -> Option<State> {
        let k = s.next_event;
        let event = self.task().timeline.get(k as usize)?;
        let info = self.table.events.get(k as usize)?;
        let pre = View {
            facts: &s.facts,
            values: &s.values,
            duration: 0.0,
        };
        let mut next = s.clone();
        next.next_event += 1;
        let writes = apply_effects(&event.effects, pre, &mut next.facts, &mut next.values)?;
        self.settle(&mut next);
        if !self.invariants_hold(&next) {
            return None;
        }
        let time = info.time;
        self.commit(
            s,
            next,
            StepKind::Event(k),
            &info.touch,
            writes,
            None,
            |stn, node| stn.fix(node, time).map_err(|_| ()),
        )
    }

    /// The goal state reached from `s` by letting the remaining timed events
    /// happen, when no action is open and the goal holds before and after.
    pub fn finish(&self, s: &State) -> Option<Finished> {
        if !s.open.is_empty() || !self.goal_holds(s) {
            return None;
        }
        let makespan = action_makespan(s);
        let mut cur = s.clone();
        let mut metric_values = None;
        while let Some(info) = self.table.events.get(cur.next_event as usize) {
            if info.time > makespan && metric_values.is_none() {
                metric_values = Some(cur.values.clone());
            }
            cur = self.apply_event(&cur)?;
        }
        if !self.goal_holds(&cur) {
            return None;
        }
        if let Some(m) = &self.continuous {
            // The final LP: the goal's rows, the metric (or makespan) optimised.
            m.final_schedule(self.task(), &mut cur)?;
            let metric_values = cur.values.clone();
            return Some(Finished {
                state: cur,
                metric_values,
            });
        }
        let metric_values = metric_values.unwrap_or_else(|| cur.values.clone());
        Some(Finished {
            state: cur,
            metric_values,
        })
    }

    /// True when the goal condition holds in `s` (open actions not considered).
    pub fn goal_holds(&self, s: &State) -> bool {
        let view = View {
            facts: &s.facts,
            values: &s.values,
            duration: 0.0,
        };
        self.holds(&view, &self.task().goal, None)
    }

    /// Duration bounds in ticks and the value `?duration` reads
    /// ([`choose_duration`]); with `lp`, bounds reading tracked values are
    /// left to the LP rows.
    fn duration_choice(
        &self,
        s: &State,
        id: ActionId,
        a: &GroundAction,
        lp: bool,
    ) -> Option<DurationChoice> {
        let symbolic = |e: &crate::task::LinExpr| {
            lp && self
                .continuous
                .as_ref()
                .is_some_and(|m| m.expr_is_symbolic(e, false))
        };
        let mut lo = 0.0f64;
        for e in a.duration.min.iter().filter(|e| !symbolic(e)) {
            lo = lo.max(eval_expr(e, &s.values, 0.0)?);
        }
        let mut hi = f64::INFINITY;
        for e in a.duration.max.iter().filter(|e| !symbolic(e)) {
            hi = hi.min(eval_expr(e, &s.values, 0.0)?);
        }
        let usage = self
            .table
            .duration_use
            .get(id.index())
            .copied()
            .unwrap_or_default();
        let mode = if lp {
            DurationMode::Lp
        } else if usage.fixed {
            DurationMode::Fixed {
                prefer_max: usage.prefer_max,
            }
        } else {
            DurationMode::Free
        };
        choose_duration(lo, hi, mode)
    }

    fn settle(&self, next: &mut State) {
        let task = self.task();
        apply_axioms(task, &mut next.facts, &next.values);
    }

    fn invariants_hold(&self, s: &State) -> bool {
        let task = self.task();
        s.open.iter().all(|o| {
            task.actions.get(o.action.index()).is_some_and(|a| {
                let view = View {
                    facts: &s.facts,
                    values: &s.values,
                    duration: o.value,
                };
                self.holds(&view, &a.inv, Some(o.action))
            })
        })
    }

    /// Adds the step to the trace and its constraints to the STN (at the
    /// `reserved` node when the step has one), then, with continuous
    /// change, its rows and the LP.
    #[allow(clippy::too_many_arguments)]
    fn commit(
        &self,
        prev: &State,
        mut next: State,
        kind: StepKind,
        touch: &SnapTouch,
        mut writes: Touch,
        reserved: Option<u32>,
        extra: impl FnOnce(&mut Stn, u32) -> Result<(), ()>,
    ) -> Option<State> {
        self.table.expand(&mut writes);
        let mut reads = touch.reads.clone();
        reads.facts.extend(&touch.post_reads.facts);
        reads.vars.extend(&touch.post_reads.vars);
        reads.normalise();
        let node = match reserved {
            Some(n) => n,
            None => next.stn.add_node(),
        };
        let preds = predecessors(&prev.trace, &reads, &writes);
        for p in preds {
            next.stn.add(p, node, EPSILON).ok()?;
        }
        extra(&mut next.stn, node).ok()?;
        let first_future = match kind {
            StepKind::Event(k) => k + 1,
            _ => prev.next_event,
        };
        if let Some(deadline) = self.event_deadline(first_future, &reads, &writes) {
            next.stn.add(node, 0, -(deadline - EPSILON)).ok()?;
        }
        if let Some(model) = &self.continuous {
            let task = self.task();
            let closing;
            let info = match kind {
                StepKind::Instant(a) => StepInfo::Instant(a),
                StepKind::Start(a) => StepInfo::Start(a),
                StepKind::End { action, .. } => {
                    closing = prev.open.iter().find(|o| o.action == action)?.clone();
                    StepInfo::End(action, &closing)
                }
                StepKind::Event(k) => StepInfo::Event(&task.timeline.get(k as usize)?.effects),
            };
            model.step(task, prev, &mut next, node, &info)?;
        }
        next.stn.seal();
        next.trace = Some(Rc::new(TraceNode {
            parent: prev.trace.clone(),
            node,
            kind,
            reads,
            writes,
        }));
        next.steps = prev.steps + 1;
        Some(next)
    }

    /// The time of the first event at or after `first` touching anything in `reads`/`writes`.
    fn event_deadline(&self, first: u32, reads: &Touch, writes: &Touch) -> Option<Ticks> {
        if first as usize >= self.table.events.len() {
            return None;
        }
        let mut best: Option<u32> = None;
        let mut consider = |list: Option<&Vec<u32>>| {
            if let Some(list) = list {
                let i = list.partition_point(|&k| k < first);
                if let Some(&k) = list.get(i) {
                    best = Some(best.map_or(k, |b| b.min(k)));
                }
            }
        };
        for f in reads.facts.iter().chain(&writes.facts) {
            consider(self.table.fact_events.get(f.index()));
        }
        for v in reads.vars.iter().chain(&writes.vars) {
            consider(self.table.var_events.get(v.index()));
        }
        best.and_then(|k| self.table.events.get(k as usize))
            .map(|e| e.time)
    }
}

/// STN nodes the new step must follow: the last changer of everything it
/// reads or writes, and the readers (since that change) of what it writes.
fn predecessors(trace: &Option<Rc<TraceNode>>, reads: &Touch, writes: &Touch) -> Vec<u32> {
    let mut facts: Vec<(u32, bool)> = reads.facts.iter().map(|f| (f.0, false)).collect();
    facts.extend(writes.facts.iter().map(|f| (f.0, true)));
    let mut vars: Vec<(u32, bool)> = reads.vars.iter().map(|v| (v.0, false)).collect();
    vars.extend(writes.vars.iter().map(|v| (v.0, true)));
    merge_flags(&mut facts);
    merge_flags(&mut vars);
    let mut preds = Vec::new();
    for node in trace_iter(trace) {
        if facts.is_empty() && vars.is_empty() {
            break;
        }
        let mut hit = false;
        facts.retain(|&(f, w)| {
            if node.writes.facts.binary_search_by_key(&f, |x| x.0).is_ok() {
                hit = true;
                return false;
            }
            if w && node.reads.facts.binary_search_by_key(&f, |x| x.0).is_ok() {
                hit = true;
            }
            true
        });
        vars.retain(|&(v, w)| {
            if node.writes.vars.binary_search_by_key(&v, |x| x.0).is_ok() {
                hit = true;
                return false;
            }
            if w && node.reads.vars.binary_search_by_key(&v, |x| x.0).is_ok() {
                hit = true;
            }
            true
        });
        if hit {
            preds.push(node.node);
        }
    }
    preds
}

/// Sorts by id and merges duplicates, a write flag winning.
fn merge_flags(list: &mut Vec<(u32, bool)>) {
    list.sort_unstable();
    let mut out: Vec<(u32, bool)> = Vec::with_capacity(list.len());
    for &(id, w) in list.iter() {
        match out.last_mut() {
            Some(last) if last.0 == id => last.1 |= w,
            _ => out.push((id, w)),
        }
    }
    *list = out;
}

/// Applies `eff` (read in `pre`) to `facts`/`values`: deletes, then adds,
/// then numeric updates. Returns what was written; `None` when an update
/// reads an undefined value or produces a non-finite one.
pub fn apply_effects(
    eff: &Effects,
    pre: View<'_>,
    facts: &mut FactSet,
    values: &mut [Option<f64>],
) -> Option<Touch> {
    let mut writes = Touch::default();
    let fired: Vec<_> = eff
        .conditional
        .iter()
        .filter(|c| pre.condition(&c.cond))
        .collect();
    let mut updates = Vec::new();
    for n in eff
        .num
        .iter()
        .chain(fired.iter().flat_map(|c| c.num.iter()))
    {
        let v = eval_expr(&n.expr, pre.values, pre.duration)?;
        updates.push((n.var, n.op, v));
    }
    for &f in eff
        .del
        .iter()
        .chain(fired.iter().flat_map(|c| c.del.iter()))
    {
        facts.remove(f);
        writes.facts.push(f);
    }
    for &f in eff
        .add
        .iter()
        .chain(fired.iter().flat_map(|c| c.add.iter()))
    {
        facts.insert(f);
        writes.facts.push(f);
    }
    for (var, op, v) in updates {
        let slot = values.get_mut(var.index())?;
        let new = match op {
            AssignOp::Assign => v,
            AssignOp::Increase => (*slot)? + v,
            AssignOp::Decrease => (*slot)? - v,
            AssignOp::ScaleUp => (*slot)? * v,
            AssignOp::ScaleDown => {
                if v.abs() < 1e-300 {
                    return None;
                }
                (*slot)? / v
            }
        };
        if !new.is_finite() {
            return None;
        }
        *slot = Some(new);
        writes.vars.push(var);
    }
    writes.normalise();
    Some(writes)
}
