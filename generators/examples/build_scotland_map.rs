//! Builds generators/data/scotland.map from the Scotland data folder
//! (default /work/shared/data/scotland, or the first argument), writing the
//! map to the second argument (default generators/data/scotland.map).
//!
//! `cargo run -p generators --example build_scotland_map [DATA_DIR [OUT]]`
//!
//! How each layer is made is documented in docs/map-format.md.

use generators::geom::{segments_intersect, Point, Projection};
use generators::map::{write_map, LatLon, Map, Obstacle, Place, Region, Road, RoadClass, Terrain};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn ll(lat: f64, lon: f64) -> LatLon {
    LatLon { lat, lon }
}

fn poly(pts: &[(f64, f64)]) -> Vec<LatLon> {
    pts.iter().map(|&(a, b)| ll(a, b)).collect()
}

/// OSGB36 National Grid (metres) to WGS84 latitude/longitude: the Ordnance
/// Survey's inverse transverse Mercator on the Airy 1830 ellipsoid, then a
/// 7-parameter Helmert shift (accurate to a few metres).
fn bng_to_wgs84(e: f64, n: f64) -> LatLon {
    let (a, b) = (6_377_563.396_f64, 6_356_256.909_f64);
    let f0 = 0.999_601_271_7;
    let (lat0, lon0) = (49.0_f64.to_radians(), (-2.0_f64).to_radians());
    let (n0, e0) = (-100_000.0, 400_000.0);
    let e2 = 1.0 - (b * b) / (a * a);
    let nn = (a - b) / (a + b);
    let meridian = |lat: f64| {
        let (dl, sl) = (lat - lat0, lat + lat0);
        b * f0
            * ((1.0 + nn + 1.25 * nn * nn + 1.25 * nn.powi(3)) * dl
                - (3.0 * nn + 3.0 * nn * nn + 2.625 * nn.powi(3)) * dl.sin() * sl.cos()
                + (1.875 * nn * nn + 1.875 * nn.powi(3)) * (2.0 * dl).sin() * (2.0 * sl).cos()
                - (35.0 / 24.0) * nn.powi(3) * (3.0 * dl).sin() * (3.0 * sl).cos())
    };
    let mut lat = lat0;
    let mut m = 0.0;
    for _ in 0..50 {
        lat += (n - n0 - m) / (a * f0);
        m = meridian(lat);
        if (n - n0 - m).abs() < 1e-5 {
            break;
        }
    }
    let (s, c, t) = (lat.sin(), lat.cos(), lat.tan());
    let nu = a * f0 / (1.0 - e2 * s * s).sqrt();
    let rho = a * f0 * (1.0 - e2) / (1.0 - e2 * s * s).powf(1.5);
    let eta2 = nu / rho - 1.0;
    let sec = 1.0 / c;
    let vii = t / (2.0 * rho * nu);
    let viii = t / (24.0 * rho * nu.powi(3)) * (5.0 + 3.0 * t * t + eta2 - 9.0 * t * t * eta2);
    let ix = t / (720.0 * rho * nu.powi(5)) * (61.0 + 90.0 * t * t + 45.0 * t.powi(4));
    let x = sec / nu;
    let xi = sec / (6.0 * nu.powi(3)) * (nu / rho + 2.0 * t * t);
    let xii = sec / (120.0 * nu.powi(5)) * (5.0 + 28.0 * t * t + 24.0 * t.powi(4));
    let xiia = sec / (5040.0 * nu.powi(7))
        * (61.0 + 662.0 * t * t + 1320.0 * t.powi(4) + 720.0 * t.powi(6));
    let de = e - e0;
    let phi = lat - vii * de * de + viii * de.powi(4) - ix * de.powi(6);
    let lam = lon0 + x * de - xi * de.powi(3) + xii * de.powi(5) - xiia * de.powi(7);
    // OSGB36 geodetic -> cartesian -> Helmert -> WGS84 geodetic.
    let (sp, cp) = (phi.sin(), phi.cos());
    let nu = a / (1.0 - e2 * sp * sp).sqrt();
    let (x1, y1, z1) = (
        nu * cp * lam.cos(),
        nu * cp * lam.sin(),
        (1.0 - e2) * nu * sp,
    );
    let (tx, ty, tz) = (446.448, -125.157, 542.060);
    let sc = 1.0 - 20.4894e-6;
    let rad = |sec: f64| (sec / 3600.0).to_radians();
    let (rx, ry, rz) = (rad(0.1502), rad(0.2470), rad(0.8421));
    let x2 = tx + sc * x1 - rz * y1 + ry * z1;
    let y2 = ty + rz * x1 + sc * y1 - rx * z1;
    let z2 = tz - ry * x1 + rx * y1 + sc * z1;
    let (a2, b2) = (6_378_137.0_f64, 6_356_752.314_245_f64);
    let e22 = 1.0 - (b2 * b2) / (a2 * a2);
    let p = x2.hypot(y2);
    let mut phi2 = z2.atan2(p * (1.0 - e22));
    for _ in 0..10 {
        let nu2 = a2 / (1.0 - e22 * phi2.sin().powi(2)).sqrt();
        phi2 = (z2 + e22 * nu2 * phi2.sin()).atan2(p);
    }
    ll(phi2.to_degrees(), y2.atan2(x2).to_degrees())
}

