//! A time-aware optimistic bound on the cost a state can still reach, for
//! metrics that reward actions (an accumulated value to maximise).
//!
//! The relaxation ignores time: a state whose clock has passed the windows
//! of every rewarding action still looks one step from an improvement. This
//! bound reads the windows and values off the task and the state's
//! schedule, and prunes states that cannot beat the incumbent even so.
//!
//! It applies when the metric is linear, every update of a metric variable
//! is an `increase`/`decrease` by an action (never an assignment, never a
//! timed event), `total-time` can only add cost, and there are no soft
//! goals. An update that can lower the cost (a *gain*) must sit in a
//! durative action with a constant duration, and its amount must read only
//! constants and fluents that nothing but the timeline sets (timed initial
//! fluents). Derived from the task:
//!
//! - **windows**: the action's end conditions and invariants on facts that no
//!   action adds or deletes (only timed literals): from the state's timeline
//!   position, the last instant such a fact can still hold bounds when the
//!   action can end ([`RewardBound::latest_end`]); after it, the gain is gone;
//! - **values**: the amount read at the end is the fluent's value in force at
//!   that instant: the current value or one a pending timed fluent sets,
//!   counted only for instants between the earliest end and the window's
//!   close;
//! - **sequence**: a set of facts of which at most one holds at a time (the
//!   vehicle's position: one in the initial state, every action adding one
//!   requires and deletes one at its start) makes the actions whose start
//!   requires and deletes one of them run one after the other, and after the
//!   last step that changed one. Their executions then share one clock, and
//!   the bound is a fractional knapsack: the time left until the last window
//!   closes, filled at the best value per second, each action at most as
//!   often as its duration fits before its own window closes.
//!
//! A gain outside such a sequence whose window is still open makes the
//! bound infinite (no pruning): then nothing bounds how often it recurs.
//! Flights between actions are not counted (optimistic), so the bound is
//! sound but loose; it prunes late states, whose windows have mostly passed.

use super::criterion::Criterion;
use super::state::{trace_iter, State};
use super::successor::Successors;
use crate::schedule::{to_ticks, Ticks, EPSILON};
use crate::task::{AssignOp, FactId, Optimization, Task, VarId};

/// One gain: an action's end (or start) that can lower the cost.
#[derive(Clone, Debug)]
struct Gain {
    action: usize,
    /// Ticks of the action's (fixed) duration.
    duration: Ticks,
    /// The cost change per unit of the amount (negative: a gain) and the
    /// amount's constant part.
    weight: f64,
    constant: f64,
    /// Timeline-set fluents the amount reads, with their coefficients.
    terms: Vec<(VarId, f64)>,
    /// Facts only the timeline changes that must hold at the end.
    window: Vec<FactId>,
    /// In the sequence (see the module docs).
    sequential: bool,
    /// The update is the end's (else the start's).
    at_end: bool,
    /// Ticks the sequence needs, at least, between the end of a sequential
    /// gain and the start of this one (the shortest transition from a
    /// sequence fact a gain's end gives to the one this start takes).
    setup: Ticks,
}

/// The bound's tables (built once per task).
#[derive(Clone, Debug)]
pub struct RewardBound {
    gains: Vec<Gain>,
    /// The metric's variables with their cost weights (sign included).
    metric: Vec<(VarId, f64)>,
    constant: f64,
    /// The sequence's facts (sorted; empty without one).
    sequence: Vec<FactId>,
    /// Per fact: pending-event changes `(event, time, adds)` (ascending).
    fact_changes: Vec<Vec<(u32, Ticks, bool)>>,
    /// Per variable: timeline assignments `(event, time, value)`.
    var_steps: Vec<Vec<(u32, Ticks, f64)>>,
}

