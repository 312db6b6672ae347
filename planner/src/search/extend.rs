//! Extending a plan at its end with more rewarding actions, for metrics
//! the time-aware reward bound reads ([`super::reward_bound`]).
//!
//! The improvement rounds often stop a plan while time and windows remain:
//! a vehicle that could fly its best pattern once more still goes home. For
//! a task with a sequence (facts of which at most one holds, taken and given
//! back by the actions that earn), the plan is tried with one more
//! sequential gain action appended after its last step: directly when the
//! plan's final sequence fact is the one that action takes, else after one
//! transition action that takes the final fact and gives the needed one (a
//! flight). The candidate's happenings are placed at their earliest times
//! after the plan's end among the timed events, replayed through the
//! search's successor function ([`crate::post::replay`]), so they are
//! checked exactly as every plan the search emits, and kept only when the
//! cost is strictly better; then the next extension is tried. When no
//! extension at the end pays, a gain of the plan is tried repeated in place
//! (a transition back to its start, the gain again, every later step
//! shifted): it gives back the same fact, so the rest still applies, and
//! the replay says whether the later windows still hold. Budgeted by
//! [`MAX_REPLAYS`]; the search's limits are polled between replays.

use super::criterion::Criterion;
use super::limits::Limits;
use super::plan::Plan;
use super::reward_bound::{take_give, RewardBound};
use super::successor::Successors;
use crate::post::replay::{self, snap, Happening, Kind};
use crate::schedule::{to_ticks, Ticks, EPSILON};
use crate::task::{ActionId, FactId};

/// Replays allowed per plan.
pub const MAX_REPLAYS: usize = 96;

/// What an extension appends: an optional transition, then the gain.
struct Extension {
    transition: Option<(ActionId, Ticks)>,
    gain: (ActionId, Ticks),
}

/// `plan`, or a better plan with rewarding actions appended.
pub fn extend_at_end(
    succ: &Successors<'_>,
    bound: &RewardBound,
    criterion: &Criterion,
    limits: &Limits,
    plan: Plan,
) -> Plan {
    let Some(best_cost) = criterion.cost(&plan) else {
        return plan;
    };
    let task = succ.task();
    let sequence = bound.sequence();
    if sequence.is_empty() {
        return plan;
    }
    let mut index = vec![u32::MAX; task.facts.len()];
    for (k, f) in sequence.iter().enumerate() {
        index[f.index()] = k as u32;
    }
    let duration = |a: usize| -> Option<Ticks> {
        let action = task.actions.get(a)?;
        let lo = action
            .duration
            .min
            .iter()
            .map(|e| e.eval(&task.init_values(), 0.0))
            .try_fold(0.0f64, |m, v| v.map(|v| m.max(v)))?;
        to_ticks(lo)
    };
    // Transitions by (taken, given) member, the shortest kept.
    let mut transitions: rustc_hash::FxHashMap<(u32, u32), (ActionId, Ticks)> =
        rustc_hash::FxHashMap::default();
    for (i, a) in task.actions.iter().enumerate() {
        if !a.durative {
            continue;
        }
        if let (Some(x), Some(y)) = take_give(a, &index) {
            if x == y {
                continue;
            }
            let Some(d) = duration(i) else { continue };
            let entry = transitions.entry((x, y)).or_insert((ActionId(i as u32), d));
            if d < entry.1 {
                *entry = (ActionId(i as u32), d);
            }
        }
    }
    let gains: Vec<(ActionId, Ticks, u32)> = bound
        .sequential_gain_actions()
        .into_iter()
        .filter_map(|a| {
            let take = take_give(&task.actions[a], &index).0?;
            Some((ActionId(a as u32), duration(a)?, take))
        })
        .collect();
    // The transition from member `from` to member `to`: `Some(None)` when
    // none is needed, `None` when no action makes it.
    let link = |from: u32, to: u32| -> Option<Option<(ActionId, Ticks)>> {
        if from == to {
            Some(None)
        } else {
            transitions.get(&(from, to)).map(|&t| Some(t))
        }
    };
    let mut trials = Trials {
        succ,
        criterion,
        limits,
        best: plan,
        best_cost,
        replays: 0,
    };
    'grow: while let Some(final_fact) = final_member(succ, &trials.best, sequence) {
        let at = index[final_fact.index()];
        for &(gain, d, take) in &gains {
            let Some(transition) = link(at, take) else {
                continue;
            };
            let ext = Extension {
                transition,
                gain: (gain, d),
            };
            match trials.attempt(|best| appended(succ, best, &ext)) {
                Trial::Better => continue 'grow,
                Trial::NotBetter => {}
                Trial::OutOfBudget => break 'grow,
            }
        }
        // Repeat a gain in place: back to its start, once more, then on as
        // before (it gives the same fact again, so the rest still applies).
        let seq = full_sequence(succ, &trials.best);
        let steps = trials.best.steps.len();
        for (i, h) in seq.iter().enumerate() {
            let Kind::End(action) = h.kind else { continue };
            let Some(&(gain, d, take)) = gains.iter().find(|g| g.0 == action) else {
                continue;
            };
            let Some(give) = take_give(&task.actions[gain.index()], &index).1 else {
                continue;
            };
            let Some(transition) = link(give, take) else {
                continue;
            };
            let ext = Extension {
                transition,
                gain: (gain, d),
            };
            match trials.attempt(|_| inserted(&seq, i, &ext, steps)) {
                Trial::Better => continue 'grow,
                Trial::NotBetter => {}
                Trial::OutOfBudget => break 'grow,
            }
        }
        break;
    }
    trials.best
}

