//! Instantiation: reachable schema bindings to ground actions, axioms, goal,
//! timeline and metric, with static predicates and functions folded.
//! Fact and variable ids here are provisional (interning order); `finish`
//! renumbers them in a sorted, deterministic order.

use super::keyset::KeySet;
use super::lifted::{LAtom, LCond, LEffect, LFluent, LTerm, LTimed, Lifted, PredKind, Schema};
use super::linear::{holds, linearise, Lin, Value, EPS};
use super::reach::Reached;
use super::types::{ObjId, Universe};
use super::{Deadline, GroundError};
use crate::task::*;
use pddl::ast::CompOp;
use pddl::Span;
use rustc_hash::FxHashMap;

/// Largest direct-indexed table (entries) for one predicate or function.
const MAX_DENSE: usize = 1 << 22;

/// Interns ground keys `[head, args...]` to dense provisional ids. Heads of
/// small arity get a direct-indexed table (`args` as digits base the
/// number of objects), the others a hash set.
#[derive(Default, Debug)]
pub struct Interner {
    map: KeySet,
    /// The interned id of each key of `map`, by `map` id.
    map_ids: Vec<u32>,
    /// Per head: the direct table (id + 1, 0 for none), when small enough.
    dense: Vec<Vec<u32>>,
    n_obj: usize,
    /// The key of every id (what `finish` sorts and names by).
    pub keys: Vec<Box<[u32]>>,
}

impl Interner {
    /// An interner with direct tables for heads whose `arity` gives at most
    /// [`MAX_DENSE`] keys over `n_obj` objects.
    pub fn with_arities(arities: impl Iterator<Item = usize>, n_obj: usize) -> Interner {
        let dense = arities
            .map(|a| {
                let n = u32::try_from(a)
                    .ok()
                    .and_then(|a| n_obj.checked_pow(a))
                    .filter(|&n| n <= MAX_DENSE);
                n.map_or_else(Vec::new, |n| vec![0; n])
            })
            .collect();
        Interner {
            dense,
            n_obj,
            ..Interner::default()
        }
    }

    /// The direct-table slot of `key`, if its head has a table.
    fn slot(&self, key: &[u32]) -> Option<(usize, usize)> {
        let (&head, args) = key.split_first()?;
        let table = self.dense.get(head as usize)?;
        if table.is_empty() {
            return None;
        }
        let mut i = 0usize;
        for &a in args {
            if a as usize >= self.n_obj {
                return None;
            }
            i = i * self.n_obj + a as usize;
        }
        (i < table.len()).then_some((head as usize, i))
    }

    /// The id of `key`, if interned.
    pub fn get(&self, key: &[u32]) -> Option<u32> {
        if let Some((h, i)) = self.slot(key) {
            return self.dense[h][i].checked_sub(1);
        }
        let kid = self.map.get(key)?;
        self.map_ids.get(kid as usize).copied()
    }

    pub fn intern(&mut self, key: &[u32]) -> u32 {
        let next = self.keys.len() as u32;
        if let Some((h, i)) = self.slot(key) {
            let e = self.dense[h][i];
            if e != 0 {
                return e - 1;
            }
            self.dense[h][i] = next + 1;
            self.keys.push(key.into());
            return next;
        }
        let (kid, new) = self.map.insert(key);
        if new {
            self.map_ids.push(next);
            self.keys.push(key.into());
        }
        self.map_ids.get(kid as usize).copied().unwrap_or(next)
    }

    pub fn len(&self) -> usize {
        self.keys.len()
    }
}

mod mentions;
pub use mentions::retain_ids;

/// Largest quantifier expansion (objects ^ variables) accepted in one formula.
const MAX_EXPANSION: usize = 10_000_000;

