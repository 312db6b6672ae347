//! PDDL3 preferences end to end (`planner::pipeline::run`): goal,
//! precondition and constraint preferences, `forall` instances, a
//! preference that must be violated; the best plan's metric is compared
//! with a hand-computed value, and every plan the planner emits is checked
//! by the validator crate, whose value must be the planner's.

use planner::pipeline::{run, Input, Options, Status};
use planner::search::print_ipc;
use std::time::Duration;

/// A courier on roads a→b→c (and back b→a); d is cut off. Driving takes 2,
/// picking a parcel up 1. `(wet)` holds for good, so a drive always
/// violates the precondition preference `dry`. Reporting (instantaneous)
/// counts, in `loaded`, the parcels not yet had (a `forall` precondition
/// preference: VAL reads no `forall` in durative conditions).
const DOMAIN: &str = "(define (domain prefs)
  (:requirements :strips :typing :durative-actions :negative-preconditions
                 :preferences :constraints :universal-preconditions)
  (:types place parcel)
  (:predicates (at ?p - place) (road ?a ?b - place) (lies ?k - parcel ?p - place)
               (has ?k - parcel) (wet) (reported ?p - place))
  (:durative-action drive
    :parameters (?a ?b - place)
    :duration (= ?duration 2)
    :condition (and (at start (at ?a)) (over all (road ?a ?b))
                    (preference dry (at start (not (wet)))))
    :effect (and (at start (not (at ?a))) (at end (at ?b))))
  (:durative-action pick
    :parameters (?k - parcel ?p - place)
    :duration (= ?duration 1)
    :condition (and (at start (at ?p)) (over all (at ?p)) (at start (lies ?k ?p)))
    :effect (and (at start (not (lies ?k ?p))) (at end (has ?k))))
  (:action report
    :parameters (?p - place)
    :precondition (and (at ?p) (forall (?k - parcel) (preference loaded (has ?k))))
    :effect (reported ?p)))";

fn problem(init_extra: &str, goal: &str, constraints: &str, metric: &str) -> String {
    format!(
        "(define (problem p) (:domain prefs)
           (:objects a b c d - place k1 k2 k3 - parcel)
           (:init (at a) (road a b) (road b c) (road b a)
                  (lies k1 a) (lies k2 b) (lies k3 d) {init_extra})
           (:goal (and {goal}))
           {constraints}
           (:metric minimize {metric}))"
    )
}

/// Plans (anytime, until the space is exhausted or 20 s), validates every
/// plan found and checks the validator's value is the planner's; returns
/// the best plan's metric and text.
fn plan(problem_text: &str) -> (f64, String) {
    let opts = Options {
        time_limit: Some(Duration::from_secs(20)),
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
        "{:?}\n{problem_text}",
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
        let (ours, theirs) = (
            found.plan.metric.expect("metric"),
            report.value().expect("value"),
        );
        assert!(
            (ours - theirs).abs() < 1e-6,
            "planner says {ours}, validator {theirs}\n{text}"
        );
    }
    let best = out.best().expect("a plan");
    (best.plan.metric.expect("metric"), print_ipc(&best.plan))
}

#[test]
fn a_goal_preference_worth_its_cost_is_met() {
    // Picking k1 up (1) before driving (2): 3; skipping it: 2 + 10.
    let (value, text) = plan(&problem(
        "",
        "(at b) (preference got (has k1))",
        "",
        "(+ (* 10 (is-violated got)) (total-time))",
    ));
    assert!((value - 3.001).abs() < 0.01, "{value}\n{text}");
    assert!(text.contains("(pick k1 a)"), "{text}");
}

#[test]
fn a_preference_at_odds_with_the_goal_is_violated() {
    // The goal needs the courier at b, the preference at a: a preference
    // never prunes, so the plan violates it once: 5 + 2.
    let (value, text) = plan(&problem(
        "",
        "(at b) (preference stay (at a))",
        "",
        "(+ (* 5 (is-violated stay)) (total-time))",
    ));
    assert!((value - 7.0).abs() < 1e-6, "{value}\n{text}");
}

