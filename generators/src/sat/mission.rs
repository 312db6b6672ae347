//! A whole SaT mission: the pipeline from map to candidate patterns with
//! windows, rewards, battery and confusion, and the waypoints the PDDL
//! problem names. [`generate`] runs the steps in order; each step is its own
//! function below.

use super::candidates::{self, Repertoire, Size};
pub use super::config::{
    MarginalCount, MissionConfig, PdSource, Profile, RewardShape, Vehicle, Wind,
};
use super::grid::{Grid, RoadGraph, Sector};
use super::heuristic;
use super::mcs::{checkpoints, Marginals, SimError, Simulation};
use super::paths::PathTree;
use super::patterns::{self, PatternKind, Shape};
use super::quad;
use super::reward;
use crate::geom::{Point, Projection};
use crate::map::{Map, PlaneMap, Terrain};

/// A candidate search pattern with everything the problem file states.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    pub name: String,
    /// The geometry; `shape.path` is the flight path, entry first.
    pub shape: Shape,
    pub size: Size,
    /// The checkpoint whose most probable cell is the centre (`None`: contour or heuristic).
    pub checkpoint: Option<usize>,
    /// For a stream candidate: the destination whose particles' most
    /// probable cell is the centre (index into the simulation's destinations).
    pub stream: Option<usize>,
    pub covered: Vec<usize>,
    /// Flight time, whole seconds.
    pub duration: f64,
    /// When the target may be in the area (earliest, latest arrival), problem time.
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

impl Candidate {
    /// The pattern's flight path, points in the order flown (entry first).
    pub fn path(&self) -> &[Point] {
        &self.shape.path
    }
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
    /// The Monte Carlo model of the target's journeys; `None` only for a
    /// hand-built baseline mission whose sector holds none of the places
    /// (the baseline reads no destination).
    pub simulation: Option<Simulation>,
    pub marginals: Option<Marginals>,
    pub heuristic: Option<Vec<f64>>,
    pub candidates: Vec<Candidate>,
    pub waypoints: Vec<Waypoint>,
    /// `(from, to, seconds)` for every ordered pair of distinct waypoints.
    pub fly: Vec<(usize, usize, f64)>,
    pub quad: Option<QuadNumbers>,
}

