//! Effects, durative conditions and effects, duration constraints, and
//! PDDL 3 constraints.

use super::codes;
use super::cursor::{PResult, Parser};
use super::expr::{atom, atom_rest, comp_op, fluent_term, gd, num_expr, term, typed_list};
use super::lexer::TokKind;
use crate::ast::*;
use crate::diagnostic::Diagnostic;

fn assign_op(lower: &str) -> Option<AssignOp> {
    match lower {
        "assign" => Some(AssignOp::Assign),
        "increase" => Some(AssignOp::Increase),
        "decrease" => Some(AssignOp::Decrease),
        "scale-up" => Some(AssignOp::ScaleUp),
        "scale-down" => Some(AssignOp::ScaleDown),
        _ => None,
    }
}

/// `(forall (?x - t ...) ...)`: the variable list.
fn quantified_vars(p: &mut Parser<'_>) -> PResult<Vec<Typed>> {
    let vopen = p.open("variable list `(?x - type ...)`")?;
    let vars = typed_list(p, true)?;
    p.close(vopen)?;
    Ok(vars)
}

/// An effect (of an action, or inside `at start` / `at end`).
pub(crate) fn effect(p: &mut Parser<'_>) -> PResult<Effect> {
    let open = p.open("effect `(...)`")?;
    if p.at_close() {
        let end = p.close(open)?;
        return Ok(Effect {
            kind: EffectKind::And(Vec::new()),
            span: p.span_from(open, end),
        });
    }
    let Some(lower) = p.head_lower() else {
        return p.expected("effect keyword or predicate name");
    };
    let kind = match lower.as_str() {
        "and" => {
            p.word("`and`")?;
            let mut parts = Vec::new();
            while !p.at_close() {
                parts.push(effect(p)?);
            }
            EffectKind::And(parts)
        }
        "forall" => {
            p.word("`forall`")?;
            let vars = quantified_vars(p)?;
            EffectKind::Forall(vars, Box::new(effect(p)?))
        }
        "when" => {
            p.word("`when`")?;
            let cond = gd(p)?;
            EffectKind::When(cond, Box::new(effect(p)?))
        }
        "not" => {
            p.word("`not`")?;
            EffectKind::Del(atom(p)?)
        }
        _ => match assign_op(lower.as_str()) {
            Some(op) => {
                p.word("assignment operator")?;
                assignment(p, op)?
            }
            None => {
                let a = atom_rest(p, open)?;
                let span = a.span;
                return Ok(Effect {
                    kind: EffectKind::Add(a),
                    span,
                });
            }
        },
    };
    let end = p.close(open)?;
    Ok(Effect {
        kind,
        span: p.span_from(open, end),
    })
}

/// `(op target value)` after `op`. `assign` of a declared object fluent, of
/// a `?variable` or of `undefined` is an object assignment.
fn assignment(p: &mut Parser<'_>, op: AssignOp) -> PResult<EffectKind> {
    let target = fluent_term(p)?;
    if op == AssignOp::Assign {
        let t = p.peek();
        let text = p.text_of(t);
        let object_target = p.object_functions.contains(&target.func.sym);
        if t.kind == TokKind::Word && text.eq_ignore_ascii_case("undefined") {
            p.word("`undefined`")?;
            return Ok(EffectKind::AssignObject(target, None));
        }
        let var_value = p.at_var() && !p.at_duration();
        if object_target || var_value {
            return Ok(EffectKind::AssignObject(target, Some(term(p)?)));
        }
    }
    Ok(EffectKind::Assign(op, target, num_expr(p)?))
}

/// `start` / `end` after `at`.
fn time_spec(p: &mut Parser<'_>) -> PResult<TimeSpec> {
    if p.at_word("start") {
        p.word("`start`")?;
        Ok(TimeSpec::Start)
    } else if p.at_word("end") {
        p.word("`end`")?;
        Ok(TimeSpec::End)
    } else {
        p.expected("`start` or `end`")
    }
}

