//! The narrow, read-only view of a search state that the relaxations need:
//! facts, numeric values, the timeline position, the open actions with
//! their earliest start times, and what the plan so far wrote when.
//!
//! The heuristic sees states only through [`StateView`], so it imports
//! nothing from the search; the search implements the trait for its state.

use crate::schedule::Ticks;
use crate::task::{ActionId, FactId, VarId};

/// A started, not yet ended, durative action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenStep {
    pub action: ActionId,
    /// The earliest time of its start in the state's schedule.
    pub start: Ticks,
    /// Its minimum duration in ticks.
    pub min_duration: Ticks,
    /// The value `?duration` reads in its conditions and effects.
    pub duration: f64,
}

/// Visits one step of the plan so far: its earliest time and the facts
/// and variables its effects wrote.
pub type WriteVisitor<'a> = dyn FnMut(Ticks, &[FactId], &[VarId]) + 'a;

/// What a relaxation reads of a state.
pub trait StateView {
    /// The facts true in the state as a bitset: fact `f` is bit `f % 64` of
    /// word `f / 64` (words past the end are zero).
    fn fact_words(&self) -> &[u64];
    /// The value of each numeric variable (`None`: undefined).
    fn values(&self) -> &[Option<f64>];
    /// The index of the next timeline event not yet applied.
    fn next_event(&self) -> u32;
    /// Appends the open actions, sorted by action.
    fn open_steps(&self, out: &mut Vec<OpenStep>);
    /// Calls `visit` with each step of the plan so far, newest first: its
    /// earliest time and the facts and variables its effects wrote.
    fn visit_writes(&self, visit: &mut WriteVisitor<'_>);
}

/// Fact `f` in a [`StateView::fact_words`] bitset.
#[inline]
pub fn holds(words: &[u64], f: FactId) -> bool {
    let i = f.index();
    words.get(i / 64).is_some_and(|w| w >> (i % 64) & 1 == 1)
}
