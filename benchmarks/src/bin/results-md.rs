//! `results-md`: rewrites the generated blocks of `benchmarks/RESULTS.md` from a
//! `tplan bench` output folder and criterion's output (see `benchmarks/regenerate-results.sh`).

use anyhow::Context;
use benchmarks::results_md::{regenerate, relative_prefixes, Regenerate};
use clap::Parser;
use std::path::PathBuf;

#[derive(Parser)]
#[command(about = "Rewrite the generated blocks of benchmarks/RESULTS.md")]
struct Args {
    /// An existing `tplan bench` output folder (nothing is run).
    #[arg(long)]
    campaign: Option<PathBuf>,
    /// Criterion's output folder (target/criterion).
    #[arg(long)]
    criterion: Option<PathBuf>,
    /// The file to rewrite.
    #[arg(long, default_value = "benchmarks/RESULTS.md")]
    results: PathBuf,
    /// Copy the campaign's runs.csv here.
    #[arg(long)]
    runs_csv: Option<PathBuf>,
    #[arg(long = "reference")]
    references: Vec<PathBuf>,
    #[arg(long = "baseline")]
    baselines: Vec<String>,
    /// The command that regenerates the file (shown in it).
    #[arg(long, default_value = "benchmarks/regenerate-results.sh")]
    command: String,
    /// Versions and load, shown beside the date.
    #[arg(long, default_value = "")]
    note: String,
    /// The command that reran the criterion benches.
    #[arg(long, default_value = "benchmarks/criterion.sh")]
    criterion_command: String,
    /// Paths under this folder (the repository) and under its `../shared` are written
    /// relative to it.
    #[arg(long, default_value = ".")]
    repository: PathBuf,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let baselines = args
        .baselines
        .iter()
        .map(|b| benchmarks::baseline::parse_baseline_arg(b))
        .collect::<Result<Vec<_>, _>>()?;
    let request = Regenerate {
        campaign: args.campaign,
        criterion: args.criterion,
        results: args.results.clone(),
        runs_csv: args.runs_csv,
        inputs: benchmarks::ReportInputs {
            references: args.references,
            baselines,
        },
        command: args.command,
        note: args.note,
        criterion_command: args.criterion_command,
        relative: relative_prefixes(&args.repository),
    };
    regenerate(&request).with_context(|| format!("regenerating `{}`", args.results.display()))?;
    println!("rewrote {}", args.results.display());
    Ok(())
}
