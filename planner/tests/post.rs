//! Post-processing end to end: every plan of the pipeline on the feature
//! domains and a corpus sample, with and without `SearchOptions::post`,
//! checked by the independent validator; the post-processed first plan is
//! never worse than the raw one under the problem's metric.

use planner::pipeline::{run, Input, Options, Outcome};
use planner::search::{print_ipc, SearchOptions};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn options(post: bool, first_only: bool) -> Options {
    Options {
        time_limit: Some(Duration::from_secs(20)),
        first_only,
        search: SearchOptions {
            post,
            ..SearchOptions::default()
        },
        ..Options::default()
    }
}

/// Runs the pipeline and validates every plan; the validator's value of each.
fn plan_valid(domain: &Path, problem: &Path, opts: &Options) -> (Outcome, Vec<Option<f64>>) {
    let out = run(Input::Files { domain, problem }, opts, &mut |_| {});
    let read = |p: &Path| std::fs::read_to_string(p).expect("readable");
    let d = pddl::parse::parse_domain(&read(domain), pddl::FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(&read(problem), pddl::FileId(1)).expect("problem parses");
    let mut values = Vec::new();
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
        values.push(report.value);
    }
    (out, values)
}

/// The first plan with post-processing is valid and no worse than without.
fn first_plan_no_worse(domain: &Path, problem: &Path) {
    let (raw, raw_values) = plan_valid(domain, problem, &options(false, true));
    let (post, post_values) = plan_valid(domain, problem, &options(true, true));
    assert_eq!(
        raw.plans.is_empty(),
        post.plans.is_empty(),
        "{}",
        problem.display()
    );
    let (Some(r), Some(p)) = (raw.best(), post.best()) else {
        return;
    };
    let minimise = !std::fs::read_to_string(problem)
        .unwrap_or_default()
        .to_lowercase()
        .contains("maximize");
    match (
        raw_values.last().copied().flatten(),
        post_values.last().copied().flatten(),
    ) {
        (Some(a), Some(b)) => {
            let no_worse = if minimise {
                b <= a + 1e-6
            } else {
                b >= a - 1e-6
            };
            assert!(no_worse, "{}: {b} worse than {a}", problem.display());
        }
        _ => assert!(p.plan.makespan <= r.plan.makespan, "{}", problem.display()),
    }
}

fn feature(name: &str) -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../domains/tests")
        .join(name);
    (dir.join("domain.pddl"), dir.join("problem.pddl"))
}

#[test]
fn feature_domains_first_plans_are_valid_and_no_worse() {
    for name in [
        "anytime-cost",
        "anytime-makespan",
        "battery",
        "conditional-effects",
        "derived-predicates",
        "duration-inequalities",
        "envelope",
        "negative-preconditions",
        "til-deadline",
        "til-window",
        "tif-reward",
        "zero-duration",
    ] {
        let (d, p) = feature(name);
        first_plan_no_worse(&d, &p);
    }
}

#[test]
fn anytime_runs_with_post_processing_are_valid() {
    for name in ["anytime-cost", "anytime-makespan", "uav-mission"] {
        let (d, p) = feature(name);
        let (out, _) = plan_valid(&d, &p, &options(true, false));
        assert!(!out.plans.is_empty(), "{name}: no plan");
    }
}

/// A corpus sample where the search's first plans have slack (when the
/// corpus is present).
#[test]
fn corpus_sample_first_plans_are_valid_and_no_worse() {
    let root = pddl::corpus::benchmarks_dir();
    if !root.exists() {
        eprintln!(
            "corpus not found at {}: skipping the corpus sample",
            root.display()
        );
        return;
    }
    for (folder, problem) in [
        ("ipc2002-simpletime/satellite-automatic", "p04.pddl"),
        ("ipc2002-time/driverlog-automatic", "p04.pddl"),
        ("ipc2002-time/zenotravel-automatic", "p04.pddl"),
        ("ipc2008-temporal-satisficing/elevator-strips", "p01.pddl"),
    ] {
        let Some(pair) = pddl::corpus::find(&root.join(folder), problem) else {
            continue;
        };
        first_plan_no_worse(&pair.domain, &pair.problem);
    }
}
