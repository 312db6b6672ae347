//! A late start for an action with non-linear continuous effects.
//!
//! With non-linear change every chain step is pinned when it is applied, and
//! a start at its earliest time may be cut short by an invariant that a
//! later start would leave room for: a refuel started while the generator is
//! full must stop when the generator reaches its capacity, long before the
//! tank is empty, while the same refuel started once the generator has
//! drained a while can pour the whole tank. So a start of an action with
//! continuous effects is placed at the earliest time from which the action
//! can run as long as from any later start (up to the first deadline of
//! the other open rated actions), assuming nothing else starts or ends in
//! between. Its *run* from a start time is how long it can last: the
//! latest end ([`super::nonlinear::latest_safe`]) at which every invariant
//! of every open action holds over the whole run and its end conditions hold.
//!
//! The run is sampled on a grid of start times and the earliest start
//! reaching the longest run is refined by bisection. Nothing here is
//! trusted: the chosen time is only a candidate, the interval up to it and
//! every later interval are checked exactly as for any other time, and a
//! start the STN cannot take at that time stays at its earliest time.

use super::nonlinear::{holds_at, holds_over, latest_safe};
use super::ContinuousModel;
use crate::numeric::eval_expr;
use crate::schedule::poly::Traj;
use crate::schedule::{to_units, Ticks, EPSILON};
use crate::search::state::{OpenAction, State, NO_MAX};
use crate::task::{ActionId, AssignOp, Task, VarId};

/// Start times sampled between the earliest one and the horizon.
const SAMPLES: i64 = 48;

/// The data of one late-start choice.
pub(super) struct LateStart<'a> {
    pub model: &'a ContinuousModel,
    pub task: &'a Task,
    /// The state before the start, and after it (holding the start's open
    /// action and STN node).
    pub prev: &'a State,
    pub next: &'a State,
    pub action: ActionId,
    /// The trajectories from the last chain step (at `last_t`) on.
    pub traj: &'a Traj,
    pub last_t: Ticks,
    /// The invariants of `prev`'s open actions over `[0, span]` after `last_t`.
    pub invariants_hold: &'a dyn Fn(f64) -> Option<bool>,
}

