//! A campaign: every planner on every instance of the suites (or one shard of them),
//! resumable, with the outputs of [`crate::output`].

use crate::child::Limits;
use crate::planners::PlannerSpec;
use crate::record::{jsonl_line, read_jsonl, RunRecord, Status};
use crate::run::{run_one, RunSettings};
use crate::suite::{load_suites, Instance};
use crate::BenchError;
use cluster::Shard;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Everything `tplan bench` was asked to do.
#[derive(Clone, Debug)]
pub struct CampaignOptions {
    pub suites: Vec<PathBuf>,
    pub planners: Vec<PlannerSpec>,
    pub limits: Limits,
    pub jobs: usize,
    pub out: PathBuf,
    /// Skip the runs `out/runs.jsonl` already holds.
    pub resume: bool,
    pub validator: Option<String>,
    pub report: crate::output::ReportInputs,
    pub shard: Option<Shard>,
    /// The `tplan` executable for the built-in planners.
    pub tplan: PathBuf,
    /// Show a progress bar (on a terminal).
    pub progress: bool,
    /// Date, machine, version, command line for the report.
    pub provenance: Provenance,
}

/// Where and when a campaign ran (kept in `campaign.json`, shown in the report).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    pub date: String,
    pub machine: String,
    pub tplan_version: String,
    pub command: String,
}

/// `campaign.json`: the settings of the campaign in an output folder.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CampaignFile {
    pub planners: Vec<String>,
    pub time_limit_s: f64,
    pub memory_limit_mb: Option<u64>,
    pub instances: usize,
    pub shard: Option<String>,
    pub provenance: Provenance,
}

/// What a campaign did.
#[derive(Clone, Debug, Default)]
pub struct CampaignOutcome {
    /// Every record of the output folder (earlier ones included when resuming).
    pub records: Vec<RunRecord>,
    /// Runs done now.
    pub ran: usize,
    /// Runs skipped because the folder already had them (`--resume`).
    pub resumed: usize,
    pub summary: crate::output::Summary,
}

/// One planner on one instance, with its index in the full campaign.
#[derive(Clone, Debug)]
pub struct Task {
    pub index: usize,
    pub planner: usize,
    pub instance: usize,
}

/// Every (instance, planner) pair in campaign order (instance-major), the shard's only.
pub fn tasks(instances: usize, planners: usize, shard: Option<&Shard>) -> Vec<Task> {
    let mut out = Vec::new();
    for i in 0..instances {
        for p in 0..planners {
            let index = i * planners + p;
            if shard.is_none_or(|s| s.owns(index)) {
                out.push(Task {
                    index,
                    planner: p,
                    instance: i,
                });
            }
        }
    }
    out
}

