//! Search limits: a wall-clock deadline, an approximate memory budget and a
//! cancel token (raised by a signal handler or a caller).
//!
//! Long loops (successor generation, heuristic evaluation, the setup of the
//! search structures) poll a [`Watch`], which reads the clock only every
//! [`Watch::EVERY`] ticks, so that a limit stops the run within a fraction
//! of a millisecond of work instead of at the next expansion.

use crate::cancel::CancelToken;
use std::cell::Cell;
use std::time::Instant;

/// When to stop searching.
#[derive(Clone, Debug, Default)]
pub struct Limits {
    /// Stop at this instant (grounding time is the caller's to subtract).
    pub deadline: Option<Instant>,
    /// Stop when the stored states take about this many bytes.
    pub memory_bytes: Option<usize>,
    /// Stop when this token is cancelled.
    pub cancel: Option<CancelToken>,
}

/// Which limit stopped the search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitHit {
    Time,
    Memory,
    /// The cancel token was raised (SIGTERM, SIGINT, a caller).
    Interrupted,
}

impl Limits {
    /// The limit reached, if any, given the bytes stored now.
    pub fn check(&self, stored_bytes: usize) -> Option<LimitHit> {
        if let Some(hit) = self.interrupted() {
            return Some(hit);
        }
        if self.memory_bytes.is_some_and(|m| stored_bytes > m) {
            return Some(LimitHit::Memory);
        }
        None
    }

    /// The deadline passed or the run was cancelled (the limits that do not
    /// depend on what the caller stores).
    pub fn interrupted(&self) -> Option<LimitHit> {
        if self.cancel.as_ref().is_some_and(CancelToken::is_cancelled) {
            return Some(LimitHit::Interrupted);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(LimitHit::Time);
        }
        None
    }
}

/// A cheap poll of [`Limits::interrupted`] for the inside of long loops:
/// [`Watch::tick`] reads the clock every [`Watch::EVERY`] calls and, once a
/// limit is seen, keeps answering it.
#[derive(Debug, Default)]
pub struct Watch {
    limits: Limits,
    ticks: Cell<u32>,
    hit: Cell<Option<LimitHit>>,
    /// Leave what a stopped loop built to the OS (see [`Watch::discard`]).
    leak_on_stop: bool,
}

impl Watch {
    /// Calls between two reads of the clock (a few microseconds of work in
    /// the loops that tick).
    pub const EVERY: u32 = 256;

    pub fn new(limits: &Limits) -> Watch {
        Watch {
            limits: Limits {
                memory_bytes: None,
                ..limits.clone()
            },
            ticks: Cell::new(0),
            hit: Cell::new(None),
            leak_on_stop: false,
        }
    }

    /// With `on`, [`Watch::discard`] leaves values to the OS instead of
    /// freeing them: for a process that exits right after a limit stops it
    /// (freeing a half-built table of copied formulas takes longer than
    /// building the rest of it took between two polls).
    pub fn leaking(mut self, on: bool) -> Watch {
        self.leak_on_stop = on;
        self
    }

    /// Gets rid of a large value the caller is done with (what a loop
    /// stopped by a limit had built, a table built only to check it):
    /// freed, or forgotten when the watch is [`Watch::leaking`].
    pub fn discard<T>(&self, value: T) {
        if self.leak_on_stop {
            std::mem::forget(value);
        } else {
            drop(value);
        }
    }

    /// A watch that never stops anything.
    pub fn unlimited() -> Watch {
        Watch::default()
    }

    /// One unit of work done; `true` when the loop must stop.
    #[inline]
    pub fn tick(&self) -> bool {
        if self.hit.get().is_some() {
            return true;
        }
        let n = self.ticks.get().wrapping_add(1);
        self.ticks.set(n);
        n.is_multiple_of(Self::EVERY) && self.poll().is_some()
    }

    /// Reads the clock and the token now.
    pub fn poll(&self) -> Option<LimitHit> {
        if self.hit.get().is_none() {
            self.hit.set(self.limits.interrupted());
        }
        self.hit.get()
    }

    /// The limit seen, if any (without reading the clock).
    pub fn hit(&self) -> Option<LimitHit> {
        self.hit.get()
    }

    /// How many times the clock or the token was read (for tests that check
    /// the polling without timing it).
    pub fn ticks(&self) -> u32 {
        self.ticks.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_trigger() {
        let l = Limits {
            deadline: Some(Instant::now()),
            memory_bytes: None,
            cancel: None,
        };
        assert_eq!(l.check(0), Some(LimitHit::Time));
        let m = Limits {
            deadline: None,
            memory_bytes: Some(10),
            cancel: None,
        };
        assert_eq!(m.check(5), None);
        assert_eq!(m.check(11), Some(LimitHit::Memory));
        let token = CancelToken::new();
        let c = Limits {
            cancel: Some(token.clone()),
            ..Limits::default()
        };
        assert_eq!(c.check(0), None);
        token.cancel();
        assert_eq!(c.check(0), Some(LimitHit::Interrupted));
    }

    #[test]
    fn a_cancelled_token_interrupts_and_a_watch_sees_it_within_every_ticks() {
        let token = CancelToken::new();
        let l = Limits {
            cancel: Some(token.clone()),
            ..Limits::default()
        };
        assert_eq!(l.check(0), None);
        let watch = Watch::new(&l);
        assert!(!(0..Watch::EVERY * 3).any(|_| watch.tick()));
        token.cancel();
        assert_eq!(l.check(0), Some(LimitHit::Interrupted));
        let stopped_after = (1..=Watch::EVERY).find(|_| watch.tick());
        assert!(stopped_after.is_some(), "the watch missed the cancel");
        assert_eq!(watch.hit(), Some(LimitHit::Interrupted));
        assert!(watch.tick(), "a watch keeps answering the limit it saw");
        assert!(!Watch::unlimited().tick());
    }
}
