//! Relaxed reachability over lifted schemas, as Fast Downward's translator
//! does it: every schema becomes Datalog-like rules (action atom from its
//! precondition atoms, effect atoms from the action atom and effect
//! conditions, derived atoms from their bodies; see `rules`), and a
//! semi-naive fixpoint joins each new atom with the atoms found before it,
//! using indexes on bound arguments. Only variables no body atom binds are
//! enumerated over their type. Negative and numeric conditions are relaxed
//! away here; the ground pass (`refine`) checks what this over-approximation
//! lets through.

use super::keyset::KeySet;
use super::lifted::{LAtom, LTerm, Lifted, PredKind, Slot};
pub use super::reached::Reached;
use super::reached::Sorted;
use super::rules::{add_vars, make_rule, unique_heads, Rule, MAX_JOIN, UNBOUND};
use super::types::{DomId, ObjId, Universe};
use super::{Deadline, GroundError};
use rustc_hash::FxHashMap;

#[derive(Default)]
struct Store {
    /// Every reached key `[pred, args...]`, ids in discovery order.
    keys: KeySet,
    by_pred: Vec<Vec<u32>>,
    index: FxHashMap<(u32, u32, ObjId), Vec<u32>>,
    /// Per predicate: the argument positions some join looks up (indexed).
    lookup: Vec<Vec<bool>>,
    /// Per predicate: whether some join scans all its atoms.
    scan: Vec<bool>,
    /// Per predicate: whether every atom of it is derived exactly once, so
    /// it is stored without a hash-table entry (actions: see [`unique_heads`]).
    unique: Vec<bool>,
}

impl Store {
    fn pred(&self, a: u32) -> u32 {
        self.keys.key(a).first().copied().unwrap_or(UNBOUND)
    }

    fn args_of(&self, a: u32) -> &[ObjId] {
        self.keys.key(a).get(1..).unwrap_or(&[])
    }

    fn len(&self) -> usize {
        self.keys.len()
    }

    fn insert(&mut self, key: &[u32]) -> bool {
        let unique = key
            .first()
            .and_then(|&p| self.unique.get(p as usize))
            .copied()
            .unwrap_or(false);
        if unique {
            self.keys.push_unique(key);
            true
        } else {
            self.keys.insert(key).1
        }
    }

    fn make_visible(&mut self, a: u32) {
        let p = self.pred(a);
        if self.scan.get(p as usize).copied().unwrap_or(false) {
            if let Some(v) = self.by_pred.get_mut(p as usize) {
                v.push(a);
            }
        }
        let Some(mask) = self.lookup.get(p as usize) else {
            return;
        };
        let key = self.keys.key(a);
        for (pos, &o) in key.get(1..).unwrap_or(&[]).iter().enumerate() {
            if mask.get(pos).copied().unwrap_or(false) {
                self.index.entry((p, pos as u32, o)).or_default().push(a);
            }
        }
    }
}

