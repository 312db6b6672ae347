//! Parser throughput over the largest corpus files (`Throughput::Bytes`).
//!
//! Run: `CARGO_TARGET_DIR=target-parse cargo bench -p pddl --bench parse`.
//! Inputs: the largest problem file of the corpus, a large TIL problem, and
//! the largest domain file; when the corpus (`$TPLAN_CORPUS` or
//! `../shared/benchmarks`) is absent the bench says so and measures nothing.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use pddl::parse::{parse_domain, parse_problem};
use pddl::FileId;
use std::hint::black_box;
use std::path::PathBuf;

fn corpus() -> PathBuf {
    std::env::var("TPLAN_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|_| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/benchmarks")))
}

/// (label, relative path, is_domain)
const INPUTS: &[(&str, &str, bool)] = &[
    (
        "problem/satellite-complex-tw-p33 (3.8 MB, TILs)",
        "ipc2004-temporal/satellite-complex-time-windows-strips/p33.pddl",
        false,
    ),
    (
        "problem/satellite-hand-coded-p13 (2.9 MB)",
        "ipc2002-complex/satellite-hand-coded/p13.pddl",
        false,
    ),
    (
        "problem/airport-tw-p50",
        "ipc2004-temporal/airport-temporal-time-windows-adl/p50.pddl",
        false,
    ),
    (
        "domain/airport-temporal-adl-p50",
        "ipc2004-temporal/airport-temporal-adl/p50-domain.pddl",
        true,
    ),
    (
        "domain/pipesworld-preferences-complex",
        "ipc2006-complexpreferences/pipesworld-preferences-complex/domain.pddl",
        true,
    ),
];

fn bench(c: &mut Criterion) {
    let root = corpus();
    if !root.is_dir() {
        eprintln!("corpus absent at {}: nothing to measure", root.display());
        return;
    }
    let mut g = c.benchmark_group("parse");
    for (label, rel, is_domain) in INPUTS {
        let Ok(text) = std::fs::read_to_string(root.join(rel)) else {
            eprintln!("{rel} absent: skipped");
            continue;
        };
        g.throughput(Throughput::Bytes(text.len() as u64));
        if *is_domain {
            g.bench_function(*label, |b| {
                b.iter(|| parse_domain(black_box(&text), FileId(0)).is_ok())
            });
        } else {
            g.bench_function(*label, |b| {
                b.iter(|| parse_problem(black_box(&text), FileId(0)).is_ok())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
