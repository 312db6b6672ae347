//! The interference (mutex) rule of PDDL 2.1 for snap actions that could be
//! scheduled at the same time: a step must not change what another step of
//! the same happening reads, and two steps must not write the same fact in
//! opposite directions or the same variable non-additively. The search keeps
//! such steps ε apart by ordering every step after the last writer of what it
//! reads and writes, and after the readers of what it writes
//! (`successor::predecessors`); this module adds to a snap action's reads
//! what its conditions mention as written but grounding simplified away
//! ([`crate::task::ActionMentions`]): VAL counts every literal of a
//! quantified, implied or disjunctive condition as read, whatever its value.

use super::snap::SnapTouch;
use crate::task::{ActionMentions, Mentioned};

/// Walks [`crate::task::Task::mentions`] (sorted by action) alongside the actions.
pub struct MentionCursor<'t> {
    rest: &'t [ActionMentions],
}

impl<'t> MentionCursor<'t> {
    pub fn new(mentions: &'t [ActionMentions]) -> MentionCursor<'t> {
        MentionCursor { rest: mentions }
    }

    /// The mentions of action `index`, if any; call with increasing indices.
    pub fn next_for(&mut self, index: usize) -> Option<&'t ActionMentions> {
        while let Some((first, rest)) = self.rest.split_first() {
            match first.action.index().cmp(&index) {
                std::cmp::Ordering::Less => self.rest = rest,
                std::cmp::Ordering::Equal => {
                    self.rest = rest;
                    return Some(first);
                }
                std::cmp::Ordering::Greater => return None,
            }
        }
        None
    }
}

fn read(touch: &mut super::eval::Touch, m: &Mentioned) {
    touch.facts.extend(&m.facts);
    touch.vars.extend(&m.vars);
}

/// Adds an action's mentions to its start and end snap reads: the start
/// reads its `at start` mentions (and its `over all` ones right after the
/// start), the end its `at end` and `over all` ones, as for the ground
/// conditions themselves.
pub fn add_mentions(start: &mut SnapTouch, end: &mut SnapTouch, m: &ActionMentions) {
    read(&mut start.reads, &m.start);
    read(&mut start.post_reads, &m.inv);
    read(&mut end.reads, &m.end);
    read(&mut end.reads, &m.inv);
}
