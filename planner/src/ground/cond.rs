//! Conditions and numeric expressions from the AST to the lifted form:
//! names resolved, variables mapped to slots, negation pushed to the atoms.

use super::lifted::{FuncInfo, LAtom, LCond, LFluent, LNum, PredId, PredInfo, Slot};
use super::types::Universe;
use super::GroundError;
use pddl::ast::{BinOp, CompOp, FluentTerm, Gd, GdKind, NumExpr, NumExprKind, Term, Typed};
use pddl::{Span, Symbol};
use rustc_hash::FxHashMap;

/// Deepest nesting of conditions and expressions accepted.
pub const MAX_DEPTH: usize = 256;

/// Variables in scope, innermost last.
#[derive(Default, Debug)]
pub struct Scope {
    vars: Vec<(Symbol, Slot)>,
    next: usize,
    /// Highest slot count ever used.
    pub max: usize,
}

impl Scope {
    /// Binds `vars` to fresh slots, returning them with their domains.
    pub fn bind(
        &mut self,
        vars: &[Typed],
        u: &mut Universe,
    ) -> Result<Vec<(Slot, super::types::DomId)>, GroundError> {
        let mut out = Vec::with_capacity(vars.len());
        for v in vars {
            if self.next >= Slot::MAX as usize {
                return Err(GroundError::TooLarge {
                    what: "variables in one schema",
                    limit: Slot::MAX as usize,
                });
            }
            let slot = self.next as Slot;
            self.next += 1;
            self.max = self.max.max(self.next);
            let dom = u.domain_of(&v.ty, v.name.span)?;
            self.vars.push((v.name.sym, slot));
            out.push((slot, dom));
        }
        Ok(out)
    }

    /// Forgets the innermost `n` bindings (their slots stay allocated).
    pub fn pop(&mut self, n: usize) {
        let keep = self.vars.len().saturating_sub(n);
        self.vars.truncate(keep);
    }

    fn lookup(&self, name: Symbol) -> Option<Slot> {
        self.vars
            .iter()
            .rev()
            .find(|(n, _)| *n == name)
            .map(|&(_, s)| s)
    }
}

/// Where a numeric expression stands, which decides what it may contain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumCtx {
    /// Instantaneous action, goal, derived predicate.
    Plain,
    /// Durative action: `?duration` allowed.
    Durative,
    /// Metric: `total-time` allowed.
    Metric,
}

/// Name tables for resolving conditions.
pub struct Resolver<'a> {
    pub u: &'a mut Universe,
    pub preds: &'a [PredInfo],
    pub pred_index: &'a FxHashMap<Symbol, PredId>,
    pub funcs: &'a [FuncInfo],
    pub func_index: &'a FxHashMap<Symbol, u32>,
    /// Read an atom over an undeclared predicate as false instead of
    /// refusing it (the problem's goal: the checker warns that such a goal
    /// can never hold, as VAL does).
    pub undeclared_false: bool,
}

fn too_deep(span: Span) -> GroundError {
    GroundError::unsupported(format!("nesting deeper than {MAX_DEPTH} levels"), span)
}

