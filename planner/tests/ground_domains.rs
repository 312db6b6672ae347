//! The grounder on small hand-written domains (domains/ground-tests/) with
//! exact expected counts, folded durations and kept variables.

use planner::ground::{ground, GroundError, GroundOptions, Grounded};
use planner::task::{LinExpr, Task};

fn dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains")
}

fn parse(domain: &str, problem: &str) -> (pddl::ast::Domain, pddl::ast::Problem) {
    let dt = std::fs::read_to_string(dir().join(domain)).expect("domain file");
    let pt = std::fs::read_to_string(dir().join(problem)).expect("problem file");
    let d =
        pddl::parse::parse_domain(&dt, pddl::FileId(0)).unwrap_or_else(|e| panic!("{domain}: {e}"));
    let p = pddl::parse::parse_problem(&pt, pddl::FileId(1))
        .unwrap_or_else(|e| panic!("{problem}: {e}"));
    (d, p)
}

fn run(domain: &str, problem: &str) -> Result<Grounded, GroundError> {
    let (d, p) = parse(domain, problem);
    ground(&d, &p, &GroundOptions::default())
}

fn action<'a>(t: &'a Task, name: &str) -> &'a planner::task::GroundAction {
    t.actions
        .iter()
        .find(|a| a.display_name() == name)
        .unwrap_or_else(|| panic!("no action {name}"))
}

fn constant(e: &LinExpr) -> f64 {
    assert!(e.is_constant(), "not constant: {e:?}");
    e.constant
}

#[test]
fn trucks_lite_counts_and_folding() {
    let g = run(
        "ground-tests/trucks-lite/domain.pddl",
        "ground-tests/trucks-lite/problem.pddl",
    )
    .unwrap();
    let t = &g.task;
    // at t1 {l1,l2,l3}, pat p1 {l1,l2,l3}, in p1 t1.
    assert_eq!(t.facts.len(), 7, "{}", t.dump());
    // 4 drives on reachable roads, load/unload at l1..l3.
    assert_eq!(t.actions.len(), 10, "{}", t.dump());
    assert_eq!(g.stats.objects, 8);
    // (fuel t1) and (fuel-used); (fuel t2) is read by no remaining action.
    assert_eq!(t.vars.len(), 2, "{}", t.dump());
    let drive = action(t, "(drive t1 l1 l2)");
    assert_eq!(constant(&drive.duration.min[0]), 20.0);
    assert_eq!(constant(&drive.duration.max[0]), 20.0);
    // Static road folded away; fuel condition kept as (fuel t1) - 10 >= 0.
    assert!(drive.inv.is_empty());
    let fuel = t.var_id("fuel", &["t1"]).unwrap();
    assert_eq!(drive.start_cond.num.len(), 1);
    assert_eq!(drive.start_cond.num[0].expr.terms, vec![(fuel, 1.0)]);
    assert_eq!(drive.start_cond.num[0].expr.constant, -10.0);
    // (* 0.5 ?duration) keeps its duration coefficient.
    assert_eq!(drive.end_eff.num[0].expr.duration, 0.5);
    let m = t.metric.as_ref().unwrap();
    assert_eq!(m.total_time, 2.0);
    assert_eq!(m.expr.terms.len(), 1);
    assert!(t.fact_id("at", &["t1", "l4"]).is_none());
    assert!(t.fact_id("AT", &["T1", "L2"]).is_some());
    assert_eq!(t.goal.pos, vec![t.fact_id("pat", &["p1", "l3"]).unwrap()]);
    assert_eq!(t.init.len(), 2);
}

