//! The grounder: PDDL domain and problem to a ground temporal [`Task`].
//!
//! Phases, each timed in [`GroundStats`]:
//! 1. `normalise`: objects and types to domains; conditions to negation
//!    normal form with variables as slots; effects flattened into
//!    (forall variables, condition, literals) groups; unsupported features
//!    refused by name; predicates and functions no effect and no timed
//!    literal/fluent touches marked static.
//! 2. `reach`: relaxed reachability over lifted rules by a semi-naive
//!    join-based fixpoint (Fast Downward's translator is the model); yields
//!    the candidate actions and derived-clause instances.
//! 3. `instantiate`: candidates to ground actions with static predicates,
//!    equality and static functions folded (durations become numbers);
//!    statically false ones are dropped. Quantifiers are expanded over typed
//!    objects; disjunctions that remain are kept as `Condition::complex`
//!    formulas (not split into several actions: a split would duplicate the
//!    action under one name in the plan). Conditional effects stay with their
//!    snap part.
//! 4. `refine`: exact delete-relaxed reachability over the ground actions,
//!    axioms and timed literals; goals unreachable here make the task
//!    [`GroundError::Unsolvable`].
//! 5. `finish`: dead actions and effects dropped, conditions simplified,
//!    facts and variables renumbered in sorted order.

mod axioms;
mod cond;
mod constraints;
pub mod dump;
mod error;
mod finish;
mod instantiate;
mod keyset;
mod lifted;
mod linear;
mod metric_init;
mod normalise;
mod preferences;
mod reach;
mod reached;
mod refine;
mod rules;
mod types;

pub use error::GroundError;
pub use linear::{holds, EPS};

use crate::task::Task;
use serde::Serialize;
use std::time::{Duration, Instant};

/// Limits of one grounding run.
#[derive(Clone, Debug, Default)]
pub struct GroundOptions {
    /// Stop with [`GroundError::TimeLimit`] once this instant has passed.
    pub deadline: Option<Instant>,
    /// Stop with [`GroundError::TooLarge`] when the reachability fixpoint
    /// finds more than this many atoms and actions, or instantiation more than
    /// this many ground actions.
    pub max_ground_actions: Option<usize>,
    /// Stop with [`GroundError::MemoryLimit`], before instantiation, when the
    /// reachable actions would take more than this many bytes (estimated at
    /// [`BYTES_PER_ACTION`] each), instead of failing an allocation later.
    pub max_bytes: Option<usize>,
    /// Stop with [`GroundError::Interrupted`] once this token is cancelled
    /// (checked wherever the deadline is).
    pub cancel: Option<crate::cancel::CancelToken>,
}

/// Resident bytes per ground action while grounding (peak RSS over actions),
/// measured on the largest corpus tasks with the compact action layout of
/// `task.rs` (2026-12-18, `CompactList` fact lists and shared duration
/// bounds: 316-326 B on driverlog hand-coded p16-p20, 465-484 B on depots
/// hand-coded p06 and p20-p22, whose fact lists are longer; it was 628-710 B
/// with a `ThinVec` per list and ~1.27 KiB with a `Vec`), rounded up
/// (benchmarks/results/grounder.md).
pub const BYTES_PER_ACTION: usize = 600;

/// The memory the system can give without swapping (`MemAvailable` of
/// `/proc/meminfo`), when known: the default for [`GroundOptions::max_bytes`].
pub fn available_memory() -> Option<usize> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// A deadline (and a cancel token) checked in the loops of every phase.
#[derive(Clone, Debug, Default)]
pub struct Deadline {
    at: Option<Instant>,
    cancel: Option<crate::cancel::CancelToken>,
}

impl Deadline {
    pub fn new(at: Option<Instant>, cancel: Option<crate::cancel::CancelToken>) -> Deadline {
        Deadline { at, cancel }
    }

    /// `Err(Interrupted)` when the token was cancelled, `Err(TimeLimit)`
    /// when the deadline has passed.
    pub fn check(&self, phase: &'static str) -> Result<(), GroundError> {
        if self.cancel.as_ref().is_some_and(|c| c.is_cancelled()) {
            return Err(GroundError::Interrupted { phase });
        }
        match self.at {
            Some(d) if Instant::now() >= d => Err(GroundError::TimeLimit { phase }),
            _ => Ok(()),
        }
    }
}

