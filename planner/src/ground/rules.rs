//! The rules of the lifted reachability fixpoint (see `reach`): one per
//! schema (its start and its whole execution), one per effect group, one per
//! derived clause; each with a greedy join order per trigger position and the
//! projections (Fast Downward's) that let a partial join be explored once.

use super::lifted::{LAtom, LTerm, Slot};
use super::types::DomId;

pub(super) const UNBOUND: u32 = u32::MAX;
/// Body atoms joined per rule; further atoms are left to the ground pass.
pub(super) const MAX_JOIN: usize = 24;

#[derive(Debug)]
pub(super) struct Rule {
    pub(super) doms: Vec<Option<DomId>>,
    pub(super) body: Vec<LAtom>,
    pub(super) heads: Vec<LAtom>,
    pub(super) eqs: Vec<(LTerm, LTerm, bool)>,
    /// Variables no body atom binds (enumerated over their domain).
    pub(super) free: Vec<Slot>,
    /// For each trigger position, the order to join the other body atoms.
    pub(super) plans: Vec<Plan>,
    /// Whether two body atoms share a predicate (one atom may then fill
    /// two positions, and the same combination be found twice).
    pub(super) repeats: bool,
}

/// How one trigger position of a rule joins the rest of its body.
#[derive(Debug, Default)]
pub(super) struct Plan {
    /// The other body atoms, in join order.
    pub(super) order: Vec<usize>,
    /// Per level `k` (`0..=order.len()`: the trigger and `order[..k]` are
    /// joined): when some variable bound so far matters neither to the atoms still to join nor to the
    /// heads and equalities, the memo id and the variables that do matter.
    /// The rest of the join depends only on those (Fast Downward projects
    /// its intermediate join results the same way), so a projection already
    /// explored is not explored again.
    pub(super) memo: Vec<Option<(u32, Vec<Slot>)>>,
}

pub(super) fn add_vars(atoms: &[LAtom], seen: &mut [bool]) {
    for a in atoms {
        for t in &a.args {
            if let LTerm::Var(v) = t {
                if let Some(s) = seen.get_mut(*v as usize) {
                    *s = true;
                }
            }
        }
    }
}

/// Variables (slots) an atom mentions.
pub(super) fn vars_of(a: &LAtom) -> impl Iterator<Item = Slot> + '_ {
    a.args.iter().filter_map(|t| match *t {
        LTerm::Var(v) => Some(v),
        LTerm::Obj(_) => None,
    })
}

/// Builds a rule. Variables of `vars` no body atom, head or equality
/// mentions are not enumerated (they cannot change what the rule derives).
pub(super) fn make_rule(
    n_slots: usize,
    vars: &[(Slot, DomId)],
    mut body: Vec<LAtom>,
    heads: Vec<LAtom>,
    eqs: Vec<(LTerm, LTerm, bool)>,
    next_memo: &mut u32,
) -> Rule {
    body.truncate(MAX_JOIN);
    let mut doms = vec![None; n_slots];
    for &(s, d) in vars {
        if let Some(x) = doms.get_mut(s as usize) {
            *x = Some(d);
        }
    }
    let mut in_body = vec![false; n_slots];
    add_vars(&body, &mut in_body);
    // Variables the heads and equalities need: every projection keeps them.
    let mut used = vec![false; n_slots];
    add_vars(&heads, &mut used);
    for &(a, b, _) in &eqs {
        for t in [a, b] {
            if let LTerm::Var(v) = t {
                if let Some(u) = used.get_mut(v as usize) {
                    *u = true;
                }
            }
        }
    }
    let free = (0..n_slots)
        .filter(|&v| used[v] && !in_body[v])
        .map(|v| v as Slot)
        .collect();
    // Projection is sound only when every atom fills one body position, so
    // a rule whose body repeats a predicate joins without it.
    let repeats = body
        .iter()
        .enumerate()
        .any(|(i, a)| body[..i].iter().any(|b| b.pred == a.pred));
    let plans = (0..body.len())
        .map(|i| {
            let order = join_order(&body, i, n_slots);
            let memo = if repeats {
                Vec::new()
            } else {
                projections(&body, i, &order, &used, n_slots, next_memo)
            };
            Plan { order, memo }
        })
        .collect();
    Rule {
        doms,
        body,
        heads,
        eqs,
        free,
        plans,
        repeats,
    }
}

