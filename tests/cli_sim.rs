//! End-to-end tests of `tplan sim`: the real binary on the built-in map,
//! with the fixed policy (no planning) and first plans, so they are quick
//! and their output does not depend on the machine's speed.

mod util;
use util::{text, tplan};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("tplan-cli-sim-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn an_experiment_writes_results_summary_and_figures_and_shards_merge_to_it() {
    let whole = tmp("whole");
    let common = [
        "sim",
        "--routes",
        "2",
        "--runs",
        "2",
        "--strategies",
        "fixed",
        "--plan-first",
        "-q",
    ];
    let mut args: Vec<&str> = common.to_vec();
    let whole_s = whole.display().to_string();
    args.extend(["--out", &whole_s]);
    let out = tplan(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    for f in [
        "results.csv",
        "summary.md",
        "fig11.svg",
        "fig11.png",
        "fig12.svg",
        "fig12.png",
        "speed.md",
    ] {
        assert!(whole.join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(whole.join("results.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 1 + 4, "{csv}");
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("fixed,0,Glasgow-Paisley,0,"));

    let mut shards = Vec::new();
    for s in ["1/2", "2/2"] {
        let dir = tmp(&format!("shard{}", &s[..1]));
        let dir_s = dir.display().to_string();
        let mut a: Vec<&str> = common.to_vec();
        a.extend(["--shard", s, "--out", &dir_s]);
        let out = tplan(&a);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        shards.push(dir_s);
    }
    let merged = tmp("merged");
    let merged_s = merged.display().to_string();
    let out = tplan(&["sim", "merge", &shards[0], &shards[1], "--out", &merged_s]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let m = std::fs::read_to_string(merged.join("results.csv")).expect("merged csv");
    assert_eq!(m, csv);
    // A shard given twice is refused.
    let out = tplan(&["sim", "merge", &shards[0], &shards[0], "--out", &merged_s]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        text(&out.stderr).contains("appears twice"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn bad_arguments_are_refused_with_exit_3() {
    let d = tmp("bad").display().to_string();
    let out = tplan(&["sim", "--strategies", "greedy", "--out", &d]);
    assert_eq!(out.status.code(), Some(3));
    assert!(text(&out.stderr).contains("unknown strategy `greedy`"));
    let out = tplan(&["sim", "--shard", "3/2", "--out", &d]);
    assert_eq!(out.status.code(), Some(3));
    assert!(
        text(&out.stderr).contains("--shard"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn slurm_writes_an_array_script_with_one_shard_per_task() {
    let d = tmp("slurm");
    let ds = d.display().to_string();
    let out = tplan(&[
        "sim",
        "--runs",
        "3",
        "--plan-first",
        "--slurm",
        "5",
        "--out",
        &ds,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = std::fs::read_to_string(d.join("sim-array.sbatch")).expect("script");
    assert!(s.contains("#SBATCH --array=1-5"), "{s}");
    assert!(s.contains("--shard ${SLURM_ARRAY_TASK_ID}/5"), "{s}");
    assert!(s.contains("--runs 3") && s.contains("--plan-first"), "{s}");
    assert!(s.contains("sim merge"), "{s}");
}
