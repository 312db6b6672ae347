//! End-to-end tests of `tplan check`: the real binary on the fixtures of
//! `parser/tests/fixtures` (no corpus needed).

mod util;
use util::{repo, text, tplan};

fn path(rel: &str) -> String {
    repo(&format!("parser/tests/fixtures/{rel}"))
}

#[test]
fn valid_domain_problem_and_plan_exit_0_with_summary() {
    let out = tplan(&[
        "check",
        &path("domain/base.pddl"),
        &path("problem/base.pddl"),
        &path("plan/valid.plan"),
    ]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    assert!(stdout.contains("domain: uav-mini"), "{stdout}");
    assert!(
        stdout.contains("actions: 3 (1 instantaneous, 2 durative)"),
        "{stdout}"
    );
    assert!(stdout.contains("timed initial literals: 2"), "{stdout}");
    assert!(stdout.contains("timed initial fluents: 1"), "{stdout}");
    assert!(
        stdout.contains("metric: maximize (total-reward)"),
        "{stdout}"
    );
    assert!(stdout.contains("#1: 4 steps"), "{stdout}");
    assert!(stdout.trim_end().ends_with("ok"), "{stdout}");
    assert!(
        out.stderr.is_empty(),
        "no diagnostics expected: {}",
        text(&out.stderr)
    );
}

#[test]
fn warnings_alone_exit_0_and_go_to_stderr() {
    let out = tplan(&[
        "check",
        &path("domain/base.pddl"),
        &path("problem/domain_name_mismatch.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = text(&out.stderr);
    assert!(stderr.contains("warning[W0203]"), "{stderr}");
    assert!(text(&out.stdout).contains("ok (1 warning)"));
}

#[test]
fn errors_exit_3_with_file_line_col() {
    let case = path("domain/undeclared_predicate.pddl");
    let out = tplan(&["check", &case]);
    assert_eq!(out.status.code(), Some(3));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error[E0202]: undeclared predicate `vistied`"),
        "{stderr}"
    );
    assert!(stderr.contains(&format!("{case}:27:27")), "{stderr}");
    assert!(stderr.contains("did you mean `visited`?"), "{stderr}");
    assert!(stderr.contains("failed: 1 error, 0 warnings"), "{stderr}");
    assert!(!stderr.contains('\u{1b}'), "no colour when not asked");
}

#[test]
fn syntax_error_and_missing_file_exit_3() {
    let out = tplan(&["check", &path("domain/syntax_unterminated.pddl")]);
    assert_eq!(out.status.code(), Some(3));
    assert!(text(&out.stderr).contains("error[E0102]"));

    let missing = path("domain/does-not-exist.pddl");
    let out = tplan(&["check", &missing]);
    assert_eq!(out.status.code(), Some(3));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("error[E0001]") && stderr.contains("does-not-exist.pddl"),
        "{stderr}"
    );
}

#[test]
fn plan_errors_exit_3() {
    let out = tplan(&[
        "check",
        &path("domain/base.pddl"),
        &path("problem/base.pddl"),
        &path("plan/unknown_action.plan"),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(text(&out.stderr).contains("error[E0301]: unknown action `observ`"));
}

#[test]
fn json_summary_is_structured() {
    let out = tplan(&[
        "check",
        "--json",
        &path("domain/base.pddl"),
        &path("problem/base.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(v["ok"], true);
    assert_eq!(v["errors"], 0);
    assert_eq!(v["summary"]["domain"]["name"], "uav-mini");
    assert_eq!(v["summary"]["domain"]["durative_actions"], 2);
    assert_eq!(v["summary"]["problem"]["objects"], 3);
    assert_eq!(v["summary"]["problem"]["timed_initial_literals"], 2);

    let out = tplan(&["check", "--json", &path("domain/wrong_arity.pddl")]);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is JSON");
    assert_eq!(v["ok"], false);
    assert_eq!(v["errors"], 2);
    assert_eq!(v["diagnostics"][0]["code"], "E0206");
    let loc = v["diagnostics"][0]["location"].as_str().unwrap_or("");
    assert!(loc.ends_with("wrong_arity.pddl:21:31"), "{loc}");
}

#[test]
fn color_only_when_asked() {
    let out = tplan(&[
        "check",
        "--color",
        "always",
        &path("domain/undeclared_type.pddl"),
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(text(&out.stderr).contains('\u{1b}'));
}

#[test]
fn usage_error_exits_2() {
    let out = tplan(&["check"]);
    assert_eq!(out.status.code(), Some(2));
}
