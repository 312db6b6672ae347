//! PDDL+ processes and events (Fox & Long 2006) during plan execution, as
//! VAL's `Events` class runs them.
//!
//! - A ground process is *active* while its precondition holds; its
//!   continuous effects then act like those of a running durative action.
//! - A ground event *fires* as soon as its precondition holds: after every
//!   happening (discrete change), and between happenings at the earliest
//!   time its precondition becomes true on the polynomial trajectories.
//! - Fired events form one happening; their effects are read in the state
//!   before it and applied together. Then the events are tested again
//!   (a cascade). VAL's rules, which make a plan invalid: no event's
//!   precondition may hold in the initial state; an event must falsify its
//!   own precondition; no event fires twice at one time point; a cascade
//!   step may follow only a round of a single event.
//! - After each round, processes whose precondition became true start and
//!   those whose precondition became false stop (each at most once per time
//!   point). Between happenings, a process starts or stops where its
//!   precondition changes truth on an interval (not at an isolated point).

use crate::effects::{self, EffBuf};
use crate::eval::{Env, Eval, EvalError};
use crate::exec::{eval_stop, Exec, Stop, R};
use crate::flow::{comparison_polys, Traj};
use crate::happening::{Event, EventKind};
use crate::poly::Poly;
use crate::report::{Failure, FailureKind};
use crate::text::time;
use crate::world::World;
use pddl::ast::{Action, Gd};

/// One ground process or event.
#[derive(Clone, Debug)]
pub struct Ground<'a> {
    pub action: &'a Action,
    pub env: Env,
    /// `(fall ball1)`.
    pub text: String,
}

/// The PDDL+ part of the executor's state.
#[derive(Clone, Debug, Default)]
pub struct Plus<'a> {
    pub processes: Vec<Ground<'a>>,
    pub events: Vec<Ground<'a>>,
    pub active: Vec<bool>,
    /// The time point the two lists below refer to.
    time_point: f64,
    fired: Vec<usize>,
    toggled: Vec<usize>,
    /// Events fired in all (for the report).
    pub fired_total: usize,
}

/// Every binding of every process and event of the domain.
pub fn ground<'a>(w: &mut World<'a>) -> R<Option<Plus<'a>>> {
    let domain = w.domain;
    if domain.processes.is_empty() && domain.events.is_empty() {
        return Ok(None);
    }
    let mut plus = Plus::default();
    let state = crate::state::State::default();
    let mut cache = Default::default();
    let extra = Default::default();
    for (list, out) in [
        (&domain.processes, &mut plus.processes),
        (&domain.events, &mut plus.events),
    ] {
        for a in list {
            let mut ev = Eval::new(w, &state, &mut cache, &extra);
            let mut env = Env::default();
            ev.for_each_binding(&a.params, &mut env, &mut |ev, env| {
                let args: Vec<String> = env
                    .vars
                    .iter()
                    .map(|(_, o)| ev.w.obj_name(*o).to_string())
                    .collect();
                let text = if args.is_empty() {
                    format!("({})", a.name)
                } else {
                    format!("({} {})", a.name, args.join(" "))
                };
                out.push(Ground {
                    action: a,
                    env: env.clone(),
                    text,
                });
                Ok(true)
            })
            .map_err(|e| eval_stop(e, None, vec![], "grounding processes and events"))?;
        }
    }
    plus.active = vec![false; plus.processes.len()];
    plus.time_point = f64::NAN;
    Ok(Some(plus))
}

fn event_failure(t: f64, message: String, details: Vec<String>) -> Stop {
    Stop::Fail(Box::new(Failure {
        kind: FailureKind::Event,
        time: Some(t),
        steps: vec![],
        message,
        details,
        advice: vec![],
    }))
}

