//! Unit tests of the grammar, one per syntax feature, and of the syntax
//! diagnostics. Every accepted input is also round-tripped through the printer.

use super::strip::StripSpans;
use super::*;
use crate::ast::*;
use crate::print::{domain_to_string, problem_to_string};

const F: FileId = FileId(0);

fn domain(text: &str) -> Domain {
    let d = parse_domain(text, F).unwrap_or_else(|e| panic!("{e}"));
    let printed = domain_to_string(&d);
    let again = parse_domain(&printed, F).unwrap_or_else(|e| panic!("{e}\n{printed}"));
    assert_eq!(domain_to_string(&again), printed);
    let (mut a, mut b) = (d.clone(), again);
    a.strip_spans();
    b.strip_spans();
    assert_eq!(a, b, "round trip changed the tree:\n{printed}");
    d
}

fn problem(text: &str) -> Problem {
    let p = parse_problem(text, F).unwrap_or_else(|e| panic!("{e}"));
    let printed = problem_to_string(&p);
    let again = parse_problem(&printed, F).unwrap_or_else(|e| panic!("{e}\n{printed}"));
    assert_eq!(problem_to_string(&again), printed);
    let (mut a, mut b) = (p.clone(), again);
    a.strip_spans();
    b.strip_spans();
    assert_eq!(a, b, "round trip changed the tree:\n{printed}");
    p
}

fn domain_err(text: &str) -> Vec<crate::Diagnostic> {
    match parse_domain(text, F) {
        Ok(_) => panic!("accepted: {text}"),
        Err(e) => {
            assert!(!e.0.is_empty());
            e.0
        }
    }
}

fn init_of(text: &str) -> Vec<InitElem> {
    problem(&format!(
        "(define (problem p) (:domain d) (:init {text}) (:goal (and)))"
    ))
    .init
}

fn one_action(body: &str) -> Action {
    let d = domain(&format!("(define (domain d) (:action a {body}))"));
    d.actions.into_iter().next().unwrap()
}

fn one_durative(body: &str) -> DurativeAction {
    domain(&format!(
        "(define (domain d) (:functions (f) (g ?x)) (:durative-action a {body}))"
    ))
    .durative_actions
    .into_iter()
    .next()
    .unwrap()
}

#[test]
fn strips_typed_domain() {
    let d = domain(
        "(define (domain uav) (:requirements :strips :typing)
           (:types uav waypoint - object pattern - (either waypoint uav))
           (:constants base - waypoint)
           (:predicates (at ?u - uav ?w - waypoint) (free))
           (:action fly :parameters (?u - uav ?from ?to - waypoint)
              :precondition (and (at ?u ?from) (not (= ?from ?to)))
              :effect (and (not (at ?u ?from)) (at ?u ?to))))",
    );
    assert_eq!(d.name.as_str(), "uav");
    assert_eq!(d.requirements[1].req, Requirement::Typing);
    assert_eq!(d.types.len(), 3);
    assert!(matches!(d.types[2].ty, Some(TypeRef::Either(ref v, _)) if v.len() == 2));
    let a = &d.actions[0];
    assert_eq!(a.params.len(), 3);
    assert_eq!(a.params[2].ty.as_ref().map(|_| ()), Some(()));
    let pre = a.precondition.as_ref().unwrap();
    let GdKind::And(parts) = &pre.kind else {
        panic!()
    };
    assert!(
        matches!(&parts[1].kind, GdKind::Not(g) if matches!(g.kind, GdKind::Equality(Term::Var(_), Term::Var(_))))
    );
    // The domain span covers the whole `(define ...)`; the action's its list.
    assert_eq!(d.span.start, 0);
    assert!(a.span.start > 0 && a.span.end > a.span.start);
}

