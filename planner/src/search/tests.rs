//! Successor-generation tests on hand-built tasks: ordering constraints,
//! overlap of independent actions, invariant protection, timed events.
//! (Whole plans are tested end to end, with the validator, in tests/solve_features.rs.)

use super::snap::SnapTable;
use super::state::State;
use super::successor::{Snap, Successors};
use crate::heuristic::{Relaxation, Trpg};
use crate::schedule::Ticks;
use crate::task::*;

fn fact(name: &str) -> Fact {
    Fact {
        name: name.into(),
        derived: false,
    }
}

fn cond(pos: &[u32], neg: &[u32]) -> Condition {
    Condition {
        pos: pos.iter().map(|&f| FactId(f)).collect(),
        neg: neg.iter().map(|&f| FactId(f)).collect(),
        ..Condition::default()
    }
}

fn eff(add: &[u32], del: &[u32]) -> Effects {
    Effects {
        add: add.iter().map(|&f| FactId(f)).collect(),
        del: del.iter().map(|&f| FactId(f)).collect(),
        ..Effects::default()
    }
}

fn durative(
    name: &str,
    d: f64,
    start: (Condition, Effects),
    inv: Condition,
    end: (Condition, Effects),
) -> GroundAction {
    GroundAction {
        schema: pddl::Symbol::intern(name),
        args: vec![].into(),
        durative: true,
        start_cond: start.0,
        start_eff: start.1,
        inv,
        end_cond: end.0,
        end_eff: end.1,
        duration: DurationBounds {
            min: vec![LinExpr::constant(d)].into(),
            max: vec![LinExpr::constant(d)].into(),
        },
        continuous: vec![].into(),
    }
}

fn apply(succ: &Successors<'_>, s: &State, snap: Snap) -> State {
    succ.apply(s, snap)
        .unwrap_or_else(|| panic!("{snap:?} does not apply"))
}

fn last_time(s: &State) -> Ticks {
    s.stn.earliest(s.stn.len() as u32 - 1)
}

/// Facts: 0 free-a, 1 free-b, 2 done-a, 3 done-b, 4 shared.
fn two_jobs() -> Task {
    Task {
        facts: ["free-a", "free-b", "done-a", "done-b", "shared"]
            .iter()
            .map(|n| fact(n))
            .collect(),
        init: vec![FactId(0), FactId(1), FactId(4)],
        actions: vec![
            durative(
                "a",
                5.0,
                (cond(&[0], &[]), eff(&[], &[0])),
                cond(&[4], &[]),
                (cond(&[], &[]), eff(&[2], &[])),
            ),
            durative(
                "b",
                3.0,
                (cond(&[1], &[]), eff(&[], &[1])),
                cond(&[], &[]),
                (cond(&[], &[]), eff(&[3], &[])),
            ),
            // c deletes `shared`, which a's invariant needs.
            GroundAction {
                schema: pddl::Symbol::intern("c"),
                args: vec![].into(),
                durative: false,
                start_cond: cond(&[], &[]),
                start_eff: eff(&[], &[4]),
                inv: Condition::default(),
                end_cond: Condition::default(),
                end_eff: Effects::default(),
                duration: DurationBounds::default(),
                continuous: vec![].into(),
            },
        ],
        goal: cond(&[2, 3], &[]),
        ..Task::default()
    }
}

#[test]
fn independent_actions_overlap() {
    let task = two_jobs();
    let succ = Successors::new(SnapTable::new(&task).unwrap());
    let s0 = succ.initial();
    let s1 = apply(&succ, &s0, Snap::Start(ActionId(0)));
    let s2 = apply(&succ, &s1, Snap::Start(ActionId(1)));
    assert_eq!(last_time(&s2), 0, "b's start is unordered with a's");
    let s3 = apply(&succ, &s2, Snap::End(ActionId(1)));
    assert_eq!(last_time(&s3), 3000);
    let s4 = apply(&succ, &s3, Snap::End(ActionId(0)));
    assert_eq!(last_time(&s4), 5000);
    let done = succ.finish(&s4).expect("goal");
    assert_eq!(
        super::plan::Plan::from_state(&task, &done.state, &done.metric_values).makespan,
        5000
    );
}

