//! The relaxations on hand-built tasks, seen through a hand-built
//! [`StateView`] (no search involved): timed events at their times,
//! durations on the layers, deadlines, the trace's write times, and numeric
//! effects bounded by their action's duration.

use super::view::{OpenStep, StateView, WriteVisitor};
use super::{Relaxation, Trpg};
use crate::schedule::Ticks;
use crate::step::Snap;
use crate::task::*;

/// A state given by hand: facts, values, open actions and the write time
/// of some facts.
#[derive(Default)]
struct Snapshot {
    words: Vec<u64>,
    values: Vec<Option<f64>>,
    next_event: u32,
    open: Vec<OpenStep>,
    /// (time, facts written), newest first.
    writes: Vec<(Ticks, Vec<FactId>)>,
}

impl Snapshot {
    fn initial(task: &Task) -> Snapshot {
        let mut words = vec![0u64; task.facts.len().div_ceil(64)];
        for f in &task.init {
            words[f.index() / 64] |= 1 << (f.index() % 64);
        }
        Snapshot {
            words,
            values: task.vars.iter().map(|v| v.init).collect(),
            ..Snapshot::default()
        }
    }
}

impl StateView for Snapshot {
    fn fact_words(&self) -> &[u64] {
        &self.words
    }
    fn values(&self) -> &[Option<f64>] {
        &self.values
    }
    fn next_event(&self) -> u32 {
        self.next_event
    }
    fn open_steps(&self, out: &mut Vec<OpenStep>) {
        out.extend(self.open.iter().copied());
    }
    fn visit_writes(&self, visit: &mut WriteVisitor<'_>) {
        for (t, facts) in &self.writes {
            visit(*t, facts, &[]);
        }
    }
}

fn fact(name: &str) -> Fact {
    Fact {
        name: name.into(),
        derived: false,
    }
}

fn facts<C: FromIterator<FactId>>(ids: &[u32]) -> C {
    ids.iter().map(|&f| FactId(f)).collect()
}

fn needs(pos: &[u32]) -> Condition {
    Condition {
        pos: facts(pos),
        ..Condition::default()
    }
}

/// A durative action of duration `d`: `start`/`end` conditions, `adds` at
/// its end, `reward += gain` at its end when `gain` is not 0.
fn job(name: &str, d: f64, start: &[u32], end: &[u32], adds: &[u32], gain: f64) -> GroundAction {
    let num = if gain != 0.0 {
        vec![NumEffect {
            var: VarId(0),
            op: AssignOp::Increase,
            expr: LinExpr::constant(gain),
        }]
    } else {
        vec![]
    };
    GroundAction {
        schema: pddl::Symbol::intern(name),
        args: vec![].into(),
        durative: true,
        start_cond: needs(start),
        start_eff: Effects::default(),
        inv: Condition::default(),
        end_cond: needs(end),
        end_eff: Effects {
            add: facts(adds),
            num: num.into(),
            ..Effects::default()
        },
        duration: DurationBounds {
            min: vec![LinExpr::constant(d)].into(),
            max: vec![LinExpr::constant(d)].into(),
        },
        continuous: vec![].into(),
    }
}

fn til(time: f64, add: &[u32], del: &[u32]) -> TimedEvent {
    TimedEvent {
        time,
        effects: Effects {
            add: facts(add),
            del: facts(del),
            ..Effects::default()
        },
    }
}

/// Facts: 0 `window`, 1 `done`. `work` (2 long) needs `window` at its
/// start and gives `done`; a TIL opens the window at 5.
fn late_window() -> Task {
    Task {
        facts: vec![fact("window"), fact("done")],
        actions: vec![job("work", 2.0, &[0], &[], &[1], 0.0)],
        timeline: vec![til(5.0, &[0], &[])],
        goal: needs(&[1]),
        ..Task::default()
    }
}

