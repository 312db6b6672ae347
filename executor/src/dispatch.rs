//! The dispatcher: executes an approved plan action by action in simulated
//! time. Before each action it checks the action's conditions in the
//! simulated world (not in the plan's model): the vehicle is where the
//! action starts, the pattern is entered and left where the problem says,
//! the vehicle is airborne or on the ground as needed, the battery holds
//! what the manoeuvre will really draw, the confusion is within the
//! threshold, the pattern's window is open when it ends. A broken condition
//! is a [`Deviation`] with the step and the time; one the vehicle cannot
//! fly through aborts the plan.
//!
//! It reads the plan as `pddl::ast::Plan`, the type the validator reads,
//! and only plans the validator approved ([`crate::planning::approve`]).

use crate::observer::Belief;
use crate::planning::ApprovedPlan;
use crate::vehicle::{Flight, VehicleModel, VehicleState};
use generators::geom::Point;

/// How far (metres) the vehicle may be from an action's start waypoint.
pub const POSITION_TOLERANCE: f64 = 50.0;
/// How late (seconds) an action may start before it is reported.
pub const LATE_TOLERANCE: f64 = 1.0;

/// What a deviation is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviationKind {
    /// The action starts later than planned.
    Late,
    /// The vehicle is not at the action's start waypoint.
    Position,
    /// The pattern is not entered/left at the named waypoints.
    PatternEnds,
    /// The pattern ends outside its window of opportunity.
    Window,
    /// The battery cannot pay for the manoeuvre.
    Battery,
    /// The confusion is above the threshold when a pattern starts.
    Confusion,
    /// Airborne when it must be on the ground, or the reverse.
    Airborne,
    /// Relocalise away from a localisation point.
    Localisation,
    /// A name the belief does not know, or an action the vehicle cannot fly.
    Unknown,
}

impl DeviationKind {
    /// True when the vehicle cannot carry on with the plan.
    pub fn is_fatal(self) -> bool {
        !matches!(self, DeviationKind::Late | DeviationKind::Window)
    }
}

/// A condition that does not hold in the simulated world.
#[derive(Clone, Debug, PartialEq)]
pub struct Deviation {
    /// 1-based step number in the plan.
    pub step: usize,
    /// Simulated time, seconds.
    pub time: f64,
    pub kind: DeviationKind,
    pub message: String,
}

/// What an action does to the vehicle when it ends.
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    MoveTo(Point),
    TakeOff,
    Land,
    Relocalise,
    Recharge,
    Nothing,
}

/// One action as the vehicle flies it.
#[derive(Clone, Debug, PartialEq)]
pub struct Manoeuvre {
    pub step: usize,
    /// `(doSpiral spiral2s spiral2e spiral2)`.
    pub action: String,
    /// The pattern flown, if any.
    pub pattern: Option<String>,
    /// Simulated start time.
    pub start: f64,
    pub flight: Flight,
    /// How long it really takes (at least the flight's duration).
    pub duration: f64,
    /// Battery it draws, percent.
    pub battery: f64,
    /// Confusion it adds.
    pub confusion: f64,
    pub effect: Effect,
}

impl Manoeuvre {
    /// The vehicle's position at simulated time `t` during the manoeuvre.
    pub fn position(&self, t: f64) -> Point {
        self.flight.position(t - self.start)
    }

    /// When it ends.
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }
}

/// What the dispatcher hands on next.
#[derive(Clone, Debug, PartialEq)]
pub enum Next {
    Fly(Manoeuvre),
    /// Every action was dispatched.
    Finished,
    /// The vehicle cannot continue: the fatal deviation.
    Abort(Deviation),
}

/// Executes one plan.
pub struct Dispatcher<'a> {
    belief: &'a Belief,
    model: VehicleModel,
    steps: Vec<(usize, &'a pddl::ast::PlanStep)>,
    next: usize,
    /// Simulated time of the plan's time 0.
    plan_start: f64,
    pub deviations: Vec<Deviation>,
}

fn num_arg(step: &pddl::ast::PlanStep, i: usize) -> Option<String> {
    step.args.get(i).map(|a| a.as_str().to_ascii_lowercase())
}

