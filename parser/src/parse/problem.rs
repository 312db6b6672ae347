//! Problem files: `(define (problem name) (:domain d) sections...)`.

use super::codes;
use super::cursor::{PResult, Parser};
use super::domain::{define_header, duplicate, requirements, sections, unknown_keyword};
use super::effect::constraint_section;
use super::expr::{atom, atom_rest, fluent_term, gd, num_expr, typed_list};
use super::lexer::{parse_number, TokKind};
use crate::ast::*;
use crate::diagnostic::Diagnostic;

const PROBLEM_SECTIONS: [&str; 8] = [
    ":domain",
    ":requirements",
    ":objects",
    ":init",
    ":goal",
    ":constraints",
    ":metric",
    ":length",
];

const DOMAIN_ONLY: [&str; 7] = [
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":action",
    ":durative-action",
    ":derived",
];

/// Parses a whole problem file.
pub(crate) fn problem(p: &mut Parser<'_>) -> Option<Problem> {
    let (open, name) = define_header(p, "problem").ok()?;
    let mut pr = Problem {
        name,
        domain: name,
        requirements: Vec::new(),
        objects: Vec::new(),
        init: Vec::new(),
        goal: None,
        constraints: None,
        metrics: Vec::new(),
        length: None,
        dialects: Vec::new(),
        span: name.span,
    };
    let mut domain_seen = false;
    let mut seen: Vec<String> = Vec::new();
    let end = sections(p, open, |p, sopen, kw| {
        let key = p.text_of(kw).to_ascii_lowercase();
        if key != ":metric" && seen.contains(&key) {
            return duplicate(p, kw);
        }
        match key.as_str() {
            ":domain" => {
                p.word("keyword")?;
                pr.domain = p.name("domain name")?;
                domain_seen = true;
            }
            ":requirements" => {
                p.word("keyword")?;
                requirements(p, &mut pr.requirements)?;
            }
            ":objects" => {
                p.word("keyword")?;
                pr.objects = typed_list(p, false)?;
            }
            ":init" => {
                p.word("keyword")?;
                // An error in one element is reported and the element skipped,
                // so independent mistakes in a long `:init` all show at once.
                let depth = p.depth();
                let mut failed = false;
                // Large problems are mostly `:init`; reserving for the
                // elements the rest of the text can hold (at least 24 bytes
                // each, in practice) avoids repeated moves of the growing list.
                pr.init.reserve(p.remaining_len() / 48);
                while !p.at_close() {
                    let before = p.peek();
                    match init_elem(p) {
                        Ok(e) => pr.init.push(e),
                        Err(f) if p.fatal => return Err(f),
                        Err(_) => {
                            failed = true;
                            p.recover_to(depth);
                            if p.peek() == before {
                                p.skip_element();
                            }
                        }
                    }
                }
                if failed {
                    p.close(sopen)?;
                    return Err(super::cursor::Fail);
                }
            }
            ":goal" => {
                p.word("keyword")?;
                pr.goal = Some(gd(p)?);
            }
            ":constraints" => {
                p.word("keyword")?;
                pr.constraints = Some(constraint_section(p)?);
            }
            ":metric" => {
                p.word("keyword")?;
                let direction = if p.at_word("minimize") {
                    Optimization::Minimize
                } else if p.at_word("maximize") {
                    Optimization::Maximize
                } else {
                    return p.expected("`minimize` or `maximize`");
                };
                p.word("direction")?;
                let expr = num_expr(p)?;
                let end = p.close(sopen)?;
                pr.metrics.push(Metric {
                    direction,
                    expr,
                    span: p.span_from(sopen, end),
                });
                return Ok(());
            }
            ":length" => {
                p.word("keyword")?;
                let mut serial = None;
                let mut parallel = None;
                while !p.at_close() {
                    let lopen = p.open("`(:serial n)` or `(:parallel n)`")?;
                    let which = if p.at_word(":serial") {
                        &mut serial
                    } else if p.at_word(":parallel") {
                        &mut parallel
                    } else {
                        return p.expected("`:serial` or `:parallel`");
                    };
                    p.word("keyword")?;
                    let (v, span) = p.number("integer")?;
                    if v < 0.0 || v.fract() != 0.0 || v > u64::MAX as f64 {
                        let d = Diagnostic::error(
                            codes::NUMBER,
                            format!("`:length` needs a non-negative integer, found `{v}`"),
                        )
                        .at(span, "not a non-negative integer");
                        return p.fail(d);
                    }
                    *which = Some(v as u64);
                    p.close(lopen)?;
                }
                let end = p.close(sopen)?;
                pr.length = Some((serial, parallel, p.span_from(sopen, end)));
                seen.push(key);
                return Ok(());
            }
            k if DOMAIN_ONLY.contains(&k) => {
                let e = Diagnostic::error(
                    codes::WRONG_KIND,
                    format!(
                        "`{}` belongs in a domain file, not in a problem",
                        p.text_of(kw)
                    ),
                )
                .at(p.span(kw), "domain section in a problem");
                return p.fail(e);
            }
            _ => return unknown_keyword(p, kw, "problem section", &PROBLEM_SECTIONS),
        }
        seen.push(key);
        p.close(sopen)?;
        Ok(())
    })?;
    pr.span = p.span_from(open, end);
    pr.dialects = std::mem::take(&mut p.dialects);
    if !domain_seen {
        let d = Diagnostic::error(codes::EXPECTED, "the problem does not name its domain")
            .at(name.span, "problem declared here")
            .help("add `(:domain <name>)` after the problem name");
        p.push_diag(d);
        return None;
    }
    Some(pr)
}