/// Facts: 0 `open` (true, a TIL deletes it at `close`), 1 `done`. `work`
/// (`d` long) needs `open` at its start and end and gives `done`.
fn closing(close: f64, d: f64) -> Task {
    Task {
        facts: vec![fact("open"), fact("done")],
        init: facts(&[0]),
        actions: vec![job("work", d, &[0], &[0], &[1], 0.0)],
        timeline: vec![til(close, &[], &[0])],
        goal: needs(&[1]),
        ..Task::default()
    }
}

fn timed(task: &Task) -> Trpg<'_> {
    let mut t = Trpg::new(task);
    t.set_relaxation(Relaxation::Timed);
    t
}

#[test]
fn auto_picks_the_timed_graph_for_timed_literals_without_timed_fluents() {
    let with = late_window();
    assert_eq!(Relaxation::Auto.for_task(&with), Relaxation::Timed);
    let without = Task {
        timeline: vec![],
        ..late_window()
    };
    assert_eq!(Relaxation::Auto.for_task(&without), Relaxation::Counting);
    let mut fluent = late_window();
    fluent.vars = vec![NumVar {
        name: "(worth)".into(),
        init: Some(0.0),
    }];
    fluent.timeline[0].effects.num = vec![NumEffect {
        var: VarId(0),
        op: AssignOp::Assign,
        expr: LinExpr::constant(1.0),
    }]
    .into();
    assert_eq!(
        Relaxation::Auto.for_task(&fluent),
        Relaxation::Counting,
        "timed fluents (UAV rewards): counting measured better"
    );
    assert_eq!(
        Relaxation::Counting.for_task(&with),
        Relaxation::Counting,
        "a forced choice stays"
    );
}

#[test]
fn timed_graph_waits_for_the_event_and_the_duration() {
    let task = late_window();
    let s0 = Snapshot::initial(&task);
    let mut counting = Trpg::new(&task);
    counting.set_relaxation(Relaxation::Counting);
    let c = counting.estimate(&s0).unwrap();
    assert_eq!((c.h, c.makespan), (2, None));
    let e = timed(&task).estimate(&s0).unwrap();
    assert_eq!(e.h, 2, "a start and its end; the event is free");
    // The window opens at 5 (usable ε later), work takes 2.
    let m = e.makespan.unwrap();
    assert!((m - 7.001).abs() < 1e-9, "makespan estimate {m}");
    assert_eq!(
        e.helpful,
        vec![Snap::Event],
        "only the event helps now: work cannot start before the window"
    );
}

#[test]
fn timed_graph_drops_actions_past_a_deadline() {
    let hopeless = closing(2.0, 3.0);
    let s0 = Snapshot::initial(&hopeless);
    let mut counting = Trpg::new(&hopeless);
    counting.set_relaxation(Relaxation::Counting);
    assert!(counting.estimate(&s0).is_some(), "time ignored");
    assert!(
        timed(&hopeless).estimate(&s0).is_none(),
        "work ends after 2"
    );
    let fine = closing(4.0, 3.0);
    let e = timed(&fine).estimate(&Snapshot::initial(&fine)).unwrap();
    assert_eq!(e.h, 2);
    assert_eq!(e.helpful, vec![Snap::Start(ActionId(0))]);
}

#[test]
fn facts_come_from_their_last_writer() {
    // `open` closes at 4 and work takes 3: fine from time 0, hopeless when
    // the plan so far wrote `open` at 2 (a new step reading it follows).
    let task = closing(4.0, 3.0);
    let mut s = Snapshot::initial(&task);
    assert!(timed(&task).estimate(&s).is_some());
    s.writes = vec![(2000, facts(&[0]))];
    assert!(timed(&task).estimate(&s).is_none());
}

