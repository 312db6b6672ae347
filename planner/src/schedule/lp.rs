//! The LP scheduler: the temporal network's constraints plus numeric
//! [`Row`]s over the node times, solved by good_lp (microlp), snapped to the
//! 0.001 tick grid and checked exactly.
//!
//! Every STN constraint `t[to] - t[from] >= w` has an integer tick weight, so
//! rounding every time to the nearest tick keeps it (rounding is monotone and
//! commutes with integer shifts). A numeric row can move by up to
//! `0.0005 * Σ|coef|` under rounding, so the LP asks each inequality for that
//! much slack; the snapped times are then checked against every constraint
//! exactly (rows with [`super::linear::ROW_TOLERANCE`]). A schedule that
//! fails the check is never returned.

use super::linear::{Form, Row, RowOp};
use super::stn::{Stn, Ticks, TICKS_PER_UNIT};
use good_lp::{microlp, variable, Expression, ProblemVariables, SolverModel, Variable};
use good_lp::{Solution, WithTimeLimit};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// What the schedule optimises.
#[derive(Clone, Debug, PartialEq)]
pub enum Objective {
    /// The sum of all times (every node as early as the rows allow).
    Earliest,
    /// The latest time of any node, then the sum of times.
    Makespan,
    /// A plan metric: `total_time` × the latest time of any node plus
    /// `form` (over node times), minimised; ties go to earlier times.
    Minimise { form: Form, total_time: f64 },
}

/// Weight of the sum of times under [`Objective::Minimise`]: it only breaks
/// ties between schedules of (almost) the same metric.
const TIE_BREAK: f64 = 1e-7;

/// Why no schedule was returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LpFailure {
    /// The LP (with the rounding slack) has no solution.
    Infeasible,
    /// The LP had a solution, but its snapped times fail the exact check.
    SnapFailed,
    /// The solver reported an error or ran out of its time.
    Solver,
}

/// Counters over every LP solved in this process (all threads).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct LpStats {
    pub calls: u64,
    pub infeasible: u64,
    pub snap_failed: u64,
    pub nanos: u64,
    /// Sums over the calls, for averages.
    pub columns: u64,
    pub rows: u64,
    /// Schedules found without an LP ([`fits_without_lp`]).
    pub avoided: u64,
}

static CALLS: AtomicU64 = AtomicU64::new(0);
static INFEASIBLE: AtomicU64 = AtomicU64::new(0);
static SNAP_FAILED: AtomicU64 = AtomicU64::new(0);
static NANOS: AtomicU64 = AtomicU64::new(0);
static COLUMNS: AtomicU64 = AtomicU64::new(0);
static ROWS: AtomicU64 = AtomicU64::new(0);
static AVOIDED: AtomicU64 = AtomicU64::new(0);

/// The counters so far.
pub fn lp_stats() -> LpStats {
    LpStats {
        calls: CALLS.load(Ordering::Relaxed),
        infeasible: INFEASIBLE.load(Ordering::Relaxed),
        snap_failed: SNAP_FAILED.load(Ordering::Relaxed),
        nanos: NANOS.load(Ordering::Relaxed),
        columns: COLUMNS.load(Ordering::Relaxed),
        rows: ROWS.load(Ordering::Relaxed),
        avoided: AVOIDED.load(Ordering::Relaxed),
    }
}

/// A schedule meeting `stn` and `rows` found without an LP, when there is
/// an easy one: the STN's earliest times when every row holds there (then
/// they are also the LP's [`Objective::Earliest`] optimum, since every
/// feasible schedule is at least as late), else `base` (a previous
/// schedule, e.g. the parent state's) raised just enough to meet every STN
/// constraint (a few passes, no LP) when every row holds there. Exact: the
/// rows and constraints are checked on the tick grid.
///
/// With `prefer_base`, the raised `base` is tried first (it keeps what an
/// earlier schedule chose on purpose, e.g. long durations).
pub fn fits_without_lp(
    stn: &Stn,
    rows: &[&Row],
    base: Option<&[Ticks]>,
    prefer_base: bool,
) -> Option<Vec<Ticks>> {
    let raised = |base: &[Ticks]| {
        raise_to_fit(stn, base).filter(|times| rows.iter().all(|r| r.holds_at(times)))
    };
    if prefer_base {
        if let Some(times) = base.and_then(raised) {
            AVOIDED.fetch_add(1, Ordering::Relaxed);
            return Some(times);
        }
    }
    let earliest = stn.earliest_all();
    if rows.iter().all(|r| r.holds_at(earliest)) {
        AVOIDED.fetch_add(1, Ordering::Relaxed);
        return Some(earliest.to_vec());
    }
    let times = raised(base?)?;
    AVOIDED.fetch_add(1, Ordering::Relaxed);
    Some(times)
}

