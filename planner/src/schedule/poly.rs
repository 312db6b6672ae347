//! Polynomials in the time `τ` since a happening, for non-linear continuous
//! change with fixed happening times ([`crate::search::nonlinear`]).
//!
//! A rate that reads a variable which itself changes at a polynomial rate
//! gives polynomial change again (integrated in dependency order). Whether a
//! comparison `p(τ) op 0` holds over a whole interval `[0, span]` is decided
//! exactly: the extreme values of `p` on the interval lie at its ends or at
//! roots of `p'`, which are isolated by splitting at the roots of `p''` (and
//! so on down) and bisecting each monotone piece.

use crate::task::{BinOp, Expr, LinExpr, VarId};

/// `coeffs[0] + coeffs[1] τ + coeffs[2] τ² + ...`; at least one coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    pub coeffs: Vec<f64>,
}

/// Highest degree kept; deeper chains of rates make the state's step fail.
pub const MAX_DEGREE: usize = 12;

impl Poly {
    pub fn constant(c: f64) -> Poly {
        Poly { coeffs: vec![c] }
    }

    fn trim(mut self) -> Poly {
        while self.coeffs.len() > 1 && self.coeffs.last() == Some(&0.0) {
            self.coeffs.pop();
        }
        if self.coeffs.is_empty() {
            self.coeffs.push(0.0);
        }
        self
    }

    pub fn degree(&self) -> usize {
        self.coeffs.len().saturating_sub(1)
    }

    pub fn is_constant(&self) -> bool {
        self.degree() == 0
    }

    /// Horner's rule.
    pub fn at(&self, tau: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, c| acc * tau + c)
    }

    pub fn add_scaled(&self, other: &Poly, k: f64) -> Poly {
        let n = self.coeffs.len().max(other.coeffs.len());
        let coeffs = (0..n)
            .map(|i| {
                self.coeffs.get(i).copied().unwrap_or(0.0)
                    + k * other.coeffs.get(i).copied().unwrap_or(0.0)
            })
            .collect();
        Poly { coeffs }.trim()
    }

    pub fn scale(&self, k: f64) -> Poly {
        Poly {
            coeffs: self.coeffs.iter().map(|c| c * k).collect(),
        }
        .trim()
    }

    pub fn mul(&self, other: &Poly) -> Poly {
        let mut coeffs = vec![0.0; self.coeffs.len() + other.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            for (j, b) in other.coeffs.iter().enumerate() {
                coeffs[i + j] += a * b;
            }
        }
        Poly { coeffs }.trim()
    }

    /// `∫_0^τ self`: zero at `τ = 0`.
    pub fn integral(&self) -> Poly {
        let mut coeffs = Vec::with_capacity(self.coeffs.len() + 1);
        coeffs.push(0.0);
        for (i, c) in self.coeffs.iter().enumerate() {
            coeffs.push(c / (i as f64 + 1.0));
        }
        Poly { coeffs }.trim()
    }

    pub fn derivative(&self) -> Poly {
        let coeffs = (self.coeffs.iter().enumerate().skip(1))
            .map(|(i, c)| c * i as f64)
            .collect();
        Poly { coeffs }.trim()
    }

    /// The real roots in `[lo, hi]`, ascending (none for a constant).
    pub fn roots_in(&self, lo: f64, hi: f64) -> Vec<f64> {
        if self.is_constant() || lo > hi {
            return Vec::new();
        }
        let mut cuts = vec![lo];
        cuts.extend(self.derivative().roots_in(lo, hi));
        cuts.push(hi);
        let mut out: Vec<f64> = Vec::new();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (fa, fb) = (self.at(a), self.at(b));
            let root = if fa == 0.0 {
                Some(a)
            } else if fb == 0.0 {
                Some(b)
            } else if (fa < 0.0) != (fb < 0.0) {
                Some(bisect(self, a, b, fa < 0.0))
            } else {
                None
            };
            if let Some(r) = root {
                if out.last().is_none_or(|&last| r > last) {
                    out.push(r);
                }
            }
        }
        out
    }

    /// The smallest and largest value on `[0, span]`: at the ends or at a
    /// root of the derivative.
    pub fn range_on(&self, span: f64) -> (f64, f64) {
        let mut lo = self.at(0.0).min(self.at(span));
        let mut hi = self.at(0.0).max(self.at(span));
        for r in self.derivative().roots_in(0.0, span) {
            let v = self.at(r);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        (lo, hi)
    }
}

