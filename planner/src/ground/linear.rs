//! Ground numeric expressions as linear forms over numeric variables.
//! Static functions are constants; `?duration` and `total-time` have their own
//! coefficients. Products of two non-constant factors are refused.

use super::lifted::LNum;
use super::GroundError;
use crate::task::{LinExpr, VarId};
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

/// A linear form: `expr + total_time * total-time`.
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
        self.normalise()
    }

    pub fn add(mut self, other: Lin) -> Lin {
        self.expr.constant += other.expr.constant;
        self.expr.duration += other.expr.duration;
        self.total_time += other.total_time;
        self.expr.terms.extend(other.expr.terms);
        self.normalise()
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
                            return Err(GroundError::NonLinear {
                                what: "product of two non-constant expressions".into(),
                                span,
                            });
                        }
                    }
                    BinOp::Div => {
                        if !v.is_constant() {
                            return Err(GroundError::NonLinear {
                                what: "division by a non-constant expression".into(),
                                span,
                            });
                        }
                        if v.expr.constant.abs() <= EPS {
                            return Ok(Undefined);
                        }
                        acc.scale(1.0 / v.expr.constant)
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

    #[test]
    fn product_of_durations_is_non_linear() {
        let e = LNum::Op(BinOp::Mul, vec![LNum::Duration, LNum::Duration]);
        assert!(matches!(
            linearise(&e, &mut |_| Value::Undefined, Span::DUMMY, 0),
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