/// Builds the rules and runs the fixpoint.
pub fn reach(
    l: &Lifted,
    u: &Universe,
    deadline: &Deadline,
    cap: Option<usize>,
) -> Result<Reached, GroundError> {
    let np = l.preds.len() as u32;
    let ns = l.schemas.len() as u32;
    let nc = l.derived.len() as u32;
    let is_static = |a: &&LAtom| {
        l.preds
            .get(a.pred as usize)
            .is_some_and(|p| p.kind == PredKind::Static)
    };
    let mut rules = Vec::new();
    let mut nm = 0u32;
    let mut unjoined = Vec::with_capacity(l.schemas.len());
    for (si, s) in l.schemas.iter().enumerate() {
        let np_s = s.params.len();
        let vars: Vec<(Slot, DomId)> = s
            .params
            .iter()
            .enumerate()
            .map(|(i, &d)| (i as Slot, d))
            .collect();
        let params: Vec<LTerm> = (0..np_s).map(|i| LTerm::Var(i as Slot)).collect();
        let act = LAtom {
            pred: np + si as u32,
            args: params.clone(),
        };
        // A durative action's start (`start`) and its whole execution (`act`):
        // the end also needs the invariant and end condition.
        let fluent_later: Vec<LAtom> = [&s.inv, &s.end]
            .iter()
            .flat_map(|c| c.top_atoms())
            .filter(|a| !is_static(a))
            .cloned()
            .collect();
        let split = s.durative && !fluent_later.is_empty();
        let start = if split {
            // Only the parameters the start effects read: the start atom is
            // their projection (depots' Lift starts without its place).
            let mut needed = vec![false; s.n_slots.max(np_s)];
            for e in s.start_eff.iter().filter(|e| !e.adds.is_empty()) {
                add_vars(&e.adds, &mut needed);
                add_vars(
                    &e.cond.top_atoms().into_iter().cloned().collect::<Vec<_>>(),
                    &mut needed,
                );
                for (a, b, _) in e.cond.top_equalities() {
                    for t in [a, b] {
                        if let LTerm::Var(v) = t {
                            if let Some(n) = needed.get_mut(v as usize) {
                                *n = true;
                            }
                        }
                    }
                }
            }
            LAtom {
                pred: np + ns + nc + si as u32,
                args: (0..np_s)
                    .filter(|&i| needed[i])
                    .map(|i| LTerm::Var(i as Slot))
                    .collect(),
            }
        } else {
            act.clone()
        };
        let mut body: Vec<LAtom> = s.start.top_atoms().into_iter().cloned().collect();
        let mut eqs = s.start.top_equalities();
        for c in [&s.inv, &s.end] {
            body.extend(c.top_atoms().into_iter().filter(is_static).cloned());
            eqs.extend(c.top_equalities());
        }
        let start_adds = s.start_eff.iter().any(|e| !e.adds.is_empty());
        if split {
            // The whole action joins its start atoms with every atom its
            // invariant and end need (no detour through the start atom, so
            // an action whose start needs little is not enumerated first).
            let mut act_body = body.clone();
            act_body.extend(fluent_later);
            unjoined.push(act_body.get(MAX_JOIN..).unwrap_or(&[]).to_vec());
            rules.push(make_rule(
                np_s,
                &vars,
                act_body,
                vec![act.clone()],
                eqs.clone(),
                &mut nm,
            ));
            if start_adds {
                let r = make_rule(np_s, &vars, body, vec![start.clone()], eqs, &mut nm);
                rules.push(r);
            }
        } else {
            unjoined.push(body.get(MAX_JOIN..).unwrap_or(&[]).to_vec());
            let r = make_rule(np_s, &vars, body, vec![start.clone()], eqs, &mut nm);
            rules.push(r);
        }
        for (effs, from) in [(&s.start_eff, &start), (&s.end_eff, &act)] {
            for e in effs.iter().filter(|e| !e.adds.is_empty()) {
                let mut body = vec![from.clone()];
                let mut eqs = Vec::new();
                body.extend(e.cond.top_atoms().into_iter().cloned());
                eqs.extend(e.cond.top_equalities());
                let mut vs = vars.clone();
                vs.extend(e.vars.iter().copied());
                let r = make_rule(s.n_slots, &vs, body, e.adds.clone(), eqs, &mut nm);
                rules.push(r);
            }
        }
    }
    for (ci, c) in l.derived.iter().enumerate() {
        let head = LAtom {
            pred: c.pred,
            args: c.head.clone(),
        };
        let inst = LAtom {
            pred: np + ns + ci as u32,
            args: c.vars.iter().map(|&(s, _)| LTerm::Var(s)).collect(),
        };
        let body = c.body.top_atoms().into_iter().cloned().collect();
        rules.push(make_rule(
            c.n_slots,
            &c.vars,
            body,
            vec![head, inst],
            c.body.top_equalities(),
            &mut nm,
        ));
    }
    let n_preds = (np + 2 * ns + nc) as usize;
    let mut f = Fixpoint {
        rules: &rules,
        u,
        store: Store {
            by_pred: vec![Vec::new(); n_preds],
            unique: unique_heads(&rules, np..np + ns, n_preds),
            ..Store::default()
        },
        cap,
        deadline,
    };
    let mut out = Out::default();
    let mut key = Vec::new();
    for (p, args) in &l.init_atoms {
        key.clear();
        key.push(*p);
        key.extend_from_slice(args);
        f.store.insert(&key);
    }
    for t in &l.timed {
        if let super::lifted::LTimed::Add(_, p, args) = t {
            key.clear();
            key.push(*p);
            key.extend_from_slice(args);
            f.store.insert(&key);
        }
    }
    f.store.scan = vec![false; n_preds];
    f.store.lookup = vec![Vec::new(); n_preds];
    for r in &rules {
        let n_vars = r.doms.len();
        for (i, plan) in r.plans.iter().enumerate() {
            let mut bound = vec![false; n_vars];
            add_vars(std::slice::from_ref(&r.body[i]), &mut bound);
            for &k in &plan.order {
                let a = &r.body[k];
                let mask = &mut f.store.lookup[a.pred as usize];
                if mask.len() < a.args.len() {
                    mask.resize(a.args.len(), false);
                }
                let mut any = false;
                for (pos, t) in a.args.iter().enumerate() {
                    let b = match t {
                        LTerm::Obj(_) => true,
                        LTerm::Var(v) => bound.get(*v as usize).copied().unwrap_or(false),
                    };
                    if b {
                        mask[pos] = true;
                        any = true;
                    }
                }
                if !any {
                    f.store.scan[a.pred as usize] = true;
                }
                add_vars(std::slice::from_ref(a), &mut bound);
            }
        }
    }
    let mut triggers: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n_preds];
    for (ri, r) in rules.iter().enumerate() {
        for (i, a) in r.body.iter().enumerate() {
            if let Some(t) = triggers.get_mut(a.pred as usize) {
                t.push((ri, i));
            }
        }
        if r.body.is_empty() {
            let mut b = vec![UNBOUND; r.doms.len()];
            f.leaf(ri, &mut b, &mut out)?;
        }
    }
    f.flush(&mut out)?;
    let max_vars = rules.iter().map(|r| r.doms.len()).max().unwrap_or(0);
    let mut bind = vec![UNBOUND; max_vars];
    let mut cursor = 0u32;
    while (cursor as usize) < f.store.len() {
        if cursor.is_multiple_of(1024) {
            deadline.check("reachability fixpoint")?;
        }
        let a = cursor;
        cursor += 1;
        f.store.make_visible(a);
        let p = f.store.pred(a) as usize;
        for &(ri, i) in triggers.get(p).map(|v| v.as_slice()).unwrap_or(&[]) {
            let rule = &rules[ri];
            let b = &mut bind[..rule.doms.len()];
            if f.unify(ri, &rule.body[i], f.store.args_of(a), b, &mut out.trail) {
                f.join(ri, i, 0, b, &mut out)?;
            }
            out.undo(0, b);
        }
        f.flush(&mut out)?;
    }
    let keys = std::mem::take(&mut f.store.keys);
    let mut res = Reached {
        np,
        nc0: np + ns,
        ..Reached::default()
    };
    for a in 0..keys.len() as u32 {
        let p = keys.key(a).first().copied().unwrap_or(UNBOUND);
        if p < np {
            res.atoms += 1;
        } else if p < np + ns {
            if let Sorted::Ids(v) = &mut res.actions {
                v.push(a);
            }
        } else if p < np + ns + nc {
            res.clauses.push(a);
        }
    }
    deadline.check("reachability fixpoint")?;
    let ids = match std::mem::take(&mut res.actions) {
        Sorted::Ids(ids) => ids,
        Sorted::Packed { .. } => Vec::new(),
    };
    let arity = l
        .schemas
        .iter()
        .map(|s| s.params.len().min(255) as u8)
        .collect();
    res.actions = Sorted::build(&keys, ids, np, arity, u.count());
    res.clauses
        .sort_unstable_by(|&a, &b| keys.key(a).cmp(keys.key(b)));
    res.unjoined = unjoined;
    res.keys = keys;
    Ok(res)
}

