//! Checks of a plan file against its domain and problem: each step names a
//! declared action with the right number of declared objects of the right
//! types, and carries a duration exactly when the action is durative.
//!
//! Steps may be listed in any order: VAL sorts them by start time, and so
//! does the validator, so the order is not checked. Whether the plan
//! *executes* is the validator's business, not this one's.

use super::codes;
use super::env::{show_types, Env};
use super::suggest::did_you_mean;
use crate::ast::{Domain, Plan, PlanStep, Problem};
use crate::diagnostic::{Diagnostic, Diagnostics};

/// Checks `plan` against `domain` and `problem`.
pub fn check(domain: &Domain, problem: &Problem, plan: &Plan) -> Diagnostics {
    let mut scratch = Diagnostics::default();
    let mut env = Env::new(domain, &mut scratch);
    env.add_problem(domain, problem, &mut scratch);
    let mut diags = Diagnostics::default();
    if plan.steps.is_empty() {
        diags.push(
            Diagnostic::warning(codes::PLAN_EMPTY, "the plan has no steps")
                .at(plan.span, "empty plan")
                .note("an empty plan is valid only if the goal holds in the initial state"),
        );
    }
    for step in &plan.steps {
        check_step(&env, step, &mut diags);
    }
    diags
}

fn check_step(env: &Env, step: &PlanStep, diags: &mut Diagnostics) {
    if let Some(t) = step.time {
        if t < 0.0 {
            diags.push(
                Diagnostic::error(
                    codes::PLAN_NEGATIVE_TIME,
                    format!("step `{}` starts at negative time {t}", step.action),
                )
                .at(step.span, "before the plan starts at time 0")
                .help("start times are 0 or more"),
            );
        }
    }
    if let Some(d) = step.duration {
        if d < 0.0 {
            diags.push(
                Diagnostic::error(
                    codes::PLAN_NEGATIVE_DURATION,
                    format!("step `{}` has negative duration {d}", step.action),
                )
                .at(step.span, "a duration cannot be negative")
                .help("durations are 0 or more"),
            );
        }
    }
    let Some(sig) = env.actions.get(&step.action.sym) else {
        let names: Vec<&str> = env.actions.values().map(|a| a.name.as_str()).collect();
        let mut d = Diagnostic::error(
            codes::PLAN_UNKNOWN_ACTION,
            format!("unknown action `{}`", step.action),
        )
        .at(step.action.span, "the domain has no action of this name");
        d = match did_you_mean(step.action.as_str(), names) {
            Some(s) => d.help(format!("did you mean `{s}`?")),
            None => d,
        };
        diags.push(d);
        return;
    };
    if sig.durative {
        if step.duration.is_none() {
            diags.push(
                Diagnostic::error(
                    codes::PLAN_MISSING_DURATION,
                    format!("durative action `{}` has no duration", step.action),
                )
                .at(step.span, "expected `[duration]` after the step")
                .also(sig.name.span, "declared as a durative action here")
                .help(format!(
                    "write `{}: ({} ...) [d]`",
                    fmt_time(step.time),
                    step.action
                )),
            );
        }
        if step.time.is_none() {
            diags.push(
                Diagnostic::error(
                    codes::PLAN_MISSING_TIME,
                    format!("durative action `{}` has no start time", step.action),
                )
                .at(step.span, "expected `time:` before the step")
                .help("temporal plans give each step a start time, e.g. `0.000: (...)`"),
            );
        }
    } else if step.duration.is_some() {
        diags.push(
            Diagnostic::warning(
                codes::PLAN_DURATION_ON_INSTANT,
                format!("instantaneous action `{}` is given a duration", step.action),
            )
            .at(step.span, "this duration is ignored")
            .also(sig.name.span, "declared as an instantaneous action here")
            .help("remove the `[duration]`"),
        );
    }
    if sig.params.len() != step.args.len() {
        let wanted: Vec<String> = sig
            .params
            .iter()
            .map(|p| format!("?{} - {}", p.name, show_types(&p.types)))
            .collect();
        diags.push(
            Diagnostic::error(
                codes::PLAN_WRONG_ARITY,
                format!(
                    "action `{}` takes {} argument{}, but the step gives {}",
                    step.action,
                    sig.params.len(),
                    if sig.params.len() == 1 { "" } else { "s" },
                    step.args.len()
                ),
            )
            .at(step.span, "wrong number of arguments")
            .also(sig.name.span, format!("parameters: ({})", wanted.join(" ")))
            .help("give one object per parameter, in order"),
        );
    }
    for (i, (arg, param)) in step.args.iter().zip(&sig.params).enumerate() {
        match env.types.get_object(arg.sym) {
            None => {
                let names: Vec<&str> = env.types.objects().map(|o| o.name.as_str()).collect();
                let mut d = Diagnostic::error(
                    codes::PLAN_UNKNOWN_OBJECT,
                    format!("unknown object `{arg}`"),
                )
                .at(arg.span, "not a problem object nor a domain constant");
                if let Some(s) = did_you_mean(arg.as_str(), names) {
                    d = d.help(format!("did you mean `{s}`?"));
                }
                diags.push(d);
            }
            Some(o) if !env.types.object_has_type(arg.sym, &param.types) => {
                diags.push(
                    Diagnostic::error(
                        codes::PLAN_TYPE_MISMATCH,
                        format!(
                            "argument {} of `{}` has the wrong type: `{arg}` is of type `{}`, the parameter wants `{}`",
                            i + 1,
                            step.action,
                            show_types(&o.types),
                            show_types(&param.types)
                        ),
                    )
                    .at(arg.span, format!("of type `{}`", show_types(&o.types)))
                    .also(param.name.span, format!("parameter `?{}` declared here", param.name))
                    .help(format!("pass an object of type `{}`", show_types(&param.types))),
                );
            }
            Some(_) => {}
        }
    }
}

fn fmt_time(t: Option<f64>) -> String {
    match t {
        Some(t) => format!("{t:.3}"),
        None => "0.000".to_string(),
    }
}
