//! Mission numbers per seed, for benchmarks/results/generators.md:
//! candidates, destinations, how the candidates spread over the
//! destinations' routes ("streams"), and the reward peaks.
//!
//! `cargo run --release -p generators --example mission_stats [uav|quad|quad-indoor] [heuristic] [SEEDS]`

use generators::map::scotland;
use generators::sat::mission::{generate, MissionConfig, PdSource, Vehicle};
use std::collections::HashSet;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let vehicle = match args.first().map(String::as_str) {
        Some("quad") => Vehicle::QuadOperate,
        _ => Vehicle::Uav,
    };
    let heuristic = args.iter().any(|a| a == "heuristic");
    let seeds: u64 = args.iter().find_map(|a| a.parse().ok()).unwrap_or(5);
    let map = scotland().expect("built-in map");
    println!("| seed | candidates | destinations | streams reached (prior share) | travelling particles inside a candidate | peak reward max / mean | peak times min .. median .. max (s) |");
    println!("|---|---|---|---|---|---|---|");
    for seed in 1..=seeds {
        let mut cfg = MissionConfig::new(vehicle);
        cfg.seed = seed;
        if heuristic {
            cfg.pd = PdSource::Heuristic;
        }
        let m = generate(&map, &cfg).expect("mission");
        let Some(sim) = &m.simulation else {
            println!(
                "| {seed} | {} | none in the sector | | | | |",
                m.candidates.len()
            );
            continue;
        };
        let dests = &sim.destinations;
        // A destination's stream is reached when a candidate covers a cell
        // of its route at least 10 km from the LKP.
        let mut reached = 0;
        let mut share = 0.0;
        for d in dests {
            let cells: HashSet<usize> = d
                .path
                .iter()
                .map(|&n| m.graph.node_cell[n as usize] as usize)
                .filter(|&c| m.graph.grid.centre(c).dist(m.lkp) >= 10_000.0)
                .collect();
            let hit = m
                .candidates
                .iter()
                .any(|c| c.covered.iter().any(|x| cells.contains(x)));
            if hit {
                reached += 1;
                share += d.prior;
            }
        }
        // Of the particles still travelling at each checkpoint k >= 1, the
        // share inside some candidate's area (mean over the checkpoints).
        let covered: HashSet<usize> = m
            .candidates
            .iter()
            .flat_map(|c| c.covered.iter().copied())
            .collect();
        let (mut inside, mut travelling) = (0usize, 0usize);
        for j in 0..2000 {
            let tr = sim.particle(seed, j);
            for k in 1..=cfg.checkpoints {
                let t = k as f64 * cfg.spacing;
                if let Some(n) = sim.en_route(&tr, t) {
                    travelling += 1;
                    if covered.contains(&(m.graph.node_cell[n as usize] as usize)) {
                        inside += 1;
                    }
                }
            }
        }
        let coverage = 100.0 * inside as f64 / travelling.max(1) as f64;
        let peaks: Vec<f64> = m.candidates.iter().map(|c| c.reward).collect();
        let max = peaks.iter().copied().fold(0.0, f64::max);
        let mean = peaks.iter().sum::<f64>() / peaks.len().max(1) as f64;
        // When each candidate's reward peaks (first step at the peak value).
        let mut times: Vec<f64> = m
            .candidates
            .iter()
            .filter_map(|c| {
                c.steps
                    .iter()
                    .find(|s| (s.1 - c.reward).abs() < 1e-9)
                    .map(|s| s.0)
            })
            .collect();
        times.sort_by(f64::total_cmp);
        let t = |q: f64| {
            times
                .get(((times.len() as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0.0)
        };
        println!(
            "| {seed} | {} | {} | {reached}/{} ({:.0} %) | {coverage:.0} % | {max:.3} / {mean:.3} | {:.0} .. {:.0} .. {:.0} |",
            m.candidates.len(),
            dests.len(),
            dests.len(),
            100.0 * share,
            t(0.0),
            t(0.5),
            t(1.0)
        );
    }
}