#[test]
fn til_versus_predicate_named_at() {
    let init = init_of(
        "(at truck1 depot1) (at 253 (active spiral1)) (AT 1349 (not (active spiral1))) (at 5.5 (= (f) 2))",
    );
    assert!(
        matches!(&init[0].kind, InitKind::Atom(a) if a.pred.as_str() == "at" && a.args.len() == 2)
    );
    assert!(
        matches!(&init[1].kind, InitKind::At(t, e) if (*t - 253.0).abs() < 1e-12 && matches!(e.kind, InitKind::Atom(_)))
    );
    assert!(matches!(&init[2].kind, InitKind::At(_, e) if matches!(e.kind, InitKind::NotAtom(_))));
    assert!(
        matches!(&init[3].kind, InitKind::At(_, e) if matches!(e.kind, InitKind::NumAssign(_, _)))
    );
}

#[test]
fn timed_initial_fluent() {
    let init = init_of("(at 983 (= (rewardof spiral1) 0.723))");
    let InitKind::At(t, e) = &init[0].kind else {
        panic!()
    };
    assert!((*t - 983.0).abs() < 1e-12);
    assert!(
        matches!(&e.kind, InitKind::NumAssign(f, v) if f.func.as_str() == "rewardof" && (*v - 0.723).abs() < 1e-12)
    );
}

#[test]
fn number_forms() {
    let init = init_of("(= (a) 5) (= (b) 5.) (= (c) .5) (= (d) -3e2) (= (e) 1.5E+3) (= f 7)");
    let vals: Vec<f64> = init
        .iter()
        .map(|e| match &e.kind {
            InitKind::NumAssign(_, v) => *v,
            _ => panic!(),
        })
        .collect();
    assert_eq!(vals, [5.0, 5.0, 0.5, -300.0, 1500.0, 7.0]);
    let errs = parse_problem("(define (problem p) (:domain d) (:init (= (a) 1e)))", F).unwrap_err();
    assert!(errs
        .0
        .iter()
        .any(|d| d.code == codes::NUMBER || d.code == codes::EXPECTED));
}

