//! Times validation of generated chain plans of growing length:
//! `cargo run --release -p validator --example chain_timing [STEPS...]`.

#[path = "../tests/common/chain.rs"]
mod chain;

use pddl::FileId;
use std::time::Instant;
use validator::{validate_plan, Options};

fn main() {
    let domain = pddl::parse::parse_domain(chain::DOMAIN, FileId(0)).expect("domain");
    // Sizes from the command line (for `valgrind --tool=callgrind` on one
    // size), else the default ladder.
    let mut sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.replace('_', "").parse().ok())
        .collect();
    if sizes.is_empty() {
        sizes = vec![1_000, 10_000, 50_000, 100_000];
    }
    for n in sizes {
        let problem = pddl::parse::parse_problem(&chain::problem(n), FileId(1)).expect("problem");
        let durs: Vec<f64> = (0..n).map(|k| 1.0 + (k % 7) as f64 * 0.25).collect();
        let starts = chain::valid_starts(&durs, 0.001);
        let plan = pddl::parse::parse_plans(&chain::plan(&starts, &durs), FileId(2)).expect("plan");
        let t0 = Instant::now();
        let r = validate_plan(&domain, &problem, &plan[0], &Options::default()).expect("validates");
        let s = t0.elapsed().as_secs_f64();
        println!(
            "{n:>7} steps: {:.3} s, {:.0} steps/s, valid = {}",
            s,
            n as f64 / s,
            r.is_valid()
        );
    }
}
