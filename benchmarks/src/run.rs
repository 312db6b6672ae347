//! One run: a planner on an instance, under limits, every plan validated.

use crate::child::{run_limited, ChildOutcome, Killed, Limits};
use crate::extract::{plans_from_files, plans_from_lines};
use crate::planners::{command_line, Invocation, PlannerSpec};
use crate::record::{PlanRecord, RunRecord, Status};
use crate::suite::Instance;
use crate::validate;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::SystemTime;

/// What every run of a campaign shares.
#[derive(Clone, Debug)]
pub struct RunSettings {
    pub limits: Limits,
    /// The `tplan` executable the built-in planners run as.
    pub tplan: PathBuf,
    /// `--validator CMD`.
    pub validator: Option<String>,
    /// The campaign's output folder; run files go under `runs/`.
    pub out: PathBuf,
    /// Raised on SIGINT / SIGTERM: the running process trees are killed.
    pub stop: Arc<AtomicBool>,
}

/// `runs/PLANNER/FOLDER/PROBLEM-STEM`, relative to the output folder.
pub fn run_dir(planner: &str, instance: &Instance) -> PathBuf {
    let stem = Path::new(&instance.problem)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| instance.problem.clone());
    Path::new("runs")
        .join(planner)
        .join(&instance.folder)
        .join(stem)
}

/// Runs `planner` on `instance` and validates every plan it produced.
pub fn run_one(spec: &PlannerSpec, instance: &Instance, settings: &RunSettings) -> RunRecord {
    let rel_dir = run_dir(&spec.name, instance);
    let dir = settings.out.join(&rel_dir);
    let direction = validate::direction_of(&instance.domain_path, &instance.problem_path);
    let mut record = RunRecord {
        planner: spec.name.clone(),
        folder: instance.folder.clone(),
        problem: instance.problem.clone(),
        status: Status::Error,
        exit_code: None,
        signal: None,
        killed: None,
        time_limit_s: settings.limits.time_s,
        memory_limit_mb: settings.limits.memory_mb,
        wall_s: 0.0,
        cpu_s: 0.0,
        peak_mb: 0.0,
        direction,
        plans: Vec::new(),
        valid_plans: 0,
        invalid_plans: 0,
        first_plan_s: None,
        best_value: None,
        best_plan_s: None,
        note: String::new(),
        recorded: false,
    };
    if let Err(e) = std::fs::remove_dir_all(&dir) {
        if e.kind() != std::io::ErrorKind::NotFound {
            record.note = format!("cannot clear `{}`: {e}", dir.display());
            return record;
        }
    }
    if let Err(e) = std::fs::create_dir_all(&dir) {
        record.note = format!("cannot create `{}`: {e}", dir.display());
        return record;
    }
    let abs = |p: &Path| p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
    let (domain, problem) = (abs(&instance.domain_path), abs(&instance.problem_path));
    let plan = abs(&dir).join("plan");
    let (program, args) = command_line(
        spec,
        &Invocation {
            domain: &domain,
            problem: &problem,
            plan: &plan,
            time_limit_s: settings.limits.time_s,
            memory_limit_mb: settings.limits.memory_mb,
            tplan: &settings.tplan,
        },
    );
    let started = SystemTime::now();
    let child = match run_limited(
        &program,
        &args,
        &dir,
        settings.limits,
        (&dir.join("stdout.log"), &dir.join("stderr.log")),
        &settings.stop,
    ) {
        Ok(c) => c,
        Err(e) => {
            record.note = format!("cannot start `{}`: {e}", program.display());
            return record;
        }
    };
    let found = if spec.writes_plan_files() {
        plans_from_files(&plan, started)
    } else {
        plans_from_lines(&child.stdout)
    };
    for (i, p) in found.iter().enumerate() {
        let name = format!("found-{}.plan", i + 1);
        let file = dir.join(&name);
        if let Err(e) = std::fs::write(&file, &p.text) {
            record.note = format!("cannot write `{}`: {e}", file.display());
            continue;
        }
        let builtin = validate::builtin(&domain, &problem, &file);
        let external = settings
            .validator
            .as_deref()
            .map(|cmd| validate::external(cmd, &domain, &problem, &file));
        record.plans.push(PlanRecord {
            index: i + 1,
            found_s: p.found_s,
            file: rel_dir.join(&name).to_string_lossy().into_owned(),
            builtin,
            external,
        });
    }
    fill_from_child(&mut record, &child, spec.is_builtin());
    record
}

/// Status, times and note from the process outcome and the validated plans.
fn fill_from_child(record: &mut RunRecord, child: &ChildOutcome, builtin: bool) {
    record.exit_code = child.exit_code;
    record.signal = child.signal;
    record.killed = child.killed;
    record.wall_s = child.wall_s;
    record.cpu_s = child.cpu_s;
    record.peak_mb = child.peak_mb;
    record.summarise_plans();
    let limit = record.time_limit_s;
    let near_memory_limit = record
        .memory_limit_mb
        .is_some_and(|mb| child.peak_mb >= 0.8 * mb as f64);
    record.status = if record.valid_plans > 0 {
        Status::Solved
    } else if !record.plans.is_empty() {
        Status::InvalidOnly
    } else if let Some(k) = child.killed {
        match k {
            Killed::Time => Status::Timeout,
            Killed::Memory => Status::Memout,
        }
    } else if child.signal == Some(libc::SIGXCPU) {
        Status::Timeout
    } else if builtin {
        match child.exit_code {
            Some(10) => Status::Unsolvable,
            Some(11) if child.wall_s >= 0.9 * limit => Status::Timeout,
            Some(11) if near_memory_limit => Status::Memout,
            Some(11) | Some(0) => Status::NoPlan,
            Some(4) => Status::Unsupported,
            Some(3) => Status::InputError,
            _ if near_memory_limit => Status::Memout,
            _ => Status::Crash,
        }
    } else {
        match child.exit_code {
            Some(0) => Status::NoPlan,
            _ if near_memory_limit => Status::Memout,
            _ => Status::Crash,
        }
    };
    let stderr_line = child
        .stderr_tail
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or_default()
        .to_string();
    let first_invalid = record.plans.iter().find(|p| p.is_invalid());
    record.note = match (first_invalid, &child.signal) {
        (Some(p), _) => format!("plan {} INVALID: {}", p.index, p.reason()),
        (None, Some(sig)) if child.killed.is_none() => format!("signal {sig}; {stderr_line}"),
        _ if !record.note.is_empty() => record.note.clone(),
        _ => stderr_line,
    };
    if record.note.len() > 300 {
        let mut cut = 300;
        while !record.note.is_char_boundary(cut) {
            cut -= 1;
        }
        record.note.truncate(cut);
    }
}
