//! `tplan DOMAIN PROBLEM` (being written).

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct PlanArgs {
    /// Domain file.
    #[arg(required = true)]
    pub domain: Option<PathBuf>,
    /// Problem file.
    #[arg(required = true)]
    pub problem: Option<PathBuf>,
}

pub fn run(_args: PlanArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("planning is not built yet")
}
