//! `validator`: an independent, VAL-compatible reading of PDDL 2.1/2.2/3
//! temporal plan semantics. It grounds and evaluates formulas itself over the
//! `pddl` AST (it never uses the planner), so a bug shared with the planner
//! cannot hide an invalid plan.
//!
//! [`validate_plan`] returns a [`PlanReport`] (a plain value); the printers
//! ([`text`], [`json`], [`gantt`]) turn reports into text, JSON and SVG.
//! The semantics are written down in `docs/semantics.md`.

mod advice;
mod constraints;
mod duration;
mod effects;
pub mod error;
mod eval;
mod exec;
mod explain;
mod flow;
mod fmt;
pub mod gantt;
mod happening;
pub mod json;
mod mutex;
mod poly;
mod prefs;
mod process;
pub mod report;
mod split;
mod state;
pub mod text;
pub mod tol;
mod world;

pub use error::ValidateError;
pub use report::{
    Failure, FailureKind, MetricInfo, PlanReport, PreferenceInfo, StepInfo, TimedInfo,
    TraceHappening, Verdict,
};

use crate::eval::{Env, Eval, Extra};
use crate::exec::{Exec, Stop};
use crate::world::World;
use pddl::ast::{Domain, FluentTerm, NumExpr, NumExprKind, Optimization, Plan, Problem};

/// Validation settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// ε: events within ε/10 of a happening's first event are simultaneous
    /// (VAL's rule); duration constraints are checked within ε. Default 0.001.
    pub tolerance: f64,
    /// Record the happening-by-happening trace in [`PlanReport::trace`].
    pub verbose_trace: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            tolerance: 0.001,
            verbose_trace: false,
        }
    }
}

fn metric_info(problem: &Problem, w: &World<'_>) -> Option<MetricInfo> {
    problem.metric().map(|m| MetricInfo {
        direction: match m.direction {
            Optimization::Minimize => "minimize",
            Optimization::Maximize => "maximize",
        },
        expr: fmt::expr(w, &m.expr, &Env::default()),
    })
}

fn base_report(opts: &Options, metric: Option<MetricInfo>) -> PlanReport {
    PlanReport {
        verdict: Verdict::Invalid,
        value: None,
        metric,
        tolerance: opts.tolerance,
        makespan: 0.0,
        happenings: 0,
        steps: Vec::new(),
        timed: Vec::new(),
        failure: None,
        warnings: Vec::new(),
        preferences: Vec::new(),
        trace: Vec::new(),
    }
}

fn verdict_of(f: &Failure) -> Verdict {
    match f.kind {
        FailureKind::Undefined | FailureKind::DivisionByZero => Verdict::Error,
        _ => Verdict::Invalid,
    }
}

/// Validates one plan against a domain and problem.
///
/// `Err` only for input this validator cannot judge (an unsupported feature,
/// a malformed domain); an invalid plan is an `Ok` report with a failure.
pub fn validate_plan(
    domain: &Domain,
    problem: &Problem,
    plan: &Plan,
    opts: &Options,
) -> Result<PlanReport, ValidateError> {
    if !(opts.tolerance.is_finite() && opts.tolerance >= 0.0) {
        return Err(ValidateError::input(format!(
            "tolerance must be a non-negative number, got {}",
            opts.tolerance
        )));
    }
    let w = World::new(domain, problem)?;
    let mut report = base_report(opts, metric_info(problem, &w));
    let (timed, timed_info) = happening::timed_elements(&w)?;
    report.timed = timed_info;
    let steps = match happening::resolve_steps(&w, plan) {
        Ok(s) => s,
        Err(f) => {
            report.verdict = verdict_of(&f);
            report.failure = Some(f);
            return Ok(report);
        }
    };
    report.steps = steps.iter().map(|s| s.info.clone()).collect();
    report.makespan = report.steps.iter().map(StepInfo::end).fold(0.0, f64::max);
    report.warnings = warnings(&report.steps);
    // VAL's "last useful time": the latest event of a plan step.
    let last_plan_time = report.makespan;
    let mut ex = match Exec::new(w, opts, steps, timed) {
        Ok(e) => e,
        Err(Stop::Err(e)) => return Err(e),
        Err(Stop::Fail(f)) => {
            report.verdict = verdict_of(&f);
            report.failure = Some(*f);
            return Ok(report);
        }
    };
    report.happenings = ex.haps.len();
    ex.timed_text = report
        .timed
        .iter()
        .map(|t| format!("(at {} {})", text::num(t.time), t.text))
        .collect();
    match run(&mut ex, &mut report, last_plan_time) {
        Ok(()) => {}
        Err(Stop::Err(e)) => return Err(e),
        Err(Stop::Fail(f)) => {
            report.verdict = verdict_of(&f);
            report.failure = Some(*f);
        }
    }
    report.trace = std::mem::take(&mut ex.trace);
    Ok(report)
}

