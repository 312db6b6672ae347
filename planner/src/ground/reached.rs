//! What the lifted reachability fixpoint hands on: every reached key, and
//! the candidate actions sorted by (schema, arguments), packed one word each
//! when they fit.

use super::keyset::KeySet;
use super::lifted::LAtom;
use super::types::ObjId;

/// What the fixpoint found: every reached key `[pred, args...]` (real
/// predicates, static ones included, and the pseudo-predicates of actions,
/// action starts, derived clauses and projected joins).
#[derive(Debug, Default)]
pub struct Reached {
    /// Reached atoms of real predicates (static ones included).
    pub atoms: usize,
    pub(super) keys: KeySet,
    /// Action instantiations, sorted by (schema, args).
    pub(super) actions: Sorted,
    /// Per schema: the atoms of its conditions the fixpoint did not join
    /// (beyond [`MAX_JOIN`]); instantiation checks them.
    pub unjoined: Vec<Vec<LAtom>>,
    /// Ids of derived-clause instantiations, sorted by (clause, values).
    pub(super) clauses: Vec<u32>,
    /// First pseudo-predicate of actions (= number of real predicates).
    pub(super) np: u32,
    /// First pseudo-predicate of derived clauses.
    pub(super) nc0: u32,
}

/// Sorted action instantiations: packed into one word each when the
/// schema index and arguments fit (sorting and reading them back then
/// touches no hash-table memory), ids into the key store otherwise.
#[derive(Debug)]
pub(super) enum Sorted {
    /// `schema << (64 - sbits) | arg0 << (64 - sbits - obits) | ...`, sorted.
    Packed {
        keys: Vec<u64>,
        sbits: u32,
        obits: u32,
        arity: Vec<u8>,
    },
    Ids(Vec<u32>),
}

impl Default for Sorted {
    fn default() -> Self {
        Sorted::Ids(Vec::new())
    }
}

/// Bits to write values below `n`.
fn bits_for(n: usize) -> u32 {
    usize::BITS - n.saturating_sub(1).leading_zeros()
}

impl Sorted {
    /// Sorts the action keys `[np + schema, args...]` with ids `ids`.
    pub(super) fn build(
        keys: &KeySet,
        mut ids: Vec<u32>,
        np: u32,
        arity: Vec<u8>,
        n_obj: usize,
    ) -> Sorted {
        let sbits = bits_for(arity.len()).max(1);
        let obits = bits_for(n_obj).max(1);
        let max_arity = arity.iter().copied().max().unwrap_or(0) as u32;
        if sbits + max_arity * obits <= 64 {
            let mut packed: Vec<u64> = ids
                .iter()
                .map(|&a| {
                    let k = keys.key(a);
                    let si = u64::from(k.first().map_or(0, |p| p.saturating_sub(np)));
                    let mut shift = 64 - sbits;
                    let mut x = si << shift;
                    for &o in k.get(1..).unwrap_or(&[]) {
                        shift -= obits;
                        x |= u64::from(o) << shift;
                    }
                    x
                })
                .collect();
            drop(ids);
            packed.sort_unstable();
            return Sorted::Packed {
                keys: packed,
                sbits,
                obits,
                arity,
            };
        }
        ids.sort_unstable_by(|&a, &b| keys.key(a).cmp(keys.key(b)));
        Sorted::Ids(ids)
    }

    fn len(&self) -> usize {
        match self {
            Sorted::Packed { keys, .. } => keys.len(),
            Sorted::Ids(v) => v.len(),
        }
    }
}

impl Reached {
    /// Number of action instantiations.
    pub fn n_actions(&self) -> usize {
        self.actions.len()
    }

    /// The `i`-th action instantiation in sorted order (by schema, then
    /// arguments): its schema, with its arguments written to `args`.
    pub fn action(&self, i: usize, args: &mut Vec<ObjId>) -> usize {
        args.clear();
        match &self.actions {
            Sorted::Packed {
                keys,
                sbits,
                obits,
                arity,
            } => {
                let x = keys.get(i).copied().unwrap_or(0);
                let si = (x >> (64 - sbits)) as usize;
                let n = arity.get(si).copied().unwrap_or(0);
                let mask = (1u64 << obits) - 1;
                let mut shift = 64 - sbits;
                for _ in 0..n {
                    shift -= obits;
                    args.push(((x >> shift) & mask) as ObjId);
                }
                si
            }
            Sorted::Ids(ids) => {
                let k = ids.get(i).map_or(&[][..], |&a| self.keys.key(a));
                args.extend_from_slice(k.get(1..).unwrap_or(&[]));
                k.first().map_or(0, |p| p.saturating_sub(self.np)) as usize
            }
        }
    }

    /// Derived-clause instantiations `(clause, values of its vars)`, sorted.
    pub fn clauses(&self) -> impl Iterator<Item = (usize, &[ObjId])> + '_ {
        self.clauses.iter().map(|&a| {
            let k = self.keys.key(a);
            let p = k.first().copied().unwrap_or(0);
            (
                (p.saturating_sub(self.nc0)) as usize,
                k.get(1..).unwrap_or(&[]),
            )
        })
    }

    /// True when the key `[pred, args...]` was reached.
    pub fn contains(&self, key: &[u32]) -> bool {
        self.keys.contains(key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both layouts of the sorted actions give the same order and arguments.
    #[test]
    fn packed_and_id_orders_agree() {
        let np = 3;
        let mut keys = KeySet::default();
        let mut ids = Vec::new();
        for k in [
            vec![1, 5],
            vec![np + 1, 2, 0],
            vec![np, 9],
            vec![np + 1, 0, 7],
            vec![np + 1, 0, 3],
            vec![np, 1],
        ] {
            let (id, _) = keys.insert(&k);
            if k[0] >= np {
                ids.push(id);
            }
        }
        let arity = vec![1u8, 2];
        let read = |sorted: Sorted| {
            let r = Reached {
                keys: keys.clone(),
                actions: sorted,
                np,
                ..Reached::default()
            };
            let mut args = Vec::new();
            (0..r.n_actions())
                .map(|i| {
                    let si = r.action(i, &mut args);
                    (si, args.clone())
                })
                .collect::<Vec<_>>()
        };
        let packed = Sorted::build(&keys, ids.clone(), np, arity.clone(), 10);
        assert!(matches!(packed, Sorted::Packed { .. }));
        // Too many objects to pack two arguments: ids sorted by key.
        let by_id = Sorted::build(&keys, ids, np, arity, 1 << 40);
        assert!(matches!(by_id, Sorted::Ids(_)));
        let want = vec![
            (0, vec![1]),
            (0, vec![9]),
            (1, vec![0, 3]),
            (1, vec![0, 7]),
            (1, vec![2, 0]),
        ];
        assert_eq!(read(packed), want);
        assert_eq!(read(by_id), want);
    }
}
