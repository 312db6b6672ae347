//! Search states: facts, numeric values, open actions, the position in the
//! timeline, and the plan so far (a persistent trace of steps with their
//! simple temporal network).

use super::bitset::FactSet;
use super::continuous::ContState;
use super::eval::Touch;
use crate::schedule::{Stn, Ticks};
use crate::task::ActionId;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

/// What a plan step is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StepKind {
    /// An instantaneous action.
    Instant(ActionId),
    /// The start of a durative action.
    Start(ActionId),
    /// The end of a durative action; `start_node` is its start's STN node.
    End { action: ActionId, start_node: u32 },
    /// Timeline event `k` (the TILs and TIFs of one instant).
    Event(u32),
}

/// One step of the plan so far; a persistent list from the newest step back.
#[derive(Debug)]
pub struct TraceNode {
    pub parent: Option<Rc<TraceNode>>,
    /// The step's STN node (1-based; 0 is the origin).
    pub node: u32,
    pub kind: StepKind,
    /// Facts and variables the step read (before or, for a start's
    /// invariant, after its effects); sorted.
    pub reads: Touch,
    /// Facts and variables the step's effects wrote; sorted.
    pub writes: Touch,
}

/// Iterates a trace from the newest step back.
pub fn trace_iter(trace: &Option<Rc<TraceNode>>) -> impl Iterator<Item = &TraceNode> {
    let mut cur = trace.as_deref();
    std::iter::from_fn(move || {
        let node = cur?;
        cur = node.parent.as_deref();
        Some(node)
    })
}

/// A started, not yet ended, durative action.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenAction {
    pub action: ActionId,
    pub start_node: u32,
    /// Duration bounds in ticks (`hi` may be [`NO_MAX`]).
    pub lo: Ticks,
    pub hi: Ticks,
    /// The duration `?duration` reads in conditions and effects (for an
    /// LP-chosen duration, its minimum: an estimate).
    pub value: f64,
    /// The end's STN node, reserved at start when the LP chooses the
    /// duration (so `?duration` is `t[end] - t[start]`).
    pub end_node: Option<u32>,
}

/// Upper bound used for unbounded durations.
pub use crate::schedule::duration::NO_MAX;

/// A search state.
#[derive(Clone, Debug)]
pub struct State {
    pub facts: FactSet,
    pub values: Vec<Option<f64>>,
    /// Sorted by (action, start node).
    pub open: Vec<OpenAction>,
    /// Index of the next timeline event not yet applied.
    pub next_event: u32,
    pub trace: Option<Rc<TraceNode>>,
    pub stn: Stn,
    /// Steps so far (events included).
    pub steps: u32,
    /// Continuously changing values and their LP rows
    /// ([`super::continuous`]); `None` for tasks the STN alone schedules.
    pub cont: Option<ContState>,
}

impl State {
    /// The duplicate-detection key: facts, values, open actions and timeline
    /// position (the temporal constraints are not part of it; see
    /// [`super::closed`]).
    pub fn key(&self) -> StateKey {
        self.key_without(&[])
    }

    /// The key with the values of `left_out` variables (indices, sorted)
    /// replaced by a constant (see [`super::closed`]).
    pub fn key_without(&self, left_out: &[(usize, f64)]) -> StateKey {
        StateKey {
            facts: self.facts.words().to_vec(),
            values: self
                .values
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    if left_out.iter().any(|&(k, _)| k == i) {
                        return 0;
                    }
                    v.map_or(u64::MAX, |x| if x == 0.0 { 0 } else { x.to_bits() })
                })
                .collect(),
            open: self
                .open
                .iter()
                .map(|o| (o.action.0, o.value.to_bits()))
                .collect(),
            next_event: self.next_event,
        }
    }

    /// The latest earliest time of any step so far.
    pub fn time(&self) -> Ticks {
        self.stn.horizon()
    }

    /// The state's schedule: the LP's when it solved one, else the STN's
    /// earliest times (ticks per STN node).
    pub fn times(&self) -> &[Ticks] {
        match self.cont.as_ref().and_then(|c| c.schedule.as_deref()) {
            Some(t) => t,
            None => self.stn.earliest_all(),
        }
    }

    /// The scheduled time of `node`.
    pub fn time_of(&self, node: u32) -> Ticks {
        self.times().get(node as usize).copied().unwrap_or(0)
    }

    /// Approximate heap bytes of this state alone (shared trace not counted).
    pub fn bytes(&self) -> usize {
        std::mem::size_of::<State>()
            + self.facts.bytes()
            + self.values.len() * 16
            + self.open.len() * std::mem::size_of::<OpenAction>()
            + self.stn.own_bytes()
            + self.cont.as_ref().map_or(0, |c| {
                c.forms.len() * 40
                    + c.rates.len() * 8
                    + c.schedule.as_ref().map_or(0, |t| t.len() * 8)
            })
            + 96
    }
}

/// What makes two states duplicates.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StateKey {
    facts: Vec<u64>,
    values: Vec<u64>,
    open: Vec<(u32, u64)>,
    next_event: u32,
}

impl Hash for StateKey {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.facts.hash(state);
        self.values.hash(state);
        self.open.hash(state);
        self.next_event.hash(state);
    }
}

impl StateKey {
    /// Approximate heap bytes.
    pub fn bytes(&self) -> usize {
        self.facts.len() * 8 + self.values.len() * 8 + self.open.len() * 16 + 64
    }
}

/// The heuristic's view of a state (see [`crate::heuristic::view`]).
impl crate::heuristic::view::StateView for State {
    fn fact_words(&self) -> &[u64] {
        self.facts.words()
    }

    fn values(&self) -> &[Option<f64>] {
        // With continuous change: on a 1e-9 grid
        // (see [`super::continuous::ContState::relaxed_values`]).
        match self.cont.as_ref().and_then(|c| c.relaxed_values.as_deref()) {
            Some(v) => v,
            None => &self.values,
        }
    }

    fn next_event(&self) -> u32 {
        self.next_event
    }

    fn open_steps(&self, out: &mut Vec<crate::heuristic::view::OpenStep>) {
        // With continuous change, an action with rates shows the time it
        // has left (see [`super::continuous::ContState::remaining`]).
        let remaining = self.cont.as_ref().map(|c| c.remaining.as_slice());
        out.extend(self.open.iter().map(|o| {
            crate::heuristic::view::OpenStep {
                action: o.action,
                start: self.stn.earliest(o.start_node),
                min_duration: o.lo,
                duration: remaining
                    .and_then(|r| r.iter().find(|&&(n, _)| n == o.start_node))
                    .map_or(o.value, |&(_, left)| left),
            }
        }));
    }

    fn visit_writes(&self, visit: &mut crate::heuristic::view::WriteVisitor<'_>) {
        for node in trace_iter(&self.trace) {
            visit(
                self.stn.earliest(node.node),
                &node.writes.facts,
                &node.writes.vars,
            );
        }
    }
}
