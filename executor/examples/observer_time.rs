//! Where a search's time goes: each step of `generators`' mission pipeline
//! (search area and road graph, destinations and shortest paths, the
//! prediction — Monte Carlo or the hand-built map — pattern centres,
//! placement, rating, selection, pricing) and the planner, for missions laid
//! at LKPs a third and two thirds along each default route.
//!
//! `cargo run --release -p executor --example observer_time [PLAN_SECONDS]`

use executor::config::SimConfig;
use executor::observer::{self, Distribution, Platform, Request};
use executor::planning::{self, Budget};
use executor::world::{RouteSpec, World};
use generators::sat::mcs::Simulation;
use generators::sat::mission::{self as gm, SearchArea};
use generators::sat::quad::LocalisationField;
use std::time::Instant;

fn main() {
    let plan_seconds: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let cfg = SimConfig::builtin();
    let map = generators::map::scotland().expect("built-in map");
    let (world, routes) = World::build(&map, &RouteSpec::defaults(), &cfg.world).expect("world");
    let names = [
        "area",
        "dests",
        "predict",
        "centres",
        "place",
        "rate",
        "select",
        "price",
        "emit+shift",
        "plan",
    ];
    for dist in [Distribution::MonteCarlo, Distribution::Heuristic] {
        let mut total = [0.0f64; 10];
        let mut n = 0;
        for route in &routes {
            for frac in [1.0 / 3.0, 2.0 / 3.0] {
                let k = ((route.points.len() - 1) as f64 * frac) as usize;
                let (a, b) = (route.points[k], route.points[k + 1]);
                let bearing = (90.0 - (b.y - a.y).atan2(b.x - a.x).to_degrees()).rem_euclid(360.0);
                let req = Request {
                    platform: Platform::Uav,
                    distribution: dist,
                    lkp: world.to_latlon(a),
                    bearing_deg: bearing,
                    seed: 7 + n as u64,
                    delay: cfg.mission.predict_time + cfg.sensor.loss_timeout,
                    start: world.to_latlon(a),
                    strong_wind: false,
                };
                let m = observer::mission_config(&req, &cfg);
                let mut t = [0.0f64; 10];
                let mut clock = Instant::now();
                let mut lap = |i: usize, t: &mut [f64; 10]| {
                    t[i] += clock.elapsed().as_secs_f64();
                    clock = Instant::now();
                };
                let Ok(area) = SearchArea::lay(&map, &m) else {
                    continue;
                };
                lap(0, &mut t);
                let Ok(dests) = gm::choose_destinations(&map, &m, &area) else {
                    continue;
                };
                let Ok(sim) = Simulation::new(&area.graph, &area.tree, &dests) else {
                    continue;
                };
                lap(1, &mut t);
                let belief = gm::predict(&m, &area, Some(&sim));
                lap(2, &mut t);
                let centres = gm::pattern_centres(&m, &area, Some(&sim), &belief);
                lap(3, &mut t);
                let mut placed = gm::place_patterns(&m, &area, centres);
                placed.extend(gm::contour_patterns(&m, &area, Some(&sim), &belief));
                lap(4, &mut t);
                let rated = gm::rate_patterns(&m, &area, Some(&sim), placed);
                lap(5, &mut t);
                let kept = gm::select_patterns(&m, rated);
                lap(6, &mut t);
                let field = LocalisationField::new(&m, &area);
                let _ = gm::price_candidates(&m, &area, &field, &kept);
                lap(7, &mut t);
                // The observer's own call (generation again, then shift and PDDL):
                // its cost beyond the steps above is the shift and the emission.
                let t0 = Instant::now();
                let Ok(b) = observer::believe(&map, &req, &cfg, &world.projection) else {
                    continue;
                };
                let whole = t0.elapsed().as_secs_f64();
                t[8] += (whole - t[..8].iter().sum::<f64>()).max(0.0);
                let t0 = Instant::now();
                let _ = planning::plan(
                    &b,
                    Budget {
                        seconds: plan_seconds,
                        first_only: false,
                        max_plans: None,
                    },
                );
                t[9] += t0.elapsed().as_secs_f64();
                for i in 0..10 {
                    total[i] += t[i];
                }
                n += 1;
            }
        }
        let sum: f64 = total.iter().sum();
        println!("{dist:?}: {n} missions, mean seconds per search (share of the total):");
        for i in 0..10 {
            println!(
                "  {:<11} {:>8.4} s  {:>5.1} %",
                names[i],
                total[i] / n.max(1) as f64,
                100.0 * total[i] / sum.max(1e-12)
            );
        }
    }
}
