//! Linear forms over the times of STN nodes, and the numeric constraints
//! ([`Row`]) the LP scheduler adds to the temporal network.
//!
//! Column `k` is the time, in PDDL units, of STN node `k` (0 is the origin,
//! always at time 0). A continuously changing value before or after a
//! happening is such a form: linear change makes it linear in the times.

/// `constant + Σ coef * t[column]`, terms sorted by column, no zero coefficients.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Form {
    pub constant: f64,
    pub terms: Vec<(u32, f64)>,
}

impl Form {
    pub fn constant(c: f64) -> Form {
        Form {
            constant: c,
            terms: Vec::new(),
        }
    }

    /// `t[column]`.
    pub fn time(column: u32) -> Form {
        Form {
            constant: 0.0,
            terms: vec![(column, 1.0)],
        }
    }

    /// True when no time appears (the origin's column counts as constant 0).
    pub fn is_constant(&self) -> bool {
        self.terms.iter().all(|&(c, _)| c == 0)
    }

    /// `self += k * other`.
    pub fn add_scaled(&mut self, other: &Form, k: f64) {
        if k == 0.0 {
            return;
        }
        self.constant += k * other.constant;
        if other.terms.is_empty() {
            return;
        }
        let mut out = Vec::with_capacity(self.terms.len() + other.terms.len());
        let (mut i, mut j) = (0, 0);
        while i < self.terms.len() || j < other.terms.len() {
            let a = self.terms.get(i).copied();
            let b = other.terms.get(j).map(|&(c, v)| (c, v * k));
            let next = match (a, b) {
                (Some(x), Some(y)) if x.0 == y.0 => {
                    i += 1;
                    j += 1;
                    (x.0, x.1 + y.1)
                }
                (Some(x), Some(y)) if x.0 < y.0 => {
                    i += 1;
                    x
                }
                (Some(_), Some(y)) | (None, Some(y)) => {
                    j += 1;
                    y
                }
                (Some(x), None) => {
                    i += 1;
                    x
                }
                (None, None) => break,
            };
            if next.1.abs() > 1e-12 {
                out.push(next);
            }
        }
        self.terms = out;
    }

    /// `self *= k`.
    pub fn scale(&mut self, k: f64) {
        if k == 0.0 {
            *self = Form::constant(0.0);
            return;
        }
        self.constant *= k;
        self.terms.iter_mut().for_each(|t| t.1 *= k);
    }

    /// The value at `times` (in ticks, per column); `None` when a column is
    /// outside `times`.
    pub fn eval_ticks(&self, times: &[i64]) -> Option<f64> {
        let mut sum = self.constant;
        for &(c, k) in &self.terms {
            sum += k * (*times.get(c as usize)? as f64) / 1000.0;
        }
        Some(sum)
    }

    /// `Σ |coef|`: how far the value moves when every time moves by one unit.
    pub fn sensitivity(&self) -> f64 {
        self.terms
            .iter()
            .filter(|t| t.0 != 0)
            .map(|t| t.1.abs())
            .sum()
    }
}

/// How a [`Row`]'s form compares with zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowOp {
    Ge,
    Gt,
    Le,
    Lt,
    Eq,
}

impl RowOp {
    /// From a PDDL comparison of `expr` with zero.
    pub fn from_comp(op: crate::task::CompOp) -> RowOp {
        use crate::task::CompOp;
        match op {
            CompOp::Ge => RowOp::Ge,
            CompOp::Gt => RowOp::Gt,
            CompOp::Le => RowOp::Le,
            CompOp::Lt => RowOp::Lt,
            CompOp::Eq => RowOp::Eq,
        }
    }
}

/// `form op 0`: a numeric condition on the schedule.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub form: Form,
    pub op: RowOp,
}

/// Absolute tolerance of the exact check of a row (as the search's numeric
/// comparisons, [`crate::search::eval::NUM_TOLERANCE`]).
pub const ROW_TOLERANCE: f64 = 1e-9;

impl Row {
    /// True when the row holds at `times` (ticks), with [`ROW_TOLERANCE`].
    pub fn holds_at(&self, times: &[i64]) -> bool {
        let Some(v) = self.form.eval_ticks(times) else {
            return false;
        };
        holds(v, self.op)
    }

    /// True when the row holds for a constant form.
    pub fn holds_constant(&self) -> bool {
        holds(self.form.constant, self.op)
    }
}

fn holds(v: f64, op: RowOp) -> bool {
    match op {
        RowOp::Ge => v >= -ROW_TOLERANCE,
        RowOp::Gt => v > ROW_TOLERANCE,
        RowOp::Le => v <= ROW_TOLERANCE,
        RowOp::Lt => v < -ROW_TOLERANCE,
        RowOp::Eq => v.abs() <= ROW_TOLERANCE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_add_and_scale() {
        let mut a = Form::time(2);
        a.add_scaled(&Form::time(1), -1.0);
        a.add_scaled(&Form::constant(3.0), 2.0);
        assert_eq!(a.terms, vec![(1, -1.0), (2, 1.0)]);
        assert_eq!(a.constant, 6.0);
        let mut b = a.clone();
        b.add_scaled(&a, -1.0);
        assert!(b.terms.is_empty() && b.constant == 0.0);
        a.scale(0.5);
        assert_eq!(a.eval_ticks(&[0, 1000, 3000]), Some(4.0));
        assert_eq!(a.sensitivity(), 1.0);
    }

    #[test]
    fn rows_check_with_tolerance() {
        let r = Row {
            form: Form::constant(-1e-12),
            op: RowOp::Ge,
        };
        assert!(r.holds_constant());
        let s = Row {
            form: Form::constant(0.0),
            op: RowOp::Gt,
        };
        assert!(!s.holds_constant());
    }
}
