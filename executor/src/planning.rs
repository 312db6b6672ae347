//! Planning a belief in-process with a time budget, and the gate between the
//! planner and the dispatcher: the best plan found is printed, read back
//! through the `pddl` plan types the validator uses, and validated; only a
//! plan the validator accepts is handed on.

use crate::observer::Belief;
use planner::ground::{ground, GroundOptions};
use planner::search::{print_ipc, solve_anytime, Limits, SearchOptions};
use std::time::{Duration, Instant};

/// How long and how hard to plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Wall-clock seconds for grounding and search together.
    pub seconds: f64,
    /// Stop at the first plan (deterministic whatever the machine's load).
    pub first_only: bool,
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
    let deadline = t0 + Duration::from_secs_f64(budget.seconds.clamp(0.001, 1e6));
    let done = |approved, improvements, refusal: Option<String>| Planned {
        approved,
        improvements,
        refusal,
        seconds: t0.elapsed().as_secs_f64(),
    };
    let opts = GroundOptions {
        deadline: Some(deadline),
        ..GroundOptions::default()
    };
    let grounded = match ground(&belief.domain, &belief.problem, &opts) {
        Ok(g) => g,
        Err(e) => return done(None, 0, Some(format!("grounding: {e}"))),
    };
    let search = SearchOptions {
        limits: Limits {
            deadline: Some(deadline),
            memory_bytes: Some(512 << 20),
        },
        ..SearchOptions::default()
    };
    let mut best: Option<planner::search::Plan> = None;
    let mut improvements = 0usize;
    let result = solve_anytime(&grounded.task, &search, budget.first_only, &mut |found| {
        improvements += 1;
        best = Some(found.plan.clone());
    });
    if let Err(e) = result {
        return done(None, improvements, Some(format!("search: {e}")));
    }
    let Some(best) = best else {
        return done(None, 0, Some("no plan within the budget".to_string()));
    };
    match approve(belief, &print_ipc(&best)) {
        Ok(a) => done(Some(a), improvements, None),
        Err(reason) => done(None, improvements, Some(reason)),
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
