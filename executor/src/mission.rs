//! One closed-loop run (Sect. 8.1.1 of the paper): acquire the target at its
//! origin, track it, lose it, track its predicted position for 3 minutes,
//! then search (the fixed policy, or a plan over the hand-built or the Monte
//! Carlo distribution), back to tracking when it is re-found, until the
//! target reaches its destination (success if it is being tracked then) or
//! a search ends without finding it (failure).

use crate::config::{SimConfig, TrackView};
use crate::dispatch::{complete, Deviation, Dispatcher, Next};
use crate::observer::{self, Distribution, Platform, Request};
use crate::planning::{self, Budget};
use crate::sensor::{detection_probability, Frame, Imager};
use crate::target::Journey;
use crate::vehicle::{orbit_position, Flight, VehicleModel, VehicleState};
use crate::world::{Route, World};
use generators::geom::Point;
use rand::RngExt;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use std::time::Instant;

/// The three strategies of Sect. 8.1.2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Strategy {
    /// Spiral at the LKP, then a 20 km square lawnmower.
    Fixed,
    /// Plans over the hand-built distribution (Bernardini et al. 2013).
    Heuristic,
    /// Plans over the Monte Carlo distribution (the paper's method).
    Hybrid,
}

impl Strategy {
    pub const ALL: [Strategy; 3] = [Strategy::Fixed, Strategy::Heuristic, Strategy::Hybrid];

    /// The name used on the command line and in results.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Fixed => "fixed",
            Strategy::Heuristic => "heuristic",
            Strategy::Hybrid => "hybrid",
        }
    }

    /// Parses a name.
    pub fn from_name(s: &str) -> Option<Strategy> {
        Strategy::ALL.into_iter().find(|x| x.name() == s)
    }
}

/// The outcome of one run: one row of `results.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    pub strategy: Strategy,
    pub route: String,
    pub route_index: usize,
    pub run: usize,
    pub seed: u64,
    /// The target was never acquired: the run is discounted.
    pub discarded: bool,
    /// Tracked when it reached its destination.
    pub success: bool,
    /// Seconds the target drove.
    pub journey: f64,
    /// Seconds it was tracked.
    pub tracked: f64,
    /// Time of the last loss; `None` when it was never lost.
    pub last_loss: Option<f64>,
    pub losses: usize,
    /// Plans dispatched.
    pub plans: usize,
    /// Patterns flown (fixed policy: its spiral and lawnmower).
    pub patterns: usize,
    /// Conditions found broken while dispatching.
    pub deviations: usize,
    /// Searches without a plan to dispatch (no candidate, no plan, or the validator refused it).
    pub refusals: usize,
    /// Losses recovered while tracking the predicted position (before any search).
    pub refound_predict: usize,
    /// Losses recovered by a search (the fixed patterns or a plan).
    pub refound_search: usize,
}

/// Where the time of a run went (wall clock, not part of the results).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunTimings {
    /// Mission generation (Monte Carlo or heuristic map, candidates, PDDL).
    pub observer: f64,
    /// Grounding, search and validation.
    pub planning: f64,
    /// Everything else: the simulation itself.
    pub simulation: f64,
}

/// A sample of the run for pictures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub target: Point,
    pub vehicle: Point,
    pub tracking: bool,
}

/// One leg of a search (a transit or a pattern) against the true target,
/// for diagnostics: what the strategy's flight exposed of the target.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Leg {
    /// The pattern flown (`spiral3`, or `fixed-spiral` and `fixed-lawnmower`
    /// for the fixed policy); `None` for a transit (a `fly` action, the
    /// approach to a fixed pattern, and any loitering before them).
    pub pattern: Option<String>,
    /// Simulated times the leg started and ended (ended early when the
    /// target was re-found or reached its destination).
    pub start: f64,
    pub end: f64,
    /// The flight path, world plane.
    pub path: Vec<Point>,
    /// The closest the centre of the view came to the true target, metres.
    pub closest: f64,
    /// Seconds the true target was inside the wide footprint.
    pub in_view: f64,
    /// The chance the leg detects the target given where it really was:
    /// `1 − ∏(1 − p)` over the leg's frames.
    pub p_detect: f64,
    /// The leg ended with a detection.
    pub refound: bool,
}

