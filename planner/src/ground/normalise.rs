//! Normalisation: the AST of a domain and problem to the [`Lifted`] form.
//! Unsupported features are refused here, by name.

use super::cond::{NumCtx, Resolver, Scope, MAX_DEPTH};
use super::lifted::*;
use super::types::{ObjId, Universe};
use super::GroundError;
use pddl::ast::{
    AssignOp, Domain, DurEffect, DurEffectKind, DurGd, DurGdKind, DurationConstraint, DurationKind,
    Effect, EffectKind, FunctionType, InitElem, InitKind, NumExpr, NumExprKind, Problem, TimeSpec,
};
use pddl::Span;
use rustc_hash::FxHashMap;

/// Normalises a domain and problem.
pub fn normalise(d: &Domain, p: &Problem, u: &mut Universe) -> Result<Lifted, GroundError> {
    if let Some(a) = d.processes.first() {
        return Err(GroundError::unsupported(
            format!("PDDL+ processes (`{}`)", a.name),
            a.span,
        ));
    }
    if let Some(a) = d.events.first() {
        return Err(GroundError::unsupported(
            format!("PDDL+ events (`{}`)", a.name),
            a.span,
        ));
    }
    let mut preds = Vec::new();
    let mut pred_index = FxHashMap::default();
    for pd in &d.predicates {
        if pred_index.contains_key(&pd.name.sym) {
            continue;
        }
        pred_index.insert(pd.name.sym, preds.len() as PredId);
        preds.push(PredInfo {
            name: pd.name,
            arity: pd.params.len(),
            kind: PredKind::Static,
        });
    }
    for dp in &d.derived {
        match pred_index.get(&dp.pred.sym) {
            Some(&id) => preds[id as usize].kind = PredKind::Derived,
            None => {
                pred_index.insert(dp.pred.sym, preds.len() as PredId);
                preds.push(PredInfo {
                    name: dp.pred,
                    arity: dp.params.len(),
                    kind: PredKind::Derived,
                });
            }
        }
    }
    let mut funcs = Vec::new();
    let mut func_index = FxHashMap::default();
    for f in &d.functions {
        if let FunctionType::Object(_) = f.ty {
            return Err(GroundError::unsupported(
                format!("object fluents (function `{}` returns an object)", f.name),
                f.span,
            ));
        }
        if func_index.contains_key(&f.name.sym) {
            continue;
        }
        func_index.insert(f.name.sym, funcs.len() as u32);
        funcs.push(FuncInfo {
            name: f.name,
            arity: f.params.len(),
            is_static: true,
        });
    }
    let mut n = Norm {
        r: Resolver {
            u,
            preds: &preds,
            pred_index: &pred_index,
            funcs: &funcs,
            func_index: &func_index,
            undeclared_false: false,
        },
    };
    let mut schemas = Vec::new();
    for a in &d.actions {
        schemas.push(n.action(a)?);
    }
    for a in &d.durative_actions {
        schemas.push(n.durative(a)?);
    }
    let mut derived = Vec::new();
    for dp in &d.derived {
        n.derived(dp, &mut derived)?;
    }
    let mut init_atoms = Vec::new();
    let mut init_values = Vec::new();
    let mut timed = Vec::new();
    for e in &p.init {
        n.init(e, &mut init_atoms, &mut init_values, &mut timed)?;
    }
    let mut scope = Scope::default();
    n.r.undeclared_false = true;
    let goal = match &p.goal {
        Some(g) => n.r.cond(g, true, &mut scope, NumCtx::Plain, 0),
        None => Ok(LCond::True),
    };
    n.r.undeclared_false = false;
    let goal = goal?;
    let metric = match p.metric() {
        Some(m) => Some((
            m.direction,
            n.r.num(&m.expr, &Scope::default(), NumCtx::Metric, 0)?,
            m.span,
        )),
        None => None,
    };
    let (constraints, constraint_slots) =
        super::constraints::lift(&mut n.r, [d.constraints.as_ref(), p.constraints.as_ref()])?;
    let mut lifted = Lifted {
        preds: preds.clone(),
        funcs: funcs.clone(),
        schemas,
        derived,
        init_atoms,
        init_values,
        timed,
        goal,
        goal_slots: scope.max,
        metric,
        constraints,
        constraint_slots,
    };
    // A top-level conjunct of the goal over an undeclared predicate: false.
    if let Some(atom) = p
        .goal
        .as_ref()
        .and_then(|g| undeclared_goal_atom(g, &pred_index))
    {
        return Err(GroundError::Unsolvable {
            goal: format!("{atom} (its predicate is not declared, so it never holds)"),
        });
    }
    classify(&mut lifted)?;
    Ok(lifted)
}

