//! Checks of a problem against its domain: objects, `:init` (facts, numeric
//! values, timed initial literals and fluents), goal, constraints, metric.

use super::codes;
use super::env::{Env, FuncRet};
use super::reqs::{self, Used};
use super::walk::Walker;
use super::Analysis;
use super::{IndexMap, IndexSet};
use crate::ast::{
    Domain, DurEffect, DurEffectKind, Effect, EffectKind, FluentTerm, InitElem, InitKind, NumExpr,
    NumExprKind, Problem, Requirement, Term,
};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::Span;
use crate::symbol::Symbol;

/// A ground fluent: function and argument names.
/// A ground fluent of the problem (every argument an object), compared by
/// its function and argument symbols; it borrows the fluent, so recording
/// tens of thousands of initial values builds no key of its own.
#[derive(Clone, Copy)]
struct GroundKey<'p>(&'p FluentTerm);

impl GroundKey<'_> {
    fn args(&self) -> impl Iterator<Item = Symbol> + '_ {
        self.0.args.iter().filter_map(|a| match a {
            Term::Const(n) => Some(n.sym),
            _ => None,
        })
    }
}

impl PartialEq for GroundKey<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.0.func.sym == other.0.func.sym
            && self.0.args.len() == other.0.args.len()
            && self.args().eq(other.args())
    }
}

impl Eq for GroundKey<'_> {}

impl std::hash::Hash for GroundKey<'_> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.func.sym.hash(state);
        self.0.args.len().hash(state);
        for a in self.args() {
            a.hash(state);
        }
    }
}

/// Checks `problem` against `domain` (the domain's own diagnostics are not repeated).
pub fn analyze(domain: &Domain, problem: &Problem) -> Analysis {
    let mut diags = Diagnostics::default();
    let mut scratch = Diagnostics::default();
    let mut env = Env::new(domain, &mut scratch);
    env.add_problem(domain, problem, &mut diags);
    if problem.domain != domain.name {
        diags.push(
            Diagnostic::warning(
                codes::DOMAIN_NAME_MISMATCH,
                format!(
                    "the problem is for domain `{}`, but the domain is `{}`",
                    problem.domain, domain.name
                ),
            )
            .at(problem.domain.span, "named here")
            .also(domain.name.span, "the domain's name")
            .note("tplan checks the problem against the given domain anyway, as VAL does")
            .help(format!("write `(:domain {})`", domain.name)),
        );
    }
    reqs::unknown_flags(&problem.requirements, &mut diags);
    super::dialect::notes(&problem.dialects, &mut diags);
    let mut used = Used::default();
    if let Some(o) = problem.objects.iter().find(|o| o.ty.is_some()) {
        used.mark(Requirement::Typing, o.name.span);
    }
    // Sized for the initial values up front (a large problem sets tens of
    // thousands: growing the table step by step rehashes and copies it).
    let values = problem
        .init
        .iter()
        .filter(|e| matches!(e.kind, InitKind::NumAssign(..) | InitKind::ObjAssign(..)))
        .count();
    let mut defined: IndexMap<GroundKey<'_>, (Span, bool)> =
        IndexMap::with_capacity_and_hasher(values, Default::default());
    {
        let mut w = Walker::new(&env, &mut diags, &mut used);
        w.ctx.ground = true;
        for elem in &problem.init {
            init_elem(&mut w, elem, false, &mut defined);
        }
        w.ctx.ground = false;
        w.ctx.problem_goal = true;
        if let Some(g) = &problem.goal {
            w.gd(g);
        }
        if let Some(c) = &problem.constraints {
            w.con(c);
        }
        w.ctx.problem_goal = false;
        let n = problem.metrics.len();
        for (i, m) in problem.metrics.iter().enumerate() {
            if i + 1 < n {
                let last = problem.metrics.last().map(|l| l.span).unwrap_or(m.span);
                w.diags.push(
                    Diagnostic::warning(
                        codes::DUPLICATE_METRIC,
                        "the problem has more than one `:metric`; the last one counts",
                    )
                    .at(m.span, "ignored")
                    .also(last, "this one is used")
                    .help("remove the metrics that do not count"),
                );
            }
            w.ctx.metric = true;
            w.ctx.ground = true;
            w.num(&m.expr);
            w.ctx = Default::default();
        }
    }
    if let Some(m) = problem.metric() {
        let assigned = assigned_functions(domain);
        let mut fluents = Vec::new();
        metric_fluents(&m.expr, &mut fluents);
        for f in fluents {
            let Some(key) = ground_key(f) else { continue };
            if defined.contains_key(&key) || assigned.contains(&f.func.sym) {
                continue;
            }
            if !matches!(
                env.funcs.get(&f.func.sym).map(|s| &s.ret),
                Some(FuncRet::Number)
            ) {
                continue;
            }
            diags.push(
                Diagnostic::error(
                    codes::METRIC_UNDEFINED_FLUENT,
                    format!("the metric reads `{}`, which never gets a value", show_ground(&key)),
                )
                .at(f.span, "not initialised in `:init`, and no action updates it")
                .note("a fluent without a value is undefined; the metric of every plan would be undefined")
                .help(format!("add `(= {} 0)` to `:init`", show_ground(&key))),
            );
        }
    }
    let declared: Vec<_> = domain
        .requirements
        .iter()
        .chain(problem.requirements.iter())
        .collect();
    reqs::missing(&used, &reqs::closure(&declared), &mut diags);
    Analysis {
        diagnostics: diags,
        used,
        env,
    }
}

