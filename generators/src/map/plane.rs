//! A map projected to a local metric plane around a mission's centre.

use super::{Map, RoadClass, Terrain, MPH};
use crate::geom::{bbox, point_in_polygon, Point, Projection};

/// A road in the plane; speeds in m/s.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneRoad {
    pub name: String,
    pub class: RoadClass,
    pub vmin: f64,
    pub vmax: f64,
    pub points: Vec<Point>,
}

/// A place in the plane.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanePlace {
    pub name: String,
    pub pos: Point,
    pub population: u64,
}

/// An obstacle polygon in the plane.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneObstacle {
    pub name: String,
    pub polygon: Vec<Point>,
}

/// A terrain polygon with its bounding box (for fast lookups).
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneRegion {
    pub terrain: Terrain,
    pub polygon: Vec<Point>,
    pub lo: Point,
    pub hi: Point,
}

/// A [`Map`] projected around a centre.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneMap {
    pub projection: Projection,
    pub default_terrain: Terrain,
    pub roads: Vec<PlaneRoad>,
    pub places: Vec<PlanePlace>,
    pub regions: Vec<PlaneRegion>,
    pub obstacles: Vec<PlaneObstacle>,
    pub coast: Vec<Vec<Point>>,
}

impl PlaneMap {
    /// Projects `map` with `projection`.
    pub fn new(map: &Map, projection: Projection) -> PlaneMap {
        let pr = |ll: &super::LatLon| projection.forward(ll.lat, ll.lon);
        let regions = map
            .regions
            .iter()
            .filter_map(|r| {
                let polygon: Vec<Point> = r.polygon.iter().map(pr).collect();
                let (lo, hi) = bbox(&polygon)?;
                Some(PlaneRegion {
                    terrain: r.terrain,
                    polygon,
                    lo,
                    hi,
                })
            })
            .collect();
        PlaneMap {
            projection,
            default_terrain: map.default_terrain,
            roads: map
                .roads
                .iter()
                .map(|r| PlaneRoad {
                    name: r.name.clone(),
                    class: r.class,
                    vmin: r.vmin_mph * MPH,
                    vmax: r.vmax_mph * MPH,
                    points: r.points.iter().map(pr).collect(),
                })
                .collect(),
            places: map
                .places
                .iter()
                .map(|p| PlanePlace {
                    name: p.name.clone(),
                    pos: pr(&p.pos),
                    population: p.population,
                })
                .collect(),
            regions,
            obstacles: map
                .obstacles
                .iter()
                .map(|o| PlaneObstacle {
                    name: o.name.clone(),
                    polygon: o.polygon.iter().map(pr).collect(),
                })
                .collect(),
            coast: map
                .coast
                .iter()
                .map(|c| c.iter().map(pr).collect())
                .collect(),
        }
    }

    /// The terrain at a point: the last region containing it, else the default.
    pub fn terrain_at(&self, p: Point) -> Terrain {
        self.regions
            .iter()
            .rev()
            .find(|r| {
                p.x >= r.lo.x
                    && p.x <= r.hi.x
                    && p.y >= r.lo.y
                    && p.y <= r.hi.y
                    && point_in_polygon(p, &r.polygon)
            })
            .map_or(self.default_terrain, |r| r.terrain)
    }

    /// The fastest maximum speed of any road, m/s (0 without roads).
    pub fn max_road_speed(&self) -> f64 {
        self.roads.iter().map(|r| r.vmax).fold(0.0, f64::max)
    }
}
