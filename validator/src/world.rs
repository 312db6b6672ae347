//! The validator's own reading of a domain and problem: objects with their
//! types, the action table, derived-predicate rules, and the interners that
//! give every ground atom and ground numeric fluent a dense id.
//!
//! Atom identity is structural: an atom is `(predicate symbol, [object ids])`,
//! never a concatenated string, so `(p o aob)` and `(p oa ob)` are different
//! atoms (VAL issue 27).

use crate::error::ValidateError;
use hashbrown::HashTable;
use pddl::ast::{
    Action, DerivedPredicate, Domain, DurativeAction, FunctionType, InitKind, Problem, TypeRef,
    Typed,
};
use pddl::Symbol;
use rustc_hash::{FxHashMap, FxHashSet};
use std::hash::{Hash, Hasher};

/// Dense id of an object or constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjId(pub u32);

/// Dense id of a ground atom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct AtomId(pub u32);

/// Dense id of a ground numeric fluent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FluentId(pub u32);

/// A schema of the domain: instantaneous or durative.
#[derive(Clone, Copy, Debug)]
pub enum Schema<'a> {
    Instant(&'a Action),
    Durative(&'a DurativeAction),
}

impl<'a> Schema<'a> {
    pub fn params(&self) -> &'a [Typed] {
        match self {
            Schema::Instant(a) => &a.params,
            Schema::Durative(a) => &a.params,
        }
    }
}

/// Interner from `(head symbol, args)` to dense ids. Every key is stored
/// once, as a slice `[head, arg0, arg1, ...]` of one shared arena; the hash
/// table holds only ids (compared through the arena), so interning a new
/// atom allocates nothing of its own and lookups need no allocation.
#[derive(Default, Debug, Clone)]
pub struct Interner {
    table: HashTable<u32>,
    /// All keys back to back; key `id` is `arena[ends[id - 1]..ends[id]]`
    /// (from 0 for the first).
    arena: Vec<u32>,
    ends: Vec<u32>,
}

fn key_hash(key: &[u32]) -> u64 {
    let mut h = rustc_hash::FxHasher::default();
    key.hash(&mut h);
    h.finish()
}

fn key_in<'k>(arena: &'k [u32], ends: &[u32], id: u32) -> &'k [u32] {
    let id = id as usize;
    let start = match id.checked_sub(1) {
        Some(prev) => ends.get(prev).copied(),
        None => Some(0),
    };
    match (start, ends.get(id)) {
        (Some(s), Some(&e)) => arena.get(s as usize..e as usize).unwrap_or(&[]),
        _ => &[],
    }
}

impl Interner {
    /// An interner with room for `n` keys of `key_words` words in all.
    pub fn with_capacity(n: usize, key_words: usize) -> Interner {
        Interner {
            table: HashTable::with_capacity(n),
            arena: Vec::with_capacity(key_words),
            ends: Vec::with_capacity(n),
        }
    }

    /// The id of `key`, creating it when new.
    pub fn intern(&mut self, key: &[u32]) -> u32 {
        let hash = key_hash(key);
        let (arena, ends) = (&self.arena, &self.ends);
        if let Some(&id) = self.table.find(hash, |&id| key_in(arena, ends, id) == key) {
            return id;
        }
        let id = self.ends.len() as u32;
        self.arena.extend_from_slice(key);
        self.ends.push(self.arena.len() as u32);
        let (arena, ends) = (&self.arena, &self.ends);
        self.table
            .insert_unique(hash, id, |&other| key_hash(key_in(arena, ends, other)));
        id
    }

    /// The key of an id: `[head, args...]`.
    pub fn key(&self, id: u32) -> &[u32] {
        key_in(&self.arena, &self.ends, id)
    }

    /// How many keys it was sized for, or holds if more (to size the
    /// tables indexed by its ids).
    pub fn expected_len(&self) -> usize {
        self.ends.capacity()
    }
}

