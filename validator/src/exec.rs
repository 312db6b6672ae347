//! Plan execution: happening by happening, as VAL does.
//!
//! At each happening (time `t`, previous happening at `t'`):
//! 1. continuous change over `(t', t)` is applied to the numeric values, and the
//!    `over all` conditions of running actions are checked over that interval;
//! 2. every event's condition is checked in the state before the happening
//!    (at start / at end / instantaneous conditions, duration constraints);
//! 3. every event's effects are collected from that same state;
//! 4. events of one happening must not interfere (no moving targets);
//! 5. deletes, adds, then numeric updates are applied.

use crate::effects::{self, EffBuf};
use crate::error::ValidateError;
use crate::eval::{DerivedCache, Env, Eval, EvalError, Extra, Reads};
use crate::explain::{self, Culprit};
use crate::flow::{self, Flow, Owner, Traj};
use crate::happening::{self, Event, EventKind, Happening, Step, Timed};
use crate::process::Plus;
use crate::report::{Failure, FailureKind, TraceHappening};
use crate::split::{CondPart, DurSplit};
use crate::state::State;
use crate::text::{num, time};
use crate::world::{AtomId, FluentId, Schema, World};
use crate::Options;
use indexmap::IndexMap;
use pddl::ast::{AssignOp, Gd, InitKind, Typed};
use pddl::Symbol;
use rustc_hash::FxHashMap;
use std::rc::Rc;

/// Why execution stopped early.
pub enum Stop {
    Fail(Box<Failure>),
    Err(ValidateError),
}

impl From<ValidateError> for Stop {
    fn from(e: ValidateError) -> Stop {
        Stop::Err(e)
    }
}

pub type R<T> = Result<T, Stop>;

/// Most process and event happenings between two plan happenings before
/// the validator gives up (an event sequence with a finite limit point).
pub const MAX_NATURAL_HAPPENINGS: usize = 10_000;

/// Who last changed an atom or a fluent.
#[derive(Clone, Copy, Debug)]
pub struct Change {
    pub time: f64,
    pub event: Event,
    pub added: bool,
    pub old: Option<f64>,
}

/// A running durative action.
#[derive(Clone, Debug)]
pub struct Open {
    pub env: Env,
    /// `(fluent, signed rate per time unit)` of its continuous effects.
    pub rates: Vec<(FluentId, f64)>,
    /// Truth at the start of each conditional end effect's (at start) condition.
    pub start_conds: Vec<bool>,
}

