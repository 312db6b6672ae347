//! The numeric effects of the reached relaxed actions in the timed graph
//! ([`super::timed`]), repeated over time.
//!
//! A reached action's numeric effects apply at the layer it is reached and
//! again after each period: ε for an instantaneous action, the minimum
//! duration for a snap of a durative action (an action never overlaps
//! itself in the search). The effects of the durative snaps that only
//! increase or decrease are applied lazily: a layer is made for such a
//! repetition only when one more round of them would move a pending
//! numeric condition (see [`Repeats::would_progress`]); otherwise the
//! repetitions due meanwhile are caught up at the next layer that comes
//! anyway, all at once (`k` rounds add `k` times the increment). On a
//! task with many durative resource updates (IPC 2004 UMTS: 90 actions,
//! events at t = 70 ... 2151) a layer per repetition time made most of the
//! graph's layers, each visiting every reached action.
//!
//! Catching up is no weaker than applying each round at its own layer: the
//! values only widen from layer to layer, so an increment evaluated at the
//! later layer covers the earlier ones. Effects that assign or scale are
//! not additive; their repetitions keep a layer each, as before.

use super::{add_increments, refill, Now, Origin, RelaxedAction, Trpg};
use crate::heuristic::interval::{apply_op, eval_interval, Interval};
use crate::schedule::{Ticks, EPSILON};
use crate::task::{AssignOp, NumEffect};

/// A reached relaxed action with numeric effects.
#[derive(Clone, Copy, Debug)]
struct Repeat {
    /// Relaxed action index.
    action: usize,
    /// When its effects apply next.
    due: Ticks,
    /// Time between two applications (ε: instantaneous).
    period: Ticks,
    /// Every effect is an increase or a decrease and the period is a
    /// duration: its rounds may be caught up later.
    lazy: bool,
}

/// The reached actions with numeric effects and when they apply next.
#[derive(Debug, Default)]
pub(super) struct Repeats {
    active: Vec<Repeat>,
    /// Per variable: settled in this state ([`super::settled`]): effects
    /// on it are left out.
    pub(super) settled: Vec<bool>,
    inc_lo: Vec<f64>,
    inc_hi: Vec<f64>,
    /// The earliest `due` of the entries, or `None` (no entry).
    earliest: Option<Ticks>,
}

/// What the effects due at one layer did.
#[derive(Debug, Default)]
pub(super) struct Applied {
    /// Some value differs from the layer before.
    pub(super) changed: bool,
    /// An effect added nothing yet (it reads a value still 0) and waits
    /// for the values to move.
    pub(super) retrying: bool,
    /// The next time a repetition is due: of a lazy durative entry, of a
    /// durative entry that must have its own layer, of an instantaneous one.
    pub(super) lazy_next: Option<Ticks>,
    pub(super) forced_next: Option<Ticks>,
    pub(super) instant_next: Option<Ticks>,
}

fn earliest(slot: &mut Option<Ticks>, t: Ticks) {
    *slot = Some(slot.map_or(t, |x| x.min(t)));
}

fn additive(e: &NumEffect) -> bool {
    matches!(e.op, AssignOp::Increase | AssignOp::Decrease)
}

/// The increment `e` adds (a decrease as a negative increase).
fn signed(e: &NumEffect, value: Interval) -> Interval {
    if e.op == AssignOp::Increase {
        value
    } else {
        Interval {
            lo: -value.hi,
            hi: -value.lo,
        }
    }
}

impl Repeats {
    fn is_settled(&self, e: &NumEffect) -> bool {
        self.settled.get(e.var.index()) == Some(&true)
    }

    /// Adds relaxed action `action`, reached at `now`, applying every `period`.
    pub(super) fn push(&mut self, t: &Trpg<'_>, action: usize, now: Ticks, period: Ticks) {
        let a = &t.actions[action];
        let mut live = a.effects.iter().filter(|e| !self.is_settled(e)).peekable();
        if live.peek().is_none() {
            return;
        }
        let lazy = period > EPSILON && !matches!(a.origin, Origin::Event(_)) && live.all(additive);
        self.active.push(Repeat {
            action,
            due: now,
            period,
            lazy,
        });
        earliest(&mut self.earliest, now);
    }

