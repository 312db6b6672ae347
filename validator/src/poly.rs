//! Polynomials in the time `τ` since the last happening, with real-root
//! isolation on an interval.
//!
//! Continuous change whose rates read fluents that themselves change
//! (polynomially) is again polynomial: each changing fluent's value over an
//! interval is `v0 + ∫ rate`, computed in dependency order. Invariants and
//! PDDL+ preconditions are checked exactly by isolating the roots of
//! `lhs - rhs` (and of its derivative, where the extreme values lie).

/// Highest degree the validator integrates (deeper chains of rates are
/// refused by name).
pub const MAX_DEGREE: usize = 16;

/// `c[0] + c[1] τ + c[2] τ² + ...`
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Poly {
    pub coeffs: Vec<f64>,
}

impl Poly {
    pub fn constant(c: f64) -> Poly {
        Poly { coeffs: vec![c] }
    }

    #[cfg(test)]
    pub fn linear(c0: f64, c1: f64) -> Poly {
        Poly {
            coeffs: vec![c0, c1],
        }
        .trimmed()
    }

    /// Drops trailing zero coefficients (keeps at least one).
    fn trimmed(mut self) -> Poly {
        while self.coeffs.len() > 1 && self.coeffs.last() == Some(&0.0) {
            self.coeffs.pop();
        }
        if self.coeffs.is_empty() {
            self.coeffs.push(0.0);
        }
        self
    }

    /// Degree (0 for constants, including zero).
    pub fn degree(&self) -> usize {
        self.coeffs.len().saturating_sub(1)
    }

    pub fn is_constant(&self) -> bool {
        self.degree() == 0
    }

    pub fn value_at(&self, tau: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, c| acc * tau + c)
    }

    pub fn add(&self, other: &Poly) -> Poly {
        let n = self.coeffs.len().max(other.coeffs.len());
        let coeffs = (0..n)
            .map(|i| self.coeffs.get(i).unwrap_or(&0.0) + other.coeffs.get(i).unwrap_or(&0.0))
            .collect();
        Poly { coeffs }.trimmed()
    }

    pub fn scale(&self, k: f64) -> Poly {
        Poly {
            coeffs: self.coeffs.iter().map(|c| c * k).collect(),
        }
        .trimmed()
    }

    pub fn sub(&self, other: &Poly) -> Poly {
        self.add(&other.scale(-1.0))
    }

    pub fn mul(&self, other: &Poly) -> Poly {
        let mut coeffs = vec![0.0; self.coeffs.len() + other.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            for (j, b) in other.coeffs.iter().enumerate() {
                coeffs[i + j] += a * b;
            }
        }
        Poly { coeffs }.trimmed()
    }

    /// `∫_0^τ p`, so the result is 0 at τ = 0.
    pub fn integral(&self) -> Poly {
        let mut coeffs = vec![0.0];
        coeffs.extend(
            self.coeffs
                .iter()
                .enumerate()
                .map(|(i, c)| c / (i as f64 + 1.0)),
        );
        Poly { coeffs }.trimmed()
    }

    pub fn derivative(&self) -> Poly {
        let coeffs: Vec<f64> = self
            .coeffs
            .iter()
            .enumerate()
            .skip(1)
            .map(|(i, c)| c * i as f64)
            .collect();
        Poly { coeffs }.trimmed()
    }

    /// Whether two polynomials agree coefficient by coefficient up to rounding.
    pub fn approx_eq(&self, other: &Poly) -> bool {
        let n = self.coeffs.len().max(other.coeffs.len());
        (0..n).all(|i| {
            crate::tol::eq(
                *self.coeffs.get(i).unwrap_or(&0.0),
                *other.coeffs.get(i).unwrap_or(&0.0),
            )
        })
    }

    /// The real roots in `[lo, hi]`, ascending. A polynomial that is
    /// identically zero has no isolated roots (it is reported as none).
    ///
    /// The roots of the derivative split the interval into monotone pieces;
    /// each piece holds at most one root, found by bisection to full
    /// floating-point precision. Exact for every degree (no Sturm chain of
    /// floating-point remainders to lose precision in).
    pub fn roots_in(&self, lo: f64, hi: f64) -> Vec<f64> {
        let p = self.cleaned();
        if p.is_constant() || lo > hi {
            return Vec::new();
        }
        let mut cuts = vec![lo];
        cuts.extend(p.derivative().roots_in(lo, hi));
        cuts.push(hi);
        let mut out: Vec<f64> = Vec::new();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (fa, fb) = (p.value_at(a), p.value_at(b));
            let root = if fa == 0.0 {
                Some(a)
            } else if fb == 0.0 {
                Some(b)
            } else if (fa < 0.0) != (fb < 0.0) {
                Some(bisect(&p, a, b, fa))
            } else {
                None
            };
            if let Some(r) = root {
                if out
                    .last()
                    .is_none_or(|&last| r - last > 1e-12 * r.abs().max(1.0))
                {
                    out.push(r);
                }
            }
        }
        out
    }

    /// Drops leading coefficients that are rounding noise next to the others.
    fn cleaned(&self) -> Poly {
        let big = self.coeffs.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        let mut p = self.clone();
        while p.coeffs.len() > 1 && p.coeffs.last().is_some_and(|c| c.abs() <= 1e-13 * big) {
            p.coeffs.pop();
        }
        p
    }
}

/// The root of a monotone piece `[a, b]` with a sign change (`fa = p(a)`).
fn bisect(p: &Poly, mut a: f64, mut b: f64, fa: f64) -> f64 {
    let neg_at_a = fa < 0.0;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = p.value_at(m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == neg_at_a {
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
    fn arithmetic_and_calculus() {
        let p = Poly::linear(1.0, 2.0); // 1 + 2τ
        let q = p.mul(&p); // 1 + 4τ + 4τ²
        assert_eq!(q.coeffs, vec![1.0, 4.0, 4.0]);
        assert_eq!(q.value_at(0.5), 4.0);
        assert_eq!(q.derivative().coeffs, vec![4.0, 8.0]);
        assert_eq!(p.integral().coeffs, vec![0.0, 1.0, 1.0]);
        assert!(p.sub(&p).is_constant());
        assert_eq!(q.degree(), 2);
    }

    #[test]
    fn roots_of_quadratics_and_cubics() {
        // τ² - 2 on [0, 5]: √2.
        let p = Poly {
            coeffs: vec![-2.0, 0.0, 1.0],
        };
        let r = p.roots_in(0.0, 5.0);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 2f64.sqrt()).abs() < 1e-12);
        // (τ-1)(τ-2)(τ-3) = τ³ - 6τ² + 11τ - 6.
        let c = Poly {
            coeffs: vec![-6.0, 11.0, -6.0, 1.0],
        };
        let r = c.roots_in(0.0, 10.0);
        assert_eq!(r.len(), 3);
        for (x, want) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - want).abs() < 1e-9, "{x} vs {want}");
        }
        // A double root (touching zero): (τ-1)².
        let d = Poly {
            coeffs: vec![1.0, -2.0, 1.0],
        };
        let r = d.roots_in(0.0, 3.0);
        assert_eq!(r.len(), 1);
        assert!((r[0] - 1.0).abs() < 1e-6);
        // No root in the window.
        assert!(p.roots_in(2.0, 3.0).is_empty());
        assert!(Poly::constant(0.0).roots_in(0.0, 1.0).is_empty());
    }
}
