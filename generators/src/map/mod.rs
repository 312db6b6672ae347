//! Road maps: roads (polylines with a class and speed limits), terrain regions
//! (polygons with a terrain type), obstacles, named places with population,
//! and coastline for drawing. Stored in latitude/longitude ([`Map`]) and
//! projected to a local metric plane for a mission ([`PlaneMap`]).
//!
//! The file format is in [`format`] and documented in docs/map-format.md.

pub mod format;
pub mod indoor;
mod plane;

pub use format::{parse_map, write_map};
pub use plane::{PlaneMap, PlaneObstacle, PlanePlace, PlaneRoad};

/// Metres per second in one mile per hour.
pub const MPH: f64 = 0.447_04;

/// WGS84 latitude and longitude, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatLon {
    pub lat: f64,
    pub lon: f64,
}

/// A road's class: sets its default speed limits (Sect. 8.1 of the paper).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RoadClass {
    Motorway,
    ARoad,
    BRoad,
}

impl RoadClass {
    /// Every class, fastest first.
    pub const ALL: [RoadClass; 3] = [RoadClass::Motorway, RoadClass::ARoad, RoadClass::BRoad];

    /// The name used in map files.
    pub fn keyword(self) -> &'static str {
        match self {
            RoadClass::Motorway => "motorway",
            RoadClass::ARoad => "a-road",
            RoadClass::BRoad => "b-road",
        }
    }

    /// Parses a map-file keyword.
    pub fn from_keyword(s: &str) -> Option<RoadClass> {
        RoadClass::ALL.into_iter().find(|c| c.keyword() == s)
    }

    /// Default (minimum, maximum) target speed in mph: 20-70, 20-60, 20-30.
    pub fn default_speeds_mph(self) -> (f64, f64) {
        match self {
            RoadClass::Motorway => (20.0, 70.0),
            RoadClass::ARoad => (20.0, 60.0),
            RoadClass::BRoad => (20.0, 30.0),
        }
    }

    /// Rank used to pick the major road of an area (higher is more major).
    pub fn rank(self) -> u8 {
        match self {
            RoadClass::Motorway => 3,
            RoadClass::ARoad => 2,
            RoadClass::BRoad => 1,
        }
    }
}

/// Terrain types (Sect. 7.4 of the paper).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Terrain {
    Rough,
    Mountainous,
    Urban,
    Suburban,
    Forested,
}

impl Terrain {
    /// Every terrain type.
    pub const ALL: [Terrain; 5] = [
        Terrain::Rough,
        Terrain::Mountainous,
        Terrain::Urban,
        Terrain::Suburban,
        Terrain::Forested,
    ];

    /// The name used in map files.
    pub fn keyword(self) -> &'static str {
        match self {
            Terrain::Rough => "rough",
            Terrain::Mountainous => "mountainous",
            Terrain::Urban => "urban",
            Terrain::Suburban => "suburban",
            Terrain::Forested => "forested",
        }
    }

    /// Parses a map-file keyword.
    pub fn from_keyword(s: &str) -> Option<Terrain> {
        Terrain::ALL.into_iter().find(|t| t.keyword() == s)
    }

    /// The paper's detection probability `p_d` for the terrain type.
    pub fn detection_probability(self) -> f64 {
        match self {
            Terrain::Rough => 0.8,
            Terrain::Mountainous => 0.6,
            Terrain::Urban => 0.2,
            Terrain::Suburban => 0.5,
            Terrain::Forested => 0.25,
        }
    }

    /// True for built-up terrain, where road density is high and
    /// localisation features (walls, corners) are plentiful.
    pub fn is_built_up(self) -> bool {
        matches!(self, Terrain::Urban | Terrain::Suburban)
    }
}

/// A road: a polyline with a class and target speed limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Road {
    pub name: String,
    pub class: RoadClass,
    pub vmin_mph: f64,
    pub vmax_mph: f64,
    pub points: Vec<LatLon>,
}

/// A polygon of one terrain type. Later regions override earlier ones.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub terrain: Terrain,
    pub polygon: Vec<LatLon>,
}

/// A named polygonal obstacle (a loch, a massif) that contour patterns patrol.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    pub name: String,
    pub polygon: Vec<LatLon>,
}

/// A named place with its population (possible target destinations).
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    pub name: String,
    pub pos: LatLon,
    pub population: u64,
}

/// A map in geographic coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    pub name: String,
    /// Attribution lines for the data the map is made from.
    pub attribution: Vec<String>,
    /// Terrain where no region applies.
    pub default_terrain: Terrain,
    pub places: Vec<Place>,
    pub roads: Vec<Road>,
    pub regions: Vec<Region>,
    pub obstacles: Vec<Obstacle>,
    /// Coastline and shore polylines (drawing only).
    pub coast: Vec<Vec<LatLon>>,
}

impl Map {
    /// The map's geographic bounding box `(min, max)`; `None` when it holds no point.
    pub fn bounds(&self) -> Option<(LatLon, LatLon)> {
        let pts = self
            .places
            .iter()
            .map(|p| p.pos)
            .chain(self.roads.iter().flat_map(|r| r.points.iter().copied()));
        let mut out: Option<(LatLon, LatLon)> = None;
        for p in pts {
            let (lo, hi) = out.get_or_insert((p, p));
            lo.lat = lo.lat.min(p.lat);
            lo.lon = lo.lon.min(p.lon);
            hi.lat = hi.lat.max(p.lat);
            hi.lon = hi.lon.max(p.lon);
        }
        out
    }

    /// The `n` most populous places, most populous first (ties by name).
    pub fn most_populous(&self, n: usize) -> Vec<&Place> {
        let mut v: Vec<&Place> = self.places.iter().collect();
        v.sort_by(|a, b| b.population.cmp(&a.population).then(a.name.cmp(&b.name)));
        v.truncate(n);
        v
    }

    /// Finds a place by name (case-insensitive).
    pub fn place(&self, name: &str) -> Option<&Place> {
        self.places
            .iter()
            .find(|p| p.name.eq_ignore_ascii_case(name))
    }
}

/// The built-in Scotland map text (see generators/data/ATTRIBUTION.md).
pub const SCOTLAND_MAP: &str = include_str!("../../data/scotland.map");

/// Parses the built-in Scotland map.
pub fn scotland() -> Result<Map, format::MapError> {
    parse_map(SCOTLAND_MAP)
}
