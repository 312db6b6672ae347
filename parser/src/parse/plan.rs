//! Plan files (IPC / VAL format).
//!
//! One step per line: `0.000: (fly origin s1s)  [12.000]`. The start time
//! (`time:`) is optional (sequential plans write `(a b c)`), the duration
//! `[d]` is optional (instantaneous actions, sequential plans). Comments run
//! from `;` to the end of the line; blank lines are ignored. Anything else on
//! a line is an error (`E0111`) with its line and column.
//!
//! # Several plans in one file
//! VAL reads one plan per file; OPTIC and POPF print every improved plan to
//! the same stream, each introduced by a block of `;` comment lines such as
//! `; Plan found with metric 12.3`, `; Time 0.04`, or `;;;; Solution Found`.
//! The rule used here: a **header comment** is a comment line whose text
//! (after the `;`s and spaces, case-insensitive) starts with `plan found`,
//! `solution found`, `time `, `optic plan` or `plan ` followed by a digit or
//! `#`. A header comment that comes after at least one step of the current
//! plan closes that plan and starts the next one; consecutive header lines
//! (the usual multi-line header block) therefore belong to one plan. Other
//! comments (`; metric = 5`, `; mutant of ...`) never separate plans.
//! A file with no step at all holds one empty plan.

use super::codes;
use super::cursor::is_name;
use super::lexer::{parse_number, Lexer, TokKind, Token};
use super::MAX_ERRORS;
use crate::ast::{Name, Plan, PlanStep};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::span::{FileId, Span};

/// True for the comment lines that introduce a new plan (see the module docs).
pub fn is_plan_header(line: &str) -> bool {
    let body = line.trim_start().trim_start_matches(';').trim_start();
    let lower = body.to_ascii_lowercase();
    if lower.starts_with("plan found")
        || lower.starts_with("solution found")
        || lower.starts_with("time ")
        || lower.starts_with("optic plan")
    {
        return true;
    }
    lower
        .strip_prefix("plan ")
        .and_then(|r| r.trim_start().chars().next())
        .is_some_and(|c| c.is_ascii_digit() || c == '#')
}

/// Parses a plan file that may hold several plans.
pub fn parse_plans(text: &str, file: FileId) -> Result<Vec<Plan>, Diagnostics> {
    let mut plans: Vec<Plan> = Vec::new();
    let mut current = Plan::default();
    let mut diags = Vec::new();
    let mut offset = 0usize;
    for raw in text.split_inclusive('\n') {
        let line_start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let trimmed = line.trim_start();
        if trimmed.starts_with(';') {
            if is_plan_header(trimmed) && !current.steps.is_empty() {
                plans.push(std::mem::take(&mut current));
            }
            continue;
        }
        match step(line, line_start, file) {
            Ok(Some(s)) => {
                current.span = if current.steps.is_empty() {
                    s.span
                } else {
                    current.span.to(s.span)
                };
                current.steps.push(s);
            }
            Ok(None) => {}
            Err(d) => {
                if diags.len() < MAX_ERRORS {
                    diags.push(d);
                }
            }
        }
    }
    if !diags.is_empty() {
        return Err(Diagnostics(diags));
    }
    if !current.steps.is_empty() || plans.is_empty() {
        if current.steps.is_empty() {
            current.span = Span::new(file, 0, 0);
        }
        plans.push(current);
    }
    Ok(plans)
}

