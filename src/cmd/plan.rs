//! `tplan DOMAIN PROBLEM` / `tplan plan`: parse, ground, search, print.
//!
//! Anytime by default: every strictly better plan is printed as it is found
//! (`; plan N` headers, docs/formats.md) and, with `-o FILE`, written to
//! FILE atomically, until the time limit or until no better plan exists;
//! `--first` stops at the first plan.
//!
//! Exit codes (docs/exit-codes.md): 0 plan found, 3 input error,
//! 4 unsupported feature, 10 proved unsolvable, 11 no plan within the limits.

use crate::exit::Code;
use clap::Args;
use planner::ground::{ground, GroundError, GroundOptions};
use planner::search::{
    plan_json, print_numbered, solve_anytime, AnytimeResult, CriterionKind, Found, LimitHit,
    Limits, Outcome, SearchOptions, Stop,
};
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
    /// Wall-clock limit in seconds, grounding included; the anytime search
    /// keeps improving its plan until then (or until no better plan exists).
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_TIME_LIMIT)]
    pub time_limit: f64,
    /// Approximate memory budget in MB for the states the search stores.
    #[arg(long, value_name = "MB", default_value_t = DEFAULT_MEMORY_LIMIT)]
    pub memory_limit: u64,
    /// Also write the best plan so far to FILE, replaced atomically (a
    /// temporary file, then rename) after each improvement.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Stop at the first plan instead of improving it.
    #[arg(long)]
    pub first: bool,
    /// Print all plans and statistics as JSON on stdout (at the end) instead of IPC text.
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
    /// Heuristic: a relaxed action cannot use a fact after a timed initial
    /// literal deletes it for good (sound, stronger dead-end detection;
    /// about 3x slower per state).
    #[arg(long)]
    pub til_deadlines: bool,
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
        // A task whose ground actions cannot fit is refused before they are built.
        max_bytes: planner::ground::available_memory(),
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

    // PDDL3 hard constraints become ordinary facts, conditions, conditional
    // effects and timed literals of the task (`planner::constraints`).
    let compiled;
    let task: &planner::task::Task = if grounded.task.constraints.is_empty() {
        &grounded.task
    } else {
        match planner::constraints::compile(&grounded.task) {
            Ok(t) => {
                compiled = t;
                &compiled
            }
            Err(e @ planner::constraints::CompileError::Unsupported(_)) => {
                eprintln!("error: {e}");
                return Ok(Code::Unsupported.into());
            }
            Err(e @ planner::constraints::CompileError::Unsatisfiable(_)) => {
                eprintln!("unsolvable: {e}");
                return Ok(Code::Unsolvable.into());
            }
        }
    };

    let search_opts = SearchOptions {
        limits: Limits {
            deadline: Some(deadline),
            memory_bytes: Some((args.memory_limit as usize).saturating_mul(1 << 20)),
        },
        weight: args.weight,
        ehc: !args.no_ehc,
        til_deadlines: args.til_deadlines,
    };
    let mut write_error: Option<anyhow::Error> = None;
    let mut on_plan = |found: &Found, number: usize, criterion: CriterionKind| {
        let text = print_numbered(&found.plan, number, found.elapsed, criterion);
        if !args.json {
            let mut out = std::io::stdout().lock();
            let _ = out
                .write_all(text.as_bytes())
                .and_then(|_| out.write_all(b"\n"))
                .and_then(|_| out.flush());
        }
        if let Some(path) = &args.output {
            if let Err(e) = write_atomically(path, &text) {
                write_error.get_or_insert(
                    anyhow::Error::new(e).context(format!("cannot write `{}`", path.display())),
                );
            }
        }
    };
    let criterion = planner::search::criterion::Criterion::new(task).kind();
    let mut count = 0usize;
    let result = match solve_anytime(task, &search_opts, args.first, &mut |f| {
        count += 1;
        on_plan(f, count, criterion)
    }) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Code::Unsupported.into());
        }
    };
    if let Some(e) = write_error {
        return Err(e);
    }
    timings.search = result.elapsed.as_secs_f64();
    if args.verbose {
        print_verbose(&timings, &result, t0.elapsed().as_secs_f64());
    }

    let (status, code) = match &result.first {
        Outcome::Solved(_) => ("solved", Code::Success),
        Outcome::Unsolvable(_) => ("unsolvable", Code::Unsolvable),
        Outcome::Exhausted => ("exhausted", Code::NoPlanWithinLimits),
        Outcome::Limit(LimitHit::Time) => ("time-limit", Code::NoPlanWithinLimits),
        Outcome::Limit(LimitHit::Memory) => ("memory-limit", Code::NoPlanWithinLimits),
    };
    if args.json {
        let value = serde_json::json!({
            "status": status,
            "criterion": result.criterion,
            "stop": result.stop,
            "plan": result.best().map(|f| plan_json(&f.plan)),
            "plans": result.plans.iter().enumerate().map(|(i, f)| serde_json::json!({
                "number": i + 1,
                "time_s": f.elapsed.as_secs_f64(),
                "plan": plan_json(&f.plan),
            })).collect::<Vec<_>>(),
            "rounds": result.rounds,
            "stats": result.stats,
            "timings": {
                "parse_s": timings.parse,
                "ground_s": timings.ground,
                "search_s": timings.search,
                "total_s": t0.elapsed().as_secs_f64(),
            },
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    }
    match &result.first {
        Outcome::Solved(_) => eprintln!("{}", stop_line(&result, &args)),
        Outcome::Unsolvable(reason) => eprintln!("unsolvable: {reason}"),
        Outcome::Exhausted => eprintln!(
            "no plan: the search space was exhausted, but duplicate pruning ignores temporal constraints, so this is not a proof of unsolvability"
        ),
        Outcome::Limit(LimitHit::Time) => eprintln!("no plan within the time limit ({} s)", args.time_limit),
        Outcome::Limit(LimitHit::Memory) => eprintln!("no plan within the memory limit ({} MB)", args.memory_limit),
    }
    if matches!(result.first, Outcome::Unsolvable(_) | Outcome::Exhausted) {
        // Name the zero-duration actions that can never run (W0211).
        for d in loaded
            .warnings
            .iter()
            .filter(|d| d.code == pddl::check::codes::ZERO_DURATION)
        {
            eprintln!("  cause: {} (`tplan check` shows where)", d.message);
        }
    }
    Ok(code.into())
}

/// One line on stderr: how many plans, and why the search stopped.
fn stop_line(r: &AnytimeResult, args: &PlanArgs) -> String {
    let n = r.plans.len();
    let what = match r.criterion {
        CriterionKind::Metric => "metric",
        CriterionKind::Makespan => "makespan (no :metric)",
    };
    let why = match r.stop {
        Some(Stop::First) | None => "--first".to_string(),
        Some(Stop::Optimal) => format!(
            "no better plan exists: the bounded search space was exhausted, so plan {n} is optimal for the {what} among the plans this search builds"
        ),
        Some(Stop::Exhausted) => "the bounded search space was exhausted; duplicate pruning ignores temporal constraints, so a better plan may still exist".to_string(),
        Some(Stop::Limit(LimitHit::Time)) => format!("time limit ({} s)", args.time_limit),
        Some(Stop::Limit(LimitHit::Memory)) => format!("memory limit ({} MB)", args.memory_limit),
        Some(Stop::Unmeasurable) => "the plan's metric is undefined, so no plan can be compared with it".to_string(),
    };
    format!(
        "; {n} plan{} (improving the {what}); stopped: {why}",
        if n == 1 { "" } else { "s" }
    )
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
        GroundError::TimeLimit { .. }
        | GroundError::TooLarge { .. }
        | GroundError::MemoryLimit { .. } => {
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

fn print_verbose(t: &Timings, r: &AnytimeResult, total: f64) {
    let s = &r.stats;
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
    eprintln!(
        "; anytime: {} plans, {} improvement rounds, {} states pruned by the incumbent's bound",
        r.plans.len(),
        r.rounds,
        s.pruned_by_bound
    );
    for (i, f) in r.plans.iter().enumerate() {
        eprintln!(
            "; plan {} at {:.3} s: cost {}",
            i + 1,
            f.elapsed.as_secs_f64(),
            f.cost.map_or(
                "undefined".to_string(),
                planner::search::plan::format_metric
            )
        );
    }
}

/// Writes `text` to `path` through a temporary file in the same directory,
/// renamed into place: a reader (or an interrupted run) sees the old or the
/// new file, never half of one. No fsync: it guards only against power loss,
/// and on a busy disk one can stall the search for seconds per improvement.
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
    }
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
