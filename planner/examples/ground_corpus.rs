//! Grounds every instance of the benchmark corpus, one child process per
//! instance, and reports outcomes, peak memory and the slowest instances (the
//! documented command behind benchmarks/results/grounder.md):
//!
//!     cargo run --release -p planner --example ground_corpus -- \
//!         [FILTER...] [--threads N] [--time-limit S] [--mem-mb M] [--csv PATH] [--top K]
//!
//! The corpus is `$TPLAN_CORPUS` or `../shared/benchmarks`. A FILTER keeps
//! the problems whose path contains it; `!TEXT` drops those whose path does
//! (several filters: all must hold). Each instance runs in a child process
//! (this program re-executed with `--one DOMAIN PROBLEM`) under
//! `ulimit -v` of `--mem-mb` MiB (default 4096) and with a grounding deadline
//! of `--time-limit` seconds (default 60; the child is killed 10 s after it).
//! N children run at a time (default 1, so times do not disturb each other).
//!
//! Outcome classes: `grounded`; `unsolvable` (proved at grounding: a goal is
//! delete-relaxed unreachable, a correct answer); `refused` (an unsupported
//! feature, named); `error` (input errors, panics, anything else); `limit`
//! (deadline, size cap, out of memory under the cap, killed). Peak RSS is the
//! child's `VmHWM` (for a killed child: the last value the parent sampled).
//! Printed: counts per class, every non-grounded instance with its reason,
//! the instances missing the 5 s / 2 GiB target, the slowest K (default 10)
//! with phase times and counts; `--csv PATH` writes one row per instance.

use planner::ground::{ground, GroundError, GroundOptions};
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The time and memory target of issue 4.
const TARGET_S: f64 = 5.0;
const TARGET_MB: f64 = 2048.0;

struct Opts {
    filters: Vec<String>,
    threads: usize,
    time_limit: f64,
    mem_mb: u64,
    csv: Option<PathBuf>,
    top: usize,
}

/// What one child reported (or what the parent saw of it).
#[derive(Default)]
struct Row {
    name: String,
    class: String,
    reason: String,
    parse_s: f64,
    ground_s: f64,
    wall_s: f64,
    peak_mb: f64,
    stats: Value,
}

impl Row {
    fn stat(&self, k: &str) -> f64 {
        self.stats.get(k).and_then(Value::as_f64).unwrap_or(0.0)
    }
    fn count(&self, k: &str) -> u64 {
        self.stats.get(k).and_then(Value::as_u64).unwrap_or(0)
    }
    fn time(&self) -> f64 {
        self.parse_s + self.ground_s
    }
}

fn pairs(root: &Path, filters: &[String]) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for d in pddl::corpus::folders(root, &[]) {
        for pair in pddl::corpus::pairs(&d).unwrap_or_default() {
            let path = pair.problem.to_string_lossy().into_owned();
            let keep = filters.iter().all(|f| match f.strip_prefix('!') {
                Some(ex) => !path.contains(ex),
                None => path.contains(f.as_str()),
            });
            if keep {
                out.push((pair.domain, pair.problem));
            }
        }
    }
    out
}

