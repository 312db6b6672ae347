//! The exact UAV reference solver (`support/uav_optimum.rs`) against the
//! validator and the planner, on small generated missions.
//!
//! - the solver's optimal plan is valid and the validator reads the same
//!   reward from it (so its model of the domain is right);
//! - on a hand-made mission where waiting for a richer reward step pays,
//!   the solver waits, and so does the planner;
//! - the planner's plans are valid and never beat the optimum.

mod support;

use generators::map::scotland;
use generators::sat::emit::{domain_text, problem_text};
use generators::sat::mission::{generate, MissionConfig, Vehicle};
use planner::ground::{ground, GroundOptions};
use planner::search::{print_ipc, solve_anytime, SearchOptions};
use support::uav_optimum;

fn domain() -> pddl::ast::Domain {
    pddl::parse::parse_domain(domain_text(Vehicle::Uav), pddl::FileId(0)).expect("domain")
}

fn generated(seed: u64, size: usize) -> pddl::ast::Problem {
    let map = scotland().expect("map");
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.seed = seed;
    cfg.max_patterns = size;
    cfg.particles = 2000;
    let m = generate(&map, &cfg).expect("mission");
    pddl::parse::parse_problem(&problem_text(&m, "test"), pddl::FileId(1)).expect("problem")
}

/// Validates `text`; returns the validator's value.
fn validated(d: &pddl::ast::Domain, p: &pddl::ast::Problem, text: &str) -> f64 {
    let plans = pddl::parse::parse_plans(text, pddl::FileId(2)).expect("plan parses");
    let rep = validator::validate_plan(d, p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(rep.is_valid(), "invalid plan\n{text}\n{rep:?}");
    rep.value.expect("a metric value")
}

/// Plans `p` for `secs` seconds; the best reward (each plan validated).
fn planned(d: &pddl::ast::Domain, p: &pddl::ast::Problem, secs: u64) -> f64 {
    let task = ground(d, p, &GroundOptions::default())
        .expect("grounds")
        .task;
    let mut opts = SearchOptions::default();
    opts.limits.deadline = Some(std::time::Instant::now() + std::time::Duration::from_secs(secs));
    let r = solve_anytime(&task, &opts, false, &mut |_| {}).expect("supported");
    let mut best = 0.0f64;
    for f in &r.plans {
        let v = validated(d, p, &print_ipc(&f.plan));
        let m = f.plan.metric.expect("metric");
        assert!((v - m).abs() < 1e-6, "planner says {m}, validator {v}");
        best = best.max(v);
    }
    best
}

#[test]
fn optimal_plans_of_small_missions_validate_and_bound_the_planner() {
    let d = domain();
    for (seed, size) in [(1, 4), (2, 5), (3, 6)] {
        let p = generated(seed, size);
        let model = uav_optimum::read(&p).expect("UAV model");
        assert_eq!(model.patterns.len(), size.min(model.patterns.len()));
        let opt = model.solve(5_000_000).expect("within the label cap");
        assert!(opt.reward > 0.0, "seed {seed}: nothing to gain");
        let text = model.plan_text(&opt.steps);
        let v = validated(&d, &p, &text);
        assert!(
            (v - opt.reward).abs() < 1e-6,
            "seed {seed}: solver {} vs validator {v}\n{text}",
            opt.reward
        );
        let ours = planned(&d, &p, 2);
        assert!(
            ours <= opt.reward + 1e-6,
            "seed {seed}: the planner ({ours}) beats the optimum ({})",
            opt.reward
        );
    }
}

/// One spiral at the origin, 100 s long, worth 1 until t = 150 and 5 from
/// then until its window closes at 260. Flying it at once and again gives
/// 1 + 5 (ends at 100 and 200); waiting to end it just after 150 gives 5,
/// and once more just before 260 another 5.
const WAIT_PROBLEM: &str = "(define (problem wait) (:domain uav)
  (:objects origin - waypoint s1 - spiral)
  (:init (at origin) (= (reward) 0)
    (= (timeFor s1) 100) (beginAt origin s1) (endAt origin s1)
    (= (rewardOf s1) 1) (at 150 (= (rewardOf s1) 5))
    (active s1) (at 260 (not (active s1))))
  (:goal (> (reward) 0))
  (:metric maximize (reward)))";

#[test]
fn waiting_for_a_richer_step_is_optimal_and_found() {
    let d = domain();
    let p = pddl::parse::parse_problem(WAIT_PROBLEM, pddl::FileId(1)).expect("problem");
    let model = uav_optimum::read(&p).expect("model");
    let opt = model.solve(1_000_000).expect("solved");
    assert!((opt.reward - 10.0).abs() < 1e-9, "{}", opt.reward);
    let v = validated(&d, &p, &model.plan_text(&opt.steps));
    assert!((v - 10.0).abs() < 1e-6);
    let ours = planned(&d, &p, 2);
    assert!(
        (ours - 10.0).abs() < 1e-6,
        "the planner gets {ours}, not 10"
    );
}

/// Plans `p` to the end (no time limit, only a generous safety deadline);
/// the stop reason and the best reward (each plan validated).
fn planned_to_the_end(
    d: &pddl::ast::Domain,
    p: &pddl::ast::Problem,
    aspiration: bool,
) -> (Option<planner::search::Stop>, f64) {
    let task = ground(d, p, &GroundOptions::default())
        .expect("grounds")
        .task;
    let mut opts = SearchOptions {
        aspiration,
        ..SearchOptions::default()
    };
    opts.limits.deadline = Some(std::time::Instant::now() + std::time::Duration::from_secs(120));
    let r = solve_anytime(&task, &opts, false, &mut |_| {}).expect("supported");
    let mut best = 0.0f64;
    for f in &r.plans {
        let v = validated(d, p, &print_ipc(&f.plan));
        let m = f.plan.metric.expect("metric");
        assert!((v - m).abs() < 1e-6, "planner says {m}, validator {v}");
        best = best.max(v);
    }
    (r.stop, best)
}

/// The aspiration rounds (`planner::search::aspire`) end on small missions
/// with the exact optimum, as the earlier rounds do: the complete rounds
/// still prove that nothing better exists.
#[test]
fn aspiration_rounds_end_at_the_optimum_of_small_missions() {
    use planner::search::Stop;
    let d = domain();
    for (seed, size) in [(1, 4), (2, 5)] {
        let p = generated(seed, size);
        let model = uav_optimum::read(&p).expect("UAV model");
        let opt = model.solve(5_000_000).expect("within the label cap");
        for aspiration in [true, false] {
            let (stop, best) = planned_to_the_end(&d, &p, aspiration);
            assert!(
                matches!(stop, Some(Stop::Optimal | Stop::Exhausted)),
                "seed {seed}, aspiration {aspiration}: stopped by {stop:?}"
            );
            assert!(
                (best - opt.reward).abs() < 1e-6,
                "seed {seed}, aspiration {aspiration}: {best} against the optimum {}",
                opt.reward
            );
        }
    }
}