/// The condition of a durative action.
pub(crate) fn dur_gd(p: &mut Parser<'_>) -> PResult<DurGd> {
    let open = p.open("durative condition `(...)`")?;
    if p.at_close() {
        let end = p.close(open)?;
        return Ok(DurGd {
            kind: DurGdKind::And(Vec::new()),
            span: p.span_from(open, end),
        });
    }
    let Some(lower) = p.head_lower() else {
        return p.expected("`and`, `at start`, `at end` or `over all`");
    };
    let kind = match lower.as_str() {
        "and" => {
            p.word("`and`")?;
            let mut parts = Vec::new();
            while !p.at_close() {
                parts.push(dur_gd(p)?);
            }
            DurGdKind::And(parts)
        }
        "at" => {
            p.word("`at`")?;
            let spec = time_spec(p)?;
            DurGdKind::At(spec, gd(p)?)
        }
        "over" => {
            p.word("`over`")?;
            p.keyword("all")?;
            DurGdKind::OverAll(gd(p)?)
        }
        "forall" => {
            p.word("`forall`")?;
            let vars = quantified_vars(p)?;
            DurGdKind::Forall(vars, Box::new(dur_gd(p)?))
        }
        "preference" => {
            p.word("`preference`")?;
            let name = if p.peek().kind == TokKind::Word {
                Some(p.name("preference name")?)
            } else {
                None
            };
            DurGdKind::Preference(name, Box::new(dur_gd(p)?))
        }
        _ => return timed_expected(p, "condition"),
    };
    let end = p.close(open)?;
    Ok(DurGd {
        kind,
        span: p.span_from(open, end),
    })
}

fn timed_expected<T>(p: &mut Parser<'_>, what: &str) -> PResult<T> {
    let t = p.peek();
    let d = Diagnostic::error(
        codes::EXPECTED,
        format!(
            "a durative {what} must be timed: expected `at start`, `at end`{}, found {}",
            if what == "condition" {
                " or `over all`"
            } else {
                ""
            },
            p.describe(t)
        ),
    )
    .at(p.span(t), "untimed")
    .help("wrap it in `(at start ...)` or `(at end ...)`");
    p.fail(d)
}

/// The effect of a durative action.
pub(crate) fn dur_effect(p: &mut Parser<'_>) -> PResult<DurEffect> {
    let open = p.open("durative effect `(...)`")?;
    if p.at_close() {
        let end = p.close(open)?;
        return Ok(DurEffect {
            kind: DurEffectKind::And(Vec::new()),
            span: p.span_from(open, end),
        });
    }
    let Some(lower) = p.head_lower() else {
        return p.expected("`and`, `at start`, `at end` or a continuous effect");
    };
    let kind = match lower.as_str() {
        "and" => {
            p.word("`and`")?;
            let mut parts = Vec::new();
            while !p.at_close() {
                parts.push(dur_effect(p)?);
            }
            DurEffectKind::And(parts)
        }
        "at" => {
            p.word("`at`")?;
            let spec = time_spec(p)?;
            DurEffectKind::At(spec, effect(p)?)
        }
        "forall" => {
            p.word("`forall`")?;
            let vars = quantified_vars(p)?;
            DurEffectKind::Forall(vars, Box::new(dur_effect(p)?))
        }
        "when" => {
            p.word("`when`")?;
            let cond = dur_gd(p)?;
            DurEffectKind::When(cond, Box::new(dur_effect(p)?))
        }
        _ => match assign_op(lower.as_str()) {
            Some(op) => {
                p.word("assignment operator")?;
                let target = fluent_term(p)?;
                DurEffectKind::Continuous(op, target, num_expr(p)?)
            }
            None => return timed_expected(p, "effect"),
        },
    };
    let end = p.close(open)?;
    Ok(DurEffect {
        kind,
        span: p.span_from(open, end),
    })
}

/// The `:duration` constraint of a durative action.
pub(crate) fn duration(p: &mut Parser<'_>) -> PResult<DurationConstraint> {
    let open = p.open("duration constraint `(= ?duration ...)`")?;
    if p.at_close() {
        let end = p.close(open)?;
        return Ok(DurationConstraint {
            kind: DurationKind::None,
            span: p.span_from(open, end),
        });
    }
    let Some(lower) = p.head_lower() else {
        return p.expected("`(= ?duration ...)`");
    };
    let lower = lower.as_str();
    let kind = if lower == "and" {
        p.word("`and`")?;
        let mut parts = Vec::new();
        while !p.at_close() {
            parts.push(duration(p)?);
        }
        DurationKind::And(parts)
    } else if lower == "at" {
        p.word("`at`")?;
        let spec = time_spec(p)?;
        DurationKind::At(spec, Box::new(duration(p)?))
    } else if let Some(op) = comp_op(lower) {
        p.word("comparison")?;
        if !p.at_duration() {
            return p.expected("`?duration`");
        }
        p.var("`?duration`")?;
        DurationKind::Simple(op, num_expr(p)?)
    } else {
        return p.expected("`=`, `<=`, `>=`, `and` or `at` in a duration constraint");
    };
    let end = p.close(open)?;
    Ok(DurationConstraint {
        kind,
        span: p.span_from(open, end),
    })
}

