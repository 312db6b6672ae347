//! `tplan validate DOMAIN PROBLEM PLAN...`: VAL-compatible plan validation.
//!
//! Every plan of every plan file is validated; the reports are printed (text
//! or `--json`), then ranked by value in the metric's direction. Exit code:
//! 0 every plan valid, 1 some plan invalid, 3 input error, 4 unsupported feature.

use crate::exit::Code;
use clap::Args;
use pddl::{FileId, SourceMap};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use validator::{Options, PlanReport, ValidateError};

#[derive(Args)]
pub struct ValidateArgs {
    /// Domain file.
    pub domain: PathBuf,
    /// Problem file.
    pub problem: PathBuf,
    /// Plan files (each may hold several plans).
    #[arg(required = true)]
    pub plans: Vec<PathBuf>,
    /// Tolerance ε: events within ε/10 are simultaneous, durations match within ε (VAL's -t).
    #[arg(short = 't', long = "tolerance", default_value_t = 0.001)]
    pub tolerance: f64,
    /// Print the happening-by-happening trace (state changes).
    #[arg(short = 'v', long)]
    pub verbose: bool,
    /// One JSON object per plan (a JSON array on stdout).
    #[arg(long)]
    pub json: bool,
    /// Write a Gantt chart (SVG); with several plans, `NAME.N.svg` per plan.
    #[arg(long, value_name = "FILE.svg")]
    pub gantt: Option<PathBuf>,
}

fn gantt_path(base: &Path, index: usize, total: usize) -> PathBuf {
    if total <= 1 {
        return base.to_path_buf();
    }
    let stem = base
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "gantt".into());
    let ext = base
        .extension()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "svg".into());
    base.with_file_name(format!("{stem}.{}.{ext}", index + 1))
}

pub fn run(args: ValidateArgs) -> anyhow::Result<ExitCode> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        eprintln!("error: the tolerance must be a non-negative number");
        return Ok(Code::Usage.into());
    }
    let mut loaded = match pddl::load::load(&args.domain, Some(&args.problem), &[]) {
        Ok(l) => l,
        Err(e) => {
            eprint!("{}", pddl::render::render(&e.diagnostics, &e.sources));
            return Ok(Code::InputError.into());
        }
    };
    if !loaded.warnings.is_empty() && !args.json {
        eprint!(
            "{}",
            pddl::render::render(&loaded.warnings, &loaded.sources)
        );
    }
    // The texts move out of `loaded` (a copy of a large problem file would
    // cost its size again in page faults).
    let mut sources: SourceMap = std::mem::take(&mut loaded.sources);
    let Some(problem) = loaded.problem.as_ref() else {
        anyhow::bail!("no problem was loaded");
    };
    // Plan files are parsed here (syntax errors are input errors); what the
    // steps mean (unknown actions, wrong arguments) is judged by the validator.
    let mut plans: Vec<(String, FileId, pddl::ast::Plan)> = Vec::new();
    let mut bad_input = false;
    for path in &args.plans {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: cannot read {}: {e}", path.display());
                bad_input = true;
                continue;
            }
        };
        let id = sources.add(path.display().to_string(), text);
        let text = sources.get(id).map_or("", |f| f.text.as_str());
        match pddl::parse::parse_plans(text, id) {
            Ok(ps) => {
                let n = ps.len();
                for (k, p) in ps.into_iter().enumerate() {
                    let name = if n > 1 {
                        format!("{} (plan {})", path.display(), k + 1)
                    } else {
                        path.display().to_string()
                    };
                    plans.push((name, id, p));
                }
            }
            Err(d) => {
                eprint!("{}", pddl::render::render(&d, &sources));
                bad_input = true;
            }
        }
    }
    if bad_input {
        return Ok(Code::InputError.into());
    }
    let opts = Options {
        tolerance: args.tolerance,
        verbose_trace: args.verbose,
    };
    let mut reports: Vec<(String, PlanReport)> = Vec::new();
    for (name, _, plan) in &plans {
        match validator::validate_plan(&loaded.domain, problem, plan, &opts) {
            Ok(r) => reports.push((name.clone(), r)),
            Err(ValidateError::Unsupported { feature }) => {
                eprintln!("error: unsupported feature: {feature}");
                return Ok(Code::Unsupported.into());
            }
            Err(e) => {
                eprintln!("error: {e}");
                return Ok(Code::InputError.into());
            }
        }
    }
    let total = reports.len();
    if let Some(base) = &args.gantt {
        for (i, (name, r)) in reports.iter().enumerate() {
            let path = gantt_path(base, i, total);
            pddl::output::write_atomically(&path, validator::gantt::render(r, name).as_bytes())
                .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        }
    }
    if args.json {
        let arr: Vec<serde_json::Value> = reports
            .iter()
            .map(|(n, r)| validator::json::to_value(r, n))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Array(arr))?
        );
    } else {
        for (name, r) in &reports {
            print!("{}", validator::text::render(r, name, Some(&sources)));
            println!();
        }
        if total > 1 {
            print!("{}", validator::text::ranking(&reports, problem));
        }
    }
    let all_valid = reports.iter().all(|(_, r)| r.is_valid());
    // The process ends now: the operating system takes the trees, texts and
    // reports back whole, faster than freeing them node by node (on a large
    // problem the frees were a tenth of the run).
    std::mem::forget((reports, plans, sources, loaded));
    Ok(if all_valid {
        Code::Success.into()
    } else {
        Code::PlanInvalid.into()
    })
}
