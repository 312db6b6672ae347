//! Where the benchmark corpus and the VAL oracle live, for tests, benches and
//! campaigns: `$TPLAN_CORPUS` / `$TPLAN_ORACLE`, else `../shared/benchmarks`
//! and `../shared/oracle` beside the repository. Callers check `exists()` and
//! say so when a folder is absent.

use std::path::PathBuf;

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
