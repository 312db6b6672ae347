//! Checks of a domain on its own: declarations, action bodies, derived
//! predicates, domain constraints, requirements.

use super::codes;
use super::env::Env;
use super::reqs::{self, Used};
use super::walk::Walker;
use super::Analysis;
use crate::ast::{Domain, FunctionType, Requirement, Typed};
use crate::diagnostic::{Diagnostic, Diagnostics};

/// Checks `domain`; returns its diagnostics, the requirements it uses and its tables.
pub fn analyze(domain: &Domain) -> Analysis {
    let mut diags = Diagnostics::default();
    let env = Env::new(domain, &mut diags);
    let mut used = Used::default();
    reqs::unknown_flags(&domain.requirements, &mut diags);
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
