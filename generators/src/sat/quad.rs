//! The vehicle's costs: pattern durations, the quadcopter's battery use,
//! its confusion field and localisation waypoints (Sect. 7.3 of the paper).

use super::config::{Localisation, MissionConfig, Wind};
use super::mission::{round_to, Candidate, QuadNumbers, SearchArea, Waypoint};
use super::patterns::Shape;
use super::reward;
use crate::geom::dist_to_segment;

/// Battery use in percent of a full charge per second of flight (0 for the UAV).
pub fn battery_rate(cfg: &MissionConfig) -> f64 {
    if !cfg.vehicle.is_quadcopter() {
        return 0.0;
    }
    let wind = if cfg.profile.wind == Wind::Strong {
        1.25
    } else {
        1.0
    };
    100.0 / cfg.profile.endurance * wind
}

/// A pattern's duration, whole seconds: measured (Table 7) when the profile
/// has a figure for its kind, else its path length at the vehicle's speed.
pub fn pattern_duration(cfg: &MissionConfig, shape: &Shape) -> f64 {
    if let Some(m) = cfg.profile.measured_pattern(shape.kind) {
        return m.0;
    }
    (shape.length() / cfg.profile.speed).ceil().max(1.0)
}

/// A pattern's battery use, percent: measured when the profile has it, else
/// its duration at the battery rate.
pub fn pattern_battery(cfg: &MissionConfig, shape: &Shape, duration: f64) -> f64 {
    if !cfg.vehicle.is_quadcopter() {
        return 0.0;
    }
    if let Some(m) = cfg.profile.measured_pattern(shape.kind) {
        return m.1;
    }
    round_to(duration * battery_rate(cfg), 2)
}

/// Distance in grid steps from each cell to the nearest cell where the
/// quadcopter localises well (quadcopter only; empty for the UAV).
pub struct LocalisationField {
    good: Vec<bool>,
    distance: Vec<u32>,
}

impl LocalisationField {
    /// Good cells: the take-off cell, plus built-up terrain (outdoors) or
    /// the cells near the walls and obstacles (indoors).
    pub fn new(cfg: &MissionConfig, area: &SearchArea) -> LocalisationField {
        if !cfg.vehicle.is_quadcopter() {
            return LocalisationField {
                good: Vec::new(),
                distance: Vec::new(),
            };
        }
        let grid = &area.graph.grid;
        let take_off = area.graph.node_cell[area.source as usize] as usize;
        let good: Vec<bool> = (0..grid.len())
            .map(|c| {
                c == take_off
                    || match cfg.profile.localisation {
                        Localisation::BuiltUp => area.terrain[c].is_built_up(),
                        Localisation::NearFeatures(range) => {
                            let p = grid.centre(c);
                            let near = |line: &[crate::geom::Point], closed: bool| {
                                let n = line.len();
                                let segs = if closed { n } else { n.saturating_sub(1) };
                                (0..segs).any(|i| {
                                    dist_to_segment(p, line[i], line[(i + 1) % n]) <= range
                                })
                            };
                            area.map.coast.iter().any(|l| near(l, false))
                                || area.map.obstacles.iter().any(|o| near(&o.polygon, true))
                        }
                    }
            })
            .collect();
        LocalisationField {
            distance: reward::localisation_distance(grid, &good),
            good,
        }
    }

    /// A pattern's confusion `Σ J · dist(cell, good)` over its cells.
    pub fn confusion(&self, cfg: &MissionConfig, covered: &[usize]) -> f64 {
        round_to(
            reward::pattern_confusion(&self.distance, covered, cfg.profile.confusion_per_cell),
            2,
        )
    }
}

/// The quadcopter's battery and confusion numbers, and up to three
/// re-localisation waypoints at the good cells nearest the patterns
/// (appended to `waypoints`); `None` for the UAV.
pub fn quad_numbers(
    cfg: &MissionConfig,
    area: &SearchArea,
    field: &LocalisationField,
    cands: &[Candidate],
    waypoints: &mut Vec<Waypoint>,
) -> Option<QuadNumbers> {
    if !cfg.vehicle.is_quadcopter() {
        return None;
    }
    let grid = &area.graph.grid;
    let p = &cfg.profile.patterns;
    let good = |x: usize| field.good.get(x).copied().unwrap_or(false);
    let mut lps: Vec<usize> = Vec::new();
    for c in cands {
        let best = grid
            .cells_within(c.shape.centre, 5.0 * p.large_radius)
            .into_iter()
            .filter(|&x| good(x))
            .min_by(|&x, &y| {
                grid.centre(x)
                    .dist(c.shape.centre)
                    .total_cmp(&grid.centre(y).dist(c.shape.centre))
                    .then(x.cmp(&y))
            });
        if let Some(x) = best {
            let pos = grid.centre(x);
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
    let rate = battery_rate(cfg);
    let prof = &cfg.profile;
    Some(QuadNumbers {
        capacity: 100.0,
        rate,
        takeoff_battery: prof
            .measured
            .as_ref()
            .map_or(round_to(prof.takeoff * rate * 1.5, 2), |m| {
                m.takeoff_battery
            }),
        land_battery: prof
            .measured
            .as_ref()
            .map_or(round_to(prof.land * rate, 2), |m| m.land_battery),
        hover_battery: round_to(prof.hover * rate, 2),
        relocalise_battery: round_to(prof.relocalise * rate, 2),
        max_confusion,
    })
}
