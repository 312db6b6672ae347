//! The symbol tables of a domain (and problem): types, constants and
//! objects, predicates, functions, actions, derived predicates, preferences.
//! Building them reports declaration errors: duplicates, undeclared types,
//! type cycles.

use super::codes;
use super::suggest::did_you_mean;
use super::types::{object_sym, typeref_syms, TypeTable};
use super::{IndexMap, IndexSet};
use crate::ast::{
    Con, ConKind, Domain, DurGd, DurGdKind, FunctionType, Gd, GdKind, Name, Problem, TypeRef, Typed,
};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::Span;
use crate::symbol::Symbol;

/// A parameter or variable with its resolved type(s).
#[derive(Clone, Debug)]
pub struct Param {
    pub name: Name,
    pub types: Vec<Symbol>,
}

/// A predicate's signature.
#[derive(Clone, Debug)]
pub struct PredSig {
    pub name: Name,
    pub params: Vec<Param>,
}

/// What a function returns.
#[derive(Clone, Debug, PartialEq)]
pub enum FuncRet {
    Number,
    Object(Vec<Symbol>),
}

/// A function's signature.
#[derive(Clone, Debug)]
pub struct FuncSig {
    pub name: Name,
    pub params: Vec<Param>,
    pub ret: FuncRet,
}

/// An action's signature (instantaneous or durative).
#[derive(Clone, Debug)]
pub struct ActionSig {
    pub name: Name,
    pub params: Vec<Param>,
    pub durative: bool,
}

/// All the names of a domain and, once a problem is added, its objects.
#[derive(Clone, Debug)]
pub struct Env {
    pub types: TypeTable,
    pub preds: IndexMap<Symbol, PredSig>,
    pub funcs: IndexMap<Symbol, FuncSig>,
    pub actions: IndexMap<Symbol, ActionSig>,
    pub derived: IndexSet<Symbol>,
    /// Named preferences (domain and problem), first declaration span.
    pub prefs: IndexMap<Symbol, Span>,
}

/// Human form of a type list: `uav` or `(either a b)`.
pub fn show_types(types: &[Symbol]) -> String {
    match types {
        [one] => one.as_str().to_string(),
        many => {
            let inner: Vec<&str> = many.iter().map(|s| s.as_str()).collect();
            format!("(either {})", inner.join(" "))
        }
    }
}

