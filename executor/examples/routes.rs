//! Prints the default routes: length, mean journey time at the mid speeds and
//! the share of each terrain along them (the table in docs/sim.md).
//!
//! `cargo run --release -p executor --example routes`

use executor::config::SimConfig;
use executor::world::{RouteSpec, World};
use generators::map::Terrain;

fn main() {
    let cfg = SimConfig::builtin();
    let map = generators::map::scotland().expect("built-in map");
    let (world, routes) = World::build(&map, &RouteSpec::defaults(), &cfg.world).expect("world");
    println!(
        "world grid {} x {} cells of {} m, {} road cells",
        world.graph.grid.nx,
        world.graph.grid.ny,
        world.graph.grid.delta,
        world.graph.node_count()
    );
    println!(
        "| # | route | km | min at mid speed | rough | mountainous | urban | suburban | forested |"
    );
    println!("|---:|---|---:|---:|---:|---:|---:|---:|---:|");
    for (i, r) in routes.iter().enumerate() {
        let mut share = [0.0f64; 5];
        let mut time = 0.0;
        for (k, w) in r.points.windows(2).enumerate() {
            let len = w[0].dist(w[1]);
            let t = world.terrain_at(w[0].lerp(w[1], 0.5));
            let idx = Terrain::ALL.iter().position(|&x| x == t).unwrap_or(0);
            share[idx] += len;
            let b = r.bounds[k];
            time += len / ((b.vmin + b.vmax) / 2.0);
        }
        let total: f64 = share.iter().sum();
        print!(
            "| {} | {} | {:.1} | {:.1} |",
            i + 1,
            r.spec.name(),
            r.length() / 1000.0,
            time / 60.0
        );
        for s in share {
            print!(" {:.0} % |", 100.0 * s / total.max(1.0));
        }
        println!();
    }
}
