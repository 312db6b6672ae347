//! The world state during execution: a bitset of true atoms and a vector of
//! numeric values (`None` = undefined), both indexed by dense ids.

use crate::world::{AtomId, FluentId};

#[derive(Clone, Debug, Default, PartialEq)]
pub struct State {
    facts: Vec<u64>,
    values: Vec<Option<f64>>,
}

impl State {
    pub fn has(&self, a: AtomId) -> bool {
        let i = a.0 as usize;
        self.facts
            .get(i / 64)
            .is_some_and(|w| w & (1u64 << (i % 64)) != 0)
    }

    pub fn set(&mut self, a: AtomId, on: bool) {
        let i = a.0 as usize;
        if self.facts.len() <= i / 64 {
            if !on {
                return;
            }
            self.facts.resize(i / 64 + 1, 0);
        }
        let bit = 1u64 << (i % 64);
        if on {
            self.facts[i / 64] |= bit;
        } else {
            self.facts[i / 64] &= !bit;
        }
    }

    pub fn value(&self, f: FluentId) -> Option<f64> {
        self.values.get(f.0 as usize).copied().flatten()
    }

    pub fn set_value(&mut self, f: FluentId, v: Option<f64>) {
        let i = f.0 as usize;
        if self.values.len() <= i {
            self.values.resize(i + 1, None);
        }
        self.values[i] = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_and_clear_bits_and_values() {
        let mut s = State::default();
        assert!(!s.has(AtomId(200)));
        s.set(AtomId(200), true);
        s.set(AtomId(3), true);
        assert!(s.has(AtomId(200)) && s.has(AtomId(3)));
        s.set(AtomId(200), false);
        assert!(!s.has(AtomId(200)));
        assert_eq!(s.value(FluentId(5)), None);
        s.set_value(FluentId(5), Some(2.5));
        assert_eq!(s.value(FluentId(5)), Some(2.5));
    }
}