fn vm_hwm_kb(status: &str) -> Option<u64> {
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// Child mode: ground one instance, print one JSON line (with `dump`: the
/// ground task's dump after it, to compare tasks across builds).
fn one(dom: &Path, prob: &Path, time_limit: f64, dump: bool) {
    let t0 = Instant::now();
    let out = match pddl::load::load(dom, Some(prob), &[]) {
        Err(e) => {
            let text = pddl::render::render(&e.diagnostics, &e.sources);
            let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
            json!({"class": "error", "reason": format!("input: {first}"),
                   "parse_s": t0.elapsed().as_secs_f64()})
        }
        Ok(loaded) => {
            let parse_s = t0.elapsed().as_secs_f64();
            let Some(problem) = &loaded.problem else {
                println!(
                    "{}",
                    json!({"class": "error", "reason": "no problem loaded"})
                );
                return;
            };
            let t1 = Instant::now();
            let opts = GroundOptions {
                deadline: Some(t1 + Duration::from_secs_f64(time_limit)),
                ..GroundOptions::default()
            };
            let r = ground(&loaded.domain, problem, &opts);
            let ground_s = t1.elapsed().as_secs_f64();
            let (class, reason, stats) = match r {
                Ok(g) => {
                    if dump {
                        print!("{}", g.task.dump());
                    }
                    ("grounded", String::new(), json!(g.stats))
                }
                Err(e) => {
                    let class = match &e {
                        GroundError::Unsolvable { .. } => "unsolvable",
                        GroundError::Unsupported { .. } | GroundError::NonLinear { .. } => {
                            "refused"
                        }
                        GroundError::TimeLimit { .. } | GroundError::TooLarge { .. } => "limit",
                        _ => "error",
                    };
                    let reason = match &e {
                        GroundError::NonLinear { .. } => "non-linear numeric expression".into(),
                        GroundError::Unsupported { feature, .. } => feature.clone(),
                        e => e.to_string(),
                    };
                    (class, reason, Value::Null)
                }
            };
            json!({"class": class, "reason": reason, "parse_s": parse_s,
                   "ground_s": ground_s, "stats": stats})
        }
    };
    let mut out = out;
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    if let (Some(kb), Some(o)) = (vm_hwm_kb(&status), out.as_object_mut()) {
        o.insert("peak_kb".into(), json!(kb));
    }
    println!("{out}");
}

/// Parent side of one instance: run the child under the caps, classify.
fn run(exe: &Path, dom: &Path, prob: &Path, name: String, o: &Opts) -> Row {
    let mut row = Row {
        name,
        ..Row::default()
    };
    let t0 = Instant::now();
    let spawned = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {} && exec \"$@\"", o.mem_mb * 1024))
        .arg("sh")
        .arg(exe)
        .arg("--one")
        .arg(dom)
        .arg(prob)
        .arg("--time-limit")
        .arg(o.time_limit.to_string())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let mut child = match spawned {
        Ok(c) => c,
        Err(e) => {
            row.class = "error".into();
            row.reason = format!("cannot start the child: {e}");
            return row;
        }
    };
    // Drain the pipes on threads so a chatty child never blocks.
    let drain = |p: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut s = String::new();
            if let Some(mut p) = p {
                let _ = p.read_to_string(&mut s);
            }
            s
        })
    };
    let out_t = drain(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let err_t = drain(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let status_path = format!("/proc/{}/status", child.id());
    let kill_at = Duration::from_secs_f64(o.time_limit + 10.0);
    let mut sampled_kb = 0u64;
    let mut killed = false;
    let mut nap = Duration::from_millis(1);
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) => {}
            Err(_) => break None,
        }
        if let Some(kb) = std::fs::read_to_string(&status_path)
            .ok()
            .as_deref()
            .and_then(vm_hwm_kb)
        {
            sampled_kb = sampled_kb.max(kb);
        }
        if !killed && t0.elapsed() > kill_at {
            let _ = child.kill();
            killed = true;
        }
        std::thread::sleep(nap);
        nap = (nap * 2).min(Duration::from_millis(20));
    };
    row.wall_s = t0.elapsed().as_secs_f64();
    let stdout = out_t.join().unwrap_or_default();
    let stderr = err_t.join().unwrap_or_default();
    row.peak_mb = sampled_kb as f64 / 1024.0;
    let report: Option<Value> = stdout
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok());
    if let Some(v) = report {
        let s = |k: &str| v.get(k).and_then(Value::as_str).unwrap_or("").to_string();
        let f = |k: &str| v.get(k).and_then(Value::as_f64).unwrap_or(0.0);
        row.class = s("class");
        row.reason = s("reason");
        row.parse_s = f("parse_s");
        row.ground_s = f("ground_s");
        if let Some(kb) = v.get("peak_kb").and_then(Value::as_f64) {
            row.peak_mb = kb / 1024.0;
        }
        row.stats = v.get("stats").cloned().unwrap_or(Value::Null);
        return row;
    }
    let last = stderr
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .to_string();
    row.ground_s = row.wall_s;
    if killed {
        row.class = "limit".into();
        row.reason = format!("killed after {:.0} s", row.wall_s);
    } else if stderr.contains("memory allocation of") {
        row.class = "limit".into();
        row.reason = format!("out of memory under the {} MiB cap", o.mem_mb);
    } else {
        row.class = "error".into();
        let code = status
            .map(|s| format!("{s}"))
            .unwrap_or_else(|| "unknown status".into());
        row.reason = format!("child ended without a report ({code}): {last}");
    }
    row
}