impl Mission {
    /// The mission clock at the problem's time 0 (`loss_time + since_loss`):
    /// add it to a plan's times to get mission-clock times.
    pub fn plan_start(&self) -> f64 {
        self.config.loss_time + self.config.since_loss
    }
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
    if !(cfg.delta.is_finite() && cfg.delta >= 0.1) {
        return bad("cell size δ must be at least 0.1 m");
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
    if !(cfg.since_loss.is_finite() && cfg.since_loss >= 0.0 && cfg.loss_time.is_finite()) {
        return bad("the loss time must be finite and the time since the loss non-negative");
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

pub(crate) fn round_to(x: f64, places: i32) -> f64 {
    let f = 10f64.powi(places);
    (x * f).round() / f
}

/// The search area: the map projected at the LKP, the sector, the road
/// graph on its δ-grid and the shortest paths from the LKP's cell.
pub struct SearchArea {
    pub map: PlaneMap,
    pub lkp: Point,
    pub sector: Sector,
    pub graph: RoadGraph,
    pub source: u32,
    pub tree: PathTree,
    pub terrain: Vec<Terrain>,
}

impl SearchArea {
    /// Lays the sector (radius: as far as the target can get at the fastest
    /// road speed by the last checkpoint) and the road graph over it.
    pub fn lay(map: &Map, cfg: &MissionConfig) -> Result<SearchArea, MissionError> {
        let projection = Projection::new(cfg.lkp.lat, cfg.lkp.lon);
        let pmap = PlaneMap::new(map, projection);
        let lkp = projection.forward(cfg.lkp.lat, cfg.lkp.lon);
        let radius = (cfg.reach_time() * pmap.max_road_speed().max(1e-3))
            .min(cfg.max_radius.unwrap_or(f64::INFINITY));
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
        Ok(SearchArea {
            map: pmap,
            lkp,
            sector,
            graph,
            source,
            tree,
            terrain,
        })
    }

    /// The place's road node, when it lies in the sector within 5δ of a
    /// road that the LKP reaches (and is not the LKP's own cell).
    fn destination_node(&self, pos: Point, delta: f64) -> Option<u32> {
        if !self.sector.contains(pos) {
            return None;
        }
        let n = self.graph.nearest_node(pos, 5.0 * delta)?;
        (n != self.source && self.tree.reaches(n)).then_some(n)
    }
}

/// The destinations: the `n` most populous places of the area of operations
/// (in the sector and reachable by road), with equal priors (Sect. 8.1).
pub fn choose_destinations(
    map: &Map,
    cfg: &MissionConfig,
    area: &SearchArea,
) -> Result<Vec<(String, u32, f64)>, MissionError> {
    let projection = area.map.projection;
    let mut out: Vec<(String, u32, f64)> = Vec::new();
    for p in map.most_populous(map.places.len()) {
        if out.len() >= cfg.destinations {
            break;
        }
        let pos = projection.forward(p.pos.lat, p.pos.lon);
        if let Some(n) = area.destination_node(pos, cfg.delta) {
            // Two places in one cell are one destination.
            if out.iter().all(|d| d.1 != n) {
                out.push((p.name.clone(), n, 1.0));
            }
        }
    }
    if out.is_empty() {
        return Err(MissionError::NoDestination(cfg.destinations));
    }
    Ok(out)
}

/// The checkpoint times after the loss: `since_loss + k·spacing`, `k = 0..=n`.
pub fn checkpoint_times(cfg: &MissionConfig) -> Vec<f64> {
    checkpoints(cfg.horizon(), cfg.checkpoints)
        .into_iter()
        .map(|t| t + cfg.since_loss)
        .collect()
}

/// The probability map: Monte Carlo marginals, or the hand-built baseline.
pub enum Belief {
    Mcs(Marginals),
    Heuristic(Vec<f64>),
}

/// Runs the MCS or builds the baseline's map.
/// Without a simulation (no destination) the Monte Carlo map counts no particle.
pub fn predict(cfg: &MissionConfig, area: &SearchArea, sim: Option<&Simulation>) -> Belief {
    match cfg.pd {
        PdSource::Mcs => Belief::Mcs(match sim {
            Some(sim) => sim.run(
                cfg.seed,
                cfg.particles,
                &checkpoint_times(cfg),
                cfg.marginal,
            ),
            None => Marginals::empty(&checkpoint_times(cfg)),
        }),
        PdSource::Heuristic => Belief::Heuristic(heuristic::heuristic_map(
            &area.terrain,
            &area.graph,
            area.lkp,
            area.sector.radius,
            2.0 * cfg.delta,
        )),
    }
}

/// Why a pattern centre was chosen; sets its selection rank.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CentreRule {
    /// The most probable cell of checkpoint `k` (the paper's rule; `k = 0`
    /// is the LKP's cell).
    Checkpoint(usize),
    /// A further mode of checkpoint `k` (`modes_per_checkpoint > 1`).
    Mode(usize),
    /// The most probable cell of destination `d`'s particles at checkpoint
    /// `k`, with that cell's share of all particles.
    Stream { k: usize, d: usize, mass: f64 },
    /// A peak of the baseline's map (no checkpoint).
    Heuristic,
    /// Round an obstacle, with the traffic passing it.
    Contour(f64),
}

impl CentreRule {
    fn checkpoint(self) -> Option<usize> {
        match self {
            CentreRule::Checkpoint(k) | CentreRule::Mode(k) | CentreRule::Stream { k, .. } => {
                Some(k)
            }
            CentreRule::Heuristic | CentreRule::Contour(_) => None,
        }
    }
}

/// The pattern centres, in the order they are placed: per checkpoint its
/// most probable cell, then its other modes, then (on top of the paper's
/// rule) each destination stream's most probable cell away from the
/// stream's destination; for the baseline, the LKP and the map's peaks.
pub fn pattern_centres(
    cfg: &MissionConfig,
    area: &SearchArea,
    sim: Option<&Simulation>,
    belief: &Belief,
) -> Vec<(Point, CentreRule)> {
    let graph = &area.graph;
    let p = &cfg.profile.patterns;
    let mut centres = Vec::new();
    match belief {
        Belief::Mcs(m) => {
            let sep = 2.0 * p.large_radius;
            for k in 0..m.times.len() {
                let modes = m.modes(k, cfg.modes_per_checkpoint.max(1), |a, b| {
                    graph.node_centre(a).dist(graph.node_centre(b)) >= sep
                });
                for (i, n) in modes.into_iter().enumerate() {
                    let rule = if i == 0 {
                        CentreRule::Checkpoint(k)
                    } else {
                        CentreRule::Mode(k)
                    };
                    centres.push((graph.node_centre(n), rule));
                }
            }
            if cfg.stream_candidates {
                for k in 1..m.times.len() {
                    let destinations = sim.map_or(&[][..], |sim| &sim.destinations);
                    for (d, dest) in destinations.iter().enumerate() {
                        let best = m.streams[k][d]
                            .iter()
                            .filter(|e| e.0 != dest.node && e.0 != area.source)
                            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)));
                        if let Some(&(n, count)) = best {
                            let mass = count as f64 / m.particles.max(1) as f64;
                            centres.push((graph.node_centre(n), CentreRule::Stream { k, d, mass }));
                        }
                    }
                }
            }
        }
        Belief::Heuristic(w) => {
            centres.push((graph.node_centre(area.source), CentreRule::Checkpoint(0)));
            let count = cfg.max_patterns.saturating_sub(1 + cfg.max_contours).max(1);
            for c in heuristic::pick_centres(graph, w, count, 2.0 * p.small_radius) {
                centres.push((graph.grid.centre(c), CentreRule::Heuristic));
            }
        }
    }
    centres
}

