//! Numeric variables where more (or less) is simply better, for dominance
//! pruning in the duplicate detection ([`super::closed`]).
//!
//! A variable `v` is *monotone* when
//! - nothing reads it but the goal and the metric: no condition, duration,
//!   effect expression, conditional-effect condition, axiom or timed event
//!   mentions it (an `increase`/`decrease` of `v` by an expression that
//!   does not read `v` is only a write);
//! - only `increase` and `decrease` effects of actions change it;
//! - the metric and every goal condition reading it agree on a direction:
//!   `maximize` with a positive coefficient, or a goal `a·v + … ≥/> 0` with
//!   `a > 0`, make larger better (and the mirrored cases smaller).
//!
//! Then from two states equal in everything else, the future of the better
//! one is the same sequence of applicable steps, each adding the same
//! amount, and it ends at least as well for both the goal and the metric:
//! it dominates. The UAV's `(reward)` is such a variable; with it, two
//! states at the same waypoint and timeline position, one earlier and
//! richer, keep only the first (the reference solver's dominance).

use crate::task::{AssignOp, CompOp, Condition, Effects, Formula, LinExpr, Optimization, Task};

/// A monotone variable: its index and +1 when larger is better, -1 when smaller.
pub type Monotone = (usize, f64);

/// The monotone variables of `task`, by index.
pub fn monotone_vars(task: &Task) -> Vec<Monotone> {
    let n = task.vars.len();
    if n == 0 || !task.constraints.is_empty() {
        return Vec::new();
    }
    let mut read = vec![false; n];
    let mut bad = vec![false; n];
    let mut mark = |e: &LinExpr, read: &mut [bool], bad: &mut [bool]| {
        if !e.is_linear() {
            bad.iter_mut().for_each(|b| *b = true);
        }
        for &(v, _) in &e.terms {
            if let Some(r) = read.get_mut(v.index()) {
                *r = true;
            }
        }
    };
    let cond = |c: &Condition,
                read: &mut [bool],
                bad: &mut [bool],
                mark: &mut dyn FnMut(&LinExpr, &mut [bool], &mut [bool])| {
        for nc in &c.num {
            mark(&nc.expr, read, bad);
        }
        for f in &c.complex {
            formula_exprs(f, &mut |e| mark(e, read, bad));
        }
    };
    let effects = |e: &Effects,
                   from_action: bool,
                   read: &mut [bool],
                   bad: &mut [bool],
                   mark: &mut dyn FnMut(&LinExpr, &mut [bool], &mut [bool])| {
        let nums = e
            .num
            .iter()
            .chain(e.conditional.iter().flat_map(|c| c.num.iter()));
        for ne in nums {
            mark(&ne.expr, read, bad);
            let relative = matches!(ne.op, AssignOp::Increase | AssignOp::Decrease);
            if !(from_action && relative) {
                if let Some(b) = bad.get_mut(ne.var.index()) {
                    *b = true;
                }
            }
        }
        for c in &e.conditional {
            for nc in &c.cond.num {
                mark(&nc.expr, read, bad);
            }
            for f in &c.cond.complex {
                formula_exprs(f, &mut |x| mark(x, read, bad));
            }
        }
    };
    for a in &task.actions {
        for c in [&a.start_cond, &a.inv, &a.end_cond] {
            cond(c, &mut read, &mut bad, &mut mark);
        }
        for e in a.duration.min.iter().chain(&a.duration.max) {
            mark(e, &mut read, &mut bad);
        }
        for e in [&a.start_eff, &a.end_eff] {
            effects(e, true, &mut read, &mut bad, &mut mark);
        }
        if !a.continuous.is_empty() {
            return Vec::new();
        }
    }
    for ev in &task.timeline {
        effects(&ev.effects, false, &mut read, &mut bad, &mut mark);
        // A timed event writing a variable reads nothing of it, but breaks it.
    }
    for ax in task.axiom_strata.iter().flatten() {
        cond(&ax.body, &mut read, &mut bad, &mut mark);
    }
    // Directions wanted by the metric and the goal.
    let mut dir = vec![0.0f64; n];
    let want = |v: usize, d: f64, dir: &mut [f64], bad: &mut [bool]| {
        if dir[v] == 0.0 {
            dir[v] = d;
        } else if dir[v] != d {
            bad[v] = true;
        }
    };
    if let Some(m) = &task.metric {
        if !m.expr.is_linear() {
            return Vec::new();
        }
        let sign = match m.direction {
            Optimization::Maximize => 1.0,
            Optimization::Minimize => -1.0,
        };
        for &(v, c) in &m.expr.terms {
            if v.index() < n {
                want(v.index(), sign * c.signum(), &mut dir, &mut bad);
            }
        }
    }
    for nc in &task.goal.num {
        for &(v, c) in &nc.expr.terms {
            if v.index() >= n {
                continue;
            }
            match nc.op {
                CompOp::Ge | CompOp::Gt => want(v.index(), c.signum(), &mut dir, &mut bad),
                CompOp::Le | CompOp::Lt => want(v.index(), -c.signum(), &mut dir, &mut bad),
                CompOp::Eq => bad[v.index()] = true,
            }
        }
        if !nc.expr.is_linear() {
            return Vec::new();
        }
    }
    for f in &task.goal.complex {
        formula_exprs(f, &mut |e| {
            for &(v, _) in &e.terms {
                if let Some(b) = bad.get_mut(v.index()) {
                    *b = true;
                }
            }
        });
    }
    (0..n)
        .filter(|&v| !read[v] && !bad[v] && dir[v] != 0.0)
        .map(|v| (v, dir[v]))
        .collect()
}

