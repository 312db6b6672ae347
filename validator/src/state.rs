//! The world state during execution: a bitset of true atoms, a vector of
//! numeric values and a bitset of the defined ones, all indexed by dense ids.
//! (Values and their definedness apart: 8 bytes and a bit per fluent instead
//! of the 16 bytes of an `Option<f64>`, which halves the pages a state of
//! 80,000 fluents touches.)

use crate::world::{AtomId, FluentId};

#[derive(Clone, Debug, Default)]
pub struct State {
    facts: Vec<u64>,
    values: Vec<f64>,
    defined: Vec<u64>,
}

fn bit(bits: &[u64], i: usize) -> bool {
    bits.get(i / 64)
        .is_some_and(|w| w & (1u64 << (i % 64)) != 0)
}

/// Sets or clears bit `i`, growing the set only to set a bit.
fn set_bit(bits: &mut Vec<u64>, i: usize, on: bool) {
    if bits.len() <= i / 64 {
        if !on {
            return;
        }
        bits.resize(i / 64 + 1, 0);
    }
    let mask = 1u64 << (i % 64);
    if on {
        bits[i / 64] |= mask;
    } else {
        bits[i / 64] &= !mask;
    }
}

impl State {
    /// A state with room for `atoms` atoms and `fluents` values.
    pub fn with_capacity(atoms: usize, fluents: usize) -> State {
        State {
            facts: Vec::with_capacity(atoms.div_ceil(64)),
            values: Vec::with_capacity(fluents),
            defined: Vec::with_capacity(fluents.div_ceil(64)),
        }
    }

    pub fn has(&self, a: AtomId) -> bool {
        bit(&self.facts, a.0 as usize)
    }

    pub fn set(&mut self, a: AtomId, on: bool) {
        set_bit(&mut self.facts, a.0 as usize, on);
    }

    pub fn value(&self, f: FluentId) -> Option<f64> {
        let i = f.0 as usize;
        if bit(&self.defined, i) {
            self.values.get(i).copied()
        } else {
            None
        }
    }

    pub fn set_value(&mut self, f: FluentId, v: Option<f64>) {
        let i = f.0 as usize;
        set_bit(&mut self.defined, i, v.is_some());
        if let Some(x) = v {
            if self.values.len() <= i {
                self.values.resize(i + 1, 0.0);
            }
            self.values[i] = x;
        }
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
        s.set_value(FluentId(5), None);
        assert_eq!(s.value(FluentId(5)), None);
        s.set_value(FluentId(70), None);
        assert_eq!(s.value(FluentId(70)), None);
        s.set_value(FluentId(70), Some(-1.0));
        assert_eq!(s.value(FluentId(70)), Some(-1.0));
    }
}