/// Most passes over the constraints [`raise_to_fit`] makes.
const RAISE_PASSES: usize = 8;

/// `base` (ticks per node; nodes past its end start at their earliest
/// time) raised until every STN constraint holds; `None` when that does not
/// settle within [`RAISE_PASSES`] passes or would move the origin.
fn raise_to_fit(stn: &Stn, base: &[Ticks]) -> Option<Vec<Ticks>> {
    let earliest = stn.earliest_all();
    let mut times: Vec<Ticks> = earliest
        .iter()
        .enumerate()
        .map(|(k, &e)| base.get(k).copied().unwrap_or(e).max(e))
        .collect();
    *times.first_mut()? = 0;
    let edges = stn.edges();
    for _ in 0..RAISE_PASSES {
        let mut changed = false;
        for e in &edges {
            if e.weight.abs() >= UNBOUNDED {
                continue;
            }
            let need = times.get(e.from as usize)? + e.weight;
            let to = times.get_mut(e.to as usize)?;
            if *to < need {
                if e.to == 0 {
                    return None;
                }
                *to = need;
                changed = true;
            }
        }
        if !changed {
            return Some(times);
        }
    }
    None
}

/// Weights at or beyond this many ticks are "no bound".
const UNBOUNDED: Ticks = i64::MAX / 8;

/// A time limit per LP, far above what the LPs of a search take.
const SOLVE_SECONDS: f64 = 2.0;

/// Solves `stn`'s constraints with `rows`, returning one snapped time per
/// STN node (ticks; index 0 is the origin at 0) that satisfies all of them.
pub fn solve(stn: &Stn, rows: &[&Row], objective: &Objective) -> Result<Vec<Ticks>, LpFailure> {
    let t0 = Instant::now();
    // With rounding slack first; a problem tight at a grid point (a battery
    // exactly empty at an end) has no slack, so it is solved again without
    // and its rounded times re-checked all the same.
    let result = match solve_inner(stn, rows, objective, true) {
        Err(LpFailure::Infeasible | LpFailure::SnapFailed) => {
            solve_inner(stn, rows, objective, false)
        }
        r => r,
    };
    CALLS.fetch_add(1, Ordering::Relaxed);
    NANOS.fetch_add(t0.elapsed().as_nanos() as u64, Ordering::Relaxed);
    COLUMNS.fetch_add(stn.len() as u64, Ordering::Relaxed);
    ROWS.fetch_add((stn.edge_count() + rows.len()) as u64, Ordering::Relaxed);
    match result {
        Err(LpFailure::Infeasible) => INFEASIBLE.fetch_add(1, Ordering::Relaxed),
        Err(LpFailure::SnapFailed) => SNAP_FAILED.fetch_add(1, Ordering::Relaxed),
        _ => 0,
    };
    result
}