/// A top-level goal atom over an undeclared predicate, rendered.
fn undeclared_goal_atom(
    g: &pddl::ast::Gd,
    preds: &FxHashMap<pddl::Symbol, PredId>,
) -> Option<String> {
    use pddl::ast::{GdKind, Term};
    let mut stack = vec![g];
    while let Some(g) = stack.pop() {
        match &g.kind {
            GdKind::And(parts) => stack.extend(parts.iter().rev()),
            GdKind::Atom(a) if !preds.contains_key(&a.pred.sym) => {
                let mut s = format!("({}", a.pred);
                for t in &a.args {
                    s.push(' ');
                    match t {
                        Term::Var(n) => s.push_str(&format!("?{n}")),
                        Term::Const(n) => s.push_str(&n.to_string()),
                        Term::Function(f) => s.push_str(&format!("({} ...)", f.func)),
                    }
                }
                s.push(')');
                return Some(s);
            }
            _ => {}
        }
    }
    None
}

/// Marks predicates and functions that effects or timed events change.
fn classify(l: &mut Lifted) -> Result<(), GroundError> {
    let mut touched_preds: Vec<(PredId, Span)> = Vec::new();
    let mut touched_funcs: Vec<FuncId> = Vec::new();
    for s in &l.schemas {
        for e in s.start_eff.iter().chain(&s.end_eff) {
            touched_preds.extend(e.adds.iter().chain(&e.dels).map(|a| (a.pred, s.span)));
            touched_funcs.extend(e.nums.iter().map(|n| n.target.func));
        }
        touched_funcs.extend(s.continuous.iter().map(|c| c.target.func));
    }
    for t in &l.timed {
        match t {
            LTimed::Add(_, p, _) | LTimed::Del(_, p, _) => touched_preds.push((*p, Span::DUMMY)),
            LTimed::Assign(_, f, _, _) => touched_funcs.push(*f),
        }
    }
    for (p, span) in touched_preds {
        if let Some(info) = l.preds.get_mut(p as usize) {
            match info.kind {
                PredKind::Derived => {
                    return Err(GroundError::Invalid {
                        what: format!(
                            "derived predicate `{}` changed by an effect or timed literal",
                            info.name
                        ),
                        span,
                    })
                }
                _ => info.kind = PredKind::Fluent,
            }
        }
    }
    for f in touched_funcs {
        if let Some(info) = l.funcs.get_mut(f as usize) {
            info.is_static = false;
        }
    }
    Ok(())
}

struct Norm<'a> {
    r: Resolver<'a>,
}

/// Effects of one snap part, being collected.
#[derive(Default)]
struct Snap {
    effects: Vec<LEffect>,
}

