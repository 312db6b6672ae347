//! The experiment: routes x runs x strategies, run in parallel (rayon), in
//! a fixed job order so any slice (a shard) and any thread count give the
//! same rows; `results.csv` written and read back (for merging shards).

use crate::config::SimConfig;
use crate::mission::{self, run_seed, RunOutput, RunResult, RunSpec, RunTimings, Strategy};
use crate::planning::Budget;
use crate::world::{Route, World};
use rayon::prelude::*;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Experiment {
    pub runs: usize,
    pub strategies: Vec<Strategy>,
    pub seed: u64,
    pub budget: Budget,
}

/// One job of the experiment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Job {
    /// Position in the experiment's job order.
    pub index: usize,
    pub route: usize,
    pub run: usize,
    pub strategy: Strategy,
}

/// Every job, route-major, then run, then strategy.
pub fn jobs(exp: &Experiment, routes: usize) -> Vec<Job> {
    let mut out = Vec::with_capacity(routes * exp.runs * exp.strategies.len());
    for route in 0..routes {
        for run in 0..exp.runs {
            for &strategy in &exp.strategies {
                out.push(Job {
                    index: out.len(),
                    route,
                    run,
                    strategy,
                });
            }
        }
    }
    out
}

/// Runs the jobs `owns` selects (by index), in parallel on the current rayon
/// pool; `progress` is called after each run. Results come in job order.
pub fn run(
    world: &World,
    routes: &[Route],
    cfg: &SimConfig,
    exp: &Experiment,
    owns: &(dyn Fn(usize) -> bool + Sync),
    progress: &(dyn Fn() + Sync),
) -> Vec<RunOutput> {
    let selected: Vec<Job> = jobs(exp, routes.len())
        .into_iter()
        .filter(|j| owns(j.index))
        .collect();
    selected
        .par_iter()
        .with_max_len(1)
        .map(|j| {
            let spec = RunSpec {
                strategy: j.strategy,
                route_index: j.route,
                run: j.run,
                seed: run_seed(exp.seed, j.route, j.run),
                budget: exp.budget,
                record: false,
            };
            let out = mission::run(world, routes, cfg, &spec);
            progress();
            out
        })
        .collect()
}

/// The header of `results.csv`.
pub const CSV_HEADER: &str = "strategy,route_index,route,run,seed,discarded,success,journey_s,tracked_s,last_loss_s,losses,plans,patterns,deviations,refusals,refound_predict,refound_search";

fn flag(b: bool) -> &'static str {
    if b {
        "1"
    } else {
        "0"
    }
}

/// One CSV row (no newline).
pub fn csv_row(r: &RunResult) -> String {
    format!(
        "{},{},{},{},{},{},{},{:.1},{:.1},{},{},{},{},{},{},{},{}",
        r.strategy.name(),
        r.route_index,
        r.route,
        r.run,
        r.seed,
        flag(r.discarded),
        flag(r.success),
        r.journey,
        r.tracked,
        r.last_loss.map(|t| format!("{t:.1}")).unwrap_or_default(),
        r.losses,
        r.plans,
        r.patterns,
        r.deviations,
        r.refusals,
        r.refound_predict,
        r.refound_search
    )
}

/// The whole CSV, rows sorted by (route, run, strategy).
pub fn to_csv(results: &[RunResult]) -> String {
    let mut rows: Vec<&RunResult> = results.iter().collect();
    rows.sort_by_key(|r| (r.route_index, r.run, r.strategy));
    let mut out = String::with_capacity(64 * (rows.len() + 1));
    out.push_str(CSV_HEADER);
    out.push('\n');
    for r in rows {
        out.push_str(&csv_row(r));
        out.push('\n');
    }
    out
}

/// A `results.csv` that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    #[error("{file}: line 1 is not the results header")]
    Header { file: String },
    #[error("{file}:{line}: {message}")]
    Row {
        file: String,
        line: usize,
        message: String,
    },
}

/// Reads a `results.csv` (`file` names it in errors).
pub fn from_csv(text: &str, file: &str) -> Result<Vec<RunResult>, CsvError> {
    let mut lines = text.lines();
    if lines.next().map(str::trim) != Some(CSV_HEADER) {
        return Err(CsvError::Header {
            file: file.to_string(),
        });
    }
    let mut out = Vec::new();
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let row = |message: String| CsvError::Row {
            file: file.to_string(),
            line: i + 2,
            message,
        };
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 17 {
            return Err(row(format!("{} fields, expected 17", f.len())));
        }
        let int = |k: usize| -> Result<u64, CsvError> {
            f[k].parse::<u64>()
                .map_err(|_| row(format!("field {} is not a whole number: `{}`", k + 1, f[k])))
        };
        let real = |k: usize| -> Result<f64, CsvError> {
            f[k].parse::<f64>()
                .map_err(|_| row(format!("field {} is not a number: `{}`", k + 1, f[k])))
        };
        let strategy =
            Strategy::from_name(f[0]).ok_or_else(|| row(format!("unknown strategy `{}`", f[0])))?;
        out.push(RunResult {
            strategy,
            route_index: int(1)? as usize,
            route: f[2].to_string(),
            run: int(3)? as usize,
            seed: int(4)?,
            discarded: int(5)? == 1,
            success: int(6)? == 1,
            journey: real(7)?,
            tracked: real(8)?,
            last_loss: if f[9].is_empty() {
                None
            } else {
                Some(real(9)?)
            },
            losses: int(10)? as usize,
            plans: int(11)? as usize,
            patterns: int(12)? as usize,
            deviations: int(13)? as usize,
            refusals: int(14)? as usize,
            refound_predict: int(15)? as usize,
            refound_search: int(16)? as usize,
        });
    }
    Ok(out)
}

/// Joins shard results; a job present twice (same strategy, route and run)
/// is an error naming it.
pub fn merge(parts: Vec<Vec<RunResult>>) -> Result<Vec<RunResult>, String> {
    let mut all: Vec<RunResult> = parts.into_iter().flatten().collect();
    all.sort_by_key(|r| (r.route_index, r.run, r.strategy));
    for w in all.windows(2) {
        if (w[0].route_index, w[0].run, w[0].strategy)
            == (w[1].route_index, w[1].run, w[1].strategy)
        {
            return Err(format!(
                "run {} of route {} ({}) appears twice",
                w[0].run,
                w[0].route,
                w[0].strategy.name()
            ));
        }
    }
    Ok(all)
}

/// Wall-clock totals over runs: (runs, observer, planning, simulation) seconds.
pub fn total_timings(outputs: &[RunOutput]) -> (usize, RunTimings) {
    let mut t = RunTimings::default();
    for o in outputs {
        t.observer += o.timings.observer;
        t.planning += o.timings.planning;
        t.simulation += o.timings.simulation;
    }
    (outputs.len(), t)
}