#[test]
fn continuous_effects_with_hash_t() {
    let a = one_durative(
        ":parameters () :duration (= ?duration 10)
         :condition (over all (> (f) 0))
         :effect (and (increase (f) (* #t 2)) (decrease (f) (* 2 #t)) (increase (g a) #t)
                      (at end (assign (f) ?duration)))",
    );
    let Some(DurEffect {
        kind: DurEffectKind::And(es),
        ..
    }) = &a.effect
    else {
        panic!()
    };
    assert!(
        matches!(&es[0].kind, DurEffectKind::Continuous(AssignOp::Increase, _, e)
        if matches!(&e.kind, NumExprKind::Op(BinOp::Mul, v) if v[0].kind == NumExprKind::ContinuousTime))
    );
    assert!(matches!(
        &es[1].kind,
        DurEffectKind::Continuous(AssignOp::Decrease, _, _)
    ));
    assert!(
        matches!(&es[2].kind, DurEffectKind::Continuous(_, _, e) if e.kind == NumExprKind::ContinuousTime)
    );
    assert!(matches!(&es[3].kind, DurEffectKind::At(TimeSpec::End, e)
        if matches!(&e.kind, EffectKind::Assign(AssignOp::Assign, _, x) if x.kind == NumExprKind::Duration)));
}

#[test]
fn duration_constraints() {
    let a = one_durative(
        ":parameters (?x) :duration (and (>= ?duration (g ?x)) (<= ?duration 10) (at end (<= ?duration 20)))
         :condition (and) :effect (and)",
    );
    let DurationKind::And(parts) = &a.duration.kind else {
        panic!()
    };
    assert!(matches!(
        &parts[0].kind,
        DurationKind::Simple(CompOp::Ge, _)
    ));
    assert!(
        matches!(&parts[2].kind, DurationKind::At(TimeSpec::End, d) if matches!(d.kind, DurationKind::Simple(CompOp::Le, _)))
    );
    let none = one_durative(":parameters () :duration () :effect (at start (p))");
    assert_eq!(none.duration.kind, DurationKind::None);
}

#[test]
fn arithmetic() {
    let a = one_action(
        ":parameters () :precondition (and (< (+ (f) 1 2) (- (g))) (>= (* 2 3 4) (/ (f) 2)) (= (- 3 1) 2))
         :effect (and (increase (total-cost) (- (f) 1)) (scale-up (f) 2) (scale-down (f) .5))",
    );
    let GdKind::And(p) = &a.precondition.as_ref().unwrap().kind else {
        panic!()
    };
    assert!(matches!(&p[0].kind, GdKind::Compare(CompOp::Lt, e, n)
        if matches!(&e.kind, NumExprKind::Op(BinOp::Add, v) if v.len() == 3) && matches!(n.kind, NumExprKind::Neg(_))));
    assert!(matches!(&p[2].kind, GdKind::Compare(CompOp::Eq, _, _)));
    let errs =
        domain_err("(define (domain d) (:action a :parameters () :precondition (< (- 1 2 3) 1)))");
    assert_eq!(errs[0].code, codes::ARITY);
    assert!(
        errs[0]
            .message
            .contains("`-` takes one or two operands, found 3"),
        "{}",
        errs[0].message
    );
}

#[test]
fn adl_connectives_and_conditional_effects() {
    let a = one_action(
        ":parameters (?x) :precondition (and (or (p) (q)) (imply (p) (q)) (exists (?y - t) (r ?x ?y)) (forall (?z) (r ?z ?z)))
         :effect (and (forall (?y) (when (p ?y) (not (q ?y)))) (when (and) (r ?x ?x)))",
    );
    let GdKind::And(p) = &a.precondition.as_ref().unwrap().kind else {
        panic!()
    };
    assert!(matches!(p[1].kind, GdKind::Imply(_, _)));
    assert!(matches!(&p[2].kind, GdKind::Exists(v, _) if v.len() == 1));
    let Some(Effect {
        kind: EffectKind::And(e),
        ..
    }) = &a.effect
    else {
        panic!()
    };
    assert!(
        matches!(&e[0].kind, EffectKind::Forall(_, w) if matches!(&w.kind, EffectKind::When(_, d) if matches!(d.kind, EffectKind::Del(_))))
    );
}

#[test]
fn preferences_everywhere() {
    let d = domain(
        "(define (domain d) (:requirements :preferences)
           (:durative-action a :parameters (?x) :duration (= ?duration 1)
             :condition (and (preference pa (at start (p ?x))) (forall (?y) (over all (q ?y))))
             :effect (at end (p ?x)))
           (:action b :parameters () :precondition (preference (p a)) :effect (p b)))",
    );
    let Some(DurGd {
        kind: DurGdKind::And(c),
        ..
    }) = &d.durative_actions[0].condition
    else {
        panic!()
    };
    assert!(matches!(&c[0].kind, DurGdKind::Preference(Some(n), _) if n.as_str() == "pa"));
    assert!(matches!(&c[1].kind, DurGdKind::Forall(_, _)));
    assert!(matches!(
        &d.actions[0].precondition.as_ref().unwrap().kind,
        GdKind::Preference(None, _)
    ));
    let p = problem(
        "(define (problem p) (:domain d) (:init)
           (:goal (and (p a) (preference g1 (p b)) (forall (?x - t) (preference g2 (q ?x)))))
           (:metric minimize (+ (* 3 (is-violated g1)) (is-violated g2) (total-time))))",
    );
    let GdKind::And(g) = &p.goal.as_ref().unwrap().kind else {
        panic!()
    };
    assert!(
        matches!(&g[2].kind, GdKind::Forall(_, b) if matches!(b.kind, GdKind::Preference(Some(_), _)))
    );
    let NumExprKind::Op(BinOp::Add, parts) = &p.metric().unwrap().expr.kind else {
        panic!()
    };
    assert!(matches!(&parts[1].kind, NumExprKind::IsViolated(n) if n.as_str() == "g2"));
    assert_eq!(parts[2].kind, NumExprKind::TotalTime);
}

