//! Search-pattern geometry (Sect. 4 and 6 of the paper): each pattern is a
//! flight path (polyline) with its entry and exit points.
//!
//! - spiral (SS): an Archimedean spiral out from the centre, `turns` turns to
//!   the outer radius; entry at the centre, exit on the outer ring;
//! - expanding square (ESS): square legs growing by one track spacing every
//!   two legs, from the centre to the outer half-side;
//! - sector search (SES): `legs` triangles through the centre, each turned by
//!   180°/legs, the standard IAMSAR sector pattern; enters and leaves at the centre;
//! - parallel track (PTS) and creeping line (CLS) lawnmowers: `legs`
//!   straight legs with 180° turns over a rectangle, PTS legs along the
//!   major axis (the road direction), CLS legs across it; entry at the
//!   rectangle's corner nearest the LKP, exit at the far end;
//! - contour (CS): the obstacle's outline pushed out by a margin, flown
//!   once round; entry and exit at the vertex nearest the LKP.

use crate::geom::{polyline_length, vertex_mean, Point};
use std::f64::consts::PI;

/// The kinds of search pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PatternKind {
    Spiral,
    ExpandingSquare,
    Sector,
    ParallelTrack,
    CreepingLine,
    Contour,
}

impl PatternKind {
    /// Short lower-case name used in object names.
    pub fn short(self) -> &'static str {
        match self {
            PatternKind::Spiral => "spiral",
            PatternKind::ExpandingSquare => "square",
            PatternKind::Sector => "sector",
            PatternKind::ParallelTrack => "track",
            PatternKind::CreepingLine => "creep",
            PatternKind::Contour => "contour",
        }
    }

    /// True for the focused patterns used where roads are dense.
    pub fn is_focused(self) -> bool {
        matches!(
            self,
            PatternKind::Spiral | PatternKind::ExpandingSquare | PatternKind::Sector
        )
    }
}

/// A pattern's geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub kind: PatternKind,
    /// The centre of the pattern's bounding circle or rectangle.
    pub centre: Point,
    /// The flight path, entry first and exit last.
    pub path: Vec<Point>,
    /// The covered area as a polygon (circle, rectangle or buffered outline).
    pub area: Vec<Point>,
}

impl Shape {
    /// The entry point.
    pub fn entry(&self) -> Point {
        self.path.first().copied().unwrap_or(self.centre)
    }

    /// The exit point.
    pub fn exit(&self) -> Point {
        self.path.last().copied().unwrap_or(self.centre)
    }

    /// Flight path length, metres.
    pub fn length(&self) -> f64 {
        polyline_length(&self.path)
    }
}

fn circle(c: Point, r: f64, n: usize) -> Vec<Point> {
    (0..n)
        .map(|i| c.polar(2.0 * PI * i as f64 / n as f64, r))
        .collect()
}

/// An Archimedean spiral from `c` out to radius `r` in `turns` turns,
/// starting along `heading` (radians).
pub fn spiral(c: Point, r: f64, turns: u32, heading: f64) -> Shape {
    let turns = turns.max(1);
    let steps = 48 * turns as usize;
    let total = 2.0 * PI * turns as f64;
    let path = (0..=steps)
        .map(|i| {
            let a = total * i as f64 / steps as f64;
            c.polar(heading + a, r * a / total)
        })
        .collect();
    Shape {
        kind: PatternKind::Spiral,
        centre: c,
        path,
        area: circle(c, r, 48),
    }
}

/// An expanding square from `c` to half-side `half`, track spacing
/// `half / turns` (each "turn" is one ring of four legs).
pub fn expanding_square(c: Point, half: f64, turns: u32, heading: f64) -> Shape {
    let rings = turns.max(1) as f64;
    let s = half / rings;
    let mut path = vec![c];
    let mut p = c;
    let mut leg = 1.0;
    let mut dir = heading;
    let legs = 4 * turns.max(1) as usize;
    for i in 0..legs {
        p = p.polar(dir, leg * s);
        path.push(p);
        dir += PI / 2.0;
        if i % 2 == 1 {
            leg += 1.0;
        }
    }
    let area = (0..4)
        .map(|k| c.polar(heading + PI / 4.0 + k as f64 * PI / 2.0, half * 2f64.sqrt()))
        .collect();
    Shape {
        kind: PatternKind::ExpandingSquare,
        centre: c,
        path,
        area,
    }
}

/// A sector search of radius `r` with `legs` triangles (IAMSAR: 3 legs,
/// 120° turns); starts and ends at the centre.
pub fn sector(c: Point, r: f64, legs: u32, heading: f64) -> Shape {
    let legs = legs.max(1);
    let mut path = vec![c];
    for k in 0..legs {
        let a = heading + PI * k as f64 / legs as f64;
        let p1 = c.polar(a, r);
        let p2 = c.polar(a + 2.0 * PI / 3.0, r);
        path.extend([p1, p2, c]);
    }
    Shape {
        kind: PatternKind::Sector,
        centre: c,
        path,
        area: circle(c, r, 48),
    }
}

