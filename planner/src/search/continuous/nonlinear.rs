//! Non-linear continuous change, exactly, with fixed happening times.
//!
//! When a rate reads a continuously changing variable, a product of
//! fluents or `?duration`, the tracked values are no longer linear in the
//! happening times and the LP cannot schedule them. Then every chain step
//! is pinned in the STN at the time it is applied (its earliest time, or,
//! for the end of an action with continuous effects and a duration
//! interval, the latest time its invariants allow: a refuel runs until the
//! tank is empty or the generator full). With every time fixed, each
//! interval's change is a polynomial in the time since its start, solved in
//! the dependency order of the rates ([`Traj`]); every invariant of every
//! open action is checked over the whole closed interval exactly (the
//! extreme values of a polynomial lie at the ends or at roots of its
//! derivative), not only at the ends. Values after each step are numbers,
//! so the LP is never needed.
//!
//! Refused by name ([`check`]): rates whose dependencies form a cycle
//! (exponential change), a rate divided by a changing expression (rational
//! change), a rate that reads `?duration` of an action whose duration is
//! not fixed, and duration bounds that read a continuously changing variable.

use super::ContinuousModel;
use crate::schedule::poly::{expr_poly, Poly, Traj, MAX_DEGREE};
use crate::schedule::{to_units, Ticks, TICKS_PER_UNIT};
use crate::search::state::{OpenAction, State, NO_MAX};
use crate::task::{BinOp, CompOp, Expr, NumCond, Task, VarId};

/// Absolute tolerance of a comparison over an interval (as the rows').
const TOLERANCE: f64 = crate::schedule::linear::ROW_TOLERANCE;

/// How far from its boundary a watched condition must be at a chosen end
/// time (see [`latest_safe`]).
const BOUNDARY_MARGIN: f64 = 1e-9;

/// The static part: the order in which the changing variables are solved.
#[derive(Clone, Debug)]
pub struct Exact {
    /// Continuously changed variables, each after every variable its rates read.
    pub order: Vec<VarId>,
}

/// True when some rate is non-linear change (reads a continuously changing
/// variable, `?duration`, or has a non-linear part).
pub fn is_nonlinear(task: &Task, continuous_vars: &[bool]) -> bool {
    task.actions.iter().flat_map(|a| &a.continuous).any(|c| {
        !c.rate.is_linear()
            || c.rate.duration != 0.0
            || c.rate
                .terms
                .iter()
                .any(|&(v, _)| continuous_vars.get(v.index()).copied().unwrap_or(false))
    })
}

/// The exact model of `task`, or why it is refused.
pub fn check(task: &Task, continuous_vars: &[bool]) -> Result<Exact, &'static str> {
    let changing = |v: VarId| continuous_vars.get(v.index()).copied().unwrap_or(false);
    let mut deps: Vec<(VarId, Vec<VarId>)> = Vec::new();
    for a in &task.actions {
        let pinned = a.duration.min.len() == 1 && a.duration.min == a.duration.max;
        if a.durative
            && a.duration
                .min
                .iter()
                .chain(&a.duration.max)
                .any(|e| e.vars().into_iter().any(changing))
        {
            return Err("duration bounds that read a continuously changing variable, with non-linear continuous change");
        }
        for c in &a.continuous {
            if (c.rate.duration != 0.0
                || c.rate.nonlinear.as_deref().is_some_and(tree_reads_duration))
                && !pinned
            {
                return Err("a continuous rate that reads ?duration of an action whose duration is not fixed");
            }
            if let Some(tree) = &c.rate.nonlinear {
                if divides_by_changing(tree, &changing) {
                    return Err("rational continuous change (a rate divided by a continuously changing expression)");
                }
            }
            let reads: Vec<VarId> = c.rate.vars().into_iter().filter(|&v| changing(v)).collect();
            match deps.iter_mut().find(|(v, _)| *v == c.var) {
                Some((_, d)) => d.extend(reads),
                None => deps.push((c.var, reads)),
            }
        }
    }
    deps.sort_by_key(|(v, _)| *v);
    let mut order: Vec<VarId> = Vec::with_capacity(deps.len());
    while order.len() < deps.len() {
        let next = deps.iter().find(|(v, d)| {
            !order.contains(v)
                && d.iter()
                    .all(|r| order.contains(r) || !deps.iter().any(|(x, _)| x == r))
        });
        match next {
            Some((v, _)) => order.push(*v),
            None => return Err("exponential continuous change (rates that read, directly or through other rates, the variable they change)"),
        }
    }
    Ok(Exact { order })
}

