//! Resource accounting for the relaxed plan.
//!
//! The interval relaxation lets a consumption only lower a variable's lower
//! bound, so a condition such as `(>= (energy ?r) 8)` stays reachable however
//! much the relaxed plan spends: a rover with 50 units and a relaxed plan of
//! twenty moves of 8 each looks as close to the goal as one with 160 units,
//! and enforced hill-climbing walks into states where a rover is stranded
//! (ipc2002 rovers hand-coded p01: EHC fails at h = 12 with two rovers at 1
//! and 8 units, every successor a duplicate or a dead end).
//!
//! After extraction, for every variable some chosen action guards with a
//! one-variable bound (`v >= k` or `v <= k`), the relaxed plan's summed
//! consumption is compared with what the state holds: the plan's actions,
//! in whatever order, leave at least `min(k_i - c_i)` over its guarded
//! consumers `i` (threshold `k_i`, consumption `c_i`), so when
//! `x0 + P - C` falls short of that, the best producer of the variable is
//! added as often as the deficit needs (with its own conditions, whose
//! achievers may consume more: a few rounds).

use super::super::interval::{eval_interval, Interval};
use super::{Extraction, RelaxedAction, Trpg, INF, MAX_REPEAT};
use crate::task::{AssignOp, CompOp, NumCond, NumEffect};

/// A one-variable bound in a relaxed action's condition, in the direction
/// `dir`: `dir * v >= k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Guard {
    pub(super) var: u32,
    /// +1: a lower bound on the variable; -1: an upper bound.
    pub(super) dir: f64,
    pub(super) k: f64,
}

/// How many times the accounting may add producers (each round may add
/// producers whose conditions consume more).
const ROUNDS: usize = 3;

/// The guard `c` sets, when it is a bound on one variable with no
/// `?duration` and no non-linear part.
pub(super) fn guard_of(c: &NumCond) -> Option<Guard> {
    let e = &c.expr;
    if e.duration != 0.0 || e.nonlinear.is_some() || e.terms.len() != 1 {
        return None;
    }
    let &(var, a) = e.terms.first()?;
    if a == 0.0 || !a.is_finite() || !e.constant.is_finite() {
        return None;
    }
    // `a v + b >= 0` is `sign(a) v >= -b / |a|`; `a v + b <= 0` is
    // `-sign(a) v >= b / |a|`.
    let (dir, k) = match c.op {
        CompOp::Ge | CompOp::Gt => (a.signum(), -e.constant / a.abs()),
        CompOp::Le | CompOp::Lt => (-a.signum(), e.constant / a.abs()),
        CompOp::Eq => return None,
    };
    Some(Guard {
        var: var.index() as u32,
        dir,
        k,
    })
}

/// The guards of a relaxed action's conditions.
pub(super) fn guards_of(a: &RelaxedAction) -> Vec<Guard> {
    let mut out: Vec<Guard> = a.num.iter().filter_map(guard_of).collect();
    out.sort_by_key(|g| (g.var, g.dir > 0.0));
    out
}

/// The change one application of effect `e` makes to `dir * var` in the
/// state (`vars`, the state's values as points), at the end of its
/// interval most favourable to `dir * var` (the least consumption, the
/// largest gain); `None` when it cannot be evaluated.
fn change(e: &NumEffect, vars: &[Option<Interval>], d: Interval, dir: f64) -> Option<f64> {
    let v = eval_interval(&e.expr, vars, d)?;
    let pick = |x: Interval, up: bool| if up { x.hi } else { x.lo };
    let delta = match e.op {
        AssignOp::Increase => dir * pick(v, dir > 0.0),
        AssignOp::Decrease => -dir * pick(v, dir < 0.0),
        AssignOp::Assign => {
            let cur = vars.get(e.var.index()).copied().flatten()?;
            dir * (pick(v, dir > 0.0) - if dir > 0.0 { cur.lo } else { cur.hi })
        }
        AssignOp::ScaleUp | AssignOp::ScaleDown => return None,
    };
    delta.is_finite().then_some(delta)
}

/// Per (variable, direction) of the relaxed plan: consumption, production
/// and the level its guarded consumers leave at least.
#[derive(Clone, Copy, Debug)]
struct Balance {
    var: u32,
    dir: f64,
    consumed: f64,
    produced: f64,
    floor: f64,
}

impl Trpg<'_> {
    /// Relaxed actions with an additive or assigning effect on each variable.
    pub(super) fn producer_lists(&self) -> Vec<Vec<u32>> {
        let n_vars = self.task.vars.len();
        let mut out = vec![Vec::new(); n_vars];
        for (i, a) in self.actions.iter().enumerate() {
            for e in &a.effects {
                if let Some(list) = out.get_mut(e.var.index()) {
                    if list.last() != Some(&(i as u32)) {
                        list.push(i as u32);
                    }
                }
            }
        }
        out
    }
}

