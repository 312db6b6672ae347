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

/// What reads and what disqualifies each variable.
struct Uses {
    read: Vec<bool>,
    bad: Vec<bool>,
}

impl Uses {
    fn expr(&mut self, e: &LinExpr) {
        if !e.is_linear() {
            self.bad.iter_mut().for_each(|b| *b = true);
        }
        for &(v, _) in &e.terms {
            if let Some(r) = self.read.get_mut(v.index()) {
                *r = true;
            }
        }
    }

    fn condition(&mut self, c: &Condition) {
        for nc in &c.num {
            self.expr(&nc.expr);
        }
        for f in &c.complex {
            formula_exprs(f, &mut |e| self.expr(e));
        }
    }

    /// Effects read their expressions and conditions; a write other than an
    /// action's `increase`/`decrease` disqualifies its target.
    fn effects(&mut self, e: &Effects, from_action: bool) {
        let nums = e
            .num
            .iter()
            .chain(e.conditional.iter().flat_map(|c| c.num.iter()));
        for ne in nums {
            self.expr(&ne.expr);
            let relative = matches!(ne.op, AssignOp::Increase | AssignOp::Decrease);
            if !(from_action && relative) {
                self.disqualify(ne.var.index());
            }
        }
        for c in &e.conditional {
            self.condition(&c.cond);
        }
    }

    fn disqualify(&mut self, v: usize) {
        if let Some(b) = self.bad.get_mut(v) {
            *b = true;
        }
    }
}

/// The monotone variables of `task`, by index.
pub fn monotone_vars(task: &Task) -> Vec<Monotone> {
    let n = task.vars.len();
    if n == 0 || !task.constraints.is_empty() {
        return Vec::new();
    }
    let mut uses = Uses {
        read: vec![false; n],
        bad: vec![false; n],
    };
    for a in &task.actions {
        if !a.continuous.is_empty() {
            return Vec::new();
        }
        for c in [&a.start_cond, &a.inv, &a.end_cond] {
            uses.condition(c);
        }
        for e in a.duration.min.iter().chain(&a.duration.max) {
            uses.expr(e);
        }
        uses.effects(&a.start_eff, true);
        uses.effects(&a.end_eff, true);
    }
    // A timed event writing a variable breaks it.
    for ev in &task.timeline {
        uses.effects(&ev.effects, false);
    }
    for ax in task.axiom_strata.iter().flatten() {
        uses.condition(&ax.body);
    }
    // Directions wanted by the metric and the goal.
    let mut dir = vec![0.0f64; n];
    let mut want = |v: usize, d: f64, uses: &mut Uses| {
        if dir[v] == 0.0 {
            dir[v] = d;
        } else if dir[v] != d {
            uses.disqualify(v);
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
                want(v.index(), sign * c.signum(), &mut uses);
            }
        }
    }
    for nc in &task.goal.num {
        if !nc.expr.is_linear() {
            return Vec::new();
        }
        for &(v, c) in &nc.expr.terms {
            if v.index() >= n {
                continue;
            }
            match nc.op {
                CompOp::Ge | CompOp::Gt => want(v.index(), c.signum(), &mut uses),
                CompOp::Le | CompOp::Lt => want(v.index(), -c.signum(), &mut uses),
                CompOp::Eq => uses.disqualify(v.index()),
            }
        }
    }
    // Soft goals (compiled preferences) are read in the final state, in
    // either direction.
    for f in task
        .goal
        .complex
        .iter()
        .chain(task.soft_goals.iter().map(|g| &g.holds))
    {
        formula_exprs(f, &mut |e| {
            for &(v, _) in &e.terms {
                uses.disqualify(v.index());
            }
        });
    }
    (0..n)
        .filter(|&v| !uses.read[v] && !uses.bad[v] && dir[v] != 0.0)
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
            args: Vec::new().into(),
            durative: false,
            start_cond,
            start_eff: Effects {
                num: vec![NumEffect {
                    var: reward,
                    op: effect_op,
                    expr: LinExpr::var(gain),
                }]
                .into(),
                ..Effects::default()
            },
            inv: Condition::default(),
            end_cond: Condition::default(),
            end_eff: Effects::default(),
            duration: DurationBounds::default(),
            continuous: Vec::new().into(),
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
                    }]
                    .into(),
                    ..Effects::default()
                },
            }],
            goal: Condition {
                num: vec![NumCond {
                    expr: LinExpr::var(reward),
                    op: CompOp::Gt,
                }]
                .into(),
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
        assert_eq!(
            monotone_vars(&task_with(AssignOp::Increase, false)),
            vec![(0, 1.0)]
        );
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
