//! The simulator end to end on a tiny map (four towns, four roads), and the
//! quadcopter dispatch on the built-in map. Plans are taken at the first
//! solution (`first_only`), so the results do not depend on the machine's
//! speed; every dispatched plan went through the validator
//! (`planning::approve`).

use executor::config::SimConfig;
use executor::dispatch::DeviationKind;
use executor::experiment::{self, Experiment};
use executor::mission::{self, run_seed, RunResult, RunSpec, Strategy};
use executor::observer::{self, Distribution, Platform};
use executor::planning::{self, Budget};
use executor::world::{RouteSpec, World};

mod support;
use support::{settings, tiny, uav_request, FIRST};

fn routes() -> Vec<RouteSpec> {
    [("Alpha", "Charlie"), ("Alpha", "Delta")]
        .iter()
        .map(|(o, d)| RouteSpec {
            origin: o.to_string(),
            destination: d.to_string(),
        })
        .collect()
}

fn experiment(runs: usize) -> Experiment {
    Experiment {
        runs,
        strategies: Strategy::ALL.to_vec(),
        seed: 7,
        budget: FIRST,
    }
}

fn results_with_threads(threads: usize, owns: &(dyn Fn(usize) -> bool + Sync)) -> Vec<RunResult> {
    let cfg = settings();
    let (world, routes) = World::build(&tiny(), &routes(), &cfg.world).expect("world");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        experiment::run(&world, &routes, &cfg, &experiment(3), owns, &|| {})
            .into_iter()
            .map(|o| o.result)
            .collect()
    })
}

#[test]
fn each_strategy_flies_on_a_tiny_map() {
    let results = results_with_threads(2, &|_| true);
    assert_eq!(results.len(), 2 * 3 * 3);
    for s in Strategy::ALL {
        let mine: Vec<&RunResult> = results.iter().filter(|r| r.strategy == s).collect();
        assert_eq!(mine.len(), 6, "{s:?}");
        for r in &mine {
            assert!(r.journey > 0.0);
            assert!(r.tracked <= r.journey + 1.0, "{r:?}");
            if r.success {
                assert!(!r.discarded);
            }
            // Every loss of a success was re-found; a failure ends on the one loss not re-found.
            let refound = r.refound_predict + r.refound_search;
            if !r.discarded {
                let expected = if r.success { r.losses } else { r.losses - 1 };
                assert_eq!(refound, expected, "{r:?}");
            }
        }
        let searched: usize = mine.iter().map(|r| r.patterns).sum();
        assert!(searched > 0, "{s:?} never flew a pattern: {mine:?}");
        if s != Strategy::Fixed {
            let plans: usize = mine.iter().map(|r| r.plans).sum();
            assert!(plans > 0, "{s:?} never dispatched a plan: {mine:?}");
        } else {
            assert!(mine.iter().all(|r| r.plans == 0));
        }
    }
}

#[test]
fn same_seed_gives_identical_results_at_any_thread_count() {
    let one = experiment::to_csv(&results_with_threads(1, &|_| true));
    let three = experiment::to_csv(&results_with_threads(3, &|_| true));
    assert_eq!(one, three);
    assert!(one.lines().count() == 1 + 18, "{one}");
}

#[test]
fn shards_merged_equal_one_run() {
    let all = experiment::to_csv(&results_with_threads(2, &|_| true));
    let a = results_with_threads(1, &|i| i % 2 == 0);
    let b = results_with_threads(1, &|i| i % 2 == 1);
    // Through the CSV text, as `tplan sim merge` reads shard outputs.
    let a = experiment::from_csv(&experiment::to_csv(&a), "a").expect("a");
    let b = experiment::from_csv(&experiment::to_csv(&b), "b").expect("b");
    let merged = experiment::merge(vec![b, a]).expect("merge");
    assert_eq!(experiment::to_csv(&merged), all);
    let twice = experiment::merge(vec![merged.clone(), merged]);
    assert!(twice.is_err());
}