impl RewardBound {
    /// The bound for `succ`'s task, when it applies (see the module docs).
    pub fn new(succ: &Successors<'_>) -> Option<RewardBound> {
        let task = succ.task();
        let metric = task.metric.as_ref()?;
        let sign = match metric.direction {
            Optimization::Minimize => 1.0,
            Optimization::Maximize => -1.0,
        };
        if !task.soft_goals.is_empty()
            || sign * metric.total_time < 0.0
            || !metric.expr.is_linear()
            || metric.expr.terms.is_empty()
            || succ.continuous.is_some()
        {
            return None;
        }
        let weights: Vec<(VarId, f64)> = metric
            .expr
            .terms
            .iter()
            .map(|&(v, c)| (v, sign * c))
            .collect();
        let weight_of = |v: VarId| weights.iter().find(|w| w.0 == v).map(|w| w.1);
        let (written_facts, written_vars) = action_writes(task);
        let mut fact_changes = vec![Vec::new(); task.facts.len()];
        let mut var_steps = vec![Vec::new(); task.vars.len()];
        for (k, (event, info)) in task.timeline.iter().zip(&succ.table.events).enumerate() {
            if !event.effects.conditional.is_empty() {
                return None;
            }
            for &f in &event.effects.del {
                fact_changes
                    .get_mut(f.index())?
                    .push((k as u32, info.time, false));
            }
            for &f in &event.effects.add {
                fact_changes
                    .get_mut(f.index())?
                    .push((k as u32, info.time, true));
            }
            for n in &event.effects.num {
                if weight_of(n.var).is_some() {
                    return None;
                }
                match (n.op, n.expr.is_constant()) {
                    (AssignOp::Assign, true) => {
                        var_steps.get_mut(n.var.index())?.push((
                            k as u32,
                            info.time,
                            n.expr.constant,
                        ));
                    }
                    // Only assignments of constants are read as steps.
                    _ => var_steps.get_mut(n.var.index())?.clear(),
                }
            }
        }
        let init_values = task.init_values();
        let timeline_var = |v: VarId| !written_vars[v.index()];
        let timeline_fact = |f: FactId| !written_facts[f.index()];
        let mut gains = Vec::new();
        for (i, a) in task.actions.iter().enumerate() {
            for (eff, at_end) in [(&a.start_eff, false), (&a.end_eff, true)] {
                let num = eff
                    .num
                    .iter()
                    .chain(eff.conditional.iter().flat_map(|c| c.num.iter()));
                for n in num {
                    let Some(w) = weight_of(n.var) else { continue };
                    let dir = match n.op {
                        AssignOp::Increase => 1.0,
                        AssignOp::Decrease => -1.0,
                        _ => return None,
                    };
                    if n.expr.duration != 0.0
                        || !n.expr.is_linear()
                        || n.expr.terms.iter().any(|&(v, _)| !timeline_var(v))
                    {
                        return None;
                    }
                    let mut window: Vec<FactId> = a.inv.pos.to_vec();
                    if at_end {
                        window.extend(a.end_cond.pos.iter().copied());
                    } else {
                        window.extend(a.start_cond.pos.iter().copied());
                    }
                    window.retain(|&f| timeline_fact(f));
                    window.sort_unstable();
                    window.dedup();
                    gains.push(Gain {
                        action: i,
                        duration: fixed_duration(task, i, &written_vars, &init_values)?,
                        weight: w * dir,
                        constant: n.expr.constant,
                        terms: n.expr.terms.clone(),
                        window,
                        sequential: false,
                        at_end,
                        setup: 0,
                    });
                }
            }
        }
        // Gains may be impossible to prove absent (a negative weight on a
        // timeline fluent): every update of a metric variable is a Gain
        // entry, and its value decides per state.
        if gains.is_empty() {
            return None;
        }
        let sequence = sequence_facts(task, &gains);
        for g in &mut gains {
            let a = &task.actions[g.action];
            g.sequential = !sequence.is_empty()
                && a.durative
                && a.start_cond
                    .pos
                    .iter()
                    .any(|f| sequence.binary_search(f).is_ok() && a.start_eff.del.contains(f));
        }
        set_up_times(task, &sequence, &mut gains, &written_vars, &init_values);
        Some(RewardBound {
            gains,
            metric: weights,
            constant: sign * metric.expr.constant,
            sequence,
            fact_changes,
            var_steps,
        })
    }

    /// The facts of the sequence (sorted; empty without one).
    pub fn sequence(&self) -> &[FactId] {
        &self.sequence
    }

