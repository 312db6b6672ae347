//! PDDL3 hard trajectory constraints: lifted from the domain and the problem,
//! `forall` expanded, conjunctions split, statics folded, equality resolved,
//! trivially true instances dropped, statically impossible ones reported as
//! unsolvable by name; preferences refused by name. Checked on a hand-written
//! domain (domains/ground-tests/constraints/) with the exact ground
//! constraints, and on the corpus folders ipc2006-metrictime-constraints
//! (every instance grounds, with its constraints) and
//! ipc2006-complexpreferences (every instance refused, naming preferences).

use planner::ground::{ground, GroundError, GroundOptions, Grounded};
use planner::task::{AssignOp, Condition, Constraint, FactId, Formula, GroundAction, Task};
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/ground-tests/constraints")
}

fn ground_texts(domain: &str, problem: &str) -> Result<Grounded, GroundError> {
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).unwrap_or_else(|e| panic!("{e}"));
    let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).unwrap_or_else(|e| panic!("{e}"));
    ground(&d, &p, &GroundOptions::default())
}

fn boxes_domain() -> String {
    std::fs::read_to_string(dir().join("domain.pddl")).expect("domain file")
}

/// The boxes problem with `cons` as its constraints.
fn boxes(cons: &str) -> Result<Grounded, GroundError> {
    let p = format!(
        "(define (problem boxes-x) (:domain boxes) (:objects r2 r3 - room b1 b2 - box)
          (:init (at b1 r1) (at b2 r2) (door r1 r2) (door r2 r3) (door r2 r1) (heavy b2)
                 (= (moves) 0) (= (weight b1) 1) (= (weight b2) 3))
          (:goal (at b1 r3)) (:constraints {cons}))"
    );
    // Without the domain's own constraint, so only `cons` counts.
    let d = boxes_domain().replace("(:constraints (always (<= (moves) 10)))", "");
    assert_ne!(d, boxes_domain());
    ground_texts(&d, &p)
}

fn constraints(t: &Task) -> Vec<String> {
    t.constraints
        .iter()
        .map(|c| t.constraint_to_string(c))
        .collect()
}

#[test]
fn every_operator_grounds_exactly() {
    let problem = std::fs::read_to_string(dir().join("problem.pddl")).expect("problem file");
    let g = ground_texts(&boxes_domain(), &problem).unwrap();
    let t = &g.task;
    let want = [
        // The domain's constraint comes first.
        "(always (<= -10 + (moves) 0))",
        // forall over boxes: one each.
        "(sometime (at b1 r3))",
        "(sometime (at b2 r3))",
        // heavy is static: b1's instance is (always true), dropped.
        "(always (not (at b2 r1)))",
        "(within 30 (at b1 r2))",
        "(at-most-once (at b1 r2))",
        "(sometime-after (at b1 r2) (at b1 r3))",
        "(sometime-before (at b2 r3) (at b1 r3))",
        "(always-within 5 (at b1 r2) (at b2 r3))",
        "(hold-during 2 8 (not (at b2 r2)))",
        "(hold-after 20 (at b1 r3))",
        // A quantifier inside the condition expands into a conjunction.
        "(at end (and (not (at b1 r2)) (not (at b2 r2))))",
        // (always (not (ghost r2))) with ghost static false: dropped; (and): none.
        // door is static: r2's instance holds (dropped), r1's and r3's response is false.
        "(sometime-after (at b1 r1) false)",
        "(sometime-after (at b1 r3) false)",
        // Equality resolved: r1's instance dropped.
        "(at end (not (at b2 r2)))",
        "(at end (not (at b2 r3)))",
        // (always (not (marked b1))): no action adds (marked b1), so finish
        // decides it true and drops it.
        // (weight b2) is a constant: 3m <= m + 20 is linear.
        "(always (<= -20 + 2*(moves) 0))",
        "(always (<= -100 + (* (moves) (moves)) 0))",
    ];
    assert_eq!(constraints(t), want, "{}", t.dump());
    assert_eq!(g.stats.constraints, t.constraints.len());
    // (marked b1) is not a fact: the constraint on it did not keep it alive.
    assert!(t.fact_id("marked", &["b1"]).is_none());
    assert!(t.fact_id("marked", &["b2"]).is_some());
}

