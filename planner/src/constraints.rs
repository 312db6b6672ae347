//! PDDL3 hard trajectory constraints compiled into the task itself, so the
//! search needs no notion of them: monitor facts record what the trajectory
//! has shown so far, conditional effects update them, preconditions and the
//! goal check them, and timed literals mark the constraint's times.
//!
//! # How a state is inspected
//! The states of a plan are the initial state and the state after each
//! happening. Every state except the last is the state *before* the next
//! happening, and a snap action's conditions and its conditional effects'
//! conditions are read exactly there. So each constraint is monitored by
//! - *updates*: conditional effects added to every snap action and every
//!   timed event, which read the state before the happening and record
//!   what it showed in monitor facts;
//! - a *check* formula that every state must satisfy, added to the
//!   condition of every snap action (timed events cannot have conditions:
//!   an event that would see it false adds a `violated` fact instead,
//!   which every action and the goal forbid);
//! - a *final* formula added to the goal, for the last state.
//!
//! Because a monitor fact is set by the happening after the state it
//! records, "strictly earlier" (`sometime-before`) falls out of reading the
//! facts in the same state the update looks at.
//!
//! | constraint | monitor | check | final |
//! |---|---|---|---|
//! | `(at end φ)` | – | – | φ |
//! | `(always φ)` | – | φ | φ |
//! | `(sometime φ)` | `seen` ← φ | – | seen ∨ φ |
//! | `(within t φ)` | `seen` ← φ ∧ `open`; a TIL deletes `open` one tick after t | – | seen ∨ (φ ∧ open) |
//! | `(at-most-once φ)` | `was` ← φ; `ended` ← ¬φ ∧ was | ¬(φ ∧ ended) | ¬(φ ∧ ended) |
//! | `(sometime-after φ ψ)` | `pending` ← φ ∧ ¬ψ, cleared by ψ | – | ψ ∨ (¬pending ∧ ¬φ) |
//! | `(sometime-before φ ψ)` | `had` ← ψ | ¬φ ∨ had | ¬φ ∨ had |
//! | `(hold-during t₁ t₂ φ)` | `in` added at t₁, deleted at t₂ | ¬in ∨ φ | ¬in ∨ φ |
//! | `(hold-after t φ)` | `in` added just after t | ¬in ∨ φ | ¬in ∨ φ |
//!
//! The compiled task accepts exactly the plans whose trajectory satisfies
//! the constraints as the validator reads them, except that `hold-during`
//! and `hold-after` also inspect the state that is current when their window
//! opens (stricter than a check at happenings only: a plan found is valid,
//! but one that relies on a violation between happenings is not found).
//! `always-within` needs a clock per triggering state and is refused by name.
//!
//! # Preferences
//! Soft constraints ([`Task::preferences`], from constraint and goal
//! preferences) get the same monitors, but never prune: a failed check sets
//! a violation flag (a conditional effect of every happening) instead of
//! blocking the step, and the final formula with the flag absent becomes a
//! [`SoftGoal`] whose weight the plan's metric adds when it is false in the
//! final state. `always-within` preferences, and all of them when monitors
//! would exceed [`MONITOR_BUDGET`], go to [`Task::trajectory_preferences`],
//! valued on the replayed plan ([`trajectory`]). Every formula of a constraint or preference reads its
//! comparisons with VAL's tolerance ([`val_tolerant`]).

use crate::search::limits::{LimitHit, Watch};
use crate::task::*;
use indexmap::IndexMap;
use pddl::Symbol;

/// The separation ε of ordered happenings in the schedule (one tick): a monitor's timed
/// literal one tick after a deadline still sees a state made at the deadline.
fn tick() -> f64 {
    crate::schedule::to_units(crate::schedule::EPSILON)
}

/// The tolerance VAL (run with `-t 0.001`, as every figure here is) and
/// the validator give numeric comparisons: `x > y` holds when
/// `x > y - 0.001`, `x = y` when `|x - y| < 0.001`. Constraints and
/// preferences read their comparisons this way, so that what they see is
/// what VAL sees (`(> (f) 0)` holds where `f` is 0); the hard conditions of
/// actions and the goal keep the planner's strict reading, which is safe.
pub const VAL_TOLERANCE: f64 = 0.001;

