//! Evaluating linear numeric expressions and comparing with the planner's
//! tolerance: shared by the search, the heuristic and the schedulers.

use crate::task::{CompOp, LinExpr};

/// Absolute tolerance of numeric comparisons.
pub const NUM_TOLERANCE: f64 = 1e-9;

/// `value op 0` with [`NUM_TOLERANCE`].
pub fn compare_zero(value: f64, op: CompOp) -> bool {
    match op {
        CompOp::Lt => value < -NUM_TOLERANCE,
        CompOp::Le => value <= NUM_TOLERANCE,
        CompOp::Eq => value.abs() <= NUM_TOLERANCE,
        CompOp::Ge => value >= -NUM_TOLERANCE,
        CompOp::Gt => value > NUM_TOLERANCE,
    }
}

/// The value of `expr`; `None` when it reads an undefined variable.
pub fn eval_expr(expr: &LinExpr, values: &[Option<f64>], duration: f64) -> Option<f64> {
    let mut sum = expr.constant;
    if expr.duration != 0.0 {
        sum += expr.duration * duration;
    }
    for &(v, c) in &expr.terms {
        sum += c * values.get(v.index()).copied().flatten()?;
    }
    sum.is_finite().then_some(sum)
}