/// One search, for pictures and diagnostics.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SearchRecord {
    pub start: f64,
    /// Time of the last detection (the LKP's time).
    pub lkp_time: f64,
    pub lkp: Point,
    /// The belief's request (planning strategies), to re-plan the same
    /// mission with another budget.
    pub request: Option<Request>,
    /// The validator's metric value of the dispatched plan, and the
    /// improvements the search found within the budget.
    pub plan_value: Option<f64>,
    pub improvements: usize,
    /// Every leg flown, in order.
    pub legs: Vec<Leg>,
    /// The dispatcher's deviations in this search.
    pub deviations: Vec<Deviation>,
    /// Particle cells `(position, checkpoint)` holding more than one particle.
    pub particles: Vec<(Point, usize)>,
    /// Candidate patterns' paths.
    pub candidates: Vec<Vec<Point>>,
    /// Patterns flown, in order.
    pub flown: Vec<Vec<Point>>,
    pub plan_text: Option<String>,
    /// Where the vehicle was when the search began (the plan's `origin`).
    pub vehicle_start: Point,
    /// The candidate patterns the plan chose from, with their windows in
    /// plan time (time 0 = [`SearchRecord::start`]), for diagnostics.
    pub patterns: Vec<(String, observer::PatternInfo)>,
    /// The dispatcher aborted the plan (its fatal deviation's message).
    pub aborted: Option<String>,
}

/// Everything `--replay` draws.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Trace {
    pub samples: Vec<Sample>,
    pub searches: Vec<SearchRecord>,
    pub deviations: Vec<String>,
}

/// A run's settings beyond the world.
#[derive(Clone, Copy, Debug)]
pub struct RunSpec {
    pub strategy: Strategy,
    pub route_index: usize,
    pub run: usize,
    pub seed: u64,
    pub budget: Budget,
    /// Keep a [`Trace`].
    pub record: bool,
}

/// A run's result, timings and (if asked) trace.
#[derive(Clone, Debug)]
pub struct RunOutput {
    pub result: RunResult,
    pub timings: RunTimings,
    pub trace: Option<Trace>,
}

/// SplitMix64: seeds for runs and searches from the experiment's seed.
pub fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `run` on route `route` (the same for every strategy, so
/// the strategies meet the same journeys).
pub fn run_seed(base: u64, route: usize, run: usize) -> u64 {
    mix(base ^ mix(((route as u64) << 32) | run as u64))
}

enum Phase {
    Arrived,
    Lost,
    Refound,
    Exhausted,
}

struct Run<'a> {
    world: &'a World,
    route: &'a Route,
    journey: Journey,
    cfg: &'a SimConfig,
    rng: ChaCha8Rng,
    t: f64,
    tracking: bool,
    tracked: f64,
    last_detection: (f64, Point),
    history: VecDeque<(f64, Point)>,
    velocity: (f64, f64),
    trace: Option<Trace>,
    next_sample: f64,
    frames_per_pass: f64,
    /// What the frames since the last [`Run::leg_start`] exposed of the target.
    exposure: Exposure,
}

/// The running tally behind a [`Leg`].
#[derive(Clone, Copy, Debug)]
struct Exposure {
    start: f64,
    closest: f64,
    in_view: f64,
    log_miss: f64,
}

impl Exposure {
    fn new(start: f64) -> Exposure {
        Exposure {
            start,
            closest: f64::INFINITY,
            in_view: 0.0,
            log_miss: 0.0,
        }
    }
}

/// Seconds between trace samples.
const SAMPLE_EVERY: f64 = 5.0;

