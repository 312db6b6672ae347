//! The search with each relaxed planning graph forced
//! (`SearchOptions::relaxation`) on the timed feature domains and small
//! generated UAV missions: every plan found validates, and with timed
//! events the timed graph finds a plan wherever the counting one does.

use generators::map::scotland;
use generators::sat::emit::{domain_text, problem_text};
use generators::sat::mission::{generate, MissionConfig, Vehicle};
use planner::ground::{ground, GroundOptions};
use planner::heuristic::Relaxation;
use planner::search::{print_ipc, solve_anytime, SearchOptions};
use std::path::Path;
use std::time::{Duration, Instant};

fn validate(d: &pddl::ast::Domain, p: &pddl::ast::Problem, text: &str) {
    let plans = pddl::parse::parse_plans(text, pddl::FileId(2)).expect("plan parses");
    let rep = validator::validate_plan(d, p, &plans[0], &validator::Options::default())
        .expect("validates");
    assert!(rep.is_valid(), "invalid plan\n{text}\n{rep:?}");
}

/// Plans with `relaxation` for up to `secs`; validates every plan; the
/// number of plans found.
fn plans(
    d: &pddl::ast::Domain,
    p: &pddl::ast::Problem,
    relaxation: Relaxation,
    secs: f64,
) -> usize {
    let task = ground(d, p, &GroundOptions::default())
        .expect("grounds")
        .task;
    let mut opts = SearchOptions {
        relaxation,
        ..SearchOptions::default()
    };
    opts.limits.deadline = Some(Instant::now() + Duration::from_secs_f64(secs));
    let r = solve_anytime(&task, &opts, false, &mut |_| {}).expect("supported");
    for f in &r.plans {
        validate(d, p, &print_ipc(&f.plan));
    }
    r.plans.len()
}

fn feature(name: &str) -> (pddl::ast::Domain, pddl::ast::Problem) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../domains/tests")
        .join(name);
    let l = pddl::load::load(
        &dir.join("domain.pddl"),
        Some(&dir.join("problem.pddl")),
        &[],
    )
    .expect("loads");
    (l.domain, l.problem.expect("problem"))
}

#[test]
fn both_graphs_plan_the_timed_features_validly() {
    for name in [
        "til-window",
        "til-deadline",
        "tif-reward",
        "uav-mission",
        "envelope",
        "anytime-makespan",
    ] {
        let (d, p) = feature(name);
        let counting = plans(&d, &p, Relaxation::Counting, 5.0);
        let timed = plans(&d, &p, Relaxation::Timed, 5.0);
        assert!(counting > 0, "{name}: counting graph found no plan");
        assert!(timed > 0, "{name}: timed graph found no plan");
    }
}

#[test]
fn both_graphs_plan_small_missions_validly() {
    let d = pddl::parse::parse_domain(domain_text(Vehicle::Uav), pddl::FileId(0)).expect("domain");
    let map = scotland().expect("map");
    for (seed, size) in [(1, 4), (2, 6)] {
        let mut cfg = MissionConfig::new(Vehicle::Uav);
        cfg.seed = seed;
        cfg.max_patterns = size;
        cfg.particles = 2000;
        let m = generate(&map, &cfg).expect("mission");
        let p = pddl::parse::parse_problem(&problem_text(&m, "test"), pddl::FileId(1))
            .expect("problem");
        for r in [Relaxation::Counting, Relaxation::Timed] {
            assert!(
                plans(&d, &p, r, 1.0) > 0,
                "seed {seed}: {r:?} found no plan"
            );
        }
    }
}
