//! The resolved type hierarchy of a domain (and the objects of a problem).
//!
//! [`TypeTable`] holds every declared type with its parents (`object` is the
//! implicit root), the transitive ancestors of each type, and every object
//! (domain constants and problem objects) with its declared type(s). It
//! answers subtype questions and lists the objects of a type, and is meant to
//! be reused by later phases (grounding, validation).
//!
//! Conventions:
//! - an untyped entry (no `- t`) is of type `object`;
//! - `t - (either a b)` makes `t` a subtype of both `a` and `b`;
//! - an object declared `o - (either a b)` belongs to `a` and to `b`;
//! - an object (or type) declared twice has every type (parent) it was given;
//! - `number` is not an object type; it only appears as a function type.
//!
//! Building the table never fails: undeclared parents and cycles are reported
//! by the checker (`check::check_domain`), and the table stays usable (a cycle
//! is cut, an undeclared parent is treated as a declared child of `object`).

use super::{IndexMap, IndexSet};
use crate::ast::{Domain, Name, Problem, TypeRef, Typed};
use crate::symbol::Symbol;

/// The canonical root type `object`.
pub fn object_sym() -> Symbol {
    // Interned once: ids are process-wide, and the subtype test asks for
    // it on every argument checked.
    static OBJECT: std::sync::OnceLock<Symbol> = std::sync::OnceLock::new();
    *OBJECT.get_or_init(|| Symbol::intern("object"))
}

/// One declared type.
#[derive(Clone, Debug)]
pub struct TypeInfo {
    /// The name as first declared (or as first used, for an implicit type).
    pub name: Name,
    /// Direct parents (`object` when none was written).
    pub parents: Vec<Symbol>,
    /// Every proper ancestor, `object` included (empty for `object`).
    pub ancestors: IndexSet<Symbol>,
    /// False for `object` and for types only used as a parent or in an
    /// object declaration without being listed in `:types`.
    pub declared: bool,
}

/// One object: a domain constant or a problem object.
#[derive(Clone, Debug)]
pub struct ObjectInfo {
    pub name: Name,
    /// Its declared type(s); `[object]` when untyped.
    pub types: Vec<Symbol>,
    /// True for a domain constant.
    pub constant: bool,
}

/// The type hierarchy and the objects of each type.
#[derive(Clone, Debug)]
pub struct TypeTable {
    types: IndexMap<Symbol, TypeInfo>,
    objects: IndexMap<Symbol, ObjectInfo>,
    /// Types that lie on a cycle of the declared hierarchy (reported by the checker).
    cyclic: Vec<Symbol>,
}

/// The symbols a [`TypeRef`] names (one for a plain type, several for `either`).
pub fn typeref_syms(ty: &TypeRef) -> Vec<Symbol> {
    match ty {
        TypeRef::Single(n) => vec![n.sym],
        TypeRef::Either(ns, _) => ns.iter().map(|n| n.sym).collect(),
    }
}

/// The symbols of an optional type (untyped means `object`).
pub fn opt_typeref_syms(ty: Option<&TypeRef>) -> Vec<Symbol> {
    match ty {
        Some(t) => typeref_syms(t),
        None => vec![object_sym()],
    }
}

impl TypeTable {
    /// The types and constants of `domain`.
    pub fn from_domain(domain: &Domain) -> TypeTable {
        let mut table = TypeTable {
            types: IndexMap::default(),
            objects: IndexMap::default(),
            cyclic: Vec::new(),
        };
        let object = object_sym();
        table.types.insert(
            object,
            TypeInfo {
                name: Name::new("object", domain.name.span),
                parents: Vec::new(),
                ancestors: IndexSet::default(),
                declared: false,
            },
        );
        for t in &domain.types {
            let parents = match &t.ty {
                Some(ty) => typeref_syms(ty),
                None => vec![object],
            };
            if t.name.sym == object {
                continue;
            }
            let entry = table.types.entry(t.name.sym).or_insert(TypeInfo {
                name: t.name,
                parents: Vec::new(),
                ancestors: IndexSet::default(),
                declared: true,
            });
            entry.declared = true;
            for p in parents {
                if !entry.parents.contains(&p) && p != t.name.sym {
                    entry.parents.push(p);
                }
            }
        }
        // Parents that were never declared become implicit children of `object`.
        let mut implicit = Vec::new();
        for t in &domain.types {
            if let Some(ty) = &t.ty {
                for n in typeref_names(ty) {
                    if !table.types.contains_key(&n.sym) {
                        implicit.push(n);
                    }
                }
            }
        }
        for n in implicit {
            table.add_implicit(n);
        }
        for info in table.types.values_mut() {
            if info.parents.is_empty() && info.name.sym != object {
                info.parents.push(object);
            }
        }
        table.compute_ancestors();
        table.add_objects(&domain.constants, true);
        table
    }