fn read_places(dir: &Path) -> Res<Vec<Place>> {
    let text = std::fs::read_to_string(dir.join("places.csv"))?;
    let mut out = Vec::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 5 || f[1] == "Meikle Earnock" {
            continue;
        }
        out.push(Place {
            name: f[1].to_string(),
            pos: ll(f[2].parse()?, f[3].parse()?),
            population: f[4].parse().unwrap_or(0),
        });
    }
    Ok(out)
}

fn read_coast(dir: &Path) -> Res<(Vec<Vec<LatLon>>, Vec<Obstacle>)> {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("coast_lakes.geojson"))?)?;
    let mut coast = Vec::new();
    let mut lakes = Vec::new();
    for f in v["features"].as_array().ok_or("no features")? {
        let pts: Vec<LatLon> = f["geometry"]["coordinates"]
            .as_array()
            .ok_or("no coordinates")?
            .iter()
            .filter_map(|c| Some(ll(c[1].as_f64()?, c[0].as_f64()?)))
            .collect();
        if f["properties"]["layer"] == "ne_10m_lakes" {
            // Lough Neagh (Northern Ireland) lies outside Scotland.
            if pts.iter().all(|p| p.lon > -6.0) && pts.len() >= 3 {
                let name = if pts.iter().any(|p| p.lat > 57.1) {
                    "Loch Ness"
                } else {
                    "Loch Lochy"
                };
                lakes.push(Obstacle {
                    name: name.into(),
                    polygon: pts,
                });
            }
        } else {
            coast.push(pts);
        }
    }
    Ok((coast, lakes))
}

fn read_roads(dir: &Path) -> Res<(Vec<Road>, BTreeMap<String, LatLon>)> {
    let v: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("roads.json"))?)?;
    let mut nodes = BTreeMap::new();
    for (name, n) in v["nodes"].as_object().ok_or("no nodes")? {
        let lat = n["lat"].as_f64().ok_or("node lat")?;
        let lon = n["lon"].as_f64().ok_or("node lon")?;
        nodes.insert(name.clone(), ll(lat, lon));
    }
    let mut roads: Vec<Road> = Vec::new();
    let mut last_end: Option<(String, String)> = None;
    for e in v["edges"].as_array().ok_or("no edges")? {
        let road = e["road"].as_str().ok_or("edge road")?.to_string();
        let class = if e["cls"] == "motorway" {
            RoadClass::Motorway
        } else {
            RoadClass::ARoad
        };
        let a = e["a"].as_str().ok_or("edge a")?.to_string();
        let b = e["b"].as_str().ok_or("edge b")?.to_string();
        let pa = *nodes.get(&a).ok_or("unknown node")?;
        let pb = *nodes.get(&b).ok_or("unknown node")?;
        let chained = last_end.as_ref() == Some(&(road.clone(), a.clone()));
        match roads.last_mut() {
            Some(r) if chained => r.points.push(pb),
            _ => {
                let (vmin, vmax) = class.default_speeds_mph();
                roads.push(Road {
                    name: road.clone(),
                    class,
                    vmin_mph: vmin,
                    vmax_mph: vmax,
                    points: vec![pa, pb],
                });
            }
        }
        last_end = Some((road, b));
    }
    Ok((roads, nodes))
}

