//! The built-in Scotland map and whole missions on it: problems parse and
//! check, windows bracket the particles' arrival times, generation is
//! deterministic.

use generators::map::{scotland, Map, Terrain};
use generators::sat::emit::{domain_text, problem_text};
use generators::sat::mission::{generate, Mission, MissionConfig, PdSource, Vehicle};
use generators::sat::picture::render_svg;
use pddl::FileId;

fn map() -> Map {
    scotland().expect("built-in map parses")
}

fn mission(v: Vehicle, pd: PdSource, particles: usize) -> Mission {
    let mut cfg = MissionConfig::new(v);
    cfg.particles = particles;
    cfg.pd = pd;
    generate(&map(), &cfg).expect("mission")
}

#[test]
fn builtin_map_loads_with_sensible_terrain() {
    let map = map();
    let top: Vec<&str> = map
        .most_populous(3)
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(top, ["Glasgow", "Edinburgh", "Aberdeen"]);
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

fn assert_parses_and_checks(v: Vehicle, problem: &str) {
    let dom = pddl::parse::parse_domain(domain_text(v), FileId(0))
        .unwrap_or_else(|d| panic!("{v:?} domain: {d:?}"));
    let prob = pddl::parse::parse_problem(problem, FileId(1))
        .unwrap_or_else(|d| panic!("{v:?} problem: {d:?}"));
    let dd = pddl::check::check_domain(&dom);
    assert!(!dd.has_errors(), "{v:?} domain: {dd:?}");
    let pd = pddl::check::check_problem(&dom, &prob);
    assert!(!pd.has_errors(), "{v:?} problem: {pd:?}");
}

#[test]
fn every_vehicle_and_pd_emits_a_problem_that_parses_and_checks() {
    for v in [Vehicle::Uav, Vehicle::QuadOperate, Vehicle::QuadRecharge] {
        for pd in [PdSource::Mcs, PdSource::Heuristic] {
            let m = mission(v, pd, 2000);
            assert!(
                m.candidates.len() >= 2,
                "{v:?} {pd:?}: {} candidates",
                m.candidates.len()
            );
            assert!(m.candidates.len() <= m.config.max_patterns);
            // The pattern at the LKP is always there and open from the start.
            assert!(
                m.candidates
                    .iter()
                    .any(|c| c.checkpoint == Some(0) && c.active.0 <= 0.0),
                "{v:?} {pd:?}: {:?}",
                m.candidates
                    .iter()
                    .map(|c| (&c.name, c.checkpoint, c.active))
                    .collect::<Vec<_>>()
            );
            for c in &m.candidates {
                assert!(
                    c.reward > 0.0 && c.reward <= 1.0,
                    "{}: {}",
                    c.name,
                    c.reward
                );
                assert!(c.active.0 < c.active.1);
                assert!(c.duration >= 1.0);
                assert!((1..=3).contains(&c.steps.len()), "{:?}", c.steps);
                assert!(c.steps.iter().all(|s| s.1 > 0.0 && s.1 <= c.reward + 1e-9));
                if v.is_quadcopter() {
                    assert!(c.battery > 0.0 && c.confusion >= 0.0);
                }
            }
            assert_parses_and_checks(v, &problem_text(&m, "test"));
        }
    }
}

#[test]
fn windows_bracket_the_particles_arrival_times() {
    let m = mission(Vehicle::Uav, PdSource::Mcs, 500);
    let sim = m.simulation.as_ref().expect("an MCS mission simulates");
    let mut seen = 0;
    for j in 0..500 {
        let tr = sim.particle(m.config.seed, j);
        let path = &sim.destinations[tr.destination].path;
        for c in &m.candidates {
            for (k, n) in path.iter().enumerate() {
                let cell = m.graph.node_cell[*n as usize] as usize;
                if c.covered.contains(&cell) {
                    let t = tr.enter[k];
                    assert!(
                        t >= c.presence.0 - 1e-6 && t <= c.presence.1 + 1e-6,
                        "{}: particle {j} at {t}, window {:?}",
                        c.name,
                        c.presence
                    );
                    // A search ending in the active window can overlap the passage.
                    assert!(t >= c.active.0 - 1.0 && t <= c.active.1 - c.duration + 1.0);
                    seen += 1;
                }
            }
        }
    }
    assert!(seen > 1000, "only {seen} particle passages");
}

#[test]
fn same_seed_gives_identical_files() {
    let a = mission(Vehicle::QuadRecharge, PdSource::Mcs, 3000);
    let b = mission(Vehicle::QuadRecharge, PdSource::Mcs, 3000);
    assert_eq!(problem_text(&a, "x"), problem_text(&b, "x"));
    assert_eq!(render_svg(&a, None).unwrap(), render_svg(&b, None).unwrap());
    let mut cfg = MissionConfig::new(Vehicle::QuadRecharge);
    cfg.particles = 3000;
    cfg.seed = 2;
    let c = generate(&map(), &cfg).unwrap();
    assert_ne!(a.marginals, c.marginals);
}

#[test]
fn candidate_summary_snapshot() {
    let m = mission(Vehicle::Uav, PdSource::Mcs, 10_000);
    let mut s = String::new();
    for c in &m.candidates {
        s.push_str(&format!(
            "{:<9} {:<15} {:?} k={:<4} dur={:<5} active=[{}, {}] reward={:.4} steps={:?}\n",
            c.name,
            m.pddl_type(c),
            c.size,
            c.checkpoint.map_or("-".to_string(), |k| k.to_string()),
            c.duration,
            c.active.0,
            c.active.1,
            c.reward,
            c.steps.iter().map(|x| x.1).collect::<Vec<_>>()
        ));
    }
    insta::assert_snapshot!(s);
}

#[test]
fn contour_round_loch_leven_on_the_m90() {
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.lkp = generators::map::LatLon {
        lat: 56.1336,
        lon: -3.3869,
    };
    cfg.bearing_deg = 0.0;
    cfg.particles = 2000;
    let m = generate(&map(), &cfg).expect("mission");
    let c = m
        .candidates
        .iter()
        .find(|c| c.shape.kind == generators::sat::patterns::PatternKind::Contour)
        .expect("a contour pattern round Loch Leven");
    assert_eq!(
        c.entry, c.exit,
        "a contour starts and ends at the same waypoint"
    );
    assert_eq!(m.pddl_type(c), "patrol");
    let text = problem_text(&m, "test");
    assert!(
        text.contains(&format!("(beginAt {0}se {0})", c.name)),
        "{text}"
    );
    assert_parses_and_checks(Vehicle::Uav, &text);
}

#[test]
fn terrain_raster_agrees_with_point_lookup() {
    let m = mission(Vehicle::Uav, PdSource::Heuristic, 1);
    let raster = m.graph.grid.terrain_raster(&m.map);
    for c in (0..m.graph.grid.len()).step_by(97) {
        assert_eq!(
            raster[c],
            m.map.terrain_at(m.graph.grid.centre(c)),
            "cell {c}"
        );
    }
    assert!(raster.contains(&Terrain::Urban) && raster.contains(&Terrain::Rough));
}

#[test]
fn bad_settings_are_errors_not_panics() {
    let map = map();
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.spacing = 1e7;
    assert!(generate(&map, &cfg)
        .unwrap_err()
        .to_string()
        .contains("grid would have"));
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.particles = 9_000_000;
    assert!(generate(&map, &cfg).is_err());
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.delta = f64::NAN;
    assert!(generate(&map, &cfg).is_err());
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.bearing_deg = 250.0; // towards the Atlantic: no destination in the sector
    cfg.half_angle_deg = 10.0;
    assert!(generate(&map, &cfg)
        .unwrap_err()
        .to_string()
        .contains("most populous"));
}

#[test]
fn two_modes_per_checkpoint_cover_both_corridors() {
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.particles = 4000;
    cfg.max_patterns = 40;
    cfg.stream_candidates = false;
    let one = generate(&map(), &cfg).unwrap();
    cfg.modes_per_checkpoint = 2;
    let two = generate(&map(), &cfg).unwrap();
    assert!(two.candidates.len() > one.candidates.len());
    // The M8 corridor to Edinburgh runs east of the LKP (small y), the M80 north (small x).
    let east = |m: &Mission| {
        m.candidates
            .iter()
            .filter(|c| c.shape.centre.x > 10_000.0 && c.shape.centre.y.abs() < 8000.0)
            .count()
    };
    assert!(east(&two) > east(&one), "{} {}", east(&two), east(&one));
    for c in &two.candidates {
        assert!(two.sector.contains(c.shape.centre));
    }
}

#[test]
fn plan_overlay_marks_repeated_patterns_and_rejects_unknown_waypoints() {
    use generators::sat::picture::{render_png, FlownStep};
    let m = mission(Vehicle::Uav, PdSource::Mcs, 1000);
    let c = &m.candidates[0];
    let (from, to) = (
        m.waypoints[c.entry].name.clone(),
        m.waypoints[c.exit].name.clone(),
    );
    let step = |action: &str, args: Vec<String>| FlownStep {
        action: action.into(),
        args,
        start: 0.0,
        duration: 1.0,
    };
    let plan = vec![
        step("fly", vec!["origin".into(), from.clone()]),
        step("doSpiral", vec![from.clone(), to.clone(), c.name.clone()]),
        step("fly", vec![to.clone(), from.clone()]),
        step("doSpiral", vec![from.clone(), to, c.name.clone()]),
    ];
    let svg = render_svg(&m, Some(&plan)).expect("svg");
    assert!(
        svg.contains(&format!("{} x2", c.name)),
        "repetitions labelled"
    );
    assert!(svg.contains("flown (darker: repeated)"));
    let png = render_png(&m, Some(&plan)).expect("png");
    assert_eq!(&png[1..4], b"PNG");
    let bad = vec![step("fly", vec!["origin".into(), "nowhere".into()])];
    let err = render_svg(&m, Some(&bad)).unwrap_err().to_string();
    assert!(err.contains("nowhere"), "{err}");
}

#[test]
fn a_small_custom_map_file_makes_a_mission() {
    let text = "tplan-map 1\nname \"Grid town\"\ndefault-terrain rough\n\
        place \"West\" 56.0 -4.3 1000\nplace \"North\" 56.25 -4.0 3000\nplace \"East\" 56.0 -3.7 2000\n\
        road \"M1\" motorway 20 70 56.0 -4.3 56.0 -3.7\n\
        road \"A1\" a-road 20 60 56.0 -4.0 56.25 -4.0\n\
        region urban 55.99 -3.72 55.99 -3.68 56.01 -3.68 56.01 -3.72\n\
        obstacle \"Hill\" 56.05 -3.95 56.05 -3.90 56.08 -3.90 56.08 -3.95\n";
    let map = generators::map::parse_map(text).expect("map parses");
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.lkp = generators::map::LatLon {
        lat: 56.0,
        lon: -4.0,
    };
    cfg.bearing_deg = 45.0;
    cfg.half_angle_deg = 90.0;
    cfg.particles = 2000;
    let m = generate(&map, &cfg).expect("mission");
    let names: Vec<&str> = m
        .simulation
        .as_ref()
        .expect("an MCS mission simulates")
        .destinations
        .iter()
        .map(|d| d.name.as_str())
        .collect();
    assert_eq!(names, ["North", "East"], "West lies behind the sector");
    assert!(m.candidates.len() >= 2);
    assert_parses_and_checks(Vehicle::Uav, &problem_text(&m, "custom"));
}

/// The hand-built baseline reads no destination, so a sector that holds none
/// of the places still gets its mission; the Monte Carlo model needs one.
#[test]
fn a_sector_without_places_is_an_error_only_for_the_monte_carlo_model() {
    let text = "tplan-map 1\nname \"Grid town\"\ndefault-terrain rough\n\
        place \"West\" 56.0 -4.3 1000\nplace \"North\" 56.25 -4.0 3000\nplace \"East\" 56.0 -3.7 2000\n\
        road \"M1\" motorway 20 70 56.0 -4.3 56.0 -3.7\n\
        road \"A1\" a-road 20 60 56.0 -4.0 56.25 -4.0\n\
        road \"B1\" b-road 20 30 56.0 -4.0 55.85 -4.0\n";
    let map = generators::map::parse_map(text).expect("map parses");
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.lkp = generators::map::LatLon {
        lat: 56.0,
        lon: -4.0,
    };
    // Due south, 60 degrees wide: the B road, and none of the three places.
    cfg.bearing_deg = 180.0;
    cfg.half_angle_deg = 30.0;
    cfg.particles = 500;
    let Err(err) = generate(&map, &cfg) else {
        panic!("the Monte Carlo mission was made without a destination");
    };
    assert!(err.to_string().contains("most populous places"), "{err}");
    cfg.pd = PdSource::Heuristic;
    let m = generate(&map, &cfg).expect("the baseline needs no destination");
    assert!(m.simulation.is_none());
    assert!(!m.candidates.is_empty());
    let problem = problem_text(&m, "south");
    assert!(problem.contains("; destinations: \n"), "{problem}");
    assert_parses_and_checks(Vehicle::Uav, &problem);
}
