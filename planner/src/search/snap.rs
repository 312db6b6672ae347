//! The task compiled for search: per snap action, what it reads and may write
//! (derived facts replaced by the basic facts and variables they depend on),
//! the timeline in ticks, and which timed events touch each fact and variable.

use super::eval::{condition_uses_duration, effects_use_duration, Touch};
use super::limits::{LimitHit, Watch};
use crate::schedule::{to_ticks, Ticks};
use crate::task::{ActionId, AssignOp, Condition, Effects, Optimization, Task};

/// What one snap action (or timed event) reads and may write.
#[derive(Clone, Debug, Default)]
pub struct SnapTouch {
    /// Read in the state before the happening.
    pub reads: Touch,
    /// Read in the state after it (a start's invariant).
    pub post_reads: Touch,
    /// May write (every effect, conditional ones included).
    pub writes: Touch,
}

/// Per durative action: how its duration is chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DurationUse {
    /// Some condition or effect reads `?duration`: the duration is fixed at start.
    pub fixed: bool,
    /// The metric gains from longer durations: fix at the maximum when finite.
    pub prefer_max: bool,
}

/// One timed event in ticks.
#[derive(Clone, Debug)]
pub struct EventInfo {
    pub time: Ticks,
    pub touch: SnapTouch,
}

/// The task with precomputed touch sets.
#[derive(Debug)]
pub struct SnapTable<'t> {
    pub task: &'t Task,
    /// `start` snap (or the whole instantaneous action), per action.
    pub start: Vec<SnapTouch>,
    /// `end` snap per action (empty for instantaneous ones).
    pub end: Vec<SnapTouch>,
    pub duration_use: Vec<DurationUse>,
    pub events: Vec<EventInfo>,
    /// Per fact: indices of the events that touch it (ascending).
    pub fact_events: Vec<Vec<u32>>,
    /// Per variable: indices of the events that touch it (ascending).
    pub var_events: Vec<Vec<u32>>,
    /// Per derived fact: the basic facts and variables it depends on.
    derived_deps: Vec<Option<Touch>>,
}

/// A timeline event's time is not a finite number.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("timed event at time {0} cannot be scheduled (not a finite time in range)")]
pub struct BadEventTime(pub f64);

impl<'t> SnapTable<'t> {
    pub fn new(task: &'t Task) -> Result<SnapTable<'t>, BadEventTime> {
        match Self::new_watched(task, &Watch::unlimited())? {
            Ok(table) => Ok(table),
            // An unlimited watch never stops: the table is complete.
            Err(_) => Self::new(task),
        }
    }

    /// [`SnapTable::new`], polling `watch` over the actions: `Ok(Err(hit))`
    /// when a limit (or a cancel) is seen first.
    pub fn new_watched(
        task: &'t Task,
        watch: &Watch,
    ) -> Result<Result<SnapTable<'t>, LimitHit>, BadEventTime> {
        let derived_deps = derived_dependencies(task);
        let mut table = SnapTable {
            task,
            start: Vec::with_capacity(task.actions.len()),
            end: Vec::with_capacity(task.actions.len()),
            duration_use: Vec::with_capacity(task.actions.len()),
            events: Vec::with_capacity(task.timeline.len()),
            fact_events: vec![Vec::new(); task.facts.len()],
            var_events: vec![Vec::new(); task.vars.len()],
            derived_deps,
        };
        let mut mentions = super::interference::MentionCursor::new(&task.mentions);
        for a in &task.actions {
            if watch.tick() || (is_heavy(a) && watch.poll().is_some()) {
                watch.discard(table);
                return Ok(Err(watch.hit().unwrap_or(LimitHit::Time)));
            }
            let mut start = SnapTouch::default();
            start.reads.condition(&a.start_cond);
            start.reads.effect_reads(&a.start_eff);
            start.writes.effect_writes(&a.start_eff);
            for e in a.duration.min.iter().chain(&a.duration.max) {
                start.reads.expr(e);
            }
            let mut end = SnapTouch::default();
            if a.durative {
                start.post_reads.condition(&a.inv);
                end.reads.condition(&a.end_cond);
                end.reads.condition(&a.inv);
                end.reads.effect_reads(&a.end_eff);
                end.writes.effect_writes(&a.end_eff);
            }
            if let Some(m) = mentions.next_for(table.start.len()) {
                super::interference::add_mentions(&mut start, &mut end, m);
            }
            table.finish(&mut start);
            table.finish(&mut end);
            table.start.push(start);
            table.end.push(end);
            table.duration_use.push(duration_use(task, a));
        }
        for (k, ev) in task.timeline.iter().enumerate() {
            let time = to_ticks(ev.time).ok_or(BadEventTime(ev.time))?;
            let mut touch = SnapTouch::default();
            touch.reads.effect_reads(&ev.effects);
            touch.writes.effect_writes(&ev.effects);
            table.finish(&mut touch);
            for f in touch.reads.facts.iter().chain(&touch.writes.facts) {
                if let Some(list) = table.fact_events.get_mut(f.index()) {
                    if list.last() != Some(&(k as u32)) {
                        list.push(k as u32);
                    }
                }
            }
            for v in touch.reads.vars.iter().chain(&touch.writes.vars) {
                if let Some(list) = table.var_events.get_mut(v.index()) {
                    if list.last() != Some(&(k as u32)) {
                        list.push(k as u32);
                    }
                }
            }
            table.events.push(EventInfo { time, touch });
        }
        Ok(Ok(table))
    }

