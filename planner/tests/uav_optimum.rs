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

/// The happenings of a plan text (as the reference solver writes it) with
/// every timed event, in time order, for the planner's successor function.
fn happenings(
    task: &planner::task::Task,
    succ: &planner::search::successor::Successors<'_>,
    text: &str,
) -> Vec<planner::post::replay::Happening> {
    use planner::post::replay::{sort, Happening, Kind};
    let mut seq = Vec::new();
    for (step, line) in text.lines().enumerate() {
        let (time, rest) = line.split_once(": ").expect("time");
        let (name, dur) = rest.split_once(" [").expect("duration");
        let ticks = |s: &str| (s.parse::<f64>().expect("number") * 1000.0).round() as i64;
        let start = ticks(time);
        let end = start + ticks(dur.trim_end_matches(']'));
        let id = task
            .actions
            .iter()
            .position(|a| a.display_name().eq_ignore_ascii_case(name))
            .unwrap_or_else(|| panic!("no ground action {name}"));
        let action = planner::task::ActionId(id as u32);
        let step = step as u32;
        seq.push(Happening {
            kind: Kind::Start(action),
            time: start,
            step,
        });
        seq.push(Happening {
            kind: Kind::End(action),
            time: end,
            step,
        });
    }
    for (k, e) in succ.table.events.iter().enumerate() {
        seq.push(Happening {
            kind: Kind::Event(k as u32),
            time: e.time,
            step: u32::MAX,
        });
    }
    sort(&mut seq);
    seq
}

/// The time-aware reward bound (`planner::search::reward_bound`) applies to
/// the UAV family, and in every state along an optimal plan it promises at
/// least the optimum (it is sound where it matters: it never prunes the
/// optimal plan's prefixes against a worse incumbent).
#[test]
fn the_reward_bound_stays_above_the_optimum_along_optimal_plans() {
    use planner::post::replay::snap;
    use planner::search::reward_bound::RewardBound;
    use planner::search::snap::SnapTable;
    use planner::search::successor::Successors;
    let d = domain();
    let mut missions: Vec<pddl::ast::Problem> = [(1, 4), (2, 5), (3, 6)]
        .into_iter()
        .map(|(seed, size)| generated(seed, size))
        .collect();
    missions.push(pddl::parse::parse_problem(WAIT_PROBLEM, pddl::FileId(1)).expect("problem"));
    for (i, p) in missions.iter().enumerate() {
        let model = uav_optimum::read(p).expect("UAV model");
        let opt = model.solve(5_000_000).expect("within the label cap");
        let task = ground(&d, p, &GroundOptions::default())
            .expect("grounds")
            .task;
        let succ = Successors::new(SnapTable::new(&task).expect("table"));
        let bound = RewardBound::new(&succ).expect("the bound applies to UAV missions");
        let seq = happenings(&task, &succ, &model.plan_text(&opt.steps));
        let mut state = succ.initial();
        let last = seq
            .iter()
            .rposition(|h| !matches!(h.kind, planner::post::replay::Kind::Event(_)))
            .expect("a step");
        for h in &seq[..=last] {
            let promised = -bound.optimistic_cost(&state).expect("bounded");
            assert!(
                promised >= opt.reward - 1e-6,
                "mission {i}: the bound promises {promised} before {h:?}, the optimum is {}",
                opt.reward
            );
            state = succ
                .apply(&state, snap(h.kind))
                .expect("the optimal plan applies");
        }
        let done = succ
            .finish(&state)
            .expect("the optimal plan reaches the goal");
        let reward = -bound.optimistic_cost(&done.state).expect("bounded");
        assert!(
            reward >= opt.reward - 1e-6,
            "mission {i}: {reward} vs {}",
            opt.reward
        );
    }
}

/// A plan that ends its only spiral at once (reward 1) is rewritten by the
/// post-step that waits for richer timed-fluent steps
/// (`planner::search::delay`): the spiral then ends after the step to 5, and
/// the result is valid with the value the planner gives it.
#[test]
fn the_delay_step_ends_a_pattern_after_the_richer_step() {
    use planner::post::replay::replay;
    use planner::search::criterion::Criterion;
    use planner::search::delay::wait_for_richer_steps;
    use planner::search::snap::SnapTable;
    use planner::search::successor::Successors;
    let d = domain();
    let p = pddl::parse::parse_problem(WAIT_PROBLEM, pddl::FileId(1)).expect("problem");
    let task = ground(&d, &p, &GroundOptions::default())
        .expect("grounds")
        .task;
    let succ = Successors::new(SnapTable::new(&task).expect("table"));
    let eager = "0.000: (doSpiral origin origin s1) [100.000]\n";
    let plan = replay(&succ, &happenings(&task, &succ, eager)).expect("the eager plan replays");
    assert_eq!(plan.metric, Some(1.0));
    let limits = planner::search::Limits::default();
    let waited = wait_for_richer_steps(&succ, &Criterion::new(&task), &limits, plan);
    assert_eq!(waited.metric, Some(5.0), "{waited:?}");
    let v = validated(&d, &p, &print_ipc(&waited));
    assert!((v - 5.0).abs() < 1e-6, "the validator reads {v}");
}
