//! tplan's reward on generated UAV missions as a fraction of the exact
//! optimum (the reference solver in `tests/support/uav_optimum.rs`):
//!
//!     cargo run --release -p planner --example mission_optimum -- \
//!         [--sizes 6-17] [--seeds 1-10] [--limit SECONDS] [--csv FILE] [--no-dominance] [--threads N]
//!         [--relaxation auto|counting|timed] [--no-aspiration] [--no-reward-bound] [--no-post]
//!
//! Each mission is `tplan gen uav --seed S --max-patterns N --modes 2`
//! (more modes when two do not give N candidates). One anytime run of
//! `--limit` seconds per mission gives both columns: the best reward found
//! within 1 s and within the limit. The best plan is checked with the
//! validator, whose value must equal the planner's. Prints one line per
//! mission and a table per size (mean and worst fraction). `--no-dominance`
//! switches off the dominance pruning (`SearchOptions::dominance`);
//! `--relaxation` forces the heuristic's graph (`SearchOptions::relaxation`);
//! `--no-aspiration` runs the earlier improvement rounds
//! (`SearchOptions::aspiration`, `planner::search::aspire`);
//! `--no-reward-bound` switches off the time-aware reward bound
//! (`SearchOptions::reward_bound`, `planner::search::reward_bound`);
//! `--no-post` the post-processing, waiting for richer steps included
//! (`SearchOptions::post`, `planner::search::delay`).

#[path = "../tests/support/uav_optimum.rs"]
mod uav_optimum;

use generators::map::scotland;
use generators::sat::emit::{domain_text, problem_text};
use generators::sat::mission::{generate, MissionConfig, Vehicle};
use planner::ground::{ground, GroundOptions};
use planner::heuristic::Relaxation;
use planner::search::{print_ipc, solve_anytime, SearchOptions};
use std::collections::BTreeMap;
use std::io::Write as _;
use std::time::{Duration, Instant};

fn range(s: &str) -> Vec<u64> {
    match s.split_once('-') {
        Some((a, b)) => (a.parse().unwrap_or(1)..=b.parse().unwrap_or(1)).collect(),
        None => s.split(',').filter_map(|x| x.parse().ok()).collect(),
    }
}

