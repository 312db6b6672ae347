//! Why the strategies differ: every search of a run set, leg by leg, against
//! the true target and against a common Monte Carlo reference, and a
//! re-plan of some searches' missions at a longer budget.
//!
//! `cargo run --release -p executor --example search_diagnostics -- ROUTES RUNS PLAN_S REPLANS LONG_S OUT [CONFIG]`
//!
//! For each search (all three strategies, the same seeds as `tplan sim
//! --seed 1`): when each leg was flown, what it was (a transit or a
//! pattern), the closest its view came to the true target, the seconds the
//! target was inside the wide footprint, the chance the leg detected it given
//! where it really was, and the share of the reference Monte Carlo's
//! particles (the hybrid strategy's own belief for that search; for the
//! other two the same simulation at the same LKP) that lay under the leg's
//! footprint at the checkpoint nearest the leg's middle. Writes
//! `OUT/legs.tsv`, `OUT/searches.tsv`, `OUT/deviations.tsv`, `OUT/replans.tsv`
//! and prints a summary. Every failed search is also classified by
//! `executor::diagnose` (placement, window, transit, plan ended, planning,
//! sensor) against the true journey: `OUT/causes.tsv` and a table of shares.

use executor::config::SimConfig;
use executor::diagnose::{self, Cause, Diagnosis};
use executor::mission::{self, run_seed, RunOutput, RunSpec, SearchRecord, Strategy};
use executor::observer::{self, Belief};
use executor::planning::{self, Budget};
use executor::target::Journey;
use executor::world::{RouteSpec, World};
use generators::geom::{dist_to_segment, Point};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;

