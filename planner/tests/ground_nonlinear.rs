//! Non-linear numeric expressions: the linear part stays a linear form, the
//! rest is an `Expr` remainder (`LinExpr::nonlinear`), constants still fold,
//! a constant zero divisor is undefined. Checked on a hand-written domain
//! (domains/ground-tests/nonlinear/) with exact remainders in every place a
//! task holds an expression, and on the corpus folder other-continuous,
//! where every instance must ground.

use planner::ground::{ground, GroundError, GroundOptions, Grounded};
use planner::task::{Expr, LinExpr};
use std::path::{Path, PathBuf};

fn domains() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/ground-tests")
}

fn parse_files(domain: &Path, problem: &Path) -> Result<Grounded, GroundError> {
    let dt = std::fs::read_to_string(domain).expect("domain file");
    let pt = std::fs::read_to_string(problem).expect("problem file");
    let d = pddl::parse::parse_domain(&dt, pddl::FileId(0))
        .unwrap_or_else(|e| panic!("{}: {e}", domain.display()));
    let p = pddl::parse::parse_problem(&pt, pddl::FileId(1))
        .unwrap_or_else(|e| panic!("{}: {e}", problem.display()));
    ground(&d, &p, &GroundOptions::default())
}

fn inline(domain: &str, problem: &str) -> Result<Grounded, GroundError> {
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).unwrap_or_else(|e| panic!("{e}"));
    let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).unwrap_or_else(|e| panic!("{e}"));
    ground(&d, &p, &GroundOptions::default())
}

fn remainder(e: &LinExpr) -> &Expr {
    e.nonlinear
        .as_deref()
        .unwrap_or_else(|| panic!("linear: {e:?}"))
}

fn near(a: Option<f64>, b: f64) -> bool {
    a.is_some_and(|a| (a - b).abs() < 1e-9)
}

#[test]
fn lander_keeps_remainders_everywhere() {
    let dir = domains().join("nonlinear");
    let g = parse_files(&dir.join("domain.pddl"), &dir.join("problem.pddl")).unwrap();
    let t = &g.task;
    assert!(t.has_nonlinear());
    assert_eq!(t.actions.len(), 2, "{}", t.dump());
    let s = |e: &LinExpr| t.expr_to_string(remainder(e));
    let init = t.init_values();
    let mass = t.var_id("mass", &["c1"]).unwrap();
    let height = t.var_id("height", &["c1"]).unwrap();

    let land = t.action_named("(land c1)").unwrap();
    // vel^2 - 2 height <= 0: -2*height linear, vel*vel the remainder.
    let pre = &land.start_cond.num[0];
    assert_eq!(pre.expr.terms, vec![(height, -2.0)]);
    assert_eq!(s(&pre.expr), "(* (vel c1) (vel c1))");
    assert!(near(pre.expr.eval(&init, 0.0), 9.0 - 200.0));
    // height := height - vel*vel/2: the constant divisor folds into the factor.
    let eff = &land.start_eff.num[0];
    assert_eq!(eff.var, height);
    assert_eq!(eff.expr.terms, vec![(height, 1.0)]);
    assert_eq!(s(&eff.expr), "(* -0.5 (* (vel c1) (vel c1)))");
    assert!(near(eff.expr.eval(&init, 0.0), 100.0 - 4.5));

    let burn = t.action_named("(burn c1)").unwrap();
    assert!(burn.duration.min.is_empty());
    let max = &burn.duration.max[0];
    assert!(max.terms.is_empty() && max.constant == 0.0);
    assert_eq!(s(max), "(/ (height c1) (* 0.1 (mass c1)))");
    assert!(near(max.eval(&init, 0.0), 100.0));
    assert_eq!(s(&burn.inv.num[0].expr), "(* (mass c1) (vel c1))");
    // (* ?duration (/ thrust isp)) folds to 25*?duration: linear.
    let dec = &burn.end_eff.num[0];
    assert_eq!(dec.var, mass);
    assert!(dec.expr.is_linear() && dec.expr.duration == 25.0);
    let burned = &burn.end_eff.num[1];
    assert_eq!(s(&burned.expr), "(* ?duration ?duration)");
    assert!(near(burned.expr.eval(&init, 3.0), 9.0));
    let rate = &burn.continuous[0].rate;
    assert_eq!(s(rate), "(/ 50 (mass c1))");
    assert!(near(rate.eval(&init, 0.0), 5.0));

    let m = t.metric.as_ref().unwrap();
    assert_eq!(m.total_time, 1.0);
    assert_eq!(s(&m.expr), "(* (burned) (mass c1))");
}