/// The coastline and loch shores as plane segments, to keep links off the water.
struct Shore {
    projection: Projection,
    segments: Vec<(Point, Point)>,
}

impl Shore {
    fn new(coast: &[Vec<LatLon>], lakes: &[Obstacle]) -> Shore {
        let projection = Projection::new(56.5, -4.0);
        let mut segments = Vec::new();
        for line in coast.iter().chain(lakes.iter().map(|l| &l.polygon)) {
            for w in line.windows(2) {
                segments.push((
                    projection.forward(w[0].lat, w[0].lon),
                    projection.forward(w[1].lat, w[1].lon),
                ));
            }
        }
        Shore {
            projection,
            segments,
        }
    }

    fn point(&self, p: &LatLon) -> Point {
        self.projection.forward(p.lat, p.lon)
    }

    /// True when the straight link `a`-`b` crosses a shore.
    fn crosses(&self, a: Point, b: Point) -> bool {
        self.segments.iter().any(|&(c, d)| {
            c.x.max(d.x) >= a.x.min(b.x)
                && c.x.min(d.x) <= a.x.max(b.x)
                && c.y.max(d.y) >= a.y.min(b.y)
                && c.y.min(d.y) <= a.y.max(b.y)
                && segments_intersect(a, b, c, d)
        })
    }
}

/// Minor roads from the postcode grid (every live postcode is on a street):
/// in each row and each column of the 1 km grid, a run of cells with at
/// least 5 postcodes (suburban or urban) carries a street through the cells'
/// middles, so towns get a 1 km street mesh; every cell with 1-4 postcodes
/// (farms, hamlets) gets a lane to the centre of its neighbour (of the eight)
/// with the most postcodes, more than its own, unless the lane would cross
/// a shore. Class b-road (20-30 mph).
fn local_roads(dir: &Path, shore: &Shore) -> Res<Vec<Road>> {
    let text = std::fs::read_to_string(dir.join("postcode_density_1km_bng.csv"))?;
    let mut cells: BTreeMap<(i64, i64), u32> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 3 {
            continue;
        }
        let (e, n, c): (i64, i64, u32) = (f[0].parse()?, f[1].parse()?, f[2].parse()?);
        if c > 0 {
            cells.insert((e, n), c);
        }
    }
    let km = |e: f64, n: f64| bng_to_wgs84(e * 1000.0, n * 1000.0);
    let (vmin, vmax) = RoadClass::BRoad.default_speeds_mph();
    let road = |name: String, points: Vec<LatLon>| Road {
        name,
        class: RoadClass::BRoad,
        vmin_mph: vmin,
        vmax_mph: vmax,
        points,
    };
    let built = |e: i64, n: i64| cells.get(&(e, n)).is_some_and(|&c| c >= 5);
    let mut out = Vec::new();
    // Streets along rows (east-west) and columns (north-south).
    for horizontal in [true, false] {
        let mut keys: Vec<(i64, i64)> = cells
            .keys()
            .filter(|&&(e, n)| built(e, n))
            .map(|&(e, n)| if horizontal { (n, e) } else { (e, n) })
            .collect();
        keys.sort_unstable();
        let mut i = 0;
        while i < keys.len() {
            let (line, first) = keys[i];
            let mut last = first;
            while i + 1 < keys.len() && keys[i + 1] == (line, last + 1) {
                i += 1;
                last += 1;
            }
            let mid = line as f64 + 0.5;
            let (a, b) = (first as f64, last as f64 + 1.0);
            let points = if horizontal {
                vec![km(a, mid), km(b, mid)]
            } else {
                vec![km(mid, a), km(mid, b)]
            };
            out.push(road(format!("s{}", out.len() + 1), points));
            i += 1;
        }
    }
    // Lanes from the rural cells uphill to a busier neighbour.
    for (&(e, n), &c) in cells.iter().filter(|e| *e.1 < 5) {
        let mut best: Option<((i64, i64), u32)> = None;
        for de in -1..=1 {
            for dn in -1..=1 {
                let k = (e + de, n + dn);
                if let Some(&ck) = cells.get(&k) {
                    if ck > c && best.is_none_or(|b| ck > b.1) {
                        best = Some((k, ck));
                    }
                }
            }
        }
        let Some(((e2, n2), _)) = best else { continue };
        let (a, b) = (
            km(e as f64 + 0.5, n as f64 + 0.5),
            km(e2 as f64 + 0.5, n2 as f64 + 0.5),
        );
        if shore.crosses(shore.point(&a), shore.point(&b)) {
            continue;
        }
        out.push(road(format!("l{}", out.len() + 1), vec![a, b]));
    }
    Ok(out)
}