#[test]
fn invariants_are_protected_and_deleters_wait_for_the_end() {
    let task = two_jobs();
    let succ = Successors::new(SnapTable::new(&task).unwrap());
    let s1 = apply(&succ, &succ.initial(), Snap::Start(ActionId(0)));
    assert!(
        succ.apply(&s1, Snap::Instant(ActionId(2))).is_none(),
        "c breaks a's invariant"
    );
    let s2 = apply(&succ, &s1, Snap::End(ActionId(0)));
    let s3 = apply(&succ, &s2, Snap::Instant(ActionId(2)));
    assert_eq!(
        last_time(&s3),
        5001,
        "c is ordered ε after a's end, which read `shared`"
    );
}

#[test]
fn self_overlap_is_refused_and_ends_need_starts() {
    let task = two_jobs();
    let succ = Successors::new(SnapTable::new(&task).unwrap());
    let s0 = succ.initial();
    assert!(succ.apply(&s0, Snap::End(ActionId(0))).is_none());
    let s1 = apply(&succ, &s0, Snap::Start(ActionId(0)));
    assert!(succ.apply(&s1, Snap::Start(ActionId(0))).is_none());
    let mut snaps = Vec::new();
    succ.applicable(&s1, &mut snaps);
    assert!(snaps.contains(&Snap::End(ActionId(0))));
    assert!(!snaps.contains(&Snap::Start(ActionId(0))));
}

/// Facts: 0 open, 1 done. A TIL deletes `open` at time 4; `work` (3 long)
/// needs `open` at its end.
fn deadline(til: f64, d: f64) -> Task {
    Task {
        facts: vec![fact("open"), fact("done")],
        init: vec![FactId(0)],
        actions: vec![durative(
            "work",
            d,
            (cond(&[], &[]), eff(&[], &[])),
            cond(&[], &[]),
            (cond(&[0], &[]), eff(&[1], &[])),
        )],
        timeline: vec![TimedEvent {
            time: til,
            effects: eff(&[], &[0]),
        }],
        goal: cond(&[1], &[]),
        ..Task::default()
    }
}

#[test]
fn steps_reading_what_a_future_event_changes_happen_before_it() {
    let ok = deadline(4.0, 3.0);
    let succ = Successors::new(SnapTable::new(&ok).unwrap());
    let s1 = apply(&succ, &succ.initial(), Snap::Start(ActionId(0)));
    let s2 = apply(&succ, &s1, Snap::End(ActionId(0)));
    let done = succ.finish(&s2).expect("the event happens after the plan");
    assert_eq!(done.state.next_event, 1);
    let late = deadline(2.0, 3.0);
    let succ = Successors::new(SnapTable::new(&late).unwrap());
    let s1 = apply(&succ, &succ.initial(), Snap::Start(ActionId(0)));
    assert!(
        succ.apply(&s1, Snap::End(ActionId(0))).is_none(),
        "the end cannot precede the TIL"
    );
    let after = apply(&succ, &s1, Snap::Event);
    assert!(
        succ.apply(&after, Snap::End(ActionId(0))).is_none(),
        "`open` is gone after the TIL"
    );
}