/// `f` with its numeric comparisons read as VAL reads them (see
/// [`VAL_TOLERANCE`]).
pub fn val_tolerant(f: &Formula) -> Formula {
    let shifted = |n: &NumCond, by: f64, op: CompOp| {
        let mut expr = n.expr.clone();
        expr.constant += by;
        Formula::Num(NumCond { expr, op })
    };
    match f {
        Formula::Num(n) => match n.op {
            CompOp::Gt | CompOp::Ge => shifted(n, VAL_TOLERANCE, n.op),
            CompOp::Lt | CompOp::Le => shifted(n, -VAL_TOLERANCE, n.op),
            CompOp::Eq => Formula::and(vec![
                shifted(n, VAL_TOLERANCE, CompOp::Gt),
                shifted(n, -VAL_TOLERANCE, CompOp::Lt),
            ]),
        },
        Formula::And(v) => Formula::and(v.iter().map(val_tolerant).collect()),
        Formula::Or(v) => Formula::or(v.iter().map(val_tolerant).collect()),
        other => other.clone(),
    }
}

/// `c` with every formula read as VAL reads it.
fn tolerant_constraint(c: &Constraint) -> Constraint {
    let t = val_tolerant;
    match c {
        Constraint::AtEnd(f) => Constraint::AtEnd(t(f)),
        Constraint::Always(f) => Constraint::Always(t(f)),
        Constraint::Sometime(f) => Constraint::Sometime(t(f)),
        Constraint::Within(d, f) => Constraint::Within(*d, t(f)),
        Constraint::AtMostOnce(f) => Constraint::AtMostOnce(t(f)),
        Constraint::SometimeAfter(a, b) => Constraint::SometimeAfter(t(a), t(b)),
        Constraint::SometimeBefore(a, b) => Constraint::SometimeBefore(t(a), t(b)),
        Constraint::AlwaysWithin(d, a, b) => Constraint::AlwaysWithin(*d, t(a), t(b)),
        Constraint::HoldDuring(t0, t1, f) => Constraint::HoldDuring(*t0, *t1, t(f)),
        Constraint::HoldAfter(d, f) => Constraint::HoldAfter(*d, t(f)),
    }
}

/// The most conditional effects (soft preference instances times snap
/// actions and timed events) the compilation spends on monitoring
/// preferences; beyond it, every preference is judged on the replayed
/// trajectory instead ([`trajectory`]). Monitors let the search tell
/// histories apart, but each is a conditional effect of every happening,
/// which the relaxation pays for in every state: on the 2006 preference
/// sets (35 to 1,200 instances over hundreds of actions) they slowed state
/// evaluation a hundredfold.
pub const MONITOR_BUDGET: usize = 4_000;

/// A constraint the compilation cannot express.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompileError {
    #[error("PDDL3 `{0}` constraints are not supported by the planner yet")]
    Unsupported(&'static str),
    #[error("the constraint {0} can never be satisfied")]
    Unsatisfiable(String),
    /// The deadline passed (or the cancel token was raised) while compiling.
    #[error("{} while compiling the PDDL3 constraints", limit_words(*.0))]
    Limit(LimitHit),
}

fn limit_words(hit: LimitHit) -> &'static str {
    match hit {
        LimitHit::Time => "the time limit was reached",
        LimitHit::Memory => "the memory limit was reached",
        LimitHit::Interrupted => "the run was interrupted",
    }
}

/// What the compilation adds for one constraint.
#[derive(Default)]
struct Monitor {
    /// (condition read before a happening, facts added, facts deleted).
    updates: Vec<(Formula, Vec<FactId>, Vec<FactId>)>,
    check: Option<Formula>,
    fin: Option<Formula>,
    /// (time, facts added, facts deleted) by timed literals.
    timed: Vec<(f64, Vec<FactId>, Vec<FactId>)>,
    /// Monitor facts true initially.
    init: Vec<FactId>,
}