/// A placed pattern with the rule that placed it.
pub struct Placed {
    pub shape: Shape,
    pub size: Size,
    pub rule: CentreRule,
}

/// Places a pattern at each centre (kind by density and terrain, size by
/// distance). The paper's per-checkpoint centres are all kept (an exact
/// repeat of a cell is the same pattern and is dropped); any other centre
/// inside an earlier pattern's circle covers the same ground and is skipped.
pub fn place_patterns(
    cfg: &MissionConfig,
    area: &SearchArea,
    centres: Vec<(Point, CentreRule)>,
) -> Vec<Placed> {
    let p = &cfg.profile.patterns;
    let placer = candidates::Placer {
        map: &area.map,
        graph: &area.graph,
        repertoire: if cfg.vehicle.is_quadcopter() {
            Repertoire::Quadcopter
        } else {
            Repertoire::Uav
        },
        params: p,
        lkp: area.lkp,
        sector_radius: area.sector.radius,
        heading: area.sector.axis,
    };
    let mut placed: Vec<Placed> = Vec::new();
    for (c, rule) in centres {
        let reach = match (rule, placer.size(c)) {
            (CentreRule::Checkpoint(_), _) => 1e-6,
            (_, Size::Small) => p.small_radius,
            (_, Size::Large) => p.large_radius,
        };
        if placed.iter().any(|s| s.shape.centre.dist(c) < reach) {
            continue;
        }
        let (shape, size) = placer.place(c);
        placed.push(Placed { shape, size, rule });
    }
    placed
}

