//! Every corpus domain and problem (paired through each folder's `pairs.tsv`)
//! and every oracle plan file parses without error and round-trips.
//!
//! Round trip, checked two ways:
//! 1. structural: `strip(parse(print(ast))) == strip(ast)`, where `strip`
//!    sets every span to `Span::DUMMY` ([`pddl::parse::strip::StripSpans`]);
//! 2. textual: `print(parse(print(ast))) == print(ast)`, which also compares
//!    original spellings (AST name equality is case-insensitive).
//!
//! Corpus: `$TPLAN_CORPUS` or `../shared/benchmarks`; oracle plans:
//! `$TPLAN_ORACLE` or `../shared/oracle`. Absent folders are reported and
//! the test passes.

use pddl::parse::strip::StripSpans;
use pddl::parse::{parse_domain, parse_plans, parse_problem};
use pddl::print::{domain_to_string, plan_to_string, problem_to_string};
use pddl::FileId;
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Files that legitimately fail, with the reason. Expected to stay empty.
const KNOWN_FAILURES: &[(&str, &str)] = &[];

fn corpus_dir() -> PathBuf {
    pddl::corpus::benchmarks_dir()
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Domain,
    Problem,
    Plans,
}

/// Every `(kind, path)` to check: domains and problems named by `pairs.tsv`.
fn corpus_files(root: &Path) -> BTreeSet<(Kind, PathBuf)> {
    let mut out = BTreeSet::new();
    let Ok(groups) = std::fs::read_dir(root) else {
        return out;
    };
    for g in groups.flatten() {
        let Ok(folders) = std::fs::read_dir(g.path()) else {
            continue;
        };
        for f in folders.flatten() {
            let dir = f.path();
            let Ok(tsv) = std::fs::read_to_string(dir.join("pairs.tsv")) else {
                continue;
            };
            for line in tsv.lines().skip(1) {
                let mut cols = line.split('\t');
                if let (Some(p), Some(d)) = (cols.next(), cols.next()) {
                    out.insert((Kind::Problem, dir.join(p.trim())));
                    out.insert((Kind::Domain, dir.join(d.trim())));
                }
            }
        }
    }
    out
}

fn plan_files(dir: &Path, out: &mut BTreeSet<(Kind, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            plan_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "plan") {
            out.insert((Kind::Plans, p));
        }
    }
}

fn roundtrip<T: StripSpans + PartialEq + Clone>(
    ast: T,
    print: impl Fn(&T) -> String,
    parse: impl Fn(&str) -> Result<T, pddl::Diagnostics>,
) -> Result<(), String> {
    let text = print(&ast);
    let again = parse(&text).map_err(|e| format!("printed text does not reparse: {e}\n{text}"))?;
    let text2 = print(&again);
    if text2 != text {
        return Err("print(parse(print(ast))) differs from print(ast)".into());
    }
    let (mut a, mut b) = (ast, again);
    a.strip_spans();
    b.strip_spans();
    if a != b {
        return Err("parse(print(ast)) differs from ast (modulo spans)".into());
    }
    Ok(())
}

fn check(kind: Kind, path: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("unreadable: {e}"))?;
    let f = FileId(0);
    match kind {
        Kind::Domain => {
            let d = parse_domain(&text, f).map_err(|e| e.to_string())?;
            roundtrip(d, domain_to_string, |t| parse_domain(t, f))
        }
        Kind::Problem => {
            let p = parse_problem(&text, f).map_err(|e| e.to_string())?;
            roundtrip(p, problem_to_string, |t| parse_problem(t, f))
        }
        Kind::Plans => {
            let plans = parse_plans(&text, f).map_err(|e| e.to_string())?;
            // Oracle files hold one plan each (a few `delete` mutants and
            // some OPTIC plans are legitimately empty).
            if plans.len() != 1 {
                return Err(format!("expected one plan, found {}", plans.len()));
            }
            for p in plans {
                roundtrip(p, plan_to_string, |t| {
                    let mut v = parse_plans(t, f)?;
                    Ok(v.pop().unwrap_or_default())
                })?;
            }
            Ok(())
        }
    }
}

#[test]
fn corpus_parses_and_round_trips() {
    let root = corpus_dir();
    let oracle = pddl::corpus::oracle_dir().join("plans");
    let mut files = corpus_files(&root);
    if files.is_empty() {
        println!("corpus absent at {}: skipping", root.display());
    }
    let before = files.len();
    plan_files(&oracle, &mut files);
    if files.len() == before {
        println!(
            "oracle plans absent at {}: skipping plans",
            oracle.display()
        );
    }
    let files: Vec<_> = files.into_iter().collect();
    let results: Vec<(String, Result<(), String>)> = files
        .par_iter()
        .map(|(kind, path)| (path.display().to_string(), check(*kind, path)))
        .collect();
    let mut failures = Vec::new();
    let mut known_seen = 0;
    for (path, r) in &results {
        let known = KNOWN_FAILURES.iter().find(|(k, _)| path.ends_with(k));
        match (r, known) {
            (Err(e), None) => failures.push(format!("{path}: {e}")),
            (Err(_), Some(_)) => known_seen += 1,
            (Ok(()), Some((k, _))) => failures.push(format!("{k} is listed as failing but passes")),
            (Ok(()), None) => {}
        }
    }
    let n = |k: Kind| files.iter().filter(|(x, _)| *x == k).count();
    println!(
        "checked {} domains, {} problems, {} plan files; {} known failures",
        n(Kind::Domain),
        n(Kind::Problem),
        n(Kind::Plans),
        known_seen
    );
    assert!(
        failures.is_empty(),
        "{} of {} files failed:\n{}",
        failures.len(),
        files.len(),
        failures
            .iter()
            .take(40)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