/// What the metric is valued on: the values it reads, or (when its fluents
/// could not be named before the run) a copy of the whole state.
enum Snapshot {
    Values(Vec<(world::FluentId, Option<f64>)>),
    Whole(state::State),
}

/// The ids of the fluents a metric reads (`None` when one cannot be named:
/// the metric's own evaluation reports why).
fn metric_fluents(ex: &mut Exec<'_, '_>, expr: &NumExpr) -> Option<Vec<world::FluentId>> {
    let mut terms = Vec::new();
    fluent_terms(expr, &mut terms);
    let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
    terms
        .into_iter()
        .map(|f| ev.fluent_id(f, &Env::default()).ok())
        .collect()
}

fn fluent_terms<'e>(expr: &'e NumExpr, out: &mut Vec<&'e FluentTerm>) {
    match &expr.kind {
        NumExprKind::Fluent(f) => out.push(f),
        NumExprKind::Op(_, args) => args.iter().for_each(|a| fluent_terms(a, out)),
        NumExprKind::Neg(a) => fluent_terms(a, out),
        NumExprKind::Number(_)
        | NumExprKind::Duration
        | NumExprKind::ContinuousTime
        | NumExprKind::TotalTime
        | NumExprKind::IsViolated(_) => {}
    }
}

fn warnings(steps: &[StepInfo]) -> Vec<String> {
    // Self-overlap: two instances of the same ground durative action running at once.
    let mut by_action: Vec<(&str, f64, f64, usize)> = steps
        .iter()
        .filter(|s| s.duration.is_some())
        .map(|s| (s.action.as_str(), s.time, s.end(), s.number))
        .collect();
    by_action.sort_by(|a, b| a.0.cmp(b.0).then(a.1.total_cmp(&b.1)));
    let mut out = Vec::new();
    for pair in by_action.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if a.0 == b.0 && b.1 < a.2 {
            out.push(format!(
                "steps {} and {} are overlapping instances of {} ({}..{} and {}..{}); VAL accepts this, and so does tplan",
                a.3,
                b.3,
                a.0,
                text::time(a.1),
                text::time(a.2),
                text::time(b.1),
                text::time(b.2)
            ));
        }
    }
    out
}