fn arg<T: std::str::FromStr>(i: usize, default: T) -> T {
    std::env::args()
        .nth(i)
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn path_distance(p: Point, path: &[Point]) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => p.dist(*only),
        _ => path
            .windows(2)
            .map(|w| dist_to_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

/// The share of the reference particles under `path`'s footprint at the
/// checkpoint nearest `time` (seconds after the LKP).
fn mass_under(cells: &[(f64, Vec<(Point, f64)>)], time: f64, path: &[Point], radius: f64) -> f64 {
    let Some((_, at)) = cells
        .iter()
        .min_by(|a, b| (a.0 - time).abs().total_cmp(&(b.0 - time).abs()))
    else {
        return 0.0;
    };
    at.iter()
        .filter(|(p, _)| path_distance(*p, path) <= radius)
        .map(|(_, w)| w)
        .sum()
}

/// The reference Monte Carlo of one search: per checkpoint, its time and
/// `(cell centre, share of the particles)`.
type Marginal = Vec<(f64, Vec<(Point, f64)>)>;

fn centroid(path: &[Point]) -> Point {
    let n = path.len().max(1) as f64;
    let (x, y) = path.iter().fold((0.0, 0.0), |a, p| (a.0 + p.x, a.1 + p.y));
    Point::new(x / n, y / n)
}

#[derive(Default)]
struct Tally {
    runs: usize,
    success: usize,
    losses: usize,
    searches: usize,
    refound_predict: usize,
    refound_pattern: usize,
    refound_transit: usize,
    pattern_legs: usize,
    target_in_view: usize,
    p_detect: f64,
    p_detect_patterns: f64,
    mass: f64,
    first_pattern_delay: f64,
    first_pattern_delay_n: usize,
    first_from_lkp: f64,
    search_seconds: f64,
    searches_with_pattern: usize,
}

fn main() {
    let routes_n: usize = arg(1, 15);
    let runs: usize = arg(2, 10);
    let plan_s: f64 = arg(3, 1.0);
    let replans: usize = arg(4, 0);
    let long_s: f64 = arg(5, 10.0);
    let out: String = arg(6, "target/exp/diagnostics".to_string());
    std::fs::create_dir_all(&out).expect("output directory");
    // An optional seventh argument: a settings file replacing executor/sim.toml.
    let cfg = match std::env::args().nth(7) {
        Some(path) => {
            let text = std::fs::read_to_string(&path).expect("settings file");
            SimConfig::parse(&text).expect("settings")
        }
        None => SimConfig::builtin(),
    };
    let map = generators::map::scotland().expect("built-in map");
    let specs: Vec<RouteSpec> = RouteSpec::defaults().into_iter().take(routes_n).collect();
    let (world, routes) = World::build(&map, &specs, &cfg.world).expect("world");
    let budget = Budget {
        seconds: plan_s,
        first_only: false,
        max_plans: None,
    };
    let mut jobs = Vec::new();
    for route in 0..routes.len() {
        for run in 0..runs {
            for strategy in Strategy::ALL {
                jobs.push(RunSpec {
                    strategy,
                    route_index: route,
                    run,
                    seed: run_seed(1, route, run),
                    budget,
                    record: true,
                });
            }
        }
    }
    let t0 = std::time::Instant::now();
    let outputs: Vec<RunOutput> = jobs
        .par_iter()
        .with_max_len(1)
        .map(|spec| mission::run(&world, &routes, &cfg, spec))
        .collect();
    eprintln!(
        "{} runs in {:.0} s",
        outputs.len(),
        t0.elapsed().as_secs_f64()
    );

    // Every failed search, classified against the true journey.
    let horizon = cfg.mission.checkpoints as f64 * cfg.mission.spacing;
    let failed: Vec<(usize, usize, Diagnosis)> = outputs
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, o)| {
            let route = &routes[o.result.route_index];
            let journey = Journey::of_run(route, cfg.world.segment, o.result.seed);
            let diagnosed: Vec<_> = o
                .trace
                .iter()
                .flat_map(|t| t.searches.iter().enumerate())
                .filter_map(|(k, s)| {
                    diagnose::diagnose(&world, route, &journey, &cfg, s, s.lkp_time + horizon)
                        .map(|d| (i, k, d))
                })
                .collect();
            diagnosed
        })
        .collect();
    print_causes(&outputs, &failed, &out);

    // The reference Monte Carlo of every search, in parallel.
    let searches: Vec<(usize, usize, &SearchRecord)> = outputs
        .iter()
        .enumerate()
        .flat_map(|(i, o)| {
            o.trace
                .iter()
                .flat_map(|t| t.searches.iter().enumerate())
                .map(move |(k, s)| (i, k, s))
        })
        .collect();
    let reference: Vec<Marginal> = searches
        .par_iter()
        .map(|(_, _, s)| {
            let Some(req) = &s.request else {
                return Vec::new();
            };
            let mut req = req.clone();
            req.distribution = observer::Distribution::MonteCarlo;
            match observer::believe(&world.map, &req, &cfg, &world.projection) {
                Ok(b) => observer::marginal_cells(&b, &world.projection),
                Err(_) => Vec::new(),
            }
        })
        .collect();

    let radius = cfg.sensor.wide_footprint;
    let mut legs_tsv = String::from(
        "strategy\troute\trun\tsearch\tleg\tpattern\tstart_s\tend_s\tsince_lkp_s\tcentre_from_lkp_m\tclosest_m\tin_view_s\tp_detect\tref_mass\trefound\n",
    );
    let mut search_tsv = String::from(
        "strategy\troute\trun\tsearch\tstart_s\tlkp_age_s\tplanned\tplan_value\timprovements\tpattern_legs\tp_detect\tref_mass\trefound_by\tdeviations\n",
    );
    let mut dev_tsv = String::from("strategy\troute\trun\tsearch\tstep\ttime_s\tkind\tmessage\n");
    let mut tally: BTreeMap<&str, Tally> = BTreeMap::new();
    let mut kinds: BTreeMap<(String, String), usize> = BTreeMap::new();
    for o in &outputs {
        let r = &o.result;
        let t = tally.entry(r.strategy.name()).or_default();
        t.runs += 1;
        t.success += r.success as usize;
        t.losses += r.losses;
        t.refound_predict += r.refound_predict;
    }
    for ((i, k, s), cells) in searches.iter().zip(&reference) {
        let r = &outputs[*i].result;
        let name = r.strategy.name();
        let t = tally.entry(name).or_default();
        t.searches += 1;
        let mut miss = 1.0;
        let mut mass = 0.0;
        let mut patterns = 0;
        let mut refound_by = "-";
        let mut first_pattern = true;
        for (j, leg) in s.legs.iter().enumerate() {
            let since = (leg.start + leg.end) / 2.0 - s.lkp_time;
            let m = if leg.pattern.is_some() {
                mass_under(cells, since, &leg.path, radius) + 0.0
            } else {
                0.0
            };
            let from_lkp = centroid(&leg.path).dist(s.lkp);
            if leg.pattern.is_some() {
                patterns += 1;
                mass += m;
                t.pattern_legs += 1;
                t.p_detect_patterns += leg.p_detect;
                if first_pattern {
                    first_pattern = false;
                    t.first_pattern_delay += leg.start - s.start;
                    t.first_from_lkp += from_lkp;
                    t.first_pattern_delay_n += 1;
                }
            }
            miss *= 1.0 - leg.p_detect;
            if leg.refound {
                refound_by = if leg.pattern.is_some() {
                    t.refound_pattern += 1;
                    "pattern"
                } else {
                    t.refound_transit += 1;
                    "transit"
                };
            }
            let _ = writeln!(
                legs_tsv,
                "{name}\t{}\t{}\t{k}\t{j}\t{}\t{:.0}\t{:.0}\t{since:.0}\t{from_lkp:.0}\t{:.0}\t{:.0}\t{:.4}\t{m:.4}\t{}",
                r.route_index,
                r.run,
                leg.pattern.as_deref().unwrap_or("-"),
                leg.start,
                leg.end,
                leg.closest,
                leg.in_view,
                leg.p_detect,
                leg.refound as u8
            );
        }
        if s.legs.iter().any(|l| l.in_view > 0.0) {
            t.target_in_view += 1;
        }
        if patterns > 0 {
            t.searches_with_pattern += 1;
        }
        t.p_detect += 1.0 - miss;
        t.mass += mass;
        t.search_seconds += s.legs.last().map_or(0.0, |l| l.end) - s.start;
        for d in &s.deviations {
            *kinds
                .entry((name.to_string(), format!("{:?}", d.kind)))
                .or_default() += 1;
            let _ = writeln!(
                dev_tsv,
                "{name}\t{}\t{}\t{k}\t{}\t{:.0}\t{:?}\t{}",
                r.route_index, r.run, d.step, d.time, d.kind, d.message
            );
        }
        let _ = writeln!(
            search_tsv,
            "{name}\t{}\t{}\t{k}\t{:.0}\t{:.0}\t{}\t{}\t{}\t{patterns}\t{:.4}\t{mass:.4}\t{refound_by}\t{}",
            r.route_index,
            r.run,
            s.start,
            s.start - s.lkp_time,
            s.plan_text.is_some() as u8,
            s.plan_value.map_or("-".into(), |v| format!("{v:.4}")),
            s.improvements,
            1.0 - miss,
            s.deviations.len()
        );
    }

    println!(
        "runs per strategy {}, {} s planning",
        outputs.len() / 3,
        plan_s
    );
    println!("| strategy | success | losses | searches | re-found: predicted / pattern / transit | searches with the target ever in the wide footprint | mean P(detect) per search, given the truth | sum of P(detect) | patterns per search | first pattern: s after the search starts, km from the LKP | reference MC mass under the patterns per search |");
    println!("|---|---:|---:|---:|---|---:|---:|---:|---:|---|---:|");
    for (name, t) in &tally {
        let n = t.searches.max(1) as f64;
        let f = t.first_pattern_delay_n.max(1) as f64;
        println!(
            "| {name} | {} of {} | {} | {} | {} / {} / {} | {} ({:.1} %) | {:.3} | {:.1} | {:.2} | {:.0} s, {:.1} km | {:.3} |",
            t.success,
            t.runs,
            t.losses,
            t.searches,
            t.refound_predict,
            t.refound_pattern,
            t.refound_transit,
            t.target_in_view,
            100.0 * t.target_in_view as f64 / n,
            t.p_detect / n,
            t.p_detect,
            t.pattern_legs as f64 / n,
            t.first_pattern_delay / f,
            t.first_from_lkp / f / 1000.0,
            t.mass / n
        );
    }
    // Searches with nothing dispatched, by the reason the run logged.
    let mut refusals: BTreeMap<(String, String), usize> = BTreeMap::new();
    for o in &outputs {
        for line in o.trace.iter().flat_map(|t| t.deviations.iter()) {
            let reason = if let Some(i) = line.find("no belief: ") {
                line[i..].to_string()
            } else if let Some(i) = line.find("no plan dispatched: ") {
                line[i..].to_string()
            } else {
                continue;
            };
            let reason: String = reason.chars().take(90).collect();
            *refusals
                .entry((o.result.strategy.name().to_string(), reason))
                .or_default() += 1;
        }
    }
    println!("\nsearches with nothing dispatched, by reason:");
    for ((s, why), n) in &refusals {
        println!("  {s} {n}: {why}");
    }
    println!("\ndeviations by kind:");
    for ((s, k), n) in &kinds {
        println!("  {s} {k}: {n}");
    }

    // Re-plan the first `replans` planned searches of each planning strategy
    // at PLAN_S and LONG_S on the same mission (the same belief).
    let mut picks: Vec<&SearchRecord> = Vec::new();
    for strategy in [Strategy::Heuristic, Strategy::Hybrid] {
        picks.extend(
            searches
                .iter()
                .filter(|(i, _, s)| {
                    outputs[*i].result.strategy == strategy && s.plan_text.is_some()
                })
                .take(replans)
                .map(|(_, _, s)| *s),
        );
    }
    let mut replan_tsv =
        String::from("distribution\tsearch_start_s\tvalue_in_run\tvalue_short\tplans_short\tvalue_long\tplans_long\tpatterns_short\tpatterns_long\n");
    let rows: Vec<String> = picks
        .iter()
        .map(|s| {
            let req = s
                .request
                .clone()
                .expect("planned searches record their request");
            let belief: Belief =
                observer::believe(&world.map, &req, &cfg, &world.projection).expect("belief");
            let short = planning::plan(
                &belief,
                Budget {
                    seconds: plan_s,
                    ..budget
                },
            );
            let long = planning::plan(
                &belief,
                Budget {
                    seconds: long_s,
                    ..budget
                },
            );
            let value = |p: &planning::Planned| {
                p.approved
                    .as_ref()
                    .and_then(|a| a.value)
                    .map_or("-".into(), |v| format!("{v:.4}"))
            };
            let count = |p: &planning::Planned| {
                p.approved.as_ref().map_or(0, |a| {
                    a.plan
                        .steps
                        .iter()
                        .filter(|x| x.action.as_str().to_ascii_lowercase().starts_with("do"))
                        .count()
                })
            };
            format!(
                "{:?}\t{:.0}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n",
                req.distribution,
                s.start,
                s.plan_value.map_or("-".into(), |v| format!("{v:.4}")),
                value(&short),
                short.improvements,
                value(&long),
                long.improvements,
                count(&short),
                count(&long)
            )
        })
        .collect();
    for row in rows {
        replan_tsv.push_str(&row);
    }
    for (file, text) in [
        ("legs.tsv", &legs_tsv),
        ("searches.tsv", &search_tsv),
        ("deviations.tsv", &dev_tsv),
        ("replans.tsv", &replan_tsv),
    ] {
        std::fs::write(format!("{out}/{file}"), text).expect("write");
    }
    if replans > 0 {
        print!("\nre-plans ({long_s} s):\n{replan_tsv}");
    }
}

