//! `Display` for the AST nodes: canonical single-line PDDL using the
//! original spellings ([`Name::orig`]).

use crate::ast::*;
use std::fmt::{self, Display, Formatter, Write};

/// Writes a number so that parsing the text gives the same `f64` back
/// (Rust's shortest round-trip form, never an exponent).
pub(crate) fn write_num(f: &mut impl Write, v: f64) -> fmt::Result {
    if v.to_bits() == (-0.0f64).to_bits() {
        // `-0` would read back as a negated zero; zero is what it means.
        return f.write_str("0");
    }
    write!(f, "{v}")
}

/// A variable with its `?`.
pub(crate) struct Var<'a>(pub &'a Name);

impl Display for Var<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write!(f, "?{}", self.0.orig)
    }
}

/// A typed list `a b - t c - (either u v)`. Entries without a type that are
/// followed by typed ones are written `- object` (their meaning), so the
/// output reparses to the same types.
pub(crate) struct TypedList<'a> {
    pub items: &'a [Typed],
    pub vars: bool,
}

impl Display for TypedList<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let items = self.items;
        let last_typed = items.iter().rposition(|t| t.ty.is_some());
        for (i, t) in items.iter().enumerate() {
            if i > 0 {
                f.write_char(' ')?;
            }
            if self.vars {
                write!(f, "{}", Var(&t.name))?;
            } else {
                write!(f, "{}", t.name)?;
            }
            let next_same = items.get(i + 1).is_some_and(|n| n.ty == t.ty);
            if next_same {
                continue;
            }
            match &t.ty {
                Some(ty) => write!(f, " - {ty}")?,
                None if last_typed.is_some_and(|l| l > i) => f.write_str(" - object")?,
                None => {}
            }
        }
        Ok(())
    }
}

fn list<T: Display>(f: &mut Formatter<'_>, head: &str, items: &[T]) -> fmt::Result {
    write!(f, "({head}")?;
    for x in items {
        write!(f, " {x}")?;
    }
    f.write_char(')')
}

fn spec(s: TimeSpec) -> &'static str {
    match s {
        TimeSpec::Start => "start",
        TimeSpec::End => "end",
    }
}

struct Num(f64);

impl Display for Num {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        write_num(f, self.0)
    }
}

impl Display for TypeRef {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            TypeRef::Single(n) => write!(f, "{n}"),
            TypeRef::Either(ns, _) => list(f, "either", ns),
        }
    }
}

impl Display for Term {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Term::Var(n) => write!(f, "{}", Var(n)),
            Term::Const(n) => write!(f, "{n}"),
            Term::Function(ft) => write!(f, "{ft}"),
        }
    }
}

impl Display for Atom {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        list(f, self.pred.orig.as_str(), &self.args)
    }
}

impl Display for FluentTerm {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        list(f, self.func.orig.as_str(), &self.args)
    }
}

impl Display for NumExpr {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            NumExprKind::Number(v) => write_num(f, *v),
            NumExprKind::Fluent(ft) => write!(f, "{ft}"),
            NumExprKind::Op(op, args) => list(f, op.symbol(), args),
            NumExprKind::Neg(e) => write!(f, "(- {e})"),
            NumExprKind::Duration => f.write_str("?duration"),
            NumExprKind::ContinuousTime => f.write_str("#t"),
            NumExprKind::TotalTime => f.write_str("(total-time)"),
            NumExprKind::IsViolated(n) => write!(f, "(is-violated {n})"),
        }
    }
}

fn quantified(f: &mut Formatter<'_>, q: &str, vars: &[Typed], body: &dyn Display) -> fmt::Result {
    write!(
        f,
        "({q} ({}) {body})",
        TypedList {
            items: vars,
            vars: true
        }
    )
}

fn preference(f: &mut Formatter<'_>, name: &Option<Name>, body: &dyn Display) -> fmt::Result {
    match name {
        Some(n) => write!(f, "(preference {n} {body})"),
        None => write!(f, "(preference {body})"),
    }
}

impl Display for Gd {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            GdKind::And(gs) => list(f, "and", gs),
            GdKind::Or(gs) => list(f, "or", gs),
            GdKind::Not(g) => write!(f, "(not {g})"),
            GdKind::Imply(a, b) => write!(f, "(imply {a} {b})"),
            GdKind::Exists(vs, g) => quantified(f, "exists", vs, g),
            GdKind::Forall(vs, g) => quantified(f, "forall", vs, g),
            GdKind::Atom(a) => write!(f, "{a}"),
            GdKind::Equality(a, b) => write!(f, "(= {a} {b})"),
            GdKind::Compare(op, a, b) => write!(f, "({} {a} {b})", op.symbol()),
            GdKind::Preference(n, g) => preference(f, n, g),
        }
    }
}