fn parse_args() -> Result<Opts, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut o = Opts {
        filters: Vec::new(),
        threads: 1,
        time_limit: 60.0,
        mem_mb: 4096,
        csv: None,
        top: 10,
    };
    let mut i = 0;
    while i < args.len() {
        let val = |i: usize| {
            args.get(i + 1)
                .cloned()
                .ok_or_else(|| format!("{} needs a value", args[i]))
        };
        match args[i].as_str() {
            "--threads" => o.threads = val(i)?.parse().map_err(|e| format!("--threads: {e}"))?,
            "--time-limit" => {
                o.time_limit = val(i)?.parse().map_err(|e| format!("--time-limit: {e}"))?
            }
            "--mem-mb" => o.mem_mb = val(i)?.parse().map_err(|e| format!("--mem-mb: {e}"))?,
            "--csv" => o.csv = Some(PathBuf::from(val(i)?)),
            "--top" => o.top = val(i)?.parse().map_err(|e| format!("--top: {e}"))?,
            f => {
                o.filters.push(f.to_string());
                i += 1;
                continue;
            }
        }
        i += 2;
    }
    if !(o.time_limit.is_finite() && o.time_limit > 0.0) {
        return Err("--time-limit must be a positive number of seconds".into());
    }
    o.threads = o.threads.max(1);
    Ok(o)
}

fn csv_field(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "'").replace('\n', " "))
}

fn write_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "instance,class,reason,parse_s,ground_s,wall_s,peak_rss_mb,normalise_s,reach_s,instantiate_s,refine_s,finish_s,facts,vars,candidates,after_statics,actions,tils,tifs")?;
    for r in rows {
        writeln!(
            f,
            "{},{},{},{:.4},{:.4},{:.4},{:.1},{:.4},{:.4},{:.4},{:.4},{:.4},{},{},{},{},{},{},{}",
            csv_field(&r.name),
            r.class,
            csv_field(&r.reason),
            r.parse_s,
            r.ground_s,
            r.wall_s,
            r.peak_mb,
            r.stat("normalise_s"),
            r.stat("reach_s"),
            r.stat("instantiate_s"),
            r.stat("refine_s"),
            r.stat("finish_s"),
            r.count("facts"),
            r.count("numeric_vars"),
            r.count("candidate_actions"),
            r.count("actions_after_statics"),
            r.count("actions"),
            r.count("timed_literals"),
            r.count("timed_fluents"),
        )?;
    }
    f.flush()
}

