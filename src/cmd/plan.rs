//! `tplan DOMAIN PROBLEM` / `tplan plan`: parse, ground, search, print.
//!
//! Anytime by default: every strictly better plan is printed as it is found
//! (`; plan N` headers, docs/formats.md) and, with `-o FILE`, written to
//! FILE atomically, until the time limit or until no better plan exists;
//! `--first` stops at the first plan.
//!
//! Exit codes (docs/exit-codes.md): 0 plan found, 3 input error,
//! 4 unsupported feature, 10 proved unsolvable, 11 no plan within the limits.
//!
//! SIGINT and SIGTERM end the run as the time limit does: they raise the
//! pipeline's cancel token, grounding or search stops at its next check,
//! the best plan stays on stdout and in `-o FILE`, the summary is printed,
//! and the exit code is 0 with a plan, 11 without. A second signal of either
//! kind ends the process at once (130 for SIGINT, 143 for SIGTERM).

use crate::exit::Code;
use clap::Args;
use planner::cancel::CancelToken;
use planner::pipeline::{self, Input, Options, Outcome, PlanEvent, Status};
use planner::search::{plan_json, print_numbered, FirstSearch, LimitHit, SearchOptions};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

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
    /// The search for the first plan: `ehc` (enforced hill-climbing, then
    /// weighted A*), `lazy` (lazy greedy best-first search with preferred
    /// operators) or `compressed` (the lazy search with each durative
    /// action as one step, deordered afterwards; the uncompressed lazy
    /// search when that finds no plan). With several threads, this is the
    /// first member's.
    #[arg(long, value_enum, default_value_t = FirstSearchArg::Ehc, value_name = "SEARCH")]
    pub first_search: FirstSearchArg,
    /// Search threads: a portfolio of differently configured searches, one
    /// per thread, merged deterministically (0: one per core).
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// Print every plan as the search finds it, without post-processing
    /// (deordering, rescheduling for the earliest makespan, removing
    /// redundant steps).
    #[arg(long)]
    pub no_post: bool,
    /// Improve a metric with the earlier rounds (each restarts from the
    /// initial state at its first improvement) instead of the aspiration
    /// rounds (`planner::search::aspire`).
    #[arg(long)]
    pub no_aspiration: bool,
    /// Improve the makespan with weighted A* rounds only, without the
    /// rounds ordered by makespan (`planner::search::makespan`).
    #[arg(long)]
    pub no_makespan_rounds: bool,
}

/// `--first-search` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FirstSearchArg {
    Ehc,
    Lazy,
    Compressed,
}

