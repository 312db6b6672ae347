//! The imager: one detection test per frame capture (Sect. 8.1 of the
//! paper), with a probability from the terrain under the target, the imager
//! mode, the target's speed and the distance between the centre of the view
//! and the true target position.
//!
//! The paper's terrain values (Sect. 7.4) are "the probability that the
//! observer sees the target while passing over it", the `p_d` of the
//! planner's reward. The wide imager (searching) therefore uses them per
//! pass: a frame's probability `q` is such that the frames of one pass
//! straight over the target give `P` together,
//! `q = (1 − (1 − P)^(1/N)) · g(d)`, with `N` the pass's frames weighted by
//! the footprint profile `g` (see [`frames_per_pass`]). The narrow imager
//! (tracking, the target kept in view) uses `P` per frame, and tracking is
//! lost after `loss_timeout` seconds of misses.

use crate::config::SensorConfig;
use generators::map::Terrain;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// The imager's two modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Imager {
    /// Tracking: small footprint, full probability.
    Narrow,
    /// Searching: large footprint, lower probability.
    Wide,
}

/// What one frame sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub terrain: Terrain,
    pub imager: Imager,
    /// The target's ground speed, m/s.
    pub speed: f64,
    /// Metres between the centre of the view and the target.
    pub distance: f64,
}

/// `N`: the frames of one pass of the wide footprint straight over a point,
/// each weighted by the footprint profile `g(x) = exp(−x²/2σ²)`, `σ` half the
/// radius `r`: `∫₋ᵣʳ g / (v · cycle) = σ √(2π) erf(√2) / (v · cycle)`.
pub fn frames_per_pass(cfg: &SensorConfig, sweep_speed: f64) -> f64 {
    // erf(√2) = 0.954 499 736 1.
    let sigma = cfg.wide_footprint / 2.0;
    let integral = sigma * (2.0 * std::f64::consts::PI).sqrt() * 0.954_499_736_1;
    (integral / (sweep_speed.max(1e-6) * cfg.cycle)).max(1.0)
}

/// The probability that `frame` detects the target. With
/// `P = p_terrain · mode factor · (1 − penalty · v / v_ref)` and
/// `g(d) = exp(−d² / 2σ²)` (`σ` half the footprint radius, 0 outside it):
/// narrow, `P · g(d)`; wide, `(1 − (1 − P)^(1/N)) · g(d)`, `N` =
/// `frames_per_pass` (see the module's notes).
pub fn detection_probability(cfg: &SensorConfig, frame: &Frame, frames_per_pass: f64) -> f64 {
    let (factor, footprint) = match frame.imager {
        Imager::Narrow => (cfg.narrow_factor, cfg.narrow_footprint),
        Imager::Wide => (cfg.wide_factor, cfg.wide_footprint),
    };
    if frame.distance.is_nan() || frame.distance > footprint {
        return 0.0;
    }
    let sigma = footprint / 2.0;
    let spatial = (-(frame.distance * frame.distance) / (2.0 * sigma * sigma)).exp();
    let speed = (1.0 - cfg.speed_penalty * frame.speed / cfg.speed_ref).clamp(0.0, 1.0);
    let p = (cfg.terrain(frame.terrain) * factor * speed).clamp(0.0, 1.0);
    let per_frame = match frame.imager {
        Imager::Narrow => p,
        Imager::Wide => 1.0 - (1.0 - p).powf(1.0 / frames_per_pass.max(1.0)),
    };
    (per_frame * spatial).clamp(0.0, 1.0)
}

/// One seeded detection test.
pub fn detect(
    cfg: &SensorConfig,
    frame: &Frame,
    frames_per_pass: f64,
    rng: &mut ChaCha8Rng,
) -> bool {
    let p = detection_probability(cfg, frame, frames_per_pass);
    // Always draw, so the random stream does not depend on p being 0.
    let u: f64 = rng.random();
    u < p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SimConfig;

    #[test]
    fn one_pass_over_the_target_detects_with_the_terrain_value() {
        let cfg = SimConfig::builtin();
        let s = &cfg.sensor;
        let v = cfg.uav.cruise_speed;
        let n = frames_per_pass(s, v);
        // Fly straight over a parked target in rough terrain, one frame per cycle.
        let mut miss = 1.0;
        let mut x = -s.wide_footprint;
        while x <= s.wide_footprint {
            let frame = Frame {
                terrain: Terrain::Rough,
                imager: Imager::Wide,
                speed: 0.0,
                distance: x.abs(),
            };
            miss *= 1.0 - detection_probability(s, &frame, n);
            x += v * s.cycle;
        }
        let p = 0.8 * s.wide_factor;
        assert!(
            (1.0 - miss - p).abs() < 0.02,
            "pass detects with {}",
            1.0 - miss
        );
    }

    #[test]
    fn probability_follows_terrain_mode_speed_and_distance() {
        let cfg = SimConfig::builtin().sensor;
        let f = |terrain, imager, speed, distance| {
            detection_probability(
                &cfg,
                &Frame {
                    terrain,
                    imager,
                    speed,
                    distance,
                },
                1.0,
            )
        };
        // A parked target right under the narrow imager: the terrain value.
        assert!((f(Terrain::Rough, Imager::Narrow, 0.0, 0.0) - 0.8).abs() < 1e-12);
        assert!((f(Terrain::Urban, Imager::Narrow, 0.0, 0.0) - 0.2).abs() < 1e-12);
        // Wide mode, one frame per pass: the per-pass value times the mode factor.
        let wide = cfg.wide_factor;
        assert!((f(Terrain::Rough, Imager::Wide, 0.0, 0.0) - 0.8 * wide).abs() < 1e-12);
        // At 70 mph: 1 - 0.3.
        let fast = f(Terrain::Rough, Imager::Narrow, cfg.speed_ref, 0.0);
        assert!((fast - 0.8 * 0.7).abs() < 1e-12);
        // At one sigma (half the footprint): exp(-1/2).
        let off = f(Terrain::Rough, Imager::Wide, 0.0, cfg.wide_footprint / 2.0);
        assert!((off - 0.8 * wide * (-0.5f64).exp()).abs() < 1e-12);
        // Outside the footprint: never.
        assert_eq!(
            f(
                Terrain::Rough,
                Imager::Narrow,
                0.0,
                cfg.narrow_footprint + 1.0
            ),
            0.0
        );
    }
}
