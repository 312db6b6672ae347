//! Every corpus pair parses and checks without errors (warnings allowed;
//! their kinds are counted and printed). Corpus: `$TPLAN_CORPUS` or
//! `../../shared/benchmarks`; when absent the test says so and passes.

use pddl::check::{check_domain, check_problem};
use pddl::parse::{parse_domain, parse_problem};
use pddl::render::render;
use pddl::{Diagnostics, SourceMap};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    match std::env::var("TPLAN_CORPUS") {
        Ok(p) => PathBuf::from(p),
        Err(_) => PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/benchmarks"
        )),
    }
}

/// `(folder, [(problem, domain)])` for every `pairs.tsv` under the corpus, sorted.
fn pairs(root: &Path) -> Vec<(PathBuf, Vec<(String, String)>)> {
    let mut out = Vec::new();
    let mut groups: Vec<PathBuf> = std::fs::read_dir(root)
        .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    groups.sort();
    for g in groups.iter().filter(|g| g.is_dir()) {
        let mut folders: Vec<PathBuf> = std::fs::read_dir(g)
            .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        folders.sort();
        for f in folders {
            let Ok(tsv) = std::fs::read_to_string(f.join("pairs.tsv")) else {
                continue;
            };
            let rows = tsv
                .lines()
                .skip(1)
                .filter_map(|l| {
                    let mut it = l.split('\t');
                    Some((it.next()?.trim().to_string(), it.next()?.trim().to_string()))
                })
                .filter(|(p, d)| !p.is_empty() && !d.is_empty())
                .collect();
            out.push((f, rows));
        }
    }
    out
}

#[test]
fn corpus_checks_without_errors() {
    let root = corpus();
    if !root.is_dir() {
        eprintln!(
            "corpus absent at {}: skipping the corpus check test",
            root.display()
        );
        return;
    }
    let mut failures: Vec<String> = Vec::new();
    let mut warning_kinds: BTreeMap<&'static str, (usize, String)> = BTreeMap::new();
    let mut checked = 0usize;
    for (folder, rows) in pairs(&root) {
        let mut domains: BTreeMap<String, Option<pddl::ast::Domain>> = BTreeMap::new();
        for (prob, dom) in rows {
            let mut sources = SourceMap::new();
            let dpath = folder.join(&dom);
            let ppath = folder.join(&prob);
            let (Ok(dtext), Ok(ptext)) = (
                std::fs::read_to_string(&dpath),
                std::fs::read_to_string(&ppath),
            ) else {
                failures.push(format!(
                    "{} / {}: unreadable",
                    dpath.display(),
                    ppath.display()
                ));
                continue;
            };
            let did = sources.add(dpath.display().to_string(), dtext.clone());
            let pid = sources.add(ppath.display().to_string(), ptext.clone());
            let mut diags = Diagnostics::default();
            let first = !domains.contains_key(&dom);
            let domain = domains
                .entry(dom.clone())
                .or_insert_with(|| parse_domain(&dtext, did).map_err(|e| diags.extend(e)).ok())
                .clone();
            let Some(domain) = domain else {
                if first {
                    failures.push(render(&diags, &sources));
                }
                continue;
            };
            if first {
                diags.extend(check_domain(&domain));
            }
            match parse_problem(&ptext, pid) {
                Ok(problem) => diags.extend(check_problem(&domain, &problem)),
                Err(e) => diags.extend(e),
            }
            checked += 1;
            if diags.has_errors() {
                failures.push(render(&diags, &sources));
            }
            for d in diags.iter().filter(|d| !d.is_error()) {
                let e = warning_kinds
                    .entry(d.code)
                    .or_insert_with(|| (0, format!("{} ({})", d.message, ppath.display())));
                e.0 += 1;
            }
        }
    }
    eprintln!("checked {checked} corpus pairs; warning kinds:");
    for (code, (n, example)) in &warning_kinds {
        eprintln!("  {code}: {n} (e.g. {example})");
    }
    let headlines: Vec<&str> = failures
        .iter()
        .flat_map(|f| f.lines().filter(|l| l.starts_with("error")).take(1))
        .collect();
    assert!(
        failures.is_empty(),
        "{} corpus files have errors:\n{}\nfirst ones in full:\n{}",
        failures.len(),
        headlines.join("\n"),
        failures
            .iter()
            .take(5)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(checked > 0, "the corpus at {} has no pairs", root.display());
}
