//! The simulated world: the map projected to a plane, its road graph on a
//! δ-grid (the same construction as the Monte Carlo's, over the whole area of
//! operations), the terrain of every cell, and the routes the target drives.
//!
//! The route is what the target really does (the fastest road route from its
//! origin to its destination, as a route planner would give it); the
//! observer never sees it, only its own Monte Carlo belief.

use crate::config::{TargetPath, WorldConfig};
use crate::roads::RoadGeometry;
use generators::geom::{Point, Projection};
use generators::map::{Map, PlaneMap, Terrain};
use generators::sat::grid::{EdgeSpeed, RoadGraph, Sector};
use generators::sat::paths::PathTree;

/// The 15 default routes (origin, destination), chosen once on the built-in
/// Scotland map to span short and long journeys (docs/sim.md lists their lengths).
pub const DEFAULT_ROUTES: [(&str, &str); 15] = [
    ("Glasgow", "Paisley"),
    ("Glasgow", "East Kilbride"),
    ("Glasgow", "Hamilton"),
    ("Glasgow", "Cumbernauld"),
    ("Edinburgh", "Livingston"),
    ("Edinburgh", "Dunfermline"),
    ("Glasgow", "Kilmarnock"),
    ("Edinburgh", "Falkirk"),
    ("Glasgow", "Stirling"),
    ("Glasgow", "Ayr"),
    ("Edinburgh", "Perth"),
    ("Glasgow", "Edinburgh"),
    ("Edinburgh", "Dundee"),
    ("Glasgow", "Perth"),
    ("Glasgow", "Dundee"),
];

/// A route asked for by place names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RouteSpec {
    pub origin: String,
    pub destination: String,
}

impl RouteSpec {
    /// `Origin-Destination`.
    pub fn name(&self) -> String {
        format!("{}-{}", self.origin, self.destination)
    }

    /// The default routes.
    pub fn defaults() -> Vec<RouteSpec> {
        DEFAULT_ROUTES
            .iter()
            .map(|(o, d)| RouteSpec {
                origin: o.to_string(),
                destination: d.to_string(),
            })
            .collect()
    }
}

/// A route on the world's road graph.
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    pub spec: RouteSpec,
    /// The cells' centres, origin first.
    pub points: Vec<Point>,
    /// The speed bounds of each step (`points.len() - 1` entries).
    pub bounds: Vec<EdgeSpeed>,
}

impl Route {
    /// Length in metres.
    pub fn length(&self) -> f64 {
        self.points.windows(2).map(|w| w[0].dist(w[1])).sum()
    }
}

/// Why the world cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    #[error("no place named `{0}` on the map")]
    UnknownPlace(String),
    #[error("no road within {1:.0} m of `{0}`")]
    NoRoad(String, f64),
    #[error("no road route from `{0}` to `{1}`")]
    Unreachable(String, String),
    #[error("no route given")]
    NoRoute,
}

/// The area of operations.
#[derive(Clone, Debug)]
pub struct World {
    pub map: Map,
    pub projection: Projection,
    pub plane: PlaneMap,
    pub graph: RoadGraph,
    /// The terrain of every grid cell (its centre).
    pub terrain: Vec<Terrain>,
}

impl World {
    /// The world round `specs`' places and their routes, in the order given.
    pub fn build(
        map: &Map,
        specs: &[RouteSpec],
        cfg: &WorldConfig,
    ) -> Result<(World, Vec<Route>), WorldError> {
        if specs.is_empty() {
            return Err(WorldError::NoRoute);
        }
        let place = |name: &str| {
            map.place(name)
                .ok_or_else(|| WorldError::UnknownPlace(name.to_string()))
        };
        let mut lat = (f64::INFINITY, f64::NEG_INFINITY);
        let mut lon = (f64::INFINITY, f64::NEG_INFINITY);
        for s in specs {
            for p in [place(&s.origin)?, place(&s.destination)?] {
                lat = (lat.0.min(p.pos.lat), lat.1.max(p.pos.lat));
                lon = (lon.0.min(p.pos.lon), lon.1.max(p.pos.lon));
            }
        }
        let projection = Projection::new((lat.0 + lat.1) / 2.0, (lon.0 + lon.1) / 2.0);
        let plane = PlaneMap::new(map, projection);
        let corner = projection.forward(lat.1, lon.1);
        let radius = corner.dist(Point::default()) + cfg.margin;
        // A full disc (half-angle 180°): the road graph covers the whole area.
        let disc = Sector::from_bearing(Point::default(), 0.0, 180.0, radius);
        let graph = RoadGraph::build(&plane, &disc, cfg.cell);
        let terrain = graph.grid.terrain_raster(&plane);
        let world = World {
            map: map.clone(),
            projection,
            plane,
            graph,
            terrain,
        };
        let geometry = match cfg.target_path {
            TargetPath::Roads => Some(RoadGeometry::build(&world.plane, &world.graph)),
            TargetPath::Cells => None,
        };
        let routes = specs
            .iter()
            .map(|s| world.route(s, geometry.as_ref()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((world, routes))
    }

    /// A place's position in the plane.
    pub fn place_pos(&self, name: &str) -> Result<Point, WorldError> {
        let p = self
            .map
            .place(name)
            .ok_or_else(|| WorldError::UnknownPlace(name.to_string()))?;
        Ok(self.projection.forward(p.pos.lat, p.pos.lon))
    }

    /// The fastest road route of `spec` on the graph; driven along the
    /// roads' own geometry when `geometry` is given, else cell centre to
    /// cell centre.
    fn route(
        &self,
        spec: &RouteSpec,
        geometry: Option<&RoadGeometry>,
    ) -> Result<Route, WorldError> {
        let snap = 5.0 * self.graph.grid.delta;
        let node = |name: &str| -> Result<u32, WorldError> {
            let pos = self.place_pos(name)?;
            self.graph
                .nearest_node(pos, snap)
                .ok_or_else(|| WorldError::NoRoad(name.to_string(), snap))
        };
        let (from, to) = (node(&spec.origin)?, node(&spec.destination)?);
        let tree = PathTree::new(&self.graph, from);
        let path = tree.path_to(to);
        if path.len() < 2 {
            return Err(WorldError::Unreachable(
                spec.origin.clone(),
                spec.destination.clone(),
            ));
        }
        if let Some((points, bounds)) =
            geometry.and_then(|g| g.follow(&self.plane, &self.graph, &path))
        {
            return Ok(Route {
                spec: spec.clone(),
                points,
                bounds,
            });
        }
        let points = path.iter().map(|&n| self.graph.node_centre(n)).collect();
        let bounds = path
            .windows(2)
            .map(|w| {
                self.graph.edge(w[0], w[1]).unwrap_or(EdgeSpeed {
                    vmin: 1.0,
                    vmax: 1.0,
                    length: self
                        .graph
                        .node_centre(w[0])
                        .dist(self.graph.node_centre(w[1])),
                })
            })
            .collect();
        Ok(Route {
            spec: spec.clone(),
            points,
            bounds,
        })
    }

    /// The terrain at a point (the map's default outside the grid).
    pub fn terrain_at(&self, p: Point) -> Terrain {
        self.graph
            .grid
            .cell_of(p)
            .map_or(self.plane.default_terrain, |c| self.terrain[c])
    }

    /// World plane to latitude/longitude.
    pub fn to_latlon(&self, p: Point) -> generators::map::LatLon {
        let (lat, lon) = self.projection.inverse(p);
        generators::map::LatLon { lat, lon }
    }
}