impl Resolver<'_> {
    pub fn term(&self, t: &Term, scope: &Scope) -> Result<super::lifted::LTerm, GroundError> {
        use super::lifted::LTerm;
        match t {
            Term::Var(n) => {
                scope
                    .lookup(n.sym)
                    .map(LTerm::Var)
                    .ok_or_else(|| GroundError::Undefined {
                        kind: "variable",
                        name: format!("?{n}"),
                        span: n.span,
                    })
            }
            Term::Const(n) => self.u.object(n).map(LTerm::Obj),
            Term::Function(f) => Err(GroundError::unsupported(
                format!("object fluents (`{}` used as a term)", f.func),
                f.span,
            )),
        }
    }

    pub fn atom(&self, a: &pddl::ast::Atom, scope: &Scope) -> Result<LAtom, GroundError> {
        let pred = *self
            .pred_index
            .get(&a.pred.sym)
            .ok_or_else(|| GroundError::Undefined {
                kind: "predicate",
                name: a.pred.to_string(),
                span: a.pred.span,
            })?;
        let arity = self.preds.get(pred as usize).map_or(0, |p| p.arity);
        if arity != a.args.len() {
            return Err(GroundError::Invalid {
                what: format!(
                    "predicate `{}` takes {arity} arguments, given {}",
                    a.pred,
                    a.args.len()
                ),
                span: a.span,
            });
        }
        let args = a
            .args
            .iter()
            .map(|t| self.term(t, scope))
            .collect::<Result<_, _>>()?;
        Ok(LAtom { pred, args })
    }

    pub fn fluent(&self, f: &FluentTerm, scope: &Scope) -> Result<LFluent, GroundError> {
        let func = *self
            .func_index
            .get(&f.func.sym)
            .ok_or_else(|| GroundError::Undefined {
                kind: "function",
                name: f.func.to_string(),
                span: f.func.span,
            })?;
        let arity = self.funcs.get(func as usize).map_or(0, |x| x.arity);
        if arity != f.args.len() {
            return Err(GroundError::Invalid {
                what: format!(
                    "function `{}` takes {arity} arguments, given {}",
                    f.func,
                    f.args.len()
                ),
                span: f.span,
            });
        }
        let args = f
            .args
            .iter()
            .map(|t| self.term(t, scope))
            .collect::<Result<_, _>>()?;
        Ok(LFluent {
            func,
            args,
            span: f.span,
        })
    }

    /// A numeric expression.
    pub fn num(
        &self,
        e: &NumExpr,
        scope: &Scope,
        ctx: NumCtx,
        depth: usize,
    ) -> Result<LNum, GroundError> {
        if depth > MAX_DEPTH {
            return Err(too_deep(e.span));
        }
        Ok(match &e.kind {
            NumExprKind::Number(x) => LNum::Const(*x),
            NumExprKind::Fluent(f) => LNum::Fluent(self.fluent(f, scope)?),
            NumExprKind::Op(op, args) => {
                let ok = match op {
                    BinOp::Add | BinOp::Mul => !args.is_empty(),
                    BinOp::Sub | BinOp::Div => args.len() == 2,
                };
                if !ok {
                    return Err(GroundError::Invalid {
                        what: format!("`{}` with {} operands", op.symbol(), args.len()),
                        span: e.span,
                    });
                }
                let args = args
                    .iter()
                    .map(|a| self.num(a, scope, ctx, depth + 1))
                    .collect::<Result<_, _>>()?;
                LNum::Op(*op, args)
            }
            NumExprKind::Neg(a) => LNum::Neg(Box::new(self.num(a, scope, ctx, depth + 1)?)),
            NumExprKind::Duration => match ctx {
                NumCtx::Durative => LNum::Duration,
                _ => {
                    return Err(GroundError::Invalid {
                        what: "`?duration` outside a durative action".into(),
                        span: e.span,
                    })
                }
            },
            NumExprKind::ContinuousTime => {
                return Err(GroundError::Invalid {
                    what: "`#t` outside the rate of a continuous effect `(* #t e)`".into(),
                    span: e.span,
                })
            }
            NumExprKind::TotalTime => match ctx {
                NumCtx::Metric => LNum::TotalTime,
                _ => {
                    return Err(GroundError::Invalid {
                        what: "`total-time` outside the metric".into(),
                        span: e.span,
                    })
                }
            },
            NumExprKind::IsViolated(n) => {
                return Err(GroundError::unsupported(
                    format!("PDDL3 preferences (`is-violated {n}` in the metric)"),
                    e.span,
                ))
            }
        })
    }

    /// A goal description in negation normal form (`pos` false: its negation).
    pub fn cond(
        &mut self,
        g: &Gd,
        pos: bool,
        scope: &mut Scope,
        ctx: NumCtx,
        depth: usize,
    ) -> Result<LCond, GroundError> {
        if depth > MAX_DEPTH {
            return Err(too_deep(g.span));
        }
        let d = depth + 1;
        Ok(match &g.kind {
            GdKind::And(parts) | GdKind::Or(parts) => {
                let is_and = matches!(g.kind, GdKind::And(_)) == pos;
                let parts = parts
                    .iter()
                    .map(|p| self.cond(p, pos, scope, ctx, d))
                    .collect::<Result<Vec<_>, _>>()?;
                if is_and {
                    LCond::and(parts)
                } else if parts.is_empty() {
                    LCond::False
                } else {
                    LCond::Or(parts)
                }
            }
            GdKind::Not(inner) => self.cond(inner, !pos, scope, ctx, d)?,
            GdKind::Imply(a, b) => {
                let na = self.cond(a, !pos, scope, ctx, d)?;
                let b = self.cond(b, pos, scope, ctx, d)?;
                if pos {
                    LCond::Or(vec![na, b])
                } else {
                    LCond::and(vec![na, b])
                }
            }
            GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
                let is_forall = matches!(g.kind, GdKind::Forall(..)) == pos;
                let bound = scope.bind(vars, self.u)?;
                let body = self.cond(body, pos, scope, ctx, d);
                scope.pop(vars.len());
                let body = Box::new(body?);
                if is_forall {
                    LCond::Forall(bound, body)
                } else {
                    LCond::Exists(bound, body)
                }
            }
            GdKind::Atom(a)
                if self.undeclared_false && !self.pred_index.contains_key(&a.pred.sym) =>
            {
                if pos {
                    LCond::False
                } else {
                    LCond::True
                }
            }
            GdKind::Atom(a) => LCond::Lit {
                atom: self.atom(a, scope)?,
                pos,
            },
            GdKind::Equality(a, b) => LCond::Eq {
                a: self.term(a, scope)?,
                b: self.term(b, scope)?,
                pos,
            },
            GdKind::Compare(op, a, b) => {
                let lhs = self.num(a, scope, ctx, d)?;
                let rhs = self.num(b, scope, ctx, d)?;
                let span = g.span;
                let cmp = |op| LCond::Cmp {
                    op,
                    lhs: lhs.clone(),
                    rhs: rhs.clone(),
                    span,
                };
                match (pos, op) {
                    (true, op) => cmp(*op),
                    (false, CompOp::Lt) => cmp(CompOp::Ge),
                    (false, CompOp::Le) => cmp(CompOp::Gt),
                    (false, CompOp::Gt) => cmp(CompOp::Le),
                    (false, CompOp::Ge) => cmp(CompOp::Lt),
                    (false, CompOp::Eq) => LCond::Or(vec![cmp(CompOp::Lt), cmp(CompOp::Gt)]),
                }
            }
            GdKind::Preference(..) => {
                return Err(GroundError::unsupported(
                    "PDDL3 preferences (`preference` in a condition)",
                    g.span,
                ))
            }
        })
    }
}
