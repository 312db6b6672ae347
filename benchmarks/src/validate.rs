//! Validating a plan file with the `validator` library.

use std::path::Path;

/// The validator's verdict on one plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    pub valid: bool,
    /// The validator's value of the metric (valid plans).
    pub value: Option<f64>,
    /// Why the plan is not valid (or could not be judged).
    pub reason: Option<String>,
    /// The problem's metric direction: `Some(true)` to maximise,
    /// `Some(false)` to minimise, `None` without `:metric` (the value is
    /// then the number of steps, as VAL reports it).
    pub maximize: Option<bool>,
}

/// Loads domain, problem and plan, and validates the first plan of the file.
pub fn validate_plan_file(domain: &Path, problem: &Path, plan: &Path) -> Validation {
    let loaded = match pddl::load::load(domain, Some(problem), &[plan.to_path_buf()]) {
        Ok(l) => l,
        Err(e) => {
            let first = e
                .diagnostics
                .iter()
                .find(|d| d.is_error())
                .map(|d| d.message.clone());
            return invalid(format!("input error: {}", first.unwrap_or_default()));
        }
    };
    let (Some(problem), Some(plan)) = (
        loaded.problem.as_ref(),
        loaded.plans.first().and_then(|(_, ps)| ps.first()),
    ) else {
        return invalid("no plan in the file".into());
    };
    let maximize = problem
        .metric()
        .map(|m| m.direction == pddl::ast::Optimization::Maximize);
    match validator::validate_plan(
        &loaded.domain,
        problem,
        plan,
        &validator::Options::default(),
    ) {
        Ok(r) if r.is_valid() => Validation {
            valid: true,
            value: r.value(),
            reason: None,
            maximize,
        },
        Ok(r) => invalid(
            r.failure
                .map(|f| format!("{f:?}"))
                .unwrap_or_else(|| "invalid".into()),
        ),
        Err(e) => invalid(format!("validator error: {e}")),
    }
}

fn invalid(reason: String) -> Validation {
    Validation {
        valid: false,
        value: None,
        reason: Some(reason),
        maximize: None,
    }
}