    /// The domain's types and constants plus the problem's objects.
    pub fn from_problem(domain: &Domain, problem: &Problem) -> TypeTable {
        let mut table = TypeTable::from_domain(domain);
        table.add_objects(&problem.objects, false);
        table
    }

    fn add_implicit(&mut self, n: Name) {
        if !self.types.contains_key(&n.sym) {
            self.types.insert(
                n.sym,
                TypeInfo {
                    name: n,
                    parents: vec![object_sym()],
                    ancestors: IndexSet::default(),
                    declared: false,
                },
            );
        }
    }

    fn add_objects(&mut self, list: &[Typed], constant: bool) {
        for o in list {
            // An undeclared type stays unknown here (the checker reports it):
            // such an object is then only of its own type and of `object`.
            let types = opt_typeref_syms(o.ty.as_ref());
            // An object declared twice has every type it was given (IPC 2011
            // temporal-machine-shop relies on it); the checker warns.
            let entry = self.objects.entry(o.name.sym).or_insert(ObjectInfo {
                name: o.name,
                types: Vec::new(),
                constant,
            });
            for t in types {
                if !entry.types.contains(&t) {
                    entry.types.push(t);
                }
            }
        }
    }

    /// Ancestors by depth-first search; a type reached again on the current
    /// path closes a cycle, which is recorded and cut.
    fn compute_ancestors(&mut self) {
        let keys: Vec<Symbol> = self.types.keys().copied().collect();
        let mut cyclic = IndexSet::default();
        for &t in &keys {
            let mut ancestors = IndexSet::default();
            // Iterative walk: (type, path) pairs; the path detects cycles.
            let mut stack: Vec<(Symbol, Vec<Symbol>)> = vec![(t, vec![t])];
            while let Some((cur, path)) = stack.pop() {
                let parents = self
                    .types
                    .get(&cur)
                    .map(|i| i.parents.clone())
                    .unwrap_or_default();
                for p in parents {
                    if path.contains(&p) {
                        cyclic.insert(p);
                        continue;
                    }
                    if ancestors.insert(p) {
                        let mut next = path.clone();
                        next.push(p);
                        stack.push((p, next));
                    }
                }
            }
            if t != object_sym() {
                ancestors.insert(object_sym());
            }
            ancestors.shift_remove(&t);
            if let Some(info) = self.types.get_mut(&t) {
                info.ancestors = ancestors;
            }
        }
        self.cyclic = cyclic.into_iter().collect();
    }

    /// True when `sub` is `sup` or a descendant of it. Unknown types are only
    /// subtypes of themselves and of `object`.
    pub fn is_subtype(&self, sub: Symbol, sup: Symbol) -> bool {
        if sub == sup || sup == object_sym() {
            return true;
        }
        self.types
            .get(&sub)
            .is_some_and(|i| i.ancestors.contains(&sup))
    }

    /// True when every type in `sub` is a subtype of some type in `sup`
    /// (the `either` reading of both sides).
    pub fn is_subtype_of_any(&self, sub: &[Symbol], sup: &[Symbol]) -> bool {
        sub.iter()
            .all(|&s| sup.iter().any(|&p| self.is_subtype(s, p)))
    }

    /// True when some type of `a` and some type of `b` are related (one is a
    /// subtype of the other), i.e. an object could have both types.
    pub fn overlaps(&self, a: &[Symbol], b: &[Symbol]) -> bool {
        a.iter().any(|&x| {
            b.iter()
                .any(|&y| self.is_subtype(x, y) || self.is_subtype(y, x))
        })
    }

    /// True when the object's declared types fit `ty` (any of the object's
    /// types is a subtype of any of the `either` alternatives).
    pub fn object_has_type(&self, object: Symbol, ty: &[Symbol]) -> bool {
        self.objects.get(&object).is_some_and(|o| {
            o.types
                .iter()
                .any(|&t| ty.iter().any(|&p| self.is_subtype(t, p)))
        })
    }

