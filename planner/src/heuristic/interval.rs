//! Interval arithmetic for the numeric relaxation (Metric-FF style): each
//! variable's reachable values are over-approximated by `[lo, hi]`.

use crate::numeric::NUM_TOLERANCE;
use crate::task::{AssignOp, CompOp, LinExpr};

/// A closed interval; bounds may be infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub fn point(v: f64) -> Interval {
        Interval { lo: v, hi: v }
    }

    pub const ALL: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    pub fn hull(self, o: Interval) -> Interval {
        Interval {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    fn scale(self, c: f64) -> Interval {
        if c == 0.0 {
            return Interval::point(0.0);
        }
        let (a, b) = (self.lo * c, self.hi * c);
        fix(Interval {
            lo: a.min(b),
            hi: a.max(b),
        })
    }

    fn add(self, o: Interval) -> Interval {
        fix(Interval {
            lo: self.lo + o.lo,
            hi: self.hi + o.hi,
        })
    }

    fn mul(self, o: Interval) -> Interval {
        let c = [
            prod(self.lo, o.lo),
            prod(self.lo, o.hi),
            prod(self.hi, o.lo),
            prod(self.hi, o.hi),
        ];
        Interval {
            lo: c.iter().copied().fold(f64::INFINITY, f64::min),
            hi: c.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// True when some value in the interval satisfies `x op 0`.
    pub fn may_satisfy(self, op: CompOp) -> bool {
        match op {
            CompOp::Lt => self.lo < -NUM_TOLERANCE,
            CompOp::Le => self.lo <= NUM_TOLERANCE,
            CompOp::Eq => self.lo <= NUM_TOLERANCE && self.hi >= -NUM_TOLERANCE,
            CompOp::Ge => self.hi >= -NUM_TOLERANCE,
            CompOp::Gt => self.hi > NUM_TOLERANCE,
        }
    }
}

fn prod(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        a * b
    }
}

fn fix(mut i: Interval) -> Interval {
    if i.lo.is_nan() {
        i.lo = f64::NEG_INFINITY;
    }
    if i.hi.is_nan() {
        i.hi = f64::INFINITY;
    }
    i
}

/// The interval of `e`; `None` when it reads a variable with no value yet.
pub fn eval_interval(
    e: &LinExpr,
    vars: &[Option<Interval>],
    duration: Interval,
) -> Option<Interval> {
    let mut acc = Interval::point(e.constant);
    if e.duration != 0.0 {
        acc = acc.add(duration.scale(e.duration));
    }
    for &(v, c) in &e.terms {
        let x = vars.get(v.index()).copied().flatten()?;
        acc = acc.add(x.scale(c));
    }
    Some(acc)
}

/// The interval of `var op= value` applied once to `old` (`old` is `None`
/// when the variable has no value yet: only `assign` gives it one).
pub fn apply_op(op: AssignOp, old: Option<Interval>, value: Interval) -> Option<Interval> {
    match op {
        AssignOp::Assign => Some(value),
        AssignOp::Increase => old.map(|o| o.add(value)),
        AssignOp::Decrease => old.map(|o| o.add(value.scale(-1.0))),
        AssignOp::ScaleUp => old.map(|o| o.mul(value)),
        AssignOp::ScaleDown => old.map(|o| {
            if value.lo <= 0.0 && value.hi >= 0.0 {
                Interval::ALL
            } else {
                o.mul(Interval {
                    lo: 1.0 / value.hi,
                    hi: 1.0 / value.lo,
                })
            }
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::VarId;

    #[test]
    fn increase_widens_and_conditions_read_bounds() {
        let x = Interval::point(0.0);
        let inc = apply_op(AssignOp::Increase, Some(x), Interval::point(2.0)).unwrap();
        let hull = x.hull(inc);
        assert_eq!(hull, Interval { lo: 0.0, hi: 2.0 });
        assert!(hull.may_satisfy(CompOp::Gt));
        assert!(!Interval::point(0.0).may_satisfy(CompOp::Gt));
        let e = LinExpr {
            constant: -1.0,
            duration: 0.0,
            terms: vec![(VarId(0), 1.0)],
            nonlinear: None,
        };
        let v = eval_interval(&e, &[Some(hull)], Interval::point(0.0)).unwrap();
        assert_eq!(v, Interval { lo: -1.0, hi: 1.0 });
        assert_eq!(eval_interval(&e, &[None], Interval::point(0.0)), None);
    }

    #[test]
    fn infinities_do_not_make_nan() {
        let i = Interval::ALL.mul(Interval::point(0.0));
        assert_eq!(i, Interval::point(0.0));
        let s = apply_op(
            AssignOp::ScaleDown,
            Some(Interval::point(3.0)),
            Interval { lo: -1.0, hi: 1.0 },
        );
        assert_eq!(s, Some(Interval::ALL));
    }
}