/// The negation of `f`, in negation normal form.
pub fn negate(f: &Formula) -> Formula {
    match f {
        Formula::True => Formula::False,
        Formula::False => Formula::True,
        Formula::Fact(p) => Formula::NotFact(*p),
        Formula::NotFact(p) => Formula::Fact(*p),
        Formula::Num(n) => {
            let flip = |op| {
                Formula::Num(NumCond {
                    expr: n.expr.clone(),
                    op,
                })
            };
            match n.op {
                CompOp::Lt => flip(CompOp::Ge),
                CompOp::Le => flip(CompOp::Gt),
                CompOp::Gt => flip(CompOp::Le),
                CompOp::Ge => flip(CompOp::Lt),
                CompOp::Eq => Formula::Or(vec![flip(CompOp::Lt), flip(CompOp::Gt)]),
            }
        }
        Formula::And(v) => Formula::or(v.iter().map(negate).collect()),
        Formula::Or(v) => Formula::and(v.iter().map(negate).collect()),
    }
}

/// Adds `f` to a conjunction, as literals where it is made of literals.
fn require(c: &mut Condition, f: Formula) {
    match f {
        Formula::True => {}
        Formula::Fact(p) => c.pos.push(p),
        Formula::NotFact(p) => c.neg.push(p),
        Formula::Num(n) => c.num.push(n),
        Formula::And(v) => v.into_iter().for_each(|g| require(c, g)),
        f => c.complex.push(f),
    }
}

fn as_condition(f: Formula) -> Condition {
    let mut c = Condition::default();
    require(&mut c, f);
    c
}

/// New facts of the compilation, named `(tplan-<kind>-<constraint>)`.
struct Facts<'t> {
    task: &'t mut Task,
}

impl Facts<'_> {
    fn new_fact(&mut self, kind: &str, k: usize) -> FactId {
        let id = FactId(self.task.facts.len() as u32);
        let head = format!("tplan-{kind}-{k}");
        self.task.facts.push(Fact {
            name: format!("({head})"),
            derived: false,
        });
        self.task.fact_index.insert(
            GroundKey {
                head: Symbol::intern(&head),
                args: Vec::new(),
            },
            id,
        );
        id
    }
}

fn monitor(c: &Constraint, k: usize, facts: &mut Facts<'_>) -> Result<Monitor, CompileError> {
    let mut m = Monitor::default();
    match c {
        Constraint::AtEnd(f) => m.fin = Some(f.clone()),
        Constraint::Always(f) => {
            m.check = Some(f.clone());
            m.fin = Some(f.clone());
        }
        Constraint::Sometime(f) => {
            let seen = facts.new_fact("seen", k);
            m.updates.push((f.clone(), vec![seen], vec![]));
            m.fin = Some(Formula::or(vec![Formula::Fact(seen), f.clone()]));
        }
        Constraint::Within(t, f) => {
            let seen = facts.new_fact("seen", k);
            let open = facts.new_fact("open", k);
            m.init.push(open);
            // A state made at t still counts: `open` closes one tick later.
            m.timed.push((t + tick(), vec![], vec![open]));
            m.updates.push((
                Formula::and(vec![f.clone(), Formula::Fact(open)]),
                vec![seen],
                vec![],
            ));
            m.fin = Some(Formula::or(vec![
                Formula::Fact(seen),
                Formula::and(vec![f.clone(), Formula::Fact(open)]),
            ]));
        }
        Constraint::AtMostOnce(f) => {
            let was = facts.new_fact("was", k);
            let ended = facts.new_fact("ended", k);
            m.updates.push((f.clone(), vec![was], vec![]));
            m.updates.push((
                Formula::and(vec![negate(f), Formula::Fact(was)]),
                vec![ended],
                vec![],
            ));
            let ok = Formula::or(vec![negate(f), Formula::NotFact(ended)]);
            m.check = Some(ok.clone());
            m.fin = Some(ok);
        }
        Constraint::SometimeAfter(a, b) => {
            let pending = facts.new_fact("pending", k);
            m.updates.push((
                Formula::and(vec![a.clone(), negate(b)]),
                vec![pending],
                vec![],
            ));
            m.updates.push((b.clone(), vec![], vec![pending]));
            // The last state: ψ there answers every pending φ, and without
            // it nothing may be pending, nor φ hold.
            m.fin = Some(Formula::or(vec![
                b.clone(),
                Formula::and(vec![Formula::NotFact(pending), negate(a)]),
            ]));
        }
        Constraint::SometimeBefore(a, b) => {
            let had = facts.new_fact("had", k);
            m.updates.push((b.clone(), vec![had], vec![]));
            let ok = Formula::or(vec![negate(a), Formula::Fact(had)]);
            m.check = Some(ok.clone());
            m.fin = Some(ok);
        }
        Constraint::HoldDuring(t0, t1, f) => {
            if t1 <= t0 {
                return Ok(m);
            }
            let inside = facts.new_fact("in", k);
            if *t0 <= 0.0 {
                m.init.push(inside);
            } else {
                m.timed.push((*t0, vec![inside], vec![]));
            }
            m.timed.push((*t1, vec![], vec![inside]));
            let ok = Formula::or(vec![Formula::NotFact(inside), f.clone()]);
            m.check = Some(ok.clone());
            m.fin = Some(ok);
        }
        Constraint::HoldAfter(t, f) => {
            let inside = facts.new_fact("in", k);
            // "Strictly after t": the window opens one tick after t.
            m.timed.push((t + tick(), vec![inside], vec![]));
            let ok = Formula::or(vec![Formula::NotFact(inside), f.clone()]);
            m.check = Some(ok.clone());
            m.fin = Some(ok);
        }
        Constraint::AlwaysWithin(..) => return Err(CompileError::Unsupported("always-within")),
    }
    Ok(m)
}