struct Fixpoint<'a> {
    rules: &'a [Rule],
    u: &'a Universe,
    store: Store,
    cap: Option<usize>,
    deadline: &'a Deadline,
}

/// Head atoms found while joining (length-prefixed), inserted after.
#[derive(Default)]
struct Out {
    buf: Vec<u32>,
    emitted: u64,
    /// Join and enumeration steps, for deadline checks where nothing is emitted.
    work: u64,
    /// Variables bound since the last mark, to undo.
    trail: Vec<Slot>,
    /// Scratch key of a memo look-up.
    key: Vec<u32>,
    /// Explored projections `[memo id, values...]` of partial joins.
    memo: KeySet,
}

impl Out {
    fn undo(&mut self, mark: usize, b: &mut [u32]) {
        while self.trail.len() > mark {
            if let Some(v) = self.trail.pop() {
                b[v as usize] = UNBOUND;
            }
        }
    }
}

impl Fixpoint<'_> {
    /// Binds the variables of `pattern` to `args`; false on a mismatch.
    fn unify(
        &self,
        ri: usize,
        pattern: &LAtom,
        args: &[ObjId],
        b: &mut [u32],
        trail: &mut Vec<Slot>,
    ) -> bool {
        let rule = &self.rules[ri];
        if pattern.args.len() != args.len() {
            return false;
        }
        for (t, &o) in pattern.args.iter().zip(args) {
            match *t {
                LTerm::Obj(c) => {
                    if c != o {
                        return false;
                    }
                }
                LTerm::Var(v) => {
                    let Some(slot) = b.get_mut(v as usize) else {
                        return false;
                    };
                    if *slot == UNBOUND {
                        if let Some(Some(d)) = rule.doms.get(v as usize) {
                            if !self.u.in_domain(*d, o) {
                                return false;
                            }
                        }
                        *slot = o;
                        trail.push(v);
                    } else if *slot != o {
                        return false;
                    }
                }
            }
        }
        true
    }

    fn join(
        &self,
        ri: usize,
        trigger: usize,
        k: usize,
        b: &mut [u32],
        out: &mut Out,
    ) -> Result<(), GroundError> {
        let rule = &self.rules[ri];
        let plan = &rule.plans[trigger];
        if let Some(Some((id, keep))) = plan.memo.get(k) {
            out.key.clear();
            out.key.push(*id);
            out.key.extend(
                keep.iter()
                    .map(|&v| b.get(v as usize).copied().unwrap_or(UNBOUND)),
            );
            if !out.memo.insert(&out.key).1 {
                return Ok(());
            }
        }
        let Some(&next) = plan.order.get(k) else {
            return self.leaf(ri, b, out);
        };
        let pat = &rule.body[next];
        // The smallest index bucket among the bound positions.
        let mut best: Option<&[u32]> = None;
        for (pos, t) in pat.args.iter().enumerate() {
            let o = match *t {
                LTerm::Obj(c) => c,
                LTerm::Var(v) => match b.get(v as usize) {
                    Some(&x) if x != UNBOUND => x,
                    _ => continue,
                },
            };
            let bucket: &[u32] = self
                .store
                .index
                .get(&(pat.pred, pos as u32, o))
                .map_or(&[], |v| v.as_slice());
            if best.is_none_or(|x| bucket.len() < x.len()) {
                best = Some(bucket);
            }
        }
        let cands: &[u32] = match best {
            Some(v) => v,
            None => self
                .store
                .by_pred
                .get(pat.pred as usize)
                .map_or(&[], |v| v.as_slice()),
        };
        for &c in cands {
            out.work += 1;
            if out.work.is_multiple_of(1 << 14) {
                self.deadline.check("reachability fixpoint")?;
            }
            let mark = out.trail.len();
            if self.unify(ri, pat, self.store.args_of(c), b, &mut out.trail) {
                self.join(ri, trigger, k + 1, b, out)?;
            }
            out.undo(mark, b);
        }
        Ok(())
    }

    fn term(b: &[u32], t: LTerm) -> u32 {
        match t {
            LTerm::Obj(o) => o,
            LTerm::Var(v) => b.get(v as usize).copied().unwrap_or(UNBOUND),
        }
    }

    /// All body atoms matched: enumerate free variables, filter, emit heads.
    fn leaf(&self, ri: usize, b: &mut [u32], out: &mut Out) -> Result<(), GroundError> {
        let rule = &self.rules[ri];
        for &(x, y, pos) in &rule.eqs {
            let (x, y) = (Self::term(b, x), Self::term(b, y));
            if x != UNBOUND && y != UNBOUND && (x == y) != pos {
                return Ok(());
            }
        }
        self.enumerate(ri, 0, b, out)
    }

    fn enumerate(
        &self,
        ri: usize,
        k: usize,
        b: &mut [u32],
        out: &mut Out,
    ) -> Result<(), GroundError> {
        let rule = &self.rules[ri];
        if let Some(&v) = rule.free.get(k) {
            let dom = rule.doms.get(v as usize).copied().flatten();
            let members: &[ObjId] = match dom {
                Some(d) => self.u.members(d),
                None => &[],
            };
            for &o in members {
                out.work += 1;
                if out.work.is_multiple_of(1 << 14) {
                    self.deadline.check("reachability fixpoint")?;
                }
                b[v as usize] = o;
                self.enumerate(ri, k + 1, b, out)?;
            }
            b[v as usize] = UNBOUND;
            return Ok(());
        }
        for &(x, y, pos) in &rule.eqs {
            if (Self::term(b, x) == Self::term(b, y)) != pos {
                return Ok(());
            }
        }
        out.emitted += 1;
        if out.emitted.is_multiple_of(65536) {
            self.deadline.check("reachability fixpoint")?;
            if let Some(cap) = self.cap {
                if out.buf.len() > cap.saturating_mul(4) {
                    return Err(GroundError::TooLarge {
                        what: "atoms and actions",
                        limit: cap,
                    });
                }
            }
        }
        for h in &rule.heads {
            out.buf.push(1 + h.args.len() as u32);
            out.buf.push(h.pred);
            for t in &h.args {
                out.buf.push(Self::term(b, *t));
            }
        }
        Ok(())
    }

    /// Inserts the buffered head atoms.
    fn flush(&mut self, out: &mut Out) -> Result<(), GroundError> {
        let mut i = 0;
        while let Some(&len) = out.buf.get(i) {
            let end = (i + 1 + len as usize).min(out.buf.len());
            let key = &out.buf[i + 1..end];
            i = end;
            if key.is_empty() || key.contains(&UNBOUND) {
                continue;
            }
            self.store.insert(key);
            if let Some(cap) = self.cap {
                if self.store.len() > cap {
                    return Err(GroundError::TooLarge {
                        what: "atoms and actions",
                        limit: cap,
                    });
                }
            }
        }
        out.buf.clear();
        Ok(())
    }
}