/// Runs the campaign and writes every output.
pub fn run_campaign(opts: &CampaignOptions) -> Result<CampaignOutcome, BenchError> {
    let instances: Vec<Instance> = load_suites(&opts.suites)?;
    if instances.is_empty() {
        return Err(BenchError::Usage("the suites hold no instance".into()));
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| BenchError::io(&opts.out, e))?;
    let jsonl = opts.out.join("runs.jsonl");
    let mut records = read_jsonl(&jsonl)?;
    if !records.is_empty() && !opts.resume {
        return Err(BenchError::Usage(format!(
            "`{}` already holds {} runs: pass --resume to continue that campaign, or another --out",
            jsonl.display(),
            records.len()
        )));
    }
    let all = tasks(instances.len(), opts.planners.len(), opts.shard.as_ref());
    let done: HashSet<(String, String)> = records.iter().map(RunRecord::key).collect();
    let todo: Vec<Task> = all
        .into_iter()
        .filter(|t| {
            !done.contains(&(
                opts.planners[t.planner].name.clone(),
                instances[t.instance].key(),
            ))
        })
        .collect();
    let resumed = records.len();
    // Rewrite the file: drops a last line an interruption cut short.
    let mut text = String::new();
    for r in &records {
        text.push_str(&jsonl_line(r));
    }
    crate::output::write_atomic(&jsonl, text.as_bytes())?;
    let file = CampaignFile {
        planners: opts.planners.iter().map(|p| p.name.clone()).collect(),
        time_limit_s: opts.limits.time_s,
        memory_limit_mb: opts.limits.memory_mb,
        instances: instances.len(),
        shard: opts.shard.as_ref().map(|s| s.to_string()),
        provenance: opts.provenance.clone(),
    };
    crate::output::write_campaign_file(&opts.out, &file)?;

    let interrupt = Interrupt::catch().map_err(|e| BenchError::io(&opts.out, e))?;
    let settings = RunSettings {
        limits: opts.limits,
        tplan: opts.tplan.clone(),
        validator: opts.validator.clone(),
        out: opts.out.clone(),
        stop: interrupt.stop.clone(),
    };
    let bar = if opts.progress {
        indicatif::ProgressBar::new(todo.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} runs [{elapsed_precise} < {eta_precise}] {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let appender = Mutex::new(
        std::fs::OpenOptions::new()
            .append(true)
            .open(&jsonl)
            .map_err(|e| BenchError::io(&jsonl, e))?,
    );
    let fresh: Mutex<Vec<(usize, RunRecord)>> = Mutex::new(Vec::new());
    let next = AtomicUsize::new(0);
    let write_error: Mutex<Option<BenchError>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..opts.jobs.max(1) {
            scope.spawn(|| loop {
                if interrupt.raised().is_some() {
                    break;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(task) = todo.get(i) else { break };
                let spec = &opts.planners[task.planner];
                let instance = &instances[task.instance];
                let record = run_one(spec, instance, &settings);
                if interrupt.raised().is_some() {
                    // Killed by the interruption, or ended as it came: not recorded,
                    // so `--resume` runs it again.
                    break;
                }
                if record.invalid_plans > 0 {
                    bar.println(format!(
                        "INVALID PLAN: {} on {}: {}",
                        record.planner,
                        record.instance(),
                        record.note
                    ));
                } else if matches!(record.status, Status::Crash | Status::Error) {
                    bar.println(format!(
                        "{}: {} on {}: {}",
                        record.status.as_str(),
                        record.planner,
                        record.instance(),
                        record.note
                    ));
                }
                bar.set_message(format!("{} {}", record.planner, record.instance()));
                if let Ok(mut f) = appender.lock() {
                    if let Err(e) = f
                        .write_all(jsonl_line(&record).as_bytes())
                        .and_then(|_| f.flush())
                    {
                        if let Ok(mut slot) = write_error.lock() {
                            slot.get_or_insert(BenchError::io(&jsonl, e));
                        }
                    }
                }
                if let Ok(mut all) = fresh.lock() {
                    all.push((task.index, record));
                }
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    let raised = interrupt.raised();
    drop(interrupt);
    if let Some(e) = write_error.into_inner().ok().flatten() {
        return Err(e);
    }
    if let Some(signal) = raised {
        let recorded = records.len() + fresh.lock().map(|f| f.len()).unwrap_or(0);
        return Err(BenchError::Interrupted {
            signal,
            recorded,
            jsonl,
        });
    }
    let mut fresh = fresh.into_inner().unwrap_or_default();
    fresh.sort_by_key(|(i, _)| *i);
    let ran = fresh.len();
    records.extend(fresh.into_iter().map(|(_, r)| r));
    let summary = crate::output::write_outputs(&opts.out, &records, &file, &opts.report)?;
    Ok(CampaignOutcome {
        records,
        ran,
        resumed,
        summary,
    })
}

/// SIGINT and SIGTERM caught for the length of a campaign: the running process
/// trees are killed (they run in their own process groups, so a terminal's Ctrl-C or
/// Slurm's SIGTERM would not reach them), no new run starts, and the runs recorded
/// so far stay for `--resume`. The default handling comes back on drop.
struct Interrupt {
    stop: Arc<AtomicBool>,
    signal: Arc<AtomicUsize>,
    ids: Vec<signal_hook::SigId>,
}

impl Interrupt {
    fn catch() -> std::io::Result<Interrupt> {
        let mut interrupt = Interrupt {
            stop: Arc::new(AtomicBool::new(false)),
            signal: Arc::new(AtomicUsize::new(0)),
            ids: Vec::new(),
        };
        for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            interrupt.ids.push(signal_hook::flag::register_usize(
                sig,
                interrupt.signal.clone(),
                sig as usize,
            )?);
            interrupt
                .ids
                .push(signal_hook::flag::register(sig, interrupt.stop.clone())?);
        }
        Ok(interrupt)
    }

    /// The signal that interrupted the campaign, if one came.
    fn raised(&self) -> Option<i32> {
        self.stop
            .load(Ordering::SeqCst)
            .then(|| self.signal.load(Ordering::SeqCst) as i32)
    }
}

impl Drop for Interrupt {
    fn drop(&mut self) {
        for id in self.ids.drain(..) {
            signal_hook::low_level::unregister(id);
        }
    }
}

impl Provenance {
    /// This machine, now, with the given version and command line.
    pub fn here(tplan_version: &str, command: &str) -> Provenance {
        Provenance {
            date: utc_now(),
            machine: machine_description(),
            tplan_version: tplan_version.to_string(),
            command: command.to_string(),
        }
    }
}

/// `YYYY-MM-DD HH:MM UTC`.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60
    )
}

/// CPU model, cores, memory and kernel, from `/proc`.
pub fn machine_description() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find_map(|l| l.strip_prefix("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, m)| m.trim().to_string())
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let memory_gib = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| {
            m.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map(|kb| kb / (1024.0 * 1024.0))
        .unwrap_or(0.0);
    let kernel = std::fs::read_to_string("/proc/sys/kernel/osrelease")
        .map(|k| k.trim().to_string())
        .unwrap_or_default();
    format!("{model}, {cores} cores, {memory_gib:.0} GiB, Linux {kernel}")
}
