//! The first plan with each relaxed planning graph forced, on a list of
//! problems of one domain (validated; the figures of the timed-relaxation
//! section of benchmarks/results/planner.md):
//!
//!     cargo run --release -p planner --example relaxation_compare -- SECONDS DOMAIN PROBLEM...
//!
//! Prints per problem and graph: solved or not, seconds to the first plan,
//! states evaluated and dead ends, and the totals.

use planner::ground::{ground, GroundOptions};
use planner::heuristic::Relaxation;
use planner::search::{print_ipc, solve, Outcome, SearchOptions};
use std::time::{Duration, Instant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(secs), Some(domain)) = (args.first(), args.get(1)) else {
        return Err("usage: relaxation_compare SECONDS DOMAIN PROBLEM...".into());
    };
    let secs: f64 = secs.parse()?;
    let mut solved = [0usize; 2];
    for problem in &args[2..] {
        let loaded = pddl::load::load(domain.as_ref(), Some(problem.as_ref()), &[])
            .map_err(|e| pddl::render::render(&e.diagnostics, &e.sources))?;
        let p = loaded.problem.as_ref().ok_or("no problem")?;
        let task = ground(&loaded.domain, p, &GroundOptions::default())?.task;
        let mut line = problem.rsplit('/').next().unwrap_or(problem).to_string();
        for (k, relaxation) in [Relaxation::Counting, Relaxation::Timed]
            .into_iter()
            .enumerate()
        {
            let mut opts = SearchOptions {
                relaxation,
                ..SearchOptions::default()
            };
            let t0 = Instant::now();
            opts.limits.deadline = Some(t0 + Duration::from_secs_f64(secs));
            let r = solve(&task, &opts)?;
            let status = match &r.outcome {
                Outcome::Solved(plan) => {
                    let text = print_ipc(plan);
                    let plans = pddl::parse::parse_plans(&text, pddl::FileId(9))
                        .map_err(|_| "plan does not parse")?;
                    let rep = validator::validate_plan(
                        &loaded.domain,
                        p,
                        &plans[0],
                        &validator::Options::default(),
                    )
                    .map_err(|e| format!("{e:?}"))?;
                    if !rep.is_valid() {
                        return Err(
                            format!("{problem}: {relaxation:?} plan invalid\n{text}").into()
                        );
                    }
                    solved[k] += 1;
                    format!("solved {:.2} s", r.elapsed.as_secs_f64())
                }
                other => format!("{other:?}"),
            };
            line += &format!(
                " | {relaxation:?}: {status}, {} evaluated, {} dead ends",
                r.stats.evaluated, r.stats.dead_ends
            );
        }
        println!("{line}");
    }
    println!(
        "solved: counting {}, timed {} of {}",
        solved[0],
        solved[1],
        args.len() - 2
    );
    Ok(())
}
