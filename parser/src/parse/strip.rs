//! Span erasure, for comparing trees "modulo spans": `parse(print(ast))`
//! equals `ast` once both have gone through [`StripSpans::strip_spans`].
//!
//! The derived `PartialEq` of the AST compares spans, and [`Name`] equality
//! compares only the canonical symbol; the round-trip tests therefore strip
//! spans and, separately, compare printed texts (which carry the original
//! spellings). Dialect records ([`Dialect`]) are facts about the source
//! text, not the tree: stripping clears them.

use crate::ast::*;
use crate::span::Span;

/// Sets every span in a tree to [`Span::DUMMY`].
pub trait StripSpans {
    fn strip_spans(&mut self);
}

impl<T: StripSpans> StripSpans for Vec<T> {
    fn strip_spans(&mut self) {
        self.iter_mut().for_each(StripSpans::strip_spans);
    }
}

impl StripSpans for Args {
    fn strip_spans(&mut self) {
        self.iter_mut().for_each(StripSpans::strip_spans);
    }
}

impl<T: StripSpans> StripSpans for Option<T> {
    fn strip_spans(&mut self) {
        if let Some(x) = self {
            x.strip_spans();
        }
    }
}

impl<T: StripSpans> StripSpans for Box<T> {
    fn strip_spans(&mut self) {
        (**self).strip_spans();
    }
}

impl StripSpans for Span {
    fn strip_spans(&mut self) {
        *self = Span::DUMMY;
    }
}

impl StripSpans for Name {
    fn strip_spans(&mut self) {
        self.span = Span::DUMMY;
    }
}

impl StripSpans for TypeRef {
    fn strip_spans(&mut self) {
        match self {
            TypeRef::Single(n) => n.strip_spans(),
            TypeRef::Either(ns, s) => {
                ns.strip_spans();
                s.strip_spans();
            }
        }
    }
}

impl StripSpans for Typed {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.ty.strip_spans();
    }
}

impl StripSpans for RequirementDecl {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
    }
}

impl StripSpans for Term {
    fn strip_spans(&mut self) {
        match self {
            Term::Var(n) | Term::Const(n) => n.strip_spans(),
            Term::Function(f) => f.strip_spans(),
        }
    }
}

impl StripSpans for Atom {
    fn strip_spans(&mut self) {
        self.pred.strip_spans();
        self.args.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for FluentTerm {
    fn strip_spans(&mut self) {
        self.func.strip_spans();
        self.args.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for NumExpr {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            NumExprKind::Fluent(f) => f.strip_spans(),
            NumExprKind::Op(_, args) => args.strip_spans(),
            NumExprKind::Neg(e) => e.strip_spans(),
            NumExprKind::IsViolated(n) => n.strip_spans(),
            NumExprKind::Number(_)
            | NumExprKind::Duration
            | NumExprKind::ContinuousTime
            | NumExprKind::TotalTime => {}
        }
    }
}

impl StripSpans for Gd {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            GdKind::And(v) | GdKind::Or(v) => v.strip_spans(),
            GdKind::Not(g) => g.strip_spans(),
            GdKind::Imply(a, b) => {
                a.strip_spans();
                b.strip_spans();
            }
            GdKind::Exists(vs, g) | GdKind::Forall(vs, g) => {
                vs.strip_spans();
                g.strip_spans();
            }
            GdKind::Atom(a) => a.strip_spans(),
            GdKind::Equality(a, b) => {
                a.strip_spans();
                b.strip_spans();
            }
            GdKind::Compare(_, a, b) => {
                a.strip_spans();
                b.strip_spans();
            }
            GdKind::Preference(n, g) => {
                n.strip_spans();
                g.strip_spans();
            }
        }
    }
}

impl StripSpans for DurGd {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            DurGdKind::And(v) => v.strip_spans(),
            DurGdKind::At(_, g) | DurGdKind::OverAll(g) => g.strip_spans(),
            DurGdKind::Forall(vs, g) => {
                vs.strip_spans();
                g.strip_spans();
            }
            DurGdKind::Preference(n, g) => {
                n.strip_spans();
                g.strip_spans();
            }
        }
    }
}

impl StripSpans for Effect {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            EffectKind::And(v) => v.strip_spans(),
            EffectKind::Forall(vs, e) => {
                vs.strip_spans();
                e.strip_spans();
            }
            EffectKind::When(g, e) => {
                g.strip_spans();
                e.strip_spans();
            }
            EffectKind::Add(a) | EffectKind::Del(a) => a.strip_spans(),
            EffectKind::Assign(_, f, e) => {
                f.strip_spans();
                e.strip_spans();
            }
            EffectKind::AssignObject(f, t) => {
                f.strip_spans();
                t.strip_spans();
            }
        }
    }
}