/// The executor's state.
pub struct Exec<'a, 'o> {
    pub w: World<'a>,
    pub opts: &'o Options,
    pub steps: Vec<Step<'a>>,
    pub timed: Vec<(f64, Timed<'a>)>,
    /// Shared so a check can hold its action's parts while it evaluates
    /// (no copy of the parts per event).
    pub splits: FxHashMap<Symbol, Rc<DurSplit<'a>>>,
    pub state: State,
    pub cache: DerivedCache,
    pub extra: Extra,
    pub open: IndexMap<usize, Open>,
    pub atom_change: Vec<Option<Change>>,
    pub fluent_change: Vec<Option<Change>>,
    pub trace: Vec<TraceHappening>,
    pub haps: Vec<Happening>,
    /// Every event in time order; `haps[i].events` is a range of it.
    pub hap_events: Vec<Event>,
    /// Index of the happening being executed.
    pub current: usize,
    pub prev_time: f64,
    /// Preference violations counted during execution (precondition preferences).
    pub pref_violations: FxHashMap<Symbol, f64>,
    /// Atoms and fluents changed by the current happening (for incremental monitors).
    pub changed_atoms: Vec<AtomId>,
    pub changed_fluents: Vec<FluentId>,
    /// `(at 50 (not (open yard)))` for each timed element.
    pub timed_text: Vec<String>,
    /// PDDL+ processes and events, when the domain has any.
    pub plus: Option<Plus<'a>>,
    /// `(fluent, rate at the last happening, ground process)` of the active
    /// processes' continuous effects (for explanations).
    pub process_rates: Vec<(FluentId, f64, usize)>,
}

pub fn eval_stop(e: EvalError, time: Option<f64>, steps: Vec<usize>, during: &str) -> Stop {
    match e {
        EvalError::Undefined(f) => Stop::Fail(Box::new(Failure {
            kind: FailureKind::Undefined,
            time,
            steps,
            message: format!("attempt to access undefined expression {f} ({during})"),
            details: vec![format!(
                "{f} has no value: it is not set in :init and nothing assigned it before"
            )],
            advice: vec![format!(
                "give {f} a value in :init, or assign it before it is read"
            )],
        })),
        EvalError::DivZero(t) => Stop::Fail(Box::new(Failure {
            kind: FailureKind::DivisionByZero,
            time,
            steps,
            message: format!("division by zero ({during}): {t}"),
            details: vec![],
            advice: vec![],
        })),
        EvalError::Input(m) => Stop::Err(ValidateError::input(m)),
        EvalError::Unsupported(m) => Stop::Err(ValidateError::unsupported(m)),
    }
}

impl<'a, 'o> Exec<'a, 'o> {
    pub fn new(
        w: World<'a>,
        opts: &'o Options,
        steps: Vec<Step<'a>>,
        timed: Vec<(f64, Timed<'a>)>,
    ) -> R<Exec<'a, 'o>> {
        let mut splits = FxHashMap::default();
        for a in &w.domain.durative_actions {
            splits.insert(a.name.sym, Rc::new(DurSplit::new(a)?));
        }
        let events = happening::events(&steps, &timed);
        let (haps, hap_events) = happening::group(events, opts.tolerance);
        let state = State::with_capacity(w.atoms.expected_len(), w.fluents.expected_len());
        let mut ex = Exec {
            w,
            opts,
            steps,
            timed,
            splits,
            state,
            cache: DerivedCache::default(),
            extra: Extra {
                cmp_tol: opts.tolerance,
                ..Extra::default()
            },
            open: IndexMap::new(),
            atom_change: Vec::new(),
            fluent_change: Vec::new(),
            trace: Vec::new(),
            haps,
            hap_events,
            current: 0,
            prev_time: 0.0,
            pref_violations: FxHashMap::default(),
            changed_atoms: Vec::new(),
            changed_fluents: Vec::new(),
            timed_text: Vec::new(),
            plus: None,
            process_rates: Vec::new(),
        };
        ex.init()?;
        ex.plus = crate::process::ground(&mut ex.w)?;
        Ok(ex)
    }

    fn init(&mut self) -> R<()> {
        let problem = self.w.problem;
        let env = Env::default();
        for e in &problem.init {
            let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
            match &e.kind {
                InitKind::Atom(a) => {
                    let id = ev
                        .atom_id(a.pred.sym, &a.args, &env)
                        .map_err(|e| eval_stop(e, None, vec![], "in :init"))?;
                    self.state.set(id, true);
                }
                InitKind::NotAtom(a) => {
                    let id = ev
                        .atom_id(a.pred.sym, &a.args, &env)
                        .map_err(|e| eval_stop(e, None, vec![], "in :init"))?;
                    self.state.set(id, false);
                }
                InitKind::NumAssign(f, v) => {
                    let id = ev
                        .fluent_id(f, &env)
                        .map_err(|e| eval_stop(e, None, vec![], "in :init"))?;
                    self.state.set_value(id, Some(*v));
                }
                InitKind::ObjAssign(f, _) => {
                    return Err(ValidateError::unsupported(format!(
                        "object fluent ({} ...) in :init",
                        f.func
                    ))
                    .into())
                }
                InitKind::At(_, _) => {}
            }
        }
        Ok(())
    }

    /// Text of an event: `step 3 (fly uav a b) start`.
    pub fn event_text(&self, e: &Event) -> String {
        match e.kind {
            EventKind::Natural => self.natural_text(e.index),
            EventKind::Timed => match self.timed_text.get(e.index) {
                Some(t) => format!("the timed literal {t}"),
                None => "a timed literal".into(),
            },
            _ => {
                let s = self
                    .steps
                    .get(e.index)
                    .map(|s| s.info.action.as_str())
                    .unwrap_or("?");
                let n = e.index + 1;
                match e.kind {
                    EventKind::Start => format!("step {n} {s} start"),
                    EventKind::End => format!("step {n} {s} end"),
                    _ => format!("step {n} {s}"),
                }
            }
        }
    }

    pub fn step_env(&self, i: usize) -> Env {
        let Some(s) = self.steps.get(i) else {
            return Env::default();
        };
        Env {
            vars: s
                .schema
                .params()
                .iter()
                .map(|p| p.name.sym)
                .zip(s.args.iter().copied())
                .collect(),
            duration: s.duration,
            ct: None,
        }
    }

    fn split(&self, i: usize) -> Option<Rc<DurSplit<'a>>> {
        match self.steps.get(i)?.schema {
            Schema::Durative(a) => self.splits.get(&a.name.sym).cloned(),
            Schema::Instant(_) => None,
        }
    }

