//! Grounds every instance of the benchmark corpus and reports failures and
//! the slowest instances (the documented command behind
//! benchmarks/results/grounder.md):
//!
//!     cargo run --release -p planner --example ground_corpus [-- FILTER] [--threads N]
//!
//! The corpus is `$TPLAN_CORPUS` or `../shared/benchmarks`. FILTER keeps the
//! problems whose path contains it (`!TEXT`: those whose path does not). Times are parse + ground wall time of
//! each instance, instances run in parallel on N threads (default 1, so the
//! times are not disturbed by each other). Each instance has a 60 s grounding
//! deadline. Instances over 1 s and failures are also told on stderr as they end.

use planner::ground::{ground, GroundError, GroundOptions};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Row {
    name: String,
    parse_s: f64,
    ground_s: f64,
    outcome: Result<planner::ground::GroundStats, String>,
}

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

fn pairs(root: &Path, filter: &str) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = Vec::new();
    for g in std::fs::read_dir(root).into_iter().flatten().flatten() {
        for d in std::fs::read_dir(g.path()).into_iter().flatten().flatten() {
            if d.path().join("pairs.tsv").exists() {
                dirs.push(d.path());
            }
        }
    }
    dirs.sort();
    for d in dirs {
        let text = std::fs::read_to_string(d.join("pairs.tsv")).unwrap_or_default();
        for line in text.lines().skip(1) {
            let mut it = line.split('\t');
            if let (Some(p), Some(dom)) = (it.next(), it.next()) {
                let path = d.join(p.trim()).to_string_lossy().into_owned();
                let keep = match filter.strip_prefix('!') {
                    Some(ex) => !path.contains(ex),
                    None => path.contains(filter),
                };
                if !keep {
                    continue;
                }
                out.push((d.join(dom.trim()), d.join(p.trim())));
            }
        }
    }
    out
}

fn run(dom: &Path, prob: &Path) -> Row {
    let name = prob
        .strip_prefix(corpus())
        .unwrap_or(prob)
        .display()
        .to_string();
    let t0 = Instant::now();
    let parsed = (|| {
        let dt = std::fs::read_to_string(dom).map_err(|e| e.to_string())?;
        let pt = std::fs::read_to_string(prob).map_err(|e| e.to_string())?;
        let d = pddl::parse::parse_domain(&dt, pddl::FileId(0))
            .map_err(|e| format!("parse domain: {e}"))?;
        let p = pddl::parse::parse_problem(&pt, pddl::FileId(1))
            .map_err(|e| format!("parse problem: {e}"))?;
        Ok::<_, String>((d, p))
    })();
    let parse_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let outcome = match parsed {
        Err(e) => Err(e),
        Ok((d, p)) => ground(
            &d,
            &p,
            &GroundOptions {
                deadline: Some(Instant::now() + std::time::Duration::from_secs(60)),
                ..GroundOptions::default()
            },
        )
        .map(|g| g.stats)
        .map_err(|e: GroundError| format!("ground: {e}")),
    };
    Row {
        name,
        parse_s,
        ground_s: t1.elapsed().as_secs_f64(),
        outcome,
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut filter = String::new();
    let mut threads = 1;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--threads" {
            threads = args.get(i + 1).and_then(|x| x.parse().ok()).unwrap_or(1);
            i += 1;
        } else {
            filter = args[i].clone();
        }
        i += 1;
    }
    let root = corpus();
    if !root.exists() {
        println!("corpus absent at {}", root.display());
        return;
    }
    let list = pairs(&root, &filter);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let t0 = Instant::now();
    let mut rows: Vec<Row> = pool.install(|| {
        list.par_iter()
            .map(|(d, p)| {
                let r = run(d, p);
                if r.ground_s > 1.0 || r.outcome.is_err() {
                    eprintln!(
                        "{} {:.2}s {}",
                        r.name,
                        r.ground_s,
                        r.outcome.as_ref().err().map_or("", |e| e.as_str())
                    );
                }
                r
            })
            .collect()
    });
    let wall = t0.elapsed().as_secs_f64();
    let ok = rows.iter().filter(|r| r.outcome.is_ok()).count();
    println!(
        "instances: {}  grounded: {ok}  failed: {}  wall: {wall:.1} s",
        rows.len(),
        rows.len() - ok
    );
    for r in rows.iter().filter(|r| r.outcome.is_err()) {
        if let Err(e) = &r.outcome {
            println!("FAIL {}: {}", r.name, e.lines().next().unwrap_or(""));
        }
    }
    rows.sort_by(|a, b| b.ground_s.total_cmp(&a.ground_s));
    println!();
    println!("| instance | parse s | ground s | normalise / reach / instantiate / refine / finish s | facts | vars | actions (candidates) | TILs | TIFs |");
    println!("|---|---:|---:|---|---:|---:|---:|---:|---:|");
    let top: usize = std::env::var("TOP")
        .ok()
        .and_then(|x| x.parse().ok())
        .unwrap_or(10);
    for r in rows.iter().filter(|r| r.outcome.is_ok()).take(top) {
        if let Ok(s) = &r.outcome {
            println!(
                "| {} | {:.3} | {:.3} | {:.3} / {:.3} / {:.3} / {:.3} / {:.3} | {} | {} | {} ({}) | {} | {} |",
                r.name,
                r.parse_s,
                r.ground_s,
                s.normalise_s,
                s.reach_s,
                s.instantiate_s,
                s.refine_s,
                s.finish_s,
                s.facts,
                s.numeric_vars,
                s.actions,
                s.candidate_actions,
                s.timed_literals,
                s.timed_fluents
            );
        }
    }
}