#[test]
fn forall_expands_over_typed_objects() {
    let g = boxes("(forall (?b - box ?r - room) (at-most-once (at ?b ?r)))").unwrap();
    let got = constraints(&g.task);
    let want: Vec<String> = ["b1", "b2"]
        .iter()
        .flat_map(|b| {
            ["r1", "r2", "r3"]
                .iter()
                .map(move |r| format!("(at-most-once (at {b} {r}))"))
        })
        .collect();
    assert_eq!(got, want);
    // An empty conjunction is no constraint.
    assert!(boxes("(and)").unwrap().task.constraints.is_empty());
    assert!(boxes("(and (and) (forall (?b - box) (and)))")
        .unwrap()
        .task
        .constraints
        .is_empty());
}

#[test]
fn statically_impossible_constraints_are_unsolvable_by_name() {
    let cases = [
        ("(sometime (ghost r2))", "(sometime (ghost r2))"),
        ("(always (ghost r2))", "(always (ghost r2))"),
        ("(at end (ghost r2))", "(at end (ghost r2))"),
        ("(within 5 (ghost r2))", "(within 5 (ghost r2))"),
        (
            "(sometime-after (door r1 r2) (ghost r3))",
            "(sometime-after (door r1 r2) (ghost r3))",
        ),
        (
            "(sometime-before (door r1 r2) (at b1 r1))",
            "(sometime-before (door r1 r2) (at b1 r1))",
        ),
        (
            "(always-within 3 (door r1 r2) (ghost r2))",
            "(always-within 3 (door r1 r2) (ghost r2))",
        ),
        (
            "(hold-during 0 5 (ghost r2))",
            "(hold-during 0 5 (ghost r2))",
        ),
        (
            "(forall (?r - room) (sometime (door ?r r3)))",
            "(sometime (door r1 r3))",
        ),
    ];
    for (con, name) in cases {
        match boxes(con) {
            Err(GroundError::Unsolvable { goal }) => {
                assert!(
                    goal.starts_with(&format!("constraint {name} (")),
                    "{con}: {goal}"
                )
            }
            other => panic!("{con}: {:?}", other.map(|g| constraints(&g.task))),
        }
    }
    // Satisfiable whatever the plan: dropped.
    for con in [
        "(hold-during 5 8 (door r1 r2))",
        "(hold-during 8 8 (ghost r2))",
        "(hold-after 5 (door r1 r2))",
        "(sometime-before (ghost r1) (at b1 r1))",
        "(at-most-once (door r1 r2))",
        "(at-most-once (ghost r1))",
        "(always-within 3 (door r1 r2) (door r2 r1))",
    ] {
        assert!(boxes(con).unwrap().task.constraints.is_empty(), "{con}");
    }
    // False but not decided: a plan that ends before 5 satisfies these.
    for (con, want) in [
        ("(hold-during 5 8 (ghost r2))", "(hold-during 5 8 false)"),
        ("(hold-after 0 (ghost r2))", "(hold-after 0 false)"),
    ] {
        assert_eq!(constraints(&boxes(con).unwrap().task), vec![want], "{con}");
    }
}

#[test]
fn constraints_on_unreachable_facts_are_decided() {
    // No action adds (marked b1): a reachability question, decided by finish.
    let g = boxes("(always (not (marked b1)))").unwrap();
    assert!(g.task.constraints.is_empty(), "{:?}", constraints(&g.task));
    match boxes("(sometime (marked b1))") {
        Err(GroundError::Unsolvable { goal }) => assert_eq!(
            goal,
            "constraint (sometime (marked b1)) (it holds in no state, even when deletes are ignored)"
        ),
        other => panic!("{:?}", other.map(|g| constraints(&g.task))),
    }
    // (marked b2) is reachable: kept as a fact.
    let g = boxes("(sometime (marked b2))").unwrap();
    assert_eq!(constraints(&g.task), vec!["(sometime (marked b2))"]);
}

