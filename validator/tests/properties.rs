//! Property test (bounded, deterministic): a valid chain plan stays valid
//! with every gap ≥ ε; moving one step so that it starts before (or within
//! ε/10 of) the end that supports it is always rejected.

mod common;

use common::chain;
use pddl::FileId;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use validator::{validate_plan, Options};

fn check(n: usize, starts: &[f64], durs: &[f64]) -> validator::PlanReport {
    let domain = pddl::parse::parse_domain(chain::DOMAIN, FileId(0)).expect("domain parses");
    let problem =
        pddl::parse::parse_problem(&chain::problem(n), FileId(1)).expect("problem parses");
    let plans =
        pddl::parse::parse_plans(&chain::plan(starts, durs), FileId(2)).expect("plan parses");
    validate_plan(&domain, &problem, &plans[0], &Options::default()).expect("validates")
}

#[test]
fn broken_supports_are_rejected() {
    let config = Config {
        cases: 64,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = (
        prop::collection::vec(1u32..4000, 2..12),
        // gaps in units of 0.0001, at least ε = 0.001
        prop::collection::vec(10u32..200, 12),
        any::<prop::sample::Index>(),
        // how far the moved step starts before its support's end, in units of 0.0001 (0 = exactly at it)
        0u32..20000,
    );
    runner
        .run(&strategy, |(dur_units, gap_units, which, early)| {
            let durs: Vec<f64> = dur_units.iter().map(|&u| f64::from(u) / 100.0).collect();
            let n = durs.len();
            let mut starts = Vec::with_capacity(n);
            let mut t = 0.0;
            for (k, d) in durs.iter().enumerate() {
                starts.push(t);
                t += d + f64::from(gap_units[k % gap_units.len()]) / 10000.0;
            }
            let tight = check(n, &chain::valid_starts(&durs, 0.001), &durs);
            prop_assert!(
                tight.is_valid(),
                "ε-separated chain rejected: {:?}",
                tight.failure_summary()
            );
            let valid = check(n, &starts, &durs);
            prop_assert!(
                valid.is_valid(),
                "valid chain rejected: {:?}",
                valid.failure_summary()
            );
            let k = 1 + which.index(n - 1);
            let support_end = starts[k - 1] + durs[k - 1];
            let mut moved = starts.clone();
            moved[k] = (support_end - f64::from(early) / 10000.0).max(starts[k - 1] + 0.0005);
            // Later steps keep their times: they may fail too, but step k must.
            let bad = check(n, &moved, &durs);
            prop_assert!(
                !bad.is_valid(),
                "step {} moved to {} (support ends {}) accepted",
                k + 1,
                moved[k],
                support_end
            );
            let f = bad.failure.expect("a failure");
            prop_assert!(
                f.steps.contains(&(k + 1)),
                "failure names step {}: {:?}",
                k + 1,
                f
            );
            Ok(())
        })
        .expect("property holds");
}
