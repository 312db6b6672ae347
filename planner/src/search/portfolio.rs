//! A parallel portfolio: several differently configured anytime searches,
//! one per thread, on the same task.
//!
//! Member 0 runs the options as given. Member 1 is a different algorithm
//! for the first plan: lazy greedy best-first search with preferred
//! operators over durative actions compressed to single steps, falling
//! back to the uncompressed lazy search when the task needs concurrency;
//! after [`super::interleave::SOLO_BUDGET`] evaluated states it takes
//! turns with weighted A* ([`super::interleave`], [`FirstSearch::Compressed`]);
//! it also switches on the TIL deadlines of the relaxation, and its
//! improvement rounds use weighted A* without hill-climbing. Member 2 is
//! weighted A* with TIL deadlines; further members vary the weight
//! (3, 10, 2, ...) on top of member 0's options.
//!
//! Measured (benchmarks/results/coverage.md, "Portfolio member" and
//! "Interleaved lazy and eager search"): the compressed lazy search solves
//! depots problems that both eager searches miss (a step per action
//! instead of per snap action, one evaluation per state entered instead of
//! one per sibling), and weighted A* without hill-climbing solves parking
//! problems the lazy search misses; in turns member 1 gets both.
//!
//! Determinism: the members share nothing (no incumbent bound), so each
//! member's sequence of plans depends only on the task, its configuration
//! and its limits, as a single-threaded run does. The merge passes on a
//! plan when it strictly beats every plan passed on before, and the result's
//! best plan is the cheapest of the members' best plans, ties going to the
//! lowest member. When a member proves its plan optimal (its bounded space
//! is exhausted without loss), the others are stopped: nothing can beat
//! that cost, and the proving member's plan is kept. For a fixed thread
//! count, runs that end without hitting a time limit therefore give the
//! same best plan; with a time limit, as for any anytime planner, what is
//! found by then depends on the machine's speed.

use super::anytime::{AnytimeResult, Found, Stop};
use super::criterion::Criterion;
use super::limits::{LimitHit, Limits};
use super::{FirstSearch, Outcome, SearchError, SearchOptions};
use crate::cancel::CancelToken;
use crate::task::Task;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The options of portfolio member `k`.
pub fn member_options(opts: &SearchOptions, k: usize) -> SearchOptions {
    let mut o = opts.clone();
    o.threads = 1;
    match k {
        0 => {}
        1 => {
            o.first_search = FirstSearch::Compressed;
            o.ehc = false;
            o.til_deadlines = true;
        }
        2 => {
            o.ehc = false;
            o.til_deadlines = true;
        }
        _ => {
            const WEIGHTS: [u64; 4] = [3, 10, 2, 20];
            o.weight = WEIGHTS[(k - 3) % WEIGHTS.len()];
        }
    }
    o
}

enum Message {
    Plan(Found),
    Done(usize, Result<AnytimeResult, SearchError>),
}

/// Runs `threads` members; `on_plan` sees each plan that improves on all
/// plans passed on before.
pub(crate) fn run(
    task: &Task,
    opts: &SearchOptions,
    threads: usize,
    first_only: bool,
    t0: Instant,
    on_plan: &mut dyn FnMut(&Found),
) -> Result<AnytimeResult, SearchError> {
    let criterion = Criterion::new(task);
    let stop = CancelToken::new();
    let outer = opts.limits.cancel.clone();
    let (tx, rx) = mpsc::channel::<Message>();
    let mut results: Vec<Option<Result<AnytimeResult, SearchError>>> =
        (0..threads).map(|_| None).collect();
    let mut merged: Vec<Found> = Vec::new();
    let mut best_cost: Option<f64> = None;
    // The member whose plan is kept: the first to prove optimality, or with
    // first_only the winner (see `first_winner`).
    let mut proved: Option<usize> = None;
    std::thread::scope(|scope| {
        for k in 0..threads {
            let tx = tx.clone();
            let mut member = member_options(opts, k);
            member.limits = Limits {
                cancel: Some(stop.clone()),
                ..opts.limits.clone()
            };
            scope.spawn(move || {
                let plans = tx.clone();
                let r = super::solve_single(task, &member, first_only, t0, &mut |f| {
                    let _ = plans.send(Message::Plan(f.clone()));
                });
                let _ = tx.send(Message::Done(k, r));
            });
        }
        drop(tx);
        let mut running = threads;
        while running > 0 {
            let msg = match rx.recv_timeout(Duration::from_millis(20)) {
                Ok(m) => m,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if outer.as_ref().is_some_and(CancelToken::is_cancelled) {
                        stop.cancel();
                    }
                    continue;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            };
            match msg {
                Message::Plan(found) => {
                    let better = match (found.cost, best_cost) {
                        (Some(c), Some(b)) => criterion.improves(c, b),
                        (Some(_), None) => true,
                        (None, _) => merged.is_empty(),
                    };
                    // With first_only the winner is chosen when members end.
                    if better && !first_only {
                        if found.cost.is_some() {
                            best_cost = found.cost;
                        }
                        on_plan(&found);
                        merged.push(found);
                    }
                }
                Message::Done(k, r) => {
                    running -= 1;
                    if let Ok(res) = &r {
                        if res.stop == Some(Stop::Optimal) && proved.is_none() {
                            proved = Some(k);
                            stop.cancel();
                        }
                    }
                    results[k] = Some(r);
                    if first_only && proved.is_none() {
                        if let Some(j) = first_winner(&results) {
                            stop.cancel();
                            if let Some(Ok(res)) = &results[j] {
                                if let Some(b) = res.best() {
                                    on_plan(b);
                                    merged = vec![b.clone()];
                                }
                            }
                            proved = Some(j);
                        }
                    }
                }
            }
        }
    });
    combine(results, merged, proved, &criterion, opts, t0)
}

