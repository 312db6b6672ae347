//! Shared grammar pieces: typed lists, types, terms, atoms, numeric
//! expressions and goal descriptions.

use super::codes;
use super::cursor::{is_name, is_var, PResult, Parser};
use super::lexer::{parse_number, TokKind};
use crate::ast::*;
use crate::diagnostic::Diagnostic;

/// `?x ?y - t ?z` (variables) or `a b - t c` (names), up to the closing `)`,
/// which is not consumed.
pub(crate) fn typed_list(p: &mut Parser<'_>, vars: bool) -> PResult<Vec<Typed>> {
    let mut out: Vec<Typed> = Vec::new();
    let mut pending = 0usize; // entries at the end of `out` still without a type
    loop {
        if p.at_close() {
            return Ok(out);
        }
        let attached = p.peek().kind == TokKind::Word
            && p.text_of(p.peek()).strip_prefix('-').is_some_and(is_name);
        if p.at_word("-") || attached {
            let dash = p.peek();
            if attached {
                // `?g -goods`: the type written against the dash.
                p.split_dash();
            } else {
                p.word("`-`")?;
            }
            if pending == 0 {
                let d = Diagnostic::error(codes::EXPECTED, "`-` with no names before it")
                    .at(p.span(dash), "a type must follow one or more names");
                return p.fail(d);
            }
            let ty = type_ref(p)?;
            let n = out.len();
            for e in &mut out[n - pending..] {
                e.ty = Some(ty.clone());
            }
            pending = 0;
            continue;
        }
        let name = if vars {
            p.var("variable `?name`")?
        } else {
            p.name("name")?
        };
        out.push(Typed { name, ty: None });
        pending += 1;
    }
}

/// `t` or `(either t1 t2 ...)`.
pub(crate) fn type_ref(p: &mut Parser<'_>) -> PResult<TypeRef> {
    if p.at_open() {
        let open = p.open("`(either ...)`")?;
        p.keyword("either")?;
        let mut names = Vec::new();
        while !p.at_close() {
            names.push(p.name("type name")?);
        }
        let end = p.close(open)?;
        Ok(TypeRef::Either(names, p.span_from(open, end)))
    } else {
        Ok(TypeRef::Single(p.name("type name")?))
    }
}

/// A term: `?x`, `name`, or an object-fluent application `(f t1 ...)`.
#[inline]
pub(crate) fn term(p: &mut Parser<'_>) -> PResult<Term> {
    let t = p.peek();
    match t.kind {
        TokKind::Word => {
            if let Some(name) = p.try_name() {
                return Ok(Term::Const(name));
            }
            let text = p.text_of(t);
            if p.at_var() {
                Ok(Term::Var(p.var("variable")?))
            } else if parse_number(text).is_some() {
                let d = Diagnostic::error(
                    codes::MISPLACED,
                    format!("a number cannot be an argument here, found `{text}`"),
                )
                .at(p.span(t), "expected an object name or `?variable`");
                p.fail(d)
            } else {
                p.expected("object name or `?variable`")
            }
        }
        TokKind::Open => {
            let open = p.open("`(`")?;
            let ft = fluent_rest(p, open)?;
            Ok(Term::Function(Box::new(ft)))
        }
        _ => p.expected("object name or `?variable`"),
    }
}

/// Terms up to the next `)` (not consumed). One or two stay inline in
/// [`Args`]; longer lists are collected through the parser's scratch stack
/// so the heap part is allocated once at its exact size.
#[inline]
fn terms(p: &mut Parser<'_>) -> PResult<Args> {
    let mut args = Args::new();
    while !p.at_close() {
        if args.len() == args.inline_size() {
            return long_terms(p, args);
        }
        args.push(term(p)?);
    }
    Ok(args)
}

#[cold]
fn long_terms(p: &mut Parser<'_>, first: Args) -> PResult<Args> {
    let base = p.scratch.len();
    p.scratch.extend(first);
    while !p.at_close() {
        match term(p) {
            Ok(t) => p.scratch.push(t),
            Err(f) => {
                p.scratch.truncate(base);
                return Err(f);
            }
        }
    }
    Ok(Args::from_vec(p.scratch.drain(base..).collect()))
}