fn tree_reads_duration(e: &Expr) -> bool {
    match e {
        Expr::Duration => true,
        Expr::Neg(x) => tree_reads_duration(x),
        Expr::Bin(_, a, b) => tree_reads_duration(a) || tree_reads_duration(b),
        _ => false,
    }
}

fn divides_by_changing(e: &Expr, changing: &dyn Fn(VarId) -> bool) -> bool {
    match e {
        Expr::Bin(op, a, b) => {
            let mut below = Vec::new();
            b.push_vars(&mut below);
            (*op == BinOp::Div && below.into_iter().any(changing))
                || divides_by_changing(a, changing)
                || divides_by_changing(b, changing)
        }
        Expr::Neg(x) => divides_by_changing(x, changing),
        _ => false,
    }
}

impl Exact {
    /// The trajectory of every variable the actions in `open` change, from
    /// `values` at the interval's start.
    pub fn trajectories(
        &self,
        model: &ContinuousModel,
        open: &[OpenAction],
        values: &[Option<f64>],
    ) -> Option<Traj> {
        let mut traj: Traj = Vec::new();
        for &v in &self.order {
            let mut rate: Option<Poly> = None;
            for o in open {
                for (var, r) in model.rates.get(o.action.index())? {
                    if *var == v {
                        let p = expr_poly(r, &traj, values, o.value)?;
                        rate = Some(match rate {
                            Some(acc) => acc.add_scaled(&p, 1.0),
                            None => p,
                        });
                    }
                }
            }
            if let Some(rate) = rate {
                let start = values.get(v.index()).copied().flatten()?;
                let p = Poly::constant(start).add_scaled(&rate.integral(), 1.0);
                if p.degree() > MAX_DEGREE {
                    return None;
                }
                traj.push((v, p));
            }
        }
        Some(traj)
    }
}

/// True when `n` holds over all of `[0, span]` along `traj`.
pub fn holds_over(
    n: &NumCond,
    traj: &Traj,
    values: &[Option<f64>],
    duration: f64,
    span: f64,
) -> Option<bool> {
    let p = expr_poly(&n.expr, traj, values, duration)?;
    let (lo, hi) = p.range_on(span);
    Some(match n.op {
        CompOp::Ge => lo >= -TOLERANCE,
        CompOp::Gt => lo > TOLERANCE,
        CompOp::Le => hi <= TOLERANCE,
        CompOp::Lt => hi < -TOLERANCE,
        CompOp::Eq => lo >= -TOLERANCE && hi <= TOLERANCE,
    })
}

/// True when `n` holds at `τ = span` along `traj`.
pub(super) fn holds_at(
    n: &NumCond,
    traj: &Traj,
    values: &[Option<f64>],
    duration: f64,
    span: f64,
) -> Option<bool> {
    let v = expr_poly(&n.expr, traj, values, duration)?.at(span);
    Some(match n.op {
        CompOp::Ge => v >= -TOLERANCE,
        CompOp::Gt => v > TOLERANCE,
        CompOp::Le => v <= TOLERANCE,
        CompOp::Lt => v < -TOLERANCE,
        CompOp::Eq => v.abs() <= TOLERANCE,
    })
}

