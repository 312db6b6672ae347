//! `tplan sim`: the closed-loop search-and-tracking experiment (the
//! `executor` crate, docs/sim.md): flags in, library calls, files and a
//! short report out.

use anyhow::{bail, Context};
use clap::{Args, Subcommand};
use executor::config::SimConfig;
use executor::experiment::{self, Experiment};
use executor::mission::{self, run_seed, RunSpec, Strategy};
use executor::planning::Budget;
use executor::world::{RouteSpec, World};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SimArgs {
    #[command(subcommand)]
    pub action: Option<SimAction>,
    #[command(flatten)]
    pub run: RunArgs,
}

#[derive(Subcommand)]
pub enum SimAction {
    /// Join shard outputs (results.csv in each DIR) into one result.
    Merge(MergeArgs),
    /// Fly one quadcopter search mission (both domains) end to end and draw it.
    Quadcopter(QuadArgs),
}

#[derive(Args)]
pub struct RunArgs {
    /// Use the first N default routes (1-15).
    #[arg(long, default_value_t = 15)]
    pub routes: usize,
    /// Runs per route and strategy.
    #[arg(long, default_value_t = 50)]
    pub runs: usize,
    /// Comma-separated strategies: fixed, heuristic, hybrid.
    #[arg(long, default_value = "fixed,heuristic,hybrid")]
    pub strategies: String,
    /// Planning budget per search, seconds of wall clock (the best plan found is dispatched).
    #[arg(long, default_value_t = 10.0)]
    pub plan_time: f64,
    /// Dispatch the first plan found instead of the best within --plan-time
    /// (results then do not depend on the machine's speed).
    #[arg(long)]
    pub plan_first: bool,
    /// Dispatch the K-th plan (or the best before --plan-time runs out): with
    /// a generous --plan-time, results do not depend on the machine's speed.
    #[arg(long, value_name = "K")]
    pub plan_count: Option<usize>,
    /// Runs in parallel (threads).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Experiment seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Settings file (default: the built-in executor/sim.toml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Run only shard I of N (`I/N`, 1-based): every N-th job.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write a Slurm job-array script for this experiment (one task per
    /// shard, then a merge) into --out instead of running.
    #[arg(long, value_name = "TASKS", num_args = 0..=1, default_missing_value = "4")]
    pub slurm: Option<usize>,
    /// Run and draw one run, `ROUTE:RUN:STRATEGY` (route 1-based, run 0-based).
    #[arg(long, value_name = "ROUTE:RUN:STRATEGY")]
    pub replay: Option<String>,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Output directory (created if missing).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
}