/// Contour patterns round the obstacles in the sector whose outline is at
/// most four large sides long, with the share of targets whose route passes
/// them (MCS) or the baseline's weight round them; the `max_contours` with
/// the most traffic.
pub fn contour_patterns(
    cfg: &MissionConfig,
    area: &SearchArea,
    sim: Option<&Simulation>,
    belief: &Belief,
) -> Vec<Placed> {
    let p = &cfg.profile.patterns;
    let graph = &area.graph;
    let mut contours: Vec<(f64, Shape)> = Vec::new();
    for ob in &area.map.obstacles {
        if !ob.polygon.iter().any(|&v| area.sector.contains(v)) {
            continue;
        }
        let shape = patterns::contour(&ob.polygon, p.contour_margin, area.lkp);
        if shape.length() > 4.0 * p.large_side {
            continue;
        }
        let cov = reward::covered_cells(&graph.grid, &shape);
        let mass: f64 = match belief {
            Belief::Mcs(_) => {
                let nodes: std::collections::HashSet<u32> = cov
                    .iter()
                    .map(|&c| graph.cell_node[c])
                    .filter(|&n| n != u32::MAX)
                    .collect();
                sim.map_or(&[][..], |sim| &sim.destinations)
                    .iter()
                    .filter(|d| d.path.iter().any(|n| nodes.contains(n)))
                    .map(|d| d.prior)
                    .sum()
            }
            Belief::Heuristic(w) => cov.iter().map(|&c| w[c]).sum(),
        };
        if mass > 0.0 {
            contours.push((mass, shape));
        }
    }
    contours.sort_by(|a, b| b.0.total_cmp(&a.0));
    contours
        .into_iter()
        .take(cfg.max_contours)
        .map(|(mass, shape)| Placed {
            shape,
            size: Size::Large,
            rule: CentreRule::Contour(mass),
        })
        .collect()
}

/// A placed pattern with its window, passage time, `Σ rw`, `p_d` and duration.
pub struct Rated {
    pub placed: Placed,
    pub covered: Vec<usize>,
    /// Earliest and latest presence, seconds after the loss.
    pub presence: (f64, f64),
    /// Mean and deviation of the passage time, seconds after the loss.
    pub passage: (f64, f64),
    pub sum_rw: f64,
    pub p_d: f64,
    pub duration: f64,
}

/// Windows and reward ingredients. With the MCS the window runs from the
/// earliest to the latest arrival along the shortest paths and the passage
/// time follows the motion model; the baseline has no motion model and uses
/// the straight-line distance and the speed bounds only. Patterns the target
/// cannot reach, or whose window closes before the problem starts, go.
pub fn rate_patterns(
    cfg: &MissionConfig,
    area: &SearchArea,
    sim: Option<&Simulation>,
    placed: Vec<Placed>,
) -> Vec<Rated> {
    let graph = &area.graph;
    let (vmin, vmax) = area
        .map
        .roads
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
            (lo.min(r.vmin), hi.max(r.vmax))
        });
    let mut out = Vec::new();
    for pl in placed {
        let covered = reward::covered_cells(&graph.grid, &pl.shape);
        let duration = quad::pattern_duration(cfg, &pl.shape);
        let timing = match cfg.pd {
            PdSource::Mcs => reward::presence(graph, &area.tree, &covered).map(|presence| {
                let (a, b) = presence;
                let passage = sim
                    .and_then(|sim| reward::passage_stats(sim, graph, pl.shape.centre, &covered))
                    .unwrap_or(((a + b) / 2.0, (b - a) / 4.0));
                (presence, passage)
            }),
            PdSource::Heuristic => {
                reward::presence_by_distance(&graph.grid, &pl.shape, &covered, area.lkp, vmin, vmax)
            }
        };
        let Some((presence, passage)) = timing else {
            continue;
        };
        if presence.1 + duration < cfg.since_loss {
            continue;
        }
        let sum_rw = covered
            .iter()
            .map(|&c| reward::cell_reward(graph, c, area.lkp))
            .sum();
        let p_d =
            reward::detection_probability(&area.map, &area.terrain, &covered, pl.shape.centre);
        out.push(Rated {
            placed: pl,
            covered,
            presence,
            passage,
            sum_rw,
            p_d,
            duration,
        });
    }
    out
}

