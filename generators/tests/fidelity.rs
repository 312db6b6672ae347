//! The generators against the paper (Sects. 5-8), point by point: candidates
//! per checkpoint and per destination stream, destinations inside the area
//! of operations, the baseline's distance-only windows, particle timing on
//! roads at an angle, and the reward's time profile.

use generators::geom::{Point, Projection};
use generators::map::{scotland, Map, PlaneMap, PlaneRoad, RoadClass, Terrain};
use generators::sat::grid::{RoadGraph, Sector};
use generators::sat::mcs::Simulation;
use generators::sat::mission::{generate, Mission, MissionConfig, PdSource, RewardShape, Vehicle};
use generators::sat::paths::PathTree;
use std::sync::OnceLock;

fn map() -> &'static Map {
    static MAP: OnceLock<Map> = OnceLock::new();
    MAP.get_or_init(|| scotland().expect("built-in map"))
}

fn mission(v: Vehicle, pd: PdSource, particles: usize) -> Mission {
    let mut cfg = MissionConfig::new(v);
    cfg.particles = particles;
    cfg.pd = pd;
    generate(map(), &cfg).expect("mission")
}

#[test]
fn every_checkpoint_gets_its_candidate_and_every_stream_is_searched() {
    let m = mission(Vehicle::Uav, PdSource::Mcs, 3000);
    let mg = m.marginals.as_ref().expect("marginals");
    // The paper's rule: a pattern centred on each checkpoint's most probable cell.
    for k in 0..mg.times.len() {
        let (node, _) = mg.mode(k).expect("mode");
        let centre = m.graph.node_centre(node);
        assert!(
            m.candidates
                .iter()
                .any(|c| c.shape.centre.dist(centre) < 1.0),
            "checkpoint {k}: no candidate at its most probable cell"
        );
    }
    assert!(
        m.candidates.len() >= 17,
        "{} candidates",
        m.candidates.len()
    );
    assert!(m.candidates.len() <= m.config.max_patterns);
    // On top: the eastern corridor (M8 towards Edinburgh: east of the LKP,
    // close to its latitude) gets candidates too.
    let east = m
        .candidates
        .iter()
        .filter(|c| c.shape.centre.x > 10_000.0 && c.shape.centre.y.abs() < 8000.0)
        .count();
    assert!(east >= 2, "{east} candidates on the eastern corridor");
    assert!(m.candidates.iter().any(|c| c.stream.is_some()));
}

#[test]
fn fifteen_destinations_inside_the_area_with_equal_priors() {
    for v in [Vehicle::Uav, Vehicle::QuadOperate] {
        let m = mission(v, PdSource::Mcs, 200);
        let d = &m
            .simulation
            .as_ref()
            .expect("an MCS mission simulates")
            .destinations;
        assert_eq!(
            d.len(),
            15,
            "{v:?}: {:?}",
            d.iter().map(|d| &d.name).collect::<Vec<_>>()
        );
        for dest in d {
            assert!(
                m.sector.contains(m.graph.node_centre(dest.node))
                    || m.graph.node_centre(dest.node).dist(m.lkp) < 1000.0
            );
            assert!((dest.prior - 1.0 / 15.0).abs() < 1e-12);
        }
    }
}

#[test]
fn the_baseline_windows_use_distance_and_speed_bounds_only() {
    let m = mission(Vehicle::Uav, PdSource::Heuristic, 1);
    let (vmin, vmax) = (20.0 * generators::map::MPH, 70.0 * generators::map::MPH);
    for c in &m.candidates {
        let d: Vec<f64> = c
            .covered
            .iter()
            .map(|&x| m.graph.grid.centre(x).dist(m.lkp))
            .collect();
        let inside = generators::geom::point_in_polygon(m.lkp, &c.shape.area);
        let near = if inside {
            0.0
        } else {
            d.iter().copied().fold(f64::INFINITY, f64::min)
        };
        let far = d.iter().copied().fold(0.0, f64::max);
        assert!(
            (c.presence.0 - near / vmax).abs() < 1e-6,
            "{}: {:?}",
            c.name,
            c.presence
        );
        assert!(
            (c.presence.1 - far / vmin).abs() < 1e-6,
            "{}: {:?}",
            c.name,
            c.presence
        );
    }
}

fn straight_road(angle_deg: f64, length: f64, speed: f64) -> (RoadGraph, PathTree, Simulation) {
    let a = angle_deg.to_radians();
    let start = Point::new(0.0, 0.0);
    let end = start.polar(a, length);
    let map = PlaneMap {
        projection: Projection::new(56.0, -4.0),
        default_terrain: Terrain::Rough,
        roads: vec![PlaneRoad {
            name: "diagonal".into(),
            class: RoadClass::ARoad,
            vmin: speed,
            vmax: speed,
            points: vec![start, end],
        }],
        places: vec![],
        regions: vec![],
        obstacles: vec![],
        coast: vec![],
    };
    let sector = Sector::from_bearing(start, 90.0 - angle_deg, 30.0, length * 1.1);
    let g = RoadGraph::build(&map, &sector, 500.0);
    let source = g.nearest_node(start, 500.0).expect("start node");
    let target = g.nearest_node(end, 500.0).expect("end node");
    let tree = PathTree::new(&g, source);
    let sim = Simulation::new(&g, &tree, &[("end".into(), target, 1.0)]).expect("sim");
    (g, tree, sim)
}

