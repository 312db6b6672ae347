//! `results-md`: rewrites the generated blocks of `benchmarks/RESULTS.md` from a
//! `tplan bench` output folder and criterion's output (see `benchmarks/regenerate-results.sh`).

use anyhow::Context;
use benchmarks::output::{read_campaign_file, write_outputs};
use benchmarks::record::read_jsonl;
use clap::Parser;
use std::path::PathBuf;

#[derive(Parser)]
#[command(about = "Rewrite the generated blocks of benchmarks/RESULTS.md")]
struct Args {
    /// The `tplan bench` output folder.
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
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let mut text = std::fs::read_to_string(&args.results)
        .with_context(|| format!("cannot read `{}`", args.results.display()))?;
    if let Some(dir) = &args.campaign {
        let file = read_campaign_file(dir)?;
        let records = read_jsonl(&dir.join("runs.jsonl"))?;
        let baselines = args
            .baselines
            .iter()
            .map(|b| benchmarks::baseline::parse_baseline_arg(b))
            .collect::<Result<Vec<_>, _>>()?;
        let inputs = benchmarks::ReportInputs {
            references: args.references.clone(),
            baselines,
        };
        let summary = write_outputs(dir, &records, &file, &inputs)?;
        let block =
            benchmarks::results_md::campaign_block(&summary, &file, &args.command, &args.note);
        text = benchmarks::results_md::replace_block(&text, "campaign", &block);
        if let Some(csv) = &args.runs_csv {
            std::fs::copy(dir.join("runs.csv"), csv)
                .with_context(|| format!("cannot write `{}`", csv.display()))?;
        }
    }
    if let Some(dir) = &args.criterion {
        let figures = benchmarks::criterion_figures::read_figures(dir);
        let block = benchmarks::results_md::criterion_block(
            &figures,
            &args.criterion_command,
            &benchmarks::campaign::utc_now(),
            &benchmarks::campaign::machine_description(),
        );
        text = benchmarks::results_md::replace_block(&text, "criterion", &block);
    }
    let tmp = args.results.with_extension("md.tmp");
    std::fs::write(&tmp, &text).with_context(|| format!("cannot write `{}`", tmp.display()))?;
    std::fs::rename(&tmp, &args.results)?;
    println!("rewrote {}", args.results.display());
    Ok(())
}
