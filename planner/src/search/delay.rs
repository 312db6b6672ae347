//! Waiting for a richer timed-fluent step: a plan's step whose end adds a
//! value read from a fluent that timed initial fluents change is tried
//! again ending after the next such change, when that lowers the cost.
//!
//! The search schedules every step at its earliest time, so a reward read at
//! an action's end is the value in force then, even when a timed fluent
//! raises it a little later and there is slack to wait. For each such end
//! (an end whose numeric effects on a metric variable read a variable some
//! timed event writes), and each of the next few events writing what it
//! reads, the plan's happenings are reordered: the end, and every action
//! happening between it and the event, move after the event (their order
//! kept), so the end and the rest of the plan start later. The candidate is
//! replayed through the search's own successor function
//! ([`crate::post::replay`]), so it is checked exactly as every plan the
//! search emits, and kept only when its cost is strictly better. Budgeted
//! by [`MAX_REPLAYS`]; the search's limits are polled between replays.

use super::criterion::Criterion;
use super::limits::Limits;
use super::plan::Plan;
use super::successor::Successors;
use crate::post::replay::{self, Happening, Kind};
use crate::task::VarId;

/// Replays allowed per plan.
pub const MAX_REPLAYS: usize = 64;
/// Later events tried per end.
const EVENTS_PER_END: usize = 3;

/// `plan`, or a better plan in which some ends wait for a richer step.
pub fn wait_for_richer_steps(
    succ: &Successors<'_>,
    criterion: &Criterion,
    limits: &Limits,
    plan: Plan,
) -> Plan {
    let Some(mut best_cost) = criterion.cost(&plan) else {
        return plan;
    };
    let readers = metric_readers(succ);
    if readers.iter().all(Vec::is_empty) {
        return plan;
    }
    let mut best = plan;
    let mut replays = 0usize;
    let mut from = 0usize;
    'outer: loop {
        let seq = super::extend::full_sequence(succ, &best);
        for (i, h) in seq.iter().enumerate().skip(from) {
            let Kind::End(action) = h.kind else {
                continue;
            };
            let reads = &readers[action.index()];
            if reads.is_empty() {
                continue;
            }
            let later = (i + 1..seq.len()).filter(|&j| match seq[j].kind {
                Kind::Event(k) => touches(succ, k, reads),
                _ => false,
            });
            for j in later.take(EVENTS_PER_END) {
                if replays >= MAX_REPLAYS || limits.check(0).is_some() {
                    break 'outer;
                }
                replays += 1;
                let candidate = delayed(&seq, i, j);
                let Some(p) = replay::replay(succ, &candidate) else {
                    continue;
                };
                let Some(cost) = criterion.cost(&p) else {
                    continue;
                };
                if criterion.improves(cost, best_cost) {
                    best_cost = cost;
                    best = p;
                    from = i;
                    continue 'outer;
                }
            }
        }
        break;
    }
    best
}

/// `seq` with happening `i` and the action happenings in `(i, j]` moved
/// after the event at `j` (their order kept).
fn delayed(seq: &[Happening], i: usize, j: usize) -> Vec<Happening> {
    let mut out = Vec::with_capacity(seq.len());
    out.extend_from_slice(&seq[..i]);
    let window = &seq[i..=j];
    out.extend(window.iter().filter(|h| matches!(h.kind, Kind::Event(_))));
    out.extend(window.iter().filter(|h| !matches!(h.kind, Kind::Event(_))));
    out.extend_from_slice(&seq[j + 1..]);
    out
}

/// True when event `k` writes one of `vars`.
fn touches(succ: &Successors<'_>, k: u32, vars: &[VarId]) -> bool {
    vars.iter().any(|v| {
        succ.table
            .var_events
            .get(v.index())
            .is_some_and(|list| list.binary_search(&k).is_ok())
    })
}

/// Per action: the variables written by timed events that its end's
/// updates of metric variables read (empty for most actions).
fn metric_readers(succ: &Successors<'_>) -> Vec<Vec<VarId>> {
    let task = succ.task();
    let metric_vars: Vec<VarId> = task
        .metric
        .as_ref()
        .map(|m| m.expr.terms.iter().map(|t| t.0).collect())
        .unwrap_or_default();
    let timed = |v: VarId| {
        succ.table
            .var_events
            .get(v.index())
            .is_some_and(|l| !l.is_empty())
    };
    task.actions
        .iter()
        .map(|a| {
            if !a.durative {
                return Vec::new();
            }
            let mut vars: Vec<VarId> = a
                .end_eff
                .num
                .iter()
                .filter(|n| metric_vars.contains(&n.var))
                .flat_map(|n| n.expr.terms.iter().map(|t| t.0))
                .filter(|&v| timed(v))
                .collect();
            vars.sort_unstable();
            vars.dedup();
            vars
        })
        .collect()
}