/// Objects, types, schemas and interners of one (domain, problem) pair.
pub struct World<'a> {
    pub domain: &'a Domain,
    pub problem: &'a Problem,
    /// Object names (original spelling) by id.
    pub obj_names: Vec<Symbol>,
    obj_by_sym: FxHashMap<Symbol, ObjId>,
    /// For each object, every type it belongs to (closed upwards, with `object`).
    obj_types: Vec<FxHashSet<Symbol>>,
    /// Objects of each type, in declaration order.
    by_type: FxHashMap<Symbol, Vec<ObjId>>,
    schemas: FxHashMap<Symbol, Schema<'a>>,
    /// Derived-predicate rules by predicate.
    pub derived: FxHashMap<Symbol, Vec<&'a DerivedPredicate>>,
    /// Symbols of heads, for atom/fluent keys (index = head id).
    pub heads: Vec<Symbol>,
    head_ids: FxHashMap<Symbol, u32>,
    pub atoms: Interner,
    pub fluents: Interner,
    /// Whether the domain declares `:durative-actions` (VAL's "durative" flag for the default value).
    pub declares_durative: bool,
    object: Symbol,
}

fn object_sym() -> Symbol {
    Symbol::intern("object")
}

fn type_names(t: &Option<TypeRef>) -> Vec<Symbol> {
    match t {
        None => vec![object_sym()],
        Some(TypeRef::Single(n)) => vec![n.sym],
        Some(TypeRef::Either(ns, _)) => ns.iter().map(|n| n.sym).collect(),
    }
}

/// Whether a type set contains the type `t` (no allocation, no interning).
fn has_any(ts: &FxHashSet<Symbol>, t: &Option<TypeRef>, object: Symbol) -> bool {
    match t {
        None => ts.contains(&object),
        Some(TypeRef::Single(n)) => ts.contains(&n.sym),
        Some(TypeRef::Either(ns, _)) => ns.iter().any(|n| ts.contains(&n.sym)),
    }
}

