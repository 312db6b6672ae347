//! Planner configurations: the built-in ones and external commands.
//!
//! `--planner tplan` / `--planner tplan-first` name a built-in configuration, run as a
//! child process of the current `tplan` executable (so the limits apply to a process
//! tree exactly as for an external planner). `--planner NAME=CMD` runs `CMD` through
//! `/bin/sh -c` after replacing `{domain}`, `{problem}` and `{plan}` by shell-quoted
//! paths. Without `{plan}`, plans are read from standard output (OPTIC/POPF style);
//! with it, from the file `{plan}` or the numbered files `{plan}_1.SOL`, `{plan}_2.SOL`,
//! ... (LPG-td), see [`crate::extract`].

use std::path::{Path, PathBuf};

/// The built-in configurations.
pub const BUILTIN: [&str; 2] = ["tplan", "tplan-first"];

/// How to start one planner.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlannerKind {
    /// tplan itself; `first` stops at the first plan.
    Builtin { first: bool },
    /// A shell command with placeholders.
    External { command: String },
}

/// A named planner of a campaign.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlannerSpec {
    pub name: String,
    pub kind: PlannerKind,
}

/// A `--planner` value that cannot be used.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum PlannerError {
    #[error("unknown built-in planner `{0}` (built-in: tplan, tplan-first; an external planner is NAME=COMMAND)")]
    UnknownBuiltin(String),
    #[error("planner `{0}`: the name may only hold letters, digits, `-`, `_` and `.`")]
    BadName(String),
    #[error("planner `{0}`: empty command")]
    EmptyCommand(String),
    #[error("planner `{0}`: the command has neither `{{domain}}` nor `{{problem}}`")]
    NoPlaceholders(String),
    #[error("planner `{0}` is given twice")]
    Duplicate(String),
}

impl PlannerSpec {
    /// Parses `tplan`, `tplan-first` or `NAME=COMMAND`.
    pub fn parse(text: &str) -> Result<PlannerSpec, PlannerError> {
        let Some((name, command)) = text.split_once('=') else {
            return match text.trim() {
                "tplan" => Ok(PlannerSpec::builtin("tplan", false)),
                "tplan-first" => Ok(PlannerSpec::builtin("tplan-first", true)),
                other => Err(PlannerError::UnknownBuiltin(other.to_string())),
            };
        };
        let name = name.trim();
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        {
            return Err(PlannerError::BadName(name.to_string()));
        }
        let command = command.trim();
        if command.is_empty() {
            return Err(PlannerError::EmptyCommand(name.to_string()));
        }
        if let Some(builtin) = command.strip_prefix("builtin:") {
            let mut spec = PlannerSpec::parse(builtin)?;
            spec.name = name.to_string();
            return Ok(spec);
        }
        if !command.contains("{domain}") && !command.contains("{problem}") {
            return Err(PlannerError::NoPlaceholders(name.to_string()));
        }
        Ok(PlannerSpec {
            name: name.to_string(),
            kind: PlannerKind::External {
                command: command.to_string(),
            },
        })
    }

    fn builtin(name: &str, first: bool) -> PlannerSpec {
        PlannerSpec {
            name: name.to_string(),
            kind: PlannerKind::Builtin { first },
        }
    }

    /// Plans come from the `{plan}` file(s) rather than standard output.
    pub fn writes_plan_files(&self) -> bool {
        match &self.kind {
            PlannerKind::Builtin { .. } => false,
            PlannerKind::External { command } => command.contains("{plan}"),
        }
    }

    /// The exit codes follow `docs/exit-codes.md` (tplan's own).
    pub fn is_builtin(&self) -> bool {
        matches!(self.kind, PlannerKind::Builtin { .. })
    }
}

/// Parses every `--planner` value; none gives the built-in `tplan`.
pub fn parse_planners(values: &[String]) -> Result<Vec<PlannerSpec>, PlannerError> {
    if values.is_empty() {
        return Ok(vec![PlannerSpec::builtin("tplan", false)]);
    }
    let mut out: Vec<PlannerSpec> = Vec::new();
    for v in values {
        let spec = PlannerSpec::parse(v)?;
        if out.iter().any(|p| p.name == spec.name) {
            return Err(PlannerError::Duplicate(spec.name));
        }
        out.push(spec);
    }
    Ok(out)
}

/// What a run needs to build its command line.
pub struct Invocation<'a> {
    pub domain: &'a Path,
    pub problem: &'a Path,
    pub plan: &'a Path,
    pub time_limit_s: f64,
    pub memory_limit_mb: Option<u64>,
    /// The `tplan` executable for built-in planners.
    pub tplan: &'a Path,
}

/// The program and arguments to run.
pub fn command_line(spec: &PlannerSpec, inv: &Invocation<'_>) -> (PathBuf, Vec<String>) {
    match &spec.kind {
        PlannerKind::Builtin { first } => {
            let mut args = vec![
                inv.domain.display().to_string(),
                inv.problem.display().to_string(),
                "--time-limit".into(),
                format!("{}", inv.time_limit_s),
                "-o".into(),
                inv.plan.display().to_string(),
            ];
            if let Some(mb) = inv.memory_limit_mb {
                args.push("--memory-limit".into());
                args.push(mb.to_string());
            }
            if *first {
                args.push("--first".into());
            }
            (inv.tplan.to_path_buf(), args)
        }
        PlannerKind::External { command } => (
            PathBuf::from("/bin/sh"),
            vec![
                "-c".into(),
                substitute(command, inv.domain, inv.problem, inv.plan),
            ],
        ),
    }
}

/// Replaces the placeholders by shell-quoted paths.
pub fn substitute(template: &str, domain: &Path, problem: &Path, plan: &Path) -> String {
    let quote = |p: &Path| {
        let s = p.display().to_string();
        shlex::try_quote(&s).map(|q| q.into_owned()).unwrap_or(s)
    };
    template
        .replace("{domain}", &quote(domain))
        .replace("{problem}", &quote(problem))
        .replace("{plan}", &quote(plan))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_and_external_specs() {
        assert_eq!(
            PlannerSpec::parse("tplan-first").unwrap().kind,
            PlannerKind::Builtin { first: true }
        );
        let lpg =
            PlannerSpec::parse("lpg=lpg -o {domain} -f {problem} -n 1000 -out {plan}").unwrap();
        assert_eq!(lpg.name, "lpg");
        assert!(lpg.writes_plan_files());
        let optic = PlannerSpec::parse("optic=optic-clp {domain} {problem}").unwrap();
        assert!(!optic.writes_plan_files());
        assert_eq!(
            PlannerSpec::parse("fast=builtin:tplan-first").unwrap(),
            PlannerSpec {
                name: "fast".into(),
                kind: PlannerKind::Builtin { first: true }
            }
        );
        assert!(matches!(
            PlannerSpec::parse("lama"),
            Err(PlannerError::UnknownBuiltin(_))
        ));
        assert!(matches!(
            PlannerSpec::parse("a b=x {domain}"),
            Err(PlannerError::BadName(_))
        ));
        assert!(matches!(
            PlannerSpec::parse("x=run-something"),
            Err(PlannerError::NoPlaceholders(_))
        ));
        assert!(matches!(
            parse_planners(&["tplan".into(), "tplan".into()]),
            Err(PlannerError::Duplicate(_))
        ));
        assert_eq!(
            substitute(
                "p {domain} {problem} {plan}",
                Path::new("/a b/d.pddl"),
                Path::new("p.pddl"),
                Path::new("x")
            ),
            "p '/a b/d.pddl' p.pddl x"
        );
    }
}
