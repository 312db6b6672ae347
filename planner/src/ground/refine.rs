//! The ground relaxed-reachability pass: the lifted fixpoint over-approximates
//! (it ignores conditions under quantifiers and disjunctions, and effects of
//! the end of an action whose end can never happen), so this pass computes
//! exact delete-relaxed reachability over the ground actions, axioms and
//! timed literals, counting unsatisfied conditions per snap action.
//!
//! Relaxation: negative literals and numeric conditions count as satisfiable;
//! a durative action's end needs its start plus its invariant and end
//! condition; a conditional effect needs its snap part and its condition.

use super::{Deadline, GroundError};
use crate::task::{Axiom, Condition, FactId, Formula, GroundAction, Timeline};

/// What is relaxed-reachable.
#[derive(Debug, Default)]
pub struct Refined {
    pub reached: Vec<bool>,
    /// Per action: can it both start and end (instantaneous: be applied)?
    pub alive: Vec<bool>,
    /// Per action: which start / end conditional effects can fire.
    pub start_ce: Vec<Vec<bool>>,
    pub end_ce: Vec<Vec<bool>>,
    pub axioms: Vec<bool>,
}

struct Trig<'a> {
    need: Vec<u32>,
    complex: Vec<&'a Formula>,
    adds: Vec<u32>,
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

fn cond_parts<'a>(c: &'a Condition, need: &mut Vec<u32>, complex: &mut Vec<&'a Formula>) {
    need.extend(c.pos.iter().map(|f| f.0));
    complex.extend(c.complex.iter());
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
    let mut trigs: Vec<Trig<'_>> = Vec::new();
    let mut marker = n_facts as u32;
    // (action, start trigger marker, end trigger marker, start ce range, end ce range)
    let mut act_info = Vec::with_capacity(actions.len());
    for a in actions {
        let s_marker = marker;
        marker += 1;
        let mut t = Trig {
            need: Vec::new(),
            complex: Vec::new(),
            adds: a.start_eff.add.iter().map(|f| f.0).collect(),
        };
        cond_parts(&a.start_cond, &mut t.need, &mut t.complex);
        t.adds.push(s_marker);
        let s_trig = trigs.len();
        trigs.push(t);
        let s_ce = trigs.len();
        for ce in &a.start_eff.conditional {
            let mut t = Trig {
                need: vec![s_marker],
                complex: Vec::new(),
                adds: ce.add.iter().map(|f| f.0).collect(),
            };
            cond_parts(&ce.cond, &mut t.need, &mut t.complex);
            trigs.push(t);
        }
        let mut end = None;
        let e_ce = trigs.len();
        if a.durative {
            let e_marker = marker;
            marker += 1;
            let mut t = Trig {
                need: vec![s_marker],
                complex: Vec::new(),
                adds: a.end_eff.add.iter().map(|f| f.0).collect(),
            };
            cond_parts(&a.inv, &mut t.need, &mut t.complex);
            cond_parts(&a.end_cond, &mut t.need, &mut t.complex);
            t.adds.push(e_marker);
            end = Some(trigs.len());
            trigs.push(t);
            for ce in &a.end_eff.conditional {
                let mut t = Trig {
                    need: vec![e_marker],
                    complex: Vec::new(),
                    adds: ce.add.iter().map(|f| f.0).collect(),
                };
                cond_parts(&ce.cond, &mut t.need, &mut t.complex);
                trigs.push(t);
            }
        }
        act_info.push((s_trig, end, s_ce, e_ce, trigs.len()));
    }
    let ax_start = trigs.len();
    for ax in axioms {
        let mut t = Trig {
            need: Vec::new(),
            complex: Vec::new(),
            adds: vec![ax.head.0],
        };
        cond_parts(&ax.body, &mut t.need, &mut t.complex);
        trigs.push(t);
    }
    let space = marker as usize;
    let mut reached = vec![false; space];
    let mut watchers: Vec<Vec<u32>> = vec![Vec::new(); space];
    let mut count = vec![0u32; trigs.len()];
    for (ti, t) in trigs.iter_mut().enumerate() {
        t.need.sort_unstable();
        t.need.dedup();
        t.need.retain(|&f| (f as usize) < space);
        count[ti] = t.need.len() as u32;
        for &f in &t.need {
            watchers[f as usize].push(ti as u32);
        }
    }
    let mut fired = vec![false; trigs.len()];
    let mut queue: Vec<u32> = Vec::new();
    let reach = |f: u32, reached: &mut Vec<bool>, queue: &mut Vec<u32>| {
        if let Some(r) = reached.get_mut(f as usize) {
            if !*r {
                *r = true;
                queue.push(f);
            }
        }
    };
    for f in init {
        reach(f.0, &mut reached, &mut queue);
    }
    for ev in timeline {
        for f in &ev.effects.add {
            reach(f.0, &mut reached, &mut queue);
        }
    }
    let mut pending: Vec<u32> = Vec::new();
    let mut ready: Vec<u32> = (0..trigs.len() as u32)
        .filter(|&t| count[t as usize] == 0)
        .collect();
    let mut steps = 0usize;
    loop {
        while !ready.is_empty() || !queue.is_empty() {
            for t in std::mem::take(&mut ready) {
                let tr = &trigs[t as usize];
                if tr.complex.iter().all(|f| relaxed(f, &reached)) {
                    fired[t as usize] = true;
                    for &f in &tr.adds {
                        reach(f, &mut reached, &mut queue);
                    }
                } else {
                    pending.push(t);
                }
            }
            while let Some(f) = queue.pop() {
                steps += 1;
                if steps.is_multiple_of(4096) {
                    deadline.check("ground reachability")?;
                }
                for &t in &watchers[f as usize] {
                    let c = &mut count[t as usize];
                    *c = c.saturating_sub(1);
                    if *c == 0 {
                        ready.push(t);
                    }
                }
            }
        }
        let before = pending.len();
        let mut still = Vec::new();
        for t in std::mem::take(&mut pending) {
            let tr = &trigs[t as usize];
            if tr.complex.iter().all(|f| relaxed(f, &reached)) {
                fired[t as usize] = true;
                for &f in &tr.adds {
                    reach(f, &mut reached, &mut queue);
                }
            } else {
                still.push(t);
            }
        }
        pending = still;
        if pending.len() == before && queue.is_empty() {
            break;
        }
    }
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
    let mut out = Refined::default();
    for (s_trig, end, s_ce, e_ce, stop) in act_info {
        let alive = fired[s_trig] && end.is_none_or(|e| fired[e]);
        out.alive.push(alive);
        let s_end = end.unwrap_or(e_ce);
        out.start_ce.push((s_ce..s_end).map(|t| fired[t]).collect());
        let e_first = end.map_or(stop, |e| e + 1);
        out.end_ce.push((e_first..stop).map(|t| fired[t]).collect());
    }
    out.axioms = (ax_start..trigs.len()).map(|t| fired[t]).collect();
    reached.truncate(n_facts);
    out.reached = reached;
    Ok(out)
}
