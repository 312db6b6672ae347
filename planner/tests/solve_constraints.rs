//! PDDL3 hard constraints through the library: ground, compile into the
//! task (`planner::constraints`), search for a first plan, and check it with
//! the independent validator, which reads the constraints itself.

use planner::constraints::{compile, CompileError};
use planner::ground::{ground, GroundOptions};
use planner::search::{print_ipc, solve, Outcome, SearchOptions};

fn dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/pddl3")
}

fn load(name: &str) -> (pddl::ast::Domain, pddl::ast::Problem) {
    let read = |f: &str| std::fs::read_to_string(dir().join(f)).expect("file");
    let d = pddl::parse::parse_domain(&read("domain.pddl"), pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&read(&format!("{name}.pddl")), pddl::FileId(1))
        .expect("problem");
    (d, p)
}

fn outcome(name: &str) -> Result<Outcome, CompileError> {
    let (d, p) = load(name);
    let g = ground(&d, &p, &GroundOptions::default()).expect("grounds");
    assert!(!g.task.constraints.is_empty(), "{name}: no constraints");
    let task = compile(&g.task)?;
    let mut opts = SearchOptions::default();
    opts.limits.deadline = Some(std::time::Instant::now() + std::time::Duration::from_secs(60));
    Ok(solve(&task, &opts).expect("supported").outcome)
}

/// Plans `name` and validates the plan; returns the plan text.
fn solve_valid(name: &str) -> String {
    let Ok(Outcome::Solved(plan)) = outcome(name) else {
        panic!("{name}: no plan");
    };
    let text = print_ipc(&plan);
    let (d, p) = load(name);
    let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
    let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(
        report.is_valid(),
        "{name}: invalid plan\n{text}\n{report:?}"
    );
    text
}

#[test]
fn within_deadline_is_met() {
    solve_valid("within");
}

#[test]
fn sometime_before_orders_the_pickups() {
    let plan = solve_valid("sometime-before");
    let y = plan.find("(pick y").expect("y is picked");
    let x = plan.find("(pick x").expect("x is picked");
    assert!(y < x, "y must be carried before x:\n{plan}");
}

#[test]
fn always_and_sometime_hold() {
    solve_valid("always");
}

#[test]
fn at_most_once_and_forall_at_end_hold() {
    let plan = solve_valid("at-most-once");
    let into_d = plan.matches(" d)").count();
    assert!(into_d >= 1, "{plan}");
}

#[test]
fn sometime_after_returns_to_a() {
    solve_valid("sometime-after");
}

#[test]
fn hold_during_keeps_the_courier_home() {
    solve_valid("hold-during");
}

#[test]
fn an_impossible_deadline_gets_no_plan() {
    match outcome("impossible") {
        Ok(Outcome::Solved(p)) => panic!("a plan for an impossible deadline:\n{}", print_ipc(&p)),
        Ok(_) | Err(CompileError::Unsatisfiable(_)) => {}
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn always_within_is_refused_by_name() {
    let e = outcome("always-within").unwrap_err();
    assert!(e.to_string().contains("always-within"), "{e}");
}

/// The constraints matter: planning the same task with its constraints
/// dropped gives a plan the validator rejects (so the tests above can fail).
#[test]
fn without_the_compilation_the_plan_violates_always() {
    let (d, p) = load("always");
    let mut task = ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task;
    task.constraints.clear();
    let Outcome::Solved(plan) = solve(&task, &SearchOptions::default())
        .expect("runs")
        .outcome
    else {
        panic!("no plan");
    };
    let text = print_ipc(&plan);
    let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
    let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(
        !report.is_valid(),
        "the unconstrained plan happens to satisfy it:\n{text}"
    );
}
