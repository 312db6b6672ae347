//! PDDL3 trajectory constraints (`:constraints` of the domain and the
//! problem): lifted from the AST (names resolved, `forall` variables kept,
//! conjunctions split, a preference's body marked soft with its name), then
//! ground into [`Constraint`]s: one per binding of the enclosing `forall`s,
//! conditions ground as action conditions are (statics folded, equality
//! resolved). Soft ones (preferences) come back apart, by name: one that
//! every plan satisfies is dropped, one that none can is kept as
//! `(at end false)` (always violated).
//!
//! A constraint that holds whatever the plan does is dropped; one that no
//! plan can satisfy (decided from the statics alone, e.g. `(sometime p)` with
//! `p` static and false) is [`GroundError::Unsolvable`], named. Semantics as
//! in PDDL3 (Gerevini & Long 2005) read over the sequence of states (the
//! initial state at time 0, then the state after each happening), as VAL
//! monitors them; see [`settle`] for the trivial cases.

use super::cond::{NumCtx, Resolver, Scope, MAX_DEPTH};
use super::instantiate::Inst;
use super::lifted::{LAtom, LConKind, LCond, LConstraint, LNum, LTerm, Lifted, Slot};
use super::types::{DomId, ObjId};
use super::GroundError;
use crate::task::{BinOp as XOp, Constraint, Expr, FactId, Formula, VarId};
use pddl::ast::{Con, ConKind};

/// Largest number of ground constraints one lifted constraint may expand into.
const MAX_INSTANCES: usize = 10_000_000;

/// Lifts the constraints of the domain and the problem; returns them with
/// the number of variable slots their quantifiers use.
pub fn lift(
    r: &mut Resolver<'_>,
    sources: [Option<&Con>; 2],
) -> Result<(Vec<LConstraint>, usize), GroundError> {
    let mut out = Vec::new();
    let mut slots = 0;
    for c in sources.into_iter().flatten() {
        let mut scope = Scope::default();
        lift_con(r, c, Vec::new(), None, &mut scope, &mut out, 0)?;
        slots = slots.max(scope.max);
    }
    Ok((out, slots))
}

fn lift_con(
    r: &mut Resolver<'_>,
    c: &Con,
    vars: Vec<(Slot, DomId)>,
    pref: Option<pddl::Symbol>,
    scope: &mut Scope,
    out: &mut Vec<LConstraint>,
    depth: usize,
) -> Result<(), GroundError> {
    if depth > MAX_DEPTH {
        return Err(GroundError::unsupported(
            format!("nesting deeper than {MAX_DEPTH} levels"),
            c.span,
        ));
    }
    let d = depth + 1;
    let g = |r: &mut Resolver<'_>, gd: &pddl::ast::Gd, scope: &mut Scope| {
        r.cond(gd, true, scope, NumCtx::Plain, d)
    };
    let kind = match &c.kind {
        ConKind::And(parts) => {
            for p in parts {
                lift_con(r, p, vars.clone(), pref, scope, out, d)?;
            }
            return Ok(());
        }
        ConKind::Forall(vs, inner) => {
            let bound = scope.bind(vs, r.u)?;
            let mut vars = vars;
            vars.extend(bound);
            let res = lift_con(r, inner, vars, pref, scope, out, d);
            scope.pop(vs.len());
            return res;
        }
        ConKind::Preference(name, inner) => {
            // Named, and over one constraint: see `super::preferences`,
            // which drops the rest before grounding.
            let Some(name) = name.filter(|_| pref.is_none()) else {
                return Err(GroundError::unsupported(
                    "PDDL3 preferences (an anonymous or nested `preference` in :constraints)",
                    c.span,
                ));
            };
            return lift_con(r, inner, vars, Some(name.sym), scope, out, d);
        }
        ConKind::AtEnd(a) => LConKind::AtEnd(g(r, a, scope)?),
        ConKind::Always(a) => LConKind::Always(g(r, a, scope)?),
        ConKind::Sometime(a) => LConKind::Sometime(g(r, a, scope)?),
        ConKind::Within(t, a) => LConKind::Within(*t, g(r, a, scope)?),
        ConKind::AtMostOnce(a) => LConKind::AtMostOnce(g(r, a, scope)?),
        ConKind::SometimeAfter(a, b) => LConKind::SometimeAfter(g(r, a, scope)?, g(r, b, scope)?),
        ConKind::SometimeBefore(a, b) => LConKind::SometimeBefore(g(r, a, scope)?, g(r, b, scope)?),
        ConKind::AlwaysWithin(t, a, b) => {
            LConKind::AlwaysWithin(*t, g(r, a, scope)?, g(r, b, scope)?)
        }
        ConKind::HoldDuring(t0, t1, a) => LConKind::HoldDuring(*t0, *t1, g(r, a, scope)?),
        ConKind::HoldAfter(t, a) => LConKind::HoldAfter(*t, g(r, a, scope)?),
    };
    out.push(LConstraint {
        vars,
        kind,
        pref,
        span: c.span,
    });
    Ok(())
}

