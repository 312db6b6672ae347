//! Every float comparison of the validator goes through these helpers.
//!
//! Two different tolerances exist:
//! - the plan tolerance ε (`Options::tolerance`, default 0.001), used for
//!   happening grouping (ε/10, as VAL) and duration constraints;
//! - a tiny numeric slack for comparing computed quantities (fluent values in
//!   conditions, metric values), which absorbs floating-point rounding only.

/// Relative slack for numeric conditions: 1e-9 of the magnitude (at least 1e-9).
pub fn slack(a: f64, b: f64) -> f64 {
    1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// `a == b` up to rounding.
pub fn eq(a: f64, b: f64) -> bool {
    (a - b).abs() <= slack(a, b)
}

/// `a <= b` up to rounding.
pub fn le(a: f64, b: f64) -> bool {
    a <= b + slack(a, b)
}

/// `a >= b` up to rounding.
pub fn ge(a: f64, b: f64) -> bool {
    a + slack(a, b) >= b
}

/// `a < b` beyond rounding.
pub fn lt(a: f64, b: f64) -> bool {
    a < b - slack(a, b)
}

/// `a > b` beyond rounding.
pub fn gt(a: f64, b: f64) -> bool {
    a > b + slack(a, b)
}

/// `a == b` within an explicit tolerance `t`.
pub fn eq_within(a: f64, b: f64, t: f64) -> bool {
    (a - b).abs() <= t
}

/// Relative agreement, as the oracle test uses: `|a-b| <= rel * max(1,|a|,|b|)`.
pub fn rel_eq(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers_absorb_rounding_only() {
        assert!(eq(0.1 + 0.2, 0.3));
        assert!(!eq(0.3, 0.3001));
        assert!(le(0.1 + 0.2, 0.3));
        assert!(!lt(0.1 + 0.2, 0.3));
        assert!(gt(1.0, 0.999));
        assert!(ge(0.3, 0.1 + 0.2));
        assert!(eq_within(1.0, 1.0005, 0.001));
        assert!(!eq_within(1.0, 1.002, 0.001));
        assert!(rel_eq(1e9, 1e9 + 1.0, 1e-6));
    }
}
