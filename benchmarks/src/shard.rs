//! `--shard I/N` until the shared `cluster` crate lands on main (then this goes).

use std::fmt;
use std::str::FromStr;

/// Slice I of N (1-based): owns the task indices `k` with `k % N == I - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn owns(&self, task: usize) -> bool {
        task % self.count == self.index - 1
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("a shard is I/N, got `{s}`"))?;
        let (index, count) = (
            i.trim()
                .parse::<usize>()
                .map_err(|e| format!("shard `{s}`: {e}"))?,
            n.trim()
                .parse::<usize>()
                .map_err(|e| format!("shard `{s}`: {e}"))?,
        );
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard `{s}`: need 1 <= I <= N"));
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A Slurm job array: task `$SLURM_ARRAY_TASK_ID` (1..=tasks) runs `command`.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayScript {
    pub job_name: String,
    pub tasks: usize,
    pub chdir: std::path::PathBuf,
    pub log_dir: std::path::PathBuf,
    pub command: String,
}

impl ArrayScript {
    pub fn render(&self) -> String {
        format!(
            "#!/bin/bash\n#SBATCH --job-name={}\n#SBATCH --array=1-{}\n#SBATCH --chdir={}\n\
             #SBATCH --output={}/%A_%a.out\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n\
             set -euo pipefail\n{}\n",
            self.job_name,
            self.tasks,
            self.chdir.display(),
            self.log_dir.display(),
            self.command
        )
    }
}
