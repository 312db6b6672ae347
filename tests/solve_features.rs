//! End-to-end: `tplan DOMAIN PROBLEM` on every feature domain in
//! domains/tests/, each emitted plan validated by the `validator` library.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tests_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("domains/tests")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "tplan-solve-features-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    plan: Option<String>,
}

fn plan(feature: &str, extra: &[&str]) -> Run {
    let dir = tests_dir().join(feature);
    let out = scratch(feature).join("plan.txt");
    let _ = std::fs::remove_file(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .arg(dir.join("domain.pddl"))
        .arg(dir.join("problem.pddl"))
        .args(["--time-limit", "60", "--output"])
        .arg(&out)
        .args(extra)
        .output()
        .expect("run tplan");
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        plan: std::fs::read_to_string(&out).ok(),
    }
}

/// Validates `plan_text` with the validator library; returns its value.
fn validate(feature: &str, plan_text: &str) -> Option<f64> {
    let dir = tests_dir().join(feature);
    let file = scratch(feature).join("validate.plan");
    std::fs::write(&file, plan_text).unwrap();
    let loaded = pddl::load::load(
        &dir.join("domain.pddl"),
        Some(&dir.join("problem.pddl")),
        &[file],
    )
    .unwrap_or_else(|e| {
        panic!(
            "{feature}: plan does not load: {}",
            pddl::render::render(&e.diagnostics, &e.sources)
        )
    });
    let problem = loaded.problem.as_ref().unwrap();
    let p = &loaded.plans[0].1[0];
    let report =
        validator::validate_plan(&loaded.domain, problem, p, &validator::Options::default())
            .unwrap_or_else(|e| panic!("{feature}: validator error: {e}"));
    assert!(
        report.is_valid(),
        "{feature}: invalid plan {:?}\n{plan_text}",
        report.failure
    );
    report.value()
}

/// Plans, checks exit 0, validates stdout's plan and the --output file (identical).
fn solve(feature: &str) -> (String, Option<f64>) {
    let r = plan(feature, &[]);
    assert_eq!(r.code, 0, "{feature}: exit {}\n{}", r.code, r.stderr);
    let file = r.plan.expect("plan file written");
    assert_eq!(file, r.stdout, "{feature}: --output and stdout differ");
    let value = validate(feature, &r.stdout);
    (r.stdout, value)
}

fn steps(plan: &str) -> Vec<(f64, String, Option<f64>)> {
    plan.lines()
        .filter(|l| !l.starts_with(';') && !l.trim().is_empty())
        .map(|l| {
            let (t, rest) = l.split_once(": ").unwrap();
            let (name, dur) = match rest.split_once("  [") {
                Some((n, d)) => (
                    n.to_string(),
                    Some(d.trim_end_matches(']').parse().unwrap()),
                ),
                None => (rest.to_string(), None),
            };
            (t.parse().unwrap(), name, dur)
        })
        .collect()
}

fn metric_line(plan: &str) -> Option<f64> {
    plan.lines()
        .find_map(|l| l.strip_prefix("; metric = "))
        .map(|v| v.parse().unwrap())
}

#[test]
fn envelope_contains_the_flight() {
    let (plan, _) = solve("envelope");
    let s = steps(&plan);
    let op = s.iter().find(|x| x.1 == "(operate)").expect("operate");
    let (start, end) = (op.0, op.0 + op.2.unwrap());
    assert!(op.2.unwrap() <= 20.0 + 1e-9);
    for x in s.iter().filter(|x| x.1 != "(operate)") {
        assert!(
            x.0 > start && x.0 + x.2.unwrap_or(0.0) < end,
            "{x:?} outside operate\n{plan}"
        );
    }
    assert!(s.iter().any(|x| x.1 == "(land)"));
}

#[test]
fn til_deadline_is_met() {
    let (plan, _) = solve("til-deadline");
    for x in steps(&plan).iter().filter(|x| x.1.starts_with("(deliver")) {
        assert!(x.0 + x.2.unwrap() < 6.0, "{plan}");
    }
}

#[test]
fn til_window_holds_the_observation() {
    let (plan, _) = solve("til-window");
    let obs = steps(&plan)
        .into_iter()
        .find(|x| x.1 == "(observe)")
        .unwrap();
    assert!(obs.0 > 10.0 && obs.0 + obs.2.unwrap() < 16.0, "{plan}");
}

