//! A simple temporal network over integer ticks (1 tick = 1/1000 time unit),
//! kept consistent incrementally.
//!
//! Node 0 is the origin (time 0). Every constraint is a lower bound
//! `t[to] >= t[from] + weight` (an upper bound `t[b] - t[a] <= u` is the
//! lower bound `t[a] >= t[b] - u`). The earliest schedule is the longest path
//! from the origin; the network is inconsistent exactly when it has a cycle
//! of positive weight, which an incremental relaxation detects as the new
//! constraint's source being raised by its own propagation (or the origin
//! being raised). Integer ticks make every time exact: printed times are
//! multiples of 0.001 and the ε = 1 tick separation survives printing.

use std::collections::VecDeque;
use std::rc::Rc;

/// Time in ticks (thousandths of a PDDL time unit).
pub type Ticks = i64;

/// Ticks per PDDL time unit.
pub const TICKS_PER_UNIT: Ticks = 1000;

/// The separation between ordered happenings (0.001).
pub const EPSILON: Ticks = 1;

/// Converts a PDDL time or duration to ticks, rounding to the nearest tick.
/// `None` for non-finite values or values beyond ±10^12 time units.
pub fn to_ticks(value: f64) -> Option<Ticks> {
    if !value.is_finite() || value.abs() > 1e12 {
        return None;
    }
    Some((value * TICKS_PER_UNIT as f64).round() as Ticks)
}

/// Ticks back to PDDL time units.
pub fn to_units(ticks: Ticks) -> f64 {
    ticks as f64 / TICKS_PER_UNIT as f64
}

/// `t` with three decimals, exactly (no float rounding).
pub fn format_ticks(ticks: Ticks) -> String {
    let sign = if ticks < 0 { "-" } else { "" };
    let a = ticks.unsigned_abs();
    format!("{sign}{}.{:03}", a / 1000, a % 1000)
}

/// `t[to] >= t[from] + weight`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    pub from: u32,
    pub to: u32,
    pub weight: Ticks,
}

/// Constraints added together, shared by every network derived from them.
#[derive(Debug)]
struct EdgeChunk {
    parent: Option<Rc<EdgeChunk>>,
    edges: Vec<Edge>,
}

/// The network: the earliest time of each node and all constraints.
/// Cloning is cheap: sealed constraints are shared (a persistent list of
/// chunks), only the earliest times and the unsealed constraints are copied.
#[derive(Clone, Debug)]
pub struct Stn {
    earliest: Vec<Ticks>,
    sealed: Option<Rc<EdgeChunk>>,
    pending: Vec<Edge>,
    edge_count: usize,
}

/// The constraints added would make the network inconsistent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Inconsistent;

impl Default for Stn {
    fn default() -> Self {
        Stn::new()
    }
}

impl Stn {
    /// A network holding only the origin.
    pub fn new() -> Stn {
        Stn {
            earliest: vec![0],
            sealed: None,
            pending: Vec::new(),
            edge_count: 0,
        }
    }

    /// Number of nodes, the origin included.
    pub fn len(&self) -> usize {
        self.earliest.len()
    }

    /// Always false: the origin is a node.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Earliest consistent time of `node`.
    pub fn earliest(&self, node: u32) -> Ticks {
        self.earliest.get(node as usize).copied().unwrap_or(0)
    }

    /// Earliest times of every node (index 0 is the origin).
    pub fn earliest_all(&self) -> &[Ticks] {
        &self.earliest
    }

    /// Every constraint (most recent first).
    pub fn edges(&self) -> Vec<Edge> {
        let mut all = Vec::with_capacity(self.edge_count);
        all.extend(self.pending.iter().rev());
        let mut chunk = self.sealed.as_deref();
        while let Some(c) = chunk {
            all.extend(c.edges.iter().rev());
            chunk = c.parent.as_deref();
        }
        all
    }

    /// Number of constraints.
    pub fn edge_count(&self) -> usize {
        self.edge_count
    }

    /// Shares the constraints added so far with every later clone.
    pub fn seal(&mut self) {
        if self.pending.is_empty() {
            return;
        }
        let edges = std::mem::take(&mut self.pending);
        self.sealed = Some(Rc::new(EdgeChunk {
            parent: self.sealed.take(),
            edges,
        }));
    }

