//! From plan steps and timed initial literals/fluents to happenings.
//!
//! Each instantaneous step is one event; each durative step is a start event
//! at `t` and an end event at `t + d`; each TIL/TIF is a timed event. Events
//! are sorted by time (stable: file order breaks ties) and grouped as VAL
//! does: a happening starts at the earliest pending event time `t0` and takes
//! every event with time `<= t0 + ε/10`. The happening's time is `t0`.

use crate::error::ValidateError;
use crate::report::{Failure, FailureKind, StepInfo, TimedInfo};
use crate::world::{ObjId, Schema, World};
use pddl::ast::{FluentTerm, InitKind, Plan, Term};

/// A plan step resolved against the domain.
#[derive(Clone, Debug)]
pub struct Step<'a> {
    pub schema: Schema<'a>,
    pub args: Vec<ObjId>,
    pub time: f64,
    pub duration: Option<f64>,
    pub info: StepInfo,
}

/// A timed initial literal or fluent.
#[derive(Clone, Debug)]
pub enum Timed<'a> {
    Add(&'a pddl::ast::Atom),
    Del(&'a pddl::ast::Atom),
    Num(&'a FluentTerm, f64),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    Instant,
    Start,
    End,
    Timed,
    /// A PDDL+ event that fired (`index` into the ground events).
    Natural,
}

/// One event; `index` is a step index (0-based) or, for `Timed`, a timed index.
#[derive(Clone, Copy, Debug)]
pub struct Event {
    pub time: f64,
    pub kind: EventKind,
    pub index: usize,
}

/// Events grouped by time: `events` indexes the list of all events in
/// time order ([`group`]'s second result), one allocation for the plan
/// instead of one per happening.
#[derive(Clone, Debug)]
pub struct Happening {
    pub time: f64,
    pub events: std::ops::Range<usize>,
}

/// Resolves plan steps: action names, arities, object names and types.
/// A bad step is a plan failure (the plan is invalid), not an error.
pub fn resolve_steps<'a>(w: &World<'a>, plan: &Plan) -> Result<Vec<Step<'a>>, Failure> {
    let mut steps = Vec::with_capacity(plan.steps.len());
    let mut default_time = 1.0;
    for (i, ps) in plan.steps.iter().enumerate() {
        let number = i + 1;
        let text = {
            // Sized up front: one allocation per step (kept in the report).
            let len = 2
                + ps.action.orig.as_str().len()
                + ps.args
                    .iter()
                    .map(|a| 1 + a.orig.as_str().len())
                    .sum::<usize>();
            let mut s = String::with_capacity(len);
            s.push('(');
            s.push_str(ps.action.orig.as_str());
            for a in &ps.args {
                s.push(' ');
                s.push_str(a.orig.as_str());
            }
            s.push(')');
            s
        };
        let fail = |kind, message: String, details: Vec<String>| Failure {
            kind,
            time: ps.time,
            steps: vec![number],
            message,
            details,
            advice: Vec::new(),
        };
        let Some(schema) = w.schema(ps.action.sym) else {
            return Err(fail(
                FailureKind::UnknownAction,
                format!(
                    "step {number} {text}: the domain has no action `{}`",
                    ps.action
                ),
                vec![],
            ));
        };
        let params = schema.params();
        if params.len() != ps.args.len() {
            return Err(fail(
                FailureKind::WrongArity,
                format!(
                    "step {number} {text}: `{}` takes {} argument(s), the plan gives {}",
                    ps.action,
                    params.len(),
                    ps.args.len()
                ),
                vec![],
            ));
        }
        let mut args = Vec::with_capacity(params.len());
        for (p, a) in params.iter().zip(&ps.args) {
            let Some(o) = w.object(a.sym) else {
                return Err(fail(
                    FailureKind::UnknownObject,
                    format!("step {number} {text}: unknown object `{a}`"),
                    vec![],
                ));
            };
            if !w.has_type(o, &p.ty) {
                let want = match &p.ty {
                    Some(pddl::ast::TypeRef::Single(n)) => n.to_string(),
                    Some(pddl::ast::TypeRef::Either(ns, _)) => format!(
                        "(either {})",
                        ns.iter()
                            .map(|n| n.to_string())
                            .collect::<Vec<_>>()
                            .join(" ")
                    ),
                    None => "object".into(),
                };
                return Err(fail(
                    FailureKind::WrongType,
                    format!(
                        "step {number} {text}: `{a}` is not of type `{want}` (parameter ?{})",
                        p.name
                    ),
                    vec![],
                ));
            }
            args.push(o);
        }
        let time = match ps.time {
            Some(t) => t,
            None => {
                let t = default_time;
                default_time += 1.0;
                t
            }
        };
        let duration = match schema {
            Schema::Durative(_) => match ps.duration {
                Some(d) => Some(d),
                None => {
                    return Err(fail(
                        FailureKind::MissingDuration,
                        format!("step {number} {text}: durative action without a [duration]"),
                        vec![],
                    ))
                }
            },
            Schema::Instant(_) => None,
        };
        steps.push(Step {
            schema,
            args,
            time,
            duration,
            info: StepInfo {
                number,
                time,
                action: text,
                duration,
                span: ps.span,
            },
        });
    }
    Ok(steps)
}