#[test]
fn each_application_violating_a_precondition_preference_counts() {
    // Two drives (a→b→c), each in the wet: 2 × 3, plus total-time 4.002.
    let (value, text) = plan(&problem(
        "(wet)",
        "(at c)",
        "",
        "(+ (* 3 (is-violated dry)) (total-time))",
    ));
    assert!((value - 10.001).abs() < 0.01, "{value}\n{text}");
}

#[test]
fn precondition_preferences_hold_when_dry() {
    // No `(wet)`: the preference holds on both drives.
    let (value, _) = plan(&problem(
        "",
        "(at c)",
        "",
        "(+ (* 3 (is-violated dry)) (total-time))",
    ));
    assert!((value - 4.001).abs() < 0.01, "{value}");
}

#[test]
fn every_forall_instance_of_a_precondition_preference_counts() {
    // Reporting at b and at c with k1 and k2 on board leaves k3 (cut off)
    // unloaded at each: 2 (VAL: 2); reporting at a first would cost more.
    let (value, text) = plan(&problem(
        "",
        "(reported b) (reported c)",
        "",
        "(is-violated loaded)",
    ));
    assert!((value - 2.0).abs() < 1e-6, "{value}\n{text}");
}

#[test]
fn every_forall_instance_of_a_goal_preference_counts() {
    // k1 and k2 can be had, k3 (at d) cannot: one violated instance.
    let (value, text) = plan(&problem(
        "",
        "(forall (?k - parcel) (preference all (has ?k)))",
        "",
        "(* 4 (is-violated all))",
    ));
    assert!((value - 4.0).abs() < 1e-6, "{value}\n{text}");
    assert!(
        text.contains("(pick k1 a)") && text.contains("(pick k2 b)"),
        "{text}"
    );
}

#[test]
fn constraint_preferences_are_judged_on_the_trajectory() {
    // The goal (at c) violates `never-c` (7) whatever the plan; reaching b
    // by 3 (`early`, 2) rules out picking k1 at a first, so the best plan
    // drives to b, picks k2 there (`got`, sometime), then drives on: 7.
    // Of the `forall` preference `held`, k1 and k3 are never had: 2 × 0.5.
    let (value, text) = plan(&problem(
        "",
        "(at c)",
        "(:constraints (and (preference early (within 3 (at b)))
                            (preference never-c (always (not (at c))))
                            (preference got (sometime (has k2)))
                            (forall (?k - parcel) (preference held (sometime (has ?k))))))",
        "(+ (* 2 (is-violated early)) (* 7 (is-violated never-c)) (is-violated got)
            (* 0.5 (is-violated held)))",
    ));
    assert!((value - 7.5).abs() < 1e-6, "{value}\n{text}");
    assert!(
        text.contains("(pick k1 a)") && text.contains("(pick k2 b)"),
        "{text}"
    );
}

#[test]
fn preferences_the_metric_does_not_read_change_nothing() {
    // An anonymous goal preference and one with weight 0.
    let (value, _) = plan(&problem(
        "",
        "(at b) (preference (at c)) (preference zero (has k3))",
        "",
        "(+ (* 0 (is-violated zero)) (total-time))",
    ));
    assert!((value - 2.0).abs() < 1e-6, "{value}");
}

fn refused(problem_text: &str, domain: &str) -> String {
    let out = run(
        Input::Texts {
            domain: ("domain.pddl", domain),
            problem: ("problem.pddl", problem_text),
        },
        &Options::default(),
        &mut |_| {},
    );
    match out.status {
        Status::Unsupported { feature } => feature,
        other => panic!("not refused: {other:?}"),
    }
}

#[test]
fn unsupported_preferences_are_refused_by_name() {
    let p = problem(
        "",
        "(at b)",
        "(:constraints (always-within 3 (at a) (at b)))",
        "(total-time)",
    );
    assert!(refused(&p, DOMAIN).contains("always-within"));
    let over_all = DOMAIN.replace(
        "(preference dry (at start (not (wet))))",
        "(preference dry (over all (not (wet))))",
    );
    let p = problem("", "(at b)", "", "(is-violated dry)");
    assert!(refused(&p, &over_all).contains("over all"));
    let p = problem(
        "",
        "(at b) (preference g (has k1))",
        "",
        "(* (is-violated g) (is-violated g))",
    );
    assert!(refused(&p, DOMAIN).contains("is-violated"));
}

