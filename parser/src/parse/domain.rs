//! Domain files: `(define (domain name) sections...)`, and the pieces shared
//! with problem files (the `define` header, the section loop with recovery,
//! requirements, keyword suggestions).

use super::codes;
use super::cursor::{PResult, Parser};
use super::effect::{dur_effect, dur_gd, duration, effect};
use super::expr::{gd, type_ref, typed_list};
use super::lexer::{TokKind, Token};
use crate::ast::*;
use crate::diagnostic::Diagnostic;

/// The closest keyword to `word` among `known`, if it is close enough to be
/// a likely typo.
pub(crate) fn suggest(word: &str, known: &[&'static str]) -> Option<&'static str> {
    let lower = word.to_ascii_lowercase();
    known
        .iter()
        .map(|k| (strsim::levenshtein(&lower, k), *k))
        .filter(|(d, k)| *d <= 2.max(k.len() / 4))
        .min()
        .map(|(_, k)| k)
}

/// An "unknown keyword" error with a did-you-mean.
pub(crate) fn unknown_keyword<T>(
    p: &mut Parser<'_>,
    t: Token,
    what: &str,
    known: &[&'static str],
) -> PResult<T> {
    let text = p.text_of(t);
    let mut d = Diagnostic::error(codes::UNKNOWN_KEYWORD, format!("unknown {what} `{text}`"))
        .at(p.span(t), format!("not a {what}"));
    if let Some(s) = suggest(text, known) {
        d.message = format!("unknown {what} `{text}`; did you mean `{s}`?");
        d = d.help(format!("did you mean `{s}`?"));
    } else {
        d = d.note(format!("expected one of: {}", known.join(", ")));
    }
    p.fail(d)
}

/// `(define (KIND name)`: returns the offset of the `(define` and the name.
pub(crate) fn define_header(p: &mut Parser<'_>, kind: &str) -> PResult<(u32, Name)> {
    if p.peek().kind == TokKind::Eof {
        let d = Diagnostic::error(
            codes::TRAILING,
            format!("empty input: expected `(define ({kind} ...)`"),
        )
        .at(p.span(p.peek()), "file ends here");
        return p.fail(d);
    }
    let open = p.open("`(define`")?;
    p.keyword("define")?;
    let hopen = p.open(&format!("`({kind} name)`"))?;
    let other = if kind == "domain" {
        "problem"
    } else {
        "domain"
    };
    if p.at_word(other) {
        let t = p.peek();
        let d = Diagnostic::error(
            codes::WRONG_KIND,
            format!("this is a {other} file, but a {kind} file was expected"),
        )
        .at(p.span(t), format!("`({other}` here"));
        p.fatal = true;
        return p.fail(d);
    }
    p.keyword(kind)?;
    let name = p.name(&format!("{kind} name"))?;
    p.close(hopen)?;
    Ok((open, name))
}

/// Runs `section` for every `(:keyword ...)` until the `)` of the define,
/// recovering from errors inside a section by skipping to its end. Returns
/// the end offset of the `(define ...)` form, or `None` when parsing stopped.
pub(crate) fn sections<'a>(
    p: &mut Parser<'a>,
    define_open: u32,
    mut section: impl FnMut(&mut Parser<'a>, u32, Token) -> PResult<()>,
) -> Option<u32> {
    loop {
        let t = p.peek();
        match t.kind {
            TokKind::Close => break,
            TokKind::Eof => {
                let _ = p.unterminated::<()>();
                return None;
            }
            _ => {}
        }
        let depth = p.depth();
        let result = p.open("section `(:keyword ...)`").and_then(|open| {
            let kw = p.peek();
            if kw.kind != TokKind::Word || !p.text_of(kw).starts_with(':') {
                return p.expected("section keyword such as `:requirements`");
            }
            section(p, open, kw)
        });
        if result.is_err() {
            if p.fatal {
                return None;
            }
            p.recover_to(depth);
            if p.peek() == t {
                // Nothing was consumed (a stray word): skip it.
                p.skip_element();
            }
        }
    }
    let end = p.close(define_open).ok()?;
    let t = p.peek();
    if t.kind != TokKind::Eof {
        let d = Diagnostic::error(
            codes::TRAILING,
            format!(
                "unexpected {} after the end of the `(define` form",
                p.describe(t)
            ),
        )
        .at(p.span(t), "nothing may follow the definition")
        .also(
            p.span_from(define_open, define_open + 1),
            "the definition opened here ends before",
        );
        p.push_diag(d);
        return None;
    }
    Some(end)
}

/// `(:requirements :a :b ...)` after the keyword.
pub(crate) fn requirements(p: &mut Parser<'_>, out: &mut Vec<RequirementDecl>) -> PResult<()> {
    while !p.at_close() {
        let t = p.peek();
        if t.kind != TokKind::Word || !p.text_of(t).starts_with(':') {
            let r = p.expected::<()>("requirement flag such as `:typing`");
            if t.kind == TokKind::Word {
                let text = p.text_of(t);
                if let Some(d) = p.diags.last_mut() {
                    d.help = Some(format!("requirement flags start with a colon: `:{text}`"));
                }
            }
            return r;
        }
        p.word("requirement")?;
        out.push(RequirementDecl {
            req: Requirement::from_keyword(p.text_of(t)),
            span: p.span(t),
        });
    }
    Ok(())
}

/// A "given twice" error.
pub(crate) fn duplicate<T>(p: &mut Parser<'_>, t: Token) -> PResult<T> {
    let d = Diagnostic::error(
        codes::DUPLICATE,
        format!("`{}` is given twice", p.text_of(t)),
    )
    .at(p.span(t), "second occurrence")
    .help("merge both into one");
    p.fail(d)
}

const DOMAIN_SECTIONS: [&str; 11] = [
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":constraints",
    ":action",
    ":durative-action",
    ":derived",
    ":process",
    ":event",
];

const PROBLEM_ONLY: [&str; 6] = [
    ":objects", ":init", ":goal", ":metric", ":domain", ":length",
];

/// Parses a whole domain file.
pub(crate) fn domain(p: &mut Parser<'_>) -> Option<Domain> {
    let (open, name) = define_header(p, "domain").ok()?;
    let mut d = Domain {
        name,
        requirements: Vec::new(),
        types: Vec::new(),
        constants: Vec::new(),
        predicates: Vec::new(),
        functions: Vec::new(),
        constraints: None,
        actions: Vec::new(),
        durative_actions: Vec::new(),
        derived: Vec::new(),
        processes: Vec::new(),
        events: Vec::new(),
        dialects: Vec::new(),
        span: name.span,
    };
    let mut seen: Vec<String> = Vec::new();
    let end = sections(p, open, |p, sopen, kw| {
        let key = p.text_of(kw).to_ascii_lowercase();
        let once = matches!(
            key.as_str(),
            ":requirements"
                | ":types"
                | ":constants"
                | ":predicates"
                | ":functions"
                | ":constraints"
        );
        if once && seen.contains(&key) {
            return duplicate(p, kw);
        }
        match key.as_str() {
            ":requirements" => {
                p.word("keyword")?;
                requirements(p, &mut d.requirements)?;
            }
            ":types" => {
                p.word("keyword")?;
                d.types = typed_list(p, false)?;
            }
            ":constants" => {
                p.word("keyword")?;
                d.constants = typed_list(p, false)?;
            }
            ":predicates" => {
                p.word("keyword")?;
                predicates(p, &mut d.predicates)?;
            }
            ":functions" => {
                p.word("keyword")?;
                functions(p, &mut d.functions)?;
            }
            ":constraints" => {
                p.word("keyword")?;
                d.constraints = Some(super::effect::constraint_section(p)?);
            }
            ":action" => {
                p.word("keyword")?;
                d.actions.push(action(p, sopen)?);
                return Ok(());
            }
            ":durative-action" => {
                p.word("keyword")?;
                d.durative_actions.push(durative_action(p, sopen)?);
                return Ok(());
            }
            ":derived" => {
                p.word("keyword")?;
                d.derived.push(derived(p, sopen)?);
                return Ok(());
            }
            // PDDL+ (Fox & Long 2006): a process and an event have the
            // parts of an action; `crate::check` holds them to their rules.
            ":process" => {
                p.word("keyword")?;
                d.processes.push(action(p, sopen)?);
                return Ok(());
            }
            ":event" => {
                p.word("keyword")?;
                d.events.push(action(p, sopen)?);
                return Ok(());
            }
            k if PROBLEM_ONLY.contains(&k) => {
                let e = Diagnostic::error(
                    codes::WRONG_KIND,
                    format!(
                        "`{}` belongs in a problem file, not in a domain",
                        p.text_of(kw)
                    ),
                )
                .at(p.span(kw), "problem section in a domain");
                return p.fail(e);
            }
            _ => return unknown_keyword(p, kw, "domain section", &DOMAIN_SECTIONS),
        }
        seen.push(key);
        p.close(sopen)?;
        Ok(())
    })?;
    d.span = p.span_from(open, end);
    d.dialects = std::mem::take(&mut p.dialects);
    Some(d)
}

fn predicates(p: &mut Parser<'_>, out: &mut Vec<PredicateDecl>) -> PResult<()> {
    while !p.at_close() {
        let open = p.open("predicate declaration `(name ?x - type ...)`")?;
        let name = p.name("predicate name")?;
        let params = typed_list(p, true)?;
        let end = p.close(open)?;
        out.push(PredicateDecl {
            name,
            params,
            span: p.span_from(open, end),
        });
    }
    Ok(())
}

/// `(:functions (f ?x - t) (g) - number (h ?y) - loc ...)`: a `- type` after
/// a group of declarations applies to the whole group.
fn functions(p: &mut Parser<'_>, out: &mut Vec<FunctionDecl>) -> PResult<()> {
    let mut pending = 0usize;
    while !p.at_close() {
        let attached = p.peek().kind == TokKind::Word
            && p.text_of(p.peek())
                .strip_prefix('-')
                .is_some_and(super::cursor::is_name);
        if p.at_word("-") || attached {
            let dash = p.peek();
            if attached {
                p.split_dash();
            } else {
                p.word("`-`")?;
            }
            if pending == 0 {
                let d = Diagnostic::error(codes::EXPECTED, "`-` with no function before it").at(
                    p.span(dash),
                    "a type must follow one or more function declarations",
                );
                return p.fail(d);
            }
            let ty = if p.at_word("number") {
                p.word("`number`")?;
                FunctionType::Number
            } else {
                FunctionType::Object(type_ref(p)?)
            };
            let n = out.len();
            for f in &mut out[n - pending..] {
                f.ty = ty.clone();
            }
            pending = 0;
            continue;
        }
        let open = p.open("function declaration `(name ?x - type ...)`")?;
        let name = p.name("function name")?;
        let params = typed_list(p, true)?;
        let end = p.close(open)?;
        out.push(FunctionDecl {
            name,
            params,
            ty: FunctionType::Unspecified,
            span: p.span_from(open, end),
        });
        pending += 1;
    }
    p.object_functions.clear();
    p.numeric_functions.clear();
    for f in out.iter() {
        if matches!(f.ty, FunctionType::Object(_)) {
            p.object_functions.insert(f.name.sym);
        } else {
            p.numeric_functions.insert(f.name.sym);
        }
    }
    Ok(())
}

/// `:parameters (...)` value.
fn parameters(p: &mut Parser<'_>) -> PResult<Vec<Typed>> {
    let open = p.open("parameter list `(?x - type ...)`")?;
    let params = typed_list(p, true)?;
    p.close(open)?;
    Ok(params)
}

/// Parses `:key value` pairs of an action body, calling `value` for each
/// known key; rejects unknown and repeated keys.
fn keyed_body<'a>(
    p: &mut Parser<'a>,
    known: &[&'static str],
    mut value: impl FnMut(&mut Parser<'a>, &'static str) -> PResult<()>,
) -> PResult<()> {
    let mut seen: Vec<&'static str> = Vec::new();
    while !p.at_close() {
        let t = p.peek();
        if t.kind != TokKind::Word || !p.text_of(t).starts_with(':') {
            return p.expected(&format!("one of {}", known.join(", ")));
        }
        let text = p.text_of(t).to_ascii_lowercase();
        let Some(&key) = known.iter().find(|k| **k == text) else {
            return unknown_keyword(p, t, "keyword", known);
        };
        if seen.contains(&key) {
            return duplicate(p, t);
        }
        seen.push(key);
        p.word("keyword")?;
        value(p, key)?;
    }
    Ok(())
}

fn action(p: &mut Parser<'_>, open: u32) -> PResult<Action> {
    let name = p.name("action name")?;
    let mut params = Vec::new();
    let mut precondition = None;
    let mut eff = None;
    keyed_body(p, &[":parameters", ":precondition", ":effect"], |p, key| {
        match key {
            ":parameters" => params = parameters(p)?,
            ":precondition" => precondition = Some(gd(p)?),
            _ => eff = Some(effect(p)?),
        }
        Ok(())
    })?;
    let end = p.close(open)?;
    Ok(Action {
        name,
        params,
        precondition,
        effect: eff,
        span: p.span_from(open, end),
    })
}

fn durative_action(p: &mut Parser<'_>, open: u32) -> PResult<DurativeAction> {
    let name = p.name("durative action name")?;
    let mut params = Vec::new();
    let mut dur = None;
    let mut condition = None;
    let mut eff = None;
    keyed_body(
        p,
        &[":parameters", ":duration", ":condition", ":effect"],
        |p, key| {
            match key {
                ":parameters" => params = parameters(p)?,
                ":duration" => dur = Some(duration(p)?),
                ":condition" => condition = Some(dur_gd(p)?),
                _ => eff = Some(dur_effect(p)?),
            }
            Ok(())
        },
    )?;
    let close_tok = p.peek();
    let end = p.close(open)?;
    let Some(duration) = dur else {
        let d = Diagnostic::error(
            codes::EXPECTED,
            format!("durative action `{}` has no `:duration`", name.orig),
        )
        .at(
            p.span(close_tok),
            "expected `:duration (= ?duration ...)` before this `)`",
        )
        .also(name.span, "action declared here");
        return p.fail(d);
    };
    Ok(DurativeAction {
        name,
        params,
        duration,
        condition,
        effect: eff,
        span: p.span_from(open, end),
    })
}

fn derived(p: &mut Parser<'_>, open: u32) -> PResult<DerivedPredicate> {
    let hopen = p.open("derived predicate head `(name ?x - type ...)`")?;
    let pred = p.name("predicate name")?;
    let params = typed_list(p, true)?;
    p.close(hopen)?;
    let body = gd(p)?;
    let end = p.close(open)?;
    Ok(DerivedPredicate {
        pred,
        params,
        body,
        span: p.span_from(open, end),
    })
}
