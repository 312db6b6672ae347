//! The timed relaxation (`planner/src/heuristic/trpg/timed.rs`) on small
//! tasks of the shapes that made it slow or wrong: numeric effects of
//! durative actions repeated at their period, layers made only for those
//! repetitions, and numeric goals that only such repetitions reach. Each
//! estimate is compared with the counting graph's verdict; every plan found
//! is validated.

use planner::ground::{ground, GroundOptions};
use planner::heuristic::{Relaxation, Trpg};
use planner::search::snap::SnapTable;
use planner::search::successor::Successors;
use planner::task::Task;

fn task_of(domain: &str, problem: &str) -> (pddl::ast::Domain, pddl::ast::Problem, Task) {
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).expect("problem parses");
    let task = ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task;
    (d, p, task)
}

/// The initial state's estimate under `relaxation`: `(h, makespan)`, `None`
/// for a dead end.
fn initial(task: &Task, relaxation: Relaxation) -> Option<(u32, Option<f64>)> {
    let succ = Successors::new(SnapTable::new(task).expect("event times"));
    let mut trpg = Trpg::new(task);
    trpg.set_relaxation(relaxation);
    trpg.estimate(&succ.initial()).map(|e| (e.h, e.makespan))
}

/// A pump whose end adds 10 to a tank: a goal of 100 needs ten runs of it,
/// so the timed graph must keep repeating the end's effect at its period
/// even when nothing else is left on its agenda.
const PUMP: &str = "(define (domain pump)
  (:requirements :durative-actions :fluents :timed-initial-literals)
  (:predicates (power))
  (:functions (tank))
  (:durative-action pump :parameters ()
    :duration (= ?duration 5)
    :condition (over all (power))
    :effect (at end (increase (tank) 10))))";

#[test]
fn a_numeric_goal_reached_only_by_repeated_durative_effects_is_no_dead_end() {
    let problem = "(define (problem p) (:domain pump)
      (:init (power) (= (tank) 0) (at 1000 (not (power))))
      (:goal (>= (tank) 100)))";
    let (_, _, task) = task_of(PUMP, problem);
    let counting = initial(&task, Relaxation::Counting);
    assert!(counting.is_some(), "counting: {counting:?}");
    let timed = initial(&task, Relaxation::Timed);
    let Some((h, makespan)) = timed else {
        panic!("timed: dead end")
    };
    assert!(h > 0);
    // Ten runs of 5 in sequence: the relaxation lets one run's effect
    // repeat every 5, so the goal is reached at 50 at the earliest.
    let m = makespan.expect("timed estimate has a makespan");
    assert!((m - 50.0).abs() < 0.01, "makespan {m}");
    // Without the timed literal nothing but the repetitions is left.
    let problem = "(define (problem p) (:domain pump)
      (:init (power) (= (tank) 0))
      (:goal (>= (tank) 100)))";
    let (_, _, task) = task_of(PUMP, problem);
    let timed = initial(&task, Relaxation::Timed);
    assert!(
        timed.is_some_and(|(_, m)| m.is_some_and(|m| (m - 50.0).abs() < 0.01)),
        "{timed:?}"
    );
}

/// A shortcut that deletes, for good, a fact the last step needs (the
/// UMTS-flaw trap): the relaxed plan through it is shorter than any real
/// plan, so the estimate must not use it.
const FLAW: &str = "(define (domain flaw)
  (:requirements :strips :durative-actions)
  (:predicates (ready) (mid1) (mid2) (got) (done))
  (:durative-action step1 :parameters () :duration (= ?duration 1)
    :condition (at start (ready)) :effect (at end (mid1)))
  (:durative-action step2 :parameters () :duration (= ?duration 1)
    :condition (at start (mid1)) :effect (at end (mid2)))
  (:durative-action step3 :parameters () :duration (= ?duration 1)
    :condition (at start (mid2)) :effect (at end (got)))
  (:durative-action flaw :parameters () :duration (= ?duration 1)
    :condition (at start (ready))
    :effect (and (at start (not (ready))) (at end (got))))
  (:durative-action finish :parameters () :duration (= ?duration 1)
    :condition (and (at start (got)) (at start (ready)))
    :effect (at end (done))))";

#[test]
fn a_shortcut_that_deletes_what_the_goal_needs_for_good_is_not_counted() {
    let problem = "(define (problem p) (:domain flaw)
      (:init (ready)) (:goal (done)))";
    let (d, p, task) = task_of(FLAW, problem);
    for relaxation in [Relaxation::Counting, Relaxation::Timed] {
        // step1..3 and finish, two snaps each; through the flaw it was 4.
        let h = initial(&task, relaxation).map(|(h, _)| h);
        assert_eq!(h, Some(8), "{relaxation:?}");
    }
    let mut opts = planner::search::SearchOptions::default();
    opts.limits.deadline = Some(std::time::Instant::now() + std::time::Duration::from_secs(20));
    let outcome = planner::search::solve(&task, &opts)
        .expect("supported")
        .outcome;
    let planner::search::Outcome::Solved(plan) = outcome else {
        panic!("no plan: {outcome:?}");
    };
    let text = planner::search::print_ipc(&plan);
    let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
    let rep = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(rep.is_valid(), "invalid plan\n{text}\n{rep:?}");
    assert!(!text.contains("(flaw)"), "{text}");
}

/// When the goal needs the deleter after all, the estimate keeps it (the
/// second graph is unreachable): no dead end is made of it.
#[test]
fn a_needed_irreversible_delete_is_still_counted() {
    let domain = "(define (domain need)
  (:requirements :strips)
  (:predicates (ready) (got) (done))
  (:action flaw :parameters () :precondition (ready)
    :effect (and (not (ready)) (got)))
  (:action finish :parameters () :precondition (and (got) (ready))
    :effect (done)))";
    let problem = "(define (problem p) (:domain need)
      (:init (ready)) (:goal (done)))";
    let (_, _, task) = task_of(domain, problem);
    for relaxation in [Relaxation::Counting, Relaxation::Timed] {
        assert_eq!(
            initial(&task, relaxation).map(|(h, _)| h),
            Some(2),
            "{relaxation:?}"
        );
    }
}