impl Run<'_> {
    fn target(&self) -> Point {
        self.journey.position(self.route, self.t)
    }

    fn arrived(&self) -> bool {
        self.t >= self.journey.arrival()
    }

    /// One frame with the view centred on `view`.
    fn look(&mut self, view: Point, imager: Imager) -> bool {
        let target = self.target();
        let frame = Frame {
            terrain: self.world.terrain_at(target),
            imager,
            speed: self.journey.speed_at(self.t),
            distance: view.dist(target),
        };
        let p = detection_probability(&self.cfg.sensor, &frame, self.frames_per_pass);
        // Always draw, so the random stream does not depend on p being 0.
        let u: f64 = self.rng.random();
        let seen = u < p;
        if imager == Imager::Wide {
            let e = &mut self.exposure;
            e.closest = e.closest.min(frame.distance);
            if frame.distance <= self.cfg.sensor.wide_footprint {
                e.in_view += self.cfg.sensor.cycle;
            }
            e.log_miss += (1.0 - p).max(1e-300).ln();
        }
        if seen {
            self.detected(target);
        }
        seen
    }

    fn detected(&mut self, target: Point) {
        self.last_detection = (self.t, target);
        self.history.push_back((self.t, target));
        let window = self.cfg.sensor.velocity_window;
        while self
            .history
            .front()
            .is_some_and(|&(t0, _)| t0 < self.t - window)
        {
            self.history.pop_front();
        }
        if let (Some(&(t0, p0)), Some(&(t1, p1))) = (self.history.front(), self.history.back()) {
            if t1 - t0 >= self.cfg.sensor.cycle - 1e-9 {
                self.velocity = ((p1.x - p0.x) / (t1 - t0), (p1.y - p0.y) / (t1 - t0));
            }
        }
    }

    /// Dead reckoning from the last detection.
    fn predicted(&self) -> Point {
        let (t0, p0) = self.last_detection;
        let dt = self.t - t0;
        p0.offset(self.velocity.0 * dt, self.velocity.1 * dt)
    }

    fn sample(&mut self, vehicle: Point) {
        if self.t + 1e-9 < self.next_sample {
            return;
        }
        self.next_sample = self.t + SAMPLE_EVERY;
        let target = self.target();
        let tracking = self.tracking;
        let t = self.t;
        if let Some(tr) = &mut self.trace {
            tr.samples.push(Sample {
                time: t,
                target,
                vehicle,
                tracking,
            });
        }
    }

    fn tick(&mut self) {
        self.t += self.cfg.sensor.cycle;
        if self.tracking {
            self.tracked += self.cfg.sensor.cycle;
        }
    }

    /// Starts with the target undetected as it drives off from its origin,
    /// the vehicle's narrow imager cued on it (the target is in the
    /// observer's search arc, as in the paper).
    fn acquire(&mut self) -> bool {
        while self.t < self.cfg.mission.acquire_time {
            let cue = self.target();
            if self.look(cue, Imager::Narrow) {
                self.tracking = true;
                return true;
            }
            self.sample(cue);
            self.tick();
        }
        false
    }

    /// Tracking until the target arrives or is lost.
    fn track(&mut self) -> Phase {
        self.tracking = true;
        loop {
            if self.arrived() {
                return Phase::Arrived;
            }
            self.tick();
            let view = match self.cfg.sensor.track_view {
                TrackView::Predicted => self.predicted(),
                TrackView::Target => self.target(),
            };
            let seen = self.look(view, Imager::Narrow);
            let orbit = orbit_position(
                self.target(),
                self.cfg.orbit_radius(),
                self.cfg.uav.cruise_speed,
                self.t,
            );
            self.sample(orbit);
            if !seen && self.t - self.last_detection.0 >= self.cfg.sensor.loss_timeout {
                self.tracking = false;
                return Phase::Lost;
            }
        }
    }

    /// Tracking the predicted position in wide mode for `predict_time`.
    fn predict(&mut self, until: f64) -> (Phase, Point) {
        let mut view = self.predicted();
        while self.t < until {
            if self.arrived() {
                return (Phase::Arrived, view);
            }
            self.tick();
            view = self.predicted();
            self.sample(view);
            if self.look(view, Imager::Wide) {
                return (Phase::Refound, view);
            }
        }
        (Phase::Exhausted, view)
    }

    /// Flies `flight` from `start`, searching in wide mode; waits (loiters)
    /// until `start` first. Frames keep the sensor's cycle, but the clock
    /// stops exactly at `start` and at the end of the flight (a stretch
    /// shorter than a cycle passes without a frame), so back-to-back
    /// manoeuvres start when the plan says and not up to a cycle later each.
    fn fly(&mut self, flight: &Flight, start: f64, duration: f64) -> Option<Phase> {
        let loiter = flight.position(0.0);
        let end = start + duration;
        let cycle = self.cfg.sensor.cycle;
        loop {
            if self.arrived() {
                return Some(Phase::Arrived);
            }
            let limit = if self.t < start { start } else { end };
            if self.t >= end {
                return None;
            }
            if limit - self.t < cycle - 1e-9 {
                // Not tracking here, so no tracked time to add.
                self.t = limit;
                continue;
            }
            self.tick();
            let pos = if self.t <= start {
                loiter
            } else {
                flight.position(self.t - start)
            };
            self.sample(pos);
            if self.look(pos, Imager::Wide) {
                return Some(Phase::Refound);
            }
        }
    }

    /// Starts the tally of a new leg.
    fn leg_start(&mut self) {
        self.exposure = Exposure::new(self.t);
    }

    /// Ends the leg begun at the last [`Run::leg_start`] into `record`.
    fn leg_end(
        &self,
        record: &mut SearchRecord,
        pattern: Option<String>,
        path: &[Point],
        refound: bool,
    ) {
        if self.trace.is_none() {
            return;
        }
        let e = self.exposure;
        record.legs.push(Leg {
            pattern,
            start: e.start,
            end: self.t,
            path: path.to_vec(),
            closest: e.closest,
            in_view: e.in_view,
            p_detect: 1.0 - e.log_miss.exp(),
            refound,
        });
    }

    fn bearing_deg(&self) -> f64 {
        let (vx, vy) = self.velocity;
        if vx.hypot(vy) > 0.1 {
            return (90.0 - vy.atan2(vx).to_degrees()).rem_euclid(360.0);
        }
        let (o, p) = (self.route.points[0], self.last_detection.1);
        (90.0 - (p.y - o.y).atan2(p.x - o.x).to_degrees()).rem_euclid(360.0)
    }
}

