//! PDDL3 preferences, rewritten in the syntax tree before grounding so that
//! the rest of the grounder sees only constructs it already handles:
//!
//! - the metric must be linear in every `(is-violated p)`; its coefficient
//!   is the *weight* of `p` (what one violated instance adds to the metric
//!   expression). `(is-violated p)` itself becomes the counter fluent
//!   `(tplan-violated-p)` when `p` names a precondition preference, and 0
//!   otherwise; the violations judged at the end are added by the search
//!   from [`crate::task::Task::soft_goals`];
//! - a precondition preference `(preference p φ)` (in an action's
//!   precondition, or at start / at end in a durative action's condition,
//!   also under `forall`) is removed from the condition and becomes the
//!   conditional effect `(when (not φ) (increase (tplan-violated-p) 1))` at
//!   the same time point, under the same `forall`s: each application whose
//!   preference condition is false counts one per violated instance, as VAL
//!   counts them;
//! - a goal preference `(preference p φ)` becomes the constraint preference
//!   `(preference p (at end φ))` (under the goal's `forall`s), judged in the
//!   final state;
//! - constraint preferences stay in `:constraints` and are ground by
//!   [`super::constraints`] as soft constraints.
//!
//! Preferences that the metric does not read (anonymous ones, or named ones
//! with weight 0) cannot change a plan's value and are dropped. Refused by
//! name: a preference under `or`, `not`, `imply` or `exists`, one on an
//! `over all` condition, one nested in another, one over a conjunction of
//! constraints, and a metric not linear in `is-violated`.

use super::GroundError;
use pddl::ast::*;
use pddl::{Span, Symbol};
use rustc_hash::FxHashMap;

/// The prefix of the counter fluent of a precondition preference.
pub const COUNTER_PREFIX: &str = "tplan-violated-";

/// The domain and problem without preferences, and the weight of each
/// preference name the metric reads.
pub struct Rewritten {
    pub domain: Domain,
    pub problem: Problem,
    pub weights: FxHashMap<Symbol, f64>,
}