    /// Approximate heap bytes owned by this network alone (shared chunks not counted).
    pub fn own_bytes(&self) -> usize {
        self.earliest.len() * 8 + self.pending.len() * 16
    }

    /// The latest earliest time (the makespan of the earliest schedule).
    pub fn horizon(&self) -> Ticks {
        self.earliest.iter().copied().max().unwrap_or(0)
    }

    /// Adds a node at time `>= 0` and returns its index.
    pub fn add_node(&mut self) -> u32 {
        self.earliest.push(0);
        (self.earliest.len() - 1) as u32
    }

    /// Adds `t[to] >= t[from] + weight`, propagating; on inconsistency the
    /// network is left in an unspecified state and must be discarded.
    pub fn add(&mut self, from: u32, to: u32, weight: Ticks) -> Result<(), Inconsistent> {
        let n = self.earliest.len();
        if from as usize >= n || to as usize >= n {
            return Err(Inconsistent);
        }
        if from == to {
            return if weight > 0 {
                Err(Inconsistent)
            } else {
                Ok(())
            };
        }
        self.pending.push(Edge { from, to, weight });
        self.edge_count += 1;
        let candidate = self.earliest[from as usize].saturating_add(weight);
        if candidate <= self.earliest[to as usize] {
            return Ok(());
        }
        if to == 0 {
            return Err(Inconsistent);
        }
        self.earliest[to as usize] = candidate;
        self.propagate(to, from)
    }

    /// `t[b] - t[a]` in `[lo, hi]`.
    pub fn add_interval(
        &mut self,
        a: u32,
        b: u32,
        lo: Ticks,
        hi: Ticks,
    ) -> Result<(), Inconsistent> {
        if lo > hi {
            return Err(Inconsistent);
        }
        self.add(a, b, lo)?;
        self.add(b, a, -hi)
    }

    /// Fixes `node` at time `t`.
    pub fn fix(&mut self, node: u32, t: Ticks) -> Result<(), Inconsistent> {
        self.add_interval(0, node, t, t)
    }

    /// Calls `f` on every constraint, without collecting them.
    fn for_each_edge(&self, mut f: impl FnMut(&Edge)) {
        self.pending.iter().for_each(&mut f);
        let mut chunk = self.sealed.as_deref();
        while let Some(c) = chunk {
            c.edges.iter().for_each(&mut f);
            chunk = c.parent.as_deref();
        }
    }

    /// The constraints as a compressed adjacency (offsets per source node,
    /// then `(to, weight)` in one array): two allocations, whatever the size.
    fn adjacency(&self) -> (Vec<u32>, Vec<(u32, Ticks)>) {
        let n = self.earliest.len();
        let mut offsets = vec![0u32; n + 1];
        self.for_each_edge(|e| offsets[e.from as usize + 1] += 1);
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut targets = vec![(0u32, 0 as Ticks); offsets[n] as usize];
        self.for_each_edge(|e| {
            let slot = &mut fill[e.from as usize];
            targets[*slot as usize] = (e.to, e.weight);
            *slot += 1;
        });
        (offsets, targets)
    }

