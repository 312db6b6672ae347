//! Validation of long generated plans (1k / 10k / 50k steps of the chain
//! domain): throughput in steps per second; cost must grow linearly.
//! Run: `cargo bench -p validator --bench validate`.

#[path = "../tests/common/chain.rs"]
mod chain;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use pddl::FileId;
use validator::{validate_plan, Options};

fn bench(c: &mut Criterion) {
    let domain = pddl::parse::parse_domain(chain::DOMAIN, FileId(0)).expect("domain");
    let mut group = c.benchmark_group("validate-chain");
    group.sample_size(10);
    for n in [1_000usize, 10_000, 50_000] {
        let problem = pddl::parse::parse_problem(&chain::problem(n), FileId(1)).expect("problem");
        let durs: Vec<f64> = (0..n).map(|k| 1.0 + (k % 7) as f64 * 0.25).collect();
        let starts = chain::valid_starts(&durs, 0.001);
        let plan = pddl::parse::parse_plans(&chain::plan(&starts, &durs), FileId(2)).expect("plan");
        let plan = &plan[0];
        let opts = Options::default();
        let r = validate_plan(&domain, &problem, plan, &opts).expect("validates");
        assert!(r.is_valid(), "{:?}", r.failure_summary());
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| validate_plan(&domain, &problem, plan, &opts).expect("validates"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
