//! Set-up shared by the executor's integration tests: a tiny map (four towns,
//! four roads, one urban and one forested region), settings that make searches
//! happen and stay quick, a first-plan budget and a UAV request near Alpha.
//! Each test binary uses part of it.
#![allow(dead_code)]

use executor::config::SimConfig;
use executor::observer::{Distribution, Platform, Request};
use executor::planning::Budget;
use generators::map::{parse_map, LatLon, Map};

pub const TINY_MAP: &str = r#"tplan-map 1
name "Tiny"
default-terrain rough
place "Alpha" 56.000 -4.000 5000
place "Bravo" 56.000 -3.800 4000
place "Charlie" 56.080 -3.700 3000
place "Delta" 55.950 -3.650 2000
road "M1" motorway 20 70 56.000 -4.000 56.000 -3.900 56.000 -3.800
road "A1" a-road 20 60 56.000 -3.800 56.040 -3.750 56.080 -3.700
road "B1" b-road 20 30 56.000 -3.800 55.975 -3.720 55.950 -3.650
road "A2" a-road 20 60 56.000 -4.000 56.060 -3.850 56.080 -3.700
region urban 55.985 -4.020 55.985 -3.980 56.015 -3.980 56.015 -4.020
region forested 56.030 -3.790 56.030 -3.720 56.060 -3.720 56.060 -3.790
"#;

pub fn tiny() -> Map {
    parse_map(TINY_MAP).expect("tiny map parses")
}

/// A lossy sensor and a small Monte Carlo, so searches happen and are quick.
pub fn settings() -> SimConfig {
    let mut c = SimConfig::builtin();
    c.mission.particles = 400;
    c.mission.checkpoints = 6;
    c.sensor.narrow_factor = 0.35;
    c.sensor.loss_timeout = 10.0;
    c.world.margin = 10_000.0;
    c
}

/// The first plan, so results do not depend on the machine's speed.
pub const FIRST: Budget = Budget {
    seconds: 30.0,
    first_only: true,
    max_plans: None,
};

/// A UAV that lost the target just east of Alpha, heading east, and is there.
pub fn uav_request(distribution: Distribution) -> Request {
    let near_alpha = LatLon {
        lat: 56.0,
        lon: -3.95,
    };
    Request {
        platform: Platform::Uav,
        distribution,
        lkp: near_alpha,
        bearing_deg: 90.0,
        seed: 1,
        delay: 0.0,
        start: near_alpha,
        strong_wind: false,
    }
}