/// `task` with its constraints and preferences compiled away (see the
/// module docs). A task without either comes back unchanged.
pub fn compile(task: &Task) -> Result<Task, CompileError> {
    compile_watched(task, &Watch::unlimited())
}

/// [`compile`] under the limits of `watch`, polled every 1,024 actions while
/// the task is copied, once per constraint and preference while their
/// monitors are built, and once per action and per timed event while they
/// receive the monitors (each one a copy of every monitor's formulas, which
/// on large constraint sets is megabytes per action): a passed deadline or a
/// raised cancel token ends it with [`CompileError::Limit`]. The partial task
/// is freed on another thread, so that the caller gets the error at once.
pub fn compile_watched(task: &Task, watch: &Watch) -> Result<Task, CompileError> {
    compile_with_budget(task, watch, MONITOR_BUDGET)
}

/// [`compile_watched`] with `monitor_budget` in place of [`MONITOR_BUDGET`]
/// (0: every preference judged on the replayed trajectory).
pub fn compile_with_budget(
    task: &Task,
    watch: &Watch,
    monitor_budget: usize,
) -> Result<Task, CompileError> {
    let mut out = clone_watched(task, watch)?;
    let result = compile_into(task, &mut out, watch, monitor_budget);
    match result {
        Ok(()) => Ok(out),
        Err(e) => {
            crate::dispose::in_background(out);
            Err(e)
        }
    }
}

/// A copy of `task`, polling `watch` between actions: copying a task of a
/// million actions takes longer than the 0.1 s a limit may be overrun by.
fn clone_watched(task: &Task, watch: &Watch) -> Result<Task, CompileError> {
    let Task {
        domain_name,
        problem_name,
        facts,
        vars,
        init,
        actions,
        timeline,
        axiom_strata,
        goal,
        constraints,
        preferences,
        soft_goals,
        trajectory_preferences,
        metric,
        mentions,
        fact_index,
        var_index,
    } = task;
    let mut copied = Vec::with_capacity(actions.len());
    for (k, a) in actions.iter().enumerate() {
        if k % 1024 == 0 {
            if let Some(hit) = watch.poll() {
                crate::dispose::in_background(copied);
                return Err(CompileError::Limit(hit));
            }
        }
        copied.push(a.clone());
    }
    if let Some(hit) = watch.poll() {
        crate::dispose::in_background(copied);
        return Err(CompileError::Limit(hit));
    }
    Ok(Task {
        domain_name: domain_name.clone(),
        problem_name: problem_name.clone(),
        facts: facts.clone(),
        vars: vars.clone(),
        init: init.clone(),
        actions: copied,
        timeline: timeline.clone(),
        axiom_strata: axiom_strata.clone(),
        goal: goal.clone(),
        constraints: constraints.clone(),
        preferences: preferences.clone(),
        soft_goals: soft_goals.clone(),
        trajectory_preferences: trajectory_preferences.clone(),
        metric: metric.clone(),
        mentions: mentions.clone(),
        fact_index: fact_index.clone(),
        var_index: var_index.clone(),
    })
}