#[test]
fn every_constraint_operator() {
    let p = problem(
        "(define (problem p) (:domain d) (:init)
         (:constraints (and (at end (p)) (always (p)) (sometime (p)) (within 10 (p)) (at-most-once (p))
            (sometime-after (p) (q)) (sometime-before (p) (q)) (always-within 5.5 (p) (q))
            (hold-during 1 2 (p)) (hold-after 3 (p))
            (forall (?x) (preference c1 (always (q ?x))))))
         (:metric maximize total-time))",
    );
    let ConKind::And(cs) = &p.constraints.as_ref().unwrap().kind else {
        panic!()
    };
    assert_eq!(cs.len(), 11);
    assert!(matches!(cs[0].kind, ConKind::AtEnd(_)));
    assert!(matches!(cs[3].kind, ConKind::Within(t, _) if (t - 10.0).abs() < 1e-12));
    assert!(matches!(cs[7].kind, ConKind::AlwaysWithin(t, _, _) if (t - 5.5).abs() < 1e-12));
    assert!(
        matches!(cs[8].kind, ConKind::HoldDuring(a, b, _) if (a - 1.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12)
    );
    assert!(
        matches!(&cs[10].kind, ConKind::Forall(_, c) if matches!(c.kind, ConKind::Preference(Some(_), _)))
    );
    assert_eq!(p.metric().unwrap().expr.kind, NumExprKind::TotalTime);
    assert_eq!(p.metric().unwrap().direction, Optimization::Maximize);
    let bad = parse_problem(
        "(define (problem p) (:domain d) (:constraints (sometimes (p))))",
        F,
    )
    .unwrap_err();
    assert_eq!(bad.0[0].code, codes::UNKNOWN_KEYWORD);
}

#[test]
fn object_fluents() {
    let d = domain(
        "(define (domain d) (:requirements :object-fluents :numeric-fluents)
           (:types place robot)
           (:functions (loc ?r - robot) - place (fuel ?r - robot) - number (battery))
           (:action go :parameters (?r - robot ?to - place)
             :precondition (and (not (= (loc ?r) ?to)) (> (fuel ?r) 0) (= (battery) 3))
             :effect (and (assign (loc ?r) ?to) (decrease (fuel ?r) 1) (assign (battery) (fuel ?r)))))",
    );
    assert!(matches!(d.functions[0].ty, FunctionType::Object(_)));
    assert_eq!(d.functions[1].ty, FunctionType::Number);
    assert_eq!(d.functions[2].ty, FunctionType::Unspecified);
    let a = &d.actions[0];
    let GdKind::And(p) = &a.precondition.as_ref().unwrap().kind else {
        panic!()
    };
    assert!(
        matches!(&p[0].kind, GdKind::Not(g) if matches!(g.kind, GdKind::Equality(Term::Function(_), Term::Var(_))))
    );
    assert!(matches!(p[2].kind, GdKind::Compare(CompOp::Eq, _, _)));
    let Some(Effect {
        kind: EffectKind::And(e),
        ..
    }) = &a.effect
    else {
        panic!()
    };
    assert!(matches!(
        &e[0].kind,
        EffectKind::AssignObject(_, Some(Term::Var(_)))
    ));
    assert!(matches!(
        &e[2].kind,
        EffectKind::Assign(AssignOp::Assign, _, _)
    ));
    let init = init_of("(= (loc r1) kitchen) (= (fuel r1) 10)");
    assert!(matches!(&init[0].kind, InitKind::ObjAssign(_, n) if n.as_str() == "kitchen"));
    assert!(matches!(&init[1].kind, InitKind::NumAssign(_, _)));
    let undef = one_action(":parameters () :effect (assign (loc r) undefined)");
    assert!(matches!(
        undef.effect.unwrap().kind,
        EffectKind::AssignObject(_, None)
    ));
}

#[test]
fn derived_predicates_and_length() {
    let d = domain(
        "(define (domain d) (:requirements :derived-predicates :my-own-flag)
           (:derived (reach ?x ?y) (or (edge ?x ?y) (exists (?z) (and (edge ?x ?z) (reach ?z ?y))))))",
    );
    assert_eq!(d.derived[0].params.len(), 2);
    assert!(matches!(d.requirements[1].req, Requirement::Other(s) if s.as_str() == ":my-own-flag"));
    let p = problem(
        "(define (problem p) (:domain d) (:init) (:goal (p)) (:length (:serial 4) (:parallel 2)))",
    );
    assert!(matches!(p.length, Some((Some(4), Some(2), _))));
}

