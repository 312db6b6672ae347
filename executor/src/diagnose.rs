//! Why a search failed: each search that did not re-find the target is put
//! in one class, judged against the target's true journey (diagnostics only;
//! `examples/search_diagnostics.rs`).
//!
//! The classes, tested in this order:
//!
//! - [`Cause::NoPlan`]: nothing was dispatched;
//! - [`Cause::Sensor`]: the true target was inside the wide footprint during
//!   a flown pattern, and the sensor missed it;
//! - otherwise the candidates are flown in hindsight, each from every start
//!   (every [`START_STEP`] seconds) on the true journey:
//!   - [`Cause::Placement`]: no candidate, flown at any time of the mission's
//!     horizon before the target arrives (the run ends then), ever has the
//!     target in its footprint (where the belief put
//!     the patterns, the target never went);
//!   - [`Cause::Window`]: some candidate would have it in view, but only
//!     outside the candidate's window of opportunity (the TILs);
//!   - [`Cause::Transit`]: some candidate would have it in view within its
//!     window, but only at starts earlier than the vehicle could get there
//!     flying straight from where it began the search;
//!   - [`Cause::PlanEnded`]: a reachable opportunity existed, but only after
//!     the plan had ended (or the dispatcher aborted it);
//!   - [`Cause::Planning`]: a reachable opportunity existed while the plan
//!     ran, and the plan flew something else then.

use crate::config::SimConfig;
use crate::mission::SearchRecord;
use crate::sensor::{detection_probability, frames_per_pass, Frame, Imager};
use crate::target::Journey;
use crate::vehicle::Flight;
use crate::world::{Route, World};

/// Seconds between the hypothetical starts tried for each candidate.
pub const START_STEP: f64 = 15.0;
/// Seconds between the frames of a hypothetical flight.
const FRAME_STEP: f64 = 2.0;

/// The class of a failed search (module notes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Cause {
    NoPlan,
    Sensor,
    Placement,
    Window,
    Transit,
    PlanEnded,
    Planning,
}

impl Cause {
    pub const ALL: [Cause; 7] = [
        Cause::NoPlan,
        Cause::Sensor,
        Cause::Placement,
        Cause::Window,
        Cause::Transit,
        Cause::PlanEnded,
        Cause::Planning,
    ];

    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Cause::NoPlan => "no plan",
            Cause::Sensor => "(b) sensor",
            Cause::Placement => "(a) placement",
            Cause::Window => "(a') window",
            Cause::Transit => "(e) transit",
            Cause::PlanEnded => "(d) plan ended",
            Cause::Planning => "(c) planning",
        }
    }
}

/// One failed search's diagnosis.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnosis {
    pub cause: Cause,
    /// Seconds the target was in the wide footprint during flown patterns.
    pub pattern_in_view: f64,
    /// The flown patterns' chance of detecting it, given the truth.
    pub pattern_p: f64,
    /// The best single candidate's chance of detecting it, flown at its best
    /// start: anywhere in the horizon, within its window, and within its
    /// window and reachable.
    pub best_any: f64,
    pub best_window: f64,
    pub best_reachable: f64,
    /// Seconds after the search began of the earliest reachable start in a
    /// window with the target in view (`None`: no such start).
    pub first_opportunity: Option<f64>,
    /// Seconds after the search began when its last leg ended.
    pub plan_end: f64,
    /// The target reached its destination during the search (which then
    /// ended the run); the classes judge what could have re-found it before.
    pub arrived: bool,
    /// Seconds from the search's start to the target's arrival.
    pub to_arrival: f64,
    /// The candidate of `best_reachable`, its best start (seconds after the
    /// search began), and the starts the plan flew it at.
    pub best_candidate: Option<(String, f64, Vec<f64>)>,
    /// That candidate's peak reward and its rank by peak reward among the
    /// candidates (1: the highest), and the highest peak reward flown.
    pub best_reward: Option<(f64, usize)>,
    pub flown_reward: f64,
}

/// What one hypothetical flight of a path starting at world time `start`
/// would see of the true target: `(in view at some frame, P(detect))`.
fn hindsight(
    world: &World,
    route: &Route,
    journey: &Journey,
    cfg: &SimConfig,
    flight: &Flight,
    start: f64,
) -> (bool, f64) {
    let n = frames_per_pass(&cfg.sensor, cfg.uav.cruise_speed);
    let duration = flight.duration();
    let frames = (duration / FRAME_STEP).ceil().max(1.0) as usize;
    let mut seen = false;
    let mut log_miss = 0.0;
    for k in 0..frames {
        let tau = (k as f64 + 0.5) * FRAME_STEP;
        let t = start + tau.min(duration);
        if t >= journey.arrival() {
            // The run ends when the target arrives.
            break;
        }
        let target = journey.position(route, t);
        let d = flight.position(tau).dist(target);
        if d > cfg.sensor.wide_footprint {
            continue;
        }
        seen = true;
        let frame = Frame {
            terrain: world.terrain_at(target),
            imager: Imager::Wide,
            speed: journey.speed_at(t),
            distance: d,
        };
        let p = detection_probability(&cfg.sensor, &frame, n);
        log_miss += FRAME_STEP / cfg.sensor.cycle * (1.0 - p).max(1e-300).ln();
    }
    (seen, 1.0 - log_miss.exp())
}