fn formula_exprs(f: &Formula, out: &mut dyn FnMut(&LinExpr)) {
    match f {
        Formula::Num(c) => out(&c.expr),
        Formula::And(p) | Formula::Or(p) => p.iter().for_each(|x| formula_exprs(x, out)),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{
        DurationBounds, GroundAction, Metric, NumCond, NumEffect, NumVar, TimedEvent, VarId,
    };

    fn task_with(effect_op: AssignOp, reads_reward: bool) -> Task {
        let reward = VarId(0);
        let gain = VarId(1);
        let mut start_cond = Condition::default();
        if reads_reward {
            start_cond.num.push(NumCond {
                expr: LinExpr::var(reward),
                op: CompOp::Lt,
            });
        }
        let action = GroundAction {
            schema: crate::task::Symbol::intern("a"),
            args: Vec::new(),
            durative: false,
            start_cond,
            start_eff: Effects {
                num: vec![NumEffect {
                    var: reward,
                    op: effect_op,
                    expr: LinExpr::var(gain),
                }],
                ..Effects::default()
            },
            inv: Condition::default(),
            end_cond: Condition::default(),
            end_eff: Effects::default(),
            duration: DurationBounds::default(),
            continuous: Vec::new(),
        };
        let var = |name: &str| NumVar {
            name: name.into(),
            init: Some(0.0),
        };
        Task {
            vars: vec![var("(reward)"), var("(gain)")],
            actions: vec![action],
            timeline: vec![TimedEvent {
                time: 5.0,
                effects: Effects {
                    num: vec![NumEffect {
                        var: gain,
                        op: AssignOp::Assign,
                        expr: LinExpr::constant(2.0),
                    }],
                    ..Effects::default()
                },
            }],
            goal: Condition {
                num: vec![NumCond {
                    expr: LinExpr::var(reward),
                    op: CompOp::Gt,
                }],
                ..Condition::default()
            },
            metric: Some(Metric {
                direction: Optimization::Maximize,
                total_time: 0.0,
                expr: LinExpr::var(reward),
            }),
            ..Task::default()
        }
    }

    #[test]
    fn an_accumulated_reward_is_monotone() {
        assert_eq!(monotone_vars(&task_with(AssignOp::Increase, false)), vec![(0, 1.0)]);
    }

    #[test]
    fn reading_or_assigning_it_is_not() {
        assert!(monotone_vars(&task_with(AssignOp::Increase, true)).is_empty());
        assert!(monotone_vars(&task_with(AssignOp::Assign, false)).is_empty());
    }

    #[test]
    fn a_goal_against_the_metric_is_not() {
        let mut t = task_with(AssignOp::Increase, false);
        t.goal.num[0].op = CompOp::Lt;
        assert!(monotone_vars(&t).is_empty());
    }
}
