//! Mutated real corpus files never make the parser panic.
//!
//! A bounded, deterministic proptest (256 cases, fixed seed, no failure
//! persistence): it picks a corpus domain, problem or oracle plan (files up
//! to 64 KiB, to keep the test fast), applies 1-8 edits (byte deletions,
//! insertions of `(`, `)` or junk, truncation, case flips, duplicated
//! slices), and parses the result. The parse may succeed or fail; it must
//! not panic, and when it succeeds the printed text must reparse.
//! Without the corpus an embedded small domain, problem and plan are used.

use pddl::parse::{parse_domain, parse_plans, parse_problem};
use pddl::print::{domain_to_string, plan_to_string, problem_to_string};
use pddl::FileId;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::path::Path;
use std::sync::OnceLock;

#[derive(Clone, Copy, Debug)]
enum Kind {
    Domain,
    Problem,
    Plans,
}

const EMBEDDED: &[(Kind, &str)] = &[
    (
        Kind::Domain,
        "(define (domain uav) (:requirements :typing :durative-actions :fluents)
          (:types uav waypoint)
          (:predicates (at ?u - uav ?w - waypoint) (visited ?w - waypoint))
          (:functions (dist ?a ?b - waypoint) (reward))
          (:durative-action fly :parameters (?u - uav ?a ?b - waypoint)
            :duration (= ?duration (dist ?a ?b))
            :condition (and (at start (at ?u ?a)) (over all (> (reward) -1)))
            :effect (and (at start (not (at ?u ?a))) (at end (at ?u ?b))
                         (increase (reward) (* #t 2)) (at end (visited ?b)))))",
    ),
    (
        Kind::Problem,
        "(define (problem p1) (:domain uav) (:objects u1 - uav a b - waypoint)
          (:init (at u1 a) (= (dist a b) 12.5) (at 253 (visited b)) (at 983 (= (reward) 0.723)))
          (:goal (and (visited b) (preference p (at u1 b))))
          (:metric maximize (- (reward) (is-violated p))))",
    ),
    (
        Kind::Plans,
        "; Plan found with metric 12.3\n0.000: (fly u1 a b)  [12.500]\n; Time 0.04\n",
    ),
];

fn collect(dir: &Path, out: &mut Vec<(Kind, String)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, out);
            continue;
        }
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let kind = if name.ends_with(".plan") {
            // One plan file per problem folder is plenty.
            if name != "optic.1.plan" {
                continue;
            }
            Kind::Plans
        } else if name.ends_with(".pddl") {
            if name.contains("domain") {
                Kind::Domain
            } else {
                Kind::Problem
            }
        } else {
            continue;
        };
        if std::fs::metadata(&p).is_ok_and(|m| m.len() <= 64 * 1024) {
            if let Ok(text) = std::fs::read_to_string(&p) {
                out.push((kind, text));
            }
        }
    }
}

fn inputs() -> &'static [(Kind, String)] {
    static INPUTS: OnceLock<Vec<(Kind, String)>> = OnceLock::new();
    INPUTS.get_or_init(|| {
        let mut v = Vec::new();
        collect(&pddl::corpus::benchmarks_dir(), &mut v);
        collect(&pddl::corpus::oracle_dir().join("plans"), &mut v);
        if v.is_empty() {
            println!("corpus absent: mutating the embedded examples");
            v = EMBEDDED.iter().map(|(k, t)| (*k, t.to_string())).collect();
        }
        v
    })
}

#[derive(Clone, Debug)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, &'static str),
    Truncate(usize),
    FlipCase(usize, usize),
    Duplicate(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let junk = prop::sample::select(vec![
        "(",
        ")",
        "((",
        "))",
        " ",
        "?",
        ":",
        "-",
        "#t",
        "1e400",
        ".5",
        ";",
        "\n",
        "é",
        "\"",
        "(at 5",
        "(and",
        "(:action",
        "(either",
        "?duration",
        "[",
        "]",
        ":",
    ]);
    prop_oneof![
        (any::<usize>(), 1usize..16).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), junk).prop_map(|(a, s)| Edit::Insert(a, s)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 1usize..64).prop_map(|(a, n)| Edit::FlipCase(a, n)),
        (any::<usize>(), 1usize..64).prop_map(|(a, n)| Edit::Duplicate(a, n)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        let len = b.len().max(1);
        match *e {
            Edit::Delete(a, n) => {
                let a = a % len;
                let end = (a + n).min(b.len());
                if a < end {
                    b.drain(a..end);
                }
            }
            Edit::Insert(a, s) => {
                let a = (a % len).min(b.len());
                b.splice(a..a, s.bytes());
            }
            Edit::Truncate(a) => b.truncate(a % len),
            Edit::FlipCase(a, n) => {
                let a = a % len;
                for c in b.iter_mut().skip(a).take(n) {
                    if c.is_ascii_lowercase() {
                        c.make_ascii_uppercase();
                    } else {
                        c.make_ascii_lowercase();
                    }
                }
            }
            Edit::Duplicate(a, n) => {
                let a = (a % len).min(b.len());
                let end = (a + n).min(b.len());
                let piece = b[a..end].to_vec();
                b.splice(end..end, piece);
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

fn check(kind: Kind, text: &str) {
    let f = FileId(0);
    match kind {
        Kind::Domain => {
            if let Ok(d) = parse_domain(text, f) {
                let s = domain_to_string(&d);
                assert!(
                    parse_domain(&s, f).is_ok(),
                    "printed domain does not reparse:\n{s}"
                );
            }
        }
        Kind::Problem => {
            if let Ok(p) = parse_problem(text, f) {
                let s = problem_to_string(&p);
                assert!(
                    parse_problem(&s, f).is_ok(),
                    "printed problem does not reparse:\n{s}"
                );
            }
        }
        Kind::Plans => {
            if let Ok(ps) = parse_plans(text, f) {
                for p in ps {
                    let s = plan_to_string(&p);
                    assert!(
                        parse_plans(&s, f).is_ok(),
                        "printed plan does not reparse:\n{s}"
                    );
                }
            }
        }
    }
    // Each input is also tried as the other two kinds: none may panic.
    let _ = parse_domain(text, f);
    let _ = parse_problem(text, f);
    let _ = parse_plans(text, f);
}

proptest! {
    #![proptest_config(Config {
        cases: 256,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x071a_2026),
        ..Config::default()
    })]

    #[test]
    fn mutated_corpus_files_never_panic(pick in any::<usize>(), edits in prop::collection::vec(edit(), 1..8)) {
        let all = inputs();
        let (kind, text) = &all[pick % all.len()];
        let mutated = apply(text, &edits);
        check(*kind, &mutated);
    }
}

#[test]
fn embedded_examples_parse() {
    for (kind, text) in EMBEDDED {
        let ok = match kind {
            Kind::Domain => parse_domain(text, FileId(0)).is_ok(),
            Kind::Problem => parse_problem(text, FileId(0)).is_ok(),
            Kind::Plans => parse_plans(text, FileId(0)).is_ok(),
        };
        assert!(ok, "{kind:?} example does not parse");
    }
}
