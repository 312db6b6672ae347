//! `tplan ground DOMAIN PROBLEM`: ground a problem and report the ground
//! task's size and the time of every grounding phase (`--dump`: the whole
//! task; `--json`: the statistics as JSON).
//!
//! Exit codes (docs/exit-codes.md): 0 grounded; 3 input error (parse, check,
//! undefined names, unstratifiable derived predicates); 4 unsupported
//! feature or non-linear expression; 10 unsolvable (a goal is unreachable in
//! the delete relaxation); 11 time limit or size cap reached.

use crate::exit::Code;
use clap::Args;
use pddl::load::{load, LoadError};
use pddl::{render, Diagnostic, SourceMap};
use planner::ground::{ground, GroundError, GroundOptions, GroundStats};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(Args)]
pub struct GroundArgs {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file.
    pub problem: PathBuf,
    /// Print the ground task (facts, variables, actions, timeline, axioms, goal, metric).
    #[arg(long)]
    pub dump: bool,
    /// Print the statistics as JSON.
    #[arg(long)]
    pub json: bool,
    /// Stop grounding after this many seconds.
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f64>,
    /// Refuse tasks with more ground actions (and reached atoms) than this.
    #[arg(long, value_name = "N")]
    pub max_actions: Option<usize>,
    /// Refuse, before building them, ground actions that would need more
    /// memory than this (MB; default: the memory available, `MemAvailable`).
    #[arg(long, value_name = "MB")]
    pub memory_limit: Option<u64>,
}

pub fn run(args: GroundArgs) -> anyhow::Result<ExitCode> {
    let t0 = Instant::now();
    let loaded = match load(&args.domain, Some(&args.problem), &[]) {
        Ok(l) => l,
        Err(LoadError {
            sources,
            diagnostics,
        }) => {
            eprint!("{}", render::render(&diagnostics, &sources));
            return Ok(Code::InputError.into());
        }
    };
    let parse_s = t0.elapsed().as_secs_f64();
    eprint!("{}", render::render(&loaded.warnings, &loaded.sources));
    let Some(problem) = &loaded.problem else {
        anyhow::bail!("no problem was loaded");
    };
    let deadline = match args.time_limit {
        Some(s) if s.is_finite() && s >= 0.0 => Some(t0 + Duration::from_secs_f64(s)),
        Some(s) => anyhow::bail!("--time-limit must be a non-negative number of seconds, not {s}"),
        None => None,
    };
    let opts = GroundOptions {
        deadline,
        max_ground_actions: args.max_actions,
        max_bytes: args
            .memory_limit
            .map(|mb| (mb as usize).saturating_mul(1 << 20))
            .or_else(planner::ground::available_memory),
        cancel: None,
    };
    match ground(&loaded.domain, problem, &opts) {
        Ok(g) => {
            if args.json {
                let v = serde_json::json!({
                    "domain": g.task.domain_name,
                    "problem": g.task.problem_name,
                    "parse_s": parse_s,
                    "stats": g.stats,
                });
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                print!(
                    "{}",
                    stats_text(&g.task.domain_name, &g.task.problem_name, parse_s, &g.stats)
                );
            }
            if args.dump {
                print!("{}", g.task.dump());
            }
            // The process ends here: freeing a task of millions of actions
            // one by one would cost a tenth of the run for nothing.
            std::mem::forget(g);
            Ok(Code::Success.into())
        }
        Err(e) => {
            eprint!("{}", render_error(&e, &loaded.sources));
            Ok(exit_code(&e).into())
        }
    }
}

/// The exit code of a grounding failure: the pipeline's mapping, so that
/// `tplan ground` and `tplan plan` agree.
fn exit_code(e: &GroundError) -> Code {
    let status = planner::pipeline::ground_status(e);
    Code::from(planner::pipeline::Outcome::status_exit_kind(&status))
}

/// A grounding error as a rendered diagnostic (with a snippet when it has a span).
fn render_error(e: &GroundError, sources: &SourceMap) -> String {
    let code = match e {
        GroundError::Unsupported { .. } => "G0001",
        GroundError::Unsolvable { .. } => "G0002",
        GroundError::NonLinear { .. } => "G0003",
        GroundError::Unstratifiable { .. } => "G0004",
        GroundError::Undefined { .. } => "G0005",
        GroundError::Invalid { .. } => "G0006",
        GroundError::TimeLimit { .. } | GroundError::Interrupted { .. } => "G0007",
        GroundError::TooLarge { .. } | GroundError::MemoryLimit { .. } => "G0008",
    };
    let mut d = Diagnostic::error(code, e.to_string());
    if let Some(span) = e.span() {
        d = d.at(span, "here");
    }
    if let GroundError::Unsolvable { .. } = e {
        d = d.note("no action sequence reaches it even when deletes are ignored (timed initial literals counted)");
    }
    render::render_one(&d, sources)
}

/// The statistics as aligned text.
fn stats_text(domain: &str, problem: &str, parse_s: f64, s: &GroundStats) -> String {
    let mut out = format!("ground {domain} / {problem}\n");
    let phases = [
        ("parse+check", parse_s),
        ("normalise", s.normalise_s),
        ("reach", s.reach_s),
        ("instantiate", s.instantiate_s),
        ("refine", s.refine_s),
        ("finish", s.finish_s),
        ("ground total", s.total_s),
    ];
    for (name, t) in phases {
        out.push_str(&format!("  {name:<14} {t:>9.3} s\n"));
    }
    let counts: [(&str, String); 15] = [
        ("objects", s.objects.to_string()),
        ("schemas", s.schemas.to_string()),
        (
            "predicates",
            format!("{} static, {} fluent, {} derived", s.static_predicates, s.fluent_predicates, s.derived_predicates),
        ),
        ("functions", format!("{} static (folded), {} fluent", s.static_functions, s.fluent_functions)),
        ("lifted atoms", s.lifted_atoms.to_string()),
        ("facts", s.facts.to_string()),
        ("numeric vars", s.numeric_vars.to_string()),
        (
            "actions",
            format!(
                "{} ({} durative); before pruning: {} reachable candidates, {} dropped as dead ends, {} after folding statics",
                s.actions, s.durative_actions, s.candidate_actions, s.dead_end_candidates, s.actions_after_statics
            ),
        ),
        ("cond. effects", s.conditional_effects.to_string()),
        ("TILs", s.timed_literals.to_string()),
        ("TIFs", s.timed_fluents.to_string()),
        ("timeline", format!("{} events", s.timeline_events)),
        ("axioms", s.axioms.to_string()),
        ("axiom strata", s.axiom_strata.to_string()),
        ("constraints", s.constraints.to_string()),
    ];
    for (name, v) in counts {
        out.push_str(&format!("  {name:<14} {v}\n"));
    }
    out
}
