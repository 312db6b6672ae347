//! Unit tests of the checks on small texts (the fixtures in `tests/` cover
//! the rendered diagnostics; these pin the semantics).

use super::*;
use crate::ast::TypeRef;
use crate::parse::{parse_domain, parse_plans, parse_problem};
use crate::span::FileId;
use crate::symbol::Symbol;

fn domain(text: &str) -> Domain {
    parse_domain(text, FileId(0)).unwrap_or_else(|e| panic!("domain does not parse: {e}"))
}

fn problem(text: &str) -> Problem {
    parse_problem(text, FileId(1)).unwrap_or_else(|e| panic!("problem does not parse: {e}"))
}

fn codes_of(d: &Diagnostics) -> Vec<&'static str> {
    d.iter().map(|d| d.code).collect()
}

const OBJ_FLUENTS: &str = "(define (domain of)
  (:requirements :typing :object-fluents :numeric-fluents :equality :adl :preferences)
  (:types truck loc - object city)
  (:predicates (road ?a ?b - loc))
  (:functions (pos ?t - truck) - loc (fuel ?t - truck) - number)
  (:action drive
    :parameters (?t - truck ?to - loc)
    :precondition (and (road (pos ?t) ?to) (not (= (pos ?t) ?to))
                       (forall (?x - loc) (imply (road ?x ?to) (> (fuel ?t) 0))))
    :effect (and (assign (pos ?t) ?to) (decrease (fuel ?t) 1)
                 (forall (?c - city) (when (= ?to ?to) (increase (fuel ?t) 0))))))";

#[test]
fn object_fluents_quantifiers_and_adl_are_clean() {
    let d = domain(OBJ_FLUENTS);
    let diags = check_domain(&d);
    assert!(diags.is_empty(), "{diags}");
    let used: Vec<Requirement> = analyze_domain(&d)
        .requirements_used()
        .into_iter()
        .map(|(r, _)| r)
        .collect();
    for r in [
        Requirement::Typing,
        Requirement::NumericFluents,
        Requirement::ObjectFluents,
        Requirement::UniversalPreconditions,
        Requirement::DisjunctivePreconditions,
        Requirement::ConditionalEffects,
    ] {
        assert!(used.contains(&r), "{r:?} not recorded in {used:?}");
    }
}

#[test]
fn object_fluent_misuse_is_reported() {
    let d = domain(&OBJ_FLUENTS.replace("(decrease (fuel ?t) 1)", "(decrease (pos ?t) 1)"));
    assert_eq!(
        codes_of(&check_domain(&d)),
        vec![codes::OBJECT_FLUENT_MISUSE]
    );
    let d = domain(&OBJ_FLUENTS.replace("(road (pos ?t) ?to)", "(road (fuel ?t) ?to)"));
    assert_eq!(
        codes_of(&check_domain(&d)),
        vec![codes::OBJECT_FLUENT_MISUSE]
    );
}

#[test]
fn quantified_variables_are_scoped() {
    let d = domain(&OBJ_FLUENTS.replace("(imply (road ?x ?to)", "(imply (road ?y ?to)"));
    assert_eq!(codes_of(&check_domain(&d)), vec![codes::UNBOUND_VARIABLE]);
}

const TYPES: &str = "(define (domain t)
  (:requirements :typing)
  (:types car boat - vehicle amphibian - (either car boat) vehicle place)
  (:constants home - place)
  (:predicates (at ?v - vehicle ?p - place) (wet ?b - boat))
  (:action a :parameters (?x - amphibian) :precondition (wet ?x) :effect (at ?x home)))";