impl Extraction<'_, '_> {
    /// Adds producers for the resources the relaxed plan overspends (see
    /// the module text); runs the agenda for what they need.
    pub(super) fn account_resources(&mut self) {
        if self.t.guarded_vars == 0 {
            return;
        }
        let vars0: Vec<Option<Interval>> = self
            .s
            .values
            .iter()
            .map(|v| v.map(Interval::point))
            .collect();
        for _ in 0..ROUNDS {
            let balances = self.balances(&vars0);
            let mut added = false;
            for b in balances {
                let x0 = match self.s.values.get(b.var as usize).copied().flatten() {
                    Some(v) => b.dir * v,
                    None => continue,
                };
                let deficit = b.floor - (x0 + b.produced - b.consumed);
                if deficit <= 1e-9 {
                    continue;
                }
                if let Some((gain, i)) = self.best_producer(b.var, b.dir, &vars0) {
                    let reps = (deficit / gain).ceil().clamp(1.0, MAX_REPEAT) as u32;
                    let have = self.chosen.get(i).copied().unwrap_or(0);
                    self.choose(i, have.saturating_add(reps));
                    added = true;
                }
            }
            if !added {
                return;
            }
            self.run_agenda();
        }
    }

    /// The balance of every guarded (variable, direction) of the chosen actions.
    fn balances(&self, vars0: &[Option<Interval>]) -> Vec<Balance> {
        let mut out: Vec<Balance> = Vec::new();
        let find = |out: &mut Vec<Balance>, var: u32, dir: f64| -> usize {
            match out.iter().position(|b| b.var == var && b.dir == dir) {
                Some(p) => p,
                None => {
                    out.push(Balance {
                        var,
                        dir,
                        consumed: 0.0,
                        produced: 0.0,
                        floor: f64::INFINITY,
                    });
                    out.len() - 1
                }
            }
        };
        // The guarded directions first: only they are accounted.
        for (i, &count) in self.chosen.iter().enumerate() {
            if count == 0 {
                continue;
            }
            for g in self.t.guards.get(i).map(Vec::as_slice).unwrap_or(&[]) {
                find(&mut out, g.var, g.dir);
            }
        }
        if out.is_empty() {
            return out;
        }
        for (i, &count) in self.chosen.iter().enumerate() {
            if count == 0 {
                continue;
            }
            let a = &self.t.actions[i];
            if a.effects.is_empty() {
                continue;
            }
            let d = self.t.duration_of(self.s, a.action);
            for e in &a.effects {
                let var = e.var.index() as u32;
                for b in out.iter_mut().filter(|b| b.var == var) {
                    let Some(delta) = change(e, vars0, d, b.dir) else {
                        continue;
                    };
                    if delta < 0.0 {
                        b.consumed += -delta * f64::from(count);
                        // A guarded consumer leaves at least its threshold
                        // less its consumption.
                        let guard = self
                            .t
                            .guards
                            .get(i)
                            .and_then(|gs| gs.iter().find(|g| g.var == var && g.dir == b.dir));
                        if let Some(g) = guard {
                            b.floor = b.floor.min(g.k + delta);
                        }
                    } else {
                        // An assignment repeated after spending refills
                        // at least what it refills from the state.
                        b.produced += delta * f64::from(count);
                    }
                }
            }
        }
        out.retain(|b| b.floor.is_finite() && b.consumed > 0.0);
        out
    }

    /// The reached relaxed action adding most to `dir * var` in one
    /// application (ties: the earliest layer, then the lowest index).
    fn best_producer(
        &self,
        var: u32,
        dir: f64,
        vars0: &[Option<Interval>],
    ) -> Option<(f64, usize)> {
        let mut best: Option<(f64, u32, usize)> = None;
        for &i in self
            .t
            .producers
            .get(var as usize)
            .map(Vec::as_slice)
            .unwrap_or(&[])
        {
            let i = i as usize;
            let l = self.g.action_layer.get(i).copied().unwrap_or(INF);
            if l == INF {
                continue;
            }
            let a = &self.t.actions[i];
            let d = self.t.duration_of(self.s, a.action);
            let gain: f64 = (a.effects.iter())
                .filter(|e| e.var.index() as u32 == var)
                .filter_map(|e| change(e, vars0, d, dir))
                .sum();
            if gain > 1e-9 {
                let better = match best {
                    None => true,
                    Some((bg, bl, _)) => gain > bg + 1e-9 || ((gain - bg).abs() <= 1e-9 && l < bl),
                };
                if better {
                    best = Some((gain, l, i));
                }
            }
        }
        best.map(|(gain, _, i)| (gain, i))
    }
}

/// Number of variables some relaxed action guards.
pub(super) fn count_guarded(guards: &[Vec<Guard>], n_vars: usize) -> usize {
    let mut seen = vec![false; n_vars];
    for g in guards.iter().flatten() {
        if let Some(s) = seen.get_mut(g.var as usize) {
            *s = true;
        }
    }
    seen.iter().filter(|&&s| s).count()
}
