//! Why a condition has the wrong truth value: the ground literals and
//! comparisons responsible, found by walking the formula in the failing state.

use crate::eval::{Env, Eval, EvalError, Reads};
use crate::fmt;
use crate::world::{AtomId, FluentId};
use pddl::ast::{Gd, GdKind};

/// Most culprits listed for one failure.
pub const MAX_CULPRITS: usize = 6;

/// One reason a condition failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Culprit {
    /// The atom should be `wanted` but is not.
    Atom { id: AtomId, wanted: bool },
    /// A numeric comparison with the wrong value; the fluents it read.
    Compare {
        text: String,
        fluents: Vec<(FluentId, Option<f64>)>,
    },
    /// Anything else (equality, empty existential, ...), as text.
    Other(String),
}

/// Collects the culprits of `g` not having truth value `want`.
pub fn culprits(
    ev: &mut Eval<'_, '_>,
    g: &Gd,
    env: &Env,
    want: bool,
    out: &mut Vec<Culprit>,
) -> Result<(), EvalError> {
    if out.len() >= MAX_CULPRITS {
        return Ok(());
    }
    match (&g.kind, want) {
        (GdKind::And(xs), true) | (GdKind::Or(xs), false) => {
            for x in xs {
                if ev.gd(x, env)? != want {
                    culprits(ev, x, env, want, out)?;
                }
            }
        }
        (GdKind::Or(xs), true) | (GdKind::And(xs), false) => {
            for x in xs {
                culprits(ev, x, env, want, out)?;
            }
        }
        (GdKind::Not(x), _) => culprits(ev, x, env, !want, out)?,
        (GdKind::Imply(a, b), true) => {
            // a holds and b fails.
            culprits(ev, b, env, true, out)?;
            let _ = a;
        }
        (GdKind::Imply(a, b), false) => {
            if ev.gd(a, env)? {
                culprits(ev, b, env, false, out)?;
            } else {
                culprits(ev, a, env, true, out)?;
            }
        }
        (GdKind::Forall(vars, body), true) | (GdKind::Exists(vars, body), false) => {
            let mut e = env.clone();
            let mut found: Option<Env> = None;
            ev.for_each_binding(vars, &mut e, &mut |ev, e| {
                if ev.gd(body, e)? != want {
                    found = Some(e.clone());
                    return Ok(false);
                }
                Ok(true)
            })?;
            if let Some(e) = found {
                culprits(ev, body, &e, want, out)?;
            }
        }
        (GdKind::Exists(_, _), true) | (GdKind::Forall(_, _), false) => {
            let text = fmt::gd(ev.w, g, env);
            out.push(Culprit::Other(if want {
                format!("no binding satisfies {text}")
            } else {
                format!("every binding satisfies {text}")
            }));
        }
        (GdKind::Atom(a), _) => {
            let id = ev.atom_id(a.pred.sym, &a.args, env)?;
            if ev.w.is_derived(a.pred.sym) {
                out.push(Culprit::Other(format!(
                    "derived {} is {}",
                    ev.w.atom_text(id),
                    if want { "false" } else { "true" }
                )));
                // Explain through the first rule whose parameters fit.
                let args: Vec<crate::world::ObjId> = ev.w.atoms.key(id.0)[1..]
                    .iter()
                    .map(|&o| crate::world::ObjId(o))
                    .collect();
                let rules = ev.w.derived.get(&a.pred.sym).cloned().unwrap_or_default();
                if let Some((r, env2)) = rules
                    .iter()
                    .find_map(|r| ev.rule_env(r, &args).map(|env| (r, env)))
                {
                    if ev.depth_left() {
                        culprits(ev, &r.body, &env2, want, out)?;
                    }
                }
            } else {
                out.push(Culprit::Atom { id, wanted: want });
            }
        }
        (GdKind::Equality(_, _), _) => {
            let text = fmt::gd(ev.w, g, env);
            out.push(Culprit::Other(format!(
                "{text} is {}",
                if want { "false" } else { "true" }
            )));
        }
        (GdKind::Compare(_, _, _), _) => {
            let mut reads = Reads::default();
            {
                let mut sub = Eval::new(ev.w, ev.state, ev.cache, ev.extra).with_reads(&mut reads);
                let _ = sub.gd(g, env);
            }
            let mut fluents: Vec<(FluentId, Option<f64>)> = Vec::new();
            for f in reads.fluents {
                if !fluents.iter().any(|(g, _)| *g == f) {
                    fluents.push((f, ev.state.value(f)));
                }
            }
            out.push(Culprit::Compare {
                text: fmt::gd(ev.w, g, env),
                fluents,
            });
        }
        (GdKind::Preference(_, _), _) => {}
    }
    Ok(())
}
