//! Open actions that can never all end.
//!
//! The relaxation ignores deletes, so it lets every open action end. In the
//! search, though, an end that deletes a fact another open action's `over
//! all` condition needs (or adds one it needs false) is rejected while that
//! action is open: the other must end first. When these "must end first"
//! relations among the open actions form a cycle, no order of ends works
//! and the state is a dead end. Two `take_image` actions of one rover
//! sharing a calibration (each end deletes `calibrated`, each invariant
//! needs it) are the common case: on ipc2002 rovers hand-coded p01 EHC got
//! stuck in such a state at h = 6 with both ends rejected.
//!
//! Only unconditional effects and fact invariants count, so a cycle found
//! is a real one.

use crate::task::{FactId, Task};

/// Per task action: what its end does to other actions' invariants.
#[derive(Debug, Default)]
pub(super) struct EndConflicts {
    /// Facts the end deletes and does not add (sorted).
    breaks_pos: Vec<Vec<FactId>>,
    /// Facts the end adds and does not delete (sorted).
    breaks_neg: Vec<Vec<FactId>>,
    /// The `over all` facts (sorted): needed true / needed false.
    inv_pos: Vec<Vec<FactId>>,
    inv_neg: Vec<Vec<FactId>>,
    /// Some end breaks some invariant: otherwise no check is needed.
    any: bool,
}

fn sorted(mut v: Vec<FactId>) -> Vec<FactId> {
    v.sort_unstable();
    v.dedup();
    v
}

/// True when the sorted lists share an element.
fn meet(a: &[FactId], b: &[FactId]) -> bool {
    let (mut i, mut j) = (0, 0);
    while let (Some(x), Some(y)) = (a.get(i), b.get(j)) {
        match x.cmp(y) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => return true,
        }
    }
    false
}

impl EndConflicts {
    pub(super) fn new(task: &Task) -> EndConflicts {
        let mut out = EndConflicts::default();
        for a in &task.actions {
            let del = sorted(a.end_eff.del.to_vec());
            let add = sorted(a.end_eff.add.to_vec());
            let net_del = del
                .iter()
                .filter(|f| add.binary_search(f).is_err())
                .copied();
            let net_add = add
                .iter()
                .filter(|f| del.binary_search(f).is_err())
                .copied();
            out.breaks_pos.push(net_del.collect());
            out.breaks_neg.push(net_add.collect());
            out.inv_pos.push(sorted(a.inv.pos.to_vec()));
            out.inv_neg.push(sorted(a.inv.neg.to_vec()));
        }
        let breaks_any = |breaks: &[Vec<FactId>], inv: &[Vec<FactId>]| {
            let needed: Vec<FactId> = sorted(inv.iter().flatten().copied().collect());
            breaks.iter().any(|b| meet(b, &needed))
        };
        out.any =
            breaks_any(&out.breaks_pos, &out.inv_pos) || breaks_any(&out.breaks_neg, &out.inv_neg);
        out
    }

    /// The end of action `a` cannot happen while action `b` is open.
    fn blocks(&self, a: usize, b: usize) -> bool {
        fn get(v: &[Vec<FactId>], i: usize) -> &[FactId] {
            v.get(i).map(Vec::as_slice).unwrap_or(&[])
        }
        meet(get(&self.breaks_pos, a), get(&self.inv_pos, b))
            || meet(get(&self.breaks_neg, a), get(&self.inv_neg, b))
    }

    /// True when the open actions (task action indices, one entry per open
    /// instance) cannot all end: repeatedly ending one whose end blocks no
    /// other open action leaves some open.
    /// Whether `open_count` open actions can deadlock at all (cheap: lets the
    /// caller skip collecting them).
    pub(super) fn may_deadlock(&self, open_count: usize) -> bool {
        self.any && open_count >= 2
    }

    pub(super) fn deadlocked(&self, open: &[usize]) -> bool {
        if !self.may_deadlock(open.len()) {
            return false;
        }
        let mut left: Vec<usize> = open.to_vec();
        loop {
            let free = (0..left.len())
                .find(|&i| (0..left.len()).all(|j| j == i || !self.blocks(left[i], left[j])));
            match free {
                Some(i) => {
                    left.swap_remove(i);
                    if left.len() < 2 {
                        return false;
                    }
                }
                None => return true,
            }
        }
    }
}