/// Runs one mission.
pub fn run(world: &World, routes: &[Route], cfg: &SimConfig, spec: &RunSpec) -> RunOutput {
    let t_start = Instant::now();
    let route = &routes[spec.route_index];
    let journey = Journey::of_run(route, cfg.world.segment, spec.seed);
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(1);
    let mut r = Run {
        world,
        route,
        journey,
        cfg,
        rng,
        t: 0.0,
        tracking: false,
        tracked: 0.0,
        last_detection: (0.0, route.points[0]),
        history: VecDeque::new(),
        velocity: (0.0, 0.0),
        trace: spec.record.then(Trace::default),
        next_sample: 0.0,
        frames_per_pass: crate::sensor::frames_per_pass(&cfg.sensor, cfg.uav.cruise_speed),
        exposure: Exposure::new(0.0),
    };
    let mut result = RunResult {
        strategy: spec.strategy,
        route: route.spec.name(),
        route_index: spec.route_index,
        run: spec.run,
        seed: spec.seed,
        discarded: false,
        success: false,
        journey: r.journey.arrival(),
        tracked: 0.0,
        last_loss: None,
        losses: 0,
        plans: 0,
        patterns: 0,
        deviations: 0,
        refusals: 0,
        refound_predict: 0,
        refound_search: 0,
    };
    let mut timings = RunTimings::default();
    if !r.acquire() {
        result.discarded = true;
        return finish(r, result, timings, t_start);
    }
    loop {
        match r.track() {
            Phase::Arrived => {
                result.success = true;
                break;
            }
            _ => {
                result.losses += 1;
                result.last_loss = Some(r.t);
            }
        }
        let until = r.t + cfg.mission.predict_time;
        let (phase, vehicle_pos) = r.predict(until);
        match phase {
            Phase::Refound => {
                result.refound_predict += 1;
                continue;
            }
            Phase::Arrived => break,
            _ => {}
        }
        let outcome = search(&mut r, spec, vehicle_pos, &mut result, &mut timings);
        match outcome {
            Phase::Refound => {
                result.refound_search += 1;
                continue;
            }
            _ => break,
        }
    }
    finish(r, result, timings, t_start)
}

fn finish(r: Run<'_>, mut result: RunResult, mut timings: RunTimings, t0: Instant) -> RunOutput {
    result.tracked = r.tracked;
    timings.simulation =
        (t0.elapsed().as_secs_f64() - timings.observer - timings.planning).max(0.0);
    RunOutput {
        result,
        timings,
        trace: r.trace,
    }
}