impl<'a> World<'a> {
    /// Builds the world; fails on constructs the validator does not support.
    pub fn new(domain: &'a Domain, problem: &'a Problem) -> Result<World<'a>, ValidateError> {
        // Type parents.
        let mut parents: FxHashMap<Symbol, Vec<Symbol>> = FxHashMap::default();
        for t in &domain.types {
            let ps = type_names(&t.ty);
            let e = parents.entry(t.name.sym).or_default();
            for p in ps {
                if p != t.name.sym {
                    e.push(p);
                }
            }
        }
        let closure = |start: &[Symbol]| -> FxHashSet<Symbol> {
            let mut seen: FxHashSet<Symbol> = FxHashSet::default();
            let mut stack: Vec<Symbol> = start.to_vec();
            seen.insert(object_sym());
            while let Some(t) = stack.pop() {
                if seen.insert(t) || t == object_sym() {
                    if let Some(ps) = parents.get(&t) {
                        stack.extend(ps.iter().copied().filter(|p| !seen.contains(p)));
                    }
                }
            }
            seen
        };
        // Keys and key words (`[head, args...]`) the initial state names.
        let (mut init_atoms, mut init_fluents) = ((0, 0), (0, 0));
        for e in &problem.init {
            let (count, words) = match &e.kind {
                InitKind::NumAssign(f, _) | InitKind::ObjAssign(f, _) => {
                    (&mut init_fluents, f.args.len() + 1)
                }
                InitKind::Atom(a) | InitKind::NotAtom(a) => (&mut init_atoms, a.args.len() + 1),
                InitKind::At(..) => (&mut init_atoms, 3),
            };
            count.0 += 1;
            count.1 += words;
        }
        let mut w = World {
            domain,
            problem,
            obj_names: Vec::new(),
            obj_by_sym: FxHashMap::default(),
            obj_types: Vec::new(),
            by_type: FxHashMap::default(),
            schemas: FxHashMap::default(),
            derived: FxHashMap::default(),
            heads: Vec::new(),
            head_ids: FxHashMap::default(),
            // The initial state names most atoms and fluents a plan reads:
            // sizing the tables for it saves their growth steps.
            atoms: Interner::with_capacity(init_atoms.0, init_atoms.1),
            fluents: Interner::with_capacity(init_fluents.0, init_fluents.1),
            object: object_sym(),
            declares_durative: domain.requirements.iter().any(|r| {
                matches!(
                    r.req,
                    pddl::ast::Requirement::DurativeActions
                        | pddl::ast::Requirement::TimedInitialLiterals
                )
            }),
        };
        for o in domain.constants.iter().chain(problem.objects.iter()) {
            let types = closure(&type_names(&o.ty));
            let id = match w.obj_by_sym.get(&o.name.sym) {
                Some(&id) => {
                    // Declared twice (constant and object, or twice): union of types.
                    if let Some(ts) = w.obj_types.get_mut(id.0 as usize) {
                        ts.extend(types);
                    }
                    id
                }
                None => {
                    let id = ObjId(w.obj_names.len() as u32);
                    w.obj_names.push(o.name.orig);
                    w.obj_by_sym.insert(o.name.sym, id);
                    w.obj_types.push(types);
                    id
                }
            };
            let _ = id;
        }
        for (i, ts) in w.obj_types.iter().enumerate() {
            let mut ts: Vec<Symbol> = ts.iter().copied().collect();
            ts.sort();
            for t in ts {
                w.by_type.entry(t).or_default().push(ObjId(i as u32));
            }
        }
        for a in &domain.actions {
            w.schemas.insert(a.name.sym, Schema::Instant(a));
        }
        for a in &domain.durative_actions {
            w.schemas.insert(a.name.sym, Schema::Durative(a));
        }
        for d in &domain.derived {
            w.derived.entry(d.pred.sym).or_default().push(d);
        }
        for f in &domain.functions {
            if let FunctionType::Object(_) = f.ty {
                return Err(ValidateError::Unsupported {
                    feature: format!("object fluents (function `{}`)", f.name),
                });
            }
        }
        Ok(w)
    }

    /// The dense id of a head symbol (predicate or function name).
    pub fn head(&mut self, s: Symbol) -> u32 {
        if let Some(&h) = self.head_ids.get(&s) {
            return h;
        }
        let h = self.heads.len() as u32;
        self.heads.push(s);
        self.head_ids.insert(s, h);
        h
    }

    pub fn object(&self, s: Symbol) -> Option<ObjId> {
        self.obj_by_sym.get(&s).copied()
    }

    pub fn obj_name(&self, o: ObjId) -> &'static str {
        self.obj_names
            .get(o.0 as usize)
            .map(|s| s.as_str())
            .unwrap_or("?")
    }

    /// Whether object `o` is of every type in `t` (one of them for `either`).
    pub fn has_type(&self, o: ObjId, t: &Option<TypeRef>) -> bool {
        let Some(ts) = self.obj_types.get(o.0 as usize) else {
            return false;
        };
        has_any(ts, t, self.object)
    }

    /// Objects of a (possibly `either`) type, without duplicates, in id order.
    pub fn objects_of(&self, t: &Option<TypeRef>) -> Vec<ObjId> {
        let names = type_names(t);
        if names.len() == 1 {
            return self.by_type.get(&names[0]).cloned().unwrap_or_default();
        }
        let mut v: Vec<ObjId> = names
            .iter()
            .flat_map(|n| self.by_type.get(n).cloned().unwrap_or_default())
            .collect();
        v.sort();
        v.dedup();
        v
    }

    pub fn schema(&self, s: Symbol) -> Option<Schema<'a>> {
        self.schemas.get(&s).copied()
    }

    pub fn is_derived(&self, s: Symbol) -> bool {
        self.derived.contains_key(&s)
    }

    /// Ground text of an interned atom: `(at uav s1s)`.
    pub fn atom_text(&self, a: AtomId) -> String {
        self.key_text(self.atoms.key(a.0))
    }

    /// Ground text of an interned fluent: `(rewardof spiral1)`.
    pub fn fluent_text(&self, f: FluentId) -> String {
        self.key_text(self.fluents.key(f.0))
    }

    /// `(head a1 a2)` of an `[head, args...]` key.
    pub fn key_text(&self, key: &[u32]) -> String {
        let Some((&h, args)) = key.split_first() else {
            return "()".into();
        };
        let mut s = String::from("(");
        s.push_str(
            self.heads
                .get(h as usize)
                .map(|x| x.as_str())
                .unwrap_or("?"),
        );
        for &a in args {
            s.push(' ');
            s.push_str(self.obj_name(ObjId(a)));
        }
        s.push(')');
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interner_keys_are_structural() {
        let mut i = Interner::default();
        // (p o aob) vs (p oa ob): distinct object ids give distinct keys.
        let a = i.intern(&[0, 1, 2]);
        let b = i.intern(&[0, 3, 4]);
        assert_ne!(a, b);
        assert_eq!(i.intern(&[0, 1, 2]), a);
        assert_eq!(i.key(b), &[0, 3, 4]);
        assert_eq!(i.key(a), &[0, 1, 2]);
        let empty = i.intern(&[]);
        assert_eq!(i.key(empty), &[] as &[u32]);
        let c = i.intern(&[7]);
        assert_eq!(i.key(c), &[7]);
        assert_eq!(i.intern(&[]), empty);
        assert_eq!(i.key(99), &[] as &[u32]);
    }
}