impl Env {
    /// The tables of `domain`; declaration errors go to `diags`.
    pub fn new(domain: &Domain, diags: &mut Diagnostics) -> Env {
        let types = TypeTable::from_domain(domain);
        let mut env = Env {
            types,
            preds: IndexMap::default(),
            funcs: IndexMap::default(),
            actions: IndexMap::default(),
            derived: IndexSet::default(),
            prefs: IndexMap::default(),
        };
        env.check_type_decls(domain, diags);
        env.check_objects(&domain.constants, "constant", diags);
        for p in &domain.predicates {
            let params = env.params(&p.params, diags);
            let sig = PredSig {
                name: p.name,
                params,
            };
            if let Some(prev) = env.preds.get(&p.name.sym) {
                diags.push(duplicate("predicate", p.name, prev.name.span));
            } else {
                env.preds.insert(p.name.sym, sig);
            }
        }
        for f in &domain.functions {
            let params = env.params(&f.params, diags);
            let ret = match &f.ty {
                FunctionType::Unspecified | FunctionType::Number => FuncRet::Number,
                FunctionType::Object(t) => {
                    env.check_typeref(t, diags);
                    FuncRet::Object(typeref_syms(t))
                }
            };
            if let Some(prev) = env.funcs.get(&f.name.sym) {
                diags.push(duplicate("function", f.name, prev.name.span));
            } else if let Some(prev) = env.preds.get(&f.name.sym) {
                diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE_DECLARATION,
                        format!(
                            "`{}` is declared both as a predicate and as a function",
                            f.name
                        ),
                    )
                    .at(f.name.span, "declared as a function here")
                    .also(prev.name.span, "declared as a predicate here")
                    .help("rename one of them"),
                );
            } else {
                env.funcs.insert(
                    f.name.sym,
                    FuncSig {
                        name: f.name,
                        params,
                        ret,
                    },
                );
            }
        }
        let instant = domain.actions.iter().map(|a| (a.name, &a.params, false));
        let durative = domain
            .durative_actions
            .iter()
            .map(|a| (a.name, &a.params, true));
        // Source order, so "first declared" is the first in the file.
        let mut all: Vec<_> = instant.chain(durative).collect();
        all.sort_by_key(|(n, _, _)| (n.span.file, n.span.start));
        for (name, params, is_durative) in all {
            let params = env.params(params, diags);
            if let Some(prev) = env.actions.get(&name.sym) {
                diags.push(duplicate("action", name, prev.name.span));
            } else {
                env.actions.insert(
                    name.sym,
                    ActionSig {
                        name,
                        params,
                        durative: is_durative,
                    },
                );
            }
        }
        for d in &domain.derived {
            env.derived.insert(d.pred.sym);
        }
        collect_con_prefs(domain.constraints.as_ref(), &mut env.prefs);
        for a in &domain.actions {
            if let Some(g) = &a.precondition {
                collect_gd_prefs(g, &mut env.prefs);
            }
        }
        for a in &domain.durative_actions {
            if let Some(g) = &a.condition {
                collect_durgd_prefs(g, &mut env.prefs);
            }
        }
        env
    }

    /// Adds the problem's objects and preferences; errors go to `diags`.
    pub fn add_problem(&mut self, domain: &Domain, problem: &Problem, diags: &mut Diagnostics) {
        for o in &problem.objects {
            if let Some(ty) = &o.ty {
                self.check_typeref(ty, diags);
            }
        }
        let mut seen: IndexMap<Symbol, Span> = IndexMap::default();
        for o in &problem.objects {
            if let Some(prev) = seen.get(&o.name.sym) {
                diags.push(duplicate_object("object", o, *prev));
                continue;
            }
            seen.insert(o.name.sym, o.name.span);
            if let Some(c) = domain.constants.iter().find(|c| c.name == o.name) {
                diags.push(
                    Diagnostic::warning(
                        codes::OBJECT_REDECLARES_CONSTANT,
                        format!("object `{}` has the name of a domain constant", o.name),
                    )
                    .at(o.name.span, "declared again here")
                    .also(c.name.span, "the domain constant")
                    .note("both name the same object; the constant's type is kept")
                    .help(format!("remove `{}` from `:objects`", o.name)),
                );
            }
        }
        self.types = TypeTable::from_problem(domain, problem);
        if let Some(g) = &problem.goal {
            collect_gd_prefs(g, &mut self.prefs);
        }
        collect_con_prefs(problem.constraints.as_ref(), &mut self.prefs);
    }

    fn check_type_decls(&self, domain: &Domain, diags: &mut Diagnostics) {
        // A type listed twice gets both parents (IPC storage: `area - object`
        // and `area - surface`), as in VAL and Fast Downward: no diagnostic.
        for &c in self.types.cyclic_types() {
            let span = domain
                .types
                .iter()
                .find(|t| t.name.sym == c)
                .map(|t| t.name.span)
                .unwrap_or(domain.name.span);
            diags.push(
                Diagnostic::error(codes::TYPE_CYCLE, format!("type `{c}` is its own ancestor"))
                    .at(span, "this type lies on a cycle of `:types`")
                    .help("every type must descend from `object` without loops"),
            );
        }
    }

    fn check_objects(&self, list: &[Typed], what: &str, diags: &mut Diagnostics) {
        let mut seen: IndexMap<Symbol, Span> = IndexMap::default();
        for o in list {
            if let Some(ty) = &o.ty {
                self.check_typeref(ty, diags);
            }
            if let Some(prev) = seen.get(&o.name.sym) {
                diags.push(duplicate_object(what, o, *prev));
            } else {
                seen.insert(o.name.sym, o.name.span);
            }
        }
    }

    /// Reports the undeclared types of `ty`.
    pub fn check_typeref(&self, ty: &TypeRef, diags: &mut Diagnostics) {
        let names: Vec<Name> = match ty {
            TypeRef::Single(n) => vec![*n],
            TypeRef::Either(ns, _) => ns.clone(),
        };
        for n in names {
            if self.types.get_type(n.sym).is_none() {
                let known: Vec<&str> = self.types.types().map(|t| t.name.as_str()).collect();
                let mut d =
                    Diagnostic::error(codes::UNDECLARED_TYPE, format!("undeclared type `{}`", n))
                        .at(n.span, "not declared in `:types`");
                d = match did_you_mean(n.as_str(), known) {
                    Some(s) => d.help(format!("did you mean `{s}`?")),
                    None => d.help(format!("add `{n}` to the domain's `(:types ...)`")),
                };
                diags.push(d);
            }
        }
    }

    /// Resolves a typed variable list, reporting duplicate names and unknown types.
    pub fn params(&self, list: &[Typed], diags: &mut Diagnostics) -> Vec<Param> {
        let mut out: Vec<Param> = Vec::with_capacity(list.len());
        for t in list {
            if let Some(ty) = &t.ty {
                self.check_typeref(ty, diags);
            }
            if let Some(prev) = out.iter().find(|p| p.name == t.name) {
                diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE_VARIABLE,
                        format!("variable `?{}` is declared twice in this list", t.name),
                    )
                    .at(t.name.span, "declared again here")
                    .also(prev.name.span, "first declared here")
                    .help("give each parameter its own name"),
                );
            }
            out.push(Param {
                name: t.name,
                types: match &t.ty {
                    Some(ty) => typeref_syms(ty),
                    None => vec![object_sym()],
                },
            });
        }
        out
    }
}

