//! Statistics of an experiment: success rates with Wilson 95 % intervals,
//! means with normal 95 % intervals, per route and strategy and overall;
//! and `summary.md`.

use crate::mission::{RunResult, Strategy};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// z for a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z95 / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Mean and the half-width of its normal 95 % interval (0 below two values).
pub fn mean_ci(xs: &[f64]) -> (f64, f64) {
    let n = xs.len();
    if n == 0 {
        return (f64::NAN, 0.0);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, 0.0);
    }
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (mean, Z95 * (var / n as f64).sqrt())
}

/// The statistics of one group of runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// Runs counted (not discarded).
    pub runs: usize,
    pub discarded: usize,
    pub successes: usize,
    pub rate: f64,
    pub rate_ci: (f64, f64),
    pub journey: (f64, f64),
    pub tracked: (f64, f64),
    /// Over the runs with at least one loss.
    pub last_loss: (f64, f64),
    pub losses: f64,
    pub plans: f64,
    pub refusals: usize,
    pub deviations: usize,
    /// Share of losses re-found, `(overall, while tracking the predicted position, by a search)`.
    pub recovered: (f64, f64, f64),
}

/// Statistics of `runs` (discarded runs are counted, not used).
pub fn group(runs: &[&RunResult]) -> Group {
    let kept: Vec<&&RunResult> = runs.iter().filter(|r| !r.discarded).collect();
    let n = kept.len();
    let successes = kept.iter().filter(|r| r.success).count();
    let col = |f: &dyn Fn(&RunResult) -> f64| kept.iter().map(|r| f(r)).collect::<Vec<f64>>();
    let last: Vec<f64> = kept.iter().filter_map(|r| r.last_loss).collect();
    let per = |x: usize| if n == 0 { 0.0 } else { x as f64 / n as f64 };
    Group {
        runs: n,
        discarded: runs.len() - n,
        successes,
        rate: per(successes),
        rate_ci: wilson(successes, n),
        journey: mean_ci(&col(&|r| r.journey)),
        tracked: mean_ci(&col(&|r| r.tracked)),
        last_loss: mean_ci(&last),
        losses: per(kept.iter().map(|r| r.losses).sum()),
        plans: per(kept.iter().map(|r| r.plans).sum()),
        refusals: kept.iter().map(|r| r.refusals).sum(),
        deviations: kept.iter().map(|r| r.deviations).sum(),
        recovered: {
            let losses: usize = kept.iter().map(|r| r.losses).sum();
            let share = |x: usize| {
                if losses == 0 {
                    0.0
                } else {
                    x as f64 / losses as f64
                }
            };
            let predict: usize = kept.iter().map(|r| r.refound_predict).sum();
            let search: usize = kept.iter().map(|r| r.refound_search).sum();
            (share(predict + search), share(predict), share(search))
        },
    }
}

/// Groups by strategy and route: `(strategy, route index) -> (route name, stats)`.
pub fn by_route(results: &[RunResult]) -> BTreeMap<(Strategy, usize), (String, Group)> {
    let mut buckets: BTreeMap<(Strategy, usize), Vec<&RunResult>> = BTreeMap::new();
    for r in results {
        buckets
            .entry((r.strategy, r.route_index))
            .or_default()
            .push(r);
    }
    buckets
        .into_iter()
        .map(|(k, v)| (k, (v[0].route.clone(), group(&v))))
        .collect()
}

/// Groups by strategy over every route.
pub fn by_strategy(results: &[RunResult]) -> BTreeMap<Strategy, Group> {
    let mut buckets: BTreeMap<Strategy, Vec<&RunResult>> = BTreeMap::new();
    for r in results {
        buckets.entry(r.strategy).or_default().push(r);
    }
    buckets.into_iter().map(|(k, v)| (k, group(&v))).collect()
}

fn pct(x: f64) -> String {
    format!("{:.1}", 100.0 * x)
}

fn minutes(x: (f64, f64)) -> String {
    if x.0.is_nan() {
        "-".to_string()
    } else {
        format!("{:.1} ± {:.1}", x.0 / 60.0, x.1 / 60.0)
    }
}

