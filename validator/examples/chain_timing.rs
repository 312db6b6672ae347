//! Times validation of generated chain plans of growing length:
//! `cargo run --release -p validator --example chain_timing [STEPS...]`.
//! Prints wall time and the thread's CPU time (the latter holds up better on
//! a loaded machine), and the page faults taken during the validation.

#[path = "../tests/common/chain.rs"]
mod chain;

use pddl::FileId;
use std::time::Instant;
use validator::{validate_plan, Options};

fn main() {
    let domain = pddl::parse::parse_domain(chain::DOMAIN, FileId(0)).expect("domain");
    // Sizes from the command line (for `valgrind --tool=callgrind` on one
    // size), else the default ladder.
    let mut sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.replace('_', "").parse().ok())
        .collect();
    if sizes.is_empty() {
        sizes = vec![1_000, 10_000, 50_000, 100_000];
    }
    for n in sizes {
        let problem = pddl::parse::parse_problem(&chain::problem(n), FileId(1)).expect("problem");
        let durs: Vec<f64> = (0..n).map(|k| 1.0 + (k % 7) as f64 * 0.25).collect();
        let starts = chain::valid_starts(&durs, 0.001);
        let plan = pddl::parse::parse_plans(&chain::plan(&starts, &durs), FileId(2)).expect("plan");
        let (cpu0, faults0) = (thread_cpu_s(), minor_faults());
        let t0 = Instant::now();
        let r = validate_plan(&domain, &problem, &plan[0], &Options::default()).expect("validates");
        let s = t0.elapsed().as_secs_f64();
        let (cpu, faults) = (thread_cpu_s() - cpu0, minor_faults() - faults0);
        println!(
            "{n:>7} steps: {:.3} s, {:.0} steps/s, valid = {}; cpu {:.3} s, {:.0} steps/s; {} page faults",
            s,
            n as f64 / s,
            r.is_valid(),
            cpu,
            n as f64 / cpu,
            faults
        );
    }
}

/// CPU time of this thread, seconds.
fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    unsafe {
        libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts);
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Minor page faults of the process so far.
fn minor_faults() -> i64 {
    // SAFETY: `usage` is a valid, writable rusage.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe {
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
    }
    usage.ru_minflt
}
