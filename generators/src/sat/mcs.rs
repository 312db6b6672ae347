//! Monte Carlo simulation of the target (Sects. 5.2-5.3 of the paper):
//! particles pick a destination by the prior, follow its shortest path and
//! jump to the next cell after `l/v`, `l` the edge's road length (δ along a
//! grid row, up to δ·√2 on a diagonal) and `v` uniform in its speed bounds.
//!
//! Deterministic: particle `j` draws from its own ChaCha8 stream `j` of the
//! seed, so the result does not depend on how rayon splits the work.

use super::grid::RoadGraph;
use super::paths::PathTree;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// A destination: a graph node and its prior probability.
#[derive(Clone, Debug, PartialEq)]
pub struct Destination {
    pub name: String,
    pub node: u32,
    pub prior: f64,
    /// The node path from the source.
    pub path: Vec<u32>,
}

/// One particle's realisation: its destination and the time it enters each
/// node of the destination's path (`enter[0] = 0` at the source).
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub destination: usize,
    pub enter: Vec<f64>,
}

/// The simulation set-up.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    pub destinations: Vec<Destination>,
    pub delta: f64,
    /// Cumulative priors (normalised), for sampling.
    cumulative: Vec<f64>,
    /// `(v_min, v_max, length)` of each destination path's edges.
    speeds: Vec<Vec<(f64, f64, f64)>>,
}

/// Which particles a checkpoint's marginal counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarginalCount {
    /// Every particle, those that have arrived at their destination's cell
    /// included: `q = count / M`, the paper's definition (Sect. 5.3).
    All,
    /// Only the particles still travelling (arrived ones leave the count).
    EnRoute,
}

/// Marginal distributions at the checkpoints.
#[derive(Clone, Debug, PartialEq)]
pub struct Marginals {
    pub particles: usize,
    pub times: Vec<f64>,
    /// For each checkpoint: `(node, particle count)` sorted by node.
    pub counts: Vec<Vec<(u32, u32)>>,
    /// For each checkpoint and destination (the particles heading there, a
    /// "stream"): `(node, particle count)` sorted by node.
    pub streams: Vec<Vec<Vec<(u32, u32)>>>,
}

impl Marginals {
    /// No particle at any of `times`.
    pub fn empty(times: &[f64]) -> Marginals {
        Marginals {
            particles: 0,
            times: times.to_vec(),
            counts: vec![Vec::new(); times.len()],
            streams: vec![Vec::new(); times.len()],
        }
    }
}

fn tally(nodes: impl Iterator<Item = u32>) -> Vec<(u32, u32)> {
    let mut nodes: Vec<u32> = nodes.filter(|&n| n != u32::MAX).collect();
    nodes.sort_unstable();
    let mut out: Vec<(u32, u32)> = Vec::new();
    for n in nodes {
        match out.last_mut() {
            Some(e) if e.0 == n => e.1 += 1,
            _ => out.push((n, 1)),
        }
    }
    out
}

impl Marginals {
    /// The approximated probability `q_v^{t_k}` of node `v` at checkpoint `k`.
    pub fn probability(&self, k: usize, node: u32) -> f64 {
        let Some(c) = self.counts.get(k) else {
            return 0.0;
        };
        match c.binary_search_by_key(&node, |e| e.0) {
            Ok(i) => c[i].1 as f64 / self.particles.max(1) as f64,
            Err(_) => 0.0,
        }
    }

    /// Up to `n` nodes at checkpoint `k`, most probable first (ties: smallest
    /// id), each `far_enough` from every one chosen before.
    pub fn modes(&self, k: usize, n: usize, far_enough: impl Fn(u32, u32) -> bool) -> Vec<u32> {
        let Some(c) = self.counts.get(k) else {
            return Vec::new();
        };
        let mut order: Vec<&(u32, u32)> = c.iter().collect();
        order.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let mut out: Vec<u32> = Vec::new();
        for &&(node, _) in &order {
            if out.len() >= n {
                break;
            }
            if out.iter().all(|&o| far_enough(o, node)) {
                out.push(node);
            }
        }
        out
    }

    /// The most probable node of stream `d` (the particles heading to
    /// destination `d`) at checkpoint `k`, with its particle count.
    pub fn stream_mode(&self, k: usize, d: usize) -> Option<(u32, u32)> {
        let c = self.streams.get(k)?.get(d)?;
        c.iter()
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            .copied()
    }

    /// The sum of the probabilities at checkpoint `k` (1 when every particle counts).
    pub fn total(&self, k: usize) -> f64 {
        self.counts.get(k).map_or(0.0, |c| {
            c.iter().map(|e| e.1 as f64).sum::<f64>() / self.particles.max(1) as f64
        })
    }

    /// The most probable node at checkpoint `k` (ties: smallest node id).
    pub fn mode(&self, k: usize) -> Option<(u32, f64)> {
        let c = self.counts.get(k)?;
        let best = c.iter().max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))?;
        Some((best.0, best.1 as f64 / self.particles.max(1) as f64))
    }
}

