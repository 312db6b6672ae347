//! PDDL+ (`:process`, `:event`): `check` reads them, the planner refuses
//! them by name with exit 4, the validator checks their plans as VAL does
//! (docs/pddl-support.md).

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
fn validator_checks_processes_and_events_as_val_does() {
    // The valve is closed at 3.5 with the tank at 7 of 10: valid (VAL agrees).
    let out = tplan(&[
        "validate",
        &path("domain/pddl_plus.pddl"),
        &path("problem/pddl_plus.pddl"),
        &path("plan/pddl_plus.plan"),
    ]);
    let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
    assert_eq!(out.status.code(), Some(0), "{all}");
    assert!(all.contains("Plan valid"), "{all}");

    // Closed at 6: the tank overflows at 5, the event closes the valve, and
    // the step's precondition fails (VAL agrees: invalid).
    let dir = std::env::temp_dir().join(format!("tplan-pddl-plus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let late = dir.join("late.plan");
    std::fs::write(&late, "0.000: (open-valve t1)\n6.000: (close-valve t1)\n").expect("plan");
    let out = tplan(&[
        "validate",
        &path("domain/pddl_plus.pddl"),
        &path("problem/pddl_plus.pddl"),
        late.to_str().expect("utf-8 path"),
    ]);
    let all = format!("{}{}", text(&out.stdout), text(&out.stderr));
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(
        all.contains("deleted by event (overflow t1) at 5.000"),
        "{all}"
    );
}