    /// Every object (constants first, then problem objects, in declaration
    /// order) whose type fits `ty`.
    pub fn objects_of(&self, ty: &TypeRef) -> Vec<&ObjectInfo> {
        let syms = typeref_syms(ty);
        self.objects
            .values()
            .filter(|o| {
                o.types
                    .iter()
                    .any(|&t| syms.iter().any(|&p| self.is_subtype(t, p)))
            })
            .collect()
    }

    /// Every object of the type named `ty` (`object` lists all objects).
    pub fn objects_of_sym(&self, ty: Symbol) -> Vec<&ObjectInfo> {
        self.objects
            .values()
            .filter(|o| o.types.iter().any(|&t| self.is_subtype(t, ty)))
            .collect()
    }

    /// The type named `sym`, if known (declared, implicit, or `object`).
    pub fn get_type(&self, sym: Symbol) -> Option<&TypeInfo> {
        self.types.get(&sym)
    }

    /// The object or constant named `sym`.
    pub fn get_object(&self, sym: Symbol) -> Option<&ObjectInfo> {
        self.objects.get(&sym)
    }

    /// All types, `object` first, then in declaration order.
    pub fn types(&self) -> impl Iterator<Item = &TypeInfo> {
        self.types.values()
    }

    /// All objects, constants first, in declaration order.
    pub fn objects(&self) -> impl Iterator<Item = &ObjectInfo> {
        self.objects.values()
    }

    /// Types on a cycle of the declared hierarchy.
    pub fn cyclic_types(&self) -> &[Symbol] {
        &self.cyclic
    }
}

fn typeref_names(ty: &TypeRef) -> Vec<Name> {
    match ty {
        TypeRef::Single(n) => vec![*n],
        TypeRef::Either(ns, _) => ns.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::span::Span;

    fn n(s: &str) -> Name {
        Name::new(s, Span::DUMMY)
    }

    fn typed(name: &str, ty: Option<&str>) -> Typed {
        Typed {
            name: n(name),
            ty: ty.map(|t| TypeRef::Single(n(t))),
        }
    }

    fn domain(types: Vec<Typed>, constants: Vec<Typed>) -> Domain {
        Domain {
            name: n("d"),
            requirements: vec![],
            types,
            constants,
            predicates: vec![],
            functions: vec![],
            constraints: None,
            actions: vec![],
            durative_actions: vec![],
            derived: vec![],
            processes: vec![],
            events: vec![],
            dialects: vec![],
            span: Span::DUMMY,
        }
    }

    #[test]
    fn hierarchy_and_objects() {
        let d = domain(
            vec![
                typed("uav", Some("vehicle")),
                typed("car", Some("vehicle")),
                typed("vehicle", None),
                typed("place", None),
            ],
            vec![typed("base", Some("place")), typed("u1", Some("uav"))],
        );
        let t = TypeTable::from_domain(&d);
        let s = Symbol::intern;
        assert!(t.is_subtype(s("uav"), s("vehicle")));
        assert!(t.is_subtype(s("uav"), s("object")));
        assert!(!t.is_subtype(s("vehicle"), s("uav")));
        assert!(!t.is_subtype(s("car"), s("uav")));
        assert!(t.overlaps(&[s("vehicle")], &[s("uav")]));
        assert!(!t.overlaps(&[s("car")], &[s("uav")]));
        let vehicles: Vec<_> = t
            .objects_of(&TypeRef::Single(n("vehicle")))
            .iter()
            .map(|o| o.name.as_str())
            .collect();
        assert_eq!(vehicles, vec!["u1"]);
        assert_eq!(t.objects_of_sym(s("object")).len(), 2);
        assert!(t.cyclic_types().is_empty());
    }

    #[test]
    fn either_and_cycles() {
        let d = domain(
            vec![
                Typed {
                    name: n("amph"),
                    ty: Some(TypeRef::Either(vec![n("boat"), n("car")], Span::DUMMY)),
                },
                typed("a", Some("b")),
                typed("b", Some("a")),
            ],
            vec![],
        );
        let t = TypeTable::from_domain(&d);
        let s = Symbol::intern;
        assert!(t.is_subtype(s("amph"), s("boat")));
        assert!(t.is_subtype(s("amph"), s("car")));
        // boat and car were never declared: implicit children of object.
        assert!(!t.get_type(s("boat")).is_some_and(|i| i.declared));
        assert!(!t.cyclic_types().is_empty());
        // The cycle is cut: still answers without looping.
        assert!(t.is_subtype(s("a"), s("b")));
    }
}
