//! Data-driven diagnostics fixtures (ruff style): one input file per case
//! under `tests/fixtures/{domain,problem,plan}/`, one insta snapshot per file
//! holding the rendered diagnostics (plain text, file names relative to the
//! crate) and, for clean input, the `tplan check` summary.
//!
//! A problem names its domain, a plan its domain and problem, in header
//! comments relative to the fixture's folder:
//!
//! ```text
//! ; domain: ../domain/base.pddl
//! ; problem: ../problem/base.pddl
//! ```
//!
//! Without a header, `../domain/base.pddl` and `../problem/base.pddl` are used.
//! Update snapshots with `INSTA_UPDATE=always cargo test -p pddl --test fixtures`
//! and review the diff.

use pddl::check::codes::CODES;
use pddl::check::summary::summarize;
use pddl::load::load;
use pddl::render::render;
use pddl::{Diagnostics, SourceMap};
use std::path::{Component, Path, PathBuf};

const ROOT: &str = "tests/fixtures";

/// Lexically normalises `a/b/../c` to `a/c` (no file system access).
fn normalise(p: &Path) -> PathBuf {
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out.iter().collect()
}

/// The `; key: path` header value of a fixture, resolved against its folder.
fn header(text: &str, key: &str, dir: &Path, default: &str) -> PathBuf {
    let prefix = format!("; {key}:");
    let rel = text
        .lines()
        .take_while(|l| l.starts_with(';'))
        .find_map(|l| l.strip_prefix(&prefix).map(|s| s.trim().to_string()))
        .unwrap_or_else(|| default.to_string());
    normalise(&dir.join(rel))
}

fn cases(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(ROOT).join(kind);
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "pddl" || x == "plan"))
        .collect();
    v.sort();
    v
}

/// Structural invariants of any diagnostics: every code is documented,
/// every label lies inside its file, errors come with a primary label
/// unless the file could not be read at all.
fn invariants(case: &Path, diags: &Diagnostics, sources: &SourceMap) {
    let parse_codes = parse_codes();
    for d in diags.iter() {
        assert!(
            CODES.iter().any(|(c, _)| *c == d.code) || parse_codes.contains(&d.code.to_string()),
            "{}: code {} is not documented",
            case.display(),
            d.code
        );
        for l in &d.labels {
            let f = sources
                .get(l.span.file)
                .unwrap_or_else(|| panic!("{}: label in unknown file", case.display()));
            assert!(
                l.span.start <= l.span.end && (l.span.end as usize) <= f.text.len(),
                "{}: label {:?} outside its file",
                case.display(),
                l.span
            );
        }
        if d.is_error() && d.code != "E0001" && d.code != "E0003" {
            assert!(
                d.primary_span().is_some(),
                "{}: error {} has no primary label",
                case.display(),
                d.code
            );
        }
    }
}

/// The syntax codes, read from the table at the top of `src/parse/mod.rs`.
fn parse_codes() -> Vec<String> {
    let text = std::fs::read_to_string("src/parse/mod.rs").unwrap_or_default();
    text.lines()
        .filter_map(|l| l.strip_prefix("//! | `"))
        .filter_map(|l| l.split('`').next().map(str::to_string))
        .collect()
}

fn run_case(kind: &str, case: &Path) -> String {
    let text = String::from_utf8_lossy(&std::fs::read(case).unwrap_or_default()).into_owned();
    let dir = case.parent().unwrap_or(Path::new(ROOT));
    let (domain, problem, plans) = match kind {
        "domain" => (case.to_path_buf(), None, vec![]),
        "problem" => (
            header(&text, "domain", dir, "../domain/base.pddl"),
            Some(case.to_path_buf()),
            vec![],
        ),
        _ => (
            header(&text, "domain", dir, "../domain/base.pddl"),
            Some(header(&text, "problem", dir, "../problem/base.pddl")),
            vec![case.to_path_buf()],
        ),
    };
    let mut out = String::new();
    match load(&domain, problem.as_deref(), &plans) {
        Ok(loaded) => {
            invariants(case, &loaded.warnings, &loaded.sources);
            assert!(!loaded.warnings.has_errors());
            if loaded.warnings.is_empty() {
                out.push_str("no diagnostics\n");
            } else {
                out.push_str(&render(&loaded.warnings, &loaded.sources));
            }
            let plan_refs: Vec<(String, &[pddl::ast::Plan])> = loaded
                .plans
                .iter()
                .map(|(id, ps)| {
                    let name = loaded.sources.get(*id).map(|f| f.name.clone());
                    (name.unwrap_or_default(), ps.as_slice())
                })
                .collect();
            out.push_str("---- summary ----\n");
            out.push_str(&summarize(&loaded.domain, loaded.problem.as_ref(), &plan_refs).to_text());
        }
        Err(err) => {
            invariants(case, &err.diagnostics, &err.sources);
            assert!(
                err.diagnostics.has_errors(),
                "{}: load failed without an error",
                case.display()
            );
            out.push_str(&render(&err.diagnostics, &err.sources));
            out.push_str(&format!(
                "---- {} error(s), {} warning(s) ----\n",
                err.diagnostics.error_count(),
                err.diagnostics.warning_count()
            ));
        }
    }
    out
}

#[test]
fn fixtures() {
    let mut count = 0;
    let mut seen_codes: Vec<String> = Vec::new();
    for kind in ["domain", "problem", "plan"] {
        for case in cases(kind) {
            let out = run_case(kind, &case);
            for code in out.lines().filter_map(|l| {
                let rest = l
                    .strip_prefix("error[")
                    .or_else(|| l.strip_prefix("warning["))?;
                rest.split(']').next()
            }) {
                seen_codes.push(code.to_string());
            }
            let stem = case.file_stem().and_then(|s| s.to_str()).unwrap_or("case");
            let name = format!("{kind}__{stem}");
            insta::with_settings!({
                snapshot_path => "snapshots",
                prepend_module_to_snapshot => false,
                input_file => &case,
                omit_expression => true,
            }, {
                insta::assert_snapshot!(name, out);
            });
            count += 1;
        }
    }
    assert!(count >= 40, "expected at least 40 fixtures, found {count}");
    let missing: Vec<&str> = CODES
        .iter()
        .map(|(c, _)| *c)
        .filter(|c| !seen_codes.iter().any(|s| s == c))
        .collect();
    eprintln!("{count} fixtures; codes without a fixture: {missing:?}");
}

/// `docs/diagnostics.md` lists every code the checker and the parser emit.
#[test]
fn docs_list_every_code() {
    let doc =
        std::fs::read_to_string("../docs/diagnostics.md").expect("docs/diagnostics.md exists");
    let mut all: Vec<String> = CODES.iter().map(|(c, _)| c.to_string()).collect();
    all.extend(parse_codes());
    assert!(
        all.len() > CODES.len(),
        "the parser's code table was not found"
    );
    for code in all {
        assert!(
            doc.contains(&format!("| `{code}` |")),
            "docs/diagnostics.md does not list {code}"
        );
    }
}
