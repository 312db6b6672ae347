//! The ground relaxed-reachability pass: the lifted fixpoint over-approximates
//! (it ignores conditions under quantifiers and disjunctions, and effects of
//! the end of an action whose end can never happen), so this pass computes
//! exact delete-relaxed reachability over the ground actions, axioms and
//! timed literals, counting unsatisfied conditions per trigger.
//!
//! Relaxation: negative literals and numeric conditions count as satisfiable;
//! a durative action's end needs its start plus its invariant and end
//! condition; a conditional effect needs its snap part and its condition.
//!
//! Layout (no allocation per action): the triggers of action `i` are
//! consecutive, from `first[i]`: its start, its start conditional effects,
//! then (durative only) its end at `ends[i]` and its end conditional effects;
//! the axioms' triggers follow all actions. A trigger's counter holds its
//! unreached positive condition facts plus one for the snap part it depends
//! on; the fact→trigger watch lists are one CSR array.

use super::{Deadline, GroundError};
use crate::task::{Axiom, Condition, FactId, Formula, GroundAction, Timeline};

const NONE: u32 = u32::MAX;

/// What is relaxed-reachable.
#[derive(Debug, Default)]
pub struct Refined {
    /// Per provisional fact: reachable?
    pub reached: Vec<bool>,
    /// Per trigger: did it fire?
    fired: Vec<bool>,
    /// Per action (and one past the last): its first trigger.
    first: Vec<u32>,
    /// Per action: its end trigger (`NONE` for an instantaneous action).
    ends: Vec<u32>,
}

fn slice(v: &[bool], from: u32, to: u32) -> &[bool] {
    v.get(from as usize..to as usize).unwrap_or(&[])
}

impl Refined {
    /// Can action `i` both start and end (instantaneous: be applied)?
    pub fn alive(&self, i: usize) -> bool {
        let fired = |t: u32| self.fired.get(t as usize).copied().unwrap_or(false);
        match (self.first.get(i), self.ends.get(i)) {
            (Some(&s), Some(&e)) => fired(s) && (e == NONE || fired(e)),
            _ => false,
        }
    }

    /// Which start conditional effects of action `i` can fire.
    pub fn start_ce(&self, i: usize) -> &[bool] {
        match (self.first.get(i), self.first.get(i + 1), self.ends.get(i)) {
            (Some(&s), Some(&next), Some(&e)) => {
                slice(&self.fired, s + 1, if e == NONE { next } else { e })
            }
            _ => &[],
        }
    }

    /// Which end conditional effects of action `i` can fire.
    pub fn end_ce(&self, i: usize) -> &[bool] {
        match (self.first.get(i + 1), self.ends.get(i)) {
            (Some(&next), Some(&e)) if e != NONE => slice(&self.fired, e + 1, next),
            _ => &[],
        }
    }

    /// Can axiom `i` fire?
    pub fn axiom(&self, i: usize) -> bool {
        let base = self.first.last().copied().unwrap_or(0) as usize;
        self.fired.get(base + i).copied().unwrap_or(false)
    }
}

/// Relaxed truth of a formula: negations and numeric conditions hold.
pub fn relaxed(f: &Formula, reached: &[bool]) -> bool {
    match f {
        Formula::True | Formula::NotFact(_) | Formula::Num(_) => true,
        Formula::False => false,
        Formula::Fact(x) => reached.get(x.index()).copied().unwrap_or(false),
        Formula::And(v) => v.iter().all(|g| relaxed(g, reached)),
        Formula::Or(v) => v.iter().any(|g| relaxed(g, reached)),
    }
}

