//! Objects and types: every object gets a dense id; every type (and every
//! `(either ...)` union used somewhere) becomes a domain, the sorted set of
//! objects it holds. `object` is the root type and holds every object.

use super::GroundError;
use pddl::ast::{Domain, Name, Problem, TypeRef, Typed};
use pddl::{Span, Symbol};
use rustc_hash::FxHashMap;

/// Dense object id (constants first, then problem objects, in source order).
pub type ObjId = u32;
/// Index of a domain (set of objects) in [`Universe::domains`].
pub type DomId = u32;

/// A set of objects, sorted, with a membership bitmap.
#[derive(Clone, Debug)]
pub struct ObjSet {
    pub members: Vec<ObjId>,
    bits: Vec<bool>,
}

impl ObjSet {
    fn new(mut members: Vec<ObjId>, n_objects: usize) -> ObjSet {
        members.sort_unstable();
        members.dedup();
        let mut bits = vec![false; n_objects];
        for &m in &members {
            if let Some(b) = bits.get_mut(m as usize) {
                *b = true;
            }
        }
        ObjSet { members, bits }
    }

    /// Whether `o` is in the set.
    pub fn contains(&self, o: ObjId) -> bool {
        self.bits.get(o as usize).copied().unwrap_or(false)
    }
}

/// Objects, the type hierarchy and the domains built from it.
#[derive(Debug)]
pub struct Universe {
    /// Object names as written (first occurrence).
    pub names: Vec<Name>,
    index: FxHashMap<Symbol, ObjId>,
    /// Declared types: canonical name to parents.
    parents: FxHashMap<Symbol, Vec<Symbol>>,
    /// Each object's declared types.
    declared: Vec<Vec<Symbol>>,
    pub domains: Vec<ObjSet>,
    dom_index: FxHashMap<Vec<Symbol>, DomId>,
}

fn type_names(ty: &Option<TypeRef>) -> Vec<Name> {
    match ty {
        None => Vec::new(),
        Some(TypeRef::Single(n)) => vec![*n],
        Some(TypeRef::Either(ns, _)) => ns.clone(),
    }
}

impl Universe {
    /// Builds the universe from the domain's constants and types and the problem's objects.
    pub fn new(domain: &Domain, problem: &Problem) -> Result<Universe, GroundError> {
        let object = Symbol::intern("object");
        let mut parents: FxHashMap<Symbol, Vec<Symbol>> = FxHashMap::default();
        parents.insert(object, Vec::new());
        for t in &domain.types {
            let entry = parents.entry(t.name.sym).or_default();
            let ps = type_names(&t.ty);
            if ps.is_empty() && t.name.sym != object {
                entry.push(object);
            }
            for p in ps {
                if p.sym != t.name.sym {
                    entry.push(p.sym);
                }
            }
        }
        // Parents used but never declared themselves are types under `object`.
        let mentioned: Vec<Symbol> = parents.values().flatten().copied().collect();
        for p in mentioned {
            parents.entry(p).or_insert_with(|| vec![object]);
        }
        let mut u = Universe {
            names: Vec::new(),
            index: FxHashMap::default(),
            parents,
            declared: Vec::new(),
            domains: Vec::new(),
            dom_index: FxHashMap::default(),
        };
        for o in domain.constants.iter().chain(&problem.objects) {
            u.add_object(o)?;
        }
        Ok(u)
    }

    fn add_object(&mut self, o: &Typed) -> Result<(), GroundError> {
        let tys = type_names(&o.ty);
        for t in &tys {
            if !self.parents.contains_key(&t.sym) {
                return Err(GroundError::Undefined {
                    kind: "type",
                    name: t.to_string(),
                    span: t.span,
                });
            }
        }
        let id = match self.index.get(&o.name.sym) {
            Some(&id) => id,
            None => {
                let id = self.names.len() as ObjId;
                self.names.push(o.name);
                self.index.insert(o.name.sym, id);
                self.declared.push(Vec::new());
                id
            }
        };
        if let Some(d) = self.declared.get_mut(id as usize) {
            d.extend(tys.iter().map(|t| t.sym));
        }
        Ok(())
    }

    /// Number of objects.
    pub fn count(&self) -> usize {
        self.names.len()
    }

    /// The id of a named object.
    pub fn object(&self, name: &Name) -> Result<ObjId, GroundError> {
        self.index
            .get(&name.sym)
            .copied()
            .ok_or_else(|| GroundError::Undefined {
                kind: "object",
                name: name.to_string(),
                span: name.span,
            })
    }

    /// Display name of an object.
    pub fn name(&self, o: ObjId) -> &'static str {
        self.names
            .get(o as usize)
            .map(|n| n.orig.as_str())
            .unwrap_or("?")
    }

    /// Canonical symbol of an object.
    pub fn sym(&self, o: ObjId) -> Symbol {
        self.names
            .get(o as usize)
            .map(|n| n.sym)
            .unwrap_or_else(|| Symbol::intern("?"))
    }

    /// Whether type `t` is `ancestor` or below it.
    fn is_subtype(&self, t: Symbol, ancestor: Symbol) -> bool {
        let mut stack = vec![t];
        let mut seen: Vec<Symbol> = Vec::new();
        while let Some(x) = stack.pop() {
            if x == ancestor {
                return true;
            }
            if seen.contains(&x) {
                continue;
            }
            seen.push(x);
            if let Some(ps) = self.parents.get(&x) {
                stack.extend(ps.iter().copied());
            }
        }
        false
    }

    /// The domain of a parameter type (`None` is `object`).
    pub fn domain_of(&mut self, ty: &Option<TypeRef>, span: Span) -> Result<DomId, GroundError> {
        let object = Symbol::intern("object");
        let mut key: Vec<Symbol> = type_names(ty).iter().map(|n| n.sym).collect();
        for n in type_names(ty) {
            if !self.parents.contains_key(&n.sym) {
                return Err(GroundError::Undefined {
                    kind: "type",
                    name: n.to_string(),
                    span: if n.span.is_dummy() { span } else { n.span },
                });
            }
        }
        if key.is_empty() {
            key.push(object);
        }
        key.sort();
        key.dedup();
        if let Some(&d) = self.dom_index.get(&key) {
            return Ok(d);
        }
        let members: Vec<ObjId> = (0..self.names.len() as ObjId)
            .filter(|&o| {
                key.iter().any(|&k| {
                    k == object
                        || self.declared[o as usize]
                            .iter()
                            .any(|&t| self.is_subtype(t, k))
                })
            })
            .collect();
        let id = self.domains.len() as DomId;
        self.domains.push(ObjSet::new(members, self.names.len()));
        self.dom_index.insert(key, id);
        Ok(id)
    }

    /// The objects of a domain.
    pub fn members(&self, d: DomId) -> &[ObjId] {
        self.domains
            .get(d as usize)
            .map(|s| s.members.as_slice())
            .unwrap_or(&[])
    }

    /// Whether object `o` is in domain `d`.
    pub fn in_domain(&self, d: DomId, o: ObjId) -> bool {
        self.domains
            .get(d as usize)
            .map(|s| s.contains(o))
            .unwrap_or(false)
    }
}