/// Classifies a search that did not re-find the target (`None` if it did).
/// `horizon` is the last world time a candidate may be flown to in the
/// window-free test (the mission's last checkpoint).
pub fn diagnose(
    world: &World,
    route: &Route,
    journey: &Journey,
    cfg: &SimConfig,
    search: &SearchRecord,
    horizon: f64,
) -> Option<Diagnosis> {
    if search.legs.iter().any(|l| l.refound) {
        return None;
    }
    let plan_end = search.legs.last().map_or(search.start, |l| l.end) - search.start;
    let patterns: Vec<_> = search.legs.iter().filter(|l| l.pattern.is_some()).collect();
    let pattern_in_view = patterns.iter().map(|l| l.in_view).sum();
    let pattern_p = 1.0 - patterns.iter().map(|l| 1.0 - l.p_detect).product::<f64>();
    let mut d = Diagnosis {
        cause: Cause::Planning,
        pattern_in_view,
        pattern_p,
        best_any: 0.0,
        best_window: 0.0,
        best_reachable: 0.0,
        first_opportunity: None,
        plan_end,
        arrived: false,
        to_arrival: journey.arrival() - search.start,
        best_candidate: None,
        best_reward: None,
        flown_reward: 0.0,
    };
    let speed = cfg.uav.cruise_speed;
    // Every candidate, flown in hindsight (the fixed policy: its two
    // patterns, always open).
    let mut any = false;
    let mut in_window = false;
    let mut reachable = false;
    let candidates: Vec<(&str, Flight, f64, f64)> = if search.patterns.is_empty() {
        patterns
            .iter()
            .map(|l| {
                let name = l.pattern.as_deref().unwrap_or("-");
                (name, Flight::new(l.path.clone(), speed), 0.0, f64::INFINITY)
            })
            .collect()
    } else {
        search
            .patterns
            .iter()
            .map(|(name, p)| {
                let f = Flight::new(p.path.clone(), speed);
                let dur = p.duration.max(f.duration());
                (name.as_str(), f, p.window.0 - dur, p.window.1 - dur)
            })
            .collect()
    };
    for (name, flight, first, last) in &candidates {
        let Some(entry) = flight.path.first() else {
            continue;
        };
        let arrive = entry.dist(search.vehicle_start) / speed;
        let end = (horizon - search.start).max(0.0);
        let mut s = 0.0;
        while s <= end {
            let (seen, p) = hindsight(world, route, journey, cfg, flight, search.start + s);
            if seen {
                any = true;
                d.best_any = d.best_any.max(p);
                if s >= *first - 1e-9 && s <= *last + 1e-9 {
                    in_window = true;
                    d.best_window = d.best_window.max(p);
                    if s + 1e-9 >= arrive {
                        reachable = true;
                        if p > d.best_reachable || d.best_candidate.is_none() {
                            let flown = search
                                .legs
                                .iter()
                                .filter(|l| l.pattern.as_deref() == Some(*name))
                                .map(|l| l.start - search.start)
                                .collect();
                            d.best_candidate = Some((name.to_string(), s, flown));
                        }
                        d.best_reachable = d.best_reachable.max(p);
                        d.first_opportunity =
                            Some(d.first_opportunity.map_or(s, |o: f64| o.min(s)));
                    }
                }
            }
            s += START_STEP;
        }
    }
    let reward_of = |name: &str| {
        search
            .patterns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, p)| p.reward)
    };
    if let Some((name, _, _)) = &d.best_candidate {
        if let Some(r) = reward_of(name) {
            let rank = 1 + search.patterns.iter().filter(|(_, p)| p.reward > r).count();
            d.best_reward = Some((r, rank));
        }
    }
    d.flown_reward = patterns
        .iter()
        .filter_map(|l| l.pattern.as_deref().and_then(reward_of))
        .fold(0.0, f64::max);
    let last_leg_end = search.legs.last().map_or(search.start, |l| l.end);
    d.arrived = journey.arrival() <= last_leg_end + 1e-6;
    d.cause = if search.legs.is_empty() {
        Cause::NoPlan
    } else if pattern_in_view > 0.0 {
        Cause::Sensor
    } else if !any {
        Cause::Placement
    } else if !in_window {
        Cause::Window
    } else if !reachable {
        Cause::Transit
    } else if search.aborted.is_some() || d.first_opportunity.is_some_and(|o| o >= plan_end - 1e-6)
    {
        Cause::PlanEnded
    } else {
        Cause::Planning
    };
    Some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mission::Leg;
    use crate::observer::PatternInfo;
    use crate::world::RouteSpec;
    use generators::geom::Point;

    const MAP: &str = r#"tplan-map 1