fn init_elem<'p>(
    w: &mut Walker<'_>,
    elem: &'p InitElem,
    timed: bool,
    defined: &mut IndexMap<GroundKey<'p>, (Span, bool)>,
) {
    match &elem.kind {
        InitKind::Atom(a) | InitKind::NotAtom(a) => {
            let code = if timed {
                codes::TIL_ON_NON_PREDICATE
            } else {
                codes::FUNCTION_AS_PREDICATE
            };
            if !w.env.preds.contains_key(&a.pred.sym) && !w.env.funcs.contains_key(&a.pred.sym) {
                undeclared_init_fact(w, a);
                return;
            }
            let before = w.diags.0.len();
            w.atom_as(a, false, code);
            if !timed && a.pred.as_str() == "at" && a.args.len() == 2 {
                if let Some(crate::ast::Term::Function(_)) = a.args.get(1) {
                    for d in w.diags.0.iter_mut().skip(before) {
                        d.notes.push(
                            "if this is meant as a timed initial literal, its time must be a number: `(at 10 (p ...))`"
                                .to_string(),
                        );
                    }
                }
            }
            if timed {
                note_added(w, before, code, "a timed initial literal makes a fact true or false; to set a number at a time write `(at T (= (f ...) v))`");
            }
        }
        InitKind::NumAssign(f, _) => {
            let code = if timed {
                codes::TIF_ON_NON_FUNCTION
            } else {
                codes::PREDICATE_AS_FUNCTION
            };
            let before = w.diags.0.len();
            let ret = w.fluent_as(f, true, code);
            if timed {
                note_added(w, before, code, "a timed initial fluent sets a numeric function; to make a fact true at a time write `(at T (p ...))`");
            }
            if ret.is_some() {
                record(w, f, elem.span, defined, timed);
            }
        }
        InitKind::ObjAssign(f, value) => {
            let ret = w.fluent(f, false);
            if let Some(FuncRet::Object(_)) = ret {
                w.used.mark(Requirement::ObjectFluents, elem.span);
            }
            match ret {
                Some(FuncRet::Object(types)) => match w.env.types.get_object(value.sym) {
                    None => w.undeclared_object(*value),
                    Some(_) if !w.env.types.object_has_type(value.sym, &types) => {
                        w.diags.push(
                            Diagnostic::error(
                                codes::TYPE_MISMATCH,
                                format!(
                                    "`{}` holds a `{}`, but `{value}` is not one",
                                    f.func,
                                    super::env::show_types(&types)
                                ),
                            )
                            .at(value.span, "wrong type")
                            .help(format!(
                                "assign an object of type `{}`",
                                super::env::show_types(&types)
                            )),
                        );
                    }
                    Some(_) => {}
                },
                Some(FuncRet::Number) => w.diags.push(
                    Diagnostic::error(
                        codes::OBJECT_FLUENT_MISUSE,
                        format!("numeric function `{}` given an object value", f.func),
                    )
                    .at(value.span, "a number is needed here")
                    .help(format!(
                        "give it a number, e.g. `(= ({}{}) 0)`",
                        f.func,
                        f.args
                            .iter()
                            .map(|t| format!(" {}", super::walk::show_term(t)))
                            .collect::<String>()
                    )),
                ),
                None => {}
            }
            record(w, f, elem.span, defined, timed);
        }
        InitKind::At(t, inner) => {
            w.used.mark(Requirement::TimedInitialLiterals, elem.span);
            if *t < 0.0 {
                w.diags.push(
                    Diagnostic::error(
                        codes::NEGATIVE_TIMED_INIT,
                        format!("timed initial literal at negative time {t}"),
                    )
                    .at(elem.span, "happens before the plan starts")
                    .help(
                        "use a time of 0 or more; facts true from the start go in `:init` untimed",
                    ),
                );
            }
            if timed {
                // `(at 1 (at 2 ...))`: the grammar has no such thing; check the inside anyway.
                init_elem(w, inner, true, &mut IndexMap::default());
            } else {
                // A timed value does not define the fluent in the initial state,
                // but it does give it a value before the metric is read.
                init_elem(w, inner, true, defined);
            }
        }
    }
}

