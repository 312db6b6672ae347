//! One row per run: what `runs.jsonl` and `runs.csv` hold.

use crate::child::Killed;
use crate::validate::{Direction, Verdict};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// At least one valid plan.
    Solved,
    /// Plans, none of them valid.
    InvalidOnly,
    /// No plan within the time limit.
    Timeout,
    /// No plan within the memory limit.
    Memout,
    /// The planner proved the problem unsolvable (tplan's exit 10).
    Unsolvable,
    /// The planner refused the input (tplan's exit 4).
    Unsupported,
    /// The input did not load (tplan's exit 3).
    InputError,
    /// The planner stopped by itself without a plan.
    NoPlan,
    /// Abnormal end (a signal, an unexpected exit code) without a plan.
    Crash,
    /// The runner could not start the planner.
    Error,
}

impl Status {
    pub const ALL: [Status; 10] = [
        Status::Solved,
        Status::InvalidOnly,
        Status::Timeout,
        Status::Memout,
        Status::Unsolvable,
        Status::Unsupported,
        Status::InputError,
        Status::NoPlan,
        Status::Crash,
        Status::Error,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::InvalidOnly => "invalid-only",
            Status::Timeout => "timeout",
            Status::Memout => "memout",
            Status::Unsolvable => "unsolvable",
            Status::Unsupported => "unsupported",
            Status::InputError => "input-error",
            Status::NoPlan => "no-plan",
            Status::Crash => "crash",
            Status::Error => "error",
        }
    }
}

/// One plan of a run, with its verdicts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanRecord {
    /// 1 for the first plan of the run.
    pub index: usize,
    /// Seconds since the planner started.
    pub found_s: Option<f64>,
    /// The plan file, relative to the output folder.
    pub file: String,
    /// The built-in validator's verdict.
    pub builtin: Verdict,
    /// The `--validator` command's verdict.
    pub external: Option<Verdict>,
}

impl PlanRecord {
    /// Valid for the built-in validator (or, when it could not judge, the external
    /// one) and not rejected by the external validator.
    pub fn is_valid(&self) -> bool {
        let external = self.external.as_ref().and_then(|v| v.valid);
        match self.builtin.valid {
            Some(true) => external != Some(false),
            Some(false) => false,
            None => external == Some(true),
        }
    }

    /// Rejected by either validator.
    pub fn is_invalid(&self) -> bool {
        self.builtin.valid == Some(false)
            || self.external.as_ref().and_then(|v| v.valid) == Some(false)
    }

    /// The metric value of a valid plan.
    pub fn value(&self) -> Option<f64> {
        if !self.is_valid() {
            return None;
        }
        self.builtin
            .value
            .or_else(|| self.external.as_ref().and_then(|v| v.value))
    }

    /// Why the plan is invalid (the first validator that says so).
    pub fn reason(&self) -> String {
        let from = |v: &Verdict, who: &str| {
            (v.valid == Some(false))
                .then(|| format!("{who}: {}", v.reason.clone().unwrap_or_default()))
        };
        from(&self.builtin, "validator")
            .or_else(|| self.external.as_ref().and_then(|v| from(v, "external")))
            .unwrap_or_default()
    }
}

/// One run: a planner on an instance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub planner: String,
    pub folder: String,
    pub problem: String,
    pub status: Status,
    pub exit_code: Option<i32>,
    pub signal: Option<i32>,
    /// Stopped by the runner at a limit.
    pub killed: Option<Killed>,
    pub time_limit_s: f64,
    pub memory_limit_mb: Option<u64>,
    pub wall_s: f64,
    pub cpu_s: f64,
    /// Peak resident memory of the process tree, MB.
    pub peak_mb: f64,
    pub direction: Direction,
    pub plans: Vec<PlanRecord>,
    pub valid_plans: usize,
    pub invalid_plans: usize,
    /// Seconds to the first valid plan.
    pub first_plan_s: Option<f64>,
    /// The best metric value among the valid plans.
    pub best_value: Option<f64>,
    /// Seconds to the plan with the best value.
    pub best_plan_s: Option<f64>,
    /// A reason for the status (a stderr line, the first invalid plan's failure).
    pub note: String,
    /// Read from a recorded baseline (`--baseline`), not run here.
    #[serde(default)]
    pub recorded: bool,
}

