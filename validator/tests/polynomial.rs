//! Polynomial continuous change: rates that read continuously changing
//! fluents (quadratic, cubic change), invariants checked exactly over each
//! interval (root isolation), the onset of a violation, what is refused,
//! and agreement with VAL's recorded verdicts on hand-written plans for the
//! non-linear corpus sets (`tests/data/continuous/*.plan`).

use pddl::FileId;
use std::path::{Path, PathBuf};
use validator::{validate_plan, Failure, FailureKind, Options, PlanReport, ValidateError};

fn run(domain: &str, problem: &str, plan: &str) -> Result<PlanReport, ValidateError> {
    let d = pddl::parse::parse_domain(domain, FileId(0)).expect("domain parses");
    let p = pddl::parse::parse_problem(problem, FileId(1)).expect("problem parses");
    let plans = pddl::parse::parse_plans(plan, FileId(2)).expect("plan parses");
    validate_plan(&d, &p, &plans[0], &Options::default())
}

fn check(domain: &str, problem: &str, plan: &str) -> PlanReport {
    run(domain, problem, plan).expect("the validator judges this plan")
}

/// The time after which an invariant first fails, from the failure's details.
fn onset(f: &Failure) -> Option<f64> {
    f.details.iter().find_map(|d| {
        let rest = d.split("first fails just after ").nth(1)?;
        rest.split_whitespace().next()?.parse().ok()
    })
}