/// A fact over an undeclared predicate in `:init` (IPC 2004 satellite p31
/// has `senty_image`): no action or goal can read it, so it changes nothing;
/// warned about and ignored, like VAL. Used in a goal it is an error.
fn undeclared_init_fact(w: &mut Walker<'_>, a: &crate::ast::Atom) {
    let names: Vec<&str> = w.env.preds.values().map(|p| p.name.as_str()).collect();
    let mut d = Diagnostic::warning(
        codes::INIT_UNDECLARED_PREDICATE,
        format!("`:init` fact over undeclared predicate `{}`", a.pred),
    )
    .at(a.pred.span, "not declared in `:predicates`")
    .note("no action or goal can read this fact; it is ignored");
    d = match super::suggest::did_you_mean(a.pred.as_str(), names) {
        Some(s) => d.help(format!("did you mean `{s}`?")),
        None => d.help("remove the fact, or declare the predicate"),
    };
    w.diags.push(d);
}

fn note_added(w: &mut Walker<'_>, before: usize, code: &str, note: &str) {
    for d in w.diags.0.iter_mut().skip(before) {
        if d.code == code {
            d.notes.push(note.to_string());
        }
    }
}

/// Notes that the fluent `f` gets a value. An untimed value given twice is
/// warned about; timed values (several per fluent are normal) are not.
fn record<'p>(
    w: &mut Walker<'_>,
    f: &'p FluentTerm,
    span: Span,
    defined: &mut IndexMap<GroundKey<'p>, (Span, bool)>,
    timed: bool,
) {
    let Some(key) = ground_key(f) else { return };
    let (index, previous) = defined.insert_full(key, (span, timed));
    match previous {
        Some((prev, false)) if !timed => {
            let key = defined.get_index(index).map(|(k, _)| k);
            let shown = key.map(show_ground).unwrap_or_default();
            w.diags.push(
                Diagnostic::warning(
                    codes::DUPLICATE_INIT_VALUE,
                    format!("`{shown}` is given a value twice in `:init`"),
                )
                .at(span, "given again here")
                .also(prev, "first given here")
                .note("the last value counts")
                .help("keep one of the two"),
            );
        }
        // A timed value never replaces a value already given (the first
        // entry and its flag stay).
        Some(old) if timed => {
            if let Some((_, v)) = defined.get_index_mut(index) {
                *v = old;
            }
        }
        _ => {}
    }
}

fn ground_key(f: &FluentTerm) -> Option<GroundKey<'_>> {
    f.args
        .iter()
        .all(|a| matches!(a, Term::Const(_)))
        .then_some(GroundKey(f))
}

fn show_ground(key: &GroundKey<'_>) -> String {
    let mut s = format!("({}", key.0.func.sym);
    for a in key.args() {
        s.push(' ');
        s.push_str(a.as_str());
    }
    s.push(')');
    s
}

fn metric_fluents<'a>(e: &'a NumExpr, out: &mut Vec<&'a FluentTerm>) {
    match &e.kind {
        NumExprKind::Fluent(f) => out.push(f),
        NumExprKind::Op(_, v) => v.iter().for_each(|x| metric_fluents(x, out)),
        NumExprKind::Neg(x) => metric_fluents(x, out),
        _ => {}
    }
}

/// Functions that some action sets with `assign` (those need no initial value).
fn assigned_functions(domain: &Domain) -> IndexSet<Symbol> {
    let mut out = IndexSet::default();
    for a in domain.actions.iter().chain(&domain.events) {
        if let Some(e) = &a.effect {
            effect_assigns(e, &mut out);
        }
    }
    for a in &domain.durative_actions {
        if let Some(e) = &a.effect {
            dureffect_assigns(e, &mut out);
        }
    }
    out
}

fn effect_assigns(e: &Effect, out: &mut IndexSet<Symbol>) {
    match &e.kind {
        EffectKind::And(v) => v.iter().for_each(|x| effect_assigns(x, out)),
        EffectKind::Forall(_, x) | EffectKind::When(_, x) => effect_assigns(x, out),
        // Any update gives a value: VAL applies `increase` to a fluent
        // without one as if it were 0.
        EffectKind::Assign(_, f, _) | EffectKind::AssignObject(f, _) => {
            out.insert(f.func.sym);
        }
        _ => {}
    }
}

fn dureffect_assigns(e: &DurEffect, out: &mut IndexSet<Symbol>) {
    match &e.kind {
        DurEffectKind::And(v) => v.iter().for_each(|x| dureffect_assigns(x, out)),
        DurEffectKind::At(_, x) => effect_assigns(x, out),
        DurEffectKind::Forall(_, x) | DurEffectKind::When(_, x) => dureffect_assigns(x, out),
        DurEffectKind::Continuous(..) => {}
    }
}