pub fn run(args: PlanArgs) -> anyhow::Result<ExitCode> {
    let (Some(domain_path), Some(problem_path)) = (args.domain.as_deref(), args.problem.as_deref())
    else {
        anyhow::bail!("a domain and a problem file are required");
    };
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        anyhow::bail!("--time-limit must be a positive number of seconds");
    }
    let cancel = CancelToken::new();
    cancel_on_signals(&cancel)?;
    let opts = Options {
        cancel: Some(cancel),
        time_limit: Some(Duration::from_secs_f64(args.time_limit.min(1e9))),
        memory_bytes: Some((args.memory_limit as usize).saturating_mul(1 << 20)),
        first_only: args.first,
        search: SearchOptions {
            weight: args.weight,
            ehc: !args.no_ehc,
            first_search: match args.first_search {
                FirstSearchArg::Ehc => FirstSearch::EhcThenAstar,
                FirstSearchArg::Lazy => FirstSearch::LazyGreedy,
                FirstSearchArg::Compressed => FirstSearch::Compressed,
            },
            til_deadlines: args.til_deadlines,
            threads: args.threads,
            post: !args.no_post,
            aspiration: !args.no_aspiration,
            makespan_rounds: !args.no_makespan_rounds,
            ..SearchOptions::default()
        },
        // One run, then exit: large tables are left to the OS, not freed
        // after the limit.
        exit_after: true,
        ..Options::default()
    };

    let mut write_error: Option<anyhow::Error> = None;
    let mut on_plan = |event: &PlanEvent| {
        let found = event.found;
        let text = print_numbered(&found.plan, event.number, found.elapsed, event.criterion);
        if !args.json {
            let mut out = std::io::stdout().lock();
            let _ = out
                .write_all(text.as_bytes())
                .and_then(|_| out.write_all(b"\n"))
                .and_then(|_| out.flush());
        }
        if let Some(path) = &args.output {
            if let Err(e) = pddl::output::write_atomically(path, text.as_bytes()) {
                write_error.get_or_insert(
                    anyhow::Error::new(e).context(format!("cannot write `{}`", path.display())),
                );
            }
        }
    };
    let input = Input::Files {
        domain: domain_path,
        problem: problem_path,
    };
    let outcome = pipeline::run(input, &opts, &mut on_plan);
    if let Some(e) = write_error {
        return Err(e);
    }

    let loaded = !matches!(outcome.status, Status::InputError);
    if !outcome.diagnostics.is_empty() && (!loaded || args.verbose) {
        eprint!(
            "{}",
            pddl::render::render(&outcome.diagnostics, &outcome.sources)
        );
    }
    if args.verbose {
        if let Some(s) = &outcome.ground {
            eprintln!(
                "; ground: {} facts, {} numeric variables, {} actions ({} durative), {} timeline events, {} axioms",
                s.facts, s.numeric_vars, s.actions, s.durative_actions, s.timeline_events, s.axioms
            );
        }
        print_verbose(&outcome);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&outcome_json(&outcome))?);
    }
    if loaded {
        eprintln!("{}", pipeline::summary(&outcome, &opts));
    }
    if matches!(
        outcome.status,
        Status::Unsolvable { .. } | Status::Exhausted
    ) {
        // Name the zero-duration actions that can never run (W0211).
        for d in outcome
            .diagnostics
            .iter()
            .filter(|d| d.code == pddl::check::codes::ZERO_DURATION)
        {
            eprintln!("  cause: {} (`tplan check` shows where)", d.message);
        }
    }
    Ok(Code::from(outcome.exit_kind()).into())
}

/// Raises `cancel` on the first SIGINT or SIGTERM; a second one (the token
/// already raised) exits at once with the shell's code for the signal.
fn cancel_on_signals(cancel: &CancelToken) -> anyhow::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    for (signal, code) in [(SIGINT, 130), (SIGTERM, 143)] {
        // Registered first, so it sees the flag as the previous signal left it.
        signal_hook::flag::register_conditional_shutdown(signal, code, cancel.flag())?;
        signal_hook::flag::register(signal, cancel.flag())?;
    }
    Ok(())
}

/// The `--json` document: status, every plan, statistics and timings.
fn outcome_json(out: &Outcome) -> serde_json::Value {
    let status = match &out.status {
        Status::Solved { .. } => "solved",
        Status::Unsolvable { .. } => "unsolvable",
        Status::Exhausted => "exhausted",
        Status::Limit {
            limit: LimitHit::Time,
            ..
        } => "time-limit",
        Status::Limit {
            limit: LimitHit::Memory,
            ..
        } => "memory-limit",
        Status::Limit {
            limit: LimitHit::Interrupted,
            ..
        } => "interrupted",
        Status::InputError | Status::Invalid { .. } => "input-error",
        Status::Unsupported { .. } => "unsupported",
    };
    let stop = match &out.status {
        Status::Solved { stop } => *stop,
        _ => None,
    };
    serde_json::json!({
        "status": status,
        "outcome": out.status,
        "criterion": out.criterion,
        "stop": stop,
        "plan": out.best().map(|f| plan_json(&f.plan)),
        "plans": out.plans.iter().enumerate().map(|(i, f)| serde_json::json!({
            "number": i + 1,
            "time_s": f.elapsed.as_secs_f64(),
            "plan": plan_json(&f.plan),
        })).collect::<Vec<_>>(),
        "rounds": out.rounds,
        "stats": out.stats,
        "timings": out.timings,
    })
}

fn print_verbose(out: &Outcome) {
    let t = &out.timings;
    let s = &out.stats;
    eprintln!(
        "; parse {:.3} s, ground {:.3} s, compile {:.3} s, search {:.3} s, total {:.3} s",
        t.parse_s, t.ground_s, t.compile_s, t.search_s, t.total_s
    );
    let per = if s.evaluated > 0 {
        t.search_s * 1e6 / s.evaluated as f64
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
        out.plans.len(),
        out.rounds,
        s.pruned_by_bound
    );
    for (i, f) in out.plans.iter().enumerate() {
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
