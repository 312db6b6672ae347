//! Greedy action elimination (Nakhost & Müller 2010): leave one action out,
//! then every later start or instantaneous action that no longer applies;
//! the rest must still reach the goal.

use super::replay::{snap, Happening, Kind};
use crate::search::plan::Plan;
use crate::search::successor::Successors;

/// The plan of `seq` without the action of plan step `step` and the later
/// actions that depend on it; `None` when that does not reach the goal (or
/// breaks an end or a timed event).
pub fn without(succ: &Successors<'_>, seq: &[Happening], step: u32) -> Option<Plan> {
    let mut state = succ.initial();
    let mut removed: Vec<u32> = vec![step];
    let last_action = seq
        .iter()
        .rposition(|h| !matches!(h.kind, Kind::Event(_)))?;
    for h in &seq[..=last_action] {
        let belongs = removed.contains(&h.step);
        match h.kind {
            Kind::End(_) if belongs => continue,
            Kind::Instant(_) | Kind::Start(_) if belongs => continue,
            _ => {}
        }
        match succ.apply(&state, snap(h.kind)) {
            Some(next) => state = next,
            None if matches!(h.kind, Kind::Instant(_) | Kind::Start(_)) => removed.push(h.step),
            None => return None,
        }
    }
    let done = succ.finish(&state)?;
    Some(Plan::from_state(
        succ.task(),
        &done.state,
        &done.metric_values,
    ))
}
