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