#[test]
fn comments_whitespace_and_case() {
    let d = domain(
        "; leading comment\r\n(DEFINE\t(Domain Mixed-Case) ; trailing (\r\n (:Requirements :STRIPS)\n\
         (:PREDICATES (On ?X ?Y))(:Action Stack\t:Parameters (?X ?Y);c\n :Effect (On ?x ?Y)))",
    );
    assert_eq!(d.name.as_str(), "mixed-case");
    assert_eq!(d.name.orig.as_str(), "Mixed-Case");
    assert_eq!(d.requirements[0].req, Requirement::Strips);
    let a = &d.actions[0];
    assert_eq!(a.name.orig.as_str(), "Stack");
    let Some(Effect {
        kind: EffectKind::Add(atom),
        ..
    }) = &a.effect
    else {
        panic!()
    };
    assert_eq!(atom.args[0], Term::Var(a.params[0].name));
    assert!(domain_to_string(&d).contains("(:action Stack"));
}

#[test]
fn sections_in_any_order_and_repeated_metric() {
    let p = problem(
        "(define (problem p) (:init (a)) (:domain d) (:goal (a)) (:objects x y - t)
           (:metric minimize (total-time)) (:metric minimize (total-cost)))",
    );
    assert_eq!(p.domain.as_str(), "d");
    assert_eq!(p.metrics.len(), 2);
    assert!(
        matches!(&p.metric().unwrap().expr.kind, NumExprKind::Fluent(f) if f.func.as_str() == "total-cost")
    );
}

#[test]
fn did_you_mean_for_misspelt_keywords() {
    let e = domain_err("(define (domain d) (:action a :parameters () :effects (p)))");
    assert_eq!(e[0].code, codes::UNKNOWN_KEYWORD);
    assert_eq!(
        e[0].message,
        "unknown keyword `:effects`; did you mean `:effect`?"
    );
    let e = domain_err("(define (domain d) (:predicate (p)))");
    assert!(
        e[0].message.contains("did you mean `:predicates`?"),
        "{}",
        e[0].message
    );
    let e = domain_err("(define (domain d) (:foo (p)))");
    assert_eq!(e[0].message, "unknown domain section `:foo`");
}

#[test]
fn unclosed_list_names_where_it_opened() {
    let text = "(define (domain d)\n  (:action a :parameters ()\n    :effect (and (p) (q)";
    let e = domain_err(text);
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].code, codes::UNTERMINATED);
    assert_eq!(
        e[0].message,
        "unterminated list: file ends inside `(and` opened at 3:13"
    );
    let secondary: Vec<&str> = e[0]
        .labels
        .iter()
        .filter(|l| !l.primary)
        .map(|l| l.message.as_str())
        .collect();
    assert!(secondary.contains(&"inside `(:action`"), "{secondary:?}");
    let e = domain_err(
        "(define (domain d) (:action a :parameters (?x) :effect (p ?x) :precondition (q))",
    );
    assert_eq!(e[0].code, codes::UNTERMINATED);
}

#[test]
fn expected_close_paren_names_the_list() {
    let e = domain_err("(define (domain d)\n(:action a :parameters () :effect (p) extra))");
    assert_eq!(
        e[0].message,
        "one of :parameters, :precondition, :effect expected, found `extra`"
    );
    let e = domain_err("(define (domain d) (:types a b - c) junk)");
    assert!(e[0].message.contains("found `junk`"), "{}", e[0].message);
}

#[test]
fn number_expected() {
    let e = parse_problem(
        "(define (problem p) (:domain d) (:constraints (within abc (p))))",
        F,
    )
    .unwrap_err();
    assert_eq!(e.0[0].code, codes::NUMBER);
    assert_eq!(e.0[0].message, "deadline (number) expected, found `abc`");
}