/// Keeps at most `max_patterns`, in this order of precedence: the pattern at
/// the LKP, the paper's per-checkpoint patterns (earliest first), the
/// contours, the baseline's peaks in their order, then the further modes and
/// the stream patterns by the share of particles at their centre. The kept
/// ones stay in placement order.
pub fn select_patterns(cfg: &MissionConfig, rated: Vec<Rated>) -> Vec<Rated> {
    let rank = |r: &Rated| -> (u8, f64) {
        match r.placed.rule {
            CentreRule::Checkpoint(0) => (0, 0.0),
            CentreRule::Checkpoint(k) => (1, k as f64),
            CentreRule::Contour(mass) => (2, -mass),
            CentreRule::Heuristic => (3, 0.0),
            CentreRule::Mode(k) => (4, k as f64),
            CentreRule::Stream { mass, .. } => (4, -mass),
        }
    };
    let mut order: Vec<usize> = (0..rated.len()).collect();
    order.sort_by(|&a, &b| {
        let (ra, rb) = (rank(&rated[a]), rank(&rated[b]));
        ra.0.cmp(&rb.0).then(ra.1.total_cmp(&rb.1)).then(a.cmp(&b))
    });
    order.truncate(cfg.max_patterns);
    order.sort_unstable();
    let mut keep = vec![false; rated.len()];
    for i in order {
        keep[i] = true;
    }
    rated
        .into_iter()
        .zip(keep)
        .filter_map(|(r, k)| k.then_some(r))
        .collect()
}

/// The reward steps of a pattern, in problem time.
fn reward_steps(
    cfg: &MissionConfig,
    r: &Rated,
    peak: f64,
    open: f64,
    close: f64,
) -> Vec<(f64, f64)> {
    let shift = cfg.since_loss;
    let passage = reward::Passage {
        a: open,
        b: r.presence.1 - shift,
        mu: r.passage.0 - shift,
        sigma: r.passage.1,
    };
    let steps = match cfg.reward_shape {
        RewardShape::Paper => reward::paper_steps(peak, &passage, r.duration, close),
        RewardShape::Gaussian => {
            reward::reward_steps(peak, &passage, r.duration, cfg.lift, cfg.steps)
        }
    };
    steps
        .into_iter()
        .map(|(t, v)| (t.round(), round_to(v, 4)))
        .collect()
}

/// Names the kept patterns, gives them entry and exit waypoints, and
/// computes `p_a` (normalised by the largest `Σ rw` among them), the
/// reward steps, the active window (problem time), battery and confusion.
pub fn price_candidates(
    cfg: &MissionConfig,
    area: &SearchArea,
    field: &quad::LocalisationField,
    rated: &[Rated],
) -> (Vec<Candidate>, Vec<Waypoint>) {
    let f = rated
        .iter()
        .map(|r| r.sum_rw)
        .fold(0.0, f64::max)
        .max(1e-12);
    let mut waypoints = vec![Waypoint {
        name: "origin".into(),
        pos: area.lkp,
        localisation: true,
    }];
    let mut counters: std::collections::BTreeMap<&'static str, usize> = Default::default();
    let mut cands = Vec::new();
    for r in rated {
        let shape = &r.placed.shape;
        let short = shape.kind.short();
        let num = counters.entry(short).or_insert(0);
        *num += 1;
        let name = format!("{short}{num}");
        let entry = waypoints.len();
        let same = shape.entry().dist(shape.exit()) < 1e-3 * cfg.delta.max(1.0);
        waypoints.push(Waypoint {
            name: if same {
                format!("{name}se")
            } else {
                format!("{name}s")
            },
            pos: shape.entry(),
            localisation: false,
        });
        let exit = if same {
            entry
        } else {
            waypoints.push(Waypoint {
                name: format!("{name}e"),
                pos: shape.exit(),
                localisation: false,
            });
            entry + 1
        };
        let shift = cfg.since_loss;
        let presence = (r.presence.0 - shift, r.presence.1 - shift);
        let p_a = r.sum_rw / f;
        let peak = round_to(r.p_d * p_a, 4);
        let open = presence.0.floor().max(0.0);
        let close = (presence.1 + r.duration).ceil().max(open + 1.0);
        let steps = reward_steps(cfg, r, peak, open, close);
        cands.push(Candidate {
            name,
            shape: shape.clone(),
            size: r.placed.size,
            checkpoint: r.placed.rule.checkpoint(),
            stream: match r.placed.rule {
                CentreRule::Stream { d, .. } => Some(d),
                _ => None,
            },
            covered: r.covered.clone(),
            duration: r.duration,
            presence,
            active: (open, close),
            p_d: r.p_d,
            p_a,
            reward: peak,
            steps,
            battery: quad::pattern_battery(cfg, shape, r.duration),
            confusion: field.confusion(cfg, &r.covered),
            entry,
            exit,
        });
    }
    (cands, waypoints)
}

