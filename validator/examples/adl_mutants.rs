//! Mutated plans checked by this validator and by VAL side by side.
//!
//! `cargo run --release -p validator --example adl_mutants -- LIST [--val PATH] [--per-plan N]`
//!
//! LIST is a tab-separated file, one base plan a line:
//! `group/folder  domain  problem  plan  [domain for VAL]` (the last column
//! when VAL cannot read the domain as written, see
//! `benchmarks/val-timed-effects.py`). From every base plan the example
//! derives mutants deterministically: `same-time` (one step moved so that
//! its start coincides with another step's start or end, or its end with
//! another's start: the moves that make interfering snap actions share a
//! happening), `delete` (one step removed) and `swap` (the start times of two
//! steps exchanged). Each plan and mutant is validated here and by VAL
//! (`-t 0.001 -v`); the verdicts are compared and counted per folder, and
//! every disagreement is printed with its plan file (kept in the scratch
//! folder named on the first line).

use pddl::ast::{Plan, PlanStep};
use pddl::FileId;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use validator::{validate_plan, Options};

#[derive(Default)]
struct Tally {
    plans: usize,
    agree_valid: usize,
    agree_invalid: usize,
    disagree: usize,
    val_unreadable: usize,
}

struct Base {
    folder: String,
    domain: PathBuf,
    problem: PathBuf,
    plan: PathBuf,
    val_domain: PathBuf,
}

fn read_list(path: &Path) -> Vec<Base> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let cols: Vec<&str> = l.split('\t').collect();
            assert!(
                cols.len() >= 4,
                "{}: want 4 or 5 columns: {l}",
                path.display()
            );
            Base {
                folder: cols[0].to_string(),
                domain: PathBuf::from(cols[1]),
                problem: PathBuf::from(cols[2]),
                plan: PathBuf::from(cols[3]),
                val_domain: PathBuf::from(cols.get(4).copied().unwrap_or(cols[1])),
            }
        })
        .collect()
}

fn write_plan(steps: &[PlanStep]) -> String {
    let mut order: Vec<&PlanStep> = steps.iter().collect();
    order.sort_by(|a, b| a.time.unwrap_or(0.0).total_cmp(&b.time.unwrap_or(0.0)));
    let mut out = String::new();
    for s in order {
        out.push_str(&format!("{:.3}: ({}", s.time.unwrap_or(0.0), s.action));
        for a in &s.args {
            out.push(' ');
            out.push_str(a.as_str());
        }
        out.push(')');
        if let Some(d) = s.duration {
            out.push_str(&format!("  [{d:.3}]"));
        }
        out.push('\n');
    }
    out
}

/// A small deterministic generator (splitmix64), so mutants do not depend on a crate's RNG.
struct Mix(u64);

impl Mix {
    fn next(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) % n.max(1) as u64) as usize
    }
}

/// (kind, steps) of every mutant of `plan`, at most `per_plan`.
fn mutants(plan: &Plan, per_plan: usize, seed: u64) -> Vec<(&'static str, Vec<PlanStep>)> {
    let steps = &plan.steps;
    let n = steps.len();
    let mut out = Vec::new();
    if n < 2 {
        return out;
    }
    let mut mix = Mix(seed);
    let start = |k: usize| steps[k].time.unwrap_or(0.0);
    let end = |k: usize| start(k) + steps[k].duration.unwrap_or(0.0);
    let same_time = per_plan * 6 / 10;
    for _ in 0..same_time {
        let i = mix.next(n);
        let mut j = mix.next(n - 1);
        if j >= i {
            j += 1;
        }
        let t = match mix.next(3) {
            0 => start(j),
            1 => end(j),
            _ => (start(j) - steps[i].duration.unwrap_or(0.0)).max(0.0),
        };
        let mut m = steps.clone();
        m[i].time = Some(t);
        out.push(("same-time", m));
    }
    let rest = per_plan.saturating_sub(same_time);
    for k in 0..rest / 2 {
        let i = mix.next(n);
        let mut m = steps.clone();
        m.remove(i);
        out.push(("delete", m));
        let _ = k;
    }
    for _ in 0..rest - rest / 2 {
        let i = mix.next(n);
        let mut j = mix.next(n - 1);
        if j >= i {
            j += 1;
        }
        let mut m = steps.clone();
        let (a, b) = (m[i].time, m[j].time);
        m[i].time = b;
        m[j].time = a;
        out.push(("swap", m));
    }
    out
}

