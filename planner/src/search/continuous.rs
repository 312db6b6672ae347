//! Continuous change and LP-chosen durations in the search (OPTIC's
//! temporal-numeric LP, per state).
//!
//! [`ContinuousModel`] says, per task, which numeric variables are *tracked*:
//! changed continuously (`(increase (v) (* #t rate))`), or read or written
//! together with such a variable, or written from a `?duration` the LP
//! chooses. The value of a tracked variable is a linear [`Form`] over the
//! times of STN nodes, not a number.
//!
//! Every step that touches a tracked variable (or starts or ends an action
//! with continuous effects or an LP-chosen duration) is a *chain step*: chain
//! steps are totally ordered (each ε after the previous one), so between two
//! consecutive ones every rate is constant and every tracked value changes
//! linearly. At each chain step, with `t` its time and `t'` the previous
//! chain step's:
//! - the value before it is `v(t') + rate * (t - t')` for every variable;
//! - its own numeric conditions on tracked variables, and the `over all`
//!   conditions of every action open before it, become rows on the values
//!   before it (the right end of the interval);
//! - its effects give the values after it; rates are recomputed from the
//!   open actions; the invariants of every action open after it become rows
//!   on the values after it (the left end of the next interval).
//!
//! Linear change makes the two ends of each interval enough. Rows without a
//! time are checked at once; the others go to the LP (with the STN's
//! constraints), solved whenever the state has any, snapped to the tick grid
//! and checked exactly ([`crate::schedule::lp`]): a state whose LP fails is
//! dropped. Rates that read continuously changing variables, `?duration`
//! or products of fluents (non-linear change) are solved exactly at pinned
//! times instead ([`nonlinear`]).

use super::eval::View;
use super::state::{OpenAction, State, NO_MAX};
use crate::schedule::lp::fits_without_lp;
use crate::schedule::{
    scheduler_for, to_units, Form, LpFailure, Objective, Row, RowOp, Ticks, EPSILON,
};
use crate::task::{
    ActionId, AssignOp, Condition, Effects, Formula, LinExpr, NumCond, NumEffect, Task, VarId,
};
use std::rc::Rc;

mod late_start;
mod nonlinear;

/// Per task: tracked variables, rates and LP-chosen durations.
#[derive(Clone, Debug)]
pub struct ContinuousModel {
    /// Per variable: its slot in [`ContState::forms`] when tracked.
    slot: Vec<Option<u32>>,
    tracked: Vec<VarId>,
    /// Per action: its continuous effects (variable, rate).
    rates: Vec<Vec<(VarId, LinExpr)>>,
    /// Per action: the LP chooses its duration (an end node is reserved at start).
    lp_duration: Vec<bool>,
    /// Non-linear change: happening times are pinned and change is solved
    /// exactly as polynomials ([`nonlinear`]); `None` for linear change.
    exact: Option<nonlinear::Exact>,
    /// Linear change with an action that has continuous effects and an
    /// LP-chosen duration: the search's schedules make such actions long
    /// ([`ContinuousModel::stretch_mark`]).
    stretches: bool,
}

/// Per state: the tracked values and the LP rows so far.
#[derive(Clone, Debug)]
pub struct ContState {
    /// Per tracked variable: its value after the last chain step (`None`: undefined).
    pub forms: Vec<Option<Form>>,
    /// Per tracked variable: its current rate of change.
    pub rates: Vec<f64>,
    /// The last chain step's STN node (0, the origin, before any).
    pub last_chain: u32,
    rows: Option<Rc<RowChunk>>,
    /// Number of rows (all read some time).
    pub row_count: usize,
    /// The schedule of the last LP solved for this state (ticks per STN node).
    pub schedule: Option<Rc<Vec<Ticks>>>,
    /// The values the relaxation reads: the state's on a 1e-9 grid (`None`
    /// when that changes nothing), so float error in the forms (979.999...
    /// for 980) cannot make a relaxed condition fail that holds exactly.
    pub relaxed_values: Option<Rc<Vec<Option<f64>>>>,
    /// Per open action with continuous effects (by start node): the time it
    /// has left at the last chain step, which the relaxation reads as its
    /// `?duration` (its change so far is in the values already; see
    /// [`crate::heuristic::continuous::add_invariant_shifts`]).
    pub remaining: Rc<Vec<(u32, f64)>>,
    /// (start, end) STN nodes of the ended actions with continuous effects
    /// and LP-chosen durations, which the search's schedules make long
    /// ([`ContinuousModel::stretch_mark`]).
    stretched: Rc<Vec<(u32, u32)>>,
}

