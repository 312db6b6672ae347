//! Requirements: which flags the text uses (computed from the AST), and the
//! warnings for features used without their flag and for unknown flags.
//!
//! A missing flag is a warning, as in VAL: the IPC 2004 UMTS domains declare
//! only `:fluents :typing` yet use durative actions and timed initial
//! literals, and every planner reads them.
//!
//! Satisfaction is generous where PDDL practice is: a flag satisfies the ones
//! it implies (`:adl`, `:fluents`, `:quantified-preconditions`,
//! `:timed-initial-literals` ⇒ `:durative-actions`), and `:action-costs`
//! satisfies numeric use (it is the restricted numeric fragment).

use super::codes;
use super::suggest::did_you_mean;
use super::{IndexMap, IndexSet};
use crate::ast::{Requirement, RequirementDecl};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::Span;

/// The requirements a text uses, each with the first place that needs it.
#[derive(Clone, Debug, Default)]
pub struct Used(pub IndexMap<Requirement, Span>);

impl Used {
    /// Records that `req` is needed at `span` (the first use is kept).
    pub fn mark(&mut self, req: Requirement, span: Span) {
        self.0.entry(req).or_insert(span);
    }

    /// The used flags, sorted in [`Requirement::KNOWN`] order.
    pub fn sorted(&self) -> Vec<(Requirement, Span)> {
        let mut v: Vec<(Requirement, Span)> = self.0.iter().map(|(r, s)| (*r, *s)).collect();
        v.sort_by_key(|(r, _)| *r);
        v
    }
}

/// The declared flags with everything they imply.
pub fn closure(decls: &[&RequirementDecl]) -> IndexSet<Requirement> {
    let mut out = IndexSet::default();
    let mut stack: Vec<Requirement> = decls.iter().map(|d| d.req).collect();
    while let Some(r) = stack.pop() {
        if out.insert(r) {
            stack.extend(r.implied().iter().copied());
        }
    }
    if out.contains(&Requirement::ActionCosts) {
        out.insert(Requirement::NumericFluents);
    }
    out
}

/// Warns about unknown flags in `decls`.
pub fn unknown_flags(decls: &[RequirementDecl], diags: &mut Diagnostics) {
    for d in decls {
        if let Requirement::Other(sym) = d.req {
            let known = Requirement::KNOWN.iter().map(|r| r.keyword());
            let mut diag = Diagnostic::warning(
                codes::UNKNOWN_REQUIREMENT,
                format!("unknown requirement `{sym}`"),
            )
            .at(d.span, "tplan does not know this flag and ignores it");
            diag = match did_you_mean(sym.as_str(), known) {
                Some(s) => diag.help(format!("did you mean `{s}`?")),
                None => diag.note(format!(
                    "known flags: {}",
                    Requirement::KNOWN
                        .iter()
                        .map(|r| r.keyword())
                        .collect::<Vec<_>>()
                        .join(" ")
                )),
            };
            diags.push(diag);
        }
    }
}

/// Warns about each used feature whose flag is not declared.
pub fn missing(used: &Used, declared: &IndexSet<Requirement>, diags: &mut Diagnostics) {
    for (req, span) in used.sorted() {
        if req == Requirement::Strips || declared.contains(&req) {
            continue;
        }
        let what = feature_name(req);
        diags.push(
            Diagnostic::warning(
                codes::MISSING_REQUIREMENT,
                format!("{what} used without declaring `{}`", req.keyword()),
            )
            .at(span, format!("this needs `{}`", req.keyword()))
            .note("tplan reads it anyway, as VAL does; other planners may refuse it")
            .help(format!("add `{}` to `(:requirements ...)`", req.keyword())),
        );
    }
}

/// What a requirement is about, for messages.
pub fn feature_name(req: Requirement) -> &'static str {
    match req {
        Requirement::Strips => "STRIPS",
        Requirement::Typing => "typing",
        Requirement::NegativePreconditions => "a negative precondition",
        Requirement::DisjunctivePreconditions => "a disjunctive condition",
        Requirement::Equality => "equality",
        Requirement::ExistentialPreconditions => "an existential condition",
        Requirement::UniversalPreconditions => "a universal condition",
        Requirement::QuantifiedPreconditions => "a quantified condition",
        Requirement::ConditionalEffects => "a conditional or universal effect",
        Requirement::Fluents | Requirement::NumericFluents => "a numeric fluent",
        Requirement::ObjectFluents => "an object fluent",
        Requirement::Adl => "ADL",
        Requirement::DurativeActions => "a durative action",
        Requirement::DurationInequalities => "a duration inequality",
        Requirement::ContinuousEffects => "a continuous effect",
        Requirement::DerivedPredicates => "a derived predicate",
        Requirement::TimedInitialLiterals => "a timed initial literal or fluent",
        Requirement::Preferences => "a preference",
        Requirement::Constraints => "a constraint",
        Requirement::ActionCosts => "action costs",
        Requirement::TimedInitialEffects => "a timed initial effect",
        Requirement::Time => "a PDDL+ process or event",
        Requirement::Other(_) => "an unknown feature",
    }
}