impl StripSpans for DurEffect {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            DurEffectKind::And(v) => v.strip_spans(),
            DurEffectKind::At(_, e) => e.strip_spans(),
            DurEffectKind::Forall(vs, e) => {
                vs.strip_spans();
                e.strip_spans();
            }
            DurEffectKind::When(g, e) => {
                g.strip_spans();
                e.strip_spans();
            }
            DurEffectKind::Continuous(_, f, e) => {
                f.strip_spans();
                e.strip_spans();
            }
        }
    }
}

impl StripSpans for DurationConstraint {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            DurationKind::None => {}
            DurationKind::And(v) => v.strip_spans(),
            DurationKind::Simple(_, e) => e.strip_spans(),
            DurationKind::At(_, d) => d.strip_spans(),
        }
    }
}

impl StripSpans for Con {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            ConKind::And(v) => v.strip_spans(),
            ConKind::Forall(vs, c) => {
                vs.strip_spans();
                c.strip_spans();
            }
            ConKind::Preference(n, c) => {
                n.strip_spans();
                c.strip_spans();
            }
            ConKind::AtEnd(g)
            | ConKind::Always(g)
            | ConKind::Sometime(g)
            | ConKind::Within(_, g)
            | ConKind::AtMostOnce(g)
            | ConKind::HoldDuring(_, _, g)
            | ConKind::HoldAfter(_, g) => g.strip_spans(),
            ConKind::SometimeAfter(a, b)
            | ConKind::SometimeBefore(a, b)
            | ConKind::AlwaysWithin(_, a, b) => {
                a.strip_spans();
                b.strip_spans();
            }
        }
    }
}

impl StripSpans for PredicateDecl {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.params.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for FunctionDecl {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.params.strip_spans();
        if let FunctionType::Object(t) = &mut self.ty {
            t.strip_spans();
        }
        self.span.strip_spans();
    }
}

impl StripSpans for Action {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.params.strip_spans();
        self.precondition.strip_spans();
        self.effect.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for DurativeAction {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.params.strip_spans();
        self.duration.strip_spans();
        self.condition.strip_spans();
        self.effect.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for DerivedPredicate {
    fn strip_spans(&mut self) {
        self.pred.strip_spans();
        self.params.strip_spans();
        self.body.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for Domain {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.requirements.strip_spans();
        self.types.strip_spans();
        self.constants.strip_spans();
        self.predicates.strip_spans();
        self.functions.strip_spans();
        self.constraints.strip_spans();
        self.actions.strip_spans();
        self.durative_actions.strip_spans();
        self.derived.strip_spans();
        self.processes.strip_spans();
        self.events.strip_spans();
        // Dialect records say where the source text departed from the
        // grammar; the printer writes the standard form, so they go too.
        self.dialects.clear();
        self.span.strip_spans();
    }
}

impl StripSpans for InitElem {
    fn strip_spans(&mut self) {
        self.span.strip_spans();
        match &mut self.kind {
            InitKind::Atom(a) | InitKind::NotAtom(a) => a.strip_spans(),
            InitKind::NumAssign(f, _) => f.strip_spans(),
            InitKind::ObjAssign(f, n) => {
                f.strip_spans();
                n.strip_spans();
            }
            InitKind::At(_, e) => e.strip_spans(),
        }
    }
}

impl StripSpans for Metric {
    fn strip_spans(&mut self) {
        self.expr.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for Problem {
    fn strip_spans(&mut self) {
        self.name.strip_spans();
        self.domain.strip_spans();
        self.requirements.strip_spans();
        self.objects.strip_spans();
        self.init.strip_spans();
        self.goal.strip_spans();
        self.constraints.strip_spans();
        self.metrics.strip_spans();
        if let Some((_, _, s)) = &mut self.length {
            s.strip_spans();
        }
        self.dialects.clear();
        self.span.strip_spans();
    }
}

impl StripSpans for PlanStep {
    fn strip_spans(&mut self) {
        self.action.strip_spans();
        self.args.strip_spans();
        self.span.strip_spans();
    }
}

impl StripSpans for Plan {
    fn strip_spans(&mut self) {
        self.steps.strip_spans();
        self.span.strip_spans();
    }
}