impl Norm<'_> {
    fn action(&mut self, a: &pddl::ast::Action) -> Result<Schema, GroundError> {
        let mut scope = Scope::default();
        let params = scope
            .bind(&a.params, self.r.u)?
            .into_iter()
            .map(|(_, d)| d)
            .collect();
        let start = match &a.precondition {
            Some(g) => self.r.cond(g, true, &mut scope, NumCtx::Plain, 0)?,
            None => LCond::True,
        };
        let mut snap = Snap::default();
        if let Some(e) = &a.effect {
            self.effect(
                e,
                Vec::new(),
                LCond::True,
                &mut scope,
                NumCtx::Plain,
                &mut snap,
                0,
            )?;
        }
        Ok(Schema {
            name: a.name,
            params,
            n_slots: scope.max,
            durative: false,
            start,
            inv: LCond::True,
            end: LCond::True,
            start_eff: snap.effects,
            end_eff: Vec::new(),
            continuous: Vec::new(),
            duration: Vec::new(),
            span: a.span,
        })
    }

    fn durative(&mut self, a: &pddl::ast::DurativeAction) -> Result<Schema, GroundError> {
        let mut scope = Scope::default();
        let params = scope
            .bind(&a.params, self.r.u)?
            .into_iter()
            .map(|(_, d)| d)
            .collect();
        let mut duration = Vec::new();
        self.duration(&a.duration, &scope, &mut duration, 0)?;
        let [start, inv, end] = match &a.condition {
            Some(c) => self.dur_cond(c, &mut scope, 0)?,
            None => [LCond::True, LCond::True, LCond::True],
        };
        let mut st = Snap::default();
        let mut en = Snap::default();
        let mut continuous = Vec::new();
        if let Some(e) = &a.effect {
            let mut out = DurOut {
                start: &mut st,
                end: &mut en,
                continuous: &mut continuous,
            };
            self.dur_effect(
                e,
                Vec::new(),
                [LCond::True, LCond::True, LCond::True],
                &mut scope,
                &mut out,
                0,
            )?;
        }
        Ok(Schema {
            name: a.name,
            params,
            n_slots: scope.max,
            durative: true,
            start,
            inv,
            end,
            start_eff: st.effects,
            end_eff: en.effects,
            continuous,
            duration,
            span: a.span,
        })
    }

    fn duration(
        &mut self,
        c: &DurationConstraint,
        scope: &Scope,
        out: &mut Vec<LDuration>,
        depth: usize,
    ) -> Result<(), GroundError> {
        if depth > MAX_DEPTH {
            return Err(GroundError::unsupported(
                "deeply nested duration constraint",
                c.span,
            ));
        }
        match &c.kind {
            DurationKind::None => {}
            DurationKind::And(v) => {
                for x in v {
                    self.duration(x, scope, out, depth + 1)?;
                }
            }
            DurationKind::Simple(op, e) => {
                if mentions_duration(e, 0) {
                    return Err(GroundError::unsupported(
                        "`?duration` inside its own bound",
                        e.span,
                    ));
                }
                out.push(LDuration {
                    op: *op,
                    expr: self.r.num(e, scope, NumCtx::Durative, 0)?,
                    span: c.span,
                });
            }
            DurationKind::At(t, _) => {
                let when = if *t == TimeSpec::Start {
                    "at start"
                } else {
                    "at end"
                };
                return Err(GroundError::unsupported(
                    format!("duration constraint `({when} ...)` (timed duration inequalities)"),
                    c.span,
                ));
            }
        }
        Ok(())
    }

    /// Splits a durative condition into its start, over-all and end parts.
    fn dur_cond(
        &mut self,
        c: &DurGd,
        scope: &mut Scope,
        depth: usize,
    ) -> Result<[LCond; 3], GroundError> {
        if depth > MAX_DEPTH {
            return Err(GroundError::unsupported(
                format!("nesting deeper than {MAX_DEPTH} levels"),
                c.span,
            ));
        }
        Ok(match &c.kind {
            DurGdKind::And(parts) => {
                let mut acc: [Vec<LCond>; 3] = Default::default();
                for p in parts {
                    let [s, i, e] = self.dur_cond(p, scope, depth + 1)?;
                    acc[0].push(s);
                    acc[1].push(i);
                    acc[2].push(e);
                }
                let [s, i, e] = acc;
                [LCond::and(s), LCond::and(i), LCond::and(e)]
            }
            DurGdKind::At(t, g) => {
                let x = self.r.cond(g, true, scope, NumCtx::Durative, depth + 1)?;
                match t {
                    TimeSpec::Start => [x, LCond::True, LCond::True],
                    TimeSpec::End => [LCond::True, LCond::True, x],
                }
            }
            DurGdKind::OverAll(g) => {
                let x = self.r.cond(g, true, scope, NumCtx::Durative, depth + 1)?;
                [LCond::True, x, LCond::True]
            }
            DurGdKind::Forall(vars, inner) => {
                let bound = scope.bind(vars, self.r.u)?;
                let parts = self.dur_cond(inner, scope, depth + 1);
                scope.pop(vars.len());
                parts?.map(|p| match p {
                    LCond::True => LCond::True,
                    p => LCond::Forall(bound.clone(), Box::new(p)),
                })
            }
            DurGdKind::Preference(..) => {
                return Err(GroundError::unsupported(
                    "PDDL3 preferences (`preference` in a condition)",
                    c.span,
                ))
            }
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn effect(
        &mut self,
        e: &Effect,
        vars: Vec<(Slot, super::types::DomId)>,
        cond: LCond,
        scope: &mut Scope,
        ctx: NumCtx,
        out: &mut Snap,
        depth: usize,
    ) -> Result<(), GroundError> {
        let mut group = LEffect {
            vars,
            cond,
            adds: Vec::new(),
            dels: Vec::new(),
            nums: Vec::new(),
        };
        self.effect_into(e, &mut group, scope, ctx, out, depth)?;
        if !group.is_empty() {
            out.effects.push(group);
        }
        Ok(())
    }

    fn effect_into(
        &mut self,
        e: &Effect,
        group: &mut LEffect,
        scope: &mut Scope,
        ctx: NumCtx,
        out: &mut Snap,
        depth: usize,
    ) -> Result<(), GroundError> {
        if depth > MAX_DEPTH {
            return Err(GroundError::unsupported(
                format!("nesting deeper than {MAX_DEPTH} levels"),
                e.span,
            ));
        }
        match &e.kind {
            EffectKind::And(parts) => {
                for p in parts {
                    self.effect_into(p, group, scope, ctx, out, depth + 1)?;
                }
            }
            EffectKind::Forall(vs, inner) => {
                let bound = scope.bind(vs, self.r.u)?;
                let mut vars = group.vars.clone();
                vars.extend(bound);
                let r = self.effect(inner, vars, group.cond.clone(), scope, ctx, out, depth + 1);
                scope.pop(vs.len());
                r?;
            }
            EffectKind::When(c, inner) => {
                let c = self.r.cond(c, true, scope, ctx, depth + 1)?;
                let cond = LCond::and(vec![group.cond.clone(), c]);
                self.effect(inner, group.vars.clone(), cond, scope, ctx, out, depth + 1)?;
            }
            EffectKind::Add(a) => group.adds.push(self.r.atom(a, scope)?),
            EffectKind::Del(a) => group.dels.push(self.r.atom(a, scope)?),
            EffectKind::Assign(op, f, x) => {
                let target = self.r.fluent(f, scope)?;
                let expr = self.r.num(x, scope, ctx, depth + 1)?;
                group.nums.push(LNumEffect {
                    op: *op,
                    target,
                    expr,
                });
            }
            EffectKind::AssignObject(f, _) => {
                return Err(GroundError::unsupported(
                    format!("object fluents (assignment of `{}`)", f.func),
                    e.span,
                ))
            }
        }
        Ok(())
    }

    /// `cond` is the (start, over-all, end) condition of enclosing `when`s.
    fn dur_effect(
        &mut self,
        e: &DurEffect,
        vars: Vec<(Slot, super::types::DomId)>,
        cond: [LCond; 3],
        scope: &mut Scope,
        out: &mut DurOut<'_>,
        depth: usize,
    ) -> Result<(), GroundError> {
        if depth > MAX_DEPTH {
            return Err(GroundError::unsupported(
                format!("nesting deeper than {MAX_DEPTH} levels"),
                e.span,
            ));
        }
        match &e.kind {
            DurEffectKind::And(parts) => {
                for p in parts {
                    self.dur_effect(p, vars.clone(), cond.clone(), scope, out, depth + 1)?;
                }
            }
            DurEffectKind::At(t, eff) => {
                let [s, i, en] = cond;
                if i != LCond::True {
                    return Err(GroundError::unsupported(
                        "conditional effect with an `over all` condition",
                        e.span,
                    ));
                }
                let (c, other, snap) = match t {
                    TimeSpec::Start => (s, en, &mut *out.start),
                    TimeSpec::End => (en, s, &mut *out.end),
                };
                if other != LCond::True {
                    return Err(GroundError::unsupported(
                        "mixed-time conditional effect (condition and effect at different times, e.g. `(when (at start c) (at end e))`)",
                        e.span,
                    ));
                }
                self.effect(eff, vars, c, scope, NumCtx::Durative, snap, depth + 1)?;
            }
            DurEffectKind::Forall(vs, inner) => {
                let bound = scope.bind(vs, self.r.u)?;
                let mut vars = vars;
                vars.extend(bound);
                let r = self.dur_effect(inner, vars, cond, scope, out, depth + 1);
                scope.pop(vs.len());
                r?;
            }
            DurEffectKind::When(c, inner) => {
                let [s, i, en] = self.dur_cond(c, scope, depth + 1)?;
                let [s0, i0, e0] = cond;
                let cond = [
                    LCond::and(vec![s0, s]),
                    LCond::and(vec![i0, i]),
                    LCond::and(vec![e0, en]),
                ];
                self.dur_effect(inner, vars, cond, scope, out, depth + 1)?;
            }
            DurEffectKind::Continuous(op, f, rate) => {
                if cond.iter().any(|c| *c != LCond::True) {
                    return Err(GroundError::unsupported(
                        "conditional continuous effect",
                        e.span,
                    ));
                }
                let target = self.r.fluent(f, scope)?;
                let rate = self.rate(rate, scope)?;
                let rate = match op {
                    AssignOp::Increase => rate,
                    AssignOp::Decrease => LNum::Neg(Box::new(rate)),
                    other => {
                        return Err(GroundError::unsupported(
                            format!(
                                "continuous `{}` (only increase and decrease)",
                                other.keyword()
                            ),
                            e.span,
                        ))
                    }
                };
                out.continuous.push(LContinuous { vars, target, rate });
            }
        }
        Ok(())
    }

    /// The rate of a continuous effect: `e` in `(* #t e)`, `(* e #t)` or `#t`.
    fn rate(&mut self, e: &NumExpr, scope: &Scope) -> Result<LNum, GroundError> {
        let bad = || {
            GroundError::unsupported(
                "continuous effect whose rate is not of the form `(* #t e)`",
                e.span,
            )
        };
        match &e.kind {
            NumExprKind::ContinuousTime => Ok(LNum::Const(1.0)),
            NumExprKind::Op(pddl::ast::BinOp::Mul, args) => {
                let is_t = |a: &NumExpr| matches!(a.kind, NumExprKind::ContinuousTime);
                if args.iter().filter(|a| is_t(a)).count() != 1 {
                    return Err(bad());
                }
                let rest = args
                    .iter()
                    .filter(|a| !is_t(a))
                    .map(|a| self.r.num(a, scope, NumCtx::Durative, 1))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(match rest.len() {
                    0 => LNum::Const(1.0),
                    1 => rest.into_iter().next().unwrap_or(LNum::Const(1.0)),
                    _ => LNum::Op(pddl::ast::BinOp::Mul, rest),
                })
            }
            _ => Err(bad()),
        }
    }

    fn derived(
        &mut self,
        dp: &pddl::ast::DerivedPredicate,
        out: &mut Vec<DerivedClause>,
    ) -> Result<(), GroundError> {
        let pred = self.r.pred_index.get(&dp.pred.sym).copied().unwrap_or(0);
        let arity = self.r.preds.get(pred as usize).map_or(0, |p| p.arity);
        if arity != dp.params.len() {
            return Err(GroundError::Invalid {
                what: format!(
                    "derived predicate `{}` declared with {arity} parameters, defined with {}",
                    dp.pred,
                    dp.params.len()
                ),
                span: dp.span,
            });
        }
        let mut scope = Scope::default();
        let head_vars = scope.bind(&dp.params, self.r.u)?;
        let body = self.r.cond(&dp.body, true, &mut scope, NumCtx::Plain, 0)?;
        let head = head_vars
            .iter()
            .map(|&(s, _)| LTerm::Var(s))
            .collect::<Vec<_>>();
        let disjuncts = match body {
            LCond::Or(v) => v,
            b => vec![b],
        };
        for d in disjuncts {
            let mut vars = head_vars.clone();
            let body = lift_exists(d, &mut vars, 0);
            out.push(DerivedClause {
                pred,
                n_slots: scope.max,
                vars,
                head: head.clone(),
                body,
            });
        }
        Ok(())
    }

    fn init(
        &mut self,
        e: &InitElem,
        atoms: &mut Vec<(PredId, Vec<ObjId>)>,
        values: &mut Vec<(FuncId, Vec<ObjId>, f64)>,
        timed: &mut Vec<LTimed>,
    ) -> Result<(), GroundError> {
        let scope = Scope::default();
        let ground = |_: &Resolver<'_>, args: &[LTerm]| -> Vec<ObjId> {
            args.iter()
                .map(|t| match t {
                    LTerm::Obj(o) => *o,
                    LTerm::Var(_) => 0,
                })
                .collect()
        };
        match &e.kind {
            InitKind::Atom(a) => {
                let la = self.r.atom(a, &scope)?;
                atoms.push((la.pred, ground(&self.r, &la.args)));
            }
            InitKind::NotAtom(a) => {
                self.r.atom(a, &scope)?;
            }
            InitKind::NumAssign(f, v) => {
                let lf = self.r.fluent(f, &scope)?;
                values.push((lf.func, ground(&self.r, &lf.args), *v));
            }
            InitKind::ObjAssign(f, _) => {
                return Err(GroundError::unsupported(
                    format!("object fluents (`{}` in :init)", f.func),
                    e.span,
                ))
            }
            InitKind::At(t, inner) => match &inner.kind {
                InitKind::Atom(a) => {
                    let la = self.r.atom(a, &scope)?;
                    timed.push(LTimed::Add(*t, la.pred, ground(&self.r, &la.args)));
                }
                InitKind::NotAtom(a) => {
                    let la = self.r.atom(a, &scope)?;
                    timed.push(LTimed::Del(*t, la.pred, ground(&self.r, &la.args)));
                }
                InitKind::NumAssign(f, v) => {
                    let lf = self.r.fluent(f, &scope)?;
                    timed.push(LTimed::Assign(*t, lf.func, ground(&self.r, &lf.args), *v));
                }
                InitKind::ObjAssign(f, _) => {
                    return Err(GroundError::unsupported(
                        format!("object fluents (timed `{}`)", f.func),
                        e.span,
                    ))
                }
                InitKind::At(..) => {
                    return Err(GroundError::Invalid {
                        what: "nested `at` in :init".into(),
                        span: e.span,
                    })
                }
            },
        }
        Ok(())
    }
}

struct DurOut<'a> {
    start: &'a mut Snap,
    end: &'a mut Snap,
    continuous: &'a mut Vec<LContinuous>,
}

/// Moves the variables of top-level existentials (through conjunctions) into `vars`.
fn lift_exists(c: LCond, vars: &mut Vec<(Slot, super::types::DomId)>, depth: usize) -> LCond {
    if depth > MAX_DEPTH {
        return c;
    }
    match c {
        LCond::Exists(vs, body) => {
            vars.extend(vs);
            lift_exists(*body, vars, depth + 1)
        }
        LCond::And(parts) => LCond::and(
            parts
                .into_iter()
                .map(|p| lift_exists(p, vars, depth + 1))
                .collect(),
        ),
        c => c,
    }
}

fn mentions_duration(e: &NumExpr, depth: usize) -> bool {
    if depth > MAX_DEPTH {
        return false;
    }
    match &e.kind {
        NumExprKind::Duration => true,
        NumExprKind::Op(_, v) => v.iter().any(|x| mentions_duration(x, depth + 1)),
        NumExprKind::Neg(x) => mentions_duration(x, depth + 1),
        _ => false,
    }
}