/// The shares of the failed searches' causes per strategy, and `causes.tsv`.
fn print_causes(outputs: &[RunOutput], failed: &[(usize, usize, Diagnosis)], out: &str) {
    let mut tsv = String::from(
        "strategy\troute\trun\tsearch\tcause\tpattern_in_view_s\tpattern_p\tbest_any\tbest_window\tbest_reachable\tfirst_opportunity_s\tplan_end_s\tto_arrival_s\tbest_candidate\tbest_start_s\tflown_at_s\n",
    );
    let mut by: BTreeMap<&str, BTreeMap<Cause, (usize, f64, f64)>> = BTreeMap::new();
    // Per strategy: failed searches during which the target arrived, and
    // those whose target arrived within 10 minutes of the search's start.
    let mut arrivals: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for (i, k, d) in failed {
        let r = &outputs[*i].result;
        let e = by
            .entry(r.strategy.name())
            .or_default()
            .entry(d.cause)
            .or_default();
        e.0 += 1;
        e.1 += d.best_reachable;
        e.2 += d.pattern_p;
        let a = arrivals.entry(r.strategy.name()).or_default();
        a.0 += d.arrived as usize;
        a.1 += (d.to_arrival < 600.0) as usize;
        let _ = writeln!(
            tsv,
            "{}\t{}\t{}\t{k}\t{}\t{:.0}\t{:.4}\t{:.4}\t{:.4}\t{:.4}\t{}\t{:.0}\t{:.0}\t{}",
            r.strategy.name(),
            r.route_index,
            r.run,
            d.cause.name(),
            d.pattern_in_view,
            d.pattern_p,
            d.best_any,
            d.best_window,
            d.best_reachable,
            d.first_opportunity
                .map_or("-".into(), |o| format!("{o:.0}")),
            d.plan_end,
            d.to_arrival,
            d.best_candidate
                .as_ref()
                .map_or("-\t-\t-".into(), |(n, s, f)| format!(
                    "{n}\t{s:.0}\t{}",
                    if f.is_empty() {
                        "-".to_string()
                    } else {
                        f.iter()
                            .map(|x| format!("{x:.0}"))
                            .collect::<Vec<_>>()
                            .join(",")
                    }
                ))
        );
    }
    std::fs::write(format!("{out}/causes.tsv"), tsv).expect("write");
    println!("\nfailed searches by cause (share; mean best reachable single-candidate P(detect) in hindsight; mean P(detect) of the flown patterns):");
    let head: Vec<&str> = Cause::ALL.iter().map(|c| c.name()).collect();
    println!("| strategy | failed | {} |", head.join(" | "));
    println!("|---|---:|{}", "---:|".repeat(head.len()));
    for (name, causes) in &by {
        let total: usize = causes.values().map(|e| e.0).sum();
        let cells: Vec<String> = Cause::ALL
            .iter()
            .map(|c| {
                let (n, best, flown) = causes.get(c).copied().unwrap_or_default();
                if n == 0 {
                    "0".to_string()
                } else {
                    format!(
                        "{n} ({:.0} %; {:.2}; {:.2})",
                        100.0 * n as f64 / total.max(1) as f64,
                        best / n as f64,
                        flown / n as f64
                    )
                }
            })
            .collect();
        println!("| {name} | {total} | {} |", cells.join(" | "));
    }
    // The planning class: was the hindsight-best candidate worth less to
    // the planner than what it flew?
    let mut planning: BTreeMap<&str, (usize, usize, usize, f64, usize)> = BTreeMap::new();
    for (i, _, d) in failed {
        if d.cause != Cause::Planning {
            continue;
        }
        let e = planning
            .entry(outputs[*i].result.strategy.name())
            .or_default();
        e.0 += 1;
        if let Some((r, rank)) = d.best_reward {
            e.1 += (r < d.flown_reward) as usize;
            e.3 += rank as f64;
            e.4 += 1;
        }
        e.2 += d
            .best_candidate
            .as_ref()
            .is_some_and(|(_, _, flown)| !flown.is_empty()) as usize;
    }
    for (name, (n, lower, flown, rank, ranked)) in &planning {
        println!(
            "{name}: (c) {n} searches: the hindsight-best candidate had a lower peak reward than the best flown in {lower}, was flown (at another time) in {flown}, mean rank by reward {:.1}",
            rank / (*ranked).max(1) as f64
        );
    }
    for (name, (during, soon)) in &arrivals {
        println!("{name}: the target arrived during {during} of the failed searches, within 10 min of the search's start in {soon}");
    }
}