#[test]
fn uav_like_folds_durations_and_keeps_rewards() {
    let g = run(
        "ground-tests/uav-like/domain.pddl",
        "ground-tests/uav-like/problem.pddl",
    )
    .unwrap();
    let t = &g.task;
    assert_eq!(t.actions.len(), 8, "{}", t.dump());
    assert_eq!(t.facts.len(), 7, "{}", t.dump());
    assert_eq!(t.vars.len(), 3, "{}", t.dump());
    assert_eq!(g.stats.timed_literals, 4);
    assert_eq!(g.stats.timed_fluents, 3);
    let times: Vec<f64> = t.timeline.iter().map(|e| e.time).collect();
    assert_eq!(times, vec![10.0, 50.0, 300.0, 400.0, 900.0]);
    let spiral = action(t, "(doSpiral s1s s1e p1)");
    assert_eq!(constant(&spiral.duration.min[0]), 100.0);
    let reward_of = t.var_id("rewardof", &["p1"]).unwrap();
    let reward = t.var_id("reward", &[]).unwrap();
    let inc = &spiral.end_eff.num[0];
    assert_eq!(inc.var, reward);
    assert_eq!(inc.expr.terms, vec![(reward_of, 1.0)]);
    assert_eq!(
        constant(&action(t, "(fly origin s1s)").duration.max[0]),
        12.0
    );
    assert!(t
        .actions
        .iter()
        .all(|a| a.duration.min.iter().all(LinExpr::is_constant)));
    assert_eq!(t.vars[reward_of.index()].init, Some(0.0));
}

#[test]
fn adl_lite_quantifiers_disjunctions_conditional_effects() {
    let g = run(
        "ground-tests/adl-lite/domain.pddl",
        "ground-tests/adl-lite/problem.pddl",
    )
    .unwrap();
    let t = &g.task;
    // move r1<->r2 (r2->r3 fails the implication, r3 is never reached);
    // pick: b1 (heavy) only with left at r1/r2, b2 with both grippers: 6;
    // drop: 3 reachable carry facts x 2 rooms; drop-all at r1 and r2.
    assert_eq!(t.actions.len(), 2 + 6 + 6 + 2, "{}", t.dump());
    // at-robby r1 r2, at b1/b2 r1/r2, free left/right, carry x3.
    assert_eq!(t.facts.len(), 11, "{}", t.dump());
    assert!(t.fact_id("carry", &["b1", "right"]).is_none());
    assert!(t.action_named("(move r2 r3)").is_none());
    let drop_all = action(t, "(drop-all r1)");
    // One conditional effect per reachable (carry ?b ?g).
    assert_eq!(drop_all.start_eff.conditional.len(), 3, "{}", t.dump());
    // The existential became a disjunction over the three reachable carry facts.
    assert_eq!(drop_all.start_cond.complex.len(), 1);
    assert_eq!(
        drop_all.start_cond.pos,
        vec![t.fact_id("at-robby", &["r1"]).unwrap()]
    );
    // The disjunction over static doors and the implication folded away.
    assert!(action(t, "(move r1 r2)").start_cond.complex.is_empty());
    assert_eq!(g.stats.conditional_effects, 6);
}

#[test]
fn derived_predicates_are_stratified_axioms() {
    let g = run(
        "ground-tests/derived/domain.pddl",
        "ground-tests/derived/problem.pddl",
    )
    .unwrap();
    let t = &g.task;
    assert_eq!(t.axiom_strata.len(), 2, "{}", t.dump());
    // reach: 3 from (at ?b), 2 along the static edges; unsafe: 3.
    assert_eq!(t.axiom_strata[0].len(), 5, "{}", t.dump());
    assert_eq!(t.axiom_strata[1].len(), 3, "{}", t.dump());
    let unsafe3 = t.fact_id("unsafe", &["n3"]).unwrap();
    assert!(t.facts[unsafe3.index()].derived);
    assert!(t.axiom_strata[1]
        .iter()
        .all(|a| t.facts[a.head.index()].name.starts_with("(unsafe")));
    // go: every (at ?a) x (reach ?b); block: 3.
    assert_eq!(t.actions.len(), 9 + 3, "{}", t.dump());
    assert_eq!(t.facts.len(), 15, "{}", t.dump());
}

#[test]
fn negative_cycles_through_derived_predicates_are_refused() {
    let err = run(
        "ground-tests/derived/unstratifiable.pddl",
        "ground-tests/derived/unstratifiable-problem.pddl",
    )
    .unwrap_err();
    match err {
        GroundError::Unstratifiable { preds } => {
            assert_eq!(preds, vec!["p".to_string(), "q".to_string()])
        }
        e => panic!("{e}"),
    }
}

