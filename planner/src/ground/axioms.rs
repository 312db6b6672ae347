//! Stratification of derived predicates: a predicate's stratum is above every
//! derived predicate its bodies read negatively and at least that of those
//! read positively. A negative dependency on a cycle has no stratification.

use super::lifted::{LCond, Lifted, PredId, PredKind};
use super::GroundError;

fn deps(c: &LCond, out: &mut Vec<(PredId, bool)>) {
    match c {
        LCond::Lit { atom, pos } => out.push((atom.pred, !pos)),
        LCond::And(v) | LCond::Or(v) => v.iter().for_each(|x| deps(x, out)),
        LCond::Forall(_, b) | LCond::Exists(_, b) => deps(b, out),
        _ => {}
    }
}

/// The stratum of every predicate (0 for non-derived ones).
pub fn strata(l: &Lifted) -> Result<Vec<usize>, GroundError> {
    let is_derived = |p: PredId| {
        l.preds
            .get(p as usize)
            .is_some_and(|i| i.kind == PredKind::Derived)
    };
    let mut edges: Vec<(PredId, PredId, bool)> = Vec::new();
    for c in &l.derived {
        let mut d = Vec::new();
        deps(&c.body, &mut d);
        for (p, neg) in d {
            if is_derived(p) {
                edges.push((c.pred, p, neg));
            }
        }
    }
    let n_derived = l
        .preds
        .iter()
        .filter(|p| p.kind == PredKind::Derived)
        .count();
    let mut level = vec![0usize; l.preds.len()];
    loop {
        let mut changed = false;
        for &(h, b, neg) in &edges {
            let need = level[b as usize] + usize::from(neg);
            if level[h as usize] < need {
                level[h as usize] = need;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        if level.iter().any(|&x| x > n_derived) {
            let mut preds: Vec<String> = (0..l.preds.len())
                .filter(|&p| level[p] > n_derived)
                .map(|p| l.preds[p].name.to_string())
                .collect();
            preds.sort();
            return Err(GroundError::Unstratifiable { preds });
        }
    }
    Ok(level)
}
