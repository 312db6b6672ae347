//! The files under `--out DIR`: `campaign.json`, `runs.jsonl`, `runs.csv`,
//! `report.md`, `cactus.{svg,png}`, `coverage-over-time.{svg,png}`,
//! `quality-over-time.{svg,png}`; and `tplan bench merge`.

use crate::campaign::CampaignFile;
use crate::record::{csv, jsonl_line, read_jsonl, RunRecord};
use crate::score::{scoreboard, BestKnown, Scoreboard};
use crate::validate::Direction;
use crate::BenchError;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// What the report adds to the runs: reference values and recorded baselines.
#[derive(Clone, Debug, Default)]
pub struct ReportInputs {
    /// `--reference FILE`: best known values (`../shared/oracle/best-known.csv`).
    pub references: Vec<PathBuf>,
    /// `--baseline NAME=CSV`: recorded runs of other planners.
    pub baselines: Vec<(String, PathBuf)>,
}

/// One invalid plan, for the loud part of the report.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidPlan {
    pub planner: String,
    pub instance: String,
    pub plan: usize,
    pub file: String,
    pub reason: String,
}

/// What the outputs say, for the command line to print.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    pub board: Scoreboard,
    pub invalid: Vec<InvalidPlan>,
    /// The runs and the recorded baselines, in report order.
    pub rows: Vec<RunRecord>,
    pub best: BestKnown,
    /// Figures that could not be drawn (the reason).
    pub plot_errors: Vec<String>,
}

pub fn write_campaign_file(out: &Path, file: &CampaignFile) -> Result<(), BenchError> {
    let path = out.join("campaign.json");
    let text = serde_json::to_string_pretty(file).unwrap_or_default() + "\n";
    write_atomic(&path, text.as_bytes())
}

pub fn read_campaign_file(dir: &Path) -> Result<CampaignFile, BenchError> {
    let path = dir.join("campaign.json");
    let text = std::fs::read_to_string(&path).map_err(|e| BenchError::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| BenchError::Usage(format!("`{}`: {e}", path.display())))
}

/// Writes through a temporary file and a rename: never a half-written output
/// ([`pddl::output::write_atomically`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BenchError> {
    pddl::output::write_atomically(path, bytes).map_err(|e| BenchError::io(path, e))
}

/// The runs in report order: planner order of the campaign, then instance.
fn ordered(records: &[RunRecord], planners: &[String]) -> Vec<RunRecord> {
    let rank = |p: &str| planners.iter().position(|q| q == p).unwrap_or(usize::MAX);
    let mut rows = records.to_vec();
    rows.sort_by(|a, b| {
        (rank(&a.planner), &a.planner, &a.folder, &a.problem).cmp(&(
            rank(&b.planner),
            &b.planner,
            &b.folder,
            &b.problem,
        ))
    });
    rows
}

/// Writes `runs.csv`, `report.md` and the figures from the live `records` (already in
/// `runs.jsonl`), the reference files and the baselines.
pub fn write_outputs(
    out: &Path,
    records: &[RunRecord],
    file: &CampaignFile,
    inputs: &ReportInputs,
) -> Result<Summary, BenchError> {
    let directions: HashMap<String, Direction> = records
        .iter()
        .map(|r| (r.instance(), r.direction))
        .collect();
    let mut rows = records.to_vec();
    let mut planners = file.planners.clone();
    for (name, path) in &inputs.baselines {
        if planners.contains(name) {
            return Err(BenchError::Usage(format!(
                "baseline `{name}` has the name of a planner of the campaign"
            )));
        }
        rows.extend(crate::baseline::read_baseline(
            name,
            path,
            &directions,
            file.time_limit_s,
        )?);
        planners.push(name.clone());
    }
    let rows = ordered(&rows, &planners);
    let mut best = BestKnown::default();
    for r in &inputs.references {
        crate::score::read_reference(r, &mut best)?;
    }
    best.add_runs(&rows);
    let board = scoreboard(&rows, &best, &planners);
    let invalid: Vec<InvalidPlan> = rows
        .iter()
        .flat_map(|r| {
            r.plans
                .iter()
                .filter(|p| p.is_invalid())
                .map(|p| InvalidPlan {
                    planner: r.planner.clone(),
                    instance: r.instance(),
                    plan: p.index,
                    file: p.file.clone(),
                    reason: p.reason(),
                })
        })
        .collect();
    write_atomic(&out.join("runs.csv"), csv(&rows).as_bytes())?;
    let mut summary = Summary {
        board,
        invalid,
        rows,
        best,
        plot_errors: Vec::new(),
    };
    summary.plot_errors = crate::plots::draw_all(out, &summary, file.time_limit_s);
    let report = crate::report::markdown(&summary, file, inputs);
    write_atomic(&out.join("report.md"), report.as_bytes())?;
    Ok(summary)
}

/// `tplan bench merge DIR... --out OUT`: the runs of every folder (shards of one
/// campaign) into one folder, with the same outputs as one run.
pub fn merge(dirs: &[PathBuf], out: &Path, inputs: &ReportInputs) -> Result<Summary, BenchError> {
    if dirs.is_empty() {
        return Err(BenchError::Usage("merge needs at least one folder".into()));
    }
    let mut file: Option<CampaignFile> = None;
    let mut records: Vec<RunRecord> = Vec::new();
    let mut seen = HashSet::new();
    for dir in dirs {
        let f = read_campaign_file(dir)?;
        match &mut file {
            None => file = Some(f),
            Some(first) => {
                if first.time_limit_s != f.time_limit_s
                    || first.memory_limit_mb != f.memory_limit_mb
                {
                    return Err(BenchError::Usage(format!(
                        "`{}` ran with other limits than `{}`",
                        dir.display(),
                        dirs[0].display()
                    )));
                }
                for p in f.planners {
                    if !first.planners.contains(&p) {
                        first.planners.push(p);
                    }
                }
                first.instances = first.instances.max(f.instances);
            }
        }
        for r in read_jsonl(&dir.join("runs.jsonl"))? {
            if !seen.insert(r.key()) {
                return Err(BenchError::Usage(format!(
                    "{} on {} is in two of the merged folders",
                    r.planner,
                    r.instance()
                )));
            }
            records.push(r);
        }
    }
    let mut file = file.unwrap_or_default();
    file.shard = None;
    std::fs::create_dir_all(out).map_err(|e| BenchError::io(out, e))?;
    let records = ordered(&records, &file.planners);
    let mut text = String::new();
    for r in &records {
        text.push_str(&jsonl_line(r));
    }
    write_atomic(&out.join("runs.jsonl"), text.as_bytes())?;
    write_campaign_file(out, &file)?;
    write_outputs(out, &records, &file, inputs)
}
