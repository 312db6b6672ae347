//! End to end: PDDL3 hard constraints (domains/pddl3, a courier on a ring)
//! are ground, compiled into the task, planned for, and every plan is
//! checked by `tplan validate`, which reads the constraints itself.

mod util;
use util::{repo, text, tplan};

fn problem(name: &str) -> (String, String) {
    (
        repo("domains/pddl3/domain.pddl"),
        repo(&format!("domains/pddl3/{name}.pddl")),
    )
}

/// Plans `name` (first plan), validates the plan, returns its text.
fn solve_and_validate(name: &str) -> String {
    let (d, p) = problem(name);
    let dir = std::env::temp_dir().join(format!("tplan-pddl3-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let plan = dir.join("plan.txt");
    let out = tplan(&[
        &d,
        &p,
        "--first",
        "--time-limit",
        "60",
        "-o",
        &plan.display().to_string(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{name}: {}{}",
        text(&out.stdout),
        text(&out.stderr)
    );
    let v = tplan(&["validate", &d, &p, &plan.display().to_string()]);
    assert_eq!(
        v.status.code(),
        Some(0),
        "{name}: the plan is invalid:\n{}\n{}",
        std::fs::read_to_string(&plan).unwrap_or_default(),
        text(&v.stdout)
    );
    let body = std::fs::read_to_string(&plan).expect("plan file");
    let _ = std::fs::remove_dir_all(&dir);
    body
}

#[test]
fn within_deadline_is_met() {
    solve_and_validate("within");
}

#[test]
fn sometime_before_orders_the_pickups() {
    let plan = solve_and_validate("sometime-before");
    let y = plan.find("(pick y").expect("y is picked");
    let x = plan.find("(pick x").expect("x is picked");
    assert!(y < x, "y must be carried before x:\n{plan}");
}

#[test]
fn always_and_sometime_hold() {
    solve_and_validate("always");
}

#[test]
fn at_most_once_and_forall_at_end_hold() {
    let plan = solve_and_validate("at-most-once");
    assert_eq!(
        plan.matches("(drive c d)").count() + plan.matches("(drive a d)").count(),
        1,
        "{plan}"
    );
}

#[test]
fn sometime_after_returns_to_a() {
    solve_and_validate("sometime-after");
}

#[test]
fn hold_during_keeps_the_courier_home() {
    solve_and_validate("hold-during");
}

#[test]
fn an_impossible_deadline_is_not_planned() {
    let (d, p) = problem("impossible");
    let out = tplan(&[&d, &p, "--first", "--time-limit", "20"]);
    let code = out.status.code();
    assert!(
        code == Some(10) || code == Some(11),
        "expected unsolvable (10) or no plan within limits (11), got {code:?}: {}",
        text(&out.stdout)
    );
    assert!(!text(&out.stdout).contains("(drive"), "no plan is printed");
}

#[test]
fn always_within_is_refused_by_name() {
    let (d, p) = problem("always-within");
    let out = tplan(&[&d, &p, "--first"]);
    assert_eq!(out.status.code(), Some(4), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("always-within"),
        "{}",
        text(&out.stderr)
    );
}
