//! Post-processing on small hand-written plans: a redundant action is
//! removed, a step supported by an earlier establisher moves earlier, and a
//! plan that does not replay is left alone.

use super::replay::{self, Happening, Kind};
use super::{improve, PostStats};
use crate::ground::{ground, GroundOptions};
use crate::search::criterion::Criterion;
use crate::search::limits::Limits;
use crate::search::plan::Plan;
use crate::search::snap::SnapTable;
use crate::search::successor::Successors;
use crate::task::Task;

const DOMAIN: &str = "(define (domain post)
  (:requirements :durative-actions :typing)
  (:predicates (p) (q) (done-b) (done-c) (noise))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition () :effect (at end (p)))
  (:durative-action b :parameters () :duration (= ?duration 10)
    :condition () :effect (and (at end (p)) (at end (done-b))))
  (:durative-action c :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (at end (done-c)))
  (:durative-action waste :parameters () :duration (= ?duration 30)
    :condition () :effect (at end (noise))))";

fn task(goal: &str) -> Task {
    let problem = format!(
        "(define (problem post-1) (:domain post) (:init) (:goal (and {goal})) (:metric minimize (total-time)))"
    );
    let d = pddl::parse::parse_domain(DOMAIN, pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&problem, pddl::FileId(1)).expect("problem");
    ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task
}

/// The plan of the actions `names` applied one after the other (start,
/// end, next start...), at the earliest times the search would give.
fn plan_of(succ: &Successors<'_>, names: &[&str]) -> Plan {
    let task = succ.task();
    let ids: Vec<_> = names
        .iter()
        .map(|n| {
            let i = task
                .actions
                .iter()
                .position(|a| a.display_name() == *n)
                .expect("action");
            crate::task::ActionId(i as u32)
        })
        .collect();
    let mut seq: Vec<Happening> = Vec::new();
    for (k, &a) in ids.iter().enumerate() {
        for kind in [Kind::Start(a), Kind::End(a)] {
            seq.push(Happening {
                kind,
                time: 0,
                step: k as u32,
            });
        }
    }
    replay::replay(succ, &seq).expect("the hand-written plan replays")
}

fn post(task: &Task, names: &[&str]) -> (Plan, Plan, PostStats) {
    let succ = Successors::new(SnapTable::new(task).expect("table"));
    let before = plan_of(&succ, names);
    let (after, stats) = improve(
        &succ,
        &Criterion::new(task),
        &Limits::default(),
        before.clone(),
    );
    (before, after, stats)
}

fn names(plan: &Plan) -> Vec<&str> {
    plan.steps.iter().map(|s| s.name.as_str()).collect()
}

#[test]
fn redundant_action_is_removed() {
    let task = task("(p)");
    let (before, after, stats) = post(&task, &["(a)", "(waste)"]);
    assert_eq!(before.makespan, 30_000);
    assert_eq!(names(&after), vec!["(a)"]);
    assert_eq!(after.makespan, 1_000);
    assert_eq!(stats.removed, 1);
}

#[test]
fn earlier_establisher_supports_the_reader() {
    // c starts after b's end in the given order (b re-adds p last); a's p
    // supports it 9 units earlier, so the makespan is b's 10, not 11.
    let task = task("(done-b) (done-c)");
    let (before, after, stats) = post(&task, &["(a)", "(b)", "(c)"]);
    assert!(before.makespan > 11_000, "{before:?}");
    assert_eq!(after.makespan, 10_000, "{after:?}");
    assert!(stats.rescheduled);
    assert_eq!(after.steps.len(), 3);
}

#[test]
fn linearise_then_replay_gives_the_same_plan() {
    let task = task("(done-b) (done-c)");
    let succ = Successors::new(SnapTable::new(&task).expect("table"));
    let plan = plan_of(&succ, &["(a)", "(b)", "(c)"]);
    let again = replay::replay(&succ, &replay::linearise(&succ, &plan)).expect("replays");
    assert_eq!(again, plan);
}

#[test]
fn a_plan_that_does_not_replay_is_left_alone() {
    let task = task("(done-c)");
    let succ = Successors::new(SnapTable::new(&task).expect("table"));
    let mut plan = plan_of(&succ, &["(a)", "(c)"]);
    // c before a's end: its condition fails.
    plan.steps[1].start = 0;
    let (after, stats) = improve(
        &succ,
        &Criterion::new(&task),
        &Limits::default(),
        plan.clone(),
    );
    assert_eq!(after, plan);
    assert_eq!(stats.replays, 1);
}
