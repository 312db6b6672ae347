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
    pddl::corpus::benchmarks_dir()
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

fn oracle() -> PathBuf {
    match std::env::var("TPLAN_ORACLE") {
        Ok(p) => PathBuf::from(p),
        Err(_) => PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/oracle")),
    }
}

/// Every plan of the oracle (OPTIC's plans and their single-edit mutants)
/// parses and passes `check_plan` without errors: the mutants change
/// times, durations, order and same-typed arguments, all of which are the
/// validator's business, not the checker's.
#[test]
fn oracle_plans_check_without_errors() {
    let (root, plans_root) = (corpus(), oracle().join("plans"));
    if !root.is_dir() || !plans_root.is_dir() {
        eprintln!("corpus or oracle absent: skipping the oracle plan check test");
        return;
    }
    let mut failures = Vec::new();
    let mut checked = 0usize;
    for (folder, rows) in pairs(&root) {
        let (Some(group), Some(name)) = (
            folder.parent().and_then(|g| g.file_name()),
            folder.file_name(),
        ) else {
            continue;
        };
        let plan_dir = plans_root.join(group).join(name);
        if !plan_dir.is_dir() {
            continue;
        }
        for (prob, dom) in rows {
            let stem = Path::new(&prob)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let dir = plan_dir.join(&stem);
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            let mut files: Vec<PathBuf> =
                entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
            files.sort();
            let mut sources = SourceMap::new();
            let dpath = folder.join(&dom);
            let ppath = folder.join(&prob);
            let dtext = std::fs::read_to_string(&dpath).unwrap_or_default();
            let ptext = std::fs::read_to_string(&ppath).unwrap_or_default();
            let did = sources.add(dpath.display().to_string(), dtext.clone());
            let pid = sources.add(ppath.display().to_string(), ptext.clone());
            let (Ok(domain), Ok(problem)) = (parse_domain(&dtext, did), parse_problem(&ptext, pid))
            else {
                failures.push(format!(
                    "{}: domain or problem does not parse",
                    ppath.display()
                ));
                continue;
            };
            for f in files
                .iter()
                .filter(|f| f.extension().is_some_and(|x| x == "plan"))
            {
                let text = std::fs::read_to_string(f).unwrap_or_default();
                let fid = sources.add(f.display().to_string(), text.clone());
                let mut diags = Diagnostics::default();
                match pddl::parse::parse_plans(&text, fid) {
                    Ok(plans) => {
                        for plan in &plans {
                            diags.extend(pddl::check::check_plan(&domain, &problem, plan));
                        }
                    }
                    Err(e) => diags.extend(e),
                }
                checked += 1;
                if diags.has_errors() {
                    failures.push(render(&diags, &sources));
                }
            }
        }
    }
    eprintln!("checked {checked} oracle plan files");
    assert!(
        failures.is_empty(),
        "{} oracle plans have errors:\n{}",
        failures.len(),
        failures
            .iter()
            .take(5)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
