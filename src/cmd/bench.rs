//! `tplan bench`: planning-competition campaigns (logic in the `benchmarks` crate).
//!
//! `tplan bench SUITE... [--planner tplan|tplan-first|NAME=CMD]... [--time-limit S]
//! [--memory-limit MB] [--jobs N] [--out DIR] [--resume] [--validator CMD]
//! [--reference CSV]... [--baseline NAME=CSV]... [--shard I/N] [--slurm N]`;
//! `tplan bench merge DIR... --out DIR`. See docs/bench.md.

use crate::exit::Code;
use benchmarks::{Limits, Provenance, ReportInputs, Summary};
use clap::{Args, Subcommand};
use cluster::Shard;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub command: Option<BenchCommand>,
    /// Suites: a folder with pairs.tsv, a folder of such folders, or a CSV list
    /// with `folder` and `problem` columns (the oracle baselines).
    #[arg(required = true)]
    pub suites: Vec<PathBuf>,
    /// A planner: `tplan`, `tplan-first` (built-in), or NAME=COMMAND with {domain}
    /// {problem} and optionally {plan} placeholders. Repeatable; default `tplan`.
    #[arg(long = "planner", value_name = "PLANNER")]
    pub planners: Vec<String>,
    /// Wall-clock limit per run, seconds (the whole process tree).
    #[arg(long, value_name = "SECONDS", default_value_t = 300.0)]
    pub time_limit: f64,
    /// Memory limit per run, MB (the whole process tree; 0: none).
    #[arg(long, value_name = "MB", default_value_t = 8192)]
    pub memory_limit: u64,
    /// Runs at once.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "bench-out")]
    pub out: PathBuf,
    /// Skip the runs the output folder already has.
    #[arg(long)]
    pub resume: bool,
    /// Also validate every plan with this command ({domain} {problem} {plan}, or
    /// the three paths appended), e.g. VAL's `Validate -t 0.001`.
    #[arg(long, value_name = "CMD")]
    pub validator: Option<String>,
    #[command(flatten)]
    pub report: ReportArgs,
    /// Run only slice I of N of the runs (deterministic).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Write a Slurm job-array script of N shards into the output folder instead of running.
    #[arg(long, value_name = "N")]
    pub slurm: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Args)]
pub struct ReportArgs {
    /// Best known values (CSV: folder, problem, best_val_value, direction), e.g.
    /// ../shared/oracle/best-known.csv. Repeatable.
    #[arg(long = "reference", value_name = "CSV")]
    pub references: Vec<PathBuf>,
    /// Recorded runs of another planner shown beside the live ones, NAME=CSV
    /// (e.g. optic=../shared/oracle/optic-baseline.csv). Repeatable.
    #[arg(long = "baseline", value_name = "NAME=CSV")]
    pub baselines: Vec<String>,
}

#[derive(Subcommand)]
pub enum BenchCommand {
    /// Join the output folders of shards into one report.
    Merge(MergeArgs),
}

#[derive(Args)]
pub struct MergeArgs {
    /// Output folders of `tplan bench --shard`.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output folder of the merged campaign.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub report: ReportArgs,
}

fn report_inputs(args: &ReportArgs) -> anyhow::Result<ReportInputs> {
    let baselines = args
        .baselines
        .iter()
        .map(|b| benchmarks::baseline::parse_baseline_arg(b))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ReportInputs {
        references: args.references.clone(),
        baselines,
    })
}

pub fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    if let Some(BenchCommand::Merge(m)) = args.command {
        let summary = benchmarks::merge(&m.dirs, &m.out, &report_inputs(&m.report)?)?;
        print_summary(&summary, &m.out);
        return Ok(Code::Success.into());
    }
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        anyhow::bail!("--time-limit must be a positive number of seconds");
    }
    let planners = benchmarks::parse_planners(&args.planners)?;
    let command: Vec<String> = std::env::args().collect();
    if let Some(n) = args.slurm {
        let runs = benchmarks::suite::load_suites(&args.suites)?.len() * planners.len();
        let size = benchmarks::slurm::ArraySize {
            shards: n,
            runs,
            time_limit_s: args.time_limit,
            memory_limit_mb: (args.memory_limit > 0).then_some(args.memory_limit),
        };
        let script = benchmarks::slurm::write_array_script(&args.out, size, &command)?;
        println!("wrote {}", script.display());
        println!("submit: sbatch {}", script.display());
        println!(
            "then:   tplan bench merge {}/shard-* --out {}/merged",
            args.out.display(),
            args.out.display()
        );
        return Ok(Code::Success.into());
    }
    let opts = benchmarks::CampaignOptions {
        suites: args.suites,
        planners,
        limits: Limits {
            time_s: args.time_limit,
            memory_mb: (args.memory_limit > 0).then_some(args.memory_limit),
        },
        jobs: args.jobs,
        out: args.out.clone(),
        resume: args.resume,
        validator: args.validator,
        report: report_inputs(&args.report)?,
        shard: args.shard,
        tplan: std::env::current_exe()?,
        progress: !args.quiet,
        provenance: Provenance::here(
            concat!("tplan ", env!("CARGO_PKG_VERSION")),
            &command.join(" "),
        ),
    };
    let outcome = match benchmarks::run_campaign(&opts) {
        Ok(outcome) => outcome,
        // Killed by a signal, as the shell reports it (128 + the signal's number).
        Err(e @ benchmarks::BenchError::Interrupted { signal, .. }) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from((128 + signal.clamp(0, 127)) as u8));
        }
        Err(e) => return Err(e.into()),
    };
    eprintln!(
        "{} runs now, {} from before (--resume)",
        outcome.ran, outcome.resumed
    );
    print_summary(&outcome.summary, &args.out);
    Ok(Code::Success.into())
}

fn print_summary(summary: &Summary, out: &std::path::Path) {
    print!("{}", benchmarks::report::totals_table(summary));
    if !summary.invalid.is_empty() {
        eprintln!(
            "WARNING: {} INVALID PLANS (listed at the top of {}):",
            summary.invalid.len(),
            out.join("report.md").display()
        );
        for i in summary.invalid.iter().take(20) {
            eprintln!(
                "  {} {} plan {}: {}",
                i.planner, i.instance, i.plan, i.reason
            );
        }
    }
    for e in &summary.plot_errors {
        eprintln!("warning: {e}");
    }
    println!("report: {}", out.join("report.md").display());
}
