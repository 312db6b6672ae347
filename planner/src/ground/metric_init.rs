//! Metric counters without an initial value. VAL applies `increase` (and
//! every other relative update) to a fluent without a value as if it were 0
//! (its state is a map whose missing entries read as 0 when updated), while
//! reading such a fluent in a condition, a right-hand side or the metric is
//! an error. So `(:metric minimize (total-cost))` with no `(= (total-cost) 0)`
//! in `:init` is fine for VAL when the actions increase it: such a variable,
//! read nowhere but in the metric, starts at 0 here too. A variable that
//! something reads keeps its undefined initial value.

use crate::task::{Condition, Effects, Expr, Formula, LinExpr, Task};

fn lin(e: &LinExpr, read: &mut [bool]) {
    for &(v, _) in &e.terms {
        if let Some(r) = read.get_mut(v.index()) {
            *r = true;
        }
    }
    if let Some(x) = &e.nonlinear {
        expr(x, read);
    }
}

fn expr(e: &Expr, read: &mut [bool]) {
    match e {
        Expr::Var(v) => {
            if let Some(r) = read.get_mut(v.index()) {
                *r = true;
            }
        }
        Expr::Neg(x) => expr(x, read),
        Expr::Bin(_, a, b) => {
            expr(a, read);
            expr(b, read);
        }
        Expr::Const(_) | Expr::Duration => {}
    }
}

fn formula(f: &Formula, read: &mut [bool]) {
    match f {
        Formula::Num(c) => lin(&c.expr, read),
        Formula::And(v) | Formula::Or(v) => v.iter().for_each(|x| formula(x, read)),
        Formula::True | Formula::False | Formula::Fact(_) | Formula::NotFact(_) => {}
    }
}

fn cond(c: &Condition, read: &mut [bool]) {
    c.num.iter().for_each(|n| lin(&n.expr, read));
    c.complex.iter().for_each(|f| formula(f, read));
}

fn effects(e: &Effects, read: &mut [bool]) {
    e.num.iter().for_each(|n| lin(&n.expr, read));
    for c in &e.conditional {
        cond(&c.cond, read);
        c.num.iter().for_each(|n| lin(&n.expr, read));
    }
}

/// Gives the value 0 to every variable without an initial value that the
/// metric reads and nothing else does (relative updates do not count as reads).
pub fn metric_counters_start_at_zero(task: &mut Task) {
    let Some(metric) = &task.metric else { return };
    let mut read = vec![false; task.vars.len()];
    for a in &task.actions {
        for c in [&a.start_cond, &a.inv, &a.end_cond] {
            cond(c, &mut read);
        }
        effects(&a.start_eff, &mut read);
        effects(&a.end_eff, &mut read);
        a.duration
            .min
            .iter()
            .chain(&a.duration.max)
            .for_each(|e| lin(e, &mut read));
        a.continuous.iter().for_each(|c| lin(&c.rate, &mut read));
    }
    task.timeline
        .iter()
        .for_each(|ev| effects(&ev.effects, &mut read));
    for ax in task.axiom_strata.iter().flatten() {
        cond(&ax.body, &mut read);
    }
    cond(&task.goal, &mut read);
    let mut in_metric = vec![false; task.vars.len()];
    lin(&metric.expr, &mut in_metric);
    let mut constraint_reads = vec![false; task.vars.len()];
    for c in &mut task.constraints {
        for f in super::finish::constraint_formulas(c) {
            formula(f, &mut constraint_reads);
        }
    }
    for (k, var) in task.vars.iter_mut().enumerate() {
        if var.init.is_none() && in_metric[k] && !read[k] && !constraint_reads[k] {
            var.init = Some(0.0);
        }
    }
}