/// The timed elements with their times, and their descriptions for the report.
pub type TimedList<'a> = (Vec<(f64, Timed<'a>)>, Vec<TimedInfo>);

/// Timed initial literals and fluents of the problem, in file order.
pub fn timed_elements<'a>(w: &World<'a>) -> Result<TimedList<'a>, ValidateError> {
    let mut out = Vec::new();
    let mut info = Vec::new();
    for e in &w.problem.init {
        if let InitKind::At(t, inner) = &e.kind {
            let (timed, text, kind) = match &inner.kind {
                InitKind::Atom(a) => (Timed::Add(a), atom_text(&a.pred, &a.args), "til"),
                InitKind::NotAtom(a) => (
                    Timed::Del(a),
                    format!("(not {})", atom_text(&a.pred, &a.args)),
                    "til",
                ),
                InitKind::NumAssign(f, v) => (
                    Timed::Num(f, *v),
                    format!(
                        "(= {} {})",
                        atom_text(&f.func, &f.args),
                        crate::text::num(*v)
                    ),
                    "tif",
                ),
                InitKind::ObjAssign(f, _) => {
                    return Err(ValidateError::unsupported(format!(
                        "timed object-fluent assignment to ({} ...)",
                        f.func
                    )))
                }
                InitKind::At(_, _) => {
                    return Err(ValidateError::input("nested (at t (at t' ...)) in :init"))
                }
            };
            out.push((*t, timed));
            info.push(TimedInfo {
                time: *t,
                text,
                kind,
            });
        }
    }
    Ok((out, info))
}

fn atom_text(head: &pddl::ast::Name, args: &[Term]) -> String {
    let mut s = format!("({}", head.orig);
    for a in args {
        s.push(' ');
        match a {
            Term::Var(n) => {
                s.push('?');
                s.push_str(n.orig.as_str())
            }
            Term::Const(n) => s.push_str(n.orig.as_str()),
            Term::Function(f) => s.push_str(&atom_text(&f.func, &f.args)),
        }
    }
    s.push(')');
    s
}

/// Sorts events by time and groups them into happenings (ε/10 window).
pub fn group(mut events: Vec<Event>, tolerance: f64) -> (Vec<Happening>, Vec<Event>) {
    events.sort_by(|a, b| a.time.total_cmp(&b.time));
    let mut out: Vec<Happening> = Vec::new();
    let mut i = 0;
    while i < events.len() {
        let t0 = events[i].time;
        let mut j = i;
        while j < events.len() && events[j].time <= t0 + tolerance / 10.0 {
            j += 1;
        }
        out.push(Happening {
            time: t0,
            events: i..j,
        });
        i = j;
    }
    (out, events)
}

/// Builds all events of the plan and the timed elements.
pub fn events(steps: &[Step<'_>], timed: &[(f64, Timed<'_>)]) -> Vec<Event> {
    let mut ev = Vec::with_capacity(steps.len() * 2 + timed.len());
    for (i, s) in steps.iter().enumerate() {
        match s.duration {
            None => ev.push(Event {
                time: s.time,
                kind: EventKind::Instant,
                index: i,
            }),
            Some(d) => {
                ev.push(Event {
                    time: s.time,
                    kind: EventKind::Start,
                    index: i,
                });
                ev.push(Event {
                    time: s.time + d,
                    kind: EventKind::End,
                    index: i,
                });
            }
        }
    }
    for (i, (t, _)) in timed.iter().enumerate() {
        ev.push(Event {
            time: *t,
            kind: EventKind::Timed,
            index: i,
        });
    }
    ev
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(t: f64) -> Event {
        Event {
            time: t,
            kind: EventKind::Instant,
            index: 0,
        }
    }

    #[test]
    fn grouping_follows_vals_tenth_of_tolerance_window() {
        // VAL -t 0.001: gaps of 0.0002 and more separate, 0.0001 and 0 merge.
        for (gap, separate) in [
            (0.0009, true),
            (0.0005, true),
            (0.0002, true),
            (0.0001, false),
            (0.0, false),
        ] {
            let base = 41.8308;
            let (hs, _) = group(vec![ev(base), ev(base + gap)], 0.001);
            assert_eq!(hs.len() == 2, separate, "gap {gap}");
        }
        // The window is anchored at the first event of the group.
        let (hs, all) = group(vec![ev(1.0), ev(1.00008), ev(1.00016)], 0.001);
        assert_eq!(hs.len(), 2);
        assert_eq!(hs[0].events.len(), 2);
        assert_eq!(hs[1].events, 2..3);
        assert_eq!(all.len(), 3);
    }
}