/// The ground constraints: hard ones, and soft ones with their preference's name.
pub struct GroundConstraints {
    pub hard: Vec<Constraint>,
    pub soft: Vec<(pddl::Symbol, Constraint)>,
}

/// Grounds the lifted constraints: `forall` expanded, conditions ground,
/// trivially satisfied instances dropped.
pub fn ground(l: &Lifted, inst: &mut Inst<'_>) -> Result<GroundConstraints, GroundError> {
    let mut out = Vec::new();
    let mut soft = Vec::new();
    let mut b: Vec<ObjId> = vec![0; l.constraint_slots];
    for lc in &l.constraints {
        let mut budget = MAX_INSTANCES;
        let mut failed: Option<GroundError> = None;
        inst.expand(&lc.vars, 0, &mut b, &mut budget, &mut |me, b| {
            let c = ground_one(me, &lc.kind, b)?;
            match (settle(c), lc.pref) {
                (Ok(Some(c)), None) => out.push(c),
                (Ok(Some(c)), Some(name)) => soft.push((name, c)),
                (Ok(None), _) => {}
                (Err(_), Some(name)) => soft.push((name, Constraint::AtEnd(Formula::False))),
                (Err(why), None) => {
                    failed = Some(GroundError::Unsolvable {
                        goal: format!(
                            "constraint {} ({why}, whatever the actions do)",
                            show_kind(me, &lc.kind, b)
                        ),
                    });
                    return Ok(false);
                }
            }
            Ok(true)
        })?;
        if let Some(e) = failed {
            return Err(e);
        }
    }
    Ok(GroundConstraints { hard: out, soft })
}

fn ground_one(
    inst: &mut Inst<'_>,
    k: &LConKind,
    b: &mut Vec<ObjId>,
) -> Result<Constraint, GroundError> {
    let mut f = |c: &LCond| inst.cond(c, b);
    Ok(match k {
        LConKind::AtEnd(a) => Constraint::AtEnd(f(a)?),
        LConKind::Always(a) => Constraint::Always(f(a)?),
        LConKind::Sometime(a) => Constraint::Sometime(f(a)?),
        LConKind::Within(t, a) => Constraint::Within(*t, f(a)?),
        LConKind::AtMostOnce(a) => Constraint::AtMostOnce(f(a)?),
        LConKind::SometimeAfter(a, c) => Constraint::SometimeAfter(f(a)?, f(c)?),
        LConKind::SometimeBefore(a, c) => Constraint::SometimeBefore(f(a)?, f(c)?),
        LConKind::AlwaysWithin(t, a, c) => Constraint::AlwaysWithin(*t, f(a)?, f(c)?),
        LConKind::HoldDuring(t0, t1, a) => Constraint::HoldDuring(*t0, *t1, f(a)?),
        LConKind::HoldAfter(t, a) => Constraint::HoldAfter(*t, f(a)?),
    })
}

