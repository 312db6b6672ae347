//! The built-in Scotland map and a whole mission on it.

use generators::map::{scotland, Terrain};
use generators::sat::emit::problem_text;
use generators::sat::mission::{generate, MissionConfig, Vehicle};

#[test]
fn builtin_map_loads_with_sensible_terrain() {
    let map = scotland().expect("built-in map parses");
    assert_eq!(
        map.most_populous(3)
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>(),
        ["Glasgow", "Edinburgh", "Aberdeen"]
    );
    assert!(map.place("Meikle Earnock").is_none());
    let pm = generators::map::PlaneMap::new(&map, generators::geom::Projection::new(56.0, -4.0));
    let at = |lat: f64, lon: f64| pm.terrain_at(pm.projection.forward(lat, lon));
    assert_eq!(at(55.8609, -4.2514), Terrain::Urban, "Glasgow centre");
    assert_eq!(at(55.9533, -3.1883), Terrain::Urban, "Edinburgh centre");
    assert_eq!(at(56.7969, -5.0036), Terrain::Mountainous, "Ben Nevis");
    assert_eq!(at(55.10, -4.45), Terrain::Forested, "Galloway");
    assert_eq!(at(55.75, -2.70), Terrain::Rough, "Lammermuirs edge");
    assert!(map.roads.iter().any(|r| r.name == "M8"));
    assert!(map
        .roads
        .iter()
        .any(|r| r.class == generators::map::RoadClass::BRoad));
    assert!(map.attribution.iter().any(|a| a.contains("GeoNames")));
}

#[test]
fn uav_mission_on_scotland() {
    let map = scotland().unwrap();
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.particles = 2000;
    let m = generate(&map, &cfg).expect("mission");
    let text = problem_text(&m, "test");
    println!("{text}");
    assert!(m.candidates.len() >= 3, "{}", m.candidates.len());
}
