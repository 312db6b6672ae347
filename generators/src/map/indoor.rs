//! The room of the paper's indoor flights (Sect. 8.2.1): 20.5 m × 8.37 m,
//! as a map. The walls are its `coast` lines (drawing, and where the
//! quadcopter localises well); two tables are obstacles that contour
//! patterns fly round; the tagged target walks along aisles (roads whose
//! speed bounds are walking speeds) towards the doors and desks (places).
//! The layout inside the room is ours: the paper gives only its size.

use super::{LatLon, Map, Obstacle, Place, Road, RoadClass, Terrain};
use crate::geom::{Point, Projection};

/// Length (x, east) and width (y, north) of the room, metres (Sect. 8.2.1).
pub const ROOM: (f64, f64) = (20.5, 8.37);
/// The room's south-west corner.
pub const ORIGIN: LatLon = LatLon {
    lat: 56.0,
    lon: -4.0,
};
/// The target's speed bounds, mph (0.045-0.16 m/s: a slowly moving tagged target, so
/// that the room holds it for a quadcopter mission of a few minutes).
pub const WALK_MPH: (f64, f64) = (0.1, 0.35);

fn at(x: f64, y: f64) -> LatLon {
    let (lat, lon) = Projection::new(ORIGIN.lat, ORIGIN.lon).inverse(Point::new(x, y));
    LatLon { lat, lon }
}

/// The take-off point and the target's last known position: 1.5 m into the
/// room from its south-west corner.
pub fn start() -> LatLon {
    at(1.5, 1.5)
}

/// The room as a map.
pub fn paper_room() -> Map {
    let (lx, ly) = ROOM;
    let aisle = |name: &str, pts: &[(f64, f64)]| Road {
        name: name.into(),
        class: RoadClass::BRoad,
        vmin_mph: WALK_MPH.0,
        vmax_mph: WALK_MPH.1,
        points: pts.iter().map(|&(x, y)| at(x, y)).collect(),
    };
    let place = |name: &str, x: f64, y: f64, weight: u64| Place {
        name: name.into(),
        pos: at(x, y),
        population: weight,
    };
    let table = |name: &str, x0: f64, y0: f64, x1: f64, y1: f64| Obstacle {
        name: name.into(),
        polygon: vec![at(x0, y0), at(x1, y0), at(x1, y1), at(x0, y1)],
    };
    Map {
        name: "Indoor room (Bernardini, Fox & Long 2017, Sect. 8.2.1)".into(),
        attribution: vec!["Room size from the paper; layout: tplan".into()],
        default_terrain: Terrain::Rough,
        places: vec![
            place("East door", lx - 0.5, ly / 2.0, 5),
            place("North-east desk", lx - 2.0, ly - 1.0, 4),
            place("North door", 10.0, ly - 0.5, 3),
            place("South-east desk", lx - 2.5, 1.0, 2),
            place("Middle desk", 10.5, 1.5, 1),
        ],
        roads: vec![
            // The long aisle from the start to the east door.
            aisle(
                "Main aisle",
                &[(1.5, 1.5), (5.0, 4.2), (15.0, 4.2), (lx - 0.5, ly / 2.0)],
            ),
            aisle(
                "North aisle",
                &[(5.0, 4.2), (7.0, ly - 1.0), (lx - 2.0, ly - 1.0)],
            ),
            aisle("Door path", &[(10.0, 4.2), (10.0, ly - 0.5)]),
            aisle("South aisle", &[(5.0, 4.2), (8.0, 1.5), (lx - 2.5, 1.0)]),
        ],
        regions: vec![],
        obstacles: vec![
            table("West table", 6.5, 5.3, 8.5, 6.6),
            table("East table", 12.5, 2.2, 14.5, 3.3),
        ],
        coast: vec![vec![
            at(0.0, 0.0),
            at(lx, 0.0),
            at(lx, ly),
            at(0.0, ly),
            at(0.0, 0.0),
        ]],
    }
}
