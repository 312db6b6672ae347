//! Criterion benches: heuristic evaluation and state expansion on feature
//! domains (and corpus problems when the corpus is present); the heuristic
//! with the counting graph (`heuristic`) and the timed one (`heuristic-timed`).
//!
//! `CARGO_TARGET_DIR=... cargo bench -p planner --bench search`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use planner::ground::{ground, GroundOptions};
use planner::heuristic::{Relaxation, Trpg};
use planner::search::snap::SnapTable;
use planner::search::successor::{Snap, Successors};
use planner::task::Task;
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

fn load(domain: &Path, problem: &Path) -> Option<Task> {
    let l = pddl::load::load(domain, Some(problem), &[]).ok()?;
    let g = ground(&l.domain, l.problem.as_ref()?, &GroundOptions::default()).ok()?;
    Some(g.task)
}

fn instances() -> Vec<(String, Task)> {
    let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/tests");
    let mut out = Vec::new();
    for f in ["uav-mission", "envelope", "battery"] {
        if let Some(t) = load(
            &tests.join(f).join("domain.pddl"),
            &tests.join(f).join("problem.pddl"),
        ) {
            out.push((f.to_string(), t));
        }
    }
    let c = corpus();
    for (folder, p) in [
        ("ipc2002-time/zenotravel-automatic", "p04.pddl"),
        (
            "ipc2004-temporal/satellite-time-time-windows-strips",
            "p04.pddl",
        ),
        ("ipc2011-temporal-satisficing/sokoban", "p01.pddl"),
    ] {
        let dir = c.join(folder);
        if let Some(t) = load(&dir.join("domain.pddl"), &dir.join(p)) {
            out.push((format!("{folder}/{p}"), t));
        } else {
            eprintln!(
                "corpus instance {folder}/{p} absent or not groundable; skipped in the bench"
            );
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    for (name, task) in instances() {
        let succ = Successors::new(SnapTable::new(&task).expect("timeline"));
        let mut trpg = Trpg::new(&task);
        let mut timed = Trpg::new(&task);
        trpg.set_relaxation(Relaxation::Counting);
        timed.set_relaxation(Relaxation::Timed);
        let s0 = succ.initial();
        let mut group = c.benchmark_group(name);
        group.throughput(Throughput::Elements(1));
        group.bench_function("heuristic", |b| b.iter(|| trpg.estimate(&s0)));
        group.bench_function("heuristic-timed", |b| b.iter(|| timed.estimate(&s0)));
        group.bench_function("expand", |b| {
            b.iter(|| {
                let mut snaps: Vec<Snap> = Vec::new();
                succ.applicable(&s0, &mut snaps);
                snaps.iter().filter_map(|&sn| succ.apply(&s0, sn)).count()
            })
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
