//! Details and repair advice for a failed condition: the values involved,
//! what last changed them, and which step could be moved to fix the plan.

use crate::eval::{Env, Eval};
use crate::exec::Exec;
use crate::explain::Culprit;
use crate::happening::{Event, EventKind, Timed};
use crate::report::FailureKind;
use crate::text::{num, time};
use crate::world::{AtomId, Schema};
use pddl::ast::{Effect, EffectKind};

/// Atoms an event adds (`add = true`) or deletes unconditionally.
fn simple_effects(ex: &mut Exec<'_, '_>, e: &Event, add: bool) -> Vec<AtomId> {
    let mut out = Vec::new();
    let mut effs: Vec<&Effect> = Vec::new();
    match e.kind {
        EventKind::Natural => return out,
        EventKind::Timed => {
            let env = Env::default();
            let Some((_, timed)) = ex.timed.get(e.index) else {
                return out;
            };
            let a = match (timed, add) {
                (Timed::Add(a), true) | (Timed::Del(a), false) => *a,
                _ => return out,
            };
            let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
            if let Ok(id) = ev.atom_id(a.pred.sym, &a.args, &env) {
                out.push(id);
            }
            return out;
        }
        EventKind::Instant => {
            if let Some(Schema::Instant(a)) = ex.steps.get(e.index).map(|s| s.schema) {
                effs.extend(a.effect.as_ref());
            }
        }
        EventKind::Start | EventKind::End => {
            if let Some(Schema::Durative(a)) = ex.steps.get(e.index).map(|s| s.schema) {
                if let Some(split) = ex.splits.get(&a.name.sym) {
                    let parts = if e.kind == EventKind::Start {
                        &split.eff_start
                    } else {
                        &split.eff_end
                    };
                    effs.extend(
                        parts
                            .iter()
                            .filter(|p| {
                                p.vars.is_empty()
                                    && p.cond_start.is_empty()
                                    && p.cond_end.is_empty()
                            })
                            .map(|p| p.eff),
                    );
                }
            }
        }
    }
    let env = ex.step_env(e.index);
    let mut stack = effs;
    while let Some(eff) = stack.pop() {
        match &eff.kind {
            EffectKind::And(xs) => stack.extend(xs.iter()),
            EffectKind::Add(a) | EffectKind::Del(a)
                if matches!(eff.kind, EffectKind::Add(_)) == add =>
            {
                let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
                if let Ok(id) = ev.atom_id(a.pred.sym, &a.args, &env) {
                    out.push(id);
                }
            }
            _ => {}
        }
    }
    out
}

/// The first event at or after happening `from` (other than `skip`) that
/// makes atom `a` have truth value `want`.
fn achiever(
    ex: &mut Exec<'_, '_>,
    a: AtomId,
    want: bool,
    from: usize,
    skip: usize,
) -> Option<Event> {
    let first = ex
        .haps
        .get(from)
        .map_or(ex.hap_events.len(), |h| h.events.start);
    let events: Vec<Event> = ex.hap_events.get(first..).unwrap_or(&[]).to_vec();
    for e in events {
        if e.kind != EventKind::Timed && e.index == skip {
            continue;
        }
        if simple_effects(ex, &e, want).contains(&a) {
            return Some(e);
        }
    }
    None
}

