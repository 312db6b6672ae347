//! Agreement with VAL (`Validate -t 0.001`) on every plan of
//! `oracle/verdicts.jsonl`: same verdict, and the same value within 1e-6
//! relative for valid plans.

use pddl::FileId;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use validator::{validate_plan, Options, Verdict};

/// Value disagreements that are known and explained: (folder, reason).
/// Verdicts must still agree in these folders.
///
/// The UMTS time-window domains do not declare `:durative-actions` although
/// they use durative actions; VAL then evaluates `(total-time)` to a step
/// count that, with timed initial literals present, is 4 more than the number
/// of plan steps (8 steps -> 12, 16 -> 20) for a reason we could not derive
/// from VAL's behaviour. tplan uses the number of plan steps, as VAL does for
/// the same domains without timed literals (8 -> 8, 16 -> 16).
const EXPECTED_VALUE_DISAGREEMENTS: &[(&str, &str)] = &[
    (
        "ipc2004-temporal/umts-temporal-time-windows-strips",
        "total-time of a domain without :durative-actions, with TILs",
    ),
    (
        "ipc2004-temporal/umts-flaw-temporal-time-windows-strips",
        "total-time of a domain without :durative-actions, with TILs",
    ),
];

fn corpus_dir() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

#[derive(Debug)]
struct Entry {
    domain: String,
    problem: String,
    plan: String,
    verdict: String,
    value: Option<f64>,
    reason: String,
}

#[derive(Debug)]
enum Outcome {
    Agree,
    Disagree(String),
    /// Same verdict, different value.
    Value(String),
}

type Parsed = Result<(pddl::ast::Domain, pddl::ast::Problem), String>;

fn parse_pair(corpus: &Path, domain: &str, problem: &str) -> Parsed {
    let read =
        |p: PathBuf| std::fs::read_to_string(&p).map_err(|err| format!("{}: {err}", p.display()));
    let d = pddl::parse::parse_domain(&read(corpus.join(domain))?, FileId(0))
        .map_err(|d| format!("domain parse error: {d}"))?;
    let p = pddl::parse::parse_problem(&read(corpus.join(problem))?, FileId(1))
        .map_err(|d| format!("problem parse error: {d}"))?;
    Ok((d, p))
}

fn run_one(oracle: &Path, parsed: &Parsed, e: &Entry) -> Outcome {
    let (domain, problem) = match parsed {
        Ok(x) => x,
        Err(why) => return Outcome::Disagree(why.clone()),
    };
    let plt = match std::fs::read_to_string(oracle.join(&e.plan)) {
        Ok(t) => t,
        Err(err) => return Outcome::Disagree(format!("cannot read plan: {err}")),
    };
    let plans = match pddl::parse::parse_plans(&plt, FileId(2)) {
        Ok(p) => p,
        Err(d) => {
            // VAL reads a bad plan file as invalid/error; a parse error agrees with "not valid".
            return if e.verdict == "valid" {
                Outcome::Disagree(format!("plan parse error: {d}"))
            } else {
                Outcome::Agree
            };
        }
    };
    let Some(plan) = plans.first() else {
        return Outcome::Disagree("no plan in file".into());
    };
    let r = match validate_plan(domain, problem, plan, &Options::default()) {
        Ok(r) => r,
        Err(err) => return Outcome::Disagree(format!("validator error: {err}")),
    };
    let ours = match r.verdict {
        Verdict::Valid => "valid",
        Verdict::Invalid => "invalid",
        Verdict::Error => "error",
    };
    if ours != e.verdict {
        return Outcome::Disagree(format!(
            "verdict {ours} (VAL {}): ours: {} | VAL: {}",
            e.verdict,
            r.failure_summary().unwrap_or_default(),
            e.reason
        ));
    }
    if let (Some(a), Some(b)) = (r.value, e.value) {
        if !validator::tol::rel_eq(a, b, 1e-6) {
            return Outcome::Value(format!("value {a} (VAL {b})"));
        }
    }
    Outcome::Agree
}

#[test]
fn agrees_with_val_on_the_oracle() {
    let corpus = corpus_dir();
    let oracle = pddl::corpus::oracle_dir();
    let verdicts = oracle.join("verdicts.jsonl");
    if !corpus.is_dir() || !verdicts.is_file() {
        println!(
            "corpus or oracle absent ({} / {}): skipping",
            corpus.display(),
            verdicts.display()
        );
        return;
    }
    let text = std::fs::read_to_string(&verdicts).expect("read verdicts.jsonl");
    let entries: Vec<Entry> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("verdict line is JSON");
            let s = |k: &str| {
                v.get(k)
                    .and_then(|x| x.as_str())
                    .unwrap_or_default()
                    .to_string()
            };
            Entry {
                domain: s("domain"),
                problem: s("problem"),
                plan: s("plan"),
                verdict: s("val_verdict"),
                value: v.get("val_value").and_then(|x| x.as_f64()),
                reason: s("val_reason"),
            }
        })
        .collect();
    let mut pairs: Vec<(String, String)> = entries
        .iter()
        .map(|e| (e.domain.clone(), e.problem.clone()))
        .collect();
    pairs.sort();
    pairs.dedup();
    let t0 = std::time::Instant::now();
    let parsed: BTreeMap<(String, String), Parsed> = pairs
        .par_iter()
        .map(|(d, p)| ((d.clone(), p.clone()), parse_pair(&corpus, d, p)))
        .collect::<Vec<_>>()
        .into_iter()
        .collect();
    println!(
        "parsed {} domain/problem pairs in {:.2} s",
        pairs.len(),
        t0.elapsed().as_secs_f64()
    );
    let results: Vec<(usize, Outcome)> = entries
        .par_iter()
        .enumerate()
        .map(|(i, e)| {
            let key = (e.domain.clone(), e.problem.clone());
            let started = std::time::Instant::now();
            let o = match parsed.get(&key) {
                Some(p) => run_one(&oracle, p, e),
                None => Outcome::Disagree("pair not parsed".into()),
            };
            let secs = started.elapsed().as_secs_f64();
            if secs > 0.5 {
                println!("slow: {} took {secs:.2} s", e.plan);
            }
            (i, o)
        })
        .collect();
    let mut per_group: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    let mut unexpected = Vec::new();
    let mut expected_seen = 0;
    for (i, o) in &results {
        let e = &entries[*i];
        let group = e.domain.split('/').take(2).collect::<Vec<_>>().join("/");
        let slot = per_group.entry(group).or_default();
        match o {
            Outcome::Agree => slot.0 += 1,
            Outcome::Disagree(why) => {
                slot.1 += 1;
                unexpected.push(format!("{}: {why}", e.plan));
            }
            Outcome::Value(why) => {
                slot.1 += 1;
                if EXPECTED_VALUE_DISAGREEMENTS
                    .iter()
                    .any(|(f, _)| e.domain.starts_with(&format!("{f}/")))
                {
                    expected_seen += 1;
                } else {
                    unexpected.push(format!("{}: {why}", e.plan));
                }
            }
        }
    }
    println!("agreement with VAL per folder (agree / disagree):");
    for (g, (a, d)) in &per_group {
        println!("  {g:70} {a:4} / {d}");
    }
    let agree: usize = per_group.values().map(|x| x.0).sum();
    println!(
        "total: {agree} agree, {} disagree ({expected_seen} listed as expected)",
        results.len() - agree
    );
    for u in unexpected.iter().take(60) {
        println!("DISAGREE {u}");
    }
    assert!(
        unexpected.is_empty(),
        "{} unexpected disagreements with VAL",
        unexpected.len()
    );
}
