//! Suites: which instances a campaign runs.
//!
//! A suite argument is one of
//! - a folder with a `pairs.tsv` (problem, domain per line, as in `../shared/benchmarks`),
//! - a folder of such folders (searched three levels deep),
//! - a list file: a CSV whose header names `folder` and `problem` columns (the oracle
//!   baselines `../shared/oracle/*.csv`); `folder` is read relative to the corpus
//!   (`pddl::corpus::benchmarks_dir()`), else to the list file's folder.
//!
//! Every instance is named `folder/problem`, `folder` being its path relative to the
//! corpus when it lies inside it, else relative to the suite argument's parent, so the
//! names match the oracle's reference files.

use std::path::{Path, PathBuf};

/// One planning task of a campaign.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Instance {
    /// The domain folder's name (`group/domain` in the corpus).
    pub folder: String,
    /// The problem file's name inside the folder.
    pub problem: String,
    pub domain_path: PathBuf,
    pub problem_path: PathBuf,
}

impl Instance {
    /// `folder/problem`: the key of the instance in every output.
    pub fn key(&self) -> String {
        format!("{}/{}", self.folder, self.problem)
    }
}

/// A suite that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum SuiteError {
    #[error("`{0}`: no such file or folder")]
    Missing(PathBuf),
    #[error("`{path}`: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("`{0}`: a folder with no pairs.tsv in it or in its subfolders (three levels down)")]
    NoPairs(PathBuf),
    #[error("{path}:{line}: {message}")]
    List {
        path: PathBuf,
        line: usize,
        message: String,
    },
    #[error("`{problem}` is not listed in `{}`", folder.join("pairs.tsv").display())]
    NotPaired { folder: PathBuf, problem: String },
}

/// The instances of every suite argument, in argument order, duplicates (same key) dropped.
pub fn load_suites(args: &[PathBuf]) -> Result<Vec<Instance>, SuiteError> {
    let corpus = pddl::corpus::benchmarks_dir().canonicalize().ok();
    let mut out: Vec<Instance> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for arg in args {
        for inst in load_suite(arg, corpus.as_deref())? {
            if seen.insert(inst.key()) {
                out.push(inst);
            }
        }
    }
    Ok(out)
}

fn load_suite(arg: &Path, corpus: Option<&Path>) -> Result<Vec<Instance>, SuiteError> {
    if !arg.exists() {
        return Err(SuiteError::Missing(arg.to_path_buf()));
    }
    if arg.is_file() {
        return load_list(arg, corpus);
    }
    let mut folders = Vec::new();
    find_pair_folders(arg, 3, &mut folders);
    if folders.is_empty() {
        return Err(SuiteError::NoPairs(arg.to_path_buf()));
    }
    folders.sort();
    let base = arg
        .canonicalize()
        .ok()
        .and_then(|a| a.parent().map(Path::to_path_buf))
        .unwrap_or_default();
    let mut out = Vec::new();
    for folder in folders {
        let name = folder_name(&folder, corpus, &base);
        let pairs = pddl::corpus::pairs(&folder).map_err(|source| SuiteError::Io {
            path: folder.join("pairs.tsv"),
            source,
        })?;
        for pair in pairs {
            out.push(Instance {
                folder: name.clone(),
                problem: file_name(&pair.problem),
                domain_path: pair.domain,
                problem_path: pair.problem,
            });
        }
    }
    Ok(out)
}

fn find_pair_folders(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    if dir.join("pairs.tsv").is_file() {
        out.push(dir.to_path_buf());
        return;
    }
    if depth == 0 {
        return;
    }
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        if entry.path().is_dir() {
            find_pair_folders(&entry.path(), depth - 1, out);
        }
    }
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The folder's name: relative to the corpus if inside it, else to `base`.
fn folder_name(folder: &Path, corpus: Option<&Path>, base: &Path) -> String {
    let abs = folder
        .canonicalize()
        .unwrap_or_else(|_| folder.to_path_buf());
    let rel = corpus
        .and_then(|c| abs.strip_prefix(c).ok())
        .or_else(|| abs.strip_prefix(base).ok())
        .unwrap_or(&abs);
    rel.to_string_lossy().into_owned()
}