#[test]
fn unreachable_goal_is_named() {
    let (d, mut p) = parse(
        "ground-tests/trucks-lite/domain.pddl",
        "ground-tests/trucks-lite/problem.pddl",
    );
    let text = "(define (problem x) (:domain trucks-lite) (:objects l1 l2 l3 l4 l5 - location p1 - package t1 t2 - truck) (:init (at t1 l1) (pat p1 l1) (road l1 l2) (road l4 l5) (= (distance l1 l2) 1) (= (fuel t1) 5) (= (fuel-used) 0)) (:goal (and (pat p1 l2) (pat p1 l5))))";
    p = pddl::parse::parse_problem(text, pddl::FileId(1)).unwrap_or(p);
    match ground(&d, &p, &GroundOptions::default()) {
        Err(GroundError::Unsolvable { goal }) => assert_eq!(goal, "(pat p1 l5)"),
        other => panic!("{:?}", other.map(|g| g.stats)),
    }
}

#[test]
fn goal_over_an_undeclared_predicate_is_unsolvable() {
    // IPC 2004 satellite p31 has `(senty_image ...)` in its goal; the checker
    // warns that such a goal never holds.
    let d = "(define (domain m) (:requirements :strips) (:predicates (p ?x) (q ?x))
      (:action s :parameters (?x) :precondition (p ?x) :effect (q ?x)))";
    let p = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (and (q a) (qq a b))))";
    match inline(d, p) {
        Err(GroundError::Unsolvable { goal }) => assert_eq!(
            goal,
            "(qq a b) (its predicate is not declared, so it never holds)"
        ),
        other => panic!("{:?}", other.map(|g| g.stats)),
    }
    // Negated or in a disjunction it does not decide the goal: read as false.
    let p = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (and (q a) (not (qq a)))))";
    assert_eq!(inline(d, p).unwrap().task.goal.pos.len(), 1);
    let p =
        "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (or (q a) (qq a))))";
    assert_eq!(inline(d, p).unwrap().task.goal.pos.len(), 1);
    // In a precondition it is still an error.
    let d2 = "(define (domain m) (:requirements :strips) (:predicates (p ?x) (q ?x))
      (:action s :parameters (?x) :precondition (pp ?x) :effect (q ?x)))";
    let p = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (q a)))";
    assert!(matches!(inline(d2, p), Err(GroundError::Undefined { .. })));
}

#[test]
fn satellite_p31_goal_typo_is_unsolvable() {
    let dir =
        pddl::corpus::benchmarks_dir().join("ipc2004-temporal/satellite-time-time-windows-strips");
    if !dir.exists() {
        eprintln!("corpus absent at {}: skipped", dir.display());
        return;
    }
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).expect("corpus file");
    let d = pddl::parse::parse_domain(&read("domain.pddl"), pddl::FileId(0)).expect("domain");
    let p = pddl::parse::parse_problem(&read("p31.pddl"), pddl::FileId(1)).expect("problem");
    match ground(&d, &p, &GroundOptions::default()) {
        Err(GroundError::Unsolvable { goal }) => assert_eq!(
            goal,
            "(senty_image Planet154 infrared1) (its predicate is not declared, so it never holds)"
        ),
        other => panic!("{:?}", other.map(|g| g.stats)),
    }
}

fn inline(domain: &str, problem: &str) -> Result<Grounded, GroundError> {
    let d = pddl::parse::parse_domain(domain, pddl::FileId(0)).unwrap_or_else(|e| panic!("{e}"));
    let p = pddl::parse::parse_problem(problem, pddl::FileId(1)).unwrap_or_else(|e| panic!("{e}"));
    ground(&d, &p, &GroundOptions::default())
}

const MINI_PROBLEM: &str =
    "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (q a)))";

fn unsupported(domain: &str, problem: &str) -> String {
    match inline(domain, problem) {
        Err(GroundError::Unsupported { feature, .. }) => feature,
        other => panic!("expected Unsupported, got {:?}", other.map(|g| g.stats)),
    }
}

