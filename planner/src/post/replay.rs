//! Plans as sequences of happenings, and their replay through the search's
//! successor function (the exact check every post-processed plan passes).

use crate::schedule::Ticks;
use crate::search::plan::Plan;
use crate::search::successor::{Snap, Successors};
use crate::task::ActionId;

/// What happens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Instant(ActionId),
    Start(ActionId),
    End(ActionId),
    /// Timeline event `k`.
    Event(u32),
}

/// One happening of a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Happening {
    pub kind: Kind,
    /// Its time in the plan it was taken from.
    pub time: Ticks,
    /// The plan step it belongs to (start and end share one); `u32::MAX`
    /// for an event.
    pub step: u32,
}

/// The rank of a kind among happenings at the same time: events, then
/// starts and instantaneous actions, then ends (so a zero-duration action
/// starts before it ends).
fn rank(kind: Kind) -> u8 {
    match kind {
        Kind::Event(_) => 0,
        Kind::Instant(_) | Kind::Start(_) => 1,
        Kind::End(_) => 2,
    }
}

/// Sorts happenings by time, then rank, then step.
pub fn sort(seq: &mut [Happening]) {
    seq.sort_by_key(|h| (h.time, rank(h.kind), h.step));
}

/// The happenings of `plan` in time order, with the timeline events up to
/// its last happening (later events are applied by the goal check).
pub fn linearise(succ: &Successors<'_>, plan: &Plan) -> Vec<Happening> {
    let task = succ.task();
    let mut seq = Vec::with_capacity(plan.steps.len() * 2);
    for (i, s) in plan.steps.iter().enumerate() {
        let step = i as u32;
        let durative = task
            .actions
            .get(s.action.index())
            .is_some_and(|a| a.durative);
        match (durative, s.duration) {
            (true, Some(d)) => {
                seq.push(Happening {
                    kind: Kind::Start(s.action),
                    time: s.start,
                    step,
                });
                seq.push(Happening {
                    kind: Kind::End(s.action),
                    time: s.start + d,
                    step,
                });
            }
            _ => seq.push(Happening {
                kind: Kind::Instant(s.action),
                time: s.start,
                step,
            }),
        }
    }
    let last = seq.iter().map(|h| h.time).max().unwrap_or(0);
    for (k, e) in succ.table.events.iter().enumerate() {
        if e.time <= last {
            seq.push(Happening {
                kind: Kind::Event(k as u32),
                time: e.time,
                step: u32::MAX,
            });
        }
    }
    sort(&mut seq);
    seq
}

/// The step of the `n`-th action (by first happening) of `seq`.
pub fn nth_action(seq: &[Happening], n: usize) -> Option<u32> {
    seq.iter()
        .filter(|h| matches!(h.kind, Kind::Instant(_) | Kind::Start(_)))
        .nth(n)
        .map(|h| h.step)
}

/// The snap of a happening.
pub fn snap(kind: Kind) -> Snap {
    match kind {
        Kind::Instant(a) => Snap::Instant(a),
        Kind::Start(a) => Snap::Start(a),
        Kind::End(a) => Snap::End(a),
        Kind::Event(_) => Snap::Event,
    }
}

/// Applies `seq` in order from the initial state and completes it to a
/// plan at the earliest times; `None` when a happening does not apply
/// (conditions, invariants, an inconsistent schedule, an event out of
/// order) or the goal does not hold at the end. Events after the last
/// action happening are left to the goal check, as in the search.
pub fn replay(succ: &Successors<'_>, seq: &[Happening]) -> Option<Plan> {
    replay_skipping(succ, seq, |_| false)
}

/// [`replay`] where an instantaneous action or a start for which `skip`
/// (given its step) says true, and the end of a skipped start, are left out.
pub fn replay_skipping(
    succ: &Successors<'_>,
    seq: &[Happening],
    mut skip: impl FnMut(u32) -> bool,
) -> Option<Plan> {
    let last_action = seq
        .iter()
        .rposition(|h| !matches!(h.kind, Kind::Event(_)))?;
    let mut state = succ.initial();
    let mut skipped: Vec<u32> = Vec::new();
    for h in &seq[..=last_action] {
        match h.kind {
            Kind::Event(k) if state.next_event != k => return None,
            Kind::End(_) if skipped.contains(&h.step) => continue,
            Kind::Instant(_) | Kind::Start(_) if skip(h.step) => {
                skipped.push(h.step);
                continue;
            }
            _ => {}
        }
        state = succ.apply(&state, snap(h.kind))?;
    }
    let done = succ.finish(&state)?;
    Some(Plan::from_state(
        succ.task(),
        &done.state,
        &done.metric_values,
    ))
}