    /// Relaxes out of `start` after it was raised; fails when `guard` (the
    /// source of the new constraint) or the origin would be raised.
    fn propagate(&mut self, start: u32, guard: u32) -> Result<(), Inconsistent> {
        let n = self.earliest.len();
        let (offsets, targets) = self.adjacency();
        let mut queue = VecDeque::from([start]);
        let mut queued = vec![false; n];
        queued[start as usize] = true;
        // Each relaxation raises a node; with a consistent network before the
        // new edge, a node cannot be raised more than n times.
        let mut budget = (n as u64).saturating_mul(self.edge_count as u64 + 1) + 16;
        while let Some(node) = queue.pop_front() {
            queued[node as usize] = false;
            let base = self.earliest[node as usize];
            let out =
                &targets[offsets[node as usize] as usize..offsets[node as usize + 1] as usize];
            for &(next, weight) in out {
                let candidate = base.saturating_add(weight);
                if candidate > self.earliest[next as usize] {
                    if next == guard || next == 0 {
                        return Err(Inconsistent);
                    }
                    budget = budget.checked_sub(1).ok_or(Inconsistent)?;
                    self.earliest[next as usize] = candidate;
                    if !queued[next as usize] {
                        queued[next as usize] = true;
                        queue.push_back(next);
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_and_epsilon() {
        let mut stn = Stn::new();
        let a = stn.add_node();
        let b = stn.add_node();
        stn.add(a, b, EPSILON).unwrap();
        stn.add(0, a, 5000).unwrap();
        assert_eq!(stn.earliest(a), 5000);
        assert_eq!(stn.earliest(b), 5001);
        assert_eq!(stn.horizon(), 5001);
        stn.seal();
        let mut copy = stn.clone();
        let c = copy.add_node();
        copy.add(b, c, EPSILON).unwrap();
        assert_eq!(copy.edge_count(), 3);
        assert_eq!(stn.edge_count(), 2);
        assert_eq!(copy.edges().len(), 3);
    }

    #[test]
    fn upper_bound_pushes_start_later() {
        let mut stn = Stn::new();
        let start = stn.add_node();
        let end = stn.add_node();
        stn.add_interval(start, end, 2000, 3000).unwrap();
        let other = stn.add_node();
        stn.add(0, other, 10_000).unwrap();
        stn.add(other, end, EPSILON).unwrap();
        assert_eq!(stn.earliest(end), 10_001);
        assert_eq!(stn.earliest(start), 7001);
    }

    #[test]
    fn deadline_violation_is_detected() {
        let mut stn = Stn::new();
        let til = stn.add_node();
        stn.fix(til, 4000).unwrap();
        let a = stn.add_node();
        let b = stn.add_node();
        stn.add_interval(a, b, 5000, 5000).unwrap();
        assert_eq!(stn.add(b, til, -EPSILON), Err(Inconsistent));
    }

    #[test]
    fn positive_cycle_is_detected() {
        let mut stn = Stn::new();
        let a = stn.add_node();
        let b = stn.add_node();
        stn.add(a, b, 10).unwrap();
        assert_eq!(stn.add(b, a, -5), Err(Inconsistent));
        let mut ok = Stn::new();
        let a = ok.add_node();
        let b = ok.add_node();
        ok.add(a, b, 10).unwrap();
        ok.add(b, a, -10).unwrap();
        assert_eq!(ok.earliest(b), 10);
    }

    /// Earliest times by Bellman-Ford from scratch over `edges` on `n`
    /// nodes; `None` when there is a positive cycle (or the origin is raised).
    fn reference(n: usize, edges: &[(u32, u32, Ticks)]) -> Option<Vec<Ticks>> {
        let mut t = vec![0 as Ticks; n];
        for _ in 0..=n {
            let mut changed = false;
            for &(a, b, w) in edges {
                if t[a as usize] + w > t[b as usize] {
                    t[b as usize] = t[a as usize] + w;
                    changed = true;
                }
            }
            if !changed {
                return (t[0] == 0).then_some(t);
            }
        }
        None
    }

    proptest::proptest! {
        /// Adding constraints one by one agrees with a from-scratch solve
        /// after every step: same earliest times, inconsistency at the same step.
        #[test]
        fn incremental_agrees_with_bellman_ford(
            nodes in 2usize..8,
            raw in proptest::collection::vec((0u32..8, 0u32..8, -20i64..20), 1..24),
            seal_every in 1usize..5,
        ) {
            let mut stn = Stn::new();
            for _ in 1..nodes {
                stn.add_node();
            }
            let mut added = Vec::new();
            for (k, &(a, b, w)) in raw.iter().enumerate() {
                let (a, b) = (a % nodes as u32, b % nodes as u32);
                added.push((a, b, w));
                let expected = reference(nodes, &added);
                let got = stn.add(a, b, w);
                match expected {
                    None => {
                        proptest::prop_assert!(got.is_err(), "step {}: {:?} should be inconsistent", k, added);
                        break;
                    }
                    Some(times) => {
                        proptest::prop_assert!(got.is_ok(), "step {}: {:?} is consistent", k, added);
                        proptest::prop_assert_eq!(stn.earliest_all(), &times[..]);
                    }
                }
                if k % seal_every == 0 {
                    stn.seal();
                }
            }
        }
    }

    #[test]
    fn ticks_format_exactly() {
        assert_eq!(format_ticks(12_000), "12.000");
        assert_eq!(format_ticks(1), "0.001");
        assert_eq!(format_ticks(-1500), "-1.500");
        assert_eq!(to_ticks(0.0015), Some(2));
        assert_eq!(to_ticks(f64::NAN), None);
    }
}
