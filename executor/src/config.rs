//! The simulator's settings: one TOML file (`executor/sim.toml`, built in)
//! with the paper's values where it gives them and our stated choices
//! elsewhere. Every field is documented in that file and in docs/sim.md.

use generators::map::Terrain;
use serde::Deserialize;

/// The built-in settings file.
pub const DEFAULT_CONFIG: &str = include_str!("../sim.toml");

/// Everything the simulator needs besides the map, the routes and the seed.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    pub world: WorldConfig,
    pub uav: UavConfig,
    pub sensor: SensorConfig,
    pub mission: LoopConfig,
    pub fixed: FixedConfig,
    pub quadcopter: QuadConfig,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WorldConfig {
    pub cell: f64,
    pub margin: f64,
    pub segment: f64,
    pub target_path: TargetPath,
}

/// What the target drives along.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TargetPath {
    /// The map's roads (the paper's target follows a real road route).
    Roads,
    /// The road graph's cell centres (the observer's abstraction; a staircase on diagonal roads).
    Cells,
}

/// Where the narrow imager points while tracking.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TrackView {
    /// The anticipated position: the last detection dead-reckoned.
    Predicted,
    /// The true target (a diagnostic: no anticipation error).
    Target,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UavConfig {
    pub cruise_speed: f64,
    pub turning_radius: f64,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    pub cycle: f64,
    pub rough: f64,
    pub mountainous: f64,
    pub urban: f64,
    pub suburban: f64,
    pub forested: f64,
    pub narrow_factor: f64,
    pub narrow_footprint: f64,
    pub wide_factor: f64,
    pub wide_footprint: f64,
    pub speed_penalty: f64,
    pub speed_ref: f64,
    pub loss_timeout: f64,
    pub velocity_window: f64,
    pub track_view: TrackView,
}

impl SensorConfig {
    /// The per-terrain detection probability.
    pub fn terrain(&self, t: Terrain) -> f64 {
        match t {
            Terrain::Rough => self.rough,
            Terrain::Mountainous => self.mountainous,
            Terrain::Urban => self.urban,
            Terrain::Suburban => self.suburban,
            Terrain::Forested => self.forested,
        }
    }
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LoopConfig {
    pub predict_time: f64,
    pub acquire_time: f64,
    pub particles: usize,
    pub checkpoints: usize,
    pub spacing: f64,
    pub destinations: usize,
    pub destination_pool: DestinationPool,
    pub half_angle: f64,
    pub mission_start: MissionStart,
    pub reward: RewardSource,
}

/// Where a pattern's `p_a` (the chance the target enters it) comes from.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RewardSource {
    /// The paper's Sect. 7.4: `Σ rw(g)` over the covered cells, `rw = (1 +
    /// roads) / (1 + km from the LKP)`, normalised by the largest.
    Paper,
    /// An experiment, not the paper: the belief's own probability under the
    /// pattern (the Monte Carlo share of particles at the checkpoint where it
    /// is largest; the hand-built map's weight), normalised by the largest.
    Belief,
}

/// When the observer's mission (its time 0, the first Monte Carlo
/// checkpoint) begins.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum MissionStart {
    /// When the plan starts, after the predicted-position tracking (the
    /// paper: the checkpoints span the mission interval `[0, T]` of the
    /// search, Sect. 5.3; the generators' `since_loss`).
    Plan,
    /// At the LKP's time, then shifted to the plan's start (the simulator
    /// before 2026-12-18: the first checkpoints fell before the search).
    Lkp,
}

/// Where the Monte Carlo simulation's destinations come from.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DestinationPool {
    /// The `destinations` most populous places of the whole map, of which
    /// those in the search sector and reachable by road are used (the
    /// paper's fixed set: "the first 15 most populated cities in Scotland").
    Map,
    /// The `destinations` most populous places in the sector (going down the
    /// list past the places outside it; the generators' own rule).
    Sector,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FixedConfig {
    pub spiral_radius: f64,
    pub spiral_turns: u32,
    pub lawnmower_side: f64,
    pub lawnmower_legs: u32,
}

/// The wind the simulated quadcopter flies in.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum WindSetting {
    Light,
    Strong,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct QuadConfig {
    pub speed: f64,
    pub endurance: f64,
    pub takeoff_factor: f64,
    pub wind: WindSetting,
    pub strong_wind_factor: f64,
    pub confusion_per_cell: f64,
}

impl QuadConfig {
    /// Battery percent per second of flight in the simulated wind.
    pub fn drain_rate(&self) -> f64 {
        let wind = match self.wind {
            WindSetting::Light => 1.0,
            WindSetting::Strong => self.strong_wind_factor,
        };
        100.0 / self.endurance * wind
    }
}

/// A settings file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("settings: {0}")]
    Syntax(#[from] toml::de::Error),
    #[error("settings: {0}")]
    Invalid(String),
}