#[derive(Args)]
pub struct MergeArgs {
    /// Shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory for the merged result.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args)]
pub struct QuadArgs {
    /// Mission seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Planning budget, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub plan_time: f64,
    /// Settings file (default: the built-in executor/sim.toml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

fn settings(path: Option<&PathBuf>) -> anyhow::Result<SimConfig> {
    match path {
        None => Ok(SimConfig::builtin()),
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            SimConfig::parse(&text).with_context(|| p.display().to_string())
        }
    }
}

fn strategies(s: &str) -> anyhow::Result<Vec<Strategy>> {
    let mut out = Vec::new();
    for name in s.split(',').map(str::trim).filter(|x| !x.is_empty()) {
        let st = Strategy::from_name(name)
            .with_context(|| format!("unknown strategy `{name}` (fixed, heuristic, hybrid)"))?;
        if !out.contains(&st) {
            out.push(st);
        }
    }
    if out.is_empty() {
        bail!("--strategies names no strategy");
    }
    out.sort();
    Ok(out)
}

pub fn run(args: SimArgs) -> anyhow::Result<ExitCode> {
    match args.action {
        Some(SimAction::Merge(m)) => merge(m),
        Some(SimAction::Quadcopter(q)) => quadcopter(q),
        None => experiment_run(args.run),
    }
}

fn experiment_run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let out_dir = args.out.clone().context("--out is required")?;
    if !(1..=15).contains(&args.routes) {
        bail!("--routes must be between 1 and 15");
    }
    if args.runs == 0 {
        bail!("--runs must be at least 1");
    }
    if !(args.plan_time.is_finite() && args.plan_time > 0.0) {
        bail!("--plan-time must be a positive number of seconds");
    }
    let cfg = settings(args.config.as_ref())?;
    let exp = Experiment {
        runs: args.runs,
        strategies: strategies(&args.strategies)?,
        seed: args.seed,
        budget: Budget {
            seconds: args.plan_time,
            first_only: args.plan_first,
            max_plans: args.plan_count,
        },
    };
    if let Some(tasks) = args.slurm {
        return slurm(&args, tasks, &out_dir);
    }
    let map = generators::map::scotland().context("the built-in Scotland map")?;
    let specs: Vec<RouteSpec> = RouteSpec::defaults()
        .into_iter()
        .take(args.routes)
        .collect();
    let (world, routes) = World::build(&map, &specs, &cfg.world)?;
    if let Some(r) = &args.replay {
        return replay(r, &world, &routes, &cfg, &exp, &out_dir);
    }
    let shard: cluster::Shard = match args.shard.as_deref() {
        Some(s) => s.parse().map_err(|e| anyhow::anyhow!("--shard: {e}"))?,
        None => cluster::Shard::ALL,
    };
    let owns = |i: usize| shard.owns(i);
    let total = experiment::jobs(&exp, routes.len())
        .iter()
        .filter(|j| owns(j.index))
        .count();
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(total as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} runs, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.max(1))
        .build()
        .context("starting the worker threads")?;
    let t0 = Instant::now();
    let outputs =
        pool.install(|| experiment::run(&world, &routes, &cfg, &exp, &owns, &|| bar.inc(1)));
    bar.finish_and_clear();
    let wall = t0.elapsed().as_secs_f64();
    let results: Vec<_> = outputs.iter().map(|o| o.result.clone()).collect();
    let title = format!(
        "tplan sim: {} routes x {} runs, strategies {}, plan time {} s{}, seed {}{}",
        routes.len(),
        args.runs,
        args.strategies,
        args.plan_time,
        if args.plan_first { " (first plan)" } else { "" },
        args.seed,
        args.shard
            .as_deref()
            .map(|s| format!(", shard {s}"))
            .unwrap_or_default()
    );
    let written = executor::output::write_experiment(&out_dir, &results, &title)?;
    let (n, t) = experiment::total_timings(&outputs);
    let speed = executor::stats::speed_markdown(n, wall, args.jobs.max(1), &t);
    executor::output::write_atomic(&out_dir.join("speed.md"), speed.as_bytes())?;
    let mut o = std::io::stdout().lock();
    for (s, g) in executor::stats::by_strategy(&results) {
        writeln!(
            o,
            "{:<9} {:>5} runs  success {:5.1} % (95 % CI {:.1}-{:.1})  tracked {:.1} min  discarded {}",
            s.name(),
            g.runs,
            100.0 * g.rate,
            100.0 * g.rate_ci.0,
            100.0 * g.rate_ci.1,
            g.tracked.0 / 60.0,
            g.discarded
        )?;
    }
    writeln!(o, "{n} runs in {wall:.1} s")?;
    for p in written {
        writeln!(o, "wrote {}", p.display())?;
    }
    writeln!(o, "wrote {}", out_dir.join("speed.md").display())?;
    Ok(ExitCode::SUCCESS)
}

fn replay(
    which: &str,
    world: &World,
    routes: &[executor::world::Route],
    cfg: &SimConfig,
    exp: &Experiment,
    out_dir: &std::path::Path,
) -> anyhow::Result<ExitCode> {
    let parts: Vec<&str> = which.split(':').collect();
    let [route, run, strategy] = parts[..] else {
        bail!("--replay wants ROUTE:RUN:STRATEGY, e.g. 3:0:hybrid");
    };
    let route: usize = route.parse().context("--replay route number")?;
    let run: usize = run.parse().context("--replay run number")?;
    let strategy = Strategy::from_name(strategy)
        .with_context(|| format!("--replay: unknown strategy `{strategy}`"))?;
    if route == 0 || route > routes.len() {
        bail!("--replay: route must be between 1 and {}", routes.len());
    }
    let spec = RunSpec {
        strategy,
        route_index: route - 1,
        run,
        seed: run_seed(exp.seed, route - 1, run),
        budget: exp.budget,
        record: true,
    };
    let out = mission::run(world, routes, cfg, &spec);
    let trace = out.trace.unwrap_or_default();
    let r = &out.result;
    let title = format!(
        "{} run {} {}: {} ({} losses, {} plans, tracked {:.0} of {:.0} min)",
        r.route,
        r.run,
        strategy.name(),
        if r.discarded {
            "discarded"
        } else if r.success {
            "tracked to destination"
        } else {
            "lost"
        },
        r.losses,
        r.plans,
        r.tracked / 60.0,
        r.journey / 60.0
    );
    std::fs::create_dir_all(out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let fig = executor::figures::replay(world, &routes[route - 1], &trace, &title)?;
    let written = executor::output::write_figure(out_dir, "replay", &fig)?;
    let log = executor::mission::trace_text(&out.result, &trace);
    executor::output::write_atomic(&out_dir.join("replay.txt"), log.as_bytes())?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "{title}")?;
    for p in written {
        writeln!(o, "wrote {}", p.display())?;
    }
    writeln!(o, "wrote {}", out_dir.join("replay.txt").display())?;
    Ok(ExitCode::SUCCESS)
}

