//! Ground numeric expressions as linear forms over numeric variables.
//! Static functions are constants; `?duration` and `total-time` have their own
//! coefficients. What is not linear (a product of two non-constant factors, a
//! division by a non-constant) is kept as an [`Expr`] remainder in
//! [`LinExpr::nonlinear`]; constant sub-expressions are still folded.

use super::lifted::LNum;
use super::GroundError;
use crate::task::{BinOp as XOp, Expr, LinExpr, VarId};
use pddl::ast::{BinOp, CompOp};
use pddl::Span;

/// Tolerance for deciding comparisons between constants and dropping zero coefficients.
pub const EPS: f64 = 1e-9;

/// Whether `value op 0` holds, with [`EPS`] tolerance (`=` is `|v| <= EPS`,
/// strict comparisons need a margin of more than `EPS`).
pub fn holds(op: CompOp, value: f64) -> bool {
    match op {
        CompOp::Lt => value < -EPS,
        CompOp::Le => value <= EPS,
        CompOp::Eq => value.abs() <= EPS,
        CompOp::Ge => value >= -EPS,
        CompOp::Gt => value > EPS,
    }
}

/// `k * e`, folding `k` into a leading constant factor or a negation of `e`.
/// Kept even for `k = 0`: `e` may be undefined (a zero divisor), which a
/// product with 0 does not repair.
fn scale_expr(e: Box<Expr>, k: f64) -> Box<Expr> {
    if k == 1.0 {
        return e;
    }
    match *e {
        Expr::Neg(x) if k == -1.0 => x,
        Expr::Neg(x) => scale_expr(x, -k),
        Expr::Bin(XOp::Mul, a, x) if matches!(*a, Expr::Const(_)) => {
            let c = match *a {
                Expr::Const(c) => c * k,
                _ => k,
            };
            if c == 1.0 {
                x
            } else {
                Box::new(Expr::Bin(XOp::Mul, Box::new(Expr::Const(c)), x))
            }
        }
        x if k == -1.0 => Box::new(Expr::Neg(Box::new(x))),
        x => Box::new(Expr::Bin(XOp::Mul, Box::new(Expr::Const(k)), Box::new(x))),
    }
}

/// A linear form: `expr + total_time * total-time` (`expr` may carry a
/// non-linear remainder; `total-time` never occurs inside it).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lin {
    pub expr: LinExpr,
    pub total_time: f64,
}

impl Lin {
    fn constant(c: f64) -> Lin {
        Lin {
            expr: LinExpr::constant(c),
            total_time: 0.0,
        }
    }

    /// True when nothing but the constant is non-zero.
    pub fn is_constant(&self) -> bool {
        self.expr.is_constant() && self.total_time == 0.0
    }

    pub fn scale(mut self, k: f64) -> Lin {
        self.expr.constant *= k;
        self.expr.duration *= k;
        self.total_time *= k;
        for t in &mut self.expr.terms {
            t.1 *= k;
        }
        self.expr.nonlinear = self.expr.nonlinear.take().map(|n| scale_expr(n, k));
        self.normalise()
    }

    pub fn add(mut self, other: Lin) -> Lin {
        self.expr.constant += other.expr.constant;
        self.expr.duration += other.expr.duration;
        self.total_time += other.total_time;
        self.expr.terms.extend(other.expr.terms);
        self.expr.nonlinear = match (self.expr.nonlinear.take(), other.expr.nonlinear) {
            (Some(a), Some(b)) => Some(Box::new(Expr::Bin(XOp::Add, a, b))),
            (a, b) => a.or(b),
        };
        self.normalise()
    }

    /// The whole value as an expression tree (for a non-linear combination);
    /// `None` when it reads `total-time`.
    fn to_expr(&self) -> Option<Expr> {
        if self.total_time != 0.0 {
            return None;
        }
        let e = &self.expr;
        let mut parts: Vec<Expr> = Vec::new();
        if e.constant != 0.0 {
            parts.push(Expr::Const(e.constant));
        }
        let scaled = |c: f64, x: Expr| {
            if c == 1.0 {
                x
            } else {
                Expr::Bin(XOp::Mul, Box::new(Expr::Const(c)), Box::new(x))
            }
        };
        if e.duration != 0.0 {
            parts.push(scaled(e.duration, Expr::Duration));
        }
        for &(v, c) in &e.terms {
            parts.push(scaled(c, Expr::Var(v)));
        }
        if let Some(n) = &e.nonlinear {
            parts.push((**n).clone());
        }
        let mut it = parts.into_iter();
        let first = it.next().unwrap_or(Expr::Const(0.0));
        Some(it.fold(first, |acc, x| {
            Expr::Bin(XOp::Add, Box::new(acc), Box::new(x))
        }))
    }

