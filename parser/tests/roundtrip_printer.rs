//! The printer on trees that did not come from the parser (as generators
//! build them): awkward numbers, untyped entries before typed ones,
//! untyped functions before typed ones. `parse(print(ast)) == ast` modulo
//! spans, except where the printer must spell out a default (`- object`,
//! `- number`), which the test states.

use pddl::ast::*;
use pddl::parse::strip::StripSpans;
use pddl::parse::{parse_domain, parse_plans, parse_problem};
use pddl::print::{domain_to_string, plan_to_string, problem_to_string};
use pddl::{FileId, Span};

fn n(s: &str) -> Name {
    Name::new(s, Span::DUMMY)
}

fn ft(f: &str, args: &[&str]) -> FluentTerm {
    FluentTerm {
        func: n(f),
        args: args.iter().map(|a| Term::Const(n(a))).collect(),
        span: Span::DUMMY,
    }
}

fn atom(p: &str, args: &[&str]) -> Atom {
    Atom {
        pred: n(p),
        args: args.iter().map(|a| Term::Const(n(a))).collect(),
        span: Span::DUMMY,
    }
}

fn init(kind: InitKind) -> InitElem {
    InitElem {
        kind,
        span: Span::DUMMY,
    }
}

#[test]
fn generated_problem_round_trips() {
    let numbers = [
        0.723,
        1e-7,
        12345678.9,
        1e300,
        5e-324,
        -3.25,
        0.1 + 0.2,
        983.0,
    ];
    let mut elems: Vec<InitElem> = numbers
        .iter()
        .enumerate()
        .map(|(i, v)| init(InitKind::NumAssign(ft("rewardof", &[&format!("s{i}")]), *v)))
        .collect();
    elems.push(init(InitKind::At(
        253.5,
        Box::new(init(InitKind::Atom(atom("active", &["spiral1"])))),
    )));
    elems.push(init(InitKind::At(
        1349.0,
        Box::new(init(InitKind::NotAtom(atom("active", &["spiral1"])))),
    )));
    elems.push(init(InitKind::At(
        983.0,
        Box::new(init(InitKind::NumAssign(
            ft("rewardof", &["spiral1"]),
            0.723,
        ))),
    )));
    elems.push(init(InitKind::Atom(atom("at", &["Truck1", "depot1"]))));
    let mut p = Problem {
        name: n("SaT-1"),
        domain: n("uav"),
        requirements: vec![RequirementDecl {
            req: Requirement::TimedInitialLiterals,
            span: Span::DUMMY,
        }],
        objects: vec![
            Typed {
                name: n("x"),
                ty: None,
            },
            Typed {
                name: n("uav1"),
                ty: Some(TypeRef::Single(n("uav"))),
            },
        ],
        init: elems,
        goal: Some(Gd {
            kind: GdKind::And(vec![]),
            span: Span::DUMMY,
        }),
        constraints: None,
        metrics: vec![Metric {
            direction: Optimization::Maximize,
            expr: NumExpr {
                kind: NumExprKind::Fluent(ft("reward", &[])),
                span: Span::DUMMY,
            },
            span: Span::DUMMY,
        }],
        length: None,
        dialects: vec![],
        span: Span::DUMMY,
    };
    let text = problem_to_string(&p);
    assert!(text.contains("(at 253.5 (active spiral1))"), "{text}");
    assert!(text.contains("(at Truck1 depot1)"), "{text}");
    let mut back = parse_problem(&text, FileId(0)).unwrap_or_else(|e| panic!("{e}\n{text}"));
    back.strip_spans();
    // The untyped object before a typed one is written `x - object`.
    p.objects[0].ty = Some(TypeRef::Single(n("object")));
    assert_eq!(back, p, "{text}");
    assert_eq!(back.name.orig.as_str(), "SaT-1");
}

#[test]
fn untyped_function_before_typed_one_is_written_numeric() {
    let f = |name: &str, ty: FunctionType| FunctionDecl {
        name: n(name),
        params: vec![],
        ty,
        span: Span::DUMMY,
    };
    let mut d = Domain {
        name: n("d"),
        requirements: vec![],
        types: vec![],
        constants: vec![],
        predicates: vec![],
        functions: vec![
            f("a", FunctionType::Unspecified),
            f("b", FunctionType::Object(TypeRef::Single(n("place")))),
            f("c", FunctionType::Unspecified),
        ],
        constraints: None,
        actions: vec![],
        durative_actions: vec![],
        derived: vec![],
        processes: vec![],
        events: vec![],
        dialects: vec![],
        span: Span::DUMMY,
    };
    let text = domain_to_string(&d);
    let mut back = parse_domain(&text, FileId(0)).unwrap_or_else(|e| panic!("{e}\n{text}"));
    back.strip_spans();
    d.functions[0].ty = FunctionType::Number;
    assert_eq!(back, d, "{text}");
}

#[test]
fn plan_numbers_keep_their_value() {
    let step = |t: f64, d: Option<f64>| PlanStep {
        time: Some(t),
        action: n("fly"),
        args: vec![n("origin"), n("s1s")],
        duration: d,
        span: Span::DUMMY,
    };
    let mut plan = Plan {
        steps: vec![
            step(0.0, Some(12.0)),
            step(12.0005, Some(1.0 / 3.0)),
            step(13.001, None),
        ],
        span: Span::DUMMY,
    };
    let text = plan_to_string(&plan);
    assert!(
        text.starts_with("0.000: (fly origin s1s)  [12.000]\n"),
        "{text}"
    );
    let mut back = parse_plans(&text, FileId(0)).unwrap();
    assert_eq!(back.len(), 1);
    back[0].strip_spans();
    plan.strip_spans();
    assert_eq!(back[0], plan, "{text}");
}
