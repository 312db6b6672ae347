//! Every folder of the benchmark corpus grounds without error. To stay fast
//! in `cargo test`, this grounds a deterministic subset: the first problem
//! of each folder's pairs.tsv (a position the oracle also covers; the first
//! problems are the small ones), every folder. The whole corpus is
//! grounded by the documented command
//! `cargo run --release -p planner --example ground_corpus`
//! (see benchmarks/results/grounder.md).
//!
//! Only PDDL3 preferences may be refused, by name (constraints and
//! non-linear expressions ground); an instance may be found unsolvable only
//! where OPTIC also found no plan (shared/oracle). Anything else, a parse
//! failure or the 120 s deadline included, fails the test.

use planner::ground::{ground, GroundError, GroundOptions};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

/// `folder/problem` of every run OPTIC ended without a plan.
fn optic_no_plan() -> Vec<String> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/oracle/optic-baseline.csv"
    );
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .filter(|l| l.ends_with(",no-plan"))
        .filter_map(|l| {
            let mut it = l.split(',');
            Some(format!("{}/{}", it.next()?, it.next()?))
        })
        .collect()
}

fn subset(root: &Path) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for d in pddl::corpus::folders(root, &[]) {
        let rows = pddl::corpus::pairs(&d).expect("pairs.tsv");
        assert!(!rows.is_empty(), "{}: empty pairs.tsv", d.display());
        if let Some(first) = rows.into_iter().next() {
            out.push((first.domain, first.problem));
        }
    }
    out
}

/// `Ok(None)` grounded; `Ok(Some(why))` an accepted refusal; `Err` anything else.
fn check(dom: &Path, prob: &Path) -> Result<Option<String>, String> {
    let dt = std::fs::read_to_string(dom).map_err(|e| e.to_string())?;
    let pt = std::fs::read_to_string(prob).map_err(|e| e.to_string())?;
    let d = pddl::parse::parse_domain(&dt, pddl::FileId(0)).map_err(|e| format!("parse: {e}"))?;
    let p = pddl::parse::parse_problem(&pt, pddl::FileId(1)).map_err(|e| format!("parse: {e}"))?;
    // A generous deadline: an instance that stops grounding in reasonable
    // time fails the test instead of hanging CI.
    let opts = GroundOptions {
        deadline: Some(std::time::Instant::now() + std::time::Duration::from_secs(120)),
        ..GroundOptions::default()
    };
    match ground(&d, &p, &opts) {
        Ok(g) => {
            let t = &g.task;
            // Structural invariants of every task.
            let nf = t.facts.len();
            let nv = t.vars.len();
            assert_eq!(t.fact_index.len(), nf);
            assert_eq!(t.var_index.len(), nv);
            for a in &t.actions {
                for c in [&a.start_cond, &a.inv, &a.end_cond] {
                    assert!(c.pos.iter().chain(&c.neg).all(|f| f.index() < nf));
                    assert!(c
                        .num
                        .iter()
                        .all(|n| n.expr.terms.iter().all(|(v, _)| v.index() < nv)));
                }
                for e in [&a.start_eff, &a.end_eff] {
                    assert!(e.add.iter().chain(&e.del).all(|f| f.index() < nf));
                    assert!(e.num.iter().all(|n| n.var.index() < nv));
                }
                assert!(
                    a.durative
                        || (a.inv.is_empty() && a.end_cond.is_empty() && a.end_eff.is_empty())
                );
            }
            assert!(t.timeline.windows(2).all(|w| w[0].time < w[1].time));
            assert!(t.init.windows(2).all(|w| w[0] < w[1]));
            Ok(None)
        }
        Err(GroundError::Unsupported { feature, .. }) if feature.contains("PDDL3 preferences") => {
            Ok(Some(feature))
        }
        Err(GroundError::Unsolvable { goal }) => {
            let key: Vec<String> = prob
                .iter()
                .rev()
                .take(3)
                .map(|c| c.to_string_lossy().into_owned())
                .collect();
            let key = format!("{}/{}/{}", key[2], key[1], key[0]);
            if optic_no_plan().contains(&key) {
                Ok(Some(format!(
                    "unsolvable ({goal}); OPTIC found no plan either"
                )))
            } else {
                Err(format!("unsolvable: {goal}"))
            }
        }
        Err(e) => Err(format!("ground: {e}")),
    }
}

#[test]
fn corpus_subset_grounds() {
    let root = corpus();
    if !root.exists() {
        println!("corpus absent at {}: nothing to ground", root.display());
        return;
    }
    let list = subset(&root);
    let results: Vec<_> = list
        .par_iter()
        .map(|(d, p)| (p.clone(), check(d, p)))
        .collect();
    let mut failures = Vec::new();
    let (mut ok, mut pddl3) = (0, 0);
    for (p, r) in &results {
        match r {
            Ok(None) => ok += 1,
            Ok(Some(why)) => {
                println!("refused {}: {why}", p.display());
                pddl3 += 1
            }
            Err(e) => failures.push(format!("{}: {e}", p.display())),
        }
    }
    println!(
        "grounded {ok}, refused (PDDL3 preferences, unsolvable as for OPTIC) {pddl3}, failed {}",
        failures.len()
    );
    assert!(ok > 70, "only {ok} instances grounded");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
