//! The observer's belief: everything the executor asks of `generators`'
//! mission pipeline lives in this one module (the Monte Carlo simulation or
//! the hand-built distribution, the candidate patterns, the PDDL problem,
//! the fixed policy's pattern geometry), so a change of that API is adapted
//! here only.
//!
//! A mission is generated at the last known position (LKP); the plan is
//! dispatched `delay` seconds later (after the tracking of the predicted
//! position), from wherever the vehicle then is. With `mission.mission_start
//! = "plan"` (the paper) the mission's time 0 and first checkpoint are that
//! moment (the generators' `since_loss = delay`); with `"lkp"` it is the
//! LKP's time and the mission is shifted: windows and reward steps move
//! `delay` earlier. Either way patterns whose window has closed are dropped
//! and the `origin` waypoint moves to the vehicle.

use crate::config::{DestinationPool, MissionStart, RewardSource, SimConfig};
use generators::geom::{Point, Projection};
use generators::map::{LatLon, Map};
use generators::sat::emit;
use generators::sat::mission::{generate, Mission, MissionConfig, PdSource, Vehicle};
use generators::sat::patterns::{self, PatternKind};
use pddl::ast::{Domain, Problem};
use pddl::FileId;
use std::collections::BTreeMap;

/// Where the observer's probability map comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    /// Monte Carlo simulation (the paper's hybrid strategy).
    MonteCarlo,
    /// The hand-built map of Bernardini et al. (2013).
    Heuristic,
}

/// Which vehicle the mission is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Uav,
    QuadOperate,
    QuadRecharge,
}

/// What a belief is asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    pub platform: Platform,
    pub distribution: Distribution,
    pub lkp: LatLon,
    /// The target's observed bearing, degrees clockwise from north.
    pub bearing_deg: f64,
    pub seed: u64,
    /// Seconds from the LKP's time to the plan's time 0.
    pub delay: f64,
    /// The vehicle's position at the plan's time 0.
    pub start: LatLon,
    /// Quadcopter only: plan with strong-wind battery numbers.
    pub strong_wind: bool,
}

/// A pattern as the dispatcher flies it.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternInfo {
    /// Flight path in the world plane, entry first.
    pub path: Vec<Point>,
    /// Planned duration, seconds.
    pub duration: f64,
    /// Entry and exit waypoint names.
    pub entry: String,
    pub exit: String,
    /// When it may end, in plan time: `(open, close)`.
    pub window: (f64, f64),
    /// Its peak reward `p_d · p_a` (diagnostics).
    pub reward: f64,
    /// Quadcopter: the planned battery use and confusion.
    pub battery: f64,
    pub confusion: f64,
}

/// The planning problem the observer believes in, with the geometry the
/// dispatcher needs.
#[derive(Clone, Debug)]
pub struct Belief {
    pub domain: Domain,
    pub problem: Problem,
    /// The problem as text (for `--replay` and debugging).
    pub problem_text: String,
    /// Waypoint name (lowercase) -> world position.
    pub waypoints: BTreeMap<String, Point>,
    /// Localisation waypoints (quadcopter).
    pub localisation: Vec<String>,
    /// Pattern name (lowercase) -> geometry and numbers.
    pub patterns: BTreeMap<String, PatternInfo>,
    /// The mission, for pictures.
    pub mission: Mission,
    /// Quadcopter: maximum confusion, battery numbers of the plain manoeuvres.
    pub quad: Option<QuadPlanNumbers>,
}

/// The quadcopter numbers the plan assumes.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadPlanNumbers {
    pub max_confusion: f64,
    pub rate: f64,
    pub takeoff_time: f64,
    pub land_time: f64,
    pub hover_time: f64,
    pub relocalise_time: f64,
    pub recharge_time: f64,
    pub capacity: f64,
}