fn report(rows: &[Row], o: &Opts, wall: f64) {
    const CLASSES: [&str; 5] = ["grounded", "unsolvable", "refused", "error", "limit"];
    println!(
        "instances: {}  wall: {wall:.1} s  threads: {}  caps: {} s, {} MiB",
        rows.len(),
        o.threads,
        o.time_limit,
        o.mem_mb
    );
    for c in CLASSES {
        println!("  {c:<11} {}", rows.iter().filter(|r| r.class == c).count());
    }
    let mut by_feature: Vec<(String, usize)> = Vec::new();
    for r in rows.iter().filter(|r| r.class == "refused") {
        match by_feature.iter_mut().find(|(f, _)| *f == r.reason) {
            Some((_, n)) => *n += 1,
            None => by_feature.push((r.reason.clone(), 1)),
        }
    }
    by_feature.sort();
    println!("\nrefusals by feature:");
    for (f, n) in &by_feature {
        println!("  {n:>5}  {f}");
    }
    println!("\nnot grounded:");
    for r in rows.iter().filter(|r| r.class != "grounded") {
        println!("  {} {}: {}", r.class, r.name, r.reason);
    }
    println!("\nmissing the target ({TARGET_S} s parse + ground, {TARGET_MB} MiB peak RSS):");
    for r in rows.iter().filter(|r| {
        r.class == "limit"
            || (r.class == "grounded" && (r.time() > TARGET_S || r.peak_mb > TARGET_MB))
    }) {
        println!(
            "  {} {}: {:.2} s, {:.0} MiB",
            r.class,
            r.name,
            r.time(),
            r.peak_mb
        );
    }
    let mut slow: Vec<&Row> = rows.iter().filter(|r| r.class == "grounded").collect();
    slow.sort_by(|a, b| b.time().total_cmp(&a.time()).then(a.name.cmp(&b.name)));
    println!("\nslowest {} grounded:\n", o.top);
    println!("| instance | parse + ground s | normalise / reach / instantiate / refine / finish s | peak RSS MiB | facts | vars | actions: candidates / after statics / final | TILs | TIFs |");
    println!("|---|---:|---|---:|---:|---:|---|---:|---:|");
    for r in slow.iter().take(o.top) {
        println!(
            "| {} | {:.2} | {:.2} / {:.2} / {:.2} / {:.2} / {:.2} | {:.0} | {} | {} | {} / {} / {} | {} | {} |",
            r.name,
            r.time(),
            r.stat("normalise_s"),
            r.stat("reach_s"),
            r.stat("instantiate_s"),
            r.stat("refine_s"),
            r.stat("finish_s"),
            r.peak_mb,
            r.count("facts"),
            r.count("numeric_vars"),
            r.count("candidate_actions"),
            r.count("actions_after_statics"),
            r.count("actions"),
            r.count("timed_literals"),
            r.count("timed_fluents"),
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("--one") {
        let (Some(dom), Some(prob)) = (args.get(2), args.get(3)) else {
            eprintln!("usage: ground_corpus --one DOMAIN PROBLEM [--time-limit S] [--dump]");
            std::process::exit(2);
        };
        let rest = args.get(4..).unwrap_or(&[]);
        let limit = rest
            .iter()
            .position(|a| a == "--time-limit")
            .and_then(|i| rest.get(i + 1))
            .and_then(|x| x.parse().ok())
            .unwrap_or(60.0);
        let dump = rest.iter().any(|a| a == "--dump");
        one(Path::new(dom), Path::new(prob), limit, dump);
        return;
    }
    let o = match parse_args() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("ground_corpus: {e}");
            std::process::exit(2);
        }
    };
    let root = pddl::corpus::benchmarks_dir();
    if !root.exists() {
        println!("corpus absent at {}", root.display());
        return;
    }
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => {
            eprintln!("ground_corpus: cannot find my own executable: {e}");
            std::process::exit(2);
        }
    };
    let list = pairs(&root, &o.filters);
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Row>> = Mutex::new(Vec::with_capacity(list.len()));
    let t0 = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..o.threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some((d, p)) = list.get(i) else { break };
                let name = p.strip_prefix(&root).unwrap_or(p).display().to_string();
                let r = run(&exe, d, p, name, &o);
                if r.class != "grounded" || r.time() > 1.0 {
                    eprintln!(
                        "[{}/{}] {} {} {:.2}s {:.0}MiB {}",
                        i + 1,
                        list.len(),
                        r.class,
                        r.name,
                        r.time(),
                        r.peak_mb,
                        r.reason
                    );
                }
                if let Ok(mut v) = rows.lock() {
                    v.push(r);
                }
            });
        }
    });
    let wall = t0.elapsed().as_secs_f64();
    let mut rows = rows.into_inner().unwrap_or_default();
    rows.sort_by(|a, b| a.name.cmp(&b.name));
    if let Some(path) = &o.csv {
        if let Err(e) = write_csv(path, &rows) {
            eprintln!("ground_corpus: cannot write {}: {e}", path.display());
        }
    }
    report(&rows, &o, wall);
}
