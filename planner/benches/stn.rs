//! STN propagation: a chain of `n` snap actions, each ordered after the one
//! before and bounded by a deadline, then one constraint at the head that
//! raises every node (the worst case of one incremental raise).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use planner::schedule::stn::{Stn, EPSILON};

fn chain(n: usize) -> (Stn, u32) {
    let mut stn = Stn::new();
    let first = stn.add_node();
    let mut prev = first;
    for k in 0..n {
        let next = stn.add_node();
        stn.add_interval(prev, next, EPSILON, 1_000_000)
            .expect("consistent");
        if k % 8 == 0 {
            stn.seal();
        }
        prev = next;
    }
    stn.seal();
    (stn, first)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("stn");
    for n in [16usize, 64, 256] {
        let (stn, first) = chain(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("raise-chain", n), &n, |b, _| {
            b.iter(|| {
                let mut s = stn.clone();
                s.add(0, first, 5_000).expect("consistent");
                s.horizon()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