fn solve_inner(
    stn: &Stn,
    rows: &[&Row],
    objective: &Objective,
    with_slack: bool,
) -> Result<Vec<Ticks>, LpFailure> {
    let unit = TICKS_PER_UNIT as f64;
    let n = stn.len();
    let mut vars = ProblemVariables::new();
    let times: Vec<Variable> = (0..n)
        .map(|k| {
            if k == 0 {
                vars.add(variable().min(0.0).max(0.0))
            } else {
                vars.add(variable().min(0.0))
            }
        })
        .collect();
    let sum: Expression = times.iter().skip(1).sum();
    let needs_makespan = match objective {
        Objective::Earliest => false,
        Objective::Makespan => true,
        Objective::Minimise { total_time, .. } => *total_time != 0.0,
    };
    let makespan = needs_makespan.then(|| vars.add(variable().min(0.0)));
    let goal = match (objective, makespan) {
        (Objective::Makespan, Some(m)) => Expression::from(m) * (n as f64 + 1.0) + sum,
        (Objective::Minimise { form, total_time }, m) => {
            let mut goal = sum * TIE_BREAK;
            if let Some(m) = m {
                goal += Expression::from(m) * *total_time;
            }
            for &(c, k) in &form.terms {
                goal += *times.get(c as usize).ok_or(LpFailure::Infeasible)? * k;
            }
            goal
        }
        _ => sum,
    };
    let mut problem = vars.minimise(goal).using(microlp);
    problem = problem.with_time_limit(SOLVE_SECONDS);
    let edges = stn.edges();
    for e in &edges {
        if e.weight.abs() >= UNBOUNDED {
            continue;
        }
        let (from, to) = (times[e.from as usize], times[e.to as usize]);
        problem.add_constraint((to - from).geq(e.weight as f64 / unit));
    }
    if let Some(m) = makespan {
        for &t in times.iter().skip(1) {
            problem.add_constraint((m - t).geq(0.0));
        }
    }
    for row in rows {
        let mut expr = Expression::from(row.form.constant);
        for &(c, k) in &row.form.terms {
            let var = *times.get(c as usize).ok_or(LpFailure::Infeasible)?;
            expr += var * k;
        }
        // Slack that survives rounding every time by half a tick.
        let slack = if with_slack {
            0.5 * row.form.sensitivity() / unit
        } else {
            0.0
        };
        let strict = 1e-6;
        let c = match row.op {
            RowOp::Ge => expr.geq(slack),
            RowOp::Gt => expr.geq(slack + strict),
            RowOp::Le => expr.leq(-slack),
            RowOp::Lt => expr.leq(-slack - strict),
            RowOp::Eq => expr.eq(0.0),
        };
        problem.add_constraint(c);
    }
    let solution = problem.solve().map_err(|e| match e {
        good_lp::ResolutionError::Infeasible => LpFailure::Infeasible,
        _ => LpFailure::Solver,
    })?;
    let snapped: Vec<Ticks> = times
        .iter()
        .map(|&t| (solution.value(t) * unit).round() as Ticks)
        .collect();
    if !schedule_holds(&snapped, &edges, rows) {
        return Err(LpFailure::SnapFailed);
    }
    Ok(snapped)
}

/// The exact check: every STN constraint and every row at `times`.
pub fn schedule_holds(times: &[Ticks], edges: &[super::stn::Edge], rows: &[&Row]) -> bool {
    if times.first() != Some(&0) || times.iter().any(|&t| t < 0) {
        return false;
    }
    let edges_hold = edges.iter().all(|e| {
        e.weight.abs() >= UNBOUNDED
            || match (times.get(e.from as usize), times.get(e.to as usize)) {
                (Some(&a), Some(&b)) => b - a >= e.weight,
                _ => false,
            }
    });
    edges_hold && rows.iter().all(|r| r.holds_at(times))
}

#[cfg(test)]
mod tests {
    use super::super::linear::Form;
    use super::*;

    /// A battery of 10 drained at rate 3 between a start and an end at
    /// least 1 apart: the end must come by 10/3 (snapped down to 3.333).
    #[test]
    fn drain_bounds_the_interval() {
        let mut stn = Stn::new();
        let start = stn.add_node();
        let end = stn.add_node();
        stn.add(start, end, 1000).unwrap();
        stn.add(0, start, 0).unwrap();
        let mut battery = Form::constant(10.0);
        battery.add_scaled(&Form::time(end), -3.0);
        battery.add_scaled(&Form::time(start), 3.0);
        let row = Row {
            form: battery,
            op: RowOp::Ge,
        };
        let t = solve(&stn, &[&row], &Objective::Makespan).unwrap();
        assert_eq!(t[start as usize], 0);
        assert_eq!(t[end as usize], 1000);
        // Pin the start at 0 and force the end late: infeasible.
        stn.fix(start, 0).unwrap();
        stn.add(0, end, 3334).unwrap();
        assert_eq!(
            solve(&stn, &[&row], &Objective::Earliest),
            Err(LpFailure::Infeasible)
        );
    }