    /// `op(self, other)` as a non-linear remainder with no linear part.
    fn combine(self, op: XOp, other: Lin, span: Span) -> Result<Lin, GroundError> {
        let (Some(a), Some(b)) = (self.to_expr(), other.to_expr()) else {
            return Err(GroundError::NonLinear {
                what: "`total-time` inside a product or quotient of non-constant expressions"
                    .into(),
                span,
            });
        };
        Ok(Lin {
            expr: LinExpr {
                nonlinear: Some(Box::new(Expr::Bin(op, Box::new(a), Box::new(b)))),
                ..LinExpr::default()
            },
            total_time: 0.0,
        })
    }

    fn normalise(mut self) -> Lin {
        let terms = &mut self.expr.terms;
        terms.sort_by_key(|t| t.0);
        let mut out: Vec<(VarId, f64)> = Vec::with_capacity(terms.len());
        for &(v, c) in terms.iter() {
            match out.last_mut() {
                Some(last) if last.0 == v => last.1 += c,
                _ => out.push((v, c)),
            }
        }
        out.retain(|t| t.1.abs() > 1e-12);
        self.expr.terms = out;
        self
    }
}

/// How a ground expression turned out.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Lin(Lin),
    /// Reads a static function `:init` does not define, or divides by zero.
    Undefined,
}

