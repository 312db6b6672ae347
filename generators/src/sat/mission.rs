//! A whole SaT mission: the pipeline from map to candidate patterns with
//! windows, rewards, battery and confusion, and the waypoints the PDDL
//! problem names.

use super::candidates::{self, Repertoire, Size};
pub use super::config::{MissionConfig, PdSource, Profile, Vehicle, Wind};
use super::grid::{Grid, RoadGraph, Sector};
use super::heuristic;
use super::mcs::{checkpoints, Marginals, SimError, Simulation};
use super::paths::PathTree;
use super::patterns::{self, PatternKind, Shape};
use super::reward;
use crate::geom::{Point, Projection};
use crate::map::{Map, PlaneMap};

/// A candidate search pattern with everything the problem file states.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    pub name: String,
    pub shape: Shape,
    pub size: Size,
    /// The checkpoint whose most probable cell is the centre (`None`: contour or heuristic).
    pub checkpoint: Option<usize>,
    pub covered: Vec<usize>,
    /// Flight time, whole seconds.
    pub duration: f64,
    /// When the target may be in the area (earliest, latest arrival).
    pub presence: (f64, f64),
    /// When the pattern may end: `(at open (active p))` .. `(at close (not (active p)))`.
    pub active: (f64, f64),
    pub p_d: f64,
    pub p_a: f64,
    /// `p_d · p_a`, the peak reward.
    pub reward: f64,
    /// The reward's steps: `(from time, value)`.
    pub steps: Vec<(f64, f64)>,
    pub battery: f64,
    pub confusion: f64,
    pub entry: usize,
    pub exit: usize,
}

/// A named point the vehicle can fly to.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    pub name: String,
    pub pos: Point,
    /// Quadcopter: the localisation algorithm works well here.
    pub localisation: bool,
}

/// Numbers for the quadcopter's problem file.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadNumbers {
    pub capacity: f64,
    pub rate: f64,
    pub takeoff_battery: f64,
    pub land_battery: f64,
    pub hover_battery: f64,
    pub relocalise_battery: f64,
    pub max_confusion: f64,
}

/// A generated mission.
#[derive(Clone, Debug)]
pub struct Mission {
    pub config: MissionConfig,
    pub map: PlaneMap,
    pub lkp: Point,
    pub sector: Sector,
    pub graph: RoadGraph,
    pub tree: PathTree,
    pub source: u32,
    pub simulation: Simulation,
    pub marginals: Option<Marginals>,
    pub heuristic: Option<Vec<f64>>,
    pub candidates: Vec<Candidate>,
    pub waypoints: Vec<Waypoint>,
    /// `(from, to, seconds)` for every ordered pair of distinct waypoints.
    pub fly: Vec<(usize, usize, f64)>,
    pub quad: Option<QuadNumbers>,
}

/// Why a mission cannot be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MissionError {
    #[error("invalid setting: {0}")]
    Config(String),
    #[error("no road within {0:.0} m of the last known position")]
    NoRoadAtLkp(f64),
    #[error("none of the {0} most populous places lies in the search sector and is reachable by road (try another --bearing or a wider sector)")]
    NoDestination(usize),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("no candidate search pattern could be placed")]
    NoCandidate,
}

/// The largest grid a mission may lay (cells).
pub const MAX_GRID_CELLS: usize = 25_000_000;
/// The largest particles × checkpoints product a mission may simulate.
pub const MAX_PARTICLE_SAMPLES: usize = 50_000_000;

fn check(cfg: &MissionConfig) -> Result<(), MissionError> {
    let bad = |m: &str| Err(MissionError::Config(m.to_string()));
    if !(cfg.delta.is_finite() && cfg.delta >= 10.0) {
        return bad("cell size δ must be at least 10 m");
    }
    if cfg.particles == 0 || cfg.particles > 10_000_000 {
        return bad("particles must be between 1 and 10,000,000");
    }
    if cfg.checkpoints == 0 || cfg.checkpoints > 1000 {
        return bad("checkpoints must be between 1 and 1000");
    }
    if cfg.particles.saturating_mul(cfg.checkpoints + 1) > MAX_PARTICLE_SAMPLES {
        return bad("particles x (checkpoints + 1) must stay under 50,000,000");
    }
    if !(cfg.spacing.is_finite() && cfg.spacing > 0.0) {
        return bad("checkpoint spacing must be positive");
    }
    if !(cfg.bearing_deg.is_finite() && cfg.half_angle_deg > 0.0 && cfg.half_angle_deg <= 180.0) {
        return bad("bearing must be finite and the half-angle in (0, 180]");
    }
    if !(cfg.profile.speed.is_finite() && cfg.profile.speed > 0.0) {
        return bad("vehicle speed must be positive");
    }
    let pp = &cfg.profile.patterns;
    if !(1..=100).contains(&pp.turns) || !(2..=1000).contains(&pp.legs) {
        return bad("turns must be in 1..=100 and legs in 2..=1000");
    }
    if [
        pp.small_radius,
        pp.large_radius,
        pp.small_side,
        pp.large_side,
    ]
    .iter()
    .any(|&x| !(x.is_finite() && x > 0.0))
    {
        return bad("pattern sizes must be positive");
    }
    if cfg.max_patterns == 0 {
        return bad("at least one pattern is needed");
    }
    Ok(())
}

