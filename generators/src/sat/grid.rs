//! The search sector, the δ-grid laid over it and the road graph on the grid
//! cells (Sect. 5.1 of the paper).

use crate::geom::{point_in_polygon, Point};
use crate::map::{PlaneMap, RoadClass, Terrain};
use std::collections::HashMap;

/// A circular sector: the search area, apex at the last known position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sector {
    pub apex: Point,
    /// Axis direction, radians counter-clockwise from east.
    pub axis: f64,
    /// Half of the opening angle, radians.
    pub half_angle: f64,
    pub radius: f64,
}

impl Sector {
    /// The sector for a compass bearing (degrees clockwise from north).
    pub fn from_bearing(apex: Point, bearing_deg: f64, half_angle_deg: f64, radius: f64) -> Sector {
        Sector {
            apex,
            axis: (90.0 - bearing_deg).to_radians(),
            half_angle: half_angle_deg.to_radians().clamp(0.0, std::f64::consts::PI),
            radius,
        }
    }

    /// True when `p` lies in the sector.
    pub fn contains(&self, p: Point) -> bool {
        let (dx, dy) = (p.x - self.apex.x, p.y - self.apex.y);
        let r = dx.hypot(dy);
        if r > self.radius {
            return false;
        }
        if r < 1e-9 {
            return true;
        }
        let diff = (dy.atan2(dx) - self.axis + std::f64::consts::PI)
            .rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        diff.abs() <= self.half_angle + 1e-12
    }

    /// The sector's boundary as a closed polyline (for pictures).
    pub fn outline(&self, steps: usize) -> Vec<Point> {
        let mut v = vec![self.apex];
        let steps = steps.max(2);
        for i in 0..=steps {
            let a = self.axis - self.half_angle + 2.0 * self.half_angle * i as f64 / steps as f64;
            v.push(self.apex.polar(a, self.radius));
        }
        v.push(self.apex);
        v
    }
}

/// A square grid of side-δ cells over the sector's bounding box.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub origin: Point,
    pub delta: f64,
    pub nx: usize,
    pub ny: usize,
}