#[test]
fn a_particle_on_a_straight_diagonal_road_keeps_its_speed() {
    for angle in [0.0, 30.0, 45.0, 60.0] {
        let (length, speed) = (30_000.0, 25.0);
        let (_g, tree, sim) = straight_road(angle, length, speed);
        let tr = sim.particle(1, 0);
        let arrival = *tr.enter.last().expect("path");
        // The road's length at its one speed: no lag from staircase moves.
        let expected = length / speed;
        assert!(
            (arrival - expected).abs() <= 0.01 * expected,
            "{angle}°: arrives at {arrival:.0} s, {expected:.0} s expected"
        );
        let end = sim.destinations[0].node as usize;
        assert!((tree.fast[end] - arrival).abs() < 1e-6);
    }
}

#[test]
fn the_reward_follows_the_paper_by_default_and_ours_on_request() {
    let m = mission(Vehicle::Uav, PdSource::Mcs, 1000);
    for c in &m.candidates {
        let base = (c.reward / 2.0 * 1e4).round() / 1e4;
        assert!(
            c.steps.iter().any(|s| s.1 == c.reward),
            "{}: {:?}",
            c.name,
            c.steps
        );
        assert!(
            c.steps
                .iter()
                .all(|s| s.1 == c.reward || (s.1 - base).abs() < 1e-9),
            "{}: {:?} (peak {})",
            c.name,
            c.steps,
            c.reward
        );
        assert!(c.steps.len() <= 3);
        assert!(c.steps.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(c
            .steps
            .iter()
            .all(|s| s.0 >= c.active.0 && s.0 <= c.active.1));
    }
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.particles = 1000;
    cfg.reward_shape = RewardShape::Gaussian;
    let g = generate(map(), &cfg).expect("mission");
    assert!(g.candidates.iter().all(|c| c.steps.len() == 4));
}

#[test]
fn a_later_plan_start_shifts_the_windows() {
    let mut cfg = MissionConfig::new(Vehicle::Uav);
    cfg.particles = 1000;
    let now = generate(map(), &cfg).expect("mission");
    cfg.since_loss = 180.0;
    cfg.loss_time = 1000.0;
    let later = generate(map(), &cfg).expect("mission");
    assert_eq!(later.plan_start(), 1180.0);
    assert!(later.sector.radius > now.sector.radius);
    let mg = later.marginals.as_ref().unwrap();
    assert_eq!(mg.times[0], 180.0);
    for c in &later.candidates {
        assert!(c.active.0 >= 0.0 && c.active.1 > 0.0);
    }
}

#[test]
fn the_paper_indoor_scenario_has_table_7_numbers() {
    use generators::sat::patterns::PatternKind;
    let room = generators::map::indoor::paper_room();
    let mut cfg = MissionConfig::paper_indoor(Vehicle::QuadRecharge);
    cfg.particles = 2000;
    let m = generate(&room, &cfg).expect("indoor mission");
    let q = m.quad.as_ref().expect("quadcopter numbers");
    assert_eq!((q.takeoff_battery, q.land_battery), (10.0, 2.0));
    assert_eq!((cfg.profile.takeoff, cfg.profile.land), (40.0, 5.0));
    assert_eq!(
        (cfg.profile.confusion_per_cell, cfg.profile.confusion_weight),
        (1.0, 0.0)
    );
    assert!(m.candidates.len() >= 3, "{}", m.candidates.len());
    for c in &m.candidates {
        let table7 = match c.shape.kind {
            PatternKind::ParallelTrack => Some((50.0, 10.0)),
            PatternKind::CreepingLine => Some((40.0, 15.0)),
            PatternKind::ExpandingSquare => Some((45.0, 5.0)),
            PatternKind::Sector => Some((95.0, 10.0)),
            _ => None,
        };
        if let Some((t, b)) = table7 {
            assert_eq!((c.duration, c.battery), (t, b), "{}", c.name);
        }
        // Indoor patterns of 1-4 m, inside the 20.5 x 8.37 m room.
        let (lo, hi) = generators::geom::bbox(&c.shape.area).unwrap();
        assert!(
            hi.x - lo.x <= 5.7 && hi.y - lo.y <= 5.7,
            "{}: {lo:?} {hi:?}",
            c.name
        );
    }
    let text = generators::sat::emit::problem_text(&m, "test");
    assert!(
        text.contains("(= (takeOffBattery) 10)") && text.contains("(* 0 (confusion))"),
        "{text}"
    );
    let dom = generators::sat::emit::domain(Vehicle::QuadRecharge);
    let prob = pddl::parse::parse_problem(&text, pddl::FileId(1)).expect("parses");
    assert!(!pddl::check::check_problem(dom, &prob).has_errors());
}

#[test]
fn the_road_network_has_town_streets_and_rural_lanes() {
    // The paper's graphs have about 30,000 nodes; the trunk routes and the
    // place-to-place B roads alone gave 3,608 road cells on the default UAV
    // grid. Streets through the built-up postcode cells and lanes from the
    // rural ones bring it to about 9,000.
    let m = mission(Vehicle::Uav, PdSource::Heuristic, 1);
    assert!(
        m.graph.node_count() >= 8000,
        "{} road cells",
        m.graph.node_count()
    );
    let lanes = map()
        .roads
        .iter()
        .filter(|r| r.class == RoadClass::BRoad)
        .count();
    assert!(lanes >= 10_000, "{lanes} minor roads");
}
