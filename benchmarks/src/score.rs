//! IPC scores: coverage, quality, agile; per domain and in total; anytime curves.
//!
//! - coverage: 1 for an instance with at least one valid plan;
//! - quality (IPC 2008 on): best known / ours when minimising, ours / best known when
//!   maximising, of the run's best valid plan, in [0, 1] (1 when both are 0); best
//!   known = the best valid value of every planner of the campaign and the reference
//!   files; 0 without a valid plan or without a value to compare;
//! - agile (IPC 2014): 1 when the first valid plan comes within 1 s, else
//!   1 - log(t) / log(limit), 0 without a valid plan.

use crate::record::RunRecord;
use crate::validate::Direction;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// The best known value of every instance (`folder/problem`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BestKnown {
    pub values: HashMap<String, (Direction, f64)>,
}

impl BestKnown {
    /// Offers a value; kept when better (by `direction`) than the one known.
    pub fn offer(&mut self, instance: &str, direction: Direction, value: f64) {
        if !value.is_finite() {
            return;
        }
        let entry = self
            .values
            .entry(instance.to_string())
            .or_insert((direction, value));
        if direction.better(value, entry.1) {
            *entry = (direction, value);
        }
    }

    /// Adds every run's best value.
    pub fn add_runs(&mut self, runs: &[RunRecord]) {
        for r in runs {
            if let Some(v) = r.best_value {
                self.offer(&r.instance(), r.direction, v);
            }
        }
    }

    pub fn get(&self, instance: &str) -> Option<(Direction, f64)> {
        self.values.get(instance).copied()
    }
}

/// A reference file that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    #[error("`{path}`: {source}")]
    Io {
        path: std::path::PathBuf,
        source: std::io::Error,
    },
    #[error("{path}:1: the header must name `folder`, `problem` and `best_val_value` (and optionally `direction`)")]
    Header { path: std::path::PathBuf },
}

/// A CSV with header columns `folder`, `problem`, `best_val_value` and optionally
/// `direction` (`../shared/oracle/best-known.csv`, or any oracle baseline). Rows
/// without a value are skipped; without `direction`, minimise.
pub fn read_reference(path: &Path, into: &mut BestKnown) -> Result<usize, ReferenceError> {
    let table = crate::baseline::read_table(path).map_err(|source| ReferenceError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let (Some(folder), Some(problem), Some(value)) = (
        table.column("folder"),
        table.column("problem"),
        table.column("best_val_value"),
    ) else {
        return Err(ReferenceError::Header {
            path: path.to_path_buf(),
        });
    };
    let direction = table.column("direction");
    let mut n = 0;
    for row in &table.rows {
        let Some(v) = row.get(value).and_then(|v| v.trim().parse::<f64>().ok()) else {
            continue;
        };
        let dir = direction
            .and_then(|d| row.get(d))
            .and_then(|d| Direction::parse(d))
            .unwrap_or_default();
        let key = format!(
            "{}/{}",
            row.get(folder).map(String::as_str).unwrap_or_default(),
            row.get(problem).map(String::as_str).unwrap_or_default()
        );
        into.offer(&key, dir, v);
        n += 1;
    }
    Ok(n)
}

/// The quality score of a value against the best known.
pub fn quality(direction: Direction, ours: f64, best: f64) -> f64 {
    let ratio = match direction {
        Direction::Minimize if ours == best => 1.0,
        Direction::Minimize if ours <= 0.0 => 1.0,
        Direction::Minimize => best / ours,
        Direction::Maximize if ours == best => 1.0,
        Direction::Maximize if best <= 0.0 => 1.0,
        Direction::Maximize => ours / best,
    };
    ratio.clamp(0.0, 1.0)
}

/// The agile score of a first plan found after `t` seconds under `limit`.
pub fn agile(t: f64, limit: f64) -> f64 {
    if t <= 1.0 {
        1.0
    } else if limit <= 1.0 || t >= limit {
        0.0
    } else {
        (1.0 - t.ln() / limit.ln()).clamp(0.0, 1.0)
    }
}

/// The three scores of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunScores {
    pub coverage: f64,
    pub quality: f64,
    pub agile: f64,
}

/// Scores one run against the best known values.
pub fn score_run(run: &RunRecord, best: &BestKnown) -> RunScores {
    let Some(first) = run.first_plan_s else {
        return RunScores::default();
    };
    let quality = match (run.best_value, best.get(&run.instance())) {
        (Some(ours), Some((dir, b))) => quality(dir, ours, b),
        // A valid plan without a value (no metric and no makespan reported): full marks
        // only when nobody has a value to compare.
        (None, None) => 1.0,
        _ => 0.0,
    };
    RunScores {
        coverage: 1.0,
        quality,
        agile: agile(first, run.time_limit_s),
    }
}