fn round_to(x: f64, places: i32) -> f64 {
    let f = 10f64.powi(places);
    (x * f).round() / f
}

/// Runs the pipeline.
pub fn generate(map: &Map, cfg: &MissionConfig) -> Result<Mission, MissionError> {
    check(cfg)?;
    let projection = Projection::new(cfg.lkp.lat, cfg.lkp.lon);
    let pmap = PlaneMap::new(map, projection);
    let lkp = projection.forward(cfg.lkp.lat, cfg.lkp.lon);
    let horizon = cfg.horizon();
    // The sector radius: as far as the target can get at the fastest road speed.
    let radius = horizon * pmap.max_road_speed().max(1.0);
    let sector = Sector::from_bearing(lkp, cfg.bearing_deg, cfg.half_angle_deg, radius);
    let cells = Grid::over(&sector, cfg.delta).len();
    if cells > MAX_GRID_CELLS {
        return Err(MissionError::Config(format!(
            "the grid would have {cells} cells (sector radius {:.0} km at δ = {} m); the limit is {MAX_GRID_CELLS}: use a larger --delta or a shorter horizon",
            radius / 1000.0,
            cfg.delta
        )));
    }
    let graph = RoadGraph::build(&pmap, &sector, cfg.delta);
    let snap = 5.0 * cfg.delta;
    let source = graph
        .nearest_node(lkp, snap)
        .ok_or(MissionError::NoRoadAtLkp(snap))?;
    let tree = PathTree::new(&graph, source);
    let terrain = graph.grid.terrain_raster(&pmap);
    let dests: Vec<(String, u32, f64)> = map
        .most_populous(cfg.destinations)
        .into_iter()
        .filter_map(|p| {
            let pos = projection.forward(p.pos.lat, p.pos.lon);
            if !sector.contains(pos) {
                return None;
            }
            let n = graph.nearest_node(pos, snap)?;
            (n != source && tree.reaches(n)).then(|| (p.name.clone(), n, 1.0))
        })
        .collect();
    if dests.is_empty() {
        return Err(MissionError::NoDestination(cfg.destinations));
    }
    let simulation = Simulation::new(&graph, &tree, &dests)?;
    let times = checkpoints(horizon, cfg.checkpoints);
    let p = &cfg.profile.patterns;
    let rep = if cfg.vehicle.is_quadcopter() {
        Repertoire::Quadcopter
    } else {
        Repertoire::Uav
    };
    let lkp_centre = graph.node_centre(source);

    // Pattern centres.
    let mut centres: Vec<(Point, Option<usize>)> = Vec::new();
    let (marginals, heur) = match cfg.pd {
        PdSource::Mcs => {
            let m = simulation.run(cfg.seed, cfg.particles, &times);
            let sep = 2.0 * p.large_radius;
            for k in 0..times.len() {
                for n in m.modes(k, cfg.modes_per_checkpoint.max(1), |a, b| {
                    graph.node_centre(a).dist(graph.node_centre(b)) >= sep
                }) {
                    centres.push((graph.node_centre(n), Some(k)));
                }
            }
            (Some(m), None)
        }
        PdSource::Heuristic => {
            let w = heuristic::heuristic_map(&terrain, &graph, lkp, radius, 2.0 * cfg.delta);
            centres.push((lkp_centre, Some(0)));
            for c in heuristic::pick_centres(&graph, &w, cfg.checkpoints, 2.0 * p.small_radius) {
                centres.push((graph.grid.centre(c), None));
            }
            (None, Some(w))
        }
    };
    let placer = candidates::Placer {
        map: &pmap,
        graph: &graph,
        repertoire: rep,
        params: p,
        lkp,
        sector_radius: radius,
        heading: sector.axis,
    };
    let mut shapes: Vec<(Shape, Size, Option<usize>)> = Vec::new();
    for (c, k) in centres {
        // A centre inside an earlier pattern's circle covers the same ground.
        let reach = match placer.size(c) {
            Size::Small => p.small_radius,
            Size::Large => p.large_radius,
        };
        if shapes.iter().any(|s| s.0.centre.dist(c) < reach) {
            continue;
        }
        let (shape, size) = placer.place(c);
        shapes.push((shape, size, k));
    }
    // Contour patterns round the obstacles with the most predicted traffic.
    let mut contours: Vec<(f64, Shape)> = Vec::new();
    for ob in &pmap.obstacles {
        if !ob.polygon.iter().any(|&v| sector.contains(v)) {
            continue;
        }
        let shape = patterns::contour(&ob.polygon, p.contour_margin, lkp);
        let cov = reward::covered_cells(&graph.grid, &shape);
        if shape.length() > 4.0 * p.large_side {
            continue;
        }
        // The share of targets whose route passes the obstacle (MCS), or
        // the heuristic weight round it.
        let mass: f64 = match &heur {
            None => {
                let nodes: std::collections::HashSet<u32> = cov
                    .iter()
                    .map(|&c| graph.cell_node[c])
                    .filter(|&n| n != u32::MAX)
                    .collect();
                simulation
                    .destinations
                    .iter()
                    .filter(|d| d.path.iter().any(|n| nodes.contains(n)))
                    .map(|d| d.prior)
                    .sum()
            }
            Some(w) => cov.iter().map(|&c| w[c]).sum(),
        };
        if mass > 0.0 {
            contours.push((mass, shape));
        }
    }
    contours.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, s) in contours.into_iter().take(cfg.max_contours) {
        shapes.push((s, Size::Large, None));
    }

    // Localisation field (quadcopter): built-up cells and the take-off cell.
    let good: Vec<bool> = (0..graph.grid.len())
        .map(|c| c as u32 == graph.node_cell[source as usize] || terrain[c].is_built_up())
        .collect();
    let loc_dist = if cfg.vehicle.is_quadcopter() {
        reward::localisation_distance(&graph.grid, &good)
    } else {
        Vec::new()
    };
    let rate = if cfg.vehicle.is_quadcopter() {
        100.0 / cfg.profile.endurance
            * if cfg.profile.wind == Wind::Strong {
                1.25
            } else {
                1.0
            }
    } else {
        0.0
    };

    // Windows, rewards, battery, confusion.
    struct Raw {
        shape: Shape,
        size: Size,
        k: Option<usize>,
        covered: Vec<usize>,
        presence: (f64, f64),
        stats: Option<(f64, f64)>,
        sum_rw: f64,
        p_d: f64,
        duration: f64,
    }
    let mut raws: Vec<Raw> = Vec::new();
    for (shape, size, k) in shapes {
        let covered = reward::covered_cells(&graph.grid, &shape);
        let Some(presence) = reward::presence(&graph, &tree, &covered) else {
            continue;
        };
        let stats = reward::passage_stats(&simulation, &graph, shape.centre, &covered);
        let sum_rw = covered
            .iter()
            .map(|&c| reward::cell_reward(&graph, c, lkp))
            .sum();
        let p_d = reward::detection_probability(&pmap, &terrain, &covered, shape.centre);
        let duration = (shape.length() / cfg.profile.speed).ceil().max(1.0);
        raws.push(Raw {
            shape,
            size,
            k,
            covered,
            presence,
            stats,
            sum_rw,
            p_d,
            duration,
        });
    }
    if raws.is_empty() {
        return Err(MissionError::NoCandidate);
    }
    let f = raws.iter().map(|r| r.sum_rw).fold(0.0, f64::max).max(1e-12);
    // Keep the pattern at the LKP, then the contours, then the most rewarding.
    let score = |r: &Raw| r.p_d * r.sum_rw / f;
    let mut order: Vec<usize> = (0..raws.len()).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (&raws[a], &raws[b]);
        let rank = |r: &Raw| (r.k == Some(0), r.shape.kind == PatternKind::Contour);
        rank(rb)
            .cmp(&rank(ra))
            .then(score(rb).total_cmp(&score(ra)))
            .then(a.cmp(&b))
    });
    order.truncate(cfg.max_patterns);
    order.sort_unstable();

    let mut waypoints = vec![Waypoint {
        name: "origin".into(),
        pos: lkp,
        localisation: true,
    }];
    let mut counters: std::collections::BTreeMap<&'static str, usize> = Default::default();
    let mut cands = Vec::new();
    for i in order {
        let r = &raws[i];
        let short = r.shape.kind.short();
        let num = counters.entry(short).or_insert(0);
        *num += 1;
        let name = format!("{short}{num}");
        let entry = waypoints.len();
        let same = r.shape.entry().dist(r.shape.exit()) < 1.0;
        waypoints.push(Waypoint {
            name: if same {
                format!("{name}se")
            } else {
                format!("{name}s")
            },
            pos: r.shape.entry(),
            localisation: false,
        });
        let exit = if same {
            entry
        } else {
            waypoints.push(Waypoint {
                name: format!("{name}e"),
                pos: r.shape.exit(),
                localisation: false,
            });
            entry + 1
        };
        let (a, b) = r.presence;
        let (mu, sigma) = r.stats.unwrap_or(((a + b) / 2.0, (b - a) / 4.0));
        let p_a = r.sum_rw / f;
        let peak = round_to(r.p_d * p_a, 4);
        let open = a.floor().max(0.0);
        let close = (b + r.duration).ceil();
        let passage = reward::Passage {
            a: open,
            b,
            mu,
            sigma,
        };
        let steps = reward::reward_steps(peak, &passage, r.duration, cfg.lift, cfg.steps)
            .into_iter()
            .map(|(t, v)| (t.round(), round_to(v, 4)))
            .collect();
        let battery = round_to(r.duration * rate, 2);
        let confusion = round_to(
            reward::pattern_confusion(&loc_dist, &r.covered, cfg.profile.confusion_per_cell),
            2,
        );
        cands.push(Candidate {
            name,
            shape: r.shape.clone(),
            size: r.size,
            checkpoint: r.k,
            covered: r.covered.clone(),
            duration: r.duration,
            presence: r.presence,
            active: (open, close),
            p_d: r.p_d,
            p_a,
            reward: peak,
            steps,
            battery,
            confusion,
            entry,
            exit,
        });
    }
    // Quadcopter: localisation waypoints at the good cells nearest the patterns.
    let mut quad = None;
    if cfg.vehicle.is_quadcopter() {
        let mut lps: Vec<usize> = Vec::new();
        for c in &cands {
            let best = graph
                .grid
                .cells_within(c.shape.centre, 5.0 * p.large_radius)
                .into_iter()
                .filter(|&x| terrain[x].is_built_up())
                .min_by(|&x, &y| {
                    graph
                        .grid
                        .centre(x)
                        .dist(c.shape.centre)
                        .total_cmp(&graph.grid.centre(y).dist(c.shape.centre))
                        .then(x.cmp(&y))
                });
            if let Some(x) = best {
                let pos = graph.grid.centre(x);
                if !lps.contains(&x)
                    && waypoints.iter().all(|w| w.pos.dist(pos) > cfg.delta)
                    && lps.len() < 3
                {
                    lps.push(x);
                    waypoints.push(Waypoint {
                        name: format!("lp{}", lps.len()),
                        pos,
                        localisation: true,
                    });
                }
            }
        }
        let mut conf: Vec<f64> = cands.iter().map(|c| c.confusion).collect();
        conf.sort_by(f64::total_cmp);
        let median = conf.get(conf.len() / 2).copied().unwrap_or(0.0);
        let max_confusion = cfg
            .profile
            .max_confusion
            .unwrap_or(round_to((2.0 * median).max(1.0), 2));
        quad = Some(QuadNumbers {
            capacity: 100.0,
            rate,
            takeoff_battery: round_to(cfg.profile.takeoff * rate * 1.5, 2),
            land_battery: round_to(cfg.profile.land * rate, 2),
            hover_battery: round_to(cfg.profile.hover * rate, 2),
            relocalise_battery: round_to(cfg.profile.relocalise * rate, 2),
            max_confusion,
        });
    }
    let mut fly = Vec::new();
    for (i, a) in waypoints.iter().enumerate() {
        for (j, b) in waypoints.iter().enumerate() {
            if i != j {
                fly.push((
                    i,
                    j,
                    (a.pos.dist(b.pos) / cfg.profile.speed).ceil().max(1.0),
                ));
            }
        }
    }
    Ok(Mission {
        config: cfg.clone(),
        map: pmap,
        lkp,
        sector,
        graph,
        tree,
        source,
        simulation,
        marginals,
        heuristic: heur,
        candidates: cands,
        waypoints,
        fly,
        quad,
    })
}

impl Mission {
    /// Marks a pattern kind for the PDDL type name.
    pub fn pddl_type(&self, c: &Candidate) -> &'static str {
        match (self.config.vehicle, c.shape.kind, c.size) {
            (Vehicle::Uav, PatternKind::Contour, _) => "patrol",
            (
                Vehicle::Uav,
                PatternKind::Spiral | PatternKind::ExpandingSquare | PatternKind::Sector,
                _,
            ) => "spiral",
            (Vehicle::Uav, _, Size::Small) => "smallLawnmower",
            (Vehicle::Uav, _, Size::Large) => "largeLawnmower",
            (_, PatternKind::ParallelTrack, _) => "pts",
            (_, PatternKind::CreepingLine, _) => "cls",
            (_, PatternKind::ExpandingSquare | PatternKind::Spiral, _) => "ess",
            (_, PatternKind::Sector, _) => "ss",
            (_, PatternKind::Contour, _) => "cs",
        }
    }
}