#[test]
fn relaxation_counts_snap_actions_and_detects_dead_ends() {
    let task = two_jobs();
    let trpg = Trpg::new(&task);
    let succ = Successors::new(SnapTable::new(&task).unwrap());
    let s0 = succ.initial();
    let e = trpg.estimate(&s0).unwrap();
    assert_eq!(e.h, 4, "two starts and two ends");
    assert_eq!(
        e.helpful,
        vec![Snap::Start(ActionId(0)), Snap::Start(ActionId(1))]
    );
    let s1 = apply(&succ, &s0, Snap::Start(ActionId(0)));
    assert_eq!(trpg.estimate(&s1).unwrap().h, 3);
    let late = deadline(2.0, 3.0);
    let trpg = Trpg::new(&late);
    let succ = Successors::new(SnapTable::new(&late).unwrap());
    let after = apply(&succ, &succ.initial(), Snap::Event);
    assert!(trpg.estimate(&after).is_none(), "`open` can never return");
}

#[test]
fn numeric_goals_are_not_assumed() {
    // reward starts at 0; `earn` increases it by 1; goal reward > 0.
    let task = Task {
        facts: vec![fact("x")],
        vars: vec![NumVar {
            name: "(reward)".into(),
            init: Some(0.0),
        }],
        actions: vec![GroundAction {
            schema: pddl::Symbol::intern("earn"),
            args: vec![].into(),
            durative: false,
            start_cond: Condition::default(),
            start_eff: Effects {
                num: vec![NumEffect {
                    var: VarId(0),
                    op: AssignOp::Increase,
                    expr: LinExpr::constant(1.0),
                }]
                .into(),
                ..Effects::default()
            },
            inv: Condition::default(),
            end_cond: Condition::default(),
            end_eff: Effects::default(),
            duration: DurationBounds::default(),
            continuous: vec![].into(),
        }],
        goal: Condition {
            num: vec![NumCond {
                expr: LinExpr::var(VarId(0)),
                op: CompOp::Gt,
            }]
            .into(),
            ..Condition::default()
        },
        ..Task::default()
    };
    let succ = Successors::new(SnapTable::new(&task).unwrap());
    let s0 = succ.initial();
    assert!(succ.finish(&s0).is_none());
    let trpg = Trpg::new(&task);
    assert_eq!(trpg.estimate(&s0).unwrap().h, 1);
    let s1 = apply(&succ, &s0, Snap::Instant(ActionId(0)));
    assert!(succ.finish(&s1).is_some());
    assert_eq!(s1.values[0], Some(1.0));
}

#[test]
fn til_deadlines_make_late_actions_unreachable_in_the_relaxation() {
    // `open` goes at 2; `work` (3 long) needs it at its end: hopeless from
    // the start, but only the deadline-aware relaxation sees it.
    let late = deadline(2.0, 3.0);
    let succ = Successors::new(SnapTable::new(&late).unwrap());
    let s0 = succ.initial();
    let mut trpg = Trpg::new(&late);
    assert_eq!(trpg.relaxation(), Relaxation::Timed, "Auto: a TIL task");
    assert!(trpg.estimate(&s0).is_none(), "the timed graph sees the TIL");
    trpg.set_relaxation(Relaxation::Counting);
    assert!(
        trpg.estimate(&s0).is_some(),
        "plain relaxation ignores the TIL"
    );
    trpg.use_deadlines(true);
    assert!(trpg.estimate(&s0).is_none(), "work cannot end by time 2");
    // With time to spare the action stays in.
    let ok = deadline(4.0, 3.0);
    let succ = Successors::new(SnapTable::new(&ok).unwrap());
    let mut trpg = Trpg::new(&ok);
    trpg.use_deadlines(true);
    let s0 = succ.initial();
    assert_eq!(trpg.estimate(&s0).map(|e| e.h), Some(2));
    // Started at 0, the end (at >= 3) still makes the deadline at 4.
    let s1 = apply(&succ, &s0, Snap::Start(ActionId(0)));
    assert_eq!(trpg.estimate(&s1).map(|e| e.h), Some(1));
}

