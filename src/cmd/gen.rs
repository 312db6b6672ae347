//! `tplan gen` (being written).

use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct GenArgs {
    /// Input files.
    pub files: Vec<PathBuf>,
}

pub fn run(_args: GenArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`tplan gen` is not built yet")
}
