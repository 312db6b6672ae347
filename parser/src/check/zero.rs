//! Durative actions whose duration is fixed to 0 (`(= ?duration 0)`, common
//! for sources and sinks of scheduling encodings). Their start and end fall
//! in one happening: both read the state before it, and their effects are
//! applied together. Such an action works when its two ends are independent
//! (VAL accepts it), and never works when its end reads an atom its start
//! changes (the end sees the old value, and VAL reports a mutex) or its start
//! and end change an atom in opposite directions (a mutex). Those cases are
//! reported here (`W0211`), with the atom.

use super::codes;
use crate::ast::{
    Atom, CompOp, DurEffect, DurEffectKind, DurGd, DurGdKind, DurationConstraint, DurationKind,
    DurativeAction, Effect, EffectKind, Gd, GdKind, NumExprKind, Term, TimeSpec,
};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::Span;

/// The span of a `(= ?duration 0)` constraint, if the action has one.
fn zero_duration(c: &DurationConstraint) -> Option<Span> {
    match &c.kind {
        DurationKind::Simple(CompOp::Eq, e) => match e.kind {
            NumExprKind::Number(v) if v.abs() == 0.0 => Some(c.span),
            _ => None,
        },
        DurationKind::And(v) => v.iter().find_map(zero_duration),
        _ => None,
    }
}

/// An atom as written, for comparing lifted atoms: predicate and argument names.
fn key(a: &Atom) -> Option<(crate::Symbol, Vec<crate::Symbol>)> {
    let mut args = Vec::with_capacity(a.args.len());
    for t in &a.args {
        match t {
            Term::Var(n) | Term::Const(n) => args.push(n.sym),
            Term::Function(_) => return None,
        }
    }
    Some((a.pred.sym, args))
}

fn gd_atoms<'a>(g: &'a Gd, out: &mut Vec<&'a Atom>) {
    match &g.kind {
        GdKind::And(v) | GdKind::Or(v) => v.iter().for_each(|x| gd_atoms(x, out)),
        GdKind::Not(x) | GdKind::Preference(_, x) => gd_atoms(x, out),
        GdKind::Imply(a, b) => {
            gd_atoms(a, out);
            gd_atoms(b, out);
        }
        GdKind::Exists(_, x) | GdKind::Forall(_, x) => gd_atoms(x, out),
        GdKind::Atom(a) => out.push(a),
        GdKind::Equality(..) | GdKind::Compare(..) => {}
    }
}

fn end_condition_atoms<'a>(g: &'a DurGd, out: &mut Vec<&'a Atom>) {
    match &g.kind {
        DurGdKind::And(v) => v.iter().for_each(|x| end_condition_atoms(x, out)),
        DurGdKind::At(TimeSpec::End, x) => gd_atoms(x, out),
        DurGdKind::Forall(_, x) | DurGdKind::Preference(_, x) => end_condition_atoms(x, out),
        DurGdKind::At(TimeSpec::Start, _) | DurGdKind::OverAll(_) => {}
    }
}

/// (atom, added) of an instantaneous effect.
fn effect_atoms<'a>(e: &'a Effect, out: &mut Vec<(&'a Atom, bool)>) {
    match &e.kind {
        EffectKind::And(v) => v.iter().for_each(|x| effect_atoms(x, out)),
        EffectKind::Forall(_, x) | EffectKind::When(_, x) => effect_atoms(x, out),
        EffectKind::Add(a) => out.push((a, true)),
        EffectKind::Del(a) => out.push((a, false)),
        EffectKind::Assign(..) | EffectKind::AssignObject(..) => {}
    }
}

fn timed_effect_atoms<'a>(e: &'a DurEffect, at: TimeSpec, out: &mut Vec<(&'a Atom, bool)>) {
    match &e.kind {
        DurEffectKind::And(v) => v.iter().for_each(|x| timed_effect_atoms(x, at, out)),
        DurEffectKind::At(t, x) if *t == at => effect_atoms(x, out),
        DurEffectKind::Forall(_, x) | DurEffectKind::When(_, x) => timed_effect_atoms(x, at, out),
        DurEffectKind::At(..) | DurEffectKind::Continuous(..) => {}
    }
}

fn show(a: &Atom) -> String {
    let mut s = format!("({}", a.pred.orig);
    for t in &a.args {
        if let Term::Var(n) | Term::Const(n) = t {
            s.push_str(if matches!(t, Term::Var(_)) { " ?" } else { " " });
            s.push_str(n.orig.as_str());
        }
    }
    s.push(')');
    s
}

/// Warns about a zero-duration action whose start and end interfere.
pub fn check(a: &DurativeAction, diags: &mut Diagnostics) {
    let Some(span) = zero_duration(&a.duration) else {
        return;
    };
    let mut start_effects = Vec::new();
    let mut end_effects = Vec::new();
    if let Some(e) = &a.effect {
        timed_effect_atoms(e, TimeSpec::Start, &mut start_effects);
        timed_effect_atoms(e, TimeSpec::End, &mut end_effects);
    }
    let mut end_reads = Vec::new();
    if let Some(c) = &a.condition {
        end_condition_atoms(c, &mut end_reads);
    }
    let mut found: Option<(String, Span)> = None;
    'search: for &(s, added) in &start_effects {
        let Some(k) = key(s) else { continue };
        for r in &end_reads {
            if key(r).as_ref() == Some(&k) {
                let verb = if added { "adds" } else { "deletes" };
                found = Some((
                    format!(
                        "its start {verb} {}, which its end condition reads",
                        show(s)
                    ),
                    r.span,
                ));
                break 'search;
            }
        }
        for &(e, end_added) in &end_effects {
            if end_added != added && key(e).as_ref() == Some(&k) {
                let (sv, ev) = if added {
                    ("adds", "deletes")
                } else {
                    ("deletes", "adds")
                };
                found = Some((
                    format!("its start {sv} {} and its end {ev} it", show(s)),
                    e.span,
                ));
                break 'search;
            }
        }
    }
    let Some((why, at)) = found else { return };
    diags.push(
        Diagnostic::warning(
            codes::ZERO_DURATION,
            format!(
                "durative action `{}` has duration 0 and {why}: no plan can use it",
                a.name.orig
            ),
        )
        .at(span, "duration fixed to 0")
        .also(at, "here")
        .note(
            "with duration 0 the start and end are one happening: both read the state before it, \
             and a start that changes what the end reads or writes is a mutex (VAL rejects it too)",
        )
        .help("give the action a positive duration"),
    );
}
