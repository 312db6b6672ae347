//! End-to-end: a planning run re-executes itself once with glibc's
//! huge-page heap tunable (src/main.rs, docs/exit-codes.md "Time limit and
//! exit"), and nothing a caller sees changes: the exit codes, stdout and
//! the environment of what it starts.
#![cfg(all(target_os = "linux", target_env = "gnu"))]

mod util;

use std::path::PathBuf;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const SIGINT: i32 = 2;
const SIGTERM: i32 = 15;

fn mission() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("tplan-huge-heap-uav-{}", std::process::id()));
        let out = util::tplan(&["gen", "uav", "--seed", "1", "--out", dir.to_str().unwrap()]);
        assert!(out.status.success(), "gen: {}", util::text(&out.stderr));
        dir
    })
    .clone()
}

/// `tplan` with `args`, `GLIBC_TUNABLES` and the marker cleared, the switch
/// set to `switch` when given.
fn command(args: &[&str], switch: Option<&str>) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tplan"));
    c.args(args)
        .env("NO_COLOR", "1")
        .env_remove("GLIBC_TUNABLES")
        .env_remove("TPLAN_HUGE_HEAP_REEXEC")
        .env_remove("TPLAN_HUGE_HEAP");
    if let Some(s) = switch {
        c.env("TPLAN_HUGE_HEAP", s);
    }
    c
}

fn run(args: &[&str], switch: Option<&str>) -> Output {
    command(args, switch).output().expect("tplan runs")
}

/// The environment `pid` was started (or last executed) with.
fn environ(pid: u32) -> Vec<String> {
    let raw = std::fs::read(format!("/proc/{pid}/environ")).unwrap_or_default();
    raw.split(|&b| b == 0)
        .map(|v| String::from_utf8_lossy(v).into_owned())
        .collect()
}

/// Waits (bounded) until `child` catches SIGINT and SIGTERM, i.e. `main` of
/// the image that will run the planner has started.
fn wait_for_handlers(child: &mut Child) -> bool {
    let want = (1u64 << (SIGINT - 1)) | (1u64 << (SIGTERM - 1));
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        if matches!(child.try_wait(), Ok(Some(_))) {
            return false;
        }
        let caught = std::fs::read_to_string(format!("/proc/{}/status", child.id()))
            .ok()
            .and_then(|s| {
                let line = s.lines().find(|l| l.starts_with("SigCgt:"))?.to_string();
                u64::from_str_radix(line.split_whitespace().nth(1)?, 16).ok()
            });
        if caught.is_some_and(|mask| mask & want == want) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    false
}

/// Starts a long planning run, reads the environment its planner image was
/// executed with, and stops it.
fn planner_environment(switch: Option<&str>) -> Vec<String> {
    let dir = mission();
    let mut child = command(
        &[
            dir.join("domain.pddl").to_str().unwrap(),
            dir.join("problem.pddl").to_str().unwrap(),
            "--time-limit",
            "20",
        ],
        switch,
    )
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .expect("tplan starts");
    assert!(wait_for_handlers(&mut child), "the planner did not start");
    let env = environ(child.id());
    let _ = Command::new("kill")
        .arg(format!("-{SIGTERM}"))
        .arg(child.id().to_string())
        .status();
    let status = child.wait().expect("tplan ends");
    assert!(
        matches!(status.code(), Some(0) | Some(11)),
        "SIGTERM ends the run as the time limit does: {status:?}"
    );
    env
}

#[test]
fn a_planning_run_is_executed_with_the_huge_page_tunable_once() {
    let env = planner_environment(None);
    assert!(
        env.iter()
            .any(|v| v == "GLIBC_TUNABLES=glibc.malloc.hugetlb=1"),
        "{env:?}"
    );
    assert!(
        env.iter().any(|v| v == "TPLAN_HUGE_HEAP_REEXEC=-"),
        "{env:?}"
    );
    let off = planner_environment(Some("0"));
    assert!(
        !off.iter().any(|v| v.starts_with("GLIBC_TUNABLES=")),
        "{off:?}"
    );
    assert!(
        !off.iter().any(|v| v.starts_with("TPLAN_HUGE_HEAP_REEXEC=")),
        "{off:?}"
    );
}

/// Stdout without its comment lines (which carry times).
fn steps(out: &Output) -> String {
    util::text(&out.stdout)
        .lines()
        .filter(|l| !l.starts_with(';'))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn exit_codes_and_output_are_the_same_with_and_without_it() {
    let d = util::repo("domains/uav/domain.pddl");
    let dir = mission();
    let (domain, problem) = (
        dir.join("domain.pddl").to_string_lossy().into_owned(),
        dir.join("problem.pddl").to_string_lossy().into_owned(),
    );
    let cases: Vec<Vec<&str>> = vec![
        // A plan (first only: deterministic output).
        vec![&domain, &problem, "--first", "--time-limit", "20"],
        // Usage error (2) and input error (3).
        vec!["--no-such-flag", &domain, &problem],
        vec![&domain, "/nonexistent/problem.pddl"],
        vec!["plan", &d, "/nonexistent/problem.pddl"],
    ];
    for args in cases {
        let on = run(&args, None);
        let off = run(&args, Some("0"));
        assert_eq!(on.status.code(), off.status.code(), "{args:?}");
        assert_eq!(steps(&on), steps(&off), "{args:?}");
    }
    let first = run(&[&domain, &problem, "--first", "--time-limit", "20"], None);
    assert_eq!(
        first.status.code(),
        Some(0),
        "{}",
        util::text(&first.stderr)
    );
    assert!(util::text(&first.stdout).contains('('), "a plan is printed");
}