impl LateStart<'_> {
    /// The start time: `earliest` unless a later one gives a longer run
    /// (and the STN accepts it at `node`).
    pub fn choose(&self, earliest: Ticks) -> Option<Ticks> {
        let Some(open) = self.next.open.iter().find(|o| o.action == self.action) else {
            return Some(earliest);
        };
        if open.hi >= NO_MAX {
            return Some(earliest);
        }
        // Waiting is worth something only while other rated actions run,
        // and no later than the first of their deadlines.
        let mut horizon: Option<Ticks> = None;
        for other in &self.prev.open {
            if other.hi < NO_MAX && self.model.has_rates(other.action) {
                let bound = self.next.stn.earliest(other.start_node) + other.hi - 2 * EPSILON;
                horizon = Some(horizon.map_or(bound, |h: Ticks| h.min(bound)));
            }
        }
        let Some(horizon) = horizon.filter(|&h| h > earliest + 1) else {
            return Some(earliest);
        };
        // Started at once, the run may already be as long as waiting could
        // make it: cut by the action's own bounds, or by conditions on
        // variables no other open action changes (a tank running empty).
        let first = match self.run(earliest, open) {
            Some(Some(Run {
                cut_by_others: false,
                ..
            })) => return Some(earliest),
            Some(Some(run)) => run.ticks,
            _ => -1,
        };
        let step = ((horizon - earliest) / SAMPLES).max(1);
        let mut samples: Vec<(Ticks, Ticks)> = Vec::new();
        let mut s = earliest;
        while s <= horizon {
            if let Some(run) = self.run(s, open).flatten() {
                samples.push((s, run.ticks));
            }
            s += step;
        }
        let Some(best) = samples.iter().map(|&(_, r)| r).max() else {
            return Some(earliest);
        };
        if best <= first + 1 {
            return Some(earliest);
        }
        let good = |r: Ticks| r + 1 >= best;
        let idx = samples.iter().position(|&(_, r)| good(r))?;
        let mut hi = samples.get(idx)?.0;
        let mut lo = if idx == 0 {
            earliest
        } else {
            samples.get(idx - 1)?.0
        };
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if self.run(mid, open).flatten().is_some_and(|r| good(r.ticks)) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let mut probe = self.next.stn.clone();
        let node = open.start_node;
        Some(if probe.fix(node, hi).is_ok() {
            hi
        } else {
            earliest
        })
    }

    /// How long the action can run when it starts at `s`: `None` when it
    /// cannot start then (an invariant of the open actions fails before
    /// `s`, or a condition at the start), `Some(None)` when no end fits.
    fn run(&self, s: Ticks, open: &OpenAction) -> Option<Option<Run>> {
        let model = self.model;
        let exact = model.exact.as_ref()?;
        let act = self.task.actions.get(self.action.index())?;
        let wait = to_units(s - self.last_t);
        if !(self.invariants_hold)(wait)? {
            return None;
        }
        // The values just before the start, then just after it.
        let mut pre = self.prev.values.clone();
        for (v, p) in self.traj {
            *pre.get_mut(v.index())? = Some(p.at(wait));
        }
        let none = Traj::new();
        for n in &act.start_cond.num {
            if model.expr_is_symbolic(&n.expr, false) && !holds_at(n, &none, &pre, open.value, 0.0)?
            {
                return None;
            }
        }
        let mut post = pre.clone();
        for ne in &act.start_eff.num {
            let x = eval_expr(&ne.expr, &pre, open.value)?;
            let slot = post.get_mut(ne.var.index())?;
            *slot = Some(match ne.op {
                AssignOp::Assign => x,
                AssignOp::Increase => (*slot)? + x,
                AssignOp::Decrease => (*slot)? - x,
                AssignOp::ScaleUp => (*slot)? * x,
                AssignOp::ScaleDown if x.abs() > 1e-300 => (*slot)? / x,
                AssignOp::ScaleDown => return None,
            });
        }
        let traj = exact.trajectories(model, &self.next.open, &post)?;
        let holds = |span: f64| -> Option<bool> {
            for o in &self.next.open {
                let a = self.task.actions.get(o.action.index())?;
                for n in &a.inv.num {
                    if model.expr_is_symbolic(&n.expr, false)
                        && !holds_over(n, &traj, &post, o.value, span)?
                    {
                        return Some(false);
                    }
                }
            }
            Some(true)
        };
        if !holds(0.0)? {
            return None;
        }
        let shortest = s + open.lo.max(EPSILON);
        let mut latest = s + open.hi;
        for other in &self.prev.open {
            if other.hi < NO_MAX && model.has_rates(other.action) {
                let bound = self.next.stn.earliest(other.start_node) + other.hi - EPSILON;
                latest = latest.min(bound);
            }
        }
        if latest < shortest {
            return Some(None);
        }
        let Some(end) = latest_safe(
            model,
            self.task,
            &self.next.open,
            &post,
            act,
            open,
            &traj,
            s,
            shortest,
            latest,
            &holds,
        )?
        else {
            return Some(None);
        };
        // What stops the run: the conditions that fail two ticks later.
        let mut cut_by_others = false;
        if end < latest {
            let others: Vec<VarId> = self
                .prev
                .open
                .iter()
                .filter_map(|o| model.rates.get(o.action.index()))
                .flatten()
                .map(|(v, _)| *v)
                .collect();
            let after = to_units(end + 2 - s);
            let inv = self.next.open.iter().filter_map(|o| {
                let a = self.task.actions.get(o.action.index())?;
                Some(a.inv.num.iter().map(move |n| (n, o.value)))
            });
            let ends = act.end_cond.num.iter().map(|n| (n, open.value));
            for (n, d) in inv.flatten().chain(ends) {
                if model.expr_is_symbolic(&n.expr, false)
                    && !holds_at(n, &traj, &post, d, after)?
                    && n.expr.terms.iter().any(|(v, _)| others.contains(v))
                {
                    cut_by_others = true;
                    break;
                }
            }
        }
        Some(Some(Run {
            ticks: end - s,
            cut_by_others,
        }))
    }
}

/// How long an action can run from a start time, and whether a condition
/// on a variable another open action changes cuts it short.
struct Run {
    ticks: Ticks,
    cut_by_others: bool,
}