#[test]
fn an_open_action_ends_after_its_minimum_duration() {
    // Started at 0.5 with 3 to go: its end at 3.5 makes the deadline at 4;
    // started at 1.5 it does not.
    let task = closing(4.0, 3.0);
    let mut s = Snapshot::initial(&task);
    s.open = vec![OpenStep {
        action: ActionId(0),
        start: 500,
        min_duration: 3000,
        duration: 3.0,
    }];
    let e = timed(&task).estimate(&s).unwrap();
    assert_eq!(e.h, 1, "the end alone");
    assert!((e.makespan.unwrap() - 3.5).abs() < 1e-9);
    s.open[0].start = 1500;
    assert!(timed(&task).estimate(&s).is_none());
}

#[test]
fn a_gain_waits_for_the_timed_fluent_that_makes_it_worth_something() {
    // `earn` (3 long) adds (worth) to reward at its end; a TIF sets worth
    // to 5 at 10. The earliest rewarding end is ε after 10, not at 12 (the
    // ends at 3, 6, 9 earn nothing and do not use up the action).
    let mut task = closing(100.0, 3.0);
    task.actions = vec![job("earn", 3.0, &[], &[], &[], 0.0)];
    task.actions[0].end_eff.num = vec![NumEffect {
        var: VarId(0),
        op: AssignOp::Increase,
        expr: LinExpr::var(VarId(1)),
    }]
    .into();
    task.vars = ["(reward)", "(worth)"]
        .iter()
        .map(|n| NumVar {
            name: (*n).into(),
            init: Some(0.0),
        })
        .collect();
    task.timeline = vec![TimedEvent {
        time: 10.0,
        effects: Effects {
            num: vec![NumEffect {
                var: VarId(1),
                op: AssignOp::Assign,
                expr: LinExpr::constant(5.0),
            }]
            .into(),
            ..Effects::default()
        },
    }];
    task.goal = Condition {
        num: vec![NumCond {
            expr: LinExpr {
                constant: -5.0,
                ..LinExpr::var(VarId(0))
            },
            op: CompOp::Ge,
        }]
        .into(),
        ..Condition::default()
    };
    let e = timed(&task).estimate(&Snapshot::initial(&task)).unwrap();
    let m = e.makespan.unwrap();
    assert!((m - 10.001).abs() < 1e-9, "makespan estimate {m}");
}

#[test]
fn durative_gains_accumulate_once_per_duration() {
    // `earn` (10 long) adds 1 to reward at its end while `open` holds;
    // `open` closes at 35: three ends fit (10, 20, 30), four do not.
    let mut task = closing(35.0, 10.0);
    task.actions = vec![job("earn", 10.0, &[], &[0], &[], 1.0)];
    task.vars = vec![NumVar {
        name: "(reward)".into(),
        init: Some(0.0),
    }];
    let goal = |at_least: f64| Condition {
        num: vec![NumCond {
            expr: LinExpr {
                constant: -at_least,
                ..LinExpr::var(VarId(0))
            },
            op: CompOp::Ge,
        }]
        .into(),
        ..Condition::default()
    };
    task.goal = goal(3.0);
    let s0 = Snapshot::initial(&task);
    let e = timed(&task).estimate(&s0).unwrap();
    assert_eq!(e.h, 4, "the end counted three times, its start once");
    assert!((e.makespan.unwrap() - 30.0).abs() < 1e-9);
    task.goal = goal(4.0);
    let s0 = Snapshot::initial(&task);
    assert!(
        timed(&task).estimate(&s0).is_none(),
        "a fourth end is too late"
    );
    let mut counting = Trpg::new(&task);
    counting.set_relaxation(Relaxation::Counting);
    assert!(counting.estimate(&s0).is_some(), "time ignored");
}

/// An instantaneous action: fact preconditions `pre`, numeric preconditions
/// `num`, adds, deletes and numeric effects.
fn step(
    name: &str,
    pre: &[u32],
    num: Vec<NumCond>,
    add: &[u32],
    eff: Vec<NumEffect>,
) -> GroundAction {
    GroundAction {
        schema: pddl::Symbol::intern(name),
        args: Default::default(),
        durative: false,
        start_cond: Condition {
            pos: facts(pre),
            num: num.into(),
            ..Condition::default()
        },
        start_eff: Effects {
            add: facts(add),
            num: eff.into(),
            ..Effects::default()
        },
        inv: Condition::default(),
        end_cond: Condition::default(),
        end_eff: Effects::default(),
        duration: DurationBounds::default(),
        continuous: Default::default(),
    }
}