#[test]
fn several_errors_are_reported_without_cascades() {
    let e = domain_err(
        "(define (domain d)
           (:action a :parameters (?x) :effect (and (p ?x) (not)))
           (:action b :parameters (?x) :effects (p ?x))
           (:action c :parameters (?x) :effect (p ?x)))",
    );
    assert_eq!(e.len(), 2, "{e:#?}");
    assert_eq!(e[1].code, codes::UNKNOWN_KEYWORD);
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let deep = format!(
        "(define (domain d) (:action a :parameters () :precondition {}",
        "(and ".repeat(100_000)
    );
    let e = domain_err(&deep);
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].code, codes::TOO_DEEP);
    let deep = format!(
        "(define (domain d) (:action a :parameters () :precondition (< {} 1)",
        "(+ 1 ".repeat(100_000)
    );
    assert_eq!(domain_err(&deep)[0].code, codes::TOO_DEEP);
    let deep = format!(
        "(define (domain d) (:action a :parameters () :precondition {}",
        "(".repeat(100_000)
    );
    assert!(domain_err(&deep).len() <= 2);
    let deep = format!("{}{}", "(".repeat(100_000), ")".repeat(100_000));
    assert!(parse_problem(&deep, F).is_err());
    assert!(parse_plans(&deep, F).is_err());
}

#[test]
fn bad_characters_and_trailing_text() {
    let e = domain_err("(define (domain d) (:predicates (p \"x\")))");
    assert_eq!(e[0].code, codes::BAD_CHAR);
    assert_eq!(e[0].message, "unexpected character `\\\"` in PDDL");
    let e = domain_err("(define (domain d)) (extra)");
    assert_eq!(e[0].code, codes::TRAILING);
    let e = domain_err("");
    assert_eq!(e[0].code, codes::TRAILING);
    let e = domain_err("(define (problem p) (:domain d))");
    assert_eq!(e[0].code, codes::WRONG_KIND);
    let e = parse_problem("(define (domain d))", F).unwrap_err();
    assert_eq!(e.0[0].code, codes::WRONG_KIND);
    let e = domain_err("(define (domain d) (:init (p)))");
    assert_eq!(e[0].code, codes::WRONG_KIND);
}

#[test]
fn durative_conditions_must_be_timed() {
    let e = domain_err(
        "(define (domain d) (:durative-action a :parameters () :duration (= ?duration 1) :condition (p)))",
    );
    assert!(
        e[0].message
            .starts_with("a durative condition must be timed"),
        "{}",
        e[0].message
    );
    let e =
        domain_err("(define (domain d) (:durative-action a :parameters () :effect (at end (p))))");
    assert_eq!(e[0].message, "durative action `a` has no `:duration`");
}

#[test]
fn variables_written_with_a_space_and_attached_dash_types() {
    let a = one_durative(
        ":parameters (? g - gen ?t -tank) :duration (= ? duration 5) :effect (at end (p ? g))",
    );
    assert_eq!(a.params[0].name.as_str(), "g");
    assert!(matches!(&a.params[1].ty, Some(TypeRef::Single(n)) if n.as_str() == "tank"));
}

#[test]
fn errors_in_init_elements_are_reported_one_by_one() {
    let e = parse_problem(
        "(define (problem p) (:domain d) (:init (p a) (= (f) abc def) (q 5) (r b)) (:goal (p a)))",
        F,
    )
    .unwrap_err();
    assert_eq!(e.0.len(), 2, "{e}");
    assert_eq!(e.0[1].code, codes::MISPLACED);
}

#[test]
fn keyword_inside_an_expression_hints_at_a_missing_paren() {
    let e = domain_err(
        "(define (domain d) (:action a :parameters (?x) :precondition (and (p ?x) :effect (q)))",
    );
    assert_eq!(
        e[0].message,
        "goal description `(...)` expected, found `:effect`"
    );
    assert_eq!(
        e[0].help.as_deref(),
        Some("is a `)` missing before `:effect`?")
    );
    let e = domain_err("(define (domain d) (:requirements strips))");
    assert_eq!(
        e[0].help.as_deref(),
        Some("requirement flags start with a colon: `:strips`")
    );
}

