//! PDDL+ (`:process`, `:event`): `check` reads them, the planner and the
//! validator refuse them by name with exit 4 (docs/pddl-support.md).

mod util;
use util::{repo, text, tplan};

fn path(rel: &str) -> String {
    repo(&format!("parser/tests/fixtures/{rel}"))
}

#[test]
fn check_reads_processes_and_events() {
    let out = tplan(&[
        "check",
        &path("domain/pddl_plus.pddl"),
        &path("problem/pddl_plus.pddl"),
        &path("plan/pddl_plus.plan"),
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(stdout.contains("PDDL+ processes: 1, events: 1"), "{stdout}");
}

#[test]
fn planner_refuses_processes_by_name_with_exit_4() {
    let out = tplan(&[
        &path("domain/pddl_plus.pddl"),
        &path("problem/pddl_plus.pddl"),
        "--time-limit",
        "5",
    ]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(stderr.contains("PDDL+ processes (`filling`)"), "{stderr}");
    assert!(out.stdout.is_empty(), "no plan may be printed");
}

#[test]
fn validator_refuses_processes_by_name_with_exit_4() {
    let out = tplan(&[
        "validate",
        &path("domain/pddl_plus.pddl"),
        &path("problem/pddl_plus.pddl"),
        &path("plan/pddl_plus.plan"),
    ]);
    let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
    assert_eq!(out.status.code(), Some(4), "{all}");
    assert!(all.contains("PDDL+ processes (`filling`)"), "{all}");
}
