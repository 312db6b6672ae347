//! The cost of building the heuristic and of evaluating states on one
//! problem (the documented command behind the evaluation figures of
//! benchmarks/results/planner.md):
//!
//!     cargo run --release -p planner --example eval_cost -- DOMAIN PROBLEM [STATES]
//!
//! Grounds the problem, builds the snap table, the successor generator and
//! the relaxed planning graph, evaluates the initial state, then evaluates
//! up to STATES (default 20) successors of the initial state, and prints the
//! time of each phase and the mean time per evaluation, for the counting
//! and the timed relaxation (`Relaxation`) in turn: CPU time of this
//! thread (from `/proc/thread-self/schedstat`, so that a busy machine does
//! not inflate it), with wall time when the file is missing.

use planner::ground::{ground, GroundOptions};
use planner::heuristic::{Relaxation, Trpg};
use planner::search::snap::SnapTable;
use planner::search::successor::Successors;

/// A CPU-time stopwatch for this thread (nanoseconds on the CPU, read from
/// `/proc/thread-self/schedstat`), falling back to wall time.
struct Instant(Result<u64, std::time::Instant>);

impl Instant {
    fn now() -> Instant {
        Instant(cpu_ns().ok_or_else(std::time::Instant::now))
    }

    fn elapsed(&self) -> std::time::Duration {
        match self.0 {
            Ok(t0) => std::time::Duration::from_nanos(cpu_ns().unwrap_or(t0).saturating_sub(t0)),
            Err(t0) => t0.elapsed(),
        }
    }
}

fn cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(domain), Some(problem)) = (args.first(), args.get(1)) else {
        return Err("usage: eval_cost DOMAIN PROBLEM [STATES]".into());
    };
    let states: usize = args.get(2).map_or(Ok(20), |s| s.parse())?;
    let t = Instant::now();
    let loaded = pddl::load::load(domain.as_ref(), Some(problem.as_ref()), &[])
        .map_err(|e| pddl::render::render(&e.diagnostics, &e.sources))?;
    let problem = loaded.problem.as_ref().ok_or("no problem")?;
    let grounded = ground(&loaded.domain, problem, &GroundOptions::default())?;
    let task = &grounded.task;
    println!(
        "load + ground: {:.3} s ({} facts, {} actions)",
        t.elapsed().as_secs_f64(),
        task.facts.len(),
        task.actions.len()
    );
    let t = Instant::now();
    let succ = Successors::new(SnapTable::new(task)?);
    println!("snap table: {:.3} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    let trpg = Trpg::new(task);
    println!("relaxed planning graph: {:.3} s", t.elapsed().as_secs_f64());
    let init = succ.initial();
    let t = Instant::now();
    let est = trpg.estimate(&init);
    println!(
        "initial state: h = {:?}, {:.3} s",
        est.as_ref().map(|e| e.h),
        t.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    let mut snaps = Vec::new();
    succ.applicable(&init, &mut snaps);
    println!(
        "applicable: {} snaps, {:.3} s",
        snaps.len(),
        t.elapsed().as_secs_f64()
    );
    let children: Vec<_> = snaps
        .iter()
        .filter_map(|&s| succ.apply(&init, s))
        .take(states)
        .collect();
    let mut trpg = trpg;
    for relaxation in [Relaxation::Counting, Relaxation::Timed] {
        trpg.set_relaxation(relaxation);
        let t = Instant::now();
        let mut dead = 0;
        for c in &children {
            dead += usize::from(std::hint::black_box(trpg.estimate(c)).is_none());
        }
        let n = children.len().max(1);
        println!(
            "{relaxation:?}: {} successors evaluated ({dead} dead ends): {:.3} s, {:.3} ms per evaluation",
            children.len(),
            t.elapsed().as_secs_f64(),
            t.elapsed().as_secs_f64() * 1e3 / n as f64
        );
    }
    Ok(())
}