#[test]
fn tif_reward_needs_a_well_timed_end() {
    let (plan, value) = solve("tif-reward");
    assert_eq!(value, Some(5.0));
    assert_eq!(metric_line(&plan), Some(5.0));
    let end = steps(&plan)
        .iter()
        .map(|x| x.0 + x.2.unwrap())
        .fold(0.0, f64::max);
    assert!(end > 10.0 && end < 20.0, "{plan}");
}

#[test]
fn battery_is_recharged() {
    let (plan, _) = solve("battery");
    assert!(
        steps(&plan).iter().any(|x| x.1.starts_with("(recharge")),
        "{plan}"
    );
}

#[test]
fn duration_inequalities_stretch_to_the_gate() {
    let (plan, _) = solve("duration-inequalities");
    let s = steps(&plan);
    let wait = s.iter().find(|x| x.1 == "(wait)").unwrap();
    assert!(wait.0 + wait.2.unwrap() > 30.0, "{plan}");
    assert!(s.iter().filter(|x| x.1 == "(drill)").count() >= 1);
}

#[test]
fn conditional_effects() {
    solve("conditional-effects");
}

#[test]
fn derived_predicates() {
    let (plan, _) = solve("derived-predicates");
    assert!(
        steps(&plan).iter().any(|x| x.1.starts_with("(power n0 n3")),
        "{plan}"
    );
}

#[test]
fn negative_preconditions() {
    let (plan, _) = solve("negative-preconditions");
    assert!(!plan.contains("office"), "{plan}");
}

#[test]
fn disjunctive_preconditions() {
    solve("disjunctive-preconditions");
}

#[test]
fn quantifiers() {
    let (plan, _) = solve("quantifiers");
    assert!(
        steps(&plan)
            .iter()
            .filter(|x| x.1.starts_with("(pack"))
            .count()
            >= 3
    );
}

#[test]
fn reward_goal_is_achieved_not_assumed() {
    let (plan, value) = solve("reward-goal");
    assert!(plan.contains("(collect)"), "{plan}");
    assert!(value.is_some_and(|v| v > 0.0));
}

#[test]
fn uav_mission_earns_rewards() {
    let (plan, value) = solve("uav-mission");
    assert!(value.is_some_and(|v| v > 1.0), "{plan}");
}

#[test]
fn unsolvable_problems_exit_10() {
    for feature in ["unsolvable", "unsolvable-deadline"] {
        let r = plan(feature, &[]);
        assert_eq!(r.code, 10, "{feature}: {}", r.stderr);
        assert!(r.stderr.contains("unsolvable"), "{}", r.stderr);
        assert!(r.stdout.is_empty() && r.plan.is_none());
    }
}

#[test]
fn continuous_effects_are_refused_by_name() {
    let r = plan("continuous-unsupported", &[]);
    assert_eq!(r.code, 4, "{}", r.stderr);
    assert!(r.stderr.contains("continuous"), "{}", r.stderr);
}

#[test]
fn missing_file_is_an_input_error() {
    let o = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args(["/nonexistent/domain.pddl", "/nonexistent/problem.pddl"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(3));
}

#[test]
fn json_output_and_determinism() {
    let a = plan("uav-mission", &["--json"]);
    assert_eq!(a.code, 0, "{}", a.stderr);
    let v: serde_json::Value = serde_json::from_str(&a.stdout).unwrap();
    assert_eq!(v["status"], "solved");
    assert!(v["plan"]["steps"].as_array().is_some_and(|s| !s.is_empty()));
    assert!(v["stats"]["expanded"].as_u64().is_some());
    let b = plan("uav-mission", &["--json"]);
    assert_eq!(a.plan, b.plan, "two runs differ");
    validate("uav-mission", a.plan.as_deref().unwrap());
}

#[test]
fn verbose_reports_phases() {
    let r = plan("til-window", &["-v"]);
    assert_eq!(r.code, 0);
    assert!(
        r.stderr.contains("ground") && r.stderr.contains("search") && r.stderr.contains("expanded"),
        "{}",
        r.stderr
    );
    validate("til-window", &r.stdout);
}

#[test]
fn zero_duration_actions() {
    let (plan, _) = solve("zero-duration");
    let s = steps(&plan);
    assert!(
        s.iter().any(|x| x.1 == "(produce)" && x.2 == Some(0.0)),
        "{plan}"
    );
    assert!(s.iter().any(|x| x.1 == "(assemble)"), "{plan}");
}
