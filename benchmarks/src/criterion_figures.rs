//! Criterion's figures from `target/criterion/**/new/{benchmark,estimates}.json`, for
//! the generated part of `benchmarks/RESULTS.md`, filed under the parts of the
//! toolchain that issue 16 (item 6) asks a bench for ([`PARTS`]).
//!
//! `benchmarks/criterion.sh` records its run in `criterion/tplan-criterion-run.txt`
//! ([`RunStamp`]); only the figures written after that run started are reported, so
//! stale figures of benches renamed or removed since never reach RESULTS.md.

use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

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

/// A part of the toolchain that gets a bench, and how its bench ids are recognised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Part {
    pub name: &'static str,
    /// Bench ids that start with one of these.
    pub prefixes: &'static [&'static str],
    /// Bench ids that end with one of these.
    pub suffixes: &'static [&'static str],
    /// Where the bench lives (or should), shown when none was measured.
    pub home: &'static str,
}

/// The parts of issue 16, item 6, in report order, then the checker and mission
/// generation. A bench is filed under the first part its id matches; an id matching
/// none is listed under "other". A new bench whose id matches a part (e.g. a group
/// named `lp` in any `[[bench]]` with `harness = false`) is filed without any change here.
pub const PARTS: &[Part] = &[
    Part {
        name: "parse",
        prefixes: &["parse/", "parse-cpu/"],
        suffixes: &[],
        home: "parser/benches/parse.rs",
    },
    Part {
        name: "ground",
        prefixes: &["ground/"],
        suffixes: &[],
        home: "planner/benches/ground.rs",
    },
    Part {
        name: "heuristic evaluation",
        prefixes: &[],
        suffixes: &["/heuristic", "/heuristic-timed"],
        home: "planner/benches/search.rs",
    },
    Part {
        name: "state expansion",
        prefixes: &[],
        suffixes: &["/expand"],
        home: "planner/benches/search.rs",
    },
    Part {
        name: "STN propagation",
        prefixes: &["stn/"],
        suffixes: &[],
        home: "planner/benches/stn.rs",
    },
    Part {
        name: "LP solve",
        prefixes: &["lp/", "lp-"],
        suffixes: &[],
        home: "planner/benches/lp.rs",
    },
    Part {
        name: "validation",
        prefixes: &["validate"],
        suffixes: &[],
        home: "validator/benches/validate.rs",
    },
    Part {
        name: "MCS",
        prefixes: &["scotland/mcs", "mcs"],
        suffixes: &[],
        home: "generators/benches/mcs.rs",
    },
    Part {
        name: "check",
        prefixes: &["check/", "render-"],
        suffixes: &[],
        home: "parser/benches/check.rs",
    },
    Part {
        name: "mission generation",
        prefixes: &["scotland/"],
        suffixes: &[],
        home: "generators/benches/mcs.rs",
    },
];

/// The part a bench id belongs to (`None`: other).
pub fn part_of(id: &str) -> Option<&'static Part> {
    PARTS.iter().find(|p| {
        p.prefixes.iter().any(|x| id.starts_with(x)) || p.suffixes.iter().any(|x| id.ends_with(x))
    })
}

/// `criterion/tplan-criterion-run.txt`: when and how `benchmarks/criterion.sh` ran.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunStamp {
    /// Seconds since the epoch at the start of the run.
    pub started: Option<u64>,
    pub date: String,
    pub command: String,
    pub criterion_args: String,
    pub load_start: String,
    /// Empty when the run did not finish.
    pub load_end: String,
    pub rustc: String,
    pub commit: String,
}

/// The name of the stamp file in criterion's output folder.
pub const STAMP: &str = "tplan-criterion-run.txt";