/// One search after the predicted-position tracking: the strategy's patterns
/// flown from `vehicle_pos` until the target is re-found or they run out.
fn search(
    r: &mut Run<'_>,
    spec: &RunSpec,
    vehicle_pos: Point,
    result: &mut RunResult,
    timings: &mut RunTimings,
) -> Phase {
    let cfg = r.cfg;
    let (lkp_time, lkp) = r.last_detection;
    let bearing = r.bearing_deg();
    let speed = cfg.uav.cruise_speed;
    let mut record = SearchRecord {
        start: r.t,
        lkp_time,
        lkp,
        vehicle_start: vehicle_pos,
        ..SearchRecord::default()
    };
    // The observer's request; the fixed policy plans nothing, but its
    // searches record a Monte Carlo request too, as the common reference of
    // the diagnostics (`examples/search_diagnostics.rs`).
    let mut request = Request {
        platform: Platform::Uav,
        distribution: Distribution::MonteCarlo,
        lkp: r.world.to_latlon(lkp),
        bearing_deg: bearing,
        seed: mix(spec.seed ^ (0x5EA5_C400 + result.losses as u64)),
        delay: r.t - lkp_time,
        start: r.world.to_latlon(vehicle_pos),
        strong_wind: false,
    };
    if r.trace.is_some() {
        record.request = Some(request.clone());
    }
    request.distribution = match spec.strategy {
        Strategy::Fixed => {
            let mut pos = vehicle_pos;
            let mut outcome = Phase::Exhausted;
            let names = ["fixed-spiral", "fixed-lawnmower"];
            for (k, path) in observer::fixed_patterns(lkp, bearing, cfg)
                .into_iter()
                .enumerate()
            {
                let approach = Flight::new(vec![pos, path[0]], speed);
                let d = approach.duration();
                r.leg_start();
                let flown = r.fly(&approach, r.t, d);
                r.leg_end(
                    &mut record,
                    None,
                    &approach.path,
                    matches!(flown, Some(Phase::Refound)),
                );
                if let Some(p) = flown {
                    outcome = p;
                    break;
                }
                let pattern = Flight::new(path.clone(), speed);
                let d = pattern.duration();
                result.patterns += 1;
                record.flown.push(path.clone());
                r.leg_start();
                let flown = r.fly(&pattern, r.t, d);
                let name = names.get(k).map(|n| n.to_string());
                r.leg_end(
                    &mut record,
                    name,
                    &path,
                    matches!(flown, Some(Phase::Refound)),
                );
                if let Some(p) = flown {
                    outcome = p;
                    break;
                }
                pos = *path.last().unwrap_or(&pos);
            }
            push_record(r, record);
            return outcome;
        }
        Strategy::Heuristic => Distribution::Heuristic,
        Strategy::Hybrid => Distribution::MonteCarlo,
    };
    let t_obs = Instant::now();
    let belief = observer::believe(&r.world.map, &request, cfg, &r.world.projection);
    timings.observer += t_obs.elapsed().as_secs_f64();
    let belief = match belief {
        Ok(b) => b,
        Err(e) => {
            result.refusals += 1;
            if let Some(tr) = &mut r.trace {
                tr.deviations
                    .push(format!("t={:.0} s: no belief: {e}", r.t));
            }
            push_record(r, record);
            return Phase::Exhausted;
        }
    };
    if r.trace.is_some() {
        record.request = Some(request.clone());
        record.particles = observer::particles(&belief, &r.world.projection);
        record.candidates = belief.patterns.values().map(|p| p.path.clone()).collect();
        record.patterns = belief
            .patterns
            .iter()
            .map(|(name, p)| (name.clone(), p.clone()))
            .collect();
    }
    let t_plan = Instant::now();
    let planned = planning::plan(&belief, spec.budget);
    timings.planning += t_plan.elapsed().as_secs_f64();
    record.improvements = planned.improvements;
    let Some(approved) = planned.approved else {
        result.refusals += 1;
        if let Some(tr) = &mut r.trace {
            tr.deviations.push(format!(
                "t={:.0} s: no plan dispatched: {}",
                r.t,
                planned.refusal.unwrap_or_default()
            ));
        }
        push_record(r, record);
        return Phase::Exhausted;
    };
    result.plans += 1;
    record.plan_text = Some(approved.text.clone());
    record.plan_value = approved.value;
    let plan_start = r.t;
    let model = VehicleModel::uav(cfg);
    let mut vehicle = VehicleState::flying_at(vehicle_pos);
    let mut dispatcher = Dispatcher::new(&belief, &approved, model, plan_start);
    let outcome = loop {
        match dispatcher.next(&vehicle, r.t) {
            Next::Fly(m) => {
                if m.pattern.is_some() {
                    result.patterns += 1;
                    record.flown.push(m.flight.path.clone());
                }
                r.leg_start();
                let flown = r.fly(&m.flight, m.start, m.duration);
                let refound = matches!(flown, Some(Phase::Refound));
                r.leg_end(&mut record, m.pattern.clone(), &m.flight.path, refound);
                if let Some(p) = flown {
                    break p;
                }
                complete(&mut vehicle, &m, 100.0);
            }
            Next::Finished => break Phase::Exhausted,
            Next::Abort(d) => {
                if r.trace.is_some() {
                    record.aborted = Some(d.message.clone());
                }
                break Phase::Exhausted;
            }
        }
    };
    result.deviations += dispatcher.deviations.len();
    if r.trace.is_some() {
        record.deviations = dispatcher.deviations.clone();
    }
    if let Some(tr) = &mut r.trace {
        for d in &dispatcher.deviations {
            tr.deviations.push(format!(
                "step {} at {:.0} s: {:?}: {}",
                d.step, d.time, d.kind, d.message
            ));
        }
    }
    push_record(r, record);
    outcome
}

