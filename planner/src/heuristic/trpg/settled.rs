//! Numeric variables whose value no longer matters to the timed graph
//! ([`super::timed`]) of a state.
//!
//! The graph's intervals only widen from layer to layer and interval
//! evaluation is inclusion-monotone, so a numeric condition that holds at
//! the first layer (the state's values) holds at every later one. A
//! variable is *settled* in a state when every numeric condition reading it
//! (of a relaxed action, plain or inside a formula, or of the goal and the
//! bound) already holds there and no numeric effect's expression reads it:
//! widening it further can change no condition and no other variable's
//! increment, so the graph need not apply the effects that write it, nor
//! make layers for their repetitions. The relaxed plan reads a variable's
//! layers only for a condition that does not hold in the state
//! ([`super::Extraction::numeric`]), and none of those reads a settled one.
//!
//! On IPC 2004 UMTS every resource bound (`(<= (has-mobile-cpu) ...)`)
//! holds in every state of the relaxation, and the resource updates of 90
//! durative actions were most of the graph's work.

use super::{formula_nums, num_holds, FlatLists, RelaxedAction, Trpg};
use crate::heuristic::interval::{eval_interval, Interval};
use crate::task::{Formula, NumCond};

/// In a reader list: the condition is one of the action's complex formulas.
const COMPLEX: u32 = u32::MAX;

/// Per task: which conditions and effects read each variable.
#[derive(Debug, Default)]
pub(super) struct NumericReaders {
    /// Per variable: some numeric effect's expression reads it.
    read_by_effect: Vec<bool>,
    /// Per variable: some relaxed action's numeric effect writes it.
    written: Vec<bool>,
    /// Per variable: pairs `(relaxed action, index in its numeric
    /// conditions or COMPLEX)` of the conditions that read it, flat.
    readers: FlatLists,
}

fn reads(c: &NumCond, v: usize) -> bool {
    c.expr.terms.iter().any(|(x, _)| x.index() == v)
        || c.expr.nonlinear.is_some() && c.expr.vars().iter().any(|x| x.index() == v)
}

fn cond_vars(c: &NumCond, out: &mut Vec<usize>) {
    out.extend(c.expr.vars().iter().map(|x| x.index()));
}

impl NumericReaders {
    pub(super) fn new(t: &Trpg<'_>) -> NumericReaders {
        let n = t.task.vars.len();
        let mut read_by_effect = vec![false; n];
        let mut written = vec![false; n];
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n];
        let mut vars = Vec::new();
        for (i, a) in t.actions.iter().enumerate() {
            for e in &a.effects {
                if let Some(w) = written.get_mut(e.var.index()) {
                    *w = true;
                }
                for v in e.expr.vars() {
                    if let Some(r) = read_by_effect.get_mut(v.index()) {
                        *r = true;
                    }
                }
            }
            for (k, c) in a.num.iter().enumerate() {
                vars.clear();
                cond_vars(c, &mut vars);
                vars.sort_unstable();
                vars.dedup();
                for &v in &vars {
                    if let Some(list) = lists.get_mut(v) {
                        list.extend([i as u32, k as u32]);
                    }
                }
            }
            vars.clear();
            for f in &a.complex {
                for c in formula_nums(f) {
                    cond_vars(c, &mut vars);
                }
            }
            vars.sort_unstable();
            vars.dedup();
            for &v in &vars {
                if let Some(list) = lists.get_mut(v) {
                    list.extend([i as u32, COMPLEX]);
                }
            }
        }
        NumericReaders {
            read_by_effect,
            written,
            readers: FlatLists::new(lists.iter().map(Vec::as_slice)),
        }
    }

    /// The settled variables of the state `values` (its values as points),
    /// `dur` giving each relaxed action's `?duration` as the graph reads it.
    pub(super) fn settled(
        &self,
        t: &Trpg<'_>,
        values: &[Option<Interval>],
        dur: &dyn Fn(&RelaxedAction) -> Interval,
        out: &mut Vec<bool>,
    ) {
        out.clear();
        out.resize(values.len(), false);
        let zero = Interval::point(0.0);
        let goal = &t.task.goal;
        for (v, slot) in out.iter_mut().enumerate() {
            if !self.written.get(v).copied().unwrap_or(false)
                || self.read_by_effect.get(v).copied().unwrap_or(true)
            {
                continue;
            }
            let goal_ok = t
                .goal_num
                .iter()
                .filter(|c| reads(c, v))
                .all(|c| num_holds(c, values, zero))
                && goal.complex.iter().all(|f| nums_hold(f, v, values, zero));
            if !goal_ok {
                continue;
            }
            let list = self.readers.get(v);
            let ok = list.chunks_exact(2).all(|pair| {
                let (i, k) = (pair[0] as usize, pair[1]);
                let Some(a) = t.actions.get(i) else {
                    return false;
                };
                let d = dur(a);
                if k == COMPLEX {
                    a.complex.iter().all(|f| nums_hold(f, v, values, d))
                } else {
                    a.num
                        .get(k as usize)
                        .is_some_and(|c| num_holds(c, values, d))
                }
            });
            *slot = ok;
        }
    }
}

/// Every numeric comparison inside `f` that reads variable `v` holds.
fn nums_hold(f: &Formula, v: usize, values: &[Option<Interval>], d: Interval) -> bool {
    formula_nums(f)
        .iter()
        .filter(|c| reads(c, v))
        .all(|c| eval_interval(&c.expr, values, d).is_some_and(|x| x.may_satisfy(c.op)))
}