/// "`x` is declared twice" with both places.
pub fn duplicate(what: &str, name: Name, first: Span) -> Diagnostic {
    Diagnostic::error(
        codes::DUPLICATE_DECLARATION,
        format!("{what} `{name}` is declared twice"),
    )
    .at(name.span, "declared again here")
    .also(first, "first declared here")
    .help(format!(
        "remove one of the declarations or rename this {what}"
    ))
}

/// An object declared twice: a warning; it has both types.
fn duplicate_object(what: &str, o: &Typed, first: Span) -> Diagnostic {
    let ty = match &o.ty {
        Some(t) => show_types(&typeref_syms(t)),
        None => "object".to_string(),
    };
    Diagnostic::warning(
        codes::DUPLICATE_OBJECT,
        format!("{what} `{}` is declared twice", o.name),
    )
    .at(o.name.span, format!("declared again here, of type `{ty}`"))
    .also(first, "first declared here")
    .note(format!("`{}` has every type it is declared with", o.name))
    .help("declare each object once, or use `(either ...)` types in the domain")
}

fn collect_gd_prefs(g: &Gd, out: &mut IndexMap<Symbol, Span>) {
    let mut stack = vec![g];
    while let Some(g) = stack.pop() {
        match &g.kind {
            GdKind::And(v) | GdKind::Or(v) => stack.extend(v.iter()),
            GdKind::Not(x) | GdKind::Exists(_, x) | GdKind::Forall(_, x) => stack.push(x),
            GdKind::Imply(a, b) => {
                stack.push(a);
                stack.push(b);
            }
            GdKind::Preference(name, x) => {
                if let Some(n) = name {
                    out.entry(n.sym).or_insert(n.span);
                }
                stack.push(x);
            }
            GdKind::Atom(_) | GdKind::Equality(..) | GdKind::Compare(..) => {}
        }
    }
}

fn collect_durgd_prefs(g: &DurGd, out: &mut IndexMap<Symbol, Span>) {
    let mut stack = vec![g];
    while let Some(g) = stack.pop() {
        match &g.kind {
            DurGdKind::And(v) => stack.extend(v.iter()),
            DurGdKind::At(_, gd) | DurGdKind::OverAll(gd) => collect_gd_prefs(gd, out),
            DurGdKind::Forall(_, x) => stack.push(x),
            DurGdKind::Preference(name, x) => {
                if let Some(n) = name {
                    out.entry(n.sym).or_insert(n.span);
                }
                stack.push(x);
            }
        }
    }
}

fn collect_con_prefs(c: Option<&Con>, out: &mut IndexMap<Symbol, Span>) {
    let mut stack: Vec<&Con> = c.into_iter().collect();
    while let Some(c) = stack.pop() {
        match &c.kind {
            ConKind::And(v) => stack.extend(v.iter()),
            ConKind::Forall(_, x) => stack.push(x),
            ConKind::Preference(name, x) => {
                if let Some(n) = name {
                    out.entry(n.sym).or_insert(n.span);
                }
                stack.push(x);
            }
            _ => {}
        }
    }
}