/// The mission text for `seed` with exactly `size` candidates, if one of
/// a few mode counts gives that many.
fn mission(seed: u64, size: usize) -> Option<String> {
    let map = scotland().ok()?;
    for modes in 2..=4 {
        let mut cfg = MissionConfig::new(Vehicle::Uav);
        cfg.seed = seed;
        cfg.max_patterns = size;
        cfg.modes_per_checkpoint = modes;
        let m = generate(&map, &cfg).ok()?;
        if m.candidates.len() == size {
            return Some(problem_text(
                &m,
                &format!("tplan gen uav --seed {seed} --max-patterns {size} --modes {modes}"),
            ));
        }
    }
    None
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut sizes = range("6-17");
    let mut seeds = range("1-10");
    let mut limit = 10.0f64;
    let mut csv: Option<String> = None;
    let mut dominance = true;
    let mut aspiration = true;
    let mut reward_bound = true;
    let mut post = true;
    let mut show = false;
    let mut threads = 1usize;
    let mut relaxation = Relaxation::Auto;
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--no-dominance" {
            dominance = false;
            i += 1;
            continue;
        }
        if args[i] == "--no-reward-bound" {
            reward_bound = false;
            i += 1;
            continue;
        }
        if args[i] == "--show" {
            show = true;
            i += 1;
            continue;
        }
        if args[i] == "--no-post" {
            post = false;
            i += 1;
            continue;
        }
        if args[i] == "--no-aspiration" {
            aspiration = false;
            i += 1;
            continue;
        }
        let val = args
            .get(i + 1)
            .unwrap_or_else(|| panic!("{} wants a value", args[i]))
            .clone();
        match args[i].as_str() {
            "--sizes" => sizes = range(&val),
            "--seeds" => seeds = range(&val),
            "--limit" => limit = val.parse().unwrap_or(10.0),
            "--csv" => csv = Some(val),
            "--threads" => threads = val.parse().unwrap_or(1),
            "--relaxation" => {
                relaxation = match val.as_str() {
                    "auto" => Relaxation::Auto,
                    "counting" => Relaxation::Counting,
                    "timed" => Relaxation::Timed,
                    other => panic!("unknown relaxation {other} (auto, counting, timed)"),
                }
            }
            other => panic!("unknown argument {other}"),
        }
        i += 2;
    }
    let domain_src = domain_text(Vehicle::Uav);
    let domain = pddl::parse::parse_domain(domain_src, pddl::FileId(0)).expect("UAV domain");
    let mut rows: BTreeMap<u64, Vec<(f64, f64)>> = BTreeMap::new();
    let mut out = csv.map(|p| std::fs::File::create(p).expect("csv file"));
    if let Some(f) = out.as_mut() {
        let _ = writeln!(
            f,
            "size,seed,optimum,labels,solver_s,first_s,at_1s,at_limit,plans,valid"
        );
    }
    for &size in &sizes {
        for &seed in &seeds {
            let Some(text) = mission(seed, size as usize) else {
                println!("size {size} seed {seed}: no mission with exactly {size} candidates");
                continue;
            };
            let problem = pddl::parse::parse_problem(&text, pddl::FileId(1)).expect("problem");
            let model = uav_optimum::read(&problem).expect("UAV model");
            let t0 = Instant::now();
            let Some(opt) = model.solve(50_000_000) else {
                println!("size {size} seed {seed}: exact solver over its label cap");
                continue;
            };
            let solver_s = t0.elapsed().as_secs_f64();
            let task = ground(&domain, &problem, &GroundOptions::default())
                .expect("grounds")
                .task;
            let mut opts = SearchOptions {
                dominance,
                aspiration,
                reward_bound,
                post,
                threads,
                relaxation,
                ..SearchOptions::default()
            };
            let start = Instant::now();
            opts.limits.deadline = Some(start + Duration::from_secs_f64(limit));
            let r = solve_anytime(&task, &opts, false, &mut |_| {}).expect("supported");
            let value_by = |secs: f64| {
                r.plans
                    .iter()
                    .filter(|f| f.elapsed.as_secs_f64() <= secs)
                    .filter_map(|f| f.plan.metric)
                    .fold(0.0, f64::max)
            };
            let (v1, vl) = (value_by(1.0), value_by(limit + 1.0));
            let valid = r.best().is_none_or(|b| {
                let plan_text = print_ipc(&b.plan);
                let plans = pddl::parse::parse_plans(&plan_text, pddl::FileId(2)).expect("plan");
                let rep = validator::validate_plan(
                    &domain,
                    &problem,
                    &plans[0],
                    &validator::Options::default(),
                )
                .expect("validates");
                rep.is_valid()
                    && rep
                        .value
                        .zip(b.plan.metric)
                        .is_some_and(|(a, m)| (a - m).abs() < 1e-6)
            });
            let first_s = r
                .plans
                .first()
                .map_or(f64::NAN, |f| f.elapsed.as_secs_f64());
            let frac = |v: f64| {
                if opt.reward > 0.0 {
                    v / opt.reward
                } else {
                    1.0
                }
            };
            println!(
                "size {size:2} seed {seed:2}: optimum {:.4} ({} patterns, {} labels, {:.2} s); tplan {:.4} at 1 s ({:.1}%), {:.4} at {limit} s ({:.1}%), {} plans, {} of {} evaluated pruned, stop {:?}{}",
                opt.reward,
                opt.steps.len(),
                opt.labels,
                solver_s,
                v1,
                100.0 * frac(v1),
                vl,
                100.0 * frac(vl),
                r.plans.len(),
                r.stats.pruned_by_bound,
                r.stats.evaluated,
                r.stop,
                if valid { "" } else { "; BEST PLAN INVALID" }
            );
            if show {
                println!("optimal plan:\n{}", model.plan_text(&opt.steps));
                if let Some(b) = r.best() {
                    println!("tplan's best plan:\n{}", print_ipc(&b.plan));
                }
            }
            if let Some(f) = out.as_mut() {
                let _ = writeln!(
                    f,
                    "{size},{seed},{:.4},{},{solver_s:.3},{first_s:.3},{v1:.4},{vl:.4},{},{valid}",
                    opt.reward,
                    opt.labels,
                    r.plans.len()
                );
            }
            rows.entry(size).or_default().push((frac(v1), frac(vl)));
        }
    }
    println!("\n| patterns | missions | 1 s mean | 1 s worst | {limit} s mean | {limit} s worst |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for (size, v) in &rows {
        let n = v.len() as f64;
        let mean = |f: fn(&(f64, f64)) -> f64| 100.0 * v.iter().map(f).sum::<f64>() / n;
        let worst =
            |f: fn(&(f64, f64)) -> f64| 100.0 * v.iter().map(f).fold(f64::INFINITY, f64::min);
        println!(
            "| {size} | {} | {:.1}% | {:.1}% | {:.1}% | {:.1}% |",
            v.len(),
            mean(|x| x.0),
            worst(|x| x.0),
            mean(|x| x.1),
            worst(|x| x.1)
        );
    }
}
