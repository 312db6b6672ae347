//! Parser throughput over the largest corpus files (`Throughput::Bytes`).
//!
//! Run: `CARGO_TARGET_DIR=target-parse cargo bench -p pddl --bench parse`.
//! Two groups: `parse` measures wall time; `parse-cpu` measures the
//! thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), which stays meaningful on
//! a machine shared with other jobs.
//! Inputs: the largest problem file of the corpus, a large TIL problem, and
//! the largest domain file; when the corpus (`$TPLAN_CORPUS` or
//! `../shared/benchmarks`) is absent the bench says so and measures nothing.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use pddl::parse::{parse_domain, parse_problem};
use pddl::FileId;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// CPU time consumed by the calling thread.
fn thread_cpu() -> Duration {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32)
}

fn parse_once(text: &str, is_domain: bool) -> bool {
    if is_domain {
        parse_domain(black_box(text), FileId(0)).is_ok()
    } else {
        parse_problem(black_box(text), FileId(0)).is_ok()
    }
}

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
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
    let inputs: Vec<(&str, String, bool)> = INPUTS
        .iter()
        .filter_map(
            |(label, rel, is_domain)| match std::fs::read_to_string(root.join(rel)) {
                Ok(text) => {
                    assert!(parse_once(&text, *is_domain), "{rel} does not parse");
                    Some((*label, text, *is_domain))
                }
                Err(_) => {
                    eprintln!("{rel} absent: skipped");
                    None
                }
            },
        )
        .collect();
    let mut g = c.benchmark_group("parse");
    for (label, text, is_domain) in &inputs {
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.bench_function(*label, |b| b.iter(|| parse_once(text, *is_domain)));
    }
    g.finish();
    let mut g = c.benchmark_group("parse-cpu");
    for (label, text, is_domain) in &inputs {
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.bench_function(*label, |b| {
            b.iter_custom(|iters| {
                let start = thread_cpu();
                for _ in 0..iters {
                    black_box(parse_once(text, *is_domain));
                }
                thread_cpu().saturating_sub(start)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