/// An element of `:init`: `(p a b)`, `(not (p a))`, `(= (f a) 3)`,
/// `(= (f a) b)`, or timed `(at 10 elem)`. `(at a b)` with a name first is
/// an ordinary atom of a predicate called `at`: it is timed only when the
/// first argument is a number and the second a list.
pub(crate) fn init_elem(p: &mut Parser<'_>) -> PResult<InitElem> {
    let open = p.open("initial fact `(...)`")?;
    let head = p.peek();
    if head.kind != TokKind::Word {
        return p.expected("predicate name, `not`, `=` or `at`");
    }
    let text = p.text_of(head);
    let kind = if text == "=" {
        p.word("`=`")?;
        let target = fluent_term(p)?;
        let v = p.peek();
        let vtext = p.text_of(v);
        if v.kind == TokKind::Word {
            if let Some(x) = parse_number(vtext) {
                p.word("number")?;
                InitKind::NumAssign(target, x)
            } else {
                InitKind::ObjAssign(target, p.name("number or object name")?)
            }
        } else {
            return p.expected("number or object name");
        }
    } else if text.eq_ignore_ascii_case("not") {
        p.word("`not`")?;
        InitKind::NotAtom(atom(p)?)
    } else if text.eq_ignore_ascii_case("at")
        && parse_number(p.text_of(p.peek_nth(1))).is_some()
        && p.peek_nth(1).kind == TokKind::Word
        && p.peek_nth(2).kind == TokKind::Open
    {
        p.word("`at`")?;
        let (t, _) = p.number("time")?;
        let inner = if p.peek_nth(1).kind == TokKind::Word
            && p.text_of(p.peek_nth(1)).eq_ignore_ascii_case("assign")
        {
            timed_assign(p)?
        } else {
            init_elem(p)?
        };
        InitKind::At(t, Box::new(inner))
    } else {
        let a = atom_rest(p, open)?;
        let span = a.span;
        return Ok(InitElem {
            kind: InitKind::Atom(a),
            span,
        });
    };
    let end = p.close(open)?;
    Ok(InitElem {
        kind,
        span: p.span_from(open, end),
    })
}

/// `(assign (f args) v)` inside a timed initial element, as Unified
/// Planning's `PDDLWriter` writes timed initial effects (under its
/// `:timed-initial-effects` flag). The grammar has `(= (f args) v)` there;
/// an assignment of a number or an object is read as that and recorded as
/// a [`DialectKind::TimedAssign`]. Any other value (an expression) has no
/// timed-initial-fluent reading and is refused.
fn timed_assign(p: &mut Parser<'_>) -> PResult<InitElem> {
    let open = p.open("`(assign (f) v)`")?;
    let kw = p.word("`assign`")?;
    let target = fluent_term(p)?;
    let v = p.peek();
    let kind = match (v.kind, parse_number(p.text_of(v))) {
        (TokKind::Word, Some(x)) => {
            p.word("number")?;
            InitKind::NumAssign(target, x)
        }
        (TokKind::Word, None) if !p.at_var() => InitKind::ObjAssign(target, p.name("object name")?),
        _ => {
            let d = Diagnostic::error(
                codes::MISPLACED,
                "a timed initial effect must assign a number or an object",
            )
            .at(p.span(v), "not a constant")
            .also(p.span(kw), "timed assignment")
            .note("`(at t (assign (f) v))` is read as the timed initial fluent `(at t (= (f) v))`");
            return p.fail(d);
        }
    };
    let end = p.close(open)?;
    let span = p.span_from(open, end);
    p.dialects.push(Dialect {
        kind: DialectKind::TimedAssign,
        span,
    });
    Ok(InitElem { kind, span })
}