/// The triggers, flat: built in one pass over the actions, so that the
/// fixpoint reads only these arrays (an action is touched once, when the
/// layout is built, instead of at every firing).
#[derive(Default)]
struct Trigs<'a> {
    /// Unsatisfied positive condition facts, plus one for the snap part a
    /// conditional effect or an end depends on.
    count: Vec<u32>,
    /// Firing trigger `t` enables (decrements) the triggers `t+1..en_hi[t]`.
    en_hi: Vec<u32>,
    /// `adds[add_off[t]..add_off[t+1]]`: the facts trigger `t` adds.
    add_off: Vec<u32>,
    adds: Vec<u32>,
    /// (fact, trigger) for every positive condition fact.
    edges: Vec<(u32, u32)>,
    /// Triggers with complex (disjunctive) conditions, in trigger order.
    complex: Vec<(u32, [Option<&'a Condition>; 2])>,
}

impl<'a> Trigs<'a> {
    fn push(
        &mut self,
        conds: [Option<&'a Condition>; 2],
        adds: &[FactId],
        dep: u32,
        en_hi: u32,
        n_facts: usize,
    ) -> Result<(), GroundError> {
        let t = u32_of(self.count.len())?;
        let mut n = dep;
        for c in conds.into_iter().flatten() {
            for f in c.pos.iter().filter(|f| f.index() < n_facts) {
                self.edges.push((f.0, t));
                n += 1;
            }
        }
        if conds.into_iter().flatten().any(|c| !c.complex.is_empty()) {
            self.complex.push((t, conds));
        }
        self.count.push(n);
        self.en_hi.push(en_hi);
        self.adds.extend(adds.iter().map(|f| f.0));
        self.add_off.push(u32_of(self.adds.len())?);
        Ok(())
    }
}

fn too_large() -> GroundError {
    GroundError::TooLarge {
        what: "ground conditions and effects (refinement)",
        limit: NONE as usize - 1,
    }
}

fn u32_of(n: usize) -> Result<u32, GroundError> {
    u32::try_from(n)
        .ok()
        .filter(|&x| x != NONE)
        .ok_or_else(too_large)
}

/// Runs the ground fixpoint; `name` renders a provisional fact for messages.
#[allow(clippy::too_many_arguments)]
pub fn refine(
    n_facts: usize,
    init: &[FactId],
    timeline: &Timeline,
    actions: &[GroundAction],
    axioms: &[Axiom],
    goal: &Condition,
    deadline: &Deadline,
    name: &dyn Fn(FactId) -> String,
) -> Result<Refined, GroundError> {
    const PHASE: &str = "ground reachability";
    // Trigger layout, counters, adds and condition edges in one pass.
    let mut first = Vec::with_capacity(actions.len() + 1);
    let mut ends = Vec::with_capacity(actions.len());
    let mut tr = Trigs {
        add_off: vec![0],
        ..Trigs::default()
    };
    for (i, a) in actions.iter().enumerate() {
        if i % 4096 == 4095 {
            deadline.check(PHASE)?;
        }
        let s = u32_of(tr.count.len())?;
        let n_sce = u32_of(a.start_eff.conditional.len())?;
        let n_ece = if a.durative {
            u32_of(a.end_eff.conditional.len())?
        } else {
            0
        };
        let e = s.checked_add(1 + n_sce).ok_or_else(too_large)?;
        let next = if a.durative {
            e.checked_add(1 + n_ece).ok_or_else(too_large)?
        } else {
            e
        };
        first.push(s);
        let start_en = if a.durative { e + 1 } else { next };
        tr.push(
            [Some(&a.start_cond), None],
            &a.start_eff.add,
            0,
            start_en,
            n_facts,
        )?;
        for ce in &a.start_eff.conditional {
            let t = u32_of(tr.count.len())?;
            tr.push([Some(&ce.cond), None], &ce.add, 1, t + 1, n_facts)?;
        }
        if a.durative {
            ends.push(e);
            tr.push(
                [Some(&a.inv), Some(&a.end_cond)],
                &a.end_eff.add,
                1,
                next,
                n_facts,
            )?;
            for ce in &a.end_eff.conditional {
                let t = u32_of(tr.count.len())?;
                tr.push([Some(&ce.cond), None], &ce.add, 1, t + 1, n_facts)?;
            }
        } else {
            ends.push(NONE);
        }
    }
    first.push(u32_of(tr.count.len())?);
    for ax in axioms {
        let t = u32_of(tr.count.len())?;
        tr.push([Some(&ax.body), None], &[ax.head], 0, t + 1, n_facts)?;
    }
    let n_trigs = tr.count.len();
    let Trigs {
        mut count,
        en_hi,
        add_off,
        adds,
        edges,
        complex,
    } = tr;

    // Watch lists (fact -> triggers) by a counting sort of the edges.
    u32_of(edges.len())?;
    let mut degree = vec![0u32; n_facts + 1];
    for &(f, _) in &edges {
        degree[f as usize] += 1;
    }
    // CSR: degree becomes the start offsets.
    let mut total = 0u32;
    for d in degree.iter_mut() {
        let k = *d;
        *d = total;
        total += k;
    }
    let mut fill = degree.clone();
    let mut watch = vec![0u32; total as usize];
    for &(f, t) in &edges {
        let slot = &mut fill[f as usize];
        watch[*slot as usize] = t;
        *slot += 1;
    }
    drop((edges, fill));

    // The fixpoint.
    let mut reached = vec![false; n_facts];
    let mut fired = vec![false; n_trigs];
    let mut queue: Vec<u32> = Vec::new();
    let reach = |f: &FactId, reached: &mut [bool], queue: &mut Vec<u32>| {
        if let Some(r) = reached.get_mut(f.index()) {
            if !*r {
                *r = true;
                queue.push(f.0);
            }
        }
    };
    for f in init {
        reach(f, &mut reached, &mut queue);
    }
    for ev in timeline {
        for f in &ev.effects.add {
            reach(f, &mut reached, &mut queue);
        }
    }
    let mut ready: Vec<u32> = (0..n_trigs as u32)
        .filter(|&t| count[t as usize] == 0)
        .collect();
    let mut pending: Vec<u32> = Vec::new();
    let mut steps = 0usize;
    // Fires `t` if its complex parts hold; false when they do not (yet).
    let try_fire = |t: u32,
                    reached: &mut [bool],
                    queue: &mut Vec<u32>,
                    fired: &mut [bool],
                    count: &mut [u32],
                    ready: &mut Vec<u32>|
     -> bool {
        if let Ok(k) = complex.binary_search_by_key(&t, |x| x.0) {
            let ok = complex[k]
                .1
                .into_iter()
                .flatten()
                .all(|c| c.complex.iter().all(|f| relaxed(f, reached)));
            if !ok {
                return false;
            }
        }
        fired[t as usize] = true;
        let (lo, hi) = (add_off[t as usize], add_off[t as usize + 1]);
        for &f in &adds[lo as usize..hi as usize] {
            reach(&FactId(f), reached, queue);
        }
        for x in t + 1..en_hi[t as usize] {
            let c = &mut count[x as usize];
            *c = c.saturating_sub(1);
            if *c == 0 {
                ready.push(x);
            }
        }
        true
    };
    loop {
        while !ready.is_empty() || !queue.is_empty() {
            while let Some(t) = ready.pop() {
                steps += 1;
                if steps.is_multiple_of(4096) {
                    deadline.check(PHASE)?;
                }
                if !try_fire(
                    t,
                    &mut reached,
                    &mut queue,
                    &mut fired,
                    &mut count,
                    &mut ready,
                ) {
                    pending.push(t);
                }
            }
            while let Some(f) = queue.pop() {
                steps += 1;
                if steps.is_multiple_of(4096) {
                    deadline.check(PHASE)?;
                }
                let (lo, hi) = (degree[f as usize], degree[f as usize + 1]);
                for &t in &watch[lo as usize..hi as usize] {
                    let c = &mut count[t as usize];
                    *c = c.saturating_sub(1);
                    if *c == 0 {
                        ready.push(t);
                    }
                }
            }
        }
        deadline.check(PHASE)?;
        let before = pending.len();
        let mut still = Vec::new();
        for t in std::mem::take(&mut pending) {
            if !try_fire(
                t,
                &mut reached,
                &mut queue,
                &mut fired,
                &mut count,
                &mut ready,
            ) {
                still.push(t);
            }
        }
        pending = still;
        if pending.len() == before && queue.is_empty() && ready.is_empty() {
            break;
        }
    }
    drop((watch, degree, count, en_hi, add_off, adds));
    for f in &goal.pos {
        if !reached.get(f.index()).copied().unwrap_or(false) {
            return Err(GroundError::Unsolvable { goal: name(*f) });
        }
    }
    for c in &goal.complex {
        if !relaxed(c, &reached) {
            return Err(GroundError::Unsolvable {
                goal: "a disjunctive or quantified part of the goal".into(),
            });
        }
    }
    Ok(Refined {
        reached,
        fired,
        first,
        ends,
    })
}

#[cfg(test)]
mod tests {
    use crate::ground::{ground, GroundOptions};

    /// A durative action with conditional effects at both ends: the start
    /// effect under `(never)` cannot fire, so `(x)`, `haunt` and `(never)`
    /// are unreachable; the others survive with their snap parts (`(a)` is
    /// fluent: the end deletes it).
    #[test]
    fn conditional_effects_of_both_snap_parts_are_refined() {
        let d = "(define (domain d)
            (:requirements :durative-actions :conditional-effects)
            (:predicates (a) (b) (c) (x) (never) (done))
            (:durative-action act :parameters () :duration (= ?duration 1)
              :condition (at start (a))
              :effect (and (at start (when (a) (b))) (at start (when (never) (x)))
                           (at end (when (b) (c))) (at end (done)) (at end (not (a)))))
            (:action haunt :parameters () :precondition (x) :effect (never)))";
        let p = "(define (problem p) (:domain d) (:init (a)) (:goal (and (c) (done))))";
        let d = pddl::parse::parse_domain(d, pddl::FileId(0)).expect("domain parses");
        let p = pddl::parse::parse_problem(p, pddl::FileId(1)).expect("problem parses");
        let t = ground(&d, &p, &GroundOptions::default())
            .expect("grounds")
            .task;
        let names: Vec<&str> = t.facts.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["(a)", "(b)", "(c)", "(done)"]);
        assert_eq!(t.actions.len(), 1, "haunt needs the unreachable (x)");
        let a = &t.actions[0];
        let (fa, fb, fc, fdone) = (
            t.fact_id("a", &[]),
            t.fact_id("b", &[]),
            t.fact_id("c", &[]),
            t.fact_id("done", &[]),
        );
        let (Some(fa), Some(fb), Some(fc), Some(fdone)) = (fa, fb, fc, fdone) else {
            panic!("facts missing: {names:?}");
        };
        assert_eq!(a.start_eff.conditional.len(), 1);
        assert_eq!(a.start_eff.conditional[0].cond.pos, [fa]);
        assert_eq!(a.start_eff.conditional[0].add, [fb]);
        assert_eq!(a.end_eff.conditional.len(), 1);
        assert_eq!(a.end_eff.conditional[0].cond.pos, [fb]);
        assert_eq!(a.end_eff.conditional[0].add, [fc]);
        assert_eq!(a.end_eff.add, [fdone]);
    }
}