/// `cheap` (cost 1, needs `ready`, which `prepare` gives) and `dear` (cost
/// 5, always applicable) both reach the goal; minimise the cost.
fn two_prices() -> Task {
    let cost = |c: f64| Effects {
        add: vec![FactId(1)].into(),
        num: vec![NumEffect {
            var: VarId(0),
            op: AssignOp::Increase,
            expr: LinExpr::constant(c),
        }]
        .into(),
        ..Effects::default()
    };
    let instant = |name: &str, pre: Condition, eff: Effects| GroundAction {
        schema: pddl::Symbol::intern(name),
        args: vec![].into(),
        durative: false,
        start_cond: pre,
        start_eff: eff,
        inv: Condition::default(),
        end_cond: Condition::default(),
        end_eff: Effects::default(),
        duration: DurationBounds::default(),
        continuous: vec![].into(),
    };
    Task {
        facts: vec![fact("ready"), fact("goal")],
        vars: vec![NumVar {
            name: "(total-cost)".into(),
            init: Some(0.0),
        }],
        actions: vec![
            instant("dear", cond(&[], &[]), cost(5.0)),
            instant("prepare", cond(&[], &[]), eff(&[0], &[])),
            instant("cheap", cond(&[0], &[]), cost(1.0)),
        ],
        goal: cond(&[1], &[]),
        metric: Some(Metric {
            direction: Optimization::Minimize,
            total_time: 0.0,
            expr: LinExpr::var(VarId(0)),
        }),
        ..Task::default()
    }
}

#[test]
fn anytime_improves_then_proves_optimality() {
    let task = two_prices();
    let mut seen = Vec::new();
    let r = super::solve_anytime(&task, &super::SearchOptions::default(), false, &mut |f| {
        seen.push(f.plan.metric)
    })
    .unwrap();
    assert_eq!(seen, vec![Some(5.0), Some(1.0)]);
    assert_eq!(r.plans.len(), 2);
    assert_eq!(r.stop, Some(super::Stop::Optimal));
    assert_eq!(r.best().and_then(|f| f.cost), Some(1.0));
    let names: Vec<&str> = r.plans[1]
        .plan
        .steps
        .iter()
        .map(|s| s.name.as_str())
        .collect();
    assert_eq!(names, vec!["(prepare)", "(cheap)"]);
    // --first: one plan, the old behaviour.
    let first =
        super::solve_anytime(&task, &super::SearchOptions::default(), true, &mut |_| {}).unwrap();
    assert_eq!(first.plans.len(), 1);
    assert_eq!(first.stop, Some(super::Stop::First));
    assert!(matches!(first.first, super::Outcome::Solved(_)));
}

#[test]
fn a_two_thread_portfolio_proves_the_same_optimum_every_time() {
    let task = two_prices();
    let opts = super::SearchOptions {
        threads: 2,
        ..super::SearchOptions::default()
    };
    for _ in 0..5 {
        let mut seen = Vec::new();
        let r = super::solve_anytime(&task, &opts, false, &mut |f| seen.push(f.cost)).unwrap();
        assert_eq!(r.stop, Some(super::Stop::Optimal));
        assert_eq!(r.best().and_then(|f| f.cost), Some(1.0));
        // Passed-on plans strictly improve and end with the best.
        assert!(seen.windows(2).all(|w| w[1] < w[0]), "{seen:?}");
        assert_eq!(seen.last().copied().flatten(), Some(1.0));
        let names: Vec<&str> = r
            .best()
            .unwrap()
            .plan
            .steps
            .iter()
            .map(|s| s.name.as_str())
            .collect();
        assert_eq!(names, vec!["(prepare)", "(cheap)"]);
    }
    let first = super::solve_anytime(&task, &opts, true, &mut |_| {}).unwrap();
    assert_eq!(first.plans.len(), 1);
    assert_eq!(first.stop, Some(super::Stop::First));
    // The lowest member's first plan wins: the same as one thread's.
    let single =
        super::solve_anytime(&task, &super::SearchOptions::default(), true, &mut |_| {}).unwrap();
    assert_eq!(first.plans[0].plan, single.plans[0].plan);
}
