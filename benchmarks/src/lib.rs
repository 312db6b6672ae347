//! `tplan bench`: planning-competition campaigns for any planner.
//!
//! Suites ([`suite`]) × planners ([`planners`]: built-in tplan configurations or external
//! commands) are run under limits on the whole process tree ([`child`]); the plans are
//! collected from standard output or plan files ([`extract`]), every one validated
//! ([`validate`]); each run becomes a [`record::RunRecord`] (`runs.jsonl`, `runs.csv`),
//! scored the IPC way ([`score`]: coverage, quality, agile, anytime curves), reported
//! ([`report`], [`plots`]). [`campaign`] ties it together, resumable and sharded
//! (`cluster::Shard`); [`output::merge`] joins shards.

pub mod baseline;
pub mod campaign;
pub mod child;
pub mod criterion_figures;
pub mod extract;
pub mod output;
pub mod planners;
pub mod plots;
pub mod record;
pub mod report;
pub mod results_md;
pub mod run;
pub mod score;
pub mod slurm;
pub mod suite;
pub mod validate;

pub use campaign::{run_campaign, CampaignOptions, CampaignOutcome, Provenance};
pub use child::Limits;
pub use output::{merge, ReportInputs, Summary};
pub use planners::{parse_planners, PlannerSpec};

use std::path::Path;

/// Why a campaign could not run or be reported.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error(transparent)]
    Suite(#[from] suite::SuiteError),
    #[error(transparent)]
    Planner(#[from] planners::PlannerError),
    #[error(transparent)]
    Record(#[from] record::RecordError),
    #[error(transparent)]
    Reference(#[from] score::ReferenceError),
    #[error(transparent)]
    Baseline(#[from] baseline::BaselineError),
    #[error("`{path}`: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("{0}")]
    Usage(String),
    /// SIGINT or SIGTERM came: the running planners were killed, `recorded` runs are
    /// in `jsonl`.
    #[error("interrupted by signal {signal}: the running planners were killed; {recorded} finished runs are in `{}` (--resume continues)", jsonl.display())]
    Interrupted {
        signal: i32,
        recorded: usize,
        jsonl: std::path::PathBuf,
    },
}

impl BenchError {
    pub fn io(path: &Path, source: std::io::Error) -> BenchError {
        BenchError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