impl Grid {
    /// The grid covering `sector` with cells of side `delta`.
    pub fn over(sector: &Sector, delta: f64) -> Grid {
        let outline = sector.outline(64);
        let mut lo = sector.apex;
        let mut hi = sector.apex;
        for p in &outline {
            lo.x = lo.x.min(p.x);
            lo.y = lo.y.min(p.y);
            hi.x = hi.x.max(p.x);
            hi.y = hi.y.max(p.y);
        }
        let nx = (((hi.x - lo.x) / delta).ceil() as usize).max(1);
        let ny = (((hi.y - lo.y) / delta).ceil() as usize).max(1);
        Grid {
            origin: lo,
            delta,
            nx,
            ny,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// True when the grid has no cell (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell holding `p`, if inside the grid.
    pub fn cell_of(&self, p: Point) -> Option<usize> {
        let fx = ((p.x - self.origin.x) / self.delta).floor();
        let fy = ((p.y - self.origin.y) / self.delta).floor();
        if fx < 0.0 || fy < 0.0 || fx >= self.nx as f64 || fy >= self.ny as f64 {
            return None;
        }
        Some(fy as usize * self.nx + fx as usize)
    }

    /// `(ix, iy)` of a cell.
    pub fn coords(&self, cell: usize) -> (usize, usize) {
        (cell % self.nx, cell / self.nx)
    }

    /// Centre of a cell.
    pub fn centre(&self, cell: usize) -> Point {
        let (ix, iy) = self.coords(cell);
        self.origin.offset(
            (ix as f64 + 0.5) * self.delta,
            (iy as f64 + 0.5) * self.delta,
        )
    }

    /// Cells whose centres lie within `r` of `c`.
    pub fn cells_within(&self, c: Point, r: f64) -> Vec<usize> {
        let mut out = Vec::new();
        let ix0 = (((c.x - r - self.origin.x) / self.delta).floor().max(0.0)) as usize;
        let iy0 = (((c.y - r - self.origin.y) / self.delta).floor().max(0.0)) as usize;
        let ix1 = (((c.x + r - self.origin.x) / self.delta).ceil().max(0.0) as usize).min(self.nx);
        let iy1 = (((c.y + r - self.origin.y) / self.delta).ceil().max(0.0) as usize).min(self.ny);
        for iy in iy0..iy1 {
            for ix in ix0..ix1 {
                let cell = iy * self.nx + ix;
                if self.centre(cell).dist(c) <= r {
                    out.push(cell);
                }
            }
        }
        out
    }

    /// The terrain at every cell centre, rasterised region by region (later
    /// regions override earlier ones, as in [`PlaneMap::terrain_at`]).
    pub fn terrain_raster(&self, map: &PlaneMap) -> Vec<Terrain> {
        let mut out = vec![map.default_terrain; self.len()];
        for r in &map.regions {
            let ix0 = ((r.lo.x - self.origin.x) / self.delta - 0.5)
                .floor()
                .max(0.0) as usize;
            let iy0 = ((r.lo.y - self.origin.y) / self.delta - 0.5)
                .floor()
                .max(0.0) as usize;
            let ix1 = (((r.hi.x - self.origin.x) / self.delta + 0.5)
                .ceil()
                .max(0.0) as usize)
                .min(self.nx);
            let iy1 = (((r.hi.y - self.origin.y) / self.delta + 0.5)
                .ceil()
                .max(0.0) as usize)
                .min(self.ny);
            for iy in iy0..iy1 {
                for ix in ix0..ix1 {
                    let c = iy * self.nx + ix;
                    if point_in_polygon(self.centre(c), &r.polygon) {
                        out[c] = r.terrain;
                    }
                }
            }
        }
        out
    }

    /// The cells a segment passes through, in order (grid traversal after
    /// Amanatides & Woo); cells outside the grid appear as `None`.
    pub fn traverse(&self, a: Point, b: Point) -> Vec<Option<usize>> {
        self.traverse_spans(a, b).into_iter().map(|s| s.0).collect()
    }

    /// [`Grid::traverse`] with, for each cell, the fractions `(t_in, t_out)`
    /// of the segment `a`-`b` where it enters and leaves the cell (`0` at
    /// `a`, `1` at `b`): the true length of road inside each cell.
    pub fn traverse_spans(&self, a: Point, b: Point) -> Vec<(Option<usize>, f64, f64)> {
        let d = self.delta;
        let (gx, gy) = ((a.x - self.origin.x) / d, (a.y - self.origin.y) / d);
        let (hx, hy) = ((b.x - self.origin.x) / d, (b.y - self.origin.y) / d);
        let (mut ix, mut iy) = (gx.floor() as i64, gy.floor() as i64);
        let (ex, ey) = (hx.floor() as i64, hy.floor() as i64);
        let (dx, dy) = (hx - gx, hy - gy);
        let sx: i64 = if dx > 0.0 { 1 } else { -1 };
        let sy: i64 = if dy > 0.0 { 1 } else { -1 };
        let t_dx = if dx.abs() > 1e-12 {
            1.0 / dx.abs()
        } else {
            f64::INFINITY
        };
        let t_dy = if dy.abs() > 1e-12 {
            1.0 / dy.abs()
        } else {
            f64::INFINITY
        };
        let first_x = if dx > 0.0 {
            gx.floor() + 1.0 - gx
        } else {
            gx - gx.floor()
        };
        let first_y = if dy > 0.0 {
            gy.floor() + 1.0 - gy
        } else {
            gy - gy.floor()
        };
        let mut tx = if t_dx.is_finite() {
            first_x * t_dx
        } else {
            f64::INFINITY
        };
        let mut ty = if t_dy.is_finite() {
            first_y * t_dy
        } else {
            f64::INFINITY
        };
        let steps = (ex - ix).unsigned_abs() + (ey - iy).unsigned_abs();
        let cell = |ix: i64, iy: i64| -> Option<usize> {
            (ix >= 0 && iy >= 0 && (ix as usize) < self.nx && (iy as usize) < self.ny)
                .then(|| iy as usize * self.nx + ix as usize)
        };
        let mut out = Vec::with_capacity(steps.min(1 << 20) as usize + 1);
        let mut current = cell(ix, iy);
        let mut t_in = 0.0;
        for _ in 0..steps.min(10_000_000) {
            let t_cross = tx.min(ty).clamp(t_in, 1.0);
            out.push((current, t_in, t_cross));
            t_in = t_cross;
            if tx < ty {
                ix += sx;
                tx += t_dx;
            } else {
                iy += sy;
                ty += t_dy;
            }
            current = cell(ix, iy);
            if ix == ex && iy == ey {
                break;
            }
        }
        out.push((current, t_in, 1.0));
        out
    }
}

/// An undirected edge of the road graph with the target's speed bounds (m/s)
/// and the length of road it stands for (m): from the middle of the road's
/// stretch in one cell (or the road's end, when it ends there) to the middle
/// of its stretch in the next, so a road at an angle to the grid is as long
/// in the graph as on the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeSpeed {
    pub vmin: f64,
    pub vmax: f64,
    pub length: f64,
}

impl EdgeSpeed {
    /// Seconds to cross the edge at the fastest speed.
    pub fn fastest_time(&self) -> f64 {
        self.length / self.vmax
    }