/// Per-phase durations (seconds) and counts of one grounding run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GroundStats {
    pub normalise_s: f64,
    pub reach_s: f64,
    pub instantiate_s: f64,
    pub refine_s: f64,
    pub finish_s: f64,
    pub total_s: f64,
    pub objects: usize,
    pub schemas: usize,
    pub static_predicates: usize,
    pub fluent_predicates: usize,
    pub derived_predicates: usize,
    pub static_functions: usize,
    pub fluent_functions: usize,
    /// Atoms of real predicates (static ones included) the lifted fixpoint reached.
    pub lifted_atoms: usize,
    /// Action instantiations the lifted fixpoint reached: "before pruning".
    pub candidate_actions: usize,
    /// Candidates dropped before instantiation because an atom of their
    /// conditions (invariant and end included) was not lifted-reachable.
    pub dead_end_candidates: usize,
    /// Candidates left after folding statics (statically false conditions,
    /// impossible durations, undefined static values removed).
    pub actions_after_statics: usize,
    /// Actions in the task: those the ground relaxed reachability keeps.
    pub actions: usize,
    pub durative_actions: usize,
    pub conditional_effects: usize,
    pub facts: usize,
    pub numeric_vars: usize,
    pub timed_literals: usize,
    pub timed_fluents: usize,
    pub timeline_events: usize,
    pub axioms: usize,
    pub axiom_strata: usize,
    /// Ground PDDL3 trajectory constraints.
    pub constraints: usize,
}