/// The first plan on small corpus problems with constraint and goal
/// preferences: valid, and valued as the validator values it.
#[test]
fn corpus_preference_problems_are_planned_and_valued_exactly() {
    let root = pddl::corpus::benchmarks_dir();
    if !root.exists() {
        eprintln!("corpus not found at {}: skipped", root.display());
        return;
    }
    let sets = ["trucks", "pipesworld"];
    for set in sets {
        let dir = root.join(format!(
            "ipc2006-complexpreferences/{set}-preferences-complex"
        ));
        let (dp, pp) = (dir.join("domain.pddl"), dir.join("p01.pddl"));
        if !pp.exists() {
            eprintln!("{}: absent, skipped", pp.display());
            continue;
        }
        let opts = Options {
            time_limit: Some(Duration::from_secs(10)),
            first_only: true,
            ..Options::default()
        };
        let out = run(
            Input::Files {
                domain: &dp,
                problem: &pp,
            },
            &opts,
            &mut |_| {},
        );
        let Some(best) = out.best() else {
            panic!("{set} p01: no plan ({:?})", out.status);
        };
        let text = print_ipc(&best.plan);
        let read = |p: &std::path::Path| std::fs::read_to_string(p).expect("readable");
        let d = pddl::parse::parse_domain(&read(&dp), pddl::FileId(0)).expect("domain");
        let p = pddl::parse::parse_problem(&read(&pp), pddl::FileId(1)).expect("problem");
        let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
        let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
            .expect("validates");
        assert!(report.is_valid(), "{set} p01: invalid\n{text}");
        let (ours, theirs) = (
            best.plan.metric.expect("metric"),
            report.value().expect("value"),
        );
        assert!(
            (ours - theirs).abs() < 1e-6,
            "{set} p01: {ours} vs {theirs}"
        );
    }
}

/// Every preference judged on the replayed trajectory instead of by
/// monitors (what large tasks get): the same plans are valued as the
/// validator values them, and the best one is as good.
#[test]
fn preferences_judged_on_the_replayed_trajectory_are_valued_exactly() {
    let text = problem(
        "(wet)",
        "(at c) (forall (?k - parcel) (preference all (has ?k)))",
        "(:constraints (and (preference early (within 3 (at b)))
                            (preference never-c (always (not (at c))))
                            (preference order (sometime-before (has k2) (has k1)))
                            (preference once (at-most-once (at b)))
                            (preference soon (always-within 2.5 (at a) (at b)))))",
        "(+ (* 2 (is-violated early)) (* 7 (is-violated never-c)) (* 0.5 (is-violated all))
            (is-violated order) (* 3 (is-violated once)) (is-violated dry) (* 4 (is-violated soon)))",
    );
    let d = pddl::parse::parse_domain(DOMAIN, pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&text, pddl::FileId(1)).expect("problem");
    let g = planner::ground::ground(&d, &p, &planner::ground::GroundOptions::default())
        .expect("grounds");
    let task =
        planner::constraints::compile_with_budget(&g.task, &planner::search::Watch::unlimited(), 0)
            .expect("compiles");
    assert!(task.soft_goals.is_empty() && !task.trajectory_preferences.is_empty());
    let mut opts = planner::search::SearchOptions::default();
    opts.limits.deadline = Some(std::time::Instant::now() + Duration::from_secs(20));
    let result = planner::search::solve_anytime(&task, &opts, false, &mut |_| {}).expect("runs");
    assert!(!result.plans.is_empty(), "no plan");
    for found in &result.plans {
        let text = print_ipc(&found.plan);
        let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
        let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
            .expect("validates");
        assert!(report.is_valid(), "invalid plan\n{text}");
        let (ours, theirs) = (
            found.plan.metric.expect("metric"),
            report.value().expect("value"),
        );
        assert!(
            (ours - theirs).abs() < 1e-6,
            "planner {ours}, validator {theirs}\n{text}"
        );
    }
}
