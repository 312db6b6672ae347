//! End-to-end tests of `tplan ground`: the real binary on the hand-written
//! domains of `domains/ground-tests` (no corpus needed).

mod util;
use util::{repo, text, tplan};

fn path(rel: &str) -> String {
    repo(&format!("domains/ground-tests/{rel}"))
}

#[test]
fn ground_prints_phases_and_counts() {
    let out = tplan(&[
        "ground",
        &path("uav-like/domain.pddl"),
        &path("uav-like/problem.pddl"),
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    for needle in [
        "normalise",
        "reach",
        "instantiate",
        "ground total",
        "facts          7",
        "numeric vars   3",
        "actions        8",
        "TILs           4",
        "TIFs           3",
    ] {
        assert!(stdout.contains(needle), "missing {needle:?} in\n{stdout}");
    }
}

#[test]
fn ground_dump_lists_the_task() {
    let out = tplan(&[
        "ground",
        "--dump",
        &path("trucks-lite/domain.pddl"),
        &path("trucks-lite/problem.pddl"),
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    assert!(stdout.contains("(drive t1 l1 l2) [durative]"), "{stdout}");
    assert!(stdout.contains("duration min [20] max [20]"), "{stdout}");
    assert!(
        stdout.contains("metric minimize 2*total-time + (fuel-used)"),
        "{stdout}"
    );
}

#[test]
fn ground_json_is_parseable() {
    let out = tplan(&[
        "ground",
        "--json",
        &path("adl-lite/domain.pddl"),
        &path("adl-lite/problem.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["stats"]["actions"], 16);
    assert_eq!(v["stats"]["facts"], 11);
    assert_eq!(v["problem"], "adl-lite-1");
}

#[test]
fn unstratifiable_is_an_input_error_naming_the_predicates() {
    let out = tplan(&[
        "ground",
        &path("derived/unstratifiable.pddl"),
        &path("derived/unstratifiable-problem.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(text(&out.stderr).contains("p, q"), "{}", text(&out.stderr));
}

#[test]
fn missing_file_is_an_input_error() {
    let out = tplan(&["ground", &path("nope.pddl"), &path("uav-like/problem.pddl")]);
    assert_eq!(out.status.code(), Some(3));
}

#[test]
fn unsolvable_exits_10_naming_the_goal() {
    let out = tplan(&[
        "ground",
        &path("trucks-lite/domain.pddl"),
        &path("trucks-lite/unsolvable.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(10));
    assert!(
        text(&out.stderr).contains("(pat p1 l5)"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn unsupported_exits_4_naming_the_feature_with_location() {
    let out = tplan(&[
        "ground",
        &path("unsupported/mixed-time.pddl"),
        &path("unsupported/problem.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(4));
    let err = text(&out.stderr);
    assert!(err.contains("mixed-time conditional effect"), "{err}");
    assert!(err.contains("mixed-time.pddl:"), "{err}");
}

#[test]
fn memory_limit_refuses_before_building_the_actions() {
    let out = tplan(&[
        "ground",
        "--memory-limit",
        "0",
        &path("uav-like/domain.pddl"),
        &path("uav-like/problem.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(11), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("reachable ground actions would need about"),
        "{err}"
    );
    assert!(err.contains("G0008"), "{err}");
}