/// B roads: each place not on the trunk network, most populous first, joins
/// the two nearest already-connected points within 25 km whose straight
/// link crosses no coastline or loch shore.
fn b_roads(
    places: &[Place],
    nodes: &BTreeMap<String, LatLon>,
    coast: &[Vec<LatLon>],
    lakes: &[Obstacle],
) -> Vec<Road> {
    let pr = Projection::new(56.5, -4.0);
    let pt = |p: &LatLon| pr.forward(p.lat, p.lon);
    let mut shore: Vec<(Point, Point)> = Vec::new();
    for line in coast.iter().chain(lakes.iter().map(|l| &l.polygon)) {
        for w in line.windows(2) {
            shore.push((pt(&w[0]), pt(&w[1])));
        }
    }
    let crosses = |a: Point, b: Point| {
        shore.iter().any(|&(c, d)| {
            c.x.max(d.x) >= a.x.min(b.x)
                && c.x.min(d.x) <= a.x.max(b.x)
                && c.y.max(d.y) >= a.y.min(b.y)
                && c.y.min(d.y) <= a.y.max(b.y)
                && segments_intersect(a, b, c, d)
        })
    };
    let mut connected: Vec<(String, Point, LatLon)> =
        nodes.iter().map(|(n, p)| (n.clone(), pt(p), *p)).collect();
    let mut sorted: Vec<&Place> = places
        .iter()
        .filter(|p| !nodes.contains_key(&p.name))
        .collect();
    sorted.sort_by(|a, b| b.population.cmp(&a.population).then(a.name.cmp(&b.name)));
    let mut out = Vec::new();
    for p in sorted {
        let here = pt(&p.pos);
        let mut cands: Vec<(f64, usize)> = connected
            .iter()
            .enumerate()
            .map(|(i, c)| (c.1.dist(here), i))
            .filter(|&(d, _)| d > 200.0 && d < 25_000.0)
            .collect();
        cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut links = 0;
        for (_, i) in cands.into_iter().take(8) {
            if links == 2 {
                break;
            }
            if crosses(here, connected[i].1) {
                continue;
            }
            let (vmin, vmax) = RoadClass::BRoad.default_speeds_mph();
            out.push(Road {
                name: format!("B {}-{}", p.name, connected[i].0),
                class: RoadClass::BRoad,
                vmin_mph: vmin,
                vmax_mph: vmax,
                points: vec![p.pos, connected[i].2],
            });
            links += 1;
        }
        if links > 0 {
            connected.push((p.name.clone(), here, p.pos));
        }
    }
    out
}

