//! Makespan rounds (`planner::search::makespan`) end to end: jobs that two
//! workers can share, where a plan loading one worker is twice as long as
//! the optimum. Every plan is checked by the validator crate, and the best
//! one must spread the jobs.

use planner::pipeline::{run, Input, Options, Status};
use planner::search::{print_ipc, SearchOptions};
use std::time::Duration;

const DOMAIN: &str = "(define (domain jobs)
  (:requirements :strips :typing :durative-actions)
  (:types worker job)
  (:predicates (idle ?w - worker) (done ?j - job) (ready ?j - job))
  (:durative-action work
    :parameters (?w - worker ?j - job)
    :duration (= ?duration 5)
    :condition (and (at start (idle ?w)) (at start (ready ?j)))
    :effect (and (at start (not (idle ?w))) (at start (not (ready ?j)))
                 (at end (idle ?w)) (at end (done ?j)))))";

fn problem(metric: &str) -> String {
    format!(
        "(define (problem p) (:domain jobs)
           (:objects w1 w2 - worker j1 j2 j3 j4 j5 j6 - job)
           (:init (idle w1) (idle w2) (ready j1) (ready j2) (ready j3)
                  (ready j4) (ready j5) (ready j6))
           (:goal (and (done j1) (done j2) (done j3) (done j4) (done j5) (done j6)))
           {metric})"
    )
}

/// Plans on one thread; validates every plan and returns the best makespan.
fn best_makespan(problem_text: &str, makespan_rounds: bool) -> f64 {
    let opts = Options {
        time_limit: Some(Duration::from_secs(20)),
        search: SearchOptions {
            threads: 1,
            makespan_rounds,
            ..SearchOptions::default()
        },
        ..Options::default()
    };
    let out = run(
        Input::Texts {
            domain: ("domain.pddl", DOMAIN),
            problem: ("problem.pddl", problem_text),
        },
        &opts,
        &mut |_| {},
    );
    assert!(
        matches!(out.status, Status::Solved { .. }),
        "{:?}",
        out.status
    );
    let d = pddl::parse::parse_domain(DOMAIN, pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(problem_text, pddl::FileId(1)).expect("problem");
    for found in &out.plans {
        let text = print_ipc(&found.plan);
        let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
        let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
            .expect("validates");
        assert!(report.is_valid(), "invalid plan\n{text}\n{report:?}");
    }
    let best = out.best().expect("a plan");
    best.plan.makespan as f64 / 1000.0
}

#[test]
fn makespan_rounds_spread_jobs_over_both_workers() {
    for metric in ["(:metric minimize (total-time))", ""] {
        let makespan = best_makespan(&problem(metric), true);
        // Three jobs per worker, back to back: 15 and the separations.
        assert!(makespan < 15.1, "{metric}: makespan {makespan}");
    }
}

#[test]
fn without_makespan_rounds_plans_stay_valid() {
    let makespan = best_makespan(&problem("(:metric minimize (total-time))"), false);
    assert!(makespan >= 15.0, "makespan {makespan}");
}
