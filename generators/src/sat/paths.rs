//! Shortest paths on the road graph (Dijkstra, travel time length/v_max per
//! edge, the length being the road's own inside the two cells),
//! with the slowest-speed time along the same paths for the windows.

use super::grid::RoadGraph;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A shortest-path tree from one source node.
#[derive(Clone, Debug, PartialEq)]
pub struct PathTree {
    pub source: u32,
    /// Earliest arrival (all edges at `v_max`), seconds; infinite when unreachable.
    pub fast: Vec<f64>,
    /// Latest arrival along the same path (all edges at `v_min`), seconds.
    pub slow: Vec<f64>,
    /// Predecessor on the path (`u32::MAX` at the source and unreachable nodes).
    pub parent: Vec<u32>,
}

#[derive(PartialEq)]
struct Item(f64, u32);
impl Eq for Item {}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on time, ties by node id: deterministic.
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl PathTree {
    /// Dijkstra from `source`.
    pub fn new(g: &RoadGraph, source: u32) -> PathTree {
        let n = g.node_count();
        let mut fast = vec![f64::INFINITY; n];
        let mut slow = vec![f64::INFINITY; n];
        let mut parent = vec![u32::MAX; n];
        let mut done = vec![false; n];
        let mut heap = BinaryHeap::new();
        if (source as usize) < n {
            fast[source as usize] = 0.0;
            slow[source as usize] = 0.0;
            heap.push(Item(0.0, source));
        }
        while let Some(Item(t, u)) = heap.pop() {
            let ui = u as usize;
            if done[ui] {
                continue;
            }
            done[ui] = true;
            for &(v, sp) in g.neighbours(u) {
                let vi = v as usize;
                let nt = t + sp.fastest_time();
                if !done[vi] && nt < fast[vi] {
                    fast[vi] = nt;
                    slow[vi] = slow[ui] + sp.slowest_time();
                    parent[vi] = u;
                    heap.push(Item(nt, v));
                }
            }
        }
        PathTree {
            source,
            fast,
            slow,
            parent,
        }
    }

    /// True when `n` is reachable.
    pub fn reaches(&self, n: u32) -> bool {
        self.fast.get(n as usize).is_some_and(|t| t.is_finite())
    }

    /// The node path from the source to `n` (empty when unreachable).
    pub fn path_to(&self, n: u32) -> Vec<u32> {
        if !self.reaches(n) {
            return Vec::new();
        }
        let mut v = vec![n];
        let mut cur = n;
        while cur != self.source {
            match self.parent.get(cur as usize) {
                Some(&p) if p != u32::MAX && v.len() <= self.parent.len() => {
                    v.push(p);
                    cur = p;
                }
                _ => return Vec::new(),
            }
        }
        v.reverse();
        v
    }
}