/// Decides a constraint whose formulas are `true` or `false` where that
/// settles it: `Ok(None)` when every plan satisfies it, `Err(reason)` when
/// none does, `Ok(Some(c))` otherwise (unchanged).
///
/// Read over the states of a plan (the initial state at time 0 and the state
/// after each happening): `always`, `sometime` and `at end` of a constant
/// are that constant; `(within t true)` holds in the initial state when
/// `t >= 0`; `at-most-once` of a constant holds; `sometime-after`,
/// `always-within` hold when the trigger is false or the response true, and
/// fail when the trigger is true (it holds initially) and the response
/// false; `sometime-before` holds when the trigger is false and fails when
/// it is true (nothing precedes the initial state); `hold-during t0 t1`
/// holds vacuously when `t1 <= t0` and with `true`, and fails with `false`
/// when the initial state lies in `[t0, t1)`; `hold-after t false` fails
/// when `t < 0` (the initial state is after it).
pub fn settle(c: Constraint) -> Result<Option<Constraint>, &'static str> {
    use Constraint::*;
    use Formula::{False as F, True as T};
    const NEVER: &str = "it holds in no state";
    match &c {
        AtEnd(T) | Always(T) | Sometime(T) | AtMostOnce(T | F) => Ok(None),
        AtEnd(F) => Err("it is false in the final state"),
        Always(F) => Err("it is false in the initial state"),
        Sometime(F) | Within(_, F) => Err(NEVER),
        Within(t, T) if *t >= 0.0 => Ok(None),
        Within(_, T) => Err("its deadline is before the initial state"),
        SometimeAfter(F, _) | SometimeAfter(_, T) => Ok(None),
        AlwaysWithin(_, F, _) | AlwaysWithin(_, _, T) => Ok(None),
        SometimeAfter(T, F) | AlwaysWithin(_, T, F) => {
            Err("its trigger holds initially and its response never")
        }
        SometimeBefore(F, _) => Ok(None),
        SometimeBefore(T, _) => {
            Err("its trigger holds in the initial state, which nothing precedes")
        }
        HoldDuring(t0, t1, _) if *t1 <= *t0 => Ok(None),
        HoldDuring(_, _, T) | HoldAfter(_, T) => Ok(None),
        HoldDuring(t0, t1, F) if *t0 <= 0.0 && 0.0 < *t1 => {
            Err("it is false in the initial state, which lies in its interval")
        }
        HoldAfter(t, F) if *t < 0.0 => {
            Err("it is false in the initial state, which lies after its time")
        }
        _ => Ok(Some(c)),
    }
}

/// For `finish`, once literals on facts that nothing can make true are
/// decided (`before` became `after`): `after` [`settle`]d, or
/// [`GroundError::Unsolvable`] naming `before` (rendered with `fact` and
/// `var`, the names of provisional ids) when no plan can satisfy it.
pub fn settle_decided(
    before: &Constraint,
    after: Constraint,
    fact: &dyn Fn(FactId) -> String,
    var: &dyn Fn(VarId) -> String,
) -> Result<Option<Constraint>, GroundError> {
    settle(after).map_err(|why| GroundError::Unsolvable {
        goal: format!(
            "constraint {} ({why}, even when deletes are ignored)",
            show_ground(before, fact, var)
        ),
    })
}

/// A ground constraint in PDDL3 syntax, facts and variables named by the callers.
pub fn show_ground(
    c: &Constraint,
    fact: &dyn Fn(FactId) -> String,
    var: &dyn Fn(VarId) -> String,
) -> String {
    let f = |x: &Formula| show_formula(x, fact, var, 0);
    match c {
        Constraint::AtEnd(a) => format!("(at end {})", f(a)),
        Constraint::Always(a) => format!("(always {})", f(a)),
        Constraint::Sometime(a) => format!("(sometime {})", f(a)),
        Constraint::Within(t, a) => format!("(within {t} {})", f(a)),
        Constraint::AtMostOnce(a) => format!("(at-most-once {})", f(a)),
        Constraint::SometimeAfter(a, b) => format!("(sometime-after {} {})", f(a), f(b)),
        Constraint::SometimeBefore(a, b) => format!("(sometime-before {} {})", f(a), f(b)),
        Constraint::AlwaysWithin(t, a, b) => {
            format!("(always-within {t} {} {})", f(a), f(b))
        }
        Constraint::HoldDuring(t0, t1, a) => format!("(hold-during {t0} {t1} {})", f(a)),
        Constraint::HoldAfter(t, a) => format!("(hold-after {t} {})", f(a)),
    }
}

fn show_formula(
    f: &Formula,
    fact: &dyn Fn(FactId) -> String,
    var: &dyn Fn(VarId) -> String,
    depth: usize,
) -> String {
    if depth > MAX_DEPTH {
        return "...".into();
    }
    let list = |kw: &str, v: &[Formula]| {
        let parts: Vec<String> = v
            .iter()
            .map(|g| show_formula(g, fact, var, depth + 1))
            .collect();
        format!("({kw} {})", parts.join(" "))
    };
    match f {
        Formula::True => "(and)".into(),
        Formula::False => "(or)".into(),
        Formula::Fact(x) => fact(*x),
        Formula::NotFact(x) => format!("(not {})", fact(*x)),
        Formula::Num(n) => {
            let e = &n.expr;
            let mut parts: Vec<String> = Vec::new();
            if e.constant != 0.0 {
                parts.push(format!("{}", e.constant));
            }
            if e.duration != 0.0 {
                parts.push(format!("(* {} ?duration)", e.duration));
            }
            for &(v, c) in &e.terms {
                parts.push(if c == 1.0 {
                    var(v)
                } else {
                    format!("(* {c} {})", var(v))
                });
            }
            if let Some(x) = &e.nonlinear {
                parts.push(show_expr(x, var, depth + 1));
            }
            let lhs = match parts.len() {
                0 => "0".to_string(),
                1 => parts.remove(0),
                _ => format!("(+ {})", parts.join(" ")),
            };
            format!("({} {lhs} 0)", n.op.symbol())
        }
        Formula::And(v) => list("and", v),
        Formula::Or(v) => list("or", v),
    }
}

