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

use super::state::{State, StateKey};
use crate::schedule::Ticks;
use rustc_hash::FxHashMap;

/// States seen so far.
#[derive(Debug, Default)]
pub struct Closed {
    seen: FxHashMap<StateKey, Ticks>,
    bytes: usize,
    /// A state was pruned as a duplicate.
    pub pruned: u64,
}

impl Closed {
    /// Records `s`; false when it is a duplicate to prune.
    pub fn insert(&mut self, s: &State) -> bool {
        let key = s.key();
        let time = s.time();
        match self.seen.get_mut(&key) {
            Some(best) if time >= *best => {
                self.pruned += 1;
                false
            }
            Some(best) => {
                *best = time;
                true
            }
            None => {
                self.bytes += key.bytes() + 16;
                self.seen.insert(key, time);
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