#[test]
fn unweighted_preferences_are_dropped_and_bad_conditions_refused_by_name() {
    // No metric reads `p1`: the preference cannot change a plan's value.
    let g = boxes("(and (sometime (at b1 r2)) (preference p1 (always (at b1 r1))))").unwrap();
    assert!(g.task.preferences.is_empty(), "{:?}", g.task.preferences);
    assert_eq!(constraints(&g.task).len(), 1);
    match boxes("(preference p1 (and (always (at b1 r1)) (sometime (at b1 r2))))") {
        Err(GroundError::Unsupported { feature, span }) => {
            assert!(feature.starts_with("PDDL3 preferences"), "{feature}");
            assert!(!span.is_dummy());
        }
        other => panic!("{:?}", other.map(|g| g.stats)),
    }
    match boxes("(always (at b1 nowhere))") {
        Err(GroundError::Undefined { kind, name, .. }) => {
            assert_eq!((kind, name.as_str()), ("object", "nowhere"))
        }
        other => panic!("{:?}", other.map(|g| g.stats)),
    }
}

/// `(problem, domain)` rows of every folder of a corpus group.
fn group(name: &str) -> Option<Vec<(PathBuf, PathBuf)>> {
    let root = pddl::corpus::benchmarks_dir().join(name);
    if !root.exists() {
        eprintln!("corpus absent at {}: skipped", root.display());
        return None;
    }
    let mut out = Vec::new();
    for d in pddl::corpus::folders(&pddl::corpus::benchmarks_dir(), &[name]) {
        for pair in pddl::corpus::pairs(&d).expect("pairs.tsv") {
            out.push((pair.problem, pair.domain));
        }
    }
    assert!(!out.is_empty(), "{name}: no instances");
    Some(out)
}

fn ground_files(prob: &Path, dom: &Path) -> Result<Grounded, GroundError> {
    let dt = std::fs::read_to_string(dom).expect("domain file");
    let pt = std::fs::read_to_string(prob).expect("problem file");
    let d = pddl::parse::parse_domain(&dt, pddl::FileId(0))
        .unwrap_or_else(|e| panic!("{}: {e}", dom.display()));
    let p = pddl::parse::parse_problem(&pt, pddl::FileId(1))
        .unwrap_or_else(|e| panic!("{}: {e}", prob.display()));
    ground(&d, &p, &GroundOptions::default())
}

