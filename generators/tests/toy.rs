//! The paper's toy example (Figs. 4-5): three destinations with priors
//! 0.5 / 0.3 / 0.2 on a small road network, δ = 10, checkpoints 15, 30, 45.
//! The Monte Carlo marginals must match the exact marginals, computed by
//! numerical convolution of the jump-time densities, within Monte Carlo error.

use generators::geom::{Point, Projection};
use generators::map::{PlaneMap, PlaneRoad, RoadClass, Terrain};
use generators::sat::grid::{RoadGraph, Sector};
use generators::sat::mcs::{MarginalCount, Simulation};
use generators::sat::paths::PathTree;

const DELTA: f64 = 10.0;

fn road(a: (f64, f64), b: (f64, f64), vmin: f64, vmax: f64) -> PlaneRoad {
    // Cell (i, j) has its centre at ((i + 0.5)·δ, (j + 0.5)·δ) relative to the grid origin.
    let p = |c: (f64, f64)| Point::new((c.0 + 0.5) * DELTA, (c.1 + 0.5) * DELTA);
    PlaneRoad {
        name: "r".into(),
        class: RoadClass::ARoad,
        vmin,
        vmax,
        points: vec![p(a), p(b)],
    }
}

/// v0=(0,0) a=(1,0) b=(2,0) d1=(3,0); c=(1,1) d2=(1,2); d=(2,1) d3=(3,1).
fn toy() -> (RoadGraph, PathTree, Simulation) {
    let roads = vec![
        road((0.0, 0.0), (1.0, 0.0), 0.8, 1.2),
        road((1.0, 0.0), (2.0, 0.0), 0.5, 1.0),
        road((2.0, 0.0), (3.0, 0.0), 0.5, 1.0),
        road((1.0, 0.0), (1.0, 1.0), 1.0, 1.5),
        road((1.0, 1.0), (1.0, 2.0), 0.8, 1.0),
        road((1.0, 1.0), (2.0, 1.0), 1.0, 2.0),
        road((2.0, 1.0), (3.0, 1.0), 0.5, 0.8),
    ];
    let map = PlaneMap {
        projection: Projection::new(56.0, -4.0),
        default_terrain: Terrain::Rough,
        roads,
        places: vec![],
        regions: vec![],
        obstacles: vec![],
        coast: vec![],
    };
    // The north-east quadrant from the origin: the grid starts at (0, 0).
    let apex = Point::new(0.0, 0.0);
    let sector = Sector::from_bearing(apex, 45.0, 45.0, 60.0);
    let g = RoadGraph::build(&map, &sector, DELTA);
    let node = |i: f64, j: f64| {
        g.nearest_node(Point::new((i + 0.5) * DELTA, (j + 0.5) * DELTA), 1.0)
            .expect("node")
    };
    let tree = PathTree::new(&g, node(0.0, 0.0));
    let dests = vec![
        ("d1".into(), node(3.0, 0.0), 0.5),
        ("d2".into(), node(1.0, 2.0), 0.3),
        ("d3".into(), node(3.0, 1.0), 0.2),
    ];
    let sim = Simulation::new(&g, &tree, &dests).expect("simulation");
    (g, tree, sim)
}

/// Histogram (bin width h) of T = δ/U, U ~ U[a, b].
fn jump_density(a: f64, b: f64, h: f64, bins: usize) -> Vec<f64> {
    let cdf = |t: f64| {
        if t <= 0.0 {
            0.0
        } else {
            ((b - (DELTA / t).clamp(a, b)) / (b - a)).clamp(0.0, 1.0)
        }
    };
    (0..bins)
        .map(|i| cdf((i + 1) as f64 * h) - cdf(i as f64 * h))
        .collect()
}

fn convolve(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut out = vec![0.0; n];
    for (i, &xi) in x.iter().enumerate().filter(|e| *e.1 > 0.0) {
        for (j, &yj) in y.iter().enumerate().take(n - i) {
            out[i + j] += xi * yj;
        }
    }
    out
}

