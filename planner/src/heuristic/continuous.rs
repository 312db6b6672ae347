//! What the relaxation sees of continuous change: OPTIC's treatment, a
//! rate as an increment at the action's end bounded by rate × the action's
//! maximum duration (interval relaxation keeps both directions, so a drain
//! lowers the lower bound and a fill raises the upper one).
//!
//! The end snap also checks each invariant that reads a variable the action
//! itself changes at the value the action's own change leaves at its end
//! ([`add_invariant_shifts`]): a generator that drains 1 per second for
//! 1000 s under `(over all (>= (fuel) 0))` needs 1000 units of fuel by its
//! end, so the relaxed plan contains the refuels that supply them. For an
//! action already open, the search shows the relaxation the time the action
//! has left as its `?duration` ([`crate::search::continuous`]), so the shift
//! covers only the change still to come.

use crate::task::{AssignOp, Condition, Effects, GroundAction, LinExpr, NumCond, NumEffect, Task};
use std::borrow::Cow;

/// Duration assumed for an action without a finite upper bound.
pub const UNBOUNDED_DURATION: f64 = 1e6;

/// `a`'s end effects with each continuous effect added as an increase by
/// `rate * max duration` (the end effects unchanged without continuous effects).
pub fn end_effects_with_rates(a: &GroundAction) -> Cow<'_, Effects> {
    with_rates(a, &a.end_eff, -NONLINEAR_SPAN)
}

/// `a`'s start effects with the same increments: the change begins at the
/// start, so any part of it may have happened at any later point (a
/// generator's drain lets a refuel that needs room in the tank start
/// before the generator ends). In the interval relaxation an increment only
/// widens a variable's interval, so counting it at both ends only loosens.
pub fn start_effects_with_rates(a: &GroundAction) -> Cow<'_, Effects> {
    with_rates(a, &a.start_eff, NONLINEAR_SPAN)
}

/// `span`: how far a non-linear rate moves its variable here (up at the
/// start, down at the end: two increases of one variable in one snap would
/// cancel).
fn with_rates<'a>(a: &GroundAction, base: &'a Effects, span: f64) -> Cow<'a, Effects> {
    if a.continuous.is_empty() {
        return Cow::Borrowed(base);
    }
    let max = max_duration(a);
    let mut eff = base.clone();
    for c in &a.continuous {
        let rate = &c.rate;
        if is_nonlinear_rate(a, rate) {
            // Non-linear change the relaxation task could not average:
            // the variable may move any amount either way.
            eff.num.push(NumEffect {
                var: c.var,
                op: AssignOp::Increase,
                expr: LinExpr::constant(span),
            });
            continue;
        }
        eff.num.push(NumEffect {
            var: c.var,
            op: AssignOp::Increase,
            expr: LinExpr {
                constant: rate.constant * max,
                duration: rate.duration * max,
                terms: rate.terms.iter().map(|&(v, k)| (v, k * max)).collect(),
                nonlinear: None,
            },
        });
    }
    Cow::Owned(eff)
}

/// How far the relaxation lets a non-linear rate it cannot average move its
/// variable (up at the action's start, down at its end): far enough to reach any condition, so
/// the relaxation never calls a state a dead end for want of it (it gives
/// no guidance on how much; the search checks the change exactly).
pub const NONLINEAR_SPAN: f64 = 1e9;

/// True when `rate` is non-linear change as far as `a` alone shows: a
/// non-linear part, `?duration`, or a variable `a` itself changes
/// continuously (a rate that reads a variable another action changes is
/// seen at its value in the state, as before).
fn is_nonlinear_rate(a: &GroundAction, rate: &LinExpr) -> bool {
    !rate.is_linear()
        || rate.duration != 0.0
        || rate
            .terms
            .iter()
            .any(|&(v, _)| a.continuous.iter().any(|c| c.var == v))
}

