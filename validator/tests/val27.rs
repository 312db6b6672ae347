//! VAL issue 27: atoms identified by concatenated names make `(p o aob)`
//! equal to `(p oa ob)`, a false accept. tplan keys atoms structurally.

use pddl::FileId;
use validator::{validate_plan, FailureKind, Options};

const DOMAIN: &str = "(define (domain val27)
  (:requirements :strips)
  (:predicates (p ?x ?y) (q))
  (:action a :parameters () :precondition (p oa ob) :effect (q)))";

const PROBLEM: &str = "(define (problem val27-1) (:domain val27)
  (:objects o aob oa ob)
  (:init (p o aob))
  (:goal (q)))";

#[test]
fn concatenation_equal_atoms_are_different_atoms() {
    let d = pddl::parse::parse_domain(DOMAIN, FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(PROBLEM, FileId(1)).expect("problem");
    let plan = pddl::parse::parse_plans("0: (a)\n", FileId(2)).expect("plan");
    let r = validate_plan(&d, &p, &plan[0], &Options::default()).expect("validates");
    assert!(
        !r.is_valid(),
        "(p oa ob) must not be satisfied by (p o aob)"
    );
    let f = r.failure.expect("failure");
    assert_eq!(f.kind, FailureKind::Precondition);
    assert!(f.message.contains("(p oa ob)"), "{}", f.message);
    // And the same plan is valid when the right atom holds.
    let p2 = pddl::parse::parse_problem(&PROBLEM.replace("(p o aob)", "(p oa ob)"), FileId(1))
        .expect("problem");
    let r2 = validate_plan(&d, &p2, &plan[0], &Options::default()).expect("validates");
    assert!(r2.is_valid(), "{:?}", r2.failure_summary());
}
