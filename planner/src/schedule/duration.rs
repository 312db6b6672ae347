//! Choosing a durative action's duration when it starts.
//!
//! The bounds (`?duration >= lo`, `<= hi`, in PDDL units) become a tick
//! interval for the STN. How the duration is chosen:
//! - [`DurationMode::Free`]: nothing reads `?duration`; the schedule picks
//!   any duration in the interval (the STN's earliest times);
//! - [`DurationMode::Fixed`]: effects or conditions read `?duration` and no
//!   LP is involved: it is fixed at start, at the minimum or (when a longer
//!   duration helps the metric) the maximum;
//! - [`DurationMode::Lp`]: effects, conditions or continuous change read it
//!   and the LP chooses it (the interval stays open; `value` is only the
//!   minimum, an estimate for the heuristic).

use super::stn::{Ticks, EPSILON, TICKS_PER_UNIT};

/// Upper bound used for unbounded durations (ticks).
pub const NO_MAX: Ticks = i64::MAX / 4;

/// How a duration is chosen (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DurationMode {
    Free,
    Fixed { prefer_max: bool },
    Lp,
}

/// The duration interval in ticks and the value `?duration` reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DurationChoice {
    pub lo: Ticks,
    pub hi: Ticks,
    pub value: f64,
}

/// The interval for bounds `[lo, hi]` (units, `hi` may be infinite), or
/// `None` when it is empty on the tick grid. Start and end stay ε apart
/// unless the bounds force a zero duration.
pub fn choose_duration(lo: f64, hi: f64, mode: DurationMode) -> Option<DurationChoice> {
    if lo > hi + 1e-9 {
        return None;
    }
    let unit = TICKS_PER_UNIT as f64;
    let (mut lo_t, hi_t) = if hi.is_finite() && hi - lo < 0.5 / unit {
        let t = (lo * unit).round();
        (t, t)
    } else {
        let l = (lo * unit - 1e-6).ceil();
        let h = if hi.is_finite() {
            (hi * unit + 1e-6).floor()
        } else {
            f64::INFINITY
        };
        (l, h)
    };
    if lo_t > 1e15 || !lo_t.is_finite() {
        return None;
    }
    // NO_MAX itself is not exact as a float: compare before converting.
    let hi_t = if hi_t >= 1e15 { NO_MAX } else { hi_t as Ticks };
    lo_t = lo_t.max(if hi_t >= EPSILON { EPSILON as f64 } else { 0.0 });
    let lo_t = lo_t as Ticks;
    if lo_t > hi_t {
        return None;
    }
    match mode {
        DurationMode::Fixed { prefer_max } => {
            let t = if prefer_max && hi_t < NO_MAX {
                hi_t
            } else {
                lo_t
            };
            Some(DurationChoice {
                lo: t,
                hi: t,
                value: t as f64 / unit,
            })
        }
        DurationMode::Free | DurationMode::Lp => Some(DurationChoice {
            lo: lo_t,
            hi: hi_t,
            value: lo_t as f64 / unit,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_on_the_grid() {
        let c = choose_duration(2.0, 3.0, DurationMode::Free).unwrap();
        assert_eq!((c.lo, c.hi, c.value), (2000, 3000, 2.0));
        let f = choose_duration(2.0, 3.0, DurationMode::Fixed { prefer_max: true }).unwrap();
        assert_eq!((f.lo, f.hi), (3000, 3000));
        let z = choose_duration(0.0, f64::INFINITY, DurationMode::Lp).unwrap();
        assert_eq!((z.lo, z.hi), (EPSILON, NO_MAX));
        assert!(choose_duration(3.0, 2.0, DurationMode::Free).is_none());
    }
}
