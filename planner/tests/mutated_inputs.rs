//! A bounded stand-in for the `ground` and `validate` fuzz targets (fuzz/):
//! the small test domains of domains/tests and domains/ground-tests, mutated
//! at the token level (a token dropped, duplicated, swapped with another or
//! replaced by a word seen elsewhere) with a fixed seed, then loaded, grounded
//! (capped at 20,000 actions and 2 s) and, with a plan of mutated steps,
//! validated. Errors and refusals are fine; a panic fails the test.
//! `TPLAN_MUTATIONS=N` runs N mutants per file instead of the default 12 (a
//! long campaign: `TPLAN_MUTATIONS=2000 cargo test --release -p planner
//! --test mutated_inputs`).

use planner::ground::{ground, GroundOptions};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) % n.max(1) as u64) as usize
    }
}

fn inputs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut dirs = Vec::new();
    for group in ["domains/tests", "domains/ground-tests"] {
        let Ok(entries) = std::fs::read_dir(root.join(group)) else {
            continue;
        };
        for e in entries.flatten() {
            let d = e.path();
            if d.join("domain.pddl").exists() && d.join("problem.pddl").exists() {
                dirs.push(d);
            }
        }
    }
    dirs.sort();
    dirs
}

/// Tokens: parentheses and the words between them (whitespace dropped).
fn tokens(text: &str) -> Vec<String> {
    let spaced = text
        .lines()
        .map(|l| l.split(';').next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
        .replace('(', " ( ")
        .replace(')', " ) ");
    spaced.split_whitespace().map(str::to_string).collect()
}

fn mutate(tokens: &[String], pool: &[String], rng: &mut Rng) -> String {
    let mut t = tokens.to_vec();
    for _ in 0..1 + rng.below(3) {
        if t.is_empty() {
            break;
        }
        let i = rng.below(t.len());
        match rng.below(4) {
            0 => {
                t.remove(i);
            }
            1 => {
                let x = t[i].clone();
                t.insert(i, x);
            }
            2 => {
                let j = rng.below(t.len());
                t.swap(i, j);
            }
            _ => t[i] = pool[rng.below(pool.len())].clone(),
        }
    }
    t.join(" ")
}

/// A plan of a few steps naming schemas and objects from the pool.
fn plan(pool: &[String], rng: &mut Rng) -> String {
    let words: Vec<&String> = pool
        .iter()
        .filter(|w| w.chars().next().is_some_and(char::is_alphabetic))
        .collect();
    let mut out = String::new();
    for k in 0..1 + rng.below(4) {
        let mut step = String::new();
        for _ in 0..1 + rng.below(4) {
            step.push(' ');
            step.push_str(words[rng.below(words.len())]);
        }
        out.push_str(&format!(
            "{}.0: ({}) [{}]\n",
            k,
            step.trim(),
            1 + rng.below(20)
        ));
    }
    out
}

fn run_one(domain: &str, problem: &str, plan_text: &str) {
    let Ok(loaded) = pddl::load::load_texts(("domain.pddl", domain), ("problem.pddl", problem))
    else {
        return;
    };
    let Some(p) = loaded.problem.as_ref() else {
        return;
    };
    let opts = GroundOptions {
        deadline: Some(Instant::now() + Duration::from_secs(2)),
        max_ground_actions: Some(20_000),
        max_bytes: Some(256 << 20),
        ..GroundOptions::default()
    };
    let _ = ground(&loaded.domain, p, &opts);
    if let Ok(plans) = pddl::parse::parse_plans(plan_text, pddl::FileId(2)) {
        for plan in &plans {
            if pddl::check::check_plan(&loaded.domain, p, plan).has_errors() {
                continue;
            }
            let _ =
                validator::validate_plan(&loaded.domain, p, plan, &validator::Options::default());
        }
    }
}

#[test]
fn mutated_test_domains_never_panic_the_grounder_or_the_validator() {
    let per_file: usize = std::env::var("TPLAN_MUTATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12);
    let dirs = inputs();
    assert!(!dirs.is_empty(), "no test domains found");
    let mut rng = Rng(0x5DEE_CE66_D1CE_4E5B);
    let mut runs = 0usize;
    for d in &dirs {
        let domain = std::fs::read_to_string(d.join("domain.pddl")).unwrap();
        let problem = std::fs::read_to_string(d.join("problem.pddl")).unwrap();
        let (dt, pt) = (tokens(&domain), tokens(&problem));
        let pool: Vec<String> = dt.iter().chain(&pt).cloned().collect();
        for _ in 0..per_file {
            let (dm, pm) = match rng.below(3) {
                0 => (mutate(&dt, &pool, &mut rng), problem.clone()),
                1 => (domain.clone(), mutate(&pt, &pool, &mut rng)),
                _ => (domain.clone(), problem.clone()),
            };
            let plan_text = plan(&pool, &mut rng);
            let outcome = std::panic::catch_unwind(|| run_one(&dm, &pm, &plan_text));
            assert!(
                outcome.is_ok(),
                "{}: a mutant panicked\n--- domain\n{dm}\n--- problem\n{pm}\n--- plan\n{plan_text}",
                d.display()
            );
            runs += 1;
        }
    }
    eprintln!("{runs} mutants of {} test tasks", dirs.len());
}
