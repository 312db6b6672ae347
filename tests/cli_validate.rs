//! End-to-end tests of `tplan validate` with the real binary.

mod util;
use std::path::PathBuf;

fn tests_dir() -> PathBuf {
    PathBuf::from(util::repo("domains/validator-tests"))
}

/// `tplan validate ARGS`: (exit code, stdout, stderr).
fn validate(args: &[&str]) -> (i32, String, String) {
    let mut all = vec!["validate"];
    all.extend_from_slice(args);
    let out = util::tplan(&all);
    (
        out.status.code().unwrap_or(-1),
        util::text(&out.stdout),
        util::text(&out.stderr),
    )
}

fn uav(file: &str) -> String {
    tests_dir()
        .join("uav-mini")
        .join(file)
        .display()
        .to_string()
}

#[test]
fn valid_plan_prints_val_lines_and_exits_zero() {
    let (code, out, err) = validate(&[
        &uav("domain.pddl"),
        &uav("problem.pddl"),
        &uav("plan.valid.txt"),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("Plan valid"), "{out}");
    assert!(out.contains("Final value: 2.15"), "{out}");
    assert!(out.contains("Tolerance: 0.001"), "{out}");
}

#[test]
fn invalid_plan_explains_and_exits_one() {
    let (code, out, err) = validate(&[
        &uav("domain.pddl"),
        &uav("problem.pddl"),
        &uav("plan.invalid.txt"),
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("Plan failed to execute"), "{out}");
    assert!(out.contains("Plan invalid"), "{out}");
    assert!(out.contains("(active spiral1)"), "{out}");
    assert!(
        out.contains("plan.invalid.txt:3"),
        "the failing step's line is named: {out}"
    );
}

#[test]
fn several_plans_are_ranked_and_json_is_structured() {
    let (code, out, _) = validate(&[
        "--json",
        &uav("domain.pddl"),
        &uav("problem.pddl"),
        &uav("plan.valid.txt"),
        &uav("plan.invalid.txt"),
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON output");
    let arr = v.as_array().expect("an array");
    assert_eq!(arr.len(), 2);
    assert_eq!(arr[0]["verdict"], "valid");
    assert_eq!(arr[1]["verdict"], "invalid");
    assert_eq!(arr[1]["failure"]["kind"], "invariant");
    let (_, text, _) = validate(&[
        &uav("domain.pddl"),
        &uav("problem.pddl"),
        &uav("plan.valid.txt"),
        &uav("plan.invalid.txt"),
    ]);
    assert!(text.contains("Successful plans (best first):"), "{text}");
    assert!(text.contains("Failed plans:"), "{text}");
}

#[test]
fn verbose_trace_and_gantt_chart() {
    let dir = std::env::temp_dir().join(format!("tplan-cli-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let svg = dir.join("plan.svg");
    let (code, out, err) = validate(&[
        "-v",
        "--gantt",
        &svg.display().to_string(),
        &uav("domain.pddl"),
        &uav("problem.pddl"),
        &uav("plan.valid.txt"),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("Happening at 253.000"), "{out}");
    assert!(
        out.contains("Updating (rewardof spiral1) (0.9) by 0.723 assignment"),
        "{out}"
    );
    let chart = std::fs::read_to_string(&svg).expect("svg written");
    assert!(chart.starts_with("<svg"));
    assert!(chart.contains("doSpiral spiral1"));
    assert!(chart.contains("TIL (active spiral1)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tolerance_flag_changes_the_verdict() {
    let f = |x: &str| tests_dir().join(x).display().to_string();
    let args = [
        f("rover/domain.pddl"),
        f("rover/p1.pddl"),
        f("fixtures/epsilon-ok.plan"),
    ];
    let (code, out, _) = validate(&[&args[0], &args[1], &args[2]]);
    assert_eq!(code, 0, "{out}");
    // With -t 0.01 the 0.0005 gap falls inside the ε/10 = 0.001 window.
    let (code, out, _) = validate(&["-t", "0.01", &args[0], &args[1], &args[2]]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("Tolerance: 0.01"), "{out}");
    assert!(out.contains("tolerance below 0.005"), "{out}");
}

#[test]
fn input_errors_and_unsupported_features_have_their_exit_codes() {
    let (code, _, err) = validate(&[
        &uav("domain.pddl"),
        &uav("problem.pddl"),
        "/nonexistent/plan.txt",
    ]);
    assert_eq!(code, 3, "{err}");
    let f = |x: &str| tests_dir().join("nonlinear").join(x).display().to_string();
    let (code, _, err) = validate(&[&f("domain.pddl"), &f("problem.pddl"), &f("plan.txt")]);
    assert_eq!(code, 4, "{err}");
    // Polynomial change is validated; a rate reading its own fluent
    // (exponential change) is refused by name.
    assert!(err.contains("exponential continuous change"), "{err}");
}

/// A reader that stops early (`tplan validate -v ... | head -1`) ends the
/// process by SIGPIPE, never with a panic.
#[test]
fn a_closed_stdout_ends_quietly_by_sigpipe() {
    use std::io::Read;
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    // A hundred copies of the plan: a trace of about 230 KB, well beyond a
    // pipe's buffer, so the writer must meet the closed pipe.
    let plan = uav("plan.valid.txt");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tplan"))
        .args(["validate", "-v", &uav("domain.pddl"), &uav("problem.pddl")])
        .args(std::iter::repeat_n(&plan, 100))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the tplan binary runs");
    // Read one byte, then close the pipe before the trace is written.
    let mut stdout = child.stdout.take().expect("piped stdout");
    let mut first = [0u8; 1];
    let _ = stdout.read(&mut first);
    drop(stdout);
    let mut stderr = String::new();
    let _ = child
        .stderr
        .take()
        .expect("piped stderr")
        .read_to_string(&mut stderr);
    let status = child.wait().expect("tplan ends");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(status.signal(), Some(libc::SIGPIPE), "{status:?}\n{stderr}");
}
