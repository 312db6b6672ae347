//! A long re-planning loop must not grow the global symbol table: every
//! name a generated mission interns repeats from one mission to the next.
//! Alone in its test binary, so no other test interns names meanwhile.

use executor::config::SimConfig;
use executor::observer::{self, Distribution, Platform, Request};
use executor::planning::{self, Budget};
use generators::map::{parse_map, LatLon};

const TINY_MAP: &str = r#"tplan-map 1
name "Tiny"
default-terrain rough
place "Alpha" 56.000 -4.000 5000
place "Bravo" 56.000 -3.800 4000
place "Charlie" 56.080 -3.700 3000
road "M1" motorway 20 70 56.000 -4.000 56.000 -3.900 56.000 -3.800
road "A1" a-road 20 60 56.000 -3.800 56.040 -3.750 56.080 -3.700
"#;

#[test]
fn re_planning_keeps_the_symbol_table_flat() {
    let mut cfg = SimConfig::builtin();
    cfg.mission.particles = 300;
    cfg.mission.checkpoints = 6;
    let map = parse_map(TINY_MAP).expect("map");
    let projection = generators::geom::Projection::new(56.0, -4.0);
    let budget = Budget {
        seconds: 30.0,
        first_only: true,
        max_plans: None,
    };
    let mut counts = Vec::new();
    for seed in 0..40u64 {
        let req = Request {
            platform: Platform::Uav,
            distribution: if seed % 2 == 0 {
                Distribution::MonteCarlo
            } else {
                Distribution::Heuristic
            },
            lkp: LatLon {
                lat: 56.0,
                lon: -3.95 + 0.002 * (seed % 5) as f64,
            },
            bearing_deg: 80.0 + seed as f64,
            seed,
            delay: (seed % 4) as f64 * 30.0,
            start: LatLon {
                lat: 56.0,
                lon: -3.95,
            },
            strong_wind: false,
        };
        let belief = observer::believe(&map, &req, &cfg, &projection).expect("belief");
        let planned = planning::plan(&belief, budget);
        assert!(planned.approved.is_some(), "{:?}", planned.refusal);
        counts.push(pddl::symbol::interned());
    }
    // The first missions meet every name once; afterwards nothing is added.
    let settled = counts[10];
    assert!(
        counts[10..].iter().all(|&c| c == settled),
        "the symbol table grows with re-planning: {counts:?}"
    );
}