/// A lawnmower over the rectangle centred at `c`, `long` metres along
/// `axis` (radians) and `short` across it; `legs` straight legs. PTS legs
/// run along the axis, CLS legs across it. The entry is the corner nearest
/// `lkp`, the exit the opposite end.
pub fn lawnmower(
    kind: PatternKind,
    c: Point,
    long: f64,
    short: f64,
    axis: f64,
    legs: u32,
    lkp: Point,
) -> Shape {
    let legs = legs.max(2) as usize;
    let (u, v) = ((axis.cos(), axis.sin()), (-axis.sin(), axis.cos()));
    let at = |a: f64, b: f64| Point::new(c.x + a * u.0 + b * v.0, c.y + a * u.1 + b * v.1);
    let (hl, hs) = (long / 2.0, short / 2.0);
    let corners = [at(-hl, -hs), at(hl, -hs), at(hl, hs), at(-hl, hs)];
    // Choose the corner nearest the LKP: its signs give the sweep directions.
    let (mut best, mut bd) = (0usize, f64::INFINITY);
    for (i, k) in corners.iter().enumerate() {
        let d = k.dist(lkp);
        if d < bd - 1e-9 {
            best = i;
            bd = d;
        }
    }
    let (sa, sb) = match best {
        0 => (-1.0, -1.0),
        1 => (1.0, -1.0),
        2 => (1.0, 1.0),
        _ => (-1.0, 1.0),
    };
    let mut path = Vec::with_capacity(2 * legs);
    for i in 0..legs {
        let f = i as f64 / (legs - 1) as f64;
        let flip = if i % 2 == 0 { 1.0 } else { -1.0 };
        if kind == PatternKind::CreepingLine {
            // Legs across the axis, creeping along it.
            let a = sa * (hl - f * long);
            path.push(at(a, sb * hs * flip));
            path.push(at(a, -sb * hs * flip));
        } else {
            let b = sb * (hs - f * short);
            path.push(at(sa * hl * flip, b));
            path.push(at(-sa * hl * flip, b));
        }
    }
    Shape {
        kind,
        centre: c,
        path,
        area: corners.to_vec(),
    }
}

/// A contour pattern round `polygon`, pushed out by `margin` from its vertex
/// mean; entry and exit at the vertex nearest `lkp`.
pub fn contour(polygon: &[Point], margin: f64, lkp: Point) -> Shape {
    let c = vertex_mean(polygon);
    let out: Vec<Point> = polygon
        .iter()
        .map(|p| {
            let d = p.dist(c);
            if d < 1e-9 {
                *p
            } else {
                c.lerp(*p, (d + margin) / d)
            }
        })
        .collect();
    let start = out
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.dist(lkp).total_cmp(&b.1.dist(lkp)).then(a.0.cmp(&b.0)))
        .map_or(0, |e| e.0);
    let mut path: Vec<Point> = out[start..]
        .iter()
        .chain(out[..start].iter())
        .copied()
        .collect();
    if let Some(&first) = path.first() {
        path.push(first);
    }
    Shape {
        kind: PatternKind::Contour,
        centre: c,
        path,
        area: out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-6;

    #[test]
    fn spiral_enters_at_centre_exits_on_rim() {
        let c = Point::new(100.0, 200.0);
        let s = spiral(c, 2500.0, 3, 0.0);
        assert!(s.entry().dist(c) < EPS);
        assert!((s.exit().dist(c) - 2500.0).abs() < EPS);
        // An Archimedean spiral of 3 turns to r is about π·r·3 long.
        let approx = PI * 2500.0 * 3.0;
        assert!(
            (s.length() - approx).abs() / approx < 0.02,
            "{}",
            s.length()
        );
    }

    #[test]
    fn expanding_square_legs() {
        let s = expanding_square(Point::new(0.0, 0.0), 1000.0, 2, 0.0);
        // Legs 1,1,2,2,3,3,4,4 times spacing 500.
        assert_eq!(s.path.len(), 9);
        assert!((s.length() - 500.0 * 20.0).abs() < EPS);
        assert!(s.entry().dist(Point::new(0.0, 0.0)) < EPS);
    }

    #[test]
    fn sector_returns_to_centre() {
        let c = Point::new(5.0, 5.0);
        let s = sector(c, 1000.0, 3, 0.3);
        assert!(s.entry().dist(c) < EPS && s.exit().dist(c) < EPS);
        // Each triangle: two radii plus a chord of r·√3.
        assert!((s.length() - 3.0 * (2000.0 + 1000.0 * 3f64.sqrt())).abs() < 1e-6);
    }

    #[test]
    fn lawnmower_entry_nearest_lkp_exit_far() {
        let c = Point::new(0.0, 0.0);
        let lkp = Point::new(-10_000.0, -10_000.0);
        for kind in [PatternKind::ParallelTrack, PatternKind::CreepingLine] {
            let s = lawnmower(kind, c, 4000.0, 4000.0, 0.0, 5, lkp);
            assert!(
                s.entry().dist(Point::new(-2000.0, -2000.0)) < EPS,
                "{kind:?} {:?}",
                s.entry()
            );
            assert!(s.exit().dist(lkp) > s.entry().dist(lkp));
            // 5 legs of 4000 m plus 4 steps of 1000 m.
            assert!(
                (s.length() - (5.0 * 4000.0 + 4.0 * 1000.0)).abs() < 1e-6,
                "{}",
                s.length()
            );
        }
    }

    #[test]
    fn contour_closes_on_itself() {
        let sq = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(0.0, 10.0),
        ];
        let s = contour(&sq, 5.0, Point::new(100.0, 100.0));
        assert!(s.entry().dist(s.exit()) < EPS);
        // The (10,10) corner moves 5 m out along the diagonal.
        let k = 10.0 + 5.0 / 2f64.sqrt();
        assert!(s.entry().dist(Point::new(k, k)) < EPS);
        assert_eq!(s.path.len(), 5);
        assert!(s.entry().x > 10.0 && s.entry().y > 10.0);
    }
}
