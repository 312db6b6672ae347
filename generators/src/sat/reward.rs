//! Windows of opportunity, rewards and their time profile, and the
//! quadcopter's confusion (Sects. 7.3-7.4 of the paper).

use super::grid::{Grid, RoadGraph};
use super::mcs::Simulation;
use super::paths::PathTree;
use super::patterns::Shape;
use crate::geom::{point_in_polygon, Point};
use crate::map::{PlaneMap, Terrain};
use std::collections::VecDeque;

/// The grid cells whose centres lie inside a pattern's area.
pub fn covered_cells(grid: &Grid, shape: &Shape) -> Vec<usize> {
    let r = shape
        .area
        .iter()
        .map(|p| p.dist(shape.centre))
        .fold(0.0, f64::max);
    grid.cells_within(shape.centre, r + grid.delta)
        .into_iter()
        .filter(|&c| point_in_polygon(grid.centre(c), &shape.area))
        .collect()
}

/// When the target can be inside a pattern's area: from the earliest arrival
/// (every road at its maximum speed) to the latest (every road at its
/// minimum speed) over the covered road cells, along the shortest paths.
/// `None` when no covered cell is reachable by road.
pub fn presence(g: &RoadGraph, tree: &PathTree, covered: &[usize]) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &c in covered {
        let n = g.cell_node[c];
        if n != u32::MAX && tree.reaches(n) {
            lo = lo.min(tree.fast[n as usize]);
            hi = hi.max(tree.slow[n as usize]);
        }
    }
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// Mean and standard deviation of the time the target passes a pattern, from
/// the motion model: for each destination path through the area, the time
/// to reach the path's node nearest the centre is a sum of independent
/// `l/v`, `l` the edge length and `v ~ U[v_min, v_max]`; the result is the
/// prior-weighted mixture.
/// `None` when no destination path crosses the area.
pub fn passage_stats(
    sim: &Simulation,
    g: &RoadGraph,
    centre: Point,
    covered: &[usize],
) -> Option<(f64, f64)> {
    let inside: std::collections::HashSet<u32> = covered
        .iter()
        .filter_map(|&c| Some(g.cell_node[c]).filter(|&n| n != u32::MAX))
        .collect();
    let (mut w, mut m1, mut m2) = (0.0, 0.0, 0.0);
    for (di, dest) in sim.destinations.iter().enumerate() {
        let best = dest
            .path
            .iter()
            .enumerate()
            .filter(|(_, n)| inside.contains(n))
            .min_by(|a, b| {
                g.node_centre(*a.1)
                    .dist(centre)
                    .total_cmp(&g.node_centre(*b.1).dist(centre))
                    .then(a.0.cmp(&b.0))
            });
        let Some((k, _)) = best else { continue };
        let (mut mean, mut var) = (0.0, 0.0);
        for &(a, b, length) in sim.edges(di).iter().take(k) {
            let (em, var_e) = crossing_time_moments(length, a, b);
            mean += em;
            var += var_e;
        }
        w += dest.prior;
        m1 += dest.prior * mean;
        m2 += dest.prior * (var + mean * mean);
    }
    if w <= 0.0 {
        return None;
    }
    let mean = m1 / w;
    Some((mean, (m2 / w - mean * mean).max(0.0).sqrt()))
}

/// Mean and variance of `l/v` for `v ~ U[a, b]`.
pub fn crossing_time_moments(l: f64, a: f64, b: f64) -> (f64, f64) {
    let (em, e2) = if b - a > 1e-9 {
        (l * (b / a).ln() / (b - a), l * l / (a * b))
    } else {
        (l / a, l * l / (a * a))
    };
    (em, (e2 - em * em).max(0.0))
}

/// The window and passage time of the hand-built baseline, which has no
/// motion model (Sect. 8.1.2): only the straight-line distance from the LKP
/// and the speed bounds `[v_min, v_max]` of the map's roads. The target can
/// be in the area from `d_near / v_max` to `d_far / v_min` (`d_near`,
/// `d_far` the nearest and farthest covered cell centres; `d_near = 0` when
/// the area holds the LKP); it passes the centre at `d_c / v` with
/// `v ~ U[v_min, v_max]` (mean and deviation).
pub fn presence_by_distance(
    grid: &Grid,
    shape: &Shape,
    covered: &[usize],
    lkp: Point,
    vmin: f64,
    vmax: f64,
) -> Option<((f64, f64), (f64, f64))> {
    let centre = shape.centre;
    let (vmin, vmax) = (vmin.max(1e-3), vmax.max(vmin.max(1e-3)));
    let (mut near, mut far) = (f64::INFINITY, f64::NEG_INFINITY);
    for &c in covered {
        let d = grid.centre(c).dist(lkp);
        near = near.min(d);
        far = far.max(d);
    }
    if !near.is_finite() {
        return None;
    }
    if point_in_polygon(lkp, &shape.area) {
        near = 0.0;
    }
    let (mean, var) = crossing_time_moments(centre.dist(lkp), vmin, vmax);
    Some(((near / vmax, far / vmin), (mean, var.sqrt())))
}

