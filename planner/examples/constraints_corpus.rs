//! Plans the PDDL3 hard-constraint problems of the corpus through the
//! constraint compilation and checks every plan with the validator:
//!
//!     cargo run --release -p planner --example constraints_corpus [-- FILTER] [--limit SECONDS]
//!
//! One line per problem: outcome, time, and the validator's verdict.

use planner::constraints::compile;
use planner::ground::{ground, GroundOptions};
use planner::search::{print_ipc, solve, Outcome, SearchOptions};
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut filter = String::new();
    let mut limit = 10u64;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--limit" {
            limit = args.get(i + 1).and_then(|x| x.parse().ok()).unwrap_or(10);
            i += 1;
        } else {
            filter = args[i].clone();
        }
        i += 1;
    }
    let root = pddl::corpus::benchmarks_dir().join("ipc2006-metrictime-constraints");
    if !root.exists() {
        println!("corpus absent at {}", root.display());
        return;
    }
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .collect();
    dirs.sort();
    let (mut solved, mut valid, mut total) = (0, 0, 0);
    for d in dirs {
        let pairs = std::fs::read_to_string(d.join("pairs.tsv")).unwrap_or_default();
        for line in pairs.lines().skip(1) {
            let mut it = line.split('\t');
            let (Some(p), Some(dom)) = (it.next(), it.next()) else {
                continue;
            };
            let name = format!(
                "{}/{}",
                d.file_name().unwrap_or_default().to_string_lossy(),
                p
            );
            if !name.contains(&filter) {
                continue;
            }
            total += 1;
            let t0 = Instant::now();
            let read = |f: &str| std::fs::read_to_string(d.join(f.trim())).unwrap_or_default();
            let (Ok(dd), Ok(pp)) = (
                pddl::parse::parse_domain(&read(dom), pddl::FileId(0)),
                pddl::parse::parse_problem(&read(p), pddl::FileId(1)),
            ) else {
                println!("{name}: parse error");
                continue;
            };
            let deadline = Instant::now() + Duration::from_secs(limit);
            let g = match ground(
                &dd,
                &pp,
                &GroundOptions {
                    deadline: Some(deadline),
                    ..GroundOptions::default()
                },
            ) {
                Ok(g) => g,
                Err(e) => {
                    println!("{name}: ground: {e}");
                    continue;
                }
            };
            let task = match compile(&g.task) {
                Ok(t) => t,
                Err(e) => {
                    println!("{name}: {e}");
                    continue;
                }
            };
            let mut opts = SearchOptions::default();
            opts.limits.deadline = Some(deadline);
            let out = match solve(&task, &opts) {
                Ok(r) => r.outcome,
                Err(e) => {
                    println!("{name}: {e}");
                    continue;
                }
            };
            let secs = t0.elapsed().as_secs_f64();
            match out {
                Outcome::Solved(plan) => {
                    solved += 1;
                    let text = print_ipc(&plan);
                    let verdict = pddl::parse::parse_plans(&text, pddl::FileId(2))
                        .ok()
                        .and_then(|ps| {
                            validator::validate_plan(
                                &dd,
                                &pp,
                                &ps[0],
                                &validator::Options::default(),
                            )
                            .ok()
                        })
                        .map(|r| r.is_valid());
                    if verdict == Some(true) {
                        valid += 1;
                    }
                    println!("{name}: solved in {secs:.2} s, valid = {verdict:?}");
                }
                o => println!("{name}: {o:?} after {secs:.2} s"),
            }
        }
    }
    println!("problems {total}, solved {solved}, valid {valid}");
}