const D: &str = "(define (domain z) (:requirements :strips :fluents)
  (:predicates (p) (q)) (:functions (f) (g) (k))
  (:action a :parameters () :precondition (and (p) (>= (/ (f) DIV) 1))
     :effect (and (q) (increase (g) 1) (decrease (f) 1))))";

fn with_divisor(div: &str, k: &str) -> Result<Grounded, GroundError> {
    let p = format!(
        "(define (problem z) (:domain z) (:init (p) (= (f) 4) (= (g) 0) (= (k) {k})) (:goal (q)))"
    );
    inline(&D.replace("DIV", div), &p)
}

#[test]
fn division_by_a_constant_zero_is_undefined() {
    // A literal 0 and a static function that is 0 both make the condition
    // undefined, so the action never applies and the goal is unreachable.
    for div in ["0", "(- 2 2)", "(k)"] {
        match with_divisor(div, "0") {
            Err(GroundError::Unsolvable { goal }) => assert_eq!(goal, "(q)"),
            other => panic!("{div}: {:?}", other.map(|g| g.task.dump())),
        }
    }
    // A non-zero static divisor folds: f/2 >= 1 is linear.
    let t = with_divisor("(k)", "2").unwrap().task;
    let c = &t.actions[0].start_cond.num[0].expr;
    assert!(c.is_linear());
    assert_eq!(c.terms.len(), 1);
    assert_eq!(c.terms[0].1, 0.5);
    // A changing divisor stays a remainder, undefined where it is 0.
    let t = with_divisor("(g)", "0").unwrap().task;
    let c = &t.actions[0].start_cond.num[0].expr;
    assert_eq!(t.expr_to_string(remainder(c)), "(/ (f) (g))");
    assert_eq!(c.eval(&t.init_values(), 0.0), None);
}

/// Folders whose ground tasks keep a non-linear remainder, with how many of
/// their instances do (all of them); in every other folder of
/// other-continuous the expressions are linear once statics fold.
const NON_LINEAR: [(&str, usize); 2] = [
    ("icaps19-1d-powered-descent", 20),
    ("smtplan-generator-nonlinear", 8),
];

#[test]
fn other_continuous_grounds() {
    let root = pddl::corpus::benchmarks_dir().join("other-continuous");
    if !root.exists() {
        eprintln!("corpus absent at {}: skipped", root.display());
        return;
    }
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .expect("corpus folder")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("pairs.tsv").exists())
        .collect();
    dirs.sort();
    assert!(!dirs.is_empty());
    let mut failures = Vec::new();
    let mut nonlinear: Vec<(String, usize)> = Vec::new();
    for d in &dirs {
        let name = d
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut count = 0;
        for (prob, dom) in pairs(d) {
            match parse_files(&d.join(&dom), &d.join(&prob)) {
                Ok(g) => count += usize::from(g.task.has_nonlinear()),
                Err(e) => failures.push(format!("{name}/{prob}: {e}")),
            }
        }
        nonlinear.push((name, count));
    }
    assert!(failures.is_empty(), "{failures:#?}");
    for (folder, n) in &nonlinear {
        let want = NON_LINEAR
            .iter()
            .find(|(f, _)| f == folder)
            .map_or(0, |x| x.1);
        assert_eq!(*n, want, "{folder}: non-linear tasks; all: {nonlinear:?}");
    }
    for (folder, _) in NON_LINEAR {
        assert!(
            nonlinear.iter().any(|(f, _)| f == folder),
            "{folder} missing"
        );
    }
}

/// `(problem, domain)` rows of a folder's pairs.tsv (header skipped).
fn pairs(dir: &Path) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(dir.join("pairs.tsv")).expect("pairs.tsv");
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split('\t');
            Some((it.next()?.to_string(), it.next()?.to_string()))
        })
        .collect()
}
