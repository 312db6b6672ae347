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

/// One trigger, resolved to what it reads and adds.
enum Part<'a> {
    /// A snap part (start, end or instantaneous) or a conditional effect:
    /// its conditions, its adds, and the triggers it enables when it fires.
    Snap {
        conds: [Option<&'a Condition>; 2],
        adds: &'a [FactId],
        enables: (u32, u32),
    },
    Axiom(&'a Axiom),
}

struct Graph<'a> {
    actions: &'a [GroundAction],
    axioms: &'a [Axiom],
    first: Vec<u32>,
    ends: Vec<u32>,
    /// Per trigger: its action (or `actions.len() + axiom`).
    owner: Vec<u32>,
}

impl<'a> Graph<'a> {
    fn part(&self, t: u32) -> Option<Part<'a>> {
        let o = *self.owner.get(t as usize)? as usize;
        let Some(a) = self.actions.get(o) else {
            return self.axioms.get(o - self.actions.len()).map(Part::Axiom);
        };
        let (s, e, next) = (self.first[o], self.ends[o], self.first[o + 1]);
        let start_ce_end = if e == NONE { next } else { e };
        Some(if t == s {
            Part::Snap {
                conds: [Some(&a.start_cond), None],
                adds: &a.start_eff.add,
                enables: (s + 1, if e == NONE { next } else { e + 1 }),
            }
        } else if t < start_ce_end {
            let ce = a.start_eff.conditional.get((t - s - 1) as usize)?;
            Part::Snap {
                conds: [Some(&ce.cond), None],
                adds: &ce.add,
                enables: (t, t),
            }
        } else if t == e {
            Part::Snap {
                conds: [Some(&a.inv), Some(&a.end_cond)],
                adds: &a.end_eff.add,
                enables: (e + 1, next),
            }
        } else {
            let ce = a.end_eff.conditional.get((t - e - 1) as usize)?;
            Part::Snap {
                conds: [Some(&ce.cond), None],
                adds: &ce.add,
                enables: (t, t),
            }
        })
    }
}

fn conds_of<'a>(p: &Part<'a>) -> [Option<&'a Condition>; 2] {
    match p {
        Part::Snap { conds, .. } => *conds,
        Part::Axiom(ax) => [Some(&ax.body), None],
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
    // Trigger layout.
    let mut g = Graph {
        actions,
        axioms,
        first: Vec::with_capacity(actions.len() + 1),
        ends: Vec::with_capacity(actions.len()),
        owner: Vec::new(),
    };
    let mut n_trigs = 0usize;
    for (i, a) in actions.iter().enumerate() {
        if i % 65536 == 65535 {
            deadline.check(PHASE)?;
        }
        g.first.push(u32_of(n_trigs)?);
        n_trigs += 1 + a.start_eff.conditional.len();
        if a.durative {
            g.ends.push(u32_of(n_trigs)?);
            n_trigs += 1 + a.end_eff.conditional.len();
        } else {
            g.ends.push(NONE);
        }
    }
    g.first.push(u32_of(n_trigs)?);
    u32_of(n_trigs + axioms.len())?;
    g.owner = Vec::with_capacity(n_trigs + axioms.len());
    for (i, w) in g.first.windows(2).enumerate() {
        g.owner
            .extend(std::iter::repeat_n(i as u32, (w[1] - w[0]) as usize));
    }
    g.owner
        .extend((0..axioms.len()).map(|x| (actions.len() + x) as u32));
    let n_trigs = g.owner.len();

    // Counters (dependencies on snap parts first) and watch-list degrees.
    let mut count = vec![0u32; n_trigs];
    for w in g.first.windows(2) {
        for t in w[0] + 1..w[1] {
            count[t as usize] = 1;
        }
    }
    let in_range = |f: &FactId| f.index() < n_facts;
    let mut degree = vec![0u32; n_facts + 1];
    for t in 0..n_trigs as u32 {
        if t % 65536 == 65535 {
            deadline.check(PHASE)?;
        }
        let Some(p) = g.part(t) else { continue };
        for c in conds_of(&p).into_iter().flatten() {
            for f in c.pos.iter().filter(|f| in_range(f)) {
                degree[f.index()] += 1;
                count[t as usize] += 1;
            }
        }
    }
    // CSR: degree becomes the start offsets.
    let mut total = 0u32;
    for d in degree.iter_mut() {
        let k = *d;
        *d = total;
        total = total
            .checked_add(k)
            .filter(|&x| x != NONE)
            .ok_or_else(too_large)?;
    }
    let mut fill = degree.clone();
    let mut watch = vec![0u32; total as usize];
    for t in 0..n_trigs as u32 {
        if t % 65536 == 65535 {
            deadline.check(PHASE)?;
        }
        let Some(p) = g.part(t) else { continue };
        for c in conds_of(&p).into_iter().flatten() {
            for f in c.pos.iter().filter(|f| in_range(f)) {
                let slot = &mut fill[f.index()];
                watch[*slot as usize] = t;
                *slot += 1;
            }
        }
    }
    drop(fill);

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
        let Some(p) = g.part(t) else { return true };
        let ok = conds_of(&p)
            .into_iter()
            .flatten()
            .all(|c| c.complex.iter().all(|f| relaxed(f, reached)));
        if !ok {
            return false;
        }
        fired[t as usize] = true;
        match p {
            Part::Snap { adds, enables, .. } => {
                adds.iter().for_each(|f| reach(f, reached, queue));
                for x in enables.0..enables.1 {
                    let c = &mut count[x as usize];
                    *c = c.saturating_sub(1);
                    if *c == 0 {
                        ready.push(x);
                    }
                }
            }
            Part::Axiom(ax) => reach(&ax.head, reached, queue),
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
    drop((watch, degree, count));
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
        first: g.first,
        ends: g.ends,
    })
}