    /// Runs every happening, calling `after(self, index)` after each one.
    /// `Ok` means the plan executed (the goal is not checked here).
    pub fn run(&mut self, after: &mut dyn FnMut(&mut Self, usize) -> R<()>) -> R<()> {
        let mut bufs: Vec<EffBuf> = Vec::new();
        let mut reads: Vec<Reads> = Vec::new();
        let mut events: Vec<Event> = Vec::new();
        if self.plus.is_some() {
            self.plus_initial()?;
            self.refresh_rates(0.0)?;
        }
        for hi in 0..self.haps.len() {
            self.current = hi;
            self.changed_atoms.clear();
            self.changed_fluents.clear();
            let t = self.haps[hi].time;
            self.advance(t)?;
            events.clear();
            events.extend_from_slice(self.events_at(hi));
            let many = events.len() > 1;
            bufs.resize_with(events.len(), EffBuf::default);
            reads.resize_with(events.len(), Reads::default);
            for (k, e) in events.iter().enumerate() {
                reads[k] = Reads::default();
                bufs[k].clear();
                self.check_event(e, t, if many { Some(&mut reads[k]) } else { None })?;
            }
            for (k, e) in events.iter().enumerate() {
                let r = if many { Some(&mut reads[k]) } else { None };
                self.collect_event(e, t, &mut bufs[k], r)?;
            }
            if many {
                crate::mutex::check(
                    self,
                    &events,
                    &bufs[..events.len()],
                    &reads[..events.len()],
                    t,
                )?;
            }
            // `at start` conditions of conditional end effects are read in
            // the state before the start's happening, like its conditions.
            let mut start_memo = Vec::new();
            for e in &events {
                if e.kind == EventKind::Start {
                    let env = self.step_env(e.index);
                    start_memo.push(self.start_conds(e.index, &env, t)?);
                }
            }
            self.apply_happening(&events, &bufs[..events.len()], t)?;
            let mut start_memo = start_memo.into_iter();
            for e in &events {
                match e.kind {
                    EventKind::Start => {
                        let env = self.step_env(e.index);
                        let start_conds = start_memo.next().unwrap_or_default();
                        self.open.insert(
                            e.index,
                            Open {
                                env,
                                rates: Vec::new(),
                                start_conds,
                            },
                        );
                    }
                    EventKind::End => {
                        self.open.shift_remove(&e.index);
                    }
                    _ => {}
                }
            }
            self.cascade(t)?;
            self.refresh_rates(t)?;
            self.prev_time = t;
            after(self, hi)?;
        }
        Ok(())
    }

    /// Truth at start of the (at start) conditions of conditional end effects.
    fn start_conds(&mut self, i: usize, env: &Env, t: f64) -> R<Vec<bool>> {
        let Some(split) = self.split(i) else {
            return Ok(Vec::new());
        };
        let mut out = Vec::with_capacity(split.eff_end.len());
        for part in &split.eff_end {
            let mut ok = true;
            for &g in &part.cond_start {
                let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                if !ev
                    .gd(g, env)
                    .map_err(|e| eval_stop(e, Some(t), vec![i + 1], "conditional effect"))?
                {
                    ok = false;
                    break;
                }
            }
            out.push(ok);
        }
        Ok(out)
    }

    /// Every active continuous effect: of running durative steps and of
    /// active PDDL+ processes, with its fluent resolved.
    fn flows(&mut self, t: f64) -> R<Vec<Flow<'a>>> {
        let mut out: Vec<Flow<'a>> = Vec::new();
        let keys: Vec<usize> = self.open.keys().copied().collect();
        for i in keys {
            let Some(split) = self.split(i) else { continue };
            if split.cont.is_empty() {
                continue;
            }
            let env = self.open.get(&i).map(|o| o.env.clone()).unwrap_or_default();
            for c in &split.cont {
                let sign = match c.op {
                    AssignOp::Increase => 1.0,
                    AssignOp::Decrease => -1.0,
                    _ => {
                        return Err(ValidateError::unsupported(format!(
                            "continuous {} (only increase/decrease)",
                            c.op.keyword()
                        ))
                        .into())
                    }
                };
                let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                let mut e = env.clone();
                ev.for_each_binding(&c.vars, &mut e, &mut |ev, e| {
                    let fluent = ev.fluent_id(c.fluent, e)?;
                    out.push(Flow {
                        owner: Owner::Step(i),
                        fluent,
                        sign,
                        expr: c.expr,
                        env: e.clone(),
                    });
                    Ok(true)
                })
                .map_err(|e| eval_stop(e, Some(t), vec![i + 1], "continuous effect"))?;
            }
        }
        let procs: Vec<(usize, crate::process::Ground<'a>)> = match self.plus.as_ref() {
            Some(p) => p
                .processes
                .iter()
                .enumerate()
                .filter(|(k, _)| p.active[*k])
                .map(|(k, g)| (k, g.clone()))
                .collect(),
            None => Vec::new(),
        };
        for (k, g) in procs {
            if let Some(eff) = &g.action.effect {
                let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                let mut env = g.env.clone();
                process_flows(&mut ev, eff, &mut env, k, &mut out)
                    .map_err(|e| eval_stop(e, Some(t), vec![], &format!("process {}", g.text)))?;
            }
        }
        Ok(out)
    }

