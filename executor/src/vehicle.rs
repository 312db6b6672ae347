//! The vehicles' state and motion: a fixed-wing UAV (cruise speed, orbit
//! while tracking) and a quadcopter (take-off and landing, battery drained
//! per manoeuvre, confusion grown over poor-localisation cells and reset by
//! relocalise, recharge on the ground). Both fly along polylines at a
//! constant speed; the control problem is assumed solved, as in the paper.

use crate::config::SimConfig;
use generators::geom::Point;

/// Which vehicle flies, with the numbers the simulated world uses.
#[derive(Clone, Debug, PartialEq)]
pub enum VehicleModel {
    Uav {
        speed: f64,
    },
    Quadcopter {
        speed: f64,
        /// Battery percent per second of flight in the simulated wind.
        rate: f64,
        takeoff_factor: f64,
        capacity: f64,
    },
}

impl VehicleModel {
    /// The UAV of the settings.
    pub fn uav(cfg: &SimConfig) -> VehicleModel {
        VehicleModel::Uav {
            speed: cfg.uav.cruise_speed,
        }
    }

    /// The quadcopter of the settings (100 % battery capacity).
    pub fn quadcopter(cfg: &SimConfig) -> VehicleModel {
        VehicleModel::Quadcopter {
            speed: cfg.quadcopter.speed,
            rate: cfg.quadcopter.drain_rate(),
            takeoff_factor: cfg.quadcopter.takeoff_factor,
            capacity: 100.0,
        }
    }

    /// Flight speed, m/s.
    pub fn speed(&self) -> f64 {
        match self {
            VehicleModel::Uav { speed } | VehicleModel::Quadcopter { speed, .. } => *speed,
        }
    }
}

/// The vehicle as the world knows it.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleState {
    pub pos: Point,
    pub airborne: bool,
    /// Percent of a full charge (the UAV's stays at 100).
    pub battery: f64,
    pub confusion: f64,
}

impl VehicleState {
    /// Airborne with a full battery at `pos` (the UAV, or a flying quadcopter).
    pub fn flying_at(pos: Point) -> VehicleState {
        VehicleState {
            pos,
            airborne: true,
            battery: 100.0,
            confusion: 0.0,
        }
    }

    /// On the ground with a full battery (a quadcopter before take-off).
    pub fn landed_at(pos: Point) -> VehicleState {
        VehicleState {
            airborne: false,
            ..VehicleState::flying_at(pos)
        }
    }
}

/// A polyline flown at constant speed from a start time.
#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    pub path: Vec<Point>,
    /// Arc length at each vertex.
    cumulative: Vec<f64>,
    pub speed: f64,
}

impl Flight {
    /// The flight along `path` at `speed`.
    pub fn new(path: Vec<Point>, speed: f64) -> Flight {
        let mut cumulative = Vec::with_capacity(path.len());
        let mut acc = 0.0;
        for (i, p) in path.iter().enumerate() {
            if i > 0 {
                acc += path[i - 1].dist(*p);
            }
            cumulative.push(acc);
        }
        Flight {
            path,
            cumulative,
            speed: speed.max(1e-6),
        }
    }

    /// Length, metres.
    pub fn length(&self) -> f64 {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// Seconds to fly it.
    pub fn duration(&self) -> f64 {
        self.length() / self.speed
    }

    /// Where the vehicle is `elapsed` seconds into the flight.
    pub fn position(&self, elapsed: f64) -> Point {
        let Some(&first) = self.path.first() else {
            return Point::default();
        };
        let s = (elapsed * self.speed).clamp(0.0, self.length());
        let k = self.cumulative.partition_point(|&c| c <= s);
        if k == 0 {
            return first;
        }
        if k >= self.path.len() {
            return *self.path.last().unwrap_or(&first);
        }
        let (a, b) = (self.cumulative[k - 1], self.cumulative[k]);
        let f = if b > a { (s - a) / (b - a) } else { 1.0 };
        self.path[k - 1].lerp(self.path[k], f)
    }
}

/// The UAV's position on its tracking orbit round `target` at time `t`.
pub fn orbit_position(target: Point, radius: f64, speed: f64, t: f64) -> Point {
    let omega = speed / radius.max(1.0);
    target.polar(omega * t, radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flight_interpolates_by_arc_length() {
        let f = Flight::new(
            vec![
                Point::new(0.0, 0.0),
                Point::new(100.0, 0.0),
                Point::new(100.0, 100.0),
            ],
            10.0,
        );
        assert_eq!(f.duration(), 20.0);
        assert_eq!(f.position(5.0), Point::new(50.0, 0.0));
        assert_eq!(f.position(15.0), Point::new(100.0, 50.0));
        assert_eq!(f.position(99.0), Point::new(100.0, 100.0));
    }
}