/// The ground task and how it was obtained.
#[derive(Clone, Debug)]
pub struct Grounded {
    pub task: Task,
    pub stats: GroundStats,
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

/// Grounds `problem` over `domain`.
pub fn ground(
    domain: &pddl::ast::Domain,
    problem: &pddl::ast::Problem,
    opts: &GroundOptions,
) -> Result<Grounded, GroundError> {
    let t0 = Instant::now();
    let deadline = Deadline::new(opts.deadline, opts.cancel.clone());
    let mut stats = GroundStats::default();
    let rewritten = preferences::rewrite(domain, problem)?;
    let (domain, problem) = match &rewritten {
        Some(r) => (&r.domain, &r.problem),
        None => (domain, problem),
    };
    let mut u = types::Universe::new(domain, problem)?;
    let l = normalise::normalise(domain, problem, &mut u)?;
    let strata = axioms::strata(&l)?;
    stats.objects = u.count();
    stats.schemas = l.schemas.len();
    for p in &l.preds {
        match p.kind {
            lifted::PredKind::Static => stats.static_predicates += 1,
            lifted::PredKind::Fluent => stats.fluent_predicates += 1,
            lifted::PredKind::Derived => stats.derived_predicates += 1,
        }
    }
    stats.static_functions = l.funcs.iter().filter(|f| f.is_static).count();
    stats.fluent_functions = l.funcs.len() - stats.static_functions;
    for t in &l.timed {
        match t {
            lifted::LTimed::Assign(..) => stats.timed_fluents += 1,
            _ => stats.timed_literals += 1,
        }
    }
    let t1 = Instant::now();
    stats.normalise_s = secs(t1 - t0);
    deadline.check("normalisation")?;

    let reached = reach::reach(&l, &u, &deadline, opts.max_ground_actions)?;
    stats.lifted_atoms = reached.atoms;
    stats.candidate_actions = reached.n_actions();
    if let Some(cap) = opts.max_bytes {
        let need = reached.n_actions().saturating_mul(BYTES_PER_ACTION);
        if need > cap {
            return Err(GroundError::MemoryLimit {
                actions: reached.n_actions(),
                need_mib: need >> 20,
                limit_mib: cap >> 20,
            });
        }
    }
    let t2 = Instant::now();
    stats.reach_s = secs(t2 - t1);

    let mut inst = instantiate::Inst::new(&l, &u, &reached).with_deadline(deadline.clone());
    // Reserved up front for every candidate: growing by doubling would
    // reserve up to twice that (address space, which `ulimit -v` counts)
    // and copy. Pages of candidates that instantiation drops are never
    // touched, so they cost no resident memory; the estimate above
    // (`BYTES_PER_ACTION`, over the inline size) has admitted the whole.
    let mut actions = Vec::with_capacity(reached.n_actions());
    let mut args = Vec::new();
    let mut mentions = Vec::new();
    for i in 0..reached.n_actions() {
        if let Err(e) = inst.tick(i, &deadline) {
            // Freed off this thread: the limit is reported at once.
            crate::dispose::in_background(actions);
            return Err(e);
        }
        let si = reached.action(i, &mut args);
        if let Some(a) = inst.action(si, &args, &reached)? {
            if let Some(m) = inst.last_mentions.take() {
                mentions.push((actions.len(), m));
            }
            actions.push(a);
            if let Some(cap) = opts.max_ground_actions {
                if actions.len() > cap {
                    return Err(GroundError::TooLarge {
                        what: "actions",
                        limit: cap,
                    });
                }
            }
        }
    }
    stats.actions_after_statics = actions.len();
    stats.dead_end_candidates = inst.dead_ends;
    let mut axioms = Vec::new();
    for (i, (ci, vals)) in reached.clauses().enumerate() {
        inst.tick(i, &deadline)?;
        if let Some(ax) = inst.axiom(ci, vals)? {
            let pred = l.derived.get(ci).map_or(0, |c| c.pred as usize);
            axioms.push((pred, ax));
        }
    }
    // The lifted fixpoint's keys are not read again: freed before the
    // ground reachability builds its triggers over the actions.
    drop(reached);
    let goal = match inst.goal()? {
        Some(g) => g,
        None => {
            let goal = match inst.static_false_goal() {
                Some(atom) => format!("{atom} (no action or timed literal changes it, and it does not hold initially)"),
                None => "(the goal is false whatever the actions do)".into(),
            };
            return Err(GroundError::Unsolvable { goal });
        }
    };
    let ground_constraints = constraints::ground(&l, &mut inst)?;
    let constraints = ground_constraints.hard;
    let preferences: Vec<crate::task::Preference> = ground_constraints
        .soft
        .into_iter()
        .map(|(name, constraint)| crate::task::Preference {
            name: name.as_str().to_string(),
            weight: rewritten
                .as_ref()
                .and_then(|r| r.weights.get(&name).copied())
                .unwrap_or(0.0),
            constraint,
        })
        .collect();
    let init = inst.init_facts();
    let timeline = inst.timeline();
    let metric = inst.metric()?;
    let t3 = Instant::now();
    stats.instantiate_s = secs(t3 - t2);

    let ax_only: Vec<crate::task::Axiom> = axioms.iter().map(|(_, a)| a.clone()).collect();
    let name = |f: crate::task::FactId| {
        inst.facts
            .keys
            .get(f.index())
            .map(|k| {
                let head = l
                    .preds
                    .get(k[0] as usize)
                    .map_or("?", |p| p.name.orig.as_str());
                finish::render(head, &k[1..], &u)
            })
            .unwrap_or_else(|| "?".into())
    };
    let refined = match refine::refine(
        inst.facts.len(),
        &init,
        &timeline,
        &actions,
        &ax_only,
        &goal,
        &deadline,
        &name,
    ) {
        Ok(r) => r,
        Err(e) => {
            crate::dispose::in_background(actions);
            return Err(e);
        }
    };
    let t4 = Instant::now();
    stats.refine_s = secs(t4 - t3);

    let prov = finish::Provisional {
        actions,
        mentions,
        axioms,
        init,
        timeline,
        goal,
        constraints,
        preferences,
        metric,
    };
    let task = finish::finish(
        prov,
        &refined,
        &inst,
        &strata,
        domain.name.orig.as_str().to_string(),
        problem.name.orig.as_str().to_string(),
        &deadline,
    )?;
    let t5 = Instant::now();
    stats.finish_s = secs(t5 - t4);
    stats.total_s = secs(t5 - t0);
    stats.actions = task.actions.len();
    stats.durative_actions = task.actions.iter().filter(|a| a.durative).count();
    stats.conditional_effects = task
        .actions
        .iter()
        .map(|a| a.start_eff.conditional.len() + a.end_eff.conditional.len())
        .sum();
    stats.facts = task.facts.len();
    stats.numeric_vars = task.vars.len();
    stats.timeline_events = task.timeline.len();
    stats.axioms = task.axiom_strata.iter().map(Vec::len).sum();
    stats.axiom_strata = task.axiom_strata.len();
    stats.constraints = task.constraints.len();
    Ok(Grounded { task, stats })
}