/// The memo of each join level of a plan (see [`Plan::memo`]).
pub(super) fn projections(
    body: &[LAtom],
    first: usize,
    order: &[usize],
    used: &[bool],
    n_slots: usize,
    next_memo: &mut u32,
) -> Vec<Option<(u32, Vec<Slot>)>> {
    let mut bound = vec![false; n_slots];
    add_vars(std::slice::from_ref(&body[first]), &mut bound);
    let mut out = Vec::with_capacity(order.len() + 1);
    for k in 0..=order.len() {
        // Bound here: the trigger and `order[..k]`.
        if let Some(&prev) = k.checked_sub(1).and_then(|i| order.get(i)) {
            add_vars(std::slice::from_ref(&body[prev]), &mut bound);
        }
        let mut needed = used.to_vec();
        for &j in order.get(k..).unwrap_or(&[]) {
            for v in vars_of(&body[j]) {
                if let Some(n) = needed.get_mut(v as usize) {
                    *n = true;
                }
            }
        }
        let keep: Vec<Slot> = (0..n_slots)
            .filter(|&v| bound[v] && needed[v])
            .map(|v| v as Slot)
            .collect();
        let n_bound = bound.iter().filter(|&&b| b).count();
        if keep.len() < n_bound {
            out.push(Some((*next_memo, keep)));
            *next_memo += 1;
        } else {
            out.push(None);
        }
    }
    out
}

/// Greedy join order: next the atom with the most bound variables.
pub(super) fn join_order(body: &[LAtom], first: usize, n_slots: usize) -> Vec<usize> {
    let mut bound = vec![false; n_slots];
    add_vars(std::slice::from_ref(&body[first]), &mut bound);
    let mut left: Vec<usize> = (0..body.len()).filter(|&i| i != first).collect();
    let mut order = Vec::new();
    while !left.is_empty() {
        let score = |i: usize| {
            let a = &body[i];
            let b = a
                .args
                .iter()
                .filter(|t| match t {
                    LTerm::Obj(_) => true,
                    LTerm::Var(v) => bound.get(*v as usize).copied().unwrap_or(false),
                })
                .count();
            (b, usize::MAX - a.args.len())
        };
        let (k, _) = left
            .iter()
            .enumerate()
            .max_by_key(|&(k, &i)| (score(i), usize::MAX - k))
            .unwrap_or((0, &0));
        let i = left.remove(k);
        add_vars(std::slice::from_ref(&body[i]), &mut bound);
        order.push(i);
    }
    order
}

/// Predicates among `preds` that each key is derived for at most once:
/// those only one rule derives, when that rule's head binds every variable
/// of its body and its body repeats no predicate. Semi-naive evaluation
/// finds each combination of body atoms once (when its last atom is
/// processed), and the body atoms follow from the head, so the head is
/// found once. Ground actions are such keys; they are never looked up.
pub(super) fn unique_heads(
    rules: &[Rule],
    preds: std::ops::Range<u32>,
    n_preds: usize,
) -> Vec<bool> {
    let mut count = vec![0usize; n_preds];
    let mut ok = vec![true; n_preds];
    for r in rules {
        let mut in_head = vec![false; r.doms.len()];
        add_vars(&r.heads, &mut in_head);
        let mut in_body = vec![false; r.doms.len()];
        add_vars(&r.body, &mut in_body);
        let covered = in_body.iter().zip(&in_head).all(|(&b, &h)| !b || h);
        for h in &r.heads {
            if let (Some(c), Some(o)) =
                (count.get_mut(h.pred as usize), ok.get_mut(h.pred as usize))
            {
                *c += 1;
                *o &= covered && !r.repeats && r.heads.len() == 1;
            }
        }
    }
    (0..n_preds as u32)
        .map(|p| preds.contains(&p) && count[p as usize] == 1 && ok[p as usize])
        .collect()
}
