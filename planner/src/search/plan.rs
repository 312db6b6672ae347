//! The plan a search returns, and its printers (IPC text, JSON).

use super::eval::eval_expr;
use super::state::{trace_iter, State, StepKind};
use crate::schedule::{format_ticks, to_units, Ticks};
use crate::task::{ActionId, Task};
use serde::Serialize;
use std::fmt::Write as _;

/// One action of a plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanStep {
    #[serde(skip)]
    pub action: ActionId,
    /// `(schema args...)`.
    pub name: String,
    /// Start time in ticks (0.001).
    pub start: Ticks,
    /// Duration in ticks; `None` for an instantaneous action.
    pub duration: Option<Ticks>,
}

/// A timed plan with its makespan and metric value.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    pub steps: Vec<PlanStep>,
    /// Latest end time of any step, in ticks.
    pub makespan: Ticks,
    /// The problem's metric evaluated in the final state (`total-time` is
    /// the makespan); `None` without a metric or when it reads an undefined value.
    pub metric: Option<f64>,
}

impl Plan {
    /// The plan of a goal state's trace, scheduled at the earliest times;
    /// the metric is read in `metric_values`.
    pub fn from_state(task: &Task, s: &State, metric_values: &[Option<f64>]) -> Plan {
        let est = s.times();
        let at = |node: u32| est.get(node as usize).copied().unwrap_or(0);
        let mut ends = rustc_hash::FxHashMap::default();
        for node in trace_iter(&s.trace) {
            if let StepKind::End { start_node, .. } = node.kind {
                ends.insert(start_node, node.node);
            }
        }
        let mut steps: Vec<(Ticks, u32, PlanStep)> = Vec::new();
        for node in trace_iter(&s.trace) {
            let (action, duration) = match node.kind {
                StepKind::Instant(a) => (a, None),
                StepKind::Start(a) => {
                    let end = ends
                        .get(&node.node)
                        .copied()
                        .map(at)
                        .unwrap_or(at(node.node));
                    (a, Some(end - at(node.node)))
                }
                _ => continue,
            };
            let name = task
                .actions
                .get(action.index())
                .map(|a| a.display_name())
                .unwrap_or_default();
            let start = at(node.node);
            steps.push((
                start,
                node.node,
                PlanStep {
                    action,
                    name,
                    start,
                    duration,
                },
            ));
        }
        steps.sort_by_key(|(t, n, _)| (*t, *n));
        let steps: Vec<PlanStep> = steps.into_iter().map(|(_, _, s)| s).collect();
        let makespan = steps
            .iter()
            .map(|s| s.start + s.duration.unwrap_or(0))
            .max()
            .unwrap_or(0);
        // `total-time` is the makespan; for domains without durative
        // actions VAL (and our validator) read it as the number of steps.
        let total_time = if task.actions.iter().any(|a| a.durative) {
            to_units(makespan)
        } else {
            steps.len() as f64
        };
        let metric = task.metric.as_ref().and_then(|m| {
            let v = eval_expr(&m.expr, metric_values, 0.0)?;
            Some(v + m.total_time * total_time + soft_penalty(task, s))
        });
        Plan {
            steps,
            makespan,
            metric,
        }
    }
}

/// What the soft goals (compiled preferences) false in the final state `s`
/// add to the metric expression.
pub fn soft_penalty(task: &Task, s: &State) -> f64 {
    let view = super::eval::View {
        facts: &s.facts,
        values: &s.values,
        duration: 0.0,
    };
    let by_state: f64 = task
        .soft_goals
        .iter()
        .filter(|g| !view.formula(&g.holds))
        .map(|g| g.weight)
        .sum();
    by_state + crate::constraints::trajectory::penalty(task, s)
}

/// Formats a metric value compactly (at most 6 decimals, no trailing zeros).
pub fn format_metric(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// The plan in IPC/VAL format: `0.000: (fly a b)  [12.000]`, preceded by
/// `; metric = V` (when the problem has a metric) and `; makespan = M`.
pub fn print_ipc(plan: &Plan) -> String {
    let mut out = String::new();
    if let Some(m) = plan.metric {
        let _ = writeln!(out, "; metric = {}", format_metric(m));
    }
    let _ = writeln!(out, "; makespan = {}", format_ticks(plan.makespan));
    for s in &plan.steps {
        match s.duration {
            Some(d) => {
                let _ = writeln!(
                    out,
                    "{}: {}  [{}]",
                    format_ticks(s.start),
                    s.name,
                    format_ticks(d)
                );
            }
            None => {
                let _ = writeln!(out, "{}: {}", format_ticks(s.start), s.name);
            }
        }
    }
    out
}

/// Plan number `number` of an anytime run, found `elapsed` after the search
/// started, in the multi-plan format the plan parser reads
/// (docs/formats.md): the header lines `; plan N`, `; metric = V` (or, for a
/// problem without `:metric`, a line saying plans improve by makespan),
/// `; makespan = M`, `; time T s`, then the steps.
pub fn print_numbered(
    plan: &Plan,
    number: usize,
    elapsed: std::time::Duration,
    criterion: super::CriterionKind,
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "; plan {number}");
    if plan.metric.is_none() && criterion == super::CriterionKind::Makespan {
        let _ = writeln!(out, "; no :metric: plans improve by makespan");
    }
    let _ = writeln!(out, "; time {:.3} s", elapsed.as_secs_f64());
    out.push_str(&print_ipc(plan));
    out
}

/// The plan as a JSON value (times in PDDL units).
pub fn plan_json(plan: &Plan) -> serde_json::Value {
    serde_json::json!({
        "makespan": to_units(plan.makespan),
        "metric": plan.metric,
        "steps": plan.steps.iter().map(|s| serde_json::json!({
            "time": to_units(s.start),
            "action": s.name,
            "duration": s.duration.map(to_units),
        })).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ipc_lines() {
        let plan = Plan {
            steps: vec![
                PlanStep {
                    action: ActionId(0),
                    name: "(fly origin s1s)".into(),
                    start: 0,
                    duration: Some(12_000),
                },
                PlanStep {
                    action: ActionId(1),
                    name: "(photo s1s)".into(),
                    start: 12_001,
                    duration: None,
                },
            ],
            makespan: 12_001,
            metric: Some(0.5),
        };
        assert_eq!(
            print_ipc(&plan),
            "; metric = 0.5\n; makespan = 12.001\n0.000: (fly origin s1s)  [12.000]\n12.001: (photo s1s)\n"
        );
        assert_eq!(format_metric(-0.0000001), "0");
        let numbered = print_numbered(
            &plan,
            2,
            std::time::Duration::from_millis(1500),
            crate::search::CriterionKind::Metric,
        );
        assert!(numbered.starts_with("; plan 2\n; time 1.500 s\n; metric = 0.5\n"));
        let lines: Vec<&str> = numbered.lines().collect();
        assert!(
            pddl::parse::plan::is_plan_header(lines[0])
                && pddl::parse::plan::is_plan_header(lines[1])
        );
        assert_eq!(format_metric(3.0), "3");
    }
}
