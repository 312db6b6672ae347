//! Validating every plan of a run: the built-in `validator` crate always, an external
//! validator command (e.g. VAL) optionally.

use serde::{Deserialize, Serialize};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// The metric direction of a problem (`minimize` without `:metric`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    #[default]
    Minimize,
    Maximize,
}

impl Direction {
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Minimize => "minimize",
            Direction::Maximize => "maximize",
        }
    }

    pub fn parse(text: &str) -> Option<Direction> {
        match text.trim() {
            "minimize" | "min" => Some(Direction::Minimize),
            "maximize" | "max" => Some(Direction::Maximize),
            _ => None,
        }
    }

    /// `a` is strictly better than `b`.
    pub fn better(self, a: f64, b: f64) -> bool {
        match self {
            Direction::Minimize => a < b,
            Direction::Maximize => a > b,
        }
    }
}

/// One validator's verdict on one plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// `Some(true)` valid, `Some(false)` invalid, `None` the validator could not judge.
    pub valid: Option<bool>,
    pub value: Option<f64>,
    pub reason: Option<String>,
}

impl Verdict {
    fn error(reason: String) -> Verdict {
        Verdict {
            valid: None,
            value: None,
            reason: Some(reason),
        }
    }
    fn invalid(reason: String) -> Verdict {
        Verdict {
            valid: Some(false),
            value: None,
            reason: Some(reason),
        }
    }
}

/// The metric direction of a problem file (minimise when it has no metric or does not load).
pub fn direction_of(domain: &Path, problem: &Path) -> Direction {
    match pddl::load::load(domain, Some(problem), &[]) {
        Ok(loaded) => loaded
            .problem
            .as_ref()
            .and_then(|p| p.metric())
            .map(|m| match m.direction {
                pddl::ast::Optimization::Maximize => Direction::Maximize,
                pddl::ast::Optimization::Minimize => Direction::Minimize,
            })
            .unwrap_or_default(),
        Err(_) => Direction::Minimize,
    }
}

/// Validates the plan file with the built-in validator (tolerance 0.001).
pub fn builtin(domain: &Path, problem: &Path, plan: &Path) -> Verdict {
    let loaded = match pddl::load::load(domain, Some(problem), &[plan.to_path_buf()]) {
        Ok(l) => l,
        Err(e) => {
            let first = e
                .diagnostics
                .iter()
                .find(|d| d.is_error())
                .map(|d| d.message.clone())
                .unwrap_or_default();
            // A plan that does not parse or names unknown actions is invalid; an input
            // the checker refuses cannot be judged.
            let plan_name = plan.display().to_string();
            let plan_id = e
                .sources
                .files()
                .iter()
                .position(|f| f.name == plan_name)
                .map(|i| pddl::FileId(i as u32));
            let in_plan = e
                .diagnostics
                .iter()
                .filter(|d| d.is_error())
                .any(|d| d.labels.iter().any(|l| Some(l.span.file) == plan_id));
            return if in_plan {
                Verdict::invalid(format!("plan rejected: {first}"))
            } else {
                Verdict::error(format!("input error: {first}"))
            };
        }
    };
    let (Some(problem), Some(plan)) = (
        loaded.problem.as_ref(),
        loaded.plans.first().and_then(|(_, ps)| ps.first()),
    ) else {
        return Verdict::invalid("no plan in the file".into());
    };
    match validator::validate_plan(
        &loaded.domain,
        problem,
        plan,
        &validator::Options::default(),
    ) {
        Ok(r) if r.is_valid() => Verdict {
            valid: Some(true),
            value: r.value(),
            reason: None,
        },
        Ok(r) if r.verdict == validator::Verdict::Error => {
            Verdict::invalid(r.failure_summary().unwrap_or_else(|| "error".into()))
        }
        Ok(r) => Verdict::invalid(r.failure_summary().unwrap_or_else(|| "invalid".into())),
        Err(e) => Verdict::error(format!("validator error: {e}")),
    }
}

/// Runs an external validator: `command` with `{domain} {problem} {plan}` placeholders,
/// or the three paths appended when it has none. The verdict is read from VAL's text
/// (`Plan valid`, `Final value: V`, `Plan failed`, `Goal not satisfied`, `Bad plan`),
/// else from the exit code (0 valid).
pub fn external(command: &str, domain: &Path, problem: &Path, plan: &Path) -> Verdict {
    let template = if command.contains("{plan}") {
        command.to_string()
    } else {
        format!("{command} {{domain}} {{problem}} {{plan}}")
    };
    let script = crate::planners::substitute(&template, domain, problem, plan);
    let child = Command::new("/bin/sh")
        .arg("-c")
        .arg(&script)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let child = match child {
        Ok(c) => c,
        Err(e) => return Verdict::error(format!("cannot run the validator: {e}")),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let pid = child.id();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    let output = match rx.recv_timeout(Duration::from_secs(120)) {
        Ok(Ok(o)) => o,
        Ok(Err(e)) => return Verdict::error(format!("validator: {e}")),
        Err(_) => {
            // SAFETY: signals the shell we started.
            unsafe {
                libc::kill(pid as libc::pid_t, libc::SIGKILL);
            }
            return Verdict::error("validator did not answer within 120 s".into());
        }
    };
    let text = String::from_utf8_lossy(&output.stdout).into_owned()
        + &String::from_utf8_lossy(&output.stderr);
    read_val_output(&text, output.status.code())
}

/// VAL's verdict from its text; the exit code when the text says nothing.
pub fn read_val_output(text: &str, exit_code: Option<i32>) -> Verdict {
    let value = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("Final value:"))
        .and_then(|v| v.trim().parse::<f64>().ok());
    let failure = text.lines().map(str::trim).find(|l| {
        l.starts_with("Plan failed")
            || l.starts_with("Goal not satisfied")
            || l.starts_with("Failed plans")
            || l.starts_with("Bad plan")
            || l.contains("unsatisfied precondition")
    });
    if let Some(f) = failure {
        return Verdict::invalid(f.to_string());
    }
    if text.lines().any(|l| l.trim() == "Plan valid") {
        return Verdict {
            valid: Some(true),
            value,
            reason: None,
        };
    }
    if text.contains("Error") || text.contains("error") {
        let line = text
            .lines()
            .find(|l| l.contains("rror"))
            .unwrap_or_default();
        return Verdict::error(line.trim().to_string());
    }
    match exit_code {
        Some(0) => Verdict {
            valid: Some(true),
            value,
            reason: None,
        },
        code => Verdict::invalid(format!("validator exit code {code:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_val_text() {
        let ok = read_val_output(
            "Checking plan: p\nPlan executed successfully\nPlan valid\nFinal value: 12.003\n",
            Some(0),
        );
        assert_eq!(ok.valid, Some(true));
        assert_eq!(ok.value, Some(12.003));
        let bad = read_val_output(
            "Plan failed because of unsatisfied precondition in: (a)\nPlan failed to execute\n",
            Some(0),
        );
        assert_eq!(bad.valid, Some(false));
        // VAL exits 0 on a bad plan file: the text decides.
        assert_eq!(
            read_val_output("Bad plan description!\n", Some(0)).valid,
            Some(false)
        );
        assert_eq!(read_val_output("", Some(1)).valid, Some(false));
        assert_eq!(
            read_val_output("Error occurred in validation attempt\n", Some(0)).valid,
            None
        );
    }

    #[test]
    fn direction_comparisons() {
        assert!(Direction::Minimize.better(1.0, 2.0));
        assert!(Direction::Maximize.better(2.0, 1.0));
        assert_eq!(Direction::parse("maximize"), Some(Direction::Maximize));
    }
}