#[test]
fn unsupported_features_are_named() {
    let mixed = "(define (domain m) (:requirements :durative-actions :conditional-effects)
      (:predicates (p ?x) (q ?x))
      (:durative-action d :parameters (?x) :duration (= ?duration 1)
        :condition (at start (p ?x))
        :effect (when (at start (p ?x)) (at end (q ?x)))))";
    assert!(unsupported(mixed, MINI_PROBLEM).contains("mixed-time conditional effect"));
    let timed_duration =
        "(define (domain m) (:requirements :durative-actions :duration-inequalities)
      (:predicates (p ?x) (q ?x))
      (:durative-action d :parameters (?x) :duration (at end (<= ?duration 3))
        :condition (at start (p ?x)) :effect (at end (q ?x))))";
    assert!(unsupported(timed_duration, MINI_PROBLEM).contains("duration constraint"));
    // Preferences ground (see tests/preferences.rs); the forms the rewrite
    // cannot express are refused by name.
    let simple =
        "(define (domain m) (:requirements :strips :preferences) (:predicates (p ?x) (q ?x))
      (:action s :parameters (?x) :precondition (p ?x) :effect (q ?x)))";
    let pref_goal = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (preference g1 (q a))) (:metric minimize (is-violated g1)))";
    let t = inline(simple, pref_goal).unwrap().task;
    assert_eq!(t.preferences.len(), 1);
    assert_eq!(
        (t.preferences[0].name.as_str(), t.preferences[0].weight),
        ("g1", 1.0)
    );
    let pref_or = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (or (q b) (preference g1 (q a)))) (:metric minimize (is-violated g1)))";
    assert!(unsupported(simple, pref_or).contains("under `or`"));
    let pref_constraint = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (q a)) (:constraints (and (always (p a)) (preference c1 (and (sometime (q b)) (sometime (q a)))))))";
    assert!(unsupported(simple, pref_constraint).starts_with("PDDL3 preferences"));
    let pref_metric = "(define (problem m) (:domain m) (:objects a b) (:init (p a)) (:goal (preference c1 (q a))) (:metric minimize (* (is-violated c1) (is-violated c1))))";
    assert!(unsupported(simple, pref_metric).contains("is-violated"));
}

#[test]
fn non_linear_metric_keeps_its_remainder() {
    let d = "(define (domain m) (:requirements :strips :fluents) (:predicates (p ?x) (q ?x)) (:functions (f) (g))
      (:action s :parameters (?x) :precondition (p ?x) :effect (and (q ?x) (increase (f) 1) (increase (g) 2))))";
    let p = "(define (problem m) (:domain m) (:objects a) (:init (p a) (= (f) 0) (= (g) 0)) (:goal (q a)) (:metric minimize (* (f) (g))))";
    let t = inline(d, p).unwrap().task;
    let m = t.metric.as_ref().unwrap();
    assert!(m.expr.terms.is_empty() && m.expr.constant == 0.0);
    assert_eq!(
        t.expr_to_string(m.expr.nonlinear.as_deref().unwrap()),
        "(* (f) (g))"
    );
    assert!(t.has_nonlinear());
    // total-time inside a product has no form the task can carry: refused.
    let p = "(define (problem m) (:domain m) (:objects a) (:init (p a) (= (f) 0) (= (g) 0)) (:goal (q a)) (:metric minimize (* (f) (total-time))))";
    match inline(d, p) {
        Err(GroundError::NonLinear { what, .. }) => assert!(what.contains("total-time"), "{what}"),
        other => panic!("{:?}", other.map(|g| g.stats)),
    }
}

#[test]
fn limits_stop_grounding() {
    let (d, p) = parse(
        "ground-tests/trucks-lite/domain.pddl",
        "ground-tests/trucks-lite/problem.pddl",
    );
    let past = GroundOptions {
        deadline: Some(std::time::Instant::now()),
        ..GroundOptions::default()
    };
    assert!(matches!(
        ground(&d, &p, &past),
        Err(GroundError::TimeLimit { .. })
    ));
    let small = GroundOptions {
        max_ground_actions: Some(3),
        ..GroundOptions::default()
    };
    assert!(matches!(
        ground(&d, &p, &small),
        Err(GroundError::TooLarge { .. })
    ));
}

