//! The whole planning pipeline behind one call: load (or take) the domain
//! and problem, ground, compile PDDL3 hard constraints, run the anytime
//! search, and return one [`Outcome`]. `tplan plan`, `tplan bench` and the
//! mission simulator all go through [`run`]; none of them wires the phases
//! itself.
//!
//! Limits: [`Options::time_limit`] counts from the call and covers every
//! phase; the [`CancelToken`] is checked wherever the deadline is (grounding
//! loops and the search), so a signal handler that raises it ends the run at
//! the next check with the best plan found so far.
//!
//! The outcome carries an [`ExitKind`]; the binary maps it to its exit code
//! (`src/exit.rs`), so the mapping from results to codes is made here, once.

use crate::cancel::CancelToken;
use crate::ground::{self, GroundError, GroundOptions, GroundStats};
use crate::search::{
    self, AnytimeResult, CriterionKind, Found, LimitHit, Limits, SearchOptions, SearchStats, Stop,
};
use crate::task::Task;
use pddl::ast::{Domain, Problem};
use pddl::{Diagnostics, SourceMap};
use serde::Serialize;
use std::path::Path;
use std::time::{Duration, Instant};

/// What to plan.
#[derive(Clone, Copy, Debug)]
pub enum Input<'a> {
    /// PDDL files, read, parsed and checked.
    Files { domain: &'a Path, problem: &'a Path },
    /// PDDL text in memory, `(name, text)` each; the names appear in diagnostics.
    Texts {
        domain: (&'a str, &'a str),
        problem: (&'a str, &'a str),
    },
    /// Parsed trees (e.g. a generated mission); checked before grounding.
    Ast {
        domain: &'a Domain,
        problem: &'a Problem,
    },
}

/// How to plan.
#[derive(Clone, Debug)]
pub struct Options {
    /// Wall-clock budget from the call, every phase included (`None`: none).
    pub time_limit: Option<Duration>,
    /// Approximate budget for the states the search stores, in bytes.
    pub memory_bytes: Option<usize>,
    /// Refuse, before building them, ground actions that would take more
    /// than this many bytes (default: the memory available).
    pub ground_bytes: Option<usize>,
    /// Stop at the first plan instead of improving it.
    pub first_only: bool,
    /// Raised from elsewhere to stop at the next check.
    pub cancel: Option<CancelToken>,
    /// Search configuration; its `limits` are set by [`run`] from the fields above.
    pub search: SearchOptions,
    /// The process exits right after the run (the `tplan` binary): the
    /// task, the search tables and the stored states are not freed (see
    /// [`SearchOptions::exit_after`]). Otherwise the task and the input are
    /// freed on a background thread ([`crate::dispose`]), so that a run
    /// stopped by its limit returns at once either way.
    pub exit_after: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            time_limit: None,
            memory_bytes: None,
            ground_bytes: ground::available_memory(),
            first_only: false,
            cancel: None,
            search: SearchOptions::default(),
            exit_after: false,
        }
    }
}

/// What a caller's exit status should say (numbers: the binary's `src/exit.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExitKind {
    /// At least one plan (also when a limit then stopped the improvement).
    Success,
    /// The input cannot be read, parsed or checked, or is invalid PDDL.
    InputError,
    /// The input uses a feature the planner does not support.
    Unsupported,
    /// Proved unsolvable.
    Unsolvable,
    /// No plan within the time or memory limit, or before an interruption
    /// (or the space was exhausted without a proof).
    NoPlanWithinLimits,
}

/// How the run ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Status {
    /// At least one plan; `stop` says why the improvement ended.
    Solved { stop: Option<Stop> },
    /// Proved unsolvable (by grounding, constraint compilation or search).
    Unsolvable { reason: String },
    /// The search space was exhausted, but duplicate pruning that ignores
    /// temporal constraints may have hidden a plan: not a proof.
    Exhausted,
    /// A limit (or the cancel token) stopped the run before any plan;
    /// `detail` says which and where (empty when the search stopped).
    Limit {
        limit: LimitHit,
        phase: Phase,
        detail: String,
    },
    /// The input failed to load; the diagnostics are in [`Outcome::diagnostics`].
    InputError,
    /// Invalid PDDL found while grounding (undeclared name, unstratifiable axioms...).
    Invalid { message: String },
    /// A feature the planner does not support, named.
    Unsupported { feature: String },
}

/// The phase a limit stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    Ground,
    Search,
}

/// Seconds spent per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timings {
    pub parse_s: f64,
    pub ground_s: f64,
    pub compile_s: f64,
    pub search_s: f64,
    pub total_s: f64,
}

/// Everything one run produced.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub status: Status,
    /// Every plan found, each strictly better than the one before.
    pub plans: Vec<Found>,
    /// What "better" meant (`None` when the search did not start).
    pub criterion: Option<CriterionKind>,
    pub stats: SearchStats,
    /// Improvement rounds after the first plan.
    pub rounds: u32,
    pub ground: Option<GroundStats>,
    pub timings: Timings,
    /// Errors (input errors) and warnings of loading, with their sources
    /// for rendering (`pddl::render::render`); empty for [`Input::Ast`].
    pub diagnostics: Diagnostics,
    pub sources: SourceMap,
    /// `file:line:col` of a grounding error, when its source is known.
    pub location: Option<String>,
}