#[test]
fn replay_records_the_run_and_draws_it() {
    let cfg = settings();
    let (world, routes) = World::build(&tiny(), &routes(), &cfg.world).expect("world");
    // Find a run that searched, and draw it.
    for run in 0..6 {
        let spec = RunSpec {
            strategy: Strategy::Hybrid,
            route_index: 0,
            run,
            seed: run_seed(7, 0, run),
            budget: FIRST,
            record: true,
        };
        let out = mission::run(&world, &routes, &cfg, &spec);
        let trace = out.trace.expect("trace");
        if out.result.plans == 0 {
            continue;
        }
        assert!(!trace.samples.is_empty());
        assert!(trace.searches.iter().any(|s| s.plan_text.is_some()));
        assert!(trace.searches.iter().any(|s| !s.particles.is_empty()));
        let fig = executor::figures::replay(&world, &routes[0], &trace, "test").expect("figure");
        assert!(fig.svg.starts_with("<svg"));
        assert!(fig.png.starts_with(b"\x89PNG"));
        return;
    }
    panic!("no hybrid run planned on the tiny map");
}

fn quad(platform: Platform, world_wind: Option<f64>) -> executor::quadcopter::QuadSearch {
    let mut cfg = SimConfig::builtin();
    cfg.mission.particles = 2000;
    if let Some(factor) = world_wind {
        cfg.quadcopter.wind = executor::config::WindSetting::Strong;
        cfg.quadcopter.strong_wind_factor = factor;
    }
    let map = generators::map::scotland().expect("map");
    // A wall-clock budget: the checks below hold for any plan found.
    let budget = Budget {
        seconds: 3.0,
        first_only: false,
        max_plans: None,
    };
    executor::quadcopter::search(&map, &cfg, platform, 3, budget, false).expect("mission")
}

#[test]
fn valid_quadcopter_plans_never_run_out_of_battery_or_confusion() {
    for platform in [Platform::QuadOperate, Platform::QuadRecharge] {
        let s = quad(platform, None);
        let plan = s
            .plan
            .as_ref()
            .unwrap_or_else(|| panic!("{platform:?}: {:?}", s.refusal));
        assert!(s.completed, "{platform:?}: {:?}", s.deviations);
        assert!(
            s.deviations.iter().all(|d| !d.kind.is_fatal()),
            "{:?}",
            s.deviations
        );
        assert!(
            s.min_battery >= 0.0,
            "{platform:?}: battery {}",
            s.min_battery
        );
        let max = s.belief.quad.as_ref().expect("quad numbers").max_confusion;
        assert!(s.max_confusion_at_pattern <= max + 1e-9);
        assert!(!s.final_state.airborne, "the quadcopter lands at the end");
        assert!(s.flown.iter().any(|m| m.pattern.is_some()), "{}", plan.text);
        let fig = executor::quadcopter::picture(&s).expect("picture");
        assert!(fig.svg.starts_with("<svg"));
    }
}

#[test]
fn a_plan_that_breaks_a_condition_in_the_world_is_reported() {
    // The plan assumes light wind; the world's wind drains the battery three
    // times as fast, so the first pattern (about a third of the charge as
    // planned) cannot be paid for after the take-off.
    let s = quad(Platform::QuadOperate, Some(3.0));
    let plan = s.plan.as_ref().expect("a plan");
    assert!(!s.completed, "{}", plan.text);
    let d = s
        .deviations
        .iter()
        .find(|d| d.kind == DeviationKind::Battery)
        .unwrap_or_else(|| panic!("no battery deviation: {:?}", s.deviations));
    assert!(d.kind.is_fatal());
    assert!(d.step >= 2 && d.time > 0.0, "{d:?}");
    assert!(d.message.contains("battery"), "{}", d.message);
    // Nothing from the broken step on was flown.
    assert!(s.flown.iter().all(|m| m.step < d.step));
}