#[test]
fn dump_is_deterministic_and_lists_everything() {
    let a = run(
        "ground-tests/uav-like/domain.pddl",
        "ground-tests/uav-like/problem.pddl",
    )
    .unwrap()
    .task
    .dump();
    let b = run(
        "ground-tests/uav-like/domain.pddl",
        "ground-tests/uav-like/problem.pddl",
    )
    .unwrap()
    .task
    .dump();
    assert_eq!(a, b);
    for needle in [
        "facts 7",
        "vars 3",
        "actions 8",
        "timeline 5",
        "(doSpiral s1s s1e p1)",
        "metric maximize",
    ] {
        assert!(a.contains(needle), "missing {needle} in\n{a}");
    }
}

#[test]
fn uav_example_folds_durations_and_keeps_rewards() {
    let g = run("uav/domain.pddl", "uav/problem.pddl").unwrap();
    let t = &g.task;
    assert!(!t.actions.is_empty());
    // Every duration (distance or timeFor) is a number per ground action.
    for a in &t.actions {
        assert!(a.durative);
        assert!(!a.duration.min.is_empty(), "{}", a.display_name());
        assert!(a
            .duration
            .min
            .iter()
            .chain(&a.duration.max)
            .all(LinExpr::is_constant));
    }
    // timeFor and distance are folded; rewardOf (set by TIFs) stays a variable.
    assert!(t
        .vars
        .iter()
        .all(|v| !v.name.starts_with("(timeFor") && !v.name.starts_with("(distance")));
    let reward = t.var_id("reward", &[]).expect("(reward) is a variable");
    let patterns: Vec<_> = t
        .actions
        .iter()
        .filter(|a| a.schema.as_str() != "fly")
        .collect();
    assert!(!patterns.is_empty());
    for a in patterns {
        let inc = &a.end_eff.num[0];
        assert_eq!(inc.var, reward);
        let (v, c) = inc.expr.terms[0];
        assert_eq!(c, 1.0);
        assert!(
            t.vars[v.index()].name.starts_with("(rewardOf"),
            "{}",
            t.vars[v.index()].name
        );
    }
    assert!(g.stats.timed_fluents > 0 && g.stats.timed_literals > 0);
}

/// Actions with the same constant duration share one bound block (the
/// memory of the largest corpus tasks), `min` and `max` of an equality
/// share one, and changing a cloned task's bound leaves the original alone.
#[test]
fn constant_durations_are_shared_and_clones_stay_independent() {
    let g = run(
        "ground-tests/trucks-lite/domain.pddl",
        "ground-tests/trucks-lite/problem.pddl",
    )
    .unwrap();
    let t = &g.task;
    let unit: Vec<_> = t
        .actions
        .iter()
        .filter(|a| a.schema.as_str() != "drive")
        .collect();
    assert!(unit.len() >= 2, "{}", t.dump());
    for a in &unit {
        assert_eq!(constant(&a.duration.min[0]), 1.0);
        assert!(a.duration.min.shares_with(&unit[0].duration.min));
        assert!(a.duration.min.shares_with(&a.duration.max));
    }
    let mut copy = t.clone();
    let i = t
        .actions
        .iter()
        .position(|a| a.schema.as_str() != "drive")
        .unwrap();
    copy.actions[i].duration.max[0].constant = 3.0;
    assert_eq!(constant(&t.actions[i].duration.max[0]), 1.0);
    assert_eq!(constant(&copy.actions[i].duration.min[0]), 1.0);
    assert_eq!(constant(&copy.actions[i].duration.max[0]), 3.0);
    let same: Vec<String> = t.actions.iter().map(|a| format!("{a:?}")).collect();
    let copied: Vec<String> = copy.actions.iter().map(|a| format!("{a:?}")).collect();
    assert_eq!(same.len(), copied.len());
    assert_eq!(
        same.iter().zip(&copied).filter(|(a, b)| a != b).count(),
        1,
        "only the changed action differs"
    );
}
