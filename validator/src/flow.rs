//! Continuous change over one interval between happenings, as polynomials.
//!
//! A *flow* is one active continuous effect `(increase f (* #t e))` (or
//! `decrease`) of a running durative action or an active PDDL+ process. Over
//! the interval the rate `e` may read fluents that themselves change; then
//! `f(τ) = f(0) ± ∫_0^τ e(s) ds` with `e` evaluated on the trajectories of
//! the fluents it reads. Fluents are solved in dependency order, so the
//! result is exact polynomial change (VAL's `Polynomial` representation).
//! A cycle (a rate that reads, directly or through other rates, the fluent it
//! changes) is exponential or worse change, which VAL approximates; it is
//! refused by name.

use crate::eval::{Env, Eval, EvalError};
use crate::poly::{Poly, MAX_DEGREE};
use crate::world::FluentId;
use pddl::ast::{BinOp, NumExpr, NumExprKind};
use rustc_hash::FxHashMap;

/// Who owns a flow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// A running durative step (0-based step index).
    Step(usize),
    /// An active ground PDDL+ process (index into the ground processes).
    Process(usize),
}

/// One active continuous effect.
#[derive(Clone, Debug)]
pub struct Flow<'a> {
    pub owner: Owner,
    pub fluent: FluentId,
    /// +1 for `increase`, -1 for `decrease`.
    pub sign: f64,
    /// The expression as written (it contains `#t`).
    pub expr: &'a NumExpr,
    pub env: Env,
}

/// The value of every changing fluent over the interval, as `τ ↦ p(τ)`.
pub type Traj = FxHashMap<FluentId, Poly>;

/// A numeric expression as a polynomial in τ: fluents in `traj` are their
/// trajectories, every other fluent is its (constant) value in the state.
/// Every fluent read is pushed onto `reads`.
pub fn poly_num(
    ev: &mut Eval<'_, '_>,
    e: &NumExpr,
    env: &Env,
    traj: &Traj,
    reads: &mut Vec<FluentId>,
) -> Result<Poly, EvalError> {
    match &e.kind {
        NumExprKind::Fluent(f) => {
            let id = ev.fluent_id(f, env)?;
            reads.push(id);
            if let Some(p) = traj.get(&id) {
                return Ok(p.clone());
            }
            ev.state
                .value(id)
                .map(Poly::constant)
                .ok_or_else(|| EvalError::Undefined(ev.w.fluent_text(id)))
        }
        NumExprKind::Op(op, args) => {
            let Some((first, rest)) = args.split_first() else {
                return Err(EvalError::Input(format!(
                    "({}) without operands",
                    op.symbol()
                )));
            };
            let mut acc = poly_num(ev, first, env, traj, reads)?;
            if rest.is_empty() && *op == BinOp::Sub {
                return Ok(acc.scale(-1.0));
            }
            for x in rest {
                let v = poly_num(ev, x, env, traj, reads)?;
                acc = match op {
                    BinOp::Add => acc.add(&v),
                    BinOp::Sub => acc.sub(&v),
                    BinOp::Mul => acc.mul(&v),
                    BinOp::Div => {
                        if !v.is_constant() {
                            return Err(EvalError::Unsupported(
                                "continuous change divided by a continuously changing expression (rational, not polynomial, change)".into(),
                            ));
                        }
                        let d = v.value_at(0.0);
                        if d == 0.0 {
                            return Err(EvalError::DivZero(format!(
                                "{} / 0",
                                crate::text::num(acc.value_at(0.0))
                            )));
                        }
                        acc.scale(1.0 / d)
                    }
                };
            }
            Ok(acc)
        }
        NumExprKind::Neg(x) => Ok(poly_num(ev, x, env, traj, reads)?.scale(-1.0)),
        // `?duration`, `#t` (fixed by the caller through `env.ct`), and the
        // metric-only values are constants here.
        _ => ev.num(e, env).map(Poly::constant),
    }
}

/// The signed rate of a flow over the interval. The expression must be
/// linear in `#t` (`(* #t e)`); the rate is its `#t` coefficient.
fn rate(
    ev: &mut Eval<'_, '_>,
    flow: &Flow<'_>,
    traj: &Traj,
    reads: &mut Vec<FluentId>,
) -> Result<Poly, EvalError> {
    let at = |ct: f64, ev: &mut Eval<'_, '_>, reads: &mut Vec<FluentId>| {
        let mut env = flow.env.clone();
        env.ct = Some(ct);
        poly_num(ev, flow.expr, &env, traj, reads)
    };
    let p0 = at(0.0, ev, reads)?;
    let p1 = at(1.0, ev, reads)?;
    let p2 = at(2.0, ev, &mut Vec::new())?;
    if !p2.sub(&p1).approx_eq(&p1.sub(&p0)) {
        return Err(EvalError::Unsupported(format!(
            "continuous effect on {} that is not linear in #t (write it as (* #t rate))",
            ev.w.fluent_text(flow.fluent)
        )));
    }
    Ok(p1.sub(&p0).scale(flow.sign))
}

