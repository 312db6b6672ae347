//! PDDL3 preferences: every violated instance counts one for
//! `(is-violated name)` (goal preferences once at the end, precondition
//! preferences each time their action is applied, as VAL counts them).

use crate::eval::{Env, Eval};
use crate::exec::{eval_stop, Exec, R};
use crate::split::CondPart;
use pddl::ast::{Gd, GdKind};
use pddl::Symbol;

fn anonymous() -> Symbol {
    Symbol::intern("anonymous")
}

/// Counts violated preferences found (under `and`/`forall`) in `g`.
pub fn count_in_gd(ex: &mut Exec<'_, '_>, g: &Gd, env: &Env, t: f64, step: usize) -> R<()> {
    let mut found: Vec<(Symbol, u32)> = Vec::new();
    {
        let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
        let mut e = env.clone();
        walk(&mut ev, g, &mut e, &mut found)
            .map_err(|err| eval_stop(err, Some(t), vec![step + 1], "evaluating a preference"))?;
    }
    for (name, n) in found {
        *ex.pref_violations.entry(name).or_insert(0.0) += f64::from(n);
    }
    Ok(())
}

fn walk(
    ev: &mut Eval<'_, '_>,
    g: &Gd,
    env: &mut Env,
    found: &mut Vec<(Symbol, u32)>,
) -> Result<(), crate::eval::EvalError> {
    match &g.kind {
        GdKind::And(xs) => {
            for x in xs {
                walk(ev, x, env, found)?;
            }
        }
        GdKind::Forall(vars, body) if contains_pref(body) => {
            ev.for_each_binding(vars, env, &mut |ev, env| {
                walk(ev, body, env, found)?;
                Ok(true)
            })?;
        }
        GdKind::Preference(name, body) => {
            let name = name.map(|n| n.sym).unwrap_or_else(anonymous);
            let ok = ev.gd(body, env)?;
            match found.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => *c += u32::from(!ok),
                None => found.push((name, u32::from(!ok))),
            }
        }
        _ => {}
    }
    Ok(())
}

/// Whether a condition holds a preference (under `and`/`forall`).
pub fn contains_pref(g: &Gd) -> bool {
    match &g.kind {
        GdKind::And(xs) => xs.iter().any(contains_pref),
        GdKind::Forall(_, b) => contains_pref(b),
        GdKind::Preference(_, _) => true,
        _ => false,
    }
}

/// Counts a durative-condition preference (each violated binding counts one).
pub fn count_part(
    ex: &mut Exec<'_, '_>,
    name: Option<Symbol>,
    p: &CondPart<'_>,
    env: &Env,
    t: f64,
    step: usize,
) -> R<()> {
    let mut violated = 0u32;
    {
        let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
        let mut e = env.clone();
        ev.for_each_binding(&p.vars, &mut e, &mut |ev, e| {
            if !ev.gd(p.gd, e)? {
                violated += 1;
            }
            Ok(true)
        })
        .map_err(|err| eval_stop(err, Some(t), vec![step + 1], "evaluating a preference"))?;
    }
    *ex.pref_violations
        .entry(name.unwrap_or_else(anonymous))
        .or_insert(0.0) += f64::from(violated);
    Ok(())
}

/// Goal preferences, counted in the final state.
pub fn count_goal(ex: &mut Exec<'_, '_>, g: &Gd) -> R<()> {
    count_in_gd(ex, g, &Env::default(), ex.prev_time, usize::MAX - 1)
}