    /// The trajectories of the changing fluents from the current state.
    fn solve(&mut self, flows: &[Flow<'a>], t: f64) -> R<(Traj, Vec<crate::poly::Poly>)> {
        let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
        flow::trajectories(&mut ev, flows).map_err(|e| {
            let steps = flows
                .iter()
                .filter_map(|f| match f.owner {
                    Owner::Step(i) => Some(i + 1),
                    Owner::Process(_) => None,
                })
                .take(1)
                .collect();
            eval_stop(e, Some(t), steps, "continuous effect")
        })
    }

    /// Recomputes the continuous change after a happening (and refuses what
    /// is not polynomial there); keeps each running step's rates at the
    /// start of the interval for explanations.
    fn refresh_rates(&mut self, t: f64) -> R<()> {
        for o in self.open.values_mut() {
            o.rates.clear();
        }
        self.process_rates.clear();
        let flows = self.flows(t)?;
        if flows.is_empty() {
            return Ok(());
        }
        let (_, rates) = self.solve(&flows, t)?;
        for (f, r) in flows.iter().zip(rates) {
            match f.owner {
                Owner::Step(i) => {
                    if let Some(o) = self.open.get_mut(&i) {
                        o.rates.push((f.fluent, r.value_at(0.0)));
                    }
                }
                Owner::Process(k) => self.process_rates.push((f.fluent, r.value_at(0.0), k)),
            }
        }
        Ok(())
    }

    /// Continuous change and invariant checks over `(prev_time, t)`; with
    /// PDDL+, processes and events that trigger on the way.
    fn advance(&mut self, t: f64) -> R<()> {
        let mut natural = 0usize;
        loop {
            let dt = t - self.prev_time;
            let flows = if dt > 0.0 {
                self.flows(self.prev_time)?
            } else {
                Vec::new()
            };
            if flows.is_empty() {
                return self.check_invariants(t, false);
            }
            let (traj, _) = self.solve(&flows, self.prev_time)?;
            let trigger = self.plus_trigger(&traj, dt)?;
            let end = trigger.as_ref().map_or(dt, |(tau, _)| *tau);
            let t_end = if trigger.is_some() {
                self.prev_time + end
            } else {
                t
            };
            self.check_interval(&traj, end, t_end)?;
            let Some((_, toggles)) = trigger else {
                return Ok(());
            };
            // A happening of processes and events between plan happenings.
            natural += 1;
            if natural > MAX_NATURAL_HAPPENINGS {
                return Err(ValidateError::unsupported(format!(
                    "more than {MAX_NATURAL_HAPPENINGS} process and event happenings between {} and {} (Zeno behaviour: events closer and closer in time)",
                    time(self.prev_time),
                    time(t)
                ))
                .into());
            }
            self.prev_time = t_end;
            self.natural_happening(t_end, &toggles)?;
            self.refresh_rates(t_end)?;
        }
    }

    /// Invariants over `(0, end)` of the interval from `prev_time` (checked
    /// exactly: at every root of every invariant comparison's polynomial, at
    /// its extreme points, and between them), then the values at `end`.
    fn check_interval(&mut self, traj: &Traj, end: f64, t_end: f64) -> R<()> {
        let start = self.state.clone();
        if end > 0.0 {
            let polys = self.invariant_polys(traj)?;
            let pts = flow::critical_points(&polys, end);
            let mut samples: Vec<(f64, f64)> = Vec::with_capacity(2 * pts.len() + 1);
            let mut last = 0.0;
            for &x in pts.iter().chain(std::iter::once(&end)) {
                samples.push((0.5 * (last + x), last));
                if x < end {
                    samples.push((x, last));
                }
                last = x;
            }
            for (tau, since) in samples {
                self.set_values_at(traj, &start, tau);
                if let Err(e) = self.check_invariants(t_end, false) {
                    self.state = start;
                    self.cache.clear();
                    return Err(with_onset(e, self.prev_time + since, pts.is_empty()));
                }
            }
        }
        self.set_values_at(traj, &start, end);
        self.changed_fluents.extend(traj.keys().copied());
        self.check_invariants(t_end, true)
    }

    /// The polynomials of every comparison in the running steps' invariants.
    fn invariant_polys(&mut self, traj: &Traj) -> R<Vec<crate::poly::Poly>> {
        let mut polys = Vec::new();
        let keys: Vec<usize> = self.open.keys().copied().collect();
        for i in keys {
            let Some(split) = self.split(i) else { continue };
            let env = self.open.get(&i).map(|o| o.env.clone()).unwrap_or_default();
            let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
            for p in &split.over_all {
                let mut e = env.clone();
                ev.for_each_binding(&p.vars, &mut e, &mut |ev, e| {
                    flow::comparison_polys(ev, p.gd, e, traj, &mut polys)?;
                    Ok(true)
                })
                .map_err(|e| eval_stop(e, None, vec![i + 1], "checking an invariant"))?;
            }
        }
        Ok(polys)
    }

    fn check_invariants(&mut self, t: f64, relax: bool) -> R<()> {
        let keys: Vec<usize> = self.open.keys().copied().collect();
        for i in keys {
            let Some(split) = self.split(i) else { continue };
            if split.over_all.is_empty() {
                continue;
            }
            let env = self.open.get(&i).map(|o| o.env.clone()).unwrap_or_default();
            self.extra.relax_strict = relax;
            let r = self.check_parts(&split.over_all, &env, t, i, FailureKind::Invariant);
            self.extra.relax_strict = false;
            r?;
        }
        Ok(())
    }

    /// Checks condition parts; a false one becomes a failure with an explanation.
    fn check_parts(
        &mut self,
        parts: &[CondPart<'a>],
        env: &Env,
        t: f64,
        step: usize,
        kind: FailureKind,
    ) -> R<()> {
        for p in parts {
            let mut failing: Option<Env> = None;
            {
                let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                let mut e = env.clone();
                ev.for_each_binding(&p.vars, &mut e, &mut |ev, e| {
                    if !ev.gd(p.gd, e)? {
                        failing = Some(e.clone());
                        return Ok(false);
                    }
                    Ok(true)
                })
                .map_err(|e| eval_stop(e, Some(t), vec![step + 1], "checking a condition"))?;
            }
            if let Some(e) = failing {
                return Err(self.condition_failure(p.gd, &e, t, step, kind));
            }
        }
        Ok(())
    }

    fn check_gd(
        &mut self,
        g: &Gd,
        env: &Env,
        t: f64,
        step: usize,
        reads: Option<&mut Reads>,
    ) -> R<()> {
        let ok = {
            let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
            if let Some(r) = reads {
                ev = ev.with_mutex_reads(r);
            }
            ev.gd(g, env)
                .map_err(|e| eval_stop(e, Some(t), vec![step + 1], "checking a condition"))?
        };
        if ok {
            Ok(())
        } else {
            Err(self.condition_failure(g, env, t, step, FailureKind::Precondition))
        }
    }

    /// Checks one event's conditions in the current state.
    fn check_event(&mut self, e: &Event, t: f64, mut reads: Option<&mut Reads>) -> R<()> {
        let i = e.index;
        match e.kind {
            EventKind::Timed | EventKind::Natural => Ok(()),
            EventKind::Instant => {
                let env = self.step_env(i);
                let Some(step) = self.steps.get(i) else {
                    return Ok(());
                };
                if let Schema::Instant(a) = step.schema {
                    if let Some(pre) = &a.precondition {
                        self.count_prefs(pre, &env, t, i)?;
                        self.check_gd(pre, &env, t, i, reads)?;
                    }
                }
                Ok(())
            }
            EventKind::Start | EventKind::End => {
                let env = self.step_env(i);
                let Some(split) = self.split(i) else {
                    return Ok(());
                };
                let (parts, durs) = if e.kind == EventKind::Start {
                    (&split.start, &split.dur_start)
                } else {
                    (&split.end, &split.dur_end)
                };
                let end_effect_conds: Vec<(Vec<Typed>, &'a Gd)> = split
                    .eff_end
                    .iter()
                    .flat_map(|p| p.cond_start.iter().map(|g| (p.vars.clone(), *g)))
                    .collect();
                let prefs: Vec<_> = split
                    .prefs
                    .iter()
                    .filter(|p| match p.when {
                        Some(pddl::ast::TimeSpec::Start) => e.kind == EventKind::Start,
                        Some(pddl::ast::TimeSpec::End) => e.kind == EventKind::End,
                        None => false,
                    })
                    .cloned()
                    .collect();
                for p in prefs {
                    self.count_pref_part(p.name.map(|n| n.sym), &p.part, &env, t, i)?;
                }
                crate::duration::check(
                    self,
                    durs,
                    &env,
                    t,
                    i,
                    e.kind == EventKind::Start,
                    reads.as_deref_mut(),
                )?;
                // VAL marks the `at start` conditions of conditional end
                // effects as read by the start, whether they hold or not.
                if e.kind == EventKind::Start {
                    if let Some(r) = reads.as_deref_mut() {
                        let mut ev =
                            Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                        let mut seen = Default::default();
                        for (vars, g) in end_effect_conds {
                            let mut e2 = env.clone();
                            ev.for_each_binding(&vars, &mut e2, &mut |ev, e| {
                                ev.mentions(g, e, r, &mut seen)?;
                                Ok(true)
                            })
                            .map_err(|err| {
                                eval_stop(err, Some(t), vec![i + 1], "conditional effect")
                            })?;
                        }
                    }
                }
                // Every part is evaluated before a false one is reported, so an
                // undefined value in a later part is an error (as in VAL).
                let mut first_false: Option<(&'a Gd, Env)> = None;
                for p in parts {
                    let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                    if let Some(r) = reads.as_deref_mut() {
                        ev = ev.with_mutex_reads(r);
                    }
                    let mut e2 = env.clone();
                    let gd = p.gd;
                    let mut bad: Option<Env> = None;
                    ev.for_each_binding(&p.vars, &mut e2, &mut |ev, e| {
                        if !ev.gd(gd, e)? && bad.is_none() {
                            bad = Some(e.clone());
                        }
                        Ok(true)
                    })
                    .map_err(|err| eval_stop(err, Some(t), vec![i + 1], "checking a condition"))?;
                    if let (Some(b), None) = (bad, &first_false) {
                        first_false = Some((gd, b));
                    }
                }
                match first_false {
                    Some((g, b)) => {
                        Err(self.condition_failure(g, &b, t, i, FailureKind::Precondition))
                    }
                    None => Ok(()),
                }
            }
        }
    }

    /// Counts violated preferences inside an instantaneous precondition.
    fn count_prefs(&mut self, g: &Gd, env: &Env, t: f64, i: usize) -> R<()> {
        crate::prefs::count_in_gd(self, g, env, t, i)
    }

    fn count_pref_part(
        &mut self,
        name: Option<Symbol>,
        p: &CondPart<'a>,
        env: &Env,
        t: f64,
        i: usize,
    ) -> R<()> {
        crate::prefs::count_part(self, name, p, env, t, i)
    }

    /// Collects one event's effects from the current state.
    fn collect_event(
        &mut self,
        e: &Event,
        t: f64,
        out: &mut EffBuf,
        reads: Option<&mut Reads>,
    ) -> R<()> {
        let i = e.index;
        let mut dummy = Reads::default();
        let reads = reads.unwrap_or(&mut dummy);
        match e.kind {
            EventKind::Natural => Ok(()),
            EventKind::Timed => {
                let Some((_, timed)) = self.timed.get(i) else {
                    return Ok(());
                };
                let timed = timed.clone();
                let env = Env::default();
                let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
                let r = match timed {
                    Timed::Add(a) => ev
                        .atom_id(a.pred.sym, &a.args, &env)
                        .map(|id| out.adds.push(id)),
                    Timed::Del(a) => ev
                        .atom_id(a.pred.sym, &a.args, &env)
                        .map(|id| out.dels.push(id)),
                    Timed::Num(f, v) => ev.fluent_id(f, &env).map(|fluent| {
                        out.nums.push(effects::NumUpdate {
                            fluent,
                            op: AssignOp::Assign,
                            value: v,
                        })
                    }),
                };
                r.map_err(|e| eval_stop(e, Some(t), vec![], "timed initial literal"))
            }
            EventKind::Instant => {
                let mut env = self.step_env(i);
                let Some(Schema::Instant(a)) = self.steps.get(i).map(|s| s.schema) else {
                    return Ok(());
                };
                if let Some(eff) = &a.effect {
                    let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra)
                        .with_mutex_reads(&mut *reads);
                    effects::collect(&mut ev, eff, &mut env, out)
                        .map_err(|e| eval_stop(e, Some(t), vec![i + 1], "computing effects"))?;
                }
                Ok(())
            }
            EventKind::Start | EventKind::End => {
                let start = e.kind == EventKind::Start;
                let Some(split) = self.split(i) else {
                    return Ok(());
                };
                let parts = if start {
                    &split.eff_start
                } else {
                    &split.eff_end
                };
                let mut env = if start {
                    self.step_env(i)
                } else {
                    self.open
                        .get(&i)
                        .map(|o| o.env.clone())
                        .unwrap_or_else(|| self.step_env(i))
                };
                let memo = self
                    .open
                    .get(&i)
                    .map(|o| o.start_conds.clone())
                    .unwrap_or_default();
                for (k, p) in parts.iter().enumerate() {
                    // The condition's reads count only when the whole
                    // condition holds (VAL marks a conditional effect's
                    // condition only when the effect fires).
                    let mut cond_reads = Reads::default();
                    let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra)
                        .with_mutex_reads(&mut cond_reads);
                    let mut ok = if start {
                        let mut ok = true;
                        for g in &p.cond_start {
                            if !ev.gd(g, &env).map_err(|e| {
                                eval_stop(e, Some(t), vec![i + 1], "conditional effect")
                            })? {
                                ok = false;
                            }
                        }
                        ok
                    } else {
                        p.cond_start.is_empty() || memo.get(k).copied().unwrap_or(false)
                    };
                    if ok && !start {
                        for g in &p.cond_end {
                            if !ev.gd(g, &env).map_err(|e| {
                                eval_stop(e, Some(t), vec![i + 1], "conditional effect")
                            })? {
                                ok = false;
                            }
                        }
                    }
                    if !ok {
                        continue;
                    }
                    reads.atoms.extend(cond_reads.atoms);
                    reads.fluents.extend(cond_reads.fluents);
                    let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra)
                        .with_mutex_reads(&mut *reads);
                    let eff = p.eff;
                    let vars = p.vars.clone();
                    ev.for_each_binding(&vars, &mut env, &mut |ev, env| {
                        effects::collect(ev, eff, env, out)?;
                        Ok(true)
                    })
                    .map_err(|e| eval_stop(e, Some(t), vec![i + 1], "computing effects"))?;
                }
                Ok(())
            }
        }
    }

    /// Applies the collected effects of a happening.
    pub(crate) fn apply_happening(&mut self, events: &[Event], bufs: &[EffBuf], t: f64) -> R<()> {
        let mut changes: Vec<String> = Vec::new();
        let verbose = self.opts.verbose_trace;
        for (e, b) in events.iter().zip(bufs) {
            for &d in &b.dels {
                if verbose && self.state.has(d) {
                    changes.push(format!("- {}", self.w.atom_text(d)));
                }
                self.record_atom(d, t, *e, false);
            }
        }
        let refs: Vec<&EffBuf> = bufs.iter().collect();
        effects::apply_props(&mut self.state, &refs);
        for (e, b) in events.iter().zip(bufs) {
            for &a in &b.adds {
                if verbose {
                    changes.push(format!("+ {}", self.w.atom_text(a)));
                }
                self.record_atom(a, t, *e, true);
            }
        }
        for (e, b) in events.iter().zip(bufs) {
            for u in &b.nums {
                let old = self.state.value(u.fluent);
                let new = effects::updated(old, u);
                self.state.set_value(u.fluent, Some(new));
                self.changed_fluents.push(u.fluent);
                if verbose || e.kind == EventKind::Timed {
                    let f = self.w.fluent_text(u.fluent);
                    let line = match (u.op, e.kind) {
                        (AssignOp::Assign, EventKind::Timed) => {
                            format!(
                                "Updating {f} ({}) by {} assignment",
                                old.map(num).unwrap_or_else(|| "undefined".into()),
                                num(u.value)
                            )
                        }
                        _ => format!(
                            "{f} := {} (was {})",
                            num(new),
                            old.map(num).unwrap_or_else(|| "undefined".into())
                        ),
                    };
                    if verbose {
                        changes.push(line);
                    }
                }
                let i = u.fluent.0 as usize;
                if self.fluent_change.len() <= i {
                    self.fluent_change.resize(i + 1, None);
                }
                self.fluent_change[i] = Some(Change {
                    time: t,
                    event: *e,
                    added: true,
                    old,
                });
            }
        }
        self.cache.clear();
        if verbose {
            let events_text = events.iter().map(|e| self.event_text(e)).collect();
            self.trace.push(TraceHappening {
                time: t,
                events: events_text,
                changes,
            });
        }
        Ok(())
    }

    fn record_atom(&mut self, a: AtomId, t: f64, e: Event, added: bool) {
        self.changed_atoms.push(a);
        let i = a.0 as usize;
        if self.atom_change.len() <= i {
            self.atom_change.resize(i + 1, None);
        }
        self.atom_change[i] = Some(Change {
            time: t,
            event: e,
            added,
            old: None,
        });
    }

    /// Builds the failure for a false condition, with culprits and advice.
    pub fn condition_failure(
        &mut self,
        g: &Gd,
        env: &Env,
        t: f64,
        step: usize,
        kind: FailureKind,
    ) -> Stop {
        let mut cs = Vec::new();
        {
            let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
            if let Err(e) = explain::culprits(&mut ev, g, env, true, &mut cs) {
                return eval_stop(e, Some(t), vec![step + 1], "explaining a failure");
            }
        }
        let text = crate::fmt::gd(&self.w, g, env);
        let action = self
            .steps
            .get(step)
            .map(|s| s.info.action.clone())
            .unwrap_or_default();
        let n = step + 1;
        let message = match kind {
            FailureKind::Invariant => {
                format!(
                    "invariant of step {n} {action} broken between {} and {}: {text}",
                    time(self.prev_time),
                    time(t)
                )
            }
            _ => {
                let which = self.current_event_kind(step);
                format!("unsatisfied precondition of step {n} {action}{which}: {text}")
            }
        };
        let (details, advice) = crate::advice::for_culprits(self, &cs, t, step, kind);
        Stop::Fail(Box::new(Failure {
            kind,
            time: Some(t),
            steps: vec![n],
            message,
            details,
            advice,
        }))
    }

    /// The events of happening `hi` (none past the last).
    pub fn events_at(&self, hi: usize) -> &[Event] {
        self.haps
            .get(hi)
            .and_then(|h| self.hap_events.get(h.events.clone()))
            .unwrap_or(&[])
    }

    fn current_event_kind(&self, step: usize) -> &'static str {
        for e in self.events_at(self.current) {
            if e.index == step {
                return match e.kind {
                    EventKind::Start => " (at start)",
                    EventKind::End => " (at end)",
                    _ => "",
                };
            }
        }
        ""
    }