impl<'a> Dispatcher<'a> {
    /// A dispatcher for `plan`, whose time 0 is simulated time `plan_start`.
    pub fn new(
        belief: &'a Belief,
        plan: &'a ApprovedPlan,
        model: VehicleModel,
        plan_start: f64,
    ) -> Dispatcher<'a> {
        let mut steps: Vec<(usize, &pddl::ast::PlanStep)> = plan
            .plan
            .steps
            .iter()
            .enumerate()
            .map(|(i, s)| (i + 1, s))
            .collect();
        steps.sort_by(|a, b| {
            a.1.time
                .unwrap_or(0.0)
                .total_cmp(&b.1.time.unwrap_or(0.0))
                .then(a.0.cmp(&b.0))
        });
        Dispatcher {
            belief,
            model,
            steps,
            next: 0,
            plan_start,
            deviations: Vec::new(),
        }
    }

    /// Steps left to dispatch.
    pub fn remaining(&self) -> usize {
        self.steps.len() - self.next
    }

    /// The next action, checked against `vehicle` at simulated time `now`.
    pub fn next(&mut self, vehicle: &VehicleState, now: f64) -> Next {
        let Some(&(number, step)) = self.steps.get(self.next) else {
            return Next::Finished;
        };
        self.next += 1;
        let planned = self.plan_start + step.time.unwrap_or(0.0);
        let start = planned.max(now);
        if start > planned + LATE_TOLERANCE {
            self.report(
                number,
                start,
                DeviationKind::Late,
                format!("starts {:.1} s later than planned", start - planned),
            );
        }
        match self.manoeuvre(number, step, vehicle, start) {
            Ok(m) => Next::Fly(m),
            Err(d) => {
                self.deviations.push(d.clone());
                Next::Abort(d)
            }
        }
    }

    fn report(&mut self, step: usize, time: f64, kind: DeviationKind, message: String) {
        self.deviations.push(Deviation {
            step,
            time,
            kind,
            message,
        });
    }

    fn waypoint(&self, number: usize, time: f64, name: &str) -> Result<Point, Deviation> {
        self.belief
            .waypoints
            .get(name)
            .copied()
            .ok_or_else(|| Deviation {
                step: number,
                time,
                kind: DeviationKind::Unknown,
                message: format!("unknown waypoint `{name}`"),
            })
    }

    fn manoeuvre(
        &mut self,
        number: usize,
        step: &pddl::ast::PlanStep,
        v: &VehicleState,
        start: f64,
    ) -> Result<Manoeuvre, Deviation> {
        let fail = |kind, message: String| Deviation {
            step: number,
            time: start,
            kind,
            message,
        };
        let name = step.action.as_str().to_ascii_lowercase();
        let text = format!(
            "({}{})",
            step.action.as_str(),
            step.args
                .iter()
                .map(|a| format!(" {}", a.as_str()))
                .collect::<String>()
        );
        let speed = self.model.speed();
        let (rate, takeoff_factor, capacity) = match self.model {
            VehicleModel::Uav { .. } => (0.0, 0.0, 100.0),
            VehicleModel::Quadcopter {
                rate,
                takeoff_factor,
                capacity,
                ..
            } => (rate, takeoff_factor, capacity),
        };
        let quad = self.belief.quad.clone();
        let at = |w: &str| -> Result<Point, Deviation> {
            let p = self.waypoint(number, start, w)?;
            if p.dist(v.pos) > POSITION_TOLERANCE {
                return Err(fail(
                    DeviationKind::Position,
                    format!("{text}: the vehicle is {:.0} m from `{w}`", p.dist(v.pos)),
                ));
            }
            Ok(p)
        };
        let need_air = |want: bool| -> Result<(), Deviation> {
            if v.airborne != want {
                return Err(fail(
                    DeviationKind::Airborne,
                    format!(
                        "{text}: the vehicle is {}",
                        if v.airborne {
                            "airborne"
                        } else {
                            "on the ground"
                        }
                    ),
                ));
            }
            Ok(())
        };
        let pay = |cost: f64| -> Result<(), Deviation> {
            if cost > v.battery + 1e-9 {
                return Err(fail(
                    DeviationKind::Battery,
                    format!(
                        "{text}: needs {cost:.2} % of battery, {:.2} % left",
                        v.battery
                    ),
                ));
            }
            Ok(())
        };
        let stationary = || Flight::new(vec![v.pos], speed);
        let arg = |i: usize| num_arg(step, i).unwrap_or_default();
        let is_quad = quad.is_some();
        let m = |flight: Flight, duration: f64, battery, confusion, effect, pattern| Manoeuvre {
            step: number,
            action: text.clone(),
            pattern,
            start,
            flight,
            duration,
            battery,
            confusion,
            effect,
        };
        match name.as_str() {
            "fly" => {
                let from = at(&arg(0))?;
                let to = self.waypoint(number, start, &arg(1))?;
                if is_quad {
                    need_air(true)?;
                }
                let flight = Flight::new(vec![from, to], speed);
                let d = flight.duration();
                pay(rate * d)?;
                Ok(m(flight, d, rate * d, 0.0, Effect::MoveTo(to), None))
            }
            "take-off" | "land" | "hover" | "relocalise" | "recharge" => {
                let q = quad.ok_or_else(|| {
                    fail(
                        DeviationKind::Unknown,
                        format!("{text}: the UAV has no such manoeuvre"),
                    )
                })?;
                at(&arg(0))?;
                let (duration, cost, effect) = match name.as_str() {
                    "take-off" => {
                        need_air(false)?;
                        (
                            q.takeoff_time,
                            rate * q.takeoff_time * takeoff_factor,
                            Effect::TakeOff,
                        )
                    }
                    "land" => {
                        need_air(true)?;
                        (q.land_time, rate * q.land_time, Effect::Land)
                    }
                    "hover" => {
                        need_air(true)?;
                        (q.hover_time, rate * q.hover_time, Effect::Nothing)
                    }
                    "relocalise" => {
                        need_air(true)?;
                        if !self.belief.localisation.contains(&arg(0)) {
                            return Err(fail(
                                DeviationKind::Localisation,
                                format!("{text}: `{}` is no localisation point", arg(0)),
                            ));
                        }
                        (
                            q.relocalise_time,
                            rate * q.relocalise_time,
                            Effect::Relocalise,
                        )
                    }
                    _ => {
                        need_air(false)?;
                        let _ = capacity;
                        (q.recharge_time, 0.0, Effect::Recharge)
                    }
                };
                pay(cost)?;
                Ok(m(stationary(), duration, cost, 0.0, effect, None))
            }
            "operate" => Ok(m(stationary(), 0.0, 0.0, 0.0, Effect::Nothing, None)),
            _ if name.starts_with("do") => {
                let (from_name, to_name, p_name) = (arg(0), arg(1), arg(2));
                let from = at(&from_name)?;
                let pattern = self
                    .belief
                    .patterns
                    .get(&p_name)
                    .ok_or_else(|| {
                        fail(
                            DeviationKind::Unknown,
                            format!("{text}: unknown pattern `{p_name}`"),
                        )
                    })?
                    .clone();
                if pattern.entry != from_name || pattern.exit != to_name {
                    return Err(fail(
                        DeviationKind::PatternEnds,
                        format!(
                            "{text}: `{p_name}` is entered at `{}` and left at `{}`",
                            pattern.entry, pattern.exit
                        ),
                    ));
                }
                if is_quad {
                    need_air(true)?;
                    let max = quad.as_ref().map_or(f64::INFINITY, |q| q.max_confusion);
                    if v.confusion > max + 1e-9 {
                        return Err(fail(
                            DeviationKind::Confusion,
                            format!(
                                "{text}: confusion {:.2} is above the threshold {max:.2}",
                                v.confusion
                            ),
                        ));
                    }
                }
                let mut path = pattern.path.clone();
                // The pattern's own first point is its entry; fly it from where the vehicle is.
                if let Some(first) = path.first_mut() {
                    *first = from;
                }
                let flight = Flight::new(path, speed);
                let d = flight.duration();
                pay(rate * d)?;
                let end = start + d;
                let (open, close) = pattern.window;
                let (open, close) = (self.plan_start + open, self.plan_start + close);
                if end < open - LATE_TOLERANCE || end > close + LATE_TOLERANCE {
                    self.report(
                        number,
                        end,
                        DeviationKind::Window,
                        format!(
                            "{text} ends at {end:.0} s, outside its window {open:.0}-{close:.0} s"
                        ),
                    );
                }
                let to = self.waypoint(number, start, &to_name)?;
                Ok(m(
                    flight,
                    d,
                    rate * d,
                    if is_quad { pattern.confusion } else { 0.0 },
                    Effect::MoveTo(to),
                    Some(p_name),
                ))
            }
            _ => Err(fail(
                DeviationKind::Unknown,
                format!("{text}: no manoeuvre for this action"),
            )),
        }
    }
}

/// Applies a completed manoeuvre to the vehicle.
pub fn complete(vehicle: &mut VehicleState, m: &Manoeuvre, capacity: f64) {
    vehicle.battery -= m.battery;
    vehicle.confusion += m.confusion;
    match &m.effect {
        Effect::MoveTo(p) => vehicle.pos = *p,
        Effect::TakeOff => vehicle.airborne = true,
        Effect::Land => vehicle.airborne = false,
        Effect::Relocalise => vehicle.confusion = 0.0,
        Effect::Recharge => vehicle.battery = capacity,
        Effect::Nothing => {}
    }
}