name "Line"
default-terrain rough
place "Alpha" 56.000 -4.000 5000
place "Bravo" 56.000 -3.000 4000
road "M1" motorway 20 70 56.000 -4.000 56.000 -3.500 56.000 -3.000
"#;

    fn setup() -> (SimConfig, World, Route, Journey) {
        let cfg = SimConfig::builtin();
        let map = generators::map::parse_map(MAP).expect("map");
        let specs = [RouteSpec {
            origin: "Alpha".into(),
            destination: "Bravo".into(),
        }];
        let (world, routes) = World::build(&map, &specs, &cfg.world).expect("world");
        let route = routes[0].clone();
        let journey = Journey::of_run(&route, cfg.world.segment, 7);
        (cfg, world, route, journey)
    }

    /// A short straight pattern across the road `ahead` metres east of the origin.
    fn across(route: &Route, ahead: f64) -> Vec<Point> {
        let c = route.points[0].offset(ahead, 0.0);
        vec![c.offset(0.0, -2000.0), c.offset(0.0, 2000.0)]
    }

    fn search_with(pattern: &[Point], window: (f64, f64), flown: Option<Leg>) -> SearchRecord {
        let info = PatternInfo {
            path: pattern.to_vec(),
            duration: 100.0,
            entry: "p1s".into(),
            exit: "p1e".into(),
            window,
            reward: 0.5,
            battery: 0.0,
            confusion: 0.0,
        };
        let legs = flown.into_iter().collect();
        SearchRecord {
            start: 0.0,
            vehicle_start: pattern[0],
            patterns: vec![("p1".into(), info)],
            legs,
            ..SearchRecord::default()
        }
    }

    fn transit(until: f64) -> Leg {
        Leg {
            pattern: None,
            start: 0.0,
            end: until,
            ..Leg::default()
        }
    }

    #[test]
    fn a_pattern_the_target_never_crosses_is_a_placement_miss() {
        let (cfg, world, route, journey) = setup();
        // Far north of the road: never within the footprint.
        let p: Vec<Point> = across(&route, 5000.0)
            .into_iter()
            .map(|q| q.offset(0.0, 20_000.0))
            .collect();
        let s = search_with(&p, (0.0, 3000.0), Some(transit(50.0)));
        let d = diagnose(&world, &route, &journey, &cfg, &s, 3000.0).expect("failed");
        assert_eq!(d.cause, Cause::Placement);
        assert_eq!(d.best_any, 0.0);
    }

    #[test]
    fn windows_reach_and_the_plan_end_are_told_apart() {
        let (cfg, world, route, journey) = setup();
        let ahead = 10_000.0;
        let p = across(&route, ahead);
        // When the target crosses the pattern's line.
        let cross = (0..20_000)
            .map(|i| i as f64 * 0.5)
            .find(|&t| journey.position(&route, t).x >= route.points[0].x + ahead)
            .expect("crosses");
        // A window long before the crossing: only outside it.
        let early = search_with(&p, (0.0, (cross - 400.0).max(101.0)), Some(transit(50.0)));
        let d = diagnose(&world, &route, &journey, &cfg, &early, 3000.0).expect("failed");
        assert_eq!(d.cause, Cause::Window, "{d:?}");
        // In the window, but the vehicle starts 100 km away.
        let mut far = search_with(&p, (0.0, 3000.0), Some(transit(50.0)));
        far.vehicle_start = p[0].offset(0.0, 100_000.0);
        let d = diagnose(&world, &route, &journey, &cfg, &far, 3000.0).expect("failed");
        assert_eq!(d.cause, Cause::Transit, "{d:?}");
        // Reachable, and the plan ended (a 50 s transit) before it.
        let ended = search_with(&p, (0.0, 3000.0), Some(transit(50.0)));
        let d = diagnose(&world, &route, &journey, &cfg, &ended, 3000.0).expect("failed");
        assert_eq!(d.cause, Cause::PlanEnded, "{d:?}");
        assert!(d.best_reachable > 0.0);
        // The plan ran past it, flying elsewhere.
        // (The target arrives after 62 km at 31 m/s at the most, 1990 s.)
        let before_arrival = journey.arrival() - 1.0;
        assert!(before_arrival > cross + 200.0);
        let long = search_with(&p, (0.0, 3000.0), Some(transit(before_arrival)));
        let d = diagnose(&world, &route, &journey, &cfg, &long, 3000.0).expect("failed");
        assert_eq!(d.cause, Cause::Planning, "{d:?}");
        // Flown over it and missed: the sensor.
        let mut missed = search_with(
            &p,
            (0.0, 3000.0),
            Some(Leg {
                pattern: Some("p1".into()),
                in_view: 12.0,
                p_detect: 0.3,
                end: before_arrival,
                ..Leg::default()
            }),
        );
        missed.legs.insert(0, transit(10.0));
        let d = diagnose(&world, &route, &journey, &cfg, &missed, 3000.0).expect("failed");
        assert_eq!(d.cause, Cause::Sensor, "{d:?}");
    }
}