fn show_expr(e: &Expr, var: &dyn Fn(VarId) -> String, depth: usize) -> String {
    if depth > MAX_DEPTH {
        return "...".into();
    }
    match e {
        Expr::Const(c) => format!("{c}"),
        Expr::Var(v) => var(*v),
        Expr::Duration => "?duration".into(),
        Expr::Neg(x) => format!("(- {})", show_expr(x, var, depth + 1)),
        Expr::Bin(op, a, b) => {
            let op = match op {
                XOp::Add => "+",
                XOp::Sub => "-",
                XOp::Mul => "*",
                XOp::Div => "/",
            };
            format!(
                "({op} {} {})",
                show_expr(a, var, depth + 1),
                show_expr(b, var, depth + 1)
            )
        }
    }
}

/// The lifted constraint with its variables bound, for messages:
/// `(sometime (p a))`.
fn show_kind(inst: &Inst<'_>, k: &LConKind, b: &[ObjId]) -> String {
    let s = |c: &LCond| show_cond(inst, c, b, 0);
    match k {
        LConKind::AtEnd(a) => format!("(at end {})", s(a)),
        LConKind::Always(a) => format!("(always {})", s(a)),
        LConKind::Sometime(a) => format!("(sometime {})", s(a)),
        LConKind::Within(t, a) => format!("(within {t} {})", s(a)),
        LConKind::AtMostOnce(a) => format!("(at-most-once {})", s(a)),
        LConKind::SometimeAfter(a, c) => format!("(sometime-after {} {})", s(a), s(c)),
        LConKind::SometimeBefore(a, c) => format!("(sometime-before {} {})", s(a), s(c)),
        LConKind::AlwaysWithin(t, a, c) => format!("(always-within {t} {} {})", s(a), s(c)),
        LConKind::HoldDuring(t0, t1, a) => format!("(hold-during {t0} {t1} {})", s(a)),
        LConKind::HoldAfter(t, a) => format!("(hold-after {t} {})", s(a)),
    }
}

fn show_term(inst: &Inst<'_>, t: &LTerm, b: &[ObjId]) -> String {
    match *t {
        LTerm::Obj(o) => inst.u.name(o).to_string(),
        LTerm::Var(v) => match b.get(v as usize) {
            Some(&o) => inst.u.name(o).to_string(),
            None => "?".into(),
        },
    }
}

fn show_atom(inst: &Inst<'_>, a: &LAtom, b: &[ObjId]) -> String {
    let head = inst
        .l
        .preds
        .get(a.pred as usize)
        .map_or("?", |p| p.name.orig.as_str());
    let mut s = format!("({head}");
    for t in &a.args {
        s.push(' ');
        s.push_str(&show_term(inst, t, b));
    }
    s.push(')');
    s
}

fn show_num(inst: &Inst<'_>, e: &LNum, b: &[ObjId], depth: usize) -> String {
    if depth > MAX_DEPTH {
        return "...".into();
    }
    match e {
        LNum::Const(c) => format!("{c}"),
        LNum::Fluent(f) => {
            let head = inst
                .l
                .funcs
                .get(f.func as usize)
                .map_or("?", |x| x.name.orig.as_str());
            let mut s = format!("({head}");
            for t in &f.args {
                s.push(' ');
                s.push_str(&show_term(inst, t, b));
            }
            s.push(')');
            s
        }
        LNum::Op(op, args) => {
            let mut s = format!("({}", op.symbol());
            for a in args {
                s.push(' ');
                s.push_str(&show_num(inst, a, b, depth + 1));
            }
            s.push(')');
            s
        }
        LNum::Neg(x) => format!("(- {})", show_num(inst, x, b, depth + 1)),
        LNum::Duration => "?duration".into(),
        LNum::TotalTime => "total-time".into(),
    }
}

