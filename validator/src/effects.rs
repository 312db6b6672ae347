//! Collecting the effects of one event from the state before its happening
//! (conditions of `when` and right-hand sides are read there), and applying
//! a happening's collected effects: deletes, then adds, then numeric updates.

use crate::eval::{Env, Eval, EvalError};
use crate::state::State;
use crate::world::{AtomId, FluentId};
use pddl::ast::{AssignOp, Effect, EffectKind};

/// A numeric update with its right-hand side already evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumUpdate {
    pub fluent: FluentId,
    pub op: AssignOp,
    pub value: f64,
}

/// The effects of one event.
#[derive(Clone, Debug, Default)]
pub struct EffBuf {
    pub adds: Vec<AtomId>,
    pub dels: Vec<AtomId>,
    pub nums: Vec<NumUpdate>,
}

impl EffBuf {
    pub fn clear(&mut self) {
        self.adds.clear();
        self.dels.clear();
        self.nums.clear();
    }
}

/// Collects the effects of `e` under `env` into `out`.
pub fn collect(
    ev: &mut Eval<'_, '_>,
    e: &Effect,
    env: &mut Env,
    out: &mut EffBuf,
) -> Result<(), EvalError> {
    match &e.kind {
        EffectKind::And(es) => {
            for x in es {
                collect(ev, x, env, out)?;
            }
        }
        EffectKind::Forall(vars, body) => {
            ev.for_each_binding(vars, env, &mut |ev, env| {
                collect(ev, body, env, out)?;
                Ok(true)
            })?;
        }
        EffectKind::When(cond, body) => {
            if ev.gd(cond, env)? {
                collect(ev, body, env, out)?;
            }
        }
        EffectKind::Add(a) => {
            let id = ev.atom_id(a.pred.sym, &a.args, env)?;
            out.adds.push(id);
        }
        EffectKind::Del(a) => {
            let id = ev.atom_id(a.pred.sym, &a.args, env)?;
            out.dels.push(id);
        }
        EffectKind::Assign(op, f, rhs) => {
            let fluent = ev.fluent_id(f, env)?;
            let value = ev.num(rhs, env)?;
            out.nums.push(NumUpdate {
                fluent,
                op: *op,
                value,
            });
        }
        EffectKind::AssignObject(f, _) => {
            return Err(EvalError::Unsupported(format!(
                "object-fluent assignment to ({} ...)",
                f.func
            )))
        }
    }
    Ok(())
}

/// The new value of a fluent under one update. A relative update of a
/// fluent without a value starts from 0, as in VAL (its state is a map whose
/// missing entries read as 0 when updated); reading such a fluent anywhere
/// else is still an error.
pub fn updated(old: Option<f64>, u: &NumUpdate) -> f64 {
    let o = old.unwrap_or(0.0);
    match u.op {
        AssignOp::Assign => u.value,
        AssignOp::Increase => o + u.value,
        AssignOp::Decrease => o - u.value,
        AssignOp::ScaleUp => o * u.value,
        AssignOp::ScaleDown => o / u.value,
    }
}

/// Applies deletes, then adds (so an action that deletes and adds the same
/// atom leaves it true), then numeric updates in order.
pub fn apply_props(state: &mut State, bufs: &[&EffBuf]) {
    for b in bufs {
        for &d in &b.dels {
            state.set(d, false);
        }
    }
    for b in bufs {
        for &a in &b.adds {
            state.set(a, true);
        }
    }
}
