//! AST back to canonical PDDL. Parsing the printed text gives the same AST
//! (modulo spans): the corpus test checks this on every benchmark file.
//!
//! Layout: one section per line, one action key per line, one `:init`
//! element per line; expressions on one line. Names keep their original
//! spelling. Numbers are written in their shortest exact form.

mod display;

use display::TypedList;

use crate::ast::*;
use std::fmt::Write;

/// A whole domain file.
pub fn domain_to_string(d: &Domain) -> String {
    let mut s = String::with_capacity(4096);
    let _ = write_domain(&mut s, d);
    s
}

/// A whole problem file.
pub fn problem_to_string(p: &Problem) -> String {
    let mut s = String::with_capacity(64 * (p.init.len() + 16));
    let _ = write_problem(&mut s, p);
    s
}

/// A plan file: one step per line.
pub fn plan_to_string(p: &Plan) -> String {
    let mut s = String::with_capacity(48 * p.steps.len());
    for step in &p.steps {
        let _ = writeln!(s, "{step}");
    }
    s
}

fn requirements(s: &mut String, reqs: &[RequirementDecl]) -> std::fmt::Result {
    if reqs.is_empty() {
        return Ok(());
    }
    s.push_str("  (:requirements");
    for r in reqs {
        write!(s, " {}", r.req.keyword())?;
    }
    s.push_str(")\n");
    Ok(())
}

fn write_domain(s: &mut String, d: &Domain) -> std::fmt::Result {
    writeln!(s, "(define (domain {})", d.name)?;
    requirements(s, &d.requirements)?;
    if !d.types.is_empty() {
        writeln!(
            s,
            "  (:types {})",
            TypedList {
                items: &d.types,
                vars: false
            }
        )?;
    }
    if !d.constants.is_empty() {
        writeln!(
            s,
            "  (:constants {})",
            TypedList {
                items: &d.constants,
                vars: false
            }
        )?;
    }
    if !d.predicates.is_empty() {
        s.push_str("  (:predicates");
        for p in &d.predicates {
            write!(s, "\n    ({}", p.name)?;
            if !p.params.is_empty() {
                write!(
                    s,
                    " {}",
                    TypedList {
                        items: &p.params,
                        vars: true
                    }
                )?;
            }
            s.push(')');
        }
        s.push_str(")\n");
    }
    if !d.functions.is_empty() {
        s.push_str("  (:functions");
        let last_typed = d
            .functions
            .iter()
            .rposition(|f| !matches!(f.ty, FunctionType::Unspecified));
        for (i, f) in d.functions.iter().enumerate() {
            write!(s, "\n    ({}", f.name)?;
            if !f.params.is_empty() {
                write!(
                    s,
                    " {}",
                    TypedList {
                        items: &f.params,
                        vars: true
                    }
                )?;
            }
            s.push(')');
            match &f.ty {
                FunctionType::Number => s.push_str(" - number"),
                FunctionType::Object(t) => write!(s, " - {t}")?,
                // An untyped declaration before a typed one would take its
                // type on reading; untyped means numeric, so say so.
                FunctionType::Unspecified if last_typed.is_some_and(|l| l > i) => {
                    s.push_str(" - number")
                }
                FunctionType::Unspecified => {}
            }
        }
        s.push_str(")\n");
    }
    if let Some(c) = &d.constraints {
        writeln!(s, "  (:constraints {c})")?;
    }
    for dp in &d.derived {
        write!(s, "  (:derived ({}", dp.pred)?;
        if !dp.params.is_empty() {
            write!(
                s,
                " {}",
                TypedList {
                    items: &dp.params,
                    vars: true
                }
            )?;
        }
        writeln!(s, ")\n    {})", dp.body)?;
    }
    for a in &d.actions {
        write_action(s, "action", a)?;
    }
    for (keyword, list) in [("process", &d.processes), ("event", &d.events)] {
        for a in list {
            write_action(s, keyword, a)?;
        }
    }
    for a in &d.durative_actions {
        writeln!(s, "  (:durative-action {}", a.name)?;
        writeln!(
            s,
            "    :parameters ({})",
            TypedList {
                items: &a.params,
                vars: true
            }
        )?;
        writeln!(s, "    :duration {}", a.duration)?;
        if let Some(c) = &a.condition {
            writeln!(s, "    :condition {c}")?;
        }
        if let Some(e) = &a.effect {
            writeln!(s, "    :effect {e}")?;
        }
        s.push_str("  )\n");
    }
    s.push_str(")\n");
    Ok(())
}

/// An `(:action ...)`, or a PDDL+ `(:process ...)` / `(:event ...)`, which
/// have the same parts.
fn write_action(s: &mut String, keyword: &str, a: &Action) -> std::fmt::Result {
    writeln!(s, "  (:{keyword} {}", a.name)?;
    writeln!(
        s,
        "    :parameters ({})",
        TypedList {
            items: &a.params,
            vars: true
        }
    )?;
    if let Some(pre) = &a.precondition {
        writeln!(s, "    :precondition {pre}")?;
    }
    if let Some(e) = &a.effect {
        writeln!(s, "    :effect {e}")?;
    }
    s.push_str("  )\n");
    Ok(())
}

fn write_problem(s: &mut String, p: &Problem) -> std::fmt::Result {
    writeln!(s, "(define (problem {})", p.name)?;
    writeln!(s, "  (:domain {})", p.domain)?;
    requirements(s, &p.requirements)?;
    if !p.objects.is_empty() {
        writeln!(
            s,
            "  (:objects {})",
            TypedList {
                items: &p.objects,
                vars: false
            }
        )?;
    }
    s.push_str("  (:init");
    for e in &p.init {
        write!(s, "\n    {e}")?;
    }
    s.push_str(")\n");
    if let Some(g) = &p.goal {
        writeln!(s, "  (:goal {g})")?;
    }
    if let Some(c) = &p.constraints {
        writeln!(s, "  (:constraints {c})")?;
    }
    for m in &p.metrics {
        writeln!(s, "  {m}")?;
    }
    if let Some((serial, parallel, _)) = &p.length {
        s.push_str("  (:length");
        if let Some(n) = serial {
            write!(s, " (:serial {n})")?;
        }
        if let Some(n) = parallel {
            write!(s, " (:parallel {n})")?;
        }
        s.push_str(")\n");
    }
    s.push_str(")\n");
    Ok(())
}