/// `None` when neither file has a preference nor the metric an `is-violated`.
pub fn rewrite(d: &Domain, p: &Problem) -> Result<Option<Rewritten>, GroundError> {
    let in_metric = p.metric().is_some_and(|m| reads_violations(&m.expr));
    let any = in_metric
        || d.actions
            .iter()
            .any(|a| a.precondition.as_ref().is_some_and(gd_has_pref))
        || d.durative_actions
            .iter()
            .any(|a| a.condition.as_ref().is_some_and(dur_has_pref))
        || p.goal.as_ref().is_some_and(gd_has_pref)
        || [&d.constraints, &p.constraints]
            .into_iter()
            .any(|c| c.as_ref().is_some_and(con_has_pref));
    if !any {
        return Ok(None);
    }
    let mut weights = FxHashMap::default();
    if let Some(m) = p.metric() {
        linear_weights(&m.expr, 1.0, &mut weights)?;
    }
    let weight = |n: &Option<Name>| {
        n.and_then(|n| weights.get(&n.sym).copied())
            .filter(|w| *w != 0.0)
    };
    let mut domain = d.clone();
    let mut problem = p.clone();
    let mut counters: Vec<Name> = Vec::new();
    let counter_of = |n: Name, counters: &mut Vec<Name>| -> FluentTerm {
        if !counters.iter().any(|c| c.sym == n.sym) {
            counters.push(n);
        }
        counter(n, n.span)
    };
    for a in &mut domain.actions {
        let Some(pre) = &a.precondition else { continue };
        if !gd_has_pref(pre) {
            continue;
        }
        let mut found = Vec::new();
        a.precondition = Some(strip_gd(pre, &[], &mut found)?);
        let mut extra = Vec::new();
        for f in found {
            if weight(&f.name).is_none() {
                continue;
            }
            let name = f.name.expect("weighted preferences are named");
            let fl = counter_of(name, &mut counters);
            let body = tolerant_gd(&f.body);
            extra.push(quantified_effect(&f.vars, count_effect(&body, fl, f.span)));
        }
        if !extra.is_empty() {
            let span = a.span;
            let mut parts: Vec<Effect> = a.effect.take().into_iter().collect();
            parts.extend(extra);
            a.effect = Some(Effect {
                kind: EffectKind::And(parts),
                span,
            });
        }
    }
    for a in &mut domain.durative_actions {
        let Some(cond) = &a.condition else { continue };
        if !dur_has_pref(cond) {
            continue;
        }
        let mut found = Vec::new();
        a.condition = Some(strip_dur(cond, &[], &mut found)?);
        let mut extra = Vec::new();
        for (t, f) in found {
            if weight(&f.name).is_none() {
                continue;
            }
            let name = f.name.expect("weighted preferences are named");
            let fl = counter_of(name, &mut counters);
            let span = f.span;
            let when = DurEffect {
                kind: DurEffectKind::When(
                    DurGd {
                        kind: DurGdKind::At(t, not(&tolerant_gd(&f.body))),
                        span,
                    },
                    Box::new(DurEffect {
                        kind: DurEffectKind::At(t, increase_one(fl, span)),
                        span,
                    }),
                ),
                span,
            };
            extra.push(if f.vars.is_empty() {
                when
            } else {
                DurEffect {
                    kind: DurEffectKind::Forall(f.vars.clone(), Box::new(when)),
                    span,
                }
            });
        }
        if !extra.is_empty() {
            let span = a.span;
            let mut parts: Vec<DurEffect> = a.effect.take().into_iter().collect();
            parts.extend(extra);
            a.effect = Some(DurEffect {
                kind: DurEffectKind::And(parts),
                span,
            });
        }
    }
    let mut moved = Vec::new();
    if let Some(goal) = &problem.goal {
        if gd_has_pref(goal) {
            let mut found = Vec::new();
            let hard = strip_gd(goal, &[], &mut found)?;
            problem.goal = Some(hard);
            for f in found {
                if weight(&f.name).is_none() {
                    continue;
                }
                let span = f.span;
                let mut c = Con {
                    kind: ConKind::Preference(
                        f.name,
                        Box::new(Con {
                            kind: ConKind::AtEnd(f.body),
                            span,
                        }),
                    ),
                    span,
                };
                if !f.vars.is_empty() {
                    c = Con {
                        kind: ConKind::Forall(f.vars, Box::new(c)),
                        span,
                    };
                }
                moved.push(c);
            }
        }
    }
    domain.constraints = domain
        .constraints
        .as_ref()
        .map(|c| keep_weighted(c, &weight))
        .transpose()?
        .flatten();
    let mut cons: Vec<Con> = problem
        .constraints
        .as_ref()
        .map(|c| keep_weighted(c, &weight))
        .transpose()?
        .flatten()
        .into_iter()
        .collect();
    cons.extend(moved);
    problem.constraints = match cons.len() {
        0 => None,
        1 => cons.pop(),
        _ => Some(Con {
            kind: ConKind::And(cons),
            span: problem.span,
        }),
    };
    if let Some(m) = problem.metrics.last_mut() {
        let names: Vec<Symbol> = counters.iter().map(|n| n.sym).collect();
        replace_violations(&mut m.expr, &names);
    }
    for n in &counters {
        domain.functions.push(FunctionDecl {
            name: counter(*n, n.span).func,
            params: Vec::new(),
            ty: FunctionType::Number,
            span: n.span,
        });
        problem.init.push(InitElem {
            kind: InitKind::NumAssign(counter(*n, n.span), 0.0),
            span: n.span,
        });
    }
    Ok(Some(Rewritten {
        domain,
        problem,
        weights,
    }))
}

/// A preference found in a condition: its name, the `forall` variables
/// around it, its condition.
struct Found {
    name: Option<Name>,
    vars: Vec<Typed>,
    body: Gd,
    span: Span,
}

fn counter(n: Name, span: Span) -> FluentTerm {
    FluentTerm {
        func: Name::new(&format!("{COUNTER_PREFIX}{}", n.orig.as_str()), span),
        args: Args::new(),
        span,
    }
}

fn not(g: &Gd) -> Gd {
    Gd {
        kind: GdKind::Not(Box::new(g.clone())),
        span: g.span,
    }
}

fn increase_one(f: FluentTerm, span: Span) -> Effect {
    Effect {
        kind: EffectKind::Assign(
            AssignOp::Increase,
            f,
            NumExpr {
                kind: NumExprKind::Number(1.0),
                span,
            },
        ),
        span,
    }
}

/// `(when (not φ) (increase (counter) 1))`.
fn count_effect(body: &Gd, f: FluentTerm, span: Span) -> Effect {
    Effect {
        kind: EffectKind::When(not(body), Box::new(increase_one(f, span))),
        span,
    }
}