#[test]
fn type_table_answers_subtypes_and_objects() {
    let d = domain(TYPES);
    assert!(check_domain(&d).is_empty());
    let p = problem(
        "(define (problem p) (:domain t)
           (:objects c1 - car b1 - boat a1 - amphibian x - place)
           (:init (wet b1) (wet a1)) (:goal (at a1 home)))",
    );
    assert!(
        check_problem(&d, &p).is_empty(),
        "{}",
        check_problem(&d, &p)
    );
    let a = analyze_problem(&d, &p);
    let t = a.types();
    let s = Symbol::intern;
    assert!(t.is_subtype(s("amphibian"), s("boat")));
    assert!(t.is_subtype(s("amphibian"), s("vehicle")));
    assert!(!t.is_subtype(s("car"), s("boat")));
    let boats: Vec<&str> = t
        .objects_of(&TypeRef::Single(crate::ast::Name::new("boat", Span::DUMMY)))
        .iter()
        .map(|o| o.name.as_str())
        .collect();
    assert_eq!(boats, vec!["b1", "a1"]);
    assert_eq!(t.objects_of_sym(s("place")).len(), 2, "constant home and x");
    // A car is not wet-able: constants and objects are checked exactly.
    let bad = problem(
        "(define (problem p) (:domain t) (:objects c1 - car) (:init (wet c1)) (:goal (and)))",
    );
    assert_eq!(
        codes_of(&check_problem(&d, &bad)),
        vec![codes::TYPE_MISMATCH]
    );
}

#[test]
fn requirement_implications_satisfy_uses() {
    let d = domain(&OBJ_FLUENTS.replace(
        ":typing :object-fluents :numeric-fluents :equality :adl :preferences",
        ":adl :fluents",
    ));
    assert!(check_domain(&d).is_empty(), "{}", check_domain(&d));
    let d = domain(&OBJ_FLUENTS.replace(":adl ", ""));
    let c = codes_of(&check_domain(&d));
    assert_eq!(
        c,
        vec![codes::MISSING_REQUIREMENT; 3],
        "universal, disjunctive, conditional: {}",
        check_domain(&d)
    );
}

const TEMPORAL: &str = "(define (domain tmp)
  (:requirements :typing :durative-actions :numeric-fluents :timed-initial-literals :continuous-effects :preferences)
  (:types r)
  (:predicates (ready ?x - r) (done ?x - r))
  (:functions (level ?x - r) (cost))
  (:durative-action work
    :parameters (?x - r)
    :duration (= ?duration (level ?x))
    :condition (at start (ready ?x))
    :effect (and (at end (done ?x)) (increase (level ?x) (* #t 2))
                 (at end (increase (cost) ?duration)))))";

#[test]
fn temporal_problem_with_tils_tifs_preferences_and_metric() {
    let d = domain(TEMPORAL);
    assert!(check_domain(&d).is_empty(), "{}", check_domain(&d));
    let p = problem(
        "(define (problem q) (:domain tmp) (:objects a b - r)
           (:init (ready a) (= (level a) 1) (= (level b) 2) (= (cost) 0)
                  (at 5 (ready b)) (at 7 (not (ready a))) (at 9 (= (level b) 4)))
           (:goal (and (done a) (preference pb (done b))))
           (:metric minimize (+ (cost) (* 10 (is-violated pb)) (total-time))))",
    );
    let diags = check_problem(&d, &p);
    assert!(diags.is_empty(), "{diags}");
    let s = summary::summarize(&d, Some(&p), &[]);
    let ps = s.problem.as_ref().map(|p| {
        (
            p.timed_initial_literals,
            p.timed_initial_fluents,
            p.numeric_inits,
            p.goals,
        )
    });
    assert_eq!(ps, Some((2, 1, 3, 2)));
    assert_eq!(
        s.problem.and_then(|p| p.metric).as_deref(),
        Some("minimize (+ (cost) (* 10 (is-violated pb)) (total-time))")
    );
}

