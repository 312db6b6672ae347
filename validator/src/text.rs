//! The text printer: VAL-compatible verdict lines (`Plan valid`,
//! `Final value: V`, `Plan failed to execute`, `Goal not satisfied`,
//! `Plan invalid`) with a precise explanation of a failure.

use crate::report::{FailureKind, PlanReport, Verdict};
use pddl::SourceMap;
use std::fmt::Write;

/// A number for messages: integers without decimals, others with up to six.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if (x - x.round()).abs() < 1e-9 && x.abs() < 1e15 {
        return format!("{}", x.round() as i64);
    }
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0');
    s.trim_end_matches('.').to_string()
}

/// A time: at least three decimals, more when needed (up to six).
pub fn time(x: f64) -> String {
    let s = format!("{x:.6}");
    let (int, frac) = s.split_once('.').unwrap_or((&s, ""));
    let mut frac = frac.trim_end_matches('0').to_string();
    while frac.len() < 3 {
        frac.push('0');
    }
    format!("{int}.{frac}")
}

/// `file:line` of a step, when the plan's source is known.
fn step_location(r: &PlanReport, number: usize, sources: Option<&SourceMap>) -> Option<String> {
    let s = r.steps.get(number.checked_sub(1)?)?;
    let map = sources?;
    let file = map.get(s.span.file)?;
    let (line, _) = file.line_col(s.span.start as usize);
    Some(format!("{}:{line}", file.name))
}

/// Renders one report. `title` names the plan (file and index).
pub fn render(r: &PlanReport, title: &str, sources: Option<&SourceMap>) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "Checking plan: {title}");
    let _ = writeln!(o, "Tolerance: {}", num(r.tolerance));
    for w in &r.warnings {
        let _ = writeln!(o, "warning: {w}");
    }
    if !r.trace.is_empty() {
        let _ = writeln!(o, "Plan Validation details");
        let _ = writeln!(o, "-----------------------");
        for h in &r.trace {
            let _ = writeln!(o, "Happening at {}", time(h.time));
            for e in &h.events {
                let _ = writeln!(o, "  {e}");
            }
            for c in &h.changes {
                let _ = writeln!(o, "    {c}");
            }
        }
    }
    match r.verdict {
        Verdict::Valid => {
            let _ = writeln!(o, "Plan executed successfully - checking goal");
            for p in &r.preferences {
                let _ = writeln!(
                    o,
                    "Preference {}: violated {} time(s)",
                    p.name,
                    num(p.violations)
                );
            }
            let _ = writeln!(o, "Plan valid");
            if let Some(v) = r.value {
                let _ = writeln!(o, "Final value: {}", num(v));
            }
        }
        Verdict::Invalid | Verdict::Error => {
            if let Some(f) = &r.failure {
                let head = match (r.verdict, f.kind) {
                    (Verdict::Error, _) => "Error occurred in validation attempt",
                    (_, FailureKind::Goal) => "Goal not satisfied",
                    (
                        _,
                        FailureKind::UnknownAction
                        | FailureKind::WrongArity
                        | FailureKind::UnknownObject
                        | FailureKind::WrongType
                        | FailureKind::MissingDuration,
                    ) => "Bad plan description",
                    _ => "Plan failed to execute",
                };
                let _ = writeln!(o, "{head}");
                match f.time {
                    Some(t) => {
                        let _ = writeln!(o, "  at {}: {}", time(t), f.message);
                    }
                    None => {
                        let _ = writeln!(o, "  {}", f.message);
                    }
                }
                for n in &f.steps {
                    if let Some(loc) = step_location(r, *n, sources) {
                        let _ = writeln!(o, "  step {n} is at {loc}");
                    }
                }
                for d in &f.details {
                    let _ = writeln!(o, "  {d}");
                }
                for a in &f.advice {
                    let _ = writeln!(o, "  advice: {a}");
                }
            }
            let _ = writeln!(o, "Plan invalid");
        }
    }
    o
}

/// VAL's summary of several plans: the valid ones ranked by value in the
/// metric's direction (minimise when there is no metric), then the failed ones.
pub fn ranking(reports: &[(String, PlanReport)], problem: &pddl::ast::Problem) -> String {
    let maximize = problem
        .metric()
        .is_some_and(|m| m.direction == pddl::ast::Optimization::Maximize);
    let mut ok: Vec<&(String, PlanReport)> = reports.iter().filter(|(_, r)| r.is_valid()).collect();
    ok.sort_by(|a, b| {
        let (x, y) = (a.1.value.unwrap_or(f64::NAN), b.1.value.unwrap_or(f64::NAN));
        if maximize {
            y.total_cmp(&x)
        } else {
            x.total_cmp(&y)
        }
    });
    let mut o = String::new();
    if !ok.is_empty() {
        let _ = writeln!(o, "Successful plans (best first):");
        for (rank, (name, r)) in ok.iter().enumerate() {
            let v = r.value.map(num).unwrap_or_else(|| "-".into());
            let _ = writeln!(o, " {}. Value: {v}  {name}", rank + 1);
        }
    }
    let failed: Vec<&(String, PlanReport)> =
        reports.iter().filter(|(_, r)| !r.is_valid()).collect();
    if !failed.is_empty() {
        let _ = writeln!(o, "Failed plans:");
        for (name, r) in failed {
            let _ = writeln!(o, " {name}: {}", r.failure_summary().unwrap_or_default());
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_times_print_readably() {
        assert_eq!(num(7.0), "7");
        assert_eq!(num(129.59), "129.59");
        assert_eq!(num(0.0005), "0.0005");
        assert_eq!(time(10.0), "10.000");
        assert_eq!(time(41.8305), "41.8305");
        assert_eq!(time(41.831 + 7.0), "48.831");
    }
}
