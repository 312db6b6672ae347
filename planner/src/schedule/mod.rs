//! Scheduling: the simple temporal network over plan steps ([`stn`]), and
//! the LP ([`lp`]) that replaces it when numbers change continuously or
//! depend on chosen durations ([`linear`] rows over the node times).
//!
//! Times are integer ticks of 0.001 so the earliest schedule is exact and the
//! ε separation between ordered happenings holds in the printed plan. Both
//! schedulers answer through [`Scheduler`]: the STN's earliest times are the
//! fast path; the LP is built and solved only when there are rows.

pub mod duration;
pub mod linear;
pub mod lp;
pub mod poly;
pub mod stn;

pub use duration::{choose_duration, DurationChoice};
pub use linear::{Form, Row, RowOp};
pub use lp::{lp_stats, LpFailure, LpStats, Objective};
pub use stn::{
    format_ticks, to_ticks, to_units, Edge, Inconsistent, Stn, Ticks, EPSILON, TICKS_PER_UNIT,
};

/// Times for every node of a temporal network that also satisfy numeric
/// rows over those times.
pub trait Scheduler {
    /// One time per STN node (ticks, index 0 the origin), satisfying every
    /// constraint of `stn` and every row exactly on the tick grid.
    fn schedule(
        &self,
        stn: &Stn,
        rows: &[&Row],
        objective: &Objective,
    ) -> Result<Vec<Ticks>, LpFailure>;
}

/// The STN's earliest schedule: exact, incremental, no LP. Only for row-free
/// problems (with rows it checks them at the earliest times).
#[derive(Clone, Copy, Debug, Default)]
pub struct EarliestStn;

impl Scheduler for EarliestStn {
    fn schedule(
        &self,
        stn: &Stn,
        rows: &[&Row],
        _objective: &Objective,
    ) -> Result<Vec<Ticks>, LpFailure> {
        let times = stn.earliest_all().to_vec();
        if rows.iter().all(|r| r.holds_at(&times)) {
            Ok(times)
        } else {
            Err(LpFailure::Infeasible)
        }
    }
}

/// The LP scheduler ([`lp::solve`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct LpScheduler;

impl Scheduler for LpScheduler {
    fn schedule(
        &self,
        stn: &Stn,
        rows: &[&Row],
        objective: &Objective,
    ) -> Result<Vec<Ticks>, LpFailure> {
        lp::solve(stn, rows, objective)
    }
}

/// The scheduler for a problem: the STN when no row reads a time, else the LP.
pub fn scheduler_for(rows: &[&Row]) -> &'static dyn Scheduler {
    if rows.iter().all(|r| r.form.is_constant()) {
        &EarliestStn
    } else {
        &LpScheduler
    }
}