    /// Text of what last changed an atom.
    pub fn atom_history(&self, a: AtomId) -> String {
        match self.atom_change.get(a.0 as usize).copied().flatten() {
            Some(c) if c.event.kind == EventKind::Timed => format!(
                "{} by {}",
                if c.added { "added" } else { "deleted" },
                self.event_text(&c.event)
            ),
            Some(c) => format!(
                "{} by {} at {}",
                if c.added { "added" } else { "deleted" },
                self.event_text(&c.event),
                time(c.time)
            ),
            None => {
                if self.state.has(a) {
                    "true since the initial state".into()
                } else {
                    "false since the initial state (nothing added it before)".into()
                }
            }
        }
    }

    /// Text of what last changed a fluent.
    pub fn fluent_history(&self, f: FluentId) -> String {
        for (i, o) in &self.open {
            if let Some((_, r)) = o.rates.iter().find(|(g, _)| *g == f) {
                let s = self
                    .steps
                    .get(*i)
                    .map(|s| s.info.action.as_str())
                    .unwrap_or("?");
                return format!(
                    "changing continuously at rate {} per time unit by step {} {s}",
                    num(*r),
                    i + 1
                );
            }
        }
        if let Some((_, r, k)) = self.process_rates.iter().find(|(g, _, _)| *g == f) {
            let name = self
                .plus
                .as_ref()
                .and_then(|p| p.processes.get(*k))
                .map(|g| g.text.clone())
                .unwrap_or_default();
            return format!(
                "changing continuously under process {name} (rate {} per time unit at the last happening)",
                num(*r)
            );
        }
        match self.fluent_change.get(f.0 as usize).copied().flatten() {
            Some(c) => format!(
                "last changed by {} at {} (was {})",
                self.event_text(&c.event),
                time(c.time),
                c.old.map(num).unwrap_or_else(|| "undefined".into())
            ),
            None => "initial value".into(),
        }
    }