#[test]
fn toy_graph_and_shortest_paths() {
    let (g, tree, sim) = toy();
    assert_eq!(g.node_count(), 8);
    assert_eq!(g.edge_count(), 7);
    let lens: Vec<usize> = sim.destinations.iter().map(|d| d.path.len()).collect();
    assert_eq!(lens, [4, 4, 5], "v0-a-b-d1, v0-a-c-d2, v0-a-c-d-d3");
    // Earliest arrival at d1: 10/1.2 + 10/1 + 10/1.
    let d1 = sim.destinations[0].node as usize;
    assert!((tree.fast[d1] - (10.0 / 1.2 + 20.0)).abs() < 1e-9);
    assert!((tree.slow[d1] - (10.0 / 0.8 + 40.0)).abs() < 1e-9);
}

#[test]
fn marginals_match_exact_within_monte_carlo_error() {
    let (_g, _tree, sim) = toy();
    let times = [0.0, 15.0, 30.0, 45.0];
    let m = 100_000;
    let marg = sim.run(7, m, &times, MarginalCount::All);
    // Exact: P(node k of path w at t) = P(S_k <= t) - P(S_{k+1} <= t), S the jump-time sums;
    // arrived particles stay at their destination (k = last: P(S_last <= t)), q = count / M.
    let (h, bins) = (0.01, 8000);
    let mut exact: std::collections::BTreeMap<(usize, u32), f64> = Default::default();
    for d in &sim.destinations {
        let mut dist = vec![0.0; bins];
        dist[0] = 1.0; // S_0 = 0
        let mut cdfs = vec![dist.clone()];
        for w in d.path.windows(2) {
            let e = _g.edge(w[0], w[1]).expect("edge");
            dist = convolve(&dist, &jump_density(e.vmin, e.vmax, h, bins));
            cdfs.push(dist.clone());
        }
        for (ti, &t) in times.iter().enumerate() {
            let upto = |hist: &Vec<f64>| -> f64 {
                hist.iter()
                    .take(((t / h).floor() as usize + 1).min(bins))
                    .sum()
            };
            for k in 0..d.path.len() {
                let later = cdfs.get(k + 1).map_or(0.0, upto);
                let p = upto(&cdfs[k]) - later;
                *exact.entry((ti, d.path[k])).or_insert(0.0) += d.prior * p;
            }
        }
    }
    let mut checked = 0;
    for (&(ti, node), &p) in &exact {
        let q = marg.probability(ti, node);
        let p = p.clamp(0.0, 1.0);
        let sigma = (p * (1.0 - p) / m as f64).sqrt();
        assert!(
            (q - p).abs() <= 4.5 * sigma + 3e-3,
            "checkpoint {ti} node {node}: MC {q:.4} exact {p:.4}"
        );
        checked += 1;
    }
    assert!(checked >= 15);
    // The paper's q = count / M: every particle counts, arrived or not.
    for k in 0..times.len() {
        assert!(
            (marg.total(k) - 1.0).abs() < 1e-12,
            "checkpoint {k}: {}",
            marg.total(k)
        );
    }
    let en_route = sim.run(7, m, &times, MarginalCount::EnRoute);
    assert!(en_route.total(3) < 0.9, "{}", en_route.total(3));
    // At t=0 everything is at v0.
    assert!((marg.probability(0, sim.destinations[0].path[0]) - 1.0).abs() < 1e-12);
    // At t=15 every particle is at a; at t=30 they spread over several cells.
    assert_eq!(marg.counts[1].len(), 1, "{:?}", marg.counts);
    assert!(marg.counts[2].len() >= 3, "{:?}", marg.counts);
}

#[test]
fn same_seed_same_particles_any_thread_count() {
    let (_g, _tree, sim) = toy();
    let times = [15.0, 30.0, 45.0];
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| sim.run(3, 5000, &times, MarginalCount::All));
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| sim.run(3, 5000, &times, MarginalCount::All));
    assert_eq!(one, two);
    assert_ne!(one, sim.run(4, 5000, &times, MarginalCount::All));
}
