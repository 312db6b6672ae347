//! What an action's conditions mention as written, for the planner's
//! interference check: grounding folds static atoms and cuts formulas short
//! (a disjunction with a true disjunct, an implication whose antecedent is
//! statically false, a quantifier instance that is statically true), and the
//! fluent atoms inside the parts it dropped disappear from the ground
//! condition. PDDL 2.1's no-moving-targets rule, as VAL checks it, counts
//! every literal of the formula as read whatever its value, so these atoms
//! must still order the steps that change them.

use super::{Inst, MAX_EXPANSION};
use crate::ground::lifted::{LCond, LEffect, LNum, PredKind, Schema};
use crate::ground::types::ObjId;
use crate::ground::GroundError;
use crate::task::{FactId, Mentioned, VarId};

/// True when grounding `c` may drop fluent atoms it mentions (it has a
/// disjunction or a quantifier somewhere; a plain conjunction drops nothing
/// without making the whole action impossible).
fn may_drop(c: &LCond) -> bool {
    match c {
        LCond::Or(_) | LCond::Forall(..) | LCond::Exists(..) => true,
        LCond::And(parts) => parts.iter().any(may_drop),
        _ => false,
    }
}

/// True when some condition of the schema (conditional-effect conditions
/// included) may lose mentioned atoms in grounding.
pub fn schema_needs_mentions(s: &Schema) -> bool {
    let effects = |groups: &[LEffect]| groups.iter().any(|g| may_drop(&g.cond));
    may_drop(&s.start)
        || may_drop(&s.inv)
        || may_drop(&s.end)
        || effects(&s.start_eff)
        || effects(&s.end_eff)
}

impl Inst<'_> {
    /// Adds every fluent or derived atom and every non-static numeric fluent
    /// `c` mentions under binding `b` (all quantifier instances) to `out`.
    pub fn mentions(
        &mut self,
        c: &LCond,
        b: &mut Vec<ObjId>,
        out: &mut Mentioned,
    ) -> Result<(), GroundError> {
        match c {
            LCond::True | LCond::False | LCond::Eq { .. } => {}
            LCond::Lit { atom, .. } => {
                let kind = self.l.preds.get(atom.pred as usize).map(|p| p.kind);
                if kind != Some(PredKind::Static) {
                    out.facts.push(self.fact(atom, b));
                }
            }
            LCond::Cmp { lhs, rhs, .. } => {
                self.num_mentions(lhs, b, &mut out.vars);
                self.num_mentions(rhs, b, &mut out.vars);
            }
            LCond::And(parts) | LCond::Or(parts) => {
                for p in parts {
                    self.mentions(p, b, out)?;
                }
            }
            LCond::Forall(vars, body) | LCond::Exists(vars, body) => {
                let mut budget = MAX_EXPANSION;
                self.expand(vars, 0, b, &mut budget, &mut |me, b| {
                    me.mentions(body, b, out)?;
                    Ok(true)
                })?;
            }
        }
        Ok(())
    }

    /// The non-static numeric fluents of `e` under `b`.
    fn num_mentions(&mut self, e: &LNum, b: &[ObjId], out: &mut Vec<VarId>) {
        match e {
            LNum::Fluent(f) => {
                let is_static = self
                    .l
                    .funcs
                    .get(f.func as usize)
                    .is_some_and(|i| i.is_static);
                if !is_static {
                    out.extend(self.target(f, b));
                }
            }
            LNum::Op(_, args) => args.iter().for_each(|x| self.num_mentions(x, b, out)),
            LNum::Neg(x) => self.num_mentions(x, b, out),
            LNum::Const(_) | LNum::Duration | LNum::TotalTime => {}
        }
    }

    /// The mentions of the conditions of every instance of effect groups.
    pub fn effect_mentions(
        &mut self,
        groups: &[LEffect],
        b: &mut Vec<ObjId>,
        out: &mut Mentioned,
    ) -> Result<(), GroundError> {
        for g in groups {
            if !may_drop(&g.cond) {
                continue;
            }
            let mut budget = MAX_EXPANSION;
            self.expand(&g.vars, 0, b, &mut budget, &mut |me, b| {
                me.mentions(&g.cond, b, out)?;
                Ok(true)
            })?;
        }
        Ok(())
    }
}

/// Sorts and deduplicates.
pub fn normalise(m: &mut Mentioned) {
    m.facts.sort_unstable();
    m.facts.dedup();
    m.vars.sort_unstable();
    m.vars.dedup();
}

/// Keeps the unused-id sentinel out: facts and variables the finished task
/// dropped are never written, so they cannot interfere.
pub fn retain_ids(
    m: &mut Mentioned,
    fact: impl Fn(FactId) -> Option<FactId>,
    var: impl Fn(VarId) -> Option<VarId>,
) {
    m.facts = m.facts.iter().filter_map(|&f| fact(f)).collect();
    m.vars = m.vars.iter().filter_map(|&v| var(v)).collect();
    normalise(m);
}