    /// Replaces derived facts by their dependencies and normalises.
    fn finish(&self, t: &mut SnapTouch) {
        for touch in [&mut t.reads, &mut t.post_reads, &mut t.writes] {
            self.expand(touch);
        }
    }

    /// Replaces derived facts in `touch` by the basic facts and variables they depend on.
    pub fn expand(&self, touch: &mut Touch) {
        let mut extra = Touch::default();
        touch
            .facts
            .retain(|f| match self.derived_deps.get(f.index()) {
                Some(Some(deps)) => {
                    extra.facts.extend(&deps.facts);
                    extra.vars.extend(&deps.vars);
                    false
                }
                _ => true,
            });
        touch.facts.extend(extra.facts);
        touch.vars.extend(extra.vars);
        touch.normalise();
    }

    /// The action's snap touch for `end`-ness.
    pub fn snap(&self, action: ActionId, end: bool) -> Option<&SnapTouch> {
        if end {
            self.end.get(action.index())
        } else {
            self.start.get(action.index())
        }
    }
}

/// An action with complex conditions (compiled PDDL3 monitors: kilobytes of
/// formula each) costs as much to walk as thousands of plain ones: the
/// set-up loops read the clock for each of them, not every
/// [`Watch::EVERY`] actions.
pub(crate) fn is_heavy(a: &crate::task::GroundAction) -> bool {
    !(a.start_cond.complex.is_empty() && a.end_cond.complex.is_empty() && a.inv.complex.is_empty())
}

fn duration_use(task: &Task, a: &crate::task::GroundAction) -> DurationUse {
    if !a.durative {
        return DurationUse::default();
    }
    let fixed = effects_use_duration(&a.start_eff)
        || effects_use_duration(&a.end_eff)
        || condition_uses_duration(&a.start_cond)
        || condition_uses_duration(&a.end_cond)
        || condition_uses_duration(&a.inv);
    let mut gain = 0.0;
    if let Some(m) = &task.metric {
        for e in [&a.start_eff, &a.end_eff] {
            gain += metric_gain(&m.expr.terms, e);
        }
        if m.direction == Optimization::Minimize {
            gain = -gain;
        }
    }
    DurationUse {
        fixed,
        prefer_max: fixed && gain > 0.0,
    }
}

/// d(metric expression)/d(duration) through `increase`/`decrease` effects.
fn metric_gain(metric_terms: &[(crate::task::VarId, f64)], e: &Effects) -> f64 {
    let mut g = 0.0;
    for n in &e.num {
        let Some(&(_, coef)) = metric_terms.iter().find(|(v, _)| *v == n.var) else {
            continue;
        };
        match n.op {
            AssignOp::Increase => g += coef * n.expr.duration,
            AssignOp::Decrease => g -= coef * n.expr.duration,
            _ => {}
        }
    }
    g
}

/// For every derived fact, the basic facts and variables its rules read,
/// through other derived facts transitively.
fn derived_dependencies(task: &Task) -> Vec<Option<Touch>> {
    let n = task.facts.len();
    let mut direct: Vec<Option<Touch>> = vec![None; n];
    for ax in task.axiom_strata.iter().flatten() {
        let Some(slot) = direct.get_mut(ax.head.index()) else {
            continue;
        };
        let mut body = Touch::default();
        body.condition(&ax.body);
        let entry = slot.get_or_insert_with(Touch::default);
        entry.facts.extend(body.facts);
        entry.vars.extend(body.vars);
    }
    for t in direct.iter_mut().flatten() {
        t.normalise();
    }
    let mut result: Vec<Option<Touch>> = vec![None; n];
    for d in 0..n {
        if direct[d].is_none() {
            continue;
        }
        let mut seen = vec![false; n];
        let mut stack = vec![d];
        seen[d] = true;
        let mut acc = Touch::default();
        while let Some(x) = stack.pop() {
            let Some(t) = &direct[x] else { continue };
            acc.vars.extend(&t.vars);
            for f in &t.facts {
                let i = f.index();
                if i >= n {
                    continue;
                }
                if direct[i].is_some() {
                    if !seen[i] {
                        seen[i] = true;
                        stack.push(i);
                    }
                } else {
                    acc.facts.push(*f);
                }
            }
        }
        acc.normalise();
        result[d] = Some(acc);
    }
    result
}

/// Condition touch for callers outside the table (goal, axioms).
pub fn condition_touch(c: &Condition) -> Touch {
    let mut t = Touch::default();
    t.condition(c);
    t.normalise();
    t
}