/// The cell reward `rw(g) = (1 + rd) / (1 + d)`, `rd` the roads through the
/// cell and `d` the distance from the LKP in kilometres.
pub fn cell_reward(g: &RoadGraph, cell: usize, lkp: Point) -> f64 {
    let rd = g.roads_per_cell.get(cell).copied().unwrap_or(0) as f64;
    let d_km = g.grid.centre(cell).dist(lkp) / 1000.0;
    (1.0 + rd) / (1.0 + d_km)
}

/// The pattern's detection probability: the mean `p_d` of the terrain of its cells.
pub fn detection_probability(
    map: &PlaneMap,
    terrain: &[Terrain],
    covered: &[usize],
    centre: Point,
) -> f64 {
    if covered.is_empty() {
        return map.terrain_at(centre).detection_probability();
    }
    covered
        .iter()
        .map(|&c| {
            terrain
                .get(c)
                .copied()
                .unwrap_or(map.default_terrain)
                .detection_probability()
        })
        .sum::<f64>()
        / covered.len() as f64
}

/// When the target crosses a pattern: presence window `[a, b]`, passage time `mu ± sigma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Passage {
    pub a: f64,
    pub b: f64,
    pub mu: f64,
    pub sigma: f64,
}

/// The reward's time profile for a pattern of duration `dur` whose area the
/// target crosses during `[a, b]`, passing its centre at `mu ± sigma`: the
/// value of an action *ending* at `e` is the mean over `[e - dur, e]` of the
/// lifted Gaussian `lift + (1 - lift)·exp(-(t-mu)²/2σ²)` (zero outside
/// `[a, b]`), so it is offset by the duration (Fig. 9). The active window for
/// ends is `[a, b + dur]`, cut into `steps` equal steps whose values are the
/// profile's means over each step, scaled so that the highest is `peak`.
/// Returns `(start time, value)` per step.
pub fn reward_steps(
    peak: f64,
    passage: &Passage,
    dur: f64,
    lift: f64,
    steps: usize,
) -> Vec<(f64, f64)> {
    let Passage { a, b, mu, sigma } = *passage;
    let steps = steps.max(1);
    let sigma = sigma.max(1.0);
    let g = |t: f64| {
        if t < a || t > b {
            0.0
        } else {
            lift + (1.0 - lift) * (-(t - mu).powi(2) / (2.0 * sigma * sigma)).exp()
        }
    };
    let h = |e: f64| {
        let n = 32;
        (0..n)
            .map(|i| g(e - dur + dur * (i as f64 + 0.5) / n as f64))
            .sum::<f64>()
            / n as f64
    };
    let (lo, hi) = (a, b + dur);
    let width = (hi - lo) / steps as f64;
    let raw: Vec<(f64, f64)> = (0..steps)
        .map(|i| {
            let s = lo + width * i as f64;
            let n = 16;
            let v = (0..n)
                .map(|j| h(s + width * (j as f64 + 0.5) / n as f64))
                .sum::<f64>()
                / n as f64;
            (s, v)
        })
        .collect();
    let max = raw.iter().map(|r| r.1).fold(0.0, f64::max);
    raw.into_iter()
        .map(|(s, v)| (s, if max > 0.0 { peak * v / max } else { 0.0 }))
        .collect()
}