    /// Seconds to cross the edge at the slowest speed.
    pub fn slowest_time(&self) -> f64 {
        self.length / self.vmin
    }
}

/// The road graph: nodes are the in-sector cells a road crosses, edges join
/// adjacent cells a road passes between (Fig. 4 of the paper).
#[derive(Clone, Debug, PartialEq)]
pub struct RoadGraph {
    pub grid: Grid,
    /// For each cell: true when its centre lies in the sector.
    pub in_sector: Vec<bool>,
    /// For each cell: how many distinct roads cross it (the `rd` of the reward).
    pub roads_per_cell: Vec<u16>,
    /// For each cell: the highest road class crossing it.
    pub best_class: Vec<Option<RoadClass>>,
    /// Node id → cell.
    pub node_cell: Vec<u32>,
    /// Cell → node id (`u32::MAX` when the cell is no node).
    pub cell_node: Vec<u32>,
    /// CSR adjacency: neighbours of node `n` are `adj[offsets[n]..offsets[n+1]]`.
    pub offsets: Vec<u32>,
    pub adj: Vec<(u32, EdgeSpeed)>,
}

impl RoadGraph {
    /// Builds the graph of `map`'s roads over `sector` with cells of side `delta`.
    pub fn build(map: &PlaneMap, sector: &Sector, delta: f64) -> RoadGraph {
        let grid = Grid::over(sector, delta);
        // The cells round the apex belong to the sector whatever their
        // bearing, or roads meeting at the LKP would be cut apart there.
        let near = delta * std::f64::consts::SQRT_2;
        let in_sector: Vec<bool> = (0..grid.len())
            .map(|c| {
                let p = grid.centre(c);
                sector.contains(p) || p.dist(sector.apex) <= near
            })
            .collect();
        let mut roads_per_cell = vec![0u16; grid.len()];
        let mut best_class: Vec<Option<RoadClass>> = vec![None; grid.len()];
        let mut last_road = vec![u32::MAX; grid.len()];
        let mut edges: HashMap<(u32, u32), EdgeSpeed> = HashMap::new();
        for (ri, road) in map.roads.iter().enumerate() {
            // Runs of the road through one cell: (cell, arc length in, arc length out).
            let mut runs: Vec<(Option<usize>, f64, f64)> = Vec::new();
            let mut arc = 0.0;
            for w in road.points.windows(2) {
                let len = w[0].dist(w[1]);
                for (c, t0, t1) in grid.traverse_spans(w[0], w[1]) {
                    let c = c.filter(|&c| in_sector[c]);
                    let (s0, s1) = (arc + t0 * len, arc + t1 * len);
                    match runs.last_mut() {
                        Some(r) if r.0 == c => r.2 = s1,
                        _ => runs.push((c, s0, s1)),
                    }
                }
                arc += len;
            }
            let sp = |length: f64| EdgeSpeed {
                vmin: road.vmin,
                vmax: road.vmax,
                length: length.max(1e-3 * delta),
            };
            // Where each run stands on the road: its middle, or the road's
            // own end for the first and last runs, so that roads meeting at
            // a place add up to their true length through the junction.
            let last = runs.len().saturating_sub(1);
            let anchor = |i: usize, s0: f64, s1: f64| {
                if i == 0 {
                    s0
                } else if i == last {
                    s1
                } else {
                    (s0 + s1) / 2.0
                }
            };
            for (i, &(c, s0, s1)) in runs.iter().enumerate() {
                let Some(c) = c else { continue };
                if last_road[c] != ri as u32 {
                    last_road[c] = ri as u32;
                    roads_per_cell[c] = roads_per_cell[c].saturating_add(1);
                }
                if best_class[c].is_none_or(|b| b.rank() < road.class.rank()) {
                    best_class[c] = Some(road.class);
                }
                let Some(&(Some(p), p0, p1)) = i.checked_sub(1).and_then(|j| runs.get(j)) else {
                    continue;
                };
                let key = (p.min(c) as u32, p.max(c) as u32);
                let edge = sp(anchor(i, s0, s1) - anchor(i - 1, p0, p1));
                edges
                    .entry(key)
                    .and_modify(|e| {
                        if edge.fastest_time() < e.fastest_time()
                            || (edge.fastest_time() == e.fastest_time() && edge.vmin > e.vmin)
                        {
                            *e = edge;
                        }
                    })
                    .or_insert(edge);
            }
        }
        let mut cell_node = vec![u32::MAX; grid.len()];
        let mut node_cell = Vec::new();
        for (c, &n) in roads_per_cell.iter().enumerate() {
            if n > 0 {
                cell_node[c] = node_cell.len() as u32;
                node_cell.push(c as u32);
            }
        }
        let mut list: Vec<(u32, u32, EdgeSpeed)> = Vec::with_capacity(edges.len() * 2);
        for (&(a, b), &sp) in &edges {
            let (na, nb) = (cell_node[a as usize], cell_node[b as usize]);
            list.push((na, nb, sp));
            list.push((nb, na, sp));
        }
        list.sort_by_key(|x| (x.0, x.1));
        let mut offsets = vec![0u32; node_cell.len() + 1];
        for &(a, _, _) in &list {
            offsets[a as usize + 1] += 1;
        }
        for i in 0..node_cell.len() {
            offsets[i + 1] += offsets[i];
        }
        let adj = list.into_iter().map(|(_, b, sp)| (b, sp)).collect();
        RoadGraph {
            grid,
            in_sector,
            roads_per_cell,
            best_class,
            node_cell,
            cell_node,
            offsets,
            adj,
        }
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.node_cell.len()
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.adj.len() / 2
    }