#[test]
fn problem_without_domain_is_an_error() {
    let e = parse_problem("(define (problem p) (:init))", F).unwrap_err();
    assert!(e.0[0].message.contains("does not name its domain"));
}

#[test]
fn up_timed_initial_effects_read_as_timed_fluents() {
    let text = "(define (problem p) (:domain d) (:init (= (value) 0) \
                (at 1.0 (assign (value) 1)) (at 2.5 (assign (holder) robot)) (at 3 (= (value) 4))) \
                (:goal (and)))";
    let p = problem(text);
    assert!(matches!(
        &p.init[1].kind,
        InitKind::At(t, e) if *t == 1.0 && matches!(&e.kind, InitKind::NumAssign(f, v) if f.func.as_str() == "value" && *v == 1.0)
    ));
    assert!(matches!(
        &p.init[2].kind,
        InitKind::At(_, e) if matches!(&e.kind, InitKind::ObjAssign(_, o) if o.as_str() == "robot")
    ));
    // The two UP forms are recorded, the standard `=` form is not.
    assert_eq!(p.dialects.len(), 2);
    assert!(p
        .dialects
        .iter()
        .all(|d| d.kind == DialectKind::TimedAssign));
    let printed = problem_to_string(&p);
    assert!(printed.contains("(at 1 (= (value) 1))"), "{printed}");
}

#[test]
fn timed_assign_of_an_expression_is_refused() {
    let text = "(define (problem p) (:domain d) (:init (at 1 (assign (value) (+ (value) 1)))) (:goal (and)))";
    let e = parse_problem(text, F).unwrap_err();
    assert_eq!(e.0[0].code, codes::MISPLACED, "{e}");
    let increase =
        "(define (problem p) (:domain d) (:init (at 1 (increase (value) 1))) (:goal (and)))";
    assert!(parse_problem(increase, F).is_err());
}

#[test]
fn several_constraints_in_one_section_are_a_conjunction() {
    let p = problem(
        "(define (problem p) (:domain d) (:init) (:goal (and)) \
         (:constraints (always (a)) (sometime (b)) (at end (c))))",
    );
    let Some(Con {
        kind: ConKind::And(parts),
        ..
    }) = &p.constraints
    else {
        panic!("{:?}", p.constraints)
    };
    assert_eq!(parts.len(), 3);
    assert_eq!(p.dialects.len(), 1);
    assert_eq!(p.dialects[0].kind, DialectKind::ConstraintList);
    // One constraint is not a dialect, nor is an explicit `and`.
    let one = problem(
        "(define (problem p) (:domain d) (:init) (:goal (and)) (:constraints (always (a))))",
    );
    assert!(one.dialects.is_empty());
    let d = domain("(define (domain d) (:constraints (always (a)) (sometime (b))))");
    assert_eq!(d.dialects.len(), 1);
}

#[test]
fn pddl_plus_processes_and_events() {
    let d = domain(
        "(define (domain tank) (:requirements :time) (:predicates (open) (over)) (:functions (level))
         (:process fill :parameters () :precondition (open)
            :effect (and (increase (level) (* #t 2.5))))
         (:event overflow :parameters () :precondition (and (open) (>= (level) 10))
            :effect (and (over) (not (open))))
         (:action open :parameters () :effect (open)))",
    );
    assert_eq!(d.processes.len(), 1);
    assert_eq!(d.events.len(), 1);
    assert_eq!(d.actions.len(), 1);
    assert_eq!(d.processes[0].name.as_str(), "fill");
    assert_eq!(d.events[0].name.as_str(), "overflow");
    assert!(d.requirements.iter().any(|r| r.req == Requirement::Time));
    let printed = domain_to_string(&d);
    assert!(printed.contains("(:process fill"), "{printed}");
    assert!(printed.contains("(:event overflow"), "{printed}");
}
