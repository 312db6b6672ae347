//! Monte Carlo simulation on the Scotland grid: 10,000 particles and 17
//! checkpoints 150 s apart at δ = 500 m (Sect. 8.1 of the paper), plus the
//! whole UAV mission pipeline.
//!
//! `cargo bench -p generators --bench mcs`

use criterion::{criterion_group, criterion_main, Criterion};
use generators::geom::Projection;
use generators::map::{scotland, PlaneMap};
use generators::sat::grid::{RoadGraph, Sector};
use generators::sat::mcs::{checkpoints, MarginalCount, Simulation};
use generators::sat::mission::{generate, MissionConfig, Vehicle};
use generators::sat::paths::PathTree;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let map = scotland().expect("map");
    let cfg = MissionConfig::new(Vehicle::Uav);
    let pr = Projection::new(cfg.lkp.lat, cfg.lkp.lon);
    let pm = PlaneMap::new(&map, pr);
    let lkp = pr.forward(cfg.lkp.lat, cfg.lkp.lon);
    let radius = cfg.horizon() * pm.max_road_speed();
    let sector = Sector::from_bearing(lkp, cfg.bearing_deg, cfg.half_angle_deg, radius);
    let g = RoadGraph::build(&pm, &sector, cfg.delta);
    let src = g.nearest_node(lkp, 2500.0).expect("road at LKP");
    let tree = PathTree::new(&g, src);
    let dests: Vec<(String, u32, f64)> = map
        .most_populous(15)
        .into_iter()
        .filter_map(|p| {
            let q = pr.forward(p.pos.lat, p.pos.lon);
            let n = g.nearest_node(q, 2500.0)?;
            (sector.contains(q) && n != src && tree.reaches(n)).then(|| (p.name.clone(), n, 1.0))
        })
        .collect();
    let sim = Simulation::new(&g, &tree, &dests).expect("simulation");
    let times = checkpoints(cfg.horizon(), cfg.checkpoints);
    eprintln!(
        "grid {} x {} = {} cells, {} road nodes, {} edges, {} destinations",
        g.grid.nx,
        g.grid.ny,
        g.grid.len(),
        g.node_count(),
        g.edge_count(),
        sim.destinations.len()
    );
    let mut grp = c.benchmark_group("scotland");
    grp.sample_size(20);
    grp.bench_function("mcs_10000_particles_17_checkpoints", |b| {
        b.iter(|| black_box(sim.run(1, 10_000, &times, MarginalCount::All)))
    });
    grp.bench_function("road_graph_build", |b| {
        b.iter(|| black_box(RoadGraph::build(&pm, &sector, cfg.delta)))
    });
    grp.bench_function("dijkstra", |b| b.iter(|| black_box(PathTree::new(&g, src))));
    grp.bench_function("uav_mission_end_to_end", |b| {
        b.iter(|| black_box(generate(&map, &cfg).expect("mission")))
    });
    grp.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
