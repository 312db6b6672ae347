//! Mission settings: the vehicle, its flight profile, and the simulation
//! and pattern parameters (defaults after Sect. 8.1 of the paper).

use super::candidates::PatternParams;
use crate::map::LatLon;

/// The observing vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Vehicle {
    /// Fixed-wing UAV (the paper's simulation, Sect. 8.1).
    Uav,
    /// Quadcopter with a flight-time envelope (`operate`).
    QuadOperate,
    /// Quadcopter whose mission is split by battery recharges.
    QuadRecharge,
}

impl Vehicle {
    /// True for both quadcopter variants.
    pub fn is_quadcopter(self) -> bool {
        !matches!(self, Vehicle::Uav)
    }
}

/// Where the probability map comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PdSource {
    /// Monte Carlo simulation of the target (the paper's method).
    Mcs,
    /// The hand-built road/terrain/distance map (the paper's baseline).
    Heuristic,
}

/// Wind setting for the quadcopter's battery use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wind {
    Light,
    Strong,
}

/// The vehicle's flight parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// Cruise and search speed, m/s.
    pub speed: f64,
    pub patterns: PatternParams,
    /// Quadcopter: flight time on a full battery, seconds.
    pub endurance: f64,
    pub takeoff: f64,
    pub land: f64,
    pub recharge: f64,
    pub hover: f64,
    pub relocalise: f64,
    pub wind: Wind,
    /// Confusion per cell of distance from good localisation (`J`).
    pub confusion_per_cell: f64,
    /// Metric weight of the confusion (`K`).
    pub confusion_weight: f64,
    /// Confusion threshold; `None`: twice the median pattern confusion.
    pub max_confusion: Option<f64>,
}

impl Profile {
    /// The fixed-wing UAV: 40 m/s, circles 2500/4000 m, rectangles 4000/9000 m.
    pub fn uav() -> Profile {
        Profile {
            speed: 40.0,
            patterns: PatternParams {
                small_radius: 2500.0,
                large_radius: 4000.0,
                small_side: 4000.0,
                large_side: 9000.0,
                turns: 2,
                legs: 5,
                contour_margin: 500.0,
                dense_threshold: 0.3,
                near_fraction: 0.25,
            },
            endurance: f64::INFINITY,
            takeoff: 0.0,
            land: 0.0,
            recharge: 0.0,
            hover: 0.0,
            relocalise: 0.0,
            wind: Wind::Light,
            confusion_per_cell: 0.0,
            confusion_weight: 0.0,
            max_confusion: None,
        }
    }

    /// The quadcopter: 15 m/s, 20 min flights, small patterns.
    pub fn quadcopter() -> Profile {
        Profile {
            speed: 15.0,
            patterns: PatternParams {
                small_radius: 600.0,
                large_radius: 1000.0,
                small_side: 1200.0,
                large_side: 2000.0,
                turns: 2,
                legs: 4,
                contour_margin: 300.0,
                dense_threshold: 0.3,
                near_fraction: 0.25,
            },
            endurance: 1200.0,
            takeoff: 40.0,
            land: 5.0,
            recharge: 1200.0,
            hover: 30.0,
            relocalise: 45.0,
            wind: Wind::Light,
            confusion_per_cell: 0.1,
            confusion_weight: 0.05,
            max_confusion: None,
        }
    }
}

/// Everything a mission generation needs besides the map.
#[derive(Clone, Debug, PartialEq)]
pub struct MissionConfig {
    pub vehicle: Vehicle,
    pub lkp: LatLon,
    /// The target's mean bearing, degrees clockwise from north.
    pub bearing_deg: f64,
    pub half_angle_deg: f64,
    pub seed: u64,
    pub particles: usize,
    pub checkpoints: usize,
    /// Seconds between checkpoints.
    pub spacing: f64,
    /// Grid cell side δ, metres.
    pub delta: f64,
    pub pd: PdSource,
    /// The `n` most populous places in the sector are the destinations.
    pub destinations: usize,
    pub max_patterns: usize,
    pub max_contours: usize,
    /// Pattern centres per checkpoint: the most probable cell (the paper's
    /// rule, 1), then the next most probable ones far from those chosen.
    pub modes_per_checkpoint: usize,
    /// Lift of the Gaussian reward profile and its number of steps.
    pub lift: f64,
    pub steps: usize,
    pub profile: Profile,
}

impl MissionConfig {
    /// Defaults after Sect. 8.1: LKP on the M8 east of Glasgow heading
    /// east-north-east, δ = 500 m, 10,000 particles, 17 checkpoints 150 s apart.
    pub fn new(vehicle: Vehicle) -> MissionConfig {
        let quad = vehicle.is_quadcopter();
        MissionConfig {
            vehicle,
            lkp: LatLon {
                lat: 55.862,
                lon: -4.02,
            },
            bearing_deg: 70.0,
            half_angle_deg: 60.0,
            seed: 1,
            particles: 10_000,
            checkpoints: if quad { 8 } else { 17 },
            spacing: 150.0,
            delta: if quad { 250.0 } else { 500.0 },
            pd: PdSource::Mcs,
            destinations: 15,
            max_patterns: if quad { 8 } else { 10 },
            max_contours: 2,
            modes_per_checkpoint: 1,
            lift: 0.25,
            steps: 4,
            profile: if quad {
                Profile::quadcopter()
            } else {
                Profile::uav()
            },
        }
    }

    /// The planning horizon `T`.
    pub fn horizon(&self) -> f64 {
        self.checkpoints as f64 * self.spacing
    }
}
