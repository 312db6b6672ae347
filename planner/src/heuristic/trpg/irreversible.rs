//! Irreversible deletes in the relaxed plan.
//!
//! The relaxation ignores deletes, so it may support a step through an
//! action that deletes, for good, a fact the same step needs: a fact true in
//! the state that no action, event or rule adds. In a real plan the reader
//! must come before the deleter, which it cannot when its support goes
//! through the deleter. IPC 2004 UMTS-flaw is built on this trap: `FLAW`
//! gives `rab-ok` in 4 time units instead of five actions, and deletes
//! `initiated`, which the final `BS` step needs; the relaxed plan through
//! `FLAW` is shorter than any real one, its value does not change along the
//! real plan's first ten steps, and the search drowns in that plateau.
//!
//! After extraction, [`Irreversible::conflicts`] lists the relaxed plan's
//! actions that delete for good a fact true in the state that a later
//! action of the plan needs and whose support chain goes through the
//! deleter. The graph is then built once more without them; its estimate
//! replaces the first one only when the goal stays reachable. Leaving the
//! actions out only changes the estimate, never the dead-end verdict (the
//! first graph decides that), so pruning stays sound.

use super::{FlatLists, Graph, Now, Origin, Trpg};
use crate::heuristic::view::holds;
use crate::task::FactId;

/// Per task: which facts each relaxed action deletes for good.
#[derive(Debug, Default)]
pub(super) struct Irreversible {
    /// Per relaxed action: the facts it deletes that nothing adds.
    deletes: FlatLists,
    /// Some action deletes such a fact.
    any: bool,
}

impl Irreversible {
    pub(super) fn new(t: &Trpg<'_>) -> Irreversible {
        let n = t.n_facts;
        let mut added = vec![false; n];
        for a in &t.actions {
            for &f in &a.add {
                if let Some(x) = added.get_mut(f as usize) {
                    *x = true;
                }
            }
        }
        let lists: Vec<Vec<u32>> = (t.actions.iter())
            .map(|a| match a.origin {
                Origin::Snap(_) => (a.del.iter().copied())
                    .filter(|&f| added.get(f as usize) == Some(&false))
                    .collect(),
                _ => Vec::new(),
            })
            .collect();
        Irreversible {
            any: lists.iter().any(|l| !l.is_empty()),
            deletes: FlatLists::new(lists.iter().map(Vec::as_slice)),
        }
    }

    /// The relaxed actions of the plan `chosen` (extracted from `g`) to
    /// leave out: each deletes for good a fact true in `s` that another
    /// action of the plan needs whose support goes through the deleter.
    /// Sorted, without repeats.
    pub(super) fn conflicts(
        &self,
        t: &Trpg<'_>,
        s: &Now<'_>,
        g: &Graph,
        chosen: &[u32],
    ) -> Vec<usize> {
        let mut out = Vec::new();
        if !self.any {
            return out;
        }
        let in_plan = |i: usize| chosen.get(i).is_some_and(|&c| c > 0);
        // Allocated at the first candidate pair; reset entry by entry.
        let mut seen: Vec<bool> = Vec::new();
        let mut stack = Vec::new();
        for (d, &count) in chosen.iter().enumerate() {
            if count == 0 {
                continue;
            }
            let doomed = self.deletes.get(d);
            if doomed.is_empty() {
                continue;
            }
            let task_action = t.actions[d].action;
            let conflict = doomed
                .iter()
                .filter(|&&f| holds(s.facts, FactId(f)))
                .any(|&f| {
                    t.by_pos.get(f as usize).iter().any(|&c| {
                        let c = c as usize;
                        c != d
                            && in_plan(c)
                            && (task_action.is_none() || t.actions[c].action != task_action)
                            && supported_through(t, g, &in_plan, c, d, &mut seen, &mut stack)
                    })
                });
            if conflict {
                out.push(d);
            }
        }
        out
    }
}

/// True when relaxed action `target` is on the support chain of `from` in
/// the relaxed plan: an achiever of one of its conditions, of theirs, and so
/// on (facts true in the state need no achiever). `seen` is all false
/// before and after (or empty: then sized here).
#[allow(clippy::ptr_arg)] // resized at its first use
fn supported_through(
    t: &Trpg<'_>,
    g: &Graph,
    in_plan: &dyn Fn(usize) -> bool,
    from: usize,
    target: usize,
    seen: &mut Vec<bool>,
    stack: &mut Vec<usize>,
) -> bool {
    if seen.is_empty() {
        seen.resize(t.actions.len(), false);
    }
    let mut visited = Vec::new();
    stack.clear();
    stack.push(from);
    let mut found = false;
    while let Some(x) = stack.pop() {
        if x == target {
            found = true;
            break;
        }
        if seen.get(x).copied().unwrap_or(true) {
            continue;
        }
        seen[x] = true;
        visited.push(x);
        let a = &t.actions[x];
        let free_pos = |f: u32| g.timed && g.now_pos.get(f as usize) == Some(&true);
        let free_neg = |f: u32| g.timed && g.now_neg.get(f as usize) == Some(&true);
        for &f in &a.pos {
            if free_pos(f) {
                continue;
            }
            if let Some(&ach) = g.fact_achiever.get(f as usize) {
                if ach != usize::MAX && in_plan(ach) {
                    stack.push(ach);
                }
            }
        }
        for &f in &a.neg {
            if free_neg(f) {
                continue;
            }
            if let Some(&ach) = g.neg_achiever.get(f as usize) {
                if ach != usize::MAX && in_plan(ach) {
                    stack.push(ach);
                }
            }
        }
        if let Some(p) = a.parent {
            stack.push(p);
        }
    }
    for x in visited {
        seen[x] = false;
    }
    found
}
