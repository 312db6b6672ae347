//! Splitting a campaign over several processes or machines, the one
//! implementation `tplan bench` and `tplan sim` share.
//!
//! - [`Shard`]: `I/N` (1-based), which of a deterministic list of jobs this
//!   process runs: job `k` (0-based) belongs to shard `k mod N + 1`, so every
//!   shard gets a spread of easy and hard jobs and the union of all shards is
//!   the whole list exactly once.
//! - [`SlurmArray`]: a job-array script that runs shard `$SLURM_ARRAY_TASK_ID`
//!   of `N` per array task; the shards' outputs are then merged by the
//!   command's own `merge`.

use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// One slice of a job list: shard `index` of `count`, 1-based.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// Why a shard description was refused.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum ShardError {
    #[error("a shard is written I/N (e.g. 2/8), not `{0}`")]
    Syntax(String),
    #[error(
        "shard {index}/{count}: the count must be at least 1 and the index between 1 and the count"
    )]
    Range { index: usize, count: usize },
}

impl Shard {
    /// The whole list: shard 1/1.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || index == 0 || index > count {
            return Err(ShardError::Range { index, count });
        }
        Ok(Shard { index, count })
    }

    /// 1-based index.
    pub fn index(&self) -> usize {
        self.index
    }

    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether job `job` (0-based position in the deterministic list) is ours.
    pub fn owns(&self, job: usize) -> bool {
        job % self.count == self.index - 1
    }

    /// Our jobs out of `items`, in their order, with their positions.
    pub fn select<T>(&self, items: impl IntoIterator<Item = T>) -> Vec<(usize, T)> {
        items
            .into_iter()
            .enumerate()
            .filter(|(k, _)| self.owns(*k))
            .collect()
    }

    /// Every shard of `count`, in order.
    pub fn all_of(count: usize) -> Result<Vec<Shard>, ShardError> {
        (1..=count.max(1)).map(|i| Shard::new(i, count)).collect()
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let syntax = || ShardError::Syntax(s.to_string());
        let (i, n) = s.trim().split_once('/').ok_or_else(syntax)?;
        let index = i.trim().parse().map_err(|_| syntax())?;
        let count = n.trim().parse().map_err(|_| syntax())?;
        Shard::new(index, count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A Slurm job array that runs one shard per task.
#[derive(Clone, Debug)]
pub struct SlurmArray {
    /// `--job-name`.
    pub job_name: String,
    /// Number of shards (array tasks 1..=shards).
    pub shards: usize,
    /// The command of one task, with `{shard}` standing for `I/N` and
    /// `{index}` for I; every other word is passed as it is (quote it yourself).
    pub command: String,
    /// Wall-clock limit of one task, minutes.
    pub minutes: u64,
    /// Memory of one task, MB.
    pub memory_mb: u64,
    /// CPUs of one task.
    pub cpus: usize,
    /// Directory for Slurm's own output files (`%A_%a.out`).
    pub log_dir: String,
    /// At most this many tasks at once (`%` of `--array`), if set.
    pub parallel: Option<usize>,
    /// A command run after the array's last task (e.g. the merge), as its
    /// own job depending on the array (`afterany`); `None`: none.
    pub then: Option<String>,
}

impl SlurmArray {
    /// The `sbatch` script of the array.
    pub fn script(&self) -> String {
        let throttle = self.parallel.map(|p| format!("%{p}")).unwrap_or_default();
        let task = self
            .command
            .replace(
                "{shard}",
                &format!("${{SLURM_ARRAY_TASK_ID}}/{}", self.shards),
            )
            .replace("{index}", "${SLURM_ARRAY_TASK_ID}");
        let hours = self.minutes / 60;
        let mins = self.minutes % 60;
        let mut s = format!(
            "#!/usr/bin/env bash\n\
             # Slurm job array: {shards} shards; submit with `sbatch` (it prints the job id).\n\
             #SBATCH --job-name={name}\n\
             #SBATCH --array=1-{shards}{throttle}\n\
             #SBATCH --time={hours:02}:{mins:02}:00\n\
             #SBATCH --mem={mem}M\n\
             #SBATCH --cpus-per-task={cpus}\n\
             #SBATCH --output={log}/%A_%a.out\n\
             set -euo pipefail\n\
             {task}\n",
            shards = self.shards,
            name = self.job_name,
            mem = self.memory_mb,
            cpus = self.cpus,
            log = self.log_dir,
        );
        if let Some(then) = &self.then {
            s.push_str(&format!(
                "# After every task: submit `sbatch --dependency=afterany:$JOB_ID --wrap '{then}'`.\n"
            ));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_refuse() {
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard::new(2, 8).unwrap());
        assert_eq!(Shard::new(2, 8).unwrap().to_string(), "2/8");
        assert!(matches!("2-8".parse::<Shard>(), Err(ShardError::Syntax(_))));
        assert!(matches!(
            "0/3".parse::<Shard>(),
            Err(ShardError::Range { .. })
        ));
        assert!(matches!(
            "4/3".parse::<Shard>(),
            Err(ShardError::Range { .. })
        ));
        assert!(matches!(
            "1/0".parse::<Shard>(),
            Err(ShardError::Range { .. })
        ));
    }

    #[test]
    fn shards_partition_the_jobs() {
        let jobs: Vec<usize> = (0..23).collect();
        let mut seen = Vec::new();
        for shard in Shard::all_of(4).unwrap() {
            for (k, job) in shard.select(jobs.iter().copied()) {
                assert_eq!(k, job);
                seen.push(job);
            }
        }
        seen.sort_unstable();
        assert_eq!(seen, jobs);
        assert_eq!(Shard::ALL.select(0..5).len(), 5);
    }

    #[test]
    fn the_script_runs_one_shard_per_task() {
        let a = SlurmArray {
            job_name: "tplan-bench".into(),
            shards: 4,
            command: "tplan bench suite --shard {shard} --out out/shard-{index}".into(),
            minutes: 90,
            memory_mb: 4096,
            cpus: 1,
            log_dir: "logs".into(),
            parallel: Some(2),
            then: None,
        };
        let s = a.script();
        assert!(s.contains("#SBATCH --array=1-4%2"), "{s}");
        assert!(s.contains("#SBATCH --time=01:30:00"), "{s}");
        assert!(
            s.contains("--shard ${SLURM_ARRAY_TASK_ID}/4 --out out/shard-${SLURM_ARRAY_TASK_ID}"),
            "{s}"
        );
    }
}