impl Display for DurGd {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            DurGdKind::And(gs) => list(f, "and", gs),
            DurGdKind::At(s, g) => write!(f, "(at {} {g})", spec(*s)),
            DurGdKind::OverAll(g) => write!(f, "(over all {g})"),
            DurGdKind::Forall(vs, g) => quantified(f, "forall", vs, g),
            DurGdKind::Preference(n, g) => preference(f, n, g),
        }
    }
}

impl Display for Effect {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            EffectKind::And(es) => list(f, "and", es),
            EffectKind::Forall(vs, e) => quantified(f, "forall", vs, e),
            EffectKind::When(g, e) => write!(f, "(when {g} {e})"),
            EffectKind::Add(a) => write!(f, "{a}"),
            EffectKind::Del(a) => write!(f, "(not {a})"),
            EffectKind::Assign(op, ft, e) => write!(f, "({} {ft} {e})", op.keyword()),
            EffectKind::AssignObject(ft, Some(t)) => write!(f, "(assign {ft} {t})"),
            EffectKind::AssignObject(ft, None) => write!(f, "(assign {ft} undefined)"),
        }
    }
}

impl Display for DurEffect {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            DurEffectKind::And(es) => list(f, "and", es),
            DurEffectKind::At(s, e) => write!(f, "(at {} {e})", spec(*s)),
            DurEffectKind::Forall(vs, e) => quantified(f, "forall", vs, e),
            DurEffectKind::When(g, e) => write!(f, "(when {g} {e})"),
            DurEffectKind::Continuous(op, ft, e) => write!(f, "({} {ft} {e})", op.keyword()),
        }
    }
}

impl Display for DurationConstraint {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            DurationKind::None => f.write_str("()"),
            DurationKind::And(ds) => list(f, "and", ds),
            DurationKind::Simple(op, e) => write!(f, "({} ?duration {e})", op.symbol()),
            DurationKind::At(s, d) => write!(f, "(at {} {d})", spec(*s)),
        }
    }
}

impl Display for Con {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            ConKind::And(cs) => list(f, "and", cs),
            ConKind::Forall(vs, c) => quantified(f, "forall", vs, c),
            ConKind::Preference(n, c) => preference(f, n, c),
            ConKind::AtEnd(g) => write!(f, "(at end {g})"),
            ConKind::Always(g) => write!(f, "(always {g})"),
            ConKind::Sometime(g) => write!(f, "(sometime {g})"),
            ConKind::Within(t, g) => write!(f, "(within {} {g})", Num(*t)),
            ConKind::AtMostOnce(g) => write!(f, "(at-most-once {g})"),
            ConKind::SometimeAfter(a, b) => write!(f, "(sometime-after {a} {b})"),
            ConKind::SometimeBefore(a, b) => write!(f, "(sometime-before {a} {b})"),
            ConKind::AlwaysWithin(t, a, b) => write!(f, "(always-within {} {a} {b})", Num(*t)),
            ConKind::HoldDuring(a, b, g) => {
                write!(f, "(hold-during {} {} {g})", Num(*a), Num(*b))
            }
            ConKind::HoldAfter(t, g) => write!(f, "(hold-after {} {g})", Num(*t)),
        }
    }
}

impl Display for InitElem {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match &self.kind {
            InitKind::Atom(a) => write!(f, "{a}"),
            InitKind::NotAtom(a) => write!(f, "(not {a})"),
            InitKind::NumAssign(ft, v) => write!(f, "(= {ft} {})", Num(*v)),
            InitKind::ObjAssign(ft, n) => write!(f, "(= {ft} {n})"),
            InitKind::At(t, e) => write!(f, "(at {} {e})", Num(*t)),
        }
    }
}

impl Display for Metric {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let dir = match self.direction {
            Optimization::Minimize => "minimize",
            Optimization::Maximize => "maximize",
        };
        write!(f, "(:metric {dir} {})", self.expr)
    }
}

/// A plan-file time or duration: three decimals when that is exact (the
/// usual `0.000` look), otherwise the shortest exact form.
pub(crate) fn plan_num(v: f64) -> String {
    let three = format!("{v:.3}");
    if three
        .parse::<f64>()
        .is_ok_and(|x| x.to_bits() == v.to_bits())
    {
        three
    } else {
        let mut s = String::new();
        let _ = write_num(&mut s, v);
        s
    }
}

impl Display for PlanStep {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        if let Some(t) = self.time {
            write!(f, "{}: ", plan_num(t))?;
        }
        list(f, self.action.orig.as_str(), &self.args)?;
        if let Some(d) = self.duration {
            write!(f, "  [{}]", plan_num(d))?;
        }
        Ok(())
    }
}