/// Urban (>= 40 postcodes per km²) and suburban (5-39) regions from the
/// 1 km postcode grid: runs of equal cells along a grid row, merged with
/// identical runs in the rows above, as rectangles.
fn density_regions(dir: &Path) -> Res<Vec<Region>> {
    let text = std::fs::read_to_string(dir.join("postcode_density_1km_bng.csv"))?;
    let mut cells: BTreeMap<(i64, i64), Terrain> = BTreeMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 3 {
            continue;
        }
        let (e, n, c): (i64, i64, u32) = (f[0].parse()?, f[1].parse()?, f[2].parse()?);
        let t = match c {
            40.. => Terrain::Urban,
            5..=39 => Terrain::Suburban,
            _ => continue,
        };
        cells.insert((n, e), t);
    }
    // Runs per row: (n, e0, e1, terrain).
    let mut runs: Vec<(i64, i64, i64, Terrain)> = Vec::new();
    for (&(n, e), &t) in &cells {
        match runs.last_mut() {
            Some(r) if r.0 == n && r.2 + 1 == e && r.3 == t => r.2 = e,
            _ => runs.push((n, e, e, t)),
        }
    }
    // Merge vertically: (e0, e1, terrain) -> open rectangle (n0, n1).
    let mut open: BTreeMap<(i64, i64, Terrain), (i64, i64)> = BTreeMap::new();
    let mut rects: Vec<(i64, i64, i64, i64, Terrain)> = Vec::new();
    for (n, e0, e1, t) in runs {
        match open.get_mut(&(e0, e1, t)) {
            Some(r) if r.1 + 1 == n => r.1 = n,
            _ => {
                if let Some((n0, n1)) = open.insert((e0, e1, t), (n, n)) {
                    rects.push((e0, e1, n0, n1, t));
                }
            }
        }
    }
    rects.extend(
        open.into_iter()
            .map(|((e0, e1, t), (n0, n1))| (e0, e1, n0, n1, t)),
    );
    // Suburban first so urban overrides it where they touch.
    rects.sort_by_key(|r| (r.4 == Terrain::Urban, r.2, r.0));
    Ok(rects
        .into_iter()
        .map(|(e0, e1, n0, n1, t)| {
            let km = |e: i64, n: i64| bng_to_wgs84(e as f64 * 1000.0, n as f64 * 1000.0);
            Region {
                terrain: t,
                polygon: vec![
                    km(e0, n0),
                    km(e1 + 1, n0),
                    km(e1 + 1, n1 + 1),
                    km(e0, n1 + 1),
                ],
            }
        })
        .collect())
}

fn hand_regions() -> Vec<Region> {
    let m = |pts: &[(f64, f64)]| Region {
        terrain: Terrain::Mountainous,
        polygon: poly(pts),
    };
    let f = |pts: &[(f64, f64)]| Region {
        terrain: Terrain::Forested,
        polygon: poly(pts),
    };
    vec![
        // The Highlands north-west of the Highland Boundary Fault
        // (Helensburgh to Stonehaven), leaving out the Moray and Buchan lowlands.
        m(&[
            (56.00, -4.73),
            (56.18, -4.38),
            (56.38, -4.00),
            (56.57, -3.58),
            (56.62, -3.35),
            (56.69, -3.00),
            (56.81, -2.66),
            (56.96, -2.21),
            (57.05, -2.55),
            (57.20, -2.90),
            (57.30, -3.20),
            (57.40, -3.50),
            (57.45, -3.90),
            (57.42, -4.15),
            (57.50, -4.45),
            (57.60, -4.50),
            (57.80, -4.40),
            (58.00, -4.00),
            (58.30, -3.90),
            (58.55, -4.00),
            (58.62, -5.00),
            (58.20, -5.40),
            (57.50, -5.80),
            (57.00, -5.90),
            (56.60, -5.80),
            (56.30, -5.60),
            (56.00, -5.40),
            (55.90, -5.00),
        ]),
        // The Southern Uplands' high ground (Moffat and Lowther hills).
        m(&[
            (55.30, -3.90),
            (55.30, -3.35),
            (55.50, -3.20),
            (55.52, -3.55),
            (55.45, -3.90),
        ]),
        f(&[
            (55.00, -4.75),
            (55.00, -4.30),
            (55.20, -4.20),
            (55.25, -4.45),
            (55.18, -4.70),
        ]), // Galloway
        f(&[
            (56.05, -5.05),
            (56.05, -4.85),
            (56.25, -4.80),
            (56.25, -5.00),
        ]), // Argyll
        f(&[
            (56.12, -4.65),
            (56.12, -4.35),
            (56.25, -4.30),
            (56.28, -4.55),
        ]), // Queen Elizabeth
        f(&[
            (56.62, -4.00),
            (56.62, -3.60),
            (56.75, -3.60),
            (56.75, -4.00),
        ]), // Tay Forest
        f(&[
            (55.55, -3.25),
            (55.55, -2.95),
            (55.68, -2.95),
            (55.68, -3.25),
        ]), // Tweed Valley
        f(&[
            (57.12, -3.85),
            (57.12, -3.60),
            (57.20, -3.60),
            (57.20, -3.85),
        ]), // Glenmore
    ]
}

