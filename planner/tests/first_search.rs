//! The searches for a first plan (`SearchOptions::first_search`): lazy
//! greedy best-first search and its compressed form plan the feature
//! domains and a corpus sample, every plan checked by the independent
//! validator; the compressed search falls back to the full one where the
//! task needs concurrency (the envelope domain).

use planner::pipeline::{run, Input, Options, Status};
use planner::search::{print_ipc, FirstSearch, SearchOptions};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn options(first_search: FirstSearch, first_only: bool) -> Options {
    Options {
        time_limit: Some(Duration::from_secs(20)),
        first_only,
        search: SearchOptions {
            first_search,
            threads: 1,
            ..SearchOptions::default()
        },
        ..Options::default()
    }
}

/// Runs the pipeline; every plan must be valid; the number of plans.
fn valid_plans(domain: &Path, problem: &Path, opts: &Options) -> usize {
    let out = run(Input::Files { domain, problem }, opts, &mut |_| {});
    assert!(
        matches!(out.status, Status::Solved { .. }),
        "{}: {:?}",
        problem.display(),
        out.status
    );
    let read = |p: &Path| std::fs::read_to_string(p).expect("readable");
    let d = pddl::parse::parse_domain(&read(domain), pddl::FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(&read(problem), pddl::FileId(1)).expect("problem parses");
    for found in &out.plans {
        let text = print_ipc(&found.plan);
        let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
        let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
            .expect("validates");
        assert!(
            report.is_valid(),
            "{}: invalid plan\n{text}\n{report:?}",
            problem.display()
        );
    }
    out.plans.len()
}

fn feature(name: &str) -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../domains/tests")
        .join(name);
    (dir.join("domain.pddl"), dir.join("problem.pddl"))
}

const FEATURES: [&str; 10] = [
    "anytime-cost",
    "anytime-makespan",
    "battery",
    "conditional-effects",
    "derived-predicates",
    "envelope",
    "negative-preconditions",
    "til-deadline",
    "til-window",
    "zero-duration",
];

#[test]
fn lazy_greedy_plans_the_feature_domains_validly() {
    for name in FEATURES {
        let (d, p) = feature(name);
        let n = valid_plans(&d, &p, &options(FirstSearch::LazyGreedy, true));
        assert_eq!(n, 1, "{name}: no plan");
    }
}

#[test]
fn compressed_search_plans_the_feature_domains_validly() {
    // "envelope" needs an action inside another's interval: the compressed
    // space has no plan there, and the full lazy search finds one.
    for name in FEATURES {
        let (d, p) = feature(name);
        let n = valid_plans(&d, &p, &options(FirstSearch::Compressed, true));
        assert_eq!(n, 1, "{name}: no plan");
    }
}

#[test]
fn lazy_members_improve_validly() {
    for first_search in [FirstSearch::LazyGreedy, FirstSearch::Compressed] {
        for name in ["anytime-cost", "anytime-makespan"] {
            let (d, p) = feature(name);
            let n = valid_plans(&d, &p, &options(first_search, false));
            assert!(n >= 1, "{name}: no plan");
        }
    }
}

/// Corpus problems without required concurrency (when the corpus is present).
#[test]
fn corpus_sample_is_planned_validly_by_both() {
    let root = pddl::corpus::benchmarks_dir();
    if !root.exists() {
        eprintln!(
            "corpus not found at {}: skipping the corpus sample",
            root.display()
        );
        return;
    }
    for (folder, problem) in [
        ("ipc2002-simpletime/depots-automatic", "p01.pddl"),
        ("ipc2002-time/driverlog-automatic", "p04.pddl"),
        ("ipc2011-temporal-satisficing/floor-tile", "p01.pddl"),
    ] {
        let Some(pair) = pddl::corpus::find(&root.join(folder), problem) else {
            continue;
        };
        for first_search in [FirstSearch::LazyGreedy, FirstSearch::Compressed] {
            let n = valid_plans(&pair.domain, &pair.problem, &options(first_search, true));
            assert_eq!(n, 1, "{folder}/{problem} ({first_search:?}): no plan");
        }
    }
}
