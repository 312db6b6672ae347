//! The pipeline on the small feature domains: each input form, each way a
//! run ends, and every plan checked by the independent validator.

use super::*;
use crate::search::print_ipc;
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../domains/tests")
        .join(name)
}

fn files(name: &str) -> (PathBuf, PathBuf) {
    (
        dir(name).join("domain.pddl"),
        dir(name).join("problem.pddl"),
    )
}

fn quick() -> Options {
    Options {
        time_limit: Some(Duration::from_secs(30)),
        ..Options::default()
    }
}

/// Validates every plan of `out` against the files of `name`.
fn assert_all_valid(name: &str, out: &Outcome) {
    let (d, p) = files(name);
    let d = pddl::parse::parse_domain(&std::fs::read_to_string(d).unwrap(), pddl::FileId(0))
        .expect("domain parses");
    let p = pddl::parse::parse_problem(&std::fs::read_to_string(p).unwrap(), pddl::FileId(1))
        .expect("problem parses");
    assert!(!out.plans.is_empty(), "{name}: no plan");
    for found in &out.plans {
        let text = print_ipc(&found.plan);
        let plans = pddl::parse::parse_plans(&text, pddl::FileId(2)).expect("plan parses");
        let report = validator::validate_plan(&d, &p, &plans[0], &validator::Options::default())
            .expect("validates");
        assert!(report.is_valid(), "{name}: invalid plan\n{text}");
    }
}

#[test]
fn files_are_planned_and_every_plan_is_reported_and_valid() {
    let (d, p) = files("anytime-cost");
    let mut seen = Vec::new();
    let out = run(
        Input::Files {
            domain: &d,
            problem: &p,
        },
        &quick(),
        &mut |e| seen.push(e.number),
    );
    assert_eq!(out.exit_kind(), ExitKind::Success, "{:?}", out.status);
    assert_eq!(seen, (1..=out.plans.len()).collect::<Vec<_>>());
    assert!(out.ground.is_some());
    assert_all_valid("anytime-cost", &out);
}

#[test]
fn texts_and_trees_give_the_same_plans_as_files() {
    let (d, p) = files("anytime-cost");
    let (dt, pt) = (
        std::fs::read_to_string(&d).unwrap(),
        std::fs::read_to_string(&p).unwrap(),
    );
    let opts = Options {
        first_only: true,
        ..quick()
    };
    let from_files = run(
        Input::Files {
            domain: &d,
            problem: &p,
        },
        &opts,
        &mut |_| {},
    );
    let from_texts = run(
        Input::Texts {
            domain: ("domain.pddl", &dt),
            problem: ("problem.pddl", &pt),
        },
        &opts,
        &mut |_| {},
    );
    let dom = pddl::parse::parse_domain(&dt, pddl::FileId(0)).unwrap();
    let prob = pddl::parse::parse_problem(&pt, pddl::FileId(1)).unwrap();
    let from_tree = run(
        Input::Ast {
            domain: &dom,
            problem: &prob,
        },
        &opts,
        &mut |_| {},
    );
    let text = |o: &Outcome| print_ipc(&o.best().expect("a plan").plan);
    assert_eq!(text(&from_files), text(&from_texts));
    assert_eq!(text(&from_files), text(&from_tree));
    assert_eq!(from_files.plans.len(), 1, "first only");
}

#[test]
fn a_cancelled_token_stops_before_any_plan() {
    let (d, p) = files("anytime-cost");
    let token = CancelToken::new();
    token.cancel();
    let opts = Options {
        cancel: Some(token),
        ..quick()
    };
    let out = run(
        Input::Files {
            domain: &d,
            problem: &p,
        },
        &opts,
        &mut |_| {},
    );
    assert!(
        matches!(
            out.status,
            Status::Limit {
                limit: LimitHit::Interrupted,
                ..
            }
        ),
        "{:?}",
        out.status
    );
    assert_eq!(out.exit_kind(), ExitKind::NoPlanWithinLimits);
    assert!(out.plans.is_empty());
}

#[test]
fn unsolvable_unsupported_and_bad_input_are_told_apart() {
    let run_dir = |name: &str| {
        let (d, p) = files(name);
        run(
            Input::Files {
                domain: &d,
                problem: &p,
            },
            &quick(),
            &mut |_| {},
        )
    };
    assert_eq!(run_dir("unsolvable").exit_kind(), ExitKind::Unsolvable);
    // Linear and polynomial continuous change is planned; a rate reading
    // the variable it changes (exponential change) is refused by name.
    let cont = run(
        Input::Texts {
            domain: (
                "fall.pddl",
                "(define (domain fall) (:requirements :durative-actions :fluents :continuous-effects)
                  (:predicates (landed)) (:functions (d) (v))
                  (:durative-action fall :parameters () :duration (<= ?duration 10)
                    :condition (over all (<= (d) 100))
                    :effect (and (increase (v) (* #t (v))) (increase (d) (* #t (v))) (at end (landed)))))",
            ),
            problem: (
                "p.pddl",
                "(define (problem p) (:domain fall) (:init (= (d) 0) (= (v) 0)) (:goal (landed)))",
            ),
        },
        &quick(),
        &mut |_| {},
    );
    assert_eq!(cont.exit_kind(), ExitKind::Unsupported, "{:?}", cont.status);
    assert!(summary(&cont, &quick()).contains("exponential continuous change"));

    let bad = run(
        Input::Texts {
            domain: ("bad.pddl", "(define (domain d) (:predicates (p)"),
            problem: (
                "p.pddl",
                "(define (problem q) (:domain d) (:init) (:goal (p)))",
            ),
        },
        &quick(),
        &mut |_| {},
    );
    assert_eq!(bad.exit_kind(), ExitKind::InputError);
    assert!(bad.diagnostics.has_errors());
    let shown = pddl::render::render(&bad.diagnostics, &bad.sources);
    assert!(shown.contains("bad.pddl"), "{shown}");
}

#[test]
fn grounding_errors_map_to_one_status_each() {
    let unstrat = GroundError::Unstratifiable {
        preds: vec!["p".into()],
    };
    assert!(matches!(ground_status(&unstrat), Status::Invalid { .. }));
    let time = GroundError::TimeLimit { phase: "reach" };
    assert!(matches!(
        ground_status(&time),
        Status::Limit {
            limit: LimitHit::Time,
            phase: Phase::Ground,
            ..
        }
    ));
    let stopped = GroundError::Interrupted { phase: "reach" };
    assert!(matches!(
        ground_status(&stopped),
        Status::Limit {
            limit: LimitHit::Interrupted,
            ..
        }
    ));
}
