//! The walk over formulas, effects and expressions: name resolution, arity,
//! argument types, context rules (`?duration`, `#t`, metric-only terms) and
//! the record of which requirement each construct needs.
//!
//! Recursion follows the AST's nesting, which the parser bounds.

use super::codes;
use super::env::{show_types, Env, FuncRet, Param};
use super::reqs::Used;
use super::suggest::did_you_mean;
use crate::ast::{
    AssignOp, Atom, CompOp, Con, ConKind, DurEffect, DurEffectKind, DurGd, DurGdKind,
    DurationConstraint, DurationKind, Effect, EffectKind, FluentTerm, Gd, GdKind, Name, NumExpr,
    NumExprKind, Requirement, Term, Typed,
};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::Span;
use crate::symbol::Symbol;
use std::borrow::Cow;

/// Where the walk stands: which context-bound terms are allowed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ctx {
    /// Inside a durative action: `?duration` allowed.
    pub durative: bool,
    /// Inside the rate of a continuous effect: `#t` allowed.
    pub continuous: bool,
    /// Inside `:metric`: `total-time` and `is-violated` allowed.
    pub metric: bool,
    /// Variables are not allowed at all (`:init`, `:metric`).
    pub ground: bool,
    /// In the problem's goal or constraints: an undeclared predicate is a
    /// warning (the goal is false forever), not an error.
    pub problem_goal: bool,
}

/// The resolved type of a term, and whether it is exact (an object's type)
/// or only an upper bound (a variable's or a fluent's declared type).
struct TermType<'a> {
    types: Cow<'a, [Symbol]>,
    exact: bool,
}

pub struct Walker<'a> {
    pub env: &'a Env,
    pub diags: &'a mut Diagnostics,
    pub used: &'a mut Used,
    pub ctx: Ctx,
    scope: Vec<Param>,
}

impl<'a> Walker<'a> {
    pub fn new(env: &'a Env, diags: &'a mut Diagnostics, used: &'a mut Used) -> Walker<'a> {
        Walker {
            env,
            diags,
            used,
            ctx: Ctx::default(),
            scope: Vec::new(),
        }
    }

    /// Runs `f` with the variables of `list` in scope (innermost wins),
    /// reporting duplicate names and unknown types in `list`.
    pub fn with_vars(&mut self, list: &[Typed], f: impl FnOnce(&mut Self)) {
        self.with_vars_as(list, true, f)
    }

    /// [`Walker::with_vars`]; `report: false` for lists already reported
    /// (action parameters, checked when the signatures were built).
    pub fn with_vars_as(&mut self, list: &[Typed], report: bool, f: impl FnOnce(&mut Self)) {
        let params = if report {
            self.env.params(list, self.diags)
        } else {
            self.env.params(list, &mut Diagnostics::default())
        };
        if list.iter().any(|t| t.ty.is_some()) {
            if let Some(t) = list.iter().find(|t| t.ty.is_some()) {
                self.used.mark(Requirement::Typing, t.name.span);
            }
        }
        let depth = self.scope.len();
        self.scope.extend(params);
        f(self);
        self.scope.truncate(depth);
    }

    fn term(&mut self, t: &Term) -> Option<TermType<'a>> {
        let env: &'a Env = self.env;
        match t {
            Term::Var(n) => {
                if let Some(p) = self.scope.iter().rev().find(|p| p.name == *n) {
                    return Some(TermType {
                        types: Cow::Owned(p.types.clone()),
                        exact: false,
                    });
                }
                if self.ctx.ground {
                    self.diags.push(
                        Diagnostic::error(
                            codes::VARIABLE_NOT_ALLOWED,
                            format!("variable `?{n}` where only objects may stand"),
                        )
                        .at(n.span, "a variable is not allowed here")
                        .help("name an object or a constant"),
                    );
                    return None;
                }
                let names: Vec<&str> = self.scope.iter().map(|p| p.name.as_str()).collect();
                let mut d =
                    Diagnostic::error(codes::UNBOUND_VARIABLE, format!("unbound variable `?{n}`"))
                        .at(n.span, "not a parameter nor a quantified variable in scope");
                d = match did_you_mean(n.as_str(), names) {
                    Some(s) => d.help(format!("did you mean `?{s}`?")),
                    None => d.help(format!(
                        "declare `?{n}` in `:parameters` or bind it with `forall` / `exists`"
                    )),
                };
                self.diags.push(d);
                None
            }
            Term::Const(n) => match env.types.get_object(n.sym) {
                Some(o) => Some(TermType {
                    types: Cow::Borrowed(&o.types),
                    exact: true,
                }),
                None => {
                    self.undeclared_object(*n);
                    None
                }
            },
            Term::Function(f) => {
                match self.fluent(f, false) {
                    Some(FuncRet::Object(types)) => {
                        self.used.mark(Requirement::ObjectFluents, f.span);
                        Some(TermType {
                            types: Cow::Owned(types),
                            exact: false,
                        })
                    }
                    Some(FuncRet::Number) => {
                        self.diags.push(
                            Diagnostic::error(
                                codes::OBJECT_FLUENT_MISUSE,
                                format!("numeric function `{}` used as an object", f.func),
                            )
                            .at(f.span, "this is a number, an object is needed here")
                            .help("only functions declared `- <type>` (object fluents) stand for objects"),
                        );
                        None
                    }
                    None => None,
                }
            }
        }
    }