/// `g` with its comparisons read as VAL reads them (with the tolerance
/// [`crate::constraints::VAL_TOLERANCE`]): `(> a b)` becomes
/// `(> a (- b t))`, `(= a b)` becomes `(and (> a (- b t)) (< a (+ b t)))`.
fn tolerant_gd(g: &Gd) -> Gd {
    let span = g.span;
    let wrap = |kind| Gd { kind, span };
    let shift = |e: &NumExpr, op: BinOp| NumExpr {
        kind: NumExprKind::Op(
            op,
            vec![
                e.clone(),
                NumExpr {
                    kind: NumExprKind::Number(crate::constraints::VAL_TOLERANCE),
                    span: e.span,
                },
            ],
        ),
        span: e.span,
    };
    let below = |e: &NumExpr| shift(e, BinOp::Sub);
    let above = |e: &NumExpr| shift(e, BinOp::Add);
    match &g.kind {
        GdKind::Compare(op, a, b) => match op {
            CompOp::Gt | CompOp::Ge => wrap(GdKind::Compare(*op, a.clone(), below(b))),
            CompOp::Lt | CompOp::Le => wrap(GdKind::Compare(*op, a.clone(), above(b))),
            CompOp::Eq => wrap(GdKind::And(vec![
                wrap(GdKind::Compare(CompOp::Gt, a.clone(), below(b))),
                wrap(GdKind::Compare(CompOp::Lt, a.clone(), above(b))),
            ])),
        },
        GdKind::And(xs) => wrap(GdKind::And(xs.iter().map(tolerant_gd).collect())),
        GdKind::Or(xs) => wrap(GdKind::Or(xs.iter().map(tolerant_gd).collect())),
        GdKind::Not(x) => wrap(GdKind::Not(Box::new(tolerant_gd(x)))),
        GdKind::Imply(a, b) => wrap(GdKind::Imply(
            Box::new(tolerant_gd(a)),
            Box::new(tolerant_gd(b)),
        )),
        GdKind::Exists(v, x) => wrap(GdKind::Exists(v.clone(), Box::new(tolerant_gd(x)))),
        GdKind::Forall(v, x) => wrap(GdKind::Forall(v.clone(), Box::new(tolerant_gd(x)))),
        _ => g.clone(),
    }
}

fn quantified_effect(vars: &[Typed], e: Effect) -> Effect {
    if vars.is_empty() {
        return e;
    }
    let span = e.span;
    Effect {
        kind: EffectKind::Forall(vars.to_vec(), Box::new(e)),
        span,
    }
}

fn unsupported(what: &str, span: Span) -> GroundError {
    GroundError::unsupported(format!("PDDL3 preferences ({what})"), span)
}

/// `g` without its preferences (each replaced by `true`), collected into
/// `found` with the `forall` variables around them.
fn strip_gd(g: &Gd, vars: &[Typed], found: &mut Vec<Found>) -> Result<Gd, GroundError> {
    let kind = match &g.kind {
        GdKind::And(xs) => GdKind::And(
            xs.iter()
                .map(|x| strip_gd(x, vars, found))
                .collect::<Result<_, _>>()?,
        ),
        GdKind::Forall(vs, body) if gd_has_pref(body) => {
            let mut inner = vars.to_vec();
            inner.extend(vs.iter().cloned());
            GdKind::Forall(vs.clone(), Box::new(strip_gd(body, &inner, found)?))
        }
        GdKind::Preference(name, body) => {
            if gd_has_pref(body) {
                return Err(unsupported("a preference inside another", g.span));
            }
            found.push(Found {
                name: *name,
                vars: vars.to_vec(),
                body: (**body).clone(),
                span: g.span,
            });
            GdKind::And(Vec::new())
        }
        _ if gd_has_pref(g) => {
            return Err(unsupported(
                "a preference under `or`, `not`, `imply` or `exists`",
                g.span,
            ))
        }
        other => other.clone(),
    };
    Ok(Gd { kind, span: g.span })
}

/// A durative condition without its preferences, collected with their time
/// point: `(preference p (at t φ))` is a preference on `φ` at `t`.
fn strip_dur(
    g: &DurGd,
    vars: &[Typed],
    found: &mut Vec<(TimeSpec, Found)>,
) -> Result<DurGd, GroundError> {
    let kind = match &g.kind {
        DurGdKind::And(xs) => DurGdKind::And(
            xs.iter()
                .map(|x| strip_dur(x, vars, found))
                .collect::<Result<_, _>>()?,
        ),
        DurGdKind::Forall(vs, body) if dur_has_pref(body) => {
            let mut inner = vars.to_vec();
            inner.extend(vs.iter().cloned());
            DurGdKind::Forall(vs.clone(), Box::new(strip_dur(body, &inner, found)?))
        }
        DurGdKind::At(_, gd) if gd_has_pref(gd) => return Err(unsupported(
            "a preference inside `at start`/`at end`; PDDL3 writes `(preference p (at start φ))`, \
                 and VAL refuses this form",
            g.span,
        )),
        DurGdKind::OverAll(gd) if gd_has_pref(gd) => {
            return Err(unsupported(
                "a preference on an `over all` condition",
                g.span,
            ))
        }
        DurGdKind::Preference(name, body) => {
            let (t, body) = timed_body(body, g.span)?;
            found.push((
                t,
                Found {
                    name: *name,
                    vars: vars.to_vec(),
                    body,
                    span: g.span,
                },
            ));
            DurGdKind::And(Vec::new())
        }
        other => other.clone(),
    };
    Ok(DurGd { kind, span: g.span })
}

