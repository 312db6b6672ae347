//! A set of `u32` keys of any length (`[pred, args...]`), interned to dense
//! ids in insertion order, stored flat: one array of all key words, one of
//! offsets, and an open-addressing table of ids. No allocation per key, so
//! millions of reached atoms cost a few dozen bytes each.

const EMPTY: u64 = u64::MAX;

/// A table entry: the key's id (low half) and its hash's high half, so a
/// probe compares key words only when the hashes agree.
fn entry(id: u32, h: u64) -> u64 {
    (h & 0xffff_ffff_0000_0000) | u64::from(id)
}

/// Interned keys with dense ids (`0..len()`, insertion order).
#[derive(Debug, Clone)]
pub struct KeySet {
    words: Vec<u32>,
    /// `start[i]..start[i + 1]` are key `i`'s words (`len() + 1` entries).
    start: Vec<u32>,
    /// Entries (see [`entry`]), `EMPTY` for a free slot; the length is a power of two.
    table: Vec<u64>,
    /// Keys in the table (those [`KeySet::push_unique`] appended are not).
    tabled: usize,
}

impl Default for KeySet {
    fn default() -> Self {
        KeySet {
            words: Vec::new(),
            start: vec![0],
            table: vec![EMPTY; 16],
            tabled: 0,
        }
    }
}

/// FxHash-style mixing of the key words, finished so the low bits are good.
fn hash(key: &[u32]) -> u64 {
    const K: u64 = 0xf135_7aea_2e62_a9c5;
    let mut h: u64 = key.len() as u64;
    for &w in key {
        h = (h.rotate_left(5) ^ u64::from(w)).wrapping_mul(K);
    }
    h ^= h >> 29;
    h = h.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    h ^ (h >> 32)
}

impl KeySet {
    /// Number of keys.
    pub fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// The words of key `id` (empty for an unknown id).
    pub fn key(&self, id: u32) -> &[u32] {
        let i = id as usize;
        match (self.start.get(i), self.start.get(i + 1)) {
            (Some(&s), Some(&e)) => self.words.get(s as usize..e as usize).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// The slot of `key` in the table: its entry's, or the free slot it would take.
    fn slot(&self, key: &[u32], h: u64) -> usize {
        let mask = self.table.len() - 1;
        let hi = h & 0xffff_ffff_0000_0000;
        let mut i = (h as usize) & mask;
        loop {
            let e = self.table[i];
            if e == EMPTY || (e & 0xffff_ffff_0000_0000 == hi && self.key(e as u32) == key) {
                return i;
            }
            i = (i + 1) & mask;
        }
    }

    /// The id of `key`, if present.
    pub fn get(&self, key: &[u32]) -> Option<u32> {
        let e = self.table[self.slot(key, hash(key))];
        (e != EMPTY).then_some(e as u32)
    }

    /// True when `key` is present.
    pub fn contains(&self, key: &[u32]) -> bool {
        self.get(key).is_some()
    }

    /// Interns `key`: its id and whether it is new.
    pub fn insert(&mut self, key: &[u32]) -> (u32, bool) {
        let h = hash(key);
        let s = self.slot(key, h);
        let e = self.table[s];
        if e != EMPTY {
            return (e as u32, false);
        }
        let id = self.len() as u32;
        self.words.extend_from_slice(key);
        self.start.push(self.words.len() as u32);
        self.table[s] = entry(id, h);
        self.tabled += 1;
        if self.tabled * 2 > self.table.len() {
            self.grow();
        }
        (id, true)
    }

    /// Appends a key the caller knows is new, without entering it in the
    /// table: it gets an id and [`KeySet::key`] reads it, but [`KeySet::get`]
    /// does not find it. For keys that are produced exactly once and never
    /// looked up (millions of ground actions), this saves the table's memory
    /// and its cache misses.
    pub fn push_unique(&mut self, key: &[u32]) -> u32 {
        let id = self.len() as u32;
        self.words.extend_from_slice(key);
        self.start.push(self.words.len() as u32);
        id
    }

    fn grow(&mut self) {
        let n = self.table.len() * 2;
        let mut table = vec![EMPTY; n];
        let mask = n - 1;
        for &e in self.table.iter().filter(|&&e| e != EMPTY) {
            let h = hash(self.key(e as u32));
            let mut i = (h as usize) & mask;
            while table[i] != EMPTY {
                i = (i + 1) & mask;
            }
            table[i] = e;
        }
        self.table = table;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interns_keys_of_any_length_densely() {
        let mut s = KeySet::default();
        assert_eq!(s.len(), 0);
        assert_eq!(s.insert(&[1, 2, 3]), (0, true));
        assert_eq!(s.insert(&[1, 2]), (1, true));
        assert_eq!(s.insert(&[]), (2, true));
        assert_eq!(s.insert(&[1, 2, 3]), (0, false));
        assert_eq!(s.get(&[1, 2]), Some(1));
        assert_eq!(s.get(&[2, 1]), None);
        assert!(s.contains(&[]));
        assert_eq!(s.key(0), &[1, 2, 3]);
        assert_eq!(s.key(2), &[] as &[u32]);
        assert_eq!(s.key(9), &[] as &[u32]);
    }

    #[test]
    fn unique_keys_are_read_but_not_found() {
        let mut s = KeySet::default();
        assert_eq!(s.insert(&[1, 2]), (0, true));
        assert_eq!(s.push_unique(&[3, 4]), 1);
        assert_eq!(s.insert(&[5]), (2, true));
        assert_eq!(s.key(1), &[3, 4]);
        assert_eq!(s.get(&[3, 4]), None);
        assert_eq!(s.get(&[5]), Some(2));
        assert_eq!(s.len(), 3);
    }

    #[test]
    fn survives_growth() {
        let mut s = KeySet::default();
        for i in 0..10_000u32 {
            assert_eq!(s.insert(&[i % 7, i]), (i, true));
        }
        for i in 0..10_000u32 {
            assert_eq!(s.get(&[i % 7, i]), Some(i));
            assert_eq!(s.key(i), &[i % 7, i]);
        }
        assert_eq!(s.get(&[3, 10_001]), None);
        assert_eq!(s.len(), 10_000);
    }
}
