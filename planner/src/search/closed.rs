//! Duplicate detection.
//!
//! Two states are duplicates when their facts, numeric values, open actions
//! (with the duration `?duration` reads) and timeline position are equal, as
//! in POPF, which also ignores the temporal constraints. One refinement: a
//! duplicate is still kept when its earliest schedule ends strictly earlier
//! than every state seen with that key (an earlier state can meet deadlines a
//! later one cannot). Because the constraints are otherwise ignored, a
//! pruned duplicate may have been the only way to a schedulable plan; the
//! search records that it pruned one so exhausting the space is not reported
//! as a proof of unsolvability for temporal tasks.
//!
//! With monotone variables ([`super::dominance`]) the key leaves them out
//! and a state is pruned when one seen with the same key is at least as
//! early and at least as good in every monotone variable (it dominates);
//! the states kept per key form a Pareto front.

use super::dominance::Monotone;
use super::state::{State, StateKey};
use crate::schedule::Ticks;
use rustc_hash::FxHashMap;

/// A state kept: its time and its monotone values, oriented so that larger
/// is better (`None` for an undefined value, equal only to itself).
#[derive(Debug)]
struct Kept {
    time: Ticks,
    values: Vec<Option<f64>>,
}

impl Kept {
    /// True when `self` is at least as early and as good as `other`.
    fn dominates(&self, other: &Kept) -> bool {
        self.time <= other.time
            && self
                .values
                .iter()
                .zip(&other.values)
                .all(|(a, b)| match (a, b) {
                    (Some(a), Some(b)) => a >= b,
                    (None, None) => true,
                    _ => false,
                })
    }
}

/// States seen so far.
#[derive(Debug, Default)]
pub struct Closed {
    seen: FxHashMap<StateKey, Vec<Kept>>,
    monotone: Vec<Monotone>,
    bytes: usize,
    /// A state was pruned as a duplicate.
    pub pruned: u64,
}

impl Closed {
    /// Duplicate detection with dominance on `monotone` variables.
    pub fn new(monotone: &[Monotone]) -> Closed {
        Closed {
            monotone: monotone.to_vec(),
            ..Closed::default()
        }
    }

    /// Records `s`; false when it is a duplicate (or dominated) to prune.
    pub fn insert(&mut self, s: &State) -> bool {
        let key = s.key_without(&self.monotone);
        let kept = Kept {
            time: s.time(),
            values: self
                .monotone
                .iter()
                .map(|&(v, dir)| s.values.get(v).copied().flatten().map(|x| dir * x))
                .collect(),
        };
        match self.seen.get_mut(&key) {
            Some(front) => {
                if front.iter().any(|k| k.dominates(&kept)) {
                    self.pruned += 1;
                    return false;
                }
                let before = front.len();
                front.retain(|k| !kept.dominates(k));
                if front.len() >= before {
                    self.bytes += 16 + 8 * kept.values.len();
                }
                front.push(kept);
                true
            }
            None => {
                self.bytes += key.bytes() + 16 + 8 * kept.values.len();
                self.seen.insert(key, vec![kept]);
                true
            }
        }
    }

    /// Approximate heap bytes.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    pub fn len(&self) -> usize {
        self.seen.len()
    }

    pub fn is_empty(&self) -> bool {
        self.seen.is_empty()
    }
}
