//! `campaign`: run the release `tplan` on every problem of a list, validate
//! every plan, write the per-problem CSV and print the per-group table.
//!
//! `cargo run --release -p benchmarks --bin campaign -- --list /work/shared/oracle/optic-baseline.csv --time-limit 10 --jobs 1 --out benchmarks/results/campaign.csv`

use anyhow::Context;
use benchmarks::list::domain_of;
use benchmarks::report::ResultRow;
use benchmarks::{
    corpus_dir, quality_markdown, read_list, run_tplan, summary_markdown, validate_plan_file,
    write_csv, RunStatus,
};
use clap::Parser;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

#[derive(Parser)]
#[command(
    about = "Run tplan over a problem list, validate every plan, tabulate coverage beside OPTIC"
)]
struct Args {
    /// The problem list (an oracle baseline CSV).
    #[arg(long)]
    list: PathBuf,
    /// Per-problem limit in seconds.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// Problems run at once.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Per-problem CSV to write.
    #[arg(long)]
    out: PathBuf,
    /// The tplan binary (default: target/release/tplan beside this binary).
    #[arg(long)]
    tplan: Option<PathBuf>,
    /// Only rows whose folder contains this text.
    #[arg(long)]
    filter: Option<String>,
    /// Only every k-th row (a deterministic subset).
    #[arg(long, default_value_t = 1)]
    every: usize,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let tplan = match &args.tplan {
        Some(p) => p.clone(),
        None => std::env::current_exe()?
            .parent()
            .map(|d| d.join("tplan"))
            .context("cannot locate the tplan binary; pass --tplan")?,
    };
    let corpus = corpus_dir();
    let mut rows = read_list(&args.list)?;
    if let Some(f) = &args.filter {
        rows.retain(|r| r.folder.contains(f.as_str()));
    }
    let every = args.every.max(1);
    rows = rows
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % every == 0)
        .map(|(_, r)| r)
        .collect();
    let tmp = std::env::temp_dir().join(format!("tplan-campaign-{}", std::process::id()));
    std::fs::create_dir_all(&tmp)?;
    let results: Mutex<Vec<Option<ResultRow>>> = Mutex::new(vec![None; rows.len()]);
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..args.jobs.max(1) {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(row) = rows.get(i) else { break };
                let folder = corpus.join(&row.folder);
                let problem = folder.join(&row.problem);
                let plan_file = tmp.join(format!("plan-{i}.txt"));
                let result = domain_of(&folder, &row.problem).and_then(|domain| {
                    let run = run_tplan(&tplan, &domain, &problem, args.time_limit, &plan_file)?;
                    let validation = (run.status == RunStatus::Solved)
                        .then(|| validate_plan_file(&domain, &problem, &plan_file));
                    Ok(ResultRow {
                        row: row.clone(),
                        run,
                        validation,
                    })
                });
                match result {
                    Ok(r) => {
                        eprintln!(
                            "[{}/{}] {}/{}: {}{} ({:.2} s)",
                            i + 1,
                            rows.len(),
                            row.folder,
                            row.problem,
                            r.run.status.as_str(),
                            match &r.validation {
                                Some(v) if v.valid => " valid".to_string(),
                                Some(v) =>
                                    format!(" INVALID: {}", v.reason.clone().unwrap_or_default()),
                                None => String::new(),
                            },
                            r.run.wall_s
                        );
                        if let Ok(mut all) = results.lock() {
                            all[i] = Some(r);
                        }
                    }
                    Err(e) => eprintln!(
                        "[{}/{}] {}/{}: skipped: {e:#}",
                        i + 1,
                        rows.len(),
                        row.folder,
                        row.problem
                    ),
                }
            });
        }
    });
    let done: Vec<ResultRow> = results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
        .collect();
    if let Some(parent) = args.out.parent() {
        std::fs::create_dir_all(parent).ok();
    }
    std::fs::write(&args.out, write_csv(&done))
        .with_context(|| format!("cannot write `{}`", args.out.display()))?;
    std::fs::remove_dir_all(&tmp).ok();
    print!("{}", summary_markdown(&done));
    println!();
    print!("{}", quality_markdown(&done));
    Ok(())
}
