//! One-line texts for an [`Outcome`]: what a command-line front end prints
//! on stderr at the end of a run. Printers only; the logic is in `mod.rs`.

use super::{Options, Outcome, Phase, Status};
use crate::search::{CriterionKind, LimitHit, Stop};

/// What ended the run, one line (`unsolvable: ...`, `no plan within the
/// time limit (10 s)`, `; 3 plans (improving the metric); stopped: ...`).
/// Input errors are rendered from [`Outcome::diagnostics`] instead.
pub fn summary(out: &Outcome, opts: &Options) -> String {
    let at = out
        .location
        .as_ref()
        .map(|l| format!("{l}: "))
        .unwrap_or_default();
    match &out.status {
        Status::Solved { .. } => stop_line(out, opts),
        Status::Unsolvable { reason } => format!("unsolvable: {reason}"),
        Status::Exhausted => "no plan: the search space was exhausted, but duplicate pruning ignores temporal constraints, so this is not a proof of unsolvability".to_string(),
        Status::Limit { limit, phase, detail } => {
            let which = limit_text(*limit, opts);
            match phase {
                Phase::Ground if !detail.is_empty() => format!("no plan within the limits: {detail}"),
                _ if *limit == LimitHit::Interrupted => "no plan: interrupted before the first plan".to_string(),
                _ => format!("no plan within the {which}"),
            }
        }
        Status::InputError => "error: the input did not load (diagnostics above)".to_string(),
        Status::Invalid { message } => format!("{at}error: {message}"),
        Status::Unsupported { feature } => format!("{at}error: {feature}"),
    }
}

fn limit_text(limit: LimitHit, opts: &Options) -> String {
    match limit {
        LimitHit::Time => match opts.time_limit {
            Some(t) => format!("time limit ({} s)", t.as_secs_f64()),
            None => "time limit".to_string(),
        },
        LimitHit::Memory => match opts.memory_bytes {
            Some(b) => format!("memory limit ({} MB)", b >> 20),
            None => "memory limit".to_string(),
        },
        LimitHit::Interrupted => "interruption (signal or caller)".to_string(),
    }
}

/// For a solved run: how many plans, and why the improvement stopped.
pub fn stop_line(out: &Outcome, opts: &Options) -> String {
    let n = out.plans.len();
    let what = match out.criterion {
        Some(CriterionKind::Metric) => "metric",
        _ => "makespan (no :metric)",
    };
    let stop = match &out.status {
        Status::Solved { stop } => *stop,
        _ => None,
    };
    let why = match stop {
        Some(Stop::First) | None => "--first".to_string(),
        Some(Stop::Optimal) => format!(
            "no better plan exists: the bounded search space was exhausted, so plan {n} is optimal for the {what} among the plans this search builds"
        ),
        Some(Stop::Exhausted) => "the bounded search space was exhausted; duplicate pruning ignores temporal constraints, so a better plan may still exist".to_string(),
        Some(Stop::Limit(hit)) => limit_text(hit, opts),
        Some(Stop::Unmeasurable) => "the plan's metric is undefined, so no plan can be compared with it".to_string(),
    };
    format!(
        "; {n} plan{} (improving the {what}); stopped: {why}",
        if n == 1 { "" } else { "s" }
    )
}