/// One line: `None` when it holds no step (blank or comment only).
fn step(line: &str, base: usize, file: FileId) -> Result<Option<PlanStep>, Diagnostic> {
    let mut lex = Lexer::new(line);
    let mut toks: Vec<Token> = Vec::new();
    loop {
        let t = lex.next_token();
        if t.kind == TokKind::Eof {
            break;
        }
        toks.push(t);
    }
    if toks.is_empty() {
        return Ok(None);
    }
    let text = |t: &Token| line.get(t.start as usize..t.end as usize).unwrap_or("");
    let span = |t: &Token| Span::new(file, base + t.start as usize, base + t.end as usize);
    let err = |t: &Token, what: &str| {
        let found = match t.kind {
            TokKind::Open => "`(`".to_string(),
            TokKind::Close => "`)`".to_string(),
            TokKind::Bad => format!("character `{}`", text(t).escape_debug()),
            _ => format!("`{}`", text(t)),
        };
        Diagnostic::error(
            codes::PLAN_LINE,
            format!("expected {what}, found {found}"),
        )
        .at(span(t), format!("expected {what}"))
        .note(
            "a plan step reads `time: (action arg ...) [duration]`; time and duration are optional",
        )
    };
    let mut i = 0;
    let mut time = None;
    let first = toks[0];
    if first.kind == TokKind::Word {
        let w = text(&first);
        let (num, colon_attached) = match w.strip_suffix(':') {
            Some(n) => (n, true),
            None => (w, false),
        };
        let Some(v) = parse_number(num) else {
            return Err(err(&first, "a start time `0.000:` or `(`"));
        };
        time = Some(v);
        i = 1;
        if !colon_attached {
            match toks.get(1) {
                Some(t) if text(t) == ":" => i = 2,
                Some(t) => return Err(err(t, "`:` after the start time")),
                None => return Err(err(&first, "a step after the start time")),
            }
        }
    }
    let Some(open) = toks.get(i).copied() else {
        let last = toks[toks.len() - 1];
        return Err(err(&last, "`(action ...)` after the start time"));
    };
    if open.kind != TokKind::Open {
        return Err(err(&open, "`(`"));
    }
    i += 1;
    let action = match toks.get(i) {
        Some(t) if t.kind == TokKind::Word && is_name(text(t)) => Name::new(text(t), span(t)),
        Some(t) => return Err(err(t, "an action name")),
        None => return Err(err(&open, "an action name after `(`")),
    };
    i += 1;
    let mut args = Vec::new();
    let close = loop {
        match toks.get(i) {
            Some(t) if t.kind == TokKind::Close => break *t,
            Some(t) if t.kind == TokKind::Word && is_name(text(t)) => {
                args.push(Name::new(text(t), span(t)));
                i += 1;
            }
            Some(t) => return Err(err(t, "an object name or `)`")),
            None => {
                let last = toks[toks.len() - 1];
                return Err(err(&last, "`)` to close the step"));
            }
        }
    };
    i += 1;
    let mut end = close;
    let mut duration = None;
    if let Some(t) = toks.get(i) {
        // `[d]`, possibly written with spaces: `[ d ]`.
        let rest = &toks[i..];
        let joined: String = rest.iter().map(text).collect();
        let bad = rest.iter().find(|t| t.kind != TokKind::Word);
        let inner = joined.strip_prefix('[').and_then(|s| s.strip_suffix(']'));
        match (bad, inner.and_then(parse_number)) {
            (None, Some(d)) => {
                duration = Some(d);
                end = rest[rest.len() - 1];
            }
            (Some(b), _) => return Err(err(b, "a duration `[d]` or the end of the line")),
            (None, None) => return Err(err(t, "a duration `[d]` or the end of the line")),
        }
    }
    Ok(Some(PlanStep {
        time,
        action,
        args,
        duration,
        span: Span::new(file, base + first.start as usize, base + end.end as usize),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plans(text: &str) -> Vec<Plan> {
        parse_plans(text, FileId(0)).unwrap()
    }

    #[test]
    fn temporal_and_sequential_steps() {
        let ps = plans(
            "; c\n0.000: (fly origin s1s)  [12.000]\n\n1.5 : (Op A)\n(move a b) ; x\n2:(x)[ 3 ]\n",
        );
        assert_eq!(ps.len(), 1);
        let s = &ps[0].steps;
        assert_eq!(s.len(), 4);
        assert_eq!((s[0].time, s[0].duration), (Some(0.0), Some(12.0)));
        assert_eq!(s[0].action.as_str(), "fly");
        assert_eq!(s[1].action.orig.as_str(), "Op");
        assert_eq!(s[1].args[0].as_str(), "a");
        assert_eq!((s[2].time, s[2].duration), (None, None));
        assert_eq!((s[3].time, s[3].duration), (Some(2.0), Some(3.0)));
    }

    #[test]
    fn optic_output_splits_into_plans() {
        let text = "; Plan found with metric 3\n; Time 0.01\n0.000: (a)  [1.000]\n\
                    ; Plan found with metric 2\n; States evaluated: 4\n; Time 0.02\n0.000: (b)  [1.000]\n\
                    ;;;; Solution Found\n; Time 0.03\n0.000: (b)  [1.000]\n";
        let ps = plans(text);
        assert_eq!(ps.len(), 3);
        assert_eq!(ps[1].steps[0].action.as_str(), "b");
    }

    #[test]
    fn empty_file_is_one_empty_plan() {
        let ps = plans("; nothing\n\n");
        assert_eq!(ps.len(), 1);
        assert!(ps[0].steps.is_empty());
    }

    #[test]
    fn garbage_line_reports_line_and_column() {
        let e = parse_plans("0.0: (a) [1]\n  hello world\n", FileId(0)).unwrap_err();
        assert_eq!(e.0.len(), 1);
        assert_eq!(e.0[0].code, codes::PLAN_LINE);
        let span = e.0[0].primary_span().expect("a primary label");
        let file = crate::span::SourceFile::new("p", "0.0: (a) [1]\n  hello world\n");
        assert_eq!(file.line_col(span.start as usize), (2, 3));
        for bad in [
            "0.0 (a)",
            "(a",
            "(a) [x]",
            "(a) 3",
            "(? b)",
            "0.0: (a b) [1] junk",
            "(a \"b\")",
        ] {
            assert!(parse_plans(bad, FileId(0)).is_err(), "{bad}");
        }
    }
}