/// The rest of `(f t1 ...)` after the `(`.
pub(crate) fn fluent_rest(p: &mut Parser<'_>, open: u32) -> PResult<FluentTerm> {
    let func = p.name("function name")?;
    let args = terms(p)?;
    let end = p.close(open)?;
    Ok(FluentTerm {
        func,
        args,
        span: p.span_from(open, end),
    })
}

/// The rest of `(p t1 ...)` after the `(`.
pub(crate) fn atom_rest(p: &mut Parser<'_>, open: u32) -> PResult<Atom> {
    let pred = p.name("predicate name")?;
    let args = terms(p)?;
    let end = p.close(open)?;
    Ok(Atom {
        pred,
        args,
        span: p.span_from(open, end),
    })
}

/// `(p t1 ...)`.
pub(crate) fn atom(p: &mut Parser<'_>) -> PResult<Atom> {
    let open = p.open("atom `(predicate ...)`")?;
    atom_rest(p, open)
}

/// A fluent written as `(f t1 ...)` or, zero-ary, as a bare `f`.
pub(crate) fn fluent_term(p: &mut Parser<'_>) -> PResult<FluentTerm> {
    if p.at_open() {
        let open = p.open("`(function ...)`")?;
        fluent_rest(p, open)
    } else {
        let func = p.name("function `(f ...)`")?;
        Ok(FluentTerm {
            func,
            args: Args::new(),
            span: func.span,
        })
    }
}

fn bin_op(text: &str) -> Option<BinOp> {
    match text {
        "+" => Some(BinOp::Add),
        "-" => Some(BinOp::Sub),
        "*" => Some(BinOp::Mul),
        "/" => Some(BinOp::Div),
        _ => None,
    }
}

pub(crate) fn comp_op(text: &str) -> Option<CompOp> {
    match text {
        "<" => Some(CompOp::Lt),
        "<=" => Some(CompOp::Le),
        "=" => Some(CompOp::Eq),
        ">=" => Some(CompOp::Ge),
        ">" => Some(CompOp::Gt),
        _ => None,
    }
}

/// A numeric expression.
pub(crate) fn num_expr(p: &mut Parser<'_>) -> PResult<NumExpr> {
    let t = p.peek();
    match t.kind {
        TokKind::Word => {
            let text = p.text_of(t);
            let span = p.span(t);
            if p.at_duration() {
                let v = p.var("`?duration`")?;
                return Ok(NumExpr {
                    kind: NumExprKind::Duration,
                    span: v.span,
                });
            }
            let kind = if let Some(v) = parse_number(text) {
                NumExprKind::Number(v)
            } else if text.eq_ignore_ascii_case("#t") {
                NumExprKind::ContinuousTime
            } else if text.eq_ignore_ascii_case("total-time") {
                NumExprKind::TotalTime
            } else if is_name(text) {
                let func = p.make_name(t);
                NumExprKind::Fluent(FluentTerm {
                    func,
                    args: Args::new(),
                    span,
                })
            } else if is_var(text) {
                let d = Diagnostic::error(
                    codes::MISPLACED,
                    format!("a variable cannot be a number, found `{text}`"),
                )
                .at(span, "numeric expression expected")
                .note("only `?duration` stands for a number; other variables denote objects");
                return p.fail(d);
            } else {
                return p.expected("numeric expression");
            };
            p.word("numeric expression")?;
            Ok(NumExpr { kind, span })
        }
        TokKind::Open => {
            let open = p.open("`(`")?;
            num_list_rest(p, open)
        }
        _ => p.expected("numeric expression"),
    }
}