    /// Applies the effects due by `now` to `next` (a copy of `cur`, the
    /// values of the layer before), lazy entries once for each round due
    /// since they last applied.
    pub(super) fn apply(
        &mut self,
        t: &Trpg<'_>,
        s: &Now<'_>,
        now: Ticks,
        cur: &[Option<Interval>],
        next: &mut [Option<Interval>],
        dur: &dyn Fn(&RelaxedAction) -> Interval,
    ) -> Applied {
        let mut out = Applied::default();
        if self.earliest.is_none_or(|e| e > now) {
            // Nothing due: only the next times.
            for r in &self.active {
                out.note(r);
            }
            return out;
        }
        let Repeats {
            active,
            settled,
            inc_lo,
            inc_hi,
            earliest: first_due,
        } = self;
        refill(inc_lo, cur.len(), 0.0);
        refill(inc_hi, cur.len(), 0.0);
        active.retain_mut(|r| {
            if r.due > now {
                out.note(r);
                return true;
            }
            if t.expired(s, r.action, now) {
                return false;
            }
            let a = &t.actions[r.action];
            let rounds = if r.lazy {
                1 + (now - r.due) / r.period
            } else {
                1
            };
            // An application that adds nothing (a gain read while it is
            // still 0) does not use up the action's period.
            let mut counted = false;
            for e in &a.effects {
                if settled.get(e.var.index()) == Some(&true) {
                    continue;
                }
                let Some(value) = eval_interval(&e.expr, cur, dur(a)) else {
                    continue;
                };
                let vi = e.var.index();
                let Some(old) = cur.get(vi).copied() else {
                    continue;
                };
                if additive(e) {
                    let v = signed(e, value);
                    if old.is_some() {
                        let n = rounds as f64;
                        inc_hi[vi] += n * v.hi.max(0.0);
                        inc_lo[vi] += n * v.lo.min(0.0);
                        counted |= v.hi > 0.0 || v.lo < 0.0;
                    }
                } else {
                    counted = true;
                    if let Some(x) = apply_op(e.op, old, value) {
                        next[vi] = Some(next[vi].map_or(x, |y| y.hull(x)));
                    }
                }
            }
            if matches!(a.origin, Origin::Event(_)) {
                // A timed event happens once.
                return false;
            }
            if !counted {
                out.retrying = true;
                r.due = now;
            } else if r.lazy {
                r.due += rounds * r.period;
            } else {
                r.due = now.saturating_add(r.period);
            }
            out.note(r);
            true
        });
        *first_due = active.iter().map(|r| r.due).min();
        out.changed = add_increments(next, cur, inc_lo, inc_hi);
        out
    }

    /// True when one more round of every lazy entry, applied to `values`,
    /// would move a pending numeric condition of `t` (the checklist
    /// `pending` or the goal), or change a value some reached effect reads
    /// (its increment could then grow).
    pub(super) fn would_progress(
        &mut self,
        t: &Trpg<'_>,
        s: &Now<'_>,
        pending: &[usize],
        values: &[Option<Interval>],
        dur: &dyn Fn(&RelaxedAction) -> Interval,
    ) -> bool {
        refill(&mut self.inc_lo, values.len(), 0.0);
        refill(&mut self.inc_hi, values.len(), 0.0);
        for r in self.active.iter().filter(|r| r.lazy) {
            let a = &t.actions[r.action];
            for e in &a.effects {
                if self.settled.get(e.var.index()) == Some(&true) {
                    continue;
                }
                let Some(value) = eval_interval(&e.expr, values, dur(a)) else {
                    continue;
                };
                let vi = e.var.index();
                if values.get(vi).copied().flatten().is_some() {
                    let v = signed(e, value);
                    self.inc_hi[vi] += v.hi.max(0.0);
                    self.inc_lo[vi] += v.lo.min(0.0);
                }
            }
        }
        let mut probe = values.to_vec();
        if !add_increments(&mut probe, values, &self.inc_lo, &self.inc_hi) {
            return false;
        }
        let moved = |v: usize| probe.get(v) != values.get(v);
        let feeds = self.active.iter().any(|r| {
            t.actions[r.action].effects.iter().any(|e| {
                e.expr.terms.iter().any(|(v, _)| moved(v.index()))
                    || e.expr.nonlinear.is_some() && e.expr.vars().iter().any(|v| moved(v.index()))
            })
        });
        feeds || t.numeric_progress(s, pending, values, &probe, dur)
    }
}

impl Applied {
    fn note(&mut self, r: &Repeat) {
        let slot = if r.period <= EPSILON {
            &mut self.instant_next
        } else if r.lazy {
            &mut self.lazy_next
        } else {
            &mut self.forced_next
        };
        earliest(slot, r.due);
    }
}
