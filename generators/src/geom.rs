//! Plane geometry in metres: points, polylines, polygons, and the projection
//! from WGS84 latitude/longitude to a local plane.

/// Tolerance for geometric comparisons, in metres.
pub const EPS_M: f64 = 1e-6;

/// A point in the local plane (metres east, metres north of the projection centre).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    /// A point from its coordinates.
    pub const fn new(x: f64, y: f64) -> Point {
        Point { x, y }
    }

    /// Euclidean distance.
    pub fn dist(self, o: Point) -> f64 {
        (self.x - o.x).hypot(self.y - o.y)
    }

    /// `self + (dx, dy)`.
    pub fn offset(self, dx: f64, dy: f64) -> Point {
        Point::new(self.x + dx, self.y + dy)
    }

    /// The point at `len` metres from `self` along the bearing `angle`
    /// (radians, counter-clockwise from east).
    pub fn polar(self, angle: f64, len: f64) -> Point {
        Point::new(self.x + len * angle.cos(), self.y + len * angle.sin())
    }

    /// Linear interpolation: `self` at 0, `o` at 1.
    pub fn lerp(self, o: Point, t: f64) -> Point {
        Point::new(self.x + (o.x - self.x) * t, self.y + (o.y - self.y) * t)
    }
}

/// Length of a polyline.
pub fn polyline_length(pts: &[Point]) -> f64 {
    pts.windows(2).map(|w| w[0].dist(w[1])).sum()
}

/// Even-odd point-in-polygon test (the polygon is implicitly closed).
pub fn point_in_polygon(p: Point, poly: &[Point]) -> bool {
    let n = poly.len();
    if n < 3 {
        return false;
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from `p` to the segment `a`-`b`.
pub fn dist_to_segment(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let len2 = dx * dx + dy * dy;
    if len2 < EPS_M * EPS_M {
        return p.dist(a);
    }
    let t = (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0);
    p.dist(a.lerp(b, t))
}

/// True when the closed segments `a`-`b` and `c`-`d` cross or touch.
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    fn orient(p: Point, q: Point, r: Point) -> f64 {
        (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x)
    }
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    ((d1 > 0.0) != (d2 > 0.0)) && ((d3 > 0.0) != (d4 > 0.0))
}

/// Axis-aligned bounding box of a point set; `None` when empty.
pub fn bbox(pts: &[Point]) -> Option<(Point, Point)> {
    let first = *pts.first()?;
    let mut lo = first;
    let mut hi = first;
    for p in pts {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    Some((lo, hi))
}

/// Centroid of a polygon's vertices (the vertex mean: enough to place labels
/// and to sort obstacles).
pub fn vertex_mean(pts: &[Point]) -> Point {
    if pts.is_empty() {
        return Point::default();
    }
    let n = pts.len() as f64;
    Point::new(
        pts.iter().map(|p| p.x).sum::<f64>() / n,
        pts.iter().map(|p| p.y).sum::<f64>() / n,
    )
}

/// Mean Earth radius used by the projection, metres.
pub const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// Equirectangular projection around a centre: `x = R·Δλ·cos φ0`,
/// `y = R·Δφ`. Within 100 km of the centre at Scottish latitudes the scale
/// error stays below 3 % east-west and is nil north-south
/// (see docs/map-format.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    pub lat0: f64,
    pub lon0: f64,
    cos_lat0: f64,
}

impl Projection {
    /// The projection centred at `(lat0, lon0)` (degrees).
    pub fn new(lat0: f64, lon0: f64) -> Projection {
        Projection {
            lat0,
            lon0,
            cos_lat0: lat0.to_radians().cos(),
        }
    }

    /// Latitude/longitude (degrees) to the plane.
    pub fn forward(&self, lat: f64, lon: f64) -> Point {
        Point::new(
            EARTH_RADIUS_M * (lon - self.lon0).to_radians() * self.cos_lat0,
            EARTH_RADIUS_M * (lat - self.lat0).to_radians(),
        )
    }

    /// The plane back to latitude/longitude (degrees).
    pub fn inverse(&self, p: Point) -> (f64, f64) {
        let lat = self.lat0 + (p.y / EARTH_RADIUS_M).to_degrees();
        let lon = self.lon0 + (p.x / (EARTH_RADIUS_M * self.cos_lat0)).to_degrees();
        (lat, lon)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_round_trips_and_scales() {
        let pr = Projection::new(56.0, -4.0);
        let p = pr.forward(56.5, -3.5);
        let (lat, lon) = pr.inverse(p);
        assert!((lat - 56.5).abs() < 1e-9 && (lon + 3.5).abs() < 1e-9);
        // 0.5 degree of latitude is about 55.6 km.
        assert!((p.y - 55_597.0).abs() < 50.0, "{}", p.y);
    }

    #[test]
    fn polygon_and_segments() {
        let sq = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 2.0),
            Point::new(0.0, 2.0),
        ];
        assert!(point_in_polygon(Point::new(1.0, 1.0), &sq));
        assert!(!point_in_polygon(Point::new(3.0, 1.0), &sq));
        assert!(segments_intersect(sq[0], sq[2], sq[1], sq[3]));
        assert!(!segments_intersect(sq[0], sq[1], sq[2], sq[3]));
        assert!((dist_to_segment(Point::new(1.0, 5.0), sq[2], sq[3]) - 3.0).abs() < 1e-12);
        assert!((polyline_length(&sq) - 6.0).abs() < 1e-12);
    }
}