fn compile_into(
    task: &Task,
    out: &mut Task,
    watch: &Watch,
    monitor_budget: usize,
) -> Result<(), CompileError> {
    let stop = |watch: &Watch| match watch.poll() {
        Some(hit) => Err(CompileError::Limit(hit)),
        None => Ok(()),
    };
    out.constraints.clear();
    out.preferences.clear();
    if task.constraints.is_empty() && task.preferences.is_empty() {
        return Ok(());
    }
    let hard_count = task.constraints.len();
    let happenings = task.actions.len() + task.timeline.len();
    let monitored = task.preferences.len().saturating_mul(happenings) <= monitor_budget;
    let mut monitors = Vec::new();
    let mut soft = Vec::new();
    {
        let mut facts = Facts { task: out };
        for (k, c) in task.constraints.iter().enumerate() {
            stop(watch)?;
            monitors.push(monitor(&tolerant_constraint(c), k, &mut facts)?);
        }
        for (j, p) in task.preferences.iter().enumerate() {
            stop(watch)?;
            let p = &Preference {
                constraint: tolerant_constraint(&p.constraint),
                ..p.clone()
            };
            if !monitored || matches!(p.constraint, Constraint::AlwaysWithin(..)) {
                if task.actions.iter().any(|a| !a.continuous.is_empty()) {
                    return Err(CompileError::Unsupported(
                        "PDDL3 preferences judged on the trajectory (always-within, or too many to monitor) with continuous effects",
                    ));
                }
                facts.task.trajectory_preferences.push(p.clone());
                continue;
            }
            soft.push(soft_monitor(p, hard_count + j, &mut facts)?);
        }
    }
    for c in &task.constraints {
        if decided_false(c) {
            return Err(CompileError::Unsatisfiable(task.constraint_to_string(c)));
        }
    }
    let updates: Vec<ConditionalEffect> = monitors
        .iter()
        .chain(soft.iter().map(|s| &s.monitor))
        .flat_map(|m| &m.updates)
        .filter(|(f, _, _)| *f != Formula::False)
        .map(|(f, add, del)| ConditionalEffect {
            cond: as_condition(f.clone()),
            add: add.as_slice().into(),
            del: del.as_slice().into(),
            num: ThinVec::new(),
        })
        .chain(soft.iter().filter_map(|s| s.flag.clone()))
        .collect();
    let check = Formula::and(monitors.iter().filter_map(|m| m.check.clone()).collect());
    // Timed events cannot have conditions: one that sees the check false
    // records it in `violated`, which every later step and the goal forbid.
    let needs_violated = check != Formula::True && !out.timeline.is_empty();
    let violated = needs_violated.then(|| Facts { task: out }.new_fact("violated", 0));
    let mut check_cond = as_condition(check.clone());
    if let Some(v) = violated {
        check_cond.neg.push(v);
    }
    for a in &mut out.actions {
        stop(watch)?;
        extend_condition(&mut a.start_cond, &check_cond);
        a.start_eff.conditional.extend(updates.iter().cloned());
        if a.durative {
            extend_condition(&mut a.end_cond, &check_cond);
            a.end_eff.conditional.extend(updates.iter().cloned());
        }
    }
    // Timed literals of the monitors, merged into the timeline by time.
    let mut by_time: IndexMap<u64, (f64, Vec<FactId>, Vec<FactId>)> = IndexMap::new();
    for (t, add, del) in monitors
        .iter()
        .chain(soft.iter().map(|s| &s.monitor))
        .flat_map(|m| &m.timed)
    {
        let e = by_time.entry(t.to_bits()).or_insert((*t, vec![], vec![]));
        e.1.extend(add);
        e.2.extend(del);
    }
    for (_, (t, add, del)) in by_time {
        match out
            .timeline
            .iter_mut()
            .find(|ev| (ev.time - t).abs() < 1e-9)
        {
            Some(ev) => {
                ev.effects.add.extend(add);
                ev.effects.del.extend(del);
            }
            None => out.timeline.push(TimedEvent {
                time: t,
                effects: Effects {
                    add: add.into(),
                    del: del.into(),
                    ..Effects::default()
                },
            }),
        }
    }
    out.timeline.sort_by(|a, b| a.time.total_cmp(&b.time));
    for ev in &mut out.timeline {
        stop(watch)?;
        ev.effects.conditional.extend(updates.iter().cloned());
        if let Some(v) = violated {
            ev.effects.conditional.push(ConditionalEffect {
                cond: as_condition(negate(&check)),
                add: FactList::from([v]),
                del: FactList::new(),
                num: ThinVec::new(),
            });
        }
        ev.effects.add.sort_unstable();
        ev.effects.add.dedup();
        ev.effects.del.sort_unstable();
        ev.effects.del.dedup();
    }
    let fin = Formula::and(monitors.iter().filter_map(|m| m.fin.clone()).collect());
    require(&mut out.goal, fin);
    if let Some(v) = violated {
        out.goal.neg.push(v);
    }
    for m in monitors.iter().chain(soft.iter().map(|s| &s.monitor)) {
        out.init.extend(&m.init);
    }
    out.init.sort_unstable();
    out.init.dedup();
    out.soft_goals.extend(soft.into_iter().map(|s| s.goal));
    Ok(())
}