/// The portfolio's result from its members' (see the module docs).
fn combine(
    results: Vec<Option<Result<AnytimeResult, SearchError>>>,
    mut merged: Vec<Found>,
    proved: Option<usize>,
    criterion: &Criterion,
    opts: &SearchOptions,
    t0: Instant,
) -> Result<AnytimeResult, SearchError> {
    let mut done: Vec<AnytimeResult> = Vec::new();
    for r in results.into_iter().flatten() {
        done.push(r?);
    }
    let Some(first_member) = done.first() else {
        return Err(SearchError::Unsupported("an empty portfolio"));
    };
    let mut out = first_member.clone();
    let kept = proved.and_then(|k| done.get(k));
    for r in done.iter().skip(1) {
        out.stats.absorb(&r.stats);
        out.rounds += r.rounds;
        if !matches!(out.first, Outcome::Solved(_)) && matches!(r.first, Outcome::Solved(_)) {
            out.first = r.first.clone();
        }
    }
    if let Some(r) = kept {
        out.first = r.first.clone();
    }
    // The best plan: the proving member's, or the cheapest (lowest member on ties).
    let best = match proved {
        Some(k) => done.get(k).and_then(|r| r.best().cloned()),
        None => {
            let mut best: Option<Found> = None;
            for r in &done {
                if let Some(b) = r.best() {
                    let better = match (&best, b.cost) {
                        (None, _) => true,
                        (Some(cur), Some(c)) => cur.cost.is_some_and(|x| criterion.improves(c, x)),
                        (Some(_), None) => false,
                    };
                    if better {
                        best = Some(b.clone());
                    }
                }
            }
            best
        }
    };
    if let Some(b) = best {
        if merged.last().map(|m| &m.plan) != Some(&b.plan) {
            merged.retain(|m| match (m.cost, b.cost) {
                (Some(mc), Some(bc)) => criterion.improves(bc, mc),
                _ => false,
            });
            merged.push(b);
        }
    }
    out.plans = merged;
    out.stop = if out.plans.is_empty() {
        None
    } else if first_only_stop(&done) {
        Some(Stop::First)
    } else if proved.is_some_and(|k| done.get(k).is_some_and(|r| r.stop == Some(Stop::Optimal))) {
        Some(Stop::Optimal)
    } else if done
        .iter()
        .all(|r| r.stop == Some(Stop::Exhausted) || r.stop == Some(Stop::Optimal))
    {
        Some(Stop::Exhausted)
    } else {
        done.iter()
            .find_map(|r| match r.stop {
                Some(Stop::Limit(LimitHit::Interrupted)) => None,
                s @ Some(Stop::Limit(_)) => s,
                _ => None,
            })
            .or(Some(Stop::Limit(LimitHit::Time)))
    };
    if opts
        .limits
        .cancel
        .as_ref()
        .is_some_and(CancelToken::is_cancelled)
        && proved.is_none()
    {
        if let Some(Stop::Limit(_)) = out.stop {
            out.stop = Some(Stop::Limit(LimitHit::Interrupted));
        }
    }
    out.elapsed = t0.elapsed();
    Ok(out)
}

/// With `first_only`: the lowest member with a plan, once every member
/// below it has ended without one.
fn first_winner(results: &[Option<Result<AnytimeResult, SearchError>>]) -> Option<usize> {
    for (j, r) in results.iter().enumerate() {
        match r {
            None => return None,
            Some(Ok(res)) if res.best().is_some() => return Some(j),
            Some(_) => {}
        }
    }
    None
}

fn first_only_stop(done: &[AnytimeResult]) -> bool {
    done.iter().any(|r| r.stop == Some(Stop::First))
}