/// A vehicle coasting: its velocity grows linearly, so its position is
/// quadratic: x(τ) = x0 - 10τ + 2τ².
const COAST: &str = "(define (domain coast)
  (:requirements :fluents :durative-actions)
  (:functions (x) (v))
  (:durative-action coast :parameters ()
    :duration (= ?duration 5)
    :condition (over all (>= (x) 0))
    :effect (and (increase (v) (* #t 4)) (increase (x) (* #t (v))))))";

fn coast_problem(x0: f64) -> String {
    format!(
        "(define (problem c) (:domain coast) (:init (= (x) {x0}) (= (v) -10)) (:goal (>= (x) 0)))"
    )
}

#[test]
fn an_invariant_broken_only_inside_the_interval_by_a_quadratic() {
    // x0 = 5: x is 5 at both ends, -7.5 at τ = 2.5; it first goes below 0
    // at (10 - √60) / 4 ≈ 0.564.
    let r = check(COAST, &coast_problem(5.0), "0: (coast) [5]\n");
    let f = r.failure.expect("invalid");
    assert_eq!(f.kind, FailureKind::Invariant);
    assert_eq!(f.steps, vec![1]);
    let from = onset(&f).expect("the onset is reported");
    assert!((from - (10.0 - 60f64.sqrt()) / 4.0).abs() < 1e-3, "{from}");
    // x0 = 13: the minimum is 0.5, so the plan is valid, and x ends at 13.
    let r = check(COAST, &coast_problem(13.0), "0: (coast) [5]\n");
    assert!(r.is_valid(), "{:?}", r.failure);
}

/// A tank drained at a rate that grows with time: the level is quadratic.
const DRAIN: &str = "(define (domain drain)
  (:requirements :fluents :durative-actions :duration-inequalities)
  (:predicates (done))
  (:functions (level) (rate) (drained))
  (:durative-action drain :parameters ()
    :duration (<= ?duration 100)
    :condition (over all (>= (level) 0))
    :effect (and (at start (assign (rate) 0)) (increase (rate) (* #t 0.04))
                 (decrease (level) (* #t (rate))) (increase (drained) (* #t (rate)))
                 (at end (done)))))";

const DRAIN_P: &str = "(define (problem d) (:domain drain)
  (:init (= (level) 100.1) (= (rate) 0) (= (drained) 0))
  (:goal (done)) (:metric maximize (drained)))";

#[test]
fn a_tank_draining_quadratically() {
    // level(τ) = 100.1 - 0.02τ²: empty at √5005 ≈ 70.746 (VAL: "satisfied on [0, 70.746]").
    let r = check(DRAIN, DRAIN_P, "0: (drain) [70.7]\n");
    assert!(r.is_valid(), "{:?}", r.failure);
    let v = r.value.expect("metric");
    assert!((v - 0.02 * 70.7 * 70.7).abs() < 1e-6, "{v}");
    let r = check(DRAIN, DRAIN_P, "0: (drain) [71]\n");
    let f = r.failure.expect("invalid");
    assert_eq!(f.kind, FailureKind::Invariant);
    assert_eq!(f.time, Some(71.0));
    assert!((onset(&f).expect("onset") - 5005f64.sqrt()).abs() < 1e-3);
}

/// Products of continuously changing fluents: c' = a·b with a, b linear is
/// cubic change.
const CUBIC: &str = "(define (domain cubic)
  (:requirements :fluents :durative-actions)
  (:functions (a) (b) (c))
  (:durative-action grow :parameters ()
    :duration (= ?duration 3)
    :condition (over all (<= (c) 20))
    :effect (and (increase (a) (* #t 1)) (increase (b) (* #t 2))
                 (increase (c) (* #t (* (a) (b)))))))";

#[test]
fn products_of_changing_fluents_are_cubic() {
    let p = "(define (problem c) (:domain cubic) (:init (= (a) 0) (= (b) 0) (= (c) 0))
      (:goal (>= (c) 0)) (:metric maximize (c)))";
    // c(τ) = ∫ 2s² = 2τ³/3: 18 at τ = 3.
    let r = check(CUBIC, p, "0: (grow) [3]\n");
    assert!(r.is_valid(), "{:?}", r.failure);
    assert!((r.value.expect("metric") - 18.0).abs() < 1e-9);
    // From c = 5, c reaches 20 at τ = (22.5)^(1/3) ≈ 2.823 < 3.
    let p = p.replace("(= (c) 0)", "(= (c) 5)");
    let f = check(CUBIC, &p, "0: (grow) [3]\n")
        .failure
        .expect("invalid");
    assert_eq!(f.kind, FailureKind::Invariant);
    assert!((onset(&f).expect("onset") - 22.5f64.cbrt()).abs() < 1e-3);
}

#[test]
fn exponential_change_is_refused_by_name() {
    let d = "(define (domain e) (:requirements :fluents :durative-actions)
      (:functions (x))
      (:durative-action grow :parameters () :duration (= ?duration 1)
        :condition (over all (>= (x) 0))
        :effect (increase (x) (* #t (x)))))";
    let p = "(define (problem e) (:domain e) (:init (= (x) 1)) (:goal (>= (x) 0)))";
    match run(d, p, "0: (grow) [1]\n") {
        Err(ValidateError::Unsupported { feature }) => {
            assert!(feature.contains("exponential"), "{feature}");
            assert!(feature.contains("(x)"), "{feature}");
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn rational_change_is_refused_by_name() {
    let d = "(define (domain q) (:requirements :fluents :durative-actions)
      (:functions (x) (y))
      (:durative-action go :parameters () :duration (= ?duration 1)
        :effect (and (increase (y) (* #t 1)) (increase (x) (* #t (/ 1 (y)))))))";
    let p = "(define (problem q) (:domain q) (:init (= (x) 1) (= (y) 1)) (:goal (>= (x) 0)))";
    match run(d, p, "0: (go) [1]\n") {
        Err(ValidateError::Unsupported { feature }) => {
            assert!(feature.contains("rational"), "{feature}")
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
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

fn judge(corpus: &Path, file: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(file).map_err(|e| e.to_string())?;
    let want = header(&text, "VAL:").ok_or("no VAL verdict")?;
    let read = |key: &str| -> Result<String, String> {
        let rel = header(&text, key).ok_or(format!("no {key}"))?;
        std::fs::read_to_string(corpus.join(&rel)).map_err(|e| format!("{rel}: {e}"))
    };
    let r = run(&read("domain:")?, &read("problem:")?, &text).map_err(|e| e.to_string())?;
    let mut words = want.split_whitespace();
    match (words.next(), &r.failure) {
        (Some("valid"), None) => Ok(()),
        (Some("invalid"), Some(f)) => {
            // VAL reports a broken duration constraint as an unsatisfied
            // precondition of the start.
            let kinds: &[FailureKind] = match words.next() {
                Some("invariant") => &[FailureKind::Invariant],
                Some("precondition") => &[FailureKind::Precondition, FailureKind::Duration],
                other => return Err(format!("unknown kind {other:?}")),
            };
            let _ = words.next(); // "step"
            let step: usize = words.next().and_then(|s| s.parse().ok()).ok_or("step")?;
            if !kinds.contains(&f.kind) || f.steps != vec![step] {
                return Err(format!(
                    "VAL: {want}; tplan: {:?} at steps {:?}",
                    f.kind, f.steps
                ));
            }
            if let (Some("from"), Some(t)) = (words.next(), words.next()) {
                let t: f64 = t.parse().map_err(|_| "onset")?;
                let got = onset(f).ok_or(format!("no onset in {:?}", f.details))?;
                if (got - t).abs() > 1e-3 {
                    return Err(format!("VAL: violated after {t}; tplan: after {got}"));
                }
            }
            Ok(())
        }
        _ => Err(format!("VAL: {want}; tplan: {:?}", r.failure)),
    }
}

#[test]
fn non_linear_corpus_plans_agree_with_val() {
    let corpus = pddl::corpus::benchmarks_dir();
    if !corpus.join("other-continuous").is_dir() {
        println!("skipped: no benchmark corpus at {}", corpus.display());
        return;
    }
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/continuous"
    ));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("data folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "plan"))
        .collect();
    files.sort();
    assert!(files.len() >= 10);
    let wrong: Vec<String> = files
        .iter()
        .filter_map(|f| {
            judge(&corpus, f)
                .err()
                .map(|e| format!("{}: {e}", f.display()))
        })
        .collect();
    assert!(
        wrong.is_empty(),
        "disagreements with VAL:\n{}",
        wrong.join("\n")
    );
}
