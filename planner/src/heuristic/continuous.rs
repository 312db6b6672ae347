//! What the relaxation sees of continuous change: OPTIC's treatment, a
//! rate as an increment at the action's end bounded by rate × the action's
//! maximum duration (interval relaxation keeps both directions, so a drain
//! lowers the lower bound and a fill raises the upper one).

use crate::task::{AssignOp, Effects, GroundAction, LinExpr, NumEffect};
use std::borrow::Cow;

/// Duration assumed for an action without a finite upper bound.
pub const UNBOUNDED_DURATION: f64 = 1e6;

/// `a`'s end effects with each continuous effect added as an increase by
/// `rate * max duration` (the end effects unchanged without continuous effects).
pub fn end_effects_with_rates(a: &GroundAction) -> Cow<'_, Effects> {
    if a.continuous.is_empty() {
        return Cow::Borrowed(&a.end_eff);
    }
    let max = max_duration(a);
    let mut eff = a.end_eff.clone();
    for c in &a.continuous {
        let rate = &c.rate;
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
            args: Vec::new(),
            durative: true,
            start_cond: Default::default(),
            start_eff: Default::default(),
            inv: Default::default(),
            end_cond: Default::default(),
            end_eff: Default::default(),
            duration: DurationBounds {
                min: vec![LinExpr::constant(1.0)],
                max: vec![LinExpr::constant(100.0)],
            },
            continuous: vec![ContinuousEffect {
                var: VarId(0),
                rate: LinExpr::constant(-3.0),
            }],
        };
        let eff = end_effects_with_rates(&a);
        assert_eq!(eff.num.len(), 1);
        assert_eq!(eff.num[0].expr.constant, -300.0);
    }
}