    /// The actions with a sequential gain at their end, each once.
    pub fn sequential_gain_actions(&self) -> Vec<usize> {
        let mut out: Vec<usize> = (self.gains.iter())
            .filter(|g| g.sequential && g.at_end)
            .map(|g| g.action)
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// True when no plan through `s` can beat `incumbent` under `criterion`.
    pub fn prunes(&self, s: &State, criterion: &Criterion, incumbent: f64) -> bool {
        match self.optimistic_cost(s) {
            Some(cost) => !criterion.improves(cost, incumbent),
            None => false,
        }
    }

    /// A lower bound on the cost of any plan through `s` (its metric part;
    /// `total-time` only adds); `None` when nothing bounds it.
    pub fn optimistic_cost(&self, s: &State) -> Option<f64> {
        let mut cost = self.constant;
        for &(v, w) in &self.metric {
            cost += w * (*s.values.get(v.index())?)?;
        }
        let free = self.sequence_free(s);
        let mut items: Vec<(f64, Ticks, u64)> = Vec::new();
        let mut horizon: Ticks = free;
        for g in &self.gains {
            let open = s.open.iter().find(|o| o.action.index() == g.action);
            let latest = self.latest_end(s, g);
            if let Some(o) = open {
                // The running instance ends once, at its earliest or later.
                let end = s.stn.earliest(o.start_node).saturating_add(o.lo);
                if let Some(v) = self.best_value(s, g, end, latest) {
                    cost -= v;
                }
            }
            if g.sequential {
                let first_end = if g.at_end {
                    free.saturating_add(g.duration)
                } else {
                    free
                };
                let Some(value) = self.best_value(s, g, first_end, latest) else {
                    continue;
                };
                // The first execution may need no transition (the state may
                // already be at its start); each later one needs `setup`.
                let each = (g.duration + g.setup).max(EPSILON);
                let fits = (latest - free + g.setup) / each;
                if fits > 0 {
                    horizon = horizon.max(latest.saturating_add(g.setup));
                    items.push((value, each, fits as u64));
                }
            } else if self.best_value(s, g, 0, latest).is_some() {
                return None;
            }
        }
        // Fractional knapsack on the sequence's clock.
        items.sort_by(|a, b| {
            let ra = a.0 / a.1.max(EPSILON) as f64;
            let rb = b.0 / b.1.max(EPSILON) as f64;
            rb.total_cmp(&ra)
        });
        let mut left = horizon.saturating_sub(free) as f64;
        for (value, duration, fits) in items {
            if left <= 0.0 {
                break;
            }
            let d = duration.max(EPSILON) as f64;
            let copies = (fits as f64).min(left / d);
            cost -= value * copies;
            left -= copies * d;
        }
        Some(cost)
    }

    /// The earliest time a sequential action can next start: after the last
    /// step that changed a fact of the sequence (and after the end of a
    /// running sequential action).
    fn sequence_free(&self, s: &State) -> Ticks {
        if self.sequence.is_empty() {
            return 0;
        }
        let mut free = 0;
        for node in trace_iter(&s.trace) {
            if node
                .writes
                .facts
                .iter()
                .any(|f| self.sequence.binary_search(f).is_ok())
            {
                free = s.stn.earliest(node.node).saturating_add(EPSILON);
                break;
            }
        }
        for o in &s.open {
            if self
                .gains
                .iter()
                .any(|g| g.sequential && g.action == o.action.index())
            {
                let end = s.stn.earliest(o.start_node).saturating_add(o.lo);
                free = free.max(end.saturating_add(EPSILON));
            }
        }
        free
    }

    /// The last tick at which `g`'s action can end from `s`: before the
    /// last pending event that leaves a window fact false for good
    /// (`Ticks::MAX` without window facts, or when they hold at the end).
    fn latest_end(&self, s: &State, g: &Gain) -> Ticks {
        let mut latest = Ticks::MAX;
        for &f in &g.window {
            let mut holds = s.facts.contains(f);
            let mut last: Ticks = if holds { Ticks::MAX } else { Ticks::MIN };
            for &(k, time, adds) in &self.fact_changes[f.index()] {
                if k < s.next_event {
                    continue;
                }
                if holds && !adds {
                    last = time - EPSILON;
                } else if adds {
                    last = Ticks::MAX;
                }
                holds = adds;
            }
            latest = latest.min(last);
        }
        latest
    }

    /// The best cost change `g` can give at an end in `[from, to]`, when it
    /// is a gain there (the amount read with the fluent values in force).
    fn best_value(&self, s: &State, g: &Gain, from: Ticks, to: Ticks) -> Option<f64> {
        if to < from {
            return None;
        }
        let mut best = g.constant * g.weight;
        for &(v, c) in &g.terms {
            let current = (*s.values.get(v.index())?)?;
            let mut in_force = current;
            let mut options = Vec::new();
            for &(k, time, value) in &self.var_steps[v.index()] {
                if k < s.next_event {
                    continue;
                }
                if time <= from {
                    in_force = value;
                } else if time <= to {
                    options.push(value);
                }
            }
            options.push(in_force);
            let term = options
                .iter()
                .map(|&x| c * x * g.weight)
                .fold(f64::INFINITY, f64::min);
            best += term;
        }
        // `best` is the most negative cost change; a gain only when < 0.
        (best < 0.0).then_some(-best)
    }
}

/// Which facts and variables some action's effects write.
fn action_writes(task: &Task) -> (Vec<bool>, Vec<bool>) {
    let mut facts = vec![false; task.facts.len()];
    let mut vars = vec![false; task.vars.len()];
    for a in &task.actions {
        for eff in [&a.start_eff, &a.end_eff] {
            let all_facts = eff.add.iter().chain(&eff.del).chain(
                eff.conditional
                    .iter()
                    .flat_map(|c| c.add.iter().chain(&c.del)),
            );
            for f in all_facts {
                if let Some(x) = facts.get_mut(f.index()) {
                    *x = true;
                }
            }
            let nums = eff
                .num
                .iter()
                .chain(eff.conditional.iter().flat_map(|c| c.num.iter()));
            for n in nums {
                if let Some(x) = vars.get_mut(n.var.index()) {
                    *x = true;
                }
            }
        }
        for c in &a.continuous {
            if let Some(x) = vars.get_mut(c.var.index()) {
                *x = true;
            }
        }
    }
    (facts, vars)
}

/// The ticks of action `i`'s duration when its bounds fix it to one value
/// read from constants and fluents no action changes (the initial value;
/// timed fluents make it `None`).
fn fixed_duration(
    task: &Task,
    i: usize,
    written: &[bool],
    init_values: &[Option<f64>],
) -> Option<Ticks> {
    let a = task.actions.get(i)?;
    if !a.durative {
        return None;
    }
    let mut lo = 0.0f64;
    for e in &a.duration.min {
        if e.terms.iter().any(|&(v, _)| written[v.index()]) || e.duration != 0.0 {
            return None;
        }
        let value = e.eval(init_values, 0.0)?;
        lo = lo.max(value);
    }
    let ticks = to_ticks(lo)?;
    (ticks > 0).then_some(ticks)
}

/// A set of facts of which at most one holds at any time and whose
/// start-required, start-deleted members put the gains' actions in
/// sequence; empty when there is none. Grown from the facts the gains'
/// actions require and delete at their start, closed under the facts
/// required and deleted by every action that adds a member.
fn sequence_facts(task: &Task, gains: &[Gain]) -> Vec<FactId> {
    let taken = |a: &crate::task::GroundAction| -> Vec<FactId> {
        a.start_cond
            .pos
            .iter()
            .copied()
            .filter(|f| a.start_eff.del.contains(f))
            .collect()
    };
    let mut member = vec![false; task.facts.len()];
    for g in gains {
        for f in taken(&task.actions[g.action]) {
            member[f.index()] = true;
        }
    }
    // Close: an action adding a member must take one at its start.
    loop {
        let mut grew = false;
        for a in &task.actions {
            let adds = a.start_eff.add.iter().chain(&a.end_eff.add);
            if !adds.clone().any(|f| member[f.index()]) {
                continue;
            }
            for f in taken(a) {
                if !member[f.index()] {
                    member[f.index()] = true;
                    grew = true;
                }
            }
        }
        if !grew {
            break;
        }
    }
    let is = |f: &FactId| member[f.index()];
    // Check the invariant "at most one member holds".
    let initially = task.init.iter().filter(|f| is(f)).count();
    let events_add = task.timeline.iter().any(|e| {
        e.effects.add.iter().any(is) || e.effects.conditional.iter().any(|c| c.add.iter().any(is))
    });
    let balanced = task.actions.iter().all(|a| {
        let conditional = a
            .start_eff
            .conditional
            .iter()
            .chain(&a.end_eff.conditional)
            .any(|c| c.add.iter().any(is));
        let start_adds = a.start_eff.add.iter().filter(|f| is(f)).count();
        let end_adds = a.end_eff.add.iter().filter(|f| is(f)).count();
        let taken_here = taken(a).iter().filter(|f| is(f)).count();
        let start_deletes = a.start_eff.del.iter().filter(|f| is(f)).count();
        if conditional || start_adds + end_adds > 1 {
            return false;
        }
        if start_adds + end_adds == 0 {
            return true;
        }
        // One member taken at the start (required and deleted), one given
        // back; deletes of other members at the start are fine, an end
        // delete then add is not needed.
        let ok_take = taken_here == 1 && start_deletes >= 1;
        ok_take && (a.durative || end_adds == 0)
    });
    if initially > 1 || events_add || !balanced {
        return Vec::new();
    }
    (0..task.facts.len() as u32)
        .map(FactId)
        .filter(|f| member[f.index()])
        .collect()
}

/// The member a sequential action takes at its start and the one it gives
/// (at its end, or at its start when it gives one back at once).
pub(crate) fn take_give(
    a: &crate::task::GroundAction,
    index: &[u32],
) -> (Option<u32>, Option<u32>) {
    let member = |f: &FactId| index.get(f.index()).copied().filter(|&k| k != u32::MAX);
    let take = a
        .start_cond
        .pos
        .iter()
        .filter(|f| a.start_eff.del.contains(f))
        .find_map(member);
    let give = a
        .end_eff
        .add
        .iter()
        .chain(&a.start_eff.add)
        .find_map(member);
    (take, give)
}

/// Sequences larger than this get no transition times (the shortest paths
/// are cubic in their size).
const MAX_SETUP_FACTS: usize = 256;

/// Fills [`Gain::setup`]: all-pairs shortest transitions between sequence
/// facts over the actions that take one and give one (their least
/// duration; 0 when it reads a changing value), then per sequential gain the
/// shortest from any sequential gain's given fact to its taken one.
fn set_up_times(
    task: &Task,
    sequence: &[FactId],
    gains: &mut [Gain],
    written: &[bool],
    init_values: &[Option<f64>],
) {
    let n = sequence.len();
    if n == 0 || n > MAX_SETUP_FACTS {
        return;
    }
    let mut index = vec![u32::MAX; task.facts.len()];
    for (k, f) in sequence.iter().enumerate() {
        index[f.index()] = k as u32;
    }
    const FAR: Ticks = Ticks::MAX / 4;
    let mut dist = vec![FAR; n * n];
    for k in 0..n {
        dist[k * n + k] = 0;
    }
    for a in &task.actions {
        let (Some(x), Some(y)) = take_give(a, &index) else {
            continue;
        };
        let mut lo = 0.0f64;
        if a.durative {
            for e in &a.duration.min {
                if e.duration == 0.0 && e.terms.iter().all(|&(v, _)| !written[v.index()]) {
                    lo = lo.max(e.eval(init_values, 0.0).unwrap_or(0.0));
                }
            }
        }
        let d = to_ticks(lo).unwrap_or(0).max(0);
        let slot = &mut dist[x as usize * n + y as usize];
        *slot = (*slot).min(d);
    }
    for k in 0..n {
        for i in 0..n {
            let ik = dist[i * n + k];
            if ik >= FAR {
                continue;
            }
            for j in 0..n {
                let via = ik + dist[k * n + j];
                if via < dist[i * n + j] {
                    dist[i * n + j] = via;
                }
            }
        }
    }
    let gives: Vec<Option<u32>> = gains
        .iter()
        .filter(|g| g.sequential)
        .map(|g| take_give(&task.actions[g.action], &index).1)
        .collect();
    for g in gains.iter_mut().filter(|g| g.sequential && g.at_end) {
        let (Some(take), _) = take_give(&task.actions[g.action], &index) else {
            continue;
        };
        let mut setup = FAR;
        for give in &gives {
            setup = match give {
                Some(y) => setup.min(dist[*y as usize * n + take as usize]),
                // A gain that gives no fact back: assume no transition.
                None => 0,
            };
        }
        g.setup = if setup >= FAR { 0 } else { setup };
    }
}
