//! `tplan DOMAIN PROBLEM` / `tplan plan`: parse, ground, search, print.
//!
//! Exit codes (docs/exit-codes.md): 0 plan found, 3 input error,
//! 4 unsupported feature, 10 proved unsolvable, 11 no plan within the limits.

use crate::exit::Code;
use anyhow::Context;
use clap::Args;
use planner::ground::{ground, GroundError, GroundOptions};
use planner::search::{plan_json, print_ipc, solve, LimitHit, Limits, Outcome, SearchOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Default wall-clock limit (seconds) covering parsing, grounding and search.
const DEFAULT_TIME_LIMIT: f64 = 300.0;
/// Default memory budget (MB) for stored search states (approximate accounting).
const DEFAULT_MEMORY_LIMIT: u64 = 4096;

#[derive(Args)]
pub struct PlanArgs {
    /// Domain file.
    #[arg(required = true)]
    pub domain: Option<PathBuf>,
    /// Problem file.
    #[arg(required = true)]
    pub problem: Option<PathBuf>,
    /// Wall-clock limit in seconds, grounding included.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_TIME_LIMIT)]
    pub time_limit: f64,
    /// Approximate memory budget in MB for the states the search stores.
    #[arg(long, value_name = "MB", default_value_t = DEFAULT_MEMORY_LIMIT)]
    pub memory_limit: u64,
    /// Also write the plan to FILE (atomically: a temporary file, then rename).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Print the plan and statistics as JSON on stdout instead of IPC text.
    #[arg(long)]
    pub json: bool,
    /// Per-phase timings and search statistics on stderr.
    #[arg(long, short = 'v')]
    pub verbose: bool,
    /// Weight of the weighted-A* fallback.
    #[arg(long, default_value_t = 5, value_name = "W")]
    pub weight: u64,
    /// Skip enforced hill-climbing; run weighted A* only.
    #[arg(long)]
    pub no_ehc: bool,
}

/// Phase timings in seconds.
#[derive(Default)]
struct Timings {
    parse: f64,
    ground: f64,
    search: f64,
}

pub fn run(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let t0 = Instant::now();
    let (Some(domain_path), Some(problem_path)) = (args.domain.as_deref(), args.problem.as_deref())
    else {
        anyhow::bail!("a domain and a problem file are required");
    };
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        anyhow::bail!("--time-limit must be a positive number of seconds");
    }
    let deadline = t0 + Duration::from_secs_f64(args.time_limit.min(1e9));
    let mut timings = Timings::default();

    let loaded = match pddl::load::load(domain_path, Some(problem_path), &[]) {
        Ok(l) => l,
        Err(e) => {
            eprint!("{}", pddl::render::render(&e.diagnostics, &e.sources));
            return Ok(Code::InputError.into());
        }
    };
    if args.verbose && !loaded.warnings.is_empty() {
        eprint!(
            "{}",
            pddl::render::render(&loaded.warnings, &loaded.sources)
        );
    }
    let Some(problem) = loaded.problem.as_ref() else {
        anyhow::bail!("the problem file did not load");
    };
    timings.parse = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    let opts = GroundOptions {
        deadline: Some(deadline),
        ..GroundOptions::default()
    };
    let grounded = match ground(&loaded.domain, problem, &opts) {
        Ok(g) => g,
        Err(e) => return Ok(ground_failure(&e, &loaded.sources)),
    };
    timings.ground = t1.elapsed().as_secs_f64();
    if args.verbose {
        let s = &grounded.stats;
        eprintln!(
            "; ground: {} facts, {} numeric variables, {} actions ({} durative), {} timeline events, {} axioms",
            s.facts, s.numeric_vars, s.actions, s.durative_actions, s.timeline_events, s.axioms
        );
    }

    let search_opts = SearchOptions {
        limits: Limits {
            deadline: Some(deadline),
            memory_bytes: Some((args.memory_limit as usize).saturating_mul(1 << 20)),
        },
        weight: args.weight,
        ehc: !args.no_ehc,
    };
    let result = match solve(&grounded.task, &search_opts) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Code::Unsupported.into());
        }
    };
    timings.search = result.elapsed.as_secs_f64();
    if args.verbose {
        print_verbose(&timings, &result.stats, t0.elapsed().as_secs_f64());
    }

    let (status, code) = match &result.outcome {
        Outcome::Solved(_) => ("solved", Code::Success),
        Outcome::Unsolvable(_) => ("unsolvable", Code::Unsolvable),
        Outcome::Exhausted => ("exhausted", Code::NoPlanWithinLimits),
        Outcome::Limit(LimitHit::Time) => ("time-limit", Code::NoPlanWithinLimits),
        Outcome::Limit(LimitHit::Memory) => ("memory-limit", Code::NoPlanWithinLimits),
    };
    if let (Outcome::Solved(plan), Some(path)) = (&result.outcome, &args.output) {
        write_atomically(path, &print_ipc(plan))
            .with_context(|| format!("cannot write `{}`", path.display()))?;
    }
    if args.json {
        let value = serde_json::json!({
            "status": status,
            "plan": match &result.outcome { Outcome::Solved(p) => plan_json(p), _ => serde_json::Value::Null },
            "stats": result.stats,
            "timings": {
                "parse_s": timings.parse,
                "ground_s": timings.ground,
                "search_s": timings.search,
                "total_s": t0.elapsed().as_secs_f64(),
            },
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else if let Outcome::Solved(plan) = &result.outcome {
        let mut out = std::io::stdout().lock();
        out.write_all(print_ipc(plan).as_bytes())?;
        out.flush()?;
    }
    match &result.outcome {
        Outcome::Solved(_) => {}
        Outcome::Unsolvable(reason) => eprintln!("unsolvable: {reason}"),
        Outcome::Exhausted => eprintln!(
            "no plan: the search space was exhausted, but duplicate pruning ignores temporal constraints, so this is not a proof of unsolvability"
        ),
        Outcome::Limit(LimitHit::Time) => eprintln!("no plan within the time limit ({} s)", args.time_limit),
        Outcome::Limit(LimitHit::Memory) => eprintln!("no plan within the memory limit ({} MB)", args.memory_limit),
    }
    Ok(code.into())
}

fn ground_failure(e: &GroundError, sources: &pddl::SourceMap) -> ExitCode {
    let at = e
        .span()
        .and_then(|s| pddl::render::location(s, sources))
        .map(|l| format!("{l}: "))
        .unwrap_or_default();
    match e {
        GroundError::Unsolvable { .. } => {
            eprintln!("unsolvable: {e}");
            Code::Unsolvable.into()
        }
        GroundError::TimeLimit { .. } | GroundError::TooLarge { .. } => {
            eprintln!("no plan within the limits: {e}");
            Code::NoPlanWithinLimits.into()
        }
        GroundError::Unsupported { .. }
        | GroundError::NonLinear { .. }
        | GroundError::Unstratifiable { .. } => {
            eprintln!("{at}error: {e}");
            Code::Unsupported.into()
        }
        GroundError::Undefined { .. } | GroundError::Invalid { .. } => {
            eprintln!("{at}error: {e}");
            Code::InputError.into()
        }
    }
}

fn print_verbose(t: &Timings, s: &planner::search::SearchStats, total: f64) {
    eprintln!(
        "; parse {:.3} s, ground {:.3} s, search {:.3} s, total {:.3} s",
        t.parse, t.ground, t.search, total
    );
    let per = if s.evaluated > 0 {
        t.search * 1e6 / s.evaluated as f64
    } else {
        0.0
    };
    eprintln!(
        "; states: {} generated, {} expanded, {} evaluated ({:.1} us per evaluated state), {} duplicates, {} dead ends, {} inconsistent{}",
        s.generated,
        s.expanded,
        s.evaluated,
        per,
        s.duplicates,
        s.dead_ends,
        s.inconsistent,
        if s.ehc_failed { "; EHC failed, weighted A* used" } else { "" }
    );
}

/// Writes `text` to `path` through a temporary file in the same directory.
fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plan".into());
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
