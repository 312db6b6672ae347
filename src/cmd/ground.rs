//! `tplan ground` (being written).

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct GroundArgs {
    /// Input files.
    pub files: Vec<PathBuf>,
}

pub fn run(_args: GroundArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`tplan ground` is not built yet")
}
