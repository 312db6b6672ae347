//! The target's true path along the map's roads.
//!
//! The road graph (Sect. 5.1 of the paper) is the observer's abstraction: a
//! node per δ-cell a road crosses, an edge between neighbouring cells one
//! road joins. The target itself drives the road (the paper's target follows
//! a Google Maps route, Sect. 8.1), so a route found on the graph is turned
//! back into road geometry: each edge remembers which road made it and where
//! that road stands in each of its two cells (the same anchors the graph
//! measures its lengths between), and a route is the concatenation of those
//! roads' own polylines between the anchors. At a junction cell, where the
//! route leaves one road for another, the two anchors are joined directly
//! (a jump of at most a cell).

use generators::geom::Point;
use generators::map::PlaneMap;
use generators::sat::grid::{EdgeSpeed, RoadGraph};
use std::collections::HashMap;

/// Where one road crosses from one cell into its neighbour.
#[derive(Clone, Copy, Debug, PartialEq)]
struct EdgeRoad {
    road: usize,
    /// Arc length along the road at its anchor in the lower-numbered cell.
    arc_lo: f64,
    /// ... and in the higher-numbered cell.
    arc_hi: f64,
    speed: EdgeSpeed,
}

/// For each edge of the road graph (a pair of cells), the road that makes it.
#[derive(Clone, Debug, Default)]
pub struct RoadGeometry {
    edges: HashMap<(u32, u32), EdgeRoad>,
    /// Cumulative arc length at each vertex of each road.
    arcs: Vec<Vec<f64>>,
}

impl RoadGeometry {
    /// Records, for every pair of neighbouring cells a road joins, that road
    /// and its anchors; where several roads join the same pair, the one the
    /// graph keeps (fastest, then the higher minimum speed).
    pub fn build(map: &PlaneMap, graph: &RoadGraph) -> RoadGeometry {
        let grid = &graph.grid;
        let mut edges: HashMap<(u32, u32), EdgeRoad> = HashMap::new();
        let mut arcs = Vec::with_capacity(map.roads.len());
        for (ri, road) in map.roads.iter().enumerate() {
            let mut cum = Vec::with_capacity(road.points.len());
            let mut runs: Vec<(Option<usize>, f64, f64)> = Vec::new();
            let mut arc = 0.0;
            for (i, p) in road.points.iter().enumerate() {
                if i > 0 {
                    arc += road.points[i - 1].dist(*p);
                }
                cum.push(arc);
            }
            for (i, w) in road.points.windows(2).enumerate() {
                let len = w[0].dist(w[1]);
                let base = cum[i];
                for (c, t0, t1) in grid.traverse_spans(w[0], w[1]) {
                    let c = c.filter(|&c| graph.in_sector[c]);
                    let (s0, s1) = (base + t0 * len, base + t1 * len);
                    match runs.last_mut() {
                        Some(r) if r.0 == c => r.2 = s1,
                        _ => runs.push((c, s0, s1)),
                    }
                }
            }
            arcs.push(cum);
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
            for i in 1..runs.len() {
                let (Some(p), p0, p1) = runs[i - 1] else {
                    continue;
                };
                let (Some(c), s0, s1) = runs[i] else {
                    continue;
                };
                let (ap, ac) = (anchor(i - 1, p0, p1), anchor(i, s0, s1));
                let speed = EdgeSpeed {
                    vmin: road.vmin,
                    vmax: road.vmax,
                    length: (ac - ap).max(1e-3 * grid.delta),
                };
                let (key, arc_lo, arc_hi) = if p < c {
                    ((p as u32, c as u32), ap, ac)
                } else {
                    ((c as u32, p as u32), ac, ap)
                };
                let candidate = EdgeRoad {
                    road: ri,
                    arc_lo,
                    arc_hi,
                    speed,
                };
                edges
                    .entry(key)
                    .and_modify(|e| {
                        let (new, old) = (speed.fastest_time(), e.speed.fastest_time());
                        if new < old || (new == old && speed.vmin > e.speed.vmin) {
                            *e = candidate;
                        }
                    })
                    .or_insert(candidate);
            }
        }
        RoadGeometry { edges, arcs }
    }

    /// The road polyline of a route through graph nodes `path`, with the
    /// speed bounds of each of its pieces: `(points, bounds)`, `bounds.len()
    /// = points.len() - 1`. `None` when an edge is unknown.
    pub fn follow(
        &self,
        map: &PlaneMap,
        graph: &RoadGraph,
        path: &[u32],
    ) -> Option<(Vec<Point>, Vec<EdgeSpeed>)> {
        let mut points: Vec<Point> = Vec::new();
        let mut bounds: Vec<EdgeSpeed> = Vec::new();
        for w in path.windows(2) {
            let (a, b) = (
                graph.node_cell[w[0] as usize],
                graph.node_cell[w[1] as usize],
            );
            let key = (a.min(b), a.max(b));
            let e = self.edges.get(&key)?;
            let (from, to) = if a < b {
                (e.arc_lo, e.arc_hi)
            } else {
                (e.arc_hi, e.arc_lo)
            };
            let road = &map.roads[e.road];
            let piece = sub_polyline(&road.points, &self.arcs[e.road], from, to);
            let speed = |length: f64| EdgeSpeed {
                vmin: road.vmin,
                vmax: road.vmax,
                length,
            };
            for p in piece {
                match points.last() {
                    None => points.push(p),
                    Some(&q) if q.dist(p) < 1e-6 => {}
                    Some(&q) => {
                        bounds.push(speed(q.dist(p)));
                        points.push(p);
                    }
                }
            }
        }
        (points.len() >= 2).then_some((points, bounds))
    }
}

/// The point at arc length `s` of a polyline with cumulative arcs `cum`.
fn point_at(points: &[Point], cum: &[f64], s: f64) -> Point {
    let k = cum.partition_point(|&c| c <= s);
    if k == 0 {
        return points[0];
    }
    if k >= points.len() {
        return points[points.len() - 1];
    }
    let (a, b) = (cum[k - 1], cum[k]);
    let f = if b > a { (s - a) / (b - a) } else { 1.0 };
    points[k - 1].lerp(points[k], f)
}

/// The polyline between arc lengths `from` and `to` (either direction),
/// both ends included, the road's own vertices in between.
fn sub_polyline(points: &[Point], cum: &[f64], from: f64, to: f64) -> Vec<Point> {
    let mut out = vec![point_at(points, cum, from)];
    if from <= to {
        out.extend(
            cum.iter()
                .zip(points)
                .filter(|(&c, _)| c > from && c < to)
                .map(|(_, &p)| p),
        );
    } else {
        out.extend(
            cum.iter()
                .zip(points)
                .rev()
                .filter(|(&c, _)| c < from && c > to)
                .map(|(_, &p)| p),
        );
    }
    out.push(point_at(points, cum, to));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sub_polylines_keep_the_roads_vertices_both_ways() {
        let pts = vec![
            Point::new(0.0, 0.0),
            Point::new(100.0, 0.0),
            Point::new(100.0, 100.0),
        ];
        let cum = vec![0.0, 100.0, 200.0];
        let fwd = sub_polyline(&pts, &cum, 50.0, 150.0);
        assert_eq!(
            fwd,
            vec![
                Point::new(50.0, 0.0),
                Point::new(100.0, 0.0),
                Point::new(100.0, 50.0)
            ]
        );
        let back = sub_polyline(&pts, &cum, 150.0, 50.0);
        assert_eq!(
            back,
            vec![
                Point::new(100.0, 50.0),
                Point::new(100.0, 0.0),
                Point::new(50.0, 0.0)
            ]
        );
    }
}