/// A PDDL 3 constraint.
/// The body of a `(:constraints ...)` section after the keyword, up to
/// (not including) its `)`: one constraint, or several, as Unified
/// Planning's `PDDLWriter` and other writers emit, read as their
/// conjunction and recorded as a [`DialectKind::ConstraintList`].
pub(crate) fn constraint_section(p: &mut Parser<'_>) -> PResult<Con> {
    let first = con(p)?;
    if p.at_close() {
        return Ok(first);
    }
    let start = first.span.start;
    let mut parts = vec![first];
    while !p.at_close() {
        parts.push(con(p)?);
    }
    let end = parts.last().map_or(start, |c| c.span.end);
    let span = crate::span::Span {
        start,
        end,
        ..parts[0].span
    };
    p.dialects.push(Dialect {
        kind: DialectKind::ConstraintList,
        span,
    });
    Ok(Con {
        kind: ConKind::And(parts),
        span,
    })
}

pub(crate) fn con(p: &mut Parser<'_>) -> PResult<Con> {
    let open = p.open("constraint `(...)`")?;
    if p.at_close() {
        let end = p.close(open)?;
        return Ok(Con {
            kind: ConKind::And(Vec::new()),
            span: p.span_from(open, end),
        });
    }
    let Some(lower) = p.head_lower() else {
        return p.expected("constraint operator");
    };
    let head = p.peek();
    let kind = match lower.as_str() {
        "and" => {
            p.word("`and`")?;
            let mut parts = Vec::new();
            while !p.at_close() {
                parts.push(con(p)?);
            }
            ConKind::And(parts)
        }
        "forall" => {
            p.word("`forall`")?;
            let vars = quantified_vars(p)?;
            ConKind::Forall(vars, Box::new(con(p)?))
        }
        "preference" => {
            p.word("`preference`")?;
            let name = if p.peek().kind == TokKind::Word {
                Some(p.name("preference name")?)
            } else {
                None
            };
            ConKind::Preference(name, Box::new(con(p)?))
        }
        "at" => {
            p.word("`at`")?;
            p.keyword("end")?;
            ConKind::AtEnd(gd(p)?)
        }
        "always" => {
            p.word("`always`")?;
            ConKind::Always(gd(p)?)
        }
        "sometime" => {
            p.word("`sometime`")?;
            ConKind::Sometime(gd(p)?)
        }
        "within" => {
            p.word("`within`")?;
            let (t, _) = p.number("deadline (number)")?;
            ConKind::Within(t, gd(p)?)
        }
        "at-most-once" => {
            p.word("`at-most-once`")?;
            ConKind::AtMostOnce(gd(p)?)
        }
        "sometime-after" | "sometime-before" => {
            p.word("operator")?;
            let a = gd(p)?;
            let b = gd(p)?;
            if lower.as_str() == "sometime-after" {
                ConKind::SometimeAfter(a, b)
            } else {
                ConKind::SometimeBefore(a, b)
            }
        }
        "always-within" => {
            p.word("`always-within`")?;
            let (t, _) = p.number("deadline (number)")?;
            let a = gd(p)?;
            let b = gd(p)?;
            ConKind::AlwaysWithin(t, a, b)
        }
        "hold-during" => {
            p.word("`hold-during`")?;
            let (a, _) = p.number("start time (number)")?;
            let (b, _) = p.number("end time (number)")?;
            ConKind::HoldDuring(a, b, gd(p)?)
        }
        "hold-after" => {
            p.word("`hold-after`")?;
            let (t, _) = p.number("time (number)")?;
            ConKind::HoldAfter(t, gd(p)?)
        }
        _ => {
            let d = Diagnostic::error(
                codes::UNKNOWN_KEYWORD,
                format!("unknown constraint operator `{}`", p.text_of(head)),
            )
            .at(p.span(head), "not a PDDL 3 modal operator")
            .note("expected one of: and, forall, preference, at end, always, sometime, within, at-most-once, sometime-after, sometime-before, always-within, hold-during, hold-after");
            return p.fail(d);
        }
    };
    let end = p.close(open)?;
    Ok(Con {
        kind,
        span: p.span_from(open, end),
    })
}
