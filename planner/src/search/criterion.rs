//! What "a better plan" means for the anytime search, and the bounds that
//! let it prune states that cannot lead to one.
//!
//! Plans are compared by a *cost*, lower is better: the problem's metric
//! (negated for `maximize`), or, for problems without `:metric`, the
//! makespan. A new plan must beat the incumbent by more than a small margin
//! ([`Criterion::improves`]).
//!
//! Two sound prunings follow from an incumbent cost `B`:
//! - the metric's variable part as a goal of the relaxation
//!   ([`Criterion::relaxed_bound`]): `sign·expr < B` (the `total-time` part
//!   is dropped, which is sound when it cannot lower the cost). The temporal
//!   relaxed planning graph ignores deletes, repeats actions freely and
//!   takes the hull of every value a variable can reach, so when even it
//!   cannot meet the bound, no continuation can;
//! - a makespan bound ([`Criterion::makespan_prune`]) when the cost is
//!   `a + b·makespan` with `b > 0` (makespan, `minimize (total-time)`):
//!   earliest start times only grow as steps are added, so a state whose
//!   current lower bound on the makespan already gives a cost ≥ `B` cannot
//!   improve.

use super::plan::Plan;
use crate::schedule::to_units;
use crate::task::{CompOp, LinExpr, NumCond, Optimization, Task};

/// What the anytime search improves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriterionKind {
    /// The problem's `:metric`.
    Metric,
    /// The makespan (the problem has no `:metric`).
    Makespan,
}

/// How plans are compared (see the module docs).
#[derive(Clone, Debug)]
pub struct Criterion {
    kind: CriterionKind,
    /// +1 to minimise, -1 to maximise.
    sign: f64,
    /// The metric's `total-time` coefficient (1 for the makespan criterion).
    total_time: f64,
    /// The metric's expression (constant 0 for the makespan criterion).
    expr: LinExpr,
    /// `total-time` is the makespan (false: the number of steps, as VAL
    /// reads it for domains without durative actions).
    timed: bool,
    /// The least the soft goals (compiled preferences, judged only at the
    /// end) can add to the cost: the sum of their negative cost weights, 0
    /// when violating a preference never lowers the cost. Both bounds
    /// subtract it, so they stay sound.
    soft_floor: f64,
}

/// A plan's cost and its makespan lower bound are compared in these units.
const MAKESPAN_MARGIN: f64 = 0.0005;

impl Criterion {
    /// The criterion of `task`.
    pub fn new(task: &Task) -> Criterion {
        let timed = task.actions.iter().any(|a| a.durative);
        match &task.metric {
            Some(m) => {
                let sign = match m.direction {
                    Optimization::Minimize => 1.0,
                    Optimization::Maximize => -1.0,
                };
                Criterion {
                    kind: CriterionKind::Metric,
                    sign,
                    total_time: m.total_time,
                    expr: m.expr.clone(),
                    timed,
                    soft_floor: task
                        .soft_goals
                        .iter()
                        .map(|g| (sign * g.weight).min(0.0))
                        .sum(),
                }
            }
            None => Criterion {
                kind: CriterionKind::Makespan,
                sign: 1.0,
                total_time: 1.0,
                expr: LinExpr::constant(0.0),
                timed: true,
                soft_floor: 0.0,
            },
        }
    }

    pub fn kind(&self) -> CriterionKind {
        self.kind
    }

    /// The cost of `plan` (lower is better); `None` when its metric is undefined.
    pub fn cost(&self, plan: &Plan) -> Option<f64> {
        match self.kind {
            CriterionKind::Metric => plan.metric.map(|m| self.sign * m),
            CriterionKind::Makespan => Some(to_units(plan.makespan)),
        }
    }

    /// The smallest improvement that counts.
    fn margin(&self, incumbent: f64) -> f64 {
        match self.kind {
            CriterionKind::Makespan => MAKESPAN_MARGIN,
            CriterionKind::Metric => 1e-6 * incumbent.abs().max(1.0),
        }
    }

    /// True when `cost` strictly beats `incumbent`.
    pub fn improves(&self, cost: f64, incumbent: f64) -> bool {
        cost < incumbent - self.margin(incumbent)
    }

