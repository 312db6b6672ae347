//! Planning a belief in-process with a time budget (`planner::pipeline` on
//! the mission's ASTs), and the gate between the planner and the
//! dispatcher: the best plan found is printed, read back through the `pddl`
//! plan types the validator uses, and validated; only a plan the validator
//! accepts is handed on.

use crate::observer::Belief;
use planner::cancel::CancelToken;
use planner::pipeline::{self, Input, Options};
use planner::search::print_ipc;
use std::time::{Duration, Instant};

/// How long and how hard to plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Wall-clock seconds for grounding and search together.
    pub seconds: f64,
    /// Stop at the first plan (deterministic whatever the machine's load).
    pub first_only: bool,
    /// Stop after this many plans (each better than the one before): with a
    /// time budget that does not bind, deterministic too.
    pub max_plans: Option<usize>,
}

/// A plan ready for dispatch.
#[derive(Clone, Debug, PartialEq)]
pub struct ApprovedPlan {
    pub plan: pddl::ast::Plan,
    pub text: String,
    /// The metric value the validator computed.
    pub value: Option<f64>,
}

/// What planning produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Planned {
    /// The best plan, when one was found and the validator accepted it.
    pub approved: Option<ApprovedPlan>,
    /// Plans found (each better than the one before).
    pub improvements: usize,
    /// Why no plan is approved: none found, or the validator's reason.
    pub refusal: Option<String>,
    pub seconds: f64,
}

/// Plans for `belief` within `budget`.
pub fn plan(belief: &Belief, budget: Budget) -> Planned {
    let t0 = Instant::now();
    let cancel = CancelToken::new();
    let opts = Options {
        time_limit: Some(Duration::from_secs_f64(budget.seconds.clamp(0.001, 1e6))),
        memory_bytes: Some(512 << 20),
        first_only: budget.first_only,
        cancel: Some(cancel.clone()),
        ..Options::default()
    };
    let input = Input::Ast {
        domain: &belief.domain,
        problem: &belief.problem,
    };
    let outcome = pipeline::run(input, &opts, &mut |event| {
        if budget.max_plans.is_some_and(|k| event.number >= k) {
            cancel.cancel();
        }
    });
    let done = |approved, refusal: Option<String>| Planned {
        approved,
        improvements: outcome.plans.len(),
        refusal,
        seconds: t0.elapsed().as_secs_f64(),
    };
    let Some(best) = outcome.best() else {
        return done(None, Some(format!("no plan: {:?}", outcome.status)));
    };
    match approve(belief, &print_ipc(&best.plan)) {
        Ok(a) => done(Some(a), None),
        Err(reason) => done(None, Some(reason)),
    }
}

/// Reads `text` as a plan and validates it against the belief's problem:
/// `Err` with the validator's reason when it is not valid.
pub fn approve(belief: &Belief, text: &str) -> Result<ApprovedPlan, String> {
    let plans = pddl::parse::parse_plans(text, pddl::FileId(2))
        .map_err(|_| "the plan text does not parse".to_string())?;
    let plan = plans
        .into_iter()
        .next()
        .ok_or_else(|| "the plan text holds no plan".to_string())?;
    let report = validator::validate_plan(
        &belief.domain,
        &belief.problem,
        &plan,
        &validator::Options::default(),
    )
    .map_err(|e| format!("the validator cannot judge the plan: {e}"))?;
    if report.verdict != validator::Verdict::Valid {
        let why = report
            .failure
            .map(|f| f.message)
            .unwrap_or_else(|| "invalid".to_string());
        return Err(format!("the validator rejects the plan: {why}"));
    }
    Ok(ApprovedPlan {
        plan,
        text: text.to_string(),
        value: report.value,
    })
}
