//! Times validation of the non-linear corpus plans of
//! `validator/tests/data/continuous` (polynomial change) and of a PDDL+
//! plan (a bouncing ball):
//! `cargo run --release -p validator --example continuous_timing`.
//! Needs the benchmark corpus (`../shared/benchmarks`).

use pddl::FileId;
use std::time::Instant;
use validator::{validate_plan, Options};

const BALL: &str = "(define (domain ball)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:predicates (held) (dropped))
  (:functions (height) (velocity) (bounces))
  (:action drop :parameters () :precondition (held) :effect (and (not (held)) (dropped)))
  (:action look :parameters () :precondition (dropped) :effect (and))
  (:process fall :parameters ()
    :precondition (dropped)
    :effect (and (increase (velocity) (* #t 9.8)) (decrease (height) (* #t (velocity)))))
  (:event bounce :parameters ()
    :precondition (and (dropped) (<= (height) 0) (> (velocity) 0))
    :effect (and (assign (velocity) (* -0.9 (velocity))) (increase (bounces) 1))))";

fn time_it(label: &str, d: &str, p: &str, plan: &str, reps: u32) {
    let domain = pddl::parse::parse_domain(d, FileId(0)).expect("domain");
    let problem = pddl::parse::parse_problem(p, FileId(1)).expect("problem");
    let plan = pddl::parse::parse_plans(plan, FileId(2)).expect("plan");
    let t0 = Instant::now();
    let mut verdict = String::new();
    for _ in 0..reps {
        let r = validate_plan(&domain, &problem, &plan[0], &Options::default()).expect("judged");
        verdict = if r.is_valid() {
            "valid".into()
        } else {
            "invalid".into()
        };
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / f64::from(reps);
    println!("{label:<40} {us:>10.1} µs  {verdict}");
}

fn header(text: &str, key: &str) -> Option<String> {
    text.lines().take(5).find_map(|l| {
        l.trim()
            .strip_prefix(';')?
            .trim()
            .strip_prefix(key)
            .map(|s| s.trim().to_string())
    })
}

fn main() {
    let corpus = pddl::corpus::benchmarks_dir();
    let dir = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/continuous"
    ));
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("data folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "plan"))
        .collect();
    files.sort();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("plan");
        let read = |k: &str| {
            std::fs::read_to_string(corpus.join(header(&text, k).expect("header")))
                .expect("corpus file")
        };
        let name = f
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("?")
            .to_string();
        time_it(&name, &read("domain:"), &read("problem:"), &text, 200);
    }
    // The ball dropped from 10 m bounces 10 times in 20 s (each bounce
    // keeps 0.9 of the speed); `look` steps every second make 20 more
    // happenings.
    let p = "(define (problem b) (:domain ball)
      (:init (held) (= (height) 10) (= (velocity) 0) (= (bounces) 0))
      (:goal (>= (bounces) 5)))";
    let mut plan = String::from("0.5: (drop)\n");
    for k in 1..=20 {
        plan.push_str(&format!("{k}.0: (look)\n"));
    }
    time_it("ball: 20 s of bounces, 21 steps", BALL, p, &plan, 20);
}