    /// A condition every strictly better plan satisfies at its end, over the
    /// metric's variables: `sign·expr < incumbent − margin`; `None` when the
    /// metric reads no variable, or when its `total-time` part could lower
    /// the cost (then dropping it would not be sound).
    pub fn relaxed_bound(&self, incumbent: f64) -> Option<NumCond> {
        if self.kind != CriterionKind::Metric
            || self.expr.terms.is_empty()
            || self.sign * self.total_time < 0.0
            || !self.expr.is_linear()
        {
            return None;
        }
        let limit = incumbent - self.margin(incumbent);
        let expr = LinExpr {
            constant: self.sign * self.expr.constant + self.soft_floor - limit,
            duration: 0.0,
            terms: self
                .expr
                .terms
                .iter()
                .map(|&(v, c)| (v, self.sign * c))
                .collect(),
            nonlinear: None,
        };
        Some(NumCond {
            expr,
            op: CompOp::Lt,
        })
    }

    /// When the cost is `a + b·makespan` with `b > 0`: the pruning test on a
    /// state's makespan lower bound.
    pub fn makespan_prune(&self, incumbent: f64) -> Option<MakespanPrune> {
        let b = self.sign * self.total_time;
        if !self.expr.terms.is_empty() || !self.expr.is_linear() || b <= 0.0 {
            return None;
        }
        Some(MakespanPrune {
            offset: self.sign * self.expr.constant + self.soft_floor,
            slope: b,
            threshold: incumbent - self.margin(incumbent),
            timed: self.timed,
        })
    }
}

/// Prunes states whose makespan (or, untimed, step count) lower bound `L`
/// gives `offset + slope·L ≥ threshold`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MakespanPrune {
    offset: f64,
    slope: f64,
    threshold: f64,
    /// The bound is on the makespan in time units (false: on the number of
    /// action steps).
    pub timed: bool,
}

impl MakespanPrune {
    /// True when a state with this lower bound cannot lead to a better plan.
    pub fn prunes(&self, lower_bound: f64) -> bool {
        self.offset + self.slope * lower_bound >= self.threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::{Metric, VarId};

    fn plan(makespan: i64, metric: Option<f64>) -> Plan {
        Plan {
            steps: Vec::new(),
            makespan,
            metric,
        }
    }

    #[test]
    fn without_metric_the_makespan_is_improved() {
        let c = Criterion::new(&Task::default());
        assert_eq!(c.kind(), CriterionKind::Makespan);
        assert_eq!(c.cost(&plan(12_000, None)), Some(12.0));
        assert!(c.improves(11.999, 12.0));
        assert!(!c.improves(12.0, 12.0));
        assert!(c.relaxed_bound(12.0).is_none());
        let p = c.makespan_prune(12.0).unwrap();
        assert!(p.prunes(12.0));
        assert!(!p.prunes(11.0));
    }

    #[test]
    fn maximised_reward_becomes_a_relaxed_goal() {
        let task = Task {
            metric: Some(Metric {
                direction: Optimization::Maximize,
                total_time: 0.0,
                expr: LinExpr::var(VarId(0)),
            }),
            ..Task::default()
        };
        let c = Criterion::new(&task);
        assert_eq!(c.cost(&plan(5, Some(0.5))), Some(-0.5));
        assert!(c.improves(-0.6, -0.5));
        assert!(!c.improves(-0.5, -0.5));
        let b = c.relaxed_bound(-0.5).unwrap();
        // -reward - (-0.5 - margin) < 0  <=>  reward > 0.5 + margin
        let holds = |r: f64| b.expr.eval(&[Some(r)], 0.0).unwrap() < 0.0;
        assert!(holds(0.6));
        assert!(!holds(0.5));
        assert!(c.makespan_prune(-0.5).is_none());
    }

    #[test]
    fn time_rewarding_metrics_are_not_bounded() {
        // maximize (+ reward total-time): a longer plan lowers the cost.
        let task = Task {
            metric: Some(Metric {
                direction: Optimization::Maximize,
                total_time: 1.0,
                expr: LinExpr::var(VarId(0)),
            }),
            ..Task::default()
        };
        let c = Criterion::new(&task);
        assert!(c.relaxed_bound(-3.0).is_none());
        assert!(c.makespan_prune(-3.0).is_none());
    }
}