    /// Culprit lines for a goal failure.
    pub fn goal_culprits(&mut self, g: &Gd) -> R<Vec<Culprit>> {
        let mut cs = Vec::new();
        let mut ev = Eval::new(&mut self.w, &self.state, &mut self.cache, &self.extra);
        explain::culprits(&mut ev, g, &Env::default(), true, &mut cs)
            .map_err(|e| eval_stop(e, None, vec![], "checking the goal"))?;
        Ok(cs)
    }
}

/// Adds when an invariant failure found inside an interval starts.
fn with_onset(e: Stop, from: f64, linear_only: bool) -> Stop {
    match e {
        Stop::Fail(mut f) if f.kind == FailureKind::Invariant => {
            if !linear_only {
                f.details.insert(
                    0,
                    format!(
                        "the condition first fails just after {} (found exactly on the trajectories of the continuously changing values)",
                        time(from)
                    ),
                );
            }
            Stop::Fail(f)
        }
        other => other,
    }
}

/// The continuous effects of an active process, under its bindings.
fn process_flows<'a>(
    ev: &mut Eval<'_, 'a>,
    e: &'a pddl::ast::Effect,
    env: &mut Env,
    k: usize,
    out: &mut Vec<Flow<'a>>,
) -> Result<(), EvalError> {
    use pddl::ast::EffectKind;
    match &e.kind {
        EffectKind::And(es) => {
            for x in es {
                process_flows(ev, x, env, k, out)?;
            }
            Ok(())
        }
        EffectKind::Forall(vars, body) => {
            ev.for_each_binding(vars, env, &mut |ev, env| {
                process_flows(ev, body, env, k, out)?;
                Ok(true)
            })?;
            Ok(())
        }
        EffectKind::Assign(op @ (AssignOp::Increase | AssignOp::Decrease), f, rhs) => {
            let fluent = ev.fluent_id(f, env)?;
            out.push(Flow {
                owner: Owner::Process(k),
                fluent,
                sign: if *op == AssignOp::Increase { 1.0 } else { -1.0 },
                expr: rhs,
                env: env.clone(),
            });
            Ok(())
        }
        EffectKind::When(_, _) => Err(EvalError::Unsupported(
            "conditional effects (when) in a PDDL+ process".into(),
        )),
        _ => Err(EvalError::Unsupported(
            "a PDDL+ process effect other than continuous increase/decrease".into(),
        )),
    }
}

/// 1-based step numbers of plan events.
pub fn step_numbers(events: &[Event]) -> Vec<usize> {
    events
        .iter()
        .filter(|e| e.kind != EventKind::Timed)
        .map(|e| e.index + 1)
        .collect()
}