/// The single time point and condition of a durative preference's body.
fn timed_body(body: &DurGd, span: Span) -> Result<(TimeSpec, Gd), GroundError> {
    match &body.kind {
        DurGdKind::At(t, gd) if !gd_has_pref(gd) => Ok((*t, gd.clone())),
        DurGdKind::Forall(vs, inner) => {
            let (t, gd) = timed_body(inner, span)?;
            let s = gd.span;
            Ok((
                t,
                Gd {
                    kind: GdKind::Forall(vs.clone(), Box::new(gd)),
                    span: s,
                },
            ))
        }
        DurGdKind::OverAll(_) => Err(unsupported("a preference on an `over all` condition", span)),
        _ => Err(unsupported(
            "a durative preference over more than one time point, or nested",
            span,
        )),
    }
}

/// `c` with the preferences the metric does not weigh removed (`None` when
/// nothing is left). A weighted preference must hold one constraint.
fn keep_weighted(
    c: &Con,
    weight: &dyn Fn(&Option<Name>) -> Option<f64>,
) -> Result<Option<Con>, GroundError> {
    Ok(match &c.kind {
        ConKind::And(xs) => {
            let mut kept = Vec::new();
            for x in xs {
                kept.extend(keep_weighted(x, weight)?);
            }
            Some(Con {
                kind: ConKind::And(kept),
                span: c.span,
            })
        }
        ConKind::Forall(vs, inner) => keep_weighted(inner, weight)?.map(|inner| Con {
            kind: ConKind::Forall(vs.clone(), Box::new(inner)),
            span: c.span,
        }),
        ConKind::Preference(name, inner) => {
            if matches!(
                inner.kind,
                ConKind::And(_) | ConKind::Forall(..) | ConKind::Preference(..)
            ) {
                return Err(unsupported(
                    "a preference over a conjunction, quantifier or preference of constraints",
                    c.span,
                ));
            }
            weight(name).map(|_| c.clone())
        }
        _ => Some(c.clone()),
    })
}

fn gd_has_pref(g: &Gd) -> bool {
    match &g.kind {
        GdKind::Preference(..) => true,
        GdKind::And(xs) | GdKind::Or(xs) => xs.iter().any(gd_has_pref),
        GdKind::Not(x) | GdKind::Exists(_, x) | GdKind::Forall(_, x) => gd_has_pref(x),
        GdKind::Imply(a, b) => gd_has_pref(a) || gd_has_pref(b),
        GdKind::Atom(_) | GdKind::Equality(..) | GdKind::Compare(..) => false,
    }
}

fn dur_has_pref(g: &DurGd) -> bool {
    match &g.kind {
        DurGdKind::Preference(..) => true,
        DurGdKind::And(xs) => xs.iter().any(dur_has_pref),
        DurGdKind::Forall(_, x) => dur_has_pref(x),
        DurGdKind::At(_, gd) | DurGdKind::OverAll(gd) => gd_has_pref(gd),
    }
}

fn con_has_pref(c: &Con) -> bool {
    match &c.kind {
        ConKind::Preference(..) => true,
        ConKind::And(xs) => xs.iter().any(con_has_pref),
        ConKind::Forall(_, x) => con_has_pref(x),
        _ => false,
    }
}

fn reads_violations(e: &NumExpr) -> bool {
    match &e.kind {
        NumExprKind::IsViolated(_) => true,
        NumExprKind::Op(_, xs) => xs.iter().any(reads_violations),
        NumExprKind::Neg(x) => reads_violations(x),
        _ => false,
    }
}