/// The paper's reward profile (Table 3, Figs. 8-9): over the whole active
/// window the reward is a base of half the peak; it is `peak` for searches
/// ending while the target is most likely inside, `[mu - sigma, mu + sigma]`
/// offset by half the duration (a search ending at `e` covers
/// `[e - dur, e]`, centred on `mu` when `e = mu + dur/2`), clipped to the
/// window `[open, close]`. Returns `(start time, value)` per step: base,
/// peak, base (the first or last dropped when the peak reaches the window's
/// edge).
pub fn paper_steps(peak: f64, passage: &Passage, dur: f64, close: f64) -> Vec<(f64, f64)> {
    let Passage { a, mu, sigma, .. } = *passage;
    let base = peak / 2.0;
    let sigma = sigma.max(1.0);
    let from = (mu - sigma + dur / 2.0).clamp(a, close);
    let to = (mu + sigma + dur / 2.0).clamp(from, close);
    let mut out = Vec::with_capacity(3);
    if from > a {
        out.push((a, base));
    }
    out.push((from, peak));
    if to < close {
        out.push((to, base));
    }
    out
}

/// For each grid cell, the grid distance (4-neighbour steps) to the nearest
/// good-localisation cell; `u32::MAX` when there is none.
pub fn localisation_distance(grid: &Grid, good: &[bool]) -> Vec<u32> {
    let mut dist = vec![u32::MAX; grid.len()];
    let mut q = VecDeque::new();
    for (c, &ok) in good.iter().enumerate().take(grid.len()) {
        if ok {
            dist[c] = 0;
            q.push_back(c);
        }
    }
    while let Some(c) = q.pop_front() {
        let (ix, iy) = grid.coords(c);
        let mut push = |n: usize| {
            if dist[n] == u32::MAX {
                dist[n] = dist[c] + 1;
                q.push_back(n);
            }
        };
        if ix > 0 {
            push(c - 1);
        }
        if ix + 1 < grid.nx {
            push(c + 1);
        }
        if iy > 0 {
            push(c - grid.nx);
        }
        if iy + 1 < grid.ny {
            push(c + grid.nx);
        }
    }
    dist
}

/// A pattern's confusion `c(σ) = Σ_{i∈σ} J·dist(i, I_g)`.
pub fn pattern_confusion(dist: &[u32], covered: &[usize], j: f64) -> f64 {
    covered
        .iter()
        .map(|&c| match dist.get(c) {
            Some(&d) if d != u32::MAX => j * d as f64,
            _ => 0.0,
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_peak_and_zero_outside() {
        let pass = Passage {
            a: 100.0,
            b: 900.0,
            mu: 400.0,
            sigma: 100.0,
        };
        let s = reward_steps(0.8, &pass, 200.0, 0.25, 4);
        assert_eq!(s.len(), 4);
        assert!((s[0].0 - 100.0).abs() < 1e-9);
        assert!((s[1].0 - 350.0).abs() < 1e-9);
        let max = s.iter().map(|x| x.1).fold(0.0, f64::max);
        assert!((max - 0.8).abs() < 1e-12);
        // The peak is near mu + dur/2 = 500, in step 2 (350-600).
        assert!((s[1].1 - 0.8).abs() < 1e-12, "{s:?}");
        assert!(s.iter().all(|x| x.1 > 0.0));
        assert!(s[3].1 < s[1].1);
    }

    #[test]
    fn paper_steps_are_base_peak_base() {
        let pass = Passage {
            a: 253.0,
            b: 1050.0,
            mu: 906.0,
            sigma: 73.0,
        };
        let s = paper_steps(0.723, &pass, 299.0, 1349.0);
        assert_eq!(s.len(), 3, "{s:?}");
        assert_eq!(s[0], (253.0, 0.3615));
        assert!((s[1].0 - (906.0 - 73.0 + 149.5)).abs() < 1e-9);
        assert_eq!(s[1].1, 0.723);
        assert!((s[2].0 - s[1].0 - 146.0).abs() < 1e-9);
        assert_eq!(s[2].1, 0.3615);
        // A peak at the window's start has no leading base step.
        let early = Passage { mu: 0.0, ..pass };
        let s = paper_steps(0.5, &early, 100.0, 1349.0);
        assert_eq!(s[0], (253.0, 0.5));
    }

    #[test]
    fn localisation_distance_is_bfs() {
        let g = Grid {
            origin: Point::new(0.0, 0.0),
            delta: 1.0,
            nx: 4,
            ny: 3,
        };
        let mut good = vec![false; 12];
        good[0] = true;
        let d = localisation_distance(&g, &good);
        assert_eq!(d[0], 0);
        assert_eq!(d[11], 3 + 2);
        assert!((pattern_confusion(&d, &[1, 11], 0.5) - 3.0).abs() < 1e-12);
    }
}