#[test]
fn a_vehicle_not_at_the_start_waypoint_is_reported_with_step_and_time() {
    let cfg = settings();
    let map = tiny();
    let projection = generators::geom::Projection::new(56.0, -4.0);
    let req = uav_request(Distribution::MonteCarlo);
    let belief = observer::believe(&map, &req, &cfg, &projection).expect("belief");
    let planned = planning::plan(&belief, FIRST);
    let approved = planned.approved.expect("a plan");
    // The vehicle is 5 km away from `origin` when the plan starts.
    let origin = belief.waypoints["origin"];
    let vehicle = executor::vehicle::VehicleState::flying_at(origin.offset(5000.0, 0.0));
    let model = executor::vehicle::VehicleModel::uav(&cfg);
    let mut d = executor::dispatch::Dispatcher::new(&belief, &approved, model, 100.0);
    match d.next(&vehicle, 130.0) {
        executor::dispatch::Next::Abort(dev) => {
            assert_eq!(dev.kind, DeviationKind::Position);
            assert_eq!(dev.step, 1);
            assert_eq!(dev.time, 130.0);
            assert!(dev.message.contains("5000 m"), "{}", dev.message);
        }
        other => panic!("expected an abort, got {other:?}"),
    }
    // And the late start was reported too (planned at 100 s, started at 130 s).
    assert!(d.deviations.iter().any(|x| x.kind == DeviationKind::Late));
}

#[test]
fn a_plan_the_validator_rejects_is_never_approved() {
    let cfg = settings();
    let projection = generators::geom::Projection::new(56.0, -4.0);
    let req = uav_request(Distribution::Heuristic);
    let belief = observer::believe(&tiny(), &req, &cfg, &projection).expect("belief");
    let pattern = belief.patterns.keys().next().expect("a pattern").clone();
    // A pattern flown from the wrong waypoint: the validator refuses it.
    let bad = format!(
        "0.000: (fly origin origin) [1.000]\n1.001: (doSpiral origin origin {pattern}) [10.000]\n"
    );
    assert!(planning::approve(&belief, &bad).is_err());
}

/// The least distance from `p` to any of the plane map's roads.
fn off_road(world: &World, p: generators::geom::Point) -> f64 {
    world
        .plane
        .roads
        .iter()
        .flat_map(|r| r.points.windows(2))
        .map(|w| generators::geom::dist_to_segment(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_target_drives_the_roads_not_the_grid_cells() {
    use executor::config::TargetPath;
    use executor::target::Journey;
    use rand::SeedableRng;
    let mut cfg = settings();
    let map = tiny();
    // A2 runs diagonally from Alpha to Charlie: on the grid, a staircase.
    let (world, built) = World::build(&map, &routes(), &cfg.world).expect("world");
    let route = &built[0];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let journey = Journey::draw(route, cfg.world.segment, &mut rng);
    let worst = (0..200)
        .map(|i| journey.position(route, journey.arrival() * i as f64 / 200.0))
        .map(|p| off_road(&world, p))
        .fold(0.0, f64::max);
    // On the road everywhere but where it changes roads inside one junction cell.
    let on_road = (0..200)
        .map(|i| journey.position(route, journey.arrival() * i as f64 / 200.0))
        .filter(|&p| off_road(&world, p) < 1.0)
        .count();
    assert!(on_road >= 190, "{on_road} of 200 positions on a road");
    assert!(worst < cfg.world.cell, "{worst:.0} m off the road");
    // Its length is the road's, within the junction jumps.
    cfg.world.target_path = TargetPath::Cells;
    let (cell_world, cell_routes) = World::build(&map, &routes(), &cfg.world).expect("world");
    let cells = &cell_routes[0];
    let off_cells = cells
        .points
        .iter()
        .map(|&p| off_road(&cell_world, p))
        .fold(0.0, f64::max);
    assert!(
        off_cells > 100.0,
        "cell centres stay within {off_cells:.0} m of the road"
    );
}