fn show_cond(inst: &Inst<'_>, c: &LCond, b: &[ObjId], depth: usize) -> String {
    if depth > MAX_DEPTH {
        return "...".into();
    }
    let list = |kw: &str, v: &[LCond]| {
        let parts: Vec<String> = v.iter().map(|x| show_cond(inst, x, b, depth + 1)).collect();
        format!("({kw} {})", parts.join(" "))
    };
    match c {
        LCond::True => "(and)".into(),
        LCond::False => "(or)".into(),
        LCond::Lit { atom, pos: true } => show_atom(inst, atom, b),
        LCond::Lit { atom, pos: false } => format!("(not {})", show_atom(inst, atom, b)),
        LCond::Eq { a, b: y, pos } => {
            let e = format!("(= {} {})", show_term(inst, a, b), show_term(inst, y, b));
            if *pos {
                e
            } else {
                format!("(not {e})")
            }
        }
        LCond::Cmp { op, lhs, rhs, .. } => format!(
            "({} {} {})",
            op.symbol(),
            show_num(inst, lhs, b, depth + 1),
            show_num(inst, rhs, b, depth + 1)
        ),
        LCond::And(v) => list("and", v),
        LCond::Or(v) => list("or", v),
        LCond::Forall(_, x) => format!("(forall ... {})", show_cond(inst, x, b, depth + 1)),
        LCond::Exists(_, x) => format!("(exists ... {})", show_cond(inst, x, b, depth + 1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{CompOp, LinExpr, NumCond};

    fn p() -> Formula {
        Formula::Fact(FactId(0))
    }

    #[test]
    fn settle_decides_constants_by_operator() {
        use Constraint::*;
        use Formula::{False as F, True as T};
        let dropped = [
            AtEnd(T),
            Always(T),
            Sometime(T),
            Within(0.0, T),
            AtMostOnce(T),
            AtMostOnce(F),
            SometimeAfter(F, p()),
            SometimeAfter(p(), T),
            SometimeBefore(F, p()),
            AlwaysWithin(2.0, F, p()),
            AlwaysWithin(2.0, p(), T),
            HoldDuring(3.0, 3.0, F),
            HoldDuring(1.0, 3.0, T),
            HoldAfter(5.0, T),
        ];
        for c in dropped {
            assert_eq!(settle(c.clone()), Ok(None), "{c:?}");
        }
        let impossible = [
            AtEnd(F),
            Always(F),
            Sometime(F),
            Within(10.0, F),
            Within(-1.0, T),
            SometimeAfter(T, F),
            SometimeBefore(T, p()),
            AlwaysWithin(2.0, T, F),
            HoldDuring(0.0, 3.0, F),
            HoldAfter(-1.0, F),
        ];
        for c in impossible {
            assert!(settle(c.clone()).is_err(), "{c:?}");
        }
        let kept = [
            Always(p()),
            SometimeBefore(p(), T),
            SometimeBefore(p(), F),
            SometimeAfter(T, p()),
            AlwaysWithin(1.0, T, p()),
            HoldDuring(1.0, 3.0, F),
            HoldAfter(0.0, F),
            Always(Formula::Num(NumCond {
                expr: LinExpr::constant(1.0),
                op: CompOp::Ge,
            })),
        ];
        for c in kept {
            assert_eq!(settle(c.clone()), Ok(Some(c.clone())), "{c:?}");
        }
    }

    #[test]
    fn settle_decided_names_the_constraint_before_deciding() {
        let fact = |f: FactId| format!("(p o{})", f.0);
        let var = |v: VarId| format!("(f o{})", v.0);
        let num = Formula::Num(NumCond {
            expr: LinExpr {
                constant: -3.0,
                terms: vec![(VarId(1), 2.0)],
                nonlinear: Some(Box::new(Expr::Bin(
                    XOp::Mul,
                    Box::new(Expr::Var(VarId(0))),
                    Box::new(Expr::Var(VarId(0))),
                ))),
                ..LinExpr::default()
            },
            op: CompOp::Le,
        });
        let before = Constraint::Sometime(Formula::And(vec![Formula::Fact(FactId(4)), num]));
        match settle_decided(&before, Constraint::Sometime(Formula::False), &fact, &var) {
            Err(GroundError::Unsolvable { goal }) => assert_eq!(
                goal,
                "constraint (sometime (and (p o4) (<= (+ -3 (* 2 (f o1)) (* (f o0) (f o0))) 0))) \
                 (it holds in no state, even when deletes are ignored)"
            ),
            other => panic!("{other:?}"),
        }
        let before = Constraint::Always(Formula::NotFact(FactId(2)));
        assert_eq!(
            settle_decided(&before, Constraint::Always(Formula::True), &fact, &var),
            Ok(None)
        );
        let kept = Constraint::HoldAfter(3.0, Formula::Fact(FactId(1)));
        assert_eq!(
            settle_decided(&kept, kept.clone(), &fact, &var),
            Ok(Some(kept.clone()))
        );
    }
}
