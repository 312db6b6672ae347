//! End-to-end: `tplan DOMAIN PROBLEM -o FILE` killed at random moments.
//!
//! A UAV mission made by `tplan gen uav --seed 1` keeps improving its plan
//! for about a second and a half (five plans); each run is
//! stopped by SIGTERM, SIGINT or SIGKILL after a pseudo-random delay (fixed
//! seed: the same moments every run). Whatever the moment, the output file
//! is absent or one complete plan the validator accepts; SIGTERM and SIGINT
//! runs also print the summary and exit 0 (a plan exists) or 11 (none).
//! The delay starts once the binary has installed its handlers (read from
//! `/proc/PID/status`), so that no signal lands before `main` runs.
#![cfg(unix)]

mod util;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SIGINT: i32 = 2;
const SIGKILL: i32 = 9;
const SIGTERM: i32 = 15;

/// Generates the mission once per test binary.
fn mission() -> PathBuf {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("tplan-signals-uav-{}", std::process::id()));
        let out = util::tplan(&["gen", "uav", "--seed", "1", "--out", dir.to_str().unwrap()]);
        assert!(out.status.success(), "gen: {}", util::text(&out.stderr));
        dir
    })
    .clone()
}

/// A tiny deterministic generator (xorshift64*), enough to spread delays.
struct Moments(u64);

impl Moments {
    fn next_below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) % n
    }
}

/// The signals `pid` catches (`SigCgt` of /proc/PID/status), if readable.
fn caught(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("SigCgt:"))?;
    u64::from_str_radix(line.split_whitespace().nth(1)?, 16).ok()
}

/// Waits (bounded) until `child` catches SIGINT and SIGTERM; false when it
/// ended first or /proc cannot tell.
fn wait_for_handlers(child: &mut Child) -> bool {
    let want = (1u64 << (SIGINT - 1)) | (1u64 << (SIGTERM - 1));
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        if matches!(child.try_wait(), Ok(Some(_))) {
            return false;
        }
        if caught(child.id()).is_some_and(|mask| mask & want == want) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    false
}

fn send(pid: u32, signal: i32) {
    let status = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(pid.to_string())
        .status()
        .expect("kill runs");
    // The process may have ended just before: then kill fails harmlessly.
    let _ = status;
}

/// The output file, if present: it must hold one plan the validator accepts.
fn check_output(file: &Path, what: &str) -> bool {
    let Ok(text) = std::fs::read_to_string(file) else {
        return false;
    };
    let dir = mission();
    let loaded = pddl::load::load(
        &dir.join("domain.pddl"),
        Some(&dir.join("problem.pddl")),
        &[file.to_path_buf()],
    )
    .unwrap_or_else(|e| {
        panic!(
            "{what}: the output file does not load: {}\n{text}",
            pddl::render::render(&e.diagnostics, &e.sources)
        )
    });
    let problem = loaded.problem.as_ref().expect("the problem loads");
    let plans = &loaded.plans[0].1;
    assert_eq!(plans.len(), 1, "{what}: the output holds one plan\n{text}");
    let report = validator::validate_plan(
        &loaded.domain,
        problem,
        &plans[0],
        &validator::Options::default(),
    )
    .unwrap_or_else(|e| panic!("{what}: validator error: {e}"));
    assert!(
        report.is_valid(),
        "{what}: the output plan is invalid: {:?}\n{text}",
        report.failure
    );
    true
}

#[test]
fn killed_at_random_moments_the_output_is_absent_or_a_valid_plan() {
    let dir = std::env::temp_dir().join(format!("tplan-signals-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut moments = Moments(0x9E37_79B9_7F4A_7C15);
    let mut seen_plan = [0usize; 3];
    let signals = [SIGTERM, SIGINT, SIGKILL];
    for run in 0..30 {
        let signal = signals[run % 3];
        let out = dir.join(format!("run{run}.plan"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_tplan"))
            .arg(mission().join("domain.pddl"))
            .arg(mission().join("problem.pddl"))
            .args(["--time-limit", "20", "-o"])
            .arg(&out)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("tplan starts");
        let ready = wait_for_handlers(&mut child);
        // Early moments catch grounding and the first search, later ones
        // the improvement rounds.
        std::thread::sleep(Duration::from_millis(moments.next_below(1500)));
        send(child.id(), signal);
        let start = Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().expect("wait works") {
                break status;
            }
            if start.elapsed() > Duration::from_secs(60) {
                let _ = child.kill();
                panic!("run {run}: signal {signal} did not end tplan within 60 s");
            }
            std::thread::sleep(Duration::from_millis(2));
        };
        let output = child.wait_with_output().expect("output collected");
        let stderr = util::text(&output.stderr);
        let what = format!("run {run} (signal {signal})");
        let has_plan = check_output(&out, &what);
        if has_plan {
            seen_plan[run % 3] += 1;
        }
        if signal == SIGKILL || !ready {
            continue;
        }
        let code = status.code();
        assert!(
            code == Some(0) || code == Some(11),
            "{what}: exit {status:?}, expected 0 or 11\n{stderr}"
        );
        assert_eq!(
            code == Some(0),
            has_plan,
            "{what}: exit 0 exactly when a plan was written\n{stderr}"
        );
        let summary = stderr.lines().last().unwrap_or("");
        if has_plan {
            assert!(
                summary.starts_with("; ") && summary.contains("stopped:"),
                "{what}: no summary line\n{stderr}"
            );
        } else {
            assert!(
                summary.starts_with("no plan"),
                "{what}: no summary line\n{stderr}"
            );
        }
    }
    // The moments are spread widely enough to stop runs on both sides of
    // the first plan (a run that never wrote a plan proves little).
    assert!(
        seen_plan.iter().sum::<usize>() > 0,
        "no run got to a first plan: {seen_plan:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(mission());
}