/// Trajectories over one interval: `(variable, τ ↦ value)`.
pub type Traj = Vec<(VarId, Poly)>;

/// `e` over the interval: variables with a trajectory are it, the others
/// their value; `None` when a value is undefined or a divisor is not a
/// non-zero constant.
pub fn expr_poly(e: &LinExpr, traj: &Traj, values: &[Option<f64>], duration: f64) -> Option<Poly> {
    let mut p = Poly::constant(e.constant + e.duration * duration);
    for &(v, k) in &e.terms {
        p = p.add_scaled(&var_poly(v, traj, values)?, k);
    }
    if let Some(t) = &e.nonlinear {
        p = p.add_scaled(&tree_poly(t, traj, values, duration)?, 1.0);
    }
    Some(p)
}

fn var_poly(v: VarId, traj: &Traj, values: &[Option<f64>]) -> Option<Poly> {
    match traj.iter().find(|(x, _)| *x == v) {
        Some((_, p)) => Some(p.clone()),
        None => values.get(v.index()).copied().flatten().map(Poly::constant),
    }
}

fn tree_poly(e: &Expr, traj: &Traj, values: &[Option<f64>], duration: f64) -> Option<Poly> {
    Some(match e {
        Expr::Const(c) => Poly::constant(*c),
        Expr::Var(v) => var_poly(*v, traj, values)?,
        Expr::Duration => Poly::constant(duration),
        Expr::Neg(x) => tree_poly(x, traj, values, duration)?.scale(-1.0),
        Expr::Bin(op, a, b) => {
            let (a, b) = (
                tree_poly(a, traj, values, duration)?,
                tree_poly(b, traj, values, duration)?,
            );
            match op {
                BinOp::Add => a.add_scaled(&b, 1.0),
                BinOp::Sub => a.add_scaled(&b, -1.0),
                BinOp::Mul => a.mul(&b),
                BinOp::Div => {
                    let d = b.at(0.0);
                    if !b.is_constant() || d == 0.0 {
                        return None;
                    }
                    a.scale(1.0 / d)
                }
            }
        }
    })
}

/// The root of a monotone piece `[a, b]` whose ends have opposite signs.
fn bisect(p: &Poly, mut a: f64, mut b: f64, neg_at_a: bool) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let v = p.at(m);
        if v == 0.0 {
            return m;
        }
        if (v < 0.0) == neg_at_a {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calculus_and_roots() {
        let p = Poly {
            coeffs: vec![1.0, 2.0],
        };
        let q = p.mul(&p);
        assert_eq!(q.coeffs, vec![1.0, 4.0, 4.0]);
        assert_eq!(p.integral().coeffs, vec![0.0, 1.0, 1.0]);
        assert_eq!(q.derivative().coeffs, vec![4.0, 8.0]);
        // (τ-1)(τ-2)(τ-3)
        let c = Poly {
            coeffs: vec![-6.0, 11.0, -6.0, 1.0],
        };
        let r = c.roots_in(0.0, 10.0);
        assert_eq!(r.len(), 3);
        for (x, want) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - want).abs() < 1e-9);
        }
        // 4 - (τ-2)² on [0, 3] ranges over [0, 4].
        let hump = Poly {
            coeffs: vec![0.0, 4.0, -1.0],
        };
        assert_eq!(hump.range_on(3.0), (0.0, 4.0));
        assert!(Poly::constant(0.0).roots_in(0.0, 1.0).is_empty());
    }
}
