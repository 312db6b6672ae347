//! Criterion benches of the grounder on large corpus instances (parsing
//! excluded). Skipped, with a message, when the corpus is absent.
//!
//!     cargo bench -p planner --bench ground

use criterion::{criterion_group, criterion_main, Criterion};
use planner::ground::{ground, GroundOptions};
use std::path::PathBuf;

const CASES: [(&str, &str, &str); 5] = [
    (
        "ipc2002-complex/satellite-hand-coded",
        "domain.pddl",
        "p05.pddl",
    ),
    (
        "ipc2004-temporal/airport-temporal-adl",
        "domain.pddl",
        "p20.pddl",
    ),
    (
        "ipc2004-temporal/pipesworld-tankage-temporal-strips",
        "domain.pddl",
        "p10.pddl",
    ),
    (
        "ipc2006-metrictime/openstacks-metric-time",
        "domain.pddl",
        "p10.pddl",
    ),
    (
        "ipc2002-simpletime/depots-hand-coded",
        "domain.pddl",
        "p01.pddl",
    ),
];

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

fn bench(c: &mut Criterion) {
    let root = corpus();
    let mut group = c.benchmark_group("ground");
    group.sample_size(10);
    for (folder, dom, prob) in CASES {
        let dir = root.join(folder);
        let (Ok(dt), Ok(pt)) = (
            std::fs::read_to_string(dir.join(dom)),
            std::fs::read_to_string(dir.join(prob)),
        ) else {
            eprintln!("corpus instance {folder}/{prob} absent: skipped");
            continue;
        };
        let (Ok(d), Ok(p)) = (
            pddl::parse::parse_domain(&dt, pddl::FileId(0)),
            pddl::parse::parse_problem(&pt, pddl::FileId(1)),
        ) else {
            eprintln!("{folder}/{prob} does not parse: skipped");
            continue;
        };
        let name = format!("{}/{prob}", folder.rsplit('/').next().unwrap_or(folder));
        group.bench_function(name, |b| {
            b.iter(|| ground(&d, &p, &GroundOptions::default()).map(|g| g.stats.actions))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