/// A copy of `task` for the relaxation when some rate is non-linear (`None`
/// otherwise): each action with non-linear rates is run alone from the
/// initial state (its start effects applied) for its longest duration there
/// (99 % of it when the duration is an interval, so a tank emptied exactly
/// at the bound is not shown as empty), exactly as polynomials, and each
/// non-linear rate replaced by its average over that run, with that
/// duration added as a bound, and its invariants and end conditions on the
/// averaged variables dropped; an action whose run cannot be solved keeps its
/// rates (seen as moving their variables any amount). The search still
/// plans with the real task; the copy only guides it (how many refuels a
/// generator needs).
pub fn relaxation_task(task: &Task) -> Option<Task> {
    let nonlinear = |a: &GroundAction| a.continuous.iter().any(|c| is_nonlinear_rate(a, &c.rate));
    if !task.actions.iter().any(nonlinear) {
        return None;
    }
    let init: Vec<Option<f64>> = task.vars.iter().map(|v| v.init).collect();
    let mut out = task.clone();
    for a in out.actions.iter_mut().filter(|a| nonlinear(a)) {
        let Some((duration, ends)) = solo_run(a, &init) else {
            continue;
        };
        let rates: Vec<LinExpr> = a
            .continuous
            .iter()
            .map(|c| match ends.iter().find(|(v, _)| *v == c.var) {
                Some((_, change)) if is_nonlinear_rate(a, &c.rate) => {
                    LinExpr::constant(change / duration)
                }
                _ => c.rate.clone(),
            })
            .collect();
        for (c, r) in a.continuous.iter_mut().zip(rates) {
            c.rate = r;
        }
        a.duration.max.push(LinExpr::constant(duration));
        // An average rate is not the rate at every moment: invariants on
        // averaged variables would be shifted by it (a fall averaging 48 per
        // second "breaks" `d <= 100` long before it does); dropped.
        // So are its end conditions on them: only its own run supplies
        // them, which the relaxation of an open action cannot order first.
        let averaged: Vec<_> = ends.iter().map(|(v, _)| *v).collect();
        for cond in [&mut a.inv, &mut a.end_cond] {
            cond.num
                .retain(|n| !n.expr.terms.iter().any(|(v, _)| averaged.contains(v)));
        }
    }
    Some(out)
}

/// The duration and the change of each variable `a` changes when it runs
/// alone from `values`; `None` when a value is undefined, the duration
/// unbounded or the rates not solvable in order.
fn solo_run(
    a: &GroundAction,
    values: &[Option<f64>],
) -> Option<(f64, Vec<(crate::task::VarId, f64)>)> {
    use crate::schedule::poly::{expr_poly, Poly, Traj};
    let at = |e: &LinExpr, vals: &[Option<f64>], d: f64| {
        expr_poly(e, &Vec::new(), vals, d).map(|p| p.at(0.0))
    };
    let mut hi = f64::INFINITY;
    for e in &a.duration.max {
        hi = hi.min(at(e, values, 0.0)?);
    }
    let mut lo = 0.0f64;
    for e in &a.duration.min {
        lo = lo.max(at(e, values, 0.0)?);
    }
    if !hi.is_finite() || hi <= 0.0 {
        return None;
    }
    let duration = if hi - lo < 1e-9 {
        hi
    } else {
        lo.max(0.99 * hi)
    };
    let mut start = values.to_vec();
    for ne in &a.start_eff.num {
        let v = at(&ne.expr, values, duration)?;
        let old = values.get(ne.var.index()).copied().flatten();
        let new = match ne.op {
            AssignOp::Assign => v,
            AssignOp::Increase => old? + v,
            AssignOp::Decrease => old? - v,
            AssignOp::ScaleUp | AssignOp::ScaleDown => return None,
        };
        *start.get_mut(ne.var.index())? = Some(new);
    }
    let mut traj: Traj = Vec::new();
    let targets: Vec<_> = a.continuous.iter().map(|c| c.var).collect();
    while traj.len() < {
        let mut t = targets.clone();
        t.sort();
        t.dedup();
        t.len()
    } {
        let before = traj.len();
        for &v in &targets {
            if traj.iter().any(|(x, _)| *x == v) {
                continue;
            }
            let mut rate = Poly::constant(0.0);
            let mut ready = true;
            for c in a.continuous.iter().filter(|c| c.var == v) {
                let reads = c.rate.vars();
                if reads
                    .iter()
                    .any(|r| targets.contains(r) && !traj.iter().any(|(x, _)| x == r))
                {
                    ready = false;
                    break;
                }
                rate = rate.add_scaled(&expr_poly(&c.rate, &traj, &start, duration)?, 1.0);
            }
            if ready {
                let v0 = start.get(v.index()).copied().flatten()?;
                traj.push((v, Poly::constant(v0).add_scaled(&rate.integral(), 1.0)));
            }
        }
        if traj.len() == before {
            return None;
        }
    }
    let changes = traj
        .iter()
        .map(|(v, p)| (*v, p.at(duration) - p.at(0.0)))
        .collect();
    Some((duration, changes))
}