/// Sums of one planner over a set of instances.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Totals {
    pub instances: usize,
    pub coverage: f64,
    pub quality: f64,
    pub agile: f64,
    pub plans: usize,
    pub invalid_plans: usize,
    pub statuses: BTreeMap<crate::record::Status, usize>,
}

impl Totals {
    fn add(&mut self, run: &RunRecord, s: RunScores) {
        self.instances += 1;
        self.coverage += s.coverage;
        self.quality += s.quality;
        self.agile += s.agile;
        self.plans += run.plans.len();
        self.invalid_plans += run.invalid_plans;
        *self.statuses.entry(run.status).or_default() += 1;
    }
}

/// Every planner's totals per domain (folder) and overall.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scoreboard {
    /// Planner names in first-appearance order.
    pub planners: Vec<String>,
    /// Domain folders, sorted.
    pub domains: Vec<String>,
    /// (planner, domain) -> totals.
    pub per_domain: HashMap<(String, String), Totals>,
    pub total: HashMap<String, Totals>,
}

/// Scores every run; `planners` fixes the column order (others follow in first-appearance order).
pub fn scoreboard(runs: &[RunRecord], best: &BestKnown, planners: &[String]) -> Scoreboard {
    let mut board = Scoreboard {
        planners: planners.to_vec(),
        ..Scoreboard::default()
    };
    for r in runs {
        if !board.planners.contains(&r.planner) {
            board.planners.push(r.planner.clone());
        }
        if !board.domains.contains(&r.folder) {
            board.domains.push(r.folder.clone());
        }
        let s = score_run(r, best);
        board
            .per_domain
            .entry((r.planner.clone(), r.folder.clone()))
            .or_default()
            .add(r, s);
        board.total.entry(r.planner.clone()).or_default().add(r, s);
    }
    board.domains.sort();
    board
}

/// One planner's anytime curves: (t, coverage by t) and (t, quality by t), steps at each event.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curves {
    pub coverage: Vec<(f64, f64)>,
    pub quality: Vec<(f64, f64)>,
    /// Times to the first valid plan, sorted (the cactus plot).
    pub first_plan_times: Vec<f64>,
}

/// The anytime curves of `planner`: every valid plan with a time and a value improves
/// its instance's quality from then on.
pub fn curves(runs: &[RunRecord], best: &BestKnown, planner: &str) -> Curves {
    let mut coverage_events = Vec::new();
    let mut quality_events: Vec<(f64, f64)> = Vec::new();
    for r in runs.iter().filter(|r| r.planner == planner) {
        if let Some(t) = r.first_plan_s {
            coverage_events.push(t);
        }
        let known = best.get(&r.instance());
        let mut so_far = 0.0;
        for p in r.plans.iter().filter(|p| p.is_valid()) {
            let t = p.found_s.unwrap_or(r.wall_s);
            let q = match (p.value(), known) {
                (Some(v), Some((dir, b))) => quality(dir, v, b),
                (None, None) => 1.0,
                _ => 0.0,
            };
            if q > so_far {
                quality_events.push((t, q - so_far));
                so_far = q;
            }
        }
    }
    coverage_events.sort_by(f64::total_cmp);
    quality_events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Curves {
        first_plan_times: coverage_events.clone(),
        ..Curves::default()
    };
    for (i, t) in coverage_events.iter().enumerate() {
        out.coverage.push((*t, (i + 1) as f64));
    }
    let mut sum = 0.0;
    for (t, dq) in quality_events {
        sum += dq;
        out.quality.push((t, sum));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quality_and_agile_formulas() {
        assert_eq!(quality(Direction::Minimize, 20.0, 10.0), 0.5);
        assert_eq!(quality(Direction::Maximize, 5.0, 20.0), 0.25);
        assert_eq!(quality(Direction::Minimize, 10.0, 10.0), 1.0);
        assert_eq!(quality(Direction::Maximize, 0.0, 0.0), 1.0);
        assert_eq!(agile(0.5, 10.0), 1.0);
        assert!((agile(10f64.sqrt(), 10.0) - 0.5).abs() < 1e-12);
        assert_eq!(agile(10.0, 10.0), 0.0);
    }
}
