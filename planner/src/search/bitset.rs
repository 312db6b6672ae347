//! A fixed-size set of facts as packed bits.

use crate::task::FactId;

/// The true facts of a state.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct FactSet {
    words: Vec<u64>,
}

impl FactSet {
    /// An empty set able to hold `n` facts.
    pub fn new(n: usize) -> FactSet {
        FactSet {
            words: vec![0; n.div_ceil(64)],
        }
    }

    /// True when `f` is in the set (false for facts beyond the capacity).
    #[inline]
    pub fn contains(&self, f: FactId) -> bool {
        let i = f.index();
        self.words
            .get(i / 64)
            .is_some_and(|w| w & (1u64 << (i % 64)) != 0)
    }

    /// Adds `f` (ignored beyond the capacity).
    #[inline]
    pub fn insert(&mut self, f: FactId) {
        let i = f.index();
        if let Some(w) = self.words.get_mut(i / 64) {
            *w |= 1u64 << (i % 64);
        }
    }

    /// Removes `f`.
    #[inline]
    pub fn remove(&mut self, f: FactId) {
        let i = f.index();
        if let Some(w) = self.words.get_mut(i / 64) {
            *w &= !(1u64 << (i % 64));
        }
    }

    /// The packed words (for hashing and duplicate detection).
    pub fn words(&self) -> &[u64] {
        &self.words
    }

    /// Approximate heap bytes.
    pub fn bytes(&self) -> usize {
        self.words.len() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_remove_contains() {
        let mut s = FactSet::new(130);
        s.insert(FactId(129));
        s.insert(FactId(3));
        assert!(s.contains(FactId(129)) && s.contains(FactId(3)));
        s.remove(FactId(3));
        assert!(!s.contains(FactId(3)));
        assert!(!s.contains(FactId(5000)));
        s.insert(FactId(5000));
        assert!(!s.contains(FactId(5000)));
    }
}
