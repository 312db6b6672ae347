//! End-to-end: `tplan gen` writes a mission; `tplan DOMAIN PROBLEM` solves
//! it; `tplan validate` accepts the plan with a positive reward; `--plan`
//! draws the route; the same seed gives byte-identical files.

mod util;
use std::path::{Path, PathBuf};
use util::{text, tplan};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tplan-cli-gen-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

/// Generates, plans, validates; returns the final value `validate` prints.
fn gen_plan_validate(dir: &Path, gen_args: &[&str]) -> f64 {
    let mut args = vec!["gen"];
    args.extend_from_slice(gen_args);
    let out_dir = s(dir);
    args.extend_from_slice(&["--out", &out_dir]);
    let out = tplan(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "gen failed: {}",
        text(&out.stderr)
    );
    for f in ["domain.pddl", "problem.pddl", "map.svg", "map.png"] {
        let p = dir.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{f} missing or empty"
        );
    }
    assert!(!std::fs::read_dir(dir).unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
    let (d, p, plan) = (
        dir.join("domain.pddl"),
        dir.join("problem.pddl"),
        dir.join("plan.txt"),
    );
    let check = tplan(&["check", &s(&d), &s(&p)]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "check: {}{}",
        text(&check.stdout),
        text(&check.stderr)
    );
    let solved = tplan(&[&s(&d), &s(&p), "--time-limit", "60", "-o", &s(&plan)]);
    assert_eq!(
        solved.status.code(),
        Some(0),
        "planner: {}{}",
        text(&solved.stdout),
        text(&solved.stderr)
    );
    let val = tplan(&["validate", &s(&d), &s(&p), &s(&plan)]);
    let vout = text(&val.stdout);
    assert_eq!(
        val.status.code(),
        Some(0),
        "validate: {vout}{}",
        text(&val.stderr)
    );
    assert!(vout.contains("Plan valid"), "{vout}");
    let value: f64 = vout
        .lines()
        .find_map(|l| l.strip_prefix("Final value: "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no final value in {vout}"));
    // The route can be drawn over the map.
    let mut redraw = args.clone();
    let plan_s = s(&plan);
    redraw.extend_from_slice(&["--plan", &plan_s]);
    let out = tplan(&redraw);
    assert_eq!(
        out.status.code(),
        Some(0),
        "gen --plan: {}",
        text(&out.stderr)
    );
    value
}

#[test]
fn uav_mission_is_solved_with_a_valid_rewarding_plan() {
    let dir = scratch("uav");
    let value = gen_plan_validate(&dir, &["uav", "--seed", "1"]);
    assert!(value > 0.0, "reward {value}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn quadcopter_missions_are_solved_with_valid_plans() {
    for variant in ["operate", "recharge"] {
        let dir = scratch(variant);
        let value = gen_plan_validate(
            &dir,
            &[
                "quadcopter",
                "--variant",
                variant,
                "--seed",
                "1",
                "--particles",
                "3000",
            ],
        );
        assert!(value > 0.0, "{variant}: metric {value}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn heuristic_pd_mission_is_solved() {
    let dir = scratch("heuristic");
    let value = gen_plan_validate(&dir, &["uav", "--pd", "heuristic", "--seed", "3"]);
    assert!(value > 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn same_seed_gives_byte_identical_files() {
    let (a, b) = (scratch("same-a"), scratch("same-b"));
    for d in [&a, &b] {
        let out = tplan(&[
            "gen",
            "uav",
            "--seed",
            "5",
            "--particles",
            "2000",
            "--out",
            &s(d),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    }
    for f in ["domain.pddl", "problem.pddl", "map.svg", "map.png"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn bad_arguments_are_reported() {
    let dir = scratch("bad");
    let out = tplan(&["gen", "uav", "--lkp", "95,1", "--out", &s(&dir)]);
    assert_ne!(out.status.code(), Some(0));
    assert!(
        text(&out.stderr).contains("latitude"),
        "{}",
        text(&out.stderr)
    );
    // A position far from any road of the map.
    let out = tplan(&["gen", "uav", "--lkp", "58.9,-7.5", "--out", &s(&dir)]);
    assert_ne!(out.status.code(), Some(0));
    assert!(
        text(&out.stderr).contains("no road"),
        "{}",
        text(&out.stderr)
    );
    let out = tplan(&[
        "gen",
        "uav",
        "--map",
        "/nonexistent/map.map",
        "--out",
        &s(&dir),
    ]);
    assert_ne!(out.status.code(), Some(0));
    assert!(!dir.join("problem.pddl").exists());
}
