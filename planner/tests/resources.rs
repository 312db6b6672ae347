//! The search on a small rover task whose energy runs short: one rover must
//! recharge (in the sun) before its last moves, and two images share one
//! calibration (taking them at once strands both). Every plan validates.

use planner::ground::{ground, GroundOptions};
use planner::search::{print_ipc, solve_anytime, SearchOptions};
use std::time::{Duration, Instant};

const DOMAIN: &str = "(define (domain mini-rover)
 (:requirements :typing :durative-actions :fluents)
 (:types place camera)
 (:predicates (at ?p - place) (road ?a ?b - place) (sun ?p - place)
              (calibrated ?c - camera) (shot ?p - place))
 (:functions (energy))
 (:durative-action move :parameters (?a ?b - place) :duration (= ?duration 5)
  :condition (and (at start (at ?a)) (at start (road ?a ?b)) (at start (>= (energy) 8)))
  :effect (and (at start (not (at ?a))) (at end (at ?b)) (at start (decrease (energy) 8))))
 (:durative-action recharge :parameters (?p - place) :duration (= ?duration (/ (- 40 (energy)) 10))
  :condition (and (at start (at ?p)) (over all (at ?p)) (at start (sun ?p)) (at start (<= (energy) 40)))
  :effect (at end (increase (energy) (* ?duration 10))))
 (:durative-action calibrate :parameters (?c - camera) :duration (= ?duration 2)
  :condition (at start (>= (energy) 1))
  :effect (and (at end (calibrated ?c)) (at start (decrease (energy) 1))))
 (:durative-action shoot :parameters (?c - camera ?p - place) :duration (= ?duration 3)
  :condition (and (over all (calibrated ?c)) (over all (at ?p)))
  :effect (and (at end (shot ?p)) (at end (not (calibrated ?c))))))";

const PROBLEM: &str = "(define (problem mini) (:domain mini-rover)
 (:objects p0 p1 p2 p3 p4 - place cam - camera)
 (:init (at p0) (sun p0) (road p0 p1) (road p1 p0) (road p1 p2) (road p2 p1)
        (road p2 p3) (road p3 p2) (road p3 p4) (road p4 p3) (= (energy) 20))
 (:goal (and (at p4) (shot p4) (shot p0))))";

#[test]
fn an_energy_short_rover_recharges_and_plans_validly() {
    let loaded =
        pddl::load::load_texts(("domain.pddl", DOMAIN), ("problem.pddl", PROBLEM)).expect("loads");
    let (d, p) = (&loaded.domain, loaded.problem.as_ref().expect("problem"));
    let task = ground(d, p, &GroundOptions::default())
        .expect("grounds")
        .task;
    let mut opts = SearchOptions::default();
    opts.limits.deadline = Some(Instant::now() + Duration::from_secs(20));
    let r = solve_anytime(&task, &opts, true, &mut |_| {}).expect("supported");
    assert!(!r.plans.is_empty(), "a plan exists: recharge at p0 first");
    for f in &r.plans {
        let text = print_ipc(&f.plan);
        assert!(
            text.contains("recharge"),
            "20 units cannot pay for four moves\n{text}"
        );
        let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
        let rep = validator::validate_plan(d, p, &plans[0], &validator::Options::default())
            .expect("validates");
        assert!(rep.is_valid(), "invalid plan\n{text}\n{rep:?}");
    }
}
