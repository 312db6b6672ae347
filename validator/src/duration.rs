//! Duration constraints: `(= ?duration e)`, `(<= ?duration e)`, ... evaluated
//! in the state of their time point (at start unless written `(at end ...)`),
//! compared with the plan's `[d]` within the tolerance ε.

use crate::eval::{Env, Eval, Reads};
use crate::exec::{eval_stop, Exec, Stop, R};
use crate::report::{Failure, FailureKind};
use crate::text::num;
use pddl::ast::{CompOp, NumExpr};

/// Whether duration `d` satisfies `op v` within tolerance `tol`.
pub fn satisfies(op: CompOp, d: f64, v: f64, tol: f64) -> bool {
    match op {
        CompOp::Eq => (d - v).abs() <= tol,
        CompOp::Le | CompOp::Lt => d <= v + tol,
        CompOp::Ge | CompOp::Gt => d >= v - tol,
    }
}

/// Checks the duration constraints of step `i` at one of its time points.
pub fn check(
    ex: &mut Exec<'_, '_>,
    durs: &[(CompOp, &NumExpr)],
    env: &Env,
    t: f64,
    i: usize,
    at_start: bool,
    mut reads: Option<&mut Reads>,
) -> R<()> {
    let Some(d) = env.duration else { return Ok(()) };
    let n = i + 1;
    // The step's text, only for a failure message.
    let action = |ex: &Exec<'_, '_>| {
        ex.steps
            .get(i)
            .map(|s| s.info.action.clone())
            .unwrap_or_default()
    };
    if at_start && d < 0.0 {
        return Err(Stop::Fail(Box::new(Failure {
            kind: FailureKind::Duration,
            time: Some(t),
            steps: vec![n],
            message: format!(
                "step {n} {} has a negative duration [{}]",
                action(ex),
                num(d)
            ),
            details: vec![],
            advice: vec!["give the step a non-negative duration".into()],
        })));
    }
    for &(op, e) in durs {
        let v = {
            let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
            if let Some(r) = reads.as_deref_mut() {
                ev = ev.with_reads(r);
            }
            ev.num(e, env).map_err(|err| {
                eval_stop(err, Some(t), vec![n], "evaluating the duration constraint")
            })?
        };
        if !satisfies(op, d, v, ex.opts.tolerance) {
            let text = crate::fmt::expr(&ex.w, e, env);
            let want = match op {
                CompOp::Eq => format!("use [{}]", num(v)),
                CompOp::Le | CompOp::Lt => format!("use a duration of at most {}", num(v)),
                CompOp::Ge | CompOp::Gt => format!("use a duration of at least {}", num(v)),
            };
            return Err(Stop::Fail(Box::new(Failure {
                kind: FailureKind::Duration,
                time: Some(t),
                steps: vec![n],
                message: format!(
                    "step {n} {}: duration [{}] violates ({} ?duration {text})",
                    action(ex),
                    num(d),
                    op.symbol()
                ),
                details: vec![format!(
                    "{text} = {} in the state {} the action; the tolerance is {}",
                    num(v),
                    if at_start {
                        "at the start of"
                    } else {
                        "at the end of"
                    },
                    num(ex.opts.tolerance)
                )],
                advice: vec![want],
            })));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duration_comparisons_use_the_tolerance() {
        assert!(satisfies(CompOp::Eq, 12.345, 12.3452, 0.001));
        assert!(!satisfies(CompOp::Eq, 12.0, 12.3452, 0.001));
        assert!(satisfies(CompOp::Le, 5.0005, 5.0, 0.001));
        assert!(!satisfies(CompOp::Ge, 4.0, 5.0, 0.001));
    }
}
