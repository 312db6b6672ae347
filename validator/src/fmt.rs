//! PDDL text of conditions and expressions, instantiated under bindings:
//! `(at ?u ?w)` with `?u = uav, ?w = s1s` prints `(at uav s1s)`.

use crate::eval::Env;
use crate::text::num;
use crate::world::World;
use pddl::ast::{Gd, GdKind, NumExpr, NumExprKind, Term, Typed};
use std::fmt::Write;

/// A term, ground where bound.
pub fn term(w: &World<'_>, t: &Term, env: &Env) -> String {
    match t {
        Term::Var(n) => match env.get(n.sym) {
            Some(o) => w.obj_name(o).to_string(),
            None => format!("?{}", n.orig),
        },
        Term::Const(n) => n.orig.to_string(),
        Term::Function(f) => {
            let mut s = format!("({}", f.func.orig);
            for a in &f.args {
                s.push(' ');
                s.push_str(&term(w, a, env));
            }
            s.push(')');
            s
        }
    }
}

fn head_args(w: &World<'_>, head: &pddl::ast::Name, args: &[Term], env: &Env) -> String {
    let mut s = format!("({}", head.orig);
    for a in args {
        s.push(' ');
        s.push_str(&term(w, a, env));
    }
    s.push(')');
    s
}

fn typed(vars: &[Typed]) -> String {
    let mut s = String::new();
    for (i, v) in vars.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "?{}", v.name.orig);
        match &v.ty {
            Some(pddl::ast::TypeRef::Single(t)) => {
                let _ = write!(s, " - {}", t.orig);
            }
            Some(pddl::ast::TypeRef::Either(ts, _)) => {
                let _ = write!(s, " - (either");
                for t in ts {
                    let _ = write!(s, " {}", t.orig);
                }
                s.push(')');
            }
            None => {}
        }
    }
    s
}

/// A condition as PDDL text.
pub fn gd(w: &World<'_>, g: &Gd, env: &Env) -> String {
    let list = |tag: &str, xs: &[Gd]| {
        let mut s = format!("({tag}");
        for x in xs {
            s.push(' ');
            s.push_str(&gd(w, x, env));
        }
        s.push(')');
        s
    };
    match &g.kind {
        GdKind::And(xs) => list("and", xs),
        GdKind::Or(xs) => list("or", xs),
        GdKind::Not(x) => format!("(not {})", gd(w, x, env)),
        GdKind::Imply(a, b) => format!("(imply {} {})", gd(w, a, env), gd(w, b, env)),
        GdKind::Exists(vs, b) => format!("(exists ({}) {})", typed(vs), gd(w, b, env)),
        GdKind::Forall(vs, b) => format!("(forall ({}) {})", typed(vs), gd(w, b, env)),
        GdKind::Atom(a) => head_args(w, &a.pred, &a.args, env),
        GdKind::Equality(a, b) => format!("(= {} {})", term(w, a, env), term(w, b, env)),
        GdKind::Compare(op, a, b) => {
            format!("({} {} {})", op.symbol(), expr(w, a, env), expr(w, b, env))
        }
        GdKind::Preference(n, b) => match n {
            Some(n) => format!("(preference {} {})", n.orig, gd(w, b, env)),
            None => format!("(preference {})", gd(w, b, env)),
        },
    }
}

/// A numeric expression as PDDL text.
pub fn expr(w: &World<'_>, e: &NumExpr, env: &Env) -> String {
    match &e.kind {
        NumExprKind::Number(x) => num(*x),
        NumExprKind::Fluent(f) => head_args(w, &f.func, &f.args, env),
        NumExprKind::Op(op, xs) => {
            let mut s = format!("({}", op.symbol());
            for x in xs {
                s.push(' ');
                s.push_str(&expr(w, x, env));
            }
            s.push(')');
            s
        }
        NumExprKind::Neg(x) => format!("(- {})", expr(w, x, env)),
        NumExprKind::Duration => match env.duration {
            Some(d) => format!("?duration[={}]", num(d)),
            None => "?duration".into(),
        },
        NumExprKind::ContinuousTime => "#t".into(),
        NumExprKind::TotalTime => "(total-time)".into(),
        NumExprKind::IsViolated(n) => format!("(is-violated {})", n.orig),
    }
}