impl RunRecord {
    /// `folder/problem`.
    pub fn instance(&self) -> String {
        format!("{}/{}", self.folder, self.problem)
    }

    /// (planner, instance): unique within a campaign.
    pub fn key(&self) -> (String, String) {
        (self.planner.clone(), self.instance())
    }

    /// Fills the plan counts, first/best values and times from `plans`.
    pub fn summarise_plans(&mut self) {
        self.valid_plans = self.plans.iter().filter(|p| p.is_valid()).count();
        self.invalid_plans = self.plans.iter().filter(|p| p.is_invalid()).count();
        self.first_plan_s = self
            .plans
            .iter()
            .filter(|p| p.is_valid())
            .map(|p| p.found_s.unwrap_or(self.wall_s))
            .reduce(f64::min);
        self.best_value = None;
        self.best_plan_s = None;
        for p in self.plans.iter().filter(|p| p.is_valid()) {
            if let Some(v) = p.value() {
                if self.best_value.is_none_or(|b| self.direction.better(v, b)) {
                    self.best_value = Some(v);
                    self.best_plan_s = Some(p.found_s.unwrap_or(self.wall_s));
                }
            }
        }
    }
}

/// A `runs.jsonl` that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("`{path}`: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:{line}: not a run record: {message}")]
    Parse {
        path: std::path::PathBuf,
        line: usize,
        message: String,
    },
}

/// The records of a `runs.jsonl`. A last line cut short (an interrupted run) is
/// dropped; any other bad line is an error.
pub fn read_jsonl(path: &Path) -> Result<Vec<RunRecord>, RecordError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(source) => {
            return Err(RecordError::Io {
                path: path.to_path_buf(),
                source,
            })
        }
    };
    let lines: Vec<&str> = text.lines().collect();
    let complete = text.ends_with('\n');
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<RunRecord>(line) {
            Ok(r) => out.push(r),
            Err(_) if i + 1 == lines.len() && !complete => {}
            Err(e) => {
                return Err(RecordError::Parse {
                    path: path.to_path_buf(),
                    line: i + 1,
                    message: e.to_string(),
                })
            }
        }
    }
    Ok(out)
}

/// One JSON line.
pub fn jsonl_line(record: &RunRecord) -> String {
    serde_json::to_string(record).unwrap_or_default() + "\n"
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace(['\n', '\r'], " "))
    } else {
        s.to_string()
    }
}

fn opt<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map(|x| x.to_string()).unwrap_or_default()
}

/// The CSV header of `runs.csv`.
pub const CSV_HEADER: &str = "planner,folder,problem,status,exit_code,signal,killed,wall_s,cpu_s,peak_mb,plans,valid_plans,invalid_plans,first_plan_s,best_value,best_plan_s,direction,time_limit_s,memory_limit_mb,recorded,note";

/// `runs.csv`: one row per run.
pub fn csv(records: &[RunRecord]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for r in records {
        let killed = r.killed.map(|k| match k {
            Killed::Time => "time",
            Killed::Memory => "memory",
        });
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.3},{:.3},{:.1},{},{},{},{},{},{},{},{},{},{},{}",
            csv_field(&r.planner),
            csv_field(&r.folder),
            csv_field(&r.problem),
            r.status.as_str(),
            opt(r.exit_code),
            opt(r.signal),
            opt(killed),
            r.wall_s,
            r.cpu_s,
            r.peak_mb,
            r.plans.len(),
            r.valid_plans,
            r.invalid_plans,
            opt(r.first_plan_s.map(|t| format!("{t:.3}"))),
            opt(r.best_value),
            opt(r.best_plan_s.map(|t| format!("{t:.3}"))),
            r.direction.as_str(),
            r.time_limit_s,
            opt(r.memory_limit_mb),
            r.recorded,
            csv_field(&r.note),
        );
    }
    out
}
