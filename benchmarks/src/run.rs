//! Running the `tplan` binary on one problem as a subprocess, with a limit.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunStatus {
    /// Exit 0 with a plan.
    Solved,
    /// Exit 10.
    Unsolvable,
    /// Exit 11 (time or memory limit, or exhausted without proof).
    NoPlan,
    /// Exit 4.
    Unsupported,
    /// Exit 3.
    InputError,
    /// Killed after the limit plus a grace period.
    Killed,
    /// Any other exit (a crash is a bug).
    Crash,
}

impl RunStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Solved => "solved",
            RunStatus::Unsolvable => "unsolvable",
            RunStatus::NoPlan => "no-plan",
            RunStatus::Unsupported => "unsupported",
            RunStatus::InputError => "input-error",
            RunStatus::Killed => "killed",
            RunStatus::Crash => "crash",
        }
    }
}

/// The result of one run.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    pub status: RunStatus,
    pub exit_code: Option<i32>,
    pub wall_s: f64,
    /// The plan file written by `--output` (solved runs).
    pub plan: Option<String>,
    /// The last line of stderr (the reason for a failure).
    pub note: String,
}

/// Runs `tplan DOMAIN PROBLEM --time-limit T --output PLAN`; kills the
/// process if it outlives the limit by 5 s.
pub fn run_tplan(
    tplan: &Path,
    domain: &Path,
    problem: &Path,
    time_limit: f64,
    plan_file: &Path,
) -> std::io::Result<RunOutcome> {
    let _ = std::fs::remove_file(plan_file);
    let t0 = Instant::now();
    let mut child = Command::new(tplan)
        .arg(domain)
        .arg(problem)
        .arg("--time-limit")
        .arg(format!("{time_limit}"))
        .arg("--output")
        .arg(plan_file)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()?;
    let mut stderr = child.stderr.take();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = stderr.as_mut() {
            let _ = e.read_to_string(&mut s);
        }
        s
    });
    let hard = Duration::from_secs_f64(time_limit + 5.0);
    let mut killed = false;
    let status = loop {
        if let Some(st) = child.try_wait()? {
            break st;
        }
        if t0.elapsed() > hard {
            let _ = child.kill();
            killed = true;
            break child.wait()?;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let wall_s = t0.elapsed().as_secs_f64();
    let err = reader.join().unwrap_or_default();
    let note = err
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .trim()
        .to_string();
    let code = status.code();
    let plan = std::fs::read_to_string(plan_file).ok();
    let status = if killed {
        RunStatus::Killed
    } else {
        match code {
            Some(0) if plan.is_some() => RunStatus::Solved,
            Some(10) => RunStatus::Unsolvable,
            Some(11) => RunStatus::NoPlan,
            Some(4) => RunStatus::Unsupported,
            Some(3) => RunStatus::InputError,
            _ => RunStatus::Crash,
        }
    };
    Ok(RunOutcome {
        status,
        exit_code: code,
        wall_s,
        plan,
        note,
    })
}
