//! Mission settings: the vehicle, its flight profile, and the simulation
//! and pattern parameters (defaults after Sect. 8.1 of the paper).

use super::candidates::PatternParams;
pub use super::mcs::MarginalCount;
use super::patterns::PatternKind;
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

/// How a pattern's reward varies over its active window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RewardShape {
    /// The paper's (Table 3, Figs. 8-9): a base of half the peak over the
    /// whole window, the peak while the target is most likely inside.
    Paper,
    /// `steps` equal-width steps approximating a lifted Gaussian
    /// (`lift + (1 - lift)·exp(...)`) averaged over the search (tplan's own).
    Gaussian,
}

/// Wind setting for the quadcopter's battery use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wind {
    Light,
    Strong,
}

/// Where the quadcopter localises well (confusion 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Localisation {
    /// Over urban and suburban terrain (outdoors: walls and corners).
    BuiltUp,
    /// Within this many metres of a wall (the map's `coast` lines) or an
    /// obstacle's outline (indoors: pillars, corners, walls).
    NearFeatures(f64),
}

/// Figures measured in flight that replace the computed ones (the paper's
/// indoor tests, Table 7 and Sect. 8.2.1).
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Battery for the take-off (with the localisation's initialisation), percent.
    pub takeoff_battery: f64,
    pub land_battery: f64,
    /// `(kind, seconds, battery percent)` of each pattern kind flown.
    pub patterns: Vec<(PatternKind, f64, f64)>,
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
    pub localisation: Localisation,
    /// Measured figures replacing the computed durations and battery uses.
    pub measured: Option<Measured>,
}

impl Profile {
    /// The measured `(seconds, battery)` of a pattern kind, if any.
    pub fn measured_pattern(&self, kind: PatternKind) -> Option<(f64, f64)> {
        self.measured
            .as_ref()?
            .patterns
            .iter()
            .find(|m| m.0 == kind)
            .map(|m| (m.1, m.2))
    }

    /// The fixed-wing UAV: 40 m/s, circles 2500/4000 m, rectangles 4000/9000 m.
    pub fn uav() -> Profile {
        Profile {
            speed: 40.0,
            patterns: PatternParams {
                small_radius: 2500.0,
                large_radius: 4000.0,
                small_side: 4000.0,
                large_side: 9000.0,
                small_aspect: 0.75,
                large_aspect: 0.75,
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
            localisation: Localisation::BuiltUp,
            measured: None,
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
                small_aspect: 0.75,
                large_aspect: 0.75,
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
            localisation: Localisation::BuiltUp,
            measured: None,
        }
    }
}

impl Profile {
    /// The paper's indoor quadcopter (the AR.Drone 2.0 of Sect. 8.2.1):
    /// Table 7's patterns (PTS 4 × 3 m, CLS 1 × 4 m, ESS 4 × 4 m, SS 3 × 3 m)
    /// with their measured times and battery use, take-off 40 s and 10 %,
    /// landing 5 s and 2 %, `J = 1`, `K = 0`, confusion zero near the walls
    /// and tables. Our choices where the paper is silent: flights at
    /// 0.3 m/s (Table 6's legs), 600 s of flight on a charge for the
    /// flights' battery, recharge 1200 s (Table 6), hover 30 s,
    /// re-localisation 45 s (Table 6), contours at their length's pace.
    pub fn paper_indoor() -> Profile {
        Profile {
            speed: 0.3,
            patterns: PatternParams {
                small_radius: 2.0,
                large_radius: 1.5,
                small_side: 4.0,
                large_side: 4.0,
                small_aspect: 0.25,
                large_aspect: 0.75,
                turns: 2,
                legs: 4,
                contour_margin: 0.5,
                dense_threshold: 0.3,
                near_fraction: 0.25,
            },
            endurance: 600.0,
            takeoff: 40.0,
            land: 5.0,
            recharge: 1200.0,
            hover: 30.0,
            relocalise: 45.0,
            wind: Wind::Light,
            confusion_per_cell: 1.0,
            confusion_weight: 0.0,
            max_confusion: None,
            localisation: Localisation::NearFeatures(1.0),
            measured: Some(Measured {
                takeoff_battery: 10.0,
                land_battery: 2.0,
                patterns: vec![
                    (PatternKind::ParallelTrack, 50.0, 10.0),
                    (PatternKind::CreepingLine, 40.0, 15.0),
                    (PatternKind::ExpandingSquare, 45.0, 5.0),
                    (PatternKind::Sector, 95.0, 10.0),
                ],
            }),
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
    /// On top of the paper's rule: for each checkpoint and destination, a
    /// centre at the most probable cell of the particles heading there (a
    /// "stream"), unless an earlier pattern already covers it.
    pub stream_candidates: bool,
    /// Which particles the marginals count (the paper: all of them).
    pub marginal: MarginalCount,
    /// The reward's time profile, and for [`RewardShape::Gaussian`] its lift
    /// and number of steps.
    pub reward_shape: RewardShape,
    pub lift: f64,
    pub steps: usize,
    /// The mission clock when the target was lost (seconds; reported back in
    /// [`super::mission::Mission::plan_start`], never changes the problem).
    pub loss_time: f64,
    /// The largest sector radius, metres (`None`: as far as the target can
    /// drive by the last checkpoint): the area of operations' size.
    pub max_radius: Option<f64>,
    /// Seconds from the loss to the problem's time 0 (the paper tracks the
    /// predicted position for 3 minutes before it plans): the simulation
    /// starts at the loss, the checkpoints are `since_loss + k·spacing`, and
    /// every window and reward time is given relative to the problem's start.
    pub since_loss: f64,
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
            max_patterns: if quad { 12 } else { 20 },
            max_contours: 2,
            modes_per_checkpoint: 1,
            stream_candidates: true,
            marginal: MarginalCount::All,
            reward_shape: RewardShape::Paper,
            lift: 0.25,
            steps: 4,
            loss_time: 0.0,
            max_radius: None,
            since_loss: 0.0,
            profile: if quad {
                Profile::quadcopter()
            } else {
                Profile::uav()
            },
        }
    }

    /// The paper's indoor scenario (Sect. 8.2, Table 7) for a quadcopter
    /// variant, on [`crate::map::indoor::paper_room`]: take-off and LKP
    /// 1.5 m into the room, δ = 0.5 m, 8 checkpoints 60 s apart, the area of
    /// operations the room (radius 22 m), the target moving along the aisles.
    pub fn paper_indoor(vehicle: Vehicle) -> MissionConfig {
        let vehicle = if vehicle == Vehicle::Uav {
            Vehicle::QuadOperate
        } else {
            vehicle
        };
        MissionConfig {
            lkp: crate::map::indoor::start(),
            bearing_deg: 70.0,
            half_angle_deg: 90.0,
            checkpoints: 8,
            spacing: 60.0,
            delta: 0.5,
            max_patterns: 12,
            max_radius: Some(22.0),
            profile: Profile::paper_indoor(),
            ..MissionConfig::new(vehicle)
        }
    }

    /// The planning horizon `T`.
    pub fn horizon(&self) -> f64 {
        self.checkpoints as f64 * self.spacing
    }

    /// How long after the loss the last checkpoint falls (`since_loss + T`):
    /// the time the sector radius is drawn for.
    pub fn reach_time(&self) -> f64 {
        self.since_loss + self.horizon()
    }
}