/// The rest of a parenthesised numeric expression after its `(`.
fn num_list_rest(p: &mut Parser<'_>, open: u32) -> PResult<NumExpr> {
    let head = p.peek();
    if head.kind != TokKind::Word {
        return p.expected("operator or function name");
    }
    let text = p.text_of(head);
    if let Some(op) = bin_op(text) {
        p.word("operator")?;
        let mut args = Vec::new();
        while !p.at_close() {
            args.push(num_expr(p)?);
        }
        let end_tok = p.peek();
        let end = p.close(open)?;
        let span = p.span_from(open, end);
        let n = args.len();
        let kind = match (op, n) {
            (BinOp::Sub, 1) => NumExprKind::Neg(Box::new(args.remove(0))),
            (BinOp::Sub | BinOp::Div, 2) => NumExprKind::Op(op, args),
            (BinOp::Add | BinOp::Mul, n) if n >= 2 => NumExprKind::Op(op, args),
            _ => {
                let want = match op {
                    BinOp::Sub => "one or two operands",
                    BinOp::Div => "two operands",
                    _ => "two or more operands",
                };
                let d = Diagnostic::error(
                    codes::ARITY,
                    format!("`{}` takes {want}, found {n}", op.symbol()),
                )
                .at(span, "wrong number of operands")
                .also(p.span(end_tok), "list ends here");
                return p.fail(d);
            }
        };
        return Ok(NumExpr { kind, span });
    }
    if text.eq_ignore_ascii_case("total-time") && p.peek_nth(1).kind == TokKind::Close {
        p.word("`total-time`")?;
        let end = p.close(open)?;
        return Ok(NumExpr {
            kind: NumExprKind::TotalTime,
            span: p.span_from(open, end),
        });
    }
    if text.eq_ignore_ascii_case("is-violated") {
        p.word("`is-violated`")?;
        let name = p.name("preference name")?;
        let end = p.close(open)?;
        return Ok(NumExpr {
            kind: NumExprKind::IsViolated(name),
            span: p.span_from(open, end),
        });
    }
    let ft = fluent_rest(p, open)?;
    let span = ft.span;
    Ok(NumExpr {
        kind: NumExprKind::Fluent(ft),
        span,
    })
}

/// One side of `(= a b)`, whose meaning (object or number) is decided by
/// looking at both sides.
enum Side {
    Term(Term),
    Num(NumExpr),
    /// `(f ...)` with `f` not declared (problem files): either.
    Fluent(FluentTerm),
}

fn side(p: &mut Parser<'_>) -> PResult<Side> {
    let t = p.peek();
    match t.kind {
        TokKind::Word => {
            let text = p.text_of(t);
            if p.at_var() && !p.at_duration() {
                Ok(Side::Term(Term::Var(p.var("variable")?)))
            } else if is_name(text) && !text.eq_ignore_ascii_case("total-time") {
                let n = p.make_name(t);
                if p.numeric_functions.contains(&n.sym) {
                    Ok(Side::Num(num_expr(p)?))
                } else if p.object_functions.contains(&n.sym) {
                    p.name("name")?;
                    Ok(Side::Term(Term::Function(Box::new(FluentTerm {
                        func: n,
                        args: Args::new(),
                        span: n.span,
                    }))))
                } else {
                    p.name("name")?;
                    Ok(Side::Term(Term::Const(n)))
                }
            } else {
                Ok(Side::Num(num_expr(p)?))
            }
        }
        TokKind::Open => {
            let h = p.peek_nth(1);
            let htext = p.text_of(h);
            if h.kind == TokKind::Word
                && is_name(htext)
                && !htext.eq_ignore_ascii_case("total-time")
                && !htext.eq_ignore_ascii_case("is-violated")
            {
                let open = p.open("`(`")?;
                let ft = fluent_rest(p, open)?;
                if p.object_functions.contains(&ft.func.sym) {
                    Ok(Side::Term(Term::Function(Box::new(ft))))
                } else if p.numeric_functions.contains(&ft.func.sym) {
                    let span = ft.span;
                    Ok(Side::Num(NumExpr {
                        kind: NumExprKind::Fluent(ft),
                        span,
                    }))
                } else {
                    Ok(Side::Fluent(ft))
                }
            } else {
                Ok(Side::Num(num_expr(p)?))
            }
        }
        _ => p.expected("term or numeric expression"),
    }
}

fn fluent_num(ft: FluentTerm) -> NumExpr {
    let span = ft.span;
    NumExpr {
        kind: NumExprKind::Fluent(ft),
        span,
    }
}

