//! The compilation against a reference: an independent reading of each
//! constraint over the state trajectory (as the validator reads it), on
//! random small tasks and random plans. The compiled task must accept a plan
//! exactly when the reference does (`hold-during` / `hold-after`: only
//! when, since the compilation is stricter there).

use super::*;
use proptest::prelude::*;

const N_FACTS: u32 = 3;

fn fact(name: &str) -> Fact {
    Fact {
        name: name.into(),
        derived: false,
    }
}

/// Instantaneous action `k`: adds and deletes the given facts.
fn action(k: usize, add: &[u32], del: &[u32]) -> GroundAction {
    GroundAction {
        schema: Symbol::intern(&format!("a{k}")),
        args: vec![].into(),
        durative: false,
        start_cond: Condition::default(),
        start_eff: Effects {
            add: add.iter().map(|&f| FactId(f)).collect(),
            del: del.iter().map(|&f| FactId(f)).collect(),
            ..Effects::default()
        },
        inv: Condition::default(),
        end_cond: Condition::default(),
        end_eff: Effects::default(),
        duration: DurationBounds::default(),
        continuous: vec![].into(),
    }
}

/// Facts 0..3; one action adding and one deleting each fact; an event
/// at 2.5 toggling fact 2 on.
fn base(init: &[u32]) -> Task {
    let mut actions = Vec::new();
    for f in 0..N_FACTS {
        actions.push(action(actions.len(), &[f], &[]));
        actions.push(action(actions.len(), &[], &[f]));
    }
    let mut t = Task {
        facts: (0..N_FACTS).map(|f| fact(&format!("(f{f})"))).collect(),
        init: init.iter().map(|&f| FactId(f)).collect(),
        actions,
        timeline: vec![TimedEvent {
            time: 2.5,
            effects: Effects {
                add: vec![FactId(2)].into(),
                ..Effects::default()
            },
        }],
        ..Task::default()
    };
    for f in 0..N_FACTS {
        t.fact_index.insert(
            GroundKey {
                head: Symbol::intern(&format!("f{f}")),
                args: vec![],
            },
            FactId(f),
        );
    }
    t
}

type Facts0 = std::collections::BTreeSet<FactId>;

fn eval(f: &Formula, s: &Facts0) -> bool {
    match f {
        Formula::True => true,
        Formula::False => false,
        Formula::Fact(p) => s.contains(p),
        Formula::NotFact(p) => !s.contains(p),
        Formula::Num(_) => unreachable!("no numbers in these tests"),
        Formula::And(v) => v.iter().all(|g| eval(g, s)),
        Formula::Or(v) => v.iter().any(|g| eval(g, s)),
    }
}

fn holds(c: &Condition, s: &Facts0) -> bool {
    c.pos.iter().all(|p| s.contains(p))
        && c.neg.iter().all(|p| !s.contains(p))
        && c.complex.iter().all(|f| eval(f, s))
}

fn apply(e: &Effects, s: &mut Facts0) {
    let pre = s.clone();
    let fired: Vec<&ConditionalEffect> = e
        .conditional
        .iter()
        .filter(|c| holds(&c.cond, &pre))
        .collect();
    for f in e.del.iter().chain(fired.iter().flat_map(|c| &c.del)) {
        s.remove(f);
    }
    for f in e.add.iter().chain(fired.iter().flat_map(|c| &c.add)) {
        s.insert(*f);
    }
}

/// Runs instantaneous `plan` (time, action), events interleaved by time;
/// returns the trajectory (time, state) or `None` when a step is inapplicable.
fn run(t: &Task, plan: &[(f64, usize)]) -> Option<Vec<(f64, Facts0)>> {
    let mut s: Facts0 = t.init.iter().copied().collect();
    let mut traj = vec![(0.0, s.clone())];
    let mut ev = 0;
    for &(time, a) in plan {
        while ev < t.timeline.len() && t.timeline[ev].time < time {
            apply(&t.timeline[ev].effects, &mut s);
            traj.push((t.timeline[ev].time, s.clone()));
            ev += 1;
        }
        let act = &t.actions[a];
        if !holds(&act.start_cond, &s) {
            return None;
        }
        apply(&act.start_eff, &mut s);
        traj.push((time, s.clone()));
    }
    while ev < t.timeline.len() {
        apply(&t.timeline[ev].effects, &mut s);
        traj.push((t.timeline[ev].time, s.clone()));
        ev += 1;
    }
    Some(traj)
}

/// The compiled task accepts `plan`.
fn accepts(compiled: &Task, plan: &[(f64, usize)]) -> bool {
    run(compiled, plan).is_some_and(|traj| holds(&compiled.goal, &traj.last().unwrap().1))
}

/// The constraint holds over the trajectory (the validator's reading).
fn reference(c: &Constraint, traj: &[(f64, Facts0)]) -> bool {
    let v = |f: &Formula, s: &Facts0| eval(f, s);
    match c {
        Constraint::AtEnd(f) => v(f, &traj.last().unwrap().1),
        Constraint::Always(f) => traj.iter().all(|(_, s)| v(f, s)),
        Constraint::Sometime(f) => traj.iter().any(|(_, s)| v(f, s)),
        Constraint::Within(d, f) => traj.iter().any(|(t, s)| *t <= *d && v(f, s)),
        Constraint::AtMostOnce(f) => {
            let mut rises = 0;
            let mut was = false;
            for (_, s) in traj {
                let now = v(f, s);
                if now && !was {
                    rises += 1;
                }
                was = now;
            }
            rises <= 1
        }
        Constraint::SometimeAfter(a, b) => traj
            .iter()
            .enumerate()
            .all(|(i, (_, s))| !v(a, s) || traj[i..].iter().any(|(_, s2)| v(b, s2))),
        Constraint::SometimeBefore(a, b) => traj
            .iter()
            .enumerate()
            .all(|(i, (_, s))| !v(a, s) || traj[..i].iter().any(|(_, s0)| v(b, s0))),
        Constraint::HoldDuring(t0, t1, f) => traj
            .iter()
            .filter(|(t, _)| *t >= *t0 && *t < *t1)
            .all(|(_, s)| v(f, s)),
        Constraint::HoldAfter(t0, f) => traj.iter().filter(|(t, _)| *t > *t0).all(|(_, s)| v(f, s)),
        Constraint::AlwaysWithin(..) => unreachable!("refused"),
    }
}

