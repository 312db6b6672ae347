//! Planning hand-built continuous domains through the library and checking
//! every plan with the independent validator: shared by `continuous.rs` and
//! `nonlinear.rs`.
#![allow(dead_code)]

use planner::ground::{ground, GroundOptions};
use planner::search::{print_ipc, solve, Outcome, SearchError, SearchOptions};

pub fn parse(domain: &str, problem: &str) -> (pddl::ast::Domain, pddl::ast::Problem) {
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).expect("problem parses");
    (d, p)
}

pub fn plan_outcome(domain: &str, problem: &str) -> Result<Outcome, SearchError> {
    let (d, p) = parse(domain, problem);
    let g = ground(&d, &p, &GroundOptions::default()).expect("grounds");
    let mut opts = SearchOptions::default();
    opts.limits.deadline = Some(std::time::Instant::now() + std::time::Duration::from_secs(60));
    solve(&g.task, &opts).map(|r| r.outcome)
}

/// Plans and validates; returns the plan text.
pub fn solve_valid(domain: &str, problem: &str) -> String {
    let outcome = plan_outcome(domain, problem).expect("supported");
    let Outcome::Solved(plan) = outcome else {
        panic!("no plan: {outcome:?}");
    };
    let text = print_ipc(&plan);
    let (d, p) = parse(domain, problem);
    let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
    let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(report.is_valid(), "invalid plan\n{text}\n{report:?}");
    text
}

/// `(start, duration)` of the first step named `name` (`(name ...`).
pub fn step(plan: &str, name: &str) -> (f64, f64) {
    let line = plan
        .lines()
        .find(|l| l.contains(&format!("({name}")))
        .unwrap_or_else(|| panic!("no {name} in\n{plan}"));
    let start: f64 = line.split(':').next().unwrap().trim().parse().unwrap();
    let duration = line
        .split('[')
        .nth(1)
        .map(|d| d.trim_end_matches(']').trim().parse().unwrap())
        .unwrap_or(0.0);
    (start, duration)
}