/// Details (values, history) and advice for the culprits of a failure of step `step`.
pub fn for_culprits(
    ex: &mut Exec<'_, '_>,
    cs: &[Culprit],
    t: f64,
    step: usize,
    kind: FailureKind,
) -> (Vec<String>, Vec<String>) {
    let mut details = Vec::new();
    let mut advice = Vec::new();
    let tol = ex.opts.tolerance;
    let n = step + 1;
    for c in cs {
        match c {
            Culprit::Atom { id, wanted } => {
                let text = ex.w.atom_text(*id);
                let is = if *wanted { "false" } else { "true" };
                details.push(format!("{text} is {is}: {}", ex.atom_history(*id)));
                if kind == FailureKind::Goal {
                    let last = ex.atom_change.get(id.0 as usize).copied().flatten();
                    let makespan = ex.steps.iter().map(|s| s.info.end()).fold(0.0, f64::max);
                    if let Some(c) =
                        last.filter(|c| c.event.kind == EventKind::Timed && c.time > makespan)
                    {
                        advice.push(format!(
                            "{} changes {text} at {}, after the last step ends ({}): the goal is checked after every timed literal, so reach the goal in another way or keep the plan's effects from being undone",
                            ex.event_text(&c.event),
                            time(c.time),
                            time(makespan)
                        ));
                        continue;
                    }
                    match achiever(ex, *id, *wanted, 0, usize::MAX) {
                        Some(_) => advice.push(format!(
                            "{text} is made {} earlier but undone afterwards ({})",
                            if *wanted { "true" } else { "false" },
                            ex.atom_history(*id)
                        )),
                        None => advice.push(format!(
                            "no step makes {text} {}: add a step that {} it",
                            if *wanted { "true" } else { "false" },
                            if *wanted { "adds" } else { "deletes" }
                        )),
                    }
                    continue;
                }
                if kind == FailureKind::Invariant {
                    if let Some(c) = ex.atom_change.get(id.0 as usize).copied().flatten() {
                        if !matches!(c.event.kind, EventKind::Timed | EventKind::Natural)
                            && c.event.index != step
                        {
                            let end = ex.steps.get(step).map(|s| s.info.end()).unwrap_or(t);
                            advice.push(format!(
                                "{} must not run during step {n}: move it to {} or later (after step {n} ends at {}), or schedule step {n} to end before {}",
                                ex.event_text(&c.event),
                                time(end + tol),
                                time(end),
                                time(c.time)
                            ));
                        } else if c.event.kind == EventKind::Timed {
                            advice.push(format!(
                                "{} changes {text} at {} while step {n} runs: schedule step {n} to end by then",
                                ex.event_text(&c.event),
                                time(c.time)
                            ));
                        }
                    }
                }
                let cur = ex.current;
                if let Some(e) = achiever(ex, *id, *wanted, cur, step) {
                    let verb = if *wanted { "adds" } else { "deletes" };
                    let who = ex.event_text(&e);
                    let in_same = ex
                        .events_at(cur)
                        .iter()
                        .any(|x| x.kind == e.kind && x.index == e.index);
                    if kind == FailureKind::Invariant {
                        advice.push(format!(
                            "{who} {verb} {text} only at {}: start step {n} at {} or later so that its invariant holds throughout",
                            time(e.time),
                            time(e.time + tol)
                        ));
                        continue;
                    }
                    let own_time = ex
                        .events_at(cur)
                        .iter()
                        .find(|x| x.index == step && x.kind != EventKind::Timed)
                        .map(|x| x.time)
                        .unwrap_or(t);
                    let target = e.time + tol;
                    let shift = target - own_time;
                    let what = match ex
                        .events_at(cur)
                        .iter()
                        .find(|x| x.index == step && x.kind != EventKind::Timed)
                        .map(|x| x.kind)
                    {
                        Some(EventKind::End) => format!(
                            "end step {n} at {} or later (lengthen or delay it by at least {})",
                            time(target),
                            num(shift)
                        ),
                        _ => format!(
                            "advance step {n} by at least {} (start it at {} or later)",
                            num(shift),
                            time(target)
                        ),
                    };
                    if in_same {
                        let gap = own_time - e.time;
                        details.push(format!(
                            "{who} {verb} {text} at {}, {} before step {n}: with tolerance {} events within {} form one happening, so the change is not yet visible",
                            time(e.time),
                            num(gap.max(0.0)),
                            num(tol),
                            num(tol / 10.0)
                        ));
                        advice.push(what);
                        if gap > 0.0 {
                            advice.push(format!(
                                "or set the tolerance below {} (10 x the {} gap) to separate them",
                                num(gap * 10.0),
                                num(gap)
                            ));
                        }
                    } else {
                        details.push(format!("{who} {verb} {text} later, at {}", time(e.time)));
                        advice.push(what);
                    }
                }
            }
            Culprit::Compare { text, fluents } => {
                details.push(format!("{text} is false"));
                for (f, v) in fluents {
                    let ft = ex.w.fluent_text(*f);
                    match v {
                        Some(v) => {
                            details.push(format!("{ft} = {} ({})", num(*v), ex.fluent_history(*f)))
                        }
                        None => details.push(format!("{ft} is undefined")),
                    }
                    if let Some((tt, val)) = next_tif(ex, *f, t - tol / 10.0) {
                        let same = tt <= t + tol / 10.0;
                        details.push(format!(
                            "a timed initial fluent sets {ft} to {} at {}{}",
                            num(val),
                            time(tt),
                            if same { ", in this same happening: the new value is not visible to this step" } else { "" }
                        ));
                        if kind == FailureKind::Precondition {
                            advice.push(format!(
                                "if step {n} needs the new value, start it at {} or later",
                                time(tt + tol)
                            ));
                        }
                    }
                }
            }
            Culprit::Other(s) => details.push(s.clone()),
        }
    }
    (details, advice)
}

/// The first timed fluent update of `f` at or after `from`: `(time, value)`.
fn next_tif(ex: &mut Exec<'_, '_>, f: crate::world::FluentId, from: f64) -> Option<(f64, f64)> {
    let timed: Vec<(f64, &pddl::ast::FluentTerm, f64)> = ex
        .timed
        .iter()
        .filter_map(|(t, x)| match x {
            Timed::Num(ft, v) => Some((*t, *ft, *v)),
            _ => None,
        })
        .collect();
    let mut best: Option<(f64, f64)> = None;
    for (t, ft, v) in timed {
        if t < from {
            continue;
        }
        let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
        if ev.fluent_id(ft, &Env::default()).ok() == Some(f) && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, v));
        }
    }
    best
}