#[derive(Debug)]
struct RowChunk {
    parent: Option<Rc<RowChunk>>,
    rows: Vec<Row>,
}

impl ContState {
    /// Every row, most recent first.
    pub fn rows(&self) -> Vec<&Row> {
        let mut out = Vec::with_capacity(self.row_count);
        let mut chunk = self.rows.as_deref();
        while let Some(c) = chunk {
            out.extend(c.rows.iter().rev());
            chunk = c.parent.as_deref();
        }
        out
    }

    fn push_rows(&mut self, rows: Vec<Row>) {
        if rows.is_empty() {
            return;
        }
        self.row_count += rows.len();
        self.rows = Some(Rc::new(RowChunk {
            parent: self.rows.take(),
            rows,
        }));
    }
}

/// What a chain step is.
pub enum StepInfo<'a> {
    Instant(ActionId),
    Start(ActionId),
    End(ActionId, &'a OpenAction),
    Event(&'a Effects),
}

/// Why the task cannot be planned with continuous change.
pub type Refusal = &'static str;

impl ContinuousModel {
    /// The model of `task`; `None` when it has neither continuous effects nor
    /// durations the LP must choose (the STN alone schedules it).
    pub fn new(task: &Task) -> Result<Option<ContinuousModel>, Refusal> {
        let n = task.vars.len();
        let mut tracked = vec![false; n];
        let mut rates = vec![Vec::new(); task.actions.len()];
        let mut lp_duration = vec![false; task.actions.len()];
        let mut continuous_vars = vec![false; n];
        for (i, a) in task.actions.iter().enumerate() {
            for c in &a.continuous {
                if let Some(t) = tracked.get_mut(c.var.index()) {
                    *t = true;
                    continuous_vars[c.var.index()] = true;
                }
                rates[i].push((c.var, c.rate.clone()));
            }
            // A duration that effects read, or over which a rate acts, is the
            // LP's to choose (within its bounds). The cheap tests first: a
            // pinned duration needs no walk of the action's formulas
            // (kilobytes each on compiled PDDL3 tasks).
            lp_duration[i] =
                a.durative && !point_duration(a) && (!a.continuous.is_empty() || reads_duration(a));
        }
        let any_continuous = continuous_vars.iter().any(|&c| c);
        if !any_continuous && !lp_duration.iter().any(|&d| d) {
            return Ok(None);
        }
        // Non-linear change (a rate reading a changing variable, ?duration
        // or a product of fluents) is solved exactly at pinned times.
        let exact = if nonlinear::is_nonlinear(task, &continuous_vars) {
            Some(nonlinear::check(task, &continuous_vars)?)
        } else {
            None
        };
        // The closure: whatever is read or written together with a tracked
        // variable (or an LP-chosen duration) is tracked.
        loop {
            let mut changed = false;
            for (i, a) in task.actions.iter().enumerate() {
                let lp = lp_duration[i];
                for c in [&a.start_cond, &a.inv, &a.end_cond] {
                    for nc in &c.num {
                        if reads(&nc.expr, &tracked) || (lp && nc.expr.duration != 0.0) {
                            changed |= mark(&mut nc.expr.terms.iter().map(|t| t.0), &mut tracked);
                        }
                    }
                }
                for e in [&a.start_eff, &a.end_eff] {
                    for ne in &e.num {
                        if tracked[ne.var.index()]
                            || reads(&ne.expr, &tracked)
                            || (lp && ne.expr.duration != 0.0)
                        {
                            changed |= mark(
                                &mut std::iter::once(ne.var)
                                    .chain(ne.expr.terms.iter().map(|t| t.0)),
                                &mut tracked,
                            );
                        }
                    }
                }
                if a.durative
                    && a.duration
                        .min
                        .iter()
                        .chain(&a.duration.max)
                        .any(|e| reads(e, &tracked))
                    && !lp_duration[i]
                {
                    lp_duration[i] = true;
                    changed = true;
                }
                for (_, rate) in &rates[i] {
                    changed |= mark(&mut rate.terms.iter().map(|t| t.0), &mut tracked);
                }
            }
            for nc in &task.goal.num {
                if reads(&nc.expr, &tracked) {
                    changed |= mark(&mut nc.expr.terms.iter().map(|t| t.0), &mut tracked);
                }
            }
            for ev in &task.timeline {
                for ne in &ev.effects.num {
                    if tracked[ne.var.index()] || reads(&ne.expr, &tracked) {
                        changed |= mark(
                            &mut std::iter::once(ne.var).chain(ne.expr.terms.iter().map(|t| t.0)),
                            &mut tracked,
                        );
                    }
                }
            }
            if !changed {
                break;
            }
        }
        let complex_touch = |c: &Condition| c.complex.iter().any(|f| formula_reads(f, &tracked));
        let conditional_touch = |e: &Effects| {
            e.conditional.iter().any(|c| {
                c.cond.num.iter().any(|n| reads(&n.expr, &tracked))
                    || complex_touch(&c.cond)
                    || c.num
                        .iter()
                        .any(|n| tracked[n.var.index()] || reads(&n.expr, &tracked))
            })
        };
        for a in &task.actions {
            if [&a.start_cond, &a.inv, &a.end_cond]
                .into_iter()
                .any(complex_touch)
                || complex_touch(&task.goal)
                || conditional_touch(&a.start_eff)
                || conditional_touch(&a.end_eff)
            {
                return Err("disjunctive conditions or conditional effects on continuously changing variables");
            }
            for e in [&a.start_eff, &a.end_eff] {
                for ne in &e.num {
                    let scaled = matches!(ne.op, AssignOp::ScaleUp | AssignOp::ScaleDown);
                    if scaled && tracked[ne.var.index()] && !ne.expr.is_constant() {
                        return Err(
                            "scaling a continuously changing variable by a non-constant factor",
                        );
                    }
                }
            }
        }
        if task
            .timeline
            .iter()
            .any(|ev| conditional_touch(&ev.effects))
        {
            return Err("conditional timed effects on continuously changing variables");
        }
        let mut slot = vec![None; n];
        let mut list = Vec::new();
        for (i, &t) in tracked.iter().enumerate() {
            if t {
                slot[i] = Some(list.len() as u32);
                list.push(VarId(i as u32));
            }
        }
        if exact.is_some() {
            // Durations are fixed by the pinned times, never by the LP.
            lp_duration.iter_mut().for_each(|d| *d = false);
        }
        let stretches = exact.is_none()
            && (0..task.actions.len()).any(|i| lp_duration[i] && !rates[i].is_empty());
        Ok(Some(ContinuousModel {
            slot,
            tracked: list,
            rates,
            lp_duration,
            exact,
            stretches,
        }))
    }

    /// True when `action`'s duration is chosen by the LP.
    pub fn lp_duration(&self, action: ActionId) -> bool {
        self.lp_duration
            .get(action.index())
            .copied()
            .unwrap_or(false)
    }

    /// True when `action` has continuous effects.
    pub fn has_rates(&self, action: ActionId) -> bool {
        self.rates
            .get(action.index())
            .is_some_and(|r| !r.is_empty())
    }

    /// True when `v` is tracked.
    pub fn is_tracked(&self, v: VarId) -> bool {
        self.slot.get(v.index()).is_some_and(|s| s.is_some())
    }

    /// True when `e` reads a tracked variable.
    pub fn expr_is_symbolic(&self, e: &LinExpr, lp_duration: bool) -> bool {
        (lp_duration && e.duration != 0.0) || e.terms.iter().any(|&(v, _)| self.is_tracked(v))
    }

    /// `cond` in `view`, leaving out the numeric conditions that are rows.
    pub fn discrete_holds(&self, view: &View<'_>, cond: &Condition, lp_duration: bool) -> bool {
        cond.pos.iter().all(|&p| view.facts.contains(p))
            && cond.neg.iter().all(|&p| !view.facts.contains(p))
            && cond
                .num
                .iter()
                .all(|n| self.expr_is_symbolic(&n.expr, lp_duration) || view.num(n))
            && cond.complex.iter().all(|f| view.formula(f))
    }

    /// The initial per-state data.
    pub fn initial(&self, values: &[Option<f64>]) -> ContState {
        ContState {
            forms: self
                .tracked
                .iter()
                .map(|v| values.get(v.index()).copied().flatten().map(Form::constant))
                .collect(),
            rates: vec![0.0; self.tracked.len()],
            last_chain: 0,
            rows: None,
            row_count: 0,
            schedule: None,
            relaxed_values: None,
            remaining: Rc::new(Vec::new()),
            stretched: Rc::new(Vec::new()),
        }
    }

    /// True when `conds` / `effects` / the step itself touch tracked variables.
    pub fn is_chain(&self, task: &Task, step: &StepInfo<'_>) -> bool {
        let touches_effects = |e: &Effects| {
            e.num
                .iter()
                .any(|n| self.is_tracked(n.var) || self.expr_is_symbolic(&n.expr, false))
        };
        let touches_cond =
            |c: &Condition, lp: bool| c.num.iter().any(|n| self.expr_is_symbolic(&n.expr, lp));
        match *step {
            StepInfo::Event(e) => touches_effects(e),
            StepInfo::Instant(a) | StepInfo::Start(a) | StepInfo::End(a, _) => {
                let Some(act) = task.actions.get(a.index()) else {
                    return false;
                };
                let lp = self.lp_duration(a);
                if self.has_rates(a) || lp {
                    return true;
                }
                let end = matches!(step, StepInfo::End(..));
                let (cond, eff) = if end {
                    (&act.end_cond, &act.end_eff)
                } else {
                    (&act.start_cond, &act.start_eff)
                };
                touches_cond(cond, lp)
                    || touches_effects(eff)
                    || (act.durative && touches_cond(&act.inv, lp))
            }
        }
    }

    /// `?duration` of an open action, as a form.
    fn duration_form(&self, o: &OpenAction) -> Form {
        match o.end_node {
            Some(end) if self.lp_duration(o.action) => {
                let mut f = Form::time(end);
                f.add_scaled(&Form::time(o.start_node), -1.0);
                f
            }
            _ => Form::constant(o.value),
        }
    }

    /// `e` as a form, tracked variables read from `forms`, others from `values`.
    fn expr_form(
        &self,
        e: &LinExpr,
        forms: &[Option<Form>],
        values: &[Option<f64>],
        duration: &Form,
    ) -> Option<Form> {
        let mut f = Form::constant(e.constant);
        if e.duration != 0.0 {
            f.add_scaled(duration, e.duration);
        }
        for &(v, c) in &e.terms {
            match self.slot.get(v.index()).copied().flatten() {
                Some(s) => f.add_scaled(forms.get(s as usize)?.as_ref()?, c),
                None => f.constant += c * values.get(v.index()).copied().flatten()?,
            }
        }
        Some(f)
    }

    /// Rows for the numeric conditions of `cond` that read tracked values.
    fn cond_rows(
        &self,
        cond: &Condition,
        lp: bool,
        forms: &[Option<Form>],
        values: &[Option<f64>],
        duration: &Form,
        out: &mut Vec<Row>,
    ) -> Option<()> {
        for n in &cond.num {
            if self.expr_is_symbolic(&n.expr, lp) {
                out.push(self.row(n, forms, values, duration)?);
            }
        }
        Some(())
    }

    fn row(
        &self,
        n: &NumCond,
        forms: &[Option<Form>],
        values: &[Option<f64>],
        duration: &Form,
    ) -> Option<Row> {
        Some(Row {
            form: self.expr_form(&n.expr, forms, values, duration)?,
            op: RowOp::from_comp(n.op),
        })
    }

    /// Rows for the invariants of every action in `open`.
    fn invariant_rows(
        &self,
        task: &Task,
        open: &[OpenAction],
        forms: &[Option<Form>],
        values: &[Option<f64>],
        out: &mut Vec<Row>,
    ) -> Option<()> {
        for o in open {
            let a = task.actions.get(o.action.index())?;
            let lp = self.lp_duration(o.action);
            let d = self.duration_form(o);
            self.cond_rows(&a.inv, lp, forms, values, &d, out)?;
        }
        Some(())
    }

    /// Applies the tracked part of one step to `next` (already holding the
    /// step's discrete effects and its STN node `node`); `None` when the
    /// step is not possible (a row fails, an LP is infeasible, or a value it
    /// needs is undefined or non-linear).
    pub fn step(
        &self,
        task: &Task,
        prev: &State,
        next: &mut State,
        node: u32,
        step: &StepInfo<'_>,
    ) -> Option<()> {
        let mut cs = prev.cont.clone()?;
        if self.is_chain(task, step) {
            next.stn.add(cs.last_chain, node, EPSILON).ok()?;
            self.bound_open_ends(task, next, node)?;
            let mut rows = Vec::new();
            // Values just before the step.
            let mut pre = cs.forms.clone();
            if self.exact.is_some() {
                let ending = match *step {
                    StepInfo::End(_, o) => Some(o),
                    _ => None,
                };
                let starting = match *step {
                    StepInfo::Start(a) => Some(a),
                    _ => None,
                };
                let (time, span, traj) =
                    self.exact_interval(task, prev, next, node, cs.last_chain, ending, starting)?;
                next.stn.fix(node, time).ok()?;
                for (v, p) in &traj {
                    let slot = self.slot.get(v.index()).copied().flatten()? as usize;
                    *pre.get_mut(slot)? = Some(Form::constant(p.at(span)));
                }
            } else {
                for (slot, form) in pre.iter_mut().enumerate() {
                    let rate = cs.rates[slot];
                    if rate != 0.0 {
                        let f = form.as_mut()?;
                        f.add_scaled(&Form::time(node), rate);
                        f.add_scaled(&Form::time(cs.last_chain), -rate);
                    }
                }
            }
            let values = &prev.values;
            self.invariant_rows(task, &prev.open, &pre, values, &mut rows)?;
            let (effects, duration, lp) = match *step {
                StepInfo::Event(e) => (Some(e), Form::constant(0.0), false),
                StepInfo::Instant(a) => {
                    let act = task.actions.get(a.index())?;
                    let d = Form::constant(0.0);
                    self.cond_rows(&act.start_cond, false, &pre, values, &d, &mut rows)?;
                    (Some(&act.start_eff), d, false)
                }
                StepInfo::Start(a) => {
                    let act = task.actions.get(a.index())?;
                    let open = next.open.iter().find(|o| o.action == a)?;
                    let lp = self.lp_duration(a);
                    let d = self.duration_form(open);
                    self.cond_rows(&act.start_cond, lp, &pre, values, &d, &mut rows)?;
                    if lp {
                        for (bounds, op) in [
                            (&act.duration.min, RowOp::Ge),
                            (&act.duration.max, RowOp::Le),
                        ] {
                            for e in bounds {
                                let mut form = d.clone();
                                form.add_scaled(&self.expr_form(e, &pre, values, &d)?, -1.0);
                                rows.push(Row { form, op });
                            }
                        }
                    }
                    (Some(&act.start_eff), d, lp)
                }
                StepInfo::End(a, open) => {
                    let act = task.actions.get(a.index())?;
                    let lp = self.lp_duration(a);
                    let d = self.duration_form(open);
                    self.cond_rows(&act.end_cond, lp, &pre, values, &d, &mut rows)?;
                    (Some(&act.end_eff), d, lp)
                }
            };
            // Values just after: the step's effects, simultaneous, read before.
            let mut post = pre.clone();
            if let Some(eff) = effects {
                for ne in &eff.num {
                    if let Some(slot) = self.slot.get(ne.var.index()).copied().flatten() {
                        post[slot as usize] = self.effect_form(ne, &pre, values, &duration, lp)?;
                    }
                }
            }
            // Rates of the actions open after the step.
            let mut rates = vec![0.0; cs.rates.len()];
            for o in next.open.iter().filter(|_| self.exact.is_none()) {
                for (var, rate) in self.rates.get(o.action.index())? {
                    let f = self.expr_form(rate, &post, &next.values, &Form::constant(0.0))?;
                    if !f.is_constant() {
                        return None;
                    }
                    let slot = self.slot.get(var.index()).copied().flatten()?;
                    rates[slot as usize] += f.constant;
                }
            }
            self.invariant_rows(task, &next.open, &post, &next.values, &mut rows)?;
            cs.forms = post;
            cs.rates = rates;
            cs.last_chain = node;
            let mut timed: Vec<Row> = Vec::with_capacity(rows.len());
            for r in rows {
                if r.form.is_constant() {
                    if !r.holds_constant() {
                        return None;
                    }
                } else if !timed.contains(&r) {
                    // An invariant of an action open on both sides of a step
                    // that leaves its variables alone gives the same row
                    // before and after: one is enough.
                    timed.push(r);
                }
            }
            cs.push_rows(timed);
        }
        let base = cs.schedule.take();
        let stretched = match *step {
            StepInfo::End(a, open) => self.stretch_mark(&mut cs, a, open, node),
            _ => false,
        };
        next.cont = Some(cs);
        if next.cont.as_ref()?.row_count > 0 {
            let solved = self
                .reschedule_step(next, base.as_deref().map(Vec::as_slice))
                .ok()?;
            if stretched && !solved {
                // The schedule that fitted without an LP may keep the run
                // short; a failure leaves it as it was.
                let objective = self.search_objective(next);
                let _ = self.reschedule(next, &[], &objective);
            }
        } else {
            self.refresh_values(next, None);
        }
        Some(())
    }

    /// Every open action whose end is a chain step ends after the chain
    /// step at `node`, so it cannot have started more than its maximum
    /// duration before it: without this the LP could schedule a state no
    /// end can follow, and show the heuristic values of that schedule.
    fn bound_open_ends(&self, task: &Task, next: &mut State, node: u32) -> Option<()> {
        let mut bounds = Vec::new();
        for o in &next.open {
            if o.start_node == node || !self.is_chain(task, &StepInfo::End(o.action, o)) {
                continue;
            }
            match o.end_node {
                Some(end) => bounds.push((node, end, EPSILON)),
                None if o.hi < NO_MAX => bounds.push((node, o.start_node, EPSILON - o.hi)),
                None => {}
            }
        }
        for (from, to, weight) in bounds {
            next.stn.add(from, to, weight).ok()?;
        }
        Some(())
    }

    /// The form of `ne.var` after the effect (read in `pre`).
    fn effect_form(
        &self,
        ne: &NumEffect,
        pre: &[Option<Form>],
        values: &[Option<f64>],
        duration: &Form,
        _lp: bool,
    ) -> Option<Option<Form>> {
        let e = self.expr_form(&ne.expr, pre, values, duration)?;
        let slot = self.slot.get(ne.var.index()).copied().flatten()? as usize;
        let old = pre.get(slot)?.clone();
        let out = match ne.op {
            AssignOp::Assign => e,
            AssignOp::Increase => {
                let mut f = old?;
                f.add_scaled(&e, 1.0);
                f
            }
            AssignOp::Decrease => {
                let mut f = old?;
                f.add_scaled(&e, -1.0);
                f
            }
            AssignOp::ScaleUp | AssignOp::ScaleDown => {
                if !e.is_constant() {
                    return None;
                }
                let k = if ne.op == AssignOp::ScaleUp {
                    e.constant
                } else if e.constant.abs() > 1e-300 {
                    1.0 / e.constant
                } else {
                    return None;
                };
                let mut f = old?;
                f.scale(k);
                f
            }
        };
        Some(Some(out))
    }

    /// A schedule for a state during the search: one that meets every row
    /// without an LP when there is an easy one ([`fits_without_lp`]: the
    /// earliest times, or the parent's schedule `base` raised to meet the
    /// new constraints), else the LP's earliest schedule. Only feasibility
    /// matters here; the final LP at a goal chooses the plan's times.
    /// True when an LP was solved.
    fn reschedule_step(&self, s: &mut State, base: Option<&[Ticks]>) -> Result<bool, LpFailure> {
        let cs = s.cont.as_ref().ok_or(LpFailure::Infeasible)?;
        let rows = cs.rows();
        if let Some(times) = fits_without_lp(&s.stn, &rows, base, self.stretches) {
            let times = Rc::new(times);
            self.refresh_values(s, Some(&times));
            if let Some(cs) = s.cont.as_mut() {
                cs.schedule = Some(times);
            }
            return Ok(false);
        }
        let objective = self.search_objective(s);
        self.reschedule(s, &[], &objective).map(|()| true)
    }

    /// At the end (STN node `end`) of an action with continuous effects
    /// whose duration the LP chooses (marked here; true when marked), the
    /// state's schedule is made to give
    /// every such ended action as long a duration as the rows allow (a
    /// refuel pours its whole tank when it can), so the relaxation sees
    /// what they could give, not the shortest runs of the earliest times;
    /// the schedule found first stays when that LP fails. Later states start
    /// from this schedule ([`fits_without_lp`] prefers it to the earliest
    /// times in such tasks) and their LPs keep the objective
    /// ([`ContinuousModel::search_objective`]). The final LP at a goal
    /// still chooses the plan's times.
    fn stretch_mark(
        &self,
        cs: &mut ContState,
        action: ActionId,
        open: &OpenAction,
        end: u32,
    ) -> bool {
        if !self.stretches || !self.lp_duration(action) || !self.has_rates(action) {
            return false;
        }
        let mut list = cs.stretched.as_ref().clone();
        list.push((open.start_node, end));
        cs.stretched = Rc::new(list);
        true
    }

    /// The objective of a search state's LP: the earliest times, or, with
    /// stretched actions, their durations as long as possible (ties to
    /// earlier times).
    fn search_objective(&self, s: &State) -> Objective {
        let Some(list) = s
            .cont
            .as_ref()
            .map(|c| &c.stretched)
            .filter(|l| !l.is_empty())
        else {
            return Objective::Earliest;
        };
        let mut form = Form::constant(0.0);
        for &(start, end) in list.iter() {
            form.add_scaled(&Form::time(start), 1.0);
            form.add_scaled(&Form::time(end), -1.0);
        }
        Objective::Minimise {
            form,
            total_time: 0.0,
        }
    }

    /// Solves the state's LP (its rows plus `extra`) and stores the schedule
    /// and the tracked values at it.
    pub fn reschedule(
        &self,
        s: &mut State,
        extra: &[Row],
        objective: &Objective,
    ) -> Result<(), LpFailure> {
        let cs = s.cont.as_ref().ok_or(LpFailure::Infeasible)?;
        let mut rows = cs.rows();
        rows.extend(extra.iter());
        let times = scheduler_for(&rows).schedule(&s.stn, &rows, objective)?;
        let times = Rc::new(times);
        self.refresh_values(s, Some(&times));
        if let Some(cs) = s.cont.as_mut() {
            cs.schedule = Some(times);
        }
        Ok(())
    }

    /// Sets the tracked entries of `s.values` from the forms (at `times`, or
    /// the STN's earliest times).
    fn refresh_values(&self, s: &mut State, times: Option<&Rc<Vec<Ticks>>>) {
        let Some(cs) = s.cont.as_ref() else {
            return;
        };
        let earliest;
        let times: &[Ticks] = match times {
            Some(t) => t,
            None => {
                earliest = s.stn.earliest_all().to_vec();
                &earliest
            }
        };
        for (slot, v) in self.tracked.iter().enumerate() {
            let value = cs.forms[slot].as_ref().and_then(|f| f.eval_ticks(times));
            if let Some(x) = s.values.get_mut(v.index()) {
                *x = value;
            }
        }
        let (relaxed, remaining) = self.relaxed_view(s, times, cs.last_chain);
        if let Some(cs) = s.cont.as_mut() {
            cs.relaxed_values = relaxed;
            cs.remaining = remaining;
        }
    }

    /// The values the relaxation reads (the state's on a 1e-9 grid, `None`
    /// when that changes nothing), and the remaining duration of each open
    /// action with continuous effects (by start node), at `times` with the
    /// last chain step at `now_node`.
    #[allow(clippy::type_complexity)]
    fn relaxed_view(
        &self,
        s: &State,
        times: &[Ticks],
        now_node: u32,
    ) -> (Option<Rc<Vec<Option<f64>>>>, Rc<Vec<(u32, f64)>>) {
        let now = times.get(now_node as usize).copied().unwrap_or(0);
        let mut remaining = Vec::new();
        for o in &s.open {
            if !self.has_rates(o.action) {
                continue;
            }
            let Some(&start) = times.get(o.start_node as usize) else {
                continue;
            };
            remaining.push((o.start_node, (o.value - to_units(now - start)).max(0.0)));
        }
        let mut out: Option<Vec<Option<f64>>> = None;
        // The forms' float error (979.9999999999999 for 980) must not make
        // a relaxed condition that holds exactly fail: tracked values are
        // shown to the relaxation on a 1e-9 grid.
        for v in &self.tracked {
            let Some(Some(x)) = out.as_ref().unwrap_or(&s.values).get(v.index()).copied() else {
                continue;
            };
            let snapped = (x * 1e9).round() / 1e9;
            if snapped != x {
                let values = out.get_or_insert_with(|| s.values.clone());
                if let Some(slot) = values.get_mut(v.index()) {
                    *slot = Some(snapped);
                }
            }
        }
        (out.map(Rc::new), Rc::new(remaining))
    }

    /// The final LP of a goal state `s` (nothing open): the goal's rows
    /// added, and the task's metric optimised when it reads `total-time` or a
    /// tracked variable (OPTIC's final LP), else the makespan. A metric the
    /// LP cannot optimise (unbounded) falls back to the makespan. `None` when
    /// the goal's rows cannot be met.
    pub fn final_schedule(&self, task: &Task, s: &mut State) -> Option<()> {
        let rows = self.goal_rows(task, s)?.ok()?;
        if let Some(objective) = self.metric_objective(task, s) {
            if self.reschedule(s, &rows, &objective).is_ok() {
                return Some(());
            }
        }
        self.reschedule(s, &rows, &Objective::Makespan).ok()
    }

    /// The task's metric as an LP objective over the node times (minimised),
    /// when it depends on the schedule.
    fn metric_objective(&self, task: &Task, s: &State) -> Option<Objective> {
        let metric = task.metric.as_ref()?;
        if !metric.expr.is_linear() {
            return None;
        }
        let cs = s.cont.as_ref()?;
        let form = self.expr_form(&metric.expr, &cs.forms, &s.values, &Form::constant(0.0))?;
        if form.is_constant() && metric.total_time == 0.0 {
            return None;
        }
        let sign = match metric.direction {
            pddl::ast::Optimization::Minimize => 1.0,
            pddl::ast::Optimization::Maximize => -1.0,
        };
        let mut scaled = Form::constant(0.0);
        scaled.add_scaled(&form, sign);
        Some(Objective::Minimise {
            form: scaled,
            total_time: sign * metric.total_time,
        })
    }

    /// The goal's numeric conditions on tracked values, as rows (after the
    /// last chain step; nothing is open then, so nothing changes later).
    /// `None` when a value is undefined; constant rows that fail give `Some(Err)`.
    pub fn goal_rows(&self, task: &Task, s: &State) -> Option<Result<Vec<Row>, ()>> {
        let cs = s.cont.as_ref()?;
        let mut rows = Vec::new();
        self.cond_rows(
            &task.goal,
            false,
            &cs.forms,
            &s.values,
            &Form::constant(0.0),
            &mut rows,
        )?;
        let mut timed = Vec::new();
        for r in rows {
            if r.form.is_constant() {
                if !r.holds_constant() {
                    return Some(Err(()));
                }
            } else {
                timed.push(r);
            }
        }
        Some(Ok(timed))
    }
}

/// Marks `vars` tracked; true when one was not yet.
fn mark(vars: &mut dyn Iterator<Item = VarId>, tracked: &mut [bool]) -> bool {
    let mut changed = false;
    for v in vars {
        if let Some(t) = tracked.get_mut(v.index()) {
            changed |= !*t;
            *t = true;
        }
    }
    changed
}

fn reads(e: &LinExpr, tracked: &[bool]) -> bool {
    e.terms
        .iter()
        .any(|&(v, _)| tracked.get(v.index()).copied().unwrap_or(false))
}

fn formula_reads(f: &Formula, tracked: &[bool]) -> bool {
    match f {
        Formula::Num(c) => reads(&c.expr, tracked),
        Formula::And(p) | Formula::Or(p) => p.iter().any(|x| formula_reads(x, tracked)),
        _ => false,
    }
}

/// True when a condition or effect of `a` reads `?duration`.
fn reads_duration(a: &crate::task::GroundAction) -> bool {
    use super::eval::{condition_uses_duration, effects_use_duration};
    effects_use_duration(&a.start_eff)
        || effects_use_duration(&a.end_eff)
        || condition_uses_duration(&a.start_cond)
        || condition_uses_duration(&a.end_cond)
        || condition_uses_duration(&a.inv)
}

/// True when the bounds pin the duration to one value (`(= ?duration e)`).
fn point_duration(a: &crate::task::GroundAction) -> bool {
    a.duration.min.len() == 1 && a.duration.min == a.duration.max
}