/// A preference's monitor made soft: its check, instead of pruning, sets a
/// flag (a conditional effect of every happening) and its final formula
/// is a soft goal, together with the flag's absence.
struct SoftMonitor {
    monitor: Monitor,
    /// `when ¬check: add violated` (`None` without a check).
    flag: Option<ConditionalEffect>,
    goal: SoftGoal,
}

fn soft_monitor(
    p: &Preference,
    k: usize,
    facts: &mut Facts<'_>,
) -> Result<SoftMonitor, CompileError> {
    let mut monitor = monitor(&p.constraint, k, facts)?;
    let mut holds = vec![monitor.fin.take().unwrap_or(Formula::True)];
    let flag = match monitor.check.take() {
        Some(check) if check != Formula::True => {
            let v = facts.new_fact("violated", k);
            holds.push(Formula::NotFact(v));
            Some(ConditionalEffect {
                cond: as_condition(negate(&check)),
                add: FactList::from([v]),
                del: FactList::new(),
                num: ThinVec::new(),
            })
        }
        _ => None,
    };
    Ok(SoftMonitor {
        monitor,
        flag,
        goal: SoftGoal {
            name: p.name.clone(),
            weight: p.weight,
            holds: Formula::and(holds),
        },
    })
}

/// True for a constraint no trajectory satisfies, whatever the plan.
fn decided_false(c: &Constraint) -> bool {
    match c {
        Constraint::AtEnd(f)
        | Constraint::Always(f)
        | Constraint::Sometime(f)
        | Constraint::Within(_, f) => *f == Formula::False,
        Constraint::SometimeBefore(a, b) => *a == Formula::True && *b == Formula::False,
        Constraint::SometimeAfter(a, b) => *a == Formula::True && *b == Formula::False,
        _ => false,
    }
}

fn extend_condition(c: &mut Condition, extra: &Condition) {
    c.pos.extend(extra.pos.iter().copied());
    c.neg.extend(extra.neg.iter().copied());
    c.num.extend(extra.num.iter().cloned());
    c.complex.extend(extra.complex.iter().cloned());
    c.pos.sort_unstable();
    c.pos.dedup();
    c.neg.sort_unstable();
    c.neg.dedup();
}

pub mod trajectory;

#[cfg(test)]
mod tests;