impl Outcome {
    /// The best (last) plan.
    pub fn best(&self) -> Option<&Found> {
        self.plans.last()
    }

    pub fn exit_kind(&self) -> ExitKind {
        Outcome::status_exit_kind(&self.status)
    }

    /// What a status means for a caller's exit code.
    pub fn status_exit_kind(status: &Status) -> ExitKind {
        match status {
            Status::Solved { .. } => ExitKind::Success,
            Status::Unsolvable { .. } => ExitKind::Unsolvable,
            Status::Exhausted | Status::Limit { .. } => ExitKind::NoPlanWithinLimits,
            Status::InputError | Status::Invalid { .. } => ExitKind::InputError,
            Status::Unsupported { .. } => ExitKind::Unsupported,
        }
    }

    fn empty(status: Status, t0: Instant) -> Outcome {
        Outcome {
            status,
            plans: Vec::new(),
            criterion: None,
            stats: SearchStats::default(),
            rounds: 0,
            ground: None,
            timings: Timings {
                total_s: t0.elapsed().as_secs_f64(),
                ..Timings::default()
            },
            diagnostics: Diagnostics::default(),
            sources: SourceMap::new(),
            location: None,
        }
    }
}

/// One plan as the search reports it: its number (1 = first) and what it improves.
pub struct PlanEvent<'a> {
    pub number: usize,
    pub found: &'a Found,
    pub criterion: CriterionKind,
}

/// Runs the pipeline; `on_plan` sees every plan as it is found (each
/// strictly better than the one before), before [`run`] returns.
pub fn run(input: Input<'_>, opts: &Options, on_plan: &mut dyn FnMut(&PlanEvent)) -> Outcome {
    let t0 = Instant::now();
    let deadline = opts
        .time_limit
        .map(|d| t0 + d.min(Duration::from_secs(1 << 32)));
    let loaded = match input {
        Input::Files { domain, problem } => pddl::load::load(domain, Some(problem), &[]).map(Some),
        Input::Texts { domain, problem } => pddl::load::load_texts(domain, problem).map(Some),
        Input::Ast { domain, problem } => {
            let mut found = pddl::check::check_domain(domain);
            found.extend(pddl::check::check_problem(domain, problem));
            if found.has_errors() {
                let mut out = Outcome::empty(Status::InputError, t0);
                out.diagnostics = found;
                return out;
            }
            Ok(None)
        }
    };
    let (sources, warnings, owned) = match loaded {
        Ok(Some(l)) => match l.problem {
            Some(p) => (l.sources, l.warnings, Some((l.domain, p))),
            // A problem was asked for, so `load` returns it or an error;
            // never report a failure without saying why all the same.
            None => {
                let mut out = Outcome::empty(Status::InputError, t0);
                out.diagnostics.push(pddl::Diagnostic::error(
                    pddl::check::codes::READ_FAILED,
                    "the problem did not load",
                ));
                return out;
            }
        },
        Ok(None) => (SourceMap::new(), Diagnostics::default(), None),
        Err(e) => {
            let mut out = Outcome::empty(Status::InputError, t0);
            out.diagnostics = e.diagnostics;
            out.sources = e.sources;
            return out;
        }
    };
    let (domain, problem) = match (&owned, input) {
        (Some((d, p)), _) => (d, p),
        (None, Input::Ast { domain, problem }) => (domain, problem),
        (None, _) => unreachable!("files and texts are always loaded into `owned`"),
    };
    let parse_s = t0.elapsed().as_secs_f64();
    let mut out = plan_loaded(domain, problem, opts, deadline, t0, &sources, on_plan);
    out.timings.parse_s = parse_s;
    out.timings.total_s = t0.elapsed().as_secs_f64();
    out.diagnostics = warnings;
    out.sources = sources;
    release(owned, opts.exit_after);
    out
}