/// The value of an expression made of numbers only.
fn constant(e: &NumExpr) -> Option<f64> {
    match &e.kind {
        NumExprKind::Number(v) => Some(*v),
        NumExprKind::Neg(x) => constant(x).map(|v| -v),
        NumExprKind::Op(op, xs) => {
            let vals: Option<Vec<f64>> = xs.iter().map(constant).collect();
            let vals = vals?;
            let (first, rest) = vals.split_first()?;
            Some(rest.iter().fold(*first, |acc, v| match op {
                BinOp::Add => acc + v,
                BinOp::Sub => acc - v,
                BinOp::Mul => acc * v,
                BinOp::Div => acc / v,
            }))
        }
        _ => None,
    }
}

/// Adds `factor` times the coefficient of every `(is-violated p)` in `e`
/// to `out`; refuses a metric that is not linear in them.
fn linear_weights(
    e: &NumExpr,
    factor: f64,
    out: &mut FxHashMap<Symbol, f64>,
) -> Result<(), GroundError> {
    let nonlinear = || {
        unsupported(
            "`is-violated` multiplied by or dividing a non-constant expression in the metric",
            e.span,
        )
    };
    match &e.kind {
        NumExprKind::IsViolated(n) => *out.entry(n.sym).or_insert(0.0) += factor,
        NumExprKind::Neg(x) => linear_weights(x, -factor, out)?,
        NumExprKind::Op(BinOp::Add, xs) => {
            for x in xs {
                linear_weights(x, factor, out)?;
            }
        }
        NumExprKind::Op(BinOp::Sub, xs) => {
            for (i, x) in xs.iter().enumerate() {
                linear_weights(x, if i == 0 { factor } else { -factor }, out)?;
            }
        }
        NumExprKind::Op(BinOp::Mul, xs) => {
            let with: Vec<&NumExpr> = xs.iter().filter(|x| reads_violations(x)).collect();
            match with.as_slice() {
                [] => {}
                [one] => {
                    let mut scale = factor;
                    for x in xs.iter().filter(|x| !reads_violations(x)) {
                        scale *= constant(x).ok_or_else(nonlinear)?;
                    }
                    linear_weights(one, scale, out)?;
                }
                _ => return Err(nonlinear()),
            }
        }
        NumExprKind::Op(BinOp::Div, xs) => {
            if xs.iter().skip(1).any(reads_violations) {
                return Err(nonlinear());
            }
            if let Some((num, dens)) = xs.split_first() {
                if reads_violations(num) {
                    let mut scale = factor;
                    for d in dens {
                        scale /= constant(d).ok_or_else(nonlinear)?;
                    }
                    linear_weights(num, scale, out)?;
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// `(is-violated p)` becomes the counter of `p` when it has one, else 0.
fn replace_violations(e: &mut NumExpr, counters: &[Symbol]) {
    match &mut e.kind {
        NumExprKind::IsViolated(n) => {
            e.kind = if counters.contains(&n.sym) {
                NumExprKind::Fluent(counter(*n, e.span))
            } else {
                NumExprKind::Number(0.0)
            };
        }
        NumExprKind::Op(_, xs) => xs.iter_mut().for_each(|x| replace_violations(x, counters)),
        NumExprKind::Neg(x) => replace_violations(x, counters),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(domain: &str, problem: &str) -> (Domain, Problem) {
        let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).expect("domain");
        let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).expect("problem");
        (d, p)
    }

    #[test]
    fn weights_are_the_metric_coefficients() {
        let (d, p) = parse(
            "(define (domain w) (:predicates (a)) (:action x :parameters () :precondition (and) :effect (a)))",
            "(define (problem w1) (:domain w) (:init) (:goal (and (preference g (a))))
               (:metric maximize (+ (* 11.8 (- 1 (is-violated g))) (/ (* 2 (is-violated h)) 4))))",
        );
        let r = rewrite(&d, &p).unwrap().unwrap();
        assert_eq!(r.weights[&Symbol::intern_lower("g")], -11.8);
        assert_eq!(r.weights[&Symbol::intern_lower("h")], 0.5);
        // The goal preference moved to the constraints; the goal is empty.
        assert!(matches!(
            r.problem.constraints.as_ref().map(|c| &c.kind),
            Some(ConKind::Preference(Some(_), _))
        ));
    }

    #[test]
    fn a_metric_not_linear_in_violations_is_refused_by_name() {
        let (d, p) = parse(
            "(define (domain w) (:predicates (a)) (:action x :parameters () :precondition (and) :effect (a)))",
            "(define (problem w1) (:domain w) (:init) (:goal (and (preference g (a))))
               (:metric minimize (* (is-violated g) (is-violated g))))",
        );
        let e = rewrite(&d, &p).err().expect("refused").to_string();
        assert!(e.contains("is-violated"), "{e}");
    }
}