    pub fn undeclared_object(&mut self, n: Name) {
        let names: Vec<&str> = self.env.types.objects().map(|o| o.name.as_str()).collect();
        let mut d = Diagnostic::error(
            codes::UNDECLARED_OBJECT,
            format!("undeclared object or constant `{n}`"),
        )
        .at(n.span, "not a domain constant nor a problem object");
        d = match did_you_mean(n.as_str(), names) {
            Some(s) => d.help(format!("did you mean `{s}`?")),
            None => d.help(format!(
                "declare `{n}` in the domain's `:constants` or the problem's `:objects`"
            )),
        };
        self.diags.push(d);
    }

    /// Checks the arguments of a predicate / function application.
    fn args(&mut self, kind: &str, name: Name, params: &[Param], args: &[Term], span: Span) {
        if params.len() != args.len() {
            let decl_span = match kind {
                "predicate" => self.env.preds.get(&name.sym).map(|s| s.name.span),
                _ => self.env.funcs.get(&name.sym).map(|s| s.name.span),
            };
            let mut d = Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "{kind} `{name}` takes {} argument{}, but {} {} given",
                    params.len(),
                    plural(params.len()),
                    args.len(),
                    if args.len() == 1 { "was" } else { "were" }
                ),
            )
            .at(
                span,
                format!("{} argument{}", args.len(), plural(args.len())),
            );
            if let Some(s) = decl_span {
                d = d.also(
                    s,
                    format!("`{name}` declared here with {}", describe_params(params)),
                );
            }
            self.diags
                .push(d.help(format!("write `({name}{})`", param_hint(params))));
        }
        for (i, (arg, param)) in args.iter().zip(params).enumerate() {
            let Some(tt) = self.term(arg) else { continue };
            // The common case (an object of exactly the parameter's type):
            // it fits when the type is declared, and an undeclared type was
            // reported where it was written; no message either way.
            if !param.types.is_empty() && tt.types[..] == param.types[..] {
                continue;
            }
            let known = |t: &Symbol| self.env.types.get_type(*t).is_some();
            if !tt.types.iter().all(known) || !param.types.iter().all(known) {
                // An undeclared type was reported where it was written.
                continue;
            }
            let fits = if tt.exact {
                tt.types
                    .iter()
                    .any(|&t| param.types.iter().any(|&p| self.env.types.is_subtype(t, p)))
            } else {
                self.env.types.overlaps(&tt.types, &param.types)
            };
            if !fits {
                let what = match arg {
                    Term::Var(v) => format!("variable `?{v}`"),
                    Term::Const(c) => format!("`{c}`"),
                    Term::Function(f) => format!("`({} ...)`", f.func),
                };
                let msg = format!(
                    "argument {} of `{name}` has the wrong type: {what} is of type `{}`, the parameter wants `{}`",
                    i + 1,
                    show_types(&tt.types),
                    show_types(&param.types)
                );
                self.diags.push(
                    Diagnostic::error(codes::TYPE_MISMATCH, msg)
                        .at(arg.span(), format!("of type `{}`", show_types(&tt.types)))
                        .also(
                            param.name.span,
                            format!("parameter `?{}` declared here", param.name),
                        )
                        .help(format!(
                            "pass an object of type `{}`",
                            show_types(&param.types)
                        )),
                );
            }
        }
    }

    /// Checks an atom (a predicate application).
    pub fn atom(&mut self, a: &Atom, effect: bool) {
        self.atom_as(a, effect, codes::FUNCTION_AS_PREDICATE)
    }

    /// [`Walker::atom`] with the code to use when `a` names a function.
    pub fn atom_as(&mut self, a: &Atom, effect: bool, misuse: &'static str) {
        let Some(sig) = self.env.preds.get(&a.pred.sym) else {
            if self.ctx.problem_goal && !self.env.funcs.contains_key(&a.pred.sym) {
                self.undeclared_goal_predicate(a);
                return;
            }
            self.not_a_predicate(a, misuse);
            for t in &a.args {
                self.term(t);
            }
            return;
        };
        if effect && self.env.derived.contains(&a.pred.sym) {
            self.diags.push(
                Diagnostic::error(
                    codes::EFFECT_ON_DERIVED,
                    format!("effect on derived predicate `{}`", a.pred),
                )
                .at(a.span, "actions cannot change a derived predicate")
                .also(sig.name.span, "declared here; defined by a `:derived` rule")
                .help("change the facts its `:derived` rule reads instead"),
            );
        }
        let env: &'a Env = self.env;
        let params = env
            .preds
            .get(&a.pred.sym)
            .map(|s| s.params.as_slice())
            .unwrap_or(&[]);
        self.args("predicate", a.pred, params, &a.args, a.span);
    }

    /// IPC 2004 satellite time-windows p31 asks for `(senty_image ...)`:
    /// no action can make it true, so the problem is unsolvable, which the
    /// planner reports; the file itself still reads.
    fn undeclared_goal_predicate(&mut self, a: &Atom) {
        let names: Vec<&str> = self.env.preds.values().map(|p| p.name.as_str()).collect();
        let mut d = Diagnostic::warning(
            codes::GOAL_UNDECLARED_PREDICATE,
            format!("the goal names undeclared predicate `{}`", a.pred),
        )
        .at(a.pred.span, "not declared in `:predicates`")
        .note("this fact is false in every state: the problem is unsolvable");
        d = match did_you_mean(a.pred.as_str(), names) {
            Some(s) => d.help(format!("did you mean `{s}`?")),
            None => d.help("declare the predicate, or remove this goal"),
        };
        self.diags.push(d);
        for t in &a.args {
            self.term(t);
        }
    }

    /// Reports `a.pred` as undeclared, or (with code `misuse`) as a function
    /// used as a predicate.
    pub fn not_a_predicate(&mut self, a: &Atom, misuse: &'static str) {
        if let Some(f) = self.env.funcs.get(&a.pred.sym) {
            self.diags.push(
                Diagnostic::error(
                    misuse,
                    format!("`{}` is a function, not a predicate", a.pred),
                )
                .at(a.span, "used as a fact here")
                .also(f.name.span, "declared in `:functions` here")
                .help(format!(
                    "compare it instead, e.g. `(> ({}{}) 0)`",
                    a.pred,
                    a.args
                        .iter()
                        .map(|t| format!(" {}", show_term(t)))
                        .collect::<String>()
                )),
            );
            return;
        }
        let names: Vec<&str> = self.env.preds.values().map(|p| p.name.as_str()).collect();
        let mut d = Diagnostic::error(
            codes::UNDECLARED_PREDICATE,
            format!("undeclared predicate `{}`", a.pred),
        )
        .at(a.pred.span, "not declared in `:predicates`");
        d = match did_you_mean(a.pred.as_str(), names) {
            Some(s) => d.help(format!("did you mean `{s}`?")),
            None => d.help(format!(
                "add `({}{})` to `:predicates`",
                a.pred,
                arg_hint(a.args.len())
            )),
        };
        self.diags.push(d);
    }

    /// Checks a function application; `number` says a numeric value is
    /// expected. Returns the function's return kind when it resolves.
    pub fn fluent(&mut self, f: &FluentTerm, number: bool) -> Option<FuncRet> {
        self.fluent_as(f, number, codes::PREDICATE_AS_FUNCTION)
    }

    /// [`Walker::fluent`] with the code to use when `f` names a predicate.
    pub fn fluent_as(
        &mut self,
        f: &FluentTerm,
        number: bool,
        misuse: &'static str,
    ) -> Option<FuncRet> {
        let env: &'a Env = self.env;
        let Some(sig) = env.funcs.get(&f.func.sym) else {
            self.not_a_function(f, number, misuse);
            for t in &f.args {
                self.term(t);
            }
            return None;
        };
        let ret = sig.ret.clone();
        let params = sig.params.as_slice();
        if number {
            match &ret {
                FuncRet::Number => self.used.mark(Requirement::NumericFluents, f.span),
                FuncRet::Object(t) => self.diags.push(
                    Diagnostic::error(
                        codes::OBJECT_FLUENT_MISUSE,
                        format!("object fluent `{}` used as a number", f.func),
                    )
                    .at(
                        f.span,
                        format!("this is an object of type `{}`", show_types(t)),
                    )
                    .also(sig.name.span, "declared here")
                    .help("compare object fluents with `(= (f ...) obj)`"),
                ),
            }
        }
        self.args("function", f.func, params, &f.args, f.span);
        Some(ret)
    }

    /// Reports `f.func` as undeclared, or (with code `misuse`) as a
    /// predicate used as a function.
    /// `number` tells whether a number (else an object) was expected.
    pub fn not_a_function(&mut self, f: &FluentTerm, number: bool, misuse: &'static str) {
        if let Some(p) = self.env.preds.get(&f.func.sym) {
            let (what, used, help) = if number {
                (
                    "a numeric function",
                    "used as a number here",
                    format!(
                        "declare a function in `:functions` for a numeric `{}`",
                        f.func
                    ),
                )
            } else {
                (
                    "an object fluent",
                    "used as an object here",
                    "a predicate is true or false; it cannot stand for an object".to_string(),
                )
            };
            self.diags.push(
                Diagnostic::error(misuse, format!("`{}` is a predicate, not {what}", f.func))
                    .at(f.span, used)
                    .also(p.name.span, "declared in `:predicates` here")
                    .help(help),
            );
            return;
        }
        let names: Vec<&str> = self.env.funcs.values().map(|p| p.name.as_str()).collect();
        let mut d = Diagnostic::error(
            codes::UNDECLARED_FUNCTION,
            format!("undeclared function `{}`", f.func),
        )
        .at(f.func.span, "not declared in `:functions`");
        d = match did_you_mean(f.func.as_str(), names) {
            Some(s) => d.help(format!("did you mean `{s}`?")),
            None => d.help(format!(
                "add `({}{})` to `:functions`",
                f.func,
                arg_hint(f.args.len())
            )),
        };
        self.diags.push(d);
    }

    /// Checks a numeric expression.
    pub fn num(&mut self, e: &NumExpr) {
        match &e.kind {
            NumExprKind::Number(_) => {}
            NumExprKind::Fluent(f) => {
                self.fluent(f, true);
            }
            NumExprKind::Op(_, v) => {
                for x in v {
                    self.num(x);
                }
            }
            NumExprKind::Neg(x) => self.num(x),
            NumExprKind::Duration => {
                if !self.ctx.durative {
                    self.diags.push(
                        Diagnostic::error(
                            codes::DURATION_OUTSIDE_DURATIVE,
                            "`?duration` outside a durative action",
                        )
                        .at(e.span, "only a durative action has a duration")
                        .help("make the action a `:durative-action`, or use a number"),
                    );
                }
            }
            NumExprKind::ContinuousTime => {
                if !self.ctx.continuous {
                    self.diags.push(
                        Diagnostic::error(
                            codes::CONTINUOUS_TIME_MISUSE,
                            "`#t` outside a continuous effect",
                        )
                        .at(e.span, "`#t` is only meaningful in a continuous effect")
                        .help("write it as `(increase (f ...) (* #t rate))` in a durative action's effect"),
                    );
                }
            }
            NumExprKind::TotalTime => {
                if !self.ctx.metric {
                    self.metric_only(e.span, "total-time");
                }
            }
            NumExprKind::IsViolated(name) => {
                if !self.ctx.metric {
                    self.metric_only(e.span, "is-violated");
                } else if !self.env.prefs.contains_key(&name.sym) {
                    let names: Vec<&str> = self.env.prefs.keys().map(|s| s.as_str()).collect();
                    let mut d = Diagnostic::error(
                        codes::UNDECLARED_PREFERENCE,
                        format!("`is-violated` names an undeclared preference `{name}`"),
                    )
                    .at(name.span, "no goal or constraint declares this preference");
                    d = match did_you_mean(name.as_str(), names) {
                        Some(s) => d.help(format!("did you mean `{s}`?")),
                        None => d.help("name a `(preference NAME ...)` of the goal or constraints"),
                    };
                    self.diags.push(d);
                }
            }
        }
    }

    fn metric_only(&mut self, span: Span, what: &str) {
        self.diags.push(
            Diagnostic::error(
                codes::METRIC_ONLY_EXPRESSION,
                format!("`{what}` outside `:metric`"),
            )
            .at(span, "only a plan metric may read this")
            .help(format!("move `{what}` into the problem's `(:metric ...)`")),
        );
    }

    /// Checks a goal description.
    pub fn gd(&mut self, g: &Gd) {
        match &g.kind {
            GdKind::And(v) => v.iter().for_each(|x| self.gd(x)),
            GdKind::Or(v) => {
                self.used
                    .mark(Requirement::DisjunctivePreconditions, g.span);
                v.iter().for_each(|x| self.gd(x));
            }
            GdKind::Not(x) => {
                match &x.kind {
                    GdKind::Atom(_) => self.used.mark(Requirement::NegativePreconditions, g.span),
                    GdKind::Equality(..) | GdKind::Compare(..) => {}
                    _ => self
                        .used
                        .mark(Requirement::DisjunctivePreconditions, g.span),
                }
                self.gd(x);
            }
            GdKind::Imply(a, b) => {
                self.used
                    .mark(Requirement::DisjunctivePreconditions, g.span);
                self.gd(a);
                self.gd(b);
            }
            GdKind::Exists(vars, x) => {
                self.used
                    .mark(Requirement::ExistentialPreconditions, g.span);
                self.with_vars(vars, |w| w.gd(x));
            }
            GdKind::Forall(vars, x) => {
                self.used.mark(Requirement::UniversalPreconditions, g.span);
                self.with_vars(vars, |w| w.gd(x));
            }
            GdKind::Atom(a) => self.atom(a, false),
            GdKind::Equality(a, b) => {
                if !matches!((a, b), (Term::Function(_), _) | (_, Term::Function(_))) {
                    self.used.mark(Requirement::Equality, g.span);
                }
                self.term(a);
                self.term(b);
            }
            GdKind::Compare(_, a, b) => {
                self.used.mark(Requirement::NumericFluents, g.span);
                self.num(a);
                self.num(b);
            }
            GdKind::Preference(_, x) => {
                self.used.mark(Requirement::Preferences, g.span);
                self.gd(x);
            }
        }
    }

    /// Walks the structure of an effect (`and`, `forall`, `when`) and hands
    /// every other effect to `leaf`: the grammars of action and process
    /// effects share their structure and differ in their leaves.
    fn effect_tree(&mut self, e: &Effect, leaf: fn(&mut Self, &Effect)) {
        match &e.kind {
            EffectKind::And(v) => v.iter().for_each(|x| self.effect_tree(x, leaf)),
            EffectKind::Forall(vars, x) => {
                self.used.mark(Requirement::ConditionalEffects, e.span);
                self.with_vars(vars, |w| w.effect_tree(x, leaf));
            }
            EffectKind::When(c, x) => {
                self.used.mark(Requirement::ConditionalEffects, e.span);
                self.gd(c);
                self.effect_tree(x, leaf);
            }
            _ => leaf(self, e),
        }
    }

    /// Checks an instantaneous effect (also the inside of `at start` / `at end`).
    pub fn effect(&mut self, e: &Effect) {
        self.effect_tree(e, Self::effect_leaf);
    }

    fn effect_leaf(&mut self, e: &Effect) {
        match &e.kind {
            EffectKind::Add(a) | EffectKind::Del(a) => self.atom(a, true),
            EffectKind::Assign(_, f, x) => {
                self.assign_target(f);
                self.num(x);
            }
            EffectKind::AssignObject(f, value) => {
                self.object_assign(f, value.as_ref());
            }
            // Structure: walked by `effect_tree`, never a leaf.
            EffectKind::And(_) | EffectKind::Forall(..) | EffectKind::When(..) => {}
        }
    }

    /// Checks the effect of a PDDL+ process: continuous change only,
    /// `(increase|decrease (f ...) (* #t e))` (Fox & Long 2006), possibly
    /// under `and`, `forall` and `when`.
    pub fn process_effect(&mut self, e: &Effect) {
        self.effect_tree(e, Self::process_effect_leaf);
    }

    fn process_effect_leaf(&mut self, e: &Effect) {
        match &e.kind {
            EffectKind::Assign(AssignOp::Increase | AssignOp::Decrease, f, rate)
                if mentions_continuous_time(rate) =>
            {
                self.used.mark(Requirement::ContinuousEffects, e.span);
                self.assign_target(f);
                let saved = self.ctx;
                self.ctx.continuous = true;
                self.num(rate);
                self.ctx = saved;
            }
            _ => self.diags.push(
                Diagnostic::error(
                    codes::PROCESS_EFFECT_NOT_CONTINUOUS,
                    "a process effect must be continuous change",
                )
                .at(e.span, "not `(increase|decrease (f ...) (* #t rate))`")
                .note("a PDDL+ process only changes numeric fluents continuously while it runs")
                .help("move discrete effects to an `(:event ...)` or an action"),
            ),
        }
    }

    fn assign_target(&mut self, f: &FluentTerm) {
        self.used.mark(Requirement::NumericFluents, f.span);
        self.fluent(f, true);
    }

    fn object_assign(&mut self, f: &FluentTerm, value: Option<&Term>) {
        match self.fluent(f, false) {
            Some(FuncRet::Object(types)) => {
                self.used.mark(Requirement::ObjectFluents, f.span);
                let Some(v) = value else { return };
                if let Some(tt) = self.term(v) {
                    if !self.env.types.overlaps(&tt.types, &types) {
                        self.diags.push(
                            Diagnostic::error(
                                codes::TYPE_MISMATCH,
                                format!(
                                    "`{}` holds a `{}`, but this value is of type `{}`",
                                    f.func,
                                    show_types(&types),
                                    show_types(&tt.types)
                                ),
                            )
                            .at(v.span(), format!("of type `{}`", show_types(&tt.types)))
                            .help(format!("assign an object of type `{}`", show_types(&types))),
                        );
                    }
                }
            }
            Some(FuncRet::Number) => self.diags.push(
                Diagnostic::error(
                    codes::OBJECT_FLUENT_MISUSE,
                    format!("numeric function `{}` assigned an object", f.func),
                )
                .at(
                    value.map(|v| v.span()).unwrap_or(f.span),
                    "an object (or `undefined`) where a number is needed",
                )
                .help("assign a numeric expression"),
            ),
            None => {
                if let Some(v) = value {
                    self.term(v);
                }
            }
        }
    }

    /// Checks a durative action's condition.
    pub fn durgd(&mut self, g: &DurGd) {
        match &g.kind {
            DurGdKind::And(v) => v.iter().for_each(|x| self.durgd(x)),
            DurGdKind::At(_, x) | DurGdKind::OverAll(x) => self.gd(x),
            DurGdKind::Forall(vars, x) => {
                self.used.mark(Requirement::UniversalPreconditions, g.span);
                self.with_vars(vars, |w| w.durgd(x));
            }
            DurGdKind::Preference(_, x) => {
                self.used.mark(Requirement::Preferences, g.span);
                self.durgd(x);
            }
        }
    }

    /// Checks a durative action's effect.
    pub fn dureffect(&mut self, e: &DurEffect) {
        match &e.kind {
            DurEffectKind::And(v) => v.iter().for_each(|x| self.dureffect(x)),
            DurEffectKind::At(_, x) => self.effect(x),
            DurEffectKind::Forall(vars, x) => {
                self.used.mark(Requirement::ConditionalEffects, e.span);
                self.with_vars(vars, |w| w.dureffect(x));
            }
            DurEffectKind::When(c, x) => {
                self.used.mark(Requirement::ConditionalEffects, e.span);
                self.durgd(c);
                self.dureffect(x);
            }
            DurEffectKind::Continuous(_, f, rate) => {
                self.used.mark(Requirement::ContinuousEffects, e.span);
                self.assign_target(f);
                let saved = self.ctx;
                self.ctx.continuous = true;
                self.num(rate);
                self.ctx = saved;
            }
        }
    }

    /// Checks a `:duration` constraint; returns fixed negative durations as warnings.
    pub fn duration(&mut self, c: &DurationConstraint) {
        match &c.kind {
            DurationKind::None => {}
            DurationKind::And(v) => {
                self.used.mark(Requirement::DurationInequalities, c.span);
                v.iter().for_each(|x| self.duration(x));
            }
            DurationKind::Simple(op, e) => {
                if *op != CompOp::Eq {
                    self.used.mark(Requirement::DurationInequalities, c.span);
                }
                if let (CompOp::Eq, NumExprKind::Number(v)) = (op, &e.kind) {
                    if *v < 0.0 {
                        self.diags.push(
                            Diagnostic::warning(
                                codes::NON_POSITIVE_DURATION_CONSTRAINT,
                                format!("the duration is fixed to a negative value ({v})"),
                            )
                            .at(e.span, "negative duration")
                            .note("no plan can execute this action")
                            .help("durations must be non-negative"),
                        );
                    }
                }
                self.num(e);
            }
            DurationKind::At(_, x) => {
                self.used.mark(Requirement::DurationInequalities, c.span);
                self.duration(x);
            }
        }
    }

    /// Checks a PDDL 3 constraint.
    pub fn con(&mut self, c: &Con) {
        self.used.mark(Requirement::Constraints, c.span);
        match &c.kind {
            ConKind::And(v) => v.iter().for_each(|x| self.con(x)),
            ConKind::Forall(vars, x) => self.with_vars(vars, |w| w.con(x)),
            ConKind::Preference(_, x) => {
                self.used.mark(Requirement::Preferences, c.span);
                self.con(x);
            }
            ConKind::AtEnd(g)
            | ConKind::Always(g)
            | ConKind::Sometime(g)
            | ConKind::Within(_, g)
            | ConKind::AtMostOnce(g)
            | ConKind::HoldDuring(_, _, g)
            | ConKind::HoldAfter(_, g) => self.gd(g),
            ConKind::SometimeAfter(a, b)
            | ConKind::SometimeBefore(a, b)
            | ConKind::AlwaysWithin(_, a, b) => {
                self.gd(a);
                self.gd(b);
            }
        }
    }
}

/// A term as written: `?x`, `obj`, `(f ...)`.
/// True when `#t` occurs in `e`.
fn mentions_continuous_time(e: &NumExpr) -> bool {
    match &e.kind {
        NumExprKind::ContinuousTime => true,
        NumExprKind::Op(_, v) => v.iter().any(mentions_continuous_time),
        NumExprKind::Neg(x) => mentions_continuous_time(x),
        _ => false,
    }
}

pub fn show_term(t: &Term) -> String {
    match t {
        Term::Var(n) => format!("?{n}"),
        Term::Const(n) => n.to_string(),
        Term::Function(f) => format!("({} ...)", f.func),
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

fn describe_params(params: &[Param]) -> String {
    if params.is_empty() {
        return "no parameters".to_string();
    }
    let v: Vec<String> = params
        .iter()
        .map(|p| format!("?{} - {}", p.name, show_types(&p.types)))
        .collect();
    format!("`{}`", v.join(" "))
}

fn param_hint(params: &[Param]) -> String {
    params
        .iter()
        .map(|p| format!(" <{}>", show_types(&p.types)))
        .collect()
}

fn arg_hint(n: usize) -> String {
    (0..n).map(|i| format!(" ?x{}", i + 1)).collect()
}