/// Adds to `cond` (the end snap's condition, invariants included) a copy of
/// each of `a`'s numeric invariants that reads a variable `a` changes at a
/// constant rate, shifted by that change over `?duration`: `v >= 0` under
/// a rate of -1 becomes `v - ?duration >= 0`, read against the value before
/// the action's own change.
///
/// Other actions that change the variable the other way and last at least
/// as long as `a` may run across all of it (a generator draining the tank a
/// refuel fills): their change over `a`'s duration is credited, so the
/// shifted copy never demands more than `a` with them running alongside
/// (without the credit, a refuel that would overfill the tank alone, but
/// not with the generator running, would look impossible). Shorter actions
/// get no credit: the relaxation reaches their change through their ends.
///
/// A numeric condition of the end snap that reads a variable `a` changes
/// non-linearly is dropped: only `a`'s own run gives the value it needs
/// (a fall ends low enough), which the relaxation cannot order before the
/// end; dropping a condition only loosens the relaxation.
pub fn add_invariant_shifts(task: &Task, a: &GroundAction, cond: &mut Condition) {
    if a.continuous.is_empty() {
        return;
    }
    let wild: Vec<_> = (a.continuous.iter())
        .filter(|c| is_nonlinear_rate(a, &c.rate))
        .map(|c| c.var)
        .collect();
    if !wild.is_empty() {
        cond.num
            .retain(|n| !n.expr.terms.iter().any(|(v, _)| wild.contains(v)));
    }
    let own_max = max_duration(a);
    for inv in &a.inv.num {
        let mut shift = 0.0;
        for c in &a.continuous {
            if !c.rate.is_constant() {
                continue;
            }
            if let Some(&(_, k)) = inv.expr.terms.iter().find(|&&(v, _)| v == c.var) {
                shift += k * c.rate.constant;
            }
        }
        if shift == 0.0 {
            continue;
        }
        let mut credit = 0.0;
        for other in &task.actions {
            if std::ptr::eq(other, a) || max_duration(other) < own_max {
                continue;
            }
            for c in &other.continuous {
                if !c.rate.is_constant() {
                    continue;
                }
                if let Some(&(_, k)) = inv.expr.terms.iter().find(|&&(v, _)| v == c.var) {
                    let change = k * c.rate.constant;
                    if change * shift < 0.0 {
                        credit += change;
                    }
                }
            }
        }
        // The credit can cancel the shift, never reverse it.
        let net = if shift > 0.0 {
            (shift + credit).max(0.0)
        } else {
            (shift + credit).min(0.0)
        };
        if net != 0.0 {
            let mut expr = inv.expr.clone();
            expr.duration += net;
            cond.num.push(NumCond { expr, op: inv.op });
        }
    }
}

/// The smallest constant upper bound on `a`'s duration ([`UNBOUNDED_DURATION`]
/// when no bound is a constant).
fn max_duration(a: &GroundAction) -> f64 {
    a.duration
        .max
        .iter()
        .filter(|e| e.is_constant())
        .map(|e| e.constant)
        .fold(UNBOUNDED_DURATION, f64::min)
        .max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{ContinuousEffect, DurationBounds, VarId};

    #[test]
    fn a_rate_becomes_a_bounded_increment() {
        let a = GroundAction {
            schema: pddl::Symbol::intern("pump"),
            args: Vec::new().into(),
            durative: true,
            start_cond: Default::default(),
            start_eff: Default::default(),
            inv: Default::default(),
            end_cond: Default::default(),
            end_eff: Default::default(),
            duration: DurationBounds {
                min: vec![LinExpr::constant(1.0)].into(),
                max: vec![LinExpr::constant(100.0)].into(),
            },
            continuous: vec![ContinuousEffect {
                var: VarId(0),
                rate: LinExpr::constant(-3.0),
            }]
            .into(),
        };
        let eff = end_effects_with_rates(&a);
        assert_eq!(eff.num.len(), 1);
        assert_eq!(eff.num[0].expr.constant, -300.0);
    }

    #[test]
    fn an_invariant_on_the_drained_variable_is_checked_after_the_drain() {
        use crate::task::CompOp;
        let battery = LinExpr {
            constant: 0.0,
            duration: 0.0,
            terms: vec![(VarId(0), 1.0)],
            nonlinear: None,
        };
        let a = GroundAction {
            schema: pddl::Symbol::intern("fly"),
            args: Vec::new().into(),
            durative: true,
            start_cond: Default::default(),
            start_eff: Default::default(),
            inv: Condition {
                num: vec![NumCond {
                    expr: battery,
                    op: CompOp::Ge,
                }]
                .into(),
                ..Default::default()
            },
            end_cond: Default::default(),
            end_eff: Default::default(),
            duration: DurationBounds {
                min: vec![LinExpr::constant(5.0)].into(),
                max: vec![LinExpr::constant(5.0)].into(),
            },
            continuous: vec![ContinuousEffect {
                var: VarId(0),
                rate: LinExpr::constant(-3.0),
            }]
            .into(),
        };
        let mut cond = a.inv.clone();
        let task = Task {
            actions: vec![a.clone()],
            ..Default::default()
        };
        add_invariant_shifts(&task, &a, &mut cond);
        assert_eq!(cond.num.len(), 2);
        assert_eq!(cond.num[1].expr.duration, -3.0);
        assert_eq!(cond.num[1].expr.terms, vec![(VarId(0), 1.0)]);
    }
}