#[test]
fn metric_fluent_defined_only_by_a_tif_is_defined() {
    let d = domain(TEMPORAL);
    let p = problem(
        "(define (problem q) (:domain tmp) (:objects a - r)
           (:init (at 3 (= (cost) 1))) (:goal (and)) (:metric minimize (cost)))",
    );
    assert!(
        check_problem(&d, &p).is_empty(),
        "{}",
        check_problem(&d, &p)
    );
    let p = problem(
        "(define (problem q) (:domain tmp) (:objects a - r)
           (:init) (:goal (and)) (:metric minimize (level a)))",
    );
    assert_eq!(
        codes_of(&check_problem(&d, &p)),
        vec![codes::METRIC_UNDEFINED_FLUENT]
    );
}

#[test]
fn plan_checks_durations_arity_and_types_but_not_order() {
    let d = domain(TEMPORAL);
    let p = problem(
        "(define (problem q) (:domain tmp) (:objects a b - r) (:init (ready a)) (:goal (done a)))",
    );
    let plans =
        parse_plans("2.0: (work b) [1]\n0.0: (work a) [1]\n", FileId(2)).unwrap_or_default();
    assert_eq!(plans.len(), 1);
    assert!(check_plan(&d, &p, &plans[0]).is_empty());
    let plans = parse_plans(
        "0.0: (work a b) [1]\n1.0: (work c) [1]\n2.0: (work a)\n",
        FileId(2),
    )
    .unwrap_or_default();
    let c = codes_of(&check_plan(&d, &p, &plans[0]));
    assert_eq!(
        c,
        vec![
            codes::PLAN_WRONG_ARITY,
            codes::PLAN_UNKNOWN_OBJECT,
            codes::PLAN_MISSING_DURATION
        ]
    );
}

#[test]
fn checks_never_panic_on_odd_but_parsable_input() {
    // Empty sections everywhere, untyped everything, names reused across kinds.
    let d = domain(
        "(define (domain e) (:predicates (p ?x) (q)) (:functions (f ?x))
           (:action p :parameters (?x) :precondition (and) :effect (and))
           (:derived (q) (exists (?y) (p ?y))))",
    );
    let _ = check_domain(&d);
    let p = problem("(define (problem e) (:domain other) (:init (= (f f) 1) (p p)) (:goal (q)))");
    let diags = check_problem(&d, &p);
    assert!(codes_of(&diags).contains(&codes::DOMAIN_NAME_MISMATCH));
}

#[test]
fn deepest_accepted_nesting_checks_without_overflow() {
    // The parser accepts up to MAX_DEPTH levels; the checker recurses along them.
    let depth = crate::parse::MAX_DEPTH - 8;
    let cond = format!("{}(p ?x){}", "(and ".repeat(depth), ")".repeat(depth));
    let text = format!(
        "(define (domain deep) (:predicates (p ?x))
           (:action a :parameters (?x) :precondition {cond} :effect (p ?x)))"
    );
    match parse_domain(&text, FileId(0)) {
        Ok(d) => assert!(check_domain(&d).is_empty()),
        Err(e) => panic!("the parser refused {depth} levels: {e}"),
    }
}

#[test]
fn zero_duration_actions_whose_ends_interfere_are_reported() {
    let text = |eff: &str| {
        format!(
            "(define (domain z) (:requirements :durative-actions)
  (:predicates (free) (done))
  (:durative-action sink :parameters ()
    :duration (= ?duration 0)
    :condition (at end (free))
    :effect {eff}))"
        )
    };
    // The end reads what the start deletes.
    let d = domain(&text("(and (at start (not (free))) (at end (done)))"));
    assert_eq!(codes_of(&check_domain(&d)), vec![codes::ZERO_DURATION]);
    // The start deletes what the end adds.
    let d = domain(&text("(and (at start (not (done))) (at end (done)))"));
    let diags = check_domain(&d);
    assert_eq!(codes_of(&diags), vec![codes::ZERO_DURATION], "{diags}");
    assert!(diags
        .to_string()
        .contains("its start deletes (done) and its end adds it"));
    // Independent ends work (VAL accepts such actions): no warning.
    let d = domain(&text("(and (at start (done)) (at end (done)))"));
    assert!(check_domain(&d).is_empty());
}