/// Flight times (whole seconds, at least 1) between every ordered pair of
/// distinct waypoints at the vehicle's speed.
pub fn flight_times(waypoints: &[Waypoint], speed: f64) -> Vec<(usize, usize, f64)> {
    let mut fly = Vec::new();
    for (i, a) in waypoints.iter().enumerate() {
        for (j, b) in waypoints.iter().enumerate() {
            if i != j {
                fly.push((i, j, (a.pos.dist(b.pos) / speed).ceil().max(1.0)));
            }
        }
    }
    fly
}

/// The destinations and the Monte Carlo model of the journeys to them. The
/// hand-built baseline (`--pd heuristic`) reads no destination (Sect. 8.1), so
/// for it a sector without any of the places is no error: no simulation.
fn simulate(
    map: &Map,
    cfg: &MissionConfig,
    area: &SearchArea,
) -> Result<Option<Simulation>, MissionError> {
    let baseline = matches!(cfg.pd, PdSource::Heuristic);
    let simulation = choose_destinations(map, cfg, area)
        .and_then(|d| Ok(Simulation::new(&area.graph, &area.tree, &d)?));
    match simulation {
        Ok(sim) => Ok(Some(sim)),
        Err(MissionError::NoDestination(_) | MissionError::Sim(SimError::NoDestination))
            if baseline =>
        {
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

/// Runs the pipeline: search area, destinations, prediction, pattern
/// centres, placement, contours, windows and rewards, selection, naming and
/// pricing, the quadcopter's numbers, flight times.
pub fn generate(map: &Map, cfg: &MissionConfig) -> Result<Mission, MissionError> {
    check(cfg)?;
    let area = SearchArea::lay(map, cfg)?;
    let simulation = simulate(map, cfg, &area)?;
    let belief = predict(cfg, &area, simulation.as_ref());
    let centres = pattern_centres(cfg, &area, simulation.as_ref(), &belief);
    let mut placed = place_patterns(cfg, &area, centres);
    placed.extend(contour_patterns(cfg, &area, simulation.as_ref(), &belief));
    let rated = rate_patterns(cfg, &area, simulation.as_ref(), placed);
    if rated.is_empty() {
        return Err(MissionError::NoCandidate);
    }
    let kept = select_patterns(cfg, rated);
    let field = quad::LocalisationField::new(cfg, &area);
    let (candidates, mut waypoints) = price_candidates(cfg, &area, &field, &kept);
    let quad = quad::quad_numbers(cfg, &area, &field, &candidates, &mut waypoints);
    let fly = flight_times(&waypoints, cfg.profile.speed);
    let (marginals, heuristic) = match belief {
        Belief::Mcs(m) => (Some(m), None),
        Belief::Heuristic(w) => (None, Some(w)),
    };
    Ok(Mission {
        config: cfg.clone(),
        map: area.map,
        lkp: area.lkp,
        sector: area.sector,
        graph: area.graph,
        tree: area.tree,
        source: area.source,
        simulation,
        marginals,
        heuristic,
        candidates,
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
