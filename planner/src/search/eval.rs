//! Evaluating ground conditions and numeric expressions in a state, and the
//! facts and variables a condition or effect touches.

use super::bitset::FactSet;
use crate::task::{Condition, Effects, FactId, Formula, LinExpr, NumCond, VarId};

pub use crate::numeric::{compare_zero, eval_expr, NUM_TOLERANCE};

/// A state as seen by conditions: facts, numeric values, and the duration of
/// the action being evaluated (0 outside durative actions).
#[derive(Clone, Copy)]
pub struct View<'a> {
    pub facts: &'a FactSet,
    pub values: &'a [Option<f64>],
    pub duration: f64,
}

impl View<'_> {
    pub fn num(&self, c: &NumCond) -> bool {
        eval_expr(&c.expr, self.values, self.duration).is_some_and(|v| compare_zero(v, c.op))
    }

    pub fn formula(&self, f: &Formula) -> bool {
        match f {
            Formula::True => true,
            Formula::False => false,
            Formula::Fact(p) => self.facts.contains(*p),
            Formula::NotFact(p) => !self.facts.contains(*p),
            Formula::Num(c) => self.num(c),
            Formula::And(parts) => parts.iter().all(|p| self.formula(p)),
            Formula::Or(parts) => parts.iter().any(|p| self.formula(p)),
        }
    }

    pub fn condition(&self, c: &Condition) -> bool {
        c.pos.iter().all(|&p| self.facts.contains(p))
            && c.neg.iter().all(|&p| !self.facts.contains(p))
            && c.num.iter().all(|n| self.num(n))
            && c.complex.iter().all(|f| self.formula(f))
    }
}

/// Facts and variables something reads or writes (sorted, deduplicated).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Touch {
    pub facts: Vec<FactId>,
    pub vars: Vec<VarId>,
}

impl Touch {
    pub fn normalise(&mut self) {
        self.facts.sort_unstable();
        self.facts.dedup();
        self.vars.sort_unstable();
        self.vars.dedup();
    }

    pub fn expr(&mut self, e: &LinExpr) {
        self.vars.extend(e.terms.iter().map(|&(v, _)| v));
    }

    pub fn formula(&mut self, f: &Formula) {
        match f {
            Formula::True | Formula::False => {}
            Formula::Fact(p) | Formula::NotFact(p) => self.facts.push(*p),
            Formula::Num(c) => self.expr(&c.expr),
            Formula::And(parts) | Formula::Or(parts) => parts.iter().for_each(|p| self.formula(p)),
        }
    }

    pub fn condition(&mut self, c: &Condition) {
        self.facts.extend(&c.pos);
        self.facts.extend(&c.neg);
        c.num.iter().for_each(|n| self.expr(&n.expr));
        c.complex.iter().for_each(|f| self.formula(f));
    }

    /// What evaluating `e` reads: conditional-effect conditions and the
    /// right-hand sides of numeric effects (and the targets of relative
    /// updates such as `increase`).
    pub fn effect_reads(&mut self, e: &Effects) {
        for n in &e.num {
            self.expr(&n.expr);
            if n.op != crate::task::AssignOp::Assign {
                self.vars.push(n.var);
            }
        }
        for c in &e.conditional {
            self.condition(&c.cond);
            for n in &c.num {
                self.expr(&n.expr);
                if n.op != crate::task::AssignOp::Assign {
                    self.vars.push(n.var);
                }
            }
        }
    }

    /// Everything `e` may write (conditional effects included).
    pub fn effect_writes(&mut self, e: &Effects) {
        self.facts.extend(&e.add);
        self.facts.extend(&e.del);
        self.vars.extend(e.num.iter().map(|n| n.var));
        for c in &e.conditional {
            self.facts.extend(&c.add);
            self.facts.extend(&c.del);
            self.vars.extend(c.num.iter().map(|n| n.var));
        }
    }
}

/// True when any condition, effect or expression of `c`/`e` mentions `?duration`.
pub fn condition_uses_duration(c: &Condition) -> bool {
    c.num.iter().any(|n| n.expr.duration != 0.0) || c.complex.iter().any(formula_uses_duration)
}

fn formula_uses_duration(f: &Formula) -> bool {
    match f {
        Formula::Num(c) => c.expr.duration != 0.0,
        Formula::And(p) | Formula::Or(p) => p.iter().any(formula_uses_duration),
        _ => false,
    }
}

/// True when an effect's value depends on `?duration`.
pub fn effects_use_duration(e: &Effects) -> bool {
    e.num.iter().any(|n| n.expr.duration != 0.0)
        || e.conditional.iter().any(|c| {
            condition_uses_duration(&c.cond) || c.num.iter().any(|n| n.expr.duration != 0.0)
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::CompOp;

    #[test]
    fn comparisons_use_tolerance() {
        assert!(compare_zero(1e-12, CompOp::Eq));
        assert!(!compare_zero(1e-12, CompOp::Gt));
        assert!(compare_zero(-1e-12, CompOp::Ge));
        assert!(compare_zero(0.5, CompOp::Gt));
    }

    #[test]
    fn undefined_values_fail_conditions() {
        let facts = FactSet::new(1);
        let values = [None, Some(2.0)];
        let view = View {
            facts: &facts,
            values: &values,
            duration: 0.0,
        };
        let c = NumCond {
            expr: LinExpr::var(VarId(0)),
            op: CompOp::Ge,
        };
        assert!(!view.num(&c));
        let d = NumCond {
            expr: LinExpr::var(VarId(1)),
            op: CompOp::Gt,
        };
        assert!(view.num(&d));
        let out_of_range = NumCond {
            expr: LinExpr::var(VarId(7)),
            op: CompOp::Gt,
        };
        assert!(!view.num(&out_of_range));
    }
}