/// Solves every changing fluent's trajectory over the interval. Returns the
/// trajectories and, per flow, its rate polynomial.
pub fn trajectories(
    ev: &mut Eval<'_, '_>,
    flows: &[Flow<'_>],
) -> Result<(Traj, Vec<Poly>), EvalError> {
    let mut targets: Vec<FluentId> = Vec::new();
    for f in flows {
        if !targets.contains(&f.fluent) {
            targets.push(f.fluent);
        }
    }
    // Which changing fluents each changing fluent's rates read.
    let empty = Traj::default();
    let mut deps: FxHashMap<FluentId, Vec<FluentId>> = FxHashMap::default();
    for f in flows {
        let mut reads = Vec::new();
        rate(ev, f, &empty, &mut reads)?;
        let d = deps.entry(f.fluent).or_default();
        for r in reads {
            if targets.contains(&r) && !d.contains(&r) {
                d.push(r);
            }
        }
    }
    let order = topological(ev, &targets, &deps)?;
    let mut traj = Traj::default();
    let mut rates: Vec<Option<Poly>> = vec![None; flows.len()];
    for f in order {
        let v0 = ev
            .state
            .value(f)
            .ok_or_else(|| EvalError::Undefined(ev.w.fluent_text(f)))?;
        let mut total = Poly::constant(0.0);
        for (k, flow) in flows.iter().enumerate().filter(|(_, x)| x.fluent == f) {
            let r = rate(ev, flow, &traj, &mut Vec::new())?;
            total = total.add(&r);
            rates[k] = Some(r);
        }
        let p = Poly::constant(v0).add(&total.integral());
        if p.degree() > MAX_DEGREE {
            return Err(EvalError::Unsupported(format!(
                "continuous change of {} of degree {} in time (at most {MAX_DEGREE})",
                ev.w.fluent_text(f),
                p.degree()
            )));
        }
        traj.insert(f, p);
    }
    Ok((
        traj,
        rates.into_iter().map(Option::unwrap_or_default).collect(),
    ))
}

/// Kahn's order over the rate dependencies; a cycle is refused by name.
fn topological(
    ev: &Eval<'_, '_>,
    targets: &[FluentId],
    deps: &FxHashMap<FluentId, Vec<FluentId>>,
) -> Result<Vec<FluentId>, EvalError> {
    let mut done: Vec<FluentId> = Vec::with_capacity(targets.len());
    while done.len() < targets.len() {
        let next = targets.iter().find(|f| {
            !done.contains(f)
                && deps
                    .get(f)
                    .is_none_or(|d| d.iter().all(|x| done.contains(x)))
        });
        match next {
            Some(&f) => done.push(f),
            None => {
                let stuck: Vec<String> = targets
                    .iter()
                    .filter(|f| !done.contains(f))
                    .map(|f| ev.w.fluent_text(*f))
                    .collect();
                let what = if stuck.len() == 1 {
                    format!("the rate of {0} reads {0} itself", stuck[0])
                } else {
                    format!("the rates of {} read each other", stuck.join(", "))
                };
                return Err(EvalError::Unsupported(format!(
                    "exponential continuous change: {what} (a cycle through continuously changing fluents; VAL approximates such change numerically, tplan validates polynomial change only)"
                )));
            }
        }
    }
    Ok(done)
}

/// The non-constant polynomials `lhs - rhs` of every comparison in `g` under
/// `env` (quantifiers expanded), for root isolation. Comparisons inside
/// derived predicates are not looked into; a comparison that cannot be
/// evaluated is skipped (the ordinary evaluation reports it).
pub fn comparison_polys(
    ev: &mut Eval<'_, '_>,
    g: &pddl::ast::Gd,
    env: &Env,
    traj: &Traj,
    out: &mut Vec<Poly>,
) -> Result<(), EvalError> {
    use pddl::ast::GdKind;
    match &g.kind {
        GdKind::And(gs) | GdKind::Or(gs) => {
            for x in gs {
                comparison_polys(ev, x, env, traj, out)?;
            }
        }
        GdKind::Not(x) => comparison_polys(ev, x, env, traj, out)?,
        GdKind::Imply(a, b) => {
            comparison_polys(ev, a, env, traj, out)?;
            comparison_polys(ev, b, env, traj, out)?;
        }
        GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
            let mut e = env.clone();
            ev.for_each_binding(vars, &mut e, &mut |ev, e| {
                comparison_polys(ev, body, e, traj, out)?;
                Ok(true)
            })?;
        }
        GdKind::Compare(_, a, b) => {
            let mut reads = Vec::new();
            if let (Ok(x), Ok(y)) = (
                poly_num(ev, a, env, traj, &mut reads),
                poly_num(ev, b, env, traj, &mut reads),
            ) {
                let d = x.sub(&y);
                if !d.is_constant() {
                    out.push(d);
                }
            }
        }
        GdKind::Atom(_) | GdKind::Equality(_, _) | GdKind::Preference(_, _) => {}
    }
    Ok(())
}

/// Candidate points in `(0, end)` where the truth of a condition over the
/// polynomials `polys` can change or a comparison reaches an extreme value:
/// the roots of every polynomial and of its derivative, ascending, distinct.
pub fn critical_points(polys: &[Poly], end: f64) -> Vec<f64> {
    let mut pts: Vec<f64> = Vec::new();
    for p in polys {
        pts.extend(p.roots_in(0.0, end));
        pts.extend(p.derivative().roots_in(0.0, end));
    }
    pts.retain(|&x| x > 0.0 && x < end);
    pts.sort_by(f64::total_cmp);
    pts.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));
    pts
}
