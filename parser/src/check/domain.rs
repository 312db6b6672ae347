//! Checks of a domain on its own: declarations, action bodies, derived
//! predicates, domain constraints, requirements.

use super::codes;
use super::env::Env;
use super::reqs::{self, Used};
use super::walk::Walker;
use super::Analysis;
use crate::ast::{Domain, FunctionType, Name, Requirement, Typed};
use crate::diagnostic::{Diagnostic, Diagnostics};

/// Checks `domain`; returns its diagnostics, the requirements it uses and its tables.
pub fn analyze(domain: &Domain) -> Analysis {
    let mut diags = Diagnostics::default();
    let env = Env::new(domain, &mut diags);
    let mut used = Used::default();
    reqs::unknown_flags(&domain.requirements, &mut diags);
    super::dialect::notes(&domain.dialects, &mut diags);
    pddl_plus_names(domain, &mut diags);
    mark_typing(domain, &mut used);
    for f in &domain.functions {
        match f.ty {
            FunctionType::Unspecified | FunctionType::Number => {
                used.mark(Requirement::NumericFluents, f.span)
            }
            FunctionType::Object(_) => used.mark(Requirement::ObjectFluents, f.span),
        }
    }
    {
        let mut w = Walker::new(&env, &mut diags, &mut used);
        body(&mut w, domain);
    }
    let declared: Vec<_> = domain.requirements.iter().collect();
    reqs::missing(&used, &reqs::closure(&declared), &mut diags);
    Analysis {
        diagnostics: diags,
        used,
        env,
    }
}

/// A PDDL+ process or event may not share its name with an action or with
/// another process or event (a plan, and VAL's report, name them alike).
fn pddl_plus_names(domain: &Domain, diags: &mut Diagnostics) {
    let actions = domain
        .actions
        .iter()
        .map(|a| a.name)
        .chain(domain.durative_actions.iter().map(|a| a.name));
    let mut seen: Vec<Name> = actions.collect();
    for (what, list) in [("process", &domain.processes), ("event", &domain.events)] {
        for a in list {
            if let Some(prev) = seen.iter().find(|n| **n == a.name) {
                diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE_DECLARATION,
                        format!("{what} `{}` is declared twice", a.name),
                    )
                    .at(a.name.span, "second declaration")
                    .also(prev.span, "first declared here")
                    .help("give every action, process and event its own name"),
                );
            } else {
                seen.push(a.name);
            }
        }
    }
}

fn mark_typing(domain: &Domain, used: &mut Used) {
    if let Some(t) = domain.types.first() {
        used.mark(Requirement::Typing, t.name.span);
    }
    let typed = |l: &[Typed]| l.iter().find(|t| t.ty.is_some()).map(|t| t.name.span);
    let lists = std::iter::once(typed(&domain.constants))
        .chain(domain.predicates.iter().map(|p| typed(&p.params)))
        .chain(domain.functions.iter().map(|f| typed(&f.params)));
    if let Some(span) = lists.flatten().next() {
        used.mark(Requirement::Typing, span);
    }
}

fn body(w: &mut Walker<'_>, domain: &Domain) {
    for a in &domain.actions {
        w.with_vars_as(&a.params, false, |w| {
            if let Some(g) = &a.precondition {
                w.gd(g);
            }
            if let Some(e) = &a.effect {
                w.effect(e);
            }
        });
    }
    for a in &domain.durative_actions {
        super::zero::check(a, w.diags);
        w.used.mark(Requirement::DurativeActions, a.name.span);
        let saved = w.ctx;
        w.ctx.durative = true;
        w.with_vars_as(&a.params, false, |w| {
            w.duration(&a.duration);
            if let Some(g) = &a.condition {
                w.durgd(g);
            }
            if let Some(e) = &a.effect {
                w.dureffect(e);
            }
        });
        w.ctx = saved;
    }
    for a in &domain.processes {
        w.used.mark(Requirement::Time, a.name.span);
        w.with_vars_as(&a.params, false, |w| {
            if let Some(g) = &a.precondition {
                w.gd(g);
            }
            if let Some(e) = &a.effect {
                w.process_effect(e);
            }
        });
    }
    for a in &domain.events {
        w.used.mark(Requirement::Time, a.name.span);
        w.with_vars_as(&a.params, false, |w| {
            if let Some(g) = &a.precondition {
                w.gd(g);
            }
            if let Some(e) = &a.effect {
                w.effect(e);
            }
        });
    }
    for d in &domain.derived {
        w.used.mark(Requirement::DerivedPredicates, d.span);
        match w.env.preds.get(&d.pred.sym) {
            None => {
                let mut diag = Diagnostic::error(
                    codes::DERIVED_NOT_PREDICATE,
                    format!(
                        "`:derived` defines `{}`, which is not a declared predicate",
                        d.pred
                    ),
                )
                .at(d.pred.span, "not declared in `:predicates`");
                if let Some(f) = w.env.funcs.get(&d.pred.sym) {
                    diag = diag.also(f.name.span, "declared as a function here");
                }
                w.diags.push(diag.help(format!(
                    "declare `({}{})` in `:predicates`",
                    d.pred,
                    d.params
                        .iter()
                        .map(|p| format!(" ?{}", p.name))
                        .collect::<String>()
                )));
            }
            Some(sig) if sig.params.len() != d.params.len() => {
                w.diags.push(
                    Diagnostic::error(
                        codes::WRONG_ARITY,
                        format!(
                            "derived predicate `{}` is declared with {} parameters, but this rule has {}",
                            d.pred,
                            sig.params.len(),
                            d.params.len()
                        ),
                    )
                    .at(d.pred.span, "rule head")
                    .also(sig.name.span, "declared here")
                    .help("give the rule head the same parameters as the declaration"),
                );
            }
            Some(_) => {}
        }
        w.with_vars(&d.params, |w| w.gd(&d.body));
    }
    if let Some(c) = &domain.constraints {
        w.con(c);
    }
}