fn push_record(r: &mut Run<'_>, record: SearchRecord) {
    if let Some(tr) = &mut r.trace {
        tr.searches.push(record);
    }
}

/// A run's log for `--replay`: the result, each search with its plan, and
/// the deviations found.
pub fn trace_text(r: &RunResult, trace: &Trace) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "route {} run {} strategy {} seed {}: discarded {} success {} journey {:.0} s tracked {:.0} s losses {} plans {} patterns {}",
        r.route,
        r.run,
        r.strategy.name(),
        r.seed,
        r.discarded,
        r.success,
        r.journey,
        r.tracked,
        r.losses,
        r.plans,
        r.patterns
    );
    for (i, s) in trace.searches.iter().enumerate() {
        let _ = writeln!(
            o,
            "\nsearch {} at {:.0} s from LKP ({:.0}, {:.0}): {} candidates, {} patterns flown",
            i + 1,
            s.start,
            s.lkp.x,
            s.lkp.y,
            s.candidates.len(),
            s.flown.len()
        );
        if let Some(p) = &s.plan_text {
            o.push_str(p);
        }
    }
    if !trace.deviations.is_empty() {
        let _ = writeln!(o, "\ndeviations and refusals:");
        for d in &trace.deviations {
            let _ = writeln!(o, "  {d}");
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::RouteSpec;

    const MAP: &str = r#"tplan-map 1
name "Line"
default-terrain rough
place "Alpha" 56.000 -4.000 5000
place "Bravo" 56.000 -3.800 4000
road "M1" motorway 20 70 56.000 -4.000 56.000 -3.900 56.000 -3.800
"#;

    #[test]
    fn back_to_back_manoeuvres_end_when_planned() {
        let cfg = SimConfig::builtin();
        let map = generators::map::parse_map(MAP).expect("map");
        let specs = [RouteSpec {
            origin: "Alpha".into(),
            destination: "Bravo".into(),
        }];
        let (world, routes) = World::build(&map, &specs, &cfg.world).expect("world");
        let route = &routes[0];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let journey = Journey::draw(route, cfg.world.segment, &mut rng);
        let mut r = Run {
            world: &world,
            route,
            journey,
            cfg: &cfg,
            rng,
            t: 0.0,
            tracking: false,
            tracked: 0.0,
            last_detection: (0.0, route.points[0]),
            history: VecDeque::new(),
            velocity: (0.0, 0.0),
            trace: None,
            next_sample: 0.0,
            frames_per_pass: 45.0,
            exposure: Exposure::new(0.0),
        };
        // Ten manoeuvres of 10.4 s each, planned back to back (0.001 s
        // apart, as a temporal plan separates them), far from the target.
        let far = route.points[0].offset(0.0, 60_000.0);
        let flight = Flight::new(vec![far, far.offset(416.0, 0.0)], 40.0);
        let mut planned: f64 = 0.0;
        for _ in 0..10 {
            let start = planned.max(r.t);
            assert!(start <= planned + 1e-9, "late by {} s", start - planned);
            assert!(r.fly(&flight, start, 10.4).is_none());
            assert!(
                (r.t - (start + 10.4)).abs() < 1e-9,
                "the clock is at {}",
                r.t
            );
            planned = start + 10.4 + 0.001;
        }
        // Frames still come once per cycle: about 104 of them, not more.
        assert!(r.t < 105.0);
    }
}