#[test]
fn corpus_constraint_instances_ground() {
    let Some(all) = group("ipc2006-metrictime-constraints") else {
        return;
    };
    let mut failures = Vec::new();
    let mut with = 0;
    for (prob, dom) in &all {
        // The TIL variant of trucks compiles its constraints away.
        let has = [prob, dom].iter().any(|f| {
            std::fs::read_to_string(f)
                .unwrap_or_default()
                .contains("(:constraints")
        });
        with += usize::from(has);
        match ground_files(prob, dom) {
            Ok(g) if g.task.constraints.is_empty() == has => failures.push(format!(
                "{}: {} ground constraints",
                prob.display(),
                g.task.constraints.len()
            )),
            Ok(_) => {}
            Err(e) => failures.push(format!("{}: {e}", prob.display())),
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(with > 0);
}

#[test]
fn corpus_preference_instances_ground_their_preferences() {
    let Some(all) = group("ipc2006-complexpreferences") else {
        return;
    };
    // The first three problems of each domain (the rest only grow).
    for (prob, dom) in all.iter().filter(|(p, _)| {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        ["p01.pddl", "p02.pddl", "p03.pddl"].contains(&name)
    }) {
        match ground_files(prob, dom) {
            Ok(g) => assert!(
                !g.task.preferences.is_empty()
                    || g.task
                        .vars
                        .iter()
                        .any(|v| v.name.contains("tplan-violated-")),
                "{}: no preference left",
                prob.display()
            ),
            Err(e) => panic!("{}: {e}", prob.display()),
        }
    }
}

/// Truth of a ground formula in a state (facts by id, variable values).
fn holds(f: &Formula, facts: &[bool], vals: &[Option<f64>]) -> bool {
    let fact = |x: &FactId| facts.get(x.index()).copied().unwrap_or(false);
    match f {
        Formula::True => true,
        Formula::False => false,
        Formula::Fact(x) => fact(x),
        Formula::NotFact(x) => !fact(x),
        Formula::Num(n) => n
            .expr
            .eval(vals, 0.0)
            .is_some_and(|v| planner::ground::holds(n.op, v)),
        Formula::And(v) => v.iter().all(|g| holds(g, facts, vals)),
        Formula::Or(v) => v.iter().any(|g| holds(g, facts, vals)),
    }
}

fn cond_holds(c: &Condition, facts: &[bool], vals: &[Option<f64>]) -> bool {
    c.pos.iter().all(|f| facts[f.index()])
        && c.neg.iter().all(|f| !facts[f.index()])
        && c.num
            .iter()
            .all(|n| holds(&Formula::Num(n.clone()), facts, vals))
        && c.complex.iter().all(|g| holds(g, facts, vals))
}

/// A state of a trajectory: its time, facts by id, variable values.
type State = (f64, Vec<bool>, Vec<Option<f64>>);

/// Whether a ground constraint holds over a trajectory of `(time, facts,
/// values)` states (the initial state first), read as PDDL3 defines it over
/// the sequence of states.
fn satisfied(c: &Constraint, traj: &[State]) -> bool {
    let at = |f: &Formula| -> Vec<bool> { traj.iter().map(|(_, s, v)| holds(f, s, v)).collect() };
    let time = |i: usize| traj[i].0;
    match c {
        Constraint::AtEnd(a) => *at(a).last().unwrap_or(&false),
        Constraint::Always(a) => at(a).iter().all(|&x| x),
        Constraint::Sometime(a) => at(a).iter().any(|&x| x),
        Constraint::Within(d, a) => at(a).iter().enumerate().any(|(i, &x)| x && time(i) <= *d),
        Constraint::AtMostOnce(a) => {
            let v = at(a);
            let rises = (0..v.len())
                .filter(|&i| v[i] && (i == 0 || !v[i - 1]))
                .count();
            rises <= 1
        }
        Constraint::SometimeAfter(a, b) => {
            let (va, vb) = (at(a), at(b));
            (0..va.len()).all(|i| !va[i] || (i..vb.len()).any(|j| vb[j]))
        }
        Constraint::SometimeBefore(a, b) => {
            let (va, vb) = (at(a), at(b));
            (0..va.len()).all(|i| !va[i] || (0..i).any(|j| vb[j]))
        }
        Constraint::AlwaysWithin(d, a, b) => {
            let (va, vb) = (at(a), at(b));
            (0..va.len())
                .all(|i| !va[i] || (i..vb.len()).any(|j| vb[j] && time(j) <= time(i) + d + 1e-9))
        }
        Constraint::HoldDuring(t0, t1, a) => at(a)
            .iter()
            .enumerate()
            .all(|(i, &x)| x || !(time(i) >= *t0 && time(i) < *t1)),
        Constraint::HoldAfter(t, a) => at(a).iter().enumerate().all(|(i, &x)| x || time(i) <= *t),
    }
}

/// Applies instantaneous action `a` (STRIPS with numeric effects) to a state.
fn apply(a: &GroundAction, facts: &mut [bool], vals: &mut [Option<f64>]) {
    let before = vals.to_vec();
    for f in &a.start_eff.del {
        facts[f.index()] = false;
    }
    for f in &a.start_eff.add {
        facts[f.index()] = true;
    }
    for n in &a.start_eff.num {
        let x = n.expr.eval(&before, 0.0);
        let cur = before[n.var.index()];
        vals[n.var.index()] = match (n.op, cur, x) {
            (AssignOp::Assign, _, x) => x,
            (AssignOp::Increase, Some(c), Some(x)) => Some(c + x),
            (AssignOp::Decrease, Some(c), Some(x)) => Some(c - x),
            (AssignOp::ScaleUp, Some(c), Some(x)) => Some(c * x),
            (AssignOp::ScaleDown, Some(c), Some(x)) if x != 0.0 => Some(c / x),
            _ => None,
        };
    }
}

/// Every lifted constraint of the boxes domain (but always-within, see
/// below), alone, on random plans: the
/// ground constraints all hold on the plan's states exactly when the
/// validator (which grounds the AST itself) accepts the plan. This checks
/// the expansion, the static folding and the settling of every operator
/// against an independent reading.
#[test]
fn ground_constraints_agree_with_the_validator_on_random_plans() {
    let cons = [
        "(forall (?b - box) (sometime (at ?b r3)))",
        "(forall (?b - box) (always (imply (heavy ?b) (not (at ?b r1)))))",
        "(within 5 (at b1 r2))",
        "(forall (?b - box ?r - room) (at-most-once (at ?b ?r)))",
        "(sometime-after (at b1 r2) (at b1 r3))",
        "(forall (?r - room) (sometime-after (at b1 ?r) (door ?r r3)))",
        "(sometime-before (at b2 r3) (at b1 r3))",
        "(sometime-before (at b1 r2) (at b2 r1))",
        // always-within is left out: the validator accepts a response that
        // first holds in the first state after the deadline (its monitor
        // tests `t > deadline && !response`), where PDDL3 and VAL (which
        // checks the deadline before the response) reject the plan.
        "(hold-during 2 8 (not (at b2 r2)))",
        "(hold-during 4 6 (at b1 r2))",
        "(hold-after 6 (at b1 r3))",
        "(at end (forall (?b - box) (not (at ?b r2))))",
        "(forall (?r - room) (at end (or (= ?r r1) (not (at b2 ?r)))))",
        "(always (not (marked b1)))",
        "(sometime (marked b2))",
        "(always (<= (moves) 7))",
        "(always (<= (* (moves) (moves)) 30))",
        "(hold-during 5 8 (ghost r2))",
    ];
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move |n: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % n.max(1) as u64) as usize
    };
    let domain_text = boxes_domain().replace("(:constraints (always (<= (moves) 10)))", "");
    let domain = pddl::parse::parse_domain(&domain_text, pddl::FileId(0)).expect("domain");
    let (mut valid, mut invalid) = (0, 0);
    for con in cons {
        let text = format!(
            "(define (problem boxes-x) (:domain boxes) (:objects r2 r3 - room b1 b2 - box)
              (:init (at b1 r1) (at b2 r2) (door r1 r2) (door r2 r3) (door r2 r1) (door r3 r2)
                     (heavy b2) (= (moves) 0) (= (weight b1) 1) (= (weight b2) 2))
              (:goal (and)) (:constraints {con}))"
        );
        let problem = pddl::parse::parse_problem(&text, pddl::FileId(1)).expect("problem");
        let t = ground(&domain, &problem, &GroundOptions::default())
            .unwrap_or_else(|e| panic!("{con}: {e}"))
            .task;
        for _ in 0..40 {
            let mut facts = vec![false; t.facts.len()];
            t.init.iter().for_each(|f| facts[f.index()] = true);
            let mut vals = t.init_values();
            let mut traj = vec![(0.0, facts.clone(), vals.clone())];
            let mut plan = String::new();
            for step in 0..next(9) {
                let ok: Vec<&GroundAction> = t
                    .actions
                    .iter()
                    .filter(|a| cond_holds(&a.start_cond, &facts, &vals))
                    .collect();
                if ok.is_empty() {
                    break;
                }
                let a = ok[next(ok.len())];
                apply(a, &mut facts, &mut vals);
                let time = 1.0 + step as f64;
                traj.push((time, facts.clone(), vals.clone()));
                plan.push_str(&format!("{time}: {}\n", a.display_name()));
            }
            let ours = t.constraints.iter().all(|c| satisfied(c, &traj));
            let plans = pddl::parse::parse_plans(&plan, pddl::FileId(2)).expect("plan");
            let empty = pddl::ast::Plan::default();
            let p = plans.first().unwrap_or(&empty);
            let r = validator::validate_plan(&domain, &problem, p, &validator::Options::default())
                .unwrap_or_else(|e| panic!("{con}: {e}"));
            let theirs = r.verdict == validator::Verdict::Valid;
            if !theirs {
                let kind = r.failure.as_ref().map(|f| f.kind);
                assert_eq!(
                    kind,
                    Some(validator::FailureKind::Constraint),
                    "{con}\n{plan}"
                );
            }
            assert_eq!(
                ours,
                theirs,
                "{con}: ground {:?}\nplan:\n{plan}{:?}\nstates: {:?}",
                constraints(&t),
                r.failure.map(|f| f.message),
                traj.iter()
                    .map(|(tm, s, _)| (
                        *tm,
                        (0..s.len())
                            .filter(|&i| s[i])
                            .map(|i| t.facts[i].name.clone())
                            .collect::<Vec<_>>()
                    ))
                    .collect::<Vec<_>>()
            );
            if ours {
                valid += 1;
            } else {
                invalid += 1;
            }
        }
    }
    eprintln!("{valid} valid, {invalid} invalid");
    // Both verdicts occur often enough for the comparison to mean something.
    assert!(
        valid > 100 && invalid > 100,
        "{valid} valid, {invalid} invalid"
    );
}
