//! `tplan bench --slurm N`: a Slurm job-array script whose task I runs shard I/N of
//! the same campaign into `OUT/shard-I`; `tplan bench merge OUT/shard-* --out
//! OUT/merged` joins them.

use crate::BenchError;
use std::path::{Path, PathBuf};

/// The campaign's own arguments without `--slurm`, `--out` and `--shard` (and argv[0]).
pub fn campaign_args(argv: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut skip_value = false;
    for a in argv.iter().skip(1) {
        if skip_value {
            skip_value = false;
            continue;
        }
        if ["--slurm", "--out", "--shard"].contains(&a.as_str()) {
            skip_value = true;
            continue;
        }
        if a.starts_with("--slurm=") || a.starts_with("--out=") || a.starts_with("--shard=") {
            continue;
        }
        if a == "--resume" || a == "--quiet" {
            continue;
        }
        out.push(a.clone());
    }
    out
}

fn quote(s: &str) -> String {
    shlex::try_quote(s)
        .map(|q| q.into_owned())
        .unwrap_or_else(|_| s.to_string())
}

/// What the script needs to size one array task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArraySize {
    /// Shards (array tasks).
    pub shards: usize,
    /// Runs of the whole campaign.
    pub runs: usize,
    pub time_limit_s: f64,
    pub memory_limit_mb: Option<u64>,
}

impl ArraySize {
    /// Minutes for one task: its share of the runs at the time limit plus a second of
    /// grace and validation each, 1.5 times, plus 10 minutes.
    pub fn task_minutes(&self) -> u64 {
        let per_task = self.runs.div_ceil(self.shards.max(1)) as f64;
        (per_task * (self.time_limit_s + 1.0) * 1.5 / 60.0).ceil() as u64 + 10
    }
}

/// Writes `OUT/bench.sbatch` (a `cluster::SlurmArray`) and returns its path.
pub fn write_array_script(
    out: &Path,
    size: ArraySize,
    argv: &[String],
) -> Result<PathBuf, BenchError> {
    if size.shards == 0 {
        return Err(BenchError::Usage("--slurm needs at least one shard".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| BenchError::io(out, e))?;
    let out_abs = out.canonicalize().map_err(|e| BenchError::io(out, e))?;
    let cwd = std::env::current_dir().map_err(|e| BenchError::io(Path::new("."), e))?;
    let exe = std::env::current_exe().map_err(|e| BenchError::io(Path::new("tplan"), e))?;
    let args: Vec<String> = campaign_args(argv).iter().map(|a| quote(a)).collect();
    let out_text = quote(&out_abs.display().to_string());
    let command = format!(
        "cd {} && {} {} --resume --quiet --shard {{shard}} --out {out_text}/shard-{{index}}",
        quote(&cwd.display().to_string()),
        quote(&exe.display().to_string()),
        args.join(" "),
    );
    let log_dir = out_abs.join("slurm-logs");
    std::fs::create_dir_all(&log_dir).map_err(|e| BenchError::io(&log_dir, e))?;
    let script = cluster::SlurmArray {
        job_name: "tplan-bench".into(),
        shards: size.shards,
        command,
        minutes: size.task_minutes(),
        memory_mb: size.memory_limit_mb.unwrap_or(4096) + 1024,
        cpus: 1,
        log_dir: log_dir.display().to_string(),
        parallel: None,
        then: Some(format!(
            "{} bench merge {out_text}/shard-* --out {out_text}/merged",
            quote(&exe.display().to_string())
        )),
    }
    .script();
    let path = out_abs.join("bench.sbatch");
    crate::output::write_atomic(&path, script.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drops_the_per_shard_flags() {
        let argv: Vec<String> =
            "tplan bench s --slurm 4 --out o --planner tplan --shard=1/2 --resume --time-limit 10"
                .split(' ')
                .map(String::from)
                .collect();
        assert_eq!(
            campaign_args(&argv),
            ["bench", "s", "--planner", "tplan", "--time-limit", "10"]
        );
    }
}