/// A callback over quantifier assignments: returns false to stop.
pub type Visit<'f, 'a> =
    dyn FnMut(&mut Inst<'a>, &mut Vec<ObjId>) -> Result<bool, GroundError> + 'f;

/// Grounding state shared by all instantiations.
pub struct Inst<'a> {
    pub l: &'a Lifted,
    pub u: &'a Universe,
    /// Initial atoms of static predicates.
    statics: KeySet,
    /// Keys of the defined static function values, and the values by id.
    static_keys: Interner,
    static_values: Vec<f64>,
    /// Every object's name as a symbol, by id (the arguments of ground actions).
    obj_syms: Vec<pddl::Symbol>,
    /// A reused binding buffer for [`Inst::action`].
    binding: Vec<ObjId>,
    /// The duration bound lists built so far that are one plain constant,
    /// by the constant's bits: every action with that bound shares the block.
    constant_bounds: FxHashMap<u64, std::sync::Arc<[LinExpr]>>,
    /// Checked while quantifiers expand (see [`Inst::with_deadline`]).
    deadline: Deadline,
    pub facts: Interner,
    pub vars: Interner,
    pub var_init: FxHashMap<Box<[u32]>, f64>,
    key: Vec<u32>,
    /// Per schema: the top-level positive atoms of its conditions that the
    /// lifted fixpoint did not join (the others hold for every candidate).
    schema_atoms: Vec<Vec<LAtom>>,
    /// Candidates dropped because an atom of their invariant or end
    /// condition is not even lifted-reachable.
    pub dead_ends: usize,
    /// Per schema: whether grounding may drop atoms its conditions mention.
    needs_mentions: Vec<bool>,
    /// What the conditions of the action [`Inst::action`] returned last
    /// mention (start, over all, end), when its schema needs it.
    pub last_mentions: Option<[Mentioned; 3]>,
}

/// True when the two lists hold the same linear expressions bit for bit
/// (`==` on `f64` would merge `0.0` and `-0.0`, and the dump tells them apart).
fn same_bits(a: &[LinExpr], b: &[LinExpr]) -> bool {
    let same = |x: &LinExpr, y: &LinExpr| {
        x.constant.to_bits() == y.constant.to_bits()
            && x.duration.to_bits() == y.duration.to_bits()
            && x.nonlinear.is_none()
            && y.nonlinear.is_none()
            && x.terms.len() == y.terms.len()
            && x.terms
                .iter()
                .zip(&y.terms)
                .all(|(s, t)| s.0 == t.0 && s.1.to_bits() == t.1.to_bits())
    };
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same(x, y))
}

/// Splits a formula's top-level conjunction into a [`Condition`]; `None` when false.
pub fn to_condition(f: Formula) -> Option<Condition> {
    let mut c = Condition::default();
    if !add_conjunct(&mut c, f) {
        return None;
    }
    settle(c)
}

/// Adds one conjunct (a flat conjunction adds each part) to `c`; false when
/// it is `False`.
fn add_conjunct(c: &mut Condition, f: Formula) -> bool {
    match f {
        Formula::Fact(x) => c.pos.push(x),
        Formula::NotFact(x) => c.neg.push(x),
        Formula::Num(n) => c.num.push(n),
        Formula::True => {}
        Formula::False => return false,
        Formula::And(parts) => {
            for p in parts {
                if !add_conjunct(c, p) {
                    return false;
                }
            }
        }
        other => c.complex.push(other),
    }
    true
}

/// Sorts and deduplicates the facts of `c`; `None` when a fact is both
/// required and excluded.
fn settle(mut c: Condition) -> Option<Condition> {
    c.pos.sort_unstable();
    c.pos.dedup();
    c.neg.sort_unstable();
    c.neg.dedup();
    if c.pos.iter().any(|p| c.neg.binary_search(p).is_ok()) {
        return None;
    }
    Some(c)
}

