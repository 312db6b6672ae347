//! The baseline probability map of Bernardini et al. (2013), used by the
//! paper's "plan-based policy without MCS" (Sect. 8.1.2): hand-built from
//! road density, terrain and a linear decay with the distance from the LKP,
//! ignoring the target's motion model.

use super::grid::RoadGraph;
use crate::geom::Point;
use crate::map::Terrain;

/// The heuristic weight of every in-sector cell:
/// `density · p_d(terrain) · max(0, 1 - d/R)`, where density counts the
/// roads crossing the cells within `smooth` metres of the cell. Normalised
/// to sum to 1 (all zeros when no road is in the sector).
pub fn heuristic_map(
    terrain: &[Terrain],
    g: &RoadGraph,
    lkp: Point,
    radius: f64,
    smooth: f64,
) -> Vec<f64> {
    let grid = &g.grid;
    let mut w: Vec<f64> = (0..grid.len())
        .map(|c| {
            if !g.in_sector[c] {
                return 0.0;
            }
            let p = grid.centre(c);
            let decay = (1.0 - p.dist(lkp) / radius.max(1.0)).max(0.0);
            if decay <= 0.0 {
                return 0.0;
            }
            let density: f64 = grid
                .cells_within(p, smooth)
                .iter()
                .map(|&n| g.roads_per_cell[n] as f64)
                .sum();
            if density <= 0.0 {
                return 0.0;
            }
            density * terrain.get(c).map_or(0.0, |t| t.detection_probability()) * decay
        })
        .collect();
    let total: f64 = w.iter().sum();
    if total > 0.0 {
        w.iter_mut().for_each(|x| *x /= total);
    }
    w
}

/// Greedy pattern centres from a weight map: the heaviest cell, then the
/// heaviest cell at least `min_sep` from every chosen one, up to `count`.
pub fn pick_centres(g: &RoadGraph, weights: &[f64], count: usize, min_sep: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..weights.len()).filter(|&c| weights[c] > 0.0).collect();
    order.sort_by(|&a, &b| weights[b].total_cmp(&weights[a]).then(a.cmp(&b)));
    let mut out: Vec<usize> = Vec::new();
    for c in order {
        if out.len() >= count {
            break;
        }
        let p = g.grid.centre(c);
        if out.iter().all(|&o| g.grid.centre(o).dist(p) >= min_sep) {
            out.push(c);
        }
    }
    out
}