/// Reads `root/tplan-criterion-run.txt` (`key=value` lines), if there is one.
pub fn read_stamp(root: &Path) -> Option<RunStamp> {
    let text = std::fs::read_to_string(root.join(STAMP)).ok()?;
    let mut stamp = RunStamp::default();
    for line in text.lines() {
        let Some((key, value)) = line.split_once('=') else {
            continue;
        };
        let value = value.trim().to_string();
        match key.trim() {
            "started" => stamp.started = value.parse().ok(),
            "date" => stamp.date = value,
            "command" => stamp.command = value,
            "criterion_args" => stamp.criterion_args = value,
            "load_start" => stamp.load_start = value,
            "load_end" => stamp.load_end = value,
            "rustc" => stamp.rustc = value,
            "commit" => stamp.commit = value,
            _ => {}
        }
    }
    Some(stamp)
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

/// Every benchmark under `root` (criterion's output folder) measured at or after
/// `since` (all when `None`), sorted by id.
pub fn read_figures(root: &Path, since: Option<SystemTime>) -> Vec<Figure> {
    let mut dirs = Vec::new();
    find_new_dirs(root, 6, &mut dirs);
    let fresh = |d: &PathBuf| {
        let Some(since) = since else { return true };
        std::fs::metadata(d.join("estimates.json"))
            .and_then(|m| m.modified())
            .is_ok_and(|t| t >= since)
    };
    let mut out: Vec<Figure> = dirs
        .iter()
        .filter(|d| fresh(d))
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

/// The figures of the last `benchmarks/criterion.sh` run under `root` (all figures
/// when no run was recorded), with the run's stamp.
pub fn read_last_run(root: &Path) -> (Vec<Figure>, Option<RunStamp>) {
    let stamp = read_stamp(root);
    let since = stamp
        .as_ref()
        .and_then(|s| s.started)
        .map(|s| UNIX_EPOCH + Duration::from_secs(s));
    (read_figures(root, since), stamp)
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
        _ if per_s >= 1e6 => format!("{:.2} M elements/s", per_s / 1e6),
        _ if per_s >= 1e3 => format!("{:.1} k elements/s", per_s / 1e3),
        _ => format!("{per_s:.1} elements/s"),
    }
}

/// The Markdown table of the figures, by part (in [`PARTS`] order, then "other").
pub fn markdown(figures: &[Figure]) -> String {
    let mut out = String::from(
        "| part | benchmark | mean | 95 % interval | throughput |\n|---|---|---:|---|---:|\n",
    );
    let rank = |f: &Figure| {
        part_of(&f.id)
            .and_then(|p| PARTS.iter().position(|q| q == p))
            .unwrap_or(PARTS.len())
    };
    let mut sorted: Vec<&Figure> = figures.iter().collect();
    sorted.sort_by(|a, b| (rank(a), &a.id).cmp(&(rank(b), &b.id)));
    for f in sorted {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} – {} | {} |",
            part_of(&f.id).map_or("other", |p| p.name),
            f.id.replace('|', "\\|"),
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

/// The parts of [`PARTS`] no figure measures.
pub fn missing_parts(figures: &[Figure]) -> Vec<&'static Part> {
    PARTS
        .iter()
        .filter(|p| !figures.iter().any(|f| part_of(&f.id) == Some(*p)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_figure(root: &Path, group: &str, function: &str, mean_ns: f64, bytes: Option<u64>) {
        let new = root.join(group).join(function).join("new");
        std::fs::create_dir_all(&new).unwrap();
        let throughput = bytes
            .map(|b| format!(r#","throughput":{{"Bytes":{b}}}"#))
            .unwrap_or_default();
        std::fs::write(
            new.join("benchmark.json"),
            format!(
                r#"{{"group_id":"{group}","function_id":"{function}","full_id":"{group}/{function}"{throughput}}}"#
            ),
        )
        .unwrap();
        std::fs::write(
            new.join("estimates.json"),
            format!(
                r#"{{"mean":{{"point_estimate":{mean_ns},"confidence_interval":{{"lower_bound":{},"upper_bound":{},"confidence_level":0.95}},"standard_error":1.0}}}}"#,
                mean_ns * 0.98,
                mean_ns * 1.02
            ),
        )
        .unwrap();
    }

    #[test]
    fn reads_criterion_output() {
        let tmp = tempfile::tempdir().unwrap();
        write_figure(tmp.path(), "parse", "p33", 5_000_000.0, Some(1_048_576));
        let figures = read_figures(tmp.path(), None);
        assert_eq!(figures.len(), 1);
        let md = markdown(&figures);
        assert!(
            md.contains("| parse | parse/p33 | 5.000 ms | 4.900 ms – 5.100 ms | 200.0 MiB/s |"),
            "{md}"
        );
    }

    #[test]
    fn figures_are_filed_by_part_and_missing_parts_named() {
        let tmp = tempfile::tempdir().unwrap();
        write_figure(tmp.path(), "sokoban-p01", "heuristic", 22_000.0, None);
        write_figure(tmp.path(), "sokoban-p01", "expand", 6_000.0, None);
        write_figure(tmp.path(), "stn", "raise-chain", 1_000.0, None);
        write_figure(tmp.path(), "zzz", "unknown", 10.0, None);
        let figures = read_figures(tmp.path(), None);
        let md = markdown(&figures);
        let rows: Vec<&str> = md.lines().skip(2).collect();
        assert!(rows[0].starts_with("| heuristic evaluation | sokoban-p01/heuristic |"));
        assert!(rows[1].starts_with("| state expansion | sokoban-p01/expand |"));
        assert!(rows[2].starts_with("| STN propagation | stn/raise-chain |"));
        assert!(rows[3].starts_with("| other | zzz/unknown |"));
        let missing: Vec<&str> = missing_parts(&figures).iter().map(|p| p.name).collect();
        assert_eq!(
            missing,
            [
                "parse",
                "ground",
                "LP solve",
                "validation",
                "MCS",
                "check",
                "mission generation"
            ],
            "{missing:?}"
        );
        assert_eq!(part_of("lp/simplex-100").map(|p| p.name), Some("LP solve"));
        assert_eq!(
            part_of("validate-chain/1000").map(|p| p.name),
            Some("validation")
        );
        assert_eq!(
            part_of("scotland/mcs_10000_particles_17_checkpoints").map(|p| p.name),
            Some("MCS")
        );
        assert_eq!(
            part_of("scotland/road_graph_build").map(|p| p.name),
            Some("mission generation")
        );
        assert_eq!(
            part_of("uav-mission/heuristic-timed").map(|p| p.name),
            Some("heuristic evaluation")
        );
        assert_eq!(part_of("check/umts-tw-p50").map(|p| p.name), Some("check"));
    }

    #[test]
    fn only_the_last_run_is_reported() {
        let tmp = tempfile::tempdir().unwrap();
        write_figure(tmp.path(), "old", "gone", 10.0, None);
        let later = SystemTime::now() + Duration::from_secs(3600);
        let secs = later.duration_since(UNIX_EPOCH).unwrap().as_secs();
        std::fs::write(
            tmp.path().join(STAMP),
            format!("started={secs}\ndate=2026-12-17 16:00 UTC\nload_start=1.00 2.00 3.00\nload_end=4.00 5.00 6.00\n"),
        )
        .unwrap();
        let (figures, stamp) = read_last_run(tmp.path());
        assert!(figures.is_empty(), "{figures:?}");
        let stamp = stamp.unwrap();
        assert_eq!(stamp.load_end, "4.00 5.00 6.00");
        assert_eq!(stamp.date, "2026-12-17 16:00 UTC");
        assert_eq!(read_figures(tmp.path(), None).len(), 1);
    }
}
