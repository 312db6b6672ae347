//! The target: one journey along a route, with one speed drawn per road
//! segment (a run of road with the same speed bounds, cut every
//! `segment` metres), uniformly between the segment's bounds.

use crate::world::Route;
use generators::geom::Point;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// When the target enters each point of its route.
#[derive(Clone, Debug, PartialEq)]
pub struct Journey {
    /// `enter[k]`: time it reaches `route.points[k]` (`enter[0] = 0`).
    pub enter: Vec<f64>,
    /// Speed on step `k` (from point `k` to `k + 1`), m/s.
    pub speed: Vec<f64>,
}

impl Journey {
    /// Draws a journey along `route`.
    pub fn draw(route: &Route, segment: f64, rng: &mut ChaCha8Rng) -> Journey {
        let steps = route.bounds.len();
        let mut speed = Vec::with_capacity(steps);
        let mut run = 0.0;
        let mut current: Option<f64> = None;
        for k in 0..steps {
            let b = route.bounds[k];
            let len = route.points[k].dist(route.points[k + 1]);
            // The same road: the same speed bounds (an edge's length is no part of it).
            let same_road = k > 0 && {
                let prev = route.bounds[k - 1];
                (prev.vmin, prev.vmax) == (b.vmin, b.vmax)
            };
            if current.is_none() || !same_road || run >= segment {
                let v = if b.vmax > b.vmin {
                    rng.random_range(b.vmin..=b.vmax)
                } else {
                    b.vmin
                };
                current = Some(v);
                run = 0.0;
            }
            run += len;
            speed.push(current.unwrap_or(b.vmin));
        }
        let mut enter = Vec::with_capacity(steps + 1);
        let mut t = 0.0;
        enter.push(t);
        for (k, v) in speed.iter().enumerate() {
            t += route.points[k].dist(route.points[k + 1]) / v.max(0.1);
            enter.push(t);
        }
        Journey { enter, speed }
    }

    /// The journey of the run with seed `seed` (ChaCha8 stream 0 of the
    /// run seed, as [`crate::mission::run`] draws it).
    pub fn of_run(route: &Route, segment: f64, seed: u64) -> Journey {
        use rand::SeedableRng;
        Journey::draw(route, segment, &mut ChaCha8Rng::seed_from_u64(seed))
    }

    /// Arrival time at the destination.
    pub fn arrival(&self) -> f64 {
        self.enter.last().copied().unwrap_or(0.0)
    }

    fn step_at(&self, t: f64) -> usize {
        self.enter
            .partition_point(|&e| e <= t)
            .saturating_sub(1)
            .min(self.speed.len().saturating_sub(1))
    }

    /// Where the target is at time `t` (at its destination after arrival).
    pub fn position(&self, route: &Route, t: f64) -> Point {
        if t >= self.arrival() {
            return *route.points.last().unwrap_or(&Point::default());
        }
        let k = self.step_at(t.max(0.0));
        let (t0, t1) = (self.enter[k], self.enter[k + 1]);
        let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
        route.points[k].lerp(route.points[k + 1], f.clamp(0.0, 1.0))
    }

    /// The target's speed at time `t` (0 once arrived).
    pub fn speed_at(&self, t: f64) -> f64 {
        if t >= self.arrival() {
            0.0
        } else {
            self.speed[self.step_at(t.max(0.0))]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::RouteSpec;
    use generators::sat::grid::EdgeSpeed;
    use rand::SeedableRng;

    fn line() -> Route {
        let b = EdgeSpeed {
            vmin: 10.0,
            vmax: 20.0,
            length: 500.0,
        };
        Route {
            spec: RouteSpec {
                origin: "a".into(),
                destination: "b".into(),
            },
            points: (0..=10)
                .map(|i| Point::new(i as f64 * 500.0, 0.0))
                .collect(),
            bounds: vec![b; 10],
        }
    }

    #[test]
    fn one_speed_per_segment_whatever_the_step_lengths() {
        // Steps of unequal length on one road (the graph's edges carry
        // their own lengths): still one speed per `segment` metres.
        let mut r = line();
        for (k, b) in r.bounds.iter_mut().enumerate() {
            b.length = 400.0 + 20.0 * k as f64;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let j = Journey::draw(&r, 2000.0, &mut rng);
        assert_eq!(j.speed[0], j.speed[3]);
        assert_eq!(j.speed[4], j.speed[7]);
        assert_ne!(j.speed[3], j.speed[4]);
    }

    #[test]
    fn speeds_stay_in_bounds_and_change_per_segment() {
        let r = line();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let j = Journey::draw(&r, 2000.0, &mut rng);
        assert!(j.speed.iter().all(|&v| (10.0..=20.0).contains(&v)));
        // Segments of 2000 m: four 500 m steps share one speed.
        assert_eq!(j.speed[0], j.speed[3]);
        assert_ne!(j.speed[3], j.speed[4]);
        let total: f64 = j.speed.iter().map(|v| 500.0 / v).sum();
        assert!((j.arrival() - total).abs() < 1e-9);
        assert_eq!(j.position(&r, 0.0), Point::new(0.0, 0.0));
        assert_eq!(j.position(&r, 1e9), Point::new(5000.0, 0.0));
        let mid = j.position(&r, j.enter[2] + 0.5 * (j.enter[3] - j.enter[2]));
        assert!((mid.x - 1250.0).abs() < 1e-6);
    }
}
