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

/// Writes `OUT/bench.sbatch` for `shards` tasks and returns its path.
pub fn write_array_script(
    out: &Path,
    shards: usize,
    argv: &[String],
) -> Result<PathBuf, BenchError> {
    if shards == 0 {
        return Err(BenchError::Usage("--slurm needs at least one shard".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| BenchError::io(out, e))?;
    let out_abs = out.canonicalize().map_err(|e| BenchError::io(out, e))?;
    let cwd = std::env::current_dir().map_err(|e| BenchError::io(Path::new("."), e))?;
    let exe = std::env::current_exe().map_err(|e| BenchError::io(Path::new("tplan"), e))?;
    let args: Vec<String> = campaign_args(argv).iter().map(|a| quote(a)).collect();
    let task_out = format!("{}/shard-${{SLURM_ARRAY_TASK_ID}}", out_abs.display());
    let command = format!(
        "{} {} --resume --quiet --shard \"${{SLURM_ARRAY_TASK_ID}}/{shards}\" --out \"{task_out}\"",
        quote(&exe.display().to_string()),
        args.join(" "),
    );
    let script = crate::shard::ArrayScript {
        job_name: "tplan-bench".into(),
        tasks: shards,
        chdir: cwd,
        log_dir: out_abs.join("slurm-logs"),
        command,
    }
    .render();
    std::fs::create_dir_all(out_abs.join("slurm-logs"))
        .map_err(|e| BenchError::io(&out_abs.join("slurm-logs"), e))?;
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