    /// Without an LP: the earliest times when they meet the rows, else the
    /// base schedule raised to the constraints, else nothing.
    #[test]
    fn schedules_without_lp_meet_every_row() {
        let mut stn = Stn::new();
        let a = stn.add_node();
        let b = stn.add_node();
        stn.add(a, b, 1000).unwrap();
        // t[b] >= 2: not at the earliest times (b at 1).
        let mut late = Form::time(b);
        late.constant = -2.0;
        let row = Row {
            form: late,
            op: RowOp::Ge,
        };
        assert_eq!(
            fits_without_lp(&stn, &[], None, false),
            Some(vec![0, 0, 1000])
        );
        assert_eq!(fits_without_lp(&stn, &[&row], None, false), None);
        // A base with b at 2.5 meets it; a with a later constraint is raised.
        let base = vec![0, 0, 2500];
        let c = stn.add_node();
        stn.add(b, c, 1).unwrap();
        let times = fits_without_lp(&stn, &[&row], Some(&base), false).unwrap();
        assert_eq!(times, vec![0, 0, 2500, 2501]);
        let refs = [&row];
        assert!(schedule_holds(&times, &stn.edges(), &refs));
        // A base too early for the row is not accepted.
        assert_eq!(
            fits_without_lp(&stn, &[&row], Some(&[0, 0, 1500]), false),
            None
        );
        // Preferred, a base that meets every row wins over the earliest times.
        let loose = Row {
            form: Form::time(b),
            op: RowOp::Ge,
        };
        let later = vec![0, 0, 3000, 3001];
        assert_eq!(
            fits_without_lp(&stn, &[&loose], Some(&later), true),
            Some(later.clone())
        );
        assert_eq!(
            fits_without_lp(&stn, &[&loose], Some(&later), false),
            Some(vec![0, 0, 1000, 1001])
        );
    }

    proptest::proptest! {
        /// Whatever rows and constraints, a returned schedule satisfies every
        /// STN constraint and every row exactly on the tick grid.
        #[test]
        fn schedules_satisfy_everything_on_the_grid(
            gaps in proptest::collection::vec(1i64..5000, 1..5),
            rows in proptest::collection::vec((0usize..6, 0usize..6, -5.0f64..5.0, -20.0f64..20.0, 0u8..5), 0..6),
        ) {
            let mut stn = Stn::new();
            let mut prev = 0;
            for g in &gaps {
                let node = stn.add_node();
                stn.add(prev, node, *g).unwrap();
                prev = node;
            }
            let n = stn.len();
            let built: Vec<Row> = rows.iter().map(|&(a, b, k, c, op)| {
                let mut form = Form::constant(c);
                form.add_scaled(&Form::time((a % n) as u32), k);
                form.add_scaled(&Form::time((b % n) as u32), -k * 0.5);
                let op = [RowOp::Ge, RowOp::Gt, RowOp::Le, RowOp::Lt, RowOp::Eq][op as usize];
                Row { form, op }
            }).collect();
            let refs: Vec<&Row> = built.iter().collect();
            for objective in [Objective::Earliest, Objective::Makespan] {
                if let Ok(times) = solve(&stn, &refs, &objective) {
                    // Checked here independently of `schedule_holds`.
                    proptest::prop_assert_eq!(times[0], 0);
                    for e in stn.edges() {
                        proptest::prop_assert!(times[e.to as usize] - times[e.from as usize] >= e.weight);
                    }
                    for r in &built {
                        let v = r.form.constant + r.form.terms.iter()
                            .map(|&(c, k)| k * times[c as usize] as f64 / 1000.0).sum::<f64>();
                        let ok = match r.op {
                            RowOp::Ge => v >= -1e-9,
                            RowOp::Gt => v > 1e-9,
                            RowOp::Le => v <= 1e-9,
                            RowOp::Lt => v < -1e-9,
                            RowOp::Eq => v.abs() <= 1e-9,
                        };
                        proptest::prop_assert!(ok, "row {:?} at {:?} is {}", r, times, v);
                    }
                }
            }
        }
    }
}