impl<'a> Exec<'a, '_> {
    /// Truth of a process's or event's precondition in the current state;
    /// an undefined value makes it false (VAL: the event is not triggered).
    fn holds(&mut self, g: Option<&Gd>, env: &Env) -> R<bool> {
        let Some(g) = g else { return Ok(true) };
        let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
        match ev.gd(g, env) {
            Ok(b) => Ok(b),
            Err(EvalError::Undefined(_)) => Ok(false),
            Err(e) => Err(eval_stop(e, None, vec![], "a PDDL+ precondition")),
        }
    }

    fn enter_time_point(&mut self, t: f64) {
        if let Some(p) = self.plus.as_mut() {
            if p.time_point != t {
                p.time_point = t;
                p.fired.clear();
                p.toggled.clear();
            }
        }
    }

    /// Before the first happening: no event may be enabled in the initial
    /// state (VAL), and the processes enabled there start.
    pub fn plus_initial(&mut self) -> R<()> {
        let Some(plus) = self.plus.as_ref() else {
            return Ok(());
        };
        let events: Vec<(Option<&'a Gd>, Env, String)> = plus
            .events
            .iter()
            .map(|g| {
                (
                    g.action.precondition.as_ref(),
                    g.env.clone(),
                    g.text.clone(),
                )
            })
            .collect();
        for (pre, env, text) in events {
            if self.holds(pre, &env)? {
                return Err(event_failure(
                    0.0,
                    format!("the precondition of event {text} holds in the initial state"),
                    vec!["VAL does not permit an event to be enabled in the initial state".into()],
                ));
            }
        }
        self.enter_time_point(0.0);
        self.update_processes(0.0)
    }

    /// The discrete event cascade at time `t`, then process starts and stops.
    pub fn cascade(&mut self, t: f64) -> R<()> {
        if self.plus.is_none() {
            return Ok(());
        }
        self.enter_time_point(t);
        let mut last_round = 0usize;
        loop {
            let events: Vec<(Option<&'a Gd>, Env)> = self
                .plus
                .as_ref()
                .map(|p| {
                    p.events
                        .iter()
                        .map(|g| (g.action.precondition.as_ref(), g.env.clone()))
                        .collect()
                })
                .unwrap_or_default();
            let mut firing = Vec::new();
            for (k, (pre, env)) in events.iter().enumerate() {
                if self.holds(*pre, env)? {
                    firing.push(k);
                }
            }
            if firing.is_empty() {
                break;
            }
            let plus = self.plus.as_ref().expect("checked above");
            if let Some(&k) = firing.iter().find(|k| plus.fired.contains(k)) {
                return Err(event_failure(
                    t,
                    format!(
                        "event {} is triggered twice at {}",
                        plus.events[k].text,
                        time(t)
                    ),
                    vec![
                        "an event may fire at most once at a time point (VAL's no-retrigger rule)"
                            .into(),
                    ],
                ));
            }
            if last_round > 1 {
                let names: Vec<String> = firing
                    .iter()
                    .map(|&k| plus.events[k].text.clone())
                    .collect();
                return Err(event_failure(
                    t,
                    format!(
                        "a cascade of events at {} after {last_round} simultaneous events: {}",
                        time(t),
                        names.join(" ")
                    ),
                    vec!["VAL refuses such cascades (\"Event cascades of this nature are not yet handled robustly\")".into()],
                ));
            }
            self.fire(&firing, t)?;
            // Every fired event must have falsified its own precondition.
            for &k in &firing {
                let (pre, env) = events[k].clone();
                if self.holds(pre, &env)? {
                    let text = self.plus.as_ref().map(|p| p.events[k].text.clone());
                    return Err(event_failure(
                        t,
                        format!(
                            "event {} does not falsify its precondition at {}",
                            text.unwrap_or_default(),
                            time(t)
                        ),
                        vec!["its precondition still holds after its effects, so it would fire again at once (VAL rejects this)".into()],
                    ));
                }
            }
            if let Some(p) = self.plus.as_mut() {
                p.fired.extend(firing.iter().copied());
                p.fired_total += firing.len();
            }
            last_round = firing.len();
        }
        self.update_processes(t)
    }

    /// Applies the effects of the ground events `firing` as one happening.
    fn fire(&mut self, firing: &[usize], t: f64) -> R<()> {
        let mut bufs = vec![EffBuf::default(); firing.len()];
        for (buf, &k) in bufs.iter_mut().zip(firing) {
            let Some(g) = self.plus.as_ref().map(|p| p.events[k].clone()) else {
                continue;
            };
            if let Some(eff) = &g.action.effect {
                let mut env = g.env.clone();
                let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                effects::collect(&mut ev, eff, &mut env, buf).map_err(|e| {
                    eval_stop(
                        e,
                        Some(t),
                        vec![],
                        &format!("the effects of event {}", g.text),
                    )
                })?;
            }
        }
        let events: Vec<Event> = firing
            .iter()
            .map(|&k| Event {
                time: t,
                kind: EventKind::Natural,
                index: k,
            })
            .collect();
        self.apply_happening(&events, &bufs, t)
    }

    /// Starts and stops processes by the truth of their preconditions now
    /// (each process at most once per time point).
    fn update_processes(&mut self, t: f64) -> R<()> {
        let n = self.plus.as_ref().map_or(0, |p| p.processes.len());
        for k in 0..n {
            let Some((pre, env, was, toggled)) = self.plus.as_ref().map(|p| {
                (
                    p.processes[k].action.precondition.as_ref(),
                    p.processes[k].env.clone(),
                    p.active[k],
                    p.toggled.contains(&k),
                )
            }) else {
                continue;
            };
            if toggled {
                continue;
            }
            let now = self.holds(pre, &env)?;
            if now != was {
                self.toggle_process(k, now, t);
            }
        }
        Ok(())
    }

    fn toggle_process(&mut self, k: usize, on: bool, t: f64) {
        if let Some(p) = self.plus.as_mut() {
            p.active[k] = on;
            p.toggled.push(k);
            if self.opts.verbose_trace {
                let text = p.processes[k].text.clone();
                self.trace.push(crate::report::TraceHappening {
                    time: t,
                    events: vec![format!(
                        "process {text} {}",
                        if on { "starts" } else { "stops" }
                    )],
                    changes: vec![],
                });
            }
        }
    }

    /// The earliest `τ` in `[0, dt]` at which, on the trajectories `traj`,
    /// an event's precondition becomes true (`τ > 0`) or a process's
    /// precondition changes truth over a non-empty stretch. Returns `τ` and
    /// the processes that toggle there.
    pub fn plus_trigger(&mut self, traj: &Traj, dt: f64) -> R<Option<(f64, Vec<usize>)>> {
        let Some(plus) = self.plus.as_ref() else {
            return Ok(None);
        };
        let events: Vec<(Option<&'a Gd>, Env)> = plus
            .events
            .iter()
            .map(|g| (g.action.precondition.as_ref(), g.env.clone()))
            .collect();
        let processes: Vec<(Option<&'a Gd>, Env, bool, bool)> = plus
            .processes
            .iter()
            .enumerate()
            .map(|(k, g)| {
                (
                    g.action.precondition.as_ref(),
                    g.env.clone(),
                    plus.active[k],
                    plus.toggled.contains(&k),
                )
            })
            .collect();
        let mut polys: Vec<Poly> = Vec::new();
        {
            let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
            for (pre, env) in &events {
                if let Some(g) = pre {
                    comparison_polys(&mut ev, g, env, traj, &mut polys)
                        .map_err(|e| eval_stop(e, None, vec![], "a PDDL+ precondition"))?;
                }
            }
            for (pre, env, _, _) in &processes {
                if let Some(g) = pre {
                    comparison_polys(&mut ev, g, env, traj, &mut polys)
                        .map_err(|e| eval_stop(e, None, vec![], "a PDDL+ precondition"))?;
                }
            }
        }
        if polys.is_empty() {
            return Ok(None);
        }
        let mut cands: Vec<f64> = vec![0.0];
        for p in &polys {
            cands.extend(p.roots_in(0.0, dt));
            cands.extend(p.derivative().roots_in(0.0, dt));
        }
        cands.retain(|&x| (0.0..=dt).contains(&x));
        cands.sort_by(f64::total_cmp);
        cands.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));
        let start = self.state.clone();
        let mut found = None;
        for (i, &c) in cands.iter().enumerate() {
            let next = cands.get(i + 1).copied().unwrap_or(dt);
            if c > 0.0 {
                self.set_values_at(traj, &start, c);
                for (pre, env) in &events {
                    if self.holds(*pre, env)? {
                        found = Some((c, Vec::new()));
                        break;
                    }
                }
                if found.is_some() {
                    break;
                }
            }
            if next > c {
                self.set_values_at(traj, &start, 0.5 * (c + next));
                let mut toggles = Vec::new();
                for (k, (pre, env, active, toggled)) in processes.iter().enumerate() {
                    if *toggled && c == 0.0 {
                        continue;
                    }
                    if self.holds(*pre, env)? != *active {
                        toggles.push(k);
                    }
                }
                if !toggles.is_empty() {
                    found = Some((c, toggles));
                    break;
                }
            }
        }
        self.state = start;
        self.cache.clear();
        Ok(found)
    }

    /// The state with every changing fluent at its value at `τ`.
    pub fn set_values_at(&mut self, traj: &Traj, start: &crate::state::State, tau: f64) {
        self.state = start.clone();
        for (f, p) in traj {
            self.state.set_value(*f, Some(p.value_at(tau)));
        }
        self.cache.clear();
    }

    /// A happening of processes and events between plan happenings, at time
    /// `t`: the processes in `toggles` start or stop, then events cascade.
    pub fn natural_happening(&mut self, t: f64, toggles: &[usize]) -> R<()> {
        self.enter_time_point(t);
        for &k in toggles {
            let on = self.plus.as_ref().is_some_and(|p| !p.active[k]);
            self.toggle_process(k, on, t);
        }
        self.cascade(t)
    }

    /// The text of a fired event (for reports).
    pub fn natural_text(&self, index: usize) -> String {
        self.plus
            .as_ref()
            .and_then(|p| p.events.get(index))
            .map(|g| format!("event {}", g.text))
            .unwrap_or_else(|| "an event".into())
    }
}