/// VAL's verdict: Some(true) valid, Some(false) invalid, None when VAL could not read the input.
fn val_verdict(val: &Path, domain: &Path, problem: &Path, plan: &Path) -> Option<bool> {
    let out = Command::new(val)
        .args(["-t", "0.001", "-v"])
        .arg(domain)
        .arg(problem)
        .arg(plan)
        .output()
        .expect("run VAL");
    let text = String::from_utf8_lossy(&out.stdout);
    if text.contains("Bad plan description") || text.contains("Error occurred") {
        return None;
    }
    Some(text.lines().any(|l| l.starts_with("Plan valid")))
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut list = None;
    let mut val = PathBuf::from("../shared/tools/val/Validate");
    let mut per_plan = 40usize;
    let mut k = 0;
    while k < args.len() {
        match args[k].as_str() {
            "--val" => {
                val = PathBuf::from(&args[k + 1]);
                k += 1;
            }
            "--per-plan" => {
                per_plan = args[k + 1].parse().expect("--per-plan N");
                k += 1;
            }
            other => list = Some(PathBuf::from(other)),
        }
        k += 1;
    }
    let list = list.expect("usage: adl_mutants LIST [--val PATH] [--per-plan N]");
    let scratch = std::env::temp_dir().join(format!("adl-mutants-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch folder");
    println!("scratch: {}", scratch.display());
    let mut tallies: BTreeMap<String, Tally> = BTreeMap::new();
    for (bi, base) in read_list(&list).iter().enumerate() {
        let dt = std::fs::read_to_string(&base.domain).expect("domain");
        let pt = std::fs::read_to_string(&base.problem).expect("problem");
        let lt = std::fs::read_to_string(&base.plan).expect("plan");
        let domain = pddl::parse::parse_domain(&dt, FileId(0)).expect("domain parses");
        let problem = pddl::parse::parse_problem(&pt, FileId(1)).expect("problem parses");
        let Some(plan) = pddl::parse::parse_plans(&lt, FileId(2))
            .ok()
            .and_then(|p| p.into_iter().last())
        else {
            continue;
        };
        let seed = bi as u64 * 7919 + plan.steps.len() as u64;
        let mut all = vec![("base", plan.steps.clone())];
        all.extend(mutants(&plan, per_plan, seed));
        let tally = tallies.entry(base.folder.clone()).or_default();
        for (mi, (kind, steps)) in all.into_iter().enumerate() {
            let text = write_plan(&steps);
            let file = scratch.join(format!("{bi}-{mi}-{kind}.plan"));
            std::fs::write(&file, &text).expect("write mutant");
            let parsed = pddl::parse::parse_plans(&text, FileId(2)).expect("mutant parses");
            let ours = validate_plan(&domain, &problem, &parsed[0], &Options::default())
                .map(|r| r.is_valid());
            let theirs = val_verdict(&val, &base.val_domain, &base.problem, &file);
            tally.plans += 1;
            match (ours, theirs) {
                (_, None) => tally.val_unreadable += 1,
                (Ok(a), Some(b)) if a == b => {
                    if a {
                        tally.agree_valid += 1
                    } else {
                        tally.agree_invalid += 1
                    }
                }
                (ours, Some(b)) => {
                    tally.disagree += 1;
                    println!(
                        "DISAGREE {} {kind}: ours {:?}, VAL {} ({})",
                        base.folder,
                        ours,
                        if b { "valid" } else { "invalid" },
                        file.display()
                    );
                }
            }
        }
    }
    println!("folder\tplans\tagree-valid\tagree-invalid\tdisagree\tVAL-unreadable");
    for (folder, t) in &tallies {
        println!(
            "{folder}\t{}\t{}\t{}\t{}\t{}",
            t.plans, t.agree_valid, t.agree_invalid, t.disagree, t.val_unreadable
        );
    }
}
