//! A quadcopter search mission dispatched end to end (the search phase of
//! Sect. 8.2 of the paper, Table 6): generate the mission for either
//! quadcopter domain, plan it, and fly the approved plan in the simulated
//! world, which drains the battery per manoeuvre in its own wind and grows
//! the confusion over the patterns' poor-localisation cells.

use crate::config::SimConfig;
use crate::dispatch::{complete, Deviation, Dispatcher, Manoeuvre, Next};
use crate::observer::{self, Belief, Distribution, ObserverError, Platform, Request};
use crate::planning::{self, ApprovedPlan, Budget};
use crate::vehicle::{VehicleModel, VehicleState};
use generators::geom::{Point, Projection};
use generators::map::{LatLon, Map};

/// The outcome of a dispatched quadcopter plan.
#[derive(Clone, Debug)]
pub struct QuadSearch {
    pub belief: Belief,
    pub plan: Option<ApprovedPlan>,
    /// Why no plan was dispatched.
    pub refusal: Option<String>,
    /// The manoeuvres flown, in order.
    pub flown: Vec<Manoeuvre>,
    pub deviations: Vec<Deviation>,
    /// Every action was dispatched.
    pub completed: bool,
    /// The lowest battery level reached (percent).
    pub min_battery: f64,
    /// The highest confusion at the start of a pattern.
    pub max_confusion_at_pattern: f64,
    /// The vehicle's positions, one per manoeuvre end (origin first).
    pub track: Vec<Point>,
    pub final_state: VehicleState,
}

/// Where the quadcopter mission starts: the generators' default LKP.
pub const QUAD_LKP: LatLon = LatLon {
    lat: 55.862,
    lon: -4.02,
};

/// Generates, plans and dispatches one quadcopter mission. `plan_wind_strong`
/// makes the plan assume strong wind; the world's wind is `cfg.quadcopter.wind`.
pub fn search(
    map: &Map,
    cfg: &SimConfig,
    platform: Platform,
    seed: u64,
    budget: Budget,
    plan_wind_strong: bool,
) -> Result<QuadSearch, ObserverError> {
    let projection = Projection::new(QUAD_LKP.lat, QUAD_LKP.lon);
    let request = Request {
        platform,
        distribution: Distribution::MonteCarlo,
        lkp: QUAD_LKP,
        bearing_deg: 70.0,
        seed,
        delay: 0.0,
        start: QUAD_LKP,
        strong_wind: plan_wind_strong,
    };
    let belief = observer::believe(map, &request, cfg, &projection)?;
    let planned = planning::plan(&belief, budget);
    let origin = belief.waypoints.get("origin").copied().unwrap_or_default();
    let mut out = QuadSearch {
        belief,
        plan: None,
        refusal: planned.refusal.clone(),
        flown: Vec::new(),
        deviations: Vec::new(),
        completed: false,
        min_battery: 100.0,
        max_confusion_at_pattern: 0.0,
        track: vec![origin],
        final_state: VehicleState::landed_at(origin),
    };
    let Some(approved) = planned.approved else {
        return Ok(out);
    };
    let model = VehicleModel::quadcopter(cfg);
    let mut vehicle = VehicleState::landed_at(origin);
    let mut now = 0.0;
    {
        let mut dispatcher = Dispatcher::new(&out.belief, &approved, model, 0.0);
        loop {
            match dispatcher.next(&vehicle, now) {
                Next::Fly(m) => {
                    if m.pattern.is_some() {
                        out.max_confusion_at_pattern =
                            out.max_confusion_at_pattern.max(vehicle.confusion);
                    }
                    complete(&mut vehicle, &m, 100.0);
                    out.min_battery = out.min_battery.min(vehicle.battery);
                    now = m.end();
                    out.track.push(vehicle.pos);
                    out.flown.push(m);
                }
                Next::Finished => {
                    out.completed = true;
                    break;
                }
                Next::Abort(_) => break,
            }
        }
        out.deviations = dispatcher.deviations.clone();
    }
    out.final_state = vehicle;
    out.plan = Some(approved);
    Ok(out)
}

/// The mission picture with the dispatched plan drawn on it.
pub fn picture(s: &QuadSearch) -> Result<crate::figures::Rendered, crate::figures::FigureError> {
    let (svg, png) = observer::mission_picture(&s.belief, s.plan.as_ref().map(|p| &p.plan))
        .map_err(crate::figures::FigureError::Draw)?;
    Ok(crate::figures::Rendered { svg, png })
}

/// A text report: the first line sums up, then the plan and every
/// manoeuvre with the battery and confusion after it.
pub fn report(s: &QuadSearch) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let max = s.belief.quad.as_ref().map_or(0.0, |q| q.max_confusion);
    let _ = writeln!(
        o,
        "{} manoeuvres, {}, lowest battery {:.2} %, highest confusion at a pattern start {:.2} (max {:.2}), {} deviation(s){}",
        s.flown.len(),
        if s.completed { "plan completed" } else { "plan not completed" },
        s.min_battery,
        s.max_confusion_at_pattern,
        max,
        s.deviations.len(),
        s.refusal
            .as_ref()
            .map(|r| format!("; no plan: {r}"))
            .unwrap_or_default()
    );
    if let Some(p) = &s.plan {
        let _ = writeln!(o, "\nplan (validated):\n{}", p.text);
    }
    let _ = writeln!(o, "dispatched:");
    let mut battery = 100.0;
    let mut confusion = 0.0;
    for m in &s.flown {
        battery -= m.battery;
        confusion += m.confusion;
        if m.action.starts_with("(recharge") {
            battery = 100.0;
        }
        if m.action.starts_with("(relocalise") {
            confusion = 0.0;
        }
        let _ = writeln!(
            o,
            "{:8.1}: {:<40} {:7.1} s  battery {:6.2} %  confusion {:5.2}",
            m.start, m.action, m.duration, battery, confusion
        );
    }
    for d in &s.deviations {
        let _ = writeln!(
            o,
            "deviation: step {} at {:.1} s ({:?}): {}",
            d.step, d.time, d.kind, d.message
        );
    }
    o
}
