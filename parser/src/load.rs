//! Reading domain, problem and plan files into one [`SourceMap`], parsing
//! and checking them in one call.
//!
//! A file that cannot be read or is not UTF-8 becomes a diagnostic, never a
//! panic. Every file is read and parsed even when an earlier one failed, so
//! one run reports all the problems it can; the checks that need a parsed
//! domain (and problem) run when those parsed.

use crate::ast::{Domain, Plan, Problem};
use crate::check::{check_domain, check_plan, check_problem, codes};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::parse::{parse_domain, parse_plans, parse_problem};
use crate::span::{FileId, SourceMap, Span};
use std::path::{Path, PathBuf};

/// Clean input: the parsed files and the warnings found.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub sources: SourceMap,
    pub domain: Domain,
    pub problem: Option<Problem>,
    /// Each plan file with the plans it holds.
    pub plans: Vec<(FileId, Vec<Plan>)>,
    /// Warnings only (an error makes [`load`] fail).
    pub warnings: Diagnostics,
}

/// Input with at least one error. Carries the sources so the caller can render.
#[derive(Clone, Debug, thiserror::Error)]
#[error("{} error(s) in the input", diagnostics.error_count())]
pub struct LoadError {
    pub sources: SourceMap,
    /// All diagnostics found, errors and warnings, in file order.
    pub diagnostics: Diagnostics,
}

/// Reads, parses and checks a domain, an optional problem and plan files.
/// Plan files need a problem.
pub fn load(domain: &Path, problem: Option<&Path>, plans: &[PathBuf]) -> Result<Loaded, LoadError> {
    let mut sources = SourceMap::new();
    let mut diags = Diagnostics::default();
    let dom = read(&mut sources, domain, &mut diags);
    let prob = problem.map(|p| read(&mut sources, p, &mut diags));
    parse_and_check(sources, diags, dom, prob, plans)
}

/// [`load`] for a domain and a problem held in memory (a generated mission,
/// a caller's strings): `(name, text)` each, the names used in diagnostics.
pub fn load_texts(domain: (&str, &str), problem: (&str, &str)) -> Result<Loaded, LoadError> {
    let mut sources = SourceMap::new();
    let dom = Some(sources.add(domain.0, domain.1));
    let prob = Some(sources.add(problem.0, problem.1));
    parse_and_check(sources, Diagnostics::default(), dom, Some(prob), &[])
}

/// Parses what was read (`None`: reading failed, already reported) and
/// checks it; `problem` is `None` when no problem was asked for. The texts
/// are parsed where they lie in `sources` (one copy of each file).
fn parse_and_check(
    mut sources: SourceMap,
    mut diags: Diagnostics,
    domain: Option<FileId>,
    problem: Option<Option<FileId>>,
    plans: &[PathBuf],
) -> Result<Loaded, LoadError> {
    let dom = domain.and_then(|id| keep(parse_domain(text_of(&sources, id), id), &mut diags));
    let asked_problem = problem.is_some();
    let prob = problem
        .flatten()
        .and_then(|id| keep(parse_problem(text_of(&sources, id), id), &mut diags));
    let mut plan_files = Vec::with_capacity(plans.len());
    for p in plans {
        if let Some(id) = read(&mut sources, p, &mut diags) {
            if let Some(ps) = keep(parse_plans(text_of(&sources, id), id), &mut diags) {
                plan_files.push((id, ps));
            }
        }
    }
    if !asked_problem && !plans.is_empty() {
        diags.push(
            Diagnostic::error(
                codes::PLAN_WITHOUT_PROBLEM,
                "plan files were given without a problem",
            )
            .help("give the problem file before the plan files"),
        );
    }

    if let Some(d) = &dom {
        diags.extend(check_domain(d));
        if let Some(p) = &prob {
            diags.extend(check_problem(d, p));
            for (_, ps) in &plan_files {
                for plan in ps {
                    diags.extend(check_plan(d, p, plan));
                }
            }
        }
    }

    let complete =
        dom.is_some() && (!asked_problem || prob.is_some()) && plan_files.len() == plans.len();
    match dom {
        Some(domain) if complete && !diags.has_errors() => Ok(Loaded {
            sources,
            domain,
            problem: prob,
            plans: plan_files,
            warnings: diags,
        }),
        _ => {
            if !diags.has_errors() {
                // Unreachable by construction (a missing part always left an
                // error), but never report failure without saying why.
                diags.push(Diagnostic::error(
                    codes::READ_FAILED,
                    "the input could not be loaded",
                ));
            }
            Err(LoadError {
                sources,
                diagnostics: diags,
            })
        }
    }
}

/// The text of a file just added to `sources`.
fn text_of(sources: &SourceMap, id: FileId) -> &str {
    sources.get(id).map_or("", |f| f.text.as_str())
}

fn keep<T>(r: Result<T, Diagnostics>, diags: &mut Diagnostics) -> Option<T> {
    match r {
        Ok(v) => Some(v),
        Err(e) => {
            diags.extend(e);
            None
        }
    }
}

/// Reads `path` into `sources`. On failure pushes a diagnostic; a non-UTF-8
/// file is still added (lossily) so the diagnostic can point at the bad byte.
fn read(sources: &mut SourceMap, path: &Path, diags: &mut Diagnostics) -> Option<FileId> {
    let name = path.display().to_string();
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => {
            diags.push(
                Diagnostic::error(codes::READ_FAILED, format!("cannot read `{name}`: {e}"))
                    .help("check the path and the file's permissions"),
            );
            return None;
        }
    };
    match String::from_utf8(bytes) {
        Ok(text) => Some(sources.add(name, text)),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let id = sources.add(name.clone(), lossy);
            // The lossy text equals the original up to `at`; U+FFFD takes 3 bytes there.
            diags.push(
                Diagnostic::error(
                    codes::NOT_UTF8,
                    format!("`{name}` is not valid UTF-8 text (bad byte at offset {at})"),
                )
                .at(Span::new(id, at, at + 3), "not UTF-8")
                .note("PDDL files are text; this looks like binary data or another encoding")
                .help("convert the file to UTF-8 (e.g. `iconv -f latin1 -t utf-8`)"),
            );
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unreadable_and_non_utf8_files_are_diagnostics() {
        let dir = std::env::temp_dir().join(format!("tplan-load-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.pddl");
        std::fs::write(&bad, b"(define \xff\xfe (domain x))").unwrap();
        let err = load(&bad, Some(&dir.join("missing.pddl")), &[]).unwrap_err();
        let codes: Vec<&str> = err.diagnostics.iter().map(|d| d.code).collect();
        assert_eq!(codes, vec![codes::NOT_UTF8, codes::READ_FAILED]);
        let rendered = crate::render::render(&err.diagnostics, &err.sources);
        assert!(rendered.contains("bad.pddl:1:9"), "{rendered}");
        let plan_only = load(&bad, None, &[dir.join("p.plan")]).unwrap_err();
        assert!(plan_only
            .diagnostics
            .iter()
            .any(|d| d.code == codes::PLAN_WITHOUT_PROBLEM));
        std::fs::remove_dir_all(&dir).ok();
    }
}