fn literal() -> impl Strategy<Value = Formula> {
    (0..N_FACTS, any::<bool>()).prop_map(|(f, pos)| {
        if pos {
            Formula::Fact(FactId(f))
        } else {
            Formula::NotFact(FactId(f))
        }
    })
}

fn formula() -> impl Strategy<Value = Formula> {
    prop_oneof![
        3 => literal(),
        1 => (literal(), literal()).prop_map(|(a, b)| Formula::And(vec![a, b])),
        1 => (literal(), literal()).prop_map(|(a, b)| Formula::Or(vec![a, b])),
    ]
}

fn constraint() -> impl Strategy<Value = Constraint> {
    let time = (0u32..8).prop_map(|x| x as f64 * 0.5);
    prop_oneof![
        formula().prop_map(Constraint::AtEnd),
        formula().prop_map(Constraint::Always),
        formula().prop_map(Constraint::Sometime),
        (time.clone(), formula()).prop_map(|(t, f)| Constraint::Within(t, f)),
        formula().prop_map(Constraint::AtMostOnce),
        (formula(), formula()).prop_map(|(a, b)| Constraint::SometimeAfter(a, b)),
        (formula(), formula()).prop_map(|(a, b)| Constraint::SometimeBefore(a, b)),
        (time.clone(), time.clone(), formula())
            .prop_map(|(a, b, f)| Constraint::HoldDuring(a, b, f)),
        (time, formula()).prop_map(|(t, f)| Constraint::HoldAfter(t, f)),
    ]
}

/// Plans: 0–5 steps at times 1, 2, 3, ... (the event at 2.5 falls between).
fn plan() -> impl Strategy<Value = Vec<(f64, usize)>> {
    proptest::collection::vec(0usize..(2 * N_FACTS as usize), 0..6).prop_map(|v| {
        v.into_iter()
            .enumerate()
            .map(|(i, a)| ((i + 1) as f64, a))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]
    #[test]
    fn compiled_task_accepts_exactly_the_plans_the_constraints_allow(
        init in proptest::collection::vec(0..N_FACTS, 0..3),
        cs in proptest::collection::vec(constraint(), 1..3),
        plan in plan(),
    ) {
        let mut task = base(&init);
        task.init.sort_unstable();
        task.init.dedup();
        task.constraints = cs.clone();
        let traj = run(&task, &plan).expect("the base task has no conditions");
        let expected = cs.iter().all(|c| reference(c, &traj));
        let exact = !cs.iter().any(|c| matches!(c, Constraint::HoldDuring(..) | Constraint::HoldAfter(..)));
        match compile(&task) {
            Ok(compiled) => {
                prop_assert!(compiled.constraints.is_empty());
                let got = accepts(&compiled, &plan);
                if exact {
                    prop_assert_eq!(got, expected, "constraints {:?} plan {:?}", cs, plan);
                } else {
                    prop_assert!(!got || expected, "stricter, never looser: {:?} plan {:?}", cs, plan);
                }
            }
            Err(CompileError::Unsatisfiable(_)) => prop_assert!(!expected),
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

#[test]
fn always_within_is_refused_by_name() {
    let mut t = base(&[]);
    t.constraints = vec![Constraint::AlwaysWithin(
        3.0,
        Formula::Fact(FactId(0)),
        Formula::Fact(FactId(1)),
    )];
    let e = compile(&t).unwrap_err();
    assert!(e.to_string().contains("always-within"), "{e}");
}

#[test]
fn a_task_without_constraints_is_unchanged() {
    let t = base(&[0]);
    assert_eq!(compile(&t).unwrap(), t);
}

#[test]
fn monitor_facts_are_named_and_indexed() {
    let mut t = base(&[]);
    t.constraints = vec![Constraint::Within(2.0, Formula::Fact(FactId(1)))];
    let c = compile(&t).unwrap();
    assert_eq!(c.facts.len(), 5);
    assert_eq!(c.fact_id("tplan-seen-0", &[]), Some(FactId(3)));
    assert_eq!(c.fact_id("tplan-open-0", &[]), Some(FactId(4)));
    assert!(c.init.contains(&FactId(4)));
    // The deadline is a timed literal one tick after 2, before the base event at 2.5.
    assert!((c.timeline[0].time - 2.001).abs() < 1e-12);
    assert_eq!(c.timeline[0].effects.del, vec![FactId(4)]);
}

#[test]
fn a_constraint_decided_false_is_unsatisfiable_and_named() {
    let mut t = base(&[]);
    t.constraints = vec![Constraint::Sometime(Formula::False)];
    let e = compile(&t).unwrap_err();
    assert_eq!(
        e,
        CompileError::Unsatisfiable("(sometime false)".into()),
        "{e}"
    );
}