/// `(energy) >= k`.
fn energy_at_least(k: f64) -> NumCond {
    NumCond {
        expr: LinExpr {
            constant: -k,
            ..LinExpr::var(VarId(0))
        },
        op: CompOp::Ge,
    }
}

fn energy_change(op: AssignOp, amount: f64) -> NumEffect {
    NumEffect {
        var: VarId(0),
        op,
        expr: LinExpr::constant(amount),
    }
}

/// Facts 0 `at-a` (true), 1 `at-b`, 2 `at-c`; `(energy)` starts at 10.
/// `move-ab` and `move-bc` each need 8 and spend 8; `recharge` (at `a`)
/// adds 20.
fn energy_task() -> Task {
    let mv = |name, from, to| {
        let spend = energy_change(AssignOp::Decrease, 8.0);
        step(
            name,
            &[from],
            vec![energy_at_least(8.0)],
            &[to],
            vec![spend],
        )
    };
    let recharge = step(
        "recharge",
        &[0],
        vec![],
        &[],
        vec![energy_change(AssignOp::Increase, 20.0)],
    );
    Task {
        facts: vec![fact("at-a"), fact("at-b"), fact("at-c")],
        init: facts(&[0]),
        actions: vec![mv("move-ab", 0, 1), mv("move-bc", 1, 2), recharge],
        goal: needs(&[2]),
        vars: vec![NumVar {
            name: "(energy)".into(),
            init: Some(10.0),
        }],
        ..Task::default()
    }
}

#[test]
fn the_relaxed_plan_pays_for_the_energy_it_spends() {
    let task = energy_task();
    let s0 = Snapshot::initial(&task);
    let mut trpg = Trpg::new(&task);
    trpg.use_resource_accounting(false);
    let plain = trpg.estimate(&s0).unwrap();
    assert_eq!(plain.h, 2, "the interval relaxation ignores the spending");
    trpg.use_resource_accounting(true);
    let e = trpg.estimate(&s0).unwrap();
    assert_eq!(e.h, 3, "two moves spend 16 of 10 units: one recharge");
    let recharge = Snap::Instant(ActionId(2));
    assert!(e.helpful.contains(&recharge), "{:?}", e.helpful);
    // With enough energy nothing is added.
    let mut rich = Snapshot::initial(&task);
    rich.values = vec![Some(16.0)];
    assert_eq!(trpg.estimate(&rich).unwrap().h, 2);
}

/// Two durative actions each needing `calibrated` (fact 0) over all and
/// deleting it at their end; fact 1 `done` is the goal.
fn shared_calibration() -> Task {
    let mut shoot = job("shoot", 5.0, &[0], &[], &[1], 0.0);
    shoot.inv = needs(&[0]);
    shoot.end_eff.del = facts(&[0]);
    let mut other = shoot.clone();
    other.schema = pddl::Symbol::intern("shoot-other");
    Task {
        facts: vec![fact("calibrated"), fact("done")],
        init: facts(&[0]),
        actions: vec![shoot, other],
        goal: needs(&[1]),
        ..Task::default()
    }
}

#[test]
fn open_actions_whose_ends_break_each_others_invariants_are_a_dead_end() {
    let task = shared_calibration();
    let open = |a: u32| OpenStep {
        action: ActionId(a),
        start: 0,
        min_duration: 5,
        duration: 5.0,
    };
    let trpg = Trpg::new(&task);
    let mut s = Snapshot::initial(&task);
    s.open = vec![open(0)];
    assert!(trpg.estimate(&s).is_some(), "one open action can end");
    s.open = vec![open(0), open(1)];
    assert!(
        trpg.estimate(&s).is_none(),
        "either end breaks the other's over-all condition"
    );
}
