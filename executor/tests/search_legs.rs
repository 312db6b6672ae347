//! The search diagnostics (legs against the true target), the dispatcher's
//! clock (a plan flown on time reports no late start) and the paper's fixed
//! destination set.

use executor::config::{DestinationPool, SimConfig};
use executor::mission::{self, run_seed, RunOutput, RunSpec, Strategy};
use executor::observer::{self, Distribution, Platform, Request};
use executor::world::{RouteSpec, World};

mod support;
use support::{settings, tiny, FIRST};

fn runs(strategy: Strategy, record: bool, count: usize) -> Vec<RunOutput> {
    let cfg = settings();
    let specs = [RouteSpec {
        origin: "Alpha".into(),
        destination: "Charlie".into(),
    }];
    let (world, routes) = World::build(&tiny(), &specs, &cfg.world).expect("world");
    (0..count)
        .map(|run| {
            let spec = RunSpec {
                strategy,
                route_index: 0,
                run,
                seed: run_seed(7, 0, run),
                budget: FIRST,
                record,
            };
            mission::run(&world, &routes, &cfg, &spec)
        })
        .collect()
}

#[test]
fn recording_the_legs_does_not_change_the_run() {
    for strategy in Strategy::ALL {
        let plain: Vec<_> = runs(strategy, false, 4)
            .into_iter()
            .map(|o| o.result)
            .collect();
        let recorded: Vec<_> = runs(strategy, true, 4)
            .into_iter()
            .map(|o| o.result)
            .collect();
        assert_eq!(plain, recorded, "{strategy:?}");
    }
}

#[test]
fn every_search_is_recorded_leg_by_leg_against_the_true_target() {
    let mut legs = 0;
    for strategy in Strategy::ALL {
        for out in runs(strategy, true, 6) {
            let trace = out.trace.expect("trace");
            let r = &out.result;
            assert!(
                trace.searches.len() <= r.losses - r.refound_predict,
                "{r:?}"
            );
            for s in &trace.searches {
                assert!(s.request.is_some(), "every search records its request");
                assert!(s.lkp_time <= s.start);
                let mut t = s.start;
                for leg in &s.legs {
                    legs += 1;
                    assert!(leg.start >= t - 1e-9 && leg.end >= leg.start, "{leg:?}");
                    t = leg.end;
                    assert!((0.0..=1.0).contains(&leg.p_detect), "{leg:?}");
                    assert!(leg.in_view <= leg.end - leg.start + 1e-9, "{leg:?}");
                    // The target inside the footprint for a while: the closest is inside it.
                    if leg.in_view > 0.0 {
                        assert!(leg.closest <= settings().sensor.wide_footprint);
                    }
                }
                // Only the last leg can end with a detection.
                let refound: Vec<bool> = s.legs.iter().map(|l| l.refound).collect();
                assert!(refound.iter().rev().skip(1).all(|x| !x), "{refound:?}");
                let patterns = s.legs.iter().filter(|l| l.pattern.is_some()).count();
                assert_eq!(patterns, s.flown.len());
                if strategy == Strategy::Fixed {
                    assert!(s
                        .legs
                        .iter()
                        .filter_map(|l| l.pattern.as_deref())
                        .all(|p| p == "fixed-spiral" || p == "fixed-lawnmower"));
                }
            }
            let refound_in_legs = trace
                .searches
                .iter()
                .filter(|s| s.legs.last().is_some_and(|l| l.refound))
                .count();
            assert_eq!(refound_in_legs, r.refound_search, "{r:?}");
        }
    }
    assert!(legs > 0, "no leg recorded");
}

#[test]
fn a_plan_flown_as_planned_starts_every_action_on_time() {
    // The simulated clock moves in 1 s frames, the plan's actions in exact
    // seconds: the frames must not push each action a fraction of a second
    // later than the one before (which added up to reported late starts
    // several steps into a plan; the unit test `mission::tests::
    // back_to_back_manoeuvres_end_when_planned` checks the clock itself).
    let mut steps = 0;
    for strategy in [Strategy::Heuristic, Strategy::Hybrid] {
        for out in runs(strategy, true, 16) {
            for s in &out.trace.expect("trace").searches {
                steps += s.legs.len();
                assert!(s.deviations.is_empty(), "{:?}", s.deviations);
            }
        }
    }
    assert!(steps >= 6, "too few actions flown to tell: {steps}");
}

#[test]
fn the_destinations_are_the_papers_fixed_set_of_the_most_populous_places() {
    // Scotland: from Glasgow heading east, the sector holds places outside
    // the map's 15 most populous ones (Falkirk, Stirling, ...).
    let map = generators::map::scotland().expect("built-in map");
    let glasgow = map.place("Glasgow").expect("Glasgow").pos;
    let request = Request {
        platform: Platform::Uav,
        distribution: Distribution::MonteCarlo,
        lkp: glasgow,
        bearing_deg: 80.0,
        seed: 3,
        delay: 210.0,
        start: glasgow,
        strong_wind: false,
    };
    let mut cfg = SimConfig::builtin();
    cfg.mission.particles = 500;
    let projection = generators::geom::Projection::new(glasgow.lat, glasgow.lon);
    let names = |pool| {
        let mut cfg = cfg.clone();
        cfg.mission.destination_pool = pool;
        let b = observer::believe(&map, &request, &cfg, &projection).expect("belief");
        b.mission
            .simulation
            .iter()
            .flat_map(|sim| &sim.destinations)
            .map(|d| d.name.clone())
            .collect::<Vec<String>>()
    };
    let top: Vec<String> = map
        .most_populous(15)
        .iter()
        .map(|p| p.name.clone())
        .collect();
    let paper = names(DestinationPool::Map);
    let sector = names(DestinationPool::Sector);
    assert!(!paper.is_empty());
    assert!(paper.iter().all(|n| top.contains(n)), "{paper:?}");
    assert!(
        paper.iter().all(|n| sector.contains(n)),
        "{paper:?} {sector:?}"
    );
    assert!(sector.iter().any(|n| !top.contains(n)), "{sector:?}");
    assert_eq!(
        SimConfig::builtin().mission.destination_pool,
        DestinationPool::Map
    );
}
