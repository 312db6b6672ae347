//! Where the benchmark corpus and the VAL oracle live, for tests, benches and
//! campaigns: `$TPLAN_CORPUS` / `$TPLAN_ORACLE`, else `../shared/benchmarks`
//! and `../shared/oracle` beside the repository. Callers check `exists()` and
//! say so when a folder is absent.

use std::path::{Path, PathBuf};

/// The benchmark corpus: `$TPLAN_CORPUS`, else `../shared/benchmarks`
/// beside the repository.
pub fn benchmarks_dir() -> PathBuf {
    std::env::var_os("TPLAN_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../shared/benchmarks"
            ))
        })
}

/// The oracle (VAL verdicts, OPTIC plans): `$TPLAN_ORACLE`, else the
/// `oracle` folder beside the corpus.
pub fn oracle_dir() -> PathBuf {
    std::env::var_os("TPLAN_ORACLE")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let corpus = benchmarks_dir();
            corpus
                .parent()
                .map(|p| p.join("oracle"))
                .unwrap_or_default()
        })
}

/// One row of a corpus folder's `pairs.tsv`: a problem file and the domain
/// file it pairs with, both as paths inside the folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pair {
    pub domain: PathBuf,
    pub problem: PathBuf,
}

/// The folders `<group>/<domain>/` of the corpus at `root` that have a
/// `pairs.tsv`, sorted; `groups` keeps only the groups it names (all when empty).
pub fn folders(root: &Path, groups: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for g in std::fs::read_dir(root).into_iter().flatten().flatten() {
        let name = g.file_name();
        if !groups.is_empty() && !groups.iter().any(|x| name.to_str() == Some(*x)) {
            continue;
        }
        for d in std::fs::read_dir(g.path()).into_iter().flatten().flatten() {
            if d.path().join("pairs.tsv").exists() {
                out.push(d.path());
            }
        }
    }
    out.sort();
    out
}

/// The rows of `folder/pairs.tsv` in file order (the header line skipped,
/// rows without both columns ignored).
pub fn pairs(folder: &Path) -> std::io::Result<Vec<Pair>> {
    let text = std::fs::read_to_string(folder.join("pairs.tsv"))?;
    Ok(text
        .lines()
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split('\t');
            let (p, d) = (it.next()?.trim(), it.next()?.trim());
            (!p.is_empty() && !d.is_empty()).then(|| Pair {
                domain: folder.join(d),
                problem: folder.join(p),
            })
        })
        .collect())
}

/// The row of `folder/pairs.tsv` whose problem file is named `problem`
/// (`None` when the folder or the row is absent).
pub fn find(folder: &Path, problem: &str) -> Option<Pair> {
    pairs(folder)
        .ok()?
        .into_iter()
        .find(|p| p.problem.ends_with(problem))
}