/// Why no belief could be formed.
#[derive(Debug, thiserror::Error)]
pub enum ObserverError {
    #[error("mission generation: {0}")]
    Mission(#[from] generators::sat::mission::MissionError),
    #[error("every candidate pattern's window closes before the plan starts")]
    NothingActive,
    #[error("the generated PDDL does not parse: {0}")]
    Pddl(String),
}

/// The problem name given to every generated problem: a name per seed would
/// add a symbol to the global interner at every re-plan.
const PROBLEM_NAME: &str = "sat-mission";

/// The `generators` settings of a request.
pub fn mission_config(req: &Request, cfg: &SimConfig) -> MissionConfig {
    let vehicle = match req.platform {
        Platform::Uav => Vehicle::Uav,
        Platform::QuadOperate => Vehicle::QuadOperate,
        Platform::QuadRecharge => Vehicle::QuadRecharge,
    };
    let mut m = MissionConfig::new(vehicle);
    m.lkp = req.lkp;
    m.bearing_deg = req.bearing_deg;
    m.half_angle_deg = cfg.mission.half_angle;
    m.seed = req.seed;
    if cfg.mission.mission_start == MissionStart::Plan {
        m.since_loss = req.delay.max(0.0);
    }
    m.particles = cfg.mission.particles;
    m.destinations = cfg.mission.destinations;
    m.spacing = cfg.mission.spacing;
    m.pd = match req.distribution {
        Distribution::MonteCarlo => PdSource::Mcs,
        Distribution::Heuristic => PdSource::Heuristic,
    };
    match req.platform {
        Platform::Uav => {
            m.checkpoints = cfg.mission.checkpoints;
            m.delta = cfg.world.cell;
            m.profile.speed = cfg.uav.cruise_speed;
        }
        Platform::QuadOperate | Platform::QuadRecharge => {
            m.profile.speed = cfg.quadcopter.speed;
            m.profile.endurance = cfg.quadcopter.endurance;
            m.profile.confusion_per_cell = cfg.quadcopter.confusion_per_cell;
            if req.strong_wind {
                m.profile.wind = generators::sat::mission::Wind::Strong;
            }
        }
    }
    m
}

/// Shifts a mission `delay` seconds later and moves `origin` to `start`
/// (both in the mission's plane). Returns false when no pattern stays usable.
fn shift(m: &mut Mission, delay: f64, start: Point) -> bool {
    m.candidates.retain(|c| c.active.1 - delay >= c.duration);
    if m.candidates.is_empty() {
        return false;
    }
    for c in &mut m.candidates {
        c.active = ((c.active.0 - delay).max(0.0), c.active.1 - delay);
        c.presence = (c.presence.0 - delay, c.presence.1 - delay);
        // The step in force at the new time 0 becomes the initial value.
        let mut steps: Vec<(f64, f64)> = Vec::with_capacity(c.steps.len());
        for &(t, v) in &c.steps {
            let t = t - delay;
            if t <= 0.0 {
                steps.clear();
                steps.push((0.0, v));
            } else {
                steps.push((t.round(), v));
            }
        }
        c.steps = steps;
    }
    if let Some(origin) = m.waypoints.first_mut() {
        origin.pos = start;
    }
    let speed = m.config.profile.speed;
    for f in &mut m.fly {
        let (a, b) = (m.waypoints[f.0].pos, m.waypoints[f.1].pos);
        f.2 = (a.dist(b) / speed).ceil().max(1.0);
    }
    true
}

/// Replaces each candidate's `p_a` by the belief's own probability under it
/// (`mission.reward = "belief"`, an experiment): the largest share of the
/// Monte Carlo particles on its covered cells over the checkpoints, or the
/// hand-built map's weight on them; normalised by the largest, the reward
/// steps rescaled to the new peak `p_d · p_a`.
fn reward_from_belief(m: &mut Mission) {
    let under = |covered: &[usize]| -> f64 {
        if let Some(marg) = &m.marginals {
            let nodes: std::collections::HashSet<u32> = covered
                .iter()
                .map(|&c| m.graph.cell_node[c])
                .filter(|&n| n != u32::MAX)
                .collect();
            marg.counts
                .iter()
                .map(|counts| {
                    counts
                        .iter()
                        .filter(|(n, _)| nodes.contains(n))
                        .map(|&(_, k)| k as f64)
                        .sum::<f64>()
                })
                .fold(0.0, f64::max)
        } else if let Some(w) = &m.heuristic {
            covered
                .iter()
                .map(|&c| w.get(c).copied().unwrap_or(0.0))
                .sum()
        } else {
            0.0
        }
    };
    let mass: Vec<f64> = m.candidates.iter().map(|c| under(&c.covered)).collect();
    let top = mass.iter().copied().fold(0.0, f64::max);
    if top <= 0.0 {
        return;
    }
    for (c, mass) in m.candidates.iter_mut().zip(mass) {
        let p_a = mass / top;
        let peak = ((c.p_d * p_a) * 1e4).round() / 1e4;
        let scale = if c.reward > 0.0 { peak / c.reward } else { 0.0 };
        for step in &mut c.steps {
            step.1 = ((step.1 * scale) * 1e4).round() / 1e4;
        }
        c.p_a = p_a;
        c.reward = peak;
    }
}

/// `map` with only its `n` most populous places: the generators take the
/// destinations from the places in the sector, so this makes them the
/// paper's fixed set (`mission.destination_pool = "map"`).
pub fn most_populous_only(map: &Map, n: usize) -> Map {
    let keep: Vec<_> = map.most_populous(n).into_iter().cloned().collect();
    Map {
        places: keep,
        ..map.clone()
    }
}

/// Generates, shifts and parses the observer's mission; `to_world` maps a
/// latitude/longitude into the world plane.
pub fn believe(
    map: &Map,
    req: &Request,
    cfg: &SimConfig,
    to_world: &Projection,
) -> Result<Belief, ObserverError> {
    let mcfg = mission_config(req, cfg);
    let pooled;
    let map = match cfg.mission.destination_pool {
        DestinationPool::Sector => map,
        DestinationPool::Map => {
            pooled = most_populous_only(map, cfg.mission.destinations);
            &pooled
        }
    };
    let mut mission = generate(map, &mcfg)?;
    if cfg.mission.reward == RewardSource::Belief {
        reward_from_belief(&mut mission);
    }
    let plane = mission.map.projection;
    let start = plane.forward(req.start.lat, req.start.lon);
    // A mission begun at the plan's start needs no shift in time.
    let delay = req.delay - mcfg.since_loss;
    if !shift(&mut mission, delay, start) {
        return Err(ObserverError::NothingActive);
    }
    // The mission as trees, no text round trip; checked before planning.
    let domain = emit::domain(mcfg.vehicle).clone();
    let problem = emit::problem_named(&mission, PROBLEM_NAME);
    check(&domain, &problem)?;
    let text = format!(
        "{}{}",
        emit::header(&mission, "tplan sim"),
        pddl::print::problem_to_string(&problem)
    );
    let world = |p: Point| {
        let (lat, lon) = plane.inverse(p);
        to_world.forward(lat, lon)
    };
    let waypoints = mission
        .waypoints
        .iter()
        .map(|w| (w.name.to_ascii_lowercase(), world(w.pos)))
        .collect();
    let localisation = mission
        .waypoints
        .iter()
        .filter(|w| w.localisation && mission.quad.is_some())
        .map(|w| w.name.to_ascii_lowercase())
        .collect();
    let patterns = mission
        .candidates
        .iter()
        .map(|c| {
            (
                c.name.to_ascii_lowercase(),
                PatternInfo {
                    path: c.shape.path.iter().map(|&p| world(p)).collect(),
                    duration: c.duration,
                    entry: mission.waypoints[c.entry].name.to_ascii_lowercase(),
                    exit: mission.waypoints[c.exit].name.to_ascii_lowercase(),
                    window: c.active,
                    reward: c.reward,
                    battery: c.battery,
                    confusion: c.confusion,
                },
            )
        })
        .collect();
    let quad = mission.quad.as_ref().map(|q| QuadPlanNumbers {
        max_confusion: q.max_confusion,
        rate: q.rate,
        takeoff_time: mcfg.profile.takeoff,
        land_time: mcfg.profile.land,
        hover_time: mcfg.profile.hover,
        relocalise_time: mcfg.profile.relocalise,
        recharge_time: mcfg.profile.recharge,
        capacity: q.capacity,
    });
    Ok(Belief {
        domain,
        problem,
        problem_text: text,
        waypoints,
        localisation,
        patterns,
        mission,
        quad,
    })
}

/// Parses and checks a domain and problem text (a mission read back from
/// its files).
pub fn parse(domain: &str, problem: &str) -> Result<(Domain, Problem), ObserverError> {
    let d = pddl::parse::parse_domain(domain, FileId(0))
        .map_err(|e| ObserverError::Pddl(first_message(&e)))?;
    let p = pddl::parse::parse_problem(problem, FileId(1))
        .map_err(|e| ObserverError::Pddl(first_message(&e)))?;
    check(&d, &p)?;
    Ok((d, p))
}

/// The checker's errors on a domain and problem, as an observer error.
fn check(d: &Domain, p: &Problem) -> Result<(), ObserverError> {
    let mut diags = pddl::check::check_domain(d);
    diags.extend(pddl::check::check_problem(d, p));
    if diags.has_errors() {
        return Err(ObserverError::Pddl(first_message(&diags)));
    }
    Ok(())
}

fn first_message(d: &pddl::Diagnostics) -> String {
    d.iter()
        .find(|x| x.severity == pddl::Severity::Error)
        .map(|x| x.message.clone())
        .unwrap_or_else(|| "invalid PDDL".to_string())
}

/// The Monte Carlo cells holding more than one particle, `(world position,
/// checkpoint)` (empty for the hand-built distribution).
pub fn particles(belief: &Belief, to_world: &Projection) -> Vec<(Point, usize)> {
    let m = &belief.mission;
    let Some(marginals) = &m.marginals else {
        return Vec::new();
    };
    let plane = m.map.projection;
    let mut out = Vec::new();
    for (k, counts) in marginals.counts.iter().enumerate() {
        for &(node, count) in counts {
            if count > 1 {
                let (lat, lon) = plane.inverse(m.graph.node_centre(node));
                out.push((to_world.forward(lat, lon), k));
            }
        }
    }
    out
}

/// The Monte Carlo marginals in the world plane: for each checkpoint, its
/// time after the LKP and every cell holding particles as `(centre, share
/// of the particles)` (empty for the hand-built distribution).
pub fn marginal_cells(belief: &Belief, to_world: &Projection) -> Vec<(f64, Vec<(Point, f64)>)> {
    let m = &belief.mission;
    let Some(marginals) = &m.marginals else {
        return Vec::new();
    };
    let plane = m.map.projection;
    let total = marginals.particles.max(1) as f64;
    marginals
        .counts
        .iter()
        .zip(&marginals.times)
        .map(|(counts, &time)| {
            let cells = counts
                .iter()
                .map(|&(node, count)| {
                    let (lat, lon) = plane.inverse(m.graph.node_centre(node));
                    (to_world.forward(lat, lon), count as f64 / total)
                })
                .collect();
            (time, cells)
        })
        .collect()
}

/// The mission picture of `generators` with `plan`'s route drawn on it:
/// `(svg, png)`.
pub fn mission_picture(
    belief: &Belief,
    plan: Option<&pddl::ast::Plan>,
) -> Result<(String, Vec<u8>), String> {
    use generators::sat::picture::{render_png, render_svg, FlownStep};
    let steps: Option<Vec<FlownStep>> = plan.map(|p| {
        p.steps
            .iter()
            .map(|s| FlownStep {
                action: s.action.as_str().to_string(),
                args: s.args.iter().map(|a| a.as_str().to_string()).collect(),
                start: s.time.unwrap_or(0.0),
                duration: s.duration.unwrap_or(0.0),
            })
            .collect()
    });
    let svg = render_svg(&belief.mission, steps.as_deref()).map_err(|e| e.to_string())?;
    let png = render_png(&belief.mission, steps.as_deref()).map_err(|e| e.to_string())?;
    Ok((svg, png))
}

/// The fixed policy's patterns in the world plane: a spiral round the LKP,
/// then a square lawnmower ahead of it along `bearing_deg`.
pub fn fixed_patterns(lkp: Point, bearing_deg: f64, cfg: &SimConfig) -> Vec<Vec<Point>> {
    let f = &cfg.fixed;
    let axis = (90.0 - bearing_deg).to_radians();
    let spiral = patterns::spiral(lkp, f.spiral_radius, f.spiral_turns, axis);
    let centre = lkp.polar(axis, f.lawnmower_side / 2.0);
    let mower = patterns::lawnmower(
        PatternKind::ParallelTrack,
        centre,
        f.lawnmower_side,
        f.lawnmower_side,
        axis,
        f.lawnmower_legs,
        spiral.exit(),
    );
    vec![spiral.path, mower.path]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::MissionStart;

    fn request(delay: f64) -> Request {
        let lkp = MissionConfig::new(Vehicle::Uav).lkp;
        Request {
            platform: Platform::Uav,
            distribution: Distribution::MonteCarlo,
            lkp,
            bearing_deg: 70.0,
            seed: 3,
            delay,
            start: lkp,
            strong_wind: false,
        }
    }

    #[test]
    fn the_first_checkpoint_is_the_plans_start() {
        let map = generators::map::scotland().expect("map");
        let mut cfg = SimConfig::builtin();
        cfg.mission.particles = 300;
        let to_world = Projection::new(55.9, -3.9);
        let req = request(210.0);
        assert_eq!(cfg.mission.mission_start, MissionStart::Plan);
        let plan = believe(&map, &req, &cfg, &to_world).expect("belief");
        let times = &plan.mission.marginals.as_ref().expect("mcs").times;
        // The checkpoints after the LKP: the plan's start, then every 150 s.
        assert_eq!(times[0], 210.0);
        assert_eq!(times[1], 360.0);
        assert!(plan.patterns.values().all(|p| p.window.0 >= 0.0));
        cfg.mission.mission_start = MissionStart::Lkp;
        let lkp = believe(&map, &req, &cfg, &to_world).expect("belief");
        let times = &lkp.mission.marginals.as_ref().expect("mcs").times;
        assert_eq!(times[0], 0.0);
        // Both are dispatched in plan time: every window opens at 0 or later.
        assert!(lkp.patterns.values().all(|p| p.window.0 >= 0.0));
        // The checkpoint-0 pattern: at the LKP for "lkp", ahead of it for "plan".
        let first = |b: &Belief| {
            b.mission
                .candidates
                .iter()
                .find(|c| c.checkpoint == Some(0))
                .map(|c| c.shape.centre.dist(b.mission.lkp))
        };
        assert!(first(&lkp).unwrap_or(0.0) < 1000.0, "{:?}", first(&lkp));
        assert!(first(&plan).is_some_and(|d| d > first(&lkp).unwrap_or(0.0)));
    }

    #[test]
    fn a_belief_reward_is_the_particle_share_under_the_pattern() {
        let map = generators::map::scotland().expect("map");
        let mut cfg = SimConfig::builtin();
        cfg.mission.particles = 300;
        cfg.mission.reward = RewardSource::Belief;
        let to_world = Projection::new(55.9, -3.9);
        let b = believe(&map, &request(210.0), &cfg, &to_world).expect("belief");
        let c = &b.mission.candidates;
        let top = c.iter().map(|c| c.p_a).fold(0.0, f64::max);
        assert!((top - 1.0).abs() < 1e-12, "{top}");
        for c in c {
            assert!((0.0..=1.0).contains(&c.p_a));
            let highest = c.steps.iter().map(|s| s.1).fold(0.0, f64::max);
            assert!(
                (highest - c.reward).abs() < 2e-4,
                "{}: {:?} {}",
                c.name,
                c.steps,
                c.reward
            );
            assert!((c.reward - c.p_d * c.p_a).abs() < 1e-4);
        }
    }
}