fn hand_obstacles() -> Vec<Obstacle> {
    let o = |name: &str, pts: &[(f64, f64)]| Obstacle {
        name: name.into(),
        polygon: poly(pts),
    };
    vec![
        o(
            "Loch Lomond",
            &[
                (56.005, -4.59),
                (56.03, -4.52),
                (56.08, -4.52),
                (56.12, -4.60),
                (56.20, -4.65),
                (56.29, -4.71),
                (56.30, -4.73),
                (56.20, -4.68),
                (56.12, -4.67),
                (56.07, -4.66),
                (56.02, -4.63),
            ],
        ),
        o(
            "Loch Tay",
            &[
                (56.465, -4.31),
                (56.52, -4.18),
                (56.58, -3.99),
                (56.59, -4.00),
                (56.53, -4.19),
                (56.475, -4.32),
            ],
        ),
        o(
            "Loch Leven",
            &[
                (56.18, -3.42),
                (56.18, -3.35),
                (56.21, -3.33),
                (56.23, -3.38),
                (56.21, -3.43),
            ],
        ),
        o(
            "Campsie Fells",
            &[
                (55.99, -4.40),
                (55.99, -4.15),
                (56.04, -4.10),
                (56.07, -4.25),
                (56.05, -4.40),
            ],
        ),
        o(
            "Pentland Hills",
            &[
                (55.87, -3.22),
                (55.89, -3.26),
                (55.80, -3.45),
                (55.75, -3.50),
                (55.74, -3.46),
                (55.83, -3.28),
            ],
        ),
        o(
            "Ochil Hills",
            &[
                (56.14, -3.88),
                (56.17, -3.55),
                (56.30, -3.30),
                (56.33, -3.38),
                (56.24, -3.70),
                (56.19, -3.90),
            ],
        ),
    ]
}

fn main() -> Res<()> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "/work/shared/data/scotland".into()),
    );
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/data/scotland.map").into()),
    );
    let places = read_places(&dir)?;
    let (coast, lakes) = read_coast(&dir)?;
    let (mut roads, nodes) = read_roads(&dir)?;
    roads.extend(b_roads(&places, &nodes, &coast, &lakes));
    roads.extend(local_roads(&dir, &Shore::new(&coast, &lakes))?);
    let mut regions = hand_regions();
    regions.extend(density_regions(&dir)?);
    let mut obstacles = lakes;
    obstacles.extend(hand_obstacles());
    let map = Map {
        name: "Scotland".into(),
        attribution: vec![
            "Places and road nodes: GeoNames, geonames.org (CC BY 4.0)".into(),
            "Coastline and lochs: Natural Earth (public domain)".into(),
            "Urban/suburban terrain: Contains OS data (c) Crown copyright and database right; Contains Royal Mail data (c) Royal Mail copyright and database right; Contains National Statistics data (c) Crown copyright and database right (OGL v3)".into(),
            "Trunk routes, B roads, mountain, forest and obstacle outlines: hand-made approximations (tplan)".into(),
        ],
        default_terrain: Terrain::Rough,
        places,
        roads,
        regions,
        obstacles,
        coast,
    };
    let comments = vec![
        "Built by `cargo run -p generators --example build_scotland_map` from shared/data/scotland.".to_string(),
        "Format: docs/map-format.md. Attributions: generators/data/ATTRIBUTION.md and the attribution records below.".to_string(),
    ];
    let text = write_map(&map, &comments);
    pddl::output::write_atomically(&out, text.as_bytes())?;
    eprintln!(
        "wrote {} ({} bytes): {} places, {} roads, {} regions, {} obstacles, {} coast lines",
        out.display(),
        text.len(),
        map.places.len(),
        map.roads.len(),
        map.regions.len(),
        map.obstacles.len(),
        map.coast.len()
    );
    Ok(())
}