/// Turns a side into a number where the other side is numeric.
fn side_to_num(p: &mut Parser<'_>, s: Side) -> PResult<NumExpr> {
    match s {
        Side::Num(e) => Ok(e),
        Side::Fluent(ft) => Ok(fluent_num(ft)),
        Side::Term(Term::Function(ft)) => Ok(fluent_num(*ft)),
        Side::Term(Term::Const(n)) => Ok(fluent_num(FluentTerm {
            func: n,
            args: Args::new(),
            span: n.span,
        })),
        Side::Term(Term::Var(v)) => {
            let d = Diagnostic::error(
                codes::MISPLACED,
                format!(
                    "`?{}` is an object variable and cannot be compared with a number",
                    v.orig
                ),
            )
            .at(v.span, "object variable in a numeric comparison");
            p.fail(d)
        }
    }
}

fn side_to_term(s: Side) -> Option<Term> {
    match s {
        Side::Term(t) => Some(t),
        Side::Fluent(ft) => Some(Term::Function(Box::new(ft))),
        Side::Num(_) => None,
    }
}

/// The rest of `(= a b)` after `=`: object equality or numeric comparison.
fn equality_rest(p: &mut Parser<'_>) -> PResult<GdKind> {
    let a = side(p)?;
    let b = side(p)?;
    let numeric = matches!(
        (&a, &b),
        (Side::Num(_), _) | (_, Side::Num(_)) | (Side::Fluent(_), Side::Fluent(_))
    );
    if numeric {
        let x = side_to_num(p, a)?;
        let y = side_to_num(p, b)?;
        Ok(GdKind::Compare(CompOp::Eq, x, y))
    } else {
        // Neither side is numeric, so both convert.
        match (side_to_term(a), side_to_term(b)) {
            (Some(x), Some(y)) => Ok(GdKind::Equality(x, y)),
            _ => p.expected("term"),
        }
    }
}

/// A goal description.
pub(crate) fn gd(p: &mut Parser<'_>) -> PResult<Gd> {
    let open = p.open("goal description `(...)`")?;
    if p.at_close() {
        let end = p.close(open)?;
        return Ok(Gd {
            kind: GdKind::And(Vec::new()),
            span: p.span_from(open, end),
        });
    }
    let head = p.peek();
    if head.kind != TokKind::Word {
        return p.expected("connective or predicate name");
    }
    let lower = super::cursor::Lower::new(p.text_of(head));
    let lower = lower.as_str();
    let kind = match lower {
        "and" | "or" => {
            p.word("connective")?;
            let mut parts = Vec::new();
            while !p.at_close() {
                parts.push(gd(p)?);
            }
            if lower == "and" {
                GdKind::And(parts)
            } else {
                GdKind::Or(parts)
            }
        }
        "not" => {
            p.word("`not`")?;
            let inner = gd(p)?;
            GdKind::Not(Box::new(inner))
        }
        "imply" => {
            p.word("`imply`")?;
            let a = gd(p)?;
            let b = gd(p)?;
            GdKind::Imply(Box::new(a), Box::new(b))
        }
        "exists" | "forall" => {
            p.word("quantifier")?;
            let vopen = p.open("variable list `(?x - type ...)`")?;
            let vars = typed_list(p, true)?;
            p.close(vopen)?;
            let body = Box::new(gd(p)?);
            if lower == "exists" {
                GdKind::Exists(vars, body)
            } else {
                GdKind::Forall(vars, body)
            }
        }
        "preference" => {
            p.word("`preference`")?;
            let name = if p.peek().kind == TokKind::Word {
                Some(p.name("preference name")?)
            } else {
                None
            };
            GdKind::Preference(name, Box::new(gd(p)?))
        }
        "=" => {
            p.word("`=`")?;
            equality_rest(p)?
        }
        "<" | "<=" | ">" | ">=" => {
            p.word("comparison")?;
            let op = comp_op(lower).unwrap_or(CompOp::Eq);
            let a = num_expr(p)?;
            let b = num_expr(p)?;
            GdKind::Compare(op, a, b)
        }
        _ => return atom_rest(p, open).map(gd_atom),
    };
    let end = p.close(open)?;
    Ok(Gd {
        kind,
        span: p.span_from(open, end),
    })
}

fn gd_atom(a: Atom) -> Gd {
    let span = a.span;
    Gd {
        kind: GdKind::Atom(a),
        span,
    }
}