    /// Neighbours of a node with the edge speeds.
    pub fn neighbours(&self, n: u32) -> &[(u32, EdgeSpeed)] {
        let i = n as usize;
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.adj[a as usize..b as usize],
            _ => &[],
        }
    }

    /// Speeds of the edge `a`-`b`, if any.
    pub fn edge(&self, a: u32, b: u32) -> Option<EdgeSpeed> {
        self.neighbours(a).iter().find(|e| e.0 == b).map(|e| e.1)
    }

    /// The centre of a node's cell.
    pub fn node_centre(&self, n: u32) -> Point {
        self.grid.centre(self.node_cell[n as usize] as usize)
    }

    /// The node nearest to `p` within `max_dist` (ties by id).
    pub fn nearest_node(&self, p: Point, max_dist: f64) -> Option<u32> {
        let mut best: Option<(f64, u32)> = None;
        for c in self.grid.cells_within(p, max_dist) {
            let n = self.cell_node[c];
            if n == u32::MAX {
                continue;
            }
            let d = self.grid.centre(c).dist(p);
            if best.is_none_or(|(bd, bn)| d < bd || (d == bd && n < bn)) {
                best = Some((d, n));
            }
        }
        best.map(|b| b.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sector_contains() {
        let s = Sector::from_bearing(Point::new(0.0, 0.0), 90.0, 45.0, 10.0);
        assert!(s.contains(Point::new(5.0, 0.0)));
        assert!(s.contains(Point::new(5.0, 4.9)));
        assert!(!s.contains(Point::new(5.0, 5.1)));
        assert!(!s.contains(Point::new(-1.0, 0.0)));
        assert!(!s.contains(Point::new(11.0, 0.0)));
    }

    #[test]
    fn traversal_is_four_connected() {
        let g = Grid {
            origin: Point::new(0.0, 0.0),
            delta: 1.0,
            nx: 10,
            ny: 10,
        };
        let cells = g.traverse(Point::new(0.5, 0.5), Point::new(7.3, 4.2));
        assert_eq!(cells.first(), Some(&Some(0)));
        assert_eq!(cells.last(), Some(&Some(4 * 10 + 7)));
        for w in cells.windows(2) {
            let (a, b) = (g.coords(w[0].unwrap()), g.coords(w[1].unwrap()));
            assert_eq!(a.0.abs_diff(b.0) + a.1.abs_diff(b.1), 1);
        }
        assert_eq!(cells.len(), 1 + 7 + 4);
    }

    #[test]
    fn traversal_spans_cover_the_segment_in_order() {
        let g = Grid {
            origin: Point::new(0.0, 0.0),
            delta: 1.0,
            nx: 10,
            ny: 10,
        };
        let spans = g.traverse_spans(Point::new(0.5, 0.5), Point::new(7.3, 4.2));
        assert_eq!(spans.len(), 12);
        assert_eq!(spans[0].1, 0.0);
        assert_eq!(spans.last().unwrap().2, 1.0);
        for w in spans.windows(2) {
            assert!(w[0].1 <= w[0].2 && (w[0].2 - w[1].1).abs() < 1e-12);
        }
        // The first cell holds the road from (0.5, 0.5) to x = 1 or y = 1.
        let first = spans[0].2 * Point::new(0.5, 0.5).dist(Point::new(7.3, 4.2));
        assert!((first - 0.5 * (1.0 + (3.7f64 / 6.8).powi(2)).sqrt()).abs() < 1e-9);
    }
}