fn merge(args: MergeArgs) -> anyhow::Result<ExitCode> {
    let mut parts = Vec::new();
    for d in &args.dirs {
        let path = d.join("results.csv");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        parts.push(experiment::from_csv(&text, &path.display().to_string())?);
    }
    let results = experiment::merge(parts).map_err(|e| anyhow::anyhow!("merge: {e}"))?;
    let title = format!("tplan sim merge of {} shard outputs", args.dirs.len());
    let written = executor::output::write_experiment(&args.out, &results, &title)?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "{} runs merged", results.len())?;
    for p in written {
        writeln!(o, "wrote {}", p.display())?;
    }
    Ok(ExitCode::SUCCESS)
}

fn slurm(args: &RunArgs, tasks: usize, out_dir: &std::path::Path) -> anyhow::Result<ExitCode> {
    if tasks == 0 {
        bail!("--slurm needs at least one task");
    }
    let mut flags = format!(
        "--routes {} --runs {} --strategies {} --plan-time {} --seed {} --jobs {} -q",
        args.routes, args.runs, args.strategies, args.plan_time, args.seed, args.jobs
    );
    if args.plan_first {
        flags.push_str(" --plan-first");
    }
    if let Some(k) = args.plan_count {
        flags.push_str(&format!(" --plan-count {k}"));
    }
    if let Some(c) = &args.config {
        let c = std::fs::canonicalize(c).with_context(|| format!("resolving {}", c.display()))?;
        flags.push_str(&format!(" --config {}", c.display()));
    }
    let exe = std::env::current_exe()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| "tplan".to_string());
    std::fs::create_dir_all(out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    // Absolute: the tasks run in whatever directory Slurm starts them.
    let dir = std::fs::canonicalize(out_dir)
        .with_context(|| format!("resolving {}", out_dir.display()))?
        .display()
        .to_string();
    let array = cluster::SlurmArray {
        job_name: "tplan-sim".to_string(),
        shards: tasks,
        command: format!("{exe} sim {flags} --shard {{shard}} --out {dir}/shard-{{index}}"),
        minutes: 120,
        memory_mb: 4096,
        cpus: args.jobs.max(1),
        log_dir: dir.clone(),
        parallel: None,
        then: Some(format!("{exe} sim merge {dir}/shard-* --out {dir}/merged")),
    };
    let script = array.script();
    std::fs::create_dir_all(out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let path = out_dir.join("sim-array.sbatch");
    executor::output::write_atomic(&path, script.as_bytes())?;
    println!(
        "wrote {} ({} tasks); submit with: sbatch {}",
        path.display(),
        tasks,
        path.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn quadcopter(args: QuadArgs) -> anyhow::Result<ExitCode> {
    let cfg = settings(args.config.as_ref())?;
    let map = generators::map::scotland().context("the built-in Scotland map")?;
    let budget = Budget {
        seconds: args.plan_time,
        first_only: false,
        max_plans: None,
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut o = std::io::stdout().lock();
    for (name, platform) in [
        ("operate", executor::observer::Platform::QuadOperate),
        ("recharge", executor::observer::Platform::QuadRecharge),
    ] {
        let s = executor::quadcopter::search(&map, &cfg, platform, args.seed, budget, false)?;
        let report = executor::quadcopter::report(&s);
        let dir = args.out.join(name);
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        executor::output::write_atomic(&dir.join("dispatch.txt"), report.as_bytes())?;
        let fig = executor::quadcopter::picture(&s)?;
        let written = executor::output::write_figure(&dir, "mission", &fig)?;
        writeln!(o, "{name}: {}", report.lines().next().unwrap_or(""))?;
        for p in written {
            writeln!(o, "wrote {}", p.display())?;
        }
        writeln!(o, "wrote {}", dir.join("dispatch.txt").display())?;
    }
    Ok(ExitCode::SUCCESS)
}