fn run(ex: &mut Exec<'_, '_>, report: &mut PlanReport, last_plan_time: f64) -> Result<(), Stop> {
    let mut mon = constraints::Monitor::new(ex)?;
    mon.observe(ex, 0.0)?;
    // The metric is valued in the state after the plan's last step (before
    // the timed literals that fall later); only the values it reads are kept
    // from there.
    let metric_reads = ex.w.problem.metric().map(|m| metric_fluents(ex, &m.expr));
    let mut snapshot: Option<Snapshot> = None;
    let times: Vec<f64> = ex.haps.iter().map(|h| h.time).collect();
    ex.run(&mut |ex, hi| {
        let t = times.get(hi).copied().unwrap_or(0.0);
        mon.observe(ex, t)?;
        if snapshot.is_none() && times.get(hi + 1).is_some_and(|&next| next > last_plan_time) {
            snapshot = metric_reads.as_ref().map(|reads| match reads {
                Some(ids) => {
                    Snapshot::Values(ids.iter().map(|&f| (f, ex.state.value(f))).collect())
                }
                None => Snapshot::Whole(ex.state.clone()),
            });
        }
        Ok(())
    })?;
    let end_time = times.last().copied().unwrap_or(0.0);
    // Goal, in the final state (after every timed initial literal).
    let problem = ex.w.problem;
    if let Some(goal) = &problem.goal {
        prefs::count_goal(ex, goal)?;
        let ok = {
            let mut ev = Eval::new(&mut ex.w, &ex.state, &mut ex.cache, &ex.extra);
            ev.gd(goal, &Env::default())
                .map_err(|e| exec::eval_stop(e, Some(end_time), vec![], "checking the goal"))?
        };
        if !ok {
            let cs = ex.goal_culprits(goal)?;
            let (details, advice) =
                advice::for_culprits(ex, &cs, end_time, usize::MAX - 1, FailureKind::Goal);
            return Err(Stop::Fail(Box::new(Failure {
                kind: FailureKind::Goal,
                time: Some(end_time),
                steps: vec![],
                message: format!(
                    "the goal is not satisfied at the end of the plan ({})",
                    text::time(end_time)
                ),
                details,
                advice,
            })));
        }
    }
    // Trajectory constraints.
    let results = mon.finish(ex, end_time)?;
    for (pref, ok, txt) in results {
        match pref {
            Some(name) => {
                *ex.pref_violations.entry(name).or_insert(0.0) += if ok { 0.0 } else { 1.0 };
            }
            None if !ok => {
                return Err(Stop::Fail(Box::new(Failure {
                    kind: FailureKind::Constraint,
                    time: Some(end_time),
                    steps: vec![],
                    message: format!("trajectory constraint violated: {txt}"),
                    details: vec![],
                    advice: vec![],
                })));
            }
            None => {}
        }
    }
    let mut prefs: Vec<PreferenceInfo> = ex
        .pref_violations
        .iter()
        .map(|(n, v)| PreferenceInfo {
            name: n.as_str().to_string(),
            violations: *v,
        })
        .collect();
    prefs.sort_by(|a, b| a.name.cmp(&b.name));
    report.preferences = prefs;
    // Final value.
    report.value = Some(match problem.metric() {
        Some(m) => {
            let extra = Extra {
                total_time: Some(last_plan_time),
                violations: ex.pref_violations.clone(),
                relax_strict: false,
                cmp_tol: 0.0,
            };
            let total_time = if ex.w.declares_durative {
                last_plan_time
            } else {
                report.steps.len() as f64
            };
            let extra = Extra {
                total_time: Some(total_time),
                ..extra
            };
            // The snapshot's values put in the final state for the
            // evaluation, the final ones put back after it.
            let mut swapped = Vec::new();
            if let Some(Snapshot::Values(values)) = &snapshot {
                for &(f, v) in values {
                    swapped.push((f, ex.state.value(f)));
                    ex.state.set_value(f, v);
                }
            }
            let st = match &snapshot {
                Some(Snapshot::Whole(s)) => s,
                _ => &ex.state,
            };
            ex.cache.clear();
            let mut ev = Eval::new(&mut ex.w, st, &mut ex.cache, &extra);
            let value = ev
                .num(&m.expr, &Env::default())
                .map_err(|e| exec::eval_stop(e, Some(end_time), vec![], "computing the metric"));
            for (f, v) in swapped.into_iter().rev() {
                ex.state.set_value(f, v);
            }
            value?
        }
        // No metric: VAL's default value is the length of the plan it
        // executes, which holds one step per timed initial literal or fluent
        // besides the plan's own steps (VAL's Validate adds them to the plan
        // as actions), wherever they fall in time.
        None => (report.steps.len() + ex.timed.len()) as f64,
    });
    report.verdict = Verdict::Valid;
    Ok(())
}
