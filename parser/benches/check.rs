//! Semantic-check throughput: `check_domain` + `check_problem` on large
//! corpus problems (parsing excluded), and rendering of many diagnostics.
//!
//! Run: `CARGO_TARGET_DIR=target-check cargo bench -p pddl --bench check`.
//! Inputs: the largest problem of the corpus (IPC 2004 satellite
//! time-windows p31, 1 MB, 24k lines), a large TIL problem (UMTS
//! time-windows p50), from `$TPLAN_CORPUS` or `../shared/benchmarks`; when the
//! corpus is absent only the rendering bench (on a fixture) runs.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use pddl::check::{check_domain, check_problem};
use pddl::parse::{parse_domain, parse_problem};
use pddl::render::render;
use pddl::{Diagnostic, Diagnostics, FileId, SourceMap, Span};
use std::hint::black_box;
use std::path::PathBuf;

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

const CASES: &[(&str, &str, &str)] = &[
    (
        "satellite-tw-p31",
        "ipc2004-temporal/satellite-time-time-windows-strips/domain.pddl",
        "ipc2004-temporal/satellite-time-time-windows-strips/p31.pddl",
    ),
    (
        "umts-tw-p50",
        "ipc2004-temporal/umts-temporal-time-windows-strips/domain.pddl",
        "ipc2004-temporal/umts-temporal-time-windows-strips/p50.pddl",
    ),
];

fn bench_check(c: &mut Criterion) {
    let root = corpus();
    let mut group = c.benchmark_group("check");
    for (name, dom, prob) in CASES {
        let (Ok(dt), Ok(pt)) = (
            std::fs::read_to_string(root.join(dom)),
            std::fs::read_to_string(root.join(prob)),
        ) else {
            eprintln!(
                "corpus file for {name} absent under {}: skipped",
                root.display()
            );
            continue;
        };
        let (Ok(d), Ok(p)) = (parse_domain(&dt, FileId(0)), parse_problem(&pt, FileId(1))) else {
            eprintln!("{name} does not parse: skipped");
            continue;
        };
        group.throughput(Throughput::Bytes((dt.len() + pt.len()) as u64));
        group.bench_function(*name, |b| {
            b.iter(|| {
                let a = check_domain(black_box(&d));
                let b2 = check_problem(black_box(&d), black_box(&p));
                a.0.len() + b2.0.len()
            })
        });
    }
    group.finish();
}

fn bench_render(c: &mut Criterion) {
    let text = include_str!("../tests/fixtures/domain/base.pddl");
    let mut sources = SourceMap::new();
    let f = sources.add("base.pddl", text);
    let diags = Diagnostics(
        (0..100)
            .map(|i| {
                let at = (i * 7) % text.len().saturating_sub(8).max(1);
                Diagnostic::error("E0202", "undeclared predicate")
                    .at(Span::new(f, at, at + 5), "here")
                    .also(Span::new(f, 0, 7), "declared here")
                    .help("did you mean `x`?")
            })
            .collect(),
    );
    c.bench_function("render-100-diagnostics", |b| {
        b.iter(|| render(black_box(&diags), &sources).len())
    });
}

criterion_group!(benches, bench_check, bench_render);
criterion_main!(benches);