/// Grounds, compiles and searches a loaded domain and problem.
fn plan_loaded(
    domain: &Domain,
    problem: &Problem,
    opts: &Options,
    deadline: Option<Instant>,
    t0: Instant,
    sources: &SourceMap,
    on_plan: &mut dyn FnMut(&PlanEvent),
) -> Outcome {
    let t1 = Instant::now();
    let ground_opts = GroundOptions {
        deadline,
        max_bytes: opts.ground_bytes,
        cancel: opts.cancel.clone(),
        ..GroundOptions::default()
    };
    let grounded = match ground::ground(domain, problem, &ground_opts) {
        Ok(g) => g,
        Err(e) => {
            let mut out = Outcome::empty(ground_status(&e), t0);
            out.location = e.span().and_then(|s| pddl::render::location(s, sources));
            out.timings.ground_s = t1.elapsed().as_secs_f64();
            return out;
        }
    };
    let ground_s = t1.elapsed().as_secs_f64();
    let ground::Grounded {
        task: ground_task,
        stats: ground_stats,
    } = grounded;
    let limits = Limits {
        deadline,
        memory_bytes: opts.memory_bytes,
        cancel: opts.cancel.clone(),
    };

    let t2 = Instant::now();
    let compiled = if ground_task.constraints.is_empty() && ground_task.preferences.is_empty() {
        None
    } else {
        let watch = search::Watch::new(&limits);
        match crate::constraints::compile_watched(&ground_task, &watch) {
            Ok(t) => Some(t),
            Err(e) => {
                use crate::constraints::CompileError;
                let status = match e {
                    CompileError::Unsupported(_) => Status::Unsupported {
                        feature: e.to_string(),
                    },
                    CompileError::Unsatisfiable(_) => Status::Unsolvable {
                        reason: e.to_string(),
                    },
                    CompileError::Limit(hit) => Status::Limit {
                        limit: hit,
                        phase: Phase::Ground,
                        detail: e.to_string(),
                    },
                };
                let mut out = Outcome::empty(status, t0);
                out.ground = Some(ground_stats);
                out.timings.ground_s = ground_s;
                out.timings.compile_s = t2.elapsed().as_secs_f64();
                release(ground_task, opts.exit_after);
                return out;
            }
        }
    };
    let task: &Task = compiled.as_ref().unwrap_or(&ground_task);
    let compile_s = t2.elapsed().as_secs_f64();

    // The checks that precede the search walk every formula of the task:
    // not when the limit has passed already.
    if let Some(hit) = limits.interrupted() {
        let mut out = Outcome::empty(
            Status::Limit {
                limit: hit,
                phase: Phase::Search,
                detail: String::new(),
            },
            t0,
        );
        out.ground = Some(ground_stats);
        out.timings.ground_s = ground_s;
        out.timings.compile_s = compile_s;
        release((ground_task, compiled), opts.exit_after);
        return out;
    }
    let mut search_opts = opts.search.clone();
    search_opts.limits = limits;
    search_opts.exit_after = opts.exit_after;
    let criterion = search::criterion::Criterion::new(task).kind();
    let mut number = 0usize;
    let result = search::solve_anytime(task, &search_opts, opts.first_only, &mut |found| {
        number += 1;
        on_plan(&PlanEvent {
            number,
            found,
            criterion,
        })
    });
    let mut out = match result {
        Ok(r) => from_search(r, t0),
        Err(e) => Outcome::empty(
            Status::Unsupported {
                feature: e.to_string(),
            },
            t0,
        ),
    };
    out.ground = Some(ground_stats);
    out.timings.ground_s = ground_s;
    out.timings.compile_s = compile_s;
    // A task of a million actions takes a second or more to free: not on
    // the caller's time (the limit may have passed already).
    release((ground_task, compiled), opts.exit_after);
    out
}

/// Frees a large value off this thread, or not at all when the process
/// exits next (see [`Options::exit_after`]).
fn release<T: Send + 'static>(value: T, exit_after: bool) {
    if exit_after {
        std::mem::forget(value);
    } else {
        crate::dispose::in_background(value);
    }
}

fn from_search(r: AnytimeResult, t0: Instant) -> Outcome {
    let status = match &r.first {
        search::Outcome::Solved(_) => Status::Solved { stop: r.stop },
        search::Outcome::Unsolvable(reason) => Status::Unsolvable {
            reason: reason.clone(),
        },
        search::Outcome::Exhausted => Status::Exhausted,
        search::Outcome::Limit(hit) => Status::Limit {
            limit: *hit,
            phase: Phase::Search,
            detail: String::new(),
        },
    };
    let mut out = Outcome::empty(status, t0);
    out.timings.search_s = r.elapsed.as_secs_f64();
    out.criterion = Some(r.criterion);
    out.stats = r.stats;
    out.rounds = r.rounds;
    out.plans = r.plans;
    out
}

/// The status of a grounding failure: the one place that decides what each
/// [`GroundError`] means for a caller (and so for the exit code).
pub fn ground_status(e: &GroundError) -> Status {
    match e {
        GroundError::Unsolvable { .. } => Status::Unsolvable {
            reason: e.to_string(),
        },
        GroundError::TimeLimit { .. } => Status::Limit {
            limit: LimitHit::Time,
            phase: Phase::Ground,
            detail: e.to_string(),
        },
        GroundError::TooLarge { .. } | GroundError::MemoryLimit { .. } => Status::Limit {
            limit: LimitHit::Memory,
            phase: Phase::Ground,
            detail: e.to_string(),
        },
        GroundError::Interrupted { .. } => Status::Limit {
            limit: LimitHit::Interrupted,
            phase: Phase::Ground,
            detail: e.to_string(),
        },
        GroundError::Unsupported { .. } | GroundError::NonLinear { .. } => Status::Unsupported {
            feature: e.to_string(),
        },
        // PDDL 2.2 requires stratifiable derived predicates: a domain that is
        // not is invalid input, not a missing feature.
        GroundError::Unstratifiable { .. }
        | GroundError::Undefined { .. }
        | GroundError::Invalid { .. } => Status::Invalid {
            message: e.to_string(),
        },
    }
}

mod report;
pub use report::{stop_line, summary};

#[cfg(test)]
mod tests;
