//! Which actions may start in a state, without looking at every action.
//!
//! Each action that needs some fact true before it can start or happen
//! (a positive fact of its start condition, or, for a durative action, an
//! invariant fact its start does not set: see `StartFilter` in
//! [`super::successor`]) is filed under one such fact, its key: the one the
//! fewest actions share. An action whose key is false cannot apply, so
//! only the actions filed under the state's true facts, and those without
//! a key, need their conditions checked. On a large task most actions wait
//! for facts that are false (satellite-hand-coded p04: 39392 actions, of
//! which about a thousand are filed under the true facts of a state), and
//! the scan over all actions cost as much as the heuristic.
//!
//! The candidates come out in increasing action order, as a full scan
//! visits them, so the successors and their order are unchanged.

use super::bitset::FactSet;
use crate::task::FactId;

/// Candidates above this share of all actions (and above [`SCAN_MIN`]):
/// a full scan is cheaper than sorting them.
const SCAN_SHARE: usize = 8;
const SCAN_MIN: usize = 64;

/// The actions filed under each fact (see the module docs).
#[derive(Clone, Debug, Default)]
pub struct Candidates {
    /// Actions of fact `f`: `items[start[f]..start[f + 1]]`, increasing.
    start: Vec<u32>,
    items: Vec<u32>,
    /// Actions without a key, increasing.
    unkeyed: Vec<u32>,
    n_actions: usize,
}

impl Candidates {
    /// The index for `n_facts` facts; `needs(i)` lists the facts action `i`
    /// of `n_actions` needs true to apply (any subset of them is sound).
    pub fn new<'a>(
        n_facts: usize,
        n_actions: usize,
        needs: impl Fn(usize) -> Vec<FactId> + 'a,
    ) -> Candidates {
        let lists: Vec<Vec<FactId>> = (0..n_actions)
            .map(|i| {
                let mut l: Vec<FactId> = needs(i)
                    .into_iter()
                    .filter(|f| f.index() < n_facts)
                    .collect();
                l.sort_unstable();
                l.dedup();
                l
            })
            .collect();
        let mut uses = vec![0u32; n_facts];
        for f in lists.iter().flatten() {
            uses[f.index()] += 1;
        }
        let keys: Vec<Option<FactId>> = (lists.iter())
            .map(|l| {
                l.iter()
                    .copied()
                    .min_by_key(|f| (uses[f.index()], f.index()))
            })
            .collect();
        let mut start = vec![0u32; n_facts + 1];
        let mut unkeyed = Vec::new();
        for (i, k) in keys.iter().enumerate() {
            match k {
                Some(f) => start[f.index() + 1] += 1,
                None => unkeyed.push(i as u32),
            }
        }
        for f in 1..start.len() {
            start[f] += start[f - 1];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; n_actions - unkeyed.len()];
        for (i, k) in keys.iter().enumerate() {
            if let Some(f) = k {
                let at = &mut fill[f.index()];
                items[*at as usize] = i as u32;
                *at += 1;
            }
        }
        Candidates {
            start,
            items,
            unkeyed,
            n_actions,
        }
    }

    /// The actions that may apply where `facts` hold, increasing, into
    /// `out`; `false` (and `out` left empty) when they are so many that
    /// scanning every action is cheaper.
    pub fn collect(&self, facts: &FactSet, out: &mut Vec<u32>) -> bool {
        out.clear();
        out.extend_from_slice(&self.unkeyed);
        let limit = (self.n_actions / SCAN_SHARE).max(SCAN_MIN);
        for (w, &word) in facts.words().iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let f = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if let (Some(&a), Some(&b)) = (self.start.get(f), self.start.get(f + 1)) {
                    out.extend_from_slice(&self.items[a as usize..b as usize]);
                }
            }
            if out.len() > limit {
                out.clear();
                return false;
            }
        }
        out.sort_unstable();
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_are_the_actions_whose_key_holds_in_order() {
        // Fact 1 is needed by three actions, fact 2 by two: actions 0 and 3
        // are filed under fact 2, action 1 under fact 1, action 2 has no key.
        let needs = [vec![1, 2], vec![1], vec![], vec![2, 1]];
        let c = Candidates::new(3, 4, |i| needs[i].iter().map(|&f| FactId(f)).collect());
        let mut facts = FactSet::new(3);
        let mut out = Vec::new();
        assert!(c.collect(&facts, &mut out));
        assert_eq!(out, vec![2]);
        facts.insert(FactId(1));
        assert!(c.collect(&facts, &mut out));
        assert_eq!(out, vec![1, 2]);
        facts.insert(FactId(2));
        assert!(c.collect(&facts, &mut out));
        assert_eq!(out, vec![0, 1, 2, 3]);
        facts.remove(FactId(1));
        assert!(c.collect(&facts, &mut out));
        assert_eq!(out, vec![0, 2, 3]);
    }

    #[test]
    fn too_many_candidates_ask_for_a_full_scan() {
        let c = Candidates::new(2, 1000, |i| vec![FactId((i % 10 == 0) as u32)]);
        let mut facts = FactSet::new(2);
        let mut out = Vec::new();
        facts.insert(FactId(1));
        assert!(c.collect(&facts, &mut out));
        assert_eq!(out, (0..1000).step_by(10).collect::<Vec<u32>>());
        facts.insert(FactId(0));
        assert!(!c.collect(&facts, &mut out));
        assert!(out.is_empty());
    }
}