impl<'a> Inst<'a> {
    /// `reached` is read here and by [`Inst::action`] only: the caller frees
    /// it once the actions are built (millions of keys).
    pub fn new(l: &'a Lifted, u: &'a Universe, reached: &Reached) -> Inst<'a> {
        let mut statics = KeySet::default();
        let mut k = Vec::new();
        for (p, args) in &l.init_atoms {
            if l.preds
                .get(*p as usize)
                .is_some_and(|i| i.kind == PredKind::Static)
            {
                k.clear();
                k.push(*p);
                k.extend_from_slice(args);
                statics.insert(&k);
            }
        }
        let mut static_keys = Interner::with_arities(
            l.funcs
                .iter()
                .map(|f| if f.is_static { f.arity } else { usize::MAX }),
            u.count(),
        );
        let mut static_values = Vec::new();
        let mut var_init = FxHashMap::default();
        for (f, args, v) in &l.init_values {
            k.clear();
            k.push(*f);
            k.extend_from_slice(args);
            if l.funcs.get(*f as usize).is_some_and(|i| i.is_static) {
                // A later value for the same fluent replaces the earlier one.
                let id = static_keys.intern(&k) as usize;
                if id == static_values.len() {
                    static_values.push(*v);
                } else if let Some(x) = static_values.get_mut(id) {
                    *x = *v;
                }
            } else {
                var_init.insert(k.clone().into_boxed_slice(), *v);
            }
        }
        Inst {
            l,
            u,
            statics,
            static_keys,
            static_values,
            obj_syms: (0..u.count() as ObjId)
                .map(|o| pddl::Symbol::intern(u.name(o)))
                .collect(),
            binding: Vec::new(),
            constant_bounds: FxHashMap::default(),
            deadline: Deadline::default(),
            facts: Interner::with_arities(
                // Static predicates and functions are folded, never interned.
                l.preds.iter().map(|p| match p.kind {
                    PredKind::Static => usize::MAX,
                    _ => p.arity,
                }),
                u.count(),
            ),
            vars: Interner::with_arities(
                l.funcs
                    .iter()
                    .map(|f| if f.is_static { usize::MAX } else { f.arity }),
                u.count(),
            ),
            var_init,
            key: Vec::new(),
            schema_atoms: reached.unjoined.clone(),
            dead_ends: 0,
            needs_mentions: l
                .schemas
                .iter()
                .map(mentions::schema_needs_mentions)
                .collect(),
            last_mentions: None,
        }
    }

    /// Checks `deadline` every 64k quantifier instances too (a single
    /// formula may expand up to ten million of them).
    pub fn with_deadline(mut self, deadline: Deadline) -> Self {
        self.deadline = deadline;
        self
    }

    fn atom_key(&mut self, a: &LAtom, b: &[ObjId]) {
        self.key.clear();
        self.key.push(a.pred);
        for t in &a.args {
            self.key.push(match *t {
                LTerm::Obj(o) => o,
                LTerm::Var(v) => b.get(v as usize).copied().unwrap_or(0),
            });
        }
    }

    /// The provisional fact of a ground atom of a fluent or derived predicate.
    fn fact(&mut self, a: &LAtom, b: &[ObjId]) -> FactId {
        self.atom_key(a, b);
        let key = std::mem::take(&mut self.key);
        let id = self.facts.intern(&key);
        self.key = key;
        FactId(id)
    }

    fn fluent(&mut self, f: &LFluent, b: &[ObjId]) -> Value {
        self.key.clear();
        self.key.push(f.func);
        for t in &f.args {
            self.key.push(match *t {
                LTerm::Obj(o) => o,
                LTerm::Var(v) => b.get(v as usize).copied().unwrap_or(0),
            });
        }
        let is_static = self
            .l
            .funcs
            .get(f.func as usize)
            .is_some_and(|i| i.is_static);
        if is_static {
            let v = self.static_keys.get(self.key.as_slice());
            match v.and_then(|id| self.static_values.get(id as usize)) {
                Some(&v) => Value::Lin(Lin {
                    expr: LinExpr::constant(v),
                    total_time: 0.0,
                }),
                None => Value::Undefined,
            }
        } else {
            let key = std::mem::take(&mut self.key);
            let id = self.vars.intern(&key);
            self.key = key;
            Value::Lin(Lin {
                expr: LinExpr::var(VarId(id)),
                total_time: 0.0,
            })
        }
    }

    /// A variable to assign; `None` when the function is static (never for a
    /// well-classified input).
    fn target(&mut self, f: &LFluent, b: &[ObjId]) -> Option<VarId> {
        match self.fluent(f, b) {
            Value::Lin(l) => l.expr.terms.first().map(|t| t.0),
            Value::Undefined => None,
        }
    }

    pub fn num(
        &mut self,
        e: &super::lifted::LNum,
        b: &[ObjId],
        span: Span,
    ) -> Result<Value, GroundError> {
        let mut f = |fl: &LFluent| self.fluent(fl, b);
        linearise(e, &mut f, span, 0)
    }

    /// Grounds a condition under binding `b` (quantified slots are written into `b`).
    pub fn cond(&mut self, c: &LCond, b: &mut Vec<ObjId>) -> Result<Formula, GroundError> {
        Ok(match c {
            LCond::True => Formula::True,
            LCond::False => Formula::False,
            LCond::Lit { atom, pos } => {
                let kind = self.l.preds.get(atom.pred as usize).map(|p| p.kind);
                if kind == Some(PredKind::Static) {
                    self.atom_key(atom, b);
                    if self.statics.contains(self.key.as_slice()) == *pos {
                        Formula::True
                    } else {
                        Formula::False
                    }
                } else {
                    let f = self.fact(atom, b);
                    if *pos {
                        Formula::Fact(f)
                    } else {
                        Formula::NotFact(f)
                    }
                }
            }
            LCond::Eq { a, b: y, pos } => {
                let get = |t: &LTerm| match *t {
                    LTerm::Obj(o) => o,
                    LTerm::Var(v) => b.get(v as usize).copied().unwrap_or(u32::MAX),
                };
                if (get(a) == get(y)) == *pos {
                    Formula::True
                } else {
                    Formula::False
                }
            }
            LCond::Cmp { op, lhs, rhs, span } => {
                let l = self.num(lhs, b, *span)?;
                let r = self.num(rhs, b, *span)?;
                match (l, r) {
                    (Value::Lin(l), Value::Lin(r)) => {
                        let d = l.add(r.scale(-1.0));
                        if d.is_constant() {
                            if holds(*op, d.expr.constant) {
                                Formula::True
                            } else {
                                Formula::False
                            }
                        } else {
                            Formula::Num(NumCond {
                                expr: d.expr,
                                op: *op,
                            })
                        }
                    }
                    _ => Formula::False,
                }
            }
            LCond::And(parts) => {
                let mut out = Vec::with_capacity(parts.len());
                for p in parts {
                    let f = self.cond(p, b)?;
                    if f == Formula::False {
                        return Ok(Formula::False);
                    }
                    out.push(f);
                }
                Formula::and(out)
            }
            LCond::Or(parts) => {
                let mut out = Vec::with_capacity(parts.len());
                for p in parts {
                    let f = self.cond(p, b)?;
                    if f == Formula::True {
                        return Ok(Formula::True);
                    }
                    out.push(f);
                }
                Formula::or(out)
            }
            LCond::Forall(vars, body) | LCond::Exists(vars, body) => {
                let forall = matches!(c, LCond::Forall(..));
                let mut out = Vec::new();
                let mut budget = MAX_EXPANSION;
                self.expand(vars, 0, b, &mut budget, &mut |me, b| {
                    let f = me.cond(body, b)?;
                    let stop = if forall {
                        f == Formula::False
                    } else {
                        f == Formula::True
                    };
                    out.push(f);
                    Ok(!stop)
                })?;
                if forall {
                    Formula::and(out)
                } else {
                    Formula::or(out)
                }
            }
        })
    }

    /// `to_condition(self.cond(c, b))` without building the top-level
    /// conjunction: each conjunct goes straight into the condition (the
    /// grounding of millions of actions allocated three vectors per
    /// condition for it). Stops at the first false conjunct, as `cond` does.
    pub fn condition(
        &mut self,
        c: &LCond,
        b: &mut Vec<ObjId>,
    ) -> Result<Option<Condition>, GroundError> {
        let mut out = Condition::default();
        match c {
            LCond::And(parts) => {
                for p in parts {
                    if !add_conjunct(&mut out, self.cond(p, b)?) {
                        return Ok(None);
                    }
                }
            }
            other => {
                if !add_conjunct(&mut out, self.cond(other, b)?) {
                    return Ok(None);
                }
            }
        }
        Ok(settle(out))
    }

    /// Calls `f` for every assignment of `vars` (in `b`); `f` returns false to stop.
    pub fn expand(
        &mut self,
        vars: &[(u16, u32)],
        k: usize,
        b: &mut Vec<ObjId>,
        budget: &mut usize,
        f: &mut Visit<'_, 'a>,
    ) -> Result<bool, GroundError> {
        let Some(&(slot, dom)) = vars.get(k) else {
            if *budget == 0 {
                return Err(GroundError::TooLarge {
                    what: "quantifier instances in one formula",
                    limit: MAX_EXPANSION,
                });
            }
            *budget -= 1;
            if budget.is_multiple_of(1 << 16) {
                self.deadline.check("instantiation")?;
            }
            return f(self, b);
        };
        if b.len() <= slot as usize {
            b.resize(slot as usize + 1, 0);
        }
        let u = self.u;
        for &o in u.members(dom) {
            b[slot as usize] = o;
            if !self.expand(vars, k + 1, b, budget, f)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    fn effects(
        &mut self,
        groups: &[LEffect],
        b: &mut Vec<ObjId>,
        span: Span,
    ) -> Result<Option<Effects>, GroundError> {
        let mut eff = Effects::default();
        let mut ok = true;
        for g in groups {
            if g.vars.is_empty() && matches!(g.cond, LCond::True) && g.nums.is_empty() {
                // Plain literals (most groups): what the general path below
                // does for them, without a conditional effect to fold back.
                for a in &g.adds {
                    let f = self.fact(a, b);
                    eff.add.push(f);
                }
                for a in &g.dels {
                    let f = self.fact(a, b);
                    eff.del.push(f);
                }
                continue;
            }
            let mut budget = MAX_EXPANSION;
            self.expand(&g.vars, 0, b, &mut budget, &mut |me, b| {
                let cond = me.cond(&g.cond, b)?;
                let Some(cond) = to_condition(cond) else {
                    return Ok(true);
                };
                let mut ce = ConditionalEffect {
                    cond,
                    ..ConditionalEffect::default()
                };
                for a in &g.adds {
                    ce.add.push(me.fact(a, b));
                }
                for a in &g.dels {
                    ce.del.push(me.fact(a, b));
                }
                for n in &g.nums {
                    let (Some(var), Value::Lin(v)) =
                        (me.target(&n.target, b), me.num(&n.expr, b, n.target.span)?)
                    else {
                        ok = false;
                        return Ok(false);
                    };
                    ce.num.push(NumEffect {
                        var,
                        op: n.op,
                        expr: v.expr,
                    });
                }
                if ce.cond.is_empty() {
                    eff.add.extend(ce.add);
                    eff.del.extend(ce.del);
                    eff.num.extend(ce.num);
                } else {
                    ce.add.sort_unstable();
                    ce.add.dedup();
                    ce.del.sort_unstable();
                    ce.del.dedup();
                    eff.conditional.push(ce);
                }
                Ok(true)
            })?;
            if !ok {
                return Ok(None);
            }
        }
        let _ = span;
        eff.add.sort_unstable();
        eff.add.dedup();
        eff.del.sort_unstable();
        eff.del.dedup();
        Ok(Some(eff))
    }

    /// The duration bounds of one action, sharing blocks where they are the
    /// same: `min` and `max` of an equality share one, and a bound that is
    /// one plain constant shares the block of every other action with it.
    fn duration_bounds(&mut self, min: Vec<LinExpr>, max: Vec<LinExpr>) -> DurationBounds {
        let min = self.shared_bound(min);
        let max = if same_bits(&max, &min) {
            min.clone()
        } else {
            self.shared_bound(max)
        };
        DurationBounds { min, max }
    }

    fn shared_bound(&mut self, exprs: Vec<LinExpr>) -> SharedList<LinExpr> {
        let plain = match exprs.as_slice() {
            [e] if e.terms.is_empty() && e.nonlinear.is_none() && e.duration.to_bits() == 0 => {
                Some(e.constant.to_bits())
            }
            _ => None,
        };
        let Some(bits) = plain else {
            return exprs.into();
        };
        let block = self
            .constant_bounds
            .entry(bits)
            .or_insert_with(|| exprs.into())
            .clone();
        SharedList::shared(block)
    }

    /// Grounds schema `si` with parameters `args`; `None` when statically impossible.
    pub fn action(
        &mut self,
        si: usize,
        args: &[ObjId],
        reached: &Reached,
    ) -> Result<Option<GroundAction>, GroundError> {
        let Some(s) = self.l.schemas.get(si) else {
            return Ok(None);
        };
        let s: &Schema = s;
        let mut b = std::mem::take(&mut self.binding);
        b.clear();
        b.resize(s.n_slots.max(args.len()), 0);
        b[..args.len()].copy_from_slice(args);
        let out = self.action_in(si, s, args, &mut b, reached);
        self.binding = b;
        out
    }

    /// [`Inst::action`] with the binding `b` filled in.
    fn action_in(
        &mut self,
        si: usize,
        s: &'a Schema,
        args: &[ObjId],
        b: &mut Vec<ObjId>,
        reached: &Reached,
    ) -> Result<Option<GroundAction>, GroundError> {
        let atoms = std::mem::take(&mut self.schema_atoms[si]);
        let mut dead = false;
        for a in &atoms {
            self.atom_key(a, b);
            if !reached.contains(self.key.as_slice()) {
                dead = true;
                break;
            }
        }
        self.schema_atoms[si] = atoms;
        if dead {
            self.dead_ends += 1;
            return Ok(None);
        }
        let Some(start_cond) = self.condition(&s.start, b)? else {
            return Ok(None);
        };
        let Some(inv) = self.condition(&s.inv, b)? else {
            return Ok(None);
        };
        let Some(end_cond) = self.condition(&s.end, b)? else {
            return Ok(None);
        };
        let (mut min, mut max) = (Vec::new(), Vec::new());
        for d in &s.duration {
            let Value::Lin(v) = self.num(&d.expr, b, d.span)? else {
                return Ok(None);
            };
            match d.op {
                CompOp::Eq => {
                    min.push(v.expr.clone());
                    max.push(v.expr);
                }
                CompOp::Le | CompOp::Lt => max.push(v.expr),
                CompOp::Ge | CompOp::Gt => min.push(v.expr),
            }
        }
        let duration = self.duration_bounds(min, max);
        let lo = duration
            .min
            .iter()
            .filter(|e| e.is_constant())
            .map(|e| e.constant)
            .fold(f64::NEG_INFINITY, f64::max);
        let hi = duration
            .max
            .iter()
            .filter(|e| e.is_constant())
            .map(|e| e.constant)
            .fold(f64::INFINITY, f64::min);
        if lo > hi + EPS || hi < -EPS {
            return Ok(None);
        }
        let Some(start_eff) = self.effects(&s.start_eff, b, s.span)? else {
            return Ok(None);
        };
        let Some(end_eff) = self.effects(&s.end_eff, b, s.span)? else {
            return Ok(None);
        };
        let mut continuous = Vec::new();
        for c in &s.continuous {
            let mut budget = MAX_EXPANSION;
            let mut ok = true;
            self.expand(&c.vars, 0, b, &mut budget, &mut |me, b| {
                match (me.target(&c.target, b), me.num(&c.rate, b, c.target.span)?) {
                    (Some(var), Value::Lin(rate)) => continuous.push(ContinuousEffect {
                        var,
                        rate: rate.expr,
                    }),
                    _ => ok = false,
                }
                Ok(ok)
            })?;
            if !ok {
                return Ok(None);
            }
        }
        self.last_mentions = None;
        if self.needs_mentions.get(si).copied().unwrap_or(false) {
            let mut m: [Mentioned; 3] = Default::default();
            for (c, out) in [&s.start, &s.inv, &s.end].into_iter().zip(m.iter_mut()) {
                self.mentions(c, b, out)?;
            }
            let [start, _, end] = &mut m;
            self.effect_mentions(&s.start_eff, b, start)?;
            self.effect_mentions(&s.end_eff, b, end)?;
            m.iter_mut().for_each(mentions::normalise);
            self.last_mentions = Some(m);
        }
        Ok(Some(GroundAction {
            schema: s.name.orig,
            args: args
                .iter()
                .map(|&o| {
                    let sym = self.obj_syms.get(o as usize).copied();
                    sym.unwrap_or_else(|| pddl::Symbol::intern(self.u.name(o)))
                })
                .collect(),
            durative: s.durative,
            start_cond,
            start_eff,
            inv,
            end_cond,
            end_eff,
            duration,
            continuous: continuous.into(),
        }))
    }

    /// Grounds derived clause `ci` with its variables bound to `vals`.
    pub fn axiom(&mut self, ci: usize, vals: &[ObjId]) -> Result<Option<Axiom>, GroundError> {
        let Some(c) = self.l.derived.get(ci) else {
            return Ok(None);
        };
        let mut b: Vec<ObjId> = vec![0; c.n_slots];
        for (&(slot, _), &v) in c.vars.iter().zip(vals) {
            if let Some(x) = b.get_mut(slot as usize) {
                *x = v;
            }
        }
        let f = self.cond(&c.body, &mut b)?;
        let Some(body) = to_condition(f) else {
            return Ok(None);
        };
        let head = self.fact(
            &LAtom {
                pred: c.pred,
                args: c.head.clone(),
            },
            &b,
        );
        Ok(Some(Axiom { head, body }))
    }

    /// The initial facts (fluent predicates only; static ones are folded).
    pub fn init_facts(&mut self) -> Vec<FactId> {
        let l = self.l;
        let mut out = Vec::new();
        for (p, args) in &l.init_atoms {
            if l.preds
                .get(*p as usize)
                .is_some_and(|i| i.kind == PredKind::Fluent)
            {
                let atom = LAtom {
                    pred: *p,
                    args: args.iter().map(|&o| LTerm::Obj(o)).collect(),
                };
                out.push(self.fact(&atom, &[]));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Timed initial literals and fluents, one event per distinct time.
    pub fn timeline(&mut self) -> Timeline {
        let l = self.l;
        let mut events: Vec<(f64, usize)> = l
            .timed
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let time = match t {
                    LTimed::Add(t, ..) | LTimed::Del(t, ..) | LTimed::Assign(t, ..) => *t,
                };
                (time, i)
            })
            .collect();
        events.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut out: Timeline = Vec::new();
        for (time, i) in events {
            let new = out
                .last()
                .is_none_or(|e: &TimedEvent| (e.time - time).abs() > EPS);
            if new {
                out.push(TimedEvent {
                    time,
                    effects: Effects::default(),
                });
            }
            let Some(ev) = out.last_mut() else { continue };
            let as_atom = |p: u32, args: &[ObjId]| LAtom {
                pred: p,
                args: args.iter().map(|&o| LTerm::Obj(o)).collect(),
            };
            match &l.timed[i] {
                LTimed::Add(_, p, args) => ev.effects.add.push(self.fact(&as_atom(*p, args), &[])),
                LTimed::Del(_, p, args) => ev.effects.del.push(self.fact(&as_atom(*p, args), &[])),
                LTimed::Assign(_, f, args, v) => {
                    let fl = LFluent {
                        func: *f,
                        args: args.iter().map(|&o| LTerm::Obj(o)).collect(),
                        span: Span::DUMMY,
                    };
                    if let Some(var) = self.target(&fl, &[]) {
                        ev.effects.num.push(NumEffect {
                            var,
                            op: pddl::ast::AssignOp::Assign,
                            expr: LinExpr::constant(*v),
                        });
                    }
                }
            }
        }
        for ev in &mut out {
            ev.effects.add.sort_unstable();
            ev.effects.add.dedup();
            ev.effects.del.sort_unstable();
            ev.effects.del.dedup();
        }
        out
    }

    /// The goal; `None` when statically false.
    pub fn goal(&mut self) -> Result<Option<Condition>, GroundError> {
        let mut b = vec![0; self.l.goal_slots];
        let l = self.l;
        let f = self.cond(&l.goal, &mut b)?;
        Ok(to_condition(f))
    }

    /// A top-level goal literal on a static predicate that is false, rendered.
    pub fn static_false_goal(&mut self) -> Option<String> {
        let l = self.l;
        let mut parts = vec![&l.goal];
        while let Some(c) = parts.pop() {
            match c {
                LCond::And(v) => parts.extend(v.iter()),
                LCond::Lit { atom, pos } => {
                    let is_static = l
                        .preds
                        .get(atom.pred as usize)
                        .is_some_and(|p| p.kind == PredKind::Static);
                    if !is_static {
                        continue;
                    }
                    self.atom_key(atom, &[]);
                    if self.statics.contains(self.key.as_slice()) != *pos {
                        let head = l
                            .preds
                            .get(atom.pred as usize)
                            .map_or("?", |p| p.name.orig.as_str());
                        let args: Vec<ObjId> = self.key.get(1..).unwrap_or(&[]).to_vec();
                        let atom = super::finish::render(head, &args, self.u);
                        return Some(if *pos { atom } else { format!("(not {atom})") });
                    }
                }
                _ => {}
            }
        }
        None
    }

    /// The metric.
    pub fn metric(&mut self) -> Result<Option<Metric>, GroundError> {
        let l = self.l;
        let Some((direction, e, span)) = &l.metric else {
            return Ok(None);
        };
        match self.num(e, &[], *span)? {
            Value::Lin(v) => Ok(Some(Metric {
                direction: *direction,
                total_time: v.total_time,
                expr: v.expr,
            })),
            Value::Undefined => Err(GroundError::Invalid {
                what: "the metric reads a function :init leaves undefined".into(),
                span: *span,
            }),
        }
    }

    /// Checks the deadline every 1024 calls.
    pub fn tick(&self, i: usize, deadline: &Deadline) -> Result<(), GroundError> {
        if i.is_multiple_of(1024) {
            deadline.check("instantiation")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Interner;

    #[test]
    fn interner_ids_follow_first_use_across_direct_and_hashed_heads() {
        // Head 0 (arity 2) has a direct table over 3 objects; head 1 (arity
        // 30) is hashed.
        let mut i = Interner::with_arities([2, 30].into_iter(), 3);
        let wide: Vec<u32> = std::iter::once(1).chain([2; 30]).collect();
        assert_eq!(i.intern(&[0, 1, 2]), 0);
        assert_eq!(i.intern(&wide), 1);
        assert_eq!(i.intern(&[0, 2, 1]), 2);
        // An argument outside the objects falls back to the hash set.
        assert_eq!(i.intern(&[0, 7, 0]), 3);
        assert_eq!(i.intern(&[0, 1, 2]), 0);
        assert_eq!(i.intern(&wide), 1);
        assert_eq!(i.intern(&[0, 7, 0]), 3);
        assert_eq!(i.get(&[0, 2, 1]), Some(2));
        assert_eq!(i.get(&[0, 2, 2]), None);
        assert_eq!(i.get(&[5]), None);
        assert_eq!(i.len(), 4);
        assert_eq!(&*i.keys[3], &[0, 7, 0]);
    }
}
