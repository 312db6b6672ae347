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
    /// The anytime plans printed on stdout (see [`PlanTimes`]).
    pub times: PlanTimes,
}

impl RunOutcome {
    /// Seconds to the first plan: its `; time` header (search time), else
    /// the wall time of the run.
    pub fn first_plan_s(&self) -> f64 {
        self.times.first_s.unwrap_or(self.wall_s)
    }
}

/// What the `; plan N` / `; time T s` headers of an anytime run's stdout say.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanTimes {
    /// Plans printed.
    pub plans: usize,
    /// Search time of the first plan, seconds.
    pub first_s: Option<f64>,
    /// Search time of the last (best) plan, seconds.
    pub best_s: Option<f64>,
}

impl PlanTimes {
    /// Reads the headers of the planner's multi-plan output.
    pub fn parse(stdout: &str) -> PlanTimes {
        let mut t = PlanTimes::default();
        for line in stdout.lines() {
            if line.starts_with("; plan ") {
                t.plans += 1;
            } else if let Some(rest) = line.strip_prefix("; time ") {
                let v = rest.trim_end_matches(" s").trim().parse::<f64>().ok();
                if t.first_s.is_none() {
                    t.first_s = v;
                }
                t.best_s = v;
            }
        }
        t
    }
}

/// Runs `tplan DOMAIN PROBLEM --time-limit T --output PLAN` (anytime: the
/// plan file ends up holding the best plan); kills the process if it
/// outlives the limit by 5 s. Stdout goes to `PLAN.stdout`, read for the
/// plan count and times.
pub fn run_tplan(
    tplan: &Path,
    domain: &Path,
    problem: &Path,
    time_limit: f64,
    plan_file: &Path,
) -> std::io::Result<RunOutcome> {
    let _ = std::fs::remove_file(plan_file);
    let stdout_file = plan_file.with_extension("stdout");
    let stdout = std::fs::File::create(&stdout_file)?;
    let t0 = Instant::now();
    let mut child = Command::new(tplan)
        .arg(domain)
        .arg(problem)
        .arg("--time-limit")
        .arg(format!("{time_limit}"))
        .arg("--output")
        .arg(plan_file)
        .stdout(Stdio::from(stdout))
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
    let times = std::fs::read_to_string(&stdout_file)
        .map(|s| PlanTimes::parse(&s))
        .unwrap_or_default();
    let _ = std::fs::remove_file(&stdout_file);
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
        times,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_headers_give_count_and_times() {
        let out = "; plan 1\n; time 0.010 s\n; metric = 3\n0.000: (a)  [1.000]\n\n\
                   ; plan 2\n; time 2.500 s\n; metric = 2\n0.000: (b)  [1.000]\n";
        let t = PlanTimes::parse(out);
        assert_eq!(t.plans, 2);
        assert_eq!(t.first_s, Some(0.01));
        assert_eq!(t.best_s, Some(2.5));
        assert_eq!(PlanTimes::parse(""), PlanTimes::default());
    }
}
