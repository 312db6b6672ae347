//! Recorded runs of other planners (`--baseline NAME=CSV`): the oracle's
//! `optic-baseline.csv`, `lpg-baseline.csv`, ... put beside the planners run here.
//!
//! Columns read (by header name): `folder`, `problem`, `status`, `plans`,
//! `valid_plans` (else all plans of a solved row count as valid when it has a value),
//! `first_plan_s`, `best_val_value`, `best_plan_time_s`. Statuses map to ours:
//! `solved` (with a value; without one: `invalid-only`), `invalid-only`,
//! `timeout-no-plan` → timeout, `unsupported`, `crash`, `no-plan`; `not-run` rows are
//! skipped. A recorded run has at most two plan records (the first valid plan and the
//! best one): its anytime curve is coarser than a live run's.

use crate::record::{PlanRecord, RunRecord, Status};
use crate::validate::{Direction, Verdict};
use std::collections::HashMap;
use std::path::Path;

/// A CSV table with a header line; quoted fields allowed.
#[derive(Clone, Debug, Default)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// Splits one CSV line (RFC 4180 quotes, no embedded newlines).
pub fn split_csv_line(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut field)),
            c => field.push(c),
        }
    }
    out.push(field);
    out
}

pub fn read_table(path: &Path) -> std::io::Result<Table> {
    let text = std::fs::read_to_string(path)?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .map(|h| {
            split_csv_line(h)
                .into_iter()
                .map(|s| s.trim().to_string())
                .collect()
        })
        .unwrap_or_default();
    Ok(Table {
        header,
        rows: lines.map(split_csv_line).collect(),
    })
}

/// A baseline file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum BaselineError {
    #[error("`{path}`: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("`{0}`: a baseline needs `folder`, `problem` and `status` columns")]
    Header(std::path::PathBuf),
    #[error("a baseline is NAME=CSV, got `{0}`")]
    Syntax(String),
}

/// Parses `NAME=CSV`.
pub fn parse_baseline_arg(text: &str) -> Result<(String, std::path::PathBuf), BaselineError> {
    match text.split_once('=') {
        Some((name, path)) if !name.trim().is_empty() && !path.trim().is_empty() => {
            Ok((name.trim().to_string(), path.trim().into()))
        }
        _ => Err(BaselineError::Syntax(text.to_string())),
    }
}

/// The recorded runs of `planner` on the `instances` (keys `folder/problem` with their
/// metric direction); rows for other instances are ignored.
pub fn read_baseline(
    planner: &str,
    path: &Path,
    instances: &HashMap<String, Direction>,
    time_limit_s: f64,
) -> Result<Vec<RunRecord>, BaselineError> {
    let table = read_table(path).map_err(|source| BaselineError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let (Some(folder), Some(problem), Some(status)) = (
        table.column("folder"),
        table.column("problem"),
        table.column("status"),
    ) else {
        return Err(BaselineError::Header(path.to_path_buf()));
    };
    let num = |row: &Vec<String>, name: &str| {
        table
            .column(name)
            .and_then(|c| row.get(c))
            .and_then(|v| v.trim().parse::<f64>().ok())
    };
    let text = |row: &Vec<String>, col: usize| {
        row.get(col)
            .map(|s| s.trim().to_string())
            .unwrap_or_default()
    };
    let mut out = Vec::new();
    for row in &table.rows {
        let (f, p, s) = (text(row, folder), text(row, problem), text(row, status));
        let key = format!("{f}/{p}");
        let Some(&direction) = instances.get(&key) else {
            continue;
        };
        let value = num(row, "best_val_value");
        let first = num(row, "first_plan_s");
        let best_at = num(row, "best_plan_time_s");
        let plans = num(row, "plans").unwrap_or(0.0) as usize;
        let valid = num(row, "valid_plans").map(|v| v as usize);
        let status = match s.as_str() {
            "solved" if value.is_some() => Status::Solved,
            "solved" | "invalid-only" => Status::InvalidOnly,
            "timeout-no-plan" | "timeout" => Status::Timeout,
            "unsupported" => Status::Unsupported,
            "crash" => Status::Crash,
            "no-plan" => Status::NoPlan,
            "memout" => Status::Memout,
            "not-run" => continue,
            _ => Status::Error,
        };
        let mut record = RunRecord {
            planner: planner.to_string(),
            folder: f,
            problem: p,
            status,
            exit_code: None,
            signal: None,
            killed: None,
            time_limit_s,
            memory_limit_mb: None,
            wall_s: time_limit_s,
            cpu_s: 0.0,
            peak_mb: 0.0,
            direction,
            plans: Vec::new(),
            valid_plans: 0,
            invalid_plans: 0,
            first_plan_s: None,
            best_value: None,
            best_plan_s: None,
            note: table
                .column("note")
                .map(|c| text(row, c))
                .unwrap_or_default(),
            recorded: true,
        };
        let verdict = |valid: bool, value: Option<f64>| Verdict {
            valid: Some(valid),
            value,
            reason: (!valid).then(|| "recorded as invalid".to_string()),
        };
        let plan = |index: usize, t: Option<f64>, v: Verdict| PlanRecord {
            index,
            found_s: t,
            file: String::new(),
            builtin: v,
            external: None,
        };
        if status == Status::Solved {
            match best_at {
                Some(bt) if first.is_some_and(|ft| bt > ft) => {
                    record.plans.push(plan(1, first, verdict(true, None)));
                    record.plans.push(plan(2, Some(bt), verdict(true, value)));
                }
                _ => record
                    .plans
                    .push(plan(1, first.or(best_at), verdict(true, value))),
            }
        }
        record.summarise_plans();
        // Keep the counts the file states (it saw every plan).
        if let Some(v) = valid {
            record.valid_plans = v;
            record.invalid_plans = plans.saturating_sub(v);
        } else if status == Status::Solved {
            record.valid_plans = plans.max(record.valid_plans);
        } else if status == Status::InvalidOnly {
            record.invalid_plans = plans;
        }
        out.push(record);
    }
    Ok(out)
}
