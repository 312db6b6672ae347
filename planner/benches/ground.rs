//! Criterion benches of the grounder on large corpus instances (parsing
//! excluded). Skipped, with a message, when the corpus is absent.
//!
//!     cargo bench -p planner --bench ground
//!     cargo bench -p planner --bench ground -- depots   # one case

use criterion::{criterion_group, criterion_main, Criterion};
use planner::ground::{ground, GroundOptions};
use std::path::PathBuf;

/// The largest instances of their domains (issue 4's slow cases among them):
/// `(folder, domain file, problem file)`.
const CASES: [(&str, &str, &str); 6] = [
    (
        "ipc2002-complex/satellite-hand-coded",
        "domain.pddl",
        "p13.pddl",
    ),
    (
        "ipc2004-temporal/satellite-complex-strips",
        "domain.pddl",
        "p33.pddl",
    ),
    (
        "ipc2004-temporal/airport-temporal-adl",
        "domain.pddl",
        "p50.pddl",
    ),
    (
        "ipc2004-temporal/pipesworld-tankage-temporal-strips",
        "domain.pddl",
        "p50.pddl",
    ),
    (
        "ipc2006-metrictime/openstacks-metric-time",
        "domain.pddl",
        "p20.pddl",
    ),
    ("ipc2002-time/depots-hand-coded", "domain.pddl", "p04.pddl"),
];

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

fn bench(c: &mut Criterion) {
    let root = corpus();
    let mut group = c.benchmark_group("ground");
    // Seconds per run on the largest cases: the fewest samples criterion
    // takes, and a short window (it stretches it to fit the samples).
    group.sample_size(10);
    group.warm_up_time(std::time::Duration::from_secs(1));
    group.measurement_time(std::time::Duration::from_secs(5));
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
