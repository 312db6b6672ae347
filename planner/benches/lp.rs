//! LP scheduling ([`planner::schedule::lp::solve`]): a flight of `n` legs
//! chained in an STN (each leg 1 to 100 time units, ε apart), draining a
//! battery at 2 units per time unit during every leg, with the battery read
//! after each leg (`level >= 0`) and a makespan objective: the shape of the
//! LPs the search solves for a state with continuous change. Throughput is
//! per STN node (LP column).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use planner::schedule::lp::{solve, Objective};
use planner::schedule::stn::{Stn, EPSILON, TICKS_PER_UNIT};
use planner::schedule::{Form, Row, RowOp};

/// The STN of `legs` legs (two nodes each) and one battery row per leg.
fn flight(legs: usize, capacity: f64) -> (Stn, Vec<Row>) {
    let mut stn = Stn::new();
    let origin = 0;
    let mut prev = origin;
    let mut level = Form::constant(capacity);
    let mut rows = Vec::with_capacity(legs);
    for _ in 0..legs {
        let start = stn.add_node();
        let end = stn.add_node();
        stn.add_interval(prev, start, EPSILON, 1_000_000 * TICKS_PER_UNIT)
            .expect("consistent");
        stn.add_interval(start, end, TICKS_PER_UNIT, 100 * TICKS_PER_UNIT)
            .expect("consistent");
        // level -= 2 * (t[end] - t[start])
        level.add_scaled(&Form::time(end), -2.0);
        level.add_scaled(&Form::time(start), 2.0);
        rows.push(Row {
            form: level.clone(),
            op: RowOp::Ge,
        });
        prev = end;
    }
    stn.seal();
    (stn, rows)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("lp");
    for legs in [2usize, 8, 32] {
        let (stn, rows) = flight(legs, 2.5 * legs as f64);
        let refs: Vec<&Row> = rows.iter().collect();
        assert!(solve(&stn, &refs, &Objective::Makespan).is_ok());
        group.throughput(Throughput::Elements(stn.len() as u64));
        group.bench_with_input(BenchmarkId::new("battery-makespan", legs), &legs, |b, _| {
            b.iter(|| solve(&stn, &refs, &Objective::Makespan).expect("feasible"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