/// Linearises `e`; `fluent` resolves a fluent to its constant value
/// (`Some(Value::Lin(const))`), a variable, or undefined.
pub fn linearise(
    e: &LNum,
    fluent: &mut dyn FnMut(&super::lifted::LFluent) -> Value,
    span: Span,
    depth: usize,
) -> Result<Value, GroundError> {
    use Value::*;
    if depth > super::cond::MAX_DEPTH {
        return Err(GroundError::unsupported(
            "deeply nested numeric expression",
            span,
        ));
    }
    let d = depth + 1;
    Ok(match e {
        LNum::Const(c) => Lin(self::Lin::constant(*c)),
        LNum::Fluent(f) => fluent(f),
        LNum::Duration => Lin(self::Lin {
            expr: LinExpr {
                duration: 1.0,
                ..LinExpr::default()
            },
            total_time: 0.0,
        }),
        LNum::TotalTime => Lin(self::Lin {
            expr: LinExpr::default(),
            total_time: 1.0,
        }),
        LNum::Neg(x) => match linearise(x, fluent, span, d)? {
            Lin(l) => Lin(l.scale(-1.0)),
            Undefined => Undefined,
        },
        LNum::Op(op, args) => {
            let mut vals = Vec::with_capacity(args.len());
            for a in args {
                match linearise(a, fluent, span, d)? {
                    Lin(l) => vals.push(l),
                    Undefined => return Ok(Undefined),
                }
            }
            let mut it = vals.into_iter();
            let Some(mut acc) = it.next() else {
                return Ok(Lin(self::Lin::constant(0.0)));
            };
            for v in it {
                acc = match op {
                    BinOp::Add => acc.add(v),
                    BinOp::Sub => acc.add(v.scale(-1.0)),
                    BinOp::Mul => {
                        if v.is_constant() {
                            acc.scale(v.expr.constant)
                        } else if acc.is_constant() {
                            v.scale(acc.expr.constant)
                        } else {
                            acc.combine(XOp::Mul, v, span)?
                        }
                    }
                    BinOp::Div => {
                        if !v.is_constant() {
                            acc.combine(XOp::Div, v, span)?
                        } else if v.expr.constant.abs() <= EPS {
                            return Ok(Undefined);
                        } else {
                            acc.scale(1.0 / v.expr.constant)
                        }
                    }
                };
            }
            Lin(acc)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64) -> LNum {
        LNum::Const(x)
    }

    #[test]
    fn folds_constants_and_duration() {
        let e = LNum::Op(
            BinOp::Mul,
            vec![c(2.0), LNum::Op(BinOp::Add, vec![LNum::Duration, c(3.0)])],
        );
        let v = linearise(&e, &mut |_| Value::Undefined, Span::DUMMY, 0).unwrap();
        let Value::Lin(l) = v else {
            panic!("undefined")
        };
        assert!((l.expr.constant - 6.0).abs() < 1e-12);
        assert!((l.expr.duration - 2.0).abs() < 1e-12);
    }

    #[test]
    fn division_by_zero_is_undefined() {
        let e = LNum::Op(BinOp::Div, vec![c(1.0), c(0.0)]);
        assert_eq!(
            linearise(&e, &mut |_| Value::Undefined, Span::DUMMY, 0).unwrap(),
            Value::Undefined
        );
    }

    fn var(i: u32) -> LNum {
        LNum::Fluent(super::super::lifted::LFluent {
            func: i,
            args: Vec::new(),
            span: Span::DUMMY,
        })
    }

    /// Fluent `i` is variable `i`.
    fn lin(e: &LNum) -> Lin {
        let mut f = |fl: &super::super::lifted::LFluent| {
            Value::Lin(Lin {
                expr: LinExpr::var(VarId(fl.func)),
                total_time: 0.0,
            })
        };
        match linearise(e, &mut f, Span::DUMMY, 0).unwrap() {
            Value::Lin(l) => l,
            Value::Undefined => panic!("undefined"),
        }
    }

    fn op(o: BinOp, args: Vec<LNum>) -> LNum {
        LNum::Op(o, args)
    }

    #[test]
    fn product_of_durations_is_a_remainder() {
        let e = op(BinOp::Mul, vec![LNum::Duration, LNum::Duration]);
        let l = lin(&e);
        assert!(l.expr.terms.is_empty() && l.expr.duration == 0.0);
        assert_eq!(
            l.expr.nonlinear.as_deref(),
            Some(&Expr::Bin(
                XOp::Mul,
                Box::new(Expr::Duration),
                Box::new(Expr::Duration)
            ))
        );
        assert_eq!(l.expr.eval(&[], 3.0), Some(9.0));
    }

    #[test]
    fn linear_part_stays_linear() {
        // 2*x + 3 + (x*y)/4 - z: x, z and 3 linear; x*y scaled by 1/4.
        let e = op(
            BinOp::Sub,
            vec![
                op(
                    BinOp::Add,
                    vec![
                        op(BinOp::Mul, vec![c(2.0), var(0)]),
                        c(3.0),
                        op(
                            BinOp::Div,
                            vec![op(BinOp::Mul, vec![var(0), var(1)]), c(4.0)],
                        ),
                    ],
                ),
                var(2),
            ],
        );
        let l = lin(&e);
        assert_eq!(l.expr.terms, vec![(VarId(0), 2.0), (VarId(2), -1.0)]);
        assert_eq!(l.expr.constant, 3.0);
        let vals = [Some(2.0), Some(6.0), Some(1.0)];
        // 4 + 3 + 12/4 - 1 = 9
        assert_eq!(l.expr.eval(&vals, 0.0), Some(9.0));
    }

    #[test]
    fn division_by_a_variable_is_undefined_at_zero() {
        let e = op(
            BinOp::Div,
            vec![op(BinOp::Add, vec![var(0), c(1.0)]), var(1)],
        );
        let l = lin(&e);
        assert!(l.expr.terms.is_empty());
        assert_eq!(l.expr.eval(&[Some(3.0), Some(2.0)], 0.0), Some(2.0));
        assert_eq!(l.expr.eval(&[Some(3.0), Some(0.0)], 0.0), None);
        // Scaling by 0 keeps the remainder, so undefined stays undefined.
        let z = lin(&op(BinOp::Mul, vec![c(0.0), e]));
        assert_eq!(z.expr.eval(&[Some(3.0), Some(0.0)], 0.0), None);
        assert_eq!(z.expr.eval(&[Some(3.0), Some(2.0)], 0.0), Some(0.0));
    }

    #[test]
    fn constant_factors_still_fold() {
        // (x * (6 / 3)) is linear; -(x*y) negates the remainder once.
        let l = lin(&op(
            BinOp::Mul,
            vec![var(0), op(BinOp::Div, vec![c(6.0), c(3.0)])],
        ));
        assert!(l.expr.is_linear());
        assert_eq!(l.expr.terms, vec![(VarId(0), 2.0)]);
        let n = lin(&LNum::Neg(Box::new(LNum::Neg(Box::new(op(
            BinOp::Mul,
            vec![var(0), var(1)],
        ))))));
        assert_eq!(
            n.expr.nonlinear.as_deref(),
            Some(&Expr::Bin(
                XOp::Mul,
                Box::new(Expr::Var(VarId(0))),
                Box::new(Expr::Var(VarId(1)))
            ))
        );
    }

    #[test]
    fn total_time_in_a_product_is_refused() {
        let e = op(BinOp::Mul, vec![LNum::TotalTime, var(0)]);
        let mut f = |fl: &super::super::lifted::LFluent| {
            Value::Lin(Lin {
                expr: LinExpr::var(VarId(fl.func)),
                total_time: 0.0,
            })
        };
        assert!(matches!(
            linearise(&e, &mut f, Span::DUMMY, 0),
            Err(GroundError::NonLinear { .. })
        ));
    }

    #[test]
    fn tolerant_comparisons() {
        assert!(holds(CompOp::Eq, 1e-12));
        assert!(!holds(CompOp::Lt, 0.0));
        assert!(holds(CompOp::Le, 0.0));
        assert!(holds(CompOp::Gt, 1.0));
    }
}
