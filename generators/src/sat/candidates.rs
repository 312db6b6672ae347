//! Candidate placement (Sect. 6 of the paper): a pattern centred on the most
//! probable cell of each checkpoint, its kind chosen by the road density and
//! terrain there, its size by the distance from the LKP, lawnmowers aligned
//! with the major road they enclose; contour patterns round the obstacles
//! the particles pass.

use super::grid::RoadGraph;
use super::patterns::{self, PatternKind, Shape};
use crate::geom::Point;
use crate::map::{PlaneMap, RoadClass};

/// Pattern size class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Size {
    Small,
    Large,
}

/// The geometry parameters of a vehicle's patterns.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternParams {
    /// Circle radius (spiral, sector; half-side of the expanding square), small and large.
    pub small_radius: f64,
    pub large_radius: f64,
    /// Rectangle side along the road, small and large.
    pub small_side: f64,
    pub large_side: f64,
    /// The other side as a share of the first (0.75 outdoors; Table 7's
    /// indoor CLS is 1 × 4 m, 0.25).
    pub small_aspect: f64,
    pub large_aspect: f64,
    /// Spiral and expanding-square turns; sector triangles.
    pub turns: u32,
    /// Lawnmower legs.
    pub legs: u32,
    /// Contour margin round an obstacle.
    pub contour_margin: f64,
    /// Share of in-pattern cells with a road above which an area is dense.
    pub dense_threshold: f64,
    /// Patterns within this fraction of the sector radius from the LKP are small.
    pub near_fraction: f64,
}

/// Whether the fleet has focused circle/square patterns only, or which ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Repertoire {
    /// UAV: spiral (dense), parallel-track lawnmower (sparse), contour.
    Uav,
    /// Quadcopter: expanding square / sector search (dense), creeping line /
    /// parallel track (sparse), contour.
    Quadcopter,
}

/// The share of cells within `r` of `c` that a road crosses.
pub fn road_density(g: &RoadGraph, c: Point, r: f64) -> f64 {
    let cells = g.grid.cells_within(c, r);
    if cells.is_empty() {
        return 0.0;
    }
    cells.iter().filter(|&&x| g.roads_per_cell[x] > 0).count() as f64 / cells.len() as f64
}

/// The direction (radians) of the major road within `r` of `c`: the highest
/// class, then the longest length inside; `None` without roads.
pub fn major_road_axis(map: &PlaneMap, c: Point, r: f64) -> Option<f64> {
    let mut best: Option<(u8, f64, f64)> = None;
    for road in &map.roads {
        let mut inside = 0.0;
        let mut dir = 0.0;
        let mut longest = 0.0;
        for w in road.points.windows(2) {
            let len = w[0].dist(w[1]);
            if len < 1e-6 {
                continue;
            }
            let n = ((len / (r / 8.0).max(1.0)).ceil() as usize).clamp(1, 4096);
            let part = (0..n)
                .filter(|&i| w[0].lerp(w[1], (i as f64 + 0.5) / n as f64).dist(c) <= r)
                .count() as f64
                * len
                / n as f64;
            inside += part;
            if part > longest {
                longest = part;
                dir = (w[1].y - w[0].y).atan2(w[1].x - w[0].x);
            }
        }
        if inside <= 0.0 {
            continue;
        }
        let key = (road.class.rank(), inside, dir);
        if best.is_none_or(|b| key.0 > b.0 || (key.0 == b.0 && key.1 > b.1)) {
            best = Some(key);
        }
    }
    best.map(|b| b.2)
}

/// What pattern placement needs to know about the mission.
pub struct Placer<'a> {
    pub map: &'a PlaneMap,
    pub graph: &'a RoadGraph,
    pub repertoire: Repertoire,
    pub params: &'a PatternParams,
    pub lkp: Point,
    pub sector_radius: f64,
    /// Default heading (radians) for patterns without a road to follow.
    pub heading: f64,
}

impl Placer<'_> {
    /// The size class of a pattern centred at `centre`.
    pub fn size(&self, centre: Point) -> Size {
        if centre.dist(self.lkp) <= self.params.near_fraction * self.sector_radius {
            Size::Small
        } else {
            Size::Large
        }
    }

    /// The pattern for a centre: kind by density and terrain, size by distance.
    pub fn place(&self, centre: Point) -> (Shape, Size) {
        let (map, g, rep, p, lkp, heading) = (
            self.map,
            self.graph,
            self.repertoire,
            self.params,
            self.lkp,
            self.heading,
        );
        let size = self.size(centre);
        let (radius, side, aspect) = match size {
            Size::Small => (p.small_radius, p.small_side, p.small_aspect),
            Size::Large => (p.large_radius, p.large_side, p.large_aspect),
        };
        let dense = map.terrain_at(centre).is_built_up()
            || road_density(g, centre, radius) >= p.dense_threshold;
        let axis = || major_road_axis(map, centre, side / 2.0).unwrap_or(heading);
        let shape = match (rep, dense, size) {
            (Repertoire::Uav, true, _) => patterns::spiral(centre, radius, p.turns, heading),
            (Repertoire::Uav, false, _) => patterns::lawnmower(
                PatternKind::ParallelTrack,
                centre,
                side,
                side * aspect,
                axis(),
                p.legs,
                lkp,
            ),
            (Repertoire::Quadcopter, true, Size::Small) => {
                patterns::expanding_square(centre, radius, p.turns, heading)
            }
            (Repertoire::Quadcopter, true, Size::Large) => {
                patterns::sector(centre, radius, p.turns.max(3), heading)
            }
            (Repertoire::Quadcopter, false, Size::Small) => patterns::lawnmower(
                PatternKind::CreepingLine,
                centre,
                side,
                side * aspect,
                axis(),
                p.legs,
                lkp,
            ),
            (Repertoire::Quadcopter, false, Size::Large) => patterns::lawnmower(
                PatternKind::ParallelTrack,
                centre,
                side,
                side * aspect,
                axis(),
                p.legs,
                lkp,
            ),
        };
        (shape, size)
    }
}

/// True when a road of `class` or better crosses the cell (for pictures).
pub fn has_road_class(g: &RoadGraph, cell: usize, class: RoadClass) -> bool {
    g.best_class
        .get(cell)
        .copied()
        .flatten()
        .is_some_and(|c| c.rank() >= class.rank())
}