/// The best plan so far and the replays spent on candidates.
struct Trials<'a, 's> {
    succ: &'a Successors<'s>,
    criterion: &'a Criterion,
    limits: &'a Limits,
    best: Plan,
    best_cost: f64,
    replays: usize,
}

enum Trial {
    Better,
    NotBetter,
    OutOfBudget,
}

impl Trials<'_, '_> {
    /// Replays the candidate `build` makes from the best plan and keeps it
    /// when its cost is strictly better; nothing is built once the replay
    /// budget or the search's limits are spent.
    fn attempt(&mut self, build: impl FnOnce(&Plan) -> Vec<Happening>) -> Trial {
        if self.replays >= MAX_REPLAYS || self.limits.check(0).is_some() {
            return Trial::OutOfBudget;
        }
        self.replays += 1;
        let Some(plan) = replay::replay(self.succ, &build(&self.best)) else {
            return Trial::NotBetter;
        };
        match self.criterion.cost(&plan) {
            Some(cost) if self.criterion.improves(cost, self.best_cost) => {
                self.best_cost = cost;
                self.best = plan;
                Trial::Better
            }
            _ => Trial::NotBetter,
        }
    }
}

/// `seq` with `ext` inserted after happening `i`, every later action
/// happening shifted by the time it takes (events stay at their times).
fn inserted(seq: &[Happening], i: usize, ext: &Extension, steps: usize) -> Vec<Happening> {
    let mut t = seq[i].time + EPSILON;
    let mut added = Vec::new();
    let moves = ext.transition.iter().chain(std::iter::once(&ext.gain));
    for (step, (action, d)) in (steps as u32..).zip(moves) {
        added.push(Happening {
            kind: Kind::Start(*action),
            time: t,
            step,
        });
        added.push(Happening {
            kind: Kind::End(*action),
            time: t + d,
            step,
        });
        t += d + EPSILON;
    }
    let shift = t - seq[i].time;
    let mut out: Vec<Happening> = seq.to_vec();
    for h in out.iter_mut().skip(i + 1) {
        if !matches!(h.kind, Kind::Event(_)) {
            h.time += shift;
        }
    }
    out.extend(added);
    replay::sort(&mut out);
    out
}

/// The plan's happenings with every timed event (also those after its last
/// happening), in time order.
pub(crate) fn full_sequence(succ: &Successors<'_>, plan: &Plan) -> Vec<Happening> {
    let mut seq = replay::linearise(succ, plan);
    let listed = seq
        .iter()
        .filter(|h| matches!(h.kind, Kind::Event(_)))
        .count();
    for (k, e) in succ.table.events.iter().enumerate().skip(listed) {
        seq.push(Happening {
            kind: Kind::Event(k as u32),
            time: e.time,
            step: u32::MAX,
        });
    }
    seq
}

/// The sequence fact that holds after `plan` (its final state before the
/// remaining timed events).
fn final_member(succ: &Successors<'_>, plan: &Plan, sequence: &[FactId]) -> Option<FactId> {
    let seq = replay::linearise(succ, plan);
    let mut state = succ.initial();
    for h in &seq {
        state = succ.apply(&state, snap(h.kind))?;
    }
    sequence.iter().copied().find(|&f| state.facts.contains(f))
}

/// The happenings of `plan` with `ext` appended after its end, among all
/// timed events, in time order.
fn appended(succ: &Successors<'_>, plan: &Plan, ext: &Extension) -> Vec<Happening> {
    let mut seq = full_sequence(succ, plan);
    let mut t = plan.makespan + EPSILON;
    let moves = ext.transition.iter().chain(std::iter::once(&ext.gain));
    for (step, (action, d)) in (plan.steps.len() as u32..).zip(moves) {
        seq.push(Happening {
            kind: Kind::Start(*action),
            time: t,
            step,
        });
        seq.push(Happening {
            kind: Kind::End(*action),
            time: t + d,
            step,
        });
        t += d + EPSILON;
    }
    replay::sort(&mut seq);
    seq
}
