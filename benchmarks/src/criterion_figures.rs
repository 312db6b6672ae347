//! Criterion's figures from `target/criterion/**/new/{benchmark,estimates}.json`, for
//! the generated part of `benchmarks/RESULTS.md`.

use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One benchmark's latest measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// `group/function/value` as criterion names it.
    pub id: String,
    /// Mean time per iteration, nanoseconds, with its 95 % confidence bounds.
    pub mean_ns: f64,
    pub lower_ns: f64,
    pub upper_ns: f64,
    /// Bytes or elements per iteration, when the bench declared a throughput.
    pub throughput: Option<(String, f64)>,
}

#[derive(Deserialize)]
struct Benchmark {
    full_id: String,
    #[serde(default)]
    throughput: Option<serde_json::Value>,
}

#[derive(Deserialize)]
struct Interval {
    lower_bound: f64,
    upper_bound: f64,
}

#[derive(Deserialize)]
struct Estimate {
    point_estimate: f64,
    confidence_interval: Interval,
}

#[derive(Deserialize)]
struct Estimates {
    mean: Estimate,
}

/// Every benchmark under `root` (criterion's output folder), sorted by id.
pub fn read_figures(root: &Path) -> Vec<Figure> {
    let mut dirs = Vec::new();
    find_new_dirs(root, 6, &mut dirs);
    let mut out: Vec<Figure> = dirs
        .iter()
        .filter_map(|d| {
            let b: Benchmark =
                serde_json::from_str(&std::fs::read_to_string(d.join("benchmark.json")).ok()?)
                    .ok()?;
            let e: Estimates =
                serde_json::from_str(&std::fs::read_to_string(d.join("estimates.json")).ok()?)
                    .ok()?;
            let throughput = b.throughput.as_ref().and_then(|t| {
                let (kind, n) = t.as_object()?.iter().next()?;
                Some((kind.clone(), n.as_f64()?))
            });
            Some(Figure {
                id: b.full_id,
                mean_ns: e.mean.point_estimate,
                lower_ns: e.mean.confidence_interval.lower_bound,
                upper_ns: e.mean.confidence_interval.upper_bound,
                throughput,
            })
        })
        .collect();
    out.sort_by(|a, b| a.id.cmp(&b.id));
    out
}

fn find_new_dirs(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    if dir.file_name().is_some_and(|n| n == "new") && dir.join("estimates.json").is_file() {
        out.push(dir.to_path_buf());
        return;
    }
    if depth == 0 {
        return;
    }
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir()
            && path
                .file_name()
                .is_some_and(|n| n != "report" && n != "base")
        {
            find_new_dirs(&path, depth - 1, out);
        }
    }
}

fn time(ns: f64) -> String {
    if ns >= 1e9 {
        format!("{:.3} s", ns / 1e9)
    } else if ns >= 1e6 {
        format!("{:.3} ms", ns / 1e6)
    } else if ns >= 1e3 {
        format!("{:.3} µs", ns / 1e3)
    } else {
        format!("{ns:.1} ns")
    }
}

fn rate(kind: &str, per_iter: f64, ns: f64) -> String {
    let per_s = per_iter / (ns / 1e9);
    match kind {
        "Bytes" | "BytesDecimal" => format!("{:.1} MiB/s", per_s / (1024.0 * 1024.0)),
        _ => format!("{:.3e} elements/s", per_s),
    }
}

/// The Markdown table of the figures.
pub fn markdown(figures: &[Figure]) -> String {
    let mut out =
        String::from("| benchmark | mean | 95 % interval | throughput |\n|---|---:|---|---:|\n");
    for f in figures {
        let _ = writeln!(
            out,
            "| {} | {} | {} – {} | {} |",
            f.id,
            time(f.mean_ns),
            time(f.lower_ns),
            time(f.upper_ns),
            f.throughput
                .as_ref()
                .map(|(k, n)| rate(k, *n, f.mean_ns))
                .unwrap_or_else(|| "-".into())
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_criterion_output() {
        let tmp = tempfile::tempdir().unwrap();
        let new = tmp.path().join("parse").join("p33").join("new");
        std::fs::create_dir_all(&new).unwrap();
        std::fs::write(
            new.join("benchmark.json"),
            r#"{"group_id":"parse","function_id":"p33","full_id":"parse/p33","throughput":{"Bytes":1048576}}"#,
        )
        .unwrap();
        std::fs::write(
            new.join("estimates.json"),
            r#"{"mean":{"point_estimate":5000000.0,"confidence_interval":{"lower_bound":4900000.0,"upper_bound":5100000.0,"confidence_level":0.95},"standard_error":1.0}}"#,
        )
        .unwrap();
        let figures = read_figures(tmp.path());
        assert_eq!(figures.len(), 1);
        let md = markdown(&figures);
        assert!(
            md.contains("| parse/p33 | 5.000 ms | 4.900 ms – 5.100 ms | 200.0 MiB/s |"),
            "{md}"
        );
    }
}