/// Why a simulation cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("no destination is reachable from the last known position along the roads")]
    NoDestination,
    #[error("destination priors must be finite, non-negative and not all zero")]
    BadPrior,
}

impl Simulation {
    /// Builds the simulation for `(name, node, prior)` destinations; the
    /// unreachable ones are dropped and the priors renormalised.
    pub fn new(
        g: &RoadGraph,
        tree: &PathTree,
        dests: &[(String, u32, f64)],
    ) -> Result<Simulation, SimError> {
        if dests.iter().any(|d| !d.2.is_finite() || d.2 < 0.0) {
            return Err(SimError::BadPrior);
        }
        let mut destinations: Vec<Destination> = dests
            .iter()
            .filter(|d| d.2 > 0.0 && tree.reaches(d.1))
            .map(|d| Destination {
                name: d.0.clone(),
                node: d.1,
                prior: d.2,
                path: tree.path_to(d.1),
            })
            .filter(|d| !d.path.is_empty())
            .collect();
        let total: f64 = destinations.iter().map(|d| d.prior).sum();
        if destinations.is_empty() || total <= 0.0 {
            return Err(SimError::NoDestination);
        }
        let mut acc = 0.0;
        let mut cumulative = Vec::new();
        for d in &mut destinations {
            d.prior /= total;
            acc += d.prior;
            cumulative.push(acc);
        }
        let speeds = destinations
            .iter()
            .map(|d| {
                d.path
                    .windows(2)
                    .map(|w| {
                        g.edge(w[0], w[1])
                            .map_or((1.0, 1.0, g.grid.delta), |e| (e.vmin, e.vmax, e.length))
                    })
                    .collect()
            })
            .collect();
        Ok(Simulation {
            destinations,
            delta: g.grid.delta,
            cumulative,
            speeds,
        })
    }

    /// The realisation of particle `j` for `seed`.
    pub fn particle(&self, seed: u64, j: u64) -> Trajectory {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(j);
        let u: f64 = rng.random();
        let destination = self
            .cumulative
            .iter()
            .position(|&c| u < c)
            .unwrap_or(self.cumulative.len().saturating_sub(1));
        let mut enter = Vec::with_capacity(self.speeds[destination].len() + 1);
        let mut t = 0.0;
        enter.push(t);
        for &(lo, hi, length) in &self.speeds[destination] {
            let v = if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            };
            t += length / v;
            enter.push(t);
        }
        Trajectory { destination, enter }
    }

    /// The node of a trajectory at time `t` (it stays at its destination).
    pub fn position(&self, tr: &Trajectory, t: f64) -> u32 {
        let k = tr.enter.partition_point(|&e| e <= t).saturating_sub(1);
        self.destinations[tr.destination].path[k]
    }

    /// The node of a trajectory at time `t` while it is still travelling;
    /// `None` once it has reached its destination (its journey, and the
    /// search for it, is over).
    pub fn en_route(&self, tr: &Trajectory, t: f64) -> Option<u32> {
        let path = &self.destinations[tr.destination].path;
        let k = tr.enter.partition_point(|&e| e <= t).saturating_sub(1);
        (k + 1 < path.len()).then(|| path[k])
    }

    /// The `(v_min, v_max, length)` of the edges along destination `d`'s path.
    pub fn edges(&self, d: usize) -> &[(f64, f64, f64)] {
        self.speeds.get(d).map_or(&[], |v| v.as_slice())
    }

    /// Runs `m` particles and counts them at each checkpoint time, all of
    /// them or only those still travelling (`which`).
    pub fn run(&self, seed: u64, m: usize, times: &[f64], which: MarginalCount) -> Marginals {
        let nt = times.len();
        // Per particle: its destination, then its node at each checkpoint.
        let mut per = vec![0u32; m * (nt + 1)];
        per.par_chunks_mut(nt + 1)
            .with_min_len(256)
            .enumerate()
            .for_each(|(j, row)| {
                let tr = self.particle(seed, j as u64);
                row[0] = tr.destination as u32;
                for (slot, &t) in row[1..].iter_mut().zip(times) {
                    *slot = match which {
                        MarginalCount::All => self.position(&tr, t),
                        MarginalCount::EnRoute => self.en_route(&tr, t).unwrap_or(u32::MAX),
                    };
                }
            });
        let rows = || per.chunks(nt + 1);
        let counts = (0..nt).map(|k| tally(rows().map(|r| r[k + 1]))).collect();
        let streams = (0..nt)
            .map(|k| {
                (0..self.destinations.len())
                    .map(|d| tally(rows().filter(|r| r[0] == d as u32).map(|r| r[k + 1])))
                    .collect()
            })
            .collect();
        Marginals {
            particles: m,
            times: times.to_vec(),
            counts,
            streams,
        }
    }
}

/// Checkpoint times `t_k = k·T/n`, `k = 0..=n`.
pub fn checkpoints(horizon: f64, n: usize) -> Vec<f64> {
    let n = n.max(1);
    (0..=n).map(|k| horizon * k as f64 / n as f64).collect()
}
