//! Writing an experiment's outputs: `results.csv`, `summary.md` and the
//! figures, each replaced atomically (a temporary file, then rename), so an
//! interrupted run never leaves a half-written file.

use crate::experiment::to_csv;
use crate::figures::{fig11, fig12, FigureError, Rendered};
use crate::mission::RunResult;
use crate::stats::summary_markdown;
use std::path::{Path, PathBuf};

/// Why outputs could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error(transparent)]
    Figure(#[from] FigureError),
}

/// Writes `bytes` to `path` atomically ([`pddl::output::write_atomically`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    pddl::output::write_atomically(path, bytes).map_err(|source| OutputError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Writes a figure as `stem.svg` and `stem.png` in `dir`.
pub fn write_figure(dir: &Path, stem: &str, fig: &Rendered) -> Result<Vec<PathBuf>, OutputError> {
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    write_atomic(&svg, fig.svg.as_bytes())?;
    write_atomic(&png, &fig.png)?;
    Ok(vec![svg, png])
}

/// Writes `results.csv`, `summary.md`, `fig11.{svg,png}` and
/// `fig12.{svg,png}` into `dir` (created if missing); returns the paths.
pub fn write_experiment(
    dir: &Path,
    results: &[RunResult],
    title: &str,
) -> Result<Vec<PathBuf>, OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let mut written = Vec::new();
    let csv = dir.join("results.csv");
    write_atomic(&csv, to_csv(results).as_bytes())?;
    written.push(csv);
    let summary = dir.join("summary.md");
    write_atomic(&summary, summary_markdown(results, title).as_bytes())?;
    written.push(summary);
    if !results.is_empty() {
        written.extend(write_figure(dir, "fig11", &fig11(results)?)?);
        written.extend(write_figure(dir, "fig12", &fig12(results)?)?);
    }
    Ok(written)
}