impl ContinuousModel {
    /// The time of the chain step at `node` (pinned by the caller) and the
    /// trajectories from the last chain step to it, with every invariant of
    /// `prev`'s open actions checked over the interval. `ending`: the step
    /// ends this open action (its end may be chosen later than earliest);
    /// `starting`: the step starts this action (its start may be chosen
    /// later than earliest, [`super::late_start`]).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn exact_interval(
        &self,
        task: &Task,
        prev: &State,
        next: &State,
        node: u32,
        last: u32,
        ending: Option<&OpenAction>,
        starting: Option<crate::task::ActionId>,
    ) -> Option<(Ticks, f64, Traj)> {
        let exact = self.exact.as_ref()?;
        let last_t = next.stn.earliest(last);
        let values = &prev.values;
        let traj = exact.trajectories(self, &prev.open, values)?;
        let earliest = next.stn.earliest(node);
        let invariants_hold = |span: f64| -> Option<bool> {
            for o in &prev.open {
                let a = task.actions.get(o.action.index())?;
                for n in &a.inv.num {
                    if self.expr_is_symbolic(&n.expr, false)
                        && !holds_over(n, &traj, values, o.value, span)?
                    {
                        return Some(false);
                    }
                }
            }
            Some(true)
        };
        let mut time = earliest;
        if let Some(o) = ending.filter(|o| self.has_rates(o.action) && o.lo < o.hi && o.hi < NO_MAX)
        {
            let act = task.actions.get(o.action.index())?;
            let mut latest = next.stn.earliest(o.start_node).saturating_add(o.hi);
            for other in &prev.open {
                if other.start_node != o.start_node
                    && other.hi < NO_MAX
                    && self.has_rates(other.action)
                {
                    let bound =
                        next.stn.earliest(other.start_node) + other.hi - crate::schedule::EPSILON;
                    latest = latest.min(bound);
                }
            }
            if latest > earliest {
                time = latest_safe(
                    self,
                    task,
                    &prev.open,
                    values,
                    act,
                    o,
                    &traj,
                    last_t,
                    earliest,
                    latest,
                    &invariants_hold,
                )?
                .unwrap_or(earliest);
            }
        }
        if let Some(action) = starting.filter(|&a| self.has_rates(a)) {
            let late = super::late_start::LateStart {
                model: self,
                task,
                prev,
                next,
                action,
                traj: &traj,
                last_t,
                invariants_hold: &invariants_hold,
            };
            time = late.choose(earliest)?;
        }
        let span = to_units(time - last_t);
        if !invariants_hold(span)? {
            return None;
        }
        Some((time, span, traj))
    }
}

/// The latest time in `[earliest, latest]` at which `o` can end: the
/// invariants hold over the interval up to it and its end conditions at it.
/// Candidates are the bounds and a tick either side of every root and
/// extreme point of the conditions' polynomials, none where a watched
/// condition is within [`BOUNDARY_MARGIN`] of its boundary; `Some(None)`
/// when none fits. `open`: the actions open over the interval (`o` among
/// them), `values`: the values at its start (`last_t`).
#[allow(clippy::too_many_arguments)]
pub(super) fn latest_safe(
    model: &ContinuousModel,
    task: &Task,
    open: &[OpenAction],
    values: &[Option<f64>],
    act: &crate::task::GroundAction,
    o: &OpenAction,
    traj: &Traj,
    last_t: Ticks,
    earliest: Ticks,
    latest: Ticks,
    invariants_hold: &dyn Fn(f64) -> Option<bool>,
) -> Option<Option<Ticks>> {
    let max_span = to_units(latest - last_t);
    let mut watched: Vec<(&NumCond, f64)> = Vec::new();
    for other in open {
        let a = task.actions.get(other.action.index())?;
        watched.extend(a.inv.num.iter().map(|n| (n, other.value)));
    }
    watched.extend(act.end_cond.num.iter().map(|n| (n, o.value)));
    let mut candidates = vec![latest, earliest];
    let unit = TICKS_PER_UNIT as f64;
    for (n, d) in &watched {
        if !model.expr_is_symbolic(&n.expr, false) {
            continue;
        }
        let p = expr_poly(&n.expr, traj, values, *d)?;
        let mut points = p.roots_in(0.0, max_span);
        points.extend(p.derivative().roots_in(0.0, max_span));
        for x in points {
            let t = last_t + (x * unit).floor() as Ticks;
            for c in [t - 1, t, t + 1] {
                if c > earliest && c < latest {
                    candidates.push(c);
                }
            }
        }
    }
    candidates.sort_unstable_by(|a, b| b.cmp(a));
    candidates.dedup();
    for c in candidates {
        let span = to_units(c - last_t);
        if !invariants_hold(span)? {
            continue;
        }
        // Not on a boundary: a tank exactly empty at the end holds `>= 0`
        // exactly, but VAL's root finding sees it fail by rounding.
        let mut on_boundary = false;
        for (n, d) in &watched {
            if n.op != CompOp::Eq
                && model.expr_is_symbolic(&n.expr, false)
                && expr_poly(&n.expr, traj, values, *d)?.at(span).abs() <= BOUNDARY_MARGIN
            {
                on_boundary = true;
                break;
            }
        }
        if on_boundary {
            continue;
        }
        let mut ends_ok = true;
        for n in &act.end_cond.num {
            if model.expr_is_symbolic(&n.expr, false) && !holds_at(n, traj, values, o.value, span)?
            {
                ends_ok = false;
                break;
            }
        }
        if ends_ok {
            return Some(Some(c));
        }
    }
    Some(None)
}