/// A CSV list with `folder` and `problem` columns.
fn load_list(path: &Path, corpus: Option<&Path>) -> Result<Vec<Instance>, SuiteError> {
    let text = std::fs::read_to_string(path).map_err(|source| SuiteError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let list_error = |line: usize, message: String| SuiteError::List {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let header: Vec<&str> = lines
        .next()
        .map(|(_, h)| h.split(',').map(str::trim).collect())
        .unwrap_or_default();
    let column = |name: &str| header.iter().position(|h| *h == name);
    let (Some(folder_col), Some(problem_col)) = (column("folder"), column("problem")) else {
        return Err(list_error(
            1,
            "a list file needs a header line naming `folder` and `problem` columns".into(),
        ));
    };
    let list_dir = path.parent().unwrap_or(Path::new("."));
    let mut pairs_cache: std::collections::HashMap<PathBuf, Vec<pddl::corpus::Pair>> =
        Default::default();
    let mut out = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split(',').collect();
        let (Some(folder), Some(problem)) = (cols.get(folder_col), cols.get(problem_col)) else {
            return Err(list_error(
                i + 1,
                format!(
                    "expected at least {} columns",
                    folder_col.max(problem_col) + 1
                ),
            ));
        };
        let (folder, problem) = (folder.trim(), problem.trim());
        let dir = corpus
            .map(|c| c.join(folder))
            .filter(|d| d.is_dir())
            .unwrap_or_else(|| list_dir.join(folder));
        if !dir.is_dir() {
            return Err(list_error(
                i + 1,
                format!("folder `{folder}` is neither in the corpus nor beside the list"),
            ));
        }
        if !pairs_cache.contains_key(&dir) {
            let pairs = pddl::corpus::pairs(&dir).map_err(|source| SuiteError::Io {
                path: dir.join("pairs.tsv"),
                source,
            })?;
            pairs_cache.insert(dir.clone(), pairs);
        }
        let pair = pairs_cache[&dir]
            .iter()
            .find(|p| file_name(&p.problem) == problem)
            .ok_or_else(|| SuiteError::NotPaired {
                folder: dir.clone(),
                problem: problem.to_string(),
            })?;
        out.push(Instance {
            folder: folder.to_string(),
            problem: problem.to_string(),
            domain_path: pair.domain.clone(),
            problem_path: pair.problem.clone(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(path: &Path, text: &str) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    #[test]
    fn folders_nested_folders_and_lists() {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path().join("suite");
        for d in ["a", "b"] {
            write(
                &root.join(d).join("pairs.tsv"),
                "#problem\tdomain\np01.pddl\tdomain.pddl\np02.pddl\tdomain.pddl\n",
            );
        }
        let all = load_suites(std::slice::from_ref(&root)).unwrap();
        let keys: Vec<String> = all.iter().map(Instance::key).collect();
        assert_eq!(
            keys,
            [
                "suite/a/p01.pddl",
                "suite/a/p02.pddl",
                "suite/b/p01.pddl",
                "suite/b/p02.pddl"
            ]
        );
        assert_eq!(all[0].domain_path, root.join("a").join("domain.pddl"));
        let one = load_suites(&[root.join("b")]).unwrap();
        assert_eq!(one[1].key(), "b/p02.pddl");
        write(
            &tmp.path().join("list.csv"),
            "folder,problem,status\nsuite/b,p02.pddl,solved\n",
        );
        let listed = load_suites(&[tmp.path().join("list.csv")]).unwrap();
        assert_eq!(listed.len(), 1);
        assert_eq!(listed[0].key(), "suite/b/p02.pddl");
        write(
            &tmp.path().join("bad.csv"),
            "folder,problem\nsuite/b,p09.pddl\n",
        );
        assert!(matches!(
            load_suites(&[tmp.path().join("bad.csv")]),
            Err(SuiteError::NotPaired { .. })
        ));
        assert!(matches!(
            load_suites(&[tmp.path().join("nothing")]),
            Err(SuiteError::Missing(_))
        ));
    }
}
