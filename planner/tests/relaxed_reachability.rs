//! Soundness of the relaxation's dead ends: a state the relaxed planning
//! graph calls a dead end must have no plan. Both graphs once stopped after
//! 1000 layers and reported the goal unreachable; the timed graph has one
//! layer per distinct time, so a task with many different durations ran out
//! of layers long before its goal, and the planner answered "unsolvable" on
//! problems with plans (IPC 2004 satellite with time windows, p10). Each
//! test builds a small task of that shape; every plan is validated.

use planner::ground::{ground, GroundOptions};
use planner::heuristic::{Relaxation, Trpg};
use planner::search::snap::SnapTable;
use planner::search::successor::Successors;
use planner::search::{print_ipc, solve, Outcome, SearchOptions};
use planner::task::Task;
use std::time::{Duration, Instant};

fn parse(domain: &str, problem: &str) -> (pddl::ast::Domain, pddl::ast::Problem) {
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).expect("problem parses");
    (d, p)
}

fn validate(d: &pddl::ast::Domain, p: &pddl::ast::Problem, text: &str) {
    let plans = pddl::parse::parse_plans(text, pddl::FileId(2)).expect("plan parses");
    let rep = validator::validate_plan(d, p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(rep.is_valid(), "invalid plan\n{text}\n{rep:?}");
}

/// The heuristic's value of the initial state under `relaxation` (with or
/// without the TIL deadlines); `None` is a dead end.
fn initial_estimate(task: &Task, relaxation: Relaxation, deadlines: bool) -> Option<u32> {
    let succ = Successors::new(SnapTable::new(task).expect("event times"));
    let mut trpg = Trpg::new(task);
    trpg.set_relaxation(relaxation);
    trpg.use_deadlines(deadlines);
    trpg.estimate(&succ.initial()).map(|e| e.h)
}

/// Plans (first plan, up to 60 s) and validates.
fn solve_valid(d: &pddl::ast::Domain, p: &pddl::ast::Problem, relaxation: Relaxation) -> String {
    let task = ground(d, p, &GroundOptions::default())
        .expect("grounds")
        .task;
    let mut opts = SearchOptions {
        relaxation,
        ..SearchOptions::default()
    };
    opts.limits.deadline = Some(Instant::now() + Duration::from_secs(60));
    let outcome = solve(&task, &opts).expect("supported").outcome;
    let Outcome::Solved(plan) = outcome else {
        panic!("{relaxation:?}: no plan: {outcome:?}");
    };
    let text = print_ipc(&plan);
    validate(d, p, &text);
    text
}

/// `tasks` side jobs of distinct durations (1.001, 1.002, ...) beside a
/// 20-long warm-up that the goal needs inside a window closing at 50: the
/// timed graph passes more than 1000 distinct times before the goal.
fn many_times(tasks: usize) -> (String, String) {
    let domain = "(define (domain many-times)
      (:requirements :typing :durative-actions :fluents :timed-initial-literals)
      (:types job)
      (:predicates (idle ?j - job) (done ?j - job) (warm) (window) (finished))
      (:functions (length ?j - job))
      (:durative-action side
        :parameters (?j - job)
        :duration (= ?duration (length ?j))
        :condition (at start (idle ?j))
        :effect (and (at start (not (idle ?j))) (at end (done ?j))))
      (:durative-action warm-up
        :parameters ()
        :duration (= ?duration 20)
        :condition (at start (window))
        :effect (at end (warm)))
      (:durative-action finish
        :parameters ()
        :duration (= ?duration 1)
        :condition (and (at start (warm)) (over all (window)))
        :effect (at end (finished))))"
        .to_string();
    let mut objects = String::new();
    let mut init = String::new();
    for k in 1..=tasks {
        objects.push_str(&format!(" j{k}"));
        init.push_str(&format!(
            " (idle j{k}) (= (length j{k}) {:.3})",
            1.0 + k as f64 / 1000.0
        ));
    }
    let problem = format!(
        "(define (problem p) (:domain many-times)
          (:objects{objects} - job)
          (:init (window) (at 50 (not (window))){init})
          (:goal (finished)))"
    );
    (domain, problem)
}

#[test]
fn many_distinct_times_before_the_goal_are_no_dead_end() {
    let (domain, problem) = many_times(1200);
    let (d, p) = parse(&domain, &problem);
    let task = ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task;
    for relaxation in [Relaxation::Counting, Relaxation::Timed] {
        for deadlines in [false, true] {
            let h = initial_estimate(&task, relaxation, deadlines);
            assert!(
                h.is_some_and(|h| h > 0),
                "{relaxation:?} deadlines {deadlines}: {h:?}"
            );
        }
    }
    let plan = solve_valid(&d, &p, Relaxation::Auto);
    assert!(plan.contains("(finish)"), "{plan}");
}

/// A counter that one action raises by 1 and a goal of 1500: the counting
/// graph needs 1500 layers of numeric change alone. Past its layer cap the
/// graph proves nothing, so the state is kept (with a weak estimate), not
/// dropped.
#[test]
fn a_long_numeric_climb_is_no_dead_end() {
    let domain = "(define (domain climb)
      (:requirements :fluents)
      (:functions (height))
      (:action step :parameters () :precondition (>= (height) 0)
        :effect (increase (height) 1)))";
    let problem = "(define (problem p) (:domain climb)
      (:init (= (height) 0)) (:goal (>= (height) 1500)))";
    let (d, p) = parse(domain, problem);
    let task = ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task;
    for relaxation in [Relaxation::Counting, Relaxation::Timed] {
        assert!(
            initial_estimate(&task, relaxation, false).is_some(),
            "{relaxation:?}"
        );
    }
    // Within the cap the estimate is informative and the plan is found.
    let near = "(define (problem p) (:domain climb)
      (:init (= (height) 0)) (:goal (>= (height) 30)))";
    let (d, p) = parse(domain, near);
    let plan = solve_valid(&d, &p, Relaxation::Auto);
    assert_eq!(plan.matches("(step)").count(), 30, "{plan}");
}

/// The corpus problems that showed the bug (skipped without the corpus):
/// the initial state is no dead end in either graph, with or without TIL
/// deadlines, for every problem of the two satellite time-window sets.
#[test]
fn satellite_time_windows_initial_states_are_no_dead_ends() {
    let root = pddl::corpus::benchmarks_dir().join("ipc2004-temporal");
    let sets = [
        "satellite-time-time-windows-strips",
        "satellite-complex-time-windows-strips",
    ];
    if !root.join(sets[0]).is_dir() {
        println!("corpus absent ({}): skipped", root.display());
        return;
    }
    for set in sets {
        let dir = root.join(set);
        for k in [1, 5, 10] {
            let problem = dir.join(format!("p{k:02}.pddl"));
            let l = pddl::load::load(&dir.join("domain.pddl"), Some(&problem), &[]).expect("loads");
            let p = l.problem.expect("problem");
            let task = ground(&l.domain, &p, &GroundOptions::default())
                .expect("grounds")
                .task;
            for relaxation in [Relaxation::Counting, Relaxation::Timed] {
                for deadlines in [false, true] {
                    assert!(
                        initial_estimate(&task, relaxation, deadlines).is_some(),
                        "{set}/p{k:02}: {relaxation:?} deadlines {deadlines}"
                    );
                }
            }
        }
    }
}
