//! The grounder on arbitrary small tasks: bytes → UTF-8 → split at the first
//! NUL byte into a domain and a problem, loaded and checked as the planner
//! does, then grounded with a cap of 20,000 ground actions and a 2 s
//! deadline. Refusals, limits and errors are fine; a panic is a finding. A
//! grounded task must be internally consistent: every fact and variable id
//! an action names exists.
#![no_main]
use libfuzzer_sys::fuzz_target;
use planner::ground::{ground, GroundOptions};
use std::time::{Duration, Instant};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Some((domain, problem)) = text.split_once('\0') else {
        return;
    };
    let Ok(loaded) = pddl::load::load_texts(("domain.pddl", domain), ("problem.pddl", problem))
    else {
        return;
    };
    let Some(problem) = loaded.problem.as_ref() else {
        return;
    };
    let opts = GroundOptions {
        deadline: Some(Instant::now() + Duration::from_secs(2)),
        max_ground_actions: Some(20_000),
        max_bytes: Some(256 << 20),
        ..GroundOptions::default()
    };
    let Ok(grounded) = ground(&loaded.domain, problem, &opts) else {
        return;
    };
    let task = &grounded.task;
    let facts = task.facts.len();
    for a in &task.actions {
        for c in [&a.start_cond, &a.inv, &a.end_cond] {
            for f in c.pos.iter().chain(&c.neg) {
                assert!(f.index() < facts, "action {} reads fact {} of {facts}", a.display_name(), f.index());
            }
        }
        for e in [&a.start_eff, &a.end_eff] {
            for f in e.add.iter().chain(&e.del) {
                assert!(f.index() < facts, "action {} writes fact {} of {facts}", a.display_name(), f.index());
            }
        }
    }
    for f in &task.init {
        assert!(f.index() < facts, "init holds fact {} of {facts}", f.index());
    }
});