impl SimConfig {
    /// Reads and checks a settings file's text.
    pub fn parse(text: &str) -> Result<SimConfig, ConfigError> {
        let cfg: SimConfig = toml::from_str(text)?;
        cfg.check()?;
        Ok(cfg)
    }

    /// The built-in settings.
    pub fn builtin() -> SimConfig {
        SimConfig::parse(DEFAULT_CONFIG).expect("the built-in sim.toml is valid")
    }

    fn check(&self) -> Result<(), ConfigError> {
        let bad = |m: &str| Err(ConfigError::Invalid(m.to_string()));
        let positive = [
            ("world.cell", self.world.cell),
            ("world.segment", self.world.segment),
            ("uav.cruise_speed", self.uav.cruise_speed),
            ("uav.turning_radius", self.uav.turning_radius),
            ("sensor.cycle", self.sensor.cycle),
            ("sensor.narrow_footprint", self.sensor.narrow_footprint),
            ("sensor.wide_footprint", self.sensor.wide_footprint),
            ("sensor.speed_ref", self.sensor.speed_ref),
            ("sensor.loss_timeout", self.sensor.loss_timeout),
            ("sensor.velocity_window", self.sensor.velocity_window),
            ("mission.spacing", self.mission.spacing),
            ("mission.half_angle", self.mission.half_angle),
            ("fixed.spiral_radius", self.fixed.spiral_radius),
            ("fixed.lawnmower_side", self.fixed.lawnmower_side),
            ("quadcopter.speed", self.quadcopter.speed),
            ("quadcopter.endurance", self.quadcopter.endurance),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(ConfigError::Invalid(format!(
                    "{name} must be a positive number, got {v}"
                )));
            }
        }
        let s = &self.sensor;
        for (name, p) in [
            ("sensor.rough", s.rough),
            ("sensor.mountainous", s.mountainous),
            ("sensor.urban", s.urban),
            ("sensor.suburban", s.suburban),
            ("sensor.forested", s.forested),
            ("sensor.narrow_factor", s.narrow_factor),
            ("sensor.wide_factor", s.wide_factor),
            ("sensor.speed_penalty", s.speed_penalty),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(ConfigError::Invalid(format!(
                    "{name} must lie in [0, 1], got {p}"
                )));
            }
        }
        if !(self.world.margin.is_finite() && self.world.margin >= 0.0) {
            return bad("world.margin must be a non-negative number");
        }
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        if !(non_negative(self.mission.predict_time) && non_negative(self.mission.acquire_time)) {
            return bad("mission.predict_time and mission.acquire_time must be non-negative");
        }
        if self.mission.particles == 0 || self.mission.checkpoints == 0 {
            return bad("mission.particles and mission.checkpoints must be at least 1");
        }
        if self.mission.destinations == 0 {
            return bad("mission.destinations must be at least 1");
        }
        if self.fixed.spiral_turns == 0 || self.fixed.lawnmower_legs < 2 {
            return bad(
                "fixed.spiral_turns must be at least 1 and fixed.lawnmower_legs at least 2",
            );
        }
        if self.quadcopter.takeoff_factor < 0.0 || self.quadcopter.strong_wind_factor <= 0.0 {
            return bad("quadcopter factors must be positive");
        }
        Ok(())
    }

    /// The radius of the orbit flown while tracking (paper, Sect. 3: midway
    /// between the turning radius and the imager's range).
    pub fn orbit_radius(&self) -> f64 {
        (self.uav.turning_radius + self.sensor.wide_footprint) / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_settings_parse_with_the_papers_terrain_values() {
        let c = SimConfig::builtin();
        assert_eq!(c.sensor.terrain(Terrain::Urban), 0.2);
        assert_eq!(c.sensor.terrain(Terrain::Rough), 0.8);
        assert_eq!(c.mission.predict_time, 180.0);
        assert_eq!(c.fixed.lawnmower_side, 20_000.0);
        assert_eq!(c.world.target_path, TargetPath::Roads);
        assert_eq!(c.sensor.track_view, TrackView::Predicted);
        assert_eq!(c.mission.destination_pool, DestinationPool::Map);
        assert_eq!(c.mission.mission_start, MissionStart::Plan);
        assert_eq!(c.mission.reward, RewardSource::Paper);
    }

    #[test]
    fn bad_settings_are_refused_by_name() {
        let text = DEFAULT_CONFIG.replace("urban = 0.2", "urban = 1.5");
        let e = SimConfig::parse(&text).unwrap_err().to_string();
        assert!(e.contains("sensor.urban"), "{e}");
        let text = DEFAULT_CONFIG.replace("cycle = 1.0", "cycle = 1.0\nbogus = 2");
        assert!(SimConfig::parse(&text).is_err());
    }
}
