//! The time limit and the cancel token inside the long loops: a generated
//! task with tens of thousands of durative actions, searched under limits
//! that have already passed or pass at once. The checks count polls and
//! read stop reasons; the only clock bound is a generous one.

use planner::cancel::CancelToken;
use planner::ground::{ground, GroundOptions};
use planner::heuristic::Trpg;
use planner::search::snap::SnapTable;
use planner::search::successor::Successors;
use planner::search::{solve, LimitHit, Limits, Outcome, SearchOptions, Watch};
use std::time::{Duration, Instant};

/// A rover on a complete graph of `n` places (n² durative moves), to visit
/// the last place.
fn large_task(n: usize) -> planner::task::Task {
    let domain = "(define (domain roam) (:requirements :durative-actions :typing)
      (:types place)
      (:predicates (at ?p - place) (visited ?p - place))
      (:durative-action move :parameters (?from ?to - place) :duration (= ?duration 1)
        :condition (at start (at ?from))
        :effect (and (at start (not (at ?from))) (at end (at ?to)) (at end (visited ?to)))))";
    let places: Vec<String> = (0..n).map(|i| format!("p{i}")).collect();
    let problem = format!(
        "(define (problem big) (:domain roam) (:objects {} - place)
          (:init (at p0)) (:goal (visited p{})))",
        places.join(" "),
        n - 1
    );
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&problem, pddl::FileId(1)).expect("problem");
    ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task
}

fn passed() -> Limits {
    Limits {
        deadline: Some(Instant::now()),
        ..Limits::default()
    }
}

#[test]
fn a_passed_deadline_stops_evaluation_and_successor_generation_at_the_first_poll() {
    let task = large_task(150);
    assert!(
        task.actions.len() > 20_000,
        "{} actions",
        task.actions.len()
    );
    let succ = Successors::new(SnapTable::new(&task).expect("table"));
    let trpg = Trpg::new(&task);
    let init = succ.initial();
    assert!(trpg.estimate(&init).is_some(), "the goal is reachable");

    let watch = Watch::new(&passed());
    assert_eq!(trpg.estimate_watched(&init, &watch), Err(LimitHit::Time));
    assert!(
        watch.ticks() <= Watch::EVERY,
        "the evaluation went on for {} steps past the deadline",
        watch.ticks()
    );

    let mut all = Vec::new();
    succ.applicable(&init, &mut all);
    let watch = Watch::new(&passed());
    let mut some = Vec::new();
    assert_eq!(
        succ.applicable_watched(&init, &mut some, &watch),
        Err(LimitHit::Time)
    );
    assert!(watch.ticks() <= Watch::EVERY, "{} steps", watch.ticks());
    assert!(some.len() <= all.len());

    let watch = Watch::new(&passed());
    assert!(matches!(
        SnapTable::new_watched(&task, &watch),
        Ok(Err(LimitHit::Time))
    ));
    assert!(matches!(
        Trpg::new_watched(&task, &Watch::new(&passed())),
        Err(LimitHit::Time)
    ));
}

#[test]
fn a_cancelled_token_stops_the_evaluation_as_the_deadline_does() {
    let task = large_task(60);
    let succ = Successors::new(SnapTable::new(&task).expect("table"));
    let trpg = Trpg::new(&task);
    let token = CancelToken::new();
    let limits = Limits {
        cancel: Some(token.clone()),
        ..Limits::default()
    };
    let watch = Watch::new(&limits);
    let init = succ.initial();
    assert!(trpg
        .estimate_watched(&init, &watch)
        .is_ok_and(|e| e.is_some()));
    token.cancel();
    assert_eq!(
        trpg.estimate_watched(&init, &watch),
        Err(LimitHit::Interrupted)
    );
}

#[test]
fn a_tiny_time_limit_on_a_large_instance_stops_the_run_with_the_time_limit() {
    let task = large_task(150);
    let mut opts = SearchOptions::default();
    let start = Instant::now();
    opts.limits.deadline = Some(start + Duration::from_millis(1));
    let result = solve(&task, &opts).expect("supported");
    assert_eq!(result.outcome, Outcome::Limit(LimitHit::Time));
    // Building the tables alone takes longer than the limit: the run stops
    // there or in the first evaluation, before any expansion.
    assert_eq!(result.stats.expanded, 0, "{:?}", result.stats);
    // Generous: the unbounded setup and first evaluation take far longer
    // than this on a loaded machine only if the limit is ignored.
    assert!(start.elapsed() < Duration::from_secs(20));
}

/// The courier task of `domains/pddl3` with a `sometime-before` constraint.
fn constrained_task() -> planner::task::Task {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/pddl3");
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).expect("file");
    let d = pddl::parse::parse_domain(&read("domain.pddl"), pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&read("sometime-before.pddl"), pddl::FileId(1))
        .expect("problem");
    let task = ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task;
    assert!(!task.constraints.is_empty());
    task
}

#[test]
fn a_passed_deadline_or_a_raised_token_stops_the_constraint_compilation() {
    use planner::constraints::{compile_watched, CompileError};
    let task = constrained_task();
    let compiled = compile_watched(&task, &Watch::unlimited()).expect("compiles");
    assert!(compiled.constraints.is_empty());
    assert_eq!(
        compile_watched(&task, &Watch::new(&passed())).err(),
        Some(CompileError::Limit(LimitHit::Time))
    );
    let token = CancelToken::new();
    token.cancel();
    let cancelled = Limits {
        cancel: Some(token),
        ..Limits::default()
    };
    let e = compile_watched(&task, &Watch::new(&cancelled)).unwrap_err();
    assert_eq!(e, CompileError::Limit(LimitHit::Interrupted));
    assert!(e.to_string().contains("interrupted"), "{e}");
}
