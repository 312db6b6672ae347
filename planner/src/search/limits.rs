//! Search limits: a wall-clock deadline, an approximate memory budget and a
//! cancel token (raised by a signal handler or a caller).

use crate::cancel::CancelToken;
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
        if self.cancel.as_ref().is_some_and(CancelToken::is_cancelled) {
            return Some(LimitHit::Interrupted);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(LimitHit::Time);
        }
        if self.memory_bytes.is_some_and(|m| stored_bytes > m) {
            return Some(LimitHit::Memory);
        }
        None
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
}