/// `summary.md`: overall and per-route tables. `title` heads it.
pub fn summary_markdown(results: &[RunResult], title: &str) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "# {title}\n");
    let overall = by_strategy(results);
    let _ = writeln!(
        o,
        "Success: target tracked when it reaches its destination. 95 % intervals: Wilson for \
         rates, normal for means (minutes). Time of last loss over runs with at least one loss. \
         Discarded: the target was never acquired at the start (not counted).\n"
    );
    let _ = writeln!(o, "## Overall\n");
    let _ = writeln!(
        o,
        "| strategy | runs | discarded | success % | 95 % CI | tracked (min) | last loss (min) | losses/run | recovered % (predicted / search) | plans/run | no plan | deviations |"
    );
    let _ = writeln!(
        o,
        "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (s, g) in &overall {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {}-{} | {} | {} | {:.2} | {} ({} / {}) | {:.2} | {} | {} |",
            s.name(),
            g.runs,
            g.discarded,
            pct(g.rate),
            pct(g.rate_ci.0),
            pct(g.rate_ci.1),
            minutes(g.tracked),
            minutes(g.last_loss),
            g.losses,
            pct(g.recovered.0),
            pct(g.recovered.1),
            pct(g.recovered.2),
            g.plans,
            g.refusals,
            g.deviations
        );
    }
    let routes = by_route(results);
    let _ = writeln!(o, "\n## Per route\n");
    let _ = writeln!(
        o,
        "| # | route | strategy | runs | journey (min) | success % | 95 % CI | tracked (min) | last loss (min) | losses/run |"
    );
    let _ = writeln!(o, "|---:|---|---|---:|---:|---:|---|---:|---:|---:|");
    let mut keys: Vec<&(Strategy, usize)> = routes.keys().collect();
    keys.sort_by_key(|k| (k.1, k.0));
    for k in keys {
        let (name, g) = &routes[k];
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {}-{} | {} | {} | {:.2} |",
            k.1 + 1,
            name,
            k.0.name(),
            g.runs,
            minutes(g.journey),
            pct(g.rate),
            pct(g.rate_ci.0),
            pct(g.rate_ci.1),
            minutes(g.tracked),
            minutes(g.last_loss),
            g.losses
        );
    }
    o
}

/// `speed.md`: runs per second per core and where the time went.
pub fn speed_markdown(
    runs: usize,
    wall: f64,
    jobs: usize,
    t: &crate::mission::RunTimings,
) -> String {
    let busy = t.observer + t.planning + t.simulation;
    let share = |x: f64| if busy > 0.0 { 100.0 * x / busy } else { 0.0 };
    let per_run = |x: f64| if runs > 0 { x / runs as f64 } else { 0.0 };
    let mut o = String::new();
    let _ = writeln!(o, "# Speed\n");
    let _ = writeln!(
        o,
        "{runs} runs in {wall:.1} s wall clock on {jobs} worker thread(s): {:.3} runs/s, \
         {:.3} runs/s per thread; {:.2} s of run time per run.\n",
        runs as f64 / wall.max(1e-9),
        runs as f64 / wall.max(1e-9) / jobs.max(1) as f64,
        per_run(busy)
    );
    let _ = writeln!(o, "| part | seconds (sum over runs) | per run | share |");
    let _ = writeln!(o, "|---|---:|---:|---:|");
    for (name, x) in [
        (
            "observer: mission generation (MCS or heuristic map, candidates, PDDL)",
            t.observer,
        ),
        ("planning: grounding, search, validation", t.planning),
        ("simulation: world, sensor, dispatch", t.simulation),
    ] {
        let _ = writeln!(
            o,
            "| {name} | {x:.1} | {:.3} | {:.1} % |",
            per_run(x),
            share(x)
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_hand_computation() {
        // 7 of 10: p = 0.7, z² = 3.8415; centre = (0.7 + 0.19207)/1.38415 = 0.64449;
        // half = 1.96/1.38415 · sqrt(0.021 + 0.0096037) = 0.24774.
        let (lo, hi) = wilson(7, 10);
        assert!((lo - 0.3968).abs() < 1e-3, "{lo}");
        assert!((hi - 0.8922).abs() < 1e-3, "{hi}");
        assert_eq!(wilson(0, 0), (0.0, 1.0));
    }

    #[test]
    fn mean_interval_matches_hand_computation() {
        // 2, 4, 6: mean 4, s = 2, half = 1.96 · 2/√3 = 2.2632.
        let (m, h) = mean_ci(&[2.0, 4.0, 6.0]);
        assert_eq!(m, 4.0);
        assert!((h - 2.2632).abs() < 1e-3, "{h}");
    }
}
